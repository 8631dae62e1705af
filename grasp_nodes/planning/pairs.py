"""Dual-arm pair selection (UniDiffGrasp's cooperative filter), on the observed object cloud.

1. drop candidates above the global / part energy thresholds, and those whose gripper, opened
   to the grasp's width, has a cloud point inside its palm, fingers or pads (object collision on the cloud);
2. prune the Cartesian product by inter-gripper collision (FCL boxes of the real gripper
   geometry, with a safety margin);
3. keep pairs whose four finger contacts (closing each gripper on the cloud, normals from local
   PCA) are force-closed with friction cones (Ferrari-Canny epsilon > 0), and, given the
   object's mass, that carry 1.5 times its weight at the estimated COM (a load program);
   both decided by certificates where they are certain (least-distance certificates for the
   wrench hull, an earlier pair's load dual), the hull and the program otherwise;
4. choose the pair with the largest distance between the two gripper centres projected onto
   the object surface (nearest cloud point).

Poses are T_frame_grasp (grasp frame of grasp_nodes.gripper: +z approach, x closing) in the
frame of the cloud; lengths in metres. The cloud geometry (contacts, epsilon, collision) is
:mod:`grasp_nodes.grasping.cloud`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grasping.cloud import (PAD_TORSION, cloud_collision_free, cloud_index, cloud_contacts, cloud_wrenches,
                              estimate_com, pad_patches, wrench_frame)
from ..grasping.collision import gripper_gripper_collision
from ..grasping.quality import (FC_EPS, epsilon_quality, force_closure, generators_load_factor, load_generators,
                                load_upper_bound)

from ..gripper import GripperModel
from ..status import GraspNodesError, Status

GRAVITY = 9.81
MAX_CERTIFICATES = 32    # the most recent load duals kept to reject later pairs without a program


@dataclass(frozen=True)
class Candidates:
    """One arm's ranked candidates."""
    poses: np.ndarray          # (N,4,4)
    widths: np.ndarray         # (N,)
    global_energy: np.ndarray  # (N,)
    part_energy: np.ndarray    # (N,)

    def __post_init__(self):
        n = len(self.poses)
        if np.asarray(self.poses).shape[1:] != (4, 4) or any(len(a) != n for a in
                                                             (self.widths, self.global_energy, self.part_energy)):
            raise ValueError("candidate arrays must have matching lengths and (N,4,4) poses")


@dataclass(frozen=True)
class PairConfig:
    max_global_energy: float = np.inf
    max_part_energy: float = np.inf
    collision_margin_m: float = 0.01
    friction: float = 0.8
    min_spacing_m: float = 0.0
    max_pairs: int = 4096          # the product is cut to the best-ranked candidates beyond this
    object_collision: bool = True  # drop candidates whose gripper (at its width) meets the cloud
    object_mass_kg: float = 0.0    # > 0: the pair must carry this weight at the estimated COM
    min_load_factor: float = 1.5   # ... this many times over (the lift and shake add ~0.5 g: docs/judge.md)
    fallback_load_factor: float = 1.0  # when no pair carries min_load_factor: the pairs that carry this
                                   # many times the weight, in the same order (>= the minimum: none;
                                   # development pots: 2 selections that found nothing -> 2 pairs that
                                   # lifted the pot; docs/kinematics_and_planning.md)
    max_results: int = 1           # valid pairs to find (best first): the planner tries them in order
    certificates: bool = True      # decide force closure and the weight by certificates where they are
                                   # certain (the same answers; False: the 6-D hull and a load program
                                   # for every pair, the reference `bench select` times against)

    def validate(self) -> "PairConfig":
        if not self.collision_margin_m >= 0 or not self.friction > 0 or self.max_pairs < 1:
            raise ValueError("collision_margin_m >= 0, friction > 0 and max_pairs >= 1 are required")
        if self.max_results < 1:
            raise ValueError("max_results must be >= 1")
        if not (0 <= self.object_mass_kg < 100 and self.min_load_factor > 0 and self.fallback_load_factor > 0):
            raise ValueError("object_mass_kg must be in [0, 100) kg, min_load_factor and fallback_load_factor > 0")
        return self


@dataclass(frozen=True)
class PairResult:
    left: int                  # index into the left candidates
    right: int
    spacing_m: float
    epsilon: float
    pairs_considered: int
    rejected_energy: int
    rejected_collision: int
    rejected_force_closure: int
    rejected_object_collision: int = 0    # candidates (not pairs) whose open gripper meets the cloud
    rejected_load: int = 0                # pairs that could not carry the object's weight (tip or slip)
    load_factor: float = float("nan")     # how many times its weight the chosen pair carries (nan: not checked)
    ranked: tuple = ()                    # (left, right) of every valid pair found, best first (up to max_results)
    load_fallback: bool = False           # True: no pair carried min_load_factor; these carry fallback_load_factor


def grasp_load_generators(cloud, gripper: GripperModel, T, width: float, com, friction: float = 0.8,
                          tree=None) -> tuple[np.ndarray, np.ndarray]:
    """``(G, pad)``: the load generators (:func:`grasp_nodes.grasping.quality.load_generators`
    about ``com``) of one grasp's two pad patches on the cloud
    (:func:`grasp_nodes.grasping.cloud.pad_patches`, torsion of a pad patch) and the pad (0, 1)
    each generator's force presses with."""
    pp = pad_patches(cloud, gripper, T, float(width), tree=tree)
    G, contact = load_generators(pp.points, pp.normals, friction, com, 8,
                                 np.full(len(pp.points), PAD_TORSION * friction))
    return G, pp.pad[contact]


def pair_load_factor(cloud, gripper: GripperModel, *grasps, com=None, mass_kg: float = 1.0, friction: float = 0.8,
                     tree=None) -> float:
    """:func:`grasp_nodes.grasping.quality.load_factor` of grasps ``(T, width), ...`` closing on
    the cloud: each pad's contact patch (:func:`grasp_nodes.grasping.cloud.pad_patches`) shares
    the gripper's force limit, the weight ``mass_kg`` acts at ``com`` (default: estimated from
    the cloud)."""
    com = estimate_com(cloud) if com is None else com
    tree = cloud_index(cloud)[0] if tree is None else tree
    gens = [grasp_load_generators(cloud, gripper, T, w, com, friction, tree) for T, w in grasps]
    G = np.vstack([g for g, _ in gens])
    return generators_load_factor(G, np.concatenate([2 * k + p for k, (_, p) in enumerate(gens)]),
                                  mass_kg * GRAVITY, gripper.grip_force)[0]


def reachable_order(poses: np.ndarray, tiers=None) -> np.ndarray:
    """Stable re-rank (indices) of one arm's candidates: by ``tiers`` (lower first, e.g. the
    single-arm screen's) when given, then grasps approaching upwards (from under the object:
    Baxter cannot reach them over a table) after the others; the generator's order is kept
    within each group."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    up = P[:, 2, 2] > 0.3
    t = np.zeros(len(P), int) if tiers is None else np.asarray(tiers, int)
    return np.lexsort((np.arange(len(P)), up, t))


def _ranked_subset(c: Candidates, keep: np.ndarray, limit: int) -> np.ndarray:
    idx = np.flatnonzero(keep)
    return idx[np.argsort(c.global_energy[idx])][:limit]


def select_pair(left: Candidates, right: Candidates, cloud: np.ndarray, gripper: GripperModel,
                cfg: PairConfig = PairConfig()) -> PairResult:
    """The best cooperative pair; raises GraspNodesError(NO_GRASP) with the rejection counts."""
    cfg.validate()
    cloud = np.asarray(cloud, float)
    if cloud.ndim != 2 or cloud.shape[1] != 3 or len(cloud) < 10:
        raise GraspNodesError(Status.INVALID_REQUEST, f"object cloud needs at least 10 points, got {cloud.shape}")
    if len(left.poses) == 0 or len(right.poses) == 0:
        raise GraspNodesError(Status.NO_GRASP, f"no candidates (left {len(left.poses)}, right {len(right.poses)})")
    n_all = len(left.poses) * len(right.poses)

    def energy_ok(c: Candidates):
        return (c.global_energy <= cfg.max_global_energy) & (c.part_energy <= cfg.max_part_energy)

    side = max(1, int(np.sqrt(cfg.max_pairs)))
    li = _ranked_subset(left, energy_ok(left), side)
    ri = _ranked_subset(right, energy_ok(right), side)
    rejected_energy = n_all - int(energy_ok(left).sum()) * int(energy_ok(right).sum())
    rej_obj = 0
    if cfg.object_collision:
        fl = cloud_collision_free(left.poses[li], left.widths[li], cloud, gripper)   # at the
        fr = cloud_collision_free(right.poses[ri], right.widths[ri], cloud, gripper)  # openings
        rej_obj = int((~fl).sum() + (~fr).sum())
        li, ri = li[fl], ri[fr]
    tree = cloud_index(cloud)[0]
    frame = wrench_frame(cloud)
    com = estimate_com(cloud)
    weight = cfg.object_mass_kg * GRAVITY
    con_l = {i: cloud_contacts(cloud, tree, gripper, left.poses[i], left.widths[i]) for i in li}
    con_r = {j: cloud_contacts(cloud, tree, gripper, right.poses[j], right.widths[j]) for j in ri}
    # each grasp's finger-contact wrenches and pad-patch load generators, once: a pair's are the two stacked
    fc_l = {i: cloud_wrenches(c.points, c.normals, frame, cfg.friction) for i, c in con_l.items()}
    fc_r = {j: cloud_wrenches(c.points, c.normals, frame, cfg.friction) for j, c in con_r.items()}
    load_l, load_r = {}, {}

    def load_gens(cache, c: Candidates, k):
        if k not in cache:
            cache[k] = grasp_load_generators(cloud, gripper, c.poses[k], c.widths[k], com, cfg.friction, tree)
        return cache[k]

    surf_l = {i: cloud[tree.query(left.poses[i][:3, 3])[1]] for i in li}
    surf_r = {j: cloud[tree.query(right.poses[j][:3, 3])[1]] for j in ri}
    # Examine pairs by decreasing spacing: the first that passes both tests is the answer, and
    # the rejection counts are those of the pairs examined before it.
    pairs = [(float(np.linalg.norm(surf_l[i] - surf_r[j])), int(i), int(j)) for i in li for j in ri]
    pairs = [p for p in pairs if p[0] >= cfg.min_spacing_m]
    pairs.sort(key=lambda p: -p[0])
    considered = rej_col = rej_fc = rej_load = 0
    certificates = []      # the load programs' duals of pairs that could not carry the weight
    closed = force_closure if cfg.certificates else (lambda W: epsilon_quality(W) > FC_EPS)
    carried = {}           # (i, j) -> load factor of the force-closed pairs whose program ran
    found = []
    for spacing, i, j in pairs:
        if len(found) >= cfg.max_results:
            break
        considered += 1
        col, _ = gripper_gripper_collision(gripper, left.poses[i], left.widths[i], gripper,
                                           right.poses[j], right.widths[j], cfg.collision_margin_m)
        if col:
            rej_col += 1
            continue
        if len(con_l[i].points) + len(con_r[j].points) != 4 or not closed(np.vstack([fc_l[i], fc_r[j]])):
            rej_fc += 1
            continue
        load = float("nan")
        if cfg.object_mass_kg > 0:
            (Gl, pl), (Gr, pr) = load_gens(load_l, left, i), load_gens(load_r, right, j)
            G, groups = np.vstack([Gl, Gr]), np.concatenate([pl, 2 + pr])
            # a dual of an earlier pair's program that bounds this pair's load below the
            # requirement rejects it without a program of its own (weak duality: exact)
            if cfg.certificates and certificates and load_upper_bound(
                    G, groups, weight, gripper.grip_force, np.array(certificates)) < \
                    min(cfg.min_load_factor, cfg.fallback_load_factor) - 1e-9:
                rej_load += 1
                continue
            load, y = generators_load_factor(G, groups, weight, gripper.grip_force)
            if load < cfg.min_load_factor:
                carried[(i, j)] = (spacing, load)
                if y is not None and MAX_CERTIFICATES > 0 and load < cfg.fallback_load_factor:
                    certificates = (certificates + [y])[-MAX_CERTIFICATES:]
                rej_load += 1
                continue
        found.append((i, j, spacing, load))
    fallback = False
    if not found and cfg.fallback_load_factor < cfg.min_load_factor:
        # no pair with the margin: those that carry the weight with the smaller one, in the
        # order they were examined (by spacing; their programs are not run again)
        found = [(i, j, sp, ld) for (i, j), (sp, ld) in carried.items()
                 if ld >= cfg.fallback_load_factor][:cfg.max_results]
        fallback = bool(found)
    if not found:
        raise GraspNodesError(Status.NO_GRASP,
                              f"no cooperative pair: {n_all} pairs, energy rejected {rejected_energy}, "
                              f"gripper-object collision {rej_obj} candidates, gripper-gripper collision "
                              f"{rej_col}, force closure {rej_fc}, weight {rej_load}")
    i, j, spacing, load = found[0]
    eps = epsilon_quality(np.vstack([fc_l[i], fc_r[j]]))
    return PairResult(i, j, spacing, eps, considered, rejected_energy, rej_col, rej_fc, rej_obj,
                      rej_load, load, tuple((a, b) for a, b, *_ in found), fallback)
