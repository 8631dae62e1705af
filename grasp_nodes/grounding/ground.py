"""The one grounding entry point: RGB-D frame + object/colour/position + regions ->
GroundingResult. Used by the part_grounding node, `grasp-nodes ground` and the benchmark.
Core module (no rclpy)."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..cellconfig import CameraConfig
from ..status import GraspNodesError, Status
from ..vocabulary import Vocabulary, load_vocabulary
from .model import part_space
from .regions import RegionRequest, complete_for_requests, region_indices, remove_outliers
from .segment import SegmentConfig, join_clusters, merge_floating_fragments, near_fragments, segment_frame
from .select import Instance, ObjectMatcher, select_target


OTHER_OBJECT_PROB = 0.9   # a cluster the network classifies this confidently is an object of its own
MAX_REGIONS = 8   # regions per request: two arms need at most two; more is a malformed request


@dataclass(eq=False)
class GroundingResult:
    """Payload valid only when status is SUCCESS.
    object_points (N,3) float32 base frame metres; region_points: one (M_i,3) per requested
    region, same order; object_mask (H,W) bool; region_masks one (H,W) bool per region.
    category: the recognised (or, when the network disagrees, the requested) category;
    confidence: the network's probability of it; region_confidence: one per region, the part
    network's mean probability, over the region's observed points, of the region's part (of
    "not background" for a region that names no part; points inferred by symmetry do not
    count: :func:`region_confidence`). timings_ms per stage."""
    status: Status
    message: str
    category: str = ""
    confidence: float = 0.0
    object_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    region_points: list = field(default_factory=list)
    object_mask: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), bool))
    region_masks: list = field(default_factory=list)
    object_labels: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    timings_ms: dict = field(default_factory=dict)
    instances: int = 0
    region_confidence: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == Status.SUCCESS


class Grounder:
    """Holds the network, the object-word matcher and the configuration.

    ground(color, depth, camera, T_base_camera, object, colour, position, regions)."""

    def __init__(self, predictor=None, matcher: ObjectMatcher | None = None,
                 vocab: Vocabulary | None = None, seg_cfg: SegmentConfig = SegmentConfig(),
                 table_height_hint: float | None = None, checkpoint=None, device: str = "cpu",
                 outlier_k: int = 8, outlier_std: float = 2.0, min_region_points: int = 15):
        self.vocab = vocab or load_vocabulary()
        if predictor is None:
            from .predict import PartPredictor
            predictor = PartPredictor(checkpoint, self.vocab, device)
        self.predictor = predictor
        self.matcher = matcher or ObjectMatcher(vocab=self.vocab)
        self.seg_cfg = seg_cfg.validate()
        self.table_height_hint = table_height_hint
        self.space = part_space(self.vocab)
        self.outlier_k, self.outlier_std = int(outlier_k), float(outlier_std)
        self.min_region_points = int(min_region_points)

    def ground(self, color, depth, camera: CameraConfig, T_base_camera=None, object: str = "",
               colour: str = "", position: str = "", regions=()) -> GroundingResult:
        """Never raises for bad input or a scene that does not contain the object: the status
        says what went wrong (INVALID_REQUEST, NO_DATA, UNKNOWN_OBJECT, AMBIGUOUS, NO_PART)."""
        try:
            return self._ground(color, depth, camera, T_base_camera, object, colour, position,
                                regions)
        except GraspNodesError as e:
            return GroundingResult(e.status, e.message)

    def _ground(self, color, depth, camera, T_base_camera, obj_word, colour, position, regions):
        if len(regions) > MAX_REGIONS:
            raise GraspNodesError(Status.INVALID_REQUEST, f"{len(regions)} regions requested; at most "
                                  f"{MAX_REGIONS} (one or two per arm)")
        tm = {}
        t0 = time.perf_counter()
        color = np.asarray(color)
        depth = np.asarray(depth, dtype=np.float32)
        if color.ndim != 3 or color.shape[2] != 3 or depth.ndim != 2:
            raise GraspNodesError(Status.INVALID_REQUEST, f"need colour (H,W,3) and depth (H,W), "
                                  f"got {color.shape} and {depth.shape}")
        if color.shape[:2] != depth.shape:
            raise GraspNodesError(Status.INVALID_REQUEST, f"colour {color.shape[1]}x{color.shape[0]} "
                                  f"and depth {depth.shape[1]}x{depth.shape[0]} sizes differ")
        H, W = depth.shape
        if (int(camera.width), int(camera.height)) != (W, H):
            raise GraspNodesError(Status.INVALID_REQUEST, f"camera_info is {camera.width}x"
                                  f"{camera.height}, the images are {W}x{H}")
        if color.dtype != np.uint8:
            color = np.clip(color, 0, 255).astype(np.uint8)
        d = np.where(np.isfinite(depth), depth, 0.0)
        if not np.any(d > 0):
            raise GraspNodesError(Status.NO_DATA, "depth image is all invalid (no pixel > 0)")
        regs = [r if isinstance(r, RegionRequest) else RegionRequest(*r) for r in regions] \
            or [RegionRequest()]
        category = None
        if obj_word:
            category, _ = self.matcher.resolve(obj_word)
        cat = self.vocab.categories[category] if category else None
        for r in regs:     # a part the category cannot have: say so before any perception
            if cat is not None and r.part and r.part not in cat.parts:
                raise GraspNodesError(Status.NO_PART, f"a {cat.name} has no part '{r.part}'; its "
                                      f"parts are: {', '.join(cat.parts)}")
        T = camera.T_base_camera if T_base_camera is None else np.asarray(T_base_camera, float)
        tm["validate"] = 1e3 * (time.perf_counter() - t0)
        t = time.perf_counter()
        seg = segment_frame(d, color, camera, T, self.seg_cfg, self.table_height_hint)
        tm["segment"] = 1e3 * (time.perf_counter() - t)
        t = time.perf_counter()
        clouds = [(c.points, c.colors, seg.table_height) for c in seg.clusters]
        probs = self.predictor.classify(clouds)
        insts = [Instance(c.centroid, np.median(c.colors, axis=0), probs[k], len(c.points),
                          c.colors[:: max(1, len(c.colors) // 400)])
                 for k, c in enumerate(seg.clusters)]
        tm["classify"] = 1e3 * (time.perf_counter() - t)
        k = select_target(insts, category, colour, position, seg.table_rgb, T[:3, 3], self.vocab)
        c = seg.clusters[k]
        names = list(self.vocab.category_names)
        label_cat = category or names[int(np.argmax(probs[k]))]
        n_merged = 0
        try:
            parts = self._parts(c, seg, label_cat, regs, tm, (H, W))
        except GraspNodesError as e:
            # a requested part missing from the target's cluster may be a fragment of it: one
            # that rests on nothing (a handle loop whose joins the body hides), else a resting
            # piece cut off beside it (lost pixels along a thin link): join those and retry
            if e.status != Status.NO_PART:
                raise
            parts = None
            for kind, join in (("fragments resting on nothing", lambda: self._with_floating_fragments(seg, c)),
                               ("pieces cut off beside it", lambda: self._with_near_fragments(seg, k, probs))):
                whole = join()            # the second fallback only where the first did not serve
                if whole is None:
                    continue
                try:
                    parts = self._parts(whole, seg, label_cat, regs, tm, (H, W))
                except GraspNodesError as e2:
                    if e2.status != Status.NO_PART:
                        raise
                    continue
                n_merged, c, merged_kind = len(whole.pixels) - len(c.pixels), whole, kind
                break
            if parts is None:
                raise e
        pts, lab, pix, region_pts, region_masks, region_conf, n_inferred = parts
        omask = np.zeros(H * W, bool)
        omask[pix[pix >= 0]] = True
        tm["total"] = 1e3 * (time.perf_counter() - t0)
        conf = float(probs[k][names.index(label_cat)])
        pred_name = names[int(np.argmax(probs[k]))]
        msg = (f"{label_cat} ({conf:.2f}) with {len(pts)} points, {len(regs)} region(s) ("
               + ", ".join(f"{r.part or 'object'}{' ' + r.split if r.split else ''} {rc:.2f}"
                           for r, rc in zip(regs, region_conf)) + ")")
        if n_inferred:
            msg += f"; {n_inferred} points of an unseen instance inferred by symmetry"
        if n_merged:
            msg += f"; {n_merged} points of {merged_kind} joined to the {label_cat}"
        if pred_name != label_cat:
            msg += f"; the network's best guess was {pred_name} ({float(probs[k].max()):.2f})"
        return GroundingResult(Status.SUCCESS, msg, label_cat, conf, pts.astype(np.float32),
                               [p.astype(np.float32) for p in region_pts], omask.reshape(H, W),
                               region_masks, lab, tm, len(insts), region_conf)

    def _parts(self, c, seg, label_cat: str, regs, tm: dict, shape):
        """The part network and the regions on cluster ``c``: ``(points, labels, pixels,
        region points, region masks, region confidences, points inferred)``; raises
        GraspNodesError (UNKNOWN_OBJECT, NO_PART) as :meth:`ground` reports them."""
        H, W = shape
        t = time.perf_counter()
        pred = self.predictor.predict(c.points, c.colors, seg.table_height, label_cat)
        tm["parts"] = 1e3 * (time.perf_counter() - t)
        t = time.perf_counter()
        obj = pred.labels != len(self.space) - 1
        keep = obj & self._inliers(c.points, obj)
        pts, lab, pix = c.points[keep], pred.labels[keep], c.pixels[keep]
        probs_kept = pred.part_probs[keep] if pred.part_probs is not None else None
        n_seen = len(pts)
        if len(pts) < self.min_region_points:
            raise GraspNodesError(Status.UNKNOWN_OBJECT, f"the {label_cat} cluster has too few "
                                  f"object points ({len(pts)})")
        cat = self.vocab.categories[label_cat]
        # a repeated part split between the arms with one instance in view: the other inferred
        # from the body's symmetry (appended points have no pixel)
        pts, lab, n_inferred = complete_for_requests(pts, lab, self.space, cat, regs)
        pix = np.concatenate([pix, np.full(n_inferred, -1, pix.dtype)])
        region_pts, region_masks, region_conf = [], [], []
        for r in regs:
            idx = region_indices(pts, lab, self.space, cat, r, self.min_region_points)
            rk = remove_outliers(pts[idx], self.outlier_k, self.outlier_std)
            idx = idx[rk]
            region_pts.append(pts[idx])
            region_conf.append(region_confidence(probs_kept, idx[idx < n_seen],
                                                 self.space.index(r.part) if r.part else None))
            m = np.zeros(H * W, bool)
            m[pix[idx][pix[idx] >= 0]] = True
            region_masks.append(m.reshape(H, W))
        tm["regions"] = 1e3 * (time.perf_counter() - t)
        return pts, lab, pix, region_pts, region_masks, region_conf, n_inferred

    def _with_floating_fragments(self, seg, c):
        """Cluster ``c`` with the fragments that rest on nothing merged into it
        (:func:`grasp_nodes.grounding.segment.merge_floating_fragments`), or None when none is."""
        if not self.seg_cfg.float_gap_m > 0:
            return None
        merged = merge_floating_fragments(seg.clusters, seg.plane, self.seg_cfg.float_lift_m, self.seg_cfg.float_gap_m)
        first = c.pixels[0]
        whole = next((m for m in merged if first in m.pixels), None)
        return whole if whole is not None and len(whole.pixels) > len(c.pixels) else None

    def _with_near_fragments(self, seg, k: int, probs):
        """Cluster ``k`` with the smaller clusters beside it joined
        (:func:`grasp_nodes.grounding.segment.near_fragments`, within ``split_gap_m``), leaving
        out those the network recognises as an object of their own (top probability at least
        :data:`OTHER_OBJECT_PROB`, whatever the category: a confident second pan is another
        pan); None when there is none."""
        near = near_fragments(seg.clusters, k, self.seg_cfg.split_gap_m,
                              lambda j: float(np.max(probs[j])) < OTHER_OBJECT_PROB)
        return join_clusters(seg.clusters, k, near) if near else None

    def _inliers(self, points, obj_mask, max_points: int = 20000):
        """Statistical outlier removal on the object's points (large clusters, which the
        clustering already cleaned, are left as they are to keep the call fast)."""
        keep = np.ones(len(points), bool)
        idx = np.flatnonzero(obj_mask)
        if len(idx) <= max_points:
            keep[idx] = remove_outliers(points[idx], self.outlier_k, self.outlier_std)
        return keep


def region_confidence(part_probs, idx, part_label: int | None) -> float:
    """The part network's mean probability of ``part_label`` over the points ``idx`` (rows of
    ``part_probs``, (M, P)); with ``part_label`` None, of anything but background (the last
    label). NaN when there is no point or no probability to average."""
    if part_probs is None or len(idx) == 0:
        return float("nan")
    P = np.asarray(part_probs)[np.asarray(idx, int)]
    return float(np.mean(1.0 - P[:, -1] if part_label is None else P[:, part_label]))


def cli_ground(bag, object: str, part: str = "", png=None, colour: str = "", position: str = "",
               split: str = "", grounder: Grounder | None = None) -> GroundingResult:
    """Ground `object` (and `part`) on the first complete frame of a scene bag; optionally
    write a PNG of the object (blue) and region (red) masks over the colour image."""
    from ..bags.scenebag import read_scene_frames
    from ..cellconfig import load_cell_config
    frames = read_scene_frames(bag)
    if not frames:
        return GroundingResult(Status.NO_DATA, f"bag {bag} has no complete RGB-D frame")
    f = frames[0]
    cell = load_cell_config()
    intr = f.intrinsics if hasattr(f, "intrinsics") else None
    cam = cell.camera
    if intr is not None:
        from dataclasses import replace
        cam = replace(cam, width=intr.width, height=intr.height, fx=intr.fx, fy=intr.fy,
                      cx=intr.cx, cy=intr.cy)
    T = getattr(f, "T_base_camera", None)
    g = grounder or Grounder()
    res = g.ground(f.color, f.depth, cam, T, object, colour, position,
                   [RegionRequest(part, split)])
    if png:
        write_overlay_png(png, f.color, res)
    return res


def write_overlay_png(path, color: np.ndarray, res: GroundingResult) -> None:
    """Colour image with the object mask tinted blue and the region masks red/green."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    img = np.asarray(color, np.float32) / 255.0
    out = img.copy()
    if res.object_mask.shape == img.shape[:2]:
        out[res.object_mask] = 0.5 * out[res.object_mask] + 0.5 * np.array([0.1, 0.3, 1.0])
    for m, col in zip(res.region_masks, ([1.0, 0.1, 0.1], [0.1, 1.0, 0.1])):
        out[m] = 0.3 * out[m] + 0.7 * np.array(col)
    fig = plt.figure(figsize=(img.shape[1] / 100, img.shape[0] / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.imshow(out)
    ax.set_axis_off()
    ax.text(8, 20, f"{res.status.name}: {res.message}"[:110], color="white", fontsize=8,
            bbox=dict(facecolor="black", alpha=0.6, pad=2))
    fig.savefig(path)
    plt.close(fig)
