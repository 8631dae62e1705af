"""Helpers for node and graph tests: unique domains, waiting on a steady clock, processes.

Every ROS process started here talks only to loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)
on a domain id unique to the test.
"""
from __future__ import annotations

import contextlib
import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DDS_PROFILE = ROOT / "config" / "dds" / "fastdds_localhost.xml"

# Domain ids 1..100 (localhost-only range is safe); spread pytest processes apart by pid.
_base = (os.getpid() * 7) % 100
ros_domain_ids = (1 + (_base + i) % 100 for i in itertools.count())


def wait_for(cond, timeout: float = 10.0, period: float = 0.02, what: str = "condition"):
    """Poll ``cond()`` on a steady clock until it is truthy; return its value or raise TimeoutError."""
    deadline = time.monotonic() + timeout
    while True:
        v = cond()
        if v:
            return v
        if time.monotonic() > deadline:
            raise TimeoutError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(period)


def doc_client() -> dict:
    """The ```python block of docs/ros_interfaces.md (the task executive), executed: its
    namespace. The node and graph tests run the documented client, so the docs stay true."""
    import re
    doc = ROOT / "docs" / "ros_interfaces.md"
    code = re.search(r"```python\n(.*?)```", doc.read_text(), re.S).group(1)
    ns: dict = {}
    exec(compile(code, str(doc), "exec"), ns)
    return ns


def ros_env(domain_id: int, extra: dict | None = None) -> dict:
    env = dict(os.environ)
    env.update({"ROS_DOMAIN_ID": str(domain_id), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
                "FASTRTPS_DEFAULT_PROFILES_FILE": str(DDS_PROFILE), "PYTHONUNBUFFERED": "1",
                "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1"})
    env.update(extra or {})
    return env


class Proc:
    """A started executable with its output captured to a file."""

    def __init__(self, argv: list[str], env: dict, log: Path):
        self.argv, self.log = argv, log
        self._fh = open(log, "wb")
        self.p = subprocess.Popen(argv, env=env, stdout=self._fh, stderr=subprocess.STDOUT,
                                  start_new_session=True)

    def output(self) -> str:
        if not self._fh.closed:
            self._fh.flush()
        return self.log.read_text(errors="replace")

    def wait_output(self, text: str, timeout: float = 20.0) -> str:
        return wait_for(lambda: text in self.output() or (self.p.poll() is not None and text in self.output())
                        or self._dead(text), timeout, what=f"{text!r} in the output of {self.argv[0]}")

    def _dead(self, text):
        if self.p.poll() is not None and text not in self.output():
            raise RuntimeError(f"{self.argv[0]} exited with {self.p.returncode} before printing {text!r}:\n"
                               f"{self.output()[-3000:]}")
        return False

    def stop(self, sig=signal.SIGINT, timeout: float = 15.0) -> int:
        if self.p.poll() is None:
            self.p.send_signal(sig)
            try:
                self.p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait(5)
        self._fh.close()
        return self.p.returncode

    def wait(self, timeout: float = 30.0) -> int:
        try:
            return self.p.wait(timeout)
        finally:
            self._fh.close()


@contextlib.contextmanager
def processes():
    """Collect Procs and make sure none outlives the test."""
    started: list[Proc] = []
    try:
        yield started
    finally:
        for pr in started:
            if pr.p.poll() is None:
                os.killpg(pr.p.pid, signal.SIGKILL)
                pr.p.wait(5)


class InProcess:
    """Nodes under test in their own rclpy Context and domain, spun by a background executor,
    plus a client node whose ``call`` sends a real Request and waits for the Response."""

    def __init__(self, *node_factories, domain_id: int | None = None):
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import MultiThreadedExecutor
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain_id if domain_id is not None else next(ros_domain_ids))
        self.nodes = []
        try:
            for f in node_factories:
                self.nodes.append(f(self.ctx))
        except BaseException:
            self.close()
            raise
        self.client = rclpy.create_node("test_client", context=self.ctx)
        self.ex = MultiThreadedExecutor(num_threads=8, context=self.ctx)
        for n in self.nodes + [self.client]:
            self.ex.add_node(n)
        import threading
        self._t = threading.Thread(target=self.ex.spin, daemon=True)
        self._t.start()
        self._clients = {}

    def call(self, srv_type, name: str, request, timeout: float = 30.0):
        import threading
        key = (srv_type, name)
        if key not in self._clients:
            cli = self.client.create_client(srv_type, name)
            if not cli.wait_for_service(timeout_sec=timeout):
                raise TimeoutError(f"service {name} not available")
            self._clients[key] = cli
        fut = self._clients[key].call_async(request)
        done = threading.Event()
        fut.add_done_callback(lambda _: done.set())
        if not done.wait(timeout):
            raise TimeoutError(f"no answer from {name} within {timeout} s")
        return fut.result()

    def set_param(self, node: str, name: str, value):
        """One SetParameters call on ``node`` (fully qualified name), as `ros2 param set` makes
        it; the SetParametersResult (``successful``, ``reason``)."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        req = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
        res = self.call(SetParameters, f"{node}/set_parameters", req)
        assert len(res.results) == 1
        return res.results[0]

    def close(self):
        import rclpy
        if hasattr(self, "ex"):
            self.ex.shutdown(timeout_sec=5.0)      # then out of the wait set before destroying
            if hasattr(self, "_t"):
                self._t.join(timeout=5.0)
        for n in getattr(self, "nodes", []) + ([self.client] if hasattr(self, "client") else []):
            n.destroy_node()
        rclpy.try_shutdown(context=self.ctx)
