"""Synthetic RGB-D frames with exact instance and part labels (open3d ray casting, CPU)."""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import open3d as o3d

from ..cellconfig import CameraConfig
from .colours import BACKGROUND_RGB, TABLE_RGB, part_albedo
from .noise import DepthNoise, apply_depth_noise
from .scene import Scene

TABLE_THICKNESS = 0.05


@dataclass(eq=False)
class Frame:
    """One aligned RGB-D frame. color (H,W,3) uint8; depth (H,W) float32 z-depth in metres
    along the optical axis, 0 = invalid; depth_gt the noise-free depth; instance (H,W)
    uint16 (0 = table/background, i+1 = scene.objects[i]); part (H,W) int16 (part label of
    the hit object, -1 elsewhere); part_instance (H,W) int16 (-1 where part is -1).
    T_base_camera (4,4) of the camera optical frame."""
    color: np.ndarray
    depth: np.ndarray
    depth_gt: np.ndarray
    instance: np.ndarray
    part: np.ndarray
    part_instance: np.ndarray
    camera: CameraConfig
    T_base_camera: np.ndarray


@functools.lru_cache(maxsize=8)
def _pixel_grid(width: int, height: int, fx: float, fy: float, cx: float, cy: float):
    """(H*W,) normalised image coordinates x=(u-cx)/fx, y=(v-cy)/fy, row-major, float32."""
    u = (np.arange(width, dtype=np.float64) - cx) / fx
    v = (np.arange(height, dtype=np.float64) - cy) / fy
    xs = np.broadcast_to(u[None, :], (height, width)).ravel().astype(np.float32)
    ys = np.broadcast_to(v[:, None], (height, width)).ravel().astype(np.float32)
    xs.setflags(write=False)
    ys.setflags(write=False)
    return xs, ys


def _grid(camera: CameraConfig):
    return _pixel_grid(int(camera.width), int(camera.height), float(camera.fx),
                       float(camera.fy), float(camera.cx), float(camera.cy))


@functools.lru_cache(maxsize=8)
def _rays(camera: CameraConfig) -> np.ndarray:
    """(H*W,6) float32 rays [origin, direction] in the base frame; the direction is
    (x, y, 1) in the camera frame, so open3d's t_hit is the z-depth."""
    xs, ys = _grid(camera)
    T = camera.T_base_camera
    R = T[:3, :3].astype(np.float32)
    rays = np.empty((xs.size, 6), dtype=np.float32)
    rays[:, :3] = T[:3, 3]
    rays[:, 3:] = np.outer(xs, R[:, 0]) + np.outer(ys, R[:, 1]) + R[:, 2]
    rays.setflags(write=False)
    return rays


def backproject(depth: np.ndarray, camera: CameraConfig, mask: np.ndarray | None = None,
                frame: str = "camera", return_index: bool = False):
    """Valid pixels (depth > 0, and `mask` when given) -> (N,3) float32 points in the camera
    optical frame (frame='camera') or the base frame (frame='base', via T_base_camera),
    metres, in row-major pixel order. With return_index also the (N,) flat pixel indices,
    so `labels.ravel()[idx]` lines up with the points."""
    d = np.asarray(depth, dtype=np.float32).ravel()
    if d.size != camera.width * camera.height:
        raise ValueError(f"depth has {d.size} pixels, camera is {camera.width}x{camera.height}")
    sel = d > 0
    if mask is not None:
        sel &= np.asarray(mask, dtype=bool).ravel()
    idx = np.flatnonzero(sel)
    xs, ys = _grid(camera)
    z = d[idx]
    pts = np.empty((idx.size, 3), dtype=np.float32)
    pts[:, 0] = xs[idx] * z
    pts[:, 1] = ys[idx] * z
    pts[:, 2] = z
    if frame == "base":
        T = camera.T_base_camera.astype(np.float32)
        pts = pts @ T[:3, :3].T + T[:3, 3]
    elif frame != "camera":
        raise ValueError(f"frame must be 'camera' or 'base', got {frame!r}")
    return (pts, idx) if return_index else pts


def _table_mesh(scene: Scene):
    x0, x1 = scene.table_x_range
    y0, y1 = scene.table_y_range
    z1 = scene.table_height
    z0 = z1 - TABLE_THICKNESS
    V = np.array([[x, y, z] for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)], np.float32)
    F = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                  [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]], np.uint32)
    return V, F


def _box_corners(obj, T: np.ndarray) -> np.ndarray:
    """(8,3) corners of the object's bounding box under T."""
    lo, hi = obj.bounds
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                  for z in (lo[2], hi[2])])
    return c @ T[:3, :3].T + T[:3, 3]


def _row_span(camera: CameraConfig, pts_base: np.ndarray) -> tuple[int, int]:
    """[v0, v1) image rows covering the projection of the points' convex hull."""
    T = camera.T_base_camera
    pc = (pts_base - T[:3, 3]) @ T[:3, :3]
    H = int(camera.height)
    if np.any(pc[:, 2] <= 1e-3):      # something at or behind the camera plane
        return 0, H
    v = camera.fy * pc[:, 1] / pc[:, 2] + camera.cy
    v0 = int(np.clip(np.floor(v.min()) - 1, 0, H))
    v1 = int(np.clip(np.ceil(v.max()) + 2, v0, H))
    return v0, v1


def render_frame(scene: Scene, camera: CameraConfig, rng: np.random.Generator | None = None,
                 noise: bool | DepthNoise = True, light_dir=(0.3, -0.2, 1.0),
                 ambient: float = 0.35) -> Frame:
    """Ray-cast the scene (table box + every object) through the pinhole camera.
    noise: True for the default D435-like DepthNoise, a DepthNoise, or False for exact
    depth; colour gets mild sensor noise too when noise is on."""
    rng = rng if rng is not None else np.random.default_rng(scene.seed)
    W, H = int(camera.width), int(camera.height)
    T = camera.T_base_camera
    rs = o3d.t.geometry.RaycastingScene()
    tv, tf = _table_mesh(scene)
    geo_ids = [rs.add_triangles(o3d.core.Tensor(tv), o3d.core.Tensor(tf))]
    albedo_tables = [np.tile(np.float32(TABLE_RGB), (len(tf), 1))]
    part_tables = [np.full(len(tf), -1, np.int16)]
    inst_tables = [np.full(len(tf), -1, np.int16)]
    for i, (obj, Tbo) in enumerate(zip(scene.objects, scene.poses)):
        v = obj.transformed_vertices(Tbo).astype(np.float32)
        gid = rs.add_triangles(o3d.core.Tensor(v), o3d.core.Tensor(obj.faces.astype(np.uint32)))
        geo_ids.append(gid)
        colour = scene.colours[i] if i < len(scene.colours) else "grey"
        # the shape-variety instances (objects/variety.py) carry their own shade
        alb = part_albedo(obj.category, obj.part_names, colour,
                          float(obj.params.get("secondary_shade", 0.85)))
        albedo_tables.append(alb[obj.face_part])
        part_tables.append(obj.face_part.astype(np.int16))
        inst_tables.append(obj.face_part_instance.astype(np.int16))
    if geo_ids != list(range(len(geo_ids))):
        raise RuntimeError(f"unexpected open3d geometry ids {geo_ids}")
    albedo_lut = np.concatenate(albedo_tables + [np.float32([BACKGROUND_RGB])]) * 255.0
    part_lut = np.concatenate(part_tables + [np.int16([-1])])
    pinst_lut = np.concatenate(inst_tables + [np.int16([-1])])

    # only the image rows that can see the table or an object are cast (a zero-copy
    # slice of the cached rays); the rest is background
    pts = [tv] + [_box_corners(o, P) for o, P in zip(scene.objects, scene.poses)]
    v0, v1 = _row_span(camera, np.concatenate(pts))
    rays = _rays(camera)[v0 * W:v1 * W]
    out = rs.cast_rays(o3d.core.Tensor.from_numpy(np.ascontiguousarray(rays)))
    t = out["t_hit"].numpy()
    ngeo = len(geo_ids)
    g = np.minimum(out["geometry_ids"].numpy(), ngeo).astype(np.intp)   # miss -> ngeo
    hit = g < ngeo
    miss = ~hit
    pid = out["primitive_ids"].numpy().astype(np.intp)
    pid[miss] = 0
    offsets = np.cumsum([0] + [len(a) for a in albedo_tables]).astype(np.intp)
    flat = np.take(offsets, g) + pid                                      # miss -> background entry
    inst_lut = np.arange(ngeo + 1, dtype=np.uint16)
    inst_lut[0] = inst_lut[ngeo] = 0                             # table and miss -> 0
    instance = np.take(inst_lut, g)
    part = np.take(part_lut, flat)
    pinst = np.take(pinst_lut, flat)
    depth_gt = np.where(hit, t, np.float32(0.0))

    nrm = out["primitive_normals"].numpy()
    ldir = np.asarray(light_dir, dtype=np.float32)
    ldir = ldir / np.linalg.norm(ldir)
    fdir = -T[:3, 2].astype(np.float32)                     # fill light from the camera

    def dot(v):
        return nrm[:, 0] * v[0] + nrm[:, 1] * v[1] + nrm[:, 2] * v[2]
    key, fill = np.clip(dot(ldir), 0.0, 1.0), np.clip(dot(fdir), 0.0, 1.0)
    shade = np.float32(ambient) + np.float32(1 - ambient) * (0.75 * key + 0.25 * fill)
    if noise is not False:   # mild per-pixel intensity noise (uniform, +-3 %)
        shade *= np.float32(0.97) + np.float32(0.06) * rng.random(shade.shape, dtype=np.float32)
    shade[miss] = 1.0        # flat background, as in the rows that are not cast
    col = np.take(albedo_lut, flat, axis=0) * shade[:, None]
    col += 0.5                                              # round, not truncate
    np.clip(col, 0.0, 255.0, out=col)

    def full(x, fill, dtype, ch=()):
        img = np.empty((H * W,) + ch, dtype=dtype)
        img[:v0 * W] = fill
        img[v1 * W:] = fill
        img[v0 * W:v1 * W] = x
        return img
    color = full(col.astype(np.uint8), (np.float32(BACKGROUND_RGB) * 255.0 + 0.5).astype(np.uint8),
                 np.uint8, (3,))
    instance, part, pinst = (full(instance, 0, np.uint16), full(part, -1, np.int16),
                             full(pinst, -1, np.int16))
    depth_gt = full(depth_gt, 0.0, np.float32)

    depth_gt = depth_gt.reshape(H, W)
    depth = np.where((depth_gt >= camera.depth_min_m) & (depth_gt <= camera.depth_max_m),
                     depth_gt, 0.0).astype(np.float32)
    if noise is not False:
        model = noise if isinstance(noise, DepthNoise) else DepthNoise()
        depth = apply_depth_noise(depth, camera.depth_min_m, camera.depth_max_m, rng, model)
    return Frame(color.reshape(H, W, 3), depth, depth_gt, instance.reshape(H, W),
                 part.reshape(H, W), pinst.reshape(H, W), camera, T.copy())
