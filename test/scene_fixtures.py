"""Rendered scenes shared by the grounding tests (unit and node tiers); no ROS here."""
from __future__ import annotations

import functools

import numpy as np

from grasp_nodes.cellconfig import load_cell_config
from grasp_nodes.scenes import compose_scene, render_frame

CELL = load_cell_config()


@functools.lru_cache(maxsize=1)
def mug_scene():
    """(scene, frame): a mug (objects[0]) among two distractors, seen by the cell camera."""
    sc = compose_scene(4242, target="mug", n_objects=(3, 3), cell=CELL)
    return sc, render_frame(sc, CELL.camera, rng=np.random.default_rng(1))
