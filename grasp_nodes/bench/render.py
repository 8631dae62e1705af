"""Benchmark: synthetic RGB-D frame time (colour + depth + labels + D435 noise).

Random scenes (1-5 objects) rendered at the cell camera's resolution on the CPU with
open3d ray casting; scene composition (procedural meshes + placement) timed separately.
"""
from __future__ import annotations

import time

import numpy as np

from ..cellconfig import load_cell_config
from ..scenes import compose_scene, render_frame


def run(quick: bool = False) -> dict:
    n = 10 if quick else 100
    cell = load_cell_config()
    render_frame(compose_scene(10_000, cell=cell), cell.camera)   # warm-up (imports, caches)
    compose_ms, render_ms, n_obj, n_tri = [], [], [], []
    for i in range(n):
        t0 = time.perf_counter()
        sc = compose_scene(i, cell=cell)
        t1 = time.perf_counter()
        render_frame(sc, cell.camera, rng=np.random.default_rng(i), noise=True)
        t2 = time.perf_counter()
        compose_ms.append(1e3 * (t1 - t0))
        render_ms.append(1e3 * (t2 - t1))
        n_obj.append(len(sc.objects))
        n_tri.append(sum(len(o.faces) for o in sc.objects))
    r = np.asarray(render_ms)
    c = np.asarray(compose_ms)
    return {
        "frames": n,
        "width": cell.camera.width,
        "height": cell.camera.height,
        "median_ms": round(float(np.median(r)), 1),
        "p90_ms": round(float(np.percentile(r, 90)), 1),
        "max_ms": round(float(r.max()), 1),
        "compose_median_ms": round(float(np.median(c)), 1),
        "compose_p90_ms": round(float(np.percentile(c, 90)), 1),
        "mean_objects": round(float(np.mean(n_obj)), 2),
        "mean_triangles": int(np.mean(n_tri)),
        "goal_median_ms": 100.0,
    }
