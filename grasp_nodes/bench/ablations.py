"""`grasp-nodes bench ablations`: the planner's newest levers, each switched off, on the paper's scenes.

The shipped planner (``ours``) against the same planner with ``reach_filter`` off
(``ours_noreach``: every candidate goes to IK and pair selection, the ones no IK can reach
included) and with ``centre`` off (``ours_nocentre``: grasps not moved to the middle of the
observed points between the pads), on the first ``SCENES`` scenes of each of the paper's eleven tasks, executed in the
judge exactly as `bench paper` does (same trial code, same scenes, same seeds; no oracle). The
methods share each trial's parse, grounding and generation (computed once, by the first
method), so ``plan_median_s`` of the first method includes the shared generation and the
timings are not comparable between the two; compare GSR, CFR, part hit and the stage counts.
"""
from __future__ import annotations

import os
import time

from . import paper
from .tasks import paper_tasks

METHODS = ("ours", "ours_noreach", "ours_nocentre")
SCENES = 10


def run(quick: bool = False) -> dict:
    n = 1 if quick else SCENES
    workers = 1 if quick else max(1, min(2, os.cpu_count() or 1))
    tasks = [(mode, cat, i, METHODS, False) for mode, cat in paper_tasks() for i in range(n)]
    t0 = time.perf_counter()
    rows = paper.run_trials(tasks, workers, log=lambda s: print(s, flush=True))
    return {"methods": list(METHODS), "scenes_per_task": n, "trials_total": len(rows), "workers": workers,
            **paper.summarise(rows, METHODS, METHODS), "trials_wall_s": round(time.perf_counter() - t0, 1)}
