"""Load an external part-labelled mesh (OBJ groups/objects, or any trimesh format) as an
ObjectInstance: validated, rested on its stable pose, optional CoACD convex pieces."""
from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

import numpy as np

from ..vocabulary import load_vocabulary
from .instance import ObjectInstance

COACD_DEFAULTS = dict(threshold=0.05, max_convex_hull=32, preprocess_mode="auto",
                      resolution=2000, mcts_iterations=150, seed=0)


def cache_dir() -> Path:
    """$GRASP_NODES_CACHE/coacd or ~/.cache/grasp_nodes/coacd."""
    root = os.environ.get("GRASP_NODES_CACHE")
    base = Path(root) if root else Path.home() / ".cache" / "grasp_nodes"
    return base / "coacd"


def mesh_hash(vertices: np.ndarray, faces: np.ndarray, extra: str = "") -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(np.round(vertices, 9), dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(faces, dtype=np.int64).tobytes())
    h.update(extra.encode())
    return h.hexdigest()[:32]


def coacd_pieces(vertices: np.ndarray, faces: np.ndarray, **kw) -> list[np.ndarray]:
    """Convex decomposition with coacd, cached on disk by mesh hash + parameters.
    Returns a list of (K,3) float64 hull vertex arrays."""
    params = {**COACD_DEFAULTS, **kw}
    key = mesh_hash(vertices, faces, repr(sorted(params.items())))
    path = cache_dir() / f"{key}.npz"
    if path.exists():
        with np.load(path) as z:
            n = int(z["n"])
            return [z[f"p{i}"].astype(np.float64) for i in range(n)]
    import coacd
    coacd.set_log_level("error")
    parts = coacd.run_coacd(coacd.Mesh(np.asarray(vertices, np.float64),
                                       np.asarray(faces, np.int64)), **params)
    pieces = [np.asarray(v, dtype=np.float64) for v, _ in parts]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp.npz")
    np.savez(tmp, n=len(pieces), **{f"p{i}": p for i, p in enumerate(pieces)})
    os.replace(tmp, path)
    return pieces


def _match_part(name: str, part_names: tuple[str, ...], category: str, part_map: dict | None):
    """Group name -> (part label, instance or None)."""
    if part_map and name in part_map:
        target = part_map[name]
        inst = None
        if isinstance(target, (tuple, list)):
            target, inst = target
        if target not in part_names:
            raise ValueError(f"part_map maps {name!r} to {target!r}, not a part of {category}; "
                             f"valid parts: {', '.join(part_names)}")
        return part_names.index(target), inst
    vocab = load_vocabulary()
    low = name.strip().lower()
    m = re.fullmatch(r"(.*?)[\s._-]*(\d+)", low)
    stem, inst = (m.group(1), int(m.group(2))) if m and m.group(1) else (low, None)
    # trimesh names 'object_group' when both are present: try the last token too
    for cand in (low, stem, low.split("_")[-1], stem.split("_")[-1]):
        if cand in part_names:
            return part_names.index(cand), inst
        for p in part_names:
            if cand in vocab.part_synonyms.get(p, ()):
                return part_names.index(p), inst
    raise ValueError(f"mesh group {name!r} does not name a part of {category}; valid part "
                     f"names: {', '.join(part_names)} (or pass part_map={{{name!r}: part}})")


def validate_mesh(V: np.ndarray, F: np.ndarray, what: str = "mesh") -> None:
    """ValueError for empty, non-finite, degenerate or open meshes."""
    if V.size == 0 or F.size == 0:
        raise ValueError(f"{what} is empty (no vertices or faces)")
    if not np.all(np.isfinite(V)):
        raise ValueError(f"{what} has NaN or infinite vertex coordinates")
    if F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"{what} has face indices outside the vertex array")
    tri = V[F]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    scale = float(np.ptp(V, axis=0).max())
    if scale <= 0:
        raise ValueError(f"{what} has zero extent")
    bad = np.flatnonzero(area <= 1e-12 * scale * scale)
    if bad.size:
        raise ValueError(f"{what} has {bad.size} zero-area (degenerate) faces, e.g. face {bad[0]}")


def load_mesh_object(path, category: str, part_map: dict | None = None, *,
                     density: float = 1000.0, scale: float = 1.0, rest: str = "lowest",
                     convex: str = "parts", coacd_kwargs: dict | None = None) -> ObjectInstance:
    """Read a mesh file (OBJ `g`/`o` groups name the parts; STL/PLY need part_map with the
    file's single geometry name) into an ObjectInstance of `category`.

    part_map: optional {group name: part name or (part name, instance)}; unmapped groups are
    matched to the vocabulary by name ('handle', 'handle_1', 'grip'...). A trailing number
    is the instance of a repeated part (handle_0 / handle_1); otherwise instances count up in
    file order. rest: 'lowest' (the trimesh stable pose with the lowest centre of mass),
    'probable' (the most probable stable pose) or 'keep' (only drop onto z=0).
    convex: 'parts' (one hull per part instance: cheap, crude for hollow parts) or 'coacd'
    (CoACD decomposition, cached on disk by mesh hash; tens of seconds uncached).
    Raises ValueError for unknown categories/parts and non-watertight or degenerate input."""
    import trimesh
    vocab = load_vocabulary()
    if category not in vocab.categories:
        raise ValueError(f"unknown category {category!r}; known: {', '.join(vocab.category_names)}")
    part_names = vocab.categories[category].parts
    path = Path(path)
    if not path.exists():
        raise ValueError(f"mesh file {path} does not exist")
    kw = dict(process=False)
    if path.suffix.lower() == ".obj":
        kw.update(maintain_order=True, group_material=False)
        scene = trimesh.load_scene(path, split_groups=True, **kw)
        if len(scene.geometry) <= 1:
            scene = trimesh.load_scene(path, split_objects=True, **kw)
        if len(scene.geometry) == 1:
            # trimesh names a lone geometry after the file: use the file's own group name
            names = {"g": [], "o": []}
            with open(path, encoding="utf-8", errors="replace") as fh:
                for line in fh:
                    if line[:2] in ("g ", "o "):
                        nm = line[2:].strip()
                        if nm and nm not in names[line[0]]:
                            names[line[0]].append(nm)
            lone = names["g"] if len(names["g"]) == 1 else names["o"]
            if len(lone) == 1:
                (geom,) = scene.geometry.values()
                scene = trimesh.Scene({lone[0]: geom})
    else:
        scene = trimesh.load_scene(path, **kw)
    Vs, Fs, labels, insts = [], [], [], []
    nv = 0
    seen: dict[int, int] = {}
    for node in scene.graph.nodes_geometry:
        T, gname = scene.graph[node]
        g = scene.geometry[gname]
        if not isinstance(g, trimesh.Trimesh) or len(g.faces) == 0:
            continue
        lab, inst = _match_part(str(gname), part_names, category, part_map)
        if inst is None:
            inst = seen.get(lab, -1) + 1
        seen[lab] = max(seen.get(lab, -1), inst)
        v = np.asarray(g.vertices, dtype=np.float64) @ T[:3, :3].T + T[:3, 3]
        Vs.append(v * scale)
        Fs.append(np.asarray(g.faces, dtype=np.int64) + nv)
        nv += len(v)
        labels.append(np.full(len(g.faces), lab, np.int16))
        insts.append(np.full(len(g.faces), inst, np.int16))
    if not Vs:
        raise ValueError(f"{path}: no triangles found")
    V, F = np.concatenate(Vs), np.concatenate(Fs)
    fp, fpi = np.concatenate(labels), np.concatenate(insts)
    validate_mesh(V, F, str(path))
    # weld the per-group vertex copies so the union is one closed surface
    Vq = np.round(V / (1e-9 + 1e-7 * float(np.ptp(V, axis=0).max())))
    _, first, inv = np.unique(Vq, axis=0, return_index=True, return_inverse=True)
    V, F = V[first], inv.reshape(-1)[F]
    tm = trimesh.Trimesh(V, F, process=False)
    if not tm.is_watertight:
        raise ValueError(f"{path} is not watertight (open boundary or non-manifold edges); "
                         "repair it (e.g. manifold3d / trimesh.repair) first")
    if not tm.is_winding_consistent:
        raise ValueError(f"{path} has inconsistent face winding")
    if tm.volume < 0:
        F = F[:, ::-1].copy()
        tm = trimesh.Trimesh(V, F, process=False)
    if tm.volume <= 0:
        raise ValueError(f"{path} encloses no volume")
    for lab in range(len(part_names)):
        if not np.any(fp == lab):
            pass   # external meshes may lack some parts; part_mask is then empty
    # rest pose
    if rest == "keep":
        R = np.eye(4)
    elif rest in ("lowest", "probable"):
        Ts, probs = trimesh.poses.compute_stable_poses(tm, n_samples=1, threshold=0.0)
        if len(Ts) == 0:
            R = np.eye(4)
        elif rest == "probable":
            R = Ts[int(np.argmax(probs))]
        else:
            com = tm.center_mass
            h = [(T[:3, :3] @ com + T[:3, 3])[2] for T in Ts]
            R = Ts[int(np.argmin(h))]
    else:
        raise ValueError(f"rest must be 'lowest', 'probable' or 'keep', got {rest!r}")
    V2 = V @ R[:3, :3].T + R[:3, 3]
    lo, hi = V2.min(0), V2.max(0)
    shift = -np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2]])
    V2 = V2 + shift
    tm2 = trimesh.Trimesh(V2, F, process=False)
    tm2.density = float(density)
    # convex pieces
    pieces, ppart, pinst = [], [], []
    if convex == "coacd":
        raw = coacd_pieces(V, F, **(coacd_kwargs or {}))
        closest = trimesh.proximity.ProximityQuery(tm)
        for p in raw:
            _, _, tri = closest.on_surface(p)
            lab = int(np.bincount(fp[tri]).argmax())
            inst = int(np.bincount(fpi[tri][fp[tri] == lab]).argmax())
            pieces.append(p @ R[:3, :3].T + R[:3, 3] + shift)
            ppart.append(lab)
            pinst.append(inst)
    elif convex == "parts":
        from scipy.spatial import ConvexHull
        for lab, inst in sorted(set(zip(fp.tolist(), fpi.tolist()))):
            pts = V2[np.unique(F[(fp == lab) & (fpi == inst)])]
            try:
                pts = pts[ConvexHull(pts).vertices]
            except Exception:   # flat patch: keep all its points  # noqa: BLE001
                pass
            pieces.append(pts)
            ppart.append(int(lab))
            pinst.append(int(inst))
    else:
        raise ValueError(f"convex must be 'parts' or 'coacd', got {convex!r}")
    return ObjectInstance(
        category=category, part_names=tuple(part_names), vertices=V2, faces=F,
        face_part=fp, face_part_instance=fpi, convex_pieces=pieces, convex_piece_part=ppart,
        convex_piece_instance=pinst, mass=float(tm2.mass), com=np.asarray(tm2.center_mass),
        inertia=np.asarray(tm2.moment_inertia), seed=None,
        params={"source": str(path), "rest": rest, "scale": scale, "density": density,
                "origin_shift": tuple(float(x) for x in shift)})
