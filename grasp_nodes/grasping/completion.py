"""Completing a single view of a revolved body: the back half the camera does not see.

Mugs, kettles, pans, pots, bottles and basins stand upright on the table with a body that is a
surface of revolution about a vertical axis; one camera sees somewhat less than half of it. A
pad that closes on a mug handle can meet the body behind the handle, a surface the view does not
hold, so the planner's cloud checks pass grasps the real mesh refuses (docs/paper_benchmark.md:
off-part holds, CFR misses).

:func:`revolve_complete` fits the body's vertical axis to the observed points that are not on
the requested part (one common centre, a radius per 1 cm height slice: a linear least-squares
circle fit), accepts the fit only when the points lie on their slice's circle (median radial
residual within ``max(2 mm, 5 % of the radius)``) and the body is seen over at least a quarter
turn, and then adds the body points turned by a quarter, a half and three quarters of a turn
about that axis, every second point of the turned copies kept (the unseen back half is covered
by the half turn and half of each quarter turn: about the seen density). The part (a handle, a spout) is not revolved: it is where it was seen. A body
that is not revolved (a hammer, a keyboard) fails the fit and gets nothing added. With
``ring_slices`` a body whose whole fit fails because some slices are filled discs seen from
above (a pot's lid, a pan's floor, a kettle's top) is fitted on its ring slices alone and only
their wall points are turned. Points are base frame, z up, metres.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["AxisFit", "LoopFit", "complete_loop", "fit_loop", "fit_vertical_axis", "revolve_complete",
           "SLICE_M", "MIN_ARC_RAD"]

SLICE_M = 0.01                 # height slices with their own radius
MIN_SLICE_POINTS = 12          # a slice with fewer points takes no part in the fit
RESIDUAL_ABS_M = 0.002         # accepted median radial residual: max(this, RESIDUAL_REL x radius)
RESIDUAL_REL = 0.05
MIN_ARC_RAD = np.pi / 2        # the body seen over at least this much of a turn
PART_EXCLUDE_M = 0.006         # object points this near a part point are the part's, not the body's
TURNS = (0.5 * np.pi, np.pi, 1.5 * np.pi)
RING_MIN_SLICES = 3            # a body whose full fit fails is fitted again on its ring slices: at least this many
RING_MIN_SHARE = 0.2           # ... holding at least this share of the body's points
KEEP_EVERY = 2                 # of the turned copies' points, every this many kept


@dataclass(frozen=True)
class AxisFit:
    ok: bool
    centre: np.ndarray          # (2,) the axis' x, y
    residual_m: float           # median |distance to the axis - slice radius|
    arc_rad: float              # the observed body's angular extent about the axis
    why: str = ""
    slices: tuple | None = None  # the ring slices' lower heights when only those were fitted (None: all)


def _slice_fit(pts: np.ndarray, ks: np.ndarray, n: int):
    """``(centre (2,), r² per slice (n,), |radial error| per point or None, median error,
    accepted median error)`` of the common-centre least-squares circle fit of points ``pts``
    in slices ``ks`` (0..n-1); the errors are None / inf where a slice has no real radius."""
    A = np.zeros((len(pts), 2 + n))
    A[:, 0], A[:, 1] = 2 * pts[:, 0], 2 * pts[:, 1]
    A[np.arange(len(pts)), 2 + ks] = 1.0
    b = pts[:, 0] ** 2 + pts[:, 1] ** 2
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    c = sol[:2]
    r2 = sol[2:] + c @ c
    if (r2 <= 0).any():
        return c, r2, None, np.inf, 0.0
    radius = np.sqrt(r2)[ks]
    err = np.abs(np.linalg.norm(pts[:, :2] - c, axis=1) - radius)
    return c, r2, err, float(np.median(err)), max(RESIDUAL_ABS_M, RESIDUAL_REL * float(np.median(radius)))


def fit_vertical_axis(body: np.ndarray, ring_slices: bool = False) -> AxisFit:
    """The vertical axis a revolved ``body`` (N,3) would turn about: a common centre with a
    radius per :data:`SLICE_M` slice, fitted by linear least squares on
    ``x² + y² = 2 cx x + 2 cy y + c_k``; ``ok`` when the residual and the seen arc pass.

    With ``ring_slices``: when that fit is no surface of revolution,
    the slices whose own points lie on their circle (the walls) are fitted again alone, at
    least :data:`RING_MIN_SLICES` of them holding :data:`RING_MIN_SHARE` of the points. A slice
    that is a filled disc seen from above (a pot's lid, a pan's or kettle's top or floor) spreads
    its radii from the axis to the wall and fails the whole fit otherwise; ``slices`` then
    names the height slices (``z_min + SLICE_M * k``) the fit holds."""
    body = np.asarray(body, float).reshape(-1, 3)
    none = AxisFit(False, np.zeros(2), np.inf, 0.0)
    if len(body) < 3 * MIN_SLICE_POINTS:
        return AxisFit(False, np.zeros(2), np.inf, 0.0, "too few body points")
    z0 = float(body[:, 2].min())
    k = np.floor((body[:, 2] - z0) / SLICE_M).astype(int)
    counts = np.bincount(k)
    used = np.flatnonzero(counts >= MIN_SLICE_POINTS)
    if len(used) == 0:
        return AxisFit(False, none.centre, np.inf, 0.0, "no slice with enough points")
    sel = np.isin(k, used)
    pts, ks = body[sel], np.searchsorted(used, k[sel])
    c, r2, err, res, tol = _slice_fit(pts, ks, len(used))
    if err is None:
        return AxisFit(False, c, np.inf, 0.0, "a slice has no real radius")
    rings = None
    if res > tol and ring_slices:
        # each slice's own residual: the walls' slices lie on their circles, a disc's do not
        own = np.array([np.median(err[ks == j]) for j in range(len(used))])
        ring = own <= np.maximum(RESIDUAL_ABS_M, RESIDUAL_REL * np.sqrt(r2))
        on = ring[ks]
        if ring.sum() >= RING_MIN_SLICES and on.sum() >= RING_MIN_SHARE * len(body):
            pts, ks = pts[on], np.searchsorted(np.flatnonzero(ring), ks[on])
            c, r2, err, res, tol = _slice_fit(pts, ks, int(ring.sum()))
            if err is None:
                return AxisFit(False, c, np.inf, 0.0, "a slice has no real radius")
            rings = tuple(float(z0 + SLICE_M * j) for j in used[ring])
    ang = np.sort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    arc = float(2 * np.pi - gaps.max())
    if res > tol:
        return AxisFit(False, c, res, arc, "not a surface of revolution")
    if arc < MIN_ARC_RAD:
        return AxisFit(False, c, res, arc, "too little of the body seen")
    return AxisFit(True, c, res, arc, slices=rings)


def revolve_complete(object_points, part_points=None, ring_slices: bool = False) -> tuple[np.ndarray, AxisFit]:
    """``(cloud, fit)``: ``object_points`` (N,3) plus, where the body (the points farther than
    :data:`PART_EXCLUDE_M` from every ``part_points`` point) fits a vertical axis, the body
    turned by :data:`TURNS` about it (every :data:`KEEP_EVERY`-th point of the copies);
    ``object_points`` unchanged otherwise."""
    obj = np.asarray(object_points, float).reshape(-1, 3)
    body = obj
    if part_points is not None and len(part_points):
        d = cKDTree(np.asarray(part_points, float).reshape(-1, 3)).query(obj, distance_upper_bound=PART_EXCLUDE_M)[0]
        body = obj[~np.isfinite(d)]
    fit = fit_vertical_axis(body, ring_slices)
    if not fit.ok:
        return obj, fit
    if fit.slices is not None:
        # only the walls are turned: the points of the ring slices on their slice's circle (a
        # disc turned about its axis adds nothing; a spout or a lid's overhang would be turned
        # into a phantom ring)
        keep = np.zeros(len(body), bool)
        d = np.linalg.norm(body[:, :2] - fit.centre, axis=1)
        for lo in fit.slices:
            m = (body[:, 2] >= lo - 1e-9) & (body[:, 2] < lo + SLICE_M)
            if m.any():
                r = float(np.median(d[m]))
                keep |= m & (np.abs(d - r) <= max(2 * RESIDUAL_ABS_M, 2 * RESIDUAL_REL * r))
        body = body[keep]
    rel = body[:, :2] - fit.centre
    out = []
    for t in TURNS:
        c, s = np.cos(t), np.sin(t)
        xy = rel @ np.array([[c, s], [-s, c]]) + fit.centre
        out.append(np.c_[xy, body[:, 2]])
    return np.concatenate([obj, np.concatenate(out)[::KEEP_EVERY]]), fit


# --- loops: the unseen turn of a handle ------------------------------------------------------
LOOP_MIN_POINTS = 40                 # a region with fewer points is not fitted
LOOP_RADIUS_M = (0.015, 0.12)        # accepted centreline radii
LOOP_MIN_ARC_RAD = np.radians(70.0)  # the loop seen over at least this much of its turn
LOOP_MAX_ARC_RAD = np.radians(330.0)  # seen over more: nothing left to complete
LOOP_RESIDUAL_ABS_M = 0.006          # accepted median |distance to the centre - radius| in the plane:
LOOP_RESIDUAL_REL = 0.2              # max(this, LOOP_RESIDUAL_REL x radius) (a tube's seen band)
LOOP_INNER_REL = 0.5                 # 10th percentile of the points' distances at least this x radius
                                     # (an arc, not a filled disc such as a cap seen from above)
LOOP_TUBE_M = (0.003, 0.015)         # the tube radius, from the seen band's spread, clipped to this
LOOP_STEP_M = 0.003                  # spacing of the added points along the centreline
LOOP_SECTION = 8                     # points around the tube per centreline sample
LOOP_EXTEND_RAD = np.radians(90.0)   # the tube continued this far past each end of the seen arc
LOOP_EXTEND_NO_BODY_RAD = np.radians(30.0)  # ... where the body fits no axis to stop it
LOOP_BODY_CLEAR_M = 0.004            # added points inside the body's radius (plus this) are dropped
LOOP_NEAR_SEEN_M = 0.004             # and those this near a seen point of the object


@dataclass(frozen=True)
class LoopFit:
    ok: bool
    centre: np.ndarray          # (3,) the centreline circle's centre
    normal: np.ndarray          # (3,) unit normal of the loop's plane
    e1: np.ndarray              # (3,) in-plane unit axes: angle 0 along e1, pi/2 along e2
    e2: np.ndarray
    radius: float               # centreline radius (m)
    tube: float                 # tube radius (m)
    gap: tuple                  # (start, end) angles (rad, end > start) of the largest unseen arc
    residual_m: float
    why: str = ""


def _circle2d(q: np.ndarray):
    """Least-squares circle through 2D points: (centre (2,), radius) or None."""
    A = np.c_[2 * q, np.ones(len(q))]
    sol, *_ = np.linalg.lstsq(A, (q ** 2).sum(1), rcond=None)
    r2 = sol[2] + sol[:2] @ sol[:2]
    return (sol[:2], float(np.sqrt(r2))) if r2 > 0 else None


def fit_loop(part_points) -> LoopFit:
    """A circular loop (a mug's, a kettle's or a pot's handle) through a part's seen points:
    the plane (tried: the points' least-spread direction as its normal, a vertical plane along
    their horizontal spread, the horizontal plane; the best circle of those kept), a least-squares
    circle in it, the tube radius from the seen band's spread. ``ok`` when the circle's radius is
    in :data:`LOOP_RADIUS_M`, the points lie on it (median residual within
    ``max(6 mm, 20 % of the radius)``), they form an arc rather than a filled disc, and the arc
    seen spans between :data:`LOOP_MIN_ARC_RAD` and :data:`LOOP_MAX_ARC_RAD`. A straight bar
    (a pan's or a hammer's handle) fits no such circle."""
    pts = np.asarray(part_points, float).reshape(-1, 3)
    z3 = np.zeros(3)
    none = LoopFit(False, z3, z3, z3, z3, 0.0, 0.0, (0.0, 0.0), np.inf)
    if len(pts) < LOOP_MIN_POINTS:
        return LoopFit(**{**none.__dict__, "why": "too few part points"})
    c0 = pts.mean(0)
    d = pts - c0
    vt = np.linalg.svd(d, full_matrices=False)[2]
    h = np.linalg.svd(d[:, :2], full_matrices=False)[2][0]
    normals = [vt[2], np.array([-h[1], h[0], 0.0]), np.array([0.0, 0.0, 1.0])]
    best = None
    for n in normals:
        n = n / np.linalg.norm(n)
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        q = np.c_[d @ e1, d @ e2]
        circ = _circle2d(q)
        if circ is None:
            continue
        cq, R = circ
        rad = np.linalg.norm(q - cq, axis=1)
        res = float(np.median(np.abs(rad - R)))
        if best is None or res < best[0]:
            best = (res, n, e1, e2, cq, R, rad, q)
    if best is None:
        return LoopFit(**{**none.__dict__, "why": "no circle"})
    res, n, e1, e2, cq, R, rad, q = best
    centre = c0 + cq[0] * e1 + cq[1] * e2
    ang = np.sort(np.arctan2(q[:, 1] - cq[1], q[:, 0] - cq[0]))
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    k = int(np.argmax(gaps))
    gap = (float(ang[k]), float(ang[k] + gaps[k]))
    seen = float(2 * np.pi - gaps[k])
    off = d @ n
    tube = float(np.clip(0.5 * max(np.percentile(off, 97.5) - np.percentile(off, 2.5),
                                   np.percentile(rad, 97.5) - np.percentile(rad, 2.5)), *LOOP_TUBE_M))
    fit = LoopFit(True, centre, n, e1, e2, R, tube, gap, res)
    why = ("radius out of range" if not LOOP_RADIUS_M[0] <= R <= LOOP_RADIUS_M[1] else
           "not on a circle" if res > max(LOOP_RESIDUAL_ABS_M, LOOP_RESIDUAL_REL * R) else
           "a filled disc, not an arc" if np.percentile(rad, 10) < LOOP_INNER_REL * R else
           "too little of the loop seen" if seen < LOOP_MIN_ARC_RAD else
           "the loop is seen whole" if seen > LOOP_MAX_ARC_RAD else "")
    return fit if not why else LoopFit(**{**fit.__dict__, "ok": False, "why": why})


def _slice_radii(body: np.ndarray, centre: np.ndarray):
    """(per-point radius, per-point slice index, per-slice median radius, lowest z)."""
    rb = np.linalg.norm(body[:, :2] - centre, axis=1)
    z0 = float(body[:, 2].min())
    kb = np.floor((body[:, 2] - z0) / SLICE_M).astype(int)
    med = np.zeros(kb.max() + 1)
    for k in np.unique(kb):
        med[k] = np.median(rb[kb == k])
    return rb, kb, med, z0


def _trimmed_axis(body: np.ndarray):
    """``(fit, slice radii, lowest z)``: :func:`fit_vertical_axis` of ``body``, refitted once
    without the points far from their slice's median radius (a kettle's spout and lid, a handle's
    unlabelled root) when the first fit fails; the radii are the slices' medians."""
    fit = fit_vertical_axis(body)
    if not fit.ok and np.isfinite(fit.residual_m) and fit.arc_rad >= MIN_ARC_RAD:
        rb, kb, med, _ = _slice_radii(body, fit.centre)
        dev = np.abs(rb - med[kb])
        keep = dev <= max(RESIDUAL_ABS_M, 2.0 * float(np.median(dev)))
        body = body[keep]
        fit = fit_vertical_axis(body)
    if not fit.ok:
        return fit, np.zeros(0), 0.0
    _, _, med, z0 = _slice_radii(body, fit.centre)
    return fit, med, z0


def complete_loop(part_points, object_points=None, table_z: float | None = None,
                  viewpoint=None) -> tuple[np.ndarray, LoopFit]:
    """``(points (K,3), fit)``: the unseen surface of a loop handle (:func:`fit_loop`): a tube
    of the fitted radius along the fitted circle, over the arc the part was seen on and
    :data:`LOOP_EXTEND_RAD` beyond each of its ends (only :data:`LOOP_EXTEND_NO_BODY_RAD` where
    the body fits no vertical axis), less the points inside the object's revolved body (its
    slice's median radius at that height plus :data:`LOOP_BODY_CLEAR_M`), near a seen object
    point or below ``table_z``. The seen points lie on the tube's near half, so the circle is
    moved away from ``viewpoint`` (the camera's origin) by the centroid offset of a half tube,
    4/(3 pi) of its radius. Empty where no loop fits.

    One camera sees the near half of a handle's tube and not the turn under or behind it (a
    kettle's D-shaped handle); the pads that reached around the tube or into the loop met it on
    the true mesh 4-17 mm from every seen point while the cloud checks passed them
    (docs/paper_benchmark.md)."""
    fit = fit_loop(part_points)
    empty = np.zeros((0, 3))
    if not fit.ok:
        return empty, fit
    obj = None if object_points is None or not len(object_points) else np.asarray(object_points, float).reshape(-1, 3)
    axis, rslice, z0 = (None, None, 0.0)
    if obj is not None:
        d = cKDTree(np.asarray(part_points, float).reshape(-1, 3)).query(obj, distance_upper_bound=PART_EXCLUDE_M)[0]
        axis, rslice, z0 = _trimmed_axis(obj[~np.isfinite(d)])
    ext = LOOP_EXTEND_RAD if axis is not None and axis.ok else LOOP_EXTEND_NO_BODY_RAD
    a0, a1 = fit.gap[1] - ext, fit.gap[0] + 2 * np.pi + ext       # the seen arc, widened
    a1 = min(a1, a0 + 2 * np.pi)
    centre = fit.centre.copy()
    if viewpoint is not None:
        v = np.asarray(viewpoint, float) - centre
        if np.linalg.norm(v) > 0:
            centre = centre - (4.0 / (3.0 * np.pi)) * fit.tube * v / np.linalg.norm(v)
    t = np.linspace(a0, a1, max(2, int(np.ceil((a1 - a0) * fit.radius / LOOP_STEP_M)) + 1))
    radial = np.cos(t)[:, None] * fit.e1 + np.sin(t)[:, None] * fit.e2          # (T,3)
    line = centre + fit.radius * radial
    phi = np.linspace(0, 2 * np.pi, LOOP_SECTION, endpoint=False)
    ring = (np.cos(phi)[None, :, None] * radial[:, None, :] + np.sin(phi)[None, :, None] * fit.normal)
    out = (line[:, None, :] + fit.tube * ring).reshape(-1, 3)
    if table_z is not None:
        out = out[out[:, 2] > table_z + 0.001]
    if obj is not None and len(out):
        near = cKDTree(obj).query(out, distance_upper_bound=LOOP_NEAR_SEEN_M)[0]
        out = out[~np.isfinite(near)]
    if axis is not None and axis.ok and len(out):
        rq = np.linalg.norm(out[:, :2] - axis.centre, axis=1)
        kq = np.floor((out[:, 2] - z0) / SLICE_M).astype(int)
        inside = (kq >= 0) & (kq < len(rslice))
        r_body = np.where(inside, rslice[np.clip(kq, 0, len(rslice) - 1)], 0.0)
        out = out[rq > r_body + LOOP_BODY_CLEAR_M]
    return out, fit
