"""The shared vocabulary: schema, backward-compatible optional descriptions, calibration data."""
from __future__ import annotations

import re

import pytest
import yaml

from grasp_nodes.paths import project_root
from grasp_nodes.vocabulary import Category, Vocabulary, load_vocabulary, parse_vocabulary

V = load_vocabulary()
ORDER = ["mug", "pan", "pot", "kettle", "knife", "spatula", "hammer", "bottle", "bowl", "basin",
         "keyboard", "laptop", "tray", "screwdriver"]


def test_order_and_parts_unchanged():
    assert list(V.category_names) == ORDER
    assert V.categories["pot"].parts == ("body", "handle", "lid")
    assert list(V.part_names)[:3] == ["handle", "body", "lid"]


def test_descriptions_present_and_optional():
    assert all(c.description for c in V.categories.values())
    assert set(V.part_descriptions) == set(V.part_names)
    v = parse_vocabulary({"categories": {"cup": {"parts": ["body"]}}, "parts": {"body": None}})
    assert v.categories["cup"].description is None and v.part_descriptions == {}
    # old positional construction still works
    c = Category("cup", ("body",), (), ("cup",), False, "body")
    assert c.description is None
    assert Vocabulary({"cup": c}, {"body": ("body",)}).part_descriptions == {}


def test_bad_description_rejected():
    with pytest.raises(ValueError):
        parse_vocabulary({"categories": {"cup": {"parts": ["body"], "description": 3}},
                          "parts": {"body": None}})


def test_calibration_set_is_disjoint_from_the_evaluation_set():
    root = project_root()
    items = yaml.safe_load(open(root / "benchmarks/data/instructions.yaml"))["instructions"]
    words = {w for it in items for w in re.findall(r"[a-z]+", it["text"].lower())}
    texts = [it["text"].lower() for it in items]
    cal = yaml.safe_load(open(root / "benchmarks/data/parser_calibration.yaml"))
    for w, cat in cal["objects"].items():
        assert cat is None or cat in V.categories
        assert not any(re.search(rf"\b{w}\b", t) for t in texts), w
        if " " not in w:
            assert w not in words, w
    for cat, phrase, part in cal["parts"]:
        assert part is None or part in V.categories[cat].parts
        assert not any(re.search(rf"\b{phrase}\b", t) for t in texts), phrase
