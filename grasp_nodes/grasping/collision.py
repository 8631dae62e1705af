"""Gripper collision checks with FCL (python-fcl): gripper vs object mesh, table, other gripper.

Poses follow the grasp convention of :mod:`grasp_nodes.gripper`: ``T_obj_grasp`` (4,4) is the
grasp frame in the object frame, the gripper is the box set of
:meth:`GripperModel.collision_boxes` at the given pad opening (pass ``gripper.max_width`` for
the open gripper arriving at the pose). The table is the plane ``z = table_z`` of the object
frame (objects rest on z = 0), solid below.

Signed distances: positive = clearance (m), negative = penetration depth (FCL contact depth
for boxes crossing the surface; for a box wholly inside the solid, minus its distance to
the surface, found from the outward normal of the nearest triangle).
"""
from __future__ import annotations

from collections import OrderedDict

import fcl
import numpy as np

from ..gripper import GripperModel
from .mesh import MeshData

__all__ = ["ObjectBVH", "object_bvh", "check_collision", "check_collision_batch",
           "gripper_gripper_collision", "box_corners"]

_CACHE: "OrderedDict[str, ObjectBVH]" = OrderedDict()
_CACHE_SIZE = 32
_CREQ = fcl.CollisionRequest(num_max_contacts=16, enable_contact=True)
_DREQ = fcl.DistanceRequest(enable_nearest_points=True)
_UNIT_CORNERS = np.array([[sx, sy, sz] for sx in (-.5, .5) for sy in (-.5, .5) for sz in (-.5, .5)])


class ObjectBVH:
    """An FCL BVH (OBBRSS) of one object mesh plus what the signed distance needs."""

    def __init__(self, mesh: MeshData):
        self.mesh = mesh
        bvh = fcl.BVHModel()
        bvh.beginModel(len(mesh.vertices), len(mesh.faces))
        bvh.addSubModel(mesh.vertices, mesh.faces.astype(np.int32))
        bvh.endModel()
        self.geometry = bvh
        self.obj = fcl.CollisionObject(bvh, fcl.Transform())
        self.lo, self.hi = mesh.bounds


def object_bvh(mesh: MeshData) -> ObjectBVH:
    """The BVH of ``mesh``, cached by mesh content (LRU of 32)."""
    bvh = _CACHE.get(mesh.key)
    if bvh is None:
        bvh = ObjectBVH(mesh)
        _CACHE[mesh.key] = bvh
        if len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(mesh.key)
    return bvh


def box_corners(extents, T) -> np.ndarray:
    """(8,3) corners of a box of ``extents`` at pose ``T``."""
    return (_UNIT_CORNERS * np.asarray(extents)) @ T[:3, :3].T + T[:3, 3]


def check_pose(T, name: str = "pose") -> np.ndarray:
    """(4,4) float array of a finite rigid transform, or ValueError naming ``name``."""
    T = np.asarray(T, float)
    if T.shape != (4, 4):
        raise ValueError(f"{name} must be (4,4), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"{name} contains NaN or inf")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-4 or np.linalg.det(R) < 0:
        raise ValueError(f"{name} rotation is not orthonormal and right-handed")
    return T



def _box_signed_distance(bvh: ObjectBVH, box_obj, T_box: np.ndarray, ext: np.ndarray,
                         need_exact: bool) -> float:
    """Signed distance of one placed box to the object mesh."""
    res = fcl.CollisionResult()
    if fcl.collide(bvh.obj, box_obj, _CREQ, res):
        depth = max((c.penetration_depth for c in res.contacts), default=0.0)
        return -max(float(depth), 1e-9)
    if not need_exact:
        return np.inf
    dres = fcl.DistanceResult()
    d = fcl.distance(bvh.obj, box_obj, _DREQ, dres)
    tri = int(dres.b1)
    if 0 <= tri < len(bvh.mesh.faces):
        p_mesh, p_box = dres.nearest_points
        n = bvh.mesh.face_normals[tri]
        # a box wholly inside the solid: its nearest point lies behind the nearest triangle;
        # at edges that normal is ambiguous, so confirm with a point-in-mesh test of the centre
        c = T_box[:3, 3]
        sep = np.asarray(p_box) - p_mesh
        if np.dot(sep, n) < -0.3 * np.linalg.norm(sep) and bvh.mesh.contains(c[None])[0]:
            return -float(d) - 1e-9
    return float(d)


def _place_and_measure(bvh, cache, ext, Tb, exact):
    key = tuple(np.round(ext, 9))
    geom = cache.get(key)
    if geom is None:
        geom = cache[key] = fcl.Box(*ext)
    box_obj = fcl.CollisionObject(geom, fcl.Transform(Tb[:3, :3], Tb[:3, 3]))
    return _box_signed_distance(bvh, box_obj, Tb, ext, exact)


def check_collision_batch(gripper: GripperModel, T_obj_grasp, widths, object_bvh: ObjectBVH,
                          table_z: float | None = None, margin: float = 0.0,
                          with_distance: bool = True):
    """Collision of the gripper at N poses with the object (and the table plane).

    T_obj_grasp: (N,4,4); widths: scalar or (N,) pad openings, m.
    Returns ``(collides (N,) bool, min_signed_distance (N,) float)``; a pose collides when its
    signed distance is below ``margin``. With ``with_distance=False`` and ``margin == 0`` only
    boxes that intersect are measured and the distance of a free pose is ``inf`` (faster);
    a box wholly inside the object is still found (signed distance of boxes centred in the AABB).
    Raises ValueError on malformed poses or widths.
    """
    Ts = np.asarray(T_obj_grasp, float)
    if Ts.ndim == 2:
        Ts = Ts[None]
    if Ts.ndim != 3 or Ts.shape[1:] != (4, 4):
        raise ValueError(f"T_obj_grasp must be (N,4,4), got {Ts.shape}")
    N = len(Ts)
    for T in Ts:
        check_pose(T)
    w = np.broadcast_to(np.asarray(widths, float), (N,))
    margin = float(margin)
    exact = with_distance or margin > 0
    collides = np.zeros(N, bool)
    dist = np.full(N, np.inf)
    fcl_boxes = {}
    lo, hi = object_bvh.lo, object_bvh.hi
    for i in range(N):
        boxes = gripper.collision_boxes(w[i])
        placed = [(ext, Ts[i] @ Tb) for ext, Tb in boxes]
        centres = np.array([Tb[:3, 3] for _, Tb in placed])
        half_diag = np.array([np.linalg.norm(ext) / 2 for ext, _ in placed])
        # lower bound of each box's distance to the mesh: centre-to-AABB minus half diagonal
        gap = np.maximum(np.maximum(lo - centres, centres - hi), 0.0)
        lb = np.linalg.norm(gap, axis=1) - half_diag
        best = np.inf
        if table_z is not None:
            zmin = min(box_corners(ext, Tb)[:, 2].min() for ext, Tb in placed)
            best = zmin - float(table_z)
        if exact:
            for k in np.argsort(lb):
                if lb[k] >= best:
                    break           # no remaining box can come closer
                best = min(best, _place_and_measure(object_bvh, fcl_boxes, *placed[k], True))
        elif best >= 0:
            maybe = [k for k in np.argsort(lb) if lb[k] <= 0]
            free = []
            for k in maybe:
                d = _place_and_measure(object_bvh, fcl_boxes, *placed[k], False)
                if d < 0:
                    best = d
                    break
                free.append(k)
            for k in free if best >= 0 else ():
                # a box wholly inside the solid touches no triangle: signed-distance test
                if np.all(centres[k] > lo) and np.all(centres[k] < hi):
                    d = _place_and_measure(object_bvh, fcl_boxes, *placed[k], True)
                    if d < 0:
                        best = d
                        break
            if best >= 0:
                best = np.inf if table_z is None else best
        dist[i] = best
        collides[i] = best < margin
    return collides, dist


def check_collision(gripper: GripperModel, T_obj_grasp, width, object_bvh: ObjectBVH,
                    table_z: float | None = None, margin: float = 0.0) -> tuple[bool, float]:
    """``(collides, min_signed_distance)`` of the gripper at one pose (see the batch version)."""
    c, d = check_collision_batch(gripper, np.asarray(T_obj_grasp, float)[None], width, object_bvh,
                                 table_z, margin, with_distance=True)
    return bool(c[0]), float(d[0])


def gripper_gripper_collision(gripper_a: GripperModel, T_a, width_a, gripper_b: GripperModel,
                              T_b, width_b, margin: float = 0.01) -> tuple[bool, float]:
    """Two grippers' boxes against each other, poses in one common frame.

    Returns ``(collides, min_distance)``: collides when the boxes come closer than ``margin``
    (a safety margin, m); the distance is negative (penetration depth) when they intersect.
    """
    Ta, Tb = check_pose(T_a), check_pose(T_b)
    objs_a = [fcl.CollisionObject(fcl.Box(*e), fcl.Transform((Ta @ T)[:3, :3], (Ta @ T)[:3, 3]))
              for e, T in gripper_a.collision_boxes(width_a)]
    objs_b = [fcl.CollisionObject(fcl.Box(*e), fcl.Transform((Tb @ T)[:3, :3], (Tb @ T)[:3, 3]))
              for e, T in gripper_b.collision_boxes(width_b)]
    best = np.inf
    for a in objs_a:
        for b in objs_b:
            res = fcl.CollisionResult()
            if fcl.collide(a, b, _CREQ, res):
                depth = max((c.penetration_depth for c in res.contacts), default=0.0)
                best = min(best, -max(float(depth), 1e-9))
            else:
                best = min(best, float(fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult())))
    return bool(best < margin), float(best)
