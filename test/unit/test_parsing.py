"""Unit tests of the embedded instruction parser (grasp_nodes.parsing): lexicon path, embedding
path (real MiniLM, loaded once per module), failure statuses and a fuzz test."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from grasp_nodes.parsing import (CachedEmbedder, EmbeddedParser, HashEmbedder, ParseResult, Region,
                                 make_parser)
from grasp_nodes.status import Status
from grasp_nodes.vocabulary import Vocabulary, load_vocabulary

torch.set_num_threads(1)
VOCAB = load_vocabulary()


@pytest.fixture(scope="module")
def lex():
    """Lexicon path with a fast deterministic embedder (no model load)."""
    return EmbeddedParser(embedder=HashEmbedder(), cache_dir=False)


@pytest.fixture(scope="module")
def minilm():
    """The real default: MiniLM, loaded once for the module."""
    p = EmbeddedParser(cache_dir=False)
    p.warm_up()
    return p


def held_out_vocab() -> Vocabulary:
    """The shipped vocabulary minus a few synonyms, so that only embeddings can resolve them."""
    drop_cat = {"pan": {"saucepan", "frying pan"}, "kettle": {"teapot"}}
    cats = {n: dataclasses.replace(c, synonyms=tuple(s for s in c.synonyms
                                                      if s not in drop_cat.get(n, ())))
            for n, c in VOCAB.categories.items()}
    drop_part = {"handle": {"grip", "handgrip", "hand grip"}}
    parts = {n: tuple(s for s in syn if s not in drop_part.get(n, ()))
             for n, syn in VOCAB.part_synonyms.items()}
    return Vocabulary(cats, parts, VOCAB.colours)


# ---------------------------------------------------------------- lexicon path
@pytest.mark.parametrize("cat,part", [(c.name, p) for c in VOCAB.categories.values() for p in c.parts])
def test_every_category_and_part(lex, cat, part):
    r = lex.parse(f"pick up the {cat} by its {part}")
    assert r.status == Status.SUCCESS, r.message
    assert r.object == cat
    assert r.parts[0] == part
    # a large object goes to both arms, except by a part one hand holds (a pot's lid)
    one_hand = part in VOCAB.one_hand_parts
    assert r.mode == ("dual" if VOCAB.categories[cat].large and not one_hand else "single")
    assert r.confidence == pytest.approx(1.0)
    assert r.backend == "embedded"


@pytest.mark.parametrize("cat", list(VOCAB.categories))
def test_default_part_and_large_default_dual(lex, cat):
    c = VOCAB.categories[cat]
    r = lex.parse(f"grab the {cat}")
    assert r.ok and r.object == cat
    assert r.parts[0] == c.default_part
    if c.large:
        assert r.mode == "dual" and len(r.regions) == 2
    else:
        assert r.mode == "single" and r.regions == (Region(c.default_part, None),)


@pytest.mark.parametrize("text,obj", [("pick up the coffee cup", "mug"), ("grab the skillet", "pan"),
                                      ("take the tea kettle", "kettle"), ("lift the macbook", "laptop"),
                                      ("grasp the claw hammer", "hammer"), ("get the wash tub", "basin")])
def test_category_synonyms(lex, text, obj):
    assert lex.parse(text).object == obj


def test_repeated_part_both_handles(lex):
    for text in ("lift the pot by its handles", "grab the tray by both handles",
                 "lift the pot with both hands by its handles"):
        r = lex.parse(text)
        assert r.ok and r.parts == ("handle", "handle") and r.mode == "dual", text
        assert r.regions == (Region("handle", "half_a"), Region("handle", "half_b"))


def test_dual_on_one_region_splits_it(lex):
    r = lex.parse("hold the keyboard with both hands")
    assert r.mode == "dual" and r.parts == ("base",)
    assert r.regions == (Region("base", "half_a"), Region("base", "half_b"))


def test_two_parts_give_one_region_each(lex):
    r = lex.parse("hold the kettle by the handle and the lid")
    assert r.ok and r.parts == ("handle", "lid") and r.mode == "dual"
    assert r.regions == (Region("handle"), Region("lid"))
    r = lex.parse("take the mug, one hand on the handle and the other on the body")
    assert r.mode == "dual" and r.parts == ("handle", "body")


@pytest.mark.parametrize("cue", ["with both hands", "using two arms", "with both arms", "bimanually",
                                 "together", "two-handed"])
def test_dual_cues(lex, cue):
    r = lex.parse(f"lift the mug {cue}")
    assert r.mode == "dual" and r.arm is None and len(r.regions) == 2


@pytest.mark.parametrize("cue", ["with one hand", "using a single arm", "one-handed"])
def test_single_cue_overrides_large(lex, cue):
    r = lex.parse(f"lift the laptop {cue}")
    assert r.ok and r.mode == "single" and len(r.regions) == 1


@pytest.mark.parametrize("text,arm", [("pick up the mug with your left hand", "left"),
                                      ("use your right arm to grab the knife", "right"),
                                      ("grab the pot using the left gripper", "left")])
def test_arm_preference_forces_single(lex, text, arm):
    r = lex.parse(text)
    assert r.ok and r.arm == arm and r.mode == "single"


def test_left_as_position_is_not_an_arm(lex):
    r = lex.parse("grab the red mug on the left side")
    assert r.arm is None and r.attributes["position"] == "left" and r.attributes["colour"] == "red"


def test_attributes(lex):
    r = lex.parse("could you please hand me the big blue bottle at the back")
    assert r.object == "bottle"
    assert dict(r.attributes) == {"colour": "blue", "size": "large", "position": "back"}
    r = lex.parse("pick up the small spatula nearest to you")
    assert r.attributes["size"] == "small" and r.attributes["position"] == "nearest"


def test_distractor_colour_does_not_leak(lex):
    r = lex.parse("after the red bowl, grab the mug by the handle")
    assert r.object == "mug" and r.parts == ("handle",) and r.attributes["colour"] is None


@pytest.mark.parametrize("text,obj", [
    ("after the red bowl, grab the mug by the handle", "mug"),
    ("grab the pan next to the kettle by its handle", "pan"),
    ("don't touch the bowl; pick up the knife", "knife"),
    ("put the mug down and grab the bowl", "bowl"),
    ("before you pick up the bottle, grab the mug", "mug"),
    ("grab the handle of the kettle", "kettle"),
])
def test_target_is_the_grasp_verb_object(lex, text, obj):
    assert lex.parse(text).object == obj


@pytest.mark.parametrize("text,obj,part", [("mgu handle", "mug", "handle"), ("grab the kettel", "kettle", "handle"),
                                           ("lift the spatual by the hadnle", "spatula", "handle"),
                                           ("pick up the keybord", "keyboard", "base"),
                                           ("grab the bowel", "bowl", "rim")])
def test_typos(lex, text, obj, part):
    r = lex.parse(text)
    assert r.ok and r.object == obj and r.parts[0] == part, r.message
    assert r.confidence < 1.0


def test_knife_blade_is_a_part_after_the_knife(lex):
    assert lex.parse("grab the blade").object == "knife"
    r = lex.parse("grab the knife at its handle and its blade")
    assert r.parts == ("handle", "blade") and r.mode == "dual"
    assert lex.parse("grab the knife by the hilt, not the blade").parts == ("handle",)


# ---------------------------------------------------------------- failures
def test_unknown_object_lists_three_nearest(lex):
    r = lex.parse("grab the banana")
    assert r.status == Status.UNKNOWN_OBJECT and r.object == ""
    assert "banana" in r.message and r.message.count("(0.") + r.message.count("(-0.") == 3


@pytest.mark.parametrize("text,cat", [("pick up the mug by its spout", "mug"),
                                      ("hold the bottle by the handle", "bottle"),
                                      ("grab the laptop by its keys", "laptop")])
def test_missing_part(lex, text, cat):
    r = lex.parse(text)
    assert r.status == Status.NO_PART and r.object == cat
    for p in VOCAB.categories[cat].parts:
        assert p in r.message


@pytest.mark.parametrize("text", ["", "   \n\t", "x" * 10_000, "grab the \x00mug", "grab\x1b[31m the mug",
                                  "prends la tasse par l'anse", "toma la taza por el asa",
                                  "コップを取ってください", "возьми кружку", "hello there", "pick it up",
                                  "!!!", "12345", "grab the handle"])
def test_invalid_requests(lex, text):
    r = lex.parse(text)
    assert r.status == Status.INVALID_REQUEST, (text[:40], r.status, r.message)
    assert r.message


def test_non_string_input(lex):
    assert lex.parse(None).status == Status.INVALID_REQUEST
    assert lex.parse(42).status == Status.INVALID_REQUEST


def test_two_targets_are_ambiguous(lex):
    r = lex.parse("grab the mug and the bowl")
    assert r.status == Status.AMBIGUOUS and "mug" in r.message and "bowl" in r.message


# ---------------------------------------------------------------- result type
def test_to_json_dict(lex):
    d = lex.parse("lift the pot with both hands by its handles").to_json_dict()
    assert {"object", "parts", "mode", "arm", "status", "message", "attributes", "confidence",
            "regions"} <= set(d)
    assert d["status"] == "SUCCESS" and d["parts"] == ["handle", "handle"] and d["mode"] == "dual"
    assert d["arm"] is None and d["regions"][0] == {"part": "handle", "split": "half_a"}
    import json
    json.dumps(d)


def test_result_is_frozen_and_validated(lex):
    r = lex.parse("grab the mug")
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.object = "pan"
    with pytest.raises(TypeError):
        r.attributes["colour"] = "red"
    with pytest.raises(ValueError):
        ParseResult(Status.SUCCESS, "", mode="triple")


def test_make_parser():
    assert isinstance(make_parser("embedded", embedder=HashEmbedder()), EmbeddedParser)
    with pytest.raises(ValueError):
        make_parser("gpt5")


# ---------------------------------------------------------------- embedding path (real MiniLM)
def test_minilm_vectors_are_unit_384(minilm):
    v = minilm.embedder.encode(["mug", "frying pan"])
    assert v.shape == (2, 384) and v.dtype == np.float32
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-4)


@pytest.fixture(scope="module")
def minilm_heldout(minilm):
    """A parser on the reduced vocabulary sharing the loaded MiniLM; WordNet off, so the
    embedding path alone has to find the words (test_wordnet.py covers WordNet)."""
    return EmbeddedParser(held_out_vocab(), embedder=minilm.embedder.embedder, cache_dir=False,
                          use_wordnet=False)


@pytest.mark.parametrize("text,obj", [("pick up the saucepan", "pan"), ("grab the teapot", "kettle")])
def test_embedding_maps_unseen_object_words(minilm_heldout, text, obj):
    r = minilm_heldout.parse(text)
    assert r.ok and r.object == obj, r.message
    assert "embedding" in r.message and 0.5 < r.confidence < 1.0


def test_embedding_maps_unseen_part_words(minilm_heldout, minilm):
    r = minilm_heldout.parse("grab the mug by its grip")
    assert r.ok and r.parts == ("handle",), r.message
    r = minilm.parse("grab the mug handhold")
    assert r.ok and r.parts == ("handle",), r.message


def test_compound_head_rule(minilm):
    r = minilm.parse("grab the stewpot")       # the description mix or the compound rule
    assert r.ok and r.object == "pot" and ("compound" in r.message or "embedding" in r.message), r.message


def test_compound_is_not_a_typo(minilm):
    assert minilm._is_compound("saucepot") and not minilm._is_compound("saucepan")
    r = minilm.parse("grab the saucepot")
    assert "corrected" not in r.message, r.message


def test_colour_correction_needs_a_head_noun(lex):
    r = lex.parse("lift the salver")           # not "lift the silver"
    assert r.status != Status.INVALID_REQUEST and "silver" not in r.message, r.message
    assert lex.parse("grab the silvr mug").attributes["colour"] == "silver"


def test_embedding_uses_descriptions_and_calibration_data(minilm):
    from grasp_nodes.parsing.calibrate import load, object_accuracy
    data = load()
    acc, fa, _ = object_accuracy(minilm, dict(list(data["objects"].items())[:10]))
    assert acc >= 0.3                            # smoke test: the sweep runs on real data
    mixed, raw = minilm.category_scores("cookpot")
    assert max(mixed, key=mixed.get) == "pot"


def test_part_by_description_and_head_final_part_compound(minilm):
    r = minilm.parse("grab the laptop by its touchscreen")
    assert r.ok and r.parts == ("screen",), r.message
    r = minilm.parse("grab the hammer by the claw end")      # "end" heads the compound
    assert r.ok and r.parts == ("head",), r.message
    r = minilm.parse("grab the bottle by its handle")         # a bare part name: no guessing
    assert r.status == Status.NO_PART


@pytest.mark.parametrize("text", ["grab the banana", "pick up the stapler", "lift the teddy bear"])
def test_embedding_rejects_unrelated_objects(minilm, text):
    r = minilm.parse(text)
    assert r.status == Status.UNKNOWN_OBJECT and "nearest known categories" in r.message


@pytest.mark.parametrize("text", ["grab the scissors", "take the pliers by the handle"])
def test_wordnet_veto_on_embedding_false_accepts(minilm, text, monkeypatch):
    """MiniLM puts scissors near a knife and pliers near a screwdriver; WordNet files them as
    an edge tool and a hand tool, under no category: what a word is outweighs what its vector
    is near (the embedding's match is kept only as the message's nearest)."""
    from grasp_nodes.parsing import embedded
    r = minilm.parse(text)
    assert r.status == Status.UNKNOWN_OBJECT and "in WordNet, none of the categories" in r.message, r.message
    monkeypatch.setattr(embedded, "WORDNET_VETO", False)
    assert minilm.parse(text).ok                 # the false accept the veto removes


def test_unresolved_part_phrase_is_no_part(minilm):
    r = minilm.parse("grab the mug by its window")
    assert r.status == Status.NO_PART and "window" in r.message


# ---------------------------------------------------------------- caches
class CountingEmbedder(HashEmbedder):
    name = "counting"

    def __init__(self):
        super().__init__()
        self.calls = 0

    def encode(self, texts):
        self.calls += len(texts)
        return super().encode(texts)


def test_phrase_cache_and_disk_index(tmp_path):
    emb = CountingEmbedder()
    c = CachedEmbedder(emb, cache_dir=tmp_path)
    c.encode(["a", "b"])
    c.encode(["a", "b", "a"])
    assert emb.calls == 2
    idx = c.index(["mug", "cup"], ["mug", "mug"])
    assert len(list(tmp_path.glob("phrases_counting_*.npy"))) == 1
    emb2 = CountingEmbedder()
    idx2 = CachedEmbedder(emb2, cache_dir=tmp_path).index(["mug", "cup"], ["mug", "mug"])
    assert emb2.calls == 0 and np.allclose(idx.vectors, idx2.vectors)


def test_embedder_is_only_called_for_unresolved_words():
    emb = CountingEmbedder()
    p = EmbeddedParser(embedder=emb, cache_dir=False)
    p.parse("pick up the mug by its handle")
    assert emb.calls == 0                      # pure lexicon: no embedding at all
    p.parse("grab the zorblat")
    n = emb.calls
    p.parse("grab the zorblat")
    assert emb.calls == n                      # cached


class BrokenEmbedder:
    def encode(self, texts):
        raise RuntimeError("model missing")


def test_broken_embedder_is_reported_not_raised():
    p = EmbeddedParser(embedder=BrokenEmbedder(), cache_dir=False)
    assert p.parse("grab the mug").ok
    r = p.parse("grab the zorblat")
    assert r.status == Status.UNKNOWN_OBJECT and "unavailable" in r.message


# ---------------------------------------------------------------- fuzz
WORDS = st.sampled_from(["pick", "up", "the", "mug", "by", "its", "handle", "both", "hands", "left",
                         "arm", "pot", "handles", "not", "after", ",", "red", "of", "and", "knife",
                         "blade", "one", "hand", "other", "lid", "grip", "zorblat", "at", "with"])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(st.text(max_size=300),
                 st.text(alphabet=st.characters(codec="utf-8"), min_size=400, max_size=2000),
                 st.lists(WORDS, max_size=25).map(" ".join),
                 st.binary(max_size=64).map(lambda b: b.decode("latin-1"))))
def test_fuzz_never_raises(text):
    r = FUZZ_PARSER.parse(text)
    assert isinstance(r, ParseResult) and isinstance(r.status, Status)
    assert r.status != Status.INTERNAL, r.message
    assert isinstance(r.message, str) and r.message
    assert len(r.parts) <= 2 and r.mode in ("single", "dual")
    if r.ok:
        assert r.object in VOCAB.categories and len(r.regions) == (2 if r.mode == "dual" else 1)
        assert all(p in VOCAB.categories[r.object].parts for p in r.parts)
    r.to_json_dict()


FUZZ_PARSER = EmbeddedParser(embedder=HashEmbedder(), cache_dir=False)


def test_evaluation_set_is_consistent():
    from grasp_nodes.bench.parse import load_set
    items = load_set()
    assert len(items) >= 320
    assert {i["object"] for i in items if i["status"] == "SUCCESS"} == set(VOCAB.categories)
    assert sum(i["split"] == "heldout" for i in items) >= 40
    for i in items:
        assert i["status"] in Status.__members__ and i["mode"] in ("single", "dual")
        if i["status"] == "SUCCESS":
            c = VOCAB.categories[i["object"]]
            assert 1 <= len(i["parts"]) <= 2 and all(p in c.parts for p in i["parts"]), i


@pytest.mark.parametrize("text,obj,parts,mode", [
    # a part word another category uses for the same place
    ("lift the hammer by the shaft", "hammer", ("handle",), "single"),
    ("hold the flask by its lid", "bottle", ("cap",), "single"),
    ("take the tea kettle by the cap", "kettle", ("lid",), "single"),
    # an explicit count of one instance of a repeated part: one arm
    ("carry the pot by one of the handles", "pot", ("handle",), "single"),
    ("lift the stockpot by a single handle", "pot", ("handle",), "single"),
    ("lift the platter by either handle", "tray", ("handle",), "single"),
    ("lift the pot by both its handles", "pot", ("handle", "handle"), "dual"),
    # a part one hand holds on a large object; an explicit both-hands cue still wins
    ("take the casserole by the lid", "pot", ("lid",), "single"),
    ("lift the pot with both hands by the lid", "pot", ("lid",), "dual"),
    # a second clause that mentions a part without asking for it
    ("pick up the mug by its handle, its body is hot", "mug", ("handle",), "single"),
    ("grab the bottle by the cap as the body is wet", "bottle", ("cap",), "single"),
    ("grasp the kettle by the handle and the spout", "kettle", ("handle", "spout"), "dual"),
    ("hold the kettle by the handle, and also by the spout", "kettle", ("handle", "spout"), "dual"),
    # session 18: a part before the target, in a clause of its own, is mentioned
    ("the mug handle is chipped, so take the mug by its body", "mug", ("body",), "single"),
    ("by its handle, pick up the mug", "mug", ("handle",), "single"),
    # a part another verb governs, or a negation, is mentioned
    ("lift the pan by the handle and do not touch the body", "pan", ("handle",), "single"),
    ("take the knife by its handle without touching the blade", "knife", ("handle",), "single"),
    ("grab the knife by the handle and avoid the blade", "knife", ("handle",), "single"),
    # ... but a participle before the part is an adjective
    ("hold the cleaver by the cutting edge", "knife", ("blade",), "single"),
    # a grasp verb that is a part word is the verb ("grip the ...")
    ("grip the kettle by its spout", "kettle", ("spout",), "single"),
    # after a punctuation, a list without a verb goes on asking for parts
    ("hold the kettle with two hands: the handle in one and the spout in the other", "kettle",
     ("handle", "spout"), "dual"),
    ("hold the kettle by the handle; the spout is hot", "kettle", ("handle",), "single"),
    # session 19: a part the user says not to hold is not asked for; when it is the default
    # part, the body (or the one part left) is
    ("take my coffee cup, but not by its handle", "mug", ("body",), "single"),
    ("lift the flask, not at the cap please", "bottle", ("body",), "single"),
    ("pick up the knife and don't grab the sharp blade", "knife", ("handle",), "single"),
    ("get the teapot but keep away from the lid and the spout", "kettle", ("handle",), "single"),
    ("carry the platter from below, never by the handles", "tray", ("base",), "dual"),
    # ... a count of one over the target's own words
    ("lift just one of the stockpot's handles", "pot", ("handle",), "single"),
    # ... a dash between words is a pause; "the other ..." goes on with the list
    ("hold the kettle with both hands \u2013 one on the spout, the other gripping the handle", "kettle",
     ("spout", "handle"), "dual"),
    ("carry the frying pan two-handed - one hand on the handle, one under the body", "pan",
     ("handle", "body"), "dual"),
    # ... a verb or a courtesy word right after the object noun is no part
    ("saucepan - pick it up", "pan", ("handle",), "single"),
    ("mug plz", "mug", ("handle",), "single"),
    # ... a part word after a place word names a place
    ("fetch the keyboard from beneath the screen", "keyboard", ("base",), "dual"),
])
def test_parts_in_context(lex, text, obj, parts, mode):
    r = lex.parse(text)
    assert r.ok, r.message
    assert (r.object, r.parts, r.mode) == (obj, parts, mode), r.message


@pytest.mark.parametrize("text,obj", [
    ("hand me the spatula", "spatula"),
    ("could you hand over the bottle that is standing beside the bowl", "bottle"),
    ("please hand us the hammer next to the knife", "hammer"),
    ("with your right hand, take the mug next to the bowl", "mug"),
])
def test_hand_as_a_grasp_verb(lex, text, obj):
    """"hand me X" names the target; "hand" after a side, count or determiner is the noun."""
    r = lex.parse(text)
    assert r.ok and r.object == obj, r.message
    assert r.arm == ("right" if "right hand" in text else None)


@pytest.mark.parametrize("text,obj", [
    ("move the bowl next to the kettle onto the tray", "bowl"),       # "next to", "onto": references
    ("shift the spatula close to the pan over to the left", "spatula"),
])
def test_to_introduces_a_reference(lex, text, obj):
    r = lex.parse(text)
    assert r.ok and r.object == obj, r.message


def test_use_names_the_hands_not_the_object(lex):
    r = lex.parse("use both grippers on the stockpot, one per handle")
    assert r.ok and (r.object, r.mode) == ("pot", "dual"), r.message


def test_a_participle_before_an_unknown_noun_is_part_of_its_name(minilm):
    r = minilm.parse("pick up the folding chair")
    assert r.status == Status.UNKNOWN_OBJECT and "chair" in r.message, r.message


def test_no_grasp_verb_and_no_physical_thing_is_invalid(minilm):
    r = minilm.parse("how is the traffic this morning?")
    assert r.status == Status.INVALID_REQUEST and "physical" in r.message, r.message
    r = minilm.parse("grab the stapler")                  # a thing, with a grasp verb: unknown
    assert r.status == Status.UNKNOWN_OBJECT


def test_a_participle_after_the_object_is_no_part(lex):
    r = lex.parse("pick up the screwdriver resting on the tray")
    assert r.ok and (r.object, r.parts) == ("screwdriver", ("handle",)), r.message


def test_same_place_uses_the_part_name_only(lex):
    """A synonym of a part the category lacks is not re-read as another part ("tip" is one of
    shaft's words, but a knife's tip is not its handle)."""
    r = lex.parse("pick up the knife by the tip")
    assert r.status == Status.NO_PART
