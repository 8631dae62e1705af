"""Revolved-body completion (grasping.completion) and its use in the single-arm screen."""
import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.completion import fit_vertical_axis, revolve_complete
from grasp_nodes.planning.single import screen_order


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def seen_cylinder(centre=(0.6, 0.1), radius=0.04, height=0.1, arc=np.deg2rad(160), n=3000, noise=0.0005):
    """The half of a vertical cylinder a camera at -x sees (angles about pi, +-arc/2)."""
    rng = np.random.default_rng(0)
    a = np.pi + rng.uniform(-arc / 2, arc / 2, n)
    z = rng.uniform(0, height, n)
    p = np.c_[centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a), z]
    return p + rng.normal(0, noise, p.shape)


def test_axis_of_a_seen_half_cylinder_is_found():
    fit = fit_vertical_axis(seen_cylinder())
    assert fit.ok, fit
    assert np.linalg.norm(fit.centre - [0.6, 0.1]) < 2e-3
    assert fit.residual_m < 1.5e-3 and np.deg2rad(150) < fit.arc_rad < np.deg2rad(170)


def test_completion_adds_the_back_and_leaves_the_part_where_it_was():
    body = seen_cylinder()
    rng = np.random.default_rng(2)
    handle = np.c_[np.full(200, 0.6 - 0.07), 0.1 + rng.uniform(-0.005, 0.005, 200), rng.uniform(0.03, 0.07, 200)]
    cloud, fit = revolve_complete(np.r_[body, handle], handle)
    assert fit.ok
    assert len(cloud) == len(body) + len(handle) + (3 * len(body) + 1) // 2
    back = cloud[cloud[:, 0] > 0.6 + 0.035]                     # the far side the camera missed
    assert len(back) > 500
    assert np.allclose(np.linalg.norm(back[:, :2] - [0.6, 0.1], axis=1), 0.04, atol=3e-3)
    # the handle is not revolved: nothing new 70 mm from the axis
    added = cloud[len(body) + len(handle):]
    assert (np.linalg.norm(added[:, :2] - [0.6, 0.1], axis=1) < 0.05).all()


def test_a_body_that_is_not_revolved_gets_nothing():
    rng = np.random.default_rng(3)
    box = np.c_[rng.uniform(0.5, 0.7, 3000), np.full(3000, 0.05), rng.uniform(0, 0.1, 3000)]   # a wall
    cloud, fit = revolve_complete(box)
    assert not fit.ok and len(cloud) == len(box)
    cloud, fit = revolve_complete(seen_cylinder(arc=np.deg2rad(40)))   # a sliver: too little seen
    assert not fit.ok and "little" in fit.why


def lidded_pot(n_lid=10000, spout=False):
    """A seen pot: the camera-side wall (0.12 m tall, r 0.12) and, on top, its whole lid, a
    filled disc seen from above (and a spout-like stub on one wall slice)."""
    rng = np.random.default_rng(5)
    wall = seen_cylinder(centre=(0.7, 0.0), radius=0.12, height=0.12, n=6000)
    r, a = 0.124 * np.sqrt(rng.uniform(0, 1, n_lid)), rng.uniform(0, 2 * np.pi, n_lid)
    lid = np.c_[0.7 + r * np.cos(a), r * np.sin(a), 0.122 + rng.normal(0, 0.0005, n_lid)]
    parts = [wall, lid]
    if spout:
        parts.append(np.c_[rng.uniform(0.53, 0.58, 150), rng.uniform(-0.01, 0.01, 150), rng.uniform(0.05, 0.058, 150)])
    return np.concatenate(parts)


def test_a_lid_seen_from_above_fails_the_whole_fit_and_the_walls_fit_alone():
    """A filled disc on top spreads its slice's radii from the axis to the rim: the whole fit
    says no surface of revolution; fitted on its ring slices the wall gives the axis, and only
    the wall's points are turned (neither the lid's nor a stub's on a wall slice)."""
    pot = lidded_pot(spout=True)
    cloud, fit = revolve_complete(pot)
    assert not fit.ok and "revolution" in fit.why and len(cloud) == len(pot)
    cloud, fit = revolve_complete(pot, ring_slices=True)
    assert fit.ok and np.linalg.norm(fit.centre - [0.7, 0.0]) < 3e-3, fit
    assert fit.slices is not None and max(fit.slices) < 0.12          # the lid's slice is not a ring
    added = cloud[len(pot):]
    d = np.linalg.norm(added[:, :2] - [0.7, 0.0], axis=1)
    assert len(added) > 4000 and np.allclose(d, 0.12, atol=5e-3)     # the turned walls only
    assert added[:, 2].max() < 0.121                                   # no turned lid
    back = added[added[:, 0] > 0.7 + 0.1]
    assert len(back) > 500                                             # the far wall the camera missed
    # a body whose whole fit passes is completed as before, rings or not
    body = seen_cylinder()
    assert np.array_equal(revolve_complete(body, ring_slices=True)[0], revolve_complete(body)[0])


def test_ring_slices_do_not_make_a_revolved_body_of_what_is_not_one():
    rng = np.random.default_rng(6)
    box = np.c_[rng.uniform(0.5, 0.7, 3000), np.full(3000, 0.05), rng.uniform(0, 0.1, 3000)]   # a wall
    bar = np.c_[rng.uniform(0.5, 0.8, 3000), rng.uniform(-0.01, 0.01, 3000), rng.uniform(0, 0.03, 3000)]  # a knife
    for pts in (box, bar, np.r_[box, bar]):
        cloud, fit = revolve_complete(pts, ring_slices=True)
        assert not fit.ok and len(cloud) == len(pts)
    lid_only = lidded_pot()[6000:]                                     # a disc: no ring slice at all
    assert not revolve_complete(lid_only, ring_slices=True)[1].ok


def test_screen_puts_collision_free_grasps_off_the_part_after_those_on_it(gripper):
    # two posts 0.1 m apart, the first the requested part: a grasp on each, both collision-free;
    # given the part, the one on it goes first whatever the generator's order
    rng = np.random.default_rng(4)

    def post(y):
        return np.c_[0.52 + rng.uniform(-0.005, 0.005, 400), y + rng.uniform(-0.005, 0.005, 400),
                     rng.uniform(0.03, 0.07, 400)]

    def grasp(y):
        T = np.eye(4)
        T[:3, 0] = [0, 1, 0]
        T[:3, 2] = [0, 0, -1]
        T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
        T[:3, 3] = [0.52, y, 0.05]
        return T
    part, other = post(0.1), post(0.2)
    cloud = np.r_[part, other]
    P, W = np.stack([grasp(0.2), grasp(0.1)]), [0.02, 0.02]
    assert screen_order(P, W, cloud, gripper, table_z=-0.01)[0] == 0
    assert list(screen_order(P, W, cloud, gripper, table_z=-0.01, part_cloud=part)) == [1, 0]
    # a grasp in collision stays after both
    Q = grasp(0.1 + 0.012)[None]                             # a finger inside the part post
    order = screen_order(np.r_[Q, P], [0.02, 0.02, 0.02], cloud, gripper, table_z=-0.01, part_cloud=part)
    assert list(order) == [2, 1, 0]


# --- loops ---------------------------------------------------------------------------------
def seen_loop(R=0.05, rt=0.01, span=(-120.0, 120.0), centre=(0.6, 0.0, 0.1), n=2500, noise=0.0004, seed=5):
    """A handle loop (a tube along a circle in the vertical xz plane) and the half of its tube a
    camera at -y sees; returns (seen points, a function giving the true surface's distance)."""
    rng = np.random.default_rng(seed)
    t = np.radians(rng.uniform(*span, n))
    phi = rng.uniform(0, np.pi, n)                 # the tube's near half: its -y side
    c = np.asarray(centre)
    radial = np.c_[np.cos(t), np.zeros(n), np.sin(t)]
    normal = np.array([0.0, -1.0, 0.0])
    p = c + R * radial + rt * (np.cos(phi)[:, None] * radial + np.sin(phi)[:, None] * normal)

    def dist(q):
        d = q - c
        rho = np.hypot(d[:, 0], d[:, 2])
        return np.abs(np.hypot(rho - R, d[:, 1]) - rt)
    return p + rng.normal(0, noise, p.shape), dist


def test_a_seen_loop_is_fitted_and_its_back_half_completed():
    from grasp_nodes.grasping.completion import complete_loop, fit_loop
    part, dist = seen_loop()
    fit = fit_loop(part)
    assert fit.ok, fit.why
    assert abs(fit.radius - 0.05) < 4e-3 and 0.005 < fit.tube <= 0.012
    assert abs(abs(fit.normal[1]) - 1.0) < 0.05             # the loop's plane is the xz plane
    add, _ = complete_loop(part, viewpoint=(0.6, -1.0, 0.3))
    assert len(add) > 200
    assert np.median(dist(add)) < 4e-3                      # on (or just inside) the true tube
    assert (add[:, 1] > 0.004).mean() > 0.3                 # the far half the camera missed


def test_straight_bars_discs_and_slivers_are_no_loops():
    from grasp_nodes.grasping.completion import complete_loop, fit_loop
    rng = np.random.default_rng(6)
    bar = np.c_[rng.uniform(0.5, 0.7, 800), rng.normal(0, 0.004, 800), rng.normal(0.1, 0.004, 800)]
    assert not fit_loop(bar).ok
    a, r = rng.uniform(0, 2 * np.pi, 800), 0.02 * np.sqrt(rng.uniform(0, 1, 800))   # a cap seen from above
    disc = np.c_[0.6 + r * np.cos(a), r * np.sin(a), np.full(800, 0.1)]
    assert not fit_loop(disc).ok
    sliver, _ = seen_loop(span=(-20.0, 20.0))               # 40 degrees: too little, or a bar
    fit = fit_loop(sliver)
    assert not fit.ok
    assert len(complete_loop(sliver)[0]) == 0
    assert not fit_loop(bar[:20]).ok and "few" in fit_loop(bar[:20]).why


def test_the_completed_loop_stops_at_the_body_and_the_table():
    from grasp_nodes.grasping.completion import complete_loop
    # a mug-like body: the seen half of a cylinder of radius 0.04 about (0.6, 0.1), the loop on
    # its -x side in the vertical plane y = 0.1, its ends inside the wall
    body = seen_cylinder(centre=(0.6, 0.1), radius=0.04, height=0.12, arc=np.deg2rad(200))
    part, _ = seen_loop(R=0.03, rt=0.006, span=(95.0, 265.0), centre=(0.6 - 0.04, 0.1, 0.06))
    add, fit = complete_loop(part, np.r_[body, part], table_z=0.0, viewpoint=(0.0, -0.5, 0.4))
    assert fit.ok and len(add)
    r_axis = np.linalg.norm(add[:, :2] - [0.6, 0.1], axis=1)
    assert (r_axis > 0.04).all()                            # nothing inside the body
    assert (add[:, 2] > 0.0).all()
