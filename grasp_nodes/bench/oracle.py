"""Oracle ceiling of the paper tasks: `grasp-nodes bench oracle [--quick]`.

For a benchmark scene (:func:`grasp_nodes.scenes.compose_scene`) the oracle knows what no
method does: the target's ground-truth mesh and part labels. It samples antipodal grasps on the
requested part of the mesh (:func:`grasp_nodes.grasping.antipodal.sample_antipodal`, table
aware), keeps those whose gripper, pre-shaped to the grasp's opening (the planner's width rule
on the true surface), is free of the target and the table (FCL) and whose two fingers close on
the part, solves Baxter IK on the cell (pre-grasp then grasp,
:func:`grasp_nodes.kinematics.ik.solve_grasp_ik`; the arm on the grasp's side first), and runs
the judge (:mod:`grasp_nodes.physics.mujoco_trial`, the same trial and seed as the paper
bench's execution) until one succeeds. Dual arm: the left arm's candidates (IK-feasible on the
left) are paired with the right arm's, pairs whose grippers collide dropped, widest spacing
first, each judged in the two-hand trial. A scene counts as solvable when one grasp (pair)
succeeds within the budget; the task's oracle ceiling is the solvable fraction of its scenes.
Budgets bound the search, so the ceiling is a lower bound on what an exhaustive search finds.
"""
from __future__ import annotations

import time

import numpy as np

from .tasks import paper_scene, paper_tasks   # the oracle's scenes are the paper bench's

_CTX: dict = {}


def _ctx():
    if not _CTX:
        from ..gripper import load_gripper
        from ..kinematics.cell import load_cell_model
        kin = load_cell_model()
        _CTX.update(gripper=load_gripper("baxter_electric"), kin=kin, kdata=kin.data())
    return _CTX


def default_part(category: str) -> str:
    from ..vocabulary import load_vocabulary
    return load_vocabulary().categories[category].default_part or ""


def _reachable(arm: str, T_base_grasp) -> bool:
    from ..kinematics.ik import IKConfig, solve_grasp_ik
    c = _ctx()
    data, gdata = c["kdata"]
    pre, grasp = solve_grasp_ik(c["kin"], data, gdata, c["kin"].q_neutral, arm, T_base_grasp, IKConfig())
    return bool(pre.success and grasp.success)


def part_candidates(obj, part_name: str, n: int, seed: int):
    """``(poses (N,4,4), widths (N,))``: grasps on the part (object frame) whose gripper,
    pre-shaped to its opening, is free of the object and the table and whose fingers close on
    the part. The opening is the planner's rule (:func:`grasp_nodes.grasping.cloud.grasp_widths`:
    every surface point between the pads cleared by 5 mm a side) on a dense sample of the true
    surface."""
    from ..grasping.antipodal import sample_antipodal
    from ..grasping.cloud import grasp_widths
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..grasping.contacts import close_fingers_batch, part_hit
    from ..grasping.mesh import mesh_from_object, sample_surface
    g = _ctx()["gripper"]
    mesh = mesh_from_object(obj)
    label = obj.part_label(part_name) if part_name else None
    none = np.zeros((0, 4, 4)), np.zeros(0)
    # half along the contact normals, half with the closing axis tilted within a cone
    A = [sample_antipodal(mesh, g, k, seed=seed + i, part=label, table_z=0.0,
                          n_rotations=N_ROTATIONS, axis_cone=cone)
         for i, (k, cone) in enumerate(((n - n // 2, 0.0), (n // 2, AXIS_CONE)))]
    P = np.concatenate([a.poses for a in A])
    if len(P) == 0:
        return none
    surface = sample_surface(mesh, SURFACE_SAMPLES, np.random.default_rng(seed))[0]
    W = grasp_widths(P, surface, g)
    col, _ = check_collision_batch(g, P, W, object_bvh(mesh), table_z=0.0, with_distance=False)
    P, W = P[~col], W[~col]
    if len(P) == 0:
        return none
    cs = close_fingers_batch(mesh, g, P)
    ok = np.asarray([part_hit(c, label) if label is not None else c.both for c in cs], bool)
    return P[ok], W[ok]


#: Surface samples of the true mesh for the oracle's pre-grasp openings (about 2-4 mm apart on
#: the paper objects).
SURFACE_SAMPLES = 20000
#: Search breadth: rotations of the approach about each closing axis, and the half-angle (rad)
#: of the cone within which half of the closing axes are tilted off the contact normal (inside
#: the mu = 1 friction cone of 0.785 rad, so both contacts stay antipodal).
N_ROTATIONS, AXIS_CONE = 6, 0.35
#: Dual arm: reachable candidates kept per side (in physics order) before pairing them.
DUAL_REACHABLE = 48
#: The oracle's search, widened step by step on the scenes a narrower search does not solve
#: (:func:`oracle_search`): (antipodal samples, IK attempts per arm, judge trials). A handle
#: lying flat leaves few collision-free grasps (a hammer: 118-132 of 8192 samples), so the
#: grasps that hold are found only in the wider samples; the first step is the search of
#: sessions 4-7, so a scene it solves costs what it cost then.
SEARCH_LADDER = ((2048, 256, 32), (4096, 512, 96), (8192, 1024, 192))


def load_ratio(obj, P, gripper, share: float = 1.0, cfg=None) -> np.ndarray:
    """Physics-aware ordering key of grasps ``P`` (N,4,4, object frame, object upright):
    :func:`grasp_nodes.grasping.quality.pinch_load_ratio` of ``share`` of the object's true
    weight at its true COM, with the grip force, friction and mass scale of the judge's ``cfg``
    (< 1: predicted to hold statically). A long handle's grasps near the COM and with a vertical
    closing axis come first."""
    from ..grasping.quality import pinch_load_ratio
    F = gripper.grip_force if cfg is None or cfg.grip_force is None else cfg.grip_force
    mu = gripper.friction if cfg is None or cfg.friction is None else cfg.friction
    ms = 1.0 if cfg is None else cfg.mass_scale
    return pinch_load_ratio(P, obj.com, 9.81 * obj.mass * ms * share, F, mu)


def oracle_scene(scene, mode: str, part_name: str, budget: int = SEARCH_LADDER[0][0],
                 max_ik: int = SEARCH_LADDER[0][1], max_trials: int = SEARCH_LADDER[0][2],
                 seed: int | None = None, cfg=None) -> dict:
    """Whether one grasp (``mode="single"``) or pair (``"dual"``) on ``part_name`` of the
    scene's target is reachable and succeeds in the judge. ``budget``: antipodal samples;
    ``max_ik``: IK attempts per arm; ``max_trials``: judge trials; ``cfg``: the judge's
    :class:`~grasp_nodes.physics.mujoco_trial.TrialConfig` (default: the judge as is).
    Candidates are tried in physics-aware order (:func:`load_ratio`, lowest first; the
    random permutation breaks ties). Returns a flat dict; on success ``grasp`` (single) or
    ``grasp_a`` / ``grasp_b`` (dual, left / right arm) hold the object-frame poses found."""
    from ..grasping.collision import gripper_gripper_collision
    from ..physics.mujoco_trial import judge_verdict, run_dual_trial, run_trial
    if mode not in ("single", "dual"):
        raise ValueError(f"mode must be 'single' or 'dual', got {mode!r}")
    g = _ctx()["gripper"]
    obj, T_bo = scene.objects[0], np.asarray(scene.poses[0], float)
    sim_seed = int(scene.seed) % 100000 if scene.seed is not None else 0
    seed = sim_seed if seed is None else seed
    t0 = time.perf_counter()
    P, W = part_candidates(obj, part_name, budget, seed)
    order = np.random.default_rng(seed).permutation(len(P))
    P, W = P[order], W[order]
    if len(P):
        order = np.argsort(load_ratio(obj, P, g, 1.0 if mode == "single" else 0.5, cfg), kind="stable")
        P, W = P[order], W[order]
    label = obj.part_label(part_name) if part_name else None
    out = {"success": False, "candidates": int(len(P)), "ik_ok": 0, "trials": 0, "reason": "no_candidates",
           "part_label": label}
    if len(P) == 0:
        return {**out, "wall_s": round(time.perf_counter() - t0, 2)}
    y_obj = T_bo[1, 3]
    if mode == "single":
        ik_tries = 0
        for T, w in zip(P, W):
            if ik_tries >= max_ik or out["trials"] >= max_trials:
                break
            Tb = T_bo @ T
            arms = ("left", "right") if Tb[1, 3] >= y_obj else ("right", "left")
            ik_tries += 1
            if not any(_reachable(a, Tb) for a in arms):
                continue
            out["ik_ok"] += 1
            out["trials"] += 1
            r = run_trial(obj, T, g, seed=sim_seed, cfg=cfg, width=float(w))
            out["reason"] = judge_verdict(r, label)
            if out["reason"] == "ok":
                out["success"] = True
                out["grasp"], out["width"] = np.asarray(T).tolist(), float(w)
                break
        else:
            pass
        if not out["ik_ok"]:
            out["reason"] = "ik"
        return {**out, "wall_s": round(time.perf_counter() - t0, 2)}
    # dual: left arm takes the candidates on the +y side of the object, right arm the others
    yb = np.array([(T_bo @ T)[1, 3] for T in P])
    sides = {"left": yb >= y_obj, "right": yb < y_obj}
    reach = {}
    for arm, on_side in sides.items():      # each side: the first DUAL_REACHABLE reachable ones
        reach[arm] = []
        for T, w in list(zip(P[on_side], W[on_side]))[:max_ik]:
            if len(reach[arm]) >= DUAL_REACHABLE:
                break
            if _reachable(arm, T_bo @ T):
                reach[arm].append((T, float(w)))
    out["ik_ok"] = len(reach["left"]) + len(reach["right"])
    if not reach["left"] or not reach["right"]:
        out["reason"] = "ik"
        return {**out, "wall_s": round(time.perf_counter() - t0, 2)}
    pairs = []
    for i, (A, _) in enumerate(reach["left"]):
        for j, (B, _) in enumerate(reach["right"]):
            pairs.append((float(np.linalg.norm(A[:3, 3] - B[:3, 3])), i, j))
    pairs.sort(reverse=True)
    for _, i, j in pairs:
        if out["trials"] >= max_trials:
            break
        (A, wa), (B, wb) = reach["left"][i], reach["right"][j]
        if gripper_gripper_collision(g, A, wa, g, B, wb, 0.0)[0]:
            continue
        out["trials"] += 1
        r = run_dual_trial(obj, A, B, g, seed=sim_seed, cfg=cfg, widths=(wa, wb))
        out["reason"] = judge_verdict(r, label)
        if out["reason"] == "ok":
            out["success"] = True
            out["grasp_a"], out["grasp_b"] = np.asarray(A).tolist(), np.asarray(B).tolist()
            out["widths"] = [wa, wb]
            break
    return {**out, "wall_s": round(time.perf_counter() - t0, 2)}


def oracle_search(scene, mode: str, part_name: str, cfg=None, ladder=SEARCH_LADDER) -> dict:
    """:func:`oracle_scene` with each step of ``ladder`` ((budget, max_ik, max_trials), ...)
    in turn until one succeeds: the result of the first step that succeeds (or of the last),
    with ``level`` (its index), ``trials`` and ``wall_s`` summed over the steps run."""
    trials, wall = 0, 0.0
    for level, (budget, max_ik, max_trials) in enumerate(ladder):
        r = oracle_scene(scene, mode, part_name, budget=budget, max_ik=max_ik, max_trials=max_trials, cfg=cfg)
        trials, wall = trials + r["trials"], wall + r["wall_s"]
        if r["success"]:
            break
    return {**r, "level": level, "trials": trials, "wall_s": round(wall, 2)}


def run(quick: bool = False, trials: int | None = None, log=print, categories=None,
        parts: dict | None = None, keep_found: bool = False) -> dict:
    """Oracle ceiling per paper task on ``trials`` paper scenes each (30; 1 with ``quick``).
    ``parts``: category -> part to use instead of the default part (e.g. a laptop's
    ``screen``); ``keep_found``: also return the grasps found, per task, under ``found``
    (the input of :func:`sensitivity`)."""
    n = trials or (1 if quick else 30)
    ladder = ((128, 24, 6),) if quick else SEARCH_LADDER
    out: dict = {"oracle_scenes_per_task": n}
    found: dict = {}
    means = {"single": [], "dual": []}
    for mode, c in paper_tasks(categories):
        part = (parts or {}).get(c) or default_part(c)
        ok = []
        for i in range(n):
            r = oracle_search(paper_scene(c, i), mode, part, ladder=ladder)
            ok.append(r["success"])
            found.setdefault(f"{mode}_{c}", []).append(
                {k: r[k] for k in ("grasp", "width", "grasp_a", "grasp_b", "widths") if k in r})
            if log:
                log(f"oracle {mode} {c} {i} ({part}): "
                    f"{ {k: v for k, v in r.items() if not k.startswith(('grasp', 'width'))} }")
        out[f"oracle_{mode}_{c}"] = round(float(np.mean(ok)), 3)
        means[mode].append(out[f"oracle_{mode}_{c}"])
    for mode in ("single", "dual"):
        if means[mode]:
            out[f"oracle_{mode}"] = round(float(np.mean(means[mode])), 3)
    if keep_found:
        out["found"] = found
    return out


def rerun_found(scene, mode: str, found: dict, cfg) -> bool:
    """Whether the grasp (pair) an :func:`oracle_scene` result holds (``grasp`` / ``width`` or
    ``grasp_a`` / ``grasp_b`` / ``widths``) succeeds on the scene's target in the judge with
    ``cfg``, at the scene's trial seed, held by its part (``part_label``); False when the
    result holds none."""
    from ..physics.mujoco_trial import judge_verdict, run_dual_trial, run_trial
    g = _ctx()["gripper"]
    obj = scene.objects[0]
    sim_seed = int(scene.seed) % 100000
    label = found.get("part_label")
    if mode == "single" and "grasp" in found:
        return judge_verdict(run_trial(obj, np.array(found["grasp"]), g, seed=sim_seed, cfg=cfg,
                                 width=found.get("width")), label) == "ok"
    if mode == "dual" and "grasp_a" in found:
        return judge_verdict(run_dual_trial(obj, np.array(found["grasp_a"]), np.array(found["grasp_b"]), g,
                                      seed=sim_seed, cfg=cfg, widths=found.get("widths")), label) == "ok"
    return False


def sensitivity(found: dict, configs: dict | None = None, log=print) -> dict:
    """Rerun the oracle's found grasps (``run(..., keep_found=True)["found"]``) under each
    world variation of :func:`grasp_nodes.physics.mujoco_trial.sensitivity_configs` (or
    ``configs``: name -> (TrialConfig, mass_scale)), same scenes and trial seeds. Returns
    ``{task: {variation: fraction of the task's scenes whose found grasp (pair) still
    succeeds}}``: a lower bound of the oracle ceiling under that variation (a fresh search
    may find other grasps that hold)."""
    from ..physics.mujoco_trial import sensitivity_configs
    configs = configs or sensitivity_configs()
    out: dict = {}
    for task, rows in found.items():
        mode, c = task.split("_", 1)
        res = {name: [] for name in configs}
        for i, f in enumerate(rows):
            scene = paper_scene(c, i)
            for name, (cfg, _) in configs.items():
                res[name].append(rerun_found(scene, mode, f, cfg))
        out[task] = {k: round(float(np.mean(v)), 3) if v else None for k, v in res.items()}
        if log:
            log(f"sensitivity {task}: {out[task]}")
    return out


if __name__ == "__main__":      # pragma: no cover
    # python -m grasp_nodes.bench.oracle [--quick] [--trials N] [--sensitivity] [--out F.json]
    import argparse
    import json
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--trials", type=int)
    ap.add_argument("--categories", nargs="*")
    ap.add_argument("--part", action="append", default=[], help="category=part override")
    ap.add_argument("--sensitivity", action="store_true")
    ap.add_argument("--out")
    a = ap.parse_args()
    res = run(quick=a.quick, trials=a.trials, categories=a.categories,
              parts=dict(p.split("=", 1) for p in a.part), keep_found=True)
    if a.sensitivity:
        res["sensitivity"] = sensitivity(res["found"])
    text = json.dumps(res, indent=1)
    if a.out:
        with open(a.out, "w") as fh:
            fh.write(text)
    print(json.dumps({k: v for k, v in res.items() if k != "found"}, indent=1))
