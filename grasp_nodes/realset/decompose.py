"""The collision geometry the judge gives a real mesh: an approximate convex decomposition.

MuJoCo collides every mesh geom as its convex hull. One hull per part instance (what the
realset gave the judge until session 17) fills a mug's or a moka pot's handle loop, and the
space between a handle and its body: a gripper planned on the true shape, a finger through the
loop, starts inside a piece the real object does not occupy (on the real mugs and the moka pot,
every plan of five that ended ``no_contact`` or ``dropped`` had 10-22 of its 54 finger and pad
sample points inside a piece and 0-4 inside the mesh; the ones that held, none). CoACD
(Wei et al., SIGGRAPH 2022; the ``coacd`` wheel, installed by ``make realset``) cuts the closed
mesh into convex pieces whose concavity is below ``threshold`` (relative to the mesh's bounding
box diagonal); each piece then takes the part (and part instance) of the mesh faces it holds.

The decomposition is computed once per mesh and kept under ``cache/realset/coacd/`` (keyed by
the mesh's vertices, faces and the settings): CoACD takes 30-90 s a mesh on two cores.
"""
from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Callable

import numpy as np

#: CoACD's concavity threshold (its default): on the moka pot and the red coffee mug the finger
#: samples inside the pieces then match those inside the mesh (0-10 against 0-4 of 54).
THRESHOLD = 0.05
SEED = 0
PREPROCESS_MODES = ("off", "auto", "on")     # tried in this order (see _run_coacd)


class DecompositionError(RuntimeError):
    """CoACD gave no decomposition of a mesh (it aborted, or is not installed)."""


_CHILD = """
import sys, numpy as np
import coacd
coacd.set_log_level("error")
z = np.load(sys.argv[1])
parts = coacd.run_coacd(coacd.Mesh(z["V"], z["F"]), threshold=float(sys.argv[3]), seed=int(sys.argv[4]),
                        preprocess_mode=sys.argv[5])
pts = [np.asarray(v, float) for v, _ in parts]
np.savez(sys.argv[2], points=np.concatenate(pts), counts=np.array([len(p) for p in pts]))
"""


def _run_coacd(V: np.ndarray, F: np.ndarray, threshold: float) -> list[np.ndarray]:
    """CoACD in a child process: on some meshes its C++ asserts and aborts the process (the
    Meta-World laptop, in its triangle intersection test), which a child turns into an error
    here. No preprocessing first ("off": the realset's meshes are watertight after repair, and
    CoACD's voxel remesh, "auto", thickened thin walls by 1-4 mm: a 3.3 mm bowl rim became
    5.4 mm, 3.4 mm with "off"), then its own choice ("auto"), then a forced remesh ("on").
    (A child also keeps CoACD's C++ runtime away from open3d's: imported first, CoACD makes a
    later open3d import fail with std::bad_cast.)"""
    import subprocess
    import sys
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = Path(tmp) / "mesh.npz", Path(tmp) / "pieces.npz"
        np.savez(src, V=np.asarray(V, float), F=np.asarray(F, np.int64))
        errors = []
        for mode in PREPROCESS_MODES:
            r = subprocess.run([sys.executable, "-c", _CHILD, str(src), str(dst), str(threshold), str(SEED), mode],
                               capture_output=True, text=True)
            if r.returncode == 0 and dst.exists():
                with np.load(dst) as z:
                    return list(np.split(z["points"], np.cumsum(z["counts"])[:-1]))
            tail = (r.stderr or "").strip().splitlines()[-1:] or [f"exit {r.returncode}"]
            errors.append(f"preprocess {mode}: {tail[0][:200]}")
    if any("No module named 'coacd'" in e for e in errors):
        raise DecompositionError("the realset's collision pieces need the coacd wheel: run `make realset`")
    raise DecompositionError("CoACD failed: " + "; ".join(errors))


def _key(V: np.ndarray, F: np.ndarray, threshold: float) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(V, np.float64).tobytes())
    h.update(np.ascontiguousarray(F, np.int64).tobytes())
    h.update(f"coacd threshold={threshold} seed={SEED} preprocess={','.join(PREPROCESS_MODES)}".encode())
    return h.hexdigest()[:24]


def convex_decomposition(V, F, cache_dir: Path | None, threshold: float = THRESHOLD,
                         run: Callable[[np.ndarray, np.ndarray, float], list] = _run_coacd) -> list[np.ndarray]:
    """Convex pieces (list of (K,3) vertex arrays) of the closed mesh ``V, F``; read from
    ``cache_dir`` when this mesh was decomposed with these settings before, else computed by
    ``run`` and written there (``cache_dir`` None: not cached)."""
    V, F = np.asarray(V, float), np.asarray(F, np.int64)
    path = None if cache_dir is None else Path(cache_dir) / f"{_key(V, F, threshold)}.npz"
    failed = None if path is None else path.with_suffix(".failed")
    if path is not None and path.exists():
        with np.load(path) as z:
            pts, n = z["points"], z["counts"]
        return [p for p in np.split(pts, np.cumsum(n)[:-1])]
    if failed is not None and failed.exists():          # CoACD failed on this mesh before
        raise DecompositionError(failed.read_text())
    try:
        pieces = [np.asarray(p, float).reshape(-1, 3) for p in run(V, F, threshold)]
    except DecompositionError as e:
        if failed is not None and "make realset" not in str(e):
            failed.parent.mkdir(parents=True, exist_ok=True)
            failed.write_text(str(e))
        raise
    if not pieces or any(len(p) < 4 for p in pieces):
        raise ValueError(f"convex decomposition gave {len(pieces)} pieces, some with fewer than 4 vertices")
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, points=np.concatenate(pieces), counts=np.array([len(p) for p in pieces]))
        tmp.replace(path)
    return pieces


def label_pieces(pieces, V, F, face_part, face_instance, tol: float = 1e-3) -> tuple[list[int], list[int]]:
    """(part, part instance) of each convex piece: those of the mesh faces whose centroids lie
    inside it (within ``tol`` of its hull, a face on its surface counts), weighted by face area;
    a piece that holds no centroid takes the faces nearest to it (the least outside)."""
    from scipy.spatial import ConvexHull
    V, F = np.asarray(V, float), np.asarray(F, np.int64)
    fp, fi = np.asarray(face_part, int), np.asarray(face_instance, int)
    tri = V[F]
    cent = tri.mean(1)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    parts, insts = [], []
    for p in pieces:
        eq = ConvexHull(np.asarray(p, float)).equations                 # (H,4): n.x + d <= 0 inside
        out = (cent @ eq[:, :3].T + eq[:, 3]).max(1)                     # how far outside, m
        sel = out <= tol
        if not sel.any():
            sel = out <= out.min() + tol
        u, inv = np.unique(np.stack([fp[sel], fi[sel]], 1), axis=0, return_inverse=True)
        best = u[np.argmax(np.bincount(inv.ravel(), weights=area[sel]))]
        parts.append(int(best[0]))
        insts.append(int(best[1]))
    return parts, insts
