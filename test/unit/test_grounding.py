"""Grounding core: segmentation, regions, selection, the network's plumbing and ground()."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from grasp_nodes.cellconfig import load_cell_config
from grasp_nodes.grounding import (Grounder, Instance, ObjectMatcher, RegionRequest, colour_name,
                                   principal_split, region_indices, remove_outliers, segment_frame,
                                   select_target, split_instances)
from grasp_nodes.grounding.regions import complete_for_requests, complete_repeated_part, fit_circle
from grasp_nodes.grounding.model import (GroundingNet, NetConfig, load_checkpoint, part_mask_table,
                                         part_space, point_features, save_checkpoint)
from grasp_nodes.grounding.segment import Cluster, SegmentConfig, merge_floating_fragments, voxel_components
from grasp_nodes.parsing import EmbeddedParser
from grasp_nodes.scenes import COLOUR_RGB, compose_scene, render_frame
from grasp_nodes.status import GraspNodesError, Status
from grasp_nodes.vocabulary import load_vocabulary

from scene_fixtures import mug_scene  # noqa: E402

torch.set_num_threads(1)
CELL = load_cell_config()
VOCAB = load_vocabulary()
NAMES = list(VOCAB.category_names)


@pytest.fixture(scope="module")
def frame_scene():
    return mug_scene()


@pytest.fixture(scope="module")
def grounder():
    # exact lexicon words only (no MiniLM load): the open-vocabulary path is tested below
    return Grounder(matcher=ObjectMatcher(EmbeddedParser(use_embeddings=False)),
                    table_height_hint=CELL.table.height_m)


# --------------------------------------------------------------------------- segmentation
@pytest.mark.parametrize("hint", [None, -0.15, -0.21])
def test_table_plane_estimated_not_assumed(frame_scene, hint):
    sc, f = frame_scene
    seg = segment_frame(f.depth, f.color, CELL.camera, f.T_base_camera, table_height_hint=hint)
    assert abs(seg.table_height - sc.table_height) < 0.004
    assert seg.plane[2] > 0.99


def test_clusters_match_instances(frame_scene):
    sc, f = frame_scene
    seg = segment_frame(f.depth, f.color, CELL.camera, f.T_base_camera)
    inst = f.instance.ravel()
    valid = f.depth.ravel() > 0
    for i in range(len(sc.objects)):
        gt = np.flatnonzero((inst == i + 1) & valid)
        if len(gt) < 500:
            continue
        best = max(len(np.intersect1d(c.pixels, gt)) / len(np.union1d(c.pixels, gt)) for c in seg.clusters)
        assert best > 0.8, (sc.objects[i].category, best)
    for c in seg.clusters:              # masks line up with the points
        m = c.mask(*f.depth.shape)
        assert m.sum() == len(c.pixels) == len(c.points)


def test_all_invalid_depth_is_no_data(frame_scene):
    _, f = frame_scene
    with pytest.raises(GraspNodesError) as e:
        segment_frame(np.zeros_like(f.depth), f.color, CELL.camera)
    assert e.value.status == Status.NO_DATA


def _blob(lo, hi, n, seed):
    p = np.random.default_rng(seed).uniform(lo, hi, (n, 3)).astype(np.float32)
    return Cluster(p, np.arange(n) + 10000 * seed, np.zeros((n, 3), np.uint8))


PLANE = np.array([0.0, 0.0, 1.0, 0.0])      # the table is z = 0


def test_floating_fragment_near_a_resting_cluster_is_merged():
    body = _blob([0, 0, 0], [0.15, 0.15, 0.18], 4000, 1)              # rests on the table
    handle = _blob([0.165, 0.05, 0.08], [0.18, 0.07, 0.15], 300, 2)     # 15 mm off, 8 cm up
    far = _blob([0.40, 0.05, 0.08], [0.42, 0.07, 0.15], 300, 3)         # floats, nothing near
    out = merge_floating_fragments([body, handle, far], PLANE, lift_m=0.02, gap_m=0.03)
    assert len(out) == 2
    assert len(out[0].points) == 4300 and set(handle.pixels) <= set(out[0].pixels)
    assert set(out[1].pixels) == set(far.pixels)


def test_large_floating_fragment_is_a_hidden_object_and_stays():
    front = _blob([0, 0, 0], [0.15, 0.15, 0.10], 3000, 1)
    behind_top = _blob([0.0, 0.165, 0.06], [0.15, 0.25, 0.2], 2000, 2)   # 67 % of the front one
    out = merge_floating_fragments([front, behind_top], PLANE, lift_m=0.02, gap_m=0.03)
    assert [len(c.points) for c in out] == [3000, 2000]


def test_resting_clusters_and_gap_zero_are_left_alone():
    a = _blob([0, 0, 0], [0.1, 0.1, 0.1], 2000, 1)
    b = _blob([0.11, 0, 0], [0.2, 0.1, 0.02], 200, 2)                   # 10 mm off, on the table
    c = _blob([0.11, 0, 0.05], [0.13, 0.02, 0.08], 100, 3)              # floats 10 mm off
    assert len(merge_floating_fragments([a, b, c], PLANE, gap_m=0.03)) == 2
    assert len(merge_floating_fragments([a, b, c], PLANE, gap_m=0.0)) == 3
    with pytest.raises(ValueError):
        SegmentConfig(float_gap_m=-0.01).validate()


def _joined_on_a_development_scene(grounder, cat: str, index: int, kind: str, **off):
    """Development scene ``index`` of the ``cat`` task (not a benchmark scene) through the
    grounder: its handle region comes from the fallback ``kind`` and lies on the handle, the
    object mask on the target; with the fallback off (``off``: SegmentConfig changes) NO_PART.
    Returns the frame, the scene and the target's pixels."""
    from dataclasses import replace as dc_replace

    from grasp_nodes.bench.tasks import paper_scene, scene_seed
    sc = paper_scene(cat, index, CELL)
    f = render_frame(sc, CELL.camera, rng=np.random.default_rng(scene_seed(cat, index)))
    handle = np.flatnonzero(((f.instance == 1) & (f.part == sc.objects[0].part_label("handle"))).ravel())
    target = np.flatnonzero(f.instance.ravel() == 1)
    res = grounder.ground(f.color, f.depth, CELL.camera, f.T_base_camera, cat, regions=[RegionRequest("handle")])
    assert res.ok, res.message
    assert f"{kind} joined" in res.message
    assert np.isin(np.flatnonzero(res.region_masks[0].ravel()), handle).mean() > 0.8
    assert np.isin(handle, np.flatnonzero(res.region_masks[0].ravel())).mean() > 0.5
    assert np.isin(np.flatnonzero(res.object_mask.ravel()), target).mean() > 0.99
    without = Grounder(predictor=grounder.predictor, matcher=grounder.matcher,
                       seg_cfg=dc_replace(grounder.seg_cfg, **off), table_height_hint=CELL.table.height_m)
    r = without.ground(f.color, f.depth, CELL.camera, f.T_base_camera, cat, regions=[RegionRequest("handle")])
    assert r.status == Status.NO_PART
    return f, sc, target, handle


def test_kettle_handle_seen_over_its_body_joins_the_kettle(grounder):
    # kettle scene 101: the body hides where the loop joins it, and the loop is a cluster of its
    # own 19 mm from the body's. The grounder joins it when the kettle's cluster has no handle;
    # segmentation alone leaves it apart
    f, sc, kettle, handle = _joined_on_a_development_scene(grounder, "kettle", 101, "fragments resting on nothing",
                                                           float_gap_m=0.0, split_gap_m=0.0)
    seg = segment_frame(f.depth, f.color, CELL.camera, f.T_base_camera)
    best = max(seg.clusters, key=lambda c: len(np.intersect1d(c.pixels, kettle)))
    assert np.isin(handle, best.pixels).mean() < 0.2


def test_near_fragments_are_smaller_resting_clusters_close_beside_the_target():
    from grasp_nodes.grounding.segment import join_clusters, near_fragments
    body = _blob([0, 0, 0], [0.15, 0.15, 0.05], 4000, 1)
    piece = _blob([0.165, 0.05, 0.0], [0.25, 0.07, 0.03], 600, 2)      # 15 mm off, on the table
    other = _blob([0.0, 0.195, 0.0], [0.1, 0.3, 0.05], 800, 3)         # 45 mm off: another object
    big = _blob([-0.3, 0.0, 0.0], [-0.165, 0.15, 0.05], 5000, 4)       # 15 mm off but larger
    cl = [big, body, piece, other]
    assert near_fragments(cl, 1, 0.02, lambda k: True) == [2]
    assert near_fragments(cl, 1, 0.05, lambda k: True) == [2, 3]
    assert near_fragments(cl, 1, 0.02, lambda k: k != 2) == []
    assert near_fragments(cl, 1, 0.0, lambda k: True) == []
    whole = join_clusters(cl, 1, [2])
    assert len(whole.points) == 4600 and set(piece.pixels) <= set(whole.pixels)
    with pytest.raises(ValueError):
        SegmentConfig(split_gap_m=-0.01).validate()


def test_pan_cut_in_two_at_its_handle_joins_the_pan(grounder):
    # pan scene 127: the pixels along the handle's join to the rim are lost, and the handle with a
    # piece of the rim is a resting cluster of its own 15 mm from the body's (the network: pan
    # 0.22). The grounder joins it when the pan's cluster has no handle; the laptop beside it
    # (99 mm off) stays apart
    _joined_on_a_development_scene(grounder, "pan", 127, "pieces cut off beside it", split_gap_m=0.0)


def test_voxel_components_separates_blobs():
    rng = np.random.default_rng(0)
    a = rng.uniform(0, 0.05, (300, 3))
    b = rng.uniform(0, 0.05, (300, 3)) + [0.2, 0, 0]
    lab = voxel_components(np.concatenate([a, b]), 0.006)
    assert len(set(lab[:300])) == 1 and len(set(lab[300:])) == 1 and lab[0] != lab[-1]


# --------------------------------------------------------------------------- regions
def test_principal_split_disjoint_halves_toward_plus_y():
    rng = np.random.default_rng(1)
    p = rng.normal(size=(501, 3)) * [0.02, 0.2, 0.01]
    h = principal_split(p)
    assert abs(int(h.sum()) - int((~h).sum())) <= 1
    assert p[h, 1].mean() > p[~h, 1].mean()          # half_a is the +y (left arm) half


def test_split_instances_orders_by_y():
    rng = np.random.default_rng(2)
    a = rng.normal(size=(200, 3)) * 0.01 + [0.7, -0.15, 0.0]
    b = rng.normal(size=(150, 3)) * 0.01 + [0.7, 0.15, 0.0]
    g = split_instances(np.concatenate([a, b]))
    assert len(g) == 2 and np.all(g[0] >= 200) and np.all(g[1] < 200)


def test_split_instances_merges_the_legs_of_one_handle():
    rng = np.random.default_rng(5)
    leg1 = rng.normal(size=(80, 3)) * 0.003 + [0.7, -0.15, 0.0]
    leg2 = rng.normal(size=(80, 3)) * 0.003 + [0.7, -0.19, 0.0]    # 4 cm apart: one handle
    assert len(split_instances(np.concatenate([leg1, leg2]))) == 1
    far = rng.normal(size=(80, 3)) * 0.003 + [0.7, 0.15, 0.0]       # the other handle
    g = split_instances(np.concatenate([leg1, leg2, far]))
    assert len(g) == 2 and set(g[0]) == set(range(160, 240)) and len(g[1]) == 160


def _pot_cloud(rng, both_handles: bool, handle_b_label: str = "handle"):
    """Front arc of a round body (r 0.125 m about (0.7, 0)) and handles at y = +-0.15."""
    space = part_space(VOCAB)
    t = rng.uniform(np.pi / 2 + 0.3, 3 * np.pi / 2 - 0.3, 3000)      # the side facing -x
    z = rng.uniform(0.0, 0.12, 3000)
    body = np.c_[0.7 + 0.125 * np.cos(t), 0.125 * np.sin(t), z]
    h_a = rng.normal(size=(60, 3)) * [0.004, 0.01, 0.004] + [0.7, -0.15, 0.1]
    h_b = h_a * [-1, -1, 1] + [1.4, 0, 0] + rng.normal(size=(60, 3)) * 0.001   # half a turn
    pts = np.concatenate([body, h_a] + ([h_b] if both_handles else []))
    lab = np.full(len(pts), space.index("body"))
    lab[3000:3060] = space.index("handle")
    if both_handles:
        lab[3060:] = space.index(handle_b_label)
    return space, pts, lab


def test_fit_circle_on_an_arc():
    t = np.linspace(0.2, 2.0, 200)
    c, r, rms = fit_circle(np.c_[0.3 + 0.1 * np.cos(t), -0.2 + 0.1 * np.sin(t)])
    assert np.allclose(c, [0.3, -0.2], atol=1e-9) and r == pytest.approx(0.1) and rms < 1e-9
    with pytest.raises(ValueError):
        fit_circle(np.zeros((2, 2)))


def test_complete_repeated_part_infers_the_unseen_handle():
    pot = VOCAB.categories["pot"]
    rng = np.random.default_rng(6)
    space, pts, lab = _pot_cloud(rng, both_handles=False)
    lab2, extra = complete_repeated_part(pts, lab, space, pot, "handle")
    assert np.array_equal(lab2, lab) and len(extra) == 60
    assert np.allclose(extra.mean(0), [0.7, 0.15, 0.1], atol=0.005)   # half a turn about the axis
    P, L, k = complete_for_requests(pts, lab, space, pot, [RegionRequest("handle", "half_a"),
                                                           RegionRequest("handle", "half_b")])
    assert k == 60 and len(P) == len(pts) + 60
    a = region_indices(P, L, space, pot, RegionRequest("handle", "half_a"))
    b = region_indices(P, L, space, pot, RegionRequest("handle", "half_b"))
    assert P[a, 1].mean() > 0.1 and P[b, 1].mean() < -0.1               # one handle per arm
    # the other handle seen but called body: relabelled, nothing inferred
    space, pts, lab = _pot_cloud(rng, both_handles=True, handle_b_label="body")
    lab2, extra = complete_repeated_part(pts, lab, space, pot, "handle")
    assert len(extra) == 0 and (lab2[3060:] == space.index("handle")).mean() > 0.5
    assert (lab2[:3000] == space.index("handle")).sum() < 30            # the body stays body
    # both handles labelled: unchanged; a part that is not repeated: unchanged
    space, pts, lab = _pot_cloud(rng, both_handles=True)
    for cat, part in ((pot, "handle"), (VOCAB.categories["mug"], "handle")):
        lab2, extra = complete_repeated_part(pts, lab, space, cat, part)
        assert np.array_equal(lab2, lab) and len(extra) == 0
    # a body that is not round (a box's side): no symmetry to use
    space, pts, lab = _pot_cloud(rng, both_handles=False)
    pts[:3000, 0] = 0.6
    assert len(complete_repeated_part(pts, lab, space, pot, "handle")[1]) == 0


def test_region_indices_statuses():
    space = part_space(VOCAB)
    mug = VOCAB.categories["mug"]
    pts = np.random.default_rng(3).normal(size=(100, 3)) * 0.02
    lab = np.full(100, space.index("body"))
    lab[:40] = space.index("handle")
    assert len(region_indices(pts, lab, space, mug, RegionRequest("handle"))) == 40
    assert len(region_indices(pts, lab, space, mug, RegionRequest(""))) == 100
    for req in (RegionRequest("spout"), RegionRequest("handle", part_instance=1)):
        with pytest.raises(GraspNodesError) as e:
            region_indices(pts, lab, space, mug, req)
        assert e.value.status == Status.NO_PART
    lab[:] = space.index("body")                      # handle not visible
    with pytest.raises(GraspNodesError) as e:
        region_indices(pts, lab, space, mug, RegionRequest("handle"))
    assert e.value.status == Status.NO_PART and "not visible" in e.value.message
    a = region_indices(pts, lab, space, mug, RegionRequest("", "half_a"))
    b = region_indices(pts, lab, space, mug, RegionRequest("", "half_b"))
    assert len(np.intersect1d(a, b)) == 0 and len(a) + len(b) == 100


def test_remove_outliers_drops_far_point():
    p = np.random.default_rng(4).normal(size=(200, 3)) * 0.01
    p[7] = [1.0, 1.0, 1.0]
    keep = remove_outliers(p)
    assert not keep[7] and keep.sum() >= 190


# --------------------------------------------------------------------------- selection
def _inst(cat, xyz, colour, p=0.9):
    pr = np.full(len(NAMES), (1 - p) / (len(NAMES) - 1))
    pr[NAMES.index(cat)] = p
    return Instance(np.asarray(xyz, float), np.asarray(COLOUR_RGB[colour]) * 255 * 0.75, pr, 1000)


def test_select_target_attributes_and_statuses():
    insts = [_inst("mug", (0.7, 0.2, -0.1), "red"), _inst("mug", (0.6, -0.2, -0.1), "blue"),
             _inst("bowl", (0.8, 0.0, -0.1), "green")]
    assert select_target(insts, "bowl") == 2
    assert select_target(insts, "mug", colour="blue") == 1
    assert select_target(insts, "mug", position="left") == 0        # +y is the robot's left
    assert select_target(insts, "mug", position="right") == 1
    assert select_target(insts, "mug", position="front") == 1       # smaller x, nearer the robot
    with pytest.raises(GraspNodesError) as e:
        select_target(insts, "mug")
    assert e.value.status == Status.AMBIGUOUS and "red mug" in e.value.message and "blue mug" in e.value.message
    with pytest.raises(GraspNodesError) as e:
        select_target(insts, "pot")
    assert e.value.status == Status.UNKNOWN_OBJECT and "green bowl" in e.value.message
    with pytest.raises(GraspNodesError) as e:
        select_target(insts, "mug", colour="yellow")
    assert e.value.status == Status.UNKNOWN_OBJECT


def _unsure(xyz, colour, probs: dict):
    pr = np.full(len(NAMES), (1 - sum(probs.values())) / (len(NAMES) - len(probs)))
    for c, p in probs.items():
        pr[NAMES.index(c)] = p
    return Instance(np.asarray(xyz, float), np.asarray(COLOUR_RGB[colour]) * 255 * 0.75, pr, 1000)


def test_select_target_by_elimination():
    """An unsure cluster (spatula 0.40, screwdriver 0.24, knife 0.20) among confidently
    recognised others is the knife asked for; not when it is sure of being something else, when
    another cluster is as likely a knife, or when its knife probability is negligible."""
    others = [_inst("mug", (0.6, -0.1, -0.1), "orange", 0.96), _inst("bottle", (0.8, 0.0, -0.1), "black", 0.96)]
    unsure = _unsure((0.8, -0.2, -0.15), "brown", {"spatula": 0.40, "screwdriver": 0.24, "knife": 0.20})
    assert select_target(others + [unsure], "knife") == 2
    for insts in (others + [_unsure((0.8, -0.2, -0.15), "brown", {"spatula": 0.70, "knife": 0.2})],    # sure
                  others + [unsure, _unsure((0.7, 0.2, -0.15), "red", {"spatula": 0.45, "knife": 0.15})],  # rival
                  others + [_unsure((0.8, -0.2, -0.15), "brown", {"spatula": 0.40, "screwdriver": 0.35,
                                                                     "knife": 0.05})]):              # negligible
        with pytest.raises(GraspNodesError) as e:
            select_target(insts, "knife")
        assert e.value.status == Status.UNKNOWN_OBJECT


@pytest.mark.parametrize("colour", ["red", "green", "blue", "yellow", "white", "black", "orange",
                                    "purple", "pink", "brown"])
def test_colour_name_of_albedo(colour):
    assert colour_name(np.asarray(COLOUR_RGB[colour]) * 255 * 0.75)[0] == colour


def test_object_matcher_open_vocabulary():
    m = ObjectMatcher()                                 # MiniLM through the parser
    assert m.resolve("teacup")[0] == "mug"
    assert m.resolve("laptop computer")[0] == "laptop"
    assert m.resolve("stilettos") == ("knife", 0.8)     # WordNet: a dagger, a kind of knife
    with pytest.raises(GraspNodesError) as e:
        m.resolve("giraffe")
    assert e.value.status == Status.UNKNOWN_OBJECT


# --------------------------------------------------------------------------- network plumbing
def test_net_shapes_and_masks(tmp_path):
    net = GroundingNet(NetConfig(n_categories=len(NAMES), n_parts=len(part_space(VOCAB)))).eval()
    f, g = point_features(np.random.rand(256, 3), np.random.randint(0, 255, (256, 3)), 0.0)
    assert f.shape == (256, 8) and g.shape == (5,)
    cl, pl = net(torch.from_numpy(f)[None], torch.from_numpy(g)[None])
    assert cl.shape == (1, len(NAMES)) and pl.shape == (1, 256, len(part_space(VOCAB)))
    m = part_mask_table(VOCAB)
    assert m[NAMES.index("mug")].sum() == 3 and m[:, -1].all()
    save_checkpoint(tmp_path / "m.pt", net, VOCAB)
    net2, _ = load_checkpoint(tmp_path / "m.pt", VOCAB)
    assert all(torch.equal(a, b) for a, b in zip(net.state_dict().values(), net2.state_dict().values()))
    with pytest.raises(FileNotFoundError, match="train_grounding"):
        load_checkpoint(tmp_path / "missing.pt", VOCAB)


def test_point_features_translation_invariant():
    p = np.random.default_rng(5).random((100, 3))
    c = np.full((100, 3), 128)
    f1, g1 = point_features(p, c, 0.0)
    f2, g2 = point_features(p + [0.3, -0.2, 0.0], c, 0.0)
    assert np.allclose(f1, f2, atol=1e-5) and np.allclose(g1, g2, atol=1e-5)


# --------------------------------------------------------------------------- ground()
def test_ground_mug_handle(grounder, frame_scene):
    sc, f = frame_scene
    r = grounder.ground(f.color, f.depth, CELL.camera, f.T_base_camera, "mug",
                        regions=[RegionRequest("handle")])
    assert r.status == Status.SUCCESS, r.message
    assert r.category == "mug" and len(r.region_points) == 1 and len(r.region_points[0]) > 20
    gt_obj = f.instance == 1
    assert (gt_obj & r.object_mask).sum() / r.object_mask.sum() > 0.9
    hm = r.region_masks[0]
    on_handle = (gt_obj & (f.part == sc.objects[0].part_label("handle")) & hm).sum() / hm.sum()
    assert on_handle > 0.6
    assert r.object_points.dtype == np.float32 and r.object_points.shape[1] == 3
    # the region's confidence, as the message reports it
    assert len(r.region_confidence) == 1 and 0.0 <= r.region_confidence[0] <= 1.0
    assert f"handle {r.region_confidence[0]:.2f}" in r.message
    whole = grounder.ground(f.color, f.depth, CELL.camera, f.T_base_camera, "mug")
    assert whole.ok and len(whole.region_confidence) == 1 and f"object {whole.region_confidence[0]:.2f}" in whole.message


def test_region_confidence_is_the_mean_probability_of_the_regions_part():
    from grasp_nodes.grounding.ground import region_confidence
    P = np.array([[0.7, 0.2, 0.1], [0.5, 0.1, 0.4], [0.0, 0.0, 1.0]])     # last column: background
    assert region_confidence(P, [0, 1], 0) == pytest.approx(0.6)
    assert region_confidence(P, [0, 1, 2], None) == pytest.approx((0.9 + 0.6 + 0.0) / 3)   # not background
    assert np.isnan(region_confidence(P, [], 0)) and np.isnan(region_confidence(None, [0], 0))


def test_confidence_calibration_bins_and_ranks():
    from grasp_nodes.bench.grounding import confidence_calibration
    pairs = [(0.95, 0.9), (0.92, 0.8), (0.85, 0.7), (0.7, 0.4), (0.5, 0.2), (float("nan"), 0.5)]
    c = confidence_calibration(pairs)
    assert c["part_confidence_regions"] == 5 and c["part_confidence_spearman_iou"] == pytest.approx(1.0)
    assert c["part_iou_confidence_0.9_1.0_share"] == pytest.approx(0.4)
    assert c["part_iou_confidence_0.9_1.0_mean_iou"] == pytest.approx(0.85)
    assert c["part_iou_confidence_0.0_0.6_mean_iou"] == pytest.approx(0.2)
    assert c["part_confidence_median_iou_below_0.5"] == pytest.approx(0.6)
    assert c["part_confidence_median_iou_above_0.5"] == pytest.approx(0.92)
    assert confidence_calibration([(0.5, 0.5)]) == {"part_confidence_regions": 1}


def test_ground_bad_inputs(grounder, frame_scene):
    _, f = frame_scene
    cam = CELL.camera
    cases = [
        ((f.color[:240], f.depth, "mug"), Status.INVALID_REQUEST),
        ((f.color, np.zeros_like(f.depth), "mug"), Status.NO_DATA),
        ((f.color, np.full_like(f.depth, np.nan), "mug"), Status.NO_DATA),
        ((f.color, f.depth, "zebra"), Status.UNKNOWN_OBJECT),
    ]
    for (c, d, o), st in cases:
        r = grounder.ground(c, d, cam, f.T_base_camera, o)
        assert r.status == st, (o, r.message)
        assert r.message
    r = grounder.ground(f.color, f.depth, cam, f.T_base_camera, "mug", regions=[RegionRequest("spout")])
    assert r.status == Status.NO_PART and "handle" in r.message
    present = {o.category for o in compose_scene(4242, target="mug", n_objects=(3, 3), cell=CELL).objects}
    absent = next(c for c in ("laptop", "pot", "keyboard", "basin", "tray") if c not in present)
    r = grounder.ground(f.color, f.depth, cam, f.T_base_camera, absent)
    assert r.status == Status.UNKNOWN_OBJECT and "present" in r.message
