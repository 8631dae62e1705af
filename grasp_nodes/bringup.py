"""Bring up the node graph as separate processes (our launcher where `ros2 launch` is absent).

    python -m grasp_nodes.bringup [--nodes instruction_parser,arm_ik] [--domain-id 42]

Every process gets --params-file config/cell.yaml, localhost-only discovery and the Fast DDS
profile of config/dds/. launch/grasp_nodes.launch.py starts the same GRAPH on a full ROS install.
"""
from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from .checkpoints import FORCE_VAR
from .paths import config_dir

# (executable, namespace) of the full graph, in start order.
GRAPH = (
    ("cell_description", ""),     # /tf_static and robot_description, latched
    ("instruction_parser", ""),
    ("part_grounding", ""),
    ("grasp_generator", "left_arm"),
    ("grasp_generator", "right_arm"),
    ("pair_selector", ""),
    ("arm_ik", ""),
    ("grasp_planner", ""),
)


def executable(name: str) -> str:
    """The node executable next to this interpreter (venv/bin) or on PATH."""
    here = Path(sys.executable).parent / name
    if here.exists():
        return str(here)
    found = shutil.which(name)
    if found:
        return found
    raise FileNotFoundError(f"executable {name!r} not found next to {sys.executable} or on PATH (run `make setup`)")


def graph_env_vars() -> dict[str, str]:
    """The environment every node process of the graph gets (bringup and the launch file alike):
    localhost discovery, the Fast DDS profile (16 MiB shared memory: lossless 640x480 images),
    offline model hubs, unbuffered logs, weights-only checkpoint loading (grasp_nodes.checkpoints),
    and two glibc malloc arenas: a multithreaded node (part_grounding's service threads) otherwise
    grows an arena per thread, and its RSS with them."""
    return {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
            "FASTRTPS_DEFAULT_PROFILES_FILE": str(config_dir() / "dds" / "fastdds_localhost.xml"),
            "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1", "PYTHONUNBUFFERED": "1",
            FORCE_VAR: "1", "MALLOC_ARENA_MAX": "2"}


def graph_env(domain_id: int, base: dict | None = None) -> dict:
    env = dict(os.environ if base is None else base)
    env.update({"ROS_DOMAIN_ID": str(domain_id), **graph_env_vars()})
    return env


class Graph:
    """Node processes of one run; ``stop()`` sends SIGINT, waits, then kills what is left."""

    def __init__(self, env: dict, log_dir: Path, params_file: Path | None = None):
        self.env, self.log_dir = env, Path(log_dir)
        self.params_file = params_file or config_dir() / "cell.yaml"
        self.procs: dict[str, subprocess.Popen] = {}
        self.log_dir.mkdir(parents=True, exist_ok=True)

    def start(self, name: str, namespace: str = "", *ros_args: str) -> subprocess.Popen:
        key = f"{namespace}/{name}" if namespace else name
        argv = [executable(name), "--ros-args", "--params-file", str(self.params_file)]
        if namespace:
            argv += ["-r", f"__ns:=/{namespace}"]
        # a bare `-p name:=value` is a wildcard override, and the node's own block in the params
        # file wins over it: address the override to the node (named after its executable)
        args = list(ros_args)
        for i in range(1, len(args)):
            if args[i - 1] in ("-p", "--param") and ":" not in args[i].split(":=", 1)[0]:
                args[i] = f"{name}:{args[i]}"
        argv += args
        fh = open(self.log_dir / f"{key.replace('/', '_')}.log", "wb")
        self.procs[key] = subprocess.Popen(argv, env=self.env, stdout=fh, stderr=subprocess.STDOUT,
                                           start_new_session=True)
        return self.procs[key]

    def start_graph(self, nodes=GRAPH, params: dict[str, list[str]] | None = None) -> None:
        """Start ``nodes``; ``params`` maps an executable name to ``name:=value`` overrides."""
        for name, ns in nodes:
            self.start(name, ns, *[a for kv in (params or {}).get(name, ()) for a in ("-p", kv)])

    def dead(self) -> dict:
        return {k: p.returncode for k, p in self.procs.items() if p.poll() is not None}

    def _reap(self, p: subprocess.Popen, timeout: float) -> int:
        """Wait for a process signalled to stop; one that does not exit dumps every thread's
        stack into its log (the nodes register faulthandler on SIGUSR1) and is killed."""
        try:
            return p.wait(max(0.1, timeout))
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGUSR1)
            time.sleep(1.0)
            os.killpg(p.pid, signal.SIGKILL)
            return p.wait(5)

    def stop_one(self, key: str, timeout: float = 10.0) -> int:
        """SIGINT to one process (``namespace/name`` or ``name``), wait, kill it if it stays;
        it leaves the graph. Returns its exit code."""
        p = self.procs.pop(key)
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
        return self._reap(p, timeout)

    # Sources stopped (and waited for) before the rest: a bag player tearing down its DDS writers
    # while every reader's participant goes at the same moment once hung in Fast DDS'
    # destroy_publisher until SIGKILL (CI, faulthandler stack in its log); stopped alone, as
    # switch_bag does a dozen times per suite run, it has always exited.
    STOP_FIRST = ("bag_player",)

    def stop(self, timeout: float = 30.0) -> dict:
        """SIGINT to every process, then one shared deadline for all of them to exit (all
        tear down at once on two cores; waiting in turn would give the first the least time).
        The STOP_FIRST processes go first, alone, within the same deadline."""
        deadline = time.monotonic() + timeout
        first = {k: self.procs[k] for k in self.STOP_FIRST if k in self.procs}
        for p in first.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        codes = {k: self._reap(p, min(10.0, deadline - time.monotonic())) for k, p in first.items()}
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        codes.update({k: self._reap(p, deadline - time.monotonic()) for k, p in self.procs.items()
                      if k not in first})
        return {k: codes[k] for k in self.procs}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", default="", help="comma-separated executables (default: the whole graph)")
    ap.add_argument("--domain-id", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")))
    ap.add_argument("--log-dir", type=Path, default=Path("log/bringup"))
    args = ap.parse_args(argv)
    wanted = set(filter(None, args.nodes.split(",")))
    nodes = [n for n in GRAPH if not wanted or n[0] in wanted]
    g = Graph(graph_env(args.domain_id), args.log_dir)
    g.start_graph(nodes)
    print(f"started {', '.join(g.procs)} on domain {args.domain_id}; logs in {args.log_dir}; Ctrl-C stops")
    try:
        while not g.dead():
            time.sleep(0.5)
        print(f"a node exited: {g.dead()}", file=sys.stderr)
    except KeyboardInterrupt:
        pass
    codes = g.stop()
    return 0 if all(c == 0 for c in codes.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
