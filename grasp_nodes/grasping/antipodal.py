"""Antipodal grasp sampling on a closed mesh, optionally restricted to one semantic part.

For each surface sample p (outward normal n) a ray is cast from p along -n through the solid
to the face where it leaves (q, normal n_q). The pair is kept when the width |q - p| fits the
gripper (``min_width <= w <= max_width - clearance``) and both contacts lie in their friction
cones: the angle between the closing line and each inward normal is at most ``atan(mu)``.
Each kept pair gives ``n_rotations`` grasps with a uniformly random angle about the closing
axis and a random standoff along -z (contacts between the pad centre and the fingertip side of
the pad), so the pads stay on the contacts.

Poses follow :mod:`grasp_nodes.gripper`: origin between the pads, +z approach, +x closing
axis pointing from q to p (finger 0 at +x lands on p, finger 1 on q).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..gripper import GripperModel
from .mesh import MeshData, sample_surface

__all__ = ["AntipodalGrasps", "sample_antipodal", "frames_about_axis"]


@dataclass(frozen=True)
class AntipodalGrasps:
    """N sampled grasps; typed empty arrays when none was found."""

    poses: np.ndarray       # (N,4,4) T_obj_grasp
    widths: np.ndarray      # (N,) contact distance |p - q|, m
    faces: np.ndarray       # (N,2) int64 face under finger 0 (+x) and finger 1 (-x)
    points: np.ndarray      # (N,2,3) contact points p, q, object frame
    parts: np.ndarray       # (N,2) int16 part label of those faces
    attempts: int           # surface samples drawn

    def __len__(self) -> int:
        return len(self.poses)


def _perpendicular_basis(axis: np.ndarray):
    """``(x, u, v)``: ``axis`` (N,3) normalised and two unit vectors completing a right-handed
    orthonormal frame (x, u, v)."""
    x = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    ref = np.where(np.abs(x[:, 2:3]) < 0.9, np.array([[0, 0, 1.0]]), np.array([[1.0, 0, 0]]))
    u = np.cross(ref, x)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return x, u, np.cross(x, u)


def frames_about_axis(x_axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(N,3,3) rotations with first column ``x_axis`` (N,3) and z rotated by ``angles`` about it."""
    x, u, v = _perpendicular_basis(x_axis)
    z = np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * v
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=2)


def _tilt(d: np.ndarray, angle: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """(N,3) unit vectors ``d`` turned by ``angle`` (N,) towards the direction ``phase`` (N,)
    about them."""
    x, u, v = _perpendicular_basis(d)
    side = np.cos(phase)[:, None] * u + np.sin(phase)[:, None] * v
    return np.cos(angle)[:, None] * x + np.sin(angle)[:, None] * side


def _table_standoff(gripper, R, c, s, table_z, s_max, clearance=1e-3):
    """Raise standoffs ``s`` (M,) so the open gripper's lowest corner clears ``table_z``."""
    corners = []
    for ext, Tb in gripper.collision_boxes():
        u = np.array([[sx, sy, sz] for sx in (-.5, .5) for sy in (-.5, .5) for sz in (-.5, .5)]) * ext
        corners.append(u @ Tb[:3, :3].T + Tb[:3, 3])
    corners = np.concatenate(corners)                                   # (C,3) grasp frame
    zmin = (np.einsum("mj,cj->mc", R[:, 2, :], corners)).min(1) + c[:, 2]   # at s = 0
    down = -R[:, 2, 2]                      # height gained per metre of standoff
    need = (table_z + clearance - zmin) / np.where(down > 1e-6, down, np.nan)
    raise_ok = np.isfinite(need) & (need <= s_max)
    return np.where(raise_ok, np.maximum(s, need), s)


def sample_antipodal(mesh: MeshData, gripper: GripperModel, n: int, seed: int = 0,
                     part: int | None = None, mu: float | None = None, n_rotations: int = 4,
                     clearance: float = 4e-3, standoff: tuple[float, float] | None = None,
                     max_samples: int | None = None,
                     table_z: float | None = None, axis_cone: float = 0.0) -> AntipodalGrasps:
    """Sample up to ``n`` antipodal grasps (deterministic for ``seed``).

    part: restrict the first contact p to faces of that part label (the opposite contact may
    fall anywhere; check ``parts`` or :func:`grasp_nodes.grasping.contacts.part_hit`).
    mu: friction for the cone test (default the gripper's). clearance: opening margin left
    around the contacts (both sides together), m. standoff: (lo, hi) range of the shift of the
    grasp origin along -z, default (0, 0.8 * pad_length/2). max_samples: surface sample budget
    (default 200 n). table_z: when given (object frame, e.g. 0.0 for an object resting on
    the table), each grasp's standoff is raised, within ``pad_length/2``, to the smallest value
    at which the open gripper clears the table by 1 mm; grasps that cannot clear it are kept
    as sampled (a collision check labels them). axis_cone: half-angle (rad) of a cone about
    the inward normal at p within which the closing axis is drawn (uniform in angle; 0: along
    the normal); both contacts must still lie in their friction cones, so it must stay below
    ``atan(mu)``. A tilted axis reaches pinches the normal one cannot, e.g. a thin edge
    pinched by a gripper approaching from above at an angle.
    """
    if n < 0 or n_rotations < 1:
        raise ValueError("n must be >= 0 and n_rotations >= 1")
    rng = np.random.default_rng(seed)
    mu = gripper.friction if mu is None else float(mu)
    cos_max = np.cos(np.arctan(mu))
    if not 0.0 <= axis_cone < np.arctan(mu):
        raise ValueError(f"axis_cone {axis_cone!r} must be in [0, atan(mu) = {np.arctan(mu):.3f})")
    lo_w, hi_w = gripper.min_width, gripper.max_width - clearance
    if hi_w <= lo_w:
        raise ValueError(f"clearance {clearance} leaves no usable opening")
    s_lo, s_hi = standoff if standoff is not None else (0.0, 0.8 * gripper.pad_length / 2)
    budget = 200 * max(n, 1) if max_samples is None else int(max_samples)
    batch = int(np.clip(2 * n, 64, 4096))
    keep_T, keep_w, keep_f, keep_p, attempts = [], [], [], [], 0
    found = 0
    while found < n and attempts < budget:
        k = min(batch, budget - attempts)
        pts, nrm, fp = sample_surface(mesh, k, rng, part)
        attempts += k
        if len(pts) == 0:
            break
        d = -nrm
        if axis_cone > 0:          # tilt the axis off the normal, within the cone
            d = _tilt(d, rng.uniform(0.0, axis_cone, len(d)), rng.uniform(0, 2 * np.pi, len(d)))
        t, fq = mesh.raycast(pts + d * 1e-6, d, gripper.max_width, side="back")
        ok = (fq >= 0) & (t >= lo_w) & (t <= hi_w)
        if not ok.any():
            continue
        pts, d, fp, fq, t = pts[ok], d[ok], fp[ok], fq[ok], t[ok]
        q = pts + d * t[:, None]
        axis = d                                          # p -> q, through the solid
        ok2 = (mesh.face_normals[fq] * axis).sum(1) >= cos_max   # n_q (outward) along the line
        pts, q, fp, fq, t, axis = pts[ok2], q[ok2], fp[ok2], fq[ok2], t[ok2], axis[ok2]
        if len(pts) == 0:
            continue
        m = len(pts) * n_rotations
        rep = np.repeat(np.arange(len(pts)), n_rotations)
        ang = rng.uniform(0, 2 * np.pi, m)
        R = frames_about_axis(-axis[rep], ang)            # +x from q to p
        if table_z is not None:
            # approach from above the table: turn upward approaches half a turn about x
            up = R[:, 2, 2] > 0
            R[up, :, 1:] *= -1
        s = rng.uniform(s_lo, s_hi, m)
        T = np.tile(np.eye(4), (m, 1, 1))
        T[:, :3, :3] = R
        c = (pts[rep] + q[rep]) / 2
        if table_z is not None:
            s = _table_standoff(gripper, R, c, s, float(table_z), gripper.pad_length / 2)
        T[:, :3, 3] = c - R[:, :, 2] * s[:, None]
        keep_T.append(T)
        keep_w.append(t[rep])
        keep_f.append(np.stack([fp[rep], fq[rep]], 1))
        keep_p.append(np.stack([pts[rep], q[rep]], 1))
        found += m
    if not keep_T:
        return AntipodalGrasps(np.zeros((0, 4, 4)), np.zeros(0), np.zeros((0, 2), np.int64),
                               np.zeros((0, 2, 3)), np.zeros((0, 2), np.int16), attempts)
    T = np.concatenate(keep_T)[:n]
    faces = np.concatenate(keep_f)[:n].astype(np.int64)
    return AntipodalGrasps(T, np.concatenate(keep_w)[:n], faces, np.concatenate(keep_p)[:n],
                           mesh.face_part[faces], attempts)
