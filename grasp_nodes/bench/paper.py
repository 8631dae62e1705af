"""The UniDiffGrasp tables in simulation: GSR, CFR and part hit, ours against the baselines.

Each trial is a fresh rendered scene (``compose_scene``: the target at a random pose among 1-3
distractors, new object instances, D435-like depth noise) and the bench's instruction for the
category. The pipeline is the planner's, run in-process on the same core functions the nodes
call: parse -> ground -> generate (256 samples per arm, two retries with new seeds when
nothing survives) -> select -> IK (Baxter cell, pre-grasp then grasp, up to 16 candidates in
reachable-first order; dual-arm: the cooperative pair filter, and on an IK failure the failing
arm's grasp is dropped and the pair selected again). The chosen grasp(s) are then executed in
the MuJoCo judge: the single-arm lift-and-shake trial, or for dual-arm both grippers closing,
lifting and shaking the object together (``physics.mujoco_trial.DualTrialModel``).

Perception runs once per trial and every method gets the same scene, parse and grounding:

* ``ours``: part-guided diffusion on the grounded part (dual: the two grounded regions);
* ``ours_noscreen`` (single): the same candidates without the single-arm screen
  (``planning.single``: collision on the observed cloud, two-contact force closure);
* ``ours_gt``: the same with ground-truth grounding (object and part points from the renderer's
  labels, on the same noisy depth, with the grounding node's outlier removal), separating
  perception failures from grasp failures;
* ``unconstrained`` (single): unconstrained diffusion on the object cloud + the geometric part
  post-filter, same samples and steps;
* ``antipodal`` (single): an analytic antipodal sampler on the observed part cloud
  (``grasping.cloud_antipodal``; a GraspNet-like geometric baseline);
* ``fps_knn`` (dual): two regions by farthest-point sampling + k nearest neighbours on the
  object cloud, without semantic splitting, and simple selection (each arm's best reachable
  grasp; no pair collision or force-closure filter).

Per trial and method: ``success`` (GSR, part-constrained as in the paper: the object lifted and
held through the shake WITH every gripper's two fingers on the requested part; a trial where
nothing was planned counts as a failure), ``lifted`` (held, wherever the fingers are),
``cfr`` (FCL: the open gripper(s) at the executed pose free of the target mesh and the table;
dual: both, and the grippers apart), ``part_hit`` (closing on the mesh, both fingers of every
gripper on the requested part), and the stage that failed (parse, ground, generate, select, ik,
sim:<reason>, off_part: held but not by the part). CFR and part hit are rates over all trials (not planned = 0).
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass

import numpy as np

SINGLE = {
    "mug": "pick up the mug by its handle",
    "pan": "grab the pan by the handle",
    "kettle": "pick up the kettle by its handle",
    "knife": "pick up the knife by its handle",
    "spatula": "take the spatula by its handle",
    "hammer": "pick up the hammer by the handle",
    "bottle": "grasp the bottle by its cap",
}
DUAL = {
    "basin": "lift the basin with both hands by its rim",
    "keyboard": "hold the keyboard with both hands",
    "laptop": "lift the laptop with both hands",
    "pot": "lift the pot with both hands by its handles",
}
SINGLE_METHODS = ("ours", "ours_noscreen", "ours_gt", "unconstrained", "antipodal")
DUAL_METHODS = ("ours", "ours_gt", "fps_knn")
NUM_SAMPLES = 256
NUM_RETURNED = 32
MAX_IK_ATTEMPTS = 16
GENERATE_RETRIES = 2
SEED_BASE = 20261213


@dataclass
class Outcome:
    success: bool = False        # lifted and held in the MuJoCo trial WITH every gripper on the part
    lifted: bool = False         # lifted and held, wherever the fingers are
    cfr: bool = False
    part_hit: bool = False
    stage: str = "ok"            # where it failed ("ok" on success)
    plan_s: float = 0.0


# ------------------------------------------------------------------------- worker state
_CTX: dict = {}


def _init_worker(threads: int = 1) -> None:
    import torch

    from ..cellconfig import load_cell_config
    from ..diffusion.model import load_generator
    from ..grounding import Grounder
    from ..gripper import load_gripper
    from ..kinematics.cell import load_cell_model
    from ..parsing import make_parser
    from ..paths import project_root
    torch.set_num_threads(threads)
    cell = load_cell_config()
    model = load_generator(project_root() / "weights" / "diffusion" / "generator.pt")
    kin = load_cell_model()
    _CTX.update(cell=cell, parser=make_parser("embedded"), grounder=Grounder(table_height_hint=cell.table.height_m),
                model=model, gripper=load_gripper(model.cfg.gripper), kin=kin, kdata=kin.data())


# ------------------------------------------------------------------------- perception
def _ground_truth_clouds(frame, scene, regions):
    """Object and region points (base frame) from the renderer's labels on the noisy depth."""
    from ..grounding.model import part_space
    from ..grounding.regions import region_indices, remove_outliers
    from ..scenes.render import backproject
    from ..vocabulary import load_vocabulary
    vocab = load_vocabulary()
    obj = scene.objects[0]
    pts, idx = backproject(frame.depth, frame.camera, mask=frame.instance == 1, frame="base",
                           return_index=True)
    space = part_space(vocab)
    local = frame.part.ravel()[idx]
    glob = np.array([space.index(obj.part_names[p]) if p >= 0 else -1 for p in local], np.int64)
    cat = vocab.categories[obj.category]
    # the labels are exact but the depth is noisy: silhouette pixels land off the object. The
    # same statistical outlier removal as the grounding node (object, then each region)
    g = _CTX["grounder"]
    keep = remove_outliers(pts, g.outlier_k, g.outlier_std)
    pts, glob = pts[keep], glob[keep]
    out = []
    for r in regions:
        rp = pts[region_indices(pts, glob, space, cat, r)]
        out.append(rp[remove_outliers(rp, g.outlier_k, g.outlier_std)])
    return pts, out


def _perceive(text, scene, frame):
    """(parsed, regions, grounded (obj, [regions]) or None, gt (obj, [regions]) or None, stage)."""
    from ..grounding.regions import RegionRequest
    from ..status import GraspNodesError
    ctx = _CTX
    parsed = ctx["parser"].parse(text)
    if not parsed.ok:
        return parsed, None, None, None, "parse"
    regs = [RegionRequest(r.part or "", r.split or "") for r in parsed.regions] or [RegionRequest()]
    try:
        gt = _ground_truth_clouds(frame, scene, regs)
    except GraspNodesError:
        gt = None                                  # the part is not visible at all
    att = parsed.attributes
    g = ctx["grounder"].ground(frame.color, frame.depth, frame.camera, frame.T_base_camera, parsed.object,
                               att.get("colour") or "", att.get("position") or "", regs)
    grounded = (g.object_points, g.region_points) if g.ok else None
    return parsed, regs, grounded, gt, None if g.ok else "ground"


# ------------------------------------------------------------------------- generation
def _diffusion(obj_pts, part_pts, seed, mode="part_guided"):
    key = (id(obj_pts), id(part_pts), seed, mode)      # methods that differ only in selection
    if key not in _CTX.setdefault("memo", {}):          # share one generation per trial
        _CTX["memo"][key] = _diffusion_uncached(obj_pts, part_pts, seed, mode)
    return _CTX["memo"][key]


def _diffusion_uncached(obj_pts, part_pts, seed, mode):
    from ..diffusion.sampler import generate, ranked
    from ..status import GraspNodesError
    for attempt in range(1 + GENERATE_RETRIES):
        try:
            c = generate(_CTX["model"], obj_pts, part_pts, NUM_SAMPLES, seed=seed + attempt, mode=mode)
        except (ValueError, GraspNodesError):
            return None
        if len(c):       # what the generator node returns: ranked, the planner's num_returned
            o = ranked(c, NUM_RETURNED)
            return c.poses[o], c.widths[o], c.global_energy[o], c.part_energy[o]
    return None


def _antipodal(obj_pts, part_pts, seed, table_z):
    from ..grasping.cloud_antipodal import sample_cloud_antipodal
    try:
        a = sample_cloud_antipodal(obj_pts, part_pts, _CTX["gripper"], 32, seed=seed, table_z=table_z)
    except ValueError:
        return None
    if not len(a.poses):
        return None
    e = -np.asarray(a.scores, float)          # energies: lower is better
    return a.poses, a.widths, e, e


# ------------------------------------------------------------------------- IK and selection
def _ik(arm, T):
    from ..kinematics.ik import IKConfig, solve_grasp_ik
    kin, (data, gdata) = _CTX["kin"], _CTX["kdata"]
    pre, grasp = solve_grasp_ik(kin, data, gdata, kin.q_neutral, arm, T, IKConfig())
    return pre.success and grasp.success


def _first_reachable(arm, cands, tiers=None):
    from ..planning.pairs import reachable_order
    poses, widths = cands[0], cands[1]
    for i in reachable_order(poses, tiers)[:MAX_IK_ATTEMPTS]:
        if _ik(arm, poses[i]):
            return poses[i], widths[i]
    return None


def _plan_single(obj_pts, part_pts, gen, screen=None):
    """The planner's single-arm logic: arm on the part's side first, candidates by the
    single-arm screen's tiers (``screen`` = table z; None: no screen), IK fall-through."""
    from ..planning.single import screen_tiers
    y = float(np.mean(part_pts[:, 1])) if len(part_pts) else float(np.mean(obj_pts[:, 1]))
    stage = "generate"
    for arm in (("left", "right") if y >= 0 else ("right", "left")):
        cands = gen(arm)
        if cands is None:
            continue
        stage = "ik"
        tiers = None if screen is None else screen_tiers(cands[0], cands[1], obj_pts, _CTX["gripper"], screen)
        got = _first_reachable(arm, cands, tiers)
        if got is not None:
            return [got], None
    return None, stage


def _plan_dual(obj_pts, regions, gen_left, gen_right, cooperative=True):
    from ..planning.pairs import Candidates, PairConfig, select_pair
    from ..status import GraspNodesError
    cl, cr = gen_left(regions[0]), gen_right(regions[1])
    if cl is None or cr is None:
        return None, "generate"
    if not cooperative:       # simple selection: each arm's best reachable grasp on its own
        a, b = _first_reachable("left", cl), _first_reachable("right", cr)
        return ([a, b], None) if a is not None and b is not None else (None, "ik")
    L, R = [list(range(len(c[0]))) for c in (cl, cr)]
    for _ in range(MAX_IK_ATTEMPTS):
        try:
            sel = select_pair(Candidates(*(x[L] for x in cl)), Candidates(*(x[R] for x in cr)), obj_pts,
                              _CTX["gripper"], PairConfig(collision_margin_m=0.01))
        except GraspNodesError:
            return None, "select"
        i, j = L[sel.left], R[sel.right]
        ok_l, ok_r = _ik("left", cl[0][i]), _ik("right", cr[0][j])
        if ok_l and ok_r:
            return [(cl[0][i], cl[1][i]), (cr[0][j], cr[1][j])], None
        L = [k for k in L if not (k == i and not ok_l)]
        R = [k for k in R if not (k == j and not ok_r)]
        if not L or not R:
            break
    return None, "ik"


def _assign_arms(regions):
    """Region further to +y (the robot's left) goes to the left arm, as the planner does."""
    ys = [float(np.mean(r[:, 1])) if len(r) else 0.0 for r in regions]
    return (regions[0], regions[1]) if ys[0] >= ys[1] else (regions[1], regions[0])


def fps_knn_regions(points: np.ndarray, k: int = 64, seed: int = 0) -> list[np.ndarray]:
    """Two regions without semantics: farthest-point sampling of two centres (from a random
    start), then each centre's k nearest neighbours."""
    from scipy.spatial import cKDTree
    rng = np.random.default_rng(seed)
    a = points[rng.integers(len(points))]
    c0 = points[np.argmax(np.linalg.norm(points - a, axis=1))]
    c1 = points[np.argmax(np.linalg.norm(points - c0, axis=1))]
    tree = cKDTree(points)
    k = int(min(k, len(points)))
    return [points[np.atleast_1d(tree.query(c, k=k)[1])] for c in (c0, c1)]


# ------------------------------------------------------------------------- execution
def _execute(scene, grasps, part_name) -> tuple[bool, bool, str]:
    """(cfr, part_hit, sim reason) of the executed grasp(s) in the target's object frame."""
    from ..grasping.collision import check_collision_batch, gripper_gripper_collision, object_bvh
    from ..grasping.contacts import close_fingers_batch, part_hit
    from ..grasping.mesh import mesh_from_object
    from ..physics.mujoco_trial import run_dual_trial, run_trial
    g = _CTX["gripper"]
    obj = scene.objects[0]
    mesh = mesh_from_object(obj)
    Tinv = np.linalg.inv(scene.poses[0])
    P = np.stack([Tinv @ T for T, _ in grasps])
    col, _ = check_collision_batch(g, P, g.max_width, object_bvh(mesh), table_z=0.0, with_distance=False)
    cfr = not col.any()
    if len(P) == 2:
        cfr &= not gripper_gripper_collision(g, P[0], g.max_width, g, P[1], g.max_width, 0.0)[0]
    contacts = close_fingers_batch(mesh, g, P)
    if part_name:     # a part was asked for: every gripper's two fingers on it
        hit = part_name in obj.part_names and all(part_hit(c, obj.part_names.index(part_name)) for c in contacts)
    else:             # the whole object: both fingers of every gripper on it
        hit = all(c.both for c in contacts)
    seed = int(scene.seed) % 100000
    r = run_trial(obj, P[0], g, seed=seed) if len(P) == 1 else run_dual_trial(obj, P[0], P[1], g, seed=seed)
    return bool(cfr), bool(hit), r.reason


def _trial(task) -> dict:
    """One scene: perception once, then every method planned and executed."""
    from ..scenes import compose_scene, render_frame
    mode, category, index = task
    text = (SINGLE if mode == "single" else DUAL)[category]
    seed = SEED_BASE + 1000 * (list(SINGLE) + list(DUAL)).index(category) + index
    scene = compose_scene(seed, target=category, n_objects=(2, 4), cell=_CTX["cell"])
    frame = render_frame(scene, _CTX["cell"].camera, rng=np.random.default_rng(seed))
    t0 = time.perf_counter()
    _CTX["memo"] = {}
    parsed, regs, grounded, gt, fail = _perceive(text, scene, frame)
    perceive_s = time.perf_counter() - t0
    part_name = (parsed.parts[0] if parsed.ok and parsed.parts else None) or ""
    methods = SINGLE_METHODS if mode == "single" else DUAL_METHODS
    out = {"category": category, "seed": seed, "mode": mode, "parsed_object": parsed.object,
           "parsed_mode": parsed.mode if parsed.ok else None, "perceive_s": round(perceive_s, 3)}
    table_z = scene.table_height
    for m in methods:
        o = Outcome()
        clouds = gt if m == "ours_gt" else grounded
        t = time.perf_counter()
        if fail == "parse" or (m != "ours_gt" and fail == "ground"):
            o.stage = fail
        elif clouds is None:
            o.stage = "ground"                    # the ground-truth part is not visible
        else:
            obj_pts, regions = clouds
            if mode == "single":
                part = regions[0]
                if m == "antipodal":
                    gen = lambda arm: _antipodal(obj_pts, part, seed, table_z)          # noqa: E731
                elif m == "unconstrained":
                    gen = lambda arm: _diffusion(obj_pts, part, seed, "unconstrained")  # noqa: E731
                else:
                    gen = lambda arm: _diffusion(obj_pts, part, seed)                    # noqa: E731
                grasps, stage = _plan_single(obj_pts, part, gen, None if m == "ours_noscreen" else table_z)
            else:
                if m == "fps_knn":
                    regions = fps_knn_regions(obj_pts, seed=seed)
                left, right = _assign_arms(regions)
                gen = lambda r: _diffusion(obj_pts, r, seed)                             # noqa: E731
                grasps, stage = _plan_dual(obj_pts, [left, right], gen, gen, cooperative=m != "fps_knn")
            o.plan_s = time.perf_counter() - t
            if grasps is None:
                o.stage = stage
            else:
                o.cfr, o.part_hit, reason = _execute(scene, grasps, part_name)
                o.lifted = reason == "ok"
                o.success = o.lifted and o.part_hit
                o.stage = "ok" if o.success else ("off_part" if o.lifted else f"sim:{reason}")
        out[m] = o.__dict__
    return out


# ------------------------------------------------------------------------- the run
def tasks_for(quick: bool, trials: int | None = None):
    if quick:
        return [("single", "mug", 0), ("single", "knife", 0), ("dual", "basin", 0)]
    n = trials or 30
    return [("single", c, i) for c in SINGLE for i in range(n)] + [("dual", c, i) for c in DUAL for i in range(n)]


def run_trials(tasks, workers: int = 1, log=None) -> list[dict]:
    if workers <= 1:
        _init_worker(1)
        out = []
        for k, t in enumerate(tasks):
            out.append(_trial(t))
            if log:
                log(f"[{k + 1}/{len(tasks)}] {t}: " + " ".join(
                    f"{m}={out[-1][m]['stage']}" for m in (SINGLE_METHODS if t[0] == "single" else DUAL_METHODS)))
        return out
    import multiprocessing as mp
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers, initializer=_init_worker, initargs=(1,)) as pool:
        out = []
        for k, r in enumerate(pool.imap_unordered(_trial, tasks)):
            out.append(r)
            if log:
                log(f"[{k + 1}/{len(tasks)}] {r['mode']} {r['category']} seed {r['seed']}")
    return sorted(out, key=lambda r: (r["mode"] != "single", r["category"], r["seed"]))


def summarise(trials: list[dict]) -> dict:
    """Flat headline keys plus per-object tables and stage-failure counts."""
    out: dict = {}
    for mode, methods, cats in (("single", SINGLE_METHODS, SINGLE), ("dual", DUAL_METHODS, DUAL)):
        rows = [t for t in trials if t["mode"] == mode]
        if not rows:
            continue
        out[f"{mode}_trials"] = len(rows)
        per_obj: dict = {}
        for m in methods:
            for key in ("success", "lifted", "cfr", "part_hit"):
                name = "gsr" if key == "success" else key
                out[f"{mode}_{name}_{m}"] = round(float(np.mean([t[m][key] for t in rows])), 3)
            planned = [t[m] for t in rows if not t[m]["stage"] in ("parse", "ground", "generate", "select", "ik")]
            out[f"{mode}_cfr_executed_{m}"] = round(float(np.mean([p["cfr"] for p in planned])), 3) if planned else None
            stages: dict = {}
            for t in rows:
                stages[t[m]["stage"]] = stages.get(t[m]["stage"], 0) + 1
            out[f"{mode}_stages_{m}"] = dict(sorted(stages.items(), key=lambda kv: -kv[1]))
            out[f"{mode}_plan_median_s_{m}"] = round(float(np.median([t[m]["plan_s"] for t in rows])), 3)
            for c in cats:
                r = [t[m] for t in rows if t["category"] == c]
                if r:
                    per_obj.setdefault(c, {})[m] = {
                        "gsr": round(float(np.mean([x["success"] for x in r])), 3),
                        "lifted": round(float(np.mean([x["lifted"] for x in r])), 3),
                        "cfr": round(float(np.mean([x["cfr"] for x in r])), 3),
                        "part_hit": round(float(np.mean([x["part_hit"] for x in r])), 3), "n": len(r)}
        out[f"{mode}_per_object"] = per_obj
        out[f"{mode}_parse_correct"] = round(float(np.mean([t["parsed_object"] == t["category"] for t in rows])), 3)
    out["goal_single_gsr"], out["goal_dual_gsr"], out["goal_cfr"] = 0.90, 0.85, 0.97
    out["paper_real_robot_gsr_single"], out["paper_real_robot_gsr_dual"] = 0.876, 0.767
    return out


def plot(summary: dict, path_prefix) -> list[str]:
    """Grouped bar charts of GSR per object and method (single, dual); returns the files."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    for mode, methods in (("single", SINGLE_METHODS), ("dual", DUAL_METHODS)):
        per = summary.get(f"{mode}_per_object")
        if not per:
            continue
        cats = list(per)
        fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
        for ax, key in zip(axes, ("gsr", "cfr")):
            w = 0.8 / len(methods)
            for k, m in enumerate(methods):
                vals = [per[c][m][key] for c in cats] + [summary[f"{mode}_{key}_{m}"]]
                ax.bar(np.arange(len(cats) + 1) + (k - (len(methods) - 1) / 2) * w, vals, w, label=m)
            ax.set_xticks(range(len(cats) + 1), cats + ["mean"], rotation=30)
            ax.set_ylim(0, 1.05)
            ax.set_title(f"{mode}-arm {key.upper()} ({per[cats[0]][methods[0]]['n']} trials per object)")
            ax.axhline({"gsr": summary[f"goal_{mode}_gsr"], "cfr": summary["goal_cfr"]}[key], color="k",
                       lw=0.8, ls="--")
        axes[0].legend(fontsize=7, loc="upper right")
        fig.tight_layout()
        f = f"{path_prefix}_{mode}.png"
        fig.savefig(f, dpi=110)
        plt.close(fig)
        files.append(str(f))
    return files


def run(quick: bool = False, workers: int | None = None, trials: int | None = None) -> dict:
    from ..paths import project_root, results_dir
    workers = workers or (1 if quick else max(1, min(2, os.cpu_count() or 1)))
    tasks = tasks_for(quick, trials)
    t0 = time.perf_counter()
    rows = run_trials(tasks, workers, log=lambda s: print(s, flush=True))
    out = {"trials_total": len(rows), "workers": workers, "num_samples": NUM_SAMPLES, "seed_base": SEED_BASE,
           **summarise(rows), "trials_wall_s": round(time.perf_counter() - t0, 1)}
    res = results_dir()
    res.mkdir(parents=True, exist_ok=True)
    with open(res / f"paper_trials{'_quick' if quick else ''}.json", "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=0)
    if not quick:
        figs = project_root() / "docs" / "figures"
        figs.mkdir(parents=True, exist_ok=True)
        out["plots"] = [os.path.relpath(f, project_root()) for f in plot(out, figs / "paper")]
    return out
