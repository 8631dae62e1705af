"""Bag replay tier, across processes: the README's main job.

`python -m grasp_nodes.demo` runs on the demo's bags, prints a plan with a status, writes its
picture, and every node exits cleanly. Every bundled bag's plans are checked against its ground
truth in test_bag_suite.py (one graph for the whole suite).
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from rosharness import ROOT, ros_env

from grasp_nodes.bags.suite import BY_NAME
from grasp_nodes.status import Status

DEMO_BAGS = ["mug_handle", "basin_rim"]      # the demo's default and the README's dual example


@pytest.mark.parametrize("bag", DEMO_BAGS)
def test_demo_main_job(bag, domain_id, tmp_path):
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "grasp_nodes.demo", "--bag", str(ROOT / "bags" / bag),
                        "--out", str(out), "--timeout", "120"], env=ros_env(domain_id), cwd=tmp_path,
                       capture_output=True, text=True, timeout=400)
    report = json.loads(r.stdout[r.stdout.index("{"):])
    assert report["status"] in Status.__members__ and report["attempts"]
    # clean exits first: a node that did not exit 0 is the likelier cause of a non-zero demo
    bad = {k: c for k, c in report["exit_codes"].items() if c != 0}
    assert not bad, {k: (c, (out / "logs" / f"{k.replace('/', '_')}.log").read_text()[-1500:]) for k, c in bad.items()}
    assert r.returncode == (0 if report["status"] == "SUCCESS" else 1), (report["status"], r.stderr[-2000:])
    spec = BY_NAME[bag]
    assert (report["parsed"]["object"], report["parsed"]["parts"], report["mode"]) == (
        spec.target, list(spec.parts), spec.mode)
    png = out / "demo.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

