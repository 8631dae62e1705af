"""Small geometric fixtures shared by unit and node tests."""
from __future__ import annotations

import numpy as np

R_DOWN = np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]])   # grasp frame: approach -z, close along x


def box_cloud(ext=(0.04, 0.30, 0.10), n=6000, seed=0) -> np.ndarray:
    """Points on the surface of a box resting on z = 0, centred in x and y."""
    rng = np.random.default_rng(seed)
    ext = np.asarray(ext)
    pts = rng.uniform(-0.5, 0.5, size=(n, 3)) * ext
    axis = rng.integers(0, 3, n)
    pts[np.arange(n), axis] = np.sign(rng.uniform(-1, 1, n)) * ext[axis] / 2
    pts[:, 2] += ext[2] / 2
    return pts


def top_grasp(y, z=0.08, x=0.0) -> np.ndarray:
    """A top-down grasp (4,4) at (x, y, z) closing along x."""
    T = np.eye(4)
    T[:3, :3] = R_DOWN
    T[:3, 3] = [x, y, z]
    return T


def pose(x_axis, z_axis, origin) -> np.ndarray:
    """A grasp pose (4,4) from its closing axis x, approach axis z and origin."""
    x = np.asarray(x_axis, float)
    z = np.asarray(z_axis, float)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], 1)
    T[:3, 3] = origin
    return T
