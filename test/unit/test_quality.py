"""Contacts, friction cones, force closure, epsilon and antipodal sampling."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.antipodal import sample_antipodal
from grasp_nodes.grasping.contacts import close_fingers, close_fingers_batch, part_hit
from grasp_nodes.grasping.mesh import mesh_from_object, validate_mesh
from grasp_nodes.grasping.quality import (contact_wrenches, dual_grasp_quality, epsilon_quality,
                                          force_closure, friction_cone_edges, grasp_quality)
from grasp_nodes.grasping.shapes import box_object, cylinder_object, mug_like_object

MU = 1.0
from geometry_fixtures import pose


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


@pytest.fixture(scope="module")
def box():
    o = box_object((0.04, 0.06, 0.10))
    return o, mesh_from_object(o)


def quality(mesh, obj, c, mu=MU):
    return grasp_quality(c, mu, obj.com, mesh.characteristic_length)


def test_friction_cone_edges():
    e = friction_cone_edges([0, 0, 1], 0.5, m=8)
    assert e.shape == (8, 3)
    assert np.allclose(e[:, 2], 1.0)
    assert np.allclose(np.linalg.norm(e[:, :2], axis=1), 0.5)


def test_box_squeezed_across_faces_is_force_closed(gripper, box):
    obj, mesh = box
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    c = close_fingers(mesh, gripper, T)
    assert c.both
    assert c.closed_width == pytest.approx(0.04, abs=1e-6)
    assert np.allclose(c.contacts[0].normal, [-1, 0, 0]) and np.allclose(c.contacts[1].normal, [1, 0, 0])
    assert c.contacts[0].point[0] == pytest.approx(0.02) and c.contacts[1].point[0] == pytest.approx(-0.02)
    q = quality(mesh, obj, c)
    assert q.force_closure and q.epsilon > 0.05
    # friction still closes it at mu = 0.2 (normals along the closing line), with less margin
    q2 = quality(mesh, obj, c, mu=0.2)
    assert q2.force_closure and q2.epsilon < q.epsilon


def test_grasp_with_contacts_on_one_face_is_not_closed(box):
    obj, mesh = box
    L = mesh.characteristic_length
    P = np.array([[0.02, -0.01, 0.05], [0.02, 0.01, 0.05]])
    N = np.array([[-1, 0, 0], [-1, 0, 0]], float)
    W = contact_wrenches(P, N, MU, obj.com, L, torsion=np.full(2, 0.005))
    assert not force_closure(W) and epsilon_quality(W) == 0.0


def test_normals_outside_the_friction_cone_are_not_closed(box):
    obj, mesh = box
    L = mesh.characteristic_length
    # contacts offset along y so the closing line makes 45 deg with both normals
    P = np.array([[0.02, 0.02, 0.05], [-0.02, -0.02, 0.05]])
    N = np.array([[-1, 0, 0], [1, 0, 0]], float)
    tors = np.full(2, 0.005)
    assert force_closure(contact_wrenches(P, N, 1.2, obj.com, L, torsion=tors))      # atan 1.2 > 45
    assert not force_closure(contact_wrenches(P, N, 0.8, obj.com, L, torsion=tors))  # atan 0.8 < 45


def test_hard_point_contacts_cannot_resist_torsion(box):
    obj, mesh = box
    P = np.array([[0.02, 0, 0.05], [-0.02, 0, 0.05]])
    N = np.array([[-1, 0, 0], [1, 0, 0]], float)
    assert not force_closure(contact_wrenches(P, N, MU, obj.com, mesh.characteristic_length))


def test_mirrored_and_swapped_grasps_score_the_same(gripper, box):
    obj, mesh = box
    # off-centre grasp and its mirror image through the box's x = 0 / y = 0 planes
    T = pose([1, 0, 0], [0, 0, -1], [0.0, 0.012, 0.07])
    M = pose([-1, 0, 0], [0, 0, -1], [0.0, -0.012, 0.07])     # rotated half a turn about z
    S = pose([-1, 0, 0], [0, 0, 1], [0.0, 0.012, 0.07])       # fingers swapped, approach flipped
    eps = [quality(mesh, obj, close_fingers(mesh, gripper, X)).epsilon for X in (T, M, S)]
    assert eps[0] > 0
    assert eps[1] == pytest.approx(eps[0], rel=1e-6)
    assert eps[2] == pytest.approx(eps[0], rel=1e-6)


def test_cylinder_side_grasp_closed_and_centred_better(gripper):
    obj = cylinder_object(radius=0.02, height=0.12)
    mesh = mesh_from_object(obj)
    e = []
    for z in (0.06, 0.10):
        T = pose([0, 1, 0], [1, 0, 0], [0, 0, z])      # approach along +x, close along y
        c = close_fingers(mesh, gripper, T)
        q = quality(mesh, obj, c)
        assert c.both and q.force_closure
        e.append(q.epsilon)
    assert e[0] > e[1]          # the grasp through the COM resists more


def test_free_space_grasp_has_no_contacts(gripper, box):
    obj, mesh = box
    c = close_fingers(mesh, gripper, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.3]))
    assert not c.both and c.parts == (-1, -1)
    q = quality(mesh, obj, c)
    assert not q.force_closure and q.epsilon == 0.0


def test_dual_grasp_four_contacts(gripper):
    obj = box_object((0.04, 0.30, 0.04))
    mesh = mesh_from_object(obj)
    L = mesh.characteristic_length
    a = close_fingers(mesh, gripper, pose([1, 0, 0], [0, 0, -1], [0, -0.12, 0.03]))
    b = close_fingers(mesh, gripper, pose([1, 0, 0], [0, 0, -1], [0, 0.12, 0.03]))
    q = dual_grasp_quality(a, b, MU, obj.com, L)
    assert q.force_closure and q.n_contacts == 4
    # two grippers spread along the bar resist the bar's torques better than one at its end
    assert q.epsilon > grasp_quality(a, MU, obj.com, L).epsilon
    # one gripper missing -> not a dual grasp
    miss = close_fingers(mesh, gripper, pose([1, 0, 0], [0, 0, -1], [0, 0.5, 0.03]))
    assert not dual_grasp_quality(a, miss, MU, obj.com, L).force_closure


def test_part_hit_on_handle(gripper):
    obj = mug_like_object()
    mesh = mesh_from_object(obj)
    # grip bar of the handle: upright bar of 2 cm section at x = 0.035 + 0.045 - 0.01
    xg = 0.035 + 0.045 - 0.01
    T = pose([0, 1, 0], [-1, 0, 0], [xg, 0, 0.045])      # approach from +x, close along y
    c = close_fingers(mesh, gripper, T)
    assert c.both and part_hit(c, 1) and not part_hit(c, 0)
    assert c.closed_width == pytest.approx(0.02, abs=1e-6)
    body = close_fingers(mesh, gripper, pose([0, 1, 0], [0, 0, -1], [0, 0.0, 0.08]))
    assert not body.both          # a 7 cm body does not fit in the 5.8 cm opening


def test_antipodal_sampling_box_and_part(gripper, box):
    obj, mesh = box
    A = sample_antipodal(mesh, gripper, 64, seed=3)
    assert A.poses.shape == (64, 4, 4) and A.widths.shape == (64,) and A.faces.shape == (64, 2)
    assert np.allclose(A.widths, 0.04, atol=1e-6)        # only the 4 cm span fits
    R = A.poses[:, :3, :3]
    assert np.allclose(np.einsum("nij,nik->njk", R, R), np.eye(3), atol=1e-9)
    assert np.allclose(np.linalg.det(R), 1.0)
    # the pads land on the sampled contacts
    cs = close_fingers_batch(mesh, gripper, A.poses)
    assert all(c.both for c in cs)
    assert np.allclose([c.closed_width for c in cs], A.widths, atol=1e-6)
    for c, pts in zip(cs[:8], A.points[:8]):
        assert np.linalg.norm(c.contacts[0].point - pts[0]) < gripper.pad_width
    # deterministic for a seed
    B = sample_antipodal(mesh, gripper, 64, seed=3)
    assert np.array_equal(A.poses, B.poses)
    # restricted to a part of the mug-like object: the handle
    m = mug_like_object()
    mm = mesh_from_object(m)
    H = sample_antipodal(mm, gripper, 40, seed=0, part=1)
    assert len(H) == 40 and np.all(H.parts[:, 0] == 1)
    # a part that does not exist -> typed empty result
    E = sample_antipodal(mm, gripper, 10, seed=0, part=7)
    assert len(E) == 0 and E.poses.shape == (0, 4, 4) and E.widths.dtype == float


def test_antipodal_table_aware_standoff(gripper):
    obj = box_object((0.03, 0.2, 0.03))
    mesh = mesh_from_object(obj)
    A = sample_antipodal(mesh, gripper, 200, seed=1, table_z=0.0)
    assert np.all(A.poses[:, 2, 2] <= 1e-9)              # every approach points down


def test_antipodal_axis_cone_tilts_the_closing_axis_within_the_friction_cone(gripper):
    obj = box_object((0.03, 0.2, 0.03))
    mesh = mesh_from_object(obj)
    A = sample_antipodal(mesh, gripper, 200, seed=1, axis_cone=0.35)
    assert len(A) == 200
    # the closing axis against the normals of the faces it lands on: tilted, within the cone
    n0 = mesh.face_normals[A.faces[:, 0]]
    cos = np.abs(np.sum(A.poses[:, :3, 0] * n0, axis=1))
    assert cos.min() >= np.cos(0.35) - 1e-6 and cos.min() < np.cos(0.1)
    N = sample_antipodal(mesh, gripper, 50, seed=1)      # no cone: along the normals
    assert np.allclose(np.abs(np.sum(N.poses[:, :3, 0] * mesh.face_normals[N.faces[:, 0]], 1)), 1.0)
    with pytest.raises(ValueError, match="axis_cone"):
        sample_antipodal(mesh, gripper, 10, axis_cone=0.8)     # beyond atan(mu = 1)


def test_degenerate_and_open_meshes_raise():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    with pytest.raises(ValueError, match="watertight"):
        validate_mesh(v, np.array([[0, 1, 2], [0, 1, 3]]))
    with pytest.raises(ValueError, match="zero-area"):
        validate_mesh(np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 0, 1]], float),
                      np.array([[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 2, 3]]))
    with pytest.raises(ValueError, match="non-empty"):
        validate_mesh(np.zeros((0, 3)), np.zeros((0, 3), int))
    with pytest.raises(ValueError, match="NaN"):
        validate_mesh(np.full((4, 3), np.nan), np.array([[0, 1, 2]]))
    with pytest.raises(ValueError, match="out of range"):
        validate_mesh(v, np.array([[0, 1, 9]]))


def test_load_factor_matches_the_friction_bounds():
    from grasp_nodes.grasping.quality import load_factor
    P = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    N = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    # a centred pinch holds 2 mu F of weight: 1 kg with mu 1, 20 N -> 40 / 9.81 times
    assert load_factor(P, N, 1.0, [0, 0, 0], 9.81, 20.0) == pytest.approx(2 * 20 / 9.81, rel=1e-6)
    assert load_factor(P, N, 0.5, [0, 0, 0], 9.81, 20.0) == pytest.approx(20 / 9.81, rel=1e-6)
    # the weight 0.12 m off the pinch axis: only torsion resists the torque (tau = 2 gamma mu F)
    off = load_factor(P, N, 1.0, [0, 0.12, 0], 9.81, 20.0, torsion=np.full(2, 0.005))
    assert off == pytest.approx(2 * 0.005 * 20 / (9.81 * 0.12), rel=0.05)
    # two pinches 0.3 m apart share the weight, and carry an off-centre one by a couple
    P4 = np.array([[0.01, 0.15, 0], [-0.01, 0.15, 0], [0.01, -0.15, 0], [-0.01, -0.15, 0]])
    N4 = np.array([[-1.0, 0, 0], [1, 0, 0], [-1, 0, 0], [1, 0, 0]])
    assert load_factor(P4, N4, 1.0, [0, 0, 0], 9.81, 20.0) == pytest.approx(4 * 20 / 9.81, rel=1e-6)
    assert 0 < load_factor(P4, N4, 1.0, [0, 0.3, 0], 9.81, 20.0) < load_factor(P4, N4, 1.0, [0, 0, 0], 9.81, 20.0)
    # contacts that cannot push up at all (frictionless, horizontal normals) hold nothing
    assert load_factor(P, N, 0.0, [0, 0, 0], 9.81, 20.0) == 0.0


def _random_contact_sets(n, seed=0):
    """Wrench generators of 2-4 soft contacts on random points of a ~5 cm object: about half
    force-closed (antipodal-ish pairs), half not."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        k = int(rng.integers(2, 5))
        P = rng.normal(size=(k, 3)) * 0.03
        N = -P + rng.normal(size=(k, 3)) * 0.02 * rng.choice([0.5, 3.0])     # roughly inward
        yield contact_wrenches(P, N, rng.choice([0.5, 0.8, 1.2]), np.zeros(3), 0.05, torsion=np.full(k, 2e-3))


def test_force_closure_certificates_agree_with_the_hull():
    """force_closure decides by least-distance certificates (origin outside, or a small simplex
    about it inside) and builds the 6-D hull only when neither is certain: the same answer as
    the Ferrari-Canny epsilon on every set, both answers occurring."""
    from grasp_nodes.grasping.quality import FC_EPS
    answers = [(force_closure(W), epsilon_quality(W) > FC_EPS) for W in _random_contact_sets(400)]
    assert all(a == b for a, b in answers)
    closed = sum(b for _, b in answers)
    assert 80 < closed < 320
    assert not force_closure(np.eye(6)) and not force_closure(np.zeros((0, 6)))       # too few generators


def test_hull_membership_certificates():
    from grasp_nodes.grasping.quality import _hull_membership
    rng = np.random.default_rng(3)
    W = rng.normal(size=(30, 6))
    assert _hull_membership(W, W[:5].mean(0)) is True                  # a convex combination
    d = rng.normal(size=6)
    d /= np.linalg.norm(d)
    beyond = (W @ d).max() + 0.1
    assert _hull_membership(W, beyond * d) is False                     # past every row along d
    assert _hull_membership(W, W[0] + 1e-3 * (W[0] - W.mean(0))) is False   # just outside a vertex


def test_load_upper_bound_is_tight_at_its_own_program_and_bounds_every_other():
    """The load program's dual certifies its own load factor exactly (strong duality) and bounds
    the load factor of any other contacts from above (weak duality): the selection rejects a
    pair on an earlier pair's dual without a program of its own only when the program would."""
    from grasp_nodes.grasping.quality import generators_load_factor, load_factor, load_generators, load_upper_bound
    rng = np.random.default_rng(1)
    duals = []
    for _ in range(60):
        k = int(rng.integers(2, 9))
        P, N = rng.normal(size=(k, 3)) * 0.05, rng.normal(size=(k, 3))
        grp, com, tors = rng.integers(0, 3, size=k), rng.normal(size=3) * 0.02, np.full(k, 2e-3)
        G, contact = load_generators(P, N, 0.8, com, 8, tors)
        s, y = generators_load_factor(G, grp[contact], 9.81, 20.0)
        assert s == load_factor(P, N, 0.8, com, 9.81, 20.0, torsion=tors, groups=grp)
        if y is None:
            continue
        assert load_upper_bound(G, grp[contact], 9.81, 20.0, y[None]) == pytest.approx(s, abs=1e-9)
        for d in duals[-10:]:
            assert load_upper_bound(G, grp[contact], 9.81, 20.0, d[None]) >= s - 1e-9
        duals.append(y)
    assert len(duals) > 40
    assert load_upper_bound(G, grp[contact], 9.81, 20.0, np.zeros((0, 6))) == np.inf
