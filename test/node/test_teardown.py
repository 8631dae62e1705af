"""Node teardown (nodes.common.run): a node whose rclpy destroy_node hangs, or whose process
cannot finish its exit (a thread the interpreter waits for), still exits, with its own exit
code and every thread's stack in its log, instead of waiting for bringup's SIGKILL."""
from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import pytest
from rosharness import ROOT, ros_env, wait_for

from grasp_nodes.nodes.common import DESTROY_TIMEOUT_S, TEARDOWN_TIMEOUT_S, _returns_within

SCRIPT = textwrap.dedent("""
    import sys, threading, time
    from rclpy.node import Node
    from grasp_nodes.nodes.common import run

    class Stuck(Node):
        exit_code = 3

        def __init__(self):
            super().__init__("teardown_probe")
            # "ready" from the spinning executor, not the constructor: a SIGINT that lands in
            # the constructor interrupts it before there is a node to tear down
            self._ready = self.create_timer(0.05, self._say_ready)

        def _say_ready(self):
            self._ready.cancel()
            print("ready", flush=True)

        def destroy_node(self):
            if sys.argv[1] == "hang":
                time.sleep(120)
            return super().destroy_node()

        def close(self):
            if sys.argv[1] == "hang_exit":
                # a non-daemon thread the interpreter joins at exit, as it joins an executor's
                # worker that is stuck in a library call
                threading.Thread(target=time.sleep, args=(120,), name="stuck_worker").start()

    sys.exit(run(Stuck))
""")


@pytest.mark.parametrize("mode", ["hang", "hang_exit", "clean"])
def test_a_node_whose_destroy_hangs_still_exits_with_its_code(mode, domain_id, tmp_path):
    script = tmp_path / "probe.py"
    script.write_text(SCRIPT)
    p = subprocess.Popen([sys.executable, str(script), mode], env=ros_env(domain_id), cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: p.stdout.readline().strip() == "ready", timeout=60, what="probe ready")
        t = time.monotonic()
        p.send_signal(signal.SIGINT)
        code = p.wait(timeout=60)
        dt = time.monotonic() - t
    finally:
        if p.poll() is None:
            p.kill()
    err = p.stderr.read()
    assert code == 3, err[-2000:]
    if mode == "hang":
        assert "destroy_node did not return" in err and DESTROY_TIMEOUT_S <= dt < 60, (dt, err[-2000:])
    elif mode == "hang_exit":
        assert "teardown did not finish" in err and TEARDOWN_TIMEOUT_S <= dt < 60, (dt, err[-2000:])
        assert "in _shutdown" in err, err[-2000:]   # the stacks say where: the interpreter's join
    else:
        assert "did not return" not in err and "did not finish" not in err, err[-2000:]


def test_returns_within_reports_a_hang_and_reraises_an_error():
    assert _returns_within(lambda: None, 1.0)
    assert not _returns_within(lambda: time.sleep(2.0), 0.1)

    def boom():
        raise RuntimeError("destroy failed")
    with pytest.raises(RuntimeError, match="destroy failed"):
        _returns_within(boom, 1.0)
