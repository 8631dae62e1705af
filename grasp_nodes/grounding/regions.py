"""Target regions of a grounded object: a named part, one instance of a repeated part, or one
geometric half (split along the principal axis), plus kNN statistical outlier removal.
Core module (numpy/scipy, no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..status import GraspNodesError, Status
from ..vocabulary import Category
from .segment import voxel_components

SPLITS = ("", "half_a", "half_b")


@dataclass(frozen=True)
class RegionRequest:
    """part '' = whole object; split '' | 'half_a' | 'half_b'; part_instance -1 = any
    (mirrors grasp_msgs/msg/RegionSpec)."""
    part: str = ""
    split: str = ""
    part_instance: int = -1


def remove_outliers(points: np.ndarray, k: int = 8, std_ratio: float = 2.0) -> np.ndarray:
    """(N,3) -> (N,) bool keep mask: mean distance to the k nearest neighbours within
    mean + std_ratio * std of all points' (statistical outlier removal)."""
    n = len(points)
    if n <= k + 1:
        return np.ones(n, dtype=bool)
    d, _ = cKDTree(points).query(points, k=k + 1)
    m = d[:, 1:].mean(1)
    return m <= m.mean() + std_ratio * m.std()


def principal_split(points: np.ndarray) -> np.ndarray:
    """(N,3) -> (N,) bool, True for half_a: split at the median along the xy principal axis
    (objects lie on the table), the axis oriented towards base +y (the left arm) or, when it is
    across y, towards +x; a footprint without a clear long axis (eigenvalue ratio < 1.5) is
    split along base y, between the arms. The two halves never overlap."""
    xy = points[:, :2] - points[:, :2].mean(0)
    if len(points) < 2:
        return np.ones(len(points), dtype=bool)
    w, V = np.linalg.eigh(xy.T @ xy)
    a = V[:, 1]
    if w[1] < 1.5 * w[0]:
        # no clear long axis (a round rim, a square tray): split left/right, between the arms
        a = np.array([0.0, 1.0])
    if abs(a[1]) > 0.3:
        a = a * np.sign(a[1])
    else:
        a = a * np.sign(a[0] + 1e-12)
    s = xy @ a
    order = np.argsort(s, kind="stable")
    half = np.zeros(len(points), dtype=bool)
    half[order[len(points) - len(points) // 2:]] = True     # the upper half along a
    return half


#: Components of a repeated part whose centroids lie closer than this are one instance (the two
#: legs of one loop handle seen apart); two instances of the vocabulary's repeated parts (pot
#: and tray handles) sit a body's width apart.
INSTANCE_MERGE_M = 0.08


def _merge_near_components(points: np.ndarray, lab: np.ndarray) -> np.ndarray:
    """Relabel connected components so that those with centroids within
    :data:`INSTANCE_MERGE_M` of each other (transitively) share a label (0..K-1)."""
    k = int(lab.max()) + 1 if len(lab) else 0
    if k < 2:
        return lab
    cent = np.stack([points[lab == i].mean(0) for i in range(k)])
    parent = list(range(k))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i
    for i, j in cKDTree(cent).query_pairs(INSTANCE_MERGE_M):
        parent[root(i)] = root(j)
    roots = np.array([root(i) for i in range(k)])
    return np.unique(roots, return_inverse=True)[1][lab]


def split_instances(points: np.ndarray, voxel: float = 0.012) -> list[np.ndarray]:
    """Separate the points of a repeated part (a pot's two handles) into its instances:
    connected components on a voxel grid; when they do not separate into two big pieces,
    2-means along the principal axis. Returns index arrays ordered by base y, +y first
    (instance 0 goes to the left arm)."""
    n = len(points)
    if n == 0:
        return []
    lab = _merge_near_components(points, voxel_components(points, voxel))
    counts = np.bincount(lab)
    big = np.flatnonzero(counts >= max(10, 0.05 * n))   # a far handle is often small in view
    if len(big) >= 2:
        groups = [np.flatnonzero(lab == c) for c in big[np.argsort(-counts[big])][:2]]
    else:
        half = principal_split(points)
        # only a real gap between the halves makes them two instances
        sa, sb = points[half], points[~half]
        if len(sa) and len(sb):
            gap = cKDTree(sa).query(sb, k=1)[0].min()
        else:
            gap = 0.0
        if gap < 0.02 or np.linalg.norm(sa.mean(0) - sb.mean(0)) < INSTANCE_MERGE_M:
            return [np.arange(n)]
        groups = [np.flatnonzero(half), np.flatnonzero(~half)]
    return sorted(groups, key=lambda g: -points[g, 1].mean())


def fit_circle(xy: np.ndarray, refits: int = 2) -> tuple[np.ndarray, float, float]:
    """Least-squares circle through (N,2) points (algebraic fit), refitted ``refits`` times
    without the points off it by more than max(3 rms, 2 mm) (a handle labelled as body):
    ``(centre (2,), radius, rms radial residual of the kept points)``. The visible arc of a
    revolved body's side gives its axis."""
    xy = np.asarray(xy, float)
    if len(xy) < 3:
        raise ValueError(f"a circle needs at least 3 points, got {len(xy)}")
    keep = np.ones(len(xy), bool)
    for it in range(refits + 1):
        P = xy[keep]
        sol = np.linalg.lstsq(np.c_[2.0 * P, np.ones(len(P))], (P ** 2).sum(1), rcond=None)[0]
        c = sol[:2]
        r = float(np.sqrt(max(sol[2] + c @ c, 0.0)))
        res = np.abs(np.linalg.norm(xy - c, axis=1) - r)
        rms = float(np.sqrt(np.mean(res[keep] ** 2)))
        if it < refits:
            nxt = res <= max(3.0 * rms, 0.002)
            if nxt.sum() < 3 or np.array_equal(nxt, keep):
                break
            keep = nxt
    return c, r, rms


#: Completion of a repeated part by symmetry: the body's circle fit must be this tight (m), the
#: visible instance this far off the axis (fraction of the radius), and a mirrored point counts
#: as observed within this distance of an object point (m).
SYMMETRY_MAX_RMS, SYMMETRY_MIN_OFFSET, SYMMETRY_TOL = 0.005, 0.5, 0.005


def complete_repeated_part(points: np.ndarray, labels: np.ndarray, part_space: tuple[str, ...],
                           category: Category, part: str) -> tuple[np.ndarray, np.ndarray]:
    """Infer the unseen instance of a repeated part (a pot's second handle) from the body's
    rotational symmetry, when the labels show only one: the body (its ``body`` points, else
    every point not of the part) is fitted with a circle about a vertical axis, and the visible
    instance is turned half a turn about that axis. Object points the turned instance lands on
    are relabelled as the part (a handle the part network called body); turned points with no
    object point near them (the handle hidden or cut from the view) are returned as inferred
    points. Returns ``(labels (N,), inferred points (K,3))``; nothing changes when the part is
    not repeated, shows two instances already, or the body is not round (fit residual above
    :data:`SYMMETRY_MAX_RMS`)."""
    none = labels, np.zeros((0, 3), points.dtype)
    if part not in category.repeated or part not in part_space:
        return none
    pi = part_space.index(part)
    idx = np.flatnonzero(labels == pi)
    if len(idx) < 3 or len(split_instances(points[idx])) >= 2:
        return none
    body = labels == part_space.index("body") if "body" in category.parts else labels != pi
    if body.sum() < 50:
        return none
    c, r, rms = fit_circle(points[body, :2])
    vis = points[idx]
    if rms > SYMMETRY_MAX_RMS or np.linalg.norm(vis[:, :2].mean(0) - c) < SYMMETRY_MIN_OFFSET * r:
        return none
    turned = vis.copy()
    turned[:, :2] = 2.0 * c - vis[:, :2]
    tree = cKDTree(points)
    d, _ = tree.query(turned)
    seen = np.unique(np.concatenate([np.asarray(n, np.int64) for n in
                                     tree.query_ball_point(turned[d <= SYMMETRY_TOL], SYMMETRY_TOL)]
                                    + [np.zeros(0, np.int64)]))
    out = labels.copy()
    out[seen] = pi
    return out, turned[d > SYMMETRY_TOL]


def complete_for_requests(points: np.ndarray, labels: np.ndarray, part_space: tuple[str, ...],
                          category: Category, requests) -> tuple[np.ndarray, np.ndarray, int]:
    """:func:`complete_repeated_part` for every repeated part that ``requests`` (RegionRequest)
    split between two arms: ``(points (N+K,3), labels (N+K,), K)``, the inferred points
    appended after the observed ones, labelled as their part."""
    parts = {r.part for r in requests if r.part and r.split and r.part_instance < 0}
    added = []
    for part in sorted(parts):
        labels, extra = complete_repeated_part(points, labels, part_space, category, part)
        if len(extra):
            added.append((extra, part_space.index(part)))
    if not added:
        return points, labels, 0
    extra = np.vstack([e for e, _ in added]).astype(points.dtype)
    return (np.vstack([points, extra]),
            np.concatenate([labels] + [np.full(len(e), k, labels.dtype) for e, k in added]), len(extra))


def region_indices(points: np.ndarray, labels: np.ndarray, part_space: tuple[str, ...],
                   category: Category, req: RegionRequest, min_points: int = 15) -> np.ndarray:
    """Indices (into `points`, the object's points with global part `labels`) of one region.
    Raises GraspNodesError(NO_PART) when the category has no such part, the part is not
    visible, or the requested instance is missing; INVALID_REQUEST for a bad split."""
    if req.split not in SPLITS:
        raise GraspNodesError(Status.INVALID_REQUEST, f"split must be one of '', 'half_a', "
                              f"'half_b', got '{req.split}'")
    if req.part:
        if req.part not in category.parts:
            raise GraspNodesError(Status.NO_PART, f"a {category.name} has no part '{req.part}'; "
                                  f"its parts are: {', '.join(category.parts)}")
        idx = np.flatnonzero(labels == part_space.index(req.part))
        if len(idx) < min_points:
            raise GraspNodesError(Status.NO_PART, f"the {category.name}'s {req.part} is not visible "
                                  f"({len(idx)} points)")
        if req.part_instance >= 0:
            groups = split_instances(points[idx]) if req.part in category.repeated else [np.arange(len(idx))]
            if req.part_instance >= len(groups):
                raise GraspNodesError(Status.NO_PART, f"{category.name} {req.part} instance "
                                      f"{req.part_instance} is not visible ({len(groups)} seen)")
            idx = idx[groups[req.part_instance]]
    else:
        idx = np.arange(len(points))
        if req.part_instance >= 0:
            raise GraspNodesError(Status.INVALID_REQUEST, "part_instance needs a part name")
    if req.split:
        if req.part and req.part in category.repeated and req.part_instance < 0:
            groups = split_instances(points[idx])
            if len(groups) >= 2:        # the two handles are the two halves
                g = groups[0] if req.split == "half_a" else groups[1]
                return idx[g]
        half = principal_split(points[idx])
        idx = idx[half] if req.split == "half_a" else idx[~half]
        if len(idx) < max(3, min_points // 2):
            raise GraspNodesError(Status.NO_PART, f"{req.split} of {req.part or 'the object'} has "
                                  f"too few points ({len(idx)})")
    return idx
