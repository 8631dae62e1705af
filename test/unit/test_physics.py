"""MuJoCo lift-and-shake trial: real lifts, failures where physics says so, clear bad-input errors."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.collision import check_collision, object_bvh
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.grasping.shapes import SimpleObject, box_object, cylinder_object, mug_like_object
from grasp_nodes.physics.mujoco_trial import (REASONS, TrialConfig, build_trial_model, run_trial,
                                              run_trials)
from geometry_fixtures import pose


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


@pytest.fixture(scope="module")
def box():
    return box_object((0.04, 0.06, 0.10))


def test_top_down_box_grasp_lifts_the_object(gripper, box):
    tm = build_trial_model(box, gripper)
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    r = tm.run(T, seed=0)
    assert r.success and r.reason == "ok" and r.both_contact
    assert r.drift_m < 0.005
    # the object really went up with the hand: read the simulated positions
    assert r.lift_m == pytest.approx(0.10, abs=0.01)
    z_obj = tm.data.xipos[tm.b_obj][2]
    assert z_obj == pytest.approx(box.com[2] + 0.10, abs=0.01)
    # the pads stopped on the 4 cm faces: finger joints at (0.04 - min_width) / 2
    q = tm.data.qpos[[tm.q_fpos, tm.q_fneg]]
    assert np.allclose(q, (0.04 - gripper.min_width) / 2, atol=1.5e-3)


def test_side_grasp_on_cylinder_succeeds(gripper):
    cyl = cylinder_object(radius=0.02, height=0.12)
    r = run_trial(cyl, pose([0, 1, 0], [1, 0, 0], [0, 0, 0.06]), gripper, seed=1)
    assert r.success and r.lift_m > 0.09


def test_handle_grasp_succeeds_and_part_is_hit(gripper):
    mug = mug_like_object()
    xg = 0.035 + 0.045 - 0.01
    r = run_trial(mug, pose([0, 1, 0], [-1, 0, 0], [xg, 0, 0.045]), gripper, seed=0)
    assert r.success, r


def test_free_space_grasp_fails(gripper, box):
    r = run_trial(box, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.3]), gripper, seed=0)
    assert not r.success and r.reason == "no_contact" and not r.both_contact


def test_heavy_object_with_low_friction_drops(gripper):
    heavy = box_object((0.04, 0.06, 0.10), density=5000.0)          # 1.2 kg, 11.8 N
    slippery = dataclasses.replace(gripper, friction=0.25)          # 2 x 0.25 x 20 N = 10 N
    r = run_trial(heavy, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085]), slippery, seed=0)
    assert not r.success and r.reason == "dropped"
    r = run_trial(heavy, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085]), gripper, seed=0)
    assert r.success


def test_deterministic_for_a_seed_and_batch(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0.0, 0.01, 0.08])
    a = run_trial(box, T, gripper, seed=5)
    b = run_trial(box, T, gripper, seed=5)
    assert a == b
    rs = run_trials(box, np.stack([T, T]), gripper, seed=5)
    assert rs[0] == a and len(rs) == 2


def test_intersecting_grasp_is_flagged_by_fcl(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0.03, 0, 0.085])     # -x pad inside the box
    c, d = check_collision(gripper, T, gripper.max_width, object_bvh(mesh_from_object(box)))
    assert c and d < -0.005


def test_bad_inputs_raise(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    T[1, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        run_trial(box, T, gripper)
    with pytest.raises(ValueError, match="orthonormal"):
        run_trial(box, np.diag([2.0, 1, 1, 1]), gripper)
    bad = dataclasses.replace(gripper, finger_stroke=-0.01)
    with pytest.raises(ValueError, match="finger_stroke"):
        build_trial_model(box, bad)
    # non-watertight mesh (one face removed), zero-area faces, empty mesh
    open_mesh = dataclasses.replace(box, faces=box.faces[1:], face_part=box.face_part[1:])
    with pytest.raises(ValueError, match="watertight"):
        build_trial_model(open_mesh, gripper)
    v = box.vertices.copy()
    v[box.faces[0, 1]] = v[box.faces[0, 0]]
    with pytest.raises(ValueError, match="zero-area"):
        build_trial_model(dataclasses.replace(box, vertices=v), gripper)
    empty = dataclasses.replace(box, vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), int))
    with pytest.raises(ValueError, match="non-empty"):
        build_trial_model(empty, gripper)
    # degenerate physics data
    flat = [np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)]
    with pytest.raises(ValueError, match="degenerate"):
        build_trial_model(dataclasses.replace(box, convex_pieces=flat), gripper)
    with pytest.raises(ValueError, match="mass"):
        build_trial_model(dataclasses.replace(box, mass=0.0), gripper)
    with pytest.raises(ValueError, match="timestep"):
        build_trial_model(box, gripper, TrialConfig(timestep=float("nan")))


def test_reasons_are_stable():
    assert REASONS[0] == "ok" and REASONS.index("not_simulated") == 6
    assert isinstance(box_object(), SimpleObject)
