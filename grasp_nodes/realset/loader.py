"""A manifest entry -> ObjectInstance (the class the procedural library returns), so the
paper pipeline and the physics judge take real meshes unchanged.

Order: read each file (positions only), keep the chosen connected component, place it with
its ``pos``/``euler`` (the package's own MJCF placement, source units), scale to metres,
apply the upright rotation, repair every connected component and union them
(:mod:`.geometry`), drop onto z=0 with the footprint's xy bounding-box centre at the
origin, label faces with the entry's rule (:mod:`.labels`), then mass (the manifest's
product mass, or its density x volume), COM and inertia from the closed mesh at uniform
density, and the mesh's convex decomposition as its collision pieces (:mod:`.decompose`)."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ..objects.instance import ObjectInstance
from ..objects.mesh_io import validate_mesh
from ..vocabulary import load_vocabulary
from .fetch import mesh_path
from .geometry import RepairReport, euler_matrix, read_mesh, repair_component, union_components
from .labels import label_mesh
from .manifest import MeshEntry, load_manifest

__all__ = ["build_object", "load_realset_object", "load_realset", "assemble", "instance_from_mesh"]


def _component(m, k: int):
    comps = m.split(only_watertight=False)
    order = sorted(range(len(comps)), key=lambda i: tuple(np.round(comps[i].centroid[:2], 6)))
    if not 0 <= k < len(comps):
        raise ValueError(f"component {k} asked, mesh has {len(comps)}")
    return comps[order[k]]


def assemble(entry: MeshEntry, root: Path | None = None):
    """Placed, scaled, upright source pieces: list of (trimesh, file index)."""
    import trimesh
    pieces = []
    R_up = euler_matrix(entry.upright_euler_deg, degrees=True)
    for i, f in enumerate(entry.files):
        p = mesh_path(entry.package, f.path, root)
        if not p.exists():
            raise FileNotFoundError(f"{p} missing: run `make realset` first")
        m = read_mesh(p)
        if f.component is not None:
            m = _component(m, f.component)
        V = np.asarray(m.vertices) @ euler_matrix(f.euler).T + np.asarray(f.pos)
        V = (V * entry.scale) @ R_up.T
        m = trimesh.Trimesh(V, np.asarray(m.faces), process=False)
        m.merge_vertices()
        for c in m.split(only_watertight=False):
            pieces.append((c, i))
    return pieces


def instance_from_mesh(V, F, category: str, rule: str, *, mass_kg=None, density=None,
                       params=None, decompose=None) -> ObjectInstance:
    """ObjectInstance from a closed upright mesh (metres): rest on z=0, centre the footprint,
    label with ``rule``, mass/COM/inertia at uniform density. Collision pieces: with
    ``decompose`` (a function of the placed V, F returning convex vertex sets,
    :func:`.decompose.convex_decomposition`) those pieces, each labelled with the part of the
    faces it holds (:func:`.decompose.label_pieces`); without, one hull per part instance."""
    import trimesh
    from scipy.spatial import ConvexHull
    V = np.asarray(V, float)
    F = np.asarray(F, np.int64)
    lo, hi = V.min(0), V.max(0)
    shift = -np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2]])
    V = V + shift
    validate_mesh(V, F, f"realset {category}")
    tm = trimesh.Trimesh(V, F, process=False)
    if not tm.is_watertight or not tm.is_winding_consistent:
        raise ValueError("realset mesh is not watertight and consistently wound after repair")
    if tm.volume < 0:
        F = F[:, ::-1].copy()
        tm = trimesh.Trimesh(V, F, process=False)
    vol = float(tm.volume)
    if (mass_kg is None) == (density is None):
        raise ValueError("give exactly one of mass_kg and density")
    rho = float(density) if density is not None else float(mass_kg) / vol
    tm.density = rho
    fp, fpi = label_mesh(rule, V, F, category)
    pieces, ppart, pinst = [], [], []
    if decompose is not None:
        from .decompose import label_pieces
        pieces = [np.asarray(p, float) for p in decompose(V, F)]
        ppart, pinst = label_pieces(pieces, V, F, fp, fpi)
    else:
        for lab, inst in sorted(set(zip(fp.tolist(), fpi.tolist()))):
            pts = V[np.unique(F[(fp == lab) & (fpi == inst)])]
            try:
                pts = pts[ConvexHull(pts).vertices]
            except Exception:  # noqa: BLE001 - a flat patch keeps all its points
                pass
            pieces.append(pts)
            ppart.append(int(lab))
            pinst.append(int(inst))
    parts = load_vocabulary().categories[category].parts
    return ObjectInstance(
        category=category, part_names=tuple(parts), vertices=V, faces=F, face_part=fp,
        face_part_instance=fpi, convex_pieces=pieces, convex_piece_part=ppart,
        convex_piece_instance=pinst, mass=float(tm.mass), com=np.asarray(tm.center_mass),
        inertia=np.asarray(tm.moment_inertia), seed=None,
        params={**(params or {}), "density_kg_m3": rho, "volume_m3": vol,
                "origin_shift": tuple(float(x) for x in shift)})


def build_object(entry: MeshEntry, root: Path | None = None, return_extra: bool = False):
    """The ObjectInstance of one manifest entry (files must be fetched); its collision pieces
    are the mesh's convex decomposition (:mod:`.decompose`, cached under the realset root)."""
    from .decompose import DecompositionError, convex_decomposition
    from .manifest import cache_root
    pieces = assemble(entry, root)
    rep = RepairReport(components=len(pieces))
    fixed = [repair_component(m, rep) for m, _ in pieces]
    m = union_components(fixed, rep)
    cache = (root or cache_root()) / "coacd"
    kw = dict(mass_kg=entry.mass_kg, density=entry.density_kg_m3,
              params={"realset_id": entry.id, "package": entry.package,
                      "files": [f.path for f in entry.files], "repair": rep.summary(),
                      "scale": entry.scale, "upright_euler_deg": entry.upright_euler_deg})
    try:
        obj = instance_from_mesh(m.vertices, m.faces, entry.category, entry.rule,
                                 decompose=lambda V, F: convex_decomposition(V, F, cache), **kw)
        collision = "coacd"
    except DecompositionError as e:
        if "make realset" in str(e):
            raise
        # a mesh CoACD cannot cut keeps one hull per part instance (the Meta-World laptop: two
        # slabs, whose hulls are their shape); the object's params say which it has
        obj = instance_from_mesh(m.vertices, m.faces, entry.category, entry.rule, **kw)
        collision = f"part hulls ({e})"
    obj = dataclasses.replace(obj, params={**obj.params, "collision_pieces": collision})
    if not return_extra:
        return obj
    return obj, rep, pieces


def load_realset_object(mesh_id: str, root: Path | None = None) -> ObjectInstance:
    return build_object(load_manifest().entry(mesh_id), root)


def load_realset(root: Path | None = None) -> dict:
    """{id: ObjectInstance} for every manifest entry."""
    return {e.id: build_object(e, root) for e in load_manifest().meshes}
