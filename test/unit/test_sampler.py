"""Annealed Langevin on SE(3) converges on a toy energy; generate() validates its clouds."""
import numpy as np
import pytest
import torch

from grasp_nodes.diffusion import se3
from grasp_nodes.diffusion.model import GraspEnergyModel, ModelConfig
from grasp_nodes.diffusion import sampler
from grasp_nodes.diffusion.sampler import (Candidates, CloudError, EmptyCloudError,
                                           NonFiniteCloudError, PartNotOnObjectError,
                                           SamplerConfig, langevin_se3, generate)
from grasp_nodes.grasping import cloud as cloud_geometry
from grasp_nodes.grasping.cloud import (cloud_collision_free, grasp_widths, part_contact_mask,
                                        prepare_cloud)
from grasp_nodes.gripper import load_gripper

torch.set_num_threads(1)

T_STAR = se3.make_pose(se3.so3_exp(torch.tensor([0.3, -1.2, 2.0], dtype=torch.float64)),
                       torch.tensor([0.1, -0.05, 0.2], dtype=torch.float64))


SIG = torch.exp(torch.linspace(0, np.log(30.0), 10, dtype=torch.float64))


def sig_fn(k):
    """Level k: (translation, rotation) width, from the bowl's own (0.01 m, 0.1 rad) up 30x."""
    return 0.01 * float(SIG[k]), 0.1 * float(SIG[k])


def toy_energy(H, k):
    """Quadratic bowl with its minimum at T_STAR, widened to the width of level k (what a
    noise-conditioned energy learns: the data density convolved with the level's noise)."""
    st, sr = sig_fn(k)
    dt = H[..., :3, 3] - T_STAR[:3, 3]
    rot = 3 - torch.einsum("...ij,ij->...", H[..., :3, :3], T_STAR[:3, :3])
    return (dt ** 2).sum(-1) / (2 * st ** 2) + rot / sr ** 2


def _init(n, seed=0):
    g = torch.Generator().manual_seed(seed)
    return se3.make_pose(se3.random_rotations(n, g, torch.float64),
                         torch.randn(n, 3, generator=g, dtype=torch.float64) * 0.2), g


def test_langevin_converges_to_toy_minimum():
    H0, g = _init(64)
    H = langevin_se3(toy_energy, H0, 10, sig_fn,
                     steps_per_level=10, refine_steps=100, step_scale=0.25, noise_scale=1.0,
                     generator=g)
    dt, dr = se3.geodesic_distance(H, T_STAR.expand_as(H))
    # a few chains can sit on the saddle of the trace energy (angle pi); most must converge
    assert (dt < 1e-3).float().mean() > 0.95
    assert (dr < 1e-2).float().mean() > 0.9
    R = H[:, :3, :3]
    assert torch.allclose(R.transpose(1, 2) @ R, torch.eye(3, dtype=torch.float64).expand_as(R), atol=1e-9)


def test_grad_fn_matches_autograd_path():
    H0, g = _init(16, seed=1)

    def grad_fn(H, k):
        d = torch.zeros(H.shape[0], 6, dtype=H.dtype, requires_grad=True)
        e = toy_energy(H @ se3.se3_exp(d), k)
        return e.detach(), torch.autograd.grad(e.sum(), d)[0]

    a = langevin_se3(toy_energy, H0, 3, sig_fn, 2, 5, noise_scale=0.0)
    b = langevin_se3(None, H0, 3, sig_fn, 2, 5, noise_scale=0.0, grad_fn=grad_fn)
    assert torch.allclose(a, b, atol=1e-10)


def test_deterministic_descent_lowers_energy():
    H0, _ = _init(32, seed=2)
    H = langevin_se3(toy_energy, H0, 1, sig_fn, 1, 30, step_scale=0.1, noise_scale=0.0)
    assert (toy_energy(H, 0) < toy_energy(H0, 0)).all()


# --- generate() on an untrained model: shapes, typed outputs and input validation -------------
@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    m = GraspEnergyModel(ModelConfig()).eval()
    m.requires_grad_(False)
    return m


def _box_cloud(n=600, seed=0):
    r = np.random.default_rng(seed)
    p = r.uniform(-1, 1, (n, 3)) * [0.03, 0.05, 0.06]
    ax = r.integers(0, 3, n)
    p[np.arange(n), ax] = np.sign(p[np.arange(n), ax]) * np.array([0.03, 0.05, 0.06])[ax]
    return p + [0.7, 0.0, 0.86]


def test_generate_shapes_and_order(model):
    cloud = _box_cloud()
    part = cloud[cloud[:, 2] > 0.88]
    c = generate(model, cloud, part, num_samples=16, seed=3)
    assert isinstance(c, Candidates) and c.n_sampled == 16
    n = len(c)
    assert c.poses.shape == (n, 4, 4) and c.widths.shape == (n,) and c.part_energy.shape == (n,)
    assert np.all(np.diff(c.global_energy) >= 0)
    R = c.poses[:, :3, :3]
    assert np.allclose(R.transpose(0, 2, 1) @ R, np.eye(3), atol=1e-5)
    g = load_gripper("baxter_electric")
    assert np.all((c.widths >= g.min_width) & (c.widths <= g.max_width))
    u = generate(model, cloud, None, num_samples=8, seed=3, cfg=SamplerConfig(cloud_collision_filter=False))
    assert len(u) == 8 and u.poses.dtype == np.float64
    assert u.disc_score.shape == (8,) and np.isnan(u.disc_score).all()   # no discriminator
    # same seed, same result
    c2 = generate(model, cloud, part, num_samples=16, seed=3)
    np.testing.assert_allclose(c.poses, c2.poses)


def test_bad_clouds_raise_clear_errors(model):
    cloud = _box_cloud()
    with pytest.raises(EmptyCloudError):
        generate(model, np.zeros((0, 3)), None, 4)
    with pytest.raises(EmptyCloudError):
        generate(model, cloud[:49], None, 4)
    bad = cloud.copy()
    bad[5, 1] = np.nan
    with pytest.raises(NonFiniteCloudError):
        generate(model, bad, None, 4)
    with pytest.raises(PartNotOnObjectError):
        generate(model, cloud, cloud + [0.5, 0, 0], 4)
    with pytest.raises(CloudError):
        generate(model, cloud[:, :2], None, 4)
    assert issubclass(CloudError, ValueError)
    # the generator's callers catch the cloud geometry's own error types
    for name in ("CloudError", "EmptyCloudError", "NonFiniteCloudError", "PartNotOnObjectError"):
        assert getattr(sampler, name) is getattr(cloud_geometry, name)


def test_million_point_cloud_is_downsampled(model):
    r = np.random.default_rng(0)
    big = _box_cloud(1_000_000, seed=1)
    small = prepare_cloud(big, "object cloud", r)
    assert small.shape == (1024, 3) and small.dtype == np.float32
    c = generate(model, big, None, num_samples=4, seed=0)
    assert c.sample_s < 20.0            # bounded; the figure itself belongs to the bench


def test_denormalise_inverts_normalise(model):
    """The sampler maps its poses back to metres with the model's denormalise, in float64."""
    feats = model.encode(torch.as_tensor(_box_cloud(), dtype=torch.float32))
    H = _init(5)[0][None]
    H[..., :3, 3] += torch.tensor([0.7, 0.0, 0.86], dtype=torch.float64)
    back = model.denormalise(feats, model.normalise(feats, H))
    assert back.dtype == torch.float64 and torch.allclose(back, H, atol=1e-12)
    np.testing.assert_array_equal(back[..., :3, :3], H[..., :3, :3])


def test_widths_from_cloud():
    g = load_gripper("baxter_electric")
    pts = np.array([[0.01, 0, 0], [-0.012, 0.001, 0.002], [0.03, 0.0, 0.1]])   # last outside the pads
    w = grasp_widths(np.eye(4)[None], pts, g)
    # symmetric opening that clears the farther point (0.012 m) by 5 mm per side
    assert np.isclose(w[0], 2 * (0.012 + 0.005))
    assert np.isclose(grasp_widths(np.eye(4)[None], pts, g, clearance=0.0)[0], 0.024)
    assert np.isclose(grasp_widths(np.eye(4)[None], pts + [0, 1, 0], g)[0], g.max_width)


def test_widths_on_a_large_cloud_equal_the_dense_computation():
    """Above the dense limit each grasp sees only the points near it: same widths."""
    from grasp_nodes.grasping import cloud as cloud_mod
    from grasp_nodes.grasping.antipodal import frames_about_axis
    g = load_gripper("baxter_electric")
    from geometry_fixtures import box_cloud
    rng = np.random.default_rng(0)
    pts = box_cloud(ext=(0.016, 0.3, 0.1), n=3000)        # a 16 mm slab
    P = np.tile(np.eye(4), (40, 1, 1))
    axes = np.array([1.0, 0, 0]) + rng.normal(scale=0.15, size=(40, 3))   # across the slab
    P[:, :3, :3] = frames_about_axis(axes, rng.uniform(0, 6.3, 40))
    P[:, :3, 3] = np.c_[rng.uniform(-0.004, 0.004, 40), rng.uniform(-0.1, 0.1, 40),
                        rng.uniform(0.02, 0.08, 40)]
    P[-1, :3, 3] = [1.0, 1.0, 1.0]                   # nothing near: fully open
    dense = grasp_widths(P, pts, g)
    limit, cloud_mod._DENSE_LIMIT = cloud_mod._DENSE_LIMIT, 1000
    try:
        cropped = grasp_widths(P, pts, g)
    finally:
        cloud_mod._DENSE_LIMIT = limit
    np.testing.assert_array_equal(cropped, dense)
    assert dense[-1] == g.max_width and (dense < g.max_width).sum() > 5


def test_collision_filter_keeps_only_grasps_clear_of_the_cloud(model):
    """An untrained model puts many grasps through the box: the filter drops exactly those
    whose gripper, opened to the grasp's width, meets the (prepared) cloud; the rest come back."""
    g = load_gripper("baxter_electric")
    cloud = _box_cloud()
    off = generate(model, cloud, None, num_samples=64, seed=5, cfg=SamplerConfig(cloud_collision_filter=False))
    on = generate(model, cloud, None, num_samples=64, seed=5)
    prepared = prepare_cloud(cloud, "o", np.random.default_rng(5))
    free = cloud_collision_free(off.poses, grasp_widths(off.poses, prepared, g), prepared, g)
    assert 0 < len(on) < len(off) and len(on) == int(free.sum())
    np.testing.assert_allclose(on.poses, off.poses[free])


def test_energy_threshold_relaxes_to_the_best_quarter(model):
    """A cloud the model scores above its calibrated threshold everywhere keeps the
    lowest-energy quarter for the geometric filters (flagged); a threshold most samples meet
    changes nothing."""
    cloud = _box_cloud()
    kw = dict(num_samples=64, seed=5)
    strict = generate(model, cloud, None, cfg=SamplerConfig(cloud_collision_filter=False,
                                                            global_threshold=-1e9), **kw)
    assert strict.energy_relaxed and strict.rejected["energy"] == 48 and len(strict) == 16
    every = generate(model, cloud, None, cfg=SamplerConfig(cloud_collision_filter=False,
                                                           global_threshold=1e9), **kw)
    assert not every.energy_relaxed and len(every) == 64
    np.testing.assert_allclose(strict.poses, every.poses[:16])     # the 16 lowest energies


def test_part_contact_needs_the_contact_inside_the_pad():
    """A thin rod touched only 1 mm inside the pad's edge counts with no inset, not with the
    default 2 mm inset; touched at the pad's centre it counts either way."""
    g = load_gripper("baxter_electric")
    edge = g.pad_width / 2 - 0.001
    for y, expect in ((edge, False), (0.0, True)):
        rod = np.array([[x, y, z] for x in (-0.006, 0.006) for z in np.linspace(-0.005, 0.005, 5)])
        H = np.eye(4)[None]
        assert part_contact_mask(H, rod, rod, g, pad_inset=0.0)[0]
        assert part_contact_mask(H, rod, rod, g)[0] == expect


def test_part_contact_cropped_to_the_closing_region_is_the_dense_answer():
    """Many grasps on a large cloud take the KD-tree crop (each grasp transforms only the points
    in its closing region's bounding sphere): the same contacts as the dense (N,P) array,
    ties included (repeated points: the lowest index among equal extremes)."""
    from scipy.spatial.transform import Rotation
    g = load_gripper("baxter_electric")
    rng = np.random.default_rng(3)
    for repeated in (False, True):
        u = rng.normal(size=(3000, 3))
        cloud = 0.12 * u / np.linalg.norm(u, axis=1, keepdims=True) * rng.uniform(0.3, 1.0, (3000, 1))
        cloud = np.r_[cloud, cloud[::-2]] if repeated else cloud
        P = np.tile(np.eye(4), (200, 1, 1))
        P[:, :3, :3] = Rotation.random(200, random_state=4).as_matrix()
        P[:, :3, 3] = cloud[rng.integers(0, len(cloud), 200)] + rng.normal(0, 0.01, (200, 3))
        P[:5, :3, 3] += 1.0                          # and grasps with nothing between the pads
        assert len(P) * len(cloud) > cloud_geometry._DENSE_LIMIT
        for margin in (-0.002, 0.004):
            loc, inside = cloud_geometry._closing_region(P, cloud, g, margin=margin)
            x = loc[..., 0]
            dense = (inside.any(1), np.where(inside, x, -np.inf).argmax(1), np.where(inside, x, np.inf).argmin(1))
            crop = cloud_geometry._outermost_between_pads(P, cloud, g, margin)
            assert 0 < dense[0].sum() < len(P) and not dense[0][:5].any()
            for a, b in zip(dense, crop):
                np.testing.assert_array_equal(a, b)
        part = cloud[cloud[:, 2] > 0.02]
        on = part_contact_mask(P, cloud, part, g)
        assert 0 < on.sum() < len(P)


def _bar(x0, x1, n=400, seed=0):
    """Points of a 12 mm-long bar along y whose faces across the jaw lie at x0 and x1."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(x0, x1, n), rng.uniform(-0.006, 0.006, n), rng.uniform(-0.01, 0.01, n)]


def test_centring_moves_the_grasp_to_the_middle_of_the_points_between_the_pads():
    from grasp_nodes.grasping.cloud import CENTRE_MAX_SHIFT, centre_on_cloud
    g = load_gripper("baxter_electric")
    pts = _bar(0.001, 0.011)                      # a 10 mm handle 6 mm off the grasp centre
    P, W = centre_on_cloud(np.eye(4)[None], [g.max_width], pts, g)
    assert P[0, 0, 3] == pytest.approx(0.006, abs=5e-4) and np.allclose(P[0, :3, :3], np.eye(3))
    assert W[0] == pytest.approx(grasp_widths(P, pts, g)[0]) and W[0] < 0.02      # tight, symmetric now
    # a small offset is left alone, and one beyond CENTRE_MAX_SHIFT too (not this grasp's part)
    P2, W2 = centre_on_cloud(np.eye(4)[None], [0.03], _bar(-0.0052, 0.0058), g)
    assert np.array_equal(P2[0], np.eye(4)) and W2[0] == 0.03
    far = _bar(0.012, 0.016)
    assert 0.5 * (0.012 + 0.016) > CENTRE_MAX_SHIFT
    assert np.array_equal(centre_on_cloud(np.eye(4)[None], [g.max_width], far, g)[0][0], np.eye(4))


def test_centring_on_the_part_ignores_the_other_points_between_the_pads():
    """A 10 mm handle centred on the grasp with a body wall 5 mm thick beside it inside the
    pads: on every point the grasp moves 4 mm towards the wall (off the handle); on the
    part's points it stays; with too few part points between the pads it centres on all."""
    from grasp_nodes.grasping.cloud import CENTRE_MIN_PART_POINTS, centre_on_cloud
    g = load_gripper("baxter_electric")
    handle, wall = _bar(-0.005, 0.005), _bar(0.008, 0.013, seed=1)
    cloud = np.r_[handle, wall]
    P, _ = centre_on_cloud(np.eye(4)[None], [g.max_width], cloud, g)
    assert P[0, 0, 3] == pytest.approx(0.004, abs=5e-4)
    P, W = centre_on_cloud(np.eye(4)[None], [g.max_width], cloud, g, part_cloud=handle)
    assert np.array_equal(P[0], np.eye(4)) and W[0] == g.max_width
    few = handle[:CENTRE_MIN_PART_POINTS - 1]
    P, _ = centre_on_cloud(np.eye(4)[None], [g.max_width], cloud, g, part_cloud=few)
    assert P[0, 0, 3] == pytest.approx(0.004, abs=5e-4)
    # the part's middle, when the grasp is off it: moved onto the handle, the wall left aside
    T = np.eye(4)
    T[0, 3] = -0.003
    P, _ = centre_on_cloud(T[None], [g.max_width], cloud, g, part_cloud=handle)
    assert P[0, 0, 3] == pytest.approx(0.0, abs=5e-4)


def test_centring_leaves_a_grasp_closing_along_the_line_of_sight():
    """The same 6 mm-off handle: seen from a camera along the closing axis (x) the grasp is kept
    as it was with a 45 deg gate; seen from the side (y) it is centred; no gate, no viewpoint or
    a gate of 0 centre as before."""
    from grasp_nodes.grasping.cloud import centre_on_cloud
    g = load_gripper("baxter_electric")
    pts, H = _bar(0.001, 0.011), np.eye(4)[None]
    along, across = np.array([-0.5, 0.1, 0.3]), np.array([0.05, -0.6, 0.2])   # 32 / 85 deg from the closing axis
    kept, _ = centre_on_cloud(H, [g.max_width], pts, g, viewpoint=along, view_gate_deg=45.0)
    assert np.array_equal(kept[0], np.eye(4))
    for view, gate in ((across, 45.0), (along, 0.0), (None, 45.0)):
        P, _ = centre_on_cloud(H, [g.max_width], pts, g, viewpoint=view, view_gate_deg=gate)
        assert P[0, 0, 3] == pytest.approx(0.006, abs=5e-4)
    # the gate is on the angle's size, not its sign: a camera on the other side too
    kept, _ = centre_on_cloud(H, [g.max_width], pts, g, viewpoint=-along, view_gate_deg=45.0)
    assert np.array_equal(kept[0], np.eye(4))


def test_centring_keeps_a_grasp_whose_moved_gripper_would_collide(monkeypatch):
    from grasp_nodes.grasping.cloud import centre_on_cloud
    g = load_gripper("baxter_electric")
    seen = []

    def collides(P, w, cloud, gripper, table_z=None):
        seen.append((np.array(P), np.array(w), table_z))
        return np.zeros(len(P), bool)
    monkeypatch.setattr(cloud_geometry, "cloud_collision_free", collides)
    P, W = centre_on_cloud(np.eye(4)[None], [0.03], _bar(0.001, 0.011), g, table_z=-0.18)
    assert np.array_equal(P[0], np.eye(4)) and W[0] == 0.03
    # the check was asked of the moved pose at its new opening, with the table
    (Pm, wm, tz), = seen
    assert Pm[0, 0, 3] == pytest.approx(0.006, abs=5e-4) and wm[0] < 0.02 and tz == -0.18


def _top_down(h):
    """A grasp approaching straight down (grasp +z = base -z) with its pad centre h above z = 0."""
    T = np.diag([1.0, -1.0, -1.0, 1.0])
    T[2, 3] = h
    return T


def _rod(z0, z1, n=400, seed=0):
    """Base-frame points of a 12 mm-long rod between the pads of :func:`_top_down`, z0..z1 high."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(-0.005, 0.005, n), rng.uniform(-0.006, 0.006, n), rng.uniform(z0, z1, n)]


def test_sinking_goes_to_the_middle_of_the_points_between_the_pads_in_steps():
    from grasp_nodes.grasping.cloud import SINK_MAX, SINK_STEP, sink_on_cloud, sink_targets
    g = load_gripper("baxter_electric")
    # rod 20-30 mm high, pad centre at 35 mm: its middle lies 10 mm deeper, the fingertips clear
    rod = _rod(0.020, 0.030)
    assert sink_targets(_top_down(0.035)[None], [g.max_width], rod, g)[0] == pytest.approx(0.010, abs=2e-4)
    P, W, sink = sink_on_cloud(_top_down(0.035)[None], [g.max_width], rod, g, table_z=0.0)
    assert sink[0] == pytest.approx(0.010) and P[0, 2, 3] == pytest.approx(0.025)
    assert np.allclose(P[0, :3, :3], _top_down(0)[:3, :3])
    assert W[0] == pytest.approx(grasp_widths(P, rod, g)[0]) and cloud_collision_free(P, W, rod, g, 0.0)[0]
    # a rod 0-10 mm high under a pad centre at 28 mm: its middle is 23 mm deeper (clipped to
    # SINK_MAX), but the fingertips (20.2 mm past the pad centre) stop it at 6 mm
    low = _rod(0.0, 0.010)
    assert sink_targets(_top_down(0.028)[None], [g.max_width], low, g)[0] == pytest.approx(SINK_MAX)
    P, W, sink = sink_on_cloud(_top_down(0.028)[None], [g.max_width], low, g, table_z=0.0)
    assert sink[0] == pytest.approx(0.006)
    deeper = P.copy()
    deeper[0, 2, 3] -= SINK_STEP
    assert not cloud_collision_free(deeper, W, low, g, 0.0)[0]
    # the points' middle at or above the pad centre: nothing to do; nothing between the pads: neither
    for h, pts in ((0.025, rod), (0.060, low)):
        P, W, sink = sink_on_cloud(_top_down(h)[None], [0.03], pts, g, table_z=0.0)
        assert sink[0] == 0 and np.array_equal(P[0], _top_down(h)) and W[0] == 0.03


def test_sinking_stops_at_the_first_blocked_step(monkeypatch):
    """A free pose beyond a blocked step is never reached: the gripper would pass through the
    surface that blocked it. Nor one where a grasp on the part would leave it."""
    from grasp_nodes.grasping.cloud import SINK_STEP, sink_on_cloud
    g = load_gripper("baxter_electric")
    rod = _rod(0.020, 0.030)                     # a 10 mm sink under a pad centre at 35 mm
    steps = []

    def step_of(P):
        return int(round((0.035 - P[0, 2, 3]) / SINK_STEP))

    def blocked_at_second_step(P, w, cloud, gripper, table_z=None):
        steps.append(step_of(P))
        return np.array([steps[-1] != 2])
    monkeypatch.setattr(cloud_geometry, "cloud_collision_free", blocked_at_second_step)
    P, _, sink = sink_on_cloud(_top_down(0.035)[None], [0.03], rod, g, table_z=0.0)
    assert steps == [1, 2] and sink[0] == pytest.approx(SINK_STEP)
    monkeypatch.setattr(cloud_geometry, "cloud_collision_free", lambda P, *a, **k: np.ones(len(P), bool))
    asked = []

    def on_part_until_third_step(P, cloud, part, gripper):
        asked.append(step_of(P))
        return np.array([asked[-1] < 3])
    monkeypatch.setattr(cloud_geometry, "part_contact_mask", on_part_until_third_step)
    P, _, sink = sink_on_cloud(_top_down(0.035)[None], [0.03], rod, g, table_z=0.0, part_cloud=rod)
    assert asked == [0, 1, 2, 3] and sink[0] == pytest.approx(2 * SINK_STEP)


def test_sinking_aims_at_the_middle_of_the_part_not_of_everything_between_the_pads():
    """A handle (20-30 mm high) in front of body points deeper down (0-6 mm): with the part's
    points the target is the handle's middle, 10 mm below a pad centre at 35 mm; with every
    point it would be the middle of both, deeper."""
    from grasp_nodes.grasping.cloud import sink_targets
    g = load_gripper("baxter_electric")
    handle, body = _rod(0.020, 0.030), _rod(0.0, 0.006, seed=1)
    T = _top_down(0.035)[None]
    assert sink_targets(T, [g.max_width], handle, g)[0] == pytest.approx(0.010, abs=2e-4)
    assert sink_targets(T, [g.max_width], np.r_[handle, body], g)[0] > 0.011
