"""Bag replay tier: the README's main job on every bundled bag, across processes."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from rosharness import ROOT, ros_env

BAGS = sorted(p.name for p in (ROOT / "bags").iterdir() if (p / "metadata.yaml").is_file())
EXPECTED = {"mug_handle": ("mug", ["handle"], "single"), "pot_handles": ("pot", ["handle", "handle"], "dual")}


def test_every_bag_has_an_expectation():
    assert set(BAGS) == set(EXPECTED)


@pytest.mark.parametrize("bag", BAGS)
def test_demo_replays_bag(bag, domain_id, tmp_path):
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "grasp_nodes.demo", "--bag", str(ROOT / "bags" / bag),
                        "--out", str(out), "--timeout", "120"], env=ros_env(domain_id), cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    report = json.loads(r.stdout[r.stdout.index("{"):])
    obj, parts, mode = EXPECTED[bag]
    assert report["parse"]["status"] == "SUCCESS"
    assert (report["parse"]["object"], report["parse"]["parts"], report["parse"]["mode"]) == (obj, parts, mode)
    assert report["scene"][0].endswith(obj)
    assert all(code == 0 for code in report["exit_codes"].values()), report["exit_codes"]
    png = out / "demo.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
