"""Train the grounding network on the cached rendered views.

    python scripts/train_grounding.py --scenes 2000 --time-budget-min 35 --out weights/grounding

Generates the view cache once (cache/grounding_views*.npz, git-ignored), then trains epochs
over it on CPU (one thread by default) with a time budget; writes model.pt (the best
validation epoch), last.pt (resume state) and metrics.json (val category accuracy, per-part
IoU, the exact command). ``--resume`` continues from last.pt.
"""
from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from ..paths import config_dir
from ..vocabulary import load_vocabulary
from .data import ViewCache, generate_cache
from .model import GroundingNet, NetConfig, part_mask_table, part_space, point_features, save_checkpoint

ROOT = config_dir().parent


def augment(pts, cols, labels, zt, rng, n_points):
    """One training view: random subset of n_points (with replacement when short), yaw about
    the centroid, small tilt, 1 mm jitter, occlusion cut, brightness jitter."""
    m = len(pts)
    if rng.random() < 0.25 and m > 64:        # occlusion by a distractor: cut one side
        d = rng.normal(size=2)
        d /= np.linalg.norm(d) + 1e-9
        s = (pts[:, :2] - pts[:, :2].mean(0)) @ d
        thr = np.quantile(s, rng.uniform(0.7, 0.95))
        keep = s < thr
        if keep.sum() > 48:
            pts, cols, labels = pts[keep], cols[keep], labels[keep]
            m = len(pts)
    idx = rng.choice(m, n_points, replace=m < n_points)
    p = pts[idx].astype(np.float64)
    c = cols[idx].astype(np.float32) / 255.0
    y = labels[idx]
    cen = p.mean(0)
    a = rng.uniform(-np.pi, np.pi)
    tx, ty = rng.normal(0, np.radians(1.5), 2)
    Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, np.cos(tx), -np.sin(tx)], [0, np.sin(tx), np.cos(tx)]])
    Ry = np.array([[np.cos(ty), 0, np.sin(ty)], [0, 1, 0], [-np.sin(ty), 0, np.cos(ty)]])
    p = (p - cen) @ (Rz @ Rx @ Ry).T + cen + rng.normal(0, 0.001, p.shape)
    c = np.clip(c * rng.uniform(0.85, 1.15) + rng.normal(0, 0.01, c.shape), 0, 1)
    f, g = point_features(p, c, zt + rng.normal(0, 0.002))
    return f, g, y


def batch(cache: ViewCache, ids, rng, n_points, train=True):
    F_, G, Y, C = [], [], [], []
    for i in ids:
        pts, cols, labels, cat, zt = cache.get(int(i))
        if train:
            f, g, y = augment(pts, cols, labels, zt, rng, n_points)
        else:
            r = np.random.default_rng(int(i))
            idx = r.choice(len(pts), n_points, replace=len(pts) < n_points)
            f, g = point_features(pts[idx], cols[idx], zt)
            y = labels[idx]
        F_.append(f)
        G.append(g)
        Y.append(y)
        C.append(cat)
    return (torch.from_numpy(np.stack(F_)), torch.from_numpy(np.stack(G)),
            torch.from_numpy(np.stack(Y).astype(np.int64)), torch.tensor(C))


def masked_part_logits(part_logits, cats, mask_table):
    m = mask_table[cats]                                # (B,P)
    return part_logits.masked_fill(~m[:, None, :], -1e4)


@torch.inference_mode()
def evaluate(model, cache, ids, n_points, mask_table, vocab, bs=32) -> dict:
    model.eval()
    space = part_space(vocab)
    cats = list(vocab.category_names)
    correct = 0
    inter = {}
    union = {}
    for k in range(0, len(ids), bs):
        f, g, y, c = batch(cache, ids[k:k + bs], None, n_points, train=False)
        loc, ge, cl = model.encode(f, g)
        correct += int((cl.argmax(-1) == c).sum())
        # part IoU given the true category (the parser names it)
        pl = model.segment(loc, ge, F.one_hot(c, len(cats)).float())
        pp = masked_part_logits(pl, c, mask_table).argmax(-1)
        for b in range(len(c)):
            cat = cats[int(c[b])]
            for p in vocab.categories[cat].parts:
                j = space.index(p)
                key = f"{cat}/{p}"
                inter[key] = inter.get(key, 0) + int(((pp[b] == j) & (y[b] == j)).sum())
                union[key] = union.get(key, 0) + int(((pp[b] == j) | (y[b] == j)).sum())
    iou = {k: inter[k] / union[k] for k in sorted(inter) if union[k] > 0}
    return {"val_samples": len(ids), "category_accuracy": correct / max(len(ids), 1),
            "part_iou": {k: round(v, 4) for k, v in iou.items()},
            "part_miou": float(np.mean(list(iou.values()))) if iou else 0.0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", default="cache/grounding_views.npz", help="view cache (.npz); built if missing")
    ap.add_argument("--extra-cache", nargs="*", default=[], help="more caches to train on (built elsewhere)")
    ap.add_argument("--scenes", type=int, default=2000, help="scenes rendered when the cache is built")
    ap.add_argument("--seed0", type=int, default=0, help="first scene seed of the cache")
    ap.add_argument("--data-budget-min", type=float, default=None,
                    help="stop rendering scenes after this many minutes (the cache keeps what is done)")
    ap.add_argument("--out", default="weights/grounding")
    ap.add_argument("--points", type=int, default=512)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--time-budget-min", type=float, default=35.0)
    ap.add_argument("--max-epochs", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--init", default="", help="start from these weights (a model.pt), fresh optimiser")
    ap.add_argument("--class-weight-power", type=float, default=0.5,
                    help="part loss weights = label frequency^-power (0 = unweighted)")
    ap.add_argument("--data-only", action="store_true", help="build the cache and stop")
    ap.add_argument("--variety", action="store_true",
                    help="build the cache from the broadened shape families (objects/variety.py)")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    rng = np.random.default_rng(a.seed)
    vocab = load_vocabulary()
    cache_path = Path(a.cache)
    if not cache_path.is_absolute():
        cache_path = ROOT / cache_path
    if not cache_path.is_file():
        print(f"building view cache {cache_path} ({a.scenes} scenes)", flush=True)
        info = generate_cache(cache_path, a.scenes, a.seed0, log=lambda s: print(s, flush=True),
                              time_budget_s=None if a.data_budget_min is None else 60 * a.data_budget_min,
                              variety=a.variety)
        info["command"] = _command(argv)
        cache_path.with_suffix(".json").write_text(json.dumps(info, indent=1))
        print(info, flush=True)
    if a.data_only:
        return 0
    caches = [ViewCache(cache_path)] + [ViewCache(ROOT / p if not Path(p).is_absolute() else p)
                                        for p in a.extra_cache]
    cache = _concat(caches)
    tr, va = cache.split()
    print(f"{len(cache)} samples: {len(tr)} train, {len(va)} val (held-out object seeds)", flush=True)
    out = Path(a.out)
    if not out.is_absolute():
        out = ROOT / out
    out.mkdir(parents=True, exist_ok=True)
    model = GroundingNet(NetConfig(n_categories=len(vocab.categories), n_parts=len(part_space(vocab))))
    opt = torch.optim.AdamW(model.parameters(), lr=a.lr, weight_decay=1e-4)
    mask_table = torch.from_numpy(part_mask_table(vocab))
    if a.init:
        model.load_state_dict(torch.load(a.init, map_location="cpu", weights_only=False)["state_dict"])
        print(f"initialised from {a.init}", flush=True)
    freq = np.bincount(np.concatenate([cache.get(int(i))[2] for i in tr[:2000]]).astype(np.int64),
                       minlength=len(part_space(vocab))).astype(np.float64) + 1.0
    w = (freq / freq.sum()) ** -a.class_weight_power
    w = w / (w * freq / freq.sum()).sum()            # mean weight per point = 1
    part_w = torch.tensor(w, dtype=torch.float32)
    print("part loss weights: " + ", ".join(f"{n} {x:.2f}" for n, x in zip(part_space(vocab), w)), flush=True)
    budget = a.time_budget_min * 60.0
    epoch, spent, best, history = 0, 0.0, -1.0, []
    if a.resume and (out / "last.pt").is_file():
        st = torch.load(out / "last.pt", weights_only=False)
        model.load_state_dict(st["state_dict"])
        opt.load_state_dict(st["opt"])
        epoch, spent, best, history = st["epoch"], st["spent"], st["best"], st["history"]
        print(f"resumed at epoch {epoch}, {spent:.0f} s spent", flush=True)
    t_start = time.monotonic() - spent
    steps_per_epoch = max(1, len(tr) // a.batch)
    done = False
    while epoch < a.max_epochs and not done:
        model.train()
        perm = rng.permutation(tr)
        tl, tc, n = 0.0, 0, 0
        for s in range(steps_per_epoch):
            el = time.monotonic() - t_start
            if el > budget:
                done = True
                break
            lr = a.lr * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * min(el / budget, 1.0))))
            for gparam in opt.param_groups:
                gparam["lr"] = lr
            f, g, y, c = batch(cache, perm[s * a.batch:(s + 1) * a.batch], rng, a.points)
            oh = F.one_hot(c, len(vocab.categories)).float()
            use_gt = (torch.rand(len(c)) < 0.7).float()[:, None]
            loc, ge, cl = model.encode(f, g)
            ctx = use_gt * oh + (1 - use_gt) * F.softmax(cl.detach(), -1)
            pl = model.segment(loc, ge, ctx)
            loss_c = F.cross_entropy(cl, c, label_smoothing=0.05)
            loss_p = F.cross_entropy(masked_part_logits(pl, c, mask_table).reshape(-1, pl.shape[-1]),
                                     y.reshape(-1), weight=part_w)
            loss = loss_c + loss_p
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            tl += float(loss)
            tc += int((cl.argmax(-1) == c).sum())
            n += len(c)
            if s % 20 == 0:
                print(f"epoch {epoch} step {s}/{steps_per_epoch} loss {float(loss):.3f} "
                      f"(cat {float(loss_c):.3f} part {float(loss_p):.3f}) lr {lr:.2e} "
                      f"{time.monotonic() - t_start:.0f}/{budget:.0f} s", flush=True)
        if n == 0:
            break
        m = evaluate(model, cache, va, a.points, mask_table, vocab)
        epoch += 1
        spent = time.monotonic() - t_start
        rec = {"epoch": epoch, "train_loss": tl / max(1, n // a.batch), "train_cat_acc": tc / n,
               "val_cat_acc": m["category_accuracy"], "val_part_miou": m["part_miou"], "time_s": round(spent)}
        history.append(rec)
        print(f"== {rec}", flush=True)
        score = m["category_accuracy"] + m["part_miou"]
        if score > best:
            best = score
            save_checkpoint(out / "model.pt", model, vocab, {"epoch": epoch, "val": m})
            metrics = {
                "command": _command(argv),
                "cache_commands": _cache_commands([cache_path] + list(a.extra_cache)),
                "epoch": epoch, "train_time_s": round(spent), "threads": a.threads,
                "train_samples": len(tr), "points": a.points, **m, "history": history,
            }
            (out / "metrics.json").write_text(json.dumps(metrics, indent=1))
        torch.save({"state_dict": model.state_dict(), "opt": opt.state_dict(), "epoch": epoch,
                    "spent": spent, "best": best, "history": history}, out / "last.pt")
    print(f"done: best val score {best:.4f}; weights in {out}", flush=True)
    return 0


def _command(argv) -> str:
    args = argv if argv is not None else sys.argv[1:]
    return " ".join(["python", "scripts/train_grounding.py"] + [shlex.quote(x) for x in args])


def _cache_commands(paths) -> list:
    """The commands that built the caches (their .json sidecars), so metrics.json reproduces."""
    out = []
    for p in paths:
        p = Path(p) if Path(p).is_absolute() else ROOT / p
        side = p.with_suffix(".json")
        if side.is_file():
            out.append(json.loads(side.read_text()))
    return out


class _Concat:
    def __init__(self, caches):
        self.caches = caches
        self.index = [(ci, i) for ci, c in enumerate(caches) for i in range(len(c))]
        self.object_seed = np.concatenate([c.object_seed for c in caches])

    def __len__(self):
        return len(self.index)

    def get(self, i):
        ci, j = self.index[i]
        return self.caches[ci].get(j)

    def split(self, val_mod: int = 8):
        from .data import is_val_seed
        v = np.array([is_val_seed(s, val_mod) for s in self.object_seed])
        return np.flatnonzero(~v), np.flatnonzero(v)


def _concat(caches):
    return caches[0] if len(caches) == 1 else _Concat(caches)


if __name__ == "__main__":
    raise SystemExit(main())
