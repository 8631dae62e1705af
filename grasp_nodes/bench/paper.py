"""The UniDiffGrasp tables in simulation: GSR, CFR and part hit, ours against the baselines.

Each trial is a fresh rendered scene (``compose_scene``: the target at a random pose among 1-3
distractors, new object instances, D435-like depth noise) and the bench's instruction for the
category. Every method is planned by the shipped planner,
``grasp_nodes.planning.pipeline.Planner`` with the configuration config/cell.yaml gives the
grasp_planner node (256 samples per arm, new-seed retries, screen, reachable-first IK
fall-through, dual-arm pair selection with re-selection after an IK failure, the right arm's IK
seeded with the left arm's), on the in-process stages of ``grasp_nodes.planning.local`` (the
nodes' core calls) and the trial's seed. A method changes only a stage (below), never a
planning decision. The chosen grasp(s) are then executed in
the MuJoCo judge: the single-arm lift-and-shake trial, or for dual-arm both grippers closing,
lifting and shaking the object together (``physics.mujoco_trial.DualTrialModel``).

Parse and grounding run once per trial and every method gets the same scene, parse and grounding:

* ``ours``: part-guided diffusion on the grounded part (dual: the two grounded regions);
* ``ours_latereach``: the reach bound applied after the generator's cut to its best
  ``num_returned`` candidates, not before it (``reach_before_cut`` off: sessions 1-19's planner);
* ``ours_norings``: the revolved-body completion only where the whole fit passes, not on a
  body's ring slices when a lid, floor or top seen from above fails it (``complete_rings`` off);
* ``ours_noend`` (single): without the second generation on a straight part's end nearest the
  weight (``weight_end`` off: the planner of sessions 1-18);
* ``ours_slide`` (single, ``bench ablations``): with the copies slid along a straight handle
  towards the weight (``slide_to_weight`` on; off in the shipped planner: docs/kinematics_and_planning.md).
* ``ours_nosink`` (single): the same candidates, not sunk along their approach towards the
  middle of the part between the pads (``sink`` off, ``grasping.cloud.sink_on_cloud``);
* ``ours_nocomplete``: the same candidates, the checks on the cloud as seen (``complete_body``
  off: no revolved-body completion, ``grasping.completion``);
* ``ours_roll`` (single): the candidates and their roll variants about the bar they hold
  (``roll_variants`` on, ``grasping.refine``), so the weight order can pick the closing direction;
* ``ours_session14``: session 14's pipeline, the shipped planner on a grounding without the
  second fallback (a requested part missing from the target's cluster looked for on resting
  pieces cut off beside it: ``SegmentConfig.split_gap_m`` 0, ``grounding.segment.near_fragments``);
* ``ours_session13`` (single, ablation): session 13's planner, without the slid copies of candidates off the
  part (``slide_off_part`` off); ``ours_face`` (ablation): with the preference for pinches square
  to a flat bar's seen face (``face_align_cos`` 0.9; off in the shipped planner);
* ``ours_norollgate`` (single): without the roll gate (``roll_gate_ratio`` 0: no roll variants
  even when no candidate is predicted to carry the weight; sessions 9-12's planner);
* ``ours_noscreen`` (single): the same candidates without the single-arm screen
  (``planning.single``: collision on the observed cloud, two-contact force closure);
* ``ours_noweight``: the same candidates without the weight prior (``weight_check`` off:
  single arm, no load-aware order after the screen's tiers; dual arm, no weight check of pairs);
* ``ours_tight``: the same candidates, every jaw pre-shaped to the tight opening (``open_wide``
  off: no full-stroke opening where it would be collision-free);
* ``ours_noreach``: the same candidates without the reach bound (``reach_filter`` off: the
  candidates no IK can reach are not dropped before IK and pair selection);
* ``ours_nocentre`` (single): the same candidates, not centred on the observed points between
  the pads (``centre`` off, ``grasping.cloud.centre_on_cloud``);
* ``ours_centreall`` (single): centred on every observed point between the pads, not on the
  requested part's (``centre_part`` off, as in sessions 3-10);
* ``ours_nocentredual`` (dual): the dual-arm candidates not centred (``centre_dual`` off; in the
  run of f600fe4 this was ``ours``, and the shipped dual planner ``ours_centredual``);
* ``ours_centredualall`` (dual): every dual-arm candidate centred, those closing along the
  camera's line of sight too (``centre_dual_view_gate_deg`` 0: sessions 10-11's dual planner);
* ``ours_nopairretry`` (dual): no new generation when the first pair selection finds no
  cooperative pair (``pair_retries`` off);
* ``ours_gt``: the same with ground-truth grounding (object and part points from the renderer's
  labels, on the same noisy depth, with the grounding node's outlier removal), separating
  perception failures from grasp failures;
* ``unconstrained`` (single): unconstrained diffusion on the object cloud + the geometric part
  post-filter, same samples and steps;
* ``antipodal`` (single): an analytic antipodal sampler on the observed part cloud
  (``grasping.cloud_antipodal``; a GraspNet-like geometric baseline);
* ``cgn``, ``gpg`` (single, where ``make baselines`` installed them; ``baselines_run`` says
  which ran): Contact-GraspNet (``cgn-pytorch``) and GPG (``grasp-pose-generator``) on the
  object cloud + the part post-filter (``grasp_nodes.baselines``, docs/baselines.md), the
  paper's "segmentation + GraspNet" rows, through the same planner;
* ``fps_knn`` (dual): two regions by farthest-point sampling + k nearest neighbours on the
  object cloud, without semantic splitting, and simple selection (a select stage that takes
  each arm's first candidate in reachable-first order; no pair collision or force-closure
  filter; the planner's IK re-selection then walks down each arm's list).

Per trial and method: ``success`` (GSR, part-constrained as in the paper: the object lifted and
held through the shake AND held by the requested part: the judge's part rule,
``physics.mujoco_trial.held_by_part``, the part carrying at least half of each finger's squeeze
in the physics; a trial where nothing was planned counts as a failure), ``lifted`` (held,
wherever the fingers are), ``cfr`` (FCL: the open gripper(s) at the executed pose free of the
target mesh and the table; dual: both, and the grippers apart), ``part_force`` (that part
rule), ``part_hit`` (the rule of sessions 1-20, a diagnostic now: closing rays from the open jaw
on the mesh, both fingers of every gripper on the requested part), and the stage that failed
(parse, ground, generate, select, ik, sim:<reason>, off_part: held but not by the part). CFR and
the part rates are over all trials (not planned = 0).
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass

import numpy as np

from .tasks import DUAL, SEED_BASE, SINGLE, paper_scene, scene_seed

SINGLE_METHODS = ("ours", "ours_latereach", "ours_norings", "ours_noend", "ours_gt", "unconstrained", "antipodal")
DUAL_METHODS = ("ours", "ours_latereach", "ours_norings", "ours_nocentredual", "ours_gt", "fps_knn")
#: The earlier levers' ablations (sessions 4-7), run by `grasp-nodes bench ablations` on the
#: same scenes and trial code (docs/paper_benchmark.md keeps their last `bench paper` figures).
SINGLE_ABLATIONS = ("ours_noscreen", "ours_noweight", "ours_lpweight", "ours_footcom", "ours_fcfirst",
                    "ours_tight", "ours_noreach", "ours_nocentre", "ours_nocomplete", "ours_roll",
                    "ours_norollgate", "ours_face", "ours_session13", "ours_slide", "ours_session14",
                    "ours_nosink")
DUAL_ABLATIONS = ("ours_noweight", "ours_tight", "ours_noreach", "ours_nopairretry", "ours_nocomplete",
                  "ours_session14", "ours_centredualall")
#: External baselines (grasp_nodes.baselines), run where `make baselines` installed them.
BASELINES = ("cgn", "gpg")


def _baseline(name: str):
    """The module of external baseline ``name`` (grasp_nodes.baselines.cgn / .gpg)."""
    from ..baselines import cgn, gpg
    return {"cgn": cgn, "gpg": gpg}[name]


def baselines_available() -> tuple[str, ...]:
    """The external baselines whose packages import here (docs/baselines.md)."""
    return tuple(m for m in BASELINES if _baseline(m).available())


def methods_for(mode: str) -> tuple[str, ...]:
    """The methods a trial of ``mode`` runs: the benchmark's own, and for single arm the
    external baselines that are installed."""
    return SINGLE_METHODS + baselines_available() if mode == "single" else DUAL_METHODS


#: What decides "by the part" in ``success`` (docs/judge.md, "The part rule"); recorded in
#: every result file (sessions 1-20 judged by the ray grid, ``part_hit``).
PART_RULE = "squeeze_force_share_0.5"


def judge_approach_m() -> float:
    """How far back along its approach every hand of the judge starts (docs/judge.md, "The
    approach"; 0 = placed at the grasp, sessions 1-21); recorded beside the part rule."""
    from ..physics.mujoco_trial import TrialConfig
    return float(TrialConfig().approach_distance)


@dataclass
class Outcome:
    success: bool = False        # lifted and held in the MuJoCo trial AND held by the part (part_force)
    lifted: bool = False         # lifted and held, wherever the fingers are
    cfr: bool = False
    # the judge's part rule: the requested part carried at least half of every finger's
    # normal force at the end of the squeeze (physics.mujoco_trial.held_by_part)
    part_force: bool = False
    # diagnostics, not the success rule: part_hit, the rule of sessions 1-20 (a 4 x 4 ray grid
    # per pad from the open jaw on the mesh, both fingers of every gripper on the part);
    # part_contact, every finger touches the part at all in the physics (finger_parts)
    part_hit: bool = False
    part_contact: bool = False
    stage: str = "ok"            # where it failed ("ok" on success)
    plan_s: float = 0.0


# ------------------------------------------------------------------------- worker state
_CTX: dict = {}


def _init_worker(threads: int = 1) -> None:
    import torch

    from ..cellconfig import load_cell_config
    from ..planning.local import LocalStages
    from ..planning.pipeline import Planner, PlannerConfig
    torch.set_num_threads(threads)
    cell = load_cell_config()
    stages = LocalStages.from_cell()
    _CTX.update(cell=cell, stages=stages, grounder=stages.grounder, gripper=stages.gripper,
                planner=Planner(PlannerConfig.from_cell(), stages, stages.gripper))


# ------------------------------------------------------------------------- perception
def _ground_truth_clouds(frame, scene, regions):
    """Object and region points (base frame) from the renderer's labels on the noisy depth."""
    from ..grounding.model import part_space
    from ..grounding.regions import complete_for_requests, region_indices, remove_outliers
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
    pts, glob, _ = complete_for_requests(pts, glob, space, cat, regions)   # as the grounder does
    out = []
    for r in regions:
        rp = pts[region_indices(pts, glob, space, cat, r)]
        out.append(rp[remove_outliers(rp, g.outlier_k, g.outlier_std)])
    return pts, out


# ------------------------------------------------------------------------- the methods as stages
class _MethodStages:
    """The shipped in-process stages (``planning.local.LocalStages``) with what a method
    changes: its grounding (ground truth, FPS+KNN regions), its generator (unconstrained
    diffusion, the antipodal sampler) or its pair choice (FPS+KNN: no cooperative filter).
    Parse, grounding and each generation are computed once per trial and shared by the methods
    that do not change them (they are deterministic for a seed)."""
    parallel_generation = False

    def __init__(self, base, memo: dict, ground=None, generate=None, select=None, mode=None):
        self.base, self.memo = base, memo
        self._ground, self._generate, self._select, self.mode = ground, generate, select, mode

    def _cached(self, key, fn):
        from ..status import GraspNodesError
        if key not in self.memo:
            try:
                self.memo[key] = (fn(), None)
            except GraspNodesError as e:
                self.memo[key] = (None, e)
        value, err = self.memo[key]
        if err is not None:
            raise err
        return value

    def parse(self, text, deadline):
        return self._cached(("parse", text), lambda: self.base.parse(text, deadline))

    def ground(self, parsed, regions, deadline):
        base = lambda: self._cached(("ground", "node", tuple(regions)),                   # noqa: E731
                                    lambda: self.base.ground(parsed, regions, deadline))
        if self._ground is None:
            return base()
        return self._cached(("ground", self._ground.__name__, tuple(regions)),
                            lambda: self._ground(parsed, regions, base))

    def generate(self, arm, grounded, region, seed, num_samples, num_returned, deadline, reach_offset_m=None):
        # the generator does not depend on the arm: one generation per cloud and seed, every
        # survivor kept when the arm's reach bound cuts (as the generator node cuts)
        from ..grasping.cloud import content_key
        from ..planning.local import cut_within_reach
        n = 0 if reach_offset_m is not None else num_returned
        key = ("generate", self._generate.__name__ if self._generate else self.mode, content_key(grounded.object_points),
               content_key(grounded.region_points[region]), seed, num_samples, n)
        if self._generate:
            # every candidate asked for: a method's own generator makes as many as the
            # diffusion samples
            c = self._cached(key, lambda: self._generate(grounded, region, seed, n or num_samples))
        else:
            c = self._cached(key, lambda: self.base.generate(arm, grounded, region, seed, num_samples, n,
                                                             deadline, mode=self.mode))
        if reach_offset_m is None:
            return c
        return cut_within_reach(c, self.base.gripper.name, num_returned, arm, reach_offset_m)

    def select(self, left, right, grounded, ask, deadline):
        if self._select:
            return self._select(left, right)
        return self.base.select(left, right, grounded, ask, deadline)

    def solve_ik(self, targets, pregrasp_offset_m, deadline):
        return self.base.solve_ik(targets, pregrasp_offset_m, deadline)


def _gt_ground(scene, frame):
    """Grounding from the renderer's labels (``ours_gt``)."""
    from ..planning.pipeline import Grounded
    from ..status import GraspNodesError, Status

    def ground_truth(parsed, regions, base):
        from ..grounding.regions import RegionRequest
        regs = [RegionRequest(r.part or "", r.split or "") for r in regions]
        obj, parts = _ground_truth_clouds(frame, scene, regs)
        if any(len(p) == 0 for p in parts):
            raise GraspNodesError(Status.NO_PART, "the ground-truth part is not visible")
        return Grounded(obj.astype(np.float32), tuple(p.astype(np.float32) for p in parts), scene.objects[0].category,
                        viewpoint=np.asarray(frame.T_base_camera, float)[:3, 3].copy())
    return ground_truth


def _fps_knn_ground(seed):
    """The grounded object with two regions by FPS + KNN, no semantics (``fps_knn``)."""
    from ..planning.pipeline import Grounded

    def fps_knn(parsed, regions, base):
        g = base()
        return Grounded(g.object_points, tuple(fps_knn_regions(g.object_points, seed=seed)), g.category, g.stamp_ns,
                        viewpoint=g.viewpoint)
    return fps_knn


def _no_cut_ground(parsed, regions, base):
    """The shipped grounding without the pieces cut off beside the target (``ours_session14``)."""
    import copy
    from dataclasses import replace
    st = copy.copy(_CTX["stages"])
    st.grounder = copy.copy(st.grounder)
    st.grounder.seg_cfg = replace(st.grounder.seg_cfg, split_gap_m=0.0)
    return st.ground(parsed, regions, None)


def _simple_select(left, right):
    """FPS+KNN's simple selection: each arm's best (reachable-first) candidate, no pair filter."""
    from ..planning.pipeline import PairChoice
    return [PairChoice(0, 0)]


def _antipodal_generator(table_z):
    from ..planning.pipeline import ArmCandidates
    from ..status import GraspNodesError, Status

    def antipodal(grounded, region, seed, num_returned):
        from ..grasping.cloud_antipodal import sample_cloud_antipodal
        try:
            a = sample_cloud_antipodal(grounded.object_points, grounded.region_points[region], _CTX["gripper"],
                                       num_returned, seed=seed, table_z=table_z)
        except ValueError as e:
            raise GraspNodesError(Status.NO_PART, str(e)) from None
        if not len(a.poses):
            raise GraspNodesError(Status.NO_GRASP, "no antipodal grasp on the part cloud")
        s = np.asarray(a.scores, float)
        return ArmCandidates(np.asarray(a.poses), np.asarray(a.widths), -s, -s, s)
    return antipodal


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
def _execute(scene, grasps, part_name) -> tuple[bool, bool, str, bool, bool]:
    """(cfr, part_hit, sim reason, part_contact, part_force) of the executed grasp(s) in the
    target's object frame: each jaw pre-shaped to the plan's grasp width (the opening the plan
    commands before closing), checked for collision at that opening and run in the judge with
    it. ``part_force``: the judge's part rule (the part, the whole object when none is named,
    carried at least half of every finger's squeeze); ``part_contact``: every finger touched
    the part in the physics at the end of the squeeze."""
    from ..grasping.collision import check_collision_batch, gripper_gripper_collision, object_bvh
    from ..grasping.contacts import close_fingers_batch, part_hit
    from ..grasping.mesh import mesh_from_object
    from ..physics.mujoco_trial import held_by_part
    g = _CTX["gripper"]
    obj, P, W = _in_object_frame(scene, grasps)
    mesh = mesh_from_object(obj)
    col, _ = check_collision_batch(g, P, W, object_bvh(mesh), table_z=0.0, with_distance=False)
    cfr = not col.any()
    if len(P) == 2:
        cfr &= not gripper_gripper_collision(g, P[0], W[0], g, P[1], W[1], 0.0)[0]
    contacts = close_fingers_batch(mesh, g, P)
    if part_name:     # a part was asked for: every gripper's two fingers on it
        hit = part_name in obj.part_names and all(part_hit(c, obj.part_names.index(part_name)) for c in contacts)
    else:             # the whole object: both fingers of every gripper on it
        hit = all(c.both for c in contacts)
    r = _sim_result(scene, P, W)
    hands = [r.finger_parts] if len(P) == 1 else list(r.finger_parts)
    want = _part_index(obj, part_name)
    touch = all(len(f) > 0 and (want is None or want in f) for h in hands for f in h) if hands else False
    return bool(cfr), bool(hit), r.reason, bool(touch), bool(held_by_part(r, want))


def _part_index(obj, part_name: str) -> int | None:
    """The label the part rule asks of ``obj`` for the parsed part name: None for the whole
    object (no part named); for a part the object lacks, a label none of its pieces carries, so
    that no grasp holds by it (a wrong parse is not judged against the whole object)."""
    if not part_name:
        return None
    return obj.part_names.index(part_name) if part_name in obj.part_names else len(obj.part_names)


def _in_object_frame(scene, grasps):
    """(target object, object-frame poses (N,4,4), openings clipped to the stroke) of base-frame
    (pose, width) grasps."""
    g = _CTX["gripper"]
    Tinv = np.linalg.inv(scene.poses[0])
    P = np.stack([Tinv @ T for T, _ in grasps])
    return scene.objects[0], P, np.clip([w for _, w in grasps], g.min_width, g.max_width)


def _sim_result(scene, P, W, cfg=None):
    """The judge's TrialResult / DualTrialResult of object-frame grasp(s) P with openings W, at
    the scene's trial seed."""
    from ..physics.mujoco_trial import run_dual_trial, run_trial
    g = _CTX["gripper"]
    obj, seed = scene.objects[0], int(scene.seed) % 100000
    return (run_trial(obj, P[0], g, seed=seed, width=W[0], cfg=cfg) if len(P) == 1
            else run_dual_trial(obj, P[0], P[1], g, seed=seed, widths=W, cfg=cfg))


def _sim_judged(scene, P, W, part_name: str, cfg=None) -> str:
    """The judge's verdict on :func:`_sim_result`: its reason, ``off_part`` when it held but not
    by ``part_name`` (the part rule; '' = the whole object)."""
    from ..physics.mujoco_trial import judge_verdict
    return judge_verdict(_sim_result(scene, P, W, cfg), _part_index(scene.objects[0], part_name))


def world_variations() -> dict:
    """The sensitivity table's worlds that differ from the nominal one (``grip_high`` and
    ``mu_1.0`` are the nominal gripper's values and are left out), keyed for flat result
    names: ``grip_low``, ``mu_0.6``, ``mass_minus30pct``, ``mass_plus30pct``."""
    from ..physics.mujoco_trial import sensitivity_configs
    g = _CTX["gripper"]
    out = {}
    for name, (cfg, _) in sensitivity_configs().items():
        eff = (cfg.grip_force or g.grip_force, cfg.friction or g.friction, cfg.mass_scale)
        if eff != (g.grip_force, g.friction, 1.0):
            out[name.replace("%", "pct").replace("+", "plus").replace("-", "minus")] = cfg
    return out


#: The shipped planner's config changes that make each ablation method (the rest of a
#: method's difference, its stages, is in :func:`_method_planner`).
ABLATION_CONFIG: dict[str, dict] = {
    "ours_noscreen": dict(screen_single=False),
    "ours_tight": dict(open_wide=False),          # always the pre-shape, not the commanded opening
    "ours_noreach": dict(reach_filter=False),     # every candidate goes to IK
    "ours_norings": dict(complete_rings=False),   # the revolved-body completion only where the whole fit
                                                  # passes (sessions 8-19: never on pots, pans, kettles)
    "ours_latereach": dict(reach_before_cut=False),  # the reach bound after the generator's cut to
                                                  # num_returned, not before it (sessions 1-19)
    "ours_nocentre": dict(centre=False),          # single: not centred on the cloud between the pads
    "ours_centreall": dict(centre_part=False),    # single: centred on every point between the pads (sessions 3-10)
    "ours_nocentredual": dict(centre_dual=False),  # dual: the candidates not centred
    "ours_centredualall": dict(centre_dual_view_gate_deg=0.0),  # dual: every candidate centred, those
                                                  # closing along the line of sight too (sessions 10-11)
    "ours_nopairretry": dict(pair_retries=False),  # dual: no new generation when no pair is found
    "ours_noweight": dict(weight_check=False),    # no weight-aware order (single) / check (dual)
    "ours_lpweight": dict(weight_model="lp"),     # single: the order by the patches' load factor (LP)
    "ours_footcom": dict(part_com=False),         # single: the weight at the footprint centroid
    "ours_roll": dict(roll_variants=True),        # single: the candidates' roll variants added
    "ours_noroll": dict(roll_variants=False),
    "ours_norollgate": dict(roll_gate_ratio=0.0),  # single: no roll variants even when no candidate is
                                                  # predicted to carry the weight (sessions 9-12)
    "ours_complete": dict(complete_body=True),    # single: checks on the revolved-body completion
    "ours_nocomplete": dict(complete_body=False),  # single: on the cloud as seen
    "ours_rollcomplete": dict(roll_variants=True, complete_body=True),
    "ours_face": dict(face_align_cos=0.9),       # single: pinches square to a flat bar's face first
    "ours_session13": dict(slide_off_part=False),  # single: session 13's planner (no slid copies)
    "ours_nosink": dict(sink=False),              # single: not sunk along the approach
    "ours_slide": dict(slide_to_weight=True),     # single: with the copies slid towards the weight (session 18)
    "ours_noend": dict(weight_end=False),         # single: no second generation on a straight part's
                                                  # end nearest the weight (sessions 1-18)
    "ours_endcurved": dict(weight_end_curved=True),  # single: the second generation on a loop's end too
    "ours_loops": dict(complete_loops=True),      # checks on the loop handles' completed tube (session 19)
    "ours_fcfirst": dict(fc_first=True),          # single: force-closed-on-the-cloud first (sessions 2-6)
}


#: The methods that replace a stage of the shipped planner: the _MethodStages keywords each
#: one builds for a trial (scene, frame, seed).
STAGE_KW = {
    "ours_gt": lambda scene, frame, seed: dict(ground=_gt_ground(scene, frame)),
    "unconstrained": lambda scene, frame, seed: dict(mode="unconstrained"),
    "antipodal": lambda scene, frame, seed: dict(generate=_antipodal_generator(scene.table_height)),
    "fps_knn": lambda scene, frame, seed: dict(ground=_fps_knn_ground(seed), select=_simple_select),
    "ours_session14": lambda scene, frame, seed: dict(ground=_no_cut_ground),
}
STAGE_METHODS = tuple(STAGE_KW)


def _method_planner(m: str, base, memo: dict, scene, frame, seed: int):
    """The shipped planner (its config from cell.yaml, the trial's seed) on method ``m``'s stages."""
    if m not in ABLATION_CONFIG and m not in STAGE_METHODS and m not in BASELINES and m != "ours":
        raise ValueError(f"unknown method {m!r}: not 'ours', an ablation (ABLATION_CONFIG), a stage "
                         f"method {STAGE_METHODS} or a baseline {tuple(BASELINES)}")
    planner = _CTX["planner"].with_config(seed=seed, **ABLATION_CONFIG.get(m, {}))
    if m in BASELINES and not _baseline(m).available():
        raise RuntimeError(f"baseline {m!r} is not installed: run `make baselines` (docs/baselines.md)")
    kw = dict(generate=_baseline(m).generator(_CTX["gripper"], scene.table_height)) if m in BASELINES else \
        STAGE_KW[m](scene, frame, seed) if m in STAGE_KW else {}
    from ..planning.pipeline import Planner
    return Planner(planner.cfg, _MethodStages(base, memo, **kw), planner.gripper)


def run_method(m: str, base, memo: dict, scene, frame, seed: int, text: str):
    """(PlanResult, Outcome): method ``m`` planned on the trial's frame by the shipped planner
    and, where it planned, executed in the judge (the part of the success rule: the parsed one)."""
    o = Outcome()
    res = _method_planner(m, base, memo, scene, frame, seed).plan(text, timeout_s=600.0)
    o.plan_s = sum(t for s, t in res.timings if s not in ("parse", "ground"))
    if not res.ok:
        o.stage = res.failed_stage
        return res, o
    part_name = (res.parsed.parts[0] if res.parsed.parts else None) or ""
    o.cfr, o.part_hit, reason, o.part_contact, o.part_force = _execute(scene, [(g.pose, g.width) for g in res.grasps],
                                                                       part_name)
    o.lifted = reason == "ok"
    o.success = o.lifted and o.part_force
    o.stage = "ok" if o.success else ("off_part" if o.lifted else f"sim:{reason}")
    return res, o


def _trial(task) -> dict:
    """One scene: every method planned by the shipped Planner, then executed in the judge."""
    from ..planning.local import Frame
    from ..scenes import render_frame
    # (mode, category, index) runs every method and the oracle; a 5-tuple names the methods
    # and whether the oracle runs (an ablation benchmark: bench/reach.py)
    mode, category, index = task[:3]
    text = (SINGLE if mode == "single" else DUAL)[category]
    seed = scene_seed(category, index)
    scene = paper_scene(category, index, _CTX["cell"])
    frame = render_frame(scene, _CTX["cell"].camera, rng=np.random.default_rng(seed))
    base = _CTX["stages"]
    base.frame = Frame(frame.color, frame.depth, _CTX["cell"].camera, frame.T_base_camera)
    memo: dict = {}
    methods = task[3] if len(task) > 3 else methods_for(mode)
    out = {"category": category, "seed": seed, "mode": mode}
    for m in methods:
        res, o = run_method(m, base, memo, scene, frame, seed, text)
        if m == methods[0]:
            p = res.parsed
            out.update(parsed_object=p.object if p else "", parsed_mode=p.mode if p else None,
                       perceive_s=round(sum(t for s, t in res.timings if s in ("parse", "ground")), 3))
        out[m] = o.__dict__
        if m == "ours":      # the same plan in the sensitivity table's worlds
            if res.ok:
                _, P, W = _in_object_frame(scene, [(g.pose, g.width) for g in res.grasps])
                part_name = (res.parsed.parts[0] if res.parsed.parts else None) or ""
            out["ours_worlds"] = {k: bool(res.ok and _sim_judged(scene, P, W, part_name, cfg) == "ok")
                                  for k, cfg in world_variations().items()}
    if len(task) <= 3 or task[4]:
        out["oracle"] = _oracle(scene, mode, category, text)
    return out


def _oracle(scene, mode: str, category: str, text: str) -> dict:
    """The oracle on this trial's scene (``bench.oracle``: ground-truth mesh and part labels,
    exhaustive sampling, IK, the same judge), on the part the bench's instruction asks for (the
    part of the success rule; the category's default part when the instruction names none)."""
    from .oracle import default_part, oracle_search, rerun_found
    parsed = _CTX["stages"].parser.parse(text)
    part = (parsed.parts[0] if parsed.ok and parsed.parts else None) or default_part(category)
    r = oracle_search(scene, mode, part)
    # the found grasp (pair) in the sensitivity table's worlds: a lower bound of the ceiling there
    worlds = {k: bool(r["success"]) and rerun_found(scene, mode, r, cfg) for k, cfg in world_variations().items()}
    return {"success": bool(r["success"]), "part": part, "reason": r["reason"], "wall_s": r["wall_s"],
            "level": r["level"], "trials": int(r["trials"]), "worlds": worlds, "part_rule": PART_RULE,
            "approach_m": judge_approach_m()}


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
                log(f"[{k + 1}/{len(tasks)}] {t[:3]}: " + " ".join(
                    f"{m}={out[-1][m]['stage']}" for m in (t[3] if len(t) > 3 else methods_for(t[0]))))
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


def summarise(trials: list[dict], single_methods=None, dual_methods=None) -> dict:
    """Flat headline keys plus per-object tables and stage-failure counts (of the methods named,
    default the benchmark's own)."""
    out: dict = {}
    for mode, methods, cats in (("single", single_methods or SINGLE_METHODS + BASELINES, SINGLE),
                                ("dual", dual_methods or DUAL_METHODS, DUAL)):
        rows = [t for t in trials if t["mode"] == mode]
        if not rows:
            continue
        methods = [m for m in methods if all(m in t for t in rows)]     # e.g. a baseline not installed
        out[f"{mode}_trials"] = len(rows)
        per_obj: dict = {}
        for m in methods:
            for key in ("success", "lifted", "cfr", "part_force", "part_hit", "part_contact"):
                name = "gsr" if key == "success" else key
                out[f"{mode}_{name}_{m}"] = round(float(np.mean([t[m][key] for t in rows])), 3)
            # the success rule of sessions 1-20 (the ray grid) on the same trials
            out[f"{mode}_gsr_by_part_rays_{m}"] = round(float(np.mean(
                [t[m]["lifted"] and t[m]["part_hit"] for t in rows])), 3)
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
                        "part_force": round(float(np.mean([x["part_force"] for x in r])), 3),
                        "part_hit": round(float(np.mean([x["part_hit"] for x in r])), 3),
                        "gsr_by_part_rays": round(float(np.mean([x["lifted"] and x["part_hit"] for x in r])), 3),
                        "n": len(r)}
        if all("oracle" in t for t in rows):
            oracle = {c: float(np.mean([t["oracle"]["success"] for t in rows if t["category"] == c]))
                      for c in cats if any(t["category"] == c for t in rows)}
            for c, v in oracle.items():
                out[f"oracle_{mode}_{c}"] = round(v, 3)
                for m in methods:
                    per_obj[c][m]["ratio_to_oracle"] = round(per_obj[c][m]["gsr"] / v, 3) if v else None
            out[f"oracle_{mode}"] = round(float(np.mean([t["oracle"]["success"] for t in rows])), 3)
            if all("trials" in t["oracle"] for t in rows):
                # the oracle searches with the judge (up to 32-192 trials a scene): how often its
                # first judged grasp (pair), the one its physics order puts first, holds
                first = np.array([t["oracle"]["success"] and t["oracle"]["trials"] == 1 for t in rows])
                cat = np.array([t["category"] for t in rows])
                for c in oracle:
                    out[f"oracle_{mode}_first_trial_{c}"] = round(float(first[cat == c].mean()), 3)
                out[f"oracle_{mode}_first_trial"] = round(float(first.mean()), 3)
                out[f"oracle_{mode}_trials_median"] = float(np.median([t["oracle"]["trials"] for t in rows]))
            for m in methods:
                o = out[f"oracle_{mode}"]
                out[f"{mode}_gsr_ratio_to_oracle_{m}"] = round(out[f"{mode}_gsr_{m}"] / o, 3) if o else None
        if rows and all("ours_worlds" in t for t in rows) and "ours" in methods:
            for k in rows[0]["ours_worlds"]:
                out[f"{mode}_gsr_ours_world_{k}"] = round(float(np.mean([t["ours_worlds"][k] for t in rows])), 3)
                for c in per_obj:
                    per_obj[c]["ours"][f"gsr_world_{k}"] = round(float(np.mean(
                        [t["ours_worlds"][k] for t in rows if t["category"] == c])), 3)
        if rows and all("worlds" in t.get("oracle", {}) for t in rows):
            for k in rows[0]["oracle"]["worlds"]:
                out[f"oracle_{mode}_world_{k}"] = round(float(np.mean([t["oracle"]["worlds"][k] for t in rows])), 3)
                for c in per_obj:
                    per_obj[c].setdefault("oracle", {})[f"success_world_{k}"] = round(float(np.mean(
                        [t["oracle"]["worlds"][k] for t in rows if t["category"] == c])), 3)
        out[f"{mode}_per_object"] = per_obj
        out[f"{mode}_parse_correct"] = round(float(np.mean([t["parsed_object"] == t["category"] for t in rows])), 3)
    out["part_rule"] = PART_RULE
    out["judge_approach_m"] = judge_approach_m()
    out["goal_single_gsr"], out["goal_dual_gsr"], out["goal_cfr"] = 0.90, 0.85, 0.97
    out["paper_real_robot_gsr_single"], out["paper_real_robot_gsr_dual"] = 0.876, 0.767
    return out


def plot(summary: dict, path_prefix) -> list[str]:
    """Grouped bar charts of GSR per object and method (single, dual); returns the files."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    for mode, methods in (("single", SINGLE_METHODS + SINGLE_ABLATIONS + BASELINES),
                          ("dual", DUAL_METHODS + DUAL_ABLATIONS)):
        per = summary.get(f"{mode}_per_object")
        if not per:
            continue
        methods = [m for m in methods if f"{mode}_gsr_{m}" in summary]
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


def kept_rows(path, modes=("single",)) -> tuple[list[dict], dict]:
    """From a full run's trials file: its dual-arm rows as they are, and the oracle of each
    scene of ``modes`` by (category, seed). Raises FileNotFoundError / ValueError when the file
    is missing or is not a full run."""
    with open(path, encoding="utf-8") as fh:
        old = json.load(fh)
    dual = [r for r in old if r["mode"] == "dual"]
    oracle = {(r["category"], r["seed"]): r["oracle"] for r in old if r["mode"] in modes and "oracle" in r}
    need = {(c, scene_seed(c, i)) for m in modes for c in (SINGLE if m == "single" else DUAL) for i in range(30)}
    if len(dual) != 30 * len(DUAL) or not need <= set(oracle):
        raise ValueError(f"{path} is not a full run of `bench paper` (dual rows {len(dual)}, oracles "
                         f"{len(need & set(oracle))} of {len(need)}): run it without --single-only / "
                         "--keep-oracle first")
    stale = sum(oracle[k].get("part_rule") != PART_RULE for k in need)
    if stale:
        raise ValueError(f"{path}: {stale} oracles were judged by another part rule than {PART_RULE!r}: "
                         "run the full bench (without --single-only / --keep-oracle) first")
    a = judge_approach_m()
    stale = sum(float(oracle[k].get("approach_m", 0.0)) != a for k in need)      # none recorded: placed
    if stale:
        raise ValueError(f"{path}: {stale} oracles were judged with another approach than {a} m "
                         "(docs/judge.md, \"The approach\"): run the full bench (without --single-only / "
                         "--keep-oracle) first")
    return dual, oracle


def run(quick: bool = False, workers: int | None = None, trials: int | None = None,
        single_only: bool = False, keep_oracle: bool = False) -> dict:
    """``single_only``: for a change to the single-arm planner only, the single-arm trials are
    run again (every single-arm method, no oracle) and the dual-arm trials and every oracle are
    kept from the last full run's paper_trials.json (the dual-arm planner and the oracle did not
    change; the output says so under ``single_only_refresh``). ``keep_oracle``: every method's
    trials run again, each scene's oracle kept from that file (the oracle reads the mesh, not
    the planner; ``oracle_kept`` says so)."""
    from ..paths import project_root, results_dir
    workers = workers or (1 if quick else max(1, min(2, os.cpu_count() or 1)))
    kept = None
    if single_only or keep_oracle:
        if quick or trials:
            raise ValueError("single_only / keep_oracle need the full run's scenes (no quick, no trials)")
        path = results_dir() / "paper_trials.json"
        modes = ("single",) if single_only else ("single", "dual")
        kept = kept_rows(path, modes)
        tasks = [(m, c, i, methods_for(m), False) for m in modes for c in (SINGLE if m == "single" else DUAL)
                 for i in range(30)]
    else:
        tasks = tasks_for(quick, trials)
    t0 = time.perf_counter()
    rows = run_trials(tasks, workers, log=lambda s: print(s, flush=True))
    if kept is not None:
        dual, oracle = kept
        for r in rows:
            r["oracle"] = oracle[(r["category"], r["seed"])]
        rows = rows + (dual if single_only else [])
    from ..planning.pipeline import PlannerConfig, Planner
    out = {"trials_total": len(rows), "workers": workers, "planner": f"{Planner.__module__}.{Planner.__name__}",
           "planner_config": PlannerConfig.from_cell().__dict__, "seed_base": SEED_BASE,
           "baselines_run": list(baselines_available()),
           "baselines_not_installed": [b for b in BASELINES if b not in baselines_available()],
           **summarise(rows), "trials_wall_s": round(time.perf_counter() - t0, 1)}
    if keep_oracle and not single_only:
        out["oracle_kept"] = "every method's trials rerun; each scene's oracle kept from the previous full run's paper_trials.json"
    elif kept is not None:
        out["single_only_refresh"] = ("single-arm trials rerun; dual-arm trials and every oracle kept from the "
                                      "previous full run's paper_trials.json")
    res = results_dir()
    res.mkdir(parents=True, exist_ok=True)
    with open(res / f"paper_trials{'_quick' if quick else ''}.json", "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=0)
    if not quick:
        figs = project_root() / "docs" / "figures"
        figs.mkdir(parents=True, exist_ok=True)
        out["plots"] = [os.path.relpath(f, project_root()) for f in plot(out, figs / "paper")]
    return out


def markdown_tables(summary: dict) -> str:
    """The per-object tables of a `bench paper` summary as Markdown (docs/paper_benchmark.md):
    GSR / CFR / held by the part (ratio to the oracle) per method, the stage counts, and the
    sensitivity worlds of ours and the oracle."""
    lines = []
    for mode, methods in (("single", SINGLE_METHODS + SINGLE_ABLATIONS + BASELINES),
                          ("dual", DUAL_METHODS + DUAL_ABLATIONS)):
        per = summary.get(f"{mode}_per_object")
        if not per:
            continue
        methods = [m for m in methods if f"{mode}_gsr_{m}" in summary]
        lines += [f"{mode} ({summary[f'{mode}_trials']} trials): GSR / CFR / held by the part (the part rule; "
                  "ratio of GSR to the oracle)", "",
                  "| object | oracle | " + " | ".join(methods) + " |", "|---" * (len(methods) + 2) + "|"]

        def cell(d):
            r = d.get("ratio_to_oracle")
            return f"{d['gsr']:.2f} / {d['cfr']:.2f} / {d['part_force']:.2f}" + (f" ({r:.2f})" if r is not None else "")
        for c, row in per.items():
            o = summary.get(f"oracle_{mode}_{c}")
            lines.append(f"| {c} | {'' if o is None else f'{o:.2f}'} | " + " | ".join(cell(row[m]) for m in methods) + " |")
        o = summary.get(f"oracle_{mode}")
        mean = []
        for m in methods:
            r = summary.get(f"{mode}_gsr_ratio_to_oracle_{m}")
            mean.append(f"**{summary[f'{mode}_gsr_{m}']:.3f}** / {summary[f'{mode}_cfr_{m}']:.3f} / "
                        f"{summary[f'{mode}_part_hit_{m}']:.3f}" + (f" ({r:.2f})" if r is not None else ""))
        lines += [f"| mean | {'' if o is None else f'{o:.3f}'} | " + " | ".join(mean) + " |", ""]
        lines += [f"- {m}: stages {summary[f'{mode}_stages_{m}']}, plan median {summary[f'{mode}_plan_median_s_{m}']} s"
                  for m in methods] + [""]
        worlds = sorted({k.split("_world_", 1)[1] for k in summary if k.startswith(f"{mode}_gsr_ours_world_")})
        if worlds:
            lines += [f"{mode}: GSR of ours' plans and the oracle's found grasps rerun in each world", "",
                      "| object | nominal ours / oracle | " + " | ".join(worlds) + " |", "|---" * (len(worlds) + 2) + "|"]
            for c, row in per.items():
                orc = row.get("oracle", {})
                lines.append(f"| {c} | {row['ours']['gsr']:.2f} / {summary.get(f'oracle_{mode}_{c}', float('nan')):.2f} | "
                             + " | ".join(f"{row['ours'].get(f'gsr_world_{w}', float('nan')):.2f} / "
                                          f"{orc.get(f'success_world_{w}', float('nan')):.2f}" for w in worlds) + " |")
            lines += [f"| mean | {summary[f'{mode}_gsr_ours']:.3f} / {summary.get(f'oracle_{mode}', float('nan')):.3f} | "
                      + " | ".join(f"{summary[f'{mode}_gsr_ours_world_{w}']:.3f} / "
                                   f"{summary.get(f'oracle_{mode}_world_{w}', float('nan')):.3f}" for w in worlds) + " |", ""]
    return "\n".join(lines)
