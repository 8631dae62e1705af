"""Load: concurrent plan_grasp clients against one running graph, with every process's memory.

``run_load`` drives a started :class:`grasp_nodes.demo.GraphSession`: ``clients`` threads, each
with its own plan_grasp client (its own DDS endpoint), send ``requests`` plans one after the
other, all at once. Every request is accounted for: answered (with its status) or lost (no
answer within the client's wait). The resident memory (VmRSS) of every node process is read
after one warm-up plan and again after the load. The planner serves one plan at a time (the
generators and IK are CPU-bound on this machine), so requests queue in its service queue; the
latency the client sees includes that wait.

``run_burst`` is the overload case: more requests at once than the planner queues (one
running, ``max_queued`` waiting); every one must be answered (SUCCESS, TIMEOUT or BUSY), and
none later than its deadline plus the planner's OVERRUN_BOUND_S. It reports how far past its
``timeout_s`` each answer came, seen by the client (so the transport both ways is included;
the deadline itself counts from the request's arrival at the node).

The test tier runs both (test/graph/test_load.py); ``grasp-nodes bench load`` writes the
figures to benchmarks/results/load.json.
"""
from __future__ import annotations

import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from ..paths import bags_dir
from ..status import Status

# Fewer samples per arm than the cell default (256) keep 200 plans within a few minutes on
# two cores; the pipeline and every node are the same.
LOAD_PARAMS = {"grasp_planner": ["num_samples:=96"]}


def rss_kb(pid: int) -> int | None:
    """Resident set size of a process in kB (Linux /proc), None if it is gone."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except (OSError, ValueError):
        return None
    return None


def graph_rss(session) -> dict[str, int | None]:
    return {k: rss_kb(p.pid) for k, p in session.graph.procs.items()}


def run_load(session, clients: int = 10, requests: int = 20, timeout_s: float = 30.0,
             instruction: str | None = None) -> dict:
    """Run the load on ``session``; returns counts, statuses, latencies and RSS per process."""
    from grasp_msgs.srv import PlanGrasp
    text = instruction or session.got["instruction"].data
    warm = session.plan(text, timeout_s=timeout_s)
    rss_before = graph_rss(session)
    clis = [session.node.create_client(PlanGrasp, "plan_grasp") for _ in range(clients)]
    # a request may wait for every other client's plan in the planner's queue
    client_wait = timeout_s * clients + 30.0
    lock = threading.Lock()
    answers: list[tuple[int, int, int, float]] = []   # (client, request, status, latency_s)
    lost: list[tuple[int, int]] = []
    rss_mid: dict = {}     # read once, when half of the requests have been answered

    def client(c: int) -> None:
        for r in range(requests):
            done = threading.Event()
            t = time.monotonic()
            fut = clis[c].call_async(PlanGrasp.Request(instruction=text, timeout_s=float(timeout_s)))
            fut.add_done_callback(lambda _: done.set())
            ok = done.wait(client_wait) and fut.result() is not None
            with lock:
                if ok:
                    answers.append((c, r, int(fut.result().status), time.monotonic() - t))
                else:
                    lost.append((c, r))
                if not rss_mid and len(answers) + len(lost) >= clients * requests // 2:
                    rss_mid.update(graph_rss(session))

    t0 = time.monotonic()
    threads = [threading.Thread(target=client, args=(c,), daemon=True) for c in range(clients)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    wall = time.monotonic() - t0
    rss_after = graph_rss(session)
    for cli in clis:
        session.node.destroy_client(cli)
    statuses: dict[str, int] = {}
    for *_, st, _ in answers:
        statuses[Status(st).name] = statuses.get(Status(st).name, 0) + 1
    lat = np.array([a[3] for a in answers]) if answers else np.zeros(1)
    def diff(a, b):
        return {k: (b[k] - v) if v is not None and b.get(k) is not None else None for k, v in a.items()}
    growth, growth2 = diff(rss_before, rss_after), diff(rss_mid or rss_before, rss_after)
    return {
        "clients": clients, "requests_per_client": requests, "sent": clients * requests,
        "answered": len(answers), "lost": len(lost),
        "duplicates": len(answers) - len({(c, r) for c, r, *_ in answers}),
        "warmup_status": Status(warm.status).name,
        "statuses": statuses,
        "success_rate": round(statuses.get("SUCCESS", 0) / max(len(answers), 1), 3),
        "load_wall_s": round(wall, 1), "plans_per_s": round(len(answers) / wall, 3),
        "client_latency_median_s": round(float(np.median(lat)), 2),
        "client_latency_p90_s": round(float(np.percentile(lat, 90)), 2),
        "client_latency_max_s": round(float(lat.max()), 2),
        "rss_before_kb": rss_before, "rss_half_kb": rss_mid, "rss_after_kb": rss_after,
        "rss_growth_kb": growth,
        "rss_growth_max_kb": max((g for g in growth.values() if g is not None), default=None),
        # growth over the second half only: a leak keeps growing, allocator warm-up does not
        "rss_growth_second_half_kb": growth2,
        "rss_growth_second_half_max_kb": max((g for g in growth2.values() if g is not None), default=None),
    }


def run_burst(session, requests: int, timeout_s: float, clients: int = 10, instruction: str | None = None) -> dict:
    """``requests`` plan_grasp calls sent at once, spread over ``clients`` clients (each with a
    DDS queue deeper than its share). Every request is accounted for: answered (its status and
    latency) or unanswered (nothing within ``timeout_s`` + 30 s). ``overrun_*_ms``: latency
    minus ``timeout_s`` over the answered requests (negative = before the deadline)."""
    from grasp_msgs.srv import PlanGrasp

    from ..nodes.common import SERVICE_QOS
    text = instruction or session.got["instruction"].data
    clis = [session.node.create_client(PlanGrasp, "plan_grasp", qos_profile=SERVICE_QOS) for _ in range(clients)]
    for cli in clis:
        if not cli.wait_for_service(timeout_sec=30.0):
            raise RuntimeError("plan_grasp is not available")
    lock = threading.Lock()
    answers: list[tuple[int, float, float]] = []     # (status, latency_s, answered at: monotonic s)
    all_done = threading.Event()

    def answered(fut, t):
        with lock:
            if fut.result() is not None:
                now = time.monotonic()
                answers.append((int(fut.result().status), now - t, now))
            if len(answers) == requests:
                all_done.set()
    t0 = time.monotonic()
    for k in range(requests):
        t = time.monotonic()
        fut = clis[k % clients].call_async(PlanGrasp.Request(instruction=text, timeout_s=float(timeout_s)))
        fut.add_done_callback(lambda f, t=t: answered(f, t))
    send_s = time.monotonic() - t0
    all_done.wait(timeout_s + 30.0)
    with lock:
        got = list(answers)
    for cli in clis:
        session.node.destroy_client(cli)
    statuses: dict[str, int] = {}
    for st, _, _ in got:
        statuses[Status(st).name] = statuses.get(Status(st).name, 0) + 1
    over = np.array([lat - timeout_s for _, lat, _ in got]) * 1000.0 if got else np.zeros(1)
    busy = [lat for st, lat, _ in got if st == Status.BUSY]
    # plans that ended while the burst was still being admitted freed a place in the queue:
    # admitted = 1 running + max_queued waiting + those (the admission bound during a burst)
    last_busy = max((at for st, _, at in got if st == Status.BUSY), default=None)
    freed = 0 if last_busy is None else sum(1 for st, _, at in got if st != Status.BUSY and at < last_busy)
    return {
        "requests": requests, "clients": clients, "timeout_s": timeout_s, "send_s": round(send_s, 3),
        "answered": len(got), "unanswered": requests - len(got), "statuses": statuses,
        "past_deadline": int(np.sum(over > 0)),
        "overrun_median_ms": round(float(np.median(over)), 1),
        "overrun_p99_ms": round(float(np.percentile(over, 99)), 1),
        "overrun_max_ms": round(float(over.max()), 1),
        "busy_latency_max_ms": round(1000.0 * max(busy), 1) if busy else None,
        "ended_while_admitting": freed,
    }


# the overload cases: (requests at once, timeout_s). 40 with 1 s deadlines (most cannot be
# planned in time), 150 (more than the node queues, and more than the old 100-deep DDS queue)
OVERLOAD = ((40, 1.0), (150, 10.0))
STEADY_TIMEOUT_S = 120.0    # the steady load's deadline: it now counts the wait in the queue too


def run(quick: bool = False) -> dict:
    from ..demo import GraphSession
    from ..nodes.grasp_planner import OVERRUN_BOUND_S
    clients, requests = (3, 2) if quick else (10, 20)
    overload = ((12, 1.0), (30, 5.0)) if quick else OVERLOAD
    with tempfile.TemporaryDirectory() as tmp, GraphSession(bags_dir() / "mug_handle", Path(tmp) / "logs",
                                                            params=LOAD_PARAMS) as s:
        out = run_load(s, clients, requests, timeout_s=STEADY_TIMEOUT_S)
        out["steady_timeout_s"] = STEADY_TIMEOUT_S
        out["overload"] = [run_burst(s, n, t) for n, t in overload]
    out["bag"] = "mug_handle"
    out["planner_params"] = LOAD_PARAMS["grasp_planner"]
    out["overrun_bound_ms"] = OVERRUN_BOUND_S * 1000.0
    # the two figures the reliability promise is read from, over every overload case
    out["overrun_p99_ms"] = max(c["overrun_p99_ms"] for c in out["overload"])
    out["overrun_max_ms"] = max(c["overrun_max_ms"] for c in out["overload"])
    out["unanswered"] = sum(c["unanswered"] for c in out["overload"]) + out["lost"]
    return out
