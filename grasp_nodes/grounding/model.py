"""The part-grounding network: a small DGCNN-style point network (static kNN graph on xyz)
that predicts the object category of one cluster and a part label per point.

Core module (torch, no rclpy). Label spaces:
- category: index into ``vocabulary.category_names`` (14 in the shipped vocabulary);
- part: index into ``part_space(vocab)`` = the union of the vocabulary's part names followed by
  ``"background"`` (table or neighbour points that bled into the cluster). At inference the
  part logits are masked to the category's parts (+ background).

Inputs are built by :func:`point_features` (shared by training and inference): points in the
base frame (z up), centred on the cluster centroid in xy and on the table in z, divided by
the cluster radius; the scale (radius, extents, height, metres) goes in as a global feature
because sizes discriminate categories.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from ..checkpoints import load_state
from ..vocabulary import Vocabulary

BACKGROUND = "background"
N_POINT_FEATURES = 8     # xyz normalised (3), rgb (3), relative intensity (1), height above table m*5 (1)
N_GLOBAL_FEATURES = 5    # radius, extent a >= b (xy), height, log point count (scaled)


def part_space(vocab: Vocabulary) -> tuple[str, ...]:
    """Global part label space: every vocabulary part name, then 'background'."""
    return tuple(vocab.part_names) + (BACKGROUND,)


def part_mask_table(vocab: Vocabulary) -> np.ndarray:
    """(n_categories, n_parts) bool: which global part labels each category can have
    (its own parts + background)."""
    space = part_space(vocab)
    m = np.zeros((len(vocab.categories), len(space)), dtype=bool)
    for i, c in enumerate(vocab.categories.values()):
        for p in c.parts:
            m[i, space.index(p)] = True
        m[i, -1] = True
    return m


def point_features(points: np.ndarray, colors: np.ndarray, table_height: float):
    """Network inputs for one cluster.

    points (N,3) base frame metres (z up); colors (N,3) uint8 or float in [0,1];
    table_height: z of the table plane (metres). Returns (feats (N,8) float32,
    glob (5,) float32)."""
    p = np.asarray(points, dtype=np.float32)
    c = np.asarray(colors, dtype=np.float32)
    if c.max(initial=0.0) > 1.0 + 1e-6:
        c = c / 255.0
    h = p[:, 2] - np.float32(table_height)
    cxy = p[:, :2].mean(0)
    q = np.empty_like(p)
    q[:, :2] = p[:, :2] - cxy
    q[:, 2] = h - 0.5 * max(float(h.max(initial=0.0)), 1e-3)
    r = float(np.sqrt((q * q).sum(1)).max(initial=0.0)) + 1e-4
    q /= r
    inten = c.mean(1)
    rel = inten / (inten.mean() + 1e-3) - 1.0
    feats = np.concatenate([q, c - 0.5, rel[:, None], 5.0 * h[:, None]], axis=1).astype(np.float32)
    xy = p[:, :2] - cxy
    if len(xy) >= 3:
        ev, evec = np.linalg.eigh(np.cov(xy.T))
        proj = xy @ evec
        ext = np.sort(proj.max(0) - proj.min(0))[::-1]
    else:
        ext = np.zeros(2)
    glob = np.array([r / 0.3, ext[0] / 0.3, ext[1] / 0.3, float(h.max(initial=0.0)) / 0.3,
                     np.log10(max(len(p), 1)) / 4.0], dtype=np.float32)
    return feats, glob


def knn(x: torch.Tensor, k: int) -> torch.Tensor:
    """(B,N,3) -> (B,N,k) indices of the k nearest points (self included)."""
    d = torch.cdist(x, x)
    return d.topk(k, dim=-1, largest=False).indices


class EdgeMax(nn.Module):
    """Light EdgeConv: y_i = BN(max_j (Theta x_j) + Phi x_i), LeakyReLU. The linear maps are
    applied per point before the gather, which makes it k times cheaper than a per-edge MLP."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.theta = nn.Linear(cin, cout, bias=False)
        self.phi = nn.Linear(cin, cout)
        self.bn = nn.BatchNorm1d(cout)

    def forward(self, x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
        B, N, _ = x.shape
        k = idx.shape[-1]
        t = self.theta(x)
        flat = (idx + torch.arange(B, device=x.device).view(B, 1, 1) * N).reshape(-1)
        g = t.reshape(B * N, -1).index_select(0, flat).reshape(B, N, k, -1).amax(2)
        y = g - t + self.phi(x)
        y = self.bn(y.reshape(B * N, -1)).reshape(B, N, -1)
        return F.leaky_relu(y, 0.2)


def _mlp(dims, last_act=False, dropout=0.0):
    layers = []
    for i in range(len(dims) - 1):
        layers.append(nn.Linear(dims[i], dims[i + 1]))
        if i < len(dims) - 2 or last_act:
            layers += [nn.LayerNorm(dims[i + 1]), nn.LeakyReLU(0.2)]
            if dropout:
                layers.append(nn.Dropout(dropout))
    return nn.Sequential(*layers)


@dataclass(frozen=True)
class NetConfig:
    n_categories: int = 14
    n_parts: int = 13
    k: int = 16
    widths: tuple[int, ...] = (64, 64, 128)
    emb: int = 128

    def to_dict(self) -> dict:
        d = asdict(self)
        d["widths"] = list(self.widths)
        return d


class GroundingNet(nn.Module):
    """forward(feats (B,N,8), glob (B,5), cat_onehot (B,C) | None) ->
    (category logits (B,C), part logits (B,N,P)). With cat_onehot None the part head is
    conditioned on the network's own (detached) category prediction."""

    def __init__(self, cfg: NetConfig = NetConfig()):
        super().__init__()
        self.cfg = cfg
        w = cfg.widths
        self.inp = nn.Linear(N_POINT_FEATURES, 32)
        self.convs = nn.ModuleList()
        c = 32
        for co in w:
            self.convs.append(EdgeMax(c, co))
            c = co
        loc = 32 + sum(w)
        self.embed = _mlp([loc, cfg.emb], last_act=True)
        self.glob = _mlp([N_GLOBAL_FEATURES, 32], last_act=True)
        self.cls = _mlp([cfg.emb + 32, 128, cfg.n_categories], dropout=0.2)
        # first segmentation layer split into a per-point and a per-cloud term (no expand)
        self.seg_loc = nn.Linear(loc, 128)
        self.seg_ctx = nn.Linear(cfg.emb + 32 + cfg.n_categories, 128, bias=False)
        self.seg = nn.Sequential(nn.LeakyReLU(0.2), nn.Linear(128, 64), nn.LeakyReLU(0.2),
                                 nn.Linear(64, cfg.n_parts))

    def encode(self, feats, glob):
        """-> (per-point features (B,N,L), cloud embedding (B,E), category logits (B,C))."""
        idx = knn(feats[..., :3].contiguous(), self.cfg.k)
        x = F.leaky_relu(self.inp(feats), 0.2)
        outs = [x]
        for conv in self.convs:
            x = conv(x, idx)
            outs.append(x)
        loc = torch.cat(outs, -1)
        e = self.embed(loc).amax(1)
        ge = torch.cat([e, self.glob(glob)], -1)
        return loc, ge, self.cls(ge)

    def segment(self, loc, ge, cat_ctx):
        """Part logits (B,N,P) given the category context (B,C) (one-hot or probabilities)."""
        ctx = torch.cat([ge, cat_ctx], -1)
        return self.seg(self.seg_loc(loc) + self.seg_ctx(ctx)[:, None, :])

    def forward(self, feats, glob, cat_onehot=None):
        loc, ge, cat_logits = self.encode(feats, glob)
        if cat_onehot is None:
            cat_onehot = F.softmax(cat_logits.detach(), -1)
        return cat_logits, self.segment(loc, ge, cat_onehot)


def save_checkpoint(path, model: GroundingNet, vocab: Vocabulary, extra: dict | None = None) -> None:
    torch.save({"state_dict": model.state_dict(), "net": model.cfg.to_dict(),
                "categories": list(vocab.category_names), "parts": list(part_space(vocab)),
                **(extra or {})}, path)


def load_checkpoint(path, vocab: Vocabulary, device: str = "cpu") -> tuple[GroundingNet, dict]:
    """Load weights; raises FileNotFoundError (naming the path and the training command) or
    ValueError when the checkpoint's label spaces differ from the vocabulary's."""
    from pathlib import Path
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(
            f"grounding checkpoint {p} not found; make it with "
            f"`python scripts/train_grounding.py` (see docs/grounding.md)")
    ck = load_state(p, device)
    if list(ck["categories"]) != list(vocab.category_names) or list(ck["parts"]) != list(part_space(vocab)):
        raise ValueError(f"checkpoint {p} was trained for categories {ck['categories']} / parts "
                         f"{ck['parts']}, the vocabulary has {list(vocab.category_names)} / "
                         f"{list(part_space(vocab))}: retrain it")
    n = dict(ck["net"])
    n["widths"] = tuple(n["widths"])
    model = GroundingNet(NetConfig(**n)).to(device)
    model.load_state_dict(ck["state_dict"])
    model.eval()
    return model, ck
