"""A provable reach bound for each Baxter arm: which grasp targets no IK can solve.

Baxter's wrist point (the origin of joint ``w1``) lies on the axis of ``w2``, which is the
flange's z axis, so it sits at a fixed point of the flange frame. Along the chain the distance
from the origin of ``s1`` to that wrist point can never exceed the sum of the link offsets
``s1 -> e0 -> e1 -> w0 -> w1`` (triangle inequality; 0.748 m for Baxter, against 0.745 m
reached with the elbow straight). The origin of ``s1`` itself turns about the vertical axis of
``s0`` on a circle (radius 0.069 m, 0.40 m above the base). So a flange pose whose wrist point
is farther than that sum from every point of the circle has no IK solution, whatever the
seeds; the test is a necessary condition, never a sufficient one.

    bound = reach_bound(cell)
    ok = bound.within(arm, T_base_grasp_batch, pregrasp_offset_m=0.10)

The planner drops the candidates outside the bound before IK (and before pair selection), so
it neither spends IK attempts on certain failures nor lets them crowd reachable grasps out.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .cell import ARMS, CellModel, load_cell_model
from .ik import pregrasp_pose

#: slack on the bound (m): model rounding only; the bound is already an over-estimate
REACH_SLACK_M = 0.002


@dataclass(frozen=True)
class ArmReach:
    axis_point: np.ndarray        # (3,) a point on the s0 axis, base frame
    axis: np.ndarray              # (3,) unit direction of the s0 axis
    circle_radius: float          # distance of the s1 origin from the s0 axis
    circle_height: float          # the s1 origin's height along the axis from axis_point
    span: float                   # upper bound of |s1 origin -> wrist point|
    wrist_in_flange: np.ndarray   # (3,) the wrist point in the flange frame


@dataclass(frozen=True)
class ReachBound:
    arms: dict                    # arm -> ArmReach
    T_flange_grasp: np.ndarray    # (4,4) the grasp frame in the flange frame

    def wrist_points(self, arm: str, T_base_grasp: np.ndarray) -> np.ndarray:
        """(K,3) wrist points of grasp poses (K,4,4) (or one (4,4))."""
        a = self.arms[arm]
        P = np.asarray(T_base_grasp, float).reshape(-1, 4, 4)
        F = P @ np.linalg.inv(self.T_flange_grasp)
        return F[:, :3, :3] @ a.wrist_in_flange + F[:, :3, 3]

    def margin(self, arm: str, T_base_grasp: np.ndarray) -> np.ndarray:
        """(K,) the arm's span minus the wrist point's distance from the s1 circle (m): < 0 is
        certainly out of reach."""
        a = self.arms[arm]
        d = self.wrist_points(arm, T_base_grasp) - a.axis_point
        h = d @ a.axis
        rho = np.linalg.norm(d - np.outer(h, a.axis), axis=1)
        dist = np.hypot(rho - a.circle_radius, h - a.circle_height)
        return a.span - dist

    def within(self, arm: str, T_base_grasp: np.ndarray, pregrasp_offset_m: float = 0.0) -> np.ndarray:
        """(K,) bool: neither the grasp nor its pre-grasp (backed off ``pregrasp_offset_m``
        along the approach axis) is certainly out of the arm's reach."""
        P = np.asarray(T_base_grasp, float).reshape(-1, 4, 4)
        ok = self.margin(arm, P) >= -REACH_SLACK_M
        if pregrasp_offset_m > 0:
            ok &= self.margin(arm, pregrasp_pose(P, pregrasp_offset_m)) >= -REACH_SLACK_M
        return ok


def reach_bound(cell: CellModel) -> ReachBound:
    """The bound of each arm, read from the cell's kinematic model at its neutral pose."""
    m = cell.model
    d = m.createData()
    pin.forwardKinematics(m, d, cell.q_neutral)
    pin.updateFramePlacements(m, d)
    arms = {}
    for arm in ARMS:
        jid = {n: m.getJointId(f"{arm}_{n}") for n in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")}
        s0 = d.oMi[jid["s0"]]
        axis = s0.rotation @ np.array([0.0, 0.0, 1.0])       # s0 is a revolute joint about its z
        s1 = d.oMi[jid["s1"]].translation - s0.translation
        h = float(s1 @ axis)
        r = float(np.linalg.norm(s1 - h * axis))
        span = sum(float(np.linalg.norm(m.jointPlacements[jid[n]].translation)) for n in ("e0", "e1", "w0", "w1"))
        T_f = d.oMf[cell.flange_frame_id[arm]].homogeneous
        w = np.linalg.inv(T_f) @ np.r_[d.oMi[jid["w1"]].translation, 1.0]
        arms[arm] = ArmReach(s0.translation.copy(), axis, r, h, span, w[:3])
    return ReachBound(arms, np.asarray(cell.gripper.T_gripper_grasp, float))


@functools.lru_cache(maxsize=4)
def default_reach_bound(gripper: str = "baxter_electric") -> ReachBound:
    """The bound for the cell of config/cell.yaml with ``gripper`` (cached)."""
    return reach_bound(load_cell_model(gripper, with_collisions=False))
