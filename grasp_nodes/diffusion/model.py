"""Grasp energy network E(H | object cloud, noise level k) (SE(3)-DiffusionFields style).

* Object frame for the network: the cloud's centroid is subtracted and coordinates are divided
  by a FIXED metric scale (``NORM_SCALE`` = 0.25 m), so the network still sees the object's
  size (a 45 mm gripper must know how large the handle is).
* Encoder: per-point MLP -> scatter-mean onto three axis-aligned 32x32 feature planes
  (xy, xz, yz; 32 channels) -> a small CNN per plane (tri-plane, ConvONet-like), plus a global
  max-pooled embedding.
* Energy: 8 query points on the gripper (grasp origin, pad centres, fingertips, finger roots,
  palm centre) are moved by H; the three planes are sampled bilinearly at each point and
  summed; [point features, point positions, global embedding, noise embedding] -> MLP 3x128
  -> scalar energy (low = good grasp).
* The gradient with respect to a right perturbation ``H exp(xi)`` (xi = (v, w), H's own
  frame) is taken from the query-point gradients: dE/dv = R^T sum g_i,
  dE/dw = sum x_i x (R^T g_i), with x_i the points in the grasp frame.

Noise levels: ``sigmas[k]`` grows with k (k = 0 is the finest); a level is a translation
std ``TRANS_SIGMA * sigma`` (normalised units) and a rotation std ``ROT_SIGMA * sigma`` (rad).
"""
from __future__ import annotations

import math
import pickle
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from .scorer import Discriminator

__all__ = ["GraspEnergyModel", "ObjectFeatures", "ModelConfig", "NORM_SCALE", "query_points",
           "load_generator", "save_checkpoint", "CHECKPOINT_COMMAND"]

NORM_SCALE = 0.25                 # m per normalised unit
TRANS_SIGMA = 0.4                 # translation std per unit sigma (normalised units)
ROT_SIGMA = 1.5                   # rotation std per unit sigma (rad)
CHECKPOINT_COMMAND = ("python -m grasp_nodes.diffusion.data && "
                      "python -m grasp_nodes.diffusion.train --out weights/diffusion")


@dataclass(frozen=True)
class ModelConfig:
    res: int = 32
    channels: int = 32
    hidden: int = 128
    n_levels: int = 20
    sigma_min: float = 0.006
    sigma_max: float = 1.0
    gripper: str = "baxter_electric"

    def to_dict(self):
        return dict(self.__dict__)


def query_points(gripper) -> np.ndarray:
    """(8,3) gripper points in the grasp frame (metres) at the fully open width."""
    w = gripper.max_width / 2
    tip, root = gripper.finger_tip_z, -gripper.approach_depth
    return np.array([[0, 0, 0], [w, 0, 0], [-w, 0, 0], [w, 0, tip], [-w, 0, tip],
                     [w, 0, root], [-w, 0, root], [0, 0, root]], float)


@dataclass
class ObjectFeatures:
    """Encoded clouds: planes (O,3,C,R,R), glob (O,C), centre (O,3) metres (frame origin)."""
    planes: torch.Tensor
    glob: torch.Tensor
    centre: torch.Tensor

    def select(self, idx) -> "ObjectFeatures":
        return ObjectFeatures(self.planes[idx], self.glob[idx], self.centre[idx])


class _PlaneCNN(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.c1 = nn.Conv2d(c, c, 3, padding=1)
        self.c2 = nn.Conv2d(c, c, 3, padding=2, dilation=2)
        self.c3 = nn.Conv2d(c, c, 3, padding=4, dilation=4)

    def forward(self, x):
        x = x + F.relu(self.c1(x))
        x = x + F.relu(self.c2(x))
        return x + self.c3(F.relu(x))


class GraspEnergyModel(nn.Module):
    def __init__(self, cfg: ModelConfig = ModelConfig()):
        super().__init__()
        from ..gripper import load_gripper
        self.cfg = cfg
        C, Hd = cfg.channels, cfg.hidden
        self.point_mlp = nn.Sequential(nn.Linear(3, 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(),
                                       nn.Linear(64, C))
        self.plane_cnn = _PlaneCNN(C)
        self.glob_mlp = nn.Sequential(nn.Linear(C, C), nn.ReLU())
        n_q = 8
        self.head = nn.Sequential(nn.Linear(n_q * (C + 3) + C + 16, Hd), nn.SiLU(),
                                  nn.Linear(Hd, Hd), nn.SiLU(), nn.Linear(Hd, Hd), nn.SiLU(),
                                  nn.Linear(Hd, 1))
        sig = torch.exp(torch.linspace(math.log(cfg.sigma_min), math.log(cfg.sigma_max), cfg.n_levels))
        self.register_buffer("sigmas", sig)
        gr = load_gripper(cfg.gripper)
        self.register_buffer("qpts", torch.tensor(query_points(gr) / NORM_SCALE, dtype=torch.float32))
        self.register_buffer("freqs", torch.tensor([1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0]))

    # ---------------------------------------------------------------- encoder
    def encode(self, clouds, centres=None) -> ObjectFeatures:
        """clouds (O,N,3) or (N,3) metres -> features. centres (O,3) metres: the frame origin
        (default: each cloud's centroid). Encode a part cloud with its object's centre."""
        x = torch.as_tensor(clouds, dtype=torch.float32, device=self.sigmas.device)
        if x.ndim == 2:
            x = x[None]
        c = x.mean(1) if centres is None else torch.as_tensor(
            centres, dtype=torch.float32, device=x.device).reshape(-1, 3).expand(x.shape[0], 3)
        xn = (x - c[:, None]) / NORM_SCALE
        O, N, _ = xn.shape
        f = self.point_mlp(xn)                                            # (O,N,C)
        R, C = self.cfg.res, self.cfg.channels
        uv = ((xn.clamp(-1, 1) + 1) / 2 * (R - 1)).round().long()         # (O,N,3)
        planes = []
        for a, b in ((0, 1), (0, 2), (1, 2)):
            idx = uv[..., b] * R + uv[..., a] + (torch.arange(O, device=x.device) * R * R)[:, None]
            acc = torch.zeros(O * R * R, C, device=x.device).index_add_(0, idx.reshape(-1), f.reshape(-1, C))
            cnt = torch.zeros(O * R * R, device=x.device).index_add_(
                0, idx.reshape(-1), torch.ones(O * N, device=x.device))
            p = (acc / cnt.clamp_min(1)[:, None]).reshape(O, R, R, C).permute(0, 3, 1, 2)
            planes.append(p)
        P = torch.stack(planes, 1).reshape(O * 3, C, R, R)
        P = self.plane_cnn(P).reshape(O, 3, C, R, R)
        glob = self.glob_mlp(f.max(1).values)
        return ObjectFeatures(P, glob, c)

    # ---------------------------------------------------------------- energy
    def _noise_emb(self, sigma):
        ls = torch.log(sigma)[..., None] * self.freqs / 8
        return torch.cat([torch.sin(ls), torch.cos(ls)], -1)

    def energy_points(self, feats: ObjectFeatures, q: torch.Tensor, sigma: torch.Tensor):
        """q (O,G,8,3) normalised query points, sigma (O,G) -> (O,G) energies."""
        O, G, Q, _ = q.shape
        C = self.cfg.channels
        s = 0
        for i, (a, b) in enumerate(((0, 1), (0, 2), (1, 2))):
            grid = torch.stack([q[..., a], q[..., b]], -1).reshape(O, G * Q, 1, 2)
            s = s + F.grid_sample(feats.planes[:, i], grid.to(feats.planes.dtype),
                                  mode="bilinear", padding_mode="zeros", align_corners=True)
        s = s.reshape(O, C, G, Q).permute(0, 2, 3, 1)                      # (O,G,Q,C)
        h = torch.cat([torch.cat([s, q], -1).reshape(O, G, Q * (C + 3)),
                       feats.glob[:, None].expand(O, G, C), self._noise_emb(sigma)], -1)
        return self.head(h)[..., 0]

    def points_of(self, Hn: torch.Tensor) -> torch.Tensor:
        """Hn (...,4,4) poses in the normalised frame -> (...,8,3) query points."""
        return torch.einsum("...ij,qj->...qi", Hn[..., :3, :3], self.qpts) + Hn[..., None, :3, 3]

    def energy_and_grad(self, feats: ObjectFeatures, Hn: torch.Tensor, sigma: torch.Tensor,
                        create_graph: bool = False, autocast: bool = False):
        """Energies (O,G) and their gradients (O,G,6) w.r.t. a right perturbation of Hn
        (O,G,4,4, normalised frame): translation part in normalised units, rotation in rad."""
        q = self.points_of(Hn.detach() if not create_graph else Hn)
        if not q.requires_grad:
            q.requires_grad_(True)
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=autocast and q.device.type == "cpu"):
            E = self.energy_points(feats, q, sigma)
        E = E.float()
        g = torch.autograd.grad(E.sum(), q, create_graph=create_graph)[0].float()   # (O,G,8,3)
        Rt = Hn[..., :3, :3].transpose(-1, -2).detach() if not create_graph else Hn[..., :3, :3].transpose(-1, -2)
        gl = torch.einsum("...ij,...qj->...qi", Rt, g)                      # grasp frame
        gv = gl.sum(-2)
        gw = torch.cross(self.qpts.expand_as(gl), gl, dim=-1).sum(-2)
        return E, torch.cat([gv, gw], -1)

    # ---------------------------------------------------------------- metric-frame API
    def normalise(self, feats: ObjectFeatures, H: torch.Tensor) -> torch.Tensor:
        """Metric poses (O,G,4,4) -> normalised-frame poses."""
        Hn = H.clone()
        Hn[..., :3, 3] = (H[..., :3, 3] - feats.centre[:, None]) / NORM_SCALE
        return Hn

    def denormalise(self, feats: ObjectFeatures, Hn: torch.Tensor) -> torch.Tensor:
        """Normalised-frame poses (O,G,4,4) -> metric poses (the inverse of :meth:`normalise`),
        in the dtype of ``Hn`` (float64 keeps the float32 centre exact)."""
        H = Hn.clone()
        H[..., :3, 3] = Hn[..., :3, 3] * NORM_SCALE + feats.centre[:, None]
        return H

    def energy(self, feats: ObjectFeatures, H, k) -> torch.Tensor:
        """E for metric poses H (B,4,4) on the first encoded cloud at level index k -> (B,)."""
        H = torch.as_tensor(H, dtype=torch.float32, device=self.sigmas.device)
        f1 = feats.select(slice(0, 1))
        Hn = self.normalise(f1, H[None])
        sigma = self.sigmas[torch.as_tensor(k, device=H.device)].expand(1, H.shape[0])
        return self.energy_points(f1, self.points_of(Hn), sigma)[0]


def save_checkpoint(model: GraspEnergyModel, path, extra: dict | None = None, discriminators=None):
    state = dict(config=model.cfg.to_dict(), model=model.state_dict(), extra=extra or {})
    if discriminators:
        state["discriminators"] = {k: (d.cfg_dict(), d.state_dict()) for k, d in discriminators.items()}
    torch.save(state, path)


def load_generator(path, device: str = "cpu") -> GraspEnergyModel:
    """Load the energy model (and its discriminators, as ``model.discriminators``) from a
    checkpoint. FileNotFoundError names the path and the command that makes it; a file that
    is not a checkpoint of this model raises ValueError."""
    from pathlib import Path
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"diffusion checkpoint {p} not found; make it with "
                                f"`{CHECKPOINT_COMMAND}`")
    try:
        state = torch.load(p, map_location=device, weights_only=True)
        model = GraspEnergyModel(ModelConfig(**state["config"]))
        model.load_state_dict(state["model"])
    except (KeyError, TypeError, AttributeError, RuntimeError, EOFError, ValueError,
            pickle.UnpicklingError) as e:
        raise ValueError(f"{p} is not a grasp energy checkpoint ({e}); remake it with "
                         f"`{CHECKPOINT_COMMAND}`") from e
    model.to(device).eval()
    model.requires_grad_(False)
    model.discriminators = {k: Discriminator.from_state(cfg, sd).to(device).eval()
                            for k, (cfg, sd) in state.get("discriminators", {}).items()}
    model.checkpoint_extra = state.get("extra", {})
    return model
