"""Gripper model: YAML loading, validation of impossible values, box geometry, FCL collision."""
from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest
import yaml

from grasp_nodes.gripper import BOX_NAMES, available_grippers, load_gripper, parse_gripper
from grasp_nodes.grasping.collision import (check_collision, check_collision_batch,
                                            gripper_gripper_collision, object_bvh)
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.grasping.shapes import box_object
from grasp_nodes.paths import config_dir


def top_down(x, y, z):
    """Grasp pose approaching straight down (-z world), closing along world x."""
    T = np.eye(4)
    T[:3, :3] = np.array([[1, 0, 0], [0, -1, 0], [0, 0, -1]]).T
    T[:3, 3] = [x, y, z]
    return T


@pytest.fixture(scope="module")
def baxter():
    return load_gripper("baxter_electric")


@pytest.fixture(scope="module")
def box_bvh():
    return object_bvh(mesh_from_object(box_object((0.04, 0.06, 0.10))))


def raw(name="baxter_electric"):
    with open(config_dir() / "grippers" / f"{name}.yaml", encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def test_both_grippers_load_and_validate():
    assert {"baxter_electric", "franka_hand"} <= set(available_grippers())
    for name in ("baxter_electric", "franka_hand"):
        g = load_gripper(name)
        assert g.validate() is g
        assert g.max_width > g.min_width >= 0


def test_baxter_matches_urdf(baxter):
    # URDF: finger joints 0..0.020833 m; the cell mounts the fingers one slot inward of the
    # URDF's (which closes to 16 mm) so that they close to a 4 mm gap
    assert baxter.finger_stroke == pytest.approx(0.020833)
    assert baxter.min_width == pytest.approx(0.004)
    assert baxter.max_width == pytest.approx(0.004 + 2 * 0.020833)
    # the grasp frame's closing axis (x) is the flange's y axis; origin 15 mm behind the flange
    T = baxter.T_gripper_grasp
    assert np.allclose(T[:3, 0], [0, 1, 0]) and np.allclose(T[:3, 2], [0, 0, 1])
    assert np.allclose(T[:3, 3], [0, 0, -0.015])
    assert np.isclose(np.linalg.det(T[:3, :3]), 1.0)
    assert baxter.flange_frame("left") == "left_gripper"
    assert baxter.flange_frame("right") == "right_gripper"


@pytest.mark.parametrize("key, value, match", [
    ("finger_stroke", -0.01, "finger_stroke"),
    ("finger_stroke", 0.0, "finger_stroke"),
    ("finger_stroke", 0.2, "finger_stroke"),          # opens the fingers beyond the palm
    ("finger_stroke", float("nan"), "finger_stroke"),
    ("min_width", -0.001, "min_width"),
    ("grip_force", 0.0, "grip_force"),
    ("approach_depth", "deep", "approach_depth"),
])
def test_impossible_values_name_the_key(key, value, match):
    d = raw()
    d[key] = value
    with pytest.raises(ValueError, match=match):
        parse_gripper(d)


def test_nested_bad_values_and_missing_keys():
    d = raw()
    d["pad"]["thickness"] = float("nan")
    with pytest.raises(ValueError, match=r"pad\.thickness"):
        parse_gripper(d)
    d = raw()
    del d["palm"]
    with pytest.raises(ValueError, match="palm"):
        parse_gripper(d)
    d = raw()
    d["palm"]["extents"] = [0.1, 0.0, 0.06]
    with pytest.raises(ValueError, match=r"palm\.extents\[1\]"):
        parse_gripper(d)
    with pytest.raises(FileNotFoundError, match="known"):
        load_gripper("no_such_gripper")


def test_collision_boxes_geometry(baxter):
    for w in (baxter.min_width, 0.03, baxter.max_width):
        boxes = baxter.collision_boxes(w)
        assert len(boxes) == len(BOX_NAMES)
        names = dict(zip(BOX_NAMES, boxes))
        for side, s in (("pos", 1), ("neg", -1)):
            ext, T = names[f"pad_{side}"]
            inner = T[0, 3] - s * ext[0] / 2
            assert inner == pytest.approx(s * w / 2)      # pad faces at x = +-width/2
            assert T[2, 3] == pytest.approx(0.0)          # pads centred on the origin along z
        ext, T = names["palm"]
        assert T[2, 3] + ext[2] / 2 == pytest.approx(-baxter.approach_depth, abs=2e-3)
    with pytest.raises(ValueError):
        baxter.collision_boxes(baxter.max_width + 0.01)
    with pytest.raises(ValueError):
        baxter.collision_boxes(float("nan"))


def test_collision_free_and_colliding_poses(baxter, box_bvh):
    # box 4 x 6 x 10 cm: top-down grasp across its 4 cm: 8.8 mm clearance on each side
    free, d = check_collision(baxter, top_down(0, 0, 0.085), baxter.max_width, box_bvh, table_z=0.0)
    assert not free and d == pytest.approx((baxter.max_width - 0.04) / 2, abs=1e-4)
    # pushed sideways by 3 cm: the -x pad cuts the box
    hit, d = check_collision(baxter, top_down(0.03, 0, 0.085), baxter.max_width, box_bvh)
    assert hit and d < 0
    # too low: the fingertips go through the table (the object alone is clear)
    low = top_down(0, 0, 0.0198)       # palm face 0.8 mm above the box, tips 0.4 mm under z = 0
    assert check_collision(baxter, low, baxter.max_width, box_bvh, table_z=0.0)[0]
    assert not check_collision(baxter, low, baxter.max_width, box_bvh)[0]
    # the margin turns a near miss into a collision
    assert check_collision(baxter, top_down(0, 0, 0.085), baxter.max_width, box_bvh, margin=0.01)[0]
    # clear of everything
    far = check_collision(baxter, top_down(0, 0, 0.3), baxter.max_width, box_bvh)
    assert not far[0] and far[1] > 0.1


def test_gripper_wholly_inside_object_collides(baxter):
    big = object_bvh(mesh_from_object(box_object((0.5, 0.5, 0.5))))
    T = np.eye(4)
    T[:3, 3] = [0, 0, 0.25]
    c, d = check_collision(baxter, T, baxter.max_width, big)
    assert c and d < -0.05
    c2, _ = check_collision_batch(baxter, T[None], baxter.max_width, big, with_distance=False)
    assert c2[0]


def test_batch_agrees_and_is_fast(baxter, box_bvh):
    rng = np.random.default_rng(0)
    from scipy.spatial.transform import Rotation
    N = 300
    Ts = np.tile(np.eye(4), (N, 1, 1))
    Ts[:, :3, :3] = Rotation.random(N, random_state=1).as_matrix()
    Ts[:, :3, 3] = rng.uniform([-0.06, -0.06, 0.0], [0.06, 0.06, 0.15], (N, 3))
    c_fast, _ = check_collision_batch(baxter, Ts, baxter.max_width, box_bvh, table_z=0.0,
                                      with_distance=False)
    c, d = check_collision_batch(baxter, Ts, baxter.max_width, box_bvh, table_z=0.0)
    assert np.array_equal(c, c_fast)
    assert np.array_equal(c, d < 0)
    for i in range(0, N, 37):
        ci, di = check_collision(baxter, Ts[i], baxter.max_width, box_bvh, table_z=0.0)
        assert ci == c[i] and di == pytest.approx(d[i])
    t = time.perf_counter()
    check_collision_batch(baxter, Ts, baxter.max_width, box_bvh, table_z=0.0, with_distance=False)
    assert time.perf_counter() - t < 5.0     # loose sanity bound; figures live in the bench


def test_bad_poses_raise(baxter, box_bvh):
    T = top_down(0, 0, 0.085)
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        check_collision(baxter, T, baxter.max_width, box_bvh)
    S = top_down(0, 0, 0.085)
    S[:3, :3] *= 2
    with pytest.raises(ValueError, match="orthonormal"):
        check_collision(baxter, S, baxter.max_width, box_bvh)


def test_gripper_gripper_collision(baxter):
    a = top_down(0, 0, 0.1)
    c, d = gripper_gripper_collision(baxter, a, baxter.max_width, baxter, a, baxter.max_width)
    assert c and d < 0
    far = top_down(0, 0.5, 0.1)
    c, d = gripper_gripper_collision(baxter, a, baxter.max_width, baxter, far, baxter.max_width)
    assert not c and d > 0.3
    # palms 6.5 cm apart along y (palm is 5.8 cm deep): clear, but inside a 1 cm margin
    near = top_down(0, 0.065, 0.1)
    c, d = gripper_gripper_collision(baxter, a, baxter.max_width, baxter, near, baxter.max_width,
                                     margin=0.01)
    assert c and 0 < d < 0.01
    c, _ = gripper_gripper_collision(baxter, a, baxter.max_width, baxter, near, baxter.max_width,
                                     margin=0.0)
    assert not c


def test_frozen_and_replace(baxter):
    with pytest.raises(dataclasses.FrozenInstanceError):
        baxter.finger_stroke = 1.0
    bad = dataclasses.replace(baxter, finger_stroke=-1.0)
    with pytest.raises(ValueError, match="finger_stroke"):
        bad.validate()
    assert math.isfinite(baxter.finger_length) and baxter.finger_length > baxter.pad_length
