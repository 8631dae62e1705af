"""Training data for the grounding network: rendered partial views of the object library.

Each scene (compose_scene, 1-4 objects) is rendered with the D435-like depth noise and
back-projected; every visible object gives one sample, cropped either
- by its ground-truth instance mask dilated by a few pixels (table and neighbour points bleed
  in and are labelled background), or
- by the project's own clustering (segment_frame), matched to the object by majority,
so the network sees what the real pipeline gives it. Labels come from the render's part image.
Samples are stored with up to ``max_points`` points (random subset) in one .npz cache; the
train/val split is by object seed (held-out procedural instances).
Core module (no rclpy).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.ndimage import binary_dilation

from ..cellconfig import CellConfig, load_cell_config
from ..scenes import compose_scene, render_frame
from ..scenes.render import backproject
from ..vocabulary import load_vocabulary
from .model import part_space
from .segment import SegmentConfig, segment_frame


def is_val_seed(object_seed: int, val_mod: int = 8) -> bool:
    """Held-out procedural instances: object seeds with seed % val_mod == 0."""
    return int(object_seed) % val_mod == 0


@dataclass
class ViewSample:
    points: np.ndarray     # (M,3) float32 base frame
    colors: np.ndarray     # (M,3) uint8
    labels: np.ndarray     # (M,) int8 global part label (background = last)
    part_instance: np.ndarray  # (M,) int8
    category: int
    table_height: float
    object_seed: int
    source: int            # 0 = dilated GT mask, 1 = own clustering


def scene_samples(seed: int, cell: CellConfig, rng: np.random.Generator, max_points: int = 2048,
                  min_pixels: int = 150, seg_cfg: SegmentConfig = SegmentConfig(),
                  variety: bool = False) -> list[ViewSample]:
    """The samples of one rendered scene; `variety`: objects from the broadened shape
    families (objects/variety.py) instead of the benchmark library."""
    vocab = load_vocabulary()
    space = part_space(vocab)
    cats = list(vocab.category_names)
    bg = len(space) - 1
    n_hi = int(rng.choice([1, 2, 3, 4], p=[0.15, 0.3, 0.3, 0.25]))
    scene = compose_scene(seed, n_objects=(1, n_hi), cell=cell, variety=variety)
    frame = render_frame(scene, cell.camera, rng=rng)
    H, W = frame.depth.shape
    inst = frame.instance.ravel()
    part = frame.part.ravel()
    pinst = frame.part_instance.ravel()
    valid = frame.depth.ravel() > 0
    color = frame.color.reshape(-1, 3)
    # global label per pixel
    glab = np.full(H * W, bg, dtype=np.int8)
    for i, o in enumerate(scene.objects):
        m = inst == i + 1
        lut = np.array([space.index(p) for p in o.part_names], dtype=np.int8)
        pl = part[m]
        glab[m] = np.where(pl >= 0, lut[np.clip(pl, 0, None)], bg)
    out: list[ViewSample] = []
    use_cluster = rng.random() < 0.5
    seg = None
    if use_cluster:
        try:
            seg = segment_frame(frame.depth, frame.color, cell.camera, frame.T_base_camera, seg_cfg,
                                table_height_hint=scene.table_height + rng.uniform(-0.03, 0.03))
        except Exception:   # noqa: BLE001 - fall back to GT masks for this scene
            seg = None
    zt = scene.table_height
    if seg is not None:
        zt = seg.table_height
        best: dict[int, tuple[int, object]] = {}
        for c in seg.clusters:
            ids, cnt = np.unique(inst[c.pixels], return_counts=True)
            j = int(np.argmax(cnt))
            if ids[j] == 0:
                continue
            k = int(ids[j]) - 1
            if k not in best or len(c.pixels) > best[k][0]:
                best[k] = (len(c.pixels), c)
        for k, (_, c) in best.items():
            out.append(_make(c.pixels, frame, cell, glab, pinst, color, scene.objects[k], cats, zt,
                             max_points, rng, 1, inst, k + 1, bg))
    else:
        for i, o in enumerate(scene.objects):
            m = (inst == i + 1).reshape(H, W)
            if (m.ravel() & valid).sum() < min_pixels:
                continue
            it = int(rng.integers(0, 5))
            if it:
                m = binary_dilation(m, iterations=it)
            px = np.flatnonzero(m.ravel() & valid)
            out.append(_make(px, frame, cell, glab, pinst, color, o, cats,
                             zt + rng.normal(0, 0.002), max_points, rng, 0, inst, i + 1, bg))
    return [s for s in out if s is not None and len(s.points) >= min_pixels // 2]


def _make(px, frame, cell, glab, pinst, color, obj, cats, zt, max_points, rng, source, inst,
          inst_id, bg):
    """One sample; points of other instances (bleeding in) are labelled background."""
    if len(px) > max_points:
        px = rng.choice(px, max_points, replace=False)
    mask = np.zeros(frame.depth.size, bool)
    mask[px] = True
    pts, idx = backproject(frame.depth, cell.camera, mask=mask, frame="base", return_index=True)
    lab = np.where(inst[idx] == inst_id, glab[idx], bg).astype(np.int8)
    return ViewSample(pts.astype(np.float32), color[idx].astype(np.uint8), lab,
                      pinst[idx].astype(np.int8), cats.index(obj.category), float(zt),
                      int(obj.seed), source)


def generate_cache(path: Path, n_scenes: int, seed0: int = 0, max_points: int = 2048,
                   cell: CellConfig | None = None, log=print, time_budget_s: float | None = None,
                   variety: bool = False) -> dict:
    """Render n_scenes scenes (seeds seed0..) into one .npz of concatenated samples
    (`variety`: the broadened shape families, see scene_samples)."""
    cell = cell or load_cell_config()
    rng = np.random.default_rng(seed0 + 12345)
    samples: list[ViewSample] = []
    t0 = time.monotonic()
    for i in range(n_scenes):
        try:
            samples += scene_samples(seed0 + i, cell, rng, max_points, variety=variety)
        except RuntimeError:        # the target could not be placed: skip the scene
            continue
        if (i + 1) % 100 == 0:
            el = time.monotonic() - t0
            log(f"data: {i + 1}/{n_scenes} scenes, {len(samples)} samples, {el:.0f} s")
        if time_budget_s is not None and time.monotonic() - t0 > time_budget_s:
            log(f"data: time budget reached after {i + 1} scenes")
            break
    info = save_samples(path, samples)
    info["variety"] = bool(variety)
    return info


def save_samples(path: Path, samples: list[ViewSample]) -> dict:
    n = np.array([len(s.points) for s in samples], dtype=np.int64)
    arrays = dict(
        offsets=np.concatenate([[0], np.cumsum(n)]),
        points=np.concatenate([s.points for s in samples]).astype(np.float32),
        colors=np.concatenate([s.colors for s in samples]),
        labels=np.concatenate([s.labels for s in samples]),
        part_instance=np.concatenate([s.part_instance for s in samples]),
        category=np.array([s.category for s in samples], dtype=np.int64),
        table_height=np.array([s.table_height for s in samples], dtype=np.float32),
        object_seed=np.array([s.object_seed for s in samples], dtype=np.int64),
        source=np.array([s.source for s in samples], dtype=np.int8),
    )
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, **arrays)
    tmp.replace(path)
    return {"samples": len(samples), "points": int(n.sum())}


class ViewCache:
    """The .npz cache, indexable by sample."""

    def __init__(self, path):
        z = np.load(path)
        self.offsets = z["offsets"]
        self.points, self.colors, self.labels = z["points"], z["colors"], z["labels"]
        self.part_instance = z["part_instance"]
        self.category, self.table_height = z["category"], z["table_height"]
        self.object_seed, self.source = z["object_seed"], z["source"]
        from .model import part_mask_table
        self._allowed = part_mask_table(load_vocabulary())

    def __len__(self) -> int:
        return len(self.category)

    def get(self, i: int):
        """(points, colors, labels, category, table_height); labels outside the category's
        parts (a neighbour's points that bled in) read as background."""
        a, b = self.offsets[i], self.offsets[i + 1]
        cat = int(self.category[i])
        lab = self.labels[a:b]
        lab = np.where(self._allowed[cat][lab], lab, self._allowed.shape[1] - 1).astype(np.int8)
        return self.points[a:b], self.colors[a:b], lab, cat, float(self.table_height[i])

    def split(self, val_mod: int = 8) -> tuple[np.ndarray, np.ndarray]:
        v = np.array([is_val_seed(s, val_mod) for s in self.object_seed])
        return np.flatnonzero(~v), np.flatnonzero(v)
