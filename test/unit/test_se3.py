"""SE(3) exp/log round trips, small angles and rotations of pi."""
import math

import numpy as np
import pytest
import torch

from grasp_nodes.diffusion import se3

torch.set_num_threads(1)


def _rot(axis, angle):
    a = torch.as_tensor(axis, dtype=torch.float64)
    return se3.so3_exp(a / torch.linalg.norm(a) * angle)


def test_exp_log_round_trip_random():
    g = torch.Generator().manual_seed(0)
    xi = torch.randn(500, 6, generator=g, dtype=torch.float64)
    xi[:, 3:] *= 0.9                                   # angles mostly below pi
    keep = torch.linalg.norm(xi[:, 3:], dim=1) < math.pi - 1e-3
    xi = xi[keep]
    H = se3.se3_exp(xi)
    assert torch.allclose(se3.se3_log(H), xi, atol=1e-9)
    assert torch.allclose(se3.se3_exp(se3.se3_log(H)), H, atol=1e-10)


def test_rotations_are_orthonormal():
    g = torch.Generator().manual_seed(1)
    R = se3.se3_exp(torch.randn(100, 6, generator=g, dtype=torch.float64) * 3)[:, :3, :3]
    eye = torch.eye(3, dtype=torch.float64).expand(100, 3, 3)
    assert torch.allclose(R.transpose(1, 2) @ R, eye, atol=1e-12)
    assert torch.allclose(torch.linalg.det(R), torch.ones(100, dtype=torch.float64), atol=1e-12)


@pytest.mark.parametrize("scale", [0.0, 1e-12, 1e-8, 1e-5, 1e-3])
def test_small_angles(scale):
    g = torch.Generator().manual_seed(2)
    xi = torch.randn(20, 6, generator=g, dtype=torch.float64)
    xi[:, 3:] *= scale
    H = se3.se3_exp(xi)
    assert torch.isfinite(H).all()
    assert torch.allclose(se3.se3_log(H), xi, atol=1e-12)
    # first order: exp(w) ~ I + hat(w)
    if scale <= 1e-5:
        assert torch.allclose(H[:, :3, :3], torch.eye(3, dtype=torch.float64) + se3.hat(xi[:, 3:]),
                              atol=1e-9)


@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -2, 3)])
@pytest.mark.parametrize("delta", [0.0, 1e-9, 1e-6, 1e-3, 0.05])
def test_near_pi(axis, delta):
    angle = math.pi - delta
    R = _rot(axis, angle)
    w = se3.so3_log(R)
    assert torch.isfinite(w).all()
    assert abs(float(torch.linalg.norm(w)) - angle) < 1e-7
    assert torch.allclose(se3.so3_exp(w), R, atol=1e-7)
    H = se3.make_pose(R, torch.tensor([0.1, -0.2, 0.3], dtype=torch.float64))
    assert torch.allclose(se3.se3_exp(se3.se3_log(H)), H, atol=1e-7)


def test_exactly_pi_axis_up_to_sign():
    R = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))   # pi about x
    w = se3.so3_log(R)
    assert torch.allclose(w.abs(), torch.tensor([math.pi, 0, 0], dtype=torch.float64), atol=1e-9)


def test_compose_inverse_and_perturb():
    g = torch.Generator().manual_seed(3)
    A = se3.se3_exp(torch.randn(10, 6, generator=g, dtype=torch.float64))
    assert torch.allclose(se3.compose(A, se3.se3_inv(A)), torch.eye(4, dtype=torch.float64).expand(10, 4, 4),
                          atol=1e-12)
    Hp, xi = se3.perturb(A, 0.01, 0.1, generator=g)
    assert torch.allclose(se3.se3_log(se3.se3_inv(A) @ Hp), xi, atol=1e-9)
    # isotropic: the noise statistics match the requested sigmas
    big = se3.perturb(torch.eye(4, dtype=torch.float64).expand(20000, 4, 4), 0.02, 0.3, generator=g)[1]
    std = big.std(0).numpy()
    np.testing.assert_allclose(std, [0.02] * 3 + [0.3] * 3, rtol=0.05)


def test_random_rotations_uniform_mean():
    R = se3.random_rotations(20000, torch.Generator().manual_seed(4), torch.float64)
    assert torch.allclose(R.mean(0), torch.zeros(3, 3, dtype=torch.float64), atol=0.02)
