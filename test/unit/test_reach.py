"""The provable reach bound (kinematics.reach): never rejects a pose the arm can take, and
rejects what lies beyond the arm's span."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from grasp_nodes.kinematics import load_cell_model, pregrasp_pose
from grasp_nodes.kinematics.reach import default_reach_bound, reach_bound

CELL = load_cell_model(with_collisions=False)
BOUND = default_reach_bound()


def sampled_grasps(arm, n, seed=0):
    """Grasp poses of ``n`` random joint configurations within the limits (forward kinematics)."""
    m, d = CELL.model, CELL.model.createData()
    qi = CELL.arm_q_idx[arm]
    rng = np.random.default_rng(seed)
    out, wrists = [], []
    for _ in range(n):
        q = CELL.q_neutral.copy()
        q[qi] = rng.uniform(CELL.lower[qi], CELL.upper[qi])
        pin.forwardKinematics(m, d, q)
        pin.updateFramePlacements(m, d)
        out.append(d.oMf[CELL.flange_frame_id[arm]].homogeneous @ CELL.gripper.T_gripper_grasp)
        wrists.append(d.oMi[m.getJointId(f"{arm}_w1")].translation.copy())
    return np.stack(out), np.stack(wrists)


@pytest.mark.parametrize("arm", ["left", "right"])
def test_every_pose_the_arm_takes_is_within_the_bound(arm):
    P, W = sampled_grasps(arm, 1500)
    # the wrist point is fixed in the flange frame: recovered from the grasp pose exactly
    assert np.abs(BOUND.wrist_points(arm, P) - W).max() < 1e-9
    m = BOUND.margin(arm, P)
    assert m.min() >= 0.0, m.min()          # necessary condition: never below zero when reached
    assert m.min() < 0.01                   # and tight: the extended arm comes within 1 cm
    assert BOUND.within(arm, P).all()


@pytest.mark.parametrize("arm", ["left", "right"])
def test_poses_beyond_the_span_are_rejected(arm):
    P, _ = sampled_grasps(arm, 200, seed=1)
    sign = 1.0 if arm == "left" else -1.0
    far = P.copy()
    far[:, :3, 3] = (1.6, sign * 0.3, 0.0)         # 1.5 m out: beyond any wrist position
    assert not BOUND.within(arm, far).any()
    # a side approach low at the table's far edge: the pre-grasp's wrist lies 1 m out
    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, 0.0, -0.2], [1.0, 0.0, -0.97], [0.0, -1.0, -0.1]])
    T[:3, :3], _ = np.linalg.qr(T[:3, :3])
    T[:3, 3] = (0.93, sign * 0.27, -0.11)
    assert not BOUND.within(arm, T, pregrasp_offset_m=0.10).any()


def test_the_pregrasp_is_checked_too():
    P, _ = sampled_grasps("left", 400, seed=2)
    m = BOUND.margin("left", P)
    # the most extended poses: backing off along the approach axis leaves the span for some
    edge = P[np.argsort(m)[:50]]
    backed = np.stack([pregrasp_pose(T, 0.10) for T in edge])
    expected = BOUND.margin("left", backed) >= -0.002
    assert (BOUND.within("left", edge, pregrasp_offset_m=0.10) == expected).all()
    assert not expected.all()


def test_bound_is_read_from_the_model():
    b = reach_bound(CELL)
    for arm, a in b.arms.items():
        assert a.span == pytest.approx(0.748, abs=2e-3)          # the link offsets s1 -> w1
        assert a.circle_radius == pytest.approx(0.069, abs=1e-6)  # s1 off the s0 axis
        assert abs(a.axis[2]) == pytest.approx(1.0)               # s0 turns about the vertical
        assert np.linalg.norm(a.wrist_in_flange[:2]) < 1e-9       # the wrist on the flange axis
