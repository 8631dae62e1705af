"""Object-level grounding: table plane removal and Euclidean clustering of an RGB-D frame.

Core module (numpy/scipy, no rclpy). ``segment_frame(depth, color, camera, T_base_camera)``
back-projects the depth into the base frame, estimates the table plane by RANSAC + least
squares (the configured table height only seeds the search), keeps the points above it (and
near-plane points whose colour differs from the table's, so flat thin parts such as a knife
blade survive), clusters them on a voxel grid with connected components, and drops tiny
clusters. Each cluster keeps the flat pixel indices of its points, so image masks follow.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..cellconfig import CameraConfig
from ..scenes.render import backproject
from ..status import GraspNodesError, Status


@dataclass(frozen=True)
class SegmentConfig:
    """Metres unless said. min_height_m: points this far above the plane are object points;
    colour_height_m / colour_dist: points between colour_height_m and min_height_m are kept
    only when their colour differs from the table's by more than colour_dist (0..255 RGB
    distance). voxel_m: clustering voxel (26-connected voxels join). min_points: smaller
    clusters are dropped. max_height_m: points higher above the table are ignored.
    float_lift_m / float_gap_m: a cluster whose lowest point is more than float_lift_m above
    the table rests on nothing; where the target's cluster lacks a requested part, the grounder
    merges such fragments into the nearest resting cluster when the two come within
    float_gap_m and the fragment is small beside it (:func:`merge_floating_fragments`;
    float_gap_m 0 turns it off). split_gap_m: where the target's cluster still lacks a requested
    part, the grounder joins the smaller clusters within split_gap_m of it that are not
    confidently another object (:func:`near_fragments`; 0 turns it off)."""
    ransac_iters: int = 150
    ransac_sample: int = 3000
    plane_inlier_m: float = 0.008
    max_tilt_deg: float = 20.0
    hint_window_m: float = 0.15
    min_height_m: float = 0.010
    colour_height_m: float = 0.002
    colour_dist: float = 45.0
    max_height_m: float = 0.6
    voxel_m: float = 0.006
    min_points: int = 120
    float_lift_m: float = 0.02
    float_gap_m: float = 0.03
    split_gap_m: float = 0.02
    seed: int = 0

    def validate(self) -> "SegmentConfig":
        for k in ("plane_inlier_m", "min_height_m", "voxel_m", "max_height_m", "float_lift_m"):
            if not getattr(self, k) > 0:
                raise ValueError(f"SegmentConfig.{k} must be > 0, got {getattr(self, k)}")
        if not 0 <= self.split_gap_m < 0.5:
            raise ValueError(f"SegmentConfig.split_gap_m must be in [0, 0.5) m, got {self.split_gap_m}")
        if not 0 <= self.float_gap_m < 0.5:
            raise ValueError(f"SegmentConfig.float_gap_m must be in [0, 0.5) m, got {self.float_gap_m}")
        if not 0 <= self.colour_height_m <= self.min_height_m:
            raise ValueError("SegmentConfig.colour_height_m must lie in [0, min_height_m]")
        if self.ransac_iters < 1 or self.ransac_sample < 3 or self.min_points < 1:
            raise ValueError("SegmentConfig ransac_iters, ransac_sample, min_points must be positive")
        return self


@dataclass(eq=False)
class Cluster:
    """One object candidate. points (M,3) float32 base frame, metres; pixels (M,) flat pixel
    indices (row-major) into the image; colors (M,3) uint8."""
    points: np.ndarray
    pixels: np.ndarray
    colors: np.ndarray

    def mask(self, height: int, width: int) -> np.ndarray:
        m = np.zeros(height * width, dtype=bool)
        m[self.pixels] = True
        return m.reshape(height, width)

    @property
    def centroid(self) -> np.ndarray:
        return self.points.mean(0)


@dataclass(eq=False)
class Segmentation:
    """plane: (4,) [n, d] with unit n pointing up and n.p + d = height above the table;
    table_height: plane height at the cluster-free image centre (base z, metres);
    clusters sorted largest first."""
    plane: np.ndarray
    table_height: float
    table_rgb: np.ndarray
    clusters: list[Cluster] = field(default_factory=list)
    n_valid: int = 0


def fit_plane(points: np.ndarray, cfg: SegmentConfig = SegmentConfig(),
              height_hint: float | None = None, rng: np.random.Generator | None = None) -> np.ndarray:
    """RANSAC over near-horizontal planes, refined by least squares on the inliers.
    points (N,3) base frame. Returns (4,) [n, d], n unit with n_z > 0. Raises
    GraspNodesError(NO_DATA) when no plane is found."""
    rng = rng if rng is not None else np.random.default_rng(cfg.seed)
    P = np.asarray(points, dtype=np.float64)
    if height_hint is not None:
        near = np.abs(P[:, 2] - height_hint) < cfg.hint_window_m
        if near.sum() >= 50:
            P = P[near]
    if len(P) < 3:
        raise GraspNodesError(Status.NO_DATA, "too few valid depth points to find the table plane")
    S = P[rng.choice(len(P), min(cfg.ransac_sample, len(P)), replace=False)]
    cos_max = np.cos(np.radians(cfg.max_tilt_deg))
    tri = S[rng.integers(0, len(S), (cfg.ransac_iters, 3))]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nn_ = np.linalg.norm(n, axis=1)
    ok = nn_ > 1e-9
    n[ok] /= nn_[ok, None]
    n *= np.sign(n[:, 2:3] + 1e-12)
    ok &= n[:, 2] > cos_max
    if not ok.any():
        raise GraspNodesError(Status.NO_DATA, "no horizontal table plane found in the depth")
    n, tri = n[ok], tri[ok]
    d = -(n * tri[:, 0]).sum(1)
    dist = np.abs(S @ n.T + d)                        # (S, H)
    score = (dist < cfg.plane_inlier_m).sum(0)
    b = int(np.argmax(score))
    nb, db = n[b], d[b]
    R = P if len(P) <= 20000 else P[rng.choice(len(P), 20000, replace=False)]
    for _ in range(2):                # least-squares refinement on the inliers (3x3 scatter)
        inl = R[np.abs(R @ nb + db) < cfg.plane_inlier_m]
        if len(inl) < 3:
            break
        c = inl.mean(0)
        X = inl - c
        w, V = np.linalg.eigh(X.T @ X)
        nb = V[:, 0] * np.sign(V[2, 0] + 1e-12)
        db = -float(nb @ c)
    return np.array([*nb, db])


def voxel_components(points: np.ndarray, voxel: float) -> np.ndarray:
    """(N,3) -> (N,) int component label: points in 26-connected occupied voxels share one."""
    if len(points) == 0:
        return np.zeros(0, dtype=np.int64)
    v = np.floor(points / voxel).astype(np.int64)
    v -= v.min(0)
    dims = v.max(0) + 3
    key = (v[:, 0] + 1) * dims[1] * dims[2] + (v[:, 1] + 1) * dims[2] + (v[:, 2] + 1)
    ukey, inv = np.unique(key, return_inverse=True)
    rows, cols = [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                off = dx * dims[1] * dims[2] + dy * dims[2] + dz
                if off <= 0:
                    continue
                nb = ukey + off
                j = np.searchsorted(ukey, nb)
                j = np.minimum(j, len(ukey) - 1)
                hit = ukey[j] == nb
                rows.append(np.flatnonzero(hit))
                cols.append(j[hit])
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    g = coo_matrix((np.ones(len(r), dtype=np.int8), (r, c)), shape=(len(ukey), len(ukey)))
    _, lab = connected_components(g, directed=False)
    return lab[inv.ravel()]


def _hull(xy: np.ndarray, grow_m: float):
    """Delaunay of the xy convex hull grown by grow_m, or None (degenerate)."""
    from scipy.spatial import ConvexHull, Delaunay, QhullError
    sub = xy if len(xy) <= 3000 else xy[:: len(xy) // 3000 + 1]
    try:
        hv = sub[ConvexHull(sub).vertices]
        cen = hv.mean(0)
        rad = np.linalg.norm(hv - cen, axis=1, keepdims=True) + 1e-9
        return Delaunay(cen + (hv - cen) * (1.0 + grow_m / rad))
    except (QhullError, ValueError):
        return None


def _join(parts: list[Cluster]) -> Cluster:
    """One cluster of ``parts``' points, pixels and colours, in that order."""
    return Cluster(np.concatenate([p.points for p in parts]), np.concatenate([p.pixels for p in parts]),
                   np.concatenate([p.colors for p in parts]))


def merge_footprint_fragments(clusters: list[Cluster], min_points: int,
                              inside_frac: float = 0.3, grow_m: float = 0.004) -> list[Cluster]:
    """Objects rest on the table with disjoint footprints (at least about 1 cm apart), and
    every surface point projects into its object's footprint, so two clusters whose xy hulls
    overlap are fragments of one object (the near wall of a pan cut off by lost edge pixels)
    and are merged: overlap = more than inside_frac of the smaller one's points inside the
    larger one's hull, or at least 10 % (and 20) of the smaller one's count of the larger
    one's points inside the smaller one's hull. Input sorted largest first."""
    out: list[Cluster] = []
    hulls = []
    for c in clusters:
        xy = c.points[:, :2]
        hc = _hull(xy, grow_m)
        xy = xy[:: max(1, len(xy) // 2000)]        # containment tests on a subsample
        target = None
        for j, h in enumerate(hulls):
            if h is None:
                continue
            if (h.find_simplex(xy) >= 0).mean() > inside_frac:
                target = j
                break
            if hc is not None:
                bxy = out[j].points[:, :2]
                n_in = int((hc.find_simplex(bxy[:: max(1, len(bxy) // 4000)]) >= 0).sum()) \
                    * max(1, len(bxy) // 4000)
                if n_in >= max(20, 0.1 * len(c.points)):
                    target = j
                    break
        if target is None:
            out.append(c)
            hulls.append(hc)
            continue
        out[target] = _join([out[target], c])
        hulls[target] = _hull(out[target].points[:, :2], grow_m)
    return sorted(out, key=lambda c: -len(c.pixels))


def merge_floating_fragments(clusters: list[Cluster], plane: np.ndarray, lift_m: float = 0.02,
                             gap_m: float = 0.03, max_share: float = 0.15) -> list[Cluster]:
    """Every object rests on the table, so a cluster whose lowest point (its 2nd height
    percentile, against depth noise) is more than ``lift_m`` above the ``plane`` rests on
    nothing: it is a piece of an object whose link to the rest was not seen. A kettle's handle
    loop seen over the body from the front is one: the body hides where the loop joins it, and
    the loop comes out as its own cluster 9-30 mm from the body's. Such a fragment is merged
    into the resting cluster nearest to it in 3D when they come within ``gap_m`` and the
    fragment has at most ``max_share`` of that cluster's points. What is left in view of an
    object hidden behind another also floats, but it is a large share of the cluster that
    hides it (60-90 % on development scenes), and is left alone, as are fragments with no
    resting neighbour within ``gap_m``. Input sorted largest first; so is the output."""
    from scipy.spatial import cKDTree
    if gap_m <= 0 or len(clusters) < 2:
        return clusters
    n, d = np.asarray(plane[:3], float), float(plane[3])
    lift = [float(np.percentile(c.points @ n + d, 2)) for c in clusters]
    hosts = [k for k, h in enumerate(lift) if h <= lift_m]
    trees = {k: cKDTree(clusters[k].points) for k in hosts}
    into: dict[int, list[int]] = {}
    for k, h in enumerate(lift):
        if h <= lift_m:
            continue
        f = clusters[k].points
        gaps = [(float(trees[j].query(f, distance_upper_bound=gap_m)[0].min()), j) for j in hosts]
        if gaps:
            gap, j = min(gaps)
            if gap <= gap_m and len(f) <= max_share * len(clusters[j].points):
                into.setdefault(j, []).append(k)
    if not into:
        return clusters
    gone = {k for ks in into.values() for k in ks}
    out = []
    for j, c in enumerate(clusters):
        if j in gone:
            continue
        parts = [c] + [clusters[k] for k in into.get(j, [])]
        out.append(c if len(parts) == 1 else _join(parts))
    return sorted(out, key=lambda c: -len(c.pixels))


def near_fragments(clusters: list[Cluster], target: int, gap_m: float, eligible) -> list[int]:
    """Indices of the clusters smaller than ``clusters[target]`` that come within ``gap_m`` of
    it (nearest points, 3D) and pass ``eligible(k)``. Lost depth pixels along a thin link (a
    pan's handle where it meets the rim, seen edge-on) cut an object in two resting pieces
    12-18 mm apart on development scenes; other objects stand 40 mm or more off (the scenes keep
    footprints apart)."""
    from scipy.spatial import cKDTree
    if gap_m <= 0 or not 0 <= target < len(clusters):
        return []
    tree = cKDTree(clusters[target].points)
    n = len(clusters[target].points)
    out = []
    for k, c in enumerate(clusters):
        if k == target or len(c.points) >= n or not eligible(k):
            continue
        if float(tree.query(c.points, distance_upper_bound=gap_m)[0].min()) <= gap_m:
            out.append(k)
    return out


def join_clusters(clusters: list[Cluster], target: int, others: list[int]) -> Cluster:
    """``clusters[target]`` with ``others`` joined to it (their points, pixels and colours)."""
    return _join([clusters[target]] + [clusters[k] for k in others])


def segment_frame(depth: np.ndarray, color: np.ndarray, camera: CameraConfig,
                  T_base_camera: np.ndarray | None = None, cfg: SegmentConfig = SegmentConfig(),
                  table_height_hint: float | None = None) -> Segmentation:
    """depth (H,W) float32 metres (0 = invalid), color (H,W,3) uint8, camera intrinsics,
    T_base_camera (4,4) (default: the camera config's). Raises GraspNodesError(NO_DATA) when
    the depth has no valid pixel or no table plane."""
    T = np.asarray(camera.T_base_camera if T_base_camera is None else T_base_camera, np.float32)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise ValueError(f"T_base_camera must be a finite (4,4) matrix, got shape {T.shape}")
    pts, idx = backproject(depth, camera, frame="camera", return_index=True)
    pts = pts @ T[:3, :3].T + T[:3, 3]
    if len(pts) == 0:
        raise GraspNodesError(Status.NO_DATA, "depth image has no valid pixel")
    rgb = np.asarray(color, dtype=np.uint8).reshape(-1, 3)[idx]
    rng = np.random.default_rng(cfg.seed)
    plane = fit_plane(pts, cfg, table_height_hint, rng)
    h = pts @ plane[:3].astype(np.float32) + np.float32(plane[3])
    on_table = np.abs(h) < cfg.plane_inlier_m * 0.75
    if on_table.sum() > 20:
        sel = np.flatnonzero(on_table)
        sel = sel[rng.choice(len(sel), min(len(sel), 5000), replace=False)]
        table_rgb = np.median(rgb[sel].astype(np.float32), axis=0)
    else:
        table_rgb = np.full(3, np.nan, np.float32)
    keep = (h > cfg.min_height_m) & (h < cfg.max_height_m)
    if np.all(np.isfinite(table_rgb)):
        band = np.flatnonzero((h > cfg.colour_height_m) & (h <= cfg.min_height_m))
        if len(band):
            dc = np.linalg.norm(rgb[band].astype(np.float32) - table_rgb, axis=1)
            keep[band[dc > cfg.colour_dist]] = True
    k = np.flatnonzero(keep)
    lab = voxel_components(pts[k], cfg.voxel_m)
    clusters = []
    if len(k):
        counts = np.bincount(lab)
        order = np.argsort(lab, kind="stable")
        starts = np.concatenate([[0], np.cumsum(counts)])
        for c in np.argsort(-counts):
            if counts[c] < cfg.min_points:
                break
            members = k[order[starts[c]:starts[c + 1]]]
            clusters.append(Cluster(pts[members], idx[members], rgb[members]))
    clusters = merge_footprint_fragments(clusters, cfg.min_points)
    # table height under the camera's view centre (for a tilted plane: at the cloud centroid xy)
    cxy = pts[:, :2].mean(0)
    zt = float(-(plane[3] + plane[0] * cxy[0] + plane[1] * cxy[1]) / plane[2])
    return Segmentation(plane, zt, table_rgb, clusters, len(pts))
