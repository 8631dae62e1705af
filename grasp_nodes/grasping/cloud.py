"""Gripper geometry on an observed point cloud: the one home of what the generator
(:mod:`grasp_nodes.diffusion.sampler`), the pair selector and single-arm screen
(:mod:`grasp_nodes.planning`) and the cloud antipodal baseline
(:mod:`grasp_nodes.grasping.cloud_antipodal`) compute on what the robot sees.

- :func:`prepare_cloud` validates an (N,3) cloud and reduces it (raising :class:`CloudError`
  subclasses), :func:`part_on_object` checks that a part cloud lies on its object cloud;
- :func:`grasp_widths` is the opening that clears the points between the pads,
  :func:`part_contact_mask` whether both finger contacts lie on the part;
- :func:`cloud_contacts` finds the two finger contacts (PCA normals) when closing, and
  :func:`cloud_force_closure` grades them (Ferrari-Canny epsilon about the cloud's centroid,
  on :func:`cloud_wrenches`);
- :func:`cloud_collision_free` tests the palm, finger and pad boxes against the cloud (and a
  table plane).

Poses are T_frame_grasp (grasp frame of :mod:`grasp_nodes.gripper`: +z approach, x closing)
in the frame of the cloud; lengths in metres. numpy/scipy only (no torch, no ROS).
"""
from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass
from itertools import chain

import numpy as np
from scipy.spatial import cKDTree

from ..gripper import GripperModel
from .quality import contact_wrenches, force_closure

__all__ = ["CloudError", "EmptyCloudError", "NonFiniteCloudError", "PartNotOnObjectError",
           "MIN_POINTS", "MIN_PART_POINTS", "MAX_POINTS", "PAD_INSET", "prepare_cloud",
           "part_on_object", "median_spacing", "grasp_widths", "part_contact_mask", "part_pure_mask",
           "CloudContacts", "cloud_contacts", "wrench_frame", "cloud_wrenches",
           "cloud_force_closure",
           "flat_neighbours", "gripper_box_layout", "gripper_boxes_free", "cloud_collision_free"]


class CloudError(ValueError):
    """Bad input cloud; ``status_name`` names the grasp_nodes.status.Status it maps to."""
    status_name = "INVALID_REQUEST"


class EmptyCloudError(CloudError):
    status_name = "NO_DATA"


class NonFiniteCloudError(CloudError):
    status_name = "INVALID_REQUEST"


class PartNotOnObjectError(CloudError):
    status_name = "NO_PART"


# defaults of prepare_cloud: the generator's network input
MIN_POINTS = 50            # object clouds
MIN_PART_POINTS = 16       # part clouds: a far handle seen at 640x480 can be a few dozen points
MAX_POINTS = 1024          # clouds are reduced to this many points (voxel grid + random pick)


def prepare_cloud(cloud, name: str, rng: np.random.Generator, n: int = MAX_POINTS,
                  voxel: float = 0.004, min_points: int = MIN_POINTS) -> np.ndarray:
    """Validate an (N,3) metre cloud and reduce it to at most ``n`` points (float32).

    Large clouds are first randomly thinned to 50k points (bounds the time of a
    million-point cloud to ~tens of ms), then voxel-downsampled, then randomly subsampled."""
    a = np.asarray(cloud)
    if a.ndim != 2 or a.shape[-1] != 3:
        raise CloudError(f"{name} must be (N,3), got shape {a.shape}")
    if not np.issubdtype(a.dtype, np.number):
        raise CloudError(f"{name} must be numeric, got {a.dtype}")
    a = a.astype(np.float32, copy=False)
    if not np.isfinite(a).all():
        raise NonFiniteCloudError(f"{name} contains NaN or inf")
    if len(a) < min_points:
        raise EmptyCloudError(f"{name} has {len(a)} points, need at least {min_points}")
    if np.abs(a).max() > 100:
        raise CloudError(f"{name} has coordinates beyond 100 m: not metres?")
    if len(a) > 50000:
        a = a[rng.choice(len(a), 50000, replace=False)]
    if len(a) > n:
        key = np.floor(a / voxel).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        if len(first) >= n:
            a = a[first]
        a = a[rng.choice(len(a), n, replace=False)]
    return a


def part_on_object(obj: np.ndarray, part: np.ndarray, tol: float = 0.01):
    """(distance (M,), index (M,)) of each part point's nearest object point within ``tol``
    (inf / len(obj) beyond it); raises PartNotOnObjectError when no part point is that near."""
    d, j = cKDTree(obj).query(part, distance_upper_bound=tol)
    if not np.isfinite(d).any():
        raise PartNotOnObjectError(f"no point of the part cloud lies within {tol * 100:g} cm "
                                   "of the object cloud")
    return d, j


_INDEX_CACHE: OrderedDict = OrderedDict()
_INDEX_CACHE_SIZE = 4
_INDEX_LOCK = threading.Lock()


def content_key(a) -> bytes:
    """A key of an array's content (digest of its bytes, and its shape): what a memo keys on
    instead of id(), which a freed array's successor can reuse."""
    a = np.ascontiguousarray(a)
    return hashlib.blake2b(a.tobytes(), digest_size=16).digest() + bytes(str(a.shape), "ascii")


def cloud_index(cloud: np.ndarray) -> tuple[cKDTree, float]:
    """(KD-tree, median nearest-neighbour spacing in m) of a cloud, memoised by its content:
    one plan asks for the same object cloud's index in generation, centring, the screen and pair
    selection, and one build (about 30 ms for 40k points) serves them all. The key is a digest
    of the points (a changed cloud is a new entry); the last few clouds are kept."""
    pts = np.asarray(cloud, float).reshape(-1, 3)
    key = content_key(pts)
    with _INDEX_LOCK:
        hit = _INDEX_CACHE.get(key)
        if hit is not None:
            _INDEX_CACHE.move_to_end(key)
            return hit
    pts = pts.copy()                 # the tree holds its own points, whatever the caller does later
    tree = cKDTree(pts)
    spacing = float(np.median(tree.query(pts, k=2)[0][:, 1])) if len(pts) >= 2 else 0.0
    with _INDEX_LOCK:
        _INDEX_CACHE[key] = (tree, spacing)
        while len(_INDEX_CACHE) > _INDEX_CACHE_SIZE:
            _INDEX_CACHE.popitem(last=False)
    return tree, spacing


def median_spacing(cloud: np.ndarray) -> float:
    """Median distance from each point to its nearest neighbour, m (0 for fewer than 2)."""
    return cloud_index(cloud)[1]


def _closing_region(poses, cloud, gripper, margin=None):
    """(N,P,3) cloud in each grasp frame and (N,P) mask of points between the open pads."""
    margin = REGION_MARGIN if margin is None else margin
    R, t = poses[:, :3, :3], poses[:, :3, 3]
    loc = np.einsum("nji,npj->npi", R, cloud[None] - t[:, None])
    inside = ((np.abs(loc[..., 0]) < gripper.max_width / 2)
              & (np.abs(loc[..., 1]) < gripper.pad_width / 2 + margin)
              & (np.abs(loc[..., 2]) < gripper.pad_length / 2))
    return loc, inside


def grasp_widths(poses: np.ndarray, cloud: np.ndarray, gripper, clearance: float = 0.005) -> np.ndarray:
    """(N,) finger opening before closing: wide enough that both pads clear the cloud points
    between them (symmetric about the grasp centre, plus ``clearance`` per side), clamped to
    [min_width, max_width]; max_width where no point is between the pads."""
    poses = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    if len(poses) == 0:
        return np.zeros(0)
    if len(poses) * len(cloud) > _DENSE_LIMIT:
        # many grasps or a large cloud: each grasp sees only the points within the closing
        # region's bounding sphere, the same answer without the (N,P) array
        tree = cloud_index(cloud)[0]
        r = float(np.linalg.norm([gripper.max_width / 2, gripper.pad_width / 2 + REGION_MARGIN,
                                  gripper.pad_length / 2]))
        near = tree.query_ball_point(poses[:, :3, 3], r)
        return np.array([grasp_widths(T[None], cloud[idx], gripper, clearance)[0] if idx
                         else gripper.max_width for T, idx in zip(poses, near)])
    loc, inside = _closing_region(poses, cloud, gripper)
    x = loc[..., 0]
    reach = np.where(inside, np.abs(x), -np.inf).max(1)
    w = np.where(inside.any(1), 2.0 * (reach + clearance), gripper.max_width)
    return np.clip(w, gripper.min_width, gripper.max_width)


def commanded_openings(poses, widths, cloud, gripper, table_z: float | None = None) -> np.ndarray:
    """(N,) the opening to command before the approach: the full stroke where the fully open
    gripper is free of ``cloud`` (and above ``table_z``), so a surface the camera did not see
    has the most room; elsewhere the tight pre-shape ``widths`` (every observed point between
    the pads cleared, :func:`grasp_widths`). Opening wider adds no observed point between the
    pads: the tight width already encloses them all."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    w = np.broadcast_to(np.asarray(widths, float), (len(P),)).copy()
    if len(P) == 0:
        return w
    wide = cloud_collision_free(P, gripper.max_width, cloud, gripper, table_z)
    w[wide] = gripper.max_width
    return w


CENTRE_MAX_SHIFT = 0.006      # m, the most a grasp is moved along its closing axis by centring
CENTRE_MIN_SHIFT = 0.001      # m, offsets below this are left alone


#: With a part cloud, a grasp is centred on the part's points between its pads when it has at
#: least this many of them (else on all the points there).
CENTRE_MIN_PART_POINTS = 5


def centre_on_cloud(poses, widths, cloud, gripper, table_z: float | None = None, part_cloud=None,
                    viewpoint=None, view_gate_deg: float = 0.0):
    """(poses, widths): each grasp moved along its closing axis (grasp x) to the middle of the
    observed points between its pads (with ``part_cloud``: of the part's points there, when at
    least :data:`CENTRE_MIN_PART_POINTS`; a mug's body or a pot's lid beside the handle does not
    pull the grasp off the handle), with its tight opening recomputed on ``cloud``
    (:func:`grasp_widths`).

    The fingers of Baxter's gripper close symmetrically: on a grasp whose centre is off the
    part's middle one finger touches first and pushes the object (or, on a thin handle, the
    other finger closes past it). A shift of at most ``CENTRE_MAX_SHIFT`` is applied where the
    moved gripper stays free of the cloud (and above ``table_z``) at the new opening; elsewhere
    the grasp is kept as it was.

    With ``viewpoint`` (the camera's origin, same frame) and ``view_gate_deg`` > 0, a grasp whose
    closing axis is within ``view_gate_deg`` of the line of sight to its centre is kept as it
    was: one view sees only the near side of what lies along its line of sight, so the middle of
    the seen points there is pulled towards the camera (on a round bar of radius r seen at angle
    phi from its closing axis, by r (1 - sin phi) / 2: half the radius along the line of sight)."""
    P = np.array(poses, float).reshape(-1, 4, 4)
    w = np.broadcast_to(np.asarray(widths, float), (len(P),)).copy()
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    if len(P) == 0 or len(cloud) == 0:
        return P, w
    shift = np.zeros(len(P))
    seen = np.ones(len(P), bool)
    if viewpoint is not None and view_gate_deg > 0:
        ray = P[:, :3, 3] - np.asarray(viewpoint, float).reshape(1, 3)
        ray /= np.maximum(np.linalg.norm(ray, axis=1, keepdims=True), 1e-9)
        seen = np.abs(np.einsum("ij,ij->i", ray, P[:, :3, 0])) < np.cos(np.deg2rad(view_gate_deg))
    tree = cloud_index(cloud)[0]
    part = None if part_cloud is None or not len(part_cloud) else np.asarray(part_cloud, float).reshape(-1, 3)
    ptree = None if part is None else cloud_index(part)[0]
    for i in np.flatnonzero(seen):          # a gated grasp is not moved: its slab is not needed
        T = P[i]
        Q, idx = (None, []) if part is None else _pad_slab(part, gripper, T, w[i], ptree)
        if len(idx) < CENTRE_MIN_PART_POINTS:
            Q, idx = _pad_slab(cloud, gripper, T, w[i], tree)
        if len(idx):
            shift[i] = 0.5 * (Q[:, 0].min() + Q[:, 0].max())
    move = (np.abs(shift) >= CENTRE_MIN_SHIFT) & (np.abs(shift) <= CENTRE_MAX_SHIFT)
    if not move.any():
        return P, w
    C = P[move].copy()
    C[:, :3, 3] += shift[move, None] * C[:, :3, 0]
    wc = grasp_widths(C, cloud, gripper)
    free = cloud_collision_free(C, wc, cloud, gripper, table_z)
    idx = np.flatnonzero(move)[free]
    P[idx], w[idx] = C[free], wc[free]
    return P, w


SINK_MAX = 0.012               # m, the most a grasp is moved along its approach axis by sinking
SINK_STEP = 0.002             # m, the sink's steps (each one checked free on the way down)


def sink_targets(poses, widths, cloud, gripper, max_sink: float = SINK_MAX) -> np.ndarray:
    """(N,) how far each grasp would have to move along its approach axis (grasp +z) to put its
    pad centre at the middle, along the approach, of the observed points between its pads (the
    pads' width and length, reaching ``max_sink`` deeper), clipped to [0, ``max_sink``]."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    w = np.broadcast_to(np.asarray(widths, float), (len(P),))
    out = np.zeros(len(P))
    if len(P) == 0 or len(cloud) == 0:
        return out
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    tree = cloud_index(cloud)[0]
    for i, T in enumerate(P):
        z = _pad_slab(cloud, gripper, T, w[i], tree, beyond=max_sink)[0][:, 2]
        if len(z):
            out[i] = np.clip(0.5 * (z.min() + z.max()), 0.0, max_sink)
    return out


def sink_on_cloud(poses, widths, cloud, gripper, table_z: float | None = None,
                  max_sink: float = SINK_MAX, step: float = SINK_STEP, part_cloud=None):
    """(poses, widths, sink (N,)): each grasp moved along its approach axis (grasp +z) towards
    the middle, along the approach, of the observed points between its pads
    (:func:`sink_targets`; of the part's points with ``part_cloud``: a mug's body behind its
    handle does not count), in multiples of ``step``, as far as the gripper, at every step on
    the way, stays free of the cloud (and above ``table_z``) at its recomputed tight opening
    (:func:`grasp_widths`) and, with ``part_cloud``, a grasp whose fingers' contacts were on
    the part (:func:`part_contact_mask`) keeps them there; a grasp with no such step is kept as
    it was.

    A generated grasp often closes on the near edge of a part: on development hammer scenes the
    handle grasps that held had their pad centres 3 mm lower than those that dropped
    (docs/paper_benchmark.md, "Levers tried"). Going no deeper than the middle of the part's
    points between the pads is meant to keep the pads on the part rather than past its far
    edge; on thin mug-handle loops the judge still finds one finger off the handle more often
    than without sinking (docs/judge.md, the part rule's resolution). The steps are checked in
    order, so a grasp never passes through an observed surface to reach a free pose beyond it."""
    P = np.array(poses, float).reshape(-1, 4, 4)
    w = np.broadcast_to(np.asarray(widths, float), (len(P),)).copy()
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    sink = np.zeros(len(P))
    if len(P) == 0 or len(cloud) == 0 or not max_sink > 0 or not step > 0:
        return P, w, sink
    part = None if part_cloud is None or not len(part_cloud) else np.asarray(part_cloud, float).reshape(-1, 3)
    steps = np.floor(sink_targets(P, w, cloud if part is None else part, gripper, max_sink) / step + 1e-9).astype(int)
    going = steps > 0
    best_P, best_w = P.copy(), w.copy()
    on_part = part_contact_mask(P, cloud, part, gripper) if part is not None else np.zeros(len(P), bool)
    for k in range(1, int(steps.max(initial=0)) + 1):
        idx = np.flatnonzero(going & (steps >= k))
        if not len(idx):
            break
        C = P[idx].copy()
        C[:, :3, 3] += (k * step) * C[:, :3, 2]
        wc = grasp_widths(C, cloud, gripper)
        free = cloud_collision_free(C, wc, cloud, gripper, table_z)
        keep = on_part[idx] & free
        if keep.any():     # off the part now: the step (and every deeper one) is refused
            free[keep] = part_contact_mask(C[keep], cloud, part, gripper)
        going[idx[~free]] = False
        ok = idx[free]
        best_P[ok], best_w[ok], sink[ok] = C[free], wc[free], k * step
    return best_P, best_w, sink


_DENSE_LIMIT = 100_000        # poses x points above which grasp_widths crops per grasp (the same
                              # answer; 256 grasps on a 4000-point cloud: 16 ms against 330 ms)
REGION_MARGIN = 0.004         # m, the closing region's allowance beyond the pads' width


PAD_INSET = 0.002     # contacts count only this far inside the pad's edges (part filter)


def part_contact_mask(poses, cloud, part_cloud, gripper, tol: float = 0.005,
                      pad_inset: float = PAD_INSET) -> np.ndarray:
    """(N,) bool: the cloud points where each finger would touch (outermost +x / -x points
    between the pads, the pads shrunk by ``pad_inset`` on each side across their width) both
    lie within ``tol`` of the part cloud.

    The inset keeps grasps whose only contact is a point grazing a pad's edge out: on a thin
    handle such a finger closes past the part on the real mesh (designed on seeds 2-3 of the
    single-arm categories: mesh part-hit of the kept grasps 0.87 with no inset, 0.91 with
    2 mm; docs/diffusion.md)."""
    if len(poses) == 0:
        return np.zeros(0, bool)
    poses = np.asarray(poses, float).reshape(-1, 4, 4)
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    ok, i_hi, i_lo = _outermost_between_pads(poses, cloud, gripper, margin=-pad_inset)
    tree = cKDTree(part_cloud)
    d_hi = tree.query(cloud[i_hi])[0]
    d_lo = tree.query(cloud[i_lo])[0]
    return ok & (d_hi < tol) & (d_lo < tol)


def _outermost_between_pads(poses, cloud, gripper, margin):
    """(ok, i_hi, i_lo), each (N,): whether any cloud point lies in each grasp's closing region
    (:func:`_closing_region` with ``margin``), and the indices of its points furthest along +x
    and -x there (the lowest index among equals; 0 where none)."""
    n = len(poses)
    g, idx, loc = _between_pads(poses, cloud, gripper, margin)
    x = loc[:, 0]
    ok = np.zeros(n, bool)
    ok[g] = True
    i_hi, i_lo = np.zeros(n, int), np.zeros(n, int)
    for out, key in ((i_hi, -x), (i_lo, x)):
        order = np.lexsort((idx, key, g))              # per grasp: the extreme x, then the lowest index
        first = order[np.r_[True, g[order][1:] != g[order][:-1]]] if len(order) else order
        out[g[first]] = idx[first]
    return ok, i_hi, i_lo


def _between_pads(poses, cloud, gripper, margin):
    """(g, idx, loc): every (grasp, cloud point) pair with the point in the grasp's closing
    region (:func:`_closing_region` with ``margin``), as flat arrays: grasp index, point index
    and the point in that grasp's frame (M,3), ordered by grasp. Above _DENSE_LIMIT poses x
    points only the points within the region's bounding sphere are transformed: the same pairs
    without the (N,P) array (700 screened copies on a 4000-point kettle cloud: 3-4 s dense)."""
    if len(poses) * len(cloud) <= _DENSE_LIMIT:
        loc, inside = _closing_region(poses, cloud, gripper, margin=margin)
        g, idx = np.nonzero(inside)
        return g, idx, loc[g, idx]
    n = len(poses)
    r = float(np.linalg.norm([gripper.max_width / 2, gripper.pad_width / 2 + max(margin, 0.0),
                              gripper.pad_length / 2])) + 1e-9
    near = cloud_index(cloud)[0].query_ball_point(poses[:, :3, 3], r, return_sorted=True)
    counts = np.fromiter((len(a) for a in near), int, n)
    g = np.repeat(np.arange(n), counts)
    idx = np.concatenate([np.asarray(a, int) for a in near]) if counts.any() else np.zeros(0, int)
    R, t = poses[g, :3, :3], poses[g, :3, 3]
    loc = np.einsum("mji,mj->mi", R, cloud[idx] - t)
    inside = ((np.abs(loc[:, 0]) < gripper.max_width / 2)
              & (np.abs(loc[:, 1]) < gripper.pad_width / 2 + margin)
              & (np.abs(loc[:, 2]) < gripper.pad_length / 2))
    return g[inside], idx[inside], loc[inside]


PURE_TOL = 0.0025        # m: a point between the pads this near a part point is the part's
PURE_MAX_SHARE = 0.05    # of the points between the pads, at most this share (and at least
PURE_MIN_COUNT = 3       # this many) may be off the part for the region to count as pure


def part_pure_mask(poses, cloud, part_cloud, gripper, tol: float = PURE_TOL, pad_inset: float = PAD_INSET,
                   max_share: float = PURE_MAX_SHARE, min_count: int = PURE_MIN_COUNT) -> np.ndarray:
    """(N,) bool: every observed point between each grasp's pads (the pads shrunk by
    ``pad_inset`` across their width, as :func:`part_contact_mask`) lies within ``tol`` of the
    part cloud, up to ``max(min_count, max_share x the points there)`` strays (the region's
    labelling noise); False where no point is between the pads.

    :func:`part_contact_mask` asks where each finger touches the *seen* surface. On a thin
    wall or a loop only one side of what the pads close on is seen; a finger on the unseen side
    first meets whatever sticks out most between its pads, which on a bowl's flaring wall is
    the lowest point under the pad, not the rim the seen side touches. With nothing but the
    part between the pads, any first contact is on the part."""
    poses = np.asarray(poses, float).reshape(-1, 4, 4)
    n = len(poses)
    if n == 0 or not len(part_cloud):
        return np.zeros(n, bool)
    cloud = np.asarray(cloud, float).reshape(-1, 3)
    g, idx, _ = _between_pads(poses, cloud, gripper, -pad_inset)
    inside = np.bincount(g, minlength=n)
    u, inv = np.unique(idx, return_inverse=True)
    off_u = cKDTree(np.asarray(part_cloud, float).reshape(-1, 3)).query(cloud[u])[0] >= tol
    off = np.bincount(g, weights=off_u[inv].astype(float), minlength=n)
    return (inside > 0) & (off <= np.maximum(min_count, max_share * inside))


@dataclass(frozen=True)
class CloudContacts:
    points: np.ndarray         # (2,3) or fewer: contact per finger (+x first)
    normals: np.ndarray        # (k,3), into the object


def _pad_slab(cloud: np.ndarray, gripper: GripperModel, T: np.ndarray, width: float, tree: cKDTree | None = None,
              beyond: float = 0.0):
    """(Q, idx): the indices (ascending) of the cloud's points between the pads opened to
    ``width`` (inside the pads' width and length, the length reaching ``beyond`` past the pads'
    far edge along the approach) and those points in the grasp frame (len(idx),3).
    With ``tree`` (the cloud's KD-tree) only the points within the slab's bounding sphere are
    transformed; the answer is the same."""
    hy, hz = gripper.pad_width / 2, gripper.pad_length / 2
    if tree is not None:
        cand = np.sort(np.asarray(tree.query_ball_point(T[:3, 3], float(np.linalg.norm([width / 2, hy, hz + beyond]))
                                                        + 1e-9), int))
    else:
        cand = np.arange(len(cloud))
    Tinv = np.linalg.inv(T)
    P = cloud[cand] @ Tinv[:3, :3].T + Tinv[:3, 3]
    slab = (np.abs(P[:, 1]) < hy) & (P[:, 2] > -hz) & (P[:, 2] < hz + beyond) & (np.abs(P[:, 0]) < width / 2)
    return P[slab], cand[slab]


def cloud_contacts(cloud: np.ndarray, tree: cKDTree, gripper: GripperModel, T: np.ndarray, width: float,
                   k_normal: int = 16) -> CloudContacts:
    """Where each finger meets the cloud when closing from ``width``: the outermost points in
    the pad's slab, the one nearest the pad centre; normals by local PCA."""
    S, idx = _pad_slab(cloud, gripper, T, width, tree)
    pts, nrm = [], []
    if len(idx) >= 2:
        for sign in (1.0, -1.0):
            # the pad meets the outermost points first; of those (within 2 mm of the extreme),
            # the one nearest the pad centre: an arbitrary point of a flat face can be an edge
            # point whose PCA normal mixes two faces
            x = sign * S[:, 0]
            sel = x >= x.max() - 2e-3
            j = idx[sel][np.argmin(S[sel, 1] ** 2 + S[sel, 2] ** 2)]
            p = cloud[j]
            _, nb = tree.query(p, k=min(k_normal, len(cloud)))
            Q = cloud[np.atleast_1d(nb)] - cloud[np.atleast_1d(nb)].mean(0)
            n = np.linalg.svd(Q, full_matrices=False)[2][-1]
            inward = -sign * T[:3, 0]             # the +x finger pushes along -x
            n = n if n @ inward >= 0 else -n
            pts.append(p)
            nrm.append(n)
    return CloudContacts(np.array(pts).reshape(-1, 3), np.array(nrm).reshape(-1, 3))


@dataclass(frozen=True)
class PadPatches:
    points: np.ndarray         # (k,3) corners of each pad's contact patch on the cloud
    normals: np.ndarray        # (k,3) the pads' pushing directions (into the object)
    pad: np.ndarray            # (k,) 0 for the +x pad, 1 for the -x pad


def pad_patches(cloud: np.ndarray, gripper: GripperModel, T: np.ndarray, width: float,
                depth: float = 3e-3, tree: cKDTree | None = None) -> PadPatches:
    """Where each pad presses when closing from ``width``: the cloud points in the pad's slab
    within ``depth`` of the outermost one (a pad is compliant), reduced to the patch's extreme
    points along the pad's width and length (the corners that bound the couples the patch can
    resist); normals are the pad's pushing direction. Empty for a pad that meets nothing.
    ``tree``: the cloud's KD-tree, to crop the cloud (same answer)."""
    S, idx = _pad_slab(cloud, gripper, T, width, tree)
    pts, nrm, pad = [], [], []
    if len(idx) >= 2:
        for k, sign in enumerate((1.0, -1.0)):
            x = sign * S[:, 0]
            sel = x >= x.max() - depth
            near, Q = idx[sel], S[sel]
            corners = np.unique([near[np.argmin(Q[:, 1])], near[np.argmax(Q[:, 1])],
                                 near[np.argmin(Q[:, 2])], near[np.argmax(Q[:, 2])]])
            pts.append(cloud[corners])
            nrm.append(np.broadcast_to(-sign * T[:3, 0], (len(corners), 3)))
            pad.append(np.full(len(corners), k))
    if not pts:
        return PadPatches(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, int))
    return PadPatches(np.vstack(pts), np.vstack(nrm), np.concatenate(pad))


def wrench_frame(cloud: np.ndarray) -> tuple[np.ndarray, float]:
    """(centroid, radius) of an observed cloud: the reference of :func:`cloud_wrenches`."""
    center = cloud.mean(0)
    return center, float(np.linalg.norm(cloud - center, axis=1).max()) or 1e-3


PAD_TORSION = 2.0 / 3.0 * 4e-3   # torsional friction length per unit friction: a ~4 mm pad patch, m


def estimate_com(cloud: np.ndarray) -> np.ndarray:
    """(3,) centre of mass of an object seen from one side: the centroid of its footprint (xy)
    at half its height (the visible surface alone is biased towards the camera and the top)."""
    c = np.asarray(cloud, float)
    z = c[:, 2]
    return np.array([*c[:, :2].mean(0), 0.5 * (z.min() + z.max())])


def cloud_wrenches(points, normals, frame: tuple[np.ndarray, float], friction: float) -> np.ndarray:
    """The wrench generators of finger contacts on an observed cloud: about the cloud's centroid,
    torques scaled by its radius (``frame`` from :func:`wrench_frame`), friction cones (8-sided)
    plus the torsional friction of a ~4 mm pad patch. Contact by contact: the generators of two
    grippers' contacts are each one's stacked."""
    center, L = frame
    return contact_wrenches(points, normals, friction, center, L, 8, np.full(len(points), PAD_TORSION * friction))


def cloud_force_closure(points, normals, frame: tuple[np.ndarray, float], friction: float) -> bool:
    """Whether finger contacts on an observed cloud are force-closed: the Ferrari-Canny epsilon
    of :func:`cloud_wrenches` above ``FC_EPS``, decided by certificates where it can be
    (:func:`grasp_nodes.grasping.quality.force_closure`)."""
    return force_closure(cloud_wrenches(points, normals, frame, friction))


def flat_neighbours(lists, owners):
    """Flatten query_ball_point lists: (owner (L,), point index (L,))."""
    cnt = np.fromiter(map(len, lists), np.int64, len(lists))
    idx = np.fromiter(chain.from_iterable(lists), np.int64, int(cnt.sum()))
    return np.repeat(owners, cnt), idx


def gripper_box_layout(gripper: GripperModel, margin: float = 0.0, cell: float = 0.02):
    """The boxes of :meth:`GripperModel.collision_boxes` cut into sub-boxes of about ``cell``
    (the palm of about 1.5 x its smallest side) and grown by ``margin`` on every face but the
    inner faces of the fingers and pads: extents (S,3), centres at min_width (S,3),
    x shift of each centre per metre of opening (S,). Pads come first, then fingers, then the
    palm (the order in which poses are tested)."""
    b0 = gripper.collision_boxes(gripper.min_width)
    b1 = gripper.collision_boxes(gripper.max_width)
    span = gripper.max_width - gripper.min_width
    ext_s, cen_s, slope_s = [], [], []
    for (ext, T0), (_, T1) in list(zip(b0, b1))[::-1]:
        k = np.ceil(ext / max(cell, 1.5 * ext.min()) - 1e-9).astype(int)
        sub = ext / k
        grid = np.stack(np.meshgrid(*[(np.arange(m) + 0.5) / m - 0.5 for m in k],
                                    indexing="ij"), -1).reshape(-1, 3)
        slope = (T1[0, 3] - T0[0, 3]) / span
        sub_c = T0[:3, 3] + grid * ext
        # grown by margin, except the inner faces of the fingers and pads (the closing region)
        grow = np.array([margin if slope == 0 else margin / 2, margin, margin])
        sub_c[:, 0] += np.sign(slope) * margin / 2
        ext_s.append(np.repeat(sub[None] + 2 * grow, len(grid), 0))
        cen_s.append(sub_c)
        slope_s.append(np.full(len(grid), slope))
    return np.concatenate(ext_s), np.concatenate(cen_s), np.concatenate(slope_s)


def _box_centres(layout, gripper, widths):
    ext, c0, slope = layout
    c = np.repeat(c0[None], len(widths), 0)
    c[:, :, 0] += slope[None] * (np.asarray(widths)[:, None] - gripper.min_width)
    return c                                                   # (K,S,3) grasp frame


def gripper_boxes_free(T, widths, surface, tree, layout, gripper, table_z):
    """(K,) True where no ``surface`` point (``tree`` its cKDTree) lies inside a box of
    ``layout`` (:func:`gripper_box_layout`) of the gripper at poses ``T`` (K,4,4) opened to
    ``widths`` (K,) and (with ``table_z``) every box lies above the table."""
    ext = layout[0]
    R, t = T[:, :3, :3], T[:, :3, 3]
    cen = np.einsum("kij,kbj->kbi", R, _box_centres(layout, gripper, widths)) + t[:, None]
    free = np.ones(len(T), bool)
    if table_z is not None:
        reach = np.abs(R[:, 2, :]) @ (ext / 2).T                 # (K,S) half height of each box
        free &= (cen[:, :, 2] - reach).min(1) >= table_z - 1e-9
    for b in range(len(ext)):
        live = np.flatnonzero(free)
        if len(live) == 0:
            break
        # only the points in the sub-box's bounding sphere can be inside it
        k, q = flat_neighbours(tree.query_ball_point(cen[live, b], float(np.linalg.norm(ext[b])) / 2,
                                                     return_sorted=False), live)
        if len(q) == 0:
            continue
        loc = np.einsum("nji,nj->ni", R[k], surface[q] - cen[k, b])
        free[k[np.all(np.abs(loc) < ext[b] / 2, axis=1)]] = False
    return free


def cloud_collision_free(poses, widths, cloud, gripper: GripperModel, table_z: float | None = None,
                         margin: float | None = None) -> np.ndarray:
    """(K,) True where the gripper at ``poses`` (K,4,4) opened to ``widths`` (scalar or (K,))
    has no point of ``cloud`` (N,3) inside its palm, finger or pad boxes (the closing region
    between the pads is free by design) and, with ``table_z``, stays above the table. The boxes
    grow by ``margin`` (default half the cloud's median point spacing), so a sparse cloud does
    not let a finger slip between its points."""
    T = np.asarray(poses, float).reshape(-1, 4, 4)
    if len(T) == 0:
        return np.zeros(0, bool)
    pts = np.asarray(cloud, float).reshape(-1, 3)
    w = np.broadcast_to(np.asarray(widths, float), (len(T),)).copy()
    tree, spacing = cloud_index(pts)
    layout = gripper_box_layout(gripper, 0.5 * spacing if margin is None else float(margin))
    return gripper_boxes_free(T, w, pts, tree, layout, gripper, table_z)
