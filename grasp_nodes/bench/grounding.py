"""Benchmark: object/part grounding on held-out procedural instances in cluttered scenes.

Scene seeds start at 50_000_000 (training used seeds 0.. and 100_000..; object seeds are
drawn from the scene seed, and the benchmark checks they are disjoint from the training
cache's when it is present). Reports category accuracy of the clusters matched to objects,
per-part IoU given the named category (per point of the cluster and per valid-depth pixel
against the render's part image), target-selection accuracy (category alone in normal
scenes; colour and left/right among two instances of one category), and ground() time for a
640x480 frame. Goals: category >= 0.95, part mIoU >= 0.85, median ground < 300 ms.
"""
from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from ..cellconfig import load_cell_config
from ..objects import make_object
from ..scenes import compose_scene, render_frame
from ..scenes.scene import Scene, _yaw_pose, polygon_gap
from ..vocabulary import load_vocabulary

SEED0 = 50_000_000


def _duplicate_scene(seed: int, cell, cat: str):
    """Two instances of `cat` in different colours (+ one distractor), footprints apart."""
    rng = np.random.default_rng(seed)
    from ..scenes.colours import scene_colours
    cols = list(rng.choice(scene_colours(), 3, replace=False))
    others = [c for c in load_vocabulary().category_names if c != cat]
    cats = [cat, cat, str(rng.choice(others))]
    ws, tb = cell.workspace, cell.table
    objs, poses, polys, out_cols = [], [], [], []
    for c, col in zip(cats, cols):
        o = make_object(c, int(rng.integers(0, 2**31 - 1)))
        fp = o.footprint()
        for _ in range(300):
            T = _yaw_pose(rng.uniform(*ws.x_range_m), rng.uniform(*ws.y_range_m), tb.height_m,
                          rng.uniform(-np.pi, np.pi))
            poly = fp @ T[:2, :2].T + T[:2, 3]
            if (poly[:, 0].min() < tb.x_range_m[0] or poly[:, 0].max() > tb.x_range_m[1]
                    or poly[:, 1].min() < tb.y_range_m[0] or poly[:, 1].max() > tb.y_range_m[1]):
                continue
            if all(polygon_gap(poly, q) > 0.02 for q in polys):
                objs.append(o)
                poses.append(T)
                polys.append(poly)
                out_cols.append(str(col))
                break
    return Scene(objs, poses, float(tb.height_m), seed, out_cols, tuple(tb.x_range_m), tuple(tb.y_range_m))


def _match(seg, inst_img, n_obj):
    """GT instance index -> cluster index (majority vote of the cluster's pixels)."""
    inst = inst_img.ravel()
    m = {}
    for k, c in enumerate(seg.clusters):
        ids, cnt = np.unique(inst[c.pixels], return_counts=True)
        j = int(np.argmax(cnt))
        if ids[j] > 0 and (ids[j] - 1 not in m or len(c.pixels) > len(seg.clusters[m[ids[j] - 1]].pixels)):
            m[int(ids[j]) - 1] = k
    return m


CONFIDENCE_BINS = (0.0, 0.6, 0.8, 0.9, 1.0001)


def confidence_calibration(pairs) -> dict:
    """How well the regions' confidence (:func:`grasp_nodes.grounding.ground.region_confidence`)
    tells a good region from a bad one: per confidence bin, the regions' share and mean part
    IoU; the rank correlation of the two; the median confidence of the regions below and above
    IoU 0.5."""
    from scipy.stats import spearmanr
    a = np.asarray([(c, i) for c, i in pairs if np.isfinite(c)], float).reshape(-1, 2)
    if len(a) < 3:
        return {"part_confidence_regions": len(a)}
    out = {"part_confidence_regions": len(a),
           "part_confidence_spearman_iou": round(float(spearmanr(a[:, 0], a[:, 1])[0]), 3)}
    for lo, hi in zip(CONFIDENCE_BINS[:-1], CONFIDENCE_BINS[1:]):
        m = (a[:, 0] >= lo) & (a[:, 0] < hi)
        key = f"part_iou_confidence_{lo:.1f}_{min(hi, 1.0):.1f}"
        out[key + "_share"] = round(float(m.mean()), 3)
        out[key + "_mean_iou"] = round(float(a[m, 1].mean()), 3) if m.any() else None
    bad = a[:, 1] < 0.5
    out["part_confidence_median_iou_below_0.5"] = round(float(np.median(a[bad, 0])), 3) if bad.any() else None
    out["part_confidence_median_iou_above_0.5"] = round(float(np.median(a[~bad, 0])), 3) if (~bad).any() else None
    return out


def run(quick: bool = False, checkpoint=None) -> dict:
    import torch
    torch.set_num_threads(1)
    from ..grounding import Grounder, RegionRequest
    from ..grounding.ground import region_confidence
    from ..grounding.model import part_space
    from ..grounding.segment import segment_frame
    cell = load_cell_config()
    vocab = load_vocabulary()
    names = list(vocab.category_names)
    space = part_space(vocab)
    bg = len(space) - 1
    g = Grounder(checkpoint=checkpoint, table_height_hint=cell.table.height_m)
    g.matcher.parser.warm_up()
    n_scenes, n_dup = (6, 4) if quick else (50, 24)
    cat_ok = cat_n = 0
    recall_hit = recall_n = 0
    inter_pt, union_pt, inter_px, union_px = {}, {}, {}, {}
    sel_ok = sel_n = 0
    times = []
    seeds_used = []
    conf = np.zeros((len(names), len(names)), int)
    calib: list[tuple[float, float]] = []      # (region confidence, part IoU) per instance and part
    for i in range(n_scenes):
        sc = compose_scene(SEED0 + i, n_objects=(2, 5), cell=cell)
        seeds_used += [o.seed for o in sc.objects]
        f = render_frame(sc, cell.camera, rng=np.random.default_rng(SEED0 + i))
        seg = segment_frame(f.depth, f.color, cell.camera, f.T_base_camera,
                            table_height_hint=cell.table.height_m)
        m = _match(seg, f.instance, len(sc.objects))
        valid = f.depth.ravel() > 0
        clouds = [(c.points, c.colors, seg.table_height) for c in seg.clusters]
        probs = g.predictor.classify(clouds)
        for j, o in enumerate(sc.objects):
            gt_px = np.flatnonzero((f.instance.ravel() == j + 1) & valid)
            if len(gt_px) < 300:
                continue
            recall_n += 1
            if j not in m:
                continue
            c = seg.clusters[m[j]]
            iou = len(np.intersect1d(c.pixels, gt_px)) / len(np.union1d(c.pixels, gt_px))
            recall_hit += iou > 0.5
            ci = names.index(o.category)
            pc = int(np.argmax(probs[m[j]]))
            conf[ci, pc] += 1
            cat_ok += pc == ci
            cat_n += 1
            pred = g.predictor.predict(c.points, c.colors, seg.table_height, o.category)
            lut = np.array([space.index(p) for p in o.part_names])
            gpart = f.part.ravel()
            gl = np.where(f.instance.ravel()[c.pixels] == j + 1, lut[np.clip(gpart[c.pixels], 0, len(lut) - 1)], bg)
            for p in o.part_names:
                key = f"{o.category}/{p}"
                pi = space.index(p)
                a, b = pred.labels == pi, gl == pi
                inter_pt[key] = inter_pt.get(key, 0) + int((a & b).sum())
                union_pt[key] = union_pt.get(key, 0) + int((a | b).sum())
                pm = np.zeros(f.depth.size, bool)
                pm[c.pixels[a]] = True
                gm = (f.instance.ravel() == j + 1) & valid & (gpart == o.part_label(p))
                inter_px[key] = inter_px.get(key, 0) + int((pm & gm).sum())
                union_px[key] = union_px.get(key, 0) + int((pm | gm).sum())
                if min(a.sum(), b.sum()) >= g.min_region_points:   # as large as a region the grounder returns
                    # the region as the grounder returns it (the points labelled as the part)
                    # and how sure the network is of it, against its IoU on this instance
                    calib.append((region_confidence(pred.part_probs, np.flatnonzero(a), pi),
                                  float((a & b).sum() / (a | b).sum())))
        # selection + timing: the target by category, with its default part
        tgt = sc.objects[0]
        dp = vocab.categories[tgt.category].default_part or ""
        t0 = time.perf_counter()
        r = g.ground(f.color, f.depth, cell.camera, f.T_base_camera, tgt.category,
                     regions=[RegionRequest(dp)])
        times.append(1e3 * (time.perf_counter() - t0))
        sel_n += 1
        if r.ok:
            ov = (f.instance == 1) & r.object_mask
            sel_ok += ov.sum() > 0.5 * r.object_mask.sum()
    dup_ok = dup_n = 0
    cats_dup = ["mug", "bowl", "bottle", "knife", "hammer", "screwdriver", "spatula", "kettle"]
    for i in range(n_dup):
        cat = cats_dup[i % len(cats_dup)]
        sc = _duplicate_scene(SEED0 + 10_000 + i, cell, cat)
        if len(sc.objects) < 2:
            continue
        f = render_frame(sc, cell.camera, rng=np.random.default_rng(i))
        want = i % 2
        y = [T[1, 3] for T in sc.poses[:2]]
        for colour, position in ((sc.colours[want], ""), ("", "left" if y[want] > y[1 - want] else "right")):
            r = g.ground(f.color, f.depth, cell.camera, f.T_base_camera, cat, colour, position)
            dup_n += 1
            if r.ok:
                ov = (f.instance == want + 1) & r.object_mask
                dup_ok += ov.sum() > 0.5 * r.object_mask.sum()
    iou_pt = {k: inter_pt[k] / union_pt[k] for k in sorted(inter_pt) if union_pt[k]}
    iou_px = {k: inter_px[k] / union_px[k] for k in sorted(inter_px) if union_px[k]}
    overlap = None
    cache = Path(__file__).resolve().parents[2] / "cache"
    train_seeds = set()
    for p in sorted(cache.glob("grounding_views*.npz")):
        train_seeds |= set(np.load(p)["object_seed"].tolist())
    if train_seeds:
        overlap = len(train_seeds & set(seeds_used))
    worst = sorted(iou_pt.items(), key=lambda kv: kv[1])[:4]
    confusions = [f"{names[a]}->{names[b]}: {conf[a, b]}" for a, b in zip(*np.nonzero(conf))
                  if a != b]
    return {
        "scenes": n_scenes, "duplicate_scenes": n_dup,
        "objects_evaluated": cat_n,
        "cluster_recall_iou50": round(recall_hit / max(recall_n, 1), 4),
        "category_accuracy": round(cat_ok / max(cat_n, 1), 4),
        "part_miou_point": round(float(np.mean(list(iou_pt.values()))), 4) if iou_pt else 0.0,
        "part_miou_pixel": round(float(np.mean(list(iou_px.values()))), 4) if iou_px else 0.0,
        "part_iou_point": {k: round(v, 3) for k, v in iou_pt.items()},
        "worst_parts_point": {k: round(v, 3) for k, v in worst},
        "category_confusions": confusions,
        "selection_accuracy_category": round(sel_ok / max(sel_n, 1), 4),
        "selection_accuracy_colour_position": round(dup_ok / max(dup_n, 1), 4),
        **confidence_calibration(calib),
        "ground_median_ms": round(float(np.median(times)), 1),
        "ground_p90_ms": round(float(np.percentile(times, 90)), 1),
        "object_seed_overlap_with_training": overlap,
        "load_average_1min": round(os.getloadavg()[0], 2),
        "goal_category_accuracy": 0.95, "goal_part_miou": 0.85, "goal_median_ms": 300.0,
    }
