"""IK benchmark: time per pose for grasp targets on the table, both arms, collision checks on.

Targets: grasp poses over the workspace (random position, approach tilted up to 45 deg from
vertical, random rotation about the approach axis), each arm on its own side plus the middle.
Reports the median/p90 time of one flange IK (all targets, and solved ones only: a target
that cannot be reached costs every seed), of grasp + pre-grasp, and the success rates. Some
sampled orientations are outside Baxter's wrist limits (64 seeds x 300 iterations do not solve
them either), so the success rate is below 1 by construction.
"""
from __future__ import annotations

import time

import numpy as np
from scipy.spatial.transform import Rotation

from ..cellconfig import load_cell_config
from ..kinematics import IKConfig, load_cell_model, solve_grasp_ik, solve_ik


def _targets(n: int, rng) -> list[tuple[str, np.ndarray]]:
    cell = load_cell_config()
    ws = cell.workspace
    out = []
    for i in range(n):
        arm = "left" if i % 2 == 0 else "right"
        y = rng.uniform(-0.05, ws.y_range_m[1]) * (1 if arm == "left" else -1)
        p = np.array([rng.uniform(*ws.x_range_m), y, cell.table.height_m + rng.uniform(0.03, 0.15)])
        tilt = Rotation.from_rotvec(rng.normal(size=3) * 0.0 + np.r_[rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0])
        R = tilt.as_matrix() @ np.diag([1.0, -1.0, -1.0]) @ Rotation.from_euler("z", rng.uniform(-np.pi, np.pi)).as_matrix()
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, p
        out.append((arm, T))
    return out


def run(quick: bool = False) -> dict:
    rng = np.random.default_rng(0)
    cell = load_cell_model()
    data, gdata = cell.data()
    cfg = IKConfig()
    targets = _targets(20 if quick else 200, rng)
    T_gf = np.linalg.inv(cell.gripper.T_gripper_grasp)
    single, single_ok, pair, ok_single, ok_pair = [], [], [], 0, 0
    solve_ik(cell, data, cell.q_neutral, "left", targets[0][1] @ T_gf, cfg, gdata)  # warm-up
    for arm, T in targets:
        t = time.perf_counter()
        r = solve_ik(cell, data, cell.q_neutral, arm, T @ T_gf, cfg, gdata)
        single.append(time.perf_counter() - t)
        ok_single += r.success
        if r.success:
            single_ok.append(single[-1])
        t = time.perf_counter()
        pre, g = solve_grasp_ik(cell, data, gdata, cell.q_neutral, arm, T, cfg)
        pair.append(time.perf_counter() - t)
        ok_pair += pre.success and g.success
    return {
        "poses": len(targets),
        "median_ms": round(1e3 * float(np.median(single)), 2),
        "p90_ms": round(1e3 * float(np.percentile(single, 90)), 2),
        "median_ms_solved": round(1e3 * float(np.median(single_ok)), 2) if single_ok else None,
        "grasp_and_pregrasp_median_ms": round(1e3 * float(np.median(pair)), 2),
        "success_rate": round(ok_single / len(targets), 3),
        "grasp_and_pregrasp_success_rate": round(ok_pair / len(targets), 3),
        "num_seeds": cfg.num_seeds, "max_iters": cfg.max_iters,
        "collision_pairs": len(cell.collision.collisionPairs),
        "goal_median_ms": 20.0,
    }
