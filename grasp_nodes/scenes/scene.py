"""Random tabletop scenes: a target object plus distractors, resting on the table."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..cellconfig import CellConfig, load_cell_config
from ..objects import CATEGORIES, ObjectInstance, make_object
from ..vocabulary import load_vocabulary
from .colours import scene_colours


@dataclass(eq=False)
class Scene:
    """objects[0] is the target. poses: (4,4) T_base_object each (object frame origin on the
    table top, z up). colours: a vocabulary colour name per object (albedo comes from it)."""
    objects: list[ObjectInstance]
    poses: list[np.ndarray]
    table_height: float
    seed: int | None = None
    colours: list[str] = field(default_factory=list)
    table_x_range: tuple[float, float] = (0.45, 1.05)
    table_y_range: tuple[float, float] = (-0.5, 0.5)

    @property
    def target(self) -> ObjectInstance:
        return self.objects[0]

    def footprints(self) -> list[np.ndarray]:
        """(M,2) CCW footprint polygon of every object in base-frame xy."""
        out = []
        for o, T in zip(self.objects, self.poses):
            fp = o.footprint()
            out.append(fp @ T[:2, :2].T + T[:2, 3])
        return out


def _yaw_pose(x: float, y: float, z: float, yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = (x, y, z)
    return T


#: How an operator stages a two-handed (vocabulary ``large``) target: the yaw (rad) that turns
#: each arm's part towards its arm (object frame -> base frame; the left arm is on +y) and the
#: half-width of the band about the table's centre line (y) that both arms reach. ``None``: the
#: object is symmetric about z (basin), any yaw. Placement jitters the yaw by
#: +/- ``STAGE_YAW_JITTER``. Docs: docs/objects_and_scenes.md "Staging".
STAGE_YAW: dict[str, float | None] = {
    "pot": np.pi / 2,        # handles (object +-x) to the left / right arm
    "tray": np.pi / 2,       # handles (object +-x) likewise
    "keyboard": -np.pi / 2,  # long axis (object x) left-right, raised back edge (+y) away
    "laptop": np.pi,         # hinge (object -x) away from the robot, screen facing it
    "basin": None,
}
STAGE_YAW_JITTER = np.radians(10.0)
STAGE_Y_HALF = 0.05


def polygon_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Separating-axis gap between two convex polygons (M,2): > 0 means disjoint (a lower
    bound of their distance), <= 0 means they overlap."""
    best = -np.inf
    for P in (a, b):
        e = np.roll(P, -1, axis=0) - P
        nrm = np.stack([e[:, 1], -e[:, 0]], axis=1)
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True) + 1e-15
        pa, pb = a @ nrm.T, b @ nrm.T
        gap = np.maximum(pb.min(0) - pa.max(0), pa.min(0) - pb.max(0))
        best = max(best, float(gap.max()))
    return best


def compose_scene(seed: int, target: str | None = None, n_objects=(1, 5),
                  cell: CellConfig | None = None, margin: float = 0.01,
                  max_tries: int = 200, target_object: ObjectInstance | None = None,
                  variety: bool = False) -> Scene:
    """1..5 objects: `target` (random category when None) first, then distractors of other
    categories; random yaw, footprint centres inside the workspace, footprints inside the
    table and at least `margin` apart, each resting on the table top. A two-handed target
    (vocabulary ``large``) is staged as an operator would place it for the two arms: centred
    within ``STAGE_Y_HALF`` of the workspace's centre line, and turned by ``STAGE_YAW`` (+/-
    ``STAGE_YAW_JITTER``) so each arm's part faces its arm.
    A distractor that finds no free spot in `max_tries` is left out.
    `target_object`: this instance is the target (its category is the target's; e.g. a
    real-mesh validation object, ``bench real``) instead of a new library instance; the random
    draws are the same, so distractors, colours and placement draws match the procedural scene
    of the seed.
    `variety`: every object from ``objects.variety.make_varied_object`` (the broadened shape
    families, for grounding training data) instead of the benchmark library."""
    cell = cell or load_cell_config()
    make = make_object
    if variety:
        from ..objects.variety import make_varied_object as make
    rng = np.random.default_rng(seed)
    if target_object is not None:
        if target not in (None, target_object.category):
            raise ValueError(f"target {target!r} differs from target_object's {target_object.category!r}")
        target = target_object.category
    if target is None:
        target = str(rng.choice(CATEGORIES))
    elif target not in CATEGORIES:
        raise ValueError(f"unknown target category {target!r}; known: {', '.join(CATEGORIES)}")
    lo, hi = (n_objects, n_objects) if np.isscalar(n_objects) else n_objects
    if not 1 <= lo <= hi <= len(CATEGORIES):
        raise ValueError(f"n_objects must be 1 <= lo <= hi <= {len(CATEGORIES)}, got {n_objects}")
    n = int(rng.integers(lo, hi + 1))
    others = [c for c in CATEGORIES if c != target]
    cats = [target] + [str(c) for c in rng.choice(others, n - 1, replace=False)]
    palette = scene_colours()
    colours = [str(c) for c in rng.choice(palette, n, replace=len(palette) < n)]
    ws, tb = cell.workspace, cell.table
    z = tb.height_m
    vocab_cats = load_vocabulary().categories
    staged = bool(vocab_cats[target].large) if target in vocab_cats else False
    y_mid = 0.5 * (ws.y_range_m[0] + ws.y_range_m[1])
    y_half = 0.5 * (ws.y_range_m[1] - ws.y_range_m[0])
    objects, poses, cols, polys = [], [], [], []
    for k, (cat, col) in enumerate(zip(cats, colours)):
        obj_seed = int(rng.integers(0, 2**31 - 1))   # drawn for a given target too: the same stream
        obj = target_object if k == 0 and target_object is not None else make(cat, obj_seed)
        fp = obj.footprint()
        placed = False
        for _ in range(max_tries):
            yaw = rng.uniform(-np.pi, np.pi)
            x, y = rng.uniform(*ws.x_range_m), rng.uniform(*ws.y_range_m)
            if k == 0 and staged:     # same draws, mapped onto the operator's staging
                base = STAGE_YAW.get(cat)
                if base is not None:
                    yaw = base + yaw / np.pi * STAGE_YAW_JITTER
                y = y_mid + (y - y_mid) * min(1.0, STAGE_Y_HALF / max(y_half, 1e-9))
            T = _yaw_pose(x, y, z, yaw)
            poly = fp @ T[:2, :2].T + T[:2, 3]
            if (poly[:, 0].min() < tb.x_range_m[0] or poly[:, 0].max() > tb.x_range_m[1]
                    or poly[:, 1].min() < tb.y_range_m[0] or poly[:, 1].max() > tb.y_range_m[1]):
                continue
            if all(polygon_gap(poly, q) > margin for q in polys):
                placed = True
                break
        if not placed:
            if k == 0:
                raise RuntimeError(f"could not place target {cat!r} in the workspace")
            continue
        objects.append(obj)
        poses.append(T)
        cols.append(col)
        polys.append(poly)
    return Scene(objects, poses, float(z), seed, cols, tuple(tb.x_range_m), tuple(tb.y_range_m))
