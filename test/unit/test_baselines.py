"""The numpy parts of the external-baseline adapters (grasp_nodes.baselines): the frame
conversions of Contact-GraspNet and GPG grasps, width fitting, the table check and the part
post-filter. Nothing here needs cgn-pytorch or grasp-pose-generator (not installed in CI)."""
import numpy as np
import pytest

from grasp_nodes.baselines import (fit_widths, frame_from_axes, part_filter, table_free,
                                   to_candidates)
from grasp_nodes.baselines.cgn import GRIPPER_DEPTH, cgn_to_grasp
from grasp_nodes.baselines.gpg import crop_to_part, gpg_to_grasp, hand_config, nn_radius
from grasp_nodes.gripper import load_gripper
from grasp_nodes.status import GraspNodesError, Status


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def _in_grasp(T, p):
    """p (3,) in the grasp frame T (4,4)."""
    return np.linalg.solve(T, np.append(p, 1.0))[:3]


# ------------------------------------------------------------------ synthetic scene
def _box_and_rod(rng, n_box=6000, n_rod=1500):
    """A 3 x 10 x 10 cm box body (x in [0, 0.03]) and a vertical rod 'handle' of radius 6 mm at
    x = 0.06 (z in [0.02, 0.08]), surfaces sampled; object frame, table at z = 0."""
    lo, hi = np.array([0.0, -0.05, 0.0]), np.array([0.03, 0.05, 0.10])
    p = rng.uniform(lo, hi, (n_box, 3))
    face = rng.integers(0, 3, n_box)
    side = rng.integers(0, 2, n_box)
    p[np.arange(n_box), face] = np.where(side, hi[face], lo[face])
    a = rng.uniform(0, 2 * np.pi, n_rod)
    rod = np.stack([0.06 + 0.006 * np.cos(a), 0.006 * np.sin(a), rng.uniform(0.02, 0.08, n_rod)], 1)
    return np.vstack([p, rod]), rod


def _grasps():
    """(poses (3,4,4), names): on the rod (closing across it along y, approach from +x), on the
    box (closing across its 3 cm along x, approach from above), and straddling box face and rod."""
    on_rod = frame_from_axes([[0, 1, 0]], [[-1, 0, 0]], [[0.06, 0.0, 0.05]])[0]
    on_box = frame_from_axes([[1, 0, 0]], [[0, 0, -1]], [[0.015, 0.0, 0.09]])[0]
    straddle = frame_from_axes([[1, 0, 0]], [[0, 0, -1]], [[0.04, 0.0, 0.05]])[0]
    return np.stack([on_rod, on_box, straddle]), ("rod", "box", "straddle")


# ------------------------------------------------------------------ frames
def test_frame_from_axes_is_a_right_handed_gripper_frame():
    T = frame_from_axes([[0, 2, 0]], [[0.1, 0, -3]], [[1, 2, 3]])[0]
    R = T[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R[:, 0], [0, 1, 0])                       # closing axis as given
    assert np.allclose(R[:, 2], [0.1, 0, -3] / np.linalg.norm([0.1, 0, -3]))
    assert np.allclose(R[:, 1], np.cross(R[:, 2], R[:, 0]))      # y = z x x
    assert np.allclose(T[:3, 3], [1, 2, 3])


def test_cgn_pose_converts_to_the_centre_between_the_contacts():
    # a Contact-GraspNet grasp as build_6d_grasps makes it: contact c, baseline x towards the
    # other finger, approach z, opening w; translation c + w/2 x - d z (the Panda base)
    c, x, z, w = np.array([0.7, -0.1, -0.12]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, -1.0]), 0.02
    T_ext = np.eye(4)
    T_ext[:3, 0], T_ext[:3, 1], T_ext[:3, 2] = x, np.cross(z, x), z
    T_ext[:3, 3] = c + w / 2 * x - GRIPPER_DEPTH * z
    T = cgn_to_grasp(T_ext[None])[0]
    assert np.allclose(T[:3, 0], x) and np.allclose(T[:3, 2], z)   # closing x, approach z (down)
    assert np.allclose(T[:3, 1], np.cross(z, x))
    assert np.allclose(T[:3, 3], c + w / 2 * x)                   # the middle of the two contacts
    # both contacts sit on the pads' inner faces (x = -+w/2) at pad-centre height
    assert np.allclose(_in_grasp(T, c), [-w / 2, 0, 0])
    assert np.allclose(_in_grasp(T, c + w * x), [w / 2, 0, 0])
    # the Panda base lies GRIPPER_DEPTH behind along the approach
    assert np.allclose(_in_grasp(T, T_ext[:3, 3]), [0, 0, -GRIPPER_DEPTH])


def test_gpg_hand_converts_to_the_pads(gripper):
    cfg = hand_config(gripper)
    # GPG's inner gap is the Baxter stroke; its fingers span the pads' lower edge to the tip
    assert np.isclose(cfg["hand_outer_diameter"] - 2 * cfg["finger_width"], gripper.max_width)
    assert np.isclose(cfg["hand_depth"], gripper.pad_length / 2 + gripper.finger_tip_z)
    assert np.isclose(nn_radius(cfg), cfg["hand_outer_diameter"] - cfg["finger_width"])
    # a GPG hand: approach +x, binormal (closing) +y, axis = approach x binormal = +z
    a, b = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    top = np.array([0.7, 0.05, -0.1])
    bottom = top - cfg["hand_depth"] * a
    T = gpg_to_grasp(a[None], b[None], top[None], gripper)[0]
    assert np.allclose(T[:3, 0], b) and np.allclose(T[:3, 2], a)
    assert np.allclose(T[:3, 1], np.cross(a, b))                  # GPG's hand axis
    assert np.allclose(_in_grasp(T, top), [0, 0, gripper.finger_tip_z])        # fingertips
    assert np.allclose(_in_grasp(T, bottom), [0, 0, -gripper.pad_length / 2])  # pads' lower edge
    assert np.allclose(T[:3, 3], top - gripper.finger_tip_z * a)


# ------------------------------------------------------------------ widths, table
def test_widths_clip_to_the_stroke_and_wider_ones_drop(gripper):
    w = np.array([0.001, 0.02, gripper.max_width, gripper.max_width + 1e-3, 0.08, np.nan])
    clipped, keep = fit_widths(w, gripper)
    assert keep.tolist() == [True, True, True, False, False, False]
    assert np.allclose(clipped, [gripper.min_width, 0.02, gripper.max_width, gripper.max_width,
                                 gripper.max_width, gripper.max_width])


def test_table_check_drops_a_gripper_reaching_below_the_table(gripper):
    above = frame_from_axes([[1, 0, 0]], [[0, 0, -1]], [[0.0, 0.0, 0.05]])[0]   # from above, tips 3 cm up
    below = frame_from_axes([[1, 0, 0]], [[0, 0, 1]], [[0.0, 0.0, 0.05]])[0]    # from below: palm in the table
    assert table_free(np.stack([above, below]), 0.03, gripper, 0.0).tolist() == [True, False]
    assert table_free(np.stack([above, below]), 0.03, gripper, None).tolist() == [True, True]


# ------------------------------------------------------------------ part post-filter
def test_part_filter_keeps_the_rod_and_drops_the_box(gripper):
    obj, rod = _box_and_rod(np.random.default_rng(0))
    P, names = _grasps()
    keep = part_filter(P, obj, rod, gripper)
    assert dict(zip(names, keep.tolist())) == {"rod": True, "box": False, "straddle": False}
    # the box as the part: the box grasp is kept, the rod grasp is not
    box = obj[: len(obj) - len(rod)]
    assert part_filter(P, obj, box, gripper).tolist() == [False, True, False]


def test_part_filter_chunks_give_the_dense_answer(gripper):
    from grasp_nodes.grasping.cloud import part_contact_mask
    rng = np.random.default_rng(1)
    obj, rod = _box_and_rod(rng)
    P, _ = _grasps()
    # jitter the three grasps into 60, some near the rod, some far from everything
    rep = np.repeat(P, 20, axis=0)
    rep[:, :3, 3] += rng.normal(0, 0.01, (60, 3))
    rep[::7, :3, 3] += 0.5
    dense = part_contact_mask(rep, obj, rod, gripper, tol=0.005)
    assert np.array_equal(part_filter(rep, obj, rod, gripper, tol=0.005, chunk=7), dense)
    assert dense.any() and not dense.all()


def test_candidates_filter_rank_and_fill_fields(gripper):
    from grasp_nodes.grasping.cloud import grasp_widths
    obj, rod = _box_and_rod(np.random.default_rng(2))
    P, _ = _grasps()
    rod2 = P[0].copy()
    rod2[:3, 3] += [0, 0, 0.015]                                    # a second grasp on the rod
    too_wide = P[0].copy()
    poses = np.stack([P[0], P[1], rod2, too_wide, P[2]])
    widths = np.array([0.03, 0.03, 0.002, 0.07, 0.03])
    scores = np.array([0.6, 0.99, 0.9, 0.95, 0.8])
    c = to_candidates(poses, widths, scores, obj, rod, gripper, 0.0, 10, "test")
    # kept: the two rod grasps, best score first; the box, straddling and too wide ones are gone
    assert np.allclose(c.score, [0.9, 0.6])
    assert np.allclose(c.poses, np.stack([rod2, P[0]]))
    # the external openings (0.002 clipped up to the closed gap, 0.03), raised to what clears
    # the observed rod between the pads (12 mm + 5 mm a side)
    clear = grasp_widths(np.stack([rod2, P[0]]), obj, gripper)
    assert np.allclose(c.widths, np.maximum([gripper.min_width, 0.03], clear))
    assert np.isclose(c.widths[0], clear[0]) and 0.012 < clear[0] < 0.03 and np.isclose(c.widths[1], 0.03)
    assert np.allclose(c.global_energy, -c.score) and np.allclose(c.part_energy, -c.score)
    assert c.info["dropped_part"] == 2 and c.info["dropped_width"] == 1 and c.info["n_returned"] == 2
    assert len(to_candidates(poses, widths, scores, obj, rod, gripper, 0.0, 1, "test")) == 1
    # 0 asks for every one, as of the generator node (the planner's reach bound cuts after it)
    assert np.allclose(to_candidates(poses, widths, scores, obj, rod, gripper, 0.0, 0, "test").score, [0.9, 0.6])


def test_candidates_without_widths_take_the_cloud_opening(gripper):
    from grasp_nodes.grasping.cloud import grasp_widths
    obj, rod = _box_and_rod(np.random.default_rng(3))
    P, _ = _grasps()
    c = to_candidates(P, None, np.zeros(3), obj, rod, gripper, 0.0, 5, "test")
    assert len(c) == 1 and np.allclose(c.poses[0], P[0])
    assert np.allclose(c.widths, grasp_widths(P[:1], obj, gripper))
    # the rod is 12 mm across: the opening clears it and fits the jaw
    assert 0.012 < c.widths[0] <= gripper.max_width


def test_candidates_raise_no_grasp_and_no_part(gripper):
    obj, rod = _box_and_rod(np.random.default_rng(4))
    P, _ = _grasps()
    with pytest.raises(GraspNodesError) as e:
        to_candidates(P[1:], [0.03, 0.03], [1.0, 1.0], obj, rod, gripper, 0.0, 5, "test")
    assert e.value.status == Status.NO_GRASP
    with pytest.raises(GraspNodesError) as e:
        to_candidates(P, [0.03] * 3, [1.0] * 3, obj, rod + [1.0, 0, 0], gripper, 0.0, 5, "test")
    assert e.value.status == Status.NO_PART


def test_gpg_crop_keeps_the_part_neighbourhood():
    obj, rod = _box_and_rod(np.random.default_rng(5))
    far = np.array([[1.0, 1.0, 1.0]])
    crop = crop_to_part(np.vstack([obj, far]), rod, 0.05)
    d_part = np.linalg.norm(crop[:, None] - rod[None], axis=2).min(1)
    assert d_part.max() <= 0.05 + 1e-12                           # nothing beyond the radius
    assert len(np.unique(rod, axis=0)) <= len(crop) < len(obj)     # the rod and some of the box
    assert not np.any(np.all(np.isclose(crop, far), axis=1))
