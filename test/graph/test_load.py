"""Load across processes. Steady: 10 concurrent plan_grasp clients x 20 requests against one
graph: every request is answered exactly once, no node dies, and each process's memory stays
bounded. Overload: more requests at once than the planner queues: every one is answered
(SUCCESS, TIMEOUT or BUSY), none later than its deadline plus the planner's stated bound.
(The figures in docs/reliability.md come from `grasp-nodes bench load`, which runs the same code.)"""
from __future__ import annotations

import json

from rosharness import ROOT

from grasp_nodes.bench.load import LOAD_PARAMS, OVERLOAD, STEADY_TIMEOUT_S, run_burst, run_load
from grasp_nodes.cellconfig import cell_parameters
from grasp_nodes.nodes.grasp_planner import OVERRUN_BOUND_S
from grasp_nodes.demo import GraphSession
from grasp_nodes.status import Status

BAG = ROOT / "bags" / "mug_handle"
RSS_GROWTH_LIMIT_KB = 150 * 1024     # per process, over 200 plans


def test_ten_clients_twenty_plans_each(domain_id, tmp_path):
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120, params=LOAD_PARAMS) as s:
        r = run_load(s, clients=10, requests=20, timeout_s=STEADY_TIMEOUT_S)
        print(json.dumps(r, indent=1))
        assert not s.graph.dead(), s.graph.dead()
    assert not s.unclean_exits(), s.unclean_exits()
    assert r["sent"] == 200 and r["answered"] == 200 and r["lost"] == 0 and r["duplicates"] == 0, r
    assert set(r["statuses"]) <= {st.name for st in Status}
    # under load the plans are the same plans: nearly all succeed (sampling is stochastic)
    assert r["success_rate"] >= 0.9, r["statuses"]
    for proc, kb in r["rss_growth_kb"].items():
        assert kb is not None and kb < RSS_GROWTH_LIMIT_KB, (proc, kb, r["rss_before_kb"][proc])


def test_overload_every_request_answered_by_its_deadline(domain_id, tmp_path):
    max_queued = cell_parameters("grasp_planner")["max_queued"]
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120, params=LOAD_PARAMS) as s:
        assert s.plan(timeout_s=60.0).status == Status.SUCCESS                 # warm
        cases = [run_burst(s, n, timeout) for n, timeout in OVERLOAD]
        print(json.dumps(cases, indent=1))
        assert not s.graph.dead(), s.graph.dead()
        # after the storm the planner still plans
        assert s.plan(timeout_s=60.0).status == Status.SUCCESS
    assert not s.unclean_exits(), s.unclean_exits()
    for c in cases:
        assert c["unanswered"] == 0 and c["answered"] == c["requests"], c
        assert set(c["statuses"]) <= {"SUCCESS", "TIMEOUT", "BUSY"}, c
        # one running and max_queued waiting; the rest BUSY, long before their deadline (the
        # executor takes one request per wake: the 150th of a burst is seen about 1 s later, so
        # a plan that ends meanwhile frees a place: counted by ended_while_admitting)
        assert c["statuses"].get("BUSY", 0) >= c["requests"] - 1 - max_queued - c["ended_while_admitting"], c
        assert c["busy_latency_max_ms"] < c["timeout_s"] * 1000.0, c
        assert c["overrun_max_ms"] <= OVERRUN_BOUND_S * 1000.0, c
