"""GraspGen-style discriminator: a light scorer on [object embedding, pose] and its training.

Input per grasp: the energy model's global object embedding, the tri-plane features sampled
at the 8 gripper query points moved by the pose, and those points' positions (normalised
object frame) -> MLP 2x128 -> logit of P(success). Two are trained:

* ``on_generator``: on the generator's own samples (part-guided and unconstrained, on partial
  views of training objects), labelled by the physics judge (CFR by FCL, then the MuJoCo
  lift-and-shake trial);
* ``offline``: on antipodal samples of the same objects, labelled by the same judge.

Both are evaluated (average precision) on generator samples on HELD-OUT instances. The
command also calibrates the energy thresholds (90th percentile of the energies of analytic
positives on full and part clouds) and writes everything into the generator checkpoint::

    python -m grasp_nodes.diffusion.discriminator --ckpt weights/diffusion/generator.pt
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from .data import HELDOUT_SEEDS, TRAIN_SEEDS, load_record, load_records
from .model import load_generator, save_checkpoint
from .sampler import generate
from .scorer import Discriminator, discriminator_features
from .train import batch, dsm_loss

__all__ = ["Discriminator", "discriminator_features", "average_precision", "main"]


def average_precision(scores, labels) -> float:
    labels = np.asarray(labels, bool)
    if labels.sum() == 0:
        return float("nan")
    o = np.argsort(-np.asarray(scores))
    tp = np.cumsum(labels[o])
    prec = tp / np.arange(1, len(o) + 1)
    return float((prec * labels[o]).sum() / labels.sum())


# ---------------------------------------------------------------- data collection
def view_clouds(rec, view: int, part_label: int | None):
    """(object cloud, part cloud or None) of one cached view, object frame."""
    vis = rec.views[view]
    obj = rec.points[vis]
    part = None
    if part_label is not None:
        part = rec.points[vis & (rec.point_part == part_label)]
        if len(part) < 50:
            part = None
    return obj, part


def judge(obj, mesh, gripper, poses_obj) -> tuple[np.ndarray, np.ndarray]:
    """(cfr (N,), success (N,)) physics-judge labels of object-frame poses."""
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..physics.mujoco_trial import build_trial_model
    if len(poses_obj) == 0:
        return np.zeros(0, bool), np.zeros(0, bool)
    col, _ = check_collision_batch(gripper, poses_obj, gripper.max_width, object_bvh(mesh),
                                   table_z=0.0, with_distance=False)
    ok = np.zeros(len(poses_obj), bool)
    tm = build_trial_model(obj, gripper)
    for i in np.flatnonzero(~col):
        ok[i] = tm.run(poses_obj[i], 1000 + int(i)).success
    return ~col, ok


def collect(model, categories, seeds, n_gen, n_anti, rng_seed=0, log=print):
    """Generator (and antipodal) samples with physics labels: list of dicts per object."""
    from ..dataset.generate import _default_part_label
    from ..grasping.antipodal import sample_antipodal
    from ..grasping.mesh import mesh_from_object
    from ..gripper import load_gripper
    from ..objects import make_object
    g = load_gripper(model.cfg.gripper)
    out = []
    for s in seeds:
        for c in categories:
            t0 = time.perf_counter()
            rec = load_record(c, s)
            obj = make_object(c, s)
            mesh = mesh_from_object(obj)
            pl = _default_part_label(obj)
            cloud, part = view_clouds(rec, int(s) % len(rec.views), pl)
            if len(cloud) < 50:
                continue
            half = n_gen // 2
            cg = generate(model, cloud, part, half, seed=s, mode="part_guided" if part is not None else None,
                          keep_all=True)
            cu = generate(model, cloud, None, n_gen - half, seed=s + 1, keep_all=True)
            P = np.concatenate([cg.poses, cu.poses])
            cfr, ok = judge(obj, mesh, g, P)
            item = dict(category=c, seed=s, cloud=cloud, poses=P, cfr=cfr, success=ok)
            if n_anti:
                a = sample_antipodal(mesh, g, n_anti, seed=s + 5, table_z=0.0)
                acfr, aok = judge(obj, mesh, g, a.poses)
                item.update(anti_poses=a.poses, anti_success=aok)
            out.append(item)
            log(f"{c}_{s}: gen success {ok.mean():.2f} cfr {cfr.mean():.2f}"
                + (f", antipodal success {item['anti_success'].mean():.2f}" if n_anti else "")
                + f" ({time.perf_counter() - t0:.1f} s)")
    return out


def _features(model, items, key_poses):
    X, idx = [], []
    for i, it in enumerate(items):
        P = it.get(key_poses)
        if P is None or len(P) == 0:
            continue
        with torch.no_grad():
            feats = model.encode(torch.as_tensor(it["cloud"], dtype=torch.float32))
            X.append(discriminator_features(model, feats, torch.as_tensor(P, dtype=torch.float32)))
        idx.append(i)
    return torch.cat(X) if X else torch.zeros(0), idx


def train_disc(X, y, steps=None, seed=0):
    """Weighted BCE, Adam, batches of 256; ``steps`` default: 600 or 40 epochs if more."""
    torch.manual_seed(seed)
    steps = steps or max(600, int(40 * len(X) / 256))
    d = Discriminator(X.shape[1])
    opt = torch.optim.Adam(d.parameters(), lr=2e-3, weight_decay=1e-4)
    y = torch.as_tensor(y, dtype=torch.float32)
    pw = torch.tensor(float((1 - y).sum() / y.sum().clamp_min(1))).clamp(1, 20)
    for _ in range(steps):
        b = torch.randint(0, len(X), (min(256, len(X)),))
        loss = F.binary_cross_entropy_with_logits(d(X[b]), y[b], pos_weight=pw)
        opt.zero_grad()
        loss.backward()
        opt.step()
    return d.eval()


CALIBRATION_SEEDS = 3      # training seeds per category whose analytic positives set the thresholds


def calibrate_thresholds(model, records, q=0.9):
    """90th percentile energies of analytic positives on full and on part clouds."""
    eg, ep = [], []
    with torch.no_grad():
        for r in records:
            if len(r.poses) == 0:
                continue
            cloud, _ = view_clouds(r, 0, None)
            f = model.encode(torch.as_tensor(cloud))
            eg.append(model.energy(f, r.poses[:64], 0).numpy())
            same = (r.pose_parts[:, 0] == r.pose_parts[:, 1])
            for p in np.unique(r.pose_parts[same, 0]):
                sel = np.flatnonzero((r.pose_parts == p).all(1))[:32]
                pc = r.points[r.views[0] & (r.point_part == p)]
                if len(pc) < 50 or len(np.unique(r.point_part)) < 2:
                    continue
                fp = model.encode(torch.as_tensor(pc), torch.as_tensor(cloud.mean(0)))
                ep.append(model.energy(fp, r.poses[sel], 0).numpy())
    g = float(np.quantile(np.concatenate(eg), q)) if eg else float("inf")
    p = float(np.quantile(np.concatenate(ep), q)) if ep else float("inf")
    return g, p


def heldout_dsm(model, records, batches: int = 6) -> float:
    """Mean DSM loss on held-out instances (fixed seeds); 6.0 is what a zero score scores."""
    if not records:
        return float("nan")
    rng, gen = np.random.default_rng(123), torch.Generator().manual_seed(123)
    out = []
    for _ in range(batches):
        c, ce, H = batch(records, rng, 8, 64)
        model.requires_grad_(True)
        out.append(dsm_loss(model, c, ce, H, gen)[1])
    model.requires_grad_(False)
    return float(np.mean(out))


def main(argv=None) -> int:
    from ..objects import CATEGORIES
    ap = argparse.ArgumentParser(description="train the on-generator and offline discriminators")
    ap.add_argument("--ckpt", default="weights/diffusion/generator.pt")
    ap.add_argument("--train-seeds", type=int, nargs="*", default=[0])
    ap.add_argument("--heldout-seeds", type=int, nargs="*", default=[HELDOUT_SEEDS[0]])
    ap.add_argument("--n-gen", type=int, default=48)
    ap.add_argument("--n-anti", type=int, default=48)
    ap.add_argument("--categories", nargs="*", default=None)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)
    t0 = time.perf_counter()
    model = load_generator(args.ckpt)
    # the same instances whatever the cache holds: seeds 0-2 of every category (built if missing);
    # "the first 40 cached records" (until session 7) were categories-first, so a full cache
    # calibrated on 4 categories and a sparse one on all 14
    gthr, pthr = calibrate_thresholds(model, load_records(seeds=TRAIN_SEEDS[:CALIBRATION_SEEDS], build=True))
    val_dsm = heldout_dsm(model, [r for r in load_records(seeds=HELDOUT_SEEDS) if len(r.poses) >= 4])
    print(f"held-out DSM loss {val_dsm:.3f} (6.0 = a zero score)", flush=True)
    print(f"thresholds: global {gthr:.3f} part {pthr:.3f}", flush=True)
    cats = list(args.categories or CATEGORIES)
    tr = collect(model, cats, args.train_seeds, args.n_gen, args.n_anti)
    te = collect(model, cats, args.heldout_seeds, args.n_gen // 2, 0)
    Xg, ig = _features(model, tr, "poses")
    yg = np.concatenate([tr[i]["success"] for i in ig])
    Xa, ia = _features(model, tr, "anti_poses")
    ya = np.concatenate([tr[i]["anti_success"] for i in ia])
    Xt, it = _features(model, te, "poses")
    yt = np.concatenate([te[i]["success"] for i in it])
    d_on = train_disc(Xg, yg)
    d_off = train_disc(Xa, ya)
    cat_t = np.concatenate([[te[i]["category"]] * len(te[i]["success"]) for i in it]) if it else np.zeros(0, str)
    with torch.no_grad():
        scores = {k: torch.sigmoid(d(Xt)).numpy() for k, d in
                  (("on_generator", d_on), ("offline", d_off),
                   *((f"{k}_before", d) for k, d in getattr(model, "discriminators", {}).items()))}
    ap_on, ap_off = (average_precision(scores[k], yt) for k in ("on_generator", "offline"))
    # the checkpoint's previous discriminators on the same held-out samples and labels: the
    # "before" of a retrain (e.g. after the judge changed)
    before = {f"ap_{k}": average_precision(v, yt) for k, v in scores.items() if k.endswith("_before")}
    per_category = {c: dict(samples=int((cat_t == c).sum()), success_rate=float(yt[cat_t == c].mean()),
                            **{f"ap_{k}": average_precision(v[cat_t == c], yt[cat_t == c])
                               for k, v in scores.items()})
                    for c in sorted(set(cat_t.tolist()))}
    metrics = dict(
        command="python -m grasp_nodes.diffusion.discriminator " + " ".join(argv if argv is not None else sys.argv[1:]),
        global_threshold=gthr, part_threshold=pthr, heldout_dsm=val_dsm,
        train=dict(generator_samples=int(len(yg)), generator_success=float(yg.mean()) if len(yg) else None,
                   antipodal_samples=int(len(ya)), antipodal_success=float(ya.mean()) if len(ya) else None),
        heldout=dict(samples=int(len(yt)), success_rate=float(yt.mean()) if len(yt) else None,
                     ap_on_generator=ap_on, ap_offline=ap_off, ap_chance=float(yt.mean()) if len(yt) else None,
                     **before),
        heldout_per_category=per_category,
        wall_s=round(time.perf_counter() - t0, 1))
    state = torch.load(args.ckpt, weights_only=True)
    extra = dict(state.get("extra", {}), global_threshold=gthr, part_threshold=pthr,
                 discriminator=metrics["heldout"])
    save_checkpoint(model, args.ckpt, extra, discriminators=dict(on_generator=d_on, offline=d_off))
    out = Path(args.ckpt).parent / "discriminator_metrics.json"
    clean = lambda v: None if isinstance(v, float) and not np.isfinite(v) else v
    metrics["heldout"] = {k: clean(v) for k, v in metrics["heldout"].items()}
    metrics["heldout_per_category"] = {c: {k: clean(v) for k, v in d.items()} for c, d in per_category.items()}
    out.write_text(json.dumps(metrics, indent=1))
    print(json.dumps(metrics["heldout"]), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
