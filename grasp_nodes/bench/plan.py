"""End-to-end plan_grasp through the whole graph running as processes, on every bag of the suite.

The graph is brought up once; for each bag of the suite (grasp_nodes/bags/suite.py) the
bag_player is replaced and plan_grasp is called ``n`` times with the bag's instruction (the
planner's seed 0: each call samples anew). Per bag: the median and p90 wall time of plan_grasp
as the client sees it, the statuses, and the rate of answers the bag expects
(:func:`grasp_nodes.bags.suite.expected_errors`: a plan correct against the bag's ground truth,
or, on a task infeasible for the parallel jaw, a refusal). Per mode (the single-arm and
dual-arm bags that expect a plan): the same pooled, and each stage's median as the planner
measures it. ``--quick``: the first bag of each mode, 2 calls. Goal: a dual-arm plan under 2 s.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from ..bags.scenebag import read_scene_frames
from ..bags.suite import SUITE, expected_errors
from ..paths import bags_dir
from ..status import Status


def _bags(quick: bool):
    if not quick:
        return list(SUITE)
    firsts = {}
    for s in SUITE:
        if s.expect == "plan":
            firsts.setdefault(s.mode, s)
    return list(firsts.values())


def run(quick: bool = False) -> dict:
    from ..demo import GraphSession
    n = 2 if quick else 10
    specs = _bags(quick)
    out: dict = {"calls_per_bag": n, "bags": [s.name for s in specs]}
    pooled: dict = {}
    with tempfile.TemporaryDirectory() as tmp, GraphSession(bags_dir() / specs[0].name, Path(tmp) / "logs",
                                                            timeout_s=120) as s:
        for spec in specs:
            if s.bag != bags_dir() / spec.name:
                s.switch_bag(bags_dir() / spec.name)
            frames = read_scene_frames(bags_dir() / spec.name)
            walls, good, statuses = [], 0, {}
            for _ in range(n):
                t = time.perf_counter()
                res = s.plan(timeout_s=30.0)
                wall = time.perf_counter() - t
                walls.append(wall)
                good += not expected_errors(res, spec, frames)
                name = Status(res.status).name
                statuses[name] = statuses.get(name, 0) + 1
                if spec.expect != "plan":
                    continue
                p = pooled.setdefault(spec.mode, {"walls": [], "ok": 0, "good": 0, "stages": {}})
                p["walls"].append(wall)
                p["ok"] += res.status == Status.SUCCESS
                p["good"] += not expected_errors(res, spec, frames)
                per_call: dict = {}
                for st in res.timings:   # a stage that ran several times (IK fall-through) is summed
                    per_call[st.stage] = per_call.get(st.stage, 0.0) + st.duration_s
                for k, v in per_call.items():
                    p["stages"].setdefault(k, []).append(v)
            key = f"bag_{spec.name}"
            out[f"{key}_median_ms"] = round(1e3 * float(np.median(walls)), 1)
            out[f"{key}_p90_ms"] = round(1e3 * float(np.percentile(walls, 90)), 1)
            out[f"{key}_{'correct' if spec.expect == 'plan' else 'refused'}_rate"] = round(good / n, 3)
            out[f"{key}_statuses"] = statuses
    for mode, p in pooled.items():
        k = f"suite_{mode}"
        out[f"{k}_median_ms"] = round(1e3 * float(np.median(p["walls"])), 1)
        out[f"{k}_p90_ms"] = round(1e3 * float(np.percentile(p["walls"], 90)), 1)
        out[f"{k}_success_rate"] = round(p["ok"] / len(p["walls"]), 3)
        out[f"{k}_ground_truth_correct_rate"] = round(p["good"] / len(p["walls"]), 3)
        for st, v in sorted(p["stages"].items()):
            out[f"{k}_stage_{st}_median_ms"] = round(1e3 * float(np.median(v)), 1)
    out["goal_dual_median_ms"] = 2000.0
    return out
