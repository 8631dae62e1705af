"""Finger contacts from closing a parallel gripper on a mesh along its closing axis.

Each finger's pad is sampled on a grid of points on its inner face at the open width (grasp
frame, see :mod:`grasp_nodes.gripper`); rays from those points travel inward along the
closing axis (finger 0 at +x moves along -x, finger 1 at -x along +x) for at most the finger
stroke and hit front faces of the mesh. A finger stops at its first hit; the rays that hit
within ``patch_tol`` of that travel form the contact patch (flat faces give a patch, edges a
line, curved surfaces a point). Fingers close independently (force-balanced jaws), so an
off-centre object gets both fingers on it.

Contact normals point INTO the object (the direction the finger pushes). All points and
normals are in the object frame, metres.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..gripper import GripperModel
from .mesh import MeshData

__all__ = ["Contact", "GraspContacts", "close_fingers", "close_fingers_batch", "part_hit"]


@dataclass(frozen=True)
class Contact:
    """One finger's contact with the object."""

    finger: int               # 0 = +x finger, 1 = -x finger
    point: np.ndarray         # (3,) patch centroid on the surface, object frame
    normal: np.ndarray        # (3,) unit, into the object
    face: int                 # face index of the first hit
    part: int                 # semantic part label of that face
    travel: float             # finger travel from the open width to contact, m
    patch_radius: float       # largest distance of a patch point from ``point``, m
    patch_points: np.ndarray  # (P,3) hit points of the patch
    patch_parts: np.ndarray   # (P,) part labels of the patch hits


@dataclass(frozen=True)
class GraspContacts:
    """Both fingers' contacts for one grasp (None where a finger closed on nothing)."""

    contacts: tuple[Contact | None, Contact | None]
    open_width: float
    closed_width: float       # pad gap when both fingers stopped (min_width if they missed)

    @property
    def both(self) -> bool:
        return self.contacts[0] is not None and self.contacts[1] is not None

    @property
    def parts(self) -> tuple[int, int]:
        """Part label under each finger, -1 for no contact."""
        return tuple(-1 if c is None else c.part for c in self.contacts)


def close_fingers_batch(mesh: MeshData, gripper: GripperModel, T_obj_grasp, open_width=None,
                        n_y: int = 4, n_z: int = 4, patch_tol: float = 1.5e-3) -> list[GraspContacts]:
    """Close the fingers at N poses ``T_obj_grasp`` (N,4,4); one ray batch for all of them."""
    Ts = np.asarray(T_obj_grasp, float)
    if Ts.ndim == 2:
        Ts = Ts[None]
    if Ts.ndim != 3 or Ts.shape[1:] != (4, 4):
        raise ValueError(f"T_obj_grasp must be (N,4,4), got {Ts.shape}")
    if not np.all(np.isfinite(Ts)):
        raise ValueError("T_obj_grasp contains NaN or inf")
    w_open = gripper.max_width if open_width is None else float(open_width)
    if not (gripper.min_width <= w_open <= gripper.max_width + 1e-9):
        raise ValueError(f"open_width {w_open} outside [{gripper.min_width}, {gripper.max_width}]")
    N = len(Ts)
    pads = gripper.pad_sample_points(w_open, n_y, n_z)          # (2,S,3) grasp frame
    S = pads.shape[1]
    travel_max = (w_open - gripper.min_width) / 2
    R, t = Ts[:, :3, :3], Ts[:, :3, 3]
    origins = np.einsum("nij,fsj->nfsi", R, pads) + t[:, None, None, :]   # (N,2,S,3)
    dirs = np.empty((N, 2, S, 3))
    dirs[:, 0] = -R[:, None, :, 0]
    dirs[:, 1] = R[:, None, :, 0]
    tt, ff = mesh.raycast(origins.reshape(-1, 3), dirs.reshape(-1, 3), travel_max, side="front",
                          groups=np.repeat(np.arange(2 * N), S))
    tt = tt.reshape(N, 2, S)
    ff = ff.reshape(N, 2, S)
    out = []
    for n in range(N):
        cs = []
        for k in range(2):
            tk, fk = tt[n, k], ff[n, k]
            if not np.isfinite(tk).any():
                cs.append(None)
                continue
            t0 = tk.min()
            sel = np.flatnonzero(tk <= t0 + patch_tol)
            pts = origins[n, k, sel] + dirs[n, k, sel] * tk[sel, None]
            c = pts.mean(0)
            nrm = -mesh.face_normals[fk[sel]].mean(0)
            nn = np.linalg.norm(nrm)
            nrm = nrm / nn if nn > 1e-9 else dirs[n, k, 0]
            first = int(fk[sel[np.argmin(tk[sel])]])
            cs.append(Contact(k, c, nrm, first, int(mesh.face_part[first]), float(t0),
                              float(np.linalg.norm(pts - c, axis=1).max()), pts,
                              mesh.face_part[fk[sel]].copy()))
        trav = [travel_max if c is None else c.travel for c in cs]
        out.append(GraspContacts(tuple(cs), w_open, float(w_open - trav[0] - trav[1])))
    return out


def close_fingers(mesh: MeshData, gripper: GripperModel, T_obj_grasp, open_width=None,
                  n_y: int = 4, n_z: int = 4, patch_tol: float = 1.5e-3) -> GraspContacts:
    """Contacts of one grasp (see :func:`close_fingers_batch`)."""
    return close_fingers_batch(mesh, gripper, np.asarray(T_obj_grasp, float)[None], open_width,
                               n_y, n_z, patch_tol)[0]


def part_hit(contacts: GraspContacts, part_id: int) -> bool:
    """True when both fingers touch the object and both first contacts lie on ``part_id``."""
    return contacts.both and all(c.part == part_id for c in contacts.contacts)
