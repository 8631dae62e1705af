"""Target selection among the recognised instances: category (open vocabulary through the
instruction parser's lexicon and MiniLM index), colour, position words.
Core module (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scenes.colours import COLOUR_RGB
from ..status import GraspNodesError, Status
from ..vocabulary import Vocabulary, load_vocabulary

POSITIONS = ("left", "right", "front", "back", "nearest", "middle", "farthest")
CANDIDATE_PROB = 0.25      # an instance is a candidate when p(category) >= this or it is the argmax
SYNONYM_THRESHOLD = 0.65   # a bare-phrase cosine this high to a synonym is accepted (as the parser does)
COLOUR_SHARE = 0.2         # an instance "is red" when >= this share of its points look red
TIE_MARGIN = 0.25          # two candidates closer than this in score are "equally good"
#: selection by elimination: when no instance is a candidate, an *unsure* one (its best guess
#: below UNSURE_TOP) whose p(category) is at least ELIMINATION_MIN_PROB and ELIMINATION_RATIO
#: times every other instance's is taken (the user says the object is there; the others are
#: confidently something else)
UNSURE_TOP = 0.5
ELIMINATION_MIN_PROB = 0.1
ELIMINATION_RATIO = 5.0


@dataclass(eq=False)
class Instance:
    """One recognised cluster. centroid (3,) base frame; rgb (3,) 0..255 median colour;
    category_probs (C,) over the vocabulary's categories."""
    centroid: np.ndarray
    rgb: np.ndarray
    category_probs: np.ndarray
    n_points: int
    rgb_samples: np.ndarray | None = None   # (K,3) 0..255, for the per-point colour vote

    def category(self, names) -> str:
        return names[int(np.argmax(self.category_probs))]


class ObjectMatcher:
    """Object word -> vocabulary category. Exact lexicon words first (synonyms, plurals,
    'teacup'), then the parser's WordNet hypernym rule, then its MiniLM phrase index with its
    threshold. Reuses an EmbeddedParser; nothing is duplicated."""

    def __init__(self, parser=None, vocab: Vocabulary | None = None, use_embeddings: bool = True):
        if parser is None:
            from ..parsing import EmbeddedParser
            parser = EmbeddedParser(vocabulary=vocab, use_embeddings=use_embeddings)
        self.parser = parser
        self.vocab = parser.vocab

    def resolve(self, word: str) -> tuple[str, float]:
        """-> (category, similarity in [0,1]); GraspNodesError(UNKNOWN_OBJECT) when no
        category is close enough."""
        from ..parsing import lexicon as L
        w = " ".join(L.tokenise(str(word)))
        if not w:
            raise GraspNodesError(Status.INVALID_REQUEST, "no object named")
        cat = self.parser.lexicon_category(w)
        if cat is not None:
            return cat, 1.0
        wn = self.parser.wordnet_category(w)
        if wn is not None:
            return wn[0], 0.8
        if not self.parser.use_embeddings:
            raise GraspNodesError(Status.UNKNOWN_OBJECT, f"unknown object '{word}'; known: "
                                  f"{', '.join(self.vocab.category_names)}")
        try:
            mixed, raw = self.parser.category_scores(w)      # the parser's own open-vocab scores
        except Exception as exc:   # noqa: BLE001 - embedder missing: say so, do not guess
            raise GraspNodesError(Status.UNKNOWN_OBJECT, f"unknown object '{word}' and the "
                                  f"embedding model is unavailable ({exc})") from exc
        ranked = sorted(mixed.items(), key=lambda kv: -kv[1])
        name, sim = ranked[0]
        raw_best = max(raw.items(), key=lambda kv: kv[1]) if raw else (name, 0.0)
        if sim < self.parser.object_threshold and raw_best[1] >= SYNONYM_THRESHOLD:
            name, sim = raw_best
        elif sim < self.parser.object_threshold:
            near = ", ".join(f"{n} ({s:.2f})" for n, s in ranked[:3])
            raise GraspNodesError(Status.UNKNOWN_OBJECT,
                                  f"unknown object '{word}'; nearest known categories: {near}")
        return name, float(sim)


SHADE_RANGE = (0.25, 1.15)   # plausible shading factors of a Lambertian surface in the renders
SHADE_PRIOR = 0.6            # typical shading of the visible object surfaces
SHADE_WEIGHT = 0.25          # how much a shading far from the prior costs


def _colour_table():
    names = [c for c in COLOUR_RGB if c != "gray"]
    return names, np.array([COLOUR_RGB[c] for c in names]) * 255.0


def colour_costs(rgb: np.ndarray) -> tuple[list[str], np.ndarray]:
    """(N,3) observed 0..255 colours -> (names, (N,K) costs): for every vocabulary colour the
    best shading s (clamped to SHADE_RANGE) fitting obs ~ s * albedo, cost = relative residual
    + SHADE_WEIGHT * |log(s / SHADE_PRIOR)|. Lighting changes the brightness, not the hue, so
    the hue decides chromatic colours and the clamped shading separates white/grey/black."""
    names, A = _colour_table()
    obs = np.atleast_2d(np.asarray(rgb, np.float64))
    s = np.clip(obs @ A.T / (A * A).sum(1), *SHADE_RANGE)                    # (N,K)
    res = np.linalg.norm(obs[:, None, :] - s[..., None] * A[None], axis=2)
    cost = res / (np.linalg.norm(obs, axis=1, keepdims=True) + 20.0) \
        + SHADE_WEIGHT * np.abs(np.log(s / SHADE_PRIOR))
    return names, cost


def colour_fractions(rgb_samples: np.ndarray) -> dict[str, float]:
    """Share of the samples (N,3) whose best colour is each vocabulary colour."""
    names, cost = colour_costs(rgb_samples)
    best = np.bincount(cost.argmin(1), minlength=len(names)) / max(len(cost), 1)
    return {n: float(b) for n, b in zip(names, best)}


def colour_name(rgb: np.ndarray, table_rgb: np.ndarray | None = None) -> tuple[str, dict]:
    """Best vocabulary colour of one observed colour (0..255) and every colour's cost.
    table_rgb is accepted for interface stability and unused (shading comes from the fit)."""
    names, cost = colour_costs(np.asarray(rgb, np.float64).reshape(1, 3))
    d = {n: float(c) for n, c in zip(names, cost[0])}
    return min(d, key=d.get), d


def instance_colour(inst: "Instance") -> tuple[str, dict]:
    """Dominant colour of an instance (per-sample vote when samples exist, else its median)."""
    if inst.rgb_samples is not None and len(inst.rgb_samples):
        fr = colour_fractions(inst.rgb_samples)
        return max(fr, key=fr.get), fr
    name, _ = colour_name(inst.rgb)
    return name, {name: 1.0}


def _describe(inst: Instance, names, table_rgb) -> str:
    c = instance_colour(inst)[0]
    x, y, _ = inst.centroid
    return f"{c} {inst.category(names)} at x={x:.2f} y={y:+.2f}"


def _by_elimination(instances: list[Instance], score: np.ndarray) -> list[int]:
    """[k] for the one unsure instance the category can only be (see UNSURE_TOP), else []."""
    k = int(np.argmax(score))
    others = np.delete(score, k)
    unsure = float(np.max(instances[k].category_probs)) < UNSURE_TOP
    if unsure and score[k] >= ELIMINATION_MIN_PROB and (not len(others) or score[k] >= ELIMINATION_RATIO * others.max()):
        return [k]
    return []


def select_target(instances: list[Instance], category: str | None, colour: str = "",
                  position: str = "", table_rgb=None, camera_xyz=None,
                  vocab: Vocabulary | None = None) -> int:
    """Index of the instance the request names. category None = any object.
    Raises GraspNodesError: UNKNOWN_OBJECT (not present; the message lists what is),
    AMBIGUOUS (two equally good matches, named), INVALID_REQUEST (unknown colour/position)."""
    vocab = vocab or load_vocabulary()
    names = list(vocab.category_names)
    colour = (colour or "").strip().lower()
    colour = "grey" if colour == "gray" else colour
    position = (position or "").strip().lower()
    if colour and colour not in COLOUR_RGB:
        raise GraspNodesError(Status.INVALID_REQUEST, f"unknown colour '{colour}'; known: "
                              f"{', '.join(c for c in COLOUR_RGB if c != 'gray')}")
    if position and position not in POSITIONS:
        raise GraspNodesError(Status.INVALID_REQUEST, f"unknown position '{position}'; known: "
                              f"{', '.join(POSITIONS)}")
    present = "; ".join(_describe(i, names, table_rgb) for i in instances) or "nothing"
    if not instances:
        raise GraspNodesError(Status.UNKNOWN_OBJECT, "no object found on the table")
    if category is not None:
        ci = names.index(category)
        score = np.array([i.category_probs[ci] for i in instances])
        cand = [k for k, i in enumerate(instances)
                if score[k] >= CANDIDATE_PROB or int(np.argmax(i.category_probs)) == ci]
        if not cand:
            cand = _by_elimination(instances, score)
        if not cand:
            raise GraspNodesError(Status.UNKNOWN_OBJECT, f"no {category} in view; present: {present}")
    else:
        score = np.ones(len(instances))
        cand = list(range(len(instances)))
    what = category or "object"
    if colour:
        # a multi-material object (a knife: silver blade, coloured handle) matches a colour
        # that covers a good share of it; the best share wins
        share = {k: instance_colour(instances[k])[1].get(colour, 0.0) for k in cand}
        best_share = max(share.values())
        keep = [k for k in cand if share[k] >= COLOUR_SHARE and share[k] >= best_share - 0.2]
        if not keep:
            raise GraspNodesError(Status.UNKNOWN_OBJECT, f"no {colour} {what} in view; present: {present}")
        cand = keep
    if len(cand) == 1:
        return cand[0]
    if position:
        c = np.array([instances[k].centroid for k in cand])
        if position == "left":
            key = -c[:, 1]
        elif position == "right":
            key = c[:, 1]
        elif position == "front":
            key = c[:, 0]
        elif position == "back":
            key = -c[:, 0]
        elif position in ("nearest", "farthest"):
            o = np.zeros(3) if camera_xyz is None else np.asarray(camera_xyz, float)
            key = np.linalg.norm(c - o, axis=1) * (1 if position == "nearest" else -1)
        else:                                     # middle: closest to the candidates' centre in y
            key = np.abs(c[:, 1] - np.median(c[:, 1]))
        order = np.argsort(key)
        if abs(key[order[1]] - key[order[0]]) < 0.02:
            raise GraspNodesError(Status.AMBIGUOUS, f"two {what}s are equally {position}: "
                                  f"{_describe(instances[cand[order[0]]], names, table_rgb)} and "
                                  f"{_describe(instances[cand[order[1]]], names, table_rgb)}")
        return cand[int(order[0])]
    s = np.array([score[k] for k in cand])
    order = np.argsort(-s)
    if s[order[0]] - s[order[1]] < TIE_MARGIN:
        listed = "; ".join(_describe(instances[cand[k]], names, table_rgb) for k in order[:3])
        raise GraspNodesError(Status.AMBIGUOUS, f"{len(cand)} {what}s match ({listed}); "
                              f"name a colour or a position (left/right/front/back/nearest)")
    return cand[int(order[0])]
