"""Inference wrapper around the grounding network: category + per-point part labels of a
cluster of any size (random subsets of ``n_points`` go through the net, labels spread to
every point by nearest-neighbour vote). Core module (torch, no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from scipy.spatial import cKDTree

from ..paths import project_root
from ..vocabulary import Vocabulary, load_vocabulary
from .model import load_checkpoint, part_mask_table, part_space, point_features

DEFAULT_CHECKPOINT = "weights/grounding/model.pt"


@dataclass(eq=False)
class Prediction:
    """category_probs (C,) over vocab.category_names; labels (M,) int global part label per
    input point (background = len(part_space)-1); category = the one the parts were labelled for;
    part_probs (M, P) each point's probability of every global part label (the 3-NN vote of the
    passes' softmax, rows sum to 1; labels = its argmax)."""
    category_probs: np.ndarray
    labels: np.ndarray
    category: str
    part_probs: np.ndarray | None = None


class PartPredictor:
    """Loads the checkpoint once; thread-compatible (one call at a time per instance)."""

    def __init__(self, checkpoint: str | Path | None = None, vocab: Vocabulary | None = None,
                 device: str = "cpu", n_points: int | None = None, seed: int = 0):
        self.vocab = vocab or load_vocabulary()
        p = Path(checkpoint or DEFAULT_CHECKPOINT)
        if not p.is_absolute():
            p = project_root() / p
        self.path = p
        self.device = torch.device(device)
        self.model, ck = load_checkpoint(p, self.vocab, device)
        self.n_points = int(n_points or ck.get("points", 512))
        self.space = part_space(self.vocab)
        self.background = len(self.space) - 1
        self.cats = list(self.vocab.category_names)
        self.mask_table = torch.from_numpy(part_mask_table(self.vocab)).to(self.device)
        self.seed = seed

    def _inputs(self, clouds, n_passes):
        F_, G, owner, picks = [], [], [], []
        for k, (pts, cols, zt) in enumerate(clouds):
            rng = np.random.default_rng(self.seed + k)
            m = len(pts)
            want = self.n_points * n_passes
            idx = rng.permutation(m) if m >= want else rng.choice(m, want, replace=True)
            idx = idx[:want]
            for j in range(n_passes):
                sel = idx[j * self.n_points:(j + 1) * self.n_points]
                f, g = point_features(pts[sel], cols[sel], zt)
                F_.append(f)
                G.append(g)
                owner.append(k)
                picks.append(sel)
        return (torch.from_numpy(np.stack(F_)).to(self.device),
                torch.from_numpy(np.stack(G)).to(self.device), np.array(owner), picks)

    @torch.inference_mode()
    def classify(self, clouds, n_passes: int = 1) -> np.ndarray:
        """clouds: list of (points (M,3) base, colors (M,3), table_height) -> (K,C) probs."""
        if not clouds:
            return np.zeros((0, len(self.cats)), np.float32)
        f, g, owner, _ = self._inputs(clouds, n_passes)
        _, _, cl = self.model.encode(f, g)
        pr = torch.softmax(cl, -1).cpu().numpy()
        out = np.zeros((len(clouds), len(self.cats)), np.float32)
        np.add.at(out, owner, pr)
        return out / n_passes

    @torch.inference_mode()
    def predict(self, points, colors, table_height: float, category: str | None = None,
                n_passes: int = 2) -> Prediction:
        """Part labels of every point of one cluster, conditioned on `category` (the parsed
        one) or, when None, on the network's own prediction."""
        pts = np.asarray(points, np.float32)
        cols = np.asarray(colors)
        f, g, _, picks = self._inputs([(pts, cols, table_height)], n_passes)
        loc, ge, cl = self.model.encode(f, g)
        probs = torch.softmax(cl, -1).mean(0)
        ci = self.cats.index(category) if category is not None else int(probs.argmax())
        oh = torch.zeros(len(picks), len(self.cats), device=self.device)
        oh[:, ci] = 1.0
        pl = self.model.segment(loc, ge, oh)
        pl = pl.masked_fill(~self.mask_table[ci][None, None, :], -1e4)
        pp = torch.softmax(pl, -1).cpu().numpy()                     # (passes, n, P)
        sel = np.concatenate(picks)
        sp = pp.reshape(-1, pp.shape[-1])
        uniq, inv = np.unique(sel, return_inverse=True)
        acc = np.zeros((len(uniq), sp.shape[1]), np.float32)
        np.add.at(acc, inv, sp)
        tree = cKDTree(pts[uniq])
        k = min(3, len(uniq))
        _, nn = tree.query(pts, k=k)
        nn = nn.reshape(len(pts), k)
        vote = acc[nn].sum(1)
        vote /= np.maximum(vote.sum(1, keepdims=True), 1e-12)
        labels = vote.argmax(-1)
        return Prediction(probs.cpu().numpy(), labels.astype(np.int64), self.cats[ci], vote.astype(np.float32))
