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


def split_instances(points: np.ndarray, voxel: float = 0.012) -> list[np.ndarray]:
    """Separate the points of a repeated part (a pot's two handles) into its instances:
    connected components on a voxel grid; when they do not separate into two big pieces,
    2-means along the principal axis. Returns index arrays ordered by base y, +y first
    (instance 0 goes to the left arm)."""
    n = len(points)
    if n == 0:
        return []
    lab = voxel_components(points, voxel)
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
        if gap < 0.02:
            return [np.arange(n)]
        groups = [np.flatnonzero(half), np.flatnonzero(~half)]
    return sorted(groups, key=lambda g: -points[g, 1].mean())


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
