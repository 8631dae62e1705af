"""Single-arm screen on the observed cloud (planning.single) and the object-collision pruning
of the pair selector: open gripper vs cloud points, two-contact force closure, tiers, order."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.grasping.cloud import cloud_collision_free
from grasp_nodes.gripper import load_gripper
from grasp_nodes.planning import Candidates, PairConfig, select_pair
from grasp_nodes.planning.pairs import reachable_order
from grasp_nodes.planning.single import screen_tiers
from grasp_nodes.status import GraspNodesError

from geometry_fixtures import box_cloud, top_grasp  # noqa: E402

G = load_gripper("baxter_electric")
BOX = box_cloud(ext=(0.03, 0.30, 0.20), n=12000)       # a 3 cm wall, 20 cm tall: fits between the fingers


def test_collision_free_straddle_and_palm_inside():
    good = top_grasp(0.0, z=0.18)          # fingers straddle the 3 cm wall from above
    sunk = top_grasp(0.0, z=0.08)          # the palm would sit inside the wall
    across = top_grasp(0.0, z=0.18)
    across[:3, :3] = across[:3, :3] @ np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # close along y: fingers in the 30 cm wall
    free = cloud_collision_free(np.stack([good, sunk, across]), G.max_width, BOX, G)
    assert free.tolist() == [True, False, False]
    # the table: a grasp reaching below z = 0.17 is refused with table_z there
    assert cloud_collision_free(good[None], G.max_width, BOX, G, table_z=0.17).tolist() == [False]
    assert cloud_collision_free(np.zeros((0, 4, 4)), G.max_width, BOX, G).shape == (0,)


def test_tiers_and_order():
    good, sunk = top_grasp(0.0, z=0.18), top_grasp(0.05, z=0.08)
    air = top_grasp(0.0, z=0.40)                                  # free, but touches nothing
    tiers = screen_tiers(np.stack([sunk, air, good]), np.full(3, 0.04), BOX, G)
    assert tiers.tolist() == [2, 1, 0]
    assert reachable_order(np.stack([sunk, air, good]), tiers).tolist() == [2, 1, 0]
    with pytest.raises(ValueError, match="finite"):
        screen_tiers(good[None], [0.04], np.full((20, 3), np.nan), G)


def test_pair_selector_drops_candidates_that_meet_the_cloud():
    cloud = BOX
    def cands(ys, zs):
        P = np.stack([top_grasp(y, z=z) for y, z in zip(ys, zs)])
        return Candidates(P, np.full(len(ys), 0.04), np.arange(len(ys), dtype=float), np.zeros(len(ys)))
    # the widest-spaced pair has a sunk left grasp: it must not be chosen
    left, right = cands([0.13, 0.08], [0.08, 0.18]), cands([-0.12], [0.18])
    r = select_pair(left, right, cloud, G, PairConfig())
    assert (r.left, r.right) == (1, 0) and r.rejected_object_collision == 1
    # without the pruning the sunk grasp wins on spacing
    r0 = select_pair(left, right, cloud, G, PairConfig(object_collision=False))
    assert r0.left == 0
    with pytest.raises(GraspNodesError, match="gripper-object collision 2"):
        select_pair(cands([0.1], [0.08]), cands([-0.1], [0.08]), cloud, G)


def test_screen_order_prefers_grasps_that_carry_the_weight():
    """On a 30 cm bar, a pinch 12 cm from the middle cannot hold a 1 kg bar's torque (pad
    friction only carries ~0.8 N m); one at the middle can. Generator order comes first without a
    mass; with one, the grasp that carries the weight is tried first, within its tier."""
    from grasp_nodes.planning.single import screen_order
    bar = box_cloud(ext=(0.03, 0.30, 0.04), n=8000)
    far, mid = top_grasp(0.12, z=0.03), top_grasp(0.0, z=0.03)
    poses, widths = np.stack([far, mid]), np.full(2, 0.04)
    assert screen_order(poses, widths, bar, G).tolist() == [0, 1]
    for model in ("torque", "lp"):
        assert screen_order(poses, widths, bar, G, mass_kg=1.0, weight_model=model).tolist() == [1, 0]
        # both carry a light bar: the generator's order stays
        assert screen_order(poses, widths, bar, G, mass_kg=0.05, weight_model=model).tolist() == [0, 1]
    with pytest.raises(ValueError, match="weight_model"):
        screen_order(poses, widths, bar, G, mass_kg=1.0, weight_model="guess")


def test_torque_order_puts_a_vertical_pinch_near_the_com_first():
    """Along a 30 cm bar lying flat (COM at its middle), a top-down pinch (horizontal closing
    axis) 6 cm from the middle asks the pads' spin for the weight's torque; a side pinch with a
    vertical closing axis at the same place asks the jaws' couple, which carries more; one 12 cm
    away asks twice as much. The torque model orders them vertical-near, horizontal-near, far."""
    from grasp_nodes.grasping.quality import pinch_load_ratio
    from grasp_nodes.planning.single import screen_order
    bar = box_cloud(ext=(0.03, 0.30, 0.04), n=8000)
    near, far = top_grasp(0.06, z=0.03), top_grasp(0.12, z=0.03)
    side = near.copy()
    side[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])      # closing axis up, approach -x
    P = np.stack([far, near, side])
    r = pinch_load_ratio(P, [0, 0, 0.02], 1.0 * 9.81, G.grip_force, G.friction)
    assert r[2] < r[1] < r[0] and r[0] == pytest.approx(2 * r[1], rel=1e-6)
    # within one tier (both top-down pinches), the one nearer the COM first
    assert screen_order(P[:2], np.full(2, 0.04), bar, G, mass_kg=1.0, weight_model="torque").tolist() == [1, 0]


def test_force_closure_promotes_only_with_fc_first():
    """Tier 0 (force-closed on the cloud) and tier 1 (collision-free) are one tier unless
    ``fc_first``; a colliding candidate (tier 2) goes last either way."""
    from grasp_nodes.planning.single import screen_order
    good, sunk = top_grasp(0.0, z=0.18), top_grasp(0.05, z=0.08)
    air = top_grasp(0.0, z=0.40)                                  # free, touches nothing: tier 1
    P, w = np.stack([sunk, air, good]), np.full(3, 0.04)
    assert screen_tiers(P, w, BOX, G).tolist() == [2, 1, 0]
    assert screen_order(P, w, BOX, G, fc_first=True).tolist() == [2, 1, 0]
    assert screen_order(P, w, BOX, G).tolist() == [1, 2, 0]      # the generator's order among 0 and 1
