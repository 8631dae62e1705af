"""Broadened shape families (objects/variety.py): every family builds a watertight, fully
part-labelled solid resting on the table, deterministic in its seed; the benchmark library and
its scenes are untouched by it."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.objects import CATEGORIES, make_object
from grasp_nodes.objects.variety import FAMILIES, make_varied_object
from grasp_nodes.scenes import compose_scene, part_albedo
from grasp_nodes.vocabulary import load_vocabulary

CASES = [(c, f) for c in FAMILIES for f in FAMILIES[c]]


def test_every_category_has_families_and_the_library_builder_first():
    assert set(FAMILIES) == set(CATEGORIES)
    assert all(f[0] == "classic" for f in FAMILIES.values())
    # the broadening is real: most categories have more than one family
    assert sum(len(f) > 1 for f in FAMILIES.values()) >= 11


@pytest.mark.parametrize("category,family", CASES)
def test_family_builds_a_labelled_solid(category, family):
    vocab = load_vocabulary().categories[category]
    for seed in (0, 1, 2):
        o = make_varied_object(category, seed, family)
        assert o.params["family"] == family, "the draw fell back to the library instance"
        assert o.category == category and o.part_names == vocab.parts
        tm = o.to_trimesh()
        assert tm.is_watertight and tm.is_winding_consistent and tm.volume > 0, (category, family, seed)
        for p in o.part_names:
            assert o.part_mask(p).sum() > 0, (category, family, seed, p)
            expect = (0, 1) if p in vocab.repeated else (0,)
            assert o.part_instances(p) == expect, (category, family, seed, p)
        lo, hi = o.bounds
        assert abs(lo[2]) < 1e-12 and np.allclose(0.5 * (lo[:2] + hi[:2]), 0.0, atol=1e-9)
        assert 0.6 <= o.params["secondary_shade"] <= 1.2


def test_families_change_the_shape():
    # an oval bottle's two horizontal extents differ; a tray's end boards rise above its walls
    ov = make_varied_object("bottle", 4, "oval")
    assert ov.extents[1] < 0.9 * ov.extents[0]
    tr = make_varied_object("tray", 4, "end_boards")
    hz = tr.vertices[tr.faces[tr.part_mask("handle")].ravel(), 2]
    assert hz.max() > tr.params["height"] + 0.02      # the boards rise above the side walls


def test_deterministic_and_rejects_unknown():
    a, b = make_varied_object("mug", 7), make_varied_object("mug", 7)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    assert a.params == b.params
    fams = {make_varied_object("kettle", s).params["family"] for s in range(12)}
    assert len(fams) >= 3
    with pytest.raises(ValueError, match="known: .*mug"):
        make_varied_object("teapot", 0)
    with pytest.raises(ValueError, match="unknown mug family 'cube'.*tapered"):
        make_varied_object("mug", 0, "cube")


def test_benchmark_scenes_do_not_use_the_variety():
    sc = compose_scene(123, n_objects=(3, 3))
    for o in sc.objects:
        ref = make_object(o.category, o.seed)
        np.testing.assert_array_equal(o.vertices, ref.vertices)
        assert "family" not in o.params
    sv = compose_scene(123, n_objects=(3, 3), variety=True)
    assert sv.objects[0].category == sc.objects[0].category   # the same draws pick the target
    assert all("family" in o.params for o in sv.objects)


def test_secondary_shade_reaches_the_albedo():
    d = part_albedo("mug", ("body", "handle"), "red")
    np.testing.assert_allclose(d[1], 0.85 * d[0], rtol=1e-6)
    same = part_albedo("mug", ("body", "handle"), "red", 1.0)
    np.testing.assert_allclose(same[1], same[0])
    bright = part_albedo("mug", ("body", "handle"), "white", 1.2)
    assert bright.max() <= 1.0


def test_grounding_training_cache_from_the_variety(tmp_path):
    from grasp_nodes.grounding.data import ViewCache, generate_cache
    from grasp_nodes.grounding.model import part_space
    info = generate_cache(tmp_path / "v.npz", 4, seed0=200000, log=lambda s: None, variety=True)
    assert info["variety"] is True and info["samples"] >= 3
    cache = ViewCache(tmp_path / "v.npz")
    assert len(cache) == info["samples"]
    n_labels = len(part_space(load_vocabulary()))
    for i in range(len(cache)):
        pts, cols, lab, *_ = cache.get(i)
        assert len(pts) == len(cols) == len(lab) > 0
        assert lab.min() >= 0 and lab.max() < n_labels
    tr, va = cache.split()
    assert len(tr) + len(va) == len(cache)
    plain = generate_cache(tmp_path / "p.npz", 2, seed0=200000, log=lambda s: None)
    assert plain["variety"] is False
