"""Validated triangle meshes with batched ray casting (numpy Möller–Trumbore, bounding-box
bucketing; no embree or open3d needed).

``MeshData`` is the one mesh type the grasping modules take. Build it with
:func:`mesh_from_object` (any object with ``vertices`` (V,3) metres, ``faces`` (F,3) and
optionally ``face_part`` (F,)) or :func:`validate_mesh`. Bad input raises ValueError: empty,
non-finite, out-of-range indices, zero-area faces, or (by default) a mesh that is not
watertight (every undirected edge must be shared by exactly two faces).
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

__all__ = ["MeshData", "validate_mesh", "mesh_from_object", "sample_surface"]

AREA_EPS = 1e-12  # m^2; a face smaller than this is degenerate


@dataclass(frozen=True, eq=False)
class MeshData:
    """An immutable, validated triangle mesh in the object frame (metres)."""

    vertices: np.ndarray          # (V,3) float64
    faces: np.ndarray             # (F,3) int64
    face_part: np.ndarray         # (F,) int16 part label (0 where the object has none)
    face_normals: np.ndarray      # (F,3) unit outward normals
    face_areas: np.ndarray        # (F,)
    key: str                      # content hash, used for caches
    _tri_lo: np.ndarray = field(repr=False)     # (F,3) face bounding boxes
    _tri_hi: np.ndarray = field(repr=False)

    @property
    def bounds(self) -> np.ndarray:
        """(2,3) axis-aligned bounds."""
        return np.stack([self.vertices.min(0), self.vertices.max(0)])

    @property
    def characteristic_length(self) -> float:
        """Largest distance of a vertex from the bounding-box centre (torque scale), m."""
        c = self.bounds.mean(0)
        return float(np.linalg.norm(self.vertices - c, axis=1).max())

    def _candidates(self, start, end, groups=None):
        """(ray, face) pairs whose bounding boxes overlap; rays are bucketed by ``groups``
        (R,) ints (default: a voxel hash of the start points) so that the face test runs
        once per bucket."""
        lo = np.minimum(start, end)
        hi = np.maximum(start, end)
        R = len(start)
        if groups is None:
            cell = max(float((hi - lo).max()), 1e-3) * 2
            groups = np.unique(np.floor(start / cell).astype(np.int64), axis=0,
                               return_inverse=True)[1].reshape(-1)
        order = np.argsort(groups, kind="stable")
        g_sorted = np.asarray(groups)[order]
        starts = np.flatnonzero(np.r_[True, g_sorted[1:] != g_sorted[:-1]])
        g_lo = np.minimum.reduceat(lo[order], starts)
        g_hi = np.maximum.reduceat(hi[order], starts)
        sizes = np.diff(np.r_[starts, R])
        tlo, thi = self._tri_lo, self._tri_hi
        ri_all, fi_all = [], []
        chunk = max(1, 4_000_000 // max(len(tlo), 1))
        for c0 in range(0, len(starts), chunk):
            sl = slice(c0, c0 + chunk)
            ov = np.all((g_lo[sl, None, :] <= thi[None]) & (g_hi[sl, None, :] >= tlo[None]), axis=2)
            gi, fi = np.nonzero(ov)
            if len(gi) == 0:
                continue
            gi = gi + c0
            # expand (group, face) to (ray, face)
            rep = sizes[gi]
            offs = np.repeat(starts[gi], rep) + (np.arange(rep.sum()) - np.repeat(np.cumsum(rep) - rep, rep))
            r = order[offs]
            f = np.repeat(fi, rep)
            keep = np.all((lo[r] <= thi[f]) & (hi[r] >= tlo[f]), axis=1)
            ri_all.append(r[keep])
            fi_all.append(f[keep])
        if not ri_all:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        return np.concatenate(ri_all), np.concatenate(fi_all)

    def raycast(self, origins, directions, max_dist, side: str = "any", groups=None):
        """First hit of each ray within ``max_dist``.

        origins, directions: (R,3) (directions normalised here); max_dist scalar or (R,).
        side: 'front' keeps faces whose outward normal opposes the ray (entering the solid),
        'back' faces whose normal follows it (leaving the solid), 'any' both.
        groups: optional (R,) bucket ids of rays that lie close together (e.g. one grasp's
        pad rays); buckets share one bounding-box test against all faces.
        Returns ``(t (R,) float, face (R,) int64)``: distance along the ray and face index,
        ``inf`` and ``-1`` for a miss.
        """
        o = np.asarray(origins, float).reshape(-1, 3)
        d = np.asarray(directions, float).reshape(-1, 3)
        d = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
        R = len(o)
        L = np.broadcast_to(np.asarray(max_dist, float), (R,)).copy()
        t_out = np.full(R, np.inf)
        f_out = np.full(R, -1, np.int64)
        if R == 0:
            return t_out, f_out
        ri, fi = self._candidates(o, o + d * L[:, None], groups)
        if len(ri) == 0:
            return t_out, f_out
        tri = self.vertices[self.faces[fi]]                  # (P,3,3)
        e1 = tri[:, 1] - tri[:, 0]
        e2 = tri[:, 2] - tri[:, 0]
        dd = d[ri]
        p = _cross(dd, e2)
        det = np.einsum("ij,ij->i", e1, p)
        ok = np.abs(det) > 1e-15
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        s = o[ri] - tri[:, 0]
        u = np.einsum("ij,ij->i", s, p) * inv
        q = _cross(s, e1)
        v = np.einsum("ij,ij->i", dd, q) * inv
        t = np.einsum("ij,ij->i", e2, q) * inv
        eps = 1e-9
        hit = ok & (u >= -eps) & (v >= -eps) & (u + v <= 1 + eps) & (t >= 0) & (t <= L[ri])
        if side != "any":
            facing = np.einsum("ij,ij->i", self.face_normals[fi], dd)
            hit &= (facing < 0) if side == "front" else (facing > 0)
        if not hit.any():
            return t_out, f_out
        ri, fi, t = ri[hit], fi[hit], t[hit]
        order = np.lexsort((t, ri))
        ri, fi, t = ri[order], fi[order], t[order]
        first = np.r_[True, ri[1:] != ri[:-1]]
        t_out[ri[first]] = t[first]
        f_out[ri[first]] = fi[first]
        return t_out, f_out

    def contains(self, points) -> np.ndarray:
        """(P,) bool: points inside the closed surface (ray parity along three directions, vote)."""
        pts = np.asarray(points, float).reshape(-1, 3)
        span = float(np.linalg.norm(self.bounds[1] - self.bounds[0])) * 2 + 1e-3
        dirs = np.array([[0.5773, 0.5774, 0.5774], [-0.6247, 0.3123, 0.7160], [0.2673, -0.8018, 0.5345]])
        votes = np.zeros(len(pts), int)
        for dvec in dirs:
            votes += (self._count_hits(pts, dvec, span) % 2 == 1)
        return votes >= 2

    def _count_hits(self, pts, dvec, span):
        counts = np.zeros(len(pts), int)
        o = pts.copy()
        alive = np.ones(len(pts), bool)
        for _ in range(64):
            idx = np.flatnonzero(alive)
            if len(idx) == 0:
                break
            t, f = self.raycast(o[idx], np.broadcast_to(dvec, (len(idx), 3)), span)
            h = f >= 0
            counts[idx[h]] += 1
            o[idx[h]] += dvec * (t[h] + 1e-7)[:, None]
            alive[idx[~h]] = False
        return counts


def _cross(a, b):
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def validate_mesh(vertices, faces, face_part=None, require_watertight: bool = True) -> MeshData:
    """Check a triangle mesh and build :class:`MeshData`; raises ValueError with the reason."""
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
        raise ValueError(f"mesh vertices must be a non-empty (V,3) array, got shape {v.shape}")
    if f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise ValueError(f"mesh faces must be a non-empty (F,3) array, got shape {f.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("mesh vertices contain NaN or inf")
    if not np.issubdtype(f.dtype, np.integer):
        raise ValueError(f"mesh faces must be integer indices, got {f.dtype}")
    f = f.astype(np.int64)
    if f.min() < 0 or f.max() >= len(v):
        raise ValueError(f"mesh face indices out of range [0, {len(v)})")
    tri = v[f]
    cr = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(cr, axis=1)
    bad = int((area2 / 2 < AREA_EPS).sum())
    if bad:
        raise ValueError(f"mesh has {bad} degenerate (zero-area) faces of {len(f)}")
    if require_watertight:
        e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        und = np.sort(e, axis=1)
        _, cnt = np.unique(und, axis=0, return_counts=True)
        if np.any(cnt != 2):
            raise ValueError(f"mesh is not watertight: {int((cnt != 2).sum())} edges are not "
                             "shared by exactly two faces")
        _, dcnt = np.unique(e, axis=0, return_counts=True)
        if np.any(dcnt != 1):
            raise ValueError("mesh faces are not consistently oriented")
    normals = cr / area2[:, None]
    if face_part is None:
        fp = np.zeros(len(f), np.int16)
    else:
        fp = np.asarray(face_part).astype(np.int16).reshape(-1)
        if len(fp) != len(f):
            raise ValueError(f"face_part has {len(fp)} labels for {len(f)} faces")
    # outward orientation: the signed volume must be positive
    vol = float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6)
    if require_watertight and vol < 0:
        f = f[:, ::-1].copy()
        normals = -normals
    eps = 1e-9
    tri_lo, tri_hi = tri.min(1) - eps, tri.max(1) + eps
    h = hashlib.sha1()
    h.update(np.ascontiguousarray(v).tobytes())
    h.update(np.ascontiguousarray(f).tobytes())
    return MeshData(v, f, fp, normals, area2 / 2, h.hexdigest(), tri_lo, tri_hi)


def mesh_from_object(obj, require_watertight: bool = True) -> MeshData:
    """MeshData from an object with ``vertices``, ``faces`` and optional ``face_part``."""
    for attr in ("vertices", "faces"):
        if not hasattr(obj, attr):
            raise ValueError(f"object has no {attr!r}")
    return validate_mesh(obj.vertices, obj.faces, getattr(obj, "face_part", None), require_watertight)


def sample_surface(mesh: MeshData, n: int, rng: np.random.Generator, part: int | None = None):
    """Area-weighted surface samples: ``(points (n,3), normals (n,3), faces (n,))``.

    With ``part`` only faces labelled ``part`` are used; none -> empty arrays.
    """
    cand = np.arange(len(mesh.faces)) if part is None else np.flatnonzero(mesh.face_part == part)
    if len(cand) == 0 or n <= 0:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, np.int64)
    w = mesh.face_areas[cand]
    fidx = cand[rng.choice(len(cand), size=n, p=w / w.sum())]
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    tri = mesh.vertices[mesh.faces[fidx]]
    pts = (1 - s)[:, None] * tri[:, 0] + (s * (1 - r2))[:, None] * tri[:, 1] + (s * r2)[:, None] * tri[:, 2]
    return pts, mesh.face_normals[fidx], fidx
