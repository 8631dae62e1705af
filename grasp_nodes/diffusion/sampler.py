"""Annealed Langevin dynamics on SE(3) and Part-Guided Diffusion grasp generation.

``langevin_se3`` only needs a callable energy ``E(H, k) -> (B,)`` (k = noise-level index,
larger = coarser), so it runs on a toy quadratic energy in the tests. Each step perturbs on
the right in the Lie algebra::

    H <- H exp(-alpha * grad_xi E + sqrt(2 alpha) * tau * z),  alpha_j = step_scale * sigma_j^2

through the levels K-1 .. 0 (``steps_per_level`` each), then ``refine_steps`` deterministic
steps at level 0 (tau = 0).

``generate`` runs it with the trained energy model. Part-guided mode encodes the full object
cloud and the part cloud (in the object cloud's frame) and, per grasp and per step, follows
the gradient of whichever of the two energies is LARGER (the more violated constraint); then
keeps the grasps under the global and part energy thresholds whose two finger contacts lie on
the part cloud and whose open gripper (palm, fingers, pads at full width) is clear of the
observed cloud, ranked by global energy.
Unconstrained mode (the baseline) samples on the full cloud only and post-filters with the
part geometry (both finger contact points of the closing region on the part cloud).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch

from ..grasping.cloud import (CloudError, EmptyCloudError, MIN_PART_POINTS, NonFiniteCloudError,
                              PartNotOnObjectError, cloud_collision_free, grasp_widths,
                              median_spacing, part_contact_mask, part_on_object, prepare_cloud)
from ..gripper import load_gripper
from .model import NORM_SCALE, ROT_SIGMA, TRANS_SIGMA, ObjectFeatures
from .se3 import make_pose, random_rotations, se3_exp

# the cloud errors are re-exported: callers of generate catch them from here
__all__ = ["langevin_se3", "generate", "ranked", "Candidates", "SamplerConfig", "CloudError",
           "EmptyCloudError", "NonFiniteCloudError", "PartNotOnObjectError"]


#: When fewer than this fraction of the samples meet the calibrated global-energy threshold,
#: that fraction (lowest energy first) is kept for the geometric filters instead.
ENERGY_RELAX_QUANTILE = 0.25


@dataclass(frozen=True)
class SamplerConfig:
    steps_per_level: int = 3          # x 20 levels = 60 annealed steps
    refine_steps: int = 10
    step_scale: float = 0.5
    noise_scale: float = 0.3          # Langevin temperature (< 1 sharpens; 0.3 beat 0.6 in the bench)
    autocast: bool = False            # bf16 autocast of the energy net (4x SLOWER on this
                                      # CPU without AVX512-BF16; see docs/diffusion.md)
    init_on_part: bool = True         # part-guided: start chains around part points
    part_geometric_filter: bool = True   # part-guided too: both finger contact points of the
                                         # closing region on the part cloud (the baseline's filter)
    cloud_collision_filter: bool = True  # drop grasps whose open gripper (max width) meets the
                                         # observed cloud (palm, finger and pad boxes)
    global_threshold: float | None = None   # None: the checkpoint's calibrated value (or inf)
    part_threshold: float | None = None

    def validate(self) -> "SamplerConfig":
        if self.steps_per_level < 1 or self.refine_steps < 0:
            raise ValueError("steps_per_level must be >= 1 and refine_steps >= 0")
        if not (self.step_scale > 0 and self.noise_scale >= 0):
            raise ValueError("step_scale must be > 0 and noise_scale >= 0")
        return self


def _autograd_grad(E, H, k):
    d = torch.zeros(*H.shape[:-2], 6, dtype=H.dtype, device=H.device, requires_grad=True)
    with torch.enable_grad():
        e = E(H @ se3_exp(d), k)
        g = torch.autograd.grad(e.sum(), d)[0]
    return e.detach(), g


def langevin_se3(E, H_init: torch.Tensor, n_levels: int, sigma_fn, steps_per_level: int = 3,
                 refine_steps: int = 10, step_scale: float = 0.5, noise_scale: float = 1.0,
                 generator: torch.Generator | None = None, grad_fn=None) -> torch.Tensor:
    """Annealed Langevin on SE(3). E(H (B,4,4), k) -> (B,); sigma_fn(k) -> (sigma_t, sigma_r)
    step-size scales of translation and rotation; grad_fn(H, k) -> (E (B,), dE/dxi (B,6))
    replaces autograd through the exp map when given. Returns the final poses (B,4,4)."""
    H = H_init.detach().clone()
    g_of = grad_fn if grad_fn is not None else (lambda H_, k_: _autograd_grad(E, H_, k_))
    sched = [(k, noise_scale) for k in range(n_levels - 1, -1, -1) for _ in range(steps_per_level)]
    sched += [(0, 0.0)] * refine_steps
    for k, tau in sched:
        st, sr = sigma_fn(k)
        alpha = torch.tensor([st * st] * 3 + [sr * sr] * 3, dtype=H.dtype, device=H.device) * step_scale
        _, g = g_of(H, k)
        delta = -alpha * g
        if tau > 0:
            z = torch.randn(H.shape[:-2] + (6,), generator=generator, dtype=H.dtype, device=H.device)
            delta = delta + torch.sqrt(2 * alpha) * tau * z
        H = H @ se3_exp(delta.detach())
    return H


@dataclass(frozen=True)
class Candidates:
    """Grasps sorted by global energy (best first); typed empty arrays when none survive.

    poses (N,4,4) T_frame_grasp in the frame of the input clouds, metres; widths (N,) pad
    opening to close on the cloud, m; global_energy / part_energy (N,) at the finest level
    (part_energy = global_energy in unconstrained mode without a part cloud); disc_score (N,)
    on-generator discriminator success probability (NaN when the checkpoint has none)."""
    poses: np.ndarray
    widths: np.ndarray
    global_energy: np.ndarray
    part_energy: np.ndarray
    disc_score: np.ndarray
    n_sampled: int = 0
    sample_s: float = 0.0
    relaxed: bool = False     # True: no grasp met the part-energy threshold; ranked by part energy
    energy_relaxed: bool = False   # True: too few met the global threshold; the best quarter kept
    # how many of the sampled grasps each filter removed, in filter order: "energy" (global
    # threshold or non-finite), "part_contact" (fingers not both on the part), "collision"
    # (open gripper meets the cloud), "part_energy" (above the part threshold)
    rejected: dict = field(default_factory=dict)

    def __len__(self):
        return len(self.poses)

    def top(self, k: int) -> "Candidates":
        return Candidates(self.poses[:k], self.widths[:k], self.global_energy[:k],
                          self.part_energy[:k], self.disc_score[:k], self.n_sampled, self.sample_s, self.relaxed,
                          self.energy_relaxed, self.rejected)

    def why_none(self) -> str:
        """The filter that removed most samples, for a NO_GRASP message ('' when some survived)."""
        if len(self) or not self.rejected:
            return ""
        return ", ".join(f"{k} {v}" for k, v in self.rejected.items() if v)


def ranked(cands: "Candidates", limit: int | None = None) -> np.ndarray:
    """Indices of the candidates best first, as the generator node returns them: by the
    on-generator discriminator's score when every candidate has one (energy order kept among
    equal scores), else in energy order; at most ``limit`` (0/None: all)."""
    order = np.arange(len(cands))
    score = np.asarray(cands.disc_score, float)
    if len(score) and np.all(np.isfinite(score)):
        order = np.argsort(-score, kind="stable")
    return order[:limit] if limit else order


def _init_poses(cloud_n: torch.Tensor, B: int, gen: torch.Generator, sigma_t: float):
    R = random_rotations(B, gen)
    idx = torch.randint(0, len(cloud_n), (B,), generator=gen)
    t = cloud_n[idx] + torch.randn(B, 3, generator=gen) * sigma_t
    return make_pose(R, t)


def generate(model, object_cloud, part_cloud=None, num_samples: int = 128, seed: int = 0,
             device: str = "cpu", mode: str | None = None, cfg: SamplerConfig = SamplerConfig(),
             keep_all: bool = False) -> Candidates:
    """Sample ``num_samples`` grasps for ``object_cloud`` (N,3) metres, any frame with z up
    (the base frame); ``part_cloud`` (M,3) in the same frame guides them onto the part.

    mode: 'part_guided' (default with a part cloud) or 'unconstrained' (full cloud only, then
    the part post-filter when a part cloud is given). keep_all: skip every filter (the bench's
    sample-efficiency figure). Raises CloudError subclasses (ValueError) on bad clouds."""
    cfg.validate()
    if num_samples < 1:
        raise ValueError(f"num_samples must be >= 1, got {num_samples}")
    mode = mode or ("part_guided" if part_cloud is not None else "unconstrained")
    if mode not in ("part_guided", "unconstrained"):
        raise ValueError(f"mode must be 'part_guided' or 'unconstrained', got {mode!r}")
    if mode == "part_guided" and part_cloud is None:
        raise ValueError("part_guided mode needs a part cloud")
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    obj = prepare_cloud(object_cloud, "object cloud", rng)
    part = None
    if part_cloud is not None:
        part = prepare_cloud(part_cloud, "part cloud", rng, min_points=MIN_PART_POINTS)
        part_on_object(obj, part)
    gripper = load_gripper(model.cfg.gripper)
    gen = torch.Generator().manual_seed(int(seed))
    dev = torch.device(device)
    with torch.no_grad():
        clouds = [obj] + ([part] if part is not None else [])
        centre = torch.tensor(obj.mean(0), dtype=torch.float32, device=dev)
        feats = [model.encode(torch.as_tensor(c, device=dev), centre) for c in clouds]
    guided = mode == "part_guided"
    F_all = ObjectFeatures(torch.cat([f.planes for f in feats]), torch.cat([f.glob for f in feats]),
                           torch.cat([f.centre for f in feats]))
    F_run = F_all if guided else F_all.select(slice(0, 1))
    O = 2 if guided else 1
    sig = model.sigmas

    def grad_fn(Hn, k):
        s = sig[k].expand(O, Hn.shape[0])
        with torch.enable_grad():
            E, g = model.energy_and_grad(F_run, Hn.expand(O, *Hn.shape), s, autocast=cfg.autocast)
        if not guided:
            return E[0], g[0]
        pick = E[1] > E[0]                     # follow the more violated energy
        return torch.where(pick, E[1], E[0]), torch.where(pick[:, None], g[1], g[0])

    start = part if (guided and cfg.init_on_part) else obj
    obj_n = (torch.as_tensor(start, device=dev) - centre) / NORM_SCALE
    H0 = _init_poses(obj_n.cpu(), num_samples, gen, TRANS_SIGMA * float(sig[-1]) * 0.25).to(dev)
    Hn = langevin_se3(None, H0, model.cfg.n_levels,
                      lambda k: (TRANS_SIGMA * float(sig[k]), ROT_SIGMA * float(sig[k])),
                      cfg.steps_per_level, cfg.refine_steps, cfg.step_scale, cfg.noise_scale,
                      gen, grad_fn=grad_fn)
    # re-orthonormalise (float32 drift) and evaluate both energies at the finest level
    U, _, Vt = torch.linalg.svd(Hn[:, :3, :3])
    Hn[:, :3, :3] = U @ Vt
    with torch.no_grad():
        s0 = sig[0].expand(len(feats), num_samples)
        q = model.points_of(Hn)
        E = model.energy_points(F_all, q.expand(len(feats), *q.shape), s0).float().cpu().numpy()
    # in float64: the float32 centre is exact in it, so the metric poses carry no float32 rounding
    poses = model.denormalise(F_all.select(slice(0, 1)), Hn.double()[None])[0].cpu().numpy()
    eg = E[0]
    ep = E[1] if part is not None else E[0]
    ok = np.isfinite(eg) & np.isfinite(ep) & np.isfinite(poses).all((1, 2))
    # contacts and widths on the object cloud densified by the part points: the object cloud is
    # downsampled for the network (1024 points: ~1 cm apart on a pot), the part cloud is not
    surface = obj if part is None else np.vstack([obj, part])
    relaxed = energy_relaxed = False
    rejected: dict = {}

    def drop(name, keep):
        nonlocal ok
        rejected[name] = int((ok & ~keep).sum())
        ok = ok & keep
    if not keep_all:
        extra = getattr(model, "checkpoint_extra", {}) or {}
        gt = cfg.global_threshold if cfg.global_threshold is not None else extra.get("global_threshold", np.inf)
        pt = cfg.part_threshold if cfg.part_threshold is not None else extra.get("part_threshold", np.inf)
        e_ok = eg <= gt
        if (ok & e_ok).sum() < ENERGY_RELAX_QUANTILE * ok.sum():
            # a cloud unlike the training clouds (a shape family the model has not seen) puts
            # (nearly) every sample above the calibrated threshold: keep the lowest-energy
            # quarter and let the geometric filters and the planner's screen judge them
            energy_relaxed = True
            e_ok = eg <= np.quantile(eg[ok], ENERGY_RELAX_QUANTILE)
        drop("energy", e_ok)
        rejected["energy"] = int(num_samples - ok.sum())     # the non-finite ones too
        if part is not None and (not guided or cfg.part_geometric_filter):
            # contact tolerance follows the part cloud's density (a far handle is sparse)
            tol = max(0.005, 1.5 * median_spacing(part))
            drop("part_contact", part_contact_mask(poses, surface, part, gripper, tol=tol))
        if cfg.cloud_collision_filter and ok.any():
            # at the opening the grasp will command (its width), not the jaw's full stroke
            free = np.zeros(len(ok), bool)
            free[ok] = cloud_collision_free(poses[ok], grasp_widths(poses[ok], surface, gripper),
                                            surface, gripper)
            drop("collision", free)
        if part is not None and guided:
            strict = ok & (ep <= pt)
            # a part cloud unlike the training parts (a few dozen points of a far handle) can put
            # every part energy above the calibrated threshold: then rank by part energy instead
            relaxed = not strict.any() and ok.any()
            if not relaxed:
                drop("part_energy", ep <= pt)
    idx = np.flatnonzero(ok)
    idx = idx[np.argsort(eg[idx], kind="stable")]
    widths = grasp_widths(poses[idx], surface, gripper)
    disc = (getattr(model, "discriminators", None) or {}).get("on_generator")
    score = np.full(len(idx), np.nan)
    if disc is not None and len(idx):
        score = disc.score(model, F_all, torch.as_tensor(poses[idx], dtype=torch.float32, device=dev)).astype(np.float64)
    if relaxed:
        idx_order = np.argsort(ep[idx], kind="stable")
        idx, widths, score = idx[idx_order], widths[idx_order], score[idx_order]
    return Candidates(poses[idx], widths, eg[idx].astype(np.float64), ep[idx].astype(np.float64),
                      score, num_samples, time.perf_counter() - t0, relaxed, energy_relaxed, rejected)
