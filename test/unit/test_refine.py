"""Roll variants (grasping.refine): same bar, other closing directions, the cloud checks kept."""
import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.quality import pinch_load_ratio
from grasp_nodes.grasping.refine import (ROLL_ANGLES, ROUND_RADIUS, SLIDE_SHIFTS, bar_face_alignment,
                                         checked_roll_variants, on_part_free, roll_variants, section_radius,
                                         slide_variants)


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def bar(z: float, radius: float = 0.01, half_length: float = 0.1, n: int = 2400, noise: float = 0.0,
        seed: int = 0, seen: bool = False) -> np.ndarray:
    """Points on a cylinder along world x at height z (a handle lying along x); ``seen``: only
    its upper half, as a camera above sees it, with Gaussian depth ``noise`` (m)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-half_length, half_length, n)
    a = rng.uniform(0, np.pi if seen else 2 * np.pi, n)
    r = radius + noise * rng.standard_normal(n)
    return np.c_[x, r * np.cos(a), z + r * np.sin(a)]


def top_down(z: float) -> np.ndarray:
    """Approach straight down, closing axis along world y: pads on the bar's sides, y along the bar."""
    T = np.eye(4)
    T[:3, 0] = [0, 1, 0]
    T[:3, 2] = [0, 0, -1]
    T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
    T[:3, 3] = [0.0, 0.0, z]
    return T


def test_variants_roll_about_the_bar_axis_and_keep_it_between_the_pads():
    cloud = bar(0.08)
    V, src = roll_variants(top_down(0.08)[None], cloud)
    assert len(V) == len(ROLL_ANGLES) and (src == 0).all()
    for T in V:
        R = T[:3, :3]
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(R), 1.0)
        assert abs(T[:3, 0] @ [1, 0, 0]) < 0.05            # the closing axis stays across the bar
        assert abs(T[:3, 1] @ [1, 0, 0]) > 0.99            # the pads' width stays along it
        assert np.linalg.norm(T[1:3, 3] - [0, 0.08]) < 3e-3  # the centre stays on the bar's axis
    # a quarter turn makes the closing axis vertical
    assert max(abs(T[2, 0]) for T in V) > 0.99


def test_a_patch_that_is_not_a_bar_gets_no_variants():
    rng = np.random.default_rng(1)
    plate = np.c_[rng.uniform(-0.1, 0.1, (2000, 2)), np.full(2000, 0.05)]
    V, src = roll_variants(top_down(0.05)[None], plate)
    assert len(V) == 0 and len(src) == 0
    V, _ = roll_variants(top_down(0.5)[None], bar(0.05))     # no part points near the grasp
    assert len(V) == 0


def test_checked_variants_respect_the_table_and_the_part(gripper):
    high, low = bar(0.08), bar(0.015)
    Vh, Wh, _ = checked_roll_variants(top_down(0.08)[None], high, high, gripper, table_z=0.0)
    Vl, Wl, _ = checked_roll_variants(top_down(0.015)[None], low, low, gripper, table_z=0.0)
    assert len(Vh) == len(ROLL_ANGLES)                       # every roll clears a table 80 mm below
    assert (Wh > 0.02).all() and (Wh <= gripper.max_width).all()
    vertical = lambda V: [abs(T[2, 0]) > 0.99 for T in V]   # noqa: E731
    assert any(vertical(Vh)) and not any(vertical(Vl))       # 15 mm up, the lower finger would hit it
    # variants whose contacts are not on the part are dropped: the part is another bar
    other = bar(0.08) + [0.0, 0.2, 0.0]
    V, _, _ = checked_roll_variants(top_down(0.08)[None], np.r_[high, other], other, gripper, table_z=0.0)
    assert len(V) == 0


def test_a_rolled_pinch_can_put_a_handle_weight_across_the_jaws(gripper):
    # a 0.8 kg weight 0.12 m along the bar from the grasp: top down it twists the pads (spin),
    # rolled a quarter turn the same torque is a couple across the jaws (larger capacity)
    cloud = bar(0.08)
    T0 = top_down(0.08)
    V, _, _ = checked_roll_variants(T0[None], cloud, cloud, gripper, table_z=0.0)
    com = np.array([0.12, 0.0, 0.08])
    r0 = pinch_load_ratio(T0[None], com, 0.8 * 9.81, gripper.grip_force, gripper.friction)[0]
    rv = pinch_load_ratio(V, com, 0.8 * 9.81, gripper.grip_force, gripper.friction)
    assert rv.min() < 0.9 * r0


def flat_bar(z: float, width: float = 0.027, half_length: float = 0.1, n: int = 2400,
             noise: float = 0.002, seed: int = 0) -> np.ndarray:
    """The seen top face of a flat bar along world x at height z (a pan's handle from above),
    with Gaussian depth ``noise`` (m)."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(-half_length, half_length, n), rng.uniform(-width / 2, width / 2, n),
                 z + noise * rng.standard_normal(n)]


def closing_tilted(z: float, deg: float) -> np.ndarray:
    """Approach along world y (from the side), closing axis tilted by ``deg`` from vertical in
    the plane across a bar along x: 0 is square to a flat bar's top face."""
    a = np.deg2rad(deg)
    T = np.eye(4)
    T[:3, 0] = [0.0, np.sin(a), np.cos(a)]
    T[:3, 2] = [0.0, np.cos(a), -np.sin(a)]
    T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
    T[:3, 3] = [0.0, 0.0, z]
    return T


def test_bar_face_alignment_through_depth_noise():
    P = np.stack([closing_tilted(0.08, d) for d in (0.0, 10.0, 30.0, 60.0, 90.0)])
    for seed in range(3):
        al = bar_face_alignment(P, flat_bar(0.08, seed=seed))
        deg = np.rad2deg(np.arccos(np.clip(al, 0, 1)))
        assert np.allclose(deg, [0, 10, 30, 60, 90], atol=4.0)
    # no bar near the grasp (a plate, or nothing): NaN
    rng = np.random.default_rng(1)
    plate = np.c_[rng.uniform(-0.1, 0.1, (2000, 2)), np.full(2000, 0.08)]
    assert np.isnan(bar_face_alignment(P[:1], plate)).all()
    assert np.isnan(bar_face_alignment(P[:1] + _moved(P[:1], [0, 0, 0.5]), flat_bar(0.08))).all()
    assert bar_face_alignment(np.zeros((0, 4, 4)), flat_bar(0.08)).shape == (0,)


def _moved(P, d):
    Q = np.array(P, float).copy()
    Q[:, :3, 3] += d
    return Q - np.array(P, float)


@pytest.mark.parametrize("seed", range(4))
def test_section_radius_tells_a_round_bar_from_a_flat_one_through_depth_noise(seed):
    # 2 mm of depth noise, the simulated camera's order at a handle's range
    for r in (0.008, 0.012, 0.016):
        est = section_radius(bar(0.0, r, 0.015, 400, noise=0.002, seed=seed, seen=True), [1, 0, 0])
        assert 0.4 * r < est < 2.0 * r and est <= ROUND_RADIUS
    for w in (0.024, 0.03):
        assert section_radius(flat_bar(0.0, w, 0.015, 400, seed=seed), [1, 0, 0]) > ROUND_RADIUS
    assert section_radius(np.zeros((4, 3)), [1, 0, 0]) == np.inf
    line = np.c_[np.linspace(-0.01, 0.01, 20), np.zeros(20), np.zeros(20)]
    assert section_radius(line, [0, 0, 1]) == np.inf                  # collinear: flat


def test_a_round_bar_has_no_face_to_be_square_to():
    P = np.stack([closing_tilted(0.08, d) for d in (0.0, 45.0)])
    assert np.isnan(bar_face_alignment(P, bar(0.08, noise=0.002, seen=True))).all()
    assert np.isfinite(bar_face_alignment(P, flat_bar(0.08))).all()


def test_screen_order_puts_pinches_off_a_flat_bars_face_after_the_square_ones(gripper):
    from grasp_nodes.planning.single import screen_order
    part = flat_bar(0.08, n=3000)
    P = np.stack([closing_tilted(0.08, d) for d in (40.0, 30.0, 0.0, 15.0)])
    cloud = part
    base = screen_order(P, np.full(4, 0.04), cloud, gripper, part_cloud=part)
    faced = screen_order(P, np.full(4, 0.04), cloud, gripper, part_cloud=part, face_align_cos=0.9)
    tilted = {0, 1}
    # with the preference, the two within 26 degrees of the face's normal come first, in the
    # order they had without it; without it the order is the screen's alone
    rank = {int(i): k for k, i in enumerate(base)}
    assert set(faced[:2].tolist()) == {2, 3} and set(faced[2:].tolist()) == tilted
    assert rank[int(faced[0])] < rank[int(faced[1])]


def mug_like(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(object cloud, part cloud): a mug's body (a vertical cylinder of 40 mm radius whose wall
    meets x = 0 at y = 0) and a thin bar (its handle) standing out 50 mm from it along +x at
    z = 0.08."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 2 * np.pi, 6000)
    body = np.c_[-0.04 + 0.04 * np.cos(a), 0.04 * np.sin(a), rng.uniform(0.03, 0.13, 6000)]
    b = rng.uniform(0, 2 * np.pi, 1500)
    handle = np.c_[rng.uniform(0.0, 0.05, 1500), 0.005 * np.cos(b), 0.08 + 0.005 * np.sin(b)]
    return np.r_[body, handle], handle


def top_down_y(x: float, z: float) -> np.ndarray:
    """Approach straight down, closing along world y, the pads' width along world x."""
    T = np.eye(4)
    T[:3, 0] = [0, 1, 0]
    T[:3, 2] = [0, 0, -1]
    T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
    T[:3, 3] = [x, 0.0, z]
    return T


def test_a_grasp_whose_pad_reaches_the_wall_slides_out_onto_the_handle(gripper):
    cloud, handle = mug_like()
    near = top_down_y(0.018, 0.08)     # the 42 mm pad spans x -3 to 39 mm: the wall bulges between the pads
    far = top_down_y(0.035, 0.08)      # spans 14-56 mm: only the handle
    ok = on_part_free(np.stack([near, far]), [0.03, 0.03], cloud, handle, gripper)
    assert ok.tolist() == [False, True]
    V, W, src = slide_variants(np.stack([near, far]), cloud, handle, gripper)
    assert src.tolist() == [0]                                  # the good grasp is left alone
    d = V[0][:3, 3] - near[:3, 3]
    assert d[0] >= 0.004 and abs(d[1]) < 1e-9                   # slid out along the pad, away from the wall
    assert np.allclose(V[0][:3, :3], near[:3, :3])              # the same closing and approach
    assert on_part_free(V, W, cloud, handle, gripper).all()
    assert np.isclose(np.linalg.norm(d), min(np.hypot(*s) for s in SLIDE_SHIFTS
                                             if on_part_free(_shifted(near, s)[None], [W[0]], cloud, handle, gripper)[0]))
    # nothing to slide onto: no variant
    assert len(slide_variants(near[None], cloud, cloud[:2], gripper)[0]) == 0
    assert len(slide_variants(np.zeros((0, 4, 4)), cloud, handle, gripper)[0]) == 0


def _shifted(T, s):
    V = np.array(T, float).copy()
    V[:3, 3] += V[:3, 1] * s[0] + V[:3, 2] * s[1]
    return V


def test_slide_shifts_are_smallest_first_and_only_back_out():
    n = np.hypot(SLIDE_SHIFTS[:, 0], SLIDE_SHIFTS[:, 1])
    assert (np.diff(n) >= -1e-12).all() and (SLIDE_SHIFTS[:, 1] <= 0).all()
    assert not ((SLIDE_SHIFTS == 0).all(1)).any() and np.abs(SLIDE_SHIFTS[:, 0]).max() <= 0.021


def test_without_a_weight_the_face_preference_stays_within_its_tier(gripper):
    from grasp_nodes.planning.single import screen_order
    part = flat_bar(0.08, n=3000)
    square_in_air = closing_tilted(0.40, 0.0)            # square but touching nothing: a later tier
    tilted = closing_tilted(0.08, 40.0)                  # on the bar, off its face
    P = np.stack([square_in_air, tilted])
    o = screen_order(P, np.full(2, 0.04), part, gripper, part_cloud=part, face_align_cos=0.9)
    base = screen_order(P, np.full(2, 0.04), part, gripper, part_cloud=part)
    assert o.tolist() == base.tolist()
