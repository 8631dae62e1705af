"""Bag replay tier, across processes: the whole graph on every bundled bag.

1. The README's main job (`python -m grasp_nodes.demo`) runs, prints a plan with a status,
   writes its picture, and every node exits cleanly.
2. Plans from the running graph are checked against the bag's ground truth: the chosen grasps
   close on the requested part of the target object (contacts on its mesh, rebuilt from the
   recorded category, seed and pose) and the IK solutions reproduce the grasp poses by forward
   kinematics. Sampling is stochastic, so several plans are made and at least 2 of 6 must pass
   every check (the measured rate is in docs/kinematics_and_planning.md, `bench plan`).
"""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from rosharness import ROOT, ros_env

from grasp_nodes import conversions as cv
from grasp_nodes.bags.scenebag import read_scene_frames
from grasp_nodes.demo import GraphSession
from grasp_nodes.grasping.contacts import close_fingers
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.gripper import load_gripper
from grasp_nodes.kinematics import forward_kinematics, load_cell_model
from grasp_nodes.objects import make_object
from grasp_nodes.status import Status

BAGS = sorted(p.name for p in (ROOT / "bags").iterdir() if (p / "metadata.yaml").is_file())
EXPECTED = {"mug_handle": ("mug", ["handle"], "single"), "basin_rim": ("basin", ["rim"], "dual")}
PLANS, NEEDED = 6, 2


def test_every_bag_has_an_expectation():
    assert set(BAGS) == set(EXPECTED)


@pytest.mark.parametrize("bag", BAGS)
def test_demo_main_job(bag, domain_id, tmp_path):
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "grasp_nodes.demo", "--bag", str(ROOT / "bags" / bag),
                        "--out", str(out), "--timeout", "120"], env=ros_env(domain_id), cwd=tmp_path,
                       capture_output=True, text=True, timeout=400)
    report = json.loads(r.stdout[r.stdout.index("{"):])
    assert report["status"] in Status.__members__ and report["attempts"]
    assert r.returncode == (0 if report["status"] == "SUCCESS" else 1)
    obj, parts, mode = EXPECTED[bag]
    assert (report["parsed"]["object"], report["parsed"]["parts"], report["mode"]) == (obj, parts, mode)
    assert all(code == 0 for code in report["exit_codes"].values()), report["exit_codes"]
    png = out / "demo.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def plan_errors(res, bag) -> list[str]:
    """Why a plan does not satisfy the ground truth (empty when it does)."""
    obj_name, parts, mode = EXPECTED[bag]
    if res.status != Status.SUCCESS:
        return [f"{Status(res.status).name}: {res.message}"]
    gt = read_scene_frames(ROOT / "bags" / bag)[0].ground_truth
    i = list(gt.categories).index(obj_name)
    obj = make_object(obj_name, int(gt.object_seeds[i]))
    T_base_obj = cv.pose_to_matrix(gt.object_poses[i])
    mesh, gripper = mesh_from_object(obj), load_gripper("baxter_electric")
    label = obj.part_names.index(parts[0])
    cell = load_cell_model()
    data, _ = cell.data()
    errors = []
    if len(res.grasps) != (2 if mode == "dual" else 1):
        errors.append(f"{len(res.grasps)} grasps for a {mode}-arm plan")
    for g, js in zip(res.grasps, res.grasp_joints):
        arm = "left" if g.arm == 0 else "right"
        T = cv.pose_to_matrix(g.pose.pose)
        c = close_fingers(mesh, gripper, np.linalg.inv(T_base_obj) @ T, min(g.width, gripper.max_width))
        if c.parts != (label, label):
            errors.append(f"{arm} grasp touches parts {c.parts}, not {label}")
        q = cell.q_neutral.copy()
        q[cell.arm_q_idx[arm]] = js.position
        T_fk = forward_kinematics(cell, data, q, arm) @ cell.gripper.T_gripper_grasp
        if np.linalg.norm(T_fk[:3, 3] - T[:3, 3]) > 2e-3 or np.linalg.norm(T_fk[:3, :3] - T[:3, :3]) > 3e-2:
            errors.append(f"{arm} IK solution does not reproduce the grasp pose")
    if mode == "dual" and {g.arm for g in res.grasps} != {0, 1}:
        errors.append("dual plan does not use both arms")
    return errors


@pytest.mark.parametrize("bag", BAGS)
def test_plans_match_ground_truth(bag, domain_id, tmp_path):
    with GraphSession(ROOT / "bags" / bag, tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        results = [plan_errors(s.plan(timeout_s=30.0), bag) for _ in range(PLANS)]
    good = sum(not e for e in results)
    assert good >= NEEDED, f"{good}/{PLANS} plans passed: {results}"
    assert all(code == 0 for code in s.exit_codes.values()), s.exit_codes
