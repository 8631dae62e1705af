"""Constructive solid geometry with part provenance (manifold3d) and convex pieces.

Each part primitive is a manifold3d solid tagged with ``as_original()``; the final union
keeps, per output triangle run, the original id of the primitive it came from, which maps
to (part label, part instance). Convex pieces are produced alongside, from the same
analytic description (a revolved convex profile quad swept over one angular sector of an
n-gon revolve is exactly convex, so those pieces tile the polygonal solid exactly).
"""
from __future__ import annotations

import math

import manifold3d as m3
import numpy as np

M = m3.Manifold
CS = m3.CrossSection


# --- transforms -------------------------------------------------------------------------
def rot_x(deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]], dtype=float)


def rot_y(deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], dtype=float)


def rot_z(deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=float)


def affine(R=None, t=(0.0, 0.0, 0.0)) -> np.ndarray:
    """(3,4) affine [R | t] as manifold3d wants it."""
    A = np.zeros((3, 4))
    A[:, :3] = np.eye(3) if R is None else R
    A[:, 3] = t
    return A


def apply(A: np.ndarray, pts: np.ndarray) -> np.ndarray:
    return pts @ A[:, :3].T + A[:, 3]


def compose(A2: np.ndarray, A1: np.ndarray) -> np.ndarray:
    """A2 after A1."""
    return affine(A2[:, :3] @ A1[:, :3], A2[:, :3] @ A1[:, 3] + A2[:, 3])


# --- primitives (manifold, convex pieces) -------------------------------------------------
class Prim:
    """A solid plus its convex pieces, transformed together."""

    def __init__(self, solid: M, pieces: list[np.ndarray]):
        self.solid = solid
        self.pieces = [np.asarray(p, dtype=float) for p in pieces]

    def transform(self, A: np.ndarray) -> "Prim":
        return Prim(self.solid.transform(A), [apply(A, p) for p in self.pieces])

    def __add__(self, other: "Prim") -> "Prim":
        return Prim(self.solid + other.solid, self.pieces + other.pieces)

    def cut(self, tool: M) -> "Prim":
        """Subtract `tool` from the solid; pieces are kept (clip them separately)."""
        return Prim(self.solid - tool, self.pieces)

    def clip_pieces(self, normal, offset: float) -> "Prim":
        """Keep the part of every piece on the side n.x >= offset (stays convex)."""
        out = []
        for p in self.pieces:
            h = M.hull_points(p).trim_by_plane(tuple(float(x) for x in normal), float(offset))
            if h.num_vert() >= 4 and h.volume() > 1e-12:
                out.append(h.to_mesh64().vert_properties[:, :3].copy())
        return Prim(self.solid, out)


def _verts(m: M) -> np.ndarray:
    return np.asarray(m.to_mesh64().vert_properties[:, :3], dtype=float).copy()


def box(size, center=(0.0, 0.0, 0.0), R=None) -> Prim:
    """Axis-aligned box of `size` centred at `center`, then rotated by R about that centre."""
    s = M.cube(tuple(float(x) for x in size), True)
    p = Prim(s, [_verts(s)])
    return p.transform(affine(R, center))


def hull(points) -> Prim:
    pts = np.asarray(points, dtype=float)
    s = M.hull_points(pts)
    return Prim(s, [_verts(s)])


def cylinder(length: float, r0: float, r1: float | None = None, n: int = 16,
             A: np.ndarray | None = None) -> Prim:
    """Cylinder/frustum along +z from z=0 to z=length, then the affine A."""
    s = M.cylinder(float(length), float(r0), float(r0 if r1 is None else r1), int(n))
    p = Prim(s, [_verts(s)])
    return p.transform(A) if A is not None else p


def extrude(poly2d, z0: float, z1: float) -> Prim:
    """Convex CCW xy polygon extruded between z0 and z1."""
    poly = np.asarray(poly2d, dtype=float)
    s = M.extrude(CS([poly]), float(z1 - z0)).translate((0.0, 0.0, float(z0)))
    return Prim(s, [_verts(s)])


def revolve_pieces(poly_rz: np.ndarray, n: int, degrees: float = 360.0) -> list[np.ndarray]:
    """Convex pieces of the n-segment revolve of a convex (r,z) polygon: one per sector,
    or a single piece when the polygon touches the axis and the revolve is complete."""
    poly = np.asarray(poly_rz, dtype=float)
    r, z = poly[:, 0], poly[:, 1]
    ang = np.radians(np.linspace(0.0, degrees, n + 1))
    if degrees >= 360.0 - 1e-9 and r.min() <= 1e-9:
        a = ang[:-1]
        pts = np.stack([np.outer(np.cos(a), r).ravel(), np.outer(np.sin(a), r).ravel(),
                        np.tile(z, len(a))], axis=1)
        return [np.unique(np.round(pts, 12), axis=0)]
    out = []
    for k in range(n):
        a = ang[k:k + 2]
        pts = np.stack([np.outer(np.cos(a), r).ravel(), np.outer(np.sin(a), r).ravel(),
                        np.tile(z, 2)], axis=1)
        out.append(pts)
    return out


def revolve(profile_rz, convex_parts, n: int, degrees: float = 360.0) -> Prim:
    """Revolve the simple CCW (r,z) polygon `profile_rz` about z with n segments.
    `convex_parts`: convex (r,z) polygons whose union is the profile (for the pieces)."""
    s = M.revolve(CS([np.asarray(profile_rz, dtype=float)]), int(n), float(degrees))
    if s.is_empty() or s.volume() <= 0:
        raise RuntimeError("revolve produced an empty solid (profile must be CCW, r >= 0)")
    pieces = []
    for q in convex_parts:
        pieces += revolve_pieces(q, n, degrees)
    return Prim(s, pieces)


def circle2d(cx: float, cy: float, r: float, n: int = 12) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1)


def arc_tube(R: float, rt: float, start_deg: float, span_deg: float, n: int = 8,
             n_section: int = 10) -> Prim:
    """Tube of radius rt along a circular arc of radius R in the xy plane, centred on the
    origin, from angle start_deg (from +x towards +y) over span_deg."""
    sec = circle2d(R, 0.0, rt, n_section)
    p = revolve(sec, [sec], n, span_deg)
    return p.transform(affine(rot_z(start_deg)))


def segments_for(radius: float, lo: int = 16, hi: int = 32) -> int:
    """Polygon segments for a revolve of this radius (~1.5 cm chords), multiple of 4."""
    n = int(math.ceil(2 * math.pi * radius / 0.015 / 4.0)) * 4
    return int(min(hi, max(lo, n)))


# --- hollow revolved vessels ---------------------------------------------------------------
def hollow_vessel(ro_fn, h_top: float, t: float, tb: float, n: int, K: int = 1,
                  cutter_frac: float = 0.35):
    """Open-top vessel: floor of thickness tb, wall of normal thickness t whose outer
    radius is ro_fn(z) for z in [0, h_top]. Returns (Prim, cutter, ri_fn): cutter is a
    solid filling the cavity and reaching `cutter_frac` of the way into the wall (use it to
    trim attached handles so they never intrude into the cavity; its surface lies inside
    the wall, so it leaves no faces of its own), ri_fn(z) the inner radius."""
    zs = np.linspace(tb, h_top, K + 1)
    dz = 1e-5

    def thick(z):
        slope = (ro_fn(min(z + dz, h_top)) - ro_fn(max(z - dz, 0.0))) / (2 * dz)
        return t * math.sqrt(1.0 + slope * slope)

    ro = np.array([ro_fn(z) for z in zs])
    th = np.array([thick(z) for z in zs])
    ri = ro - th
    if np.any(ri <= 0.002):
        raise ValueError("vessel wall thicker than its radius")
    profile = [(0.0, 0.0), (ro_fn(0.0), 0.0)] + list(zip(ro, zs)) + \
        list(zip(ri[::-1], zs[::-1])) + [(0.0, tb)]
    convex = [np.array([(0.0, 0.0), (ro_fn(0.0), 0.0), (ro[0], tb), (0.0, tb)])]
    for k in range(K):
        convex.append(np.array([(ri[k], zs[k]), (ro[k], zs[k]), (ro[k + 1], zs[k + 1]),
                                (ri[k + 1], zs[k + 1])]))
    prim = revolve(np.array(_dedupe(profile)), convex, n)
    rc = ri + cutter_frac * th
    cut_prof = [(0.0, tb)] + list(zip(rc, zs)) + [(rc[-1], h_top + 0.2), (0.0, h_top + 0.2)]
    cutter = M.revolve(CS([np.array(_dedupe(cut_prof))]), n)

    def ri_fn(z):
        return float(np.interp(z, zs, ri))
    return prim, cutter, ri_fn


def _dedupe(pts):
    out = []
    for p in pts:
        if not out or abs(p[0] - out[-1][0]) > 1e-12 or abs(p[1] - out[-1][1]) > 1e-12:
            out.append(p)
    if abs(out[0][0] - out[-1][0]) < 1e-12 and abs(out[0][1] - out[-1][1]) < 1e-12:
        out.pop()
    return out


# --- assembly with provenance -------------------------------------------------------------
class Assembly:
    """Collects part primitives; build() unions them into one labelled mesh."""

    def __init__(self, part_names: tuple[str, ...]):
        self.part_names = tuple(part_names)
        self.items: list[tuple[Prim, int, int, float]] = []

    def add(self, prim: Prim, part: str, density: float, instance: int = 0) -> None:
        if part not in self.part_names:
            raise ValueError(f"unknown part {part!r}; parts: {self.part_names}")
        self.items.append((prim, self.part_names.index(part), int(instance), float(density)))

    def build(self):
        """-> dict(vertices, faces, face_part, face_part_instance, pieces, piece_part,
        piece_instance, mass, com, inertia), with no re-centring yet."""
        import trimesh
        solids, id_map = [], {}
        masses, coms, inertias = [], [], []
        for prim, part, inst, dens in self.items:
            s = prim.solid.as_original()
            id_map[s.original_id()] = (part, inst)
            solids.append(s)
            mm = s.to_mesh64()
            tm = trimesh.Trimesh(np.asarray(mm.vert_properties[:, :3], dtype=float),
                                 np.asarray(mm.tri_verts, dtype=np.int64), process=False)
            tm.density = dens
            masses.append(float(tm.mass))
            coms.append(np.asarray(tm.center_mass, dtype=float))
            inertias.append(np.asarray(tm.moment_inertia, dtype=float))
        union = M.batch_boolean(solids, m3.OpType.Add) if len(solids) > 1 else solids[0]
        if union.status() != m3.Error.NoError or union.is_empty():
            raise RuntimeError(f"boolean union failed: {union.status()}")
        mesh = union.to_mesh64()
        V = np.asarray(mesh.vert_properties[:, :3], dtype=np.float64).copy()
        Fc = np.asarray(mesh.tri_verts, dtype=np.int64).copy()
        run_idx = np.asarray(mesh.run_index, dtype=np.int64) // 3
        run_ids = np.asarray(mesh.run_original_id, dtype=np.int64)
        fp = np.full(len(Fc), -1, dtype=np.int16)
        fpi = np.zeros(len(Fc), dtype=np.int16)
        for k, oid in enumerate(run_ids):
            if int(oid) not in id_map:
                raise RuntimeError(f"triangle run with unknown original id {oid}")
            part, inst = id_map[int(oid)]
            fp[run_idx[k]:run_idx[k + 1]] = part
            fpi[run_idx[k]:run_idx[k + 1]] = inst
        if np.any(fp < 0):
            raise RuntimeError("unlabelled triangles after union")
        mass = float(np.sum(masses))
        com = np.sum([m * c for m, c in zip(masses, coms)], axis=0) / mass
        inertia = np.zeros((3, 3))
        for m, c, I in zip(masses, coms, inertias):
            d = c - com
            inertia += I + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
        pieces, ppart, pinst = [], [], []
        for prim, part, inst, _ in self.items:
            for p in prim.pieces:
                pieces.append(p)
                ppart.append(part)
                pinst.append(inst)
        return dict(vertices=V, faces=Fc, face_part=fp, face_part_instance=fpi,
                    pieces=pieces, piece_part=ppart, piece_instance=pinst,
                    mass=mass, com=com, inertia=inertia)
