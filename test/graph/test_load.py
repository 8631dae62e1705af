"""Load across processes: 10 concurrent plan_grasp clients x 20 requests against one graph.
Every request is answered exactly once, no node dies, and each process's memory stays bounded
(RSS before and after are in the test's output; the figures in docs/reliability.md come from
`grasp-nodes bench load`, which runs the same code)."""
from __future__ import annotations

import json

from rosharness import ROOT

from grasp_nodes.bench.load import LOAD_PARAMS, run_load
from grasp_nodes.demo import GraphSession
from grasp_nodes.status import Status

BAG = ROOT / "bags" / "mug_handle"
RSS_GROWTH_LIMIT_KB = 150 * 1024     # per process, over 200 plans


def test_ten_clients_twenty_plans_each(domain_id, tmp_path):
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120, params=LOAD_PARAMS) as s:
        r = run_load(s, clients=10, requests=20, timeout_s=30.0)
        print(json.dumps(r, indent=1))
        assert not s.graph.dead(), s.graph.dead()
    assert all(code == 0 for code in s.exit_codes.values()), s.exit_codes
    assert r["sent"] == 200 and r["answered"] == 200 and r["lost"] == 0 and r["duplicates"] == 0, r
    assert set(r["statuses"]) <= {st.name for st in Status}
    # under load the plans are the same plans: nearly all succeed (sampling is stochastic)
    assert r["success_rate"] >= 0.9, r["statuses"]
    for proc, kb in r["rss_growth_kb"].items():
        assert kb is not None and kb < RSS_GROWTH_LIMIT_KB, (proc, kb, r["rss_before_kb"][proc])
