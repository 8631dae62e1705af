"""Damped-least-squares IK for one Baxter arm on the configuration manifold.

    res = solve_ik(cell, data, q0, "left", T_base_flange, IKConfig())

Steps with ``pin.integrate`` (never q + v) along the 7 arm joints only, clamps to joint limits,
restarts from several seeds, and checks the solution for self-collision and table collision.
Targets are flange poses (``left_gripper`` / ``right_gripper``); :func:`solve_grasp_ik` takes a
grasp pose (grasp frame of grasp_nodes.gripper) and also solves the pre-grasp.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .cell import ARMS, CellModel


@dataclass(frozen=True)
class IKConfig:
    max_iters: int = 150
    damping: float = 1e-3
    step: float = 1.0
    pos_tol_m: float = 1e-3
    rot_tol_rad: float = 1e-2
    num_seeds: int = 8
    seed: int = 0
    check_collisions: bool = True
    pregrasp_offset_m: float = 0.10

    def validate(self) -> "IKConfig":
        if self.max_iters < 1 or self.num_seeds < 1:
            raise ValueError("max_iters and num_seeds must be >= 1")
        if not (self.damping > 0 and self.step > 0 and self.pos_tol_m > 0 and self.rot_tol_rad > 0):
            raise ValueError("damping, step and tolerances must be positive")
        if not 0 <= self.pregrasp_offset_m < 1.0:
            raise ValueError("pregrasp_offset_m must be in [0, 1) m")
        return self


@dataclass(frozen=True)
class IKResult:
    success: bool
    q: np.ndarray                  # full configuration (nq,)
    arm_q: np.ndarray              # the arm's 7 joint values, radians
    position_error_m: float
    orientation_error_rad: float
    iterations: int
    reason: str = ""               # "" on success, else "unreachable" | "collision" | "invalid target"
    collisions: tuple = field(default=())


def forward_kinematics(cell: CellModel, data, q: np.ndarray, arm: str) -> np.ndarray:
    """T_base_flange (4,4) of an arm at configuration q."""
    pin.forwardKinematics(cell.model, data, q)
    fid = cell.flange_frame_id[arm]
    return pin.updateFramePlacement(cell.model, data, fid).homogeneous.copy()


def pregrasp_pose(T_base_grasp: np.ndarray, offset_m: float) -> np.ndarray:
    """The grasp pose (4,4), or poses (...,4,4), backed off by ``offset_m`` along the approach
    axis (+z of the grasp frame)."""
    T = np.array(T_base_grasp, dtype=float)
    T[..., :3, 3] = T[..., :3, 3] - offset_m * T[..., :3, 2]
    return T


def _collisions(cell: CellModel, data, gdata, q) -> tuple:
    if len(cell.collision.collisionPairs) == 0:
        return ()
    pin.updateGeometryPlacements(cell.model, data, cell.collision, gdata, q)
    hits = []
    for k, cp in enumerate(cell.collision.collisionPairs):
        if pin.computeCollision(cell.collision, gdata, k):
            a = cell.collision.geometryObjects[cp.first].name
            b = cell.collision.geometryObjects[cp.second].name
            hits.append((a, b))
            break
    return tuple(hits)


def _seeds(cell: CellModel, q0: np.ndarray, arm: str, n: int, rng) -> list[np.ndarray]:
    idx = cell.arm_q_idx[arm]
    lo, hi = cell.lower[idx], cell.upper[idx]
    seeds = [q0.copy()]
    # a typical "reach forward and down" posture, mirrored for the right arm
    typical = np.array([0.0, -0.55, 0.0, 1.2, 0.0, 0.9, 0.0])
    if arm == "right":
        typical = typical * np.array([-1, 1, -1, 1, -1, 1, -1])
    q = q0.copy()
    q[idx] = np.clip(typical, lo, hi)
    seeds.append(q)
    while len(seeds) < n:
        q = q0.copy()
        q[idx] = rng.uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))
        seeds.append(q)
    return seeds[:n]


def solve_ik(cell: CellModel, data, q0: np.ndarray, arm: str, T_target: np.ndarray, cfg: IKConfig,
             gdata=None) -> IKResult:
    """IK of ``arm``'s flange to ``T_target`` (4,4, base frame). Other joints keep q0's values."""
    if arm not in ARMS:
        raise ValueError(f"arm must be one of {ARMS}, got {arm!r}")
    T_target = np.asarray(T_target, dtype=float)
    if T_target.shape != (4, 4) or not np.all(np.isfinite(T_target)):
        return IKResult(False, q0.copy(), q0[cell.arm_q_idx[arm]].copy(), np.inf, np.inf, 0, "invalid target")
    target = pin.SE3(T_target[:3, :3], T_target[:3, 3])
    model = cell.model
    fid = cell.flange_frame_id[arm]
    vi, qi = cell.arm_v_idx[arm], cell.arm_q_idx[arm]
    lo, hi = cell.lower[qi], cell.upper[qi]
    rng = np.random.default_rng(cfg.seed)
    best = None
    total_iters = 0
    for q in _seeds(cell, np.asarray(q0, float), arm, cfg.num_seeds, rng):
        for it in range(cfg.max_iters):
            total_iters += 1
            pin.forwardKinematics(model, data, q)
            M = pin.updateFramePlacement(model, data, fid)
            err = pin.log6(M.actInv(target)).vector      # in the flange (LOCAL) frame
            pe, re = np.linalg.norm(M.translation - target.translation), np.linalg.norm(err[3:])
            if pe < cfg.pos_tol_m and re < cfg.rot_tol_rad:
                break
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)[:, vi]
            Je = pin.Jlog6(M.actInv(target)) @ J
            # Levenberg-Marquardt style damping grows with the error; steps limited to 0.4 rad
            lam = cfg.damping + 1e-2 * float(err @ err)
            dq = Je.T @ np.linalg.solve(Je @ Je.T + lam * np.eye(6), err)
            n = np.linalg.norm(dq)
            if n > 0.4:
                dq *= 0.4 / n
            v = np.zeros(model.nv)
            v[vi] = cfg.step * dq
            q = pin.integrate(model, q, v)
            q[qi] = np.clip(q[qi], lo, hi)
        pin.forwardKinematics(model, data, q)
        M = pin.updateFramePlacement(model, data, fid)
        pe = float(np.linalg.norm(M.translation - target.translation))
        re = float(np.linalg.norm(pin.log3(M.rotation.T @ target.rotation)))
        ok = pe < cfg.pos_tol_m and re < cfg.rot_tol_rad
        hits = ()
        if ok and cfg.check_collisions and gdata is not None:
            hits = _collisions(cell, data, gdata, q)
        res = IKResult(ok and not hits, q.copy(), q[qi].copy(), pe, re, total_iters,
                       "" if ok and not hits else ("collision" if hits else "unreachable"), hits)
        if res.success:
            return res
        if best is None or (res.reason == "collision" and best.reason != "collision") or \
                (res.reason == best.reason and pe + 0.1 * re < best.position_error_m + 0.1 * best.orientation_error_rad):
            best = res
    return best


def solve_grasp_ik(cell: CellModel, data, gdata, q0: np.ndarray, arm: str, T_base_grasp: np.ndarray,
                   cfg: IKConfig) -> tuple[IKResult, IKResult]:
    """Solve the pre-grasp first, then the grasp seeded from it (a straight approach)."""
    T_gf = np.linalg.inv(cell.gripper.T_gripper_grasp)         # grasp -> flange
    T_pre = pregrasp_pose(T_base_grasp, cfg.pregrasp_offset_m) @ T_gf
    pre = solve_ik(cell, data, q0, arm, T_pre, cfg, gdata)
    if not pre.success:
        return pre, pre
    grasp = solve_ik(cell, data, pre.q, arm, np.asarray(T_base_grasp) @ T_gf,
                     IKConfig(**{**cfg.__dict__, "num_seeds": max(2, cfg.num_seeds // 2)}), gdata)
    return pre, grasp


@dataclass(frozen=True)
class TargetSolution:
    """One target of :func:`solve_targets`: the arm's grasp and pre-grasp solution, or why not.

    ``failure`` is "" on success, else "unreachable" | "collision" | "invalid target";
    ``at`` names the pose that failed ("pregrasp" | "grasp", "" on success); ``collision`` the
    two geometry names that touched (empty unless failure == "collision"). Joint values are the
    arm's 7 joints (radians, order of :meth:`CellModel.arm_joint_names`), valid on success.
    """
    arm: str
    success: bool
    failure: str = ""
    at: str = ""
    collision: tuple = ()
    grasp_q: np.ndarray = field(default_factory=lambda: np.zeros(0))
    pregrasp_q: np.ndarray = field(default_factory=lambda: np.zeros(0))
    position_error_m: float = float("inf")
    orientation_error_rad: float = float("inf")
    joint_names: tuple = ()


def solve_targets(cell: CellModel, data, gdata, q0: np.ndarray, targets, cfg: IKConfig) -> list[TargetSolution]:
    """Solve grasp targets ``[(arm, T_base_grasp (4,4)), ...]`` in the given order.

    Each target is solved with the configuration the earlier successes left (so a later arm's
    collisions with an earlier arm count); a failed target leaves the configuration as it was
    and the later targets are still solved, so every target gets its own verdict.
    """
    q = np.asarray(q0, float).copy()
    out = []
    for arm, T in targets:
        pre, grasp = solve_grasp_ik(cell, data, gdata, q, arm, T, cfg)
        if pre.success and grasp.success:
            out.append(TargetSolution(arm, True, grasp_q=grasp.arm_q.copy(), pregrasp_q=pre.arm_q.copy(),
                                      position_error_m=grasp.position_error_m,
                                      orientation_error_rad=grasp.orientation_error_rad,
                                      joint_names=tuple(cell.arm_joint_names(arm))))
            q = grasp.q
        else:
            bad = grasp if pre.success else pre
            out.append(TargetSolution(arm, False, bad.reason, "grasp" if pre.success else "pregrasp",
                                      tuple(bad.collisions[0]) if bad.collisions else (),
                                      position_error_m=bad.position_error_m,
                                      orientation_error_rad=bad.orientation_error_rad,
                                      joint_names=tuple(cell.arm_joint_names(arm))))
    return out
