"""Training data for the grasp energy model: analytic positives and part-labelled clouds.

For each library instance ``make_object(category, seed)`` (object frame: resting on z = 0,
z up) this module samples antipodal grasps (anywhere and on every part), keeps the ones that
pass the analytic checks fast enough for thousands of poses per object:

* CFR: no gripper-object or gripper-table collision with the gripper open (FCL);
* both fingers touch the object when closing, and the two contacts are in force closure;

and stores a surface point cloud (points, part label) with ``n_views`` visibility masks
(partial views seen from random directions of the upper hemisphere, occlusion by ray
casting on the mesh). Simulation labels are kept for evaluation (bench), not for training.

Cache: ``<project>/cache/diffusion/objects/<category>_<seed>.npz``. Everything is in the
object frame, metres; poses are (N,4,4) T_obj_grasp in the grasp convention of
:mod:`grasp_nodes.gripper`.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["ObjectRecord", "TRAIN_SEEDS", "HELDOUT_SEEDS", "cache_dir", "build_record",
           "load_record", "load_records", "visible_mask"]

TRAIN_SEEDS = tuple(range(0, 12))
HELDOUT_SEEDS = tuple(range(1000, 1004))
CLOUD_POINTS = 4096


def cache_dir() -> Path:
    from ..paths import project_root
    return project_root() / "cache" / "diffusion"


@dataclass(frozen=True)
class ObjectRecord:
    category: str
    seed: int
    part_names: tuple[str, ...]
    points: np.ndarray        # (P,3) float32 surface samples, object frame
    point_part: np.ndarray    # (P,) int16 part label
    views: np.ndarray         # (V,P) bool visible from view v
    poses: np.ndarray         # (N,4,4) float32 positive grasps (CFR + both contacts + FC)
    pose_parts: np.ndarray    # (N,2) int16 part under each finger
    widths: np.ndarray        # (N,) float32 closed width
    n_sampled: int            # antipodal grasps checked


def visible_mask(mesh, points, normals, view_dir, max_dist: float = 2.0) -> np.ndarray:
    """(P,) bool: points facing ``view_dir`` (unit, object -> camera) and not occluded."""
    facing = normals @ view_dir > 0.05
    idx = np.flatnonzero(facing)
    out = np.zeros(len(points), bool)
    if len(idx):
        o = points[idx] + view_dir * 1e-4
        t, _ = mesh.raycast(o, np.broadcast_to(view_dir, o.shape), max_dist, side="any")
        out[idx] = ~np.isfinite(t)
    return out


def _view_dirs(rng, n):
    az = rng.uniform(0, 2 * np.pi, n)
    el = rng.uniform(np.deg2rad(15), np.deg2rad(75), n)
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], 1)


def build_record(category: str, seed: int, n_grasps: int = 3200, n_views: int = 8,
                 gripper_name: str = "baxter_electric") -> ObjectRecord:
    """Sample, check and pack one instance (a few seconds on one core)."""
    from ..grasping.antipodal import sample_antipodal
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..grasping.contacts import close_fingers_batch
    from ..grasping.mesh import mesh_from_object, sample_surface
    from ..grasping.quality import grasp_quality
    from ..gripper import load_gripper
    from ..objects import make_object

    g = load_gripper(gripper_name)
    obj = make_object(category, seed)
    mesh = mesh_from_object(obj)
    rs = 7919 * seed + 13
    parts = sorted(set(int(p) for p in np.unique(mesh.face_part)))
    # half anywhere, half spread over the parts so thin parts (handles, caps) are covered
    sets = [sample_antipodal(mesh, g, n_grasps // 2, seed=rs, table_z=0.0)]
    for i, p in enumerate(parts):
        sets.append(sample_antipodal(mesh, g, n_grasps // (2 * len(parts)), seed=rs + 1 + i,
                                     part=p, table_z=0.0))
    poses = np.concatenate([s.poses for s in sets])
    col, _ = check_collision_batch(g, poses, g.max_width, object_bvh(mesh), table_z=0.0,
                                   with_distance=False)
    cand = poses[~col]
    keep, kp, kw = [], [], []
    if len(cand):
        cs = close_fingers_batch(mesh, g, cand)
        for T, c in zip(cand, cs):
            if not c.both:
                continue
            if grasp_quality(c, g.friction, obj.com, mesh.characteristic_length).force_closure:
                keep.append(T)
                kp.append(c.parts)
                kw.append(c.closed_width)
    rng = np.random.default_rng(rs)
    pts, nrm, fidx = sample_surface(mesh, CLOUD_POINTS, rng)
    views = np.stack([visible_mask(mesh, pts, nrm, d) for d in _view_dirs(rng, n_views)])
    return ObjectRecord(category, int(seed), tuple(obj.part_names), pts.astype(np.float32),
                        mesh.face_part[fidx].astype(np.int16), views,
                        np.array(keep, np.float32).reshape(-1, 4, 4),
                        np.array(kp, np.int16).reshape(-1, 2), np.array(kw, np.float32),
                        int(len(poses)))


def _path(category, seed) -> Path:
    return cache_dir() / "objects" / f"{category}_{seed}.npz"


def save_record(r: ObjectRecord) -> Path:
    p = _path(r.category, r.seed)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, category=r.category, seed=r.seed, part_names=np.array(r.part_names),
                        points=r.points, point_part=r.point_part, views=r.views, poses=r.poses,
                        pose_parts=r.pose_parts, widths=r.widths, n_sampled=r.n_sampled)
    os.replace(tmp, p)
    return p


def load_record(category: str, seed: int, build: bool = True) -> ObjectRecord:
    """The cached record, built (and cached) when missing and ``build``."""
    p = _path(category, seed)
    if not p.exists():
        if not build:
            raise FileNotFoundError(f"{p} missing; make it with "
                                    f"`python -m grasp_nodes.diffusion.data`")
        r = build_record(category, seed)
        save_record(r)
        return r
    z = np.load(p)
    return ObjectRecord(str(z["category"]), int(z["seed"]), tuple(str(s) for s in z["part_names"]),
                        z["points"], z["point_part"], z["views"], z["poses"], z["pose_parts"],
                        z["widths"], int(z["n_sampled"]))


def load_records(categories=None, seeds=TRAIN_SEEDS, build: bool = False) -> list[ObjectRecord]:
    """Every cached record of ``categories`` x ``seeds`` (missing ones skipped unless build)."""
    from ..objects import CATEGORIES
    out = []
    for c in categories or CATEGORIES:
        for s in seeds:
            if build or _path(c, s).exists():
                out.append(load_record(c, s, build=build))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="*", default=list(TRAIN_SEEDS) + list(HELDOUT_SEEDS))
    ap.add_argument("--categories", nargs="*", default=None)
    args = ap.parse_args(argv)
    from ..objects import CATEGORIES
    cats = args.categories or list(CATEGORIES)
    t0 = time.perf_counter()
    summary = {}
    for s in args.seeds:            # seed-major: a partial run still covers every category
        for c in cats:
            if _path(c, s).exists():
                continue
            r = load_record(c, s)
            summary[f"{c}_{s}"] = len(r.poses)
            print(f"{c}_{s}: {len(r.poses)}/{r.n_sampled} positives "
                  f"({time.perf_counter() - t0:.0f} s)", flush=True)
    print(json.dumps(dict(n=len(summary), wall_s=round(time.perf_counter() - t0, 1))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
