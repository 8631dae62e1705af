"""Single-arm screen on the observed cloud: the one-gripper half of the cooperative filter.

A generated candidate passes when, on the object cloud the grounding returned,

1. the gripper arriving pre-shaped to the grasp's opening (its width) has no cloud point
   inside its palm, fingers or pads and stays above the table (:func:`grasp_nodes.grasping.cloud.cloud_collision_free`);
2. its two finger contacts (closing on the cloud, PCA normals:
   :func:`grasp_nodes.grasping.cloud.cloud_contacts`) are in force closure with friction cones
   and soft-finger torsion (Ferrari-Canny epsilon > 0).

:func:`screen_tiers` grades each candidate: 0 passes both, 1 is collision-free only, 2 collides.
The planner tries the candidates by tier (and, within a tier, reachable-first in the
generator's order: :func:`grasp_nodes.planning.pairs.reachable_order`), so it still has the rest
to fall back on. The two-contact force-closure test on a single-view cloud passes few
candidates (thin handles give poor PCA normals), hence a tier rather than a filter. The
screen's effect is measured by `grasp-nodes bench paper` (methods ``ours`` and
``ours_noscreen`` on the same candidates; docs/paper_benchmark.md).
"""
from __future__ import annotations

import numpy as np

from ..grasping.cloud import (cloud_collision_free, cloud_contacts, cloud_force_closure, cloud_index, estimate_com,
                             part_contact_mask, wrench_frame)
from ..grasping.quality import pinch_load_ratio
from ..grasping.refine import bar_face_alignment
from ..gripper import GripperModel
from .pairs import GRAVITY, pair_load_factor, reachable_order

__all__ = ["screen_tiers", "screen_order", "predicted_load_ratio"]


def screen_tiers(poses, widths, cloud, gripper: GripperModel, table_z: float | None = None,
                 friction: float = 0.8) -> np.ndarray:
    """(K,) int8 tier per candidate: 0 collision-free on the cloud and force-closed, 1
    collision-free only, 2 in collision (or below the table)."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(cloud, float)
    if cloud.ndim != 2 or cloud.shape[1] != 3 or len(cloud) < 10 or not np.isfinite(cloud).all():
        raise ValueError(f"object cloud must be finite (N,3) with N >= 10, got {cloud.shape}")
    w = np.broadcast_to(np.asarray(widths, float), (len(P),))
    free = cloud_collision_free(P, w, cloud, gripper, table_z)     # at each grasp's opening
    tiers = np.where(free, 1, 2).astype(np.int8)
    tree = cloud_index(cloud)[0]
    frame = wrench_frame(cloud)
    for i in np.flatnonzero(free):
        c = cloud_contacts(cloud, tree, gripper, P[i], float(w[i]))
        if len(c.points) == 2 and cloud_force_closure(c.points, c.normals, frame, friction):
            tiers[i] = 0
    return tiers


def predicted_load_ratio(poses, cloud, gripper: GripperModel, mass_kg: float, com=None) -> np.ndarray:
    """(N,) :func:`grasp_nodes.grasping.quality.pinch_load_ratio` of ``mass_kg`` at ``com``
    (default the cloud's footprint estimate, :func:`grasp_nodes.grasping.cloud.estimate_com`)
    for the grasps ``poses``, with the gripper's grip force and friction: below 1 a grasp is
    predicted to carry the weight."""
    c = estimate_com(np.asarray(cloud, float)) if com is None else np.asarray(com, float).reshape(3)
    return pinch_load_ratio(np.asarray(poses, float).reshape(-1, 4, 4), c, mass_kg * GRAVITY,
                            gripper.grip_force, gripper.friction)


#: How the single-arm screen orders candidates by weight (PlannerConfig.weight_model):
#: "torque" -- the weight's torque about the pinch against the pinch's spin and couple
#: capacities (grasping.quality.pinch_load_ratio), lowest first; "lp" -- the load factor of the
#: pads' contact patches on the cloud (a linear program), most carried first.
WEIGHT_MODELS = ("torque", "lp")


def screen_order(poses, widths, cloud, gripper: GripperModel, table_z: float | None = None, friction: float = 0.8,
                 mass_kg: float = 0.0, min_load_factor: float = 1.5, weight_model: str = "torque",
                 com=None, fc_first: bool = False, part_cloud=None, face_align_cos: float = 0.0) -> np.ndarray:
    """The order in which the planner tries single-arm candidates: collision-free on the cloud
    first (:func:`screen_tiers` 0 and 1; with ``fc_first`` the force-closed tier 0 before tier
    1, the order of sessions 2-6), then (``mass_kg`` > 0: physics-aware) by how well the grasp carries the weight ``mass_kg``
    at the cloud's estimated COM (``weight_model``, :data:`WEIGHT_MODELS`; in steps of 0.1 so
    near-equal loads keep their rank; a long handle pinched far from the COM, or across the axis
    that must resist the weight's torque, comes later), then reachable-first in the generator's
    order (:func:`grasp_nodes.planning.pairs.reachable_order`). ``com``: the weight's point
    (default: the cloud's footprint estimate, :func:`grasp_nodes.grasping.cloud.estimate_com`).
    ``part_cloud``: the requested part's points; a collision-free candidate whose fingers'
    contacts on ``cloud`` are not both on it (:func:`grasp_nodes.grasping.cloud.part_contact_mask`)
    comes after the collision-free ones that are, before those in collision.
    ``face_align_cos`` > 0 (with ``part_cloud``): within each tier, a grasp on a bar whose closing
    axis stands off the bar's seen face by more than its arccos
    (:func:`grasp_nodes.grasping.refine.bar_face_alignment` below it) comes after the others,
    before the weight's order."""
    if weight_model not in WEIGHT_MODELS:
        raise ValueError(f"weight_model must be one of {WEIGHT_MODELS}, got {weight_model!r}")
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    tiers = screen_tiers(P, widths, cloud, gripper, table_z, friction)
    free = tiers < 2
    if not fc_first:
        # two-contact force closure on a one-sided cloud does not say whether a pinch carries the
        # weight: on development hammer scenes it put a handle pinch near the light end first
        tiers = np.where(free, 0, 2).astype(np.int8)
    if part_cloud is not None and len(part_cloud):
        on = np.zeros(len(P), bool)
        if free.any():
            on[free] = part_contact_mask(P[free], np.asarray(cloud, float), np.asarray(part_cloud, float), gripper)
        tiers = np.where(tiers == 2, 3, tiers)                       # collisions last
        tiers = np.where(free & ~on, 2, tiers).astype(np.int8)      # then the off-part ones
    off_face = np.zeros(len(P), bool)
    if face_align_cos > 0 and part_cloud is not None and len(part_cloud):
        off_face = bar_face_alignment(P, part_cloud) < face_align_cos        # NaN (no bar): False
    base = reachable_order(P, tiers)
    if not mass_kg > 0:
        return base[np.lexsort((np.arange(len(base)), off_face[base], tiers[base]))]   # within each tier
    cloud = np.asarray(cloud, float)
    com = estimate_com(cloud) if com is None else np.asarray(com, float).reshape(3)
    if weight_model == "torque":
        # the ratio of what the weight's torque asks to what the pinch carries: lower is better
        cost = predicted_load_ratio(P, cloud, gripper, mass_kg, com)
    else:
        # (bucketed below as floor(-carry * 10): a tenth's edge falls in the lower bucket, where
        # sessions 4-6 bucketed -floor(carry * 10); the `lp` figures in bench paper are this order)
        w = np.broadcast_to(np.asarray(widths, float), (len(P),))
        carry = np.zeros(len(P))
        tree = cloud_index(cloud)[0]                  # once for every candidate
        for i in np.flatnonzero(free):
            carry[i] = min(pair_load_factor(cloud, gripper, (P[i], w[i]), com=com, mass_kg=mass_kg,
                                            friction=friction, tree=tree) / min_load_factor, 1.0)
        cost = -carry
    rank = np.empty(len(P), int)
    rank[base] = np.arange(len(P))
    # tier first, then (face_align_cos) the pinches square to a bar's face, then the weight (in
    # steps of 0.1: near-equal loads keep the rank)
    return np.lexsort((rank, np.floor(cost * 10 + 1e-9), off_face, tiers))
