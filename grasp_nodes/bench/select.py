"""Dual-arm pair selection: the certificates against the hull and a load program for every pair.

The shipped planner (``bench.paper``'s in-process stages, the cell's configuration) plans the
dual-arm paper tasks on their benchmark scenes; every pair selection it asks (the candidates,
the cloud and the request, after the reach bound, centring and any turned copies) is recorded
and asked again of the same stage twice, side by side: as shipped (``PairConfig.certificates``:
force closure and the weight decided by least-distance certificates and earlier pairs' load
duals where they are certain) and with every pair's wrench hull built and load program solved
(the selection before session 16). Reports the median, p90 and total selection time of each,
their ratio, and how many selections gave a different answer (the chosen pairs in order, or
the same refusal; the goal is none). ``--quick``: one scene per task.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..status import GraspNodesError
from .tasks import DUAL, paper_scene, scene_seed


class _Recording:
    """The planner's stages, recording each pair selection's arguments."""

    def __init__(self, base):
        self.base, self.asked = base, []

    def __getattr__(self, name):
        return getattr(self.base, name)

    def select(self, left, right, grounded, ask, deadline):
        self.asked.append((left, right, grounded, ask))
        return self.base.select(left, right, grounded, ask, deadline)


def _answer(stages, args, certificates: bool):
    from ..planning.pipeline import Deadline
    saved = stages.pair_cfg
    stages.pair_cfg = replace(saved, certificates=certificates)
    t = time.perf_counter()
    try:
        out = [(c.left, c.right) for c in stages.select(*args, Deadline(600.0))]
    except GraspNodesError as e:
        out = e.message
    finally:
        stages.pair_cfg = saved
    return out, time.perf_counter() - t


def run(quick: bool = False) -> dict:
    from ..planning.local import Frame
    from ..planning.pipeline import Planner
    from ..scenes import render_frame
    from .paper import _CTX, _init_worker
    _init_worker(1)
    cell, stages = _CTX["cell"], _CTX["stages"]
    rec = _Recording(stages)
    n = 1 if quick else 10
    per_task: dict = {}
    for cat, text in DUAL.items():
        for i in range(n):
            seed = scene_seed(cat, i)
            scene = paper_scene(cat, i, cell)
            fr = render_frame(scene, cell.camera, rng=np.random.default_rng(seed))
            stages.frame = Frame(fr.color, fr.depth, cell.camera, fr.T_base_camera)
            start = len(rec.asked)
            Planner(_CTX["planner"].with_config(seed=seed).cfg, rec, stages.gripper).plan(text, timeout_s=600.0)
            per_task.setdefault(cat, []).extend(rec.asked[start:])
    fast, slow, differ, refused = [], [], 0, 0
    out: dict = {"scenes_per_task": n}
    for cat, asked in per_task.items():
        tf = []
        for k, args in enumerate(asked):
            if k % 2:                                   # alternate which goes first (warm caches)
                b, t_b = _answer(stages, args, False)
                a, t_a = _answer(stages, args, True)
            else:
                a, t_a = _answer(stages, args, True)
                b, t_b = _answer(stages, args, False)
            fast.append(t_a)
            slow.append(t_b)
            tf.append(t_a)
            differ += a != b
            refused += isinstance(a, str)
        out[f"{cat}_selections"] = len(asked)
        out[f"{cat}_median_ms_certificates"] = round(1e3 * float(np.median(tf)), 1) if tf else None
    fast, slow = np.array(fast), np.array(slow)
    out.update({
        "selections": len(fast),
        "selections_refused": refused,
        "selections_answered_differently": differ,
        "median_ms_certificates": round(1e3 * float(np.median(fast)), 1),
        "median_ms_hull_and_programs": round(1e3 * float(np.median(slow)), 1),
        "p90_ms_certificates": round(1e3 * float(np.percentile(fast, 90)), 1),
        "p90_ms_hull_and_programs": round(1e3 * float(np.percentile(slow, 90)), 1),
        "max_ms_certificates": round(1e3 * float(fast.max()), 1),
        "max_ms_hull_and_programs": round(1e3 * float(slow.max()), 1),
        "total_s_certificates": round(float(fast.sum()), 2),
        "total_s_hull_and_programs": round(float(slow.sum()), 2),
        "speedup_total": round(float(slow.sum() / fast.sum()), 2),
        "speedup_median_per_selection": round(float(np.median(slow / fast)), 2),
    })
    return out
