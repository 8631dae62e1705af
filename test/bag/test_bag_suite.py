"""The bag suite (grasp_nodes.bags.suite), replayed through the running graph, across processes.

One graph serves every bag: the bag_player is replaced for each bag and the plan waits until
part_grounding holds a frame of the new bag (by stamp). Each bag's plans are checked against
its ground truth: the chosen grasps close on the requested part of the target object (contacts
on its mesh, rebuilt from the recorded category, seed and pose), the IK solutions reproduce the
grasp poses, and the grasps are stamped with a frame of this bag. Sampling is stochastic: up to ``PLANS`` plans are
made and one must pass every check (the measured per-bag rates are in bags/README.md: at the
weakest bag's lowest measured rate, 0.3 correct plans per plan on pot_handles, 16 plans all
miss with a probability of 0.3 %, 8 plans with 6 %); a bag
whose task is infeasible for a parallel jaw (expect "refuse") must be refused every time, with
the reason.
"""
from __future__ import annotations

import pytest
from rosharness import ROOT

from grasp_nodes.bags.scenebag import read_scene_frames
from grasp_nodes.bags.suite import BY_NAME, N_FRAMES, SUITE, expected_errors, spec_scene
from grasp_nodes.conversions import pose_to_matrix
from grasp_nodes.demo import GraphSession

BAGS = ROOT / "bags"
PLANS = 16
REFUSALS = 2
MAX_SUITE_BYTES = 25 * 2**20


def test_the_suite_is_what_is_bundled():
    bundled = sorted(p.name for p in BAGS.iterdir() if (p / "metadata.yaml").is_file())
    assert bundled == sorted(BY_NAME)
    size = sum(f.stat().st_size for f in BAGS.rglob("*") if f.is_file())
    assert size <= MAX_SUITE_BYTES, f"{size / 2**20:.1f} MiB"
    modes = [s.mode for s in SUITE]
    assert modes.count("single") >= 7 and modes.count("dual") >= 4
    assert any(s.occluded for s in SUITE) and any(s.n_objects[0] >= 5 for s in SUITE)


@pytest.mark.parametrize("spec", SUITE, ids=[s.name for s in SUITE])
def test_each_bag_is_its_spec(spec):
    """The bag holds the spec's instruction and the scene its seed composes (regenerated here)."""
    frames = read_scene_frames(BAGS / spec.name)
    assert len(frames) == N_FRAMES and all(f.instruction == spec.instruction for f in frames)
    gt = frames[0].ground_truth
    scene = spec_scene(spec, SUITE.index(spec))
    assert list(gt.categories) == [o.category for o in scene.objects]
    assert list(gt.object_seeds) == [int(o.seed) for o in scene.objects]
    for pose, T in zip(gt.object_poses, scene.poses):
        assert abs(pose_to_matrix(pose) - T).max() < 1e-9


@pytest.fixture(scope="module")
def graph(tmp_path_factory, domain_id_module):
    log_dir = tmp_path_factory.mktemp("suite_logs")
    with GraphSession(BAGS / SUITE[0].name, log_dir, domain_id=domain_id_module, timeout_s=120) as s:
        s.player_codes = []
        yield s
    assert not s.unclean_exits(), s.unclean_exits()
    assert all(code == 0 for code in s.player_codes), s.player_codes


@pytest.mark.parametrize("spec", SUITE, ids=[s.name for s in SUITE])
def test_bag_replays_to_its_expected_plan(graph, spec):
    bag = BAGS / spec.name
    if graph.bag != bag:
        graph.player_codes.append(graph.switch_bag(bag))
    frames = read_scene_frames(bag)
    results = []
    for _ in range(REFUSALS if spec.expect == "refuse" else PLANS):
        res = graph.plan(timeout_s=30.0)
        assert res.parsed.object == spec.target and tuple(res.parsed.parts) == spec.parts
        errors = expected_errors(res, spec, frames)
        if spec.expect == "refuse":          # every plan refused
            assert not errors, errors
            continue
        results.append(errors)
        if not errors:
            return
    if spec.expect == "plan":
        pytest.fail(f"no correct plan in {PLANS}: {results}")
