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

import pytest
from rosharness import ROOT, ros_env

from grasp_nodes.bags.scenebag import read_scene_frames
from grasp_nodes.demo import GraphSession
from grasp_nodes.evaluation import plan_errors as check_plan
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
    # clean exits first: a node that did not exit 0 is the likelier cause of a non-zero demo
    assert all(code == 0 for code in report["exit_codes"].values()), report["exit_codes"]
    assert r.returncode == (0 if report["status"] == "SUCCESS" else 1), (report["status"], r.stderr[-2000:])
    obj, parts, mode = EXPECTED[bag]
    assert (report["parsed"]["object"], report["parsed"]["parts"], report["mode"]) == (obj, parts, mode)
    png = out / "demo.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def plan_errors(res, bag) -> list[str]:
    obj_name, parts, mode = EXPECTED[bag]
    gt = read_scene_frames(ROOT / "bags" / bag)[0].ground_truth
    return check_plan(res, gt, obj_name, parts[0], mode)


@pytest.mark.parametrize("bag", BAGS)
def test_plans_match_ground_truth(bag, domain_id, tmp_path):
    with GraphSession(ROOT / "bags" / bag, tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        results = [plan_errors(s.plan(timeout_s=30.0), bag) for _ in range(PLANS)]
    good = sum(not e for e in results)
    assert good >= NEEDED, f"{good}/{PLANS} plans passed: {results}"
    assert all(code == 0 for code in s.exit_codes.values()), s.exit_codes
