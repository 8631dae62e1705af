"""Variants of generated grasps that the planner's cloud checks can accept: rolled about the bar
they hold (other closing directions), or slid along the pads (the same closing on the part alone).

A pinch on a handle carries the weight's torque with its pads' spin capacity about the closing
axis and with the jaws' couple about the axes across it (:func:`grasp_nodes.grasping.quality.
pinch_load_ratio`); which of the two a handle's weight loads depends on the closing direction.
A generator trained on geometric grasps proposes the common ones (a pan handle pinched from
above, a kettle's loop pinched across its width), which load the weaker spin capacity. On a bar
(a handle's local section), rolling a grasp about the bar's axis keeps both pads on the bar and
changes only where the closing axis points, so the same grasp rolled by a quarter turn can put
the torque across its jaws instead.

:func:`roll_variants` makes those rolled copies from what the robot sees: the bar's axis is the
principal direction of the part cloud near the grasp (PCA; a part section that is not elongated
gets none), the pivot the local points' centroid. :func:`checked_roll_variants` keeps the
variants that the planner's own cloud checks accept (:func:`on_part_free`): the gripper free of
the observed cloud and above the table at that opening, both fingers' contacts on the part
cloud. :func:`slide_variants` moves a grasp whose finger would meet the rest of the object first
(a 42 mm pad on a mug's handle reaches its wall) along its pads' width or back along its
approach, the smallest shift that passes the same checks. Poses are T_base_grasp (z up), metres.
"""
from __future__ import annotations

import numpy as np

from .cloud import cloud_collision_free, cloud_index, grasp_widths, part_contact_mask, part_pure_mask

__all__ = ["roll_variants", "checked_roll_variants", "slide_variants", "on_part_free", "bar_face_alignment",
           "section_radius", "SECTION_WINDOW", "ROUND_RADIUS", "ROLL_ANGLES",
           "BAR_RADIUS", "BAR_ELONGATION", "SLIDE_SHIFTS", "weight_slide_variants"]

#: Roll angles (rad) about the bar's axis tried per grasp.
ROLL_ANGLES = tuple(np.deg2rad(a) for a in (-90.0, -60.0, -30.0, 30.0, 60.0, 90.0))
#: Part points within this distance of the grasp centre describe the bar (m): a 60 mm window,
#: long enough to see a 20-26 mm handle's axis.
BAR_RADIUS = 0.03
#: The local section counts as a bar when its largest PCA variance is at least this many times
#: the second (in a 30 mm sphere: a round 20 mm handle about 5, a 26 mm one about 3, a patch
#: of a flat wall about 1).
BAR_ELONGATION = 2.0
#: The bar's cross-section is measured on the part points within this distance of the grasp
#: centre (m): a 30 mm slice, short enough that a kettle's loop is straight over it.
SECTION_WINDOW = 0.015
#: A bar whose seen cross-sections fit a median radius above this (m) is flat: a round handle is
#: 6-16 mm in radius (a pot's tube to a hammer's shaft), a flat bar's seen face fits metres.
ROUND_RADIUS = 0.025


def _slide_shifts() -> np.ndarray:
    along = [0.0] + [s * d for d in (0.004, 0.008, 0.012, 0.016, 0.020) for s in (1.0, -1.0)]
    out = [(y, -b) for b in (0.0, 0.005, 0.010) for y in along if (y, b) != (0.0, 0.0)]
    return np.array(sorted(out, key=lambda t: np.hypot(*t)), float)


#: Shifts (m) tried by :func:`slide_variants`, in the grasp frame: (along the pads' width, grasp
#: y; along the approach, grasp z, backing out only), smallest first. Up to 20 mm along the pad
#: (half its 42 mm width) and 10 mm back.
SLIDE_SHIFTS = _slide_shifts()


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def roll_variants(poses, part_cloud, angles=ROLL_ANGLES, radius: float = BAR_RADIUS,
                  elongation: float = BAR_ELONGATION) -> tuple[np.ndarray, np.ndarray]:
    """``(variants (M,4,4), source (M,))``: each grasp of ``poses`` (N,4,4) rotated by each of
    ``angles`` about the axis of the bar it holds (the principal direction of the ``part_cloud``
    points within ``radius`` of the grasp centre, through their centroid). Grasps whose local
    part section is not a bar (fewer than 8 points, or largest variance < ``elongation`` x the
    second) get no variants."""
    out, src = [], []
    for i, T, c, evecs in _bar_sections(poses, part_cloud, radius, elongation):
        axis = evecs[:, 2]
        for a in angles:
            R = _rotation(axis, float(a))
            V = np.eye(4)
            V[:3, :3] = R @ T[:3, :3]
            V[:3, 3] = c + R @ (T[:3, 3] - c)
            out.append(V)
            src.append(i)
    if not out:
        return np.zeros((0, 4, 4)), np.zeros(0, np.int64)
    return np.stack(out), np.asarray(src, np.int64)


def section_radius(points, axis) -> float:
    """Radius of curvature (m) of a bar's seen cross-section: ``points`` (K,3) projected on the
    plane across ``axis``, their depth across the section's width (its in-plane principal
    directions) fitted by a parabola, whose curvature at the vertex is 1/radius. A round bar's
    seen arc gives about its radius, a flat face a very large one (inf where flat or fewer than
    5 points). A parabola, not a circle, because a few millimetres of depth noise on a 15 mm
    arc would make a circle fit the noise. For a section seen from one side, as a camera sees
    it: points all round a bar fit no parabola and count as flat."""
    Q = np.asarray(points, float).reshape(-1, 3)
    if len(Q) < 5:
        return float("inf")
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    Q = Q - Q.mean(0)
    Q = Q - np.outer(Q @ a, a)                         # onto the plane across the axis
    e = np.linalg.svd(Q, full_matrices=False)[2]       # across the width, then the depth
    u, v = Q @ e[0], Q @ e[1]
    c2 = np.linalg.lstsq(np.c_[np.ones_like(u), u, u * u], v, rcond=None)[0][2]
    return float(1.0 / (2.0 * abs(c2))) if abs(c2) > 1e-12 else float("inf")


def _bar_sections(poses, part_cloud, radius: float = BAR_RADIUS, elongation: float = BAR_ELONGATION):
    """(index, pose, centroid, PCA axes (3,3), columns by increasing variance) of each grasp of
    ``poses`` whose ``part_cloud`` points within ``radius`` of its centre are a bar (at least 8,
    largest variance at least ``elongation`` x the second)."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    part = np.asarray(part_cloud, float).reshape(-1, 3)
    if len(P) == 0 or len(part) < 8:
        return []
    tree = cloud_index(part)[0]
    out = []
    for i, T in enumerate(P):
        idx = tree.query_ball_point(T[:3, 3], radius)
        if len(idx) < 8:
            continue
        Q = part[idx]
        c = Q.mean(0)
        evals, evecs = np.linalg.eigh(np.cov((Q - c).T))
        if evals[2] >= elongation * max(evals[1], 1e-12):
            out.append((i, T, c, evecs))
    return out


def bar_face_alignment(poses, part_cloud, radius: float = BAR_RADIUS, elongation: float = BAR_ELONGATION,
                       round_radius: float = ROUND_RADIUS) -> np.ndarray:
    """(N,) |cos| of the angle between each grasp's closing axis and the seen face's normal of
    the flat bar it holds (the least-variance direction of the :func:`roll_variants` section);
    NaN where the grasp holds no bar, and for every grasp when the bar is round: the median
    :func:`section_radius` of the grasps' sections (the part points within
    :data:`SECTION_WINDOW` of each centre) at most ``round_radius``.

    On a flat bar a pinch closing off its faces meets their edges: on development pan scenes
    none of the judged grasps whose closing axis stood more than 26 degrees off the seen face's
    normal held. On a round bar the least-variance direction is the view's, and a pinch may
    close in any direction across it: there, preferring the view's direction cost the kettle
    8 of its first 19 development scenes. Noise of a few millimetres moves one point's normal by
    tens of degrees, the normal of a 60 mm section's hundreds of points by a few; the same noise
    makes about a third of the pan's flat handles look round (their face's edges roll off), and
    those get no preference."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    out = np.full(len(P), np.nan)
    bars = _bar_sections(P, part_cloud, radius, elongation)
    if not bars:
        return out
    part = np.asarray(part_cloud, float).reshape(-1, 3)
    tree = cloud_index(part)[0]
    r = [section_radius(part[tree.query_ball_point(T[:3, 3], SECTION_WINDOW)], evecs[:, 2]) for _, T, _, evecs in bars]
    if not np.median(r) > round_radius:
        return out                      # a round bar: no face to be square to
    for i, T, _, evecs in bars:
        out[i] = abs(float(evecs[:, 0] @ T[:3, 0]))
    return out


def checked_roll_variants(poses, object_cloud, part_cloud, gripper, table_z: float | None = None,
                          angles=ROLL_ANGLES) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(variants, tight openings, source)`` of :func:`roll_variants` that pass the planner's
    cloud checks: the gripper at the tight opening (:func:`grasp_widths`) free of ``object_cloud`` and above ``table_z`` (:func:`cloud_collision_free`), and both
    fingers' contacts on ``part_cloud`` (:func:`part_contact_mask`)."""
    V, src = roll_variants(poses, part_cloud, angles)
    none = np.zeros((0, 4, 4)), np.zeros(0), np.zeros(0, np.int64)
    if len(V) == 0:
        return none
    cloud = np.asarray(object_cloud, float).reshape(-1, 3)
    W = grasp_widths(V, cloud, gripper)       # clamped to the stroke: a bar wider than the
    ok = on_part_free(V, W, cloud, part_cloud, gripper, table_z)   # stroke leaves points in the fingers
    return V[ok], W[ok], src[ok]


def on_part_free(poses, widths, object_cloud, part_cloud, gripper, table_z: float | None = None) -> np.ndarray:
    """(N,) True where the gripper at ``poses`` opened to ``widths`` is free of ``object_cloud``
    (and above ``table_z``) and both fingers' contacts lie on ``part_cloud``: the grasps the
    single-arm screen puts first."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(object_cloud, float).reshape(-1, 3)
    ok = cloud_collision_free(P, widths, cloud, gripper, table_z)
    if ok.any():
        ok[ok] = part_contact_mask(P[ok], cloud, np.asarray(part_cloud, float), gripper)
    return ok


def slide_variants(poses, object_cloud, part_cloud, gripper, table_z: float | None = None,
                   shifts=SLIDE_SHIFTS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(variants, tight openings, source)``: for each grasp of ``poses`` (N,4,4) that is not
    :func:`on_part_free` at its tight opening, the same grasp translated by the smallest of
    ``shifts`` (K,2: along its pads' width, along its approach) that is. A pad is 42 mm wide: on
    a small part beside a larger body (a mug's handle by its wall) a finger closing on the part
    can meet the body first; slid along the pad, or backed out, the same grasp meets only the
    part. At most one variant per grasp; grasps already on the part get none."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(object_cloud, float).reshape(-1, 3)
    part = np.asarray(part_cloud, float).reshape(-1, 3)
    S = np.asarray(shifts, float).reshape(-1, 2)
    none = np.zeros((0, 4, 4)), np.zeros(0), np.zeros(0, np.int64)
    if len(P) == 0 or len(part) < 2 or len(S) == 0:
        return none
    todo = np.flatnonzero(~on_part_free(P, grasp_widths(P, cloud, gripper), cloud, part, gripper, table_z))
    if len(todo) == 0:
        return none
    V = np.repeat(P[todo], len(S), axis=0)                      # (len(todo) * K, 4, 4)
    d = np.tile(S, (len(todo), 1))
    V[:, :3, 3] += V[:, :3, 1] * d[:, :1] + V[:, :3, 2] * d[:, 1:]
    W = grasp_widths(V, cloud, gripper)
    ok = on_part_free(V, W, cloud, part, gripper, table_z).reshape(len(todo), len(S))
    has = ok.any(1)
    first = ok.argmax(1)[has]                                   # the smallest passing shift
    pick = np.flatnonzero(has) * len(S) + first
    return V[pick], W[pick], todo[has].astype(np.int64)


WEIGHT_SLIDE_STEP = 0.005     # m, the steps of :func:`weight_slide_variants`
WEIGHT_SLIDE_MAX = 0.08       # m, the longest slide
WEIGHT_SLIDE_MIN = 0.01       # m, shorter slides are not worth a copy
#: m, taken back from the furthest step that passes: the handle's root on the cloud is a few
#: millimetres off, and the body under it is not seen (development pans 100-159: 23 of 60 held
#: without, 28 with 10 mm; docs/kinematics_and_planning.md)
WEIGHT_SLIDE_BACKOFF = 0.01
#: a straight handle: its points' spread along the first principal axis at least this many times
#: the second (grounded development handles: pans 5.7-8.8, knives 4.1-6.7, hammers 9.7-12.9,
#: spatulas 6.7-11.3; a kettle's loop 1.9-3.9, along which a slide is meaningless)
WEIGHT_SLIDE_ELONGATION = 4.0


def _straight_axis_towards(part: np.ndarray, com, elongation: float):
    """``(centroid, unit axis)`` of a straight part (spread ratio of its first two principal
    axes >= ``elongation``; at least 8 points), the axis pointing towards ``com``; else None."""
    if len(part) < 8:
        return None
    c0 = part.mean(0)
    _, sv, vt = np.linalg.svd(part - c0, full_matrices=False)
    if len(sv) < 2 or not sv[0] >= elongation * max(sv[1], 1e-9):
        return None
    return c0, vt[0] * (1.0 if (np.asarray(com, float) - c0) @ vt[0] >= 0 else -1.0)


def weight_slide_variants(poses, object_cloud, part_cloud, gripper, com, table_z: float | None = None,
                          step: float = WEIGHT_SLIDE_STEP, max_shift: float = WEIGHT_SLIDE_MAX,
                          min_shift: float = WEIGHT_SLIDE_MIN, backoff: float = WEIGHT_SLIDE_BACKOFF,
                          elongation: float = WEIGHT_SLIDE_ELONGATION) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(variants, tight openings, source)``: each grasp of ``poses`` moved along a straight
    part's first principal axis (spread ratio >= ``elongation``) towards the weight's point
    ``com``, in steps of ``step``, as far as every step on the way stays free of the cloud (and
    above ``table_z``) at its tight opening, with both fingers' contacts on the part and nothing
    but the part between the pads (:func:`grasp_nodes.grasping.cloud.part_pure_mask`: the pad's
    edge stops short of the body where the handle meets it), no further than the COM's
    projection on the axis, and then ``backoff`` back; one copy per grasp that moved at least
    ``min_shift``.

    A pinch on a long handle carries the weight's torque only near the COM: on development pans
    the shipped plans sat 5-9 cm further out than the oracle's first grasp that held, and moved
    rigidly to the oracle's place they held in 3 of 6 scenes, the oracle's moved to theirs in
    0 of 6 (docs/kinematics_and_planning.md, "Sliding towards the weight")."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(object_cloud, float).reshape(-1, 3)
    part = np.asarray(part_cloud, float).reshape(-1, 3)
    none = np.zeros((0, 4, 4)), np.zeros(0), np.zeros(0, np.int64)
    axis = _straight_axis_towards(part, com, elongation) if len(P) else None
    if axis is None:
        return none
    _, u = axis
    reach = (np.asarray(com, float) - P[:, :3, 3]) @ u          # how far each may go before the COM
    steps = np.floor(np.minimum(reach, max_shift) / step + 1e-9).astype(int)
    going = steps > 0
    best = np.zeros(len(P), int)
    for k in range(1, int(steps.max(initial=0)) + 1):
        idx = np.flatnonzero(going & (steps >= k))
        if not len(idx):
            break
        C = P[idx].copy()
        C[:, :3, 3] += (k * step) * u
        ok = cloud_collision_free(C, grasp_widths(C, cloud, gripper), cloud, gripper, table_z)
        if ok.any():
            ok[ok] = part_contact_mask(C[ok], cloud, part, gripper)
        if ok.any():
            ok[ok] = part_pure_mask(C[ok], cloud, part, gripper)
        going[idx[~ok]] = False
        best[idx[ok]] = k
    best = np.maximum(best - int(round(backoff / step)), 0)
    src = np.flatnonzero(best * step >= min_shift - 1e-12)
    if not len(src):
        return none
    V = P[src].copy()
    V[:, :3, 3] += (best[src] * step)[:, None] * u
    return V, grasp_widths(V, cloud, gripper), src.astype(np.int64)


#: The share of a straight part's length, nearest the weight, that :func:`weight_end_region` keeps.
WEIGHT_END_SHARE = 0.4
#: ... and the fewest points it keeps (fewer: no region).
WEIGHT_END_MIN_POINTS = 30


def weight_end_region(part_cloud, com, share: float = WEIGHT_END_SHARE,
                      elongation: float = WEIGHT_SLIDE_ELONGATION,
                      min_points: int = WEIGHT_END_MIN_POINTS, curved: bool = False,
                      skip: float = 0.0) -> np.ndarray | None:
    """The points of a straight part (spread ratio of its first two principal axes >=
    ``elongation``) within ``share`` of its length from the end nearest the weight's point
    ``com``, for the generator to sample a second set of grasps on; None for a part that is not
    straight, or when fewer than ``min_points`` remain.

    A pinch on a long handle carries the weight's torque only near the weight: on development
    pans the oracle's first grasps that held sat 17-39 mm from the handle's root, the planner's
    70-124 mm (its generator spreads the grasps over the whole handle), and copies slid there
    ended off the handle or on the rim (docs/kinematics_and_planning.md)."""
    part = np.asarray(part_cloud, float).reshape(-1, 3)
    axis = _straight_axis_towards(part, com, elongation) if len(part) >= min_points else None
    if axis is None:
        if not curved or len(part) < min_points:
            return None
        # ``curved``: any other part (a kettle's loop), by its points' horizontal distance from
        # the weight's vertical line, the nearest ``share`` of that range
        d = np.linalg.norm(part[:, :2] - np.asarray(com, float)[:2], axis=1)
        keep = d <= d.min() + share * (d.max() - d.min())
        return part[keep] if min_points <= keep.sum() <= 0.8 * len(part) else None
    c0, u = axis
    s = (part - c0) @ u
    span = s.max() - s.min()
    keep = (s >= s.max() - share * span) & (s <= s.max() - skip * span)     # ``skip``: not the last of it
    return part[keep] if keep.sum() >= min_points else None
