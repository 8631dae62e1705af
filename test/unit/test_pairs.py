"""Dual-arm pair selection on an observed cloud: collision, 4-contact force closure, spacing."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.planning import Candidates, PairConfig, cloud_contacts, select_pair
from grasp_nodes.status import GraspNodesError, Status

from geometry_fixtures import box_cloud, top_grasp  # noqa: E402


def cands(ys, energies=None, part=None):
    poses = np.array([top_grasp(y) for y in ys]).reshape(-1, 4, 4)
    e = np.asarray(energies if energies is not None else np.zeros(len(ys)), float)
    return Candidates(poses, np.full(len(ys), 0.045), e, np.asarray(part if part is not None else e, float))


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def test_cloud_contacts_on_a_box(gripper):
    cloud = box_cloud()
    from scipy.spatial import cKDTree
    c = cloud_contacts(cloud, cKDTree(cloud), gripper, top_grasp(0.1), 0.045)
    assert c.points.shape == (2, 3)
    np.testing.assert_allclose(c.points[:, 0], [0.02, -0.02], atol=2e-3)
    # normals point into the box: the +x finger's contact normal is along -x
    assert c.normals[0, 0] < -0.9 and c.normals[1, 0] > 0.9


def test_chooses_the_widest_valid_pair(gripper):
    cloud = box_cloud()
    left = cands([0.13, 0.05, 0.0])
    right = cands([-0.13, -0.05])
    res = select_pair(left, right, cloud, gripper)
    assert (res.left, res.right) == (0, 0)
    assert res.spacing_m == pytest.approx(0.26, abs=0.01)
    assert res.epsilon > 0 and res.pairs_considered == 1


def test_colliding_pairs_are_rejected(gripper):
    cloud = box_cloud()
    left = cands([0.02])
    right = cands([0.0, -0.12])
    res = select_pair(left, right, cloud, gripper)
    assert res.right == 1 and res.rejected_collision == 0   # the wide one is examined first and passes
    with pytest.raises(GraspNodesError) as e:
        select_pair(cands([0.02]), cands([0.0]), cloud, gripper)
    assert e.value.status == Status.NO_GRASP and "collision 1" in e.value.message


def test_pairs_without_contacts_fail_force_closure(gripper):
    cloud = box_cloud()
    left = cands([0.13])
    right = cands([-0.13])
    right = Candidates(np.array([top_grasp(-0.13, x=0.2)]), right.widths, right.global_energy, right.part_energy)
    with pytest.raises(GraspNodesError) as e:
        select_pair(left, right, cloud, gripper)
    assert "force closure 1" in e.value.message


def test_energy_thresholds(gripper):
    cloud = box_cloud()
    left = cands([0.13, 0.05], energies=[5.0, -1.0])
    right = cands([-0.13], energies=[-1.0])
    res = select_pair(left, right, cloud, gripper, PairConfig(max_global_energy=0.0))
    assert res.left == 1 and res.rejected_energy == 1
    res = select_pair(cands([0.13]), cands([-0.13], part=[3.0]), cloud, gripper, PairConfig(max_part_energy=10.0))
    assert res.left == 0
    with pytest.raises(GraspNodesError, match="energy rejected 1"):
        select_pair(cands([0.13]), cands([-0.13], part=[3.0]), cloud, gripper, PairConfig(max_part_energy=1.0))


def test_mirrored_scene_gives_mirrored_choice(gripper):
    cloud = box_cloud()
    a = select_pair(cands([0.13, 0.02]), cands([-0.05, -0.13]), cloud, gripper)
    mirrored = cloud * np.array([1, -1, 1])
    b = select_pair(cands([0.13, 0.05]), cands([-0.02, -0.13]), mirrored, gripper)
    assert a.spacing_m == pytest.approx(b.spacing_m, abs=0.01)


def test_bad_input(gripper):
    with pytest.raises(GraspNodesError) as e:
        select_pair(cands([0.1]), cands([-0.1]), np.zeros((3, 3)), gripper)
    assert e.value.status == Status.INVALID_REQUEST
    with pytest.raises(GraspNodesError) as e:
        select_pair(cands([]), cands([-0.1]), box_cloud(), gripper)
    assert e.value.status == Status.NO_GRASP
    with pytest.raises(ValueError):
        Candidates(np.zeros((2, 4, 4)), np.zeros(1), np.zeros(2), np.zeros(2))


def test_reachable_order_puts_upward_approaches_last_and_keeps_rank():
    from grasp_nodes.planning.pairs import reachable_order
    down = top_grasp(0.0)                      # approach -z (from above)
    up = down.copy()
    up[:3, :3] = down[:3, :3] @ np.diag([1.0, -1.0, -1.0])   # approach +z (from under the table)
    side = np.eye(4)
    side[:3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]      # approach along +x
    poses = np.stack([up, down, side, up, down])
    assert up[2, 2] > 0.3 and down[2, 2] < 0 and abs(side[2, 2]) < 1e-9
    assert reachable_order(poses).tolist() == [1, 2, 4, 0, 3]
    assert reachable_order(np.zeros((0, 4, 4))).tolist() == []


def test_weight_check_rejects_pairs_that_let_the_object_tip(gripper):
    """Two grippers both near one end of a 0.3 m bar cannot carry a heavy bar (its weight acts at
    the middle: the pair would tip); spread pairs can, and light bars pass either way."""
    cloud = box_cloud()                         # 40 mm x 300 mm bar along y, centred at y = 0
    left, right = cands([0.14]), cands([0.06])  # both at the +y end, 80 mm apart
    light = select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=0.05))
    assert light.load_factor >= 1.5 and light.rejected_load == 0
    with pytest.raises(GraspNodesError) as e:
        select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=3.0))
    assert "weight 1" in e.value.message
    spread = select_pair(cands([0.14, 0.12]), cands([0.06, -0.13]), cloud, gripper, PairConfig(object_mass_kg=3.0))
    assert spread.right == 1 and spread.load_factor >= 1.5 and spread.rejected_load == 0
    unchecked = select_pair(left, right, cloud, gripper)
    assert np.isnan(unchecked.load_factor)


def test_weight_fallback_takes_the_pairs_that_carry_the_bare_weight_when_none_has_the_margin(gripper):
    """No pair carries 1.5 x the weight: with ``fallback_load_factor`` the pairs that carry it
    1.0 x are taken (the default), in spacing order and flagged; without it (a fallback at the
    minimum) the selection fails; a pair that carries less than the fallback is never taken."""
    cloud = box_cloud()
    left, right = cands([0.14, 0.13]), cands([0.06, 0.07])     # both near the +y end
    lf = select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=0.05)).load_factor
    mass = 0.05 * lf / 1.25              # the widest pair carries about 1.25 x this mass
    with pytest.raises(GraspNodesError, match="weight"):
        select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=mass, fallback_load_factor=1.5))
    r = select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=mass, max_results=4))
    assert r.load_fallback and 1.0 <= r.load_factor < 1.5 and r.rejected_load >= 1
    spacing = [np.linalg.norm(left.poses[a][:3, 3] - right.poses[b][:3, 3]) for a, b in r.ranked]
    assert spacing == sorted(spacing, reverse=True)
    strict = select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=0.5 * mass, fallback_load_factor=1.0))
    assert not strict.load_fallback and strict.load_factor >= 1.5      # the margin met: no fallback
    with pytest.raises(GraspNodesError, match="weight"):               # nothing carries even 1.0 x
        select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=2 * mass, fallback_load_factor=1.0))
    with pytest.raises(ValueError):
        PairConfig(fallback_load_factor=0.0).validate()


def test_cloud_index_is_memoised_by_content_and_crops_the_pad_slab_exactly(gripper):
    from grasp_nodes.grasping import cloud as C
    pts = box_cloud(ext=(0.06, 0.04, 0.10), n=6000)
    tree, spacing = C.cloud_index(pts)
    assert C.cloud_index(pts.copy())[0] is tree                      # same points: one build
    moved = pts + [0.001, 0, 0]
    assert C.cloud_index(moved)[0] is not tree                       # other points: its own
    from scipy.spatial import cKDTree
    assert spacing == pytest.approx(float(np.median(cKDTree(pts).query(pts, k=2)[0][:, 1])))
    rng, hits = np.random.default_rng(0), 0
    for _ in range(20):
        x, y, z = rng.uniform(-0.02, 0.02, 3)
        T = top_grasp(y, z=0.08 + z, x=x)
        a = rng.uniform(0, np.pi)                                    # a yaw about the approach
        T[:3, :3] = T[:3, :3] @ np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        w = rng.uniform(0.01, gripper.max_width)
        Sa, ia = C._pad_slab(pts, gripper, T, w)
        Sb, ib = C._pad_slab(pts, gripper, T, w, tree)
        assert np.array_equal(ia, ib) and np.allclose(Sa, Sb)
        hits += len(ia) > 0
    assert hits >= 10                                                # the slabs held points


def test_certificates_decide_exactly_what_the_hull_and_the_programs_would(gripper, monkeypatch):
    """A pair rejected on an earlier pair's load dual (no program of its own), or decided force-
    closed or not by least-distance certificates (no hull), is decided as the hull and its own
    program decide it: with and without the certificates, the same choice, the same counts."""
    from grasp_nodes.planning import pairs
    cloud = box_cloud()
    ys = np.linspace(0.14, -0.14, 8)
    left, right = cands(ys[:4]), cands(ys[4:][::-1])
    programs = []
    real = pairs.generators_load_factor
    monkeypatch.setattr(pairs, "generators_load_factor", lambda *a: programs.append(1) or real(*a))

    def select(mass, certificates, fallback=1.5):
        try:
            r = select_pair(left, right, cloud, gripper, PairConfig(object_mass_kg=mass, max_results=3,
                                                                    certificates=certificates,
                                                                    fallback_load_factor=fallback))
            return (r.ranked, r.rejected_load, r.rejected_force_closure, r.rejected_collision,
                    r.pairs_considered, repr(r.load_factor), r.epsilon)
        except GraspNodesError as e:
            return e.message
    fast = [select(m, True) for m in (0.0, 4.0, 6.0)]   # 4 kg: the widest pairs carry it; 6 kg: none does
    with_duals = len(programs)
    assert [select(m, False) for m in (0.0, 4.0, 6.0)] == fast
    assert "weight 15" in fast[2] and fast[1][1] == 0
    assert len(programs) - with_duals >= 2 * with_duals    # the duals spared most programs
    # with the weight fallback (the default, 1.0 x) the duals reject only below it: the same answers
    soft = [select(m, True, 1.0) for m in (4.0, 6.0, 12.0)]
    assert [select(m, False, 1.0) for m in (4.0, 6.0, 12.0)] == soft
    assert soft[0] == fast[1] and soft[1][0] and "weight" in soft[2]
    wide = select_pair(cands([0.13, 0.05, 0.0]), cands([-0.13, -0.05, 0.02]), cloud, gripper,
                       PairConfig(max_results=9))
    assert wide.ranked == select_pair(cands([0.13, 0.05, 0.0]), cands([-0.13, -0.05, 0.02]), cloud, gripper,
                                      PairConfig(max_results=9, certificates=False)).ranked
