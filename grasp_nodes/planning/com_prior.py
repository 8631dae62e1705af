"""Where an object's weight sits, from the part the instruction names: a per-category prior.

The single-arm weight order needs the object's centre of mass. Seen from one side, the
footprint centroid of the cloud (:func:`grasp_nodes.grasping.cloud.estimate_com`) is close
for pans, kettles and mugs (a few mm on the library's solids) but 76 mm off for a hammer,
whose steel head outweighs a long handle, and 27 mm for a spatula. Where the requested part is
known, the COM (in the table plane) is better written as a mix of two centroids,

    com_xy = s * centroid(part points) + (1 - s) * centroid(the other points),

with the share ``s`` of the part a property of the category. ``s`` is fitted here by least
squares on the library's training instances (seeds 0-7: surface samples of the true mesh, the
true COM), never on benchmark scenes (their instances have random 31-bit seeds), and written
to config/com_priors.yaml::

    python -m grasp_nodes.planning.com_prior            # rewrites config/com_priors.yaml
"""
from __future__ import annotations

import argparse
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from ..paths import config_dir

__all__ = ["fit_share", "fit_priors", "load_com_priors", "mixed_com", "part_com"]

TRAIN_SEEDS = tuple(range(8))
#: Where the mixed estimate is no better than the footprint centroid it is not written: the
#: parts (cap, lid) on the object's axis, the repeated handles of a pot.
MIN_GAIN_M = 0.005


def fit_share(points: np.ndarray, on_part: np.ndarray, com: np.ndarray) -> float:
    """The share ``s`` that puts ``s * centroid(part) + (1 - s) * centroid(rest)`` nearest to
    ``com`` in the table plane (least squares on one instance); nan when the two centroids meet."""
    h = points[on_part, :2].mean(0)
    r = points[~on_part, :2].mean(0)
    d = h - r
    n = float(d @ d)
    return float((np.asarray(com)[:2] - r) @ d / n) if n > 1e-10 else float("nan")


def fit_priors(categories=None, seeds=TRAIN_SEEDS, samples: int = 20000) -> dict:
    """``{category: {part: share}}`` for each category's single-instance parts, fitted on the
    library's instances ``seeds`` (median over them); kept where the mixed estimate beats the
    footprint centroid by MIN_GAIN_M on those instances."""
    from ..grasping.mesh import mesh_from_object, sample_surface
    from ..objects import CATEGORIES, make_object
    out: dict = {}
    for cat in categories or CATEGORIES:
        fits: dict = {}
        for seed in seeds:
            obj = make_object(cat, seed)
            mesh = mesh_from_object(obj)
            pts, _, f = sample_surface(mesh, samples, np.random.default_rng(seed))
            labels = mesh.face_part[f]
            for name in obj.part_names:
                lab = obj.part_label(name)
                on = labels == lab
                if on.sum() < 50 or (~on).sum() < 50:
                    continue
                if len(np.unique(obj.face_part_instance[obj.face_part == lab])) > 1:
                    continue                    # a repeated part (a pot's two handles)
                fits.setdefault(name, []).append((pts, on, obj.com))
        for name, rows in fits.items():
            shares = [fit_share(p, on, c) for p, on, c in rows]
            s = float(np.nanmedian(shares))
            if not np.isfinite(s):
                continue
            err_mix = np.mean([np.linalg.norm(mixed_com(p, on, s)[:2] - c[:2]) for p, on, c in rows])
            err_foot = np.mean([np.linalg.norm(p[:, :2].mean(0) - c[:2]) for p, on, c in rows])
            if err_foot - err_mix >= MIN_GAIN_M:
                out.setdefault(cat, {})[name] = {"share": round(float(s), 4), "error_mm": round(float(1000 * err_mix), 1),
                                                 "footprint_error_mm": round(float(1000 * err_foot), 1)}
    return out


def mixed_com(cloud: np.ndarray, on_part: np.ndarray, share: float) -> np.ndarray:
    """(3,) the footprint estimate (:func:`grasp_nodes.grasping.cloud.estimate_com`) with its
    table-plane point replaced by ``share * centroid(part) + (1 - share) * centroid(rest)``;
    the footprint estimate itself when the cloud is all part or has none."""
    from ..grasping.cloud import estimate_com
    c = np.asarray(cloud, float)
    com = estimate_com(c)
    if on_part.any() and not on_part.all():
        com[:2] = share * c[on_part, :2].mean(0) + (1.0 - share) * c[~on_part, :2].mean(0)
    return com


def part_com(cloud: np.ndarray, part_points: np.ndarray, share: float, tol: float = 1e-3) -> np.ndarray:
    """(3,) COM of a cloud from the centroids of its part and of the rest (``share`` of the
    part, see the module docstring; :func:`mixed_com`). A cloud point is the part's when a part
    point lies within ``tol``."""
    from scipy.spatial import cKDTree
    c = np.asarray(cloud, float)
    p = np.asarray(part_points, float).reshape(-1, 3)
    on = np.isfinite(cKDTree(p).query(c, distance_upper_bound=tol)[0]) if len(p) else np.zeros(len(c), bool)
    return mixed_com(c, on, share)


@lru_cache(maxsize=4)
def load_com_priors(path: str | None = None) -> dict:
    """``{category: {part: share}}`` from config/com_priors.yaml (empty when absent)."""
    p = Path(path) if path else config_dir() / "com_priors.yaml"
    if not p.exists():
        return {}
    data = yaml.safe_load(p.read_text(encoding="utf-8")) or {}
    return {c: {n: float(v["share"]) for n, v in parts.items()} for c, parts in data.get("categories", {}).items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="fit the per-category part shares of the COM prior")
    ap.add_argument("--out", default=str(config_dir() / "com_priors.yaml"))
    args = ap.parse_args(argv)
    pri = fit_priors()
    doc = {"command": "python -m grasp_nodes.planning.com_prior",
           "fitted_on": f"the object library's instances, seeds {TRAIN_SEEDS[0]}-{TRAIN_SEEDS[-1]} (true meshes and COMs)",
           "categories": pri}
    Path(args.out).write_text("# com_xy = share * centroid(part) + (1 - share) * centroid(rest): "
                              "grasp_nodes/planning/com_prior.py\n" + yaml.safe_dump(doc, sort_keys=True),
                              encoding="utf-8")
    print(yaml.safe_dump(pri, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
