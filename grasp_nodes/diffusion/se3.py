"""Batched SE(3) / SO(3) Lie-group utilities in torch (any float dtype, any device).

Conventions: a pose is a (...,4,4) homogeneous matrix; a twist is a (...,6) vector
``xi = (v, w)`` — translational part first, rotation vector last — with
``exp(xi) = [[exp(w^), V(w) v], [0, 1]]``. Perturbations act on the right
(``H exp(xi)``: xi is expressed in H's own frame), which is how the sampler and the score
matching use them. ``exp``/``log`` are numerically safe near the identity (Taylor series)
and near rotation angles of pi (axis from the symmetric part of R).
"""
from __future__ import annotations

import math

import torch

__all__ = ["hat", "vee", "so3_exp", "so3_log", "se3_exp", "se3_log", "se3_inv", "compose",
           "random_rotations", "perturb", "make_pose", "geodesic_distance"]

_SMALL = 1e-4      # rad: below this the Taylor series are used
_NEAR_PI = 0.1     # rad: within this of pi the axis comes from the symmetric part


def hat(w: torch.Tensor) -> torch.Tensor:
    """(...,3) -> (...,3,3) skew-symmetric matrices with hat(w) x = w x x."""
    z = torch.zeros_like(w[..., 0])
    wx, wy, wz = w.unbind(-1)
    return torch.stack([torch.stack([z, -wz, wy], -1),
                        torch.stack([wz, z, -wx], -1),
                        torch.stack([-wy, wx, z], -1)], -2)


def vee(W: torch.Tensor) -> torch.Tensor:
    """(...,3,3) skew part -> (...,3)."""
    return 0.5 * torch.stack([W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0],
                              W[..., 1, 0] - W[..., 0, 1]], -1)


def _coeffs(theta: torch.Tensor):
    """A = sin t / t, B = (1 - cos t) / t^2, C = (t - sin t) / t^3, all safe at t = 0."""
    small = theta < _SMALL
    t = torch.where(small, torch.ones_like(theta), theta)
    t2 = theta * theta
    A = torch.where(small, 1 - t2 / 6, torch.sin(t) / t)
    B = torch.where(small, 0.5 - t2 / 24, (1 - torch.cos(t)) / (t * t))
    C = torch.where(small, 1.0 / 6 - t2 / 120, (t - torch.sin(t)) / (t * t * t))
    return A, B, C


def so3_exp(w: torch.Tensor) -> torch.Tensor:
    """(...,3) rotation vectors -> (...,3,3) rotation matrices (Rodrigues)."""
    theta = torch.linalg.norm(w, dim=-1)
    A, B, _ = _coeffs(theta)
    W = hat(w)
    eye = torch.eye(3, dtype=w.dtype, device=w.device).expand(W.shape)
    return eye + A[..., None, None] * W + B[..., None, None] * (W @ W)


def so3_log(R: torch.Tensor) -> torch.Tensor:
    """(...,3,3) rotations -> (...,3) rotation vectors with angle in [0, pi]."""
    tr = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2]
    cos = ((tr - 1) / 2).clamp(-1.0, 1.0)
    theta = torch.acos(cos)
    s = vee(R)                                         # = sin(theta) * axis
    small = theta < _SMALL
    # generic branch: theta / sin(theta) * s
    sin = torch.sin(theta)
    k = torch.where(small, 1 + theta * theta / 6,
                    theta / torch.where(sin.abs() < 1e-12, torch.ones_like(sin), sin))
    w_gen = k[..., None] * s
    # near pi: a a^T = (sym(R) - cos I) / (1 - cos); take the largest diagonal's column
    S = 0.5 * (R + R.transpose(-1, -2))
    eye = torch.eye(3, dtype=R.dtype, device=R.device)
    aa = (S - cos[..., None, None] * eye) / (1 - cos).clamp_min(1e-12)[..., None, None]
    diag = torch.diagonal(aa, dim1=-2, dim2=-1)
    j = diag.argmax(-1)
    col = torch.gather(aa, -1, j[..., None, None].expand(*aa.shape[:-1], 1))[..., 0]
    a = col / diag.gather(-1, j[..., None]).clamp_min(1e-12).sqrt()
    sign = torch.where((a * s).sum(-1) < 0, -torch.ones_like(theta), torch.ones_like(theta))
    w_pi = (sign * theta)[..., None] * a / torch.linalg.norm(a, dim=-1, keepdim=True).clamp_min(1e-12)
    near_pi = theta > math.pi - _NEAR_PI
    return torch.where(near_pi[..., None], w_pi, w_gen)


def se3_exp(xi: torch.Tensor) -> torch.Tensor:
    """(...,6) twists (v, w) -> (...,4,4) poses."""
    v, w = xi[..., :3], xi[..., 3:]
    theta = torch.linalg.norm(w, dim=-1)
    A, B, C = _coeffs(theta)
    W = hat(w)
    W2 = W @ W
    eye = torch.eye(3, dtype=xi.dtype, device=xi.device).expand(W.shape)
    R = eye + A[..., None, None] * W + B[..., None, None] * W2
    V = eye + B[..., None, None] * W + C[..., None, None] * W2
    H = torch.zeros(*xi.shape[:-1], 4, 4, dtype=xi.dtype, device=xi.device)
    H[..., :3, :3] = R
    H[..., :3, 3] = (V @ v[..., None])[..., 0]
    H[..., 3, 3] = 1
    return H


def se3_log(H: torch.Tensor) -> torch.Tensor:
    """(...,4,4) poses -> (...,6) twists (v, w), rotation angle in [0, pi]."""
    w = so3_log(H[..., :3, :3])
    theta = torch.linalg.norm(w, dim=-1)
    small = theta < _SMALL
    t = torch.where(small, torch.ones_like(theta), theta)
    # V^-1 = I - W/2 + D W^2 with D = 1/t^2 - cot(t/2) / (2 t); cot(pi/2) = 0 so pi is safe
    D = torch.where(small, 1.0 / 12 + theta * theta / 720,
                    1 / (t * t) - torch.cos(t / 2) / (2 * t * torch.sin(t / 2)))
    W = hat(w)
    eye = torch.eye(3, dtype=H.dtype, device=H.device).expand(W.shape)
    Vinv = eye - 0.5 * W + D[..., None, None] * (W @ W)
    v = (Vinv @ H[..., :3, 3:4])[..., 0]
    return torch.cat([v, w], -1)


def se3_inv(H: torch.Tensor) -> torch.Tensor:
    """(...,4,4) inverse of rigid transforms."""
    R, t = H[..., :3, :3], H[..., :3, 3:4]
    out = torch.zeros_like(H)
    out[..., :3, :3] = R.transpose(-1, -2)
    out[..., :3, 3:4] = -R.transpose(-1, -2) @ t
    out[..., 3, 3] = 1
    return out


def compose(A: torch.Tensor, B: torch.Tensor) -> torch.Tensor:
    """A @ B for (...,4,4) poses (broadcasting)."""
    return A @ B


def make_pose(R: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """(...,3,3), (...,3) -> (...,4,4)."""
    H = torch.zeros(*R.shape[:-2], 4, 4, dtype=R.dtype, device=R.device)
    H[..., :3, :3] = R
    H[..., :3, 3] = t
    H[..., 3, 3] = 1
    return H


def random_rotations(n: int, generator: torch.Generator | None = None, dtype=torch.float32,
                     device="cpu") -> torch.Tensor:
    """(n,3,3) rotations uniform on SO(3) (normalised Gaussian quaternions)."""
    q = torch.randn(n, 4, generator=generator, dtype=dtype, device=device)
    q = q / torch.linalg.norm(q, dim=-1, keepdim=True)
    w, x, y, z = q.unbind(-1)
    return torch.stack([
        torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        torch.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        torch.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)


def perturb(H: torch.Tensor, sigma_t, sigma_r, generator: torch.Generator | None = None):
    """Right-perturb poses by isotropic Gaussian noise in the Lie algebra.

    H (...,4,4); sigma_t / sigma_r scalars or (...) tensors (translation in H's units,
    rotation in rad). Returns ``(H exp(xi), xi)`` with xi (...,6).
    """
    eps = torch.randn(*H.shape[:-2], 6, generator=generator, dtype=H.dtype, device=H.device)
    st = torch.as_tensor(sigma_t, dtype=H.dtype, device=H.device)
    sr = torch.as_tensor(sigma_r, dtype=H.dtype, device=H.device)
    xi = torch.cat([eps[..., :3] * st[..., None], eps[..., 3:] * sr[..., None]], -1)
    return H @ se3_exp(xi), xi


def geodesic_distance(A: torch.Tensor, B: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(translation distance, rotation angle) between poses, each (...)."""
    dt = torch.linalg.norm(A[..., :3, 3] - B[..., :3, 3], dim=-1)
    dr = torch.linalg.norm(so3_log(A[..., :3, :3].transpose(-1, -2) @ B[..., :3, :3]), dim=-1)
    return dt, dr
