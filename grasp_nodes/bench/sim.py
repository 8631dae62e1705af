"""Physics-judge benchmark: MuJoCo trial throughput and analytic-vs-simulation agreement.

Objects: three fixtures (box, cylinder, mug-like box with a U handle) and library instances
(seed 0). On each, antipodal grasps are sampled (table-aware), labelled analytically
(``analytic_ok`` = force closure AND no object collision AND no table collision, open gripper)
and every grasp is simulated (colliding ones too), so the confusion counts compare the
analytic prediction with the simulated outcome. ``trials_per_s_median`` is the median over
batches (one batch = the trials of one object, scene compiled once) of trials per wall second
on one core; model build time is reported separately. ``fn_started_penetrating`` counts the
false negatives (analytic no, simulation yes) whose start pose penetrated the object or table
by more than 1 mm: MuJoCo pushes such poses free instead of refusing them.
"""
from __future__ import annotations

import statistics
import time

import numpy as np

QUICK_LIBRARY = ("bottle", "knife")
FULL_LIBRARY = ("bottle", "knife", "hammer", "screwdriver", "spatula", "kettle", "pan", "mug")


def _objects(quick: bool):
    from ..grasping.shapes import box_object, cylinder_object, mug_like_object
    from ..objects import make_object
    objs = [("box", box_object((0.04, 0.05, 0.10))), ("cylinder", cylinder_object(0.02, 0.12)),
            ("mug_like", mug_like_object())]
    for c in (QUICK_LIBRARY if quick else FULL_LIBRARY):
        objs.append((c, make_object(c, 0)))
    return objs


def run(quick: bool = False) -> dict:
    from ..grasping.antipodal import sample_antipodal
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..grasping.contacts import close_fingers_batch
    from ..grasping.mesh import mesh_from_object
    from ..grasping.quality import grasp_quality
    from ..gripper import load_gripper
    from ..physics.mujoco_trial import build_trial_model

    g = load_gripper("baxter_electric")
    n = 20 if quick else 60
    rates, builds, per_obj = [], [], {}
    tp = fp = fn = tn = fn_pen = 0
    n_trials = 0
    sim_s = 0.0
    analytic_ms = []
    for name, obj in _objects(quick):
        mesh = mesh_from_object(obj)
        t0 = time.perf_counter()
        A = sample_antipodal(mesh, g, n, seed=7, table_z=0.0)
        col, dist = check_collision_batch(g, A.poses, g.max_width, object_bvh(mesh), table_z=0.0)
        cs = close_fingers_batch(mesh, g, A.poses)
        fc = np.array([grasp_quality(c, g.friction, obj.com, mesh.characteristic_length).force_closure
                       for c in cs], bool)
        t1 = time.perf_counter()
        analytic_ms.append((t1 - t0) / max(len(A), 1) * 1e3)
        tb = time.perf_counter()
        tm = build_trial_model(obj, g)
        builds.append(time.perf_counter() - tb)
        ts = time.perf_counter()
        res = [tm.run(T, seed=i) for i, T in enumerate(A.poses)]
        sim = np.array([r.success for r in res], bool)
        pen = np.array([r.start_penetration_m for r in res], float).reshape(-1)
        dt = time.perf_counter() - ts
        sim_s += dt
        n_trials += len(A)
        if len(A):
            rates.append(len(A) / dt)
        ana = fc & ~col
        a_tp, a_fp = int((ana & sim).sum()), int((ana & ~sim).sum())
        a_fn, a_tn = int((~ana & sim).sum()), int((~ana & ~sim).sum())
        tp, fp, fn, tn = tp + a_tp, fp + a_fp, fn + a_fn, tn + a_tn
        fn_pen += int((~ana & sim & (pen > 1e-3)).sum())
        per_obj[name] = dict(n=len(A), analytic_ok=int(ana.sum()), sim_ok=int(sim.sum()),
                             agree=round((a_tp + a_tn) / max(len(A), 1), 3))
    total = tp + fp + fn + tn
    out = {
        "gripper": g.name,
        "objects": len(per_obj),
        "trials": n_trials,
        "trials_per_s_median": round(statistics.median(rates), 2) if rates else None,
        "trials_per_s_overall": round(n_trials / sim_s, 2) if sim_s else None,
        "model_build_ms_median": round(statistics.median(builds) * 1e3, 1),
        "analytic_ms_per_grasp_median": round(statistics.median(analytic_ms), 2),
        "confusion_tp": tp, "confusion_fp": fp, "confusion_fn": fn, "confusion_tn": tn,
        "fn_started_penetrating": fn_pen,
        "agreement": round((tp + tn) / total, 3) if total else None,
        "precision_analytic": round(tp / (tp + fp), 3) if tp + fp else None,
        "recall_analytic": round(tp / (tp + fn), 3) if tp + fn else None,
    }
    for name, d in per_obj.items():
        for k, v in d.items():
            out[f"{name}_{k}"] = v
    return out
