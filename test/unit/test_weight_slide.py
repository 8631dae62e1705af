"""Sliding a pinch along a straight handle towards the weight (grasping.refine.weight_slide_variants)
and the pure closing region it stops at (grasping.cloud.part_pure_mask), on synthetic clouds:
a 20 mm square bar along +x (the handle, x 0..0.15 m) whose root meets a wall at x = 0 (the body)."""
import numpy as np
import pytest

from grasp_nodes.grasping.cloud import part_pure_mask
from grasp_nodes.grasping.refine import WEIGHT_SLIDE_BACKOFF, weight_slide_variants
from grasp_nodes.gripper import load_gripper

G = load_gripper("baxter_electric")


def _handle(n=3000, seed=0):
    """Surface points of a 20 mm square bar along x (0..0.15 m), centred on y = z = 0."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 0.15, n)
    side = rng.integers(0, 4, n)
    t = rng.uniform(-0.01, 0.01, n)
    y = np.where(side < 2, np.where(side == 0, -0.01, 0.01), t)
    z = np.where(side >= 2, np.where(side == 2, -0.01, 0.01), t)
    return np.c_[x, y, z]


def _wall(n=3000, seed=1):
    """The body: a wall at x = -0.002..0 (y within 30 mm, z within 50 mm of the bar)."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(-0.002, 0.0, n), rng.uniform(-0.03, 0.03, n), rng.uniform(-0.05, 0.05, n)]


def _pinch(x):
    """A pinch across the bar at x: closing axis z (vertical), approach +y, the pads' 42 mm width along x."""
    T = np.eye(4)
    T[:3, 0] = (0.0, 0.0, 1.0)     # closing
    T[:3, 2] = (0.0, 1.0, 0.0)     # approach
    T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
    T[:3, 3] = (x, 0.0, 0.0)
    return T


def test_pure_where_only_the_handle_is_between_the_pads():
    part, body = _handle(), _wall()
    cloud = np.r_[part, body]
    P = np.stack([_pinch(0.08), _pinch(0.012), _pinch(0.5)])
    pure = part_pure_mask(P, cloud, part, G)
    # mid-handle: pure; 12 mm from the root the pad (19 mm half-width inside its inset) spans
    # the wall; nothing between the pads at all: not pure
    assert pure.tolist() == [True, False, False]
    # a few strays (labelling noise) are allowed: up to 3 or 5 % of the points between the pads
    strays = np.array([[0.08, 0.0, 0.0105], [0.081, 0.001, -0.0105]]) + np.array([0.0, 0.0, 0.004])
    assert part_pure_mask(P[:1], np.r_[cloud, strays], part, G)[0]
    assert not part_pure_mask(P[:1], cloud, np.zeros((0, 3)), G)[0]


def test_slides_towards_the_weight_and_stops_short_of_the_body():
    part, body = _handle(), _wall()
    cloud = np.r_[part, body]
    com = np.array([-0.10, 0.0, 0.0])                    # the body's weight, beyond the root
    V, W, src = weight_slide_variants(np.stack([_pinch(0.10)]), cloud, part, G, com)
    assert src.tolist() == [0] and V.shape == (1, 4, 4) and W.shape == (1,)
    np.testing.assert_allclose(V[0, :3, :3], _pinch(0.1)[:3, :3])          # the same pinch, moved
    x = V[0, 0, 3]
    # the furthest pure, free step sits where the pad's inset edge nears the wall (about 20 mm
    # from the root); then 10 mm back
    assert 0.02 + WEIGHT_SLIDE_BACKOFF - 0.006 <= x <= 0.02 + WEIGHT_SLIDE_BACKOFF + 0.01, x
    np.testing.assert_allclose(V[0, 1:3, 3], 0.0, atol=1e-3)    # along the handle's fitted axis
    assert part_pure_mask(V, cloud, part, G)[0]
    # with no back-off the copy goes 10 mm further
    V0, _, _ = weight_slide_variants(np.stack([_pinch(0.10)]), cloud, part, G, com, backoff=0.0)
    assert V0[0, 0, 3] == pytest.approx(x - WEIGHT_SLIDE_BACKOFF, abs=1e-5)


def test_no_copy_where_a_slide_does_not_serve():
    part, body = _handle(), _wall()
    cloud = np.r_[part, body]
    P = np.stack([_pinch(0.10)])
    # the weight beside the grasp, not along the handle: no step to take
    assert len(weight_slide_variants(P, cloud, part, G, np.array([0.10, 0.0, -0.05]))[2]) == 0
    # already at the root: the first step is off the pure region, nothing moved 10 mm
    assert len(weight_slide_variants(np.stack([_pinch(0.025)]), cloud, part, G, np.array([-0.1, 0, 0]))[2]) == 0
    # a part that is not a straight bar (a 60 x 40 mm patch): no axis to slide along
    rng = np.random.default_rng(2)
    patch = np.c_[rng.uniform(0.0, 0.06, 2000), rng.uniform(-0.02, 0.02, 2000), np.zeros(2000)]
    assert len(weight_slide_variants(P, patch, patch, G, np.array([-0.1, 0, 0]))[2]) == 0
    assert len(weight_slide_variants(np.zeros((0, 4, 4)), cloud, part, G, np.zeros(3))[2]) == 0


def test_the_weight_end_of_a_straight_part():
    from grasp_nodes.grasping.refine import WEIGHT_END_SHARE, weight_end_region
    part = _handle()
    sub = weight_end_region(part, com=(-0.12, 0.0, 0.0))      # the weight beyond the root (x = 0)
    assert sub is not None and len(sub) > 0.3 * len(part)
    assert sub[:, 0].max() <= WEIGHT_END_SHARE * 0.15 + 2e-3 and sub[:, 0].min() < 2e-3
    far = weight_end_region(part, com=(0.4, 0.0, 0.0))       # the weight past the free end
    assert far is not None and far[:, 0].min() >= 0.15 * (1 - WEIGHT_END_SHARE) - 2e-3
    rng = np.random.default_rng(3)                             # a square patch: not straight
    assert weight_end_region(np.c_[rng.uniform(0, 0.1, 500), rng.uniform(0, 0.1, 500), np.zeros(500)],
                             com=(0.0, 0.0, 0.0)) is None
    assert weight_end_region(part[:20], com=(-0.12, 0.0, 0.0)) is None   # too few points


def test_the_weight_end_of_a_loop_by_horizontal_distance():
    from grasp_nodes.grasping.refine import weight_end_region
    # a D loop in the xz plane beside a body whose axis (the weight's line) is x = y = 0
    t = np.linspace(-np.pi / 2, np.pi / 2, 400)
    loop = np.c_[0.06 + 0.05 * np.cos(t), np.zeros_like(t), 0.1 + 0.05 * np.sin(t)]
    assert weight_end_region(loop, com=(0.0, 0.0, 0.05)) is None            # straight parts only
    near = weight_end_region(loop, com=(0.0, 0.0, 0.05), curved=True)
    assert near is not None and 0.2 * len(loop) < len(near) < 0.8 * len(loop)
    assert near[:, 0].max() <= 0.06 + 0.4 * 0.05 + 1e-9                   # the turns by the body
    bar = _handle()
    assert np.allclose(weight_end_region(bar, com=(-0.12, 0.0, 0.0), curved=True),
                       weight_end_region(bar, com=(-0.12, 0.0, 0.0)))     # a straight part: as before


def test_the_weight_end_can_leave_out_the_very_end():
    from grasp_nodes.grasping.refine import weight_end_region
    part = _handle()
    sub = weight_end_region(part, com=(-0.12, 0.0, 0.0), skip=0.1)
    assert sub is not None and sub[:, 0].min() >= 0.1 * 0.15 - 2e-3 and sub[:, 0].max() <= 0.4 * 0.15 + 2e-3
