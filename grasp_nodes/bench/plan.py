"""End-to-end plan_grasp latency by stage, the whole graph running as processes.

For each bundled bag (single-arm mug, dual-arm basin) the graph is brought up once with the bag
looping through it, then plan_grasp is called repeatedly with the bag's instruction (the
generators are seeded differently on each call by the planner's seed 0 = random). Reports the
median wall time of plan_grasp as the client sees it, the median of each stage as the planner
measures it, the success ratio, and the ratio of plans that are correct against the bag's ground
truth (grasps on the requested part of the target's mesh, IK reproducing the poses). Goal: a dual-arm plan under 3 s on the 2-core machine.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from ..bags.scenebag import read_scene_frames
from ..evaluation import plan_errors
from ..paths import bags_dir
from ..status import Status

BAGS = {"single": ("mug_handle", "mug", "handle"), "dual": ("basin_rim", "basin", "rim")}


def run(quick: bool = False) -> dict:
    from ..demo import GraphSession
    n = 2 if quick else 10
    out: dict = {"calls_per_bag": n}
    for mode, (bag, obj, part) in BAGS.items():
        gt = read_scene_frames(bags_dir() / bag)[0].ground_truth
        with tempfile.TemporaryDirectory() as tmp, GraphSession(bags_dir() / bag, Path(tmp) / "logs") as s:
            walls, stages, ok, correct, statuses = [], {}, 0, 0, {}
            for _ in range(n):
                t = time.perf_counter()
                res = s.plan(timeout_s=30.0)
                walls.append(time.perf_counter() - t)
                ok += res.status == Status.SUCCESS
                correct += not plan_errors(res, gt, obj, part, mode)
                name = Status(res.status).name
                statuses[name] = statuses.get(name, 0) + 1
                per_call: dict = {}
                for st in res.timings:   # a stage that ran several times (IK fall-through) is summed
                    per_call[st.stage] = per_call.get(st.stage, 0.0) + st.duration_s
                for k, v in per_call.items():
                    stages.setdefault(k, []).append(v)
        out[f"{mode}_median_ms"] = round(1e3 * float(np.median(walls)), 1)
        out[f"{mode}_p90_ms"] = round(1e3 * float(np.percentile(walls, 90)), 1)
        out[f"{mode}_success_rate"] = round(ok / n, 3)
        out[f"{mode}_ground_truth_correct_rate"] = round(correct / n, 3)
        out[f"{mode}_statuses"] = statuses
        for k, v in sorted(stages.items()):
            out[f"{mode}_stage_{k}_median_ms"] = round(1e3 * float(np.median(v)), 1)
    out["goal_dual_median_ms"] = 3000.0
    return out
