"""Dual-arm MuJoCo lift-and-shake trial: two hands lift a basin by its rim; no contact fails."""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.antipodal import sample_antipodal
from grasp_nodes.grasping.collision import check_collision_batch, object_bvh
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.objects import make_object
from grasp_nodes.physics.mujoco_trial import (REASONS, DualTrialResult, TrialConfig,
                                              build_dual_trial_model, build_mjcf,
                                              build_trial_model, run_dual_trial)


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def _free_part_grasps(obj, g, part, n):
    mesh = mesh_from_object(obj)
    A = sample_antipodal(mesh, g, n, seed=0, part=obj.part_label(part), table_z=0.0)
    c, _ = check_collision_batch(g, A.poses, g.max_width, object_bvh(mesh), table_z=0.0)
    return A.poses[~c]


@pytest.fixture(scope="module")
def basin():
    return make_object("basin", 2)


@pytest.fixture(scope="module")
def rim_pair(basin, gripper):
    """Two collision-free rim grasps on opposite sides: the line between the grasp centres
    passes closest to the COM (so the basin hangs level between the hands)."""
    P = _free_part_grasps(basin, gripper, "rim", 128)
    c = P[:, :3, 3]
    a, ab = c[:, None, :2], c[None, :, :2] - c[:, None, :2]
    L = np.linalg.norm(ab, axis=-1)
    rel = basin.com[:2] - a
    off = np.abs(ab[..., 0] * rel[..., 1] - ab[..., 1] * rel[..., 0]) / np.maximum(L, 1e-9)
    i, j = np.unravel_index(np.argmin(np.where(L > 0.3, off, np.inf)), L.shape)
    assert L[i, j] > 0.3 and off[i, j] < 0.005
    return P[i], P[j]


@pytest.fixture(scope="module")
def bottle(gripper):
    obj = make_object("bottle", 0)
    return obj, _free_part_grasps(obj, gripper, "cap", 64)[0]


def _free_space(T, offset):
    T = T.copy()
    T[:3, 3] += offset
    return T


def test_two_rim_grasps_lift_the_basin(gripper, basin, rim_pair):
    dm = build_dual_trial_model(basin, gripper)
    r = dm.run(*rim_pair, seed=1)
    assert isinstance(r, DualTrialResult)
    assert r.success and r.reason == "ok" and r.both_contact_a and r.both_contact_b, r
    assert r.lift_m > 0.09 and r.drift_m < TrialConfig().drift_tol
    # the simulated basin really went up: its COM sits lift_height above where it started
    assert dm.data.xipos[dm.b_obj][2] == pytest.approx(basin.com[2] + 0.10, abs=0.012)
    # each hand's fingers stopped on the rim (not fully closed, not open)
    for h in dm.hands:
        q = dm.data.qpos[list(h.q_fingers)]
        assert np.all(q > 1e-3) and np.all(q < gripper.finger_stroke - 1e-3)
    # one of these grasps alone cannot hold the basin through the shake
    assert not build_trial_model(basin, gripper).run(rim_pair[0], seed=1).success


def test_both_hands_in_free_space_is_no_contact(gripper, basin, rim_pair):
    up = [0.0, 0.0, 0.4]
    r = run_dual_trial(basin, _free_space(rim_pair[0], up), _free_space(rim_pair[1], up), gripper)
    assert not r.success and r.reason == "no_contact"
    assert not r.both_contact_a and not r.both_contact_b and r.lift_m == 0.0


def test_one_hand_without_contact_fails(gripper, bottle):
    obj, Ta = bottle
    Tb = _free_space(Ta, [0.12, 0.0, 0.05])
    dm = build_dual_trial_model(obj, gripper)
    r = dm.run(Ta, Tb, seed=0)
    # hand a alone lifts the bottle by its cap, but hand b never touched it
    assert r.lift_m > 0.09
    assert not r.success and r.reason == "one_finger"
    assert r.both_contact_a and not r.both_contact_b
    # the roles swap with the hands
    r2 = dm.run(Tb, Ta, seed=0)
    assert r2.reason == "one_finger" and not r2.both_contact_a and r2.both_contact_b


def test_deterministic_for_a_seed(gripper, basin, rim_pair):
    a = run_dual_trial(basin, *rim_pair, gripper, seed=3)
    b = run_dual_trial(basin, *rim_pair, gripper, seed=3)
    assert a == b
    assert build_dual_trial_model(basin, gripper).run(*rim_pair, seed=3) == a
    assert a.reason in REASONS and a.reason_code == REASONS.index(a.reason)
    # each hand's fingers touched the rim (label 1) at the end of the squeeze, in the physics
    rim = basin.part_names.index("rim")
    assert len(a.finger_parts) == 2 and all(rim in f for h in a.finger_parts for f in h), a.finger_parts


def test_nan_pose_raises(gripper, bottle):
    obj, Ta = bottle
    bad = Ta.copy()
    bad[0, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        run_dual_trial(obj, Ta, bad, gripper)
    with pytest.raises(ValueError, match="NaN"):
        build_dual_trial_model(obj, gripper).run(bad, Ta)


def test_hand_names_single_and_dual(gripper, bottle):
    obj = bottle[0]
    m1 = build_trial_model(obj, gripper).model
    m2 = build_dual_trial_model(obj, gripper).model

    def has(m, kind, name):
        return mujoco.mj_name2id(m, kind, name) >= 0

    B, J, G, A = (mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_GEOM,
                  mujoco.mjtObj.mjOBJ_ACTUATOR)
    for kind, name in ((B, "hand"), (B, "hand_target"), (J, "finger_pos"), (J, "finger_neg"),
                       (A, "act_pos"), (A, "act_neg"), (G, "palm"), (G, "pad_pos")):
        assert has(m1, kind, name) and not has(m1, kind, name + "_0")
        assert not has(m2, kind, name)
        assert has(m2, kind, name + "_0") and has(m2, kind, name + "_1")
    assert (m1.nmocap, m1.nu, m1.neq) == (1, 2, 2) and (m2.nmocap, m2.nu, m2.neq) == (2, 4, 4)
    with pytest.raises(ValueError, match="n_hands"):
        build_mjcf(obj, gripper, TrialConfig(), n_hands=3)
