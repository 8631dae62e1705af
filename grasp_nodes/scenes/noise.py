"""Depth noise of an active-stereo camera like the RealSense D435.

Only depth changes: values are perturbed or set to 0 (invalid). Label images are never
touched, so every pixel that stays valid keeps its exact ground-truth labels.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DepthNoise:
    """sigma(z) = sigma_0 + sigma_z2 * z^2 (metres): ~1.0 mm at 0.5 m, ~4 mm at 1 m."""
    sigma_0: float = 0.0
    sigma_z2: float = 0.004
    lowfreq_frac: float = 0.5      # share of sigma in a smooth (8 px cells) component
    edge_jump_rel: float = 0.02    # neighbour jump > edge_jump_rel * z marks an edge
    edge_dilate_prob: float = 0.5  # probability an edge-adjacent pixel is also lost
    dropout_prob: float = 0.002    # isolated pixel dropouts
    blob_prob: float = 0.004       # 8x8 px dropout blobs (specular / low texture)
    quantum_m: float = 0.001       # depth units of the 16-bit depth stream

    def validate(self) -> "DepthNoise":
        for k in ("sigma_0", "sigma_z2", "edge_jump_rel", "quantum_m"):
            if getattr(self, k) < 0:
                raise ValueError(f"DepthNoise.{k} must be >= 0")
        for k in ("lowfreq_frac", "edge_dilate_prob", "dropout_prob", "blob_prob"):
            if not 0 <= getattr(self, k) <= 1:
                raise ValueError(f"DepthNoise.{k} must be in [0, 1]")
        return self


def edge_mask(depth: np.ndarray, rel: float) -> np.ndarray:
    """(H,W) bool: pixels next to a depth discontinuity (or next to invalid pixels)."""
    d = depth
    m = np.zeros(d.shape, dtype=bool)
    thr = rel * np.maximum(d, 1e-6)
    dx = np.abs(d[:, 1:] - d[:, :-1]) > np.minimum(thr[:, 1:], thr[:, :-1])
    dy = np.abs(d[1:, :] - d[:-1, :]) > np.minimum(thr[1:, :], thr[:-1, :])
    m[:, 1:] |= dx
    m[:, :-1] |= dx
    m[1:, :] |= dy
    m[:-1, :] |= dy
    return m


def apply_depth_noise(depth: np.ndarray, depth_min: float, depth_max: float,
                      rng: np.random.Generator, model: DepthNoise = DepthNoise()) -> np.ndarray:
    """(H,W) float32 z-depth in metres (0 = invalid) -> noisy copy, same shape and dtype."""
    d = np.asarray(depth, dtype=np.float32)
    H, W = d.shape
    valid = d > 0
    sigma = (model.sigma_0 + model.sigma_z2 * d * d).astype(np.float32)
    hf = rng.standard_normal((H, W), dtype=np.float32)
    if model.lowfreq_frac > 0:
        lo = rng.standard_normal(((H + 7) // 8, (W + 7) // 8), dtype=np.float32)
        lo = np.repeat(np.repeat(lo, 8, 0), 8, 1)[:H, :W]
        a = np.float32(model.lowfreq_frac)
        n = np.sqrt(1 - a * a) * hf + a * lo
    else:
        n = hf
    out = d + sigma * n
    if model.quantum_m > 0:
        out = np.round(out / model.quantum_m) * np.float32(model.quantum_m)
    lost = ~valid
    e = edge_mask(d, model.edge_jump_rel)
    lost |= e
    if model.edge_dilate_prob > 0:
        grow = np.zeros_like(e)
        grow[:, 1:] |= e[:, :-1]
        grow[:, :-1] |= e[:, 1:]
        lost |= grow & (rng.random((H, W)) < model.edge_dilate_prob)
    if model.dropout_prob > 0:
        lost |= rng.random((H, W)) < model.dropout_prob
    if model.blob_prob > 0:
        b = rng.random(((H + 7) // 8, (W + 7) // 8)) < model.blob_prob
        lost |= np.repeat(np.repeat(b, 8, 0), 8, 1)[:H, :W]
    lost |= (out < depth_min) | (out > depth_max)
    out[lost] = 0.0
    return out.astype(np.float32, copy=False)
