"""The offline default parser: a grammar/lexicon parser with sentence-embedding fallback.

Pipeline (docs/parser.md has the worked rules):
  validate -> tokenise/normalise -> spell-correct onto the lexicon -> arm/mode cues ->
  lexicon mentions (objects, parts, colours) -> target object = the object of the grasp verb
  (reference objects after prepositions, subordinate clauses and negations rank lower) ->
  unresolved noun phrases embedded and matched against the vocabulary -> parts, attributes,
  mode, arm, per-arm regions.
The embedder is only called for the few words the lexicon did not resolve, and every phrase
embedding is cached, so a typical call costs well under a millisecond.
"""
from __future__ import annotations

import logging
import time
import unicodedata
from dataclasses import dataclass, field

from ..status import Status
from ..textcheck import text_error
from ..vocabulary import Category, Vocabulary, load_vocabulary
from . import lexicon as L
from .embedding import CachedEmbedder, Embedder, MiniLMEmbedder, PhraseIndex
from .result import ParseResult, failure, regions_for

log = logging.getLogger(__name__)

# Thresholds chosen on benchmarks/data/parser_calibration.yaml (hand-written words disjoint
# from the evaluation set; ``python -m grasp_nodes.parsing.calibrate`` reruns the sweep).  The
# held-out evaluation split was not used.  Scores are "mixed" similarities: the mean of the best
# synonym cosine and the description cosine (docs/parser.md, "Unseen words").
OBJECT_THRESHOLD = 0.44
OBJECT_MARGIN = 0.06          # best category minus the runner-up
PART_THRESHOLD = 0.36
# raw synonym cosines at or above these are accepted as before (no description needed)
SYNONYM_OBJECT_THRESHOLD = 0.65
SYNONYM_PART_THRESHOLD = 0.55
# an unknown word ending in a category word ("stewpot") needs only this much similarity
COMPOUND_THRESHOLD = 0.40
# WordNet (docs/parser.md, "Unseen words"): an unknown noun whose artefact sense has a
# category word among its hypernyms within this many levels is read as that category
# ("teakettle" is a kind of kettle, "maul" a kind of hammer)
WORDNET_MAX_DEPTH = 2
WORDNET_VETO = True
# the query side: an unknown object phrase is embedded in these contexts and averaged
OBJECT_TEMPLATES = ("a {}", "pick up the {}")
PART_CONTEXT = "the {} of a {}"

_MODIFIER_SKIP = (L.DETERMINERS | L.FILLER_ADJ | L.PARTICLES | set(L.SIZE_WORDS)
                  | set(L.POSITION_WORDS) | {"me", "us", "you", "both", "two", "pair", "one", "of"})
_BOUNDARY_WORDS = frozenset({"and", "or", "then", "but", "after", "before", "once", "while",
                             "when", "until", "so", "because"})
#: words that start a clause of their own: a part named after one of them (or after a clause
#: punctuation) is mentioned, not asked for ("by its handle, the spout is hot"), unless a
#: part preposition introduces it again ("..., or by the spout")
_CLAUSE_STARTERS = frozenset({"because", "since", "as", "while", "though", "although", "so", "but", "mind",
                              "careful", "watch"})
#: words that make the words after a clause punctuation a clause of their own ("the spout is
#: hot"): copulas, auxiliaries and the states a part is warned about
_PREDICATE_WORDS = frozenset("""is are was were be been being am isnt arent wasnt seems looks feels gets
can could will would may might should must has have had does did dont cant wont hot sharp greasy wet
slippery fragile loose broken cracked dirty sticky warm burning""".split())
#: counts that name one instance of a (repeated) part: "by one handle", "by either handle"
_ONE_WORDS = frozenset({"one", "single", "either", "a", "an"})


#: words before "hand" that make it the noun ("your left hand", "one hand on the lid")
_HAND_NOUN_BEFORE = frozenset({"your", "my", "his", "her", "their", "our", "one", "left", "right", "other",
                               "each", "both", "free", "a", "an", "the", "two", "either", "single", "same"})
#: words before a relational word that make it where a hand goes ("one under the body")
_HAND_PLACERS = frozenset({"one", "other", "hand", "hands", "arm", "arms", "gripper", "grippers", "palm",
                           "fingers", "it", "them", "both"})
_HAND_OBJECTS = frozenset({"me", "us", "him", "her", "them", "it", "over"})


def _grasp_verb(t: list[str], i: int) -> str | None:
    """The grasp verb token ``t[i]`` inflects, or None. "handle" and "grip" are verbs only
    before a determiner ("grip the mug", not "grip first"); "hand" only before its object or
    a determiner and not after a determiner, a count or a side ("hand me the mug", not "with
    your left hand, lift ...")."""
    lemma = L.verb_lemma(t[i], L.GRASP_VERBS)
    nxt = t[i + 1] if i + 1 < len(t) else ""
    if lemma in ("handle", "grip") and nxt and nxt not in L.DETERMINERS:
        return None
    if lemma == "hand" and (nxt not in L.DETERMINERS and nxt not in _HAND_OBJECTS
                            or (i > 0 and t[i - 1] in _HAND_NOUN_BEFORE)):
        return None
    return lemma


@dataclass
class Mention:
    start: int
    end: int                      # exclusive token index
    surface: str
    cats: tuple[str, ...] = ()
    parts: tuple[str, ...] = ()
    colour: str | None = None
    plural: bool = False
    corrected: bool = False

    @property
    def is_cat(self) -> bool:
        return bool(self.cats)

    @property
    def is_part(self) -> bool:
        return bool(self.parts)


@dataclass
class _Ctx:
    text: str
    raw: list[str]                # tokens as typed
    toks: list[str]               # tokens after spelling correction
    corrections: list[L.Correction] = field(default_factory=list)
    consumed: set[int] = field(default_factory=set)   # tokens used by arm/position cues
    notes: list[str] = field(default_factory=list)
    confidence: float = 1.0
    one_instance: bool = False    # a count named one instance of a part ("by one handle")
    avoided: set = field(default_factory=set)   # parts the user said not to hold ("not by the handle")


class EmbeddedParser:
    """Offline instruction parser; ``parse(text)`` never raises (bad input -> a status)."""

    name = "embedded"

    def __init__(self, vocabulary: Vocabulary | None = None, embedder: Embedder | None = None, *,
                 object_threshold: float = OBJECT_THRESHOLD, part_threshold: float = PART_THRESHOLD,
                 max_chars: int = 500, cache_dir=None, use_embeddings: bool = True,
                 use_wordnet: bool = True, wordnet_dir=None):
        if not 0.0 < object_threshold <= 1.0 or not 0.0 < part_threshold <= 1.0:
            raise ValueError("similarity thresholds must lie in (0, 1]")
        if max_chars < 1:
            raise ValueError("max_chars must be positive")
        self.vocab = vocabulary or load_vocabulary()
        self.object_threshold = float(object_threshold)
        self.part_threshold = float(part_threshold)
        self.object_margin = OBJECT_MARGIN
        self.max_chars = int(max_chars)
        self.use_embeddings = bool(use_embeddings)
        self.use_wordnet = bool(use_wordnet)
        self.wordnet_max_depth = WORDNET_MAX_DEPTH
        self._wordnet_dir = wordnet_dir
        self._wordnet = None
        self._wordnet_loaded = False
        self._raw_embedder = embedder
        self._embedder: CachedEmbedder | None = None
        self._cache_dir = cache_dir
        self._cat_index: PhraseIndex | None = None
        self._part_index: PhraseIndex | None = None
        self._cat_desc_index: PhraseIndex | None = None
        self._part_desc_index: PhraseIndex | None = None
        self._embed_error: str | None = None
        self._build_lexicon()

    # ------------------------------------------------------------------ set-up
    def _build_lexicon(self):
        v = self.vocab
        table: dict[tuple[str, ...], dict] = {}

        def add(phrase: str, kind: str, name: str):
            toks = tuple(L.tokenise(phrase))
            if not toks:
                return
            keys = {toks}
            if len(toks) > 1:
                keys.add(("".join(toks),))          # "tea cup" also as "teacup"
            for k in keys:
                e = table.setdefault(k, {"cats": [], "parts": [], "colour": None})
                if kind == "colour":
                    e["colour"] = name
                elif name not in e[kind]:
                    e[kind].append(name)

        for cat in v.categories.values():
            for s in (cat.name, *cat.synonyms):
                add(s, "cats", cat.name)
        for part, syns in v.part_synonyms.items():
            for s in (part, *syns):
                add(s, "parts", part)
        for c in v.colours:
            add(c, "colour", "grey" if c == "gray" else c)
        self._table = table
        self._max_n = max(len(k) for k in table)
        cue_words = {w for ph in L.DUAL_PHRASES + L.SINGLE_PHRASES for w in ph}
        targets = {w for k in table for w in k} | L.GRASP_VERBS | cue_words | set(L.ARM_NOUNS) \
            | set(L.SIZE_WORDS) | set(L.POSITION_WORDS) | {"please", "could", "handles"}
        self._function_words = (L.DETERMINERS | L.PRONOUNS | L.POLITE | L.RELATIONAL | L.NEGATORS
                                | L.GRASP_VERBS | L.OTHER_VERBS | L.PARTICLES | cue_words
                                | L.ARM_NOUNS | set(L.SIZE_WORDS) | set(L.POSITION_WORDS)
                                | L.FILLER_ADJ | L.SUBORDINATORS | L.PART_PREPS | _BOUNDARY_WORDS)
        self._dictionary = L.english_words() | self._function_words
        if self.wordnet is not None:          # attested WordNet words are real words too
            self._dictionary = self._dictionary | self.wordnet.common_words
        priority = {w: 0 for k, e in table.items() if e["cats"] for w in k}
        for k, e in table.items():
            if e["parts"]:
                for w in k:
                    priority.setdefault(w, 1)
        self._speller = L.SpellCorrector(targets, self._dictionary, priority)
        self._cat_words = {k[0] for k, e in table.items() if e["cats"] and len(k) == 1}
        self._part_words = {}
        for k, e in table.items():
            if e["parts"] and len(k) == 1:
                for p in e["parts"]:
                    self._part_words.setdefault(p, set()).add(k[0])
        self._part_words_all = frozenset(w for ws in self._part_words.values() for w in ws)

    @property
    def embedder(self) -> CachedEmbedder:
        if self._embedder is None:
            raw = self._raw_embedder if self._raw_embedder is not None else MiniLMEmbedder()
            self._embedder = CachedEmbedder(raw, cache_dir=self._cache_dir)
        return self._embedder

    def _indices(self) -> tuple[PhraseIndex, PhraseIndex]:
        if self._cat_index is None:
            phrases, labels = [], []
            for cat in self.vocab.categories.values():
                for s in dict.fromkeys((cat.name, *cat.synonyms)):
                    phrases.append(s)
                    labels.append(cat.name)
            pphr, plab = [], []
            for part, syns in self.vocab.part_synonyms.items():
                for s in dict.fromkeys((part, *syns)):
                    pphr.append(s)
                    plab.append(part)
            dphr, dlab = [], []
            for cat in self.vocab.categories.values():
                if getattr(cat, "description", None):
                    dphr.append(cat.description)
                    dlab.append(cat.name)
            pdesc = getattr(self.vocab, "part_descriptions", None) or {}
            pdphr = [pdesc[p] for p in self.vocab.part_synonyms if pdesc.get(p)]
            pdlab = [p for p in self.vocab.part_synonyms if pdesc.get(p)]
            part_index = self.embedder.index(pphr, plab)
            self._cat_desc_index = self.embedder.index(dphr, dlab) if dphr else None
            self._part_desc_index = self.embedder.index(pdphr, pdlab) if pdphr else None
            self._part_index = part_index
            self._cat_index = self.embedder.index(phrases, labels)   # set last: the "built" flag
        return self._cat_index, self._part_index

    def _template_vector(self, phrase: str):
        import numpy as np
        v = self.embedder.encode([t.format(phrase) for t in OBJECT_TEMPLATES]).mean(axis=0)
        return v / max(float(np.linalg.norm(v)), 1e-12)

    def category_scores(self, phrase: str, head: str | None = None) -> tuple[dict, dict]:
        """(mixed, raw) similarity of an unknown object phrase to every category.

        raw = best cosine of the bare phrase (or its head word) to a category's synonyms, as in
        earlier versions; mixed = mean of the best synonym cosine and the description cosine of
        the phrase embedded in ``OBJECT_TEMPLATES`` (averaged); categories without a
        description score their synonym cosine only."""
        cat_index, _ = self._indices()
        queries = [phrase] + ([head] if head and head != phrase else [])
        raw: dict[str, float] = {}
        for v in self.embedder.encode(queries):
            for k, sc in cat_index.scores(v).items():
                raw[k] = max(raw.get(k, -1.0), sc)
        q = self._template_vector(phrase)
        syn = cat_index.scores(q)
        desc = self._cat_desc_index.scores(q) if self._cat_desc_index is not None else {}
        mixed = {k: (0.5 * syn[k] + 0.5 * desc[k]) if k in desc else syn[k] for k in syn}
        return mixed, raw

    def part_scores(self, phrase: str, cat: Category) -> tuple[dict, dict]:
        """(mixed, raw) similarity of a part phrase to the parts of ``cat``: raw = best cosine to
        the part's synonyms; mixed = mean of that and the cosine between "the <phrase> of a
        <category>" and the part's description."""
        _, part_index = self._indices()
        v, vc = self.embedder.encode([phrase, PART_CONTEXT.format(phrase, cat.name)])
        raw = part_index.scores(v, allowed=cat.parts)
        desc = (self._part_desc_index.scores(vc, allowed=cat.parts)
                if self._part_desc_index is not None else {})
        mixed = {k: (0.5 * raw[k] + 0.5 * desc[k]) if k in desc else raw[k] for k in raw}
        return mixed, raw

    def warm_up(self) -> None:
        """Load the embedder and the vocabulary embeddings now (a ROS node calls this at start;
        WordNet is already loaded by the constructor, for the spelling dictionary)."""
        if self.use_embeddings:
            self._indices()
            self.embedder.encode(["warm up"])

    # ------------------------------------------------------------------ public
    def parse(self, text) -> ParseResult:
        try:
            return self._parse(text)
        except Exception as exc:   # a parser bug must not kill a service callback
            log.exception("instruction parser failed")
            return failure(Status.INTERNAL, f"parser error: {type(exc).__name__}: {exc}")

    # ------------------------------------------------------------------ stages
    def _validate(self, text) -> str | ParseResult:
        why = text_error(text, "instruction", self.max_chars, whitespace=True)
        if why is not None:
            return failure(Status.INVALID_REQUEST, why)
        text = "".join(c for c in text if unicodedata.category(c) != "Cf")
        if not text.strip():
            return failure(Status.INVALID_REQUEST, "empty instruction")
        letters = [c for c in text if c.isalpha()]
        if not letters:
            return failure(Status.INVALID_REQUEST, "instruction contains no words")
        folded = [c for c in unicodedata.normalize("NFKD", "".join(letters)) if c.isalpha()]
        non_latin = sum(1 for c in folded if not c.isascii())
        if non_latin > 0.3 * len(folded):
            return failure(Status.INVALID_REQUEST,
                           "instruction does not look like English (mostly non-Latin script)")
        return text

    def _parse(self, text) -> ParseResult:
        checked = self._validate(text)
        if isinstance(checked, ParseResult):
            return checked
        raw = L.tokenise(checked)
        if not any(t.isalpha() for t in raw):
            return failure(Status.INVALID_REQUEST, "instruction contains no words")
        ctx = _Ctx(checked, raw, list(raw))
        colours = {w for k, e in self._table.items() if e["colour"] for w in k}
        for i, t in enumerate(raw):
            if self._is_compound(t):
                continue                 # "saucepot" = sauce + pot, not a typo of "saucepan"
            c = self._speller.correct(t)
            if c is not None and c.corrected in colours and not (
                    i + 1 < len(raw) and raw[i + 1].isalpha() and raw[i + 1] not in self._function_words):
                continue                 # a colour cannot head a noun phrase: "the salver" != silver
            if c is not None:
                ctx.toks[i] = c.corrected
                ctx.corrections.append(c)
        arm, mode_cue = self._arm_and_mode_cues(ctx)
        mentions = self._mentions(ctx)
        target = self._select_target(ctx, mentions)
        if isinstance(target, ParseResult):
            return target
        cat_name, phrase, tmention, tconf = target
        ctx.confidence = min(ctx.confidence, tconf)
        cat = self.vocab.categories[cat_name]
        parts = self._parts(ctx, mentions, cat, tmention)
        if isinstance(parts, ParseResult):
            return parts.replace(object=cat.name, object_phrase=phrase)
        return self._assemble(ctx, cat, phrase, tmention, mentions, parts, arm, mode_cue)

    # -- cues ---------------------------------------------------------------
    def _arm_and_mode_cues(self, ctx: _Ctx) -> tuple[str | None, str | None]:
        t = ctx.toks
        arms = set()
        for i, w in enumerate(t):
            if w not in ("left", "right"):
                continue
            nxt = t[i + 1] if i + 1 < len(t) else ""
            nxt2 = t[i + 2] if i + 2 < len(t) else ""
            prev = t[i - 1] if i > 0 else ""
            if nxt in ("side", "sides") or (nxt == "hand" and nxt2 in ("side", "sides")):
                ctx.consumed.update({i + 1} | ({i + 2} if nxt == "hand" else set()))
                continue                              # "left side": a position, not an arm
            if nxt in L.ARM_NOUNS or (prev == "your" and nxt not in self._table):
                arms.add(w)
                ctx.consumed.update({i, i + 1} if nxt in L.ARM_NOUNS else {i})
        dual = self._find_phrases(t, L.DUAL_PHRASES)
        single = self._find_phrases(t, L.SINGLE_PHRASES)
        if len(arms) == 2 or (single and "other" in t):   # "one hand on X and the other on Y"
            dual, single = True, False
        mode = "dual" if dual else "single" if single else None
        arm = arms.pop() if len(arms) == 1 and mode != "dual" else None
        if arm is not None and mode is None:
            mode = "single"
        return arm, mode

    @staticmethod
    def _find_phrases(toks: list[str], phrases) -> bool:
        for ph in phrases:
            n = len(ph)
            for i in range(len(toks) - n + 1):
                if tuple(toks[i:i + n]) == ph:
                    # "just one" / "only one" / "a single" must be followed by an arm noun
                    if ph in (("just", "one"), ("only", "one"), ("a", "single")):
                        nxt = toks[i + n] if i + n < len(toks) else ""
                        if nxt not in L.ARM_NOUNS:
                            continue
                    return True
        return False

    # -- mentions -----------------------------------------------------------
    def _lookup(self, key: tuple[str, ...]) -> tuple[dict | None, bool]:
        e = self._table.get(key)
        if e is not None:
            return e, False
        s = L.singular(key[-1])
        if s:
            e = self._table.get(key[:-1] + (s,))
            if e is not None:
                return e, True
        return None, False

    def _mentions(self, ctx: _Ctx) -> list[Mention]:
        t, out, i = ctx.toks, [], 0
        corrected = {c.corrected for c in ctx.corrections}
        while i < len(t):
            if i in ctx.consumed or not t[i].isalpha():
                i += 1
                continue
            hit = None
            for n in range(min(self._max_n, len(t) - i), 0, -1):
                if any(j in ctx.consumed for j in range(i, i + n)):
                    continue
                e, plural = self._lookup(tuple(t[i:i + n]))
                if e is not None:
                    hit = (n, e, plural)
                    break
            if hit is None:
                i += 1
                continue
            n, e, plural = hit
            out.append(Mention(i, i + n, " ".join(ctx.raw[i:i + n]), tuple(e["cats"]),
                               tuple(e["parts"]), e["colour"], plural,
                               any(t[j] in corrected and t[j] != ctx.raw[j] for j in range(i, i + n))))
            i += n
        return out

    # -- target selection ---------------------------------------------------
    def _is_content(self, tok: str) -> bool:
        return (tok.isalpha() and len(tok) > 1 and tok not in self._function_words
                and not tok.endswith("ly") and L.verb_lemma(tok, L.GRASP_VERBS | L.OTHER_VERBS) is None)

    def _is_noun(self, tok: str) -> bool:
        """Content word, or a verb-like word in a noun slot ("by its grip")."""
        return self._is_content(tok) or (
            tok.isalpha() and L.verb_lemma(tok, L.GRASP_VERBS | L.OTHER_VERBS) == tok
            and tok not in L.POLITE and tok not in L.PART_PREPS)

    def _role(self, ctx: _Ctx, start: int, mentions: list[Mention], depth: int = 0) -> tuple[str, int]:
        """Why the noun phrase ending before ``start`` is there: walk left over its modifiers."""
        t = ctx.toks
        by_end = {m.end: m for m in mentions}
        j, unknown = start - 1, 0
        while j >= 0:
            w = t[j]
            if w in L.CLAUSE_PUNCT:
                return "bare", j
            if w == "of" and j > 0:
                prev = t[j - 1]
                owner = by_end.get(j)
                if owner is not None and owner.is_part and not owner.is_cat and depth < 2:
                    return self._role(ctx, owner.start, mentions, depth + 1)[0], j
                if prev in ("instead", "rather"):
                    return "negated", j
                if prev in L.POSITION_WORDS or prev in ("side", "front", "top", "behind"):
                    return "relational", j
                j -= 1
                continue
            lemma = _grasp_verb(t, j)
            if lemma is not None:
                back = self._window(t, j, 3)
                if any(b in L.NEGATORS or b in ("dont", "cant", "wont") for b in back):
                    return "negated", j
                if any(b in L.SUBORDINATORS for b in back):
                    return "subordinate", j
                return "verb", j
            if L.verb_lemma(w, L.OTHER_VERBS) is not None:
                back = self._window(t, j, 2)
                if any(b in L.NEGATORS or b in ("dont",) for b in back):
                    return "negated", j
                return "other_verb", j
            if w in L.NEGATORS or w in ("dont", "cant", "wont"):
                return "negated", j
            if w == "over" and j > 0 and _grasp_verb(t, j - 1) is not None:
                j -= 1                            # "hand over the bottle": a particle
                continue
            if w in L.RELATIONAL or w in L.SUBORDINATORS or w == "to":
                return "relational", j            # ("next to the laptop", "over to the shelf")
            if w in ("and", "or", "nor"):
                return "coord", j
            if w in _MODIFIER_SKIP or w in L.POSITION_WORDS or (j in by_end and by_end[j].colour):
                j -= 1
                continue
            if j in ctx.consumed:
                j -= 1
                continue
            if self._is_content(w) and unknown < 3 and w not in self._table:
                unknown += 1
                j -= 1
                continue
            return "bare", j
        return "bare", -1

    @staticmethod
    def _window(t: list[str], j: int, n: int) -> list[str]:
        """Up to n tokens before index j, not crossing clause punctuation."""
        out = []
        for b in reversed(t[max(0, j - n):j]):
            if b in L.CLAUSE_PUNCT:
                break
            out.append(b)
        return out

    _SCORES = {"verb": 3, "bare": 2, "subordinate": 1, "other_verb": 1, "relational": 0,
               "negated": -1}

    def _score(self, ctx, m: Mention, mentions) -> tuple[int, str]:
        role, j = self._role(ctx, m.start, mentions)
        seen = 0
        while role == "coord" and seen < 4:       # "the mug and the bowl": inherit the role
            prev = [p for p in mentions if p.end <= j and p.is_cat]
            if not prev:
                role = "bare"
                break
            role, j = self._role(ctx, prev[-1].start, mentions)
            seen += 1
        return self._SCORES.get(role, 2), role

    def _verb_slot(self, ctx: _Ctx, mentions: list[Mention]) -> tuple[int, int] | None:
        """The unresolved noun phrase in the object slot of the main grasp verb (or, with no
        verb, the first run of content words), as a token span; None when there is none."""
        t = ctx.toks
        covered = {j for m in mentions for j in range(m.start, m.end)}
        starts = []
        for i, w in enumerate(t):
            if _grasp_verb(t, i) is None:
                continue
            back = self._window(t, i, 3)
            if any(b in L.NEGATORS or b in L.SUBORDINATORS or b == "dont" for b in back):
                continue
            starts.append(i + 1)
        if not starts:
            starts = [0]
        for s in starts:
            j = s
            while j < len(t) and (t[j] in _MODIFIER_SKIP or t[j] in L.POLITE
                                  or (j in covered and any(m.start == j and m.colour for m in mentions))):
                if t[j] in L.CLAUSE_PUNCT:
                    break
                j += 1
            k = j
            while k < len(t) and k - j < 3 and k not in covered and k not in ctx.consumed \
                    and (self._is_content(t[k]) or self._participle_modifier(t, k, covered)):
                k += 1
            if k > j:
                # a run that runs into an object mention is that mention's modifier
                nxt = next((m for m in mentions if m.start == k), None)
                if nxt is not None and nxt.is_cat:
                    continue
                return j, k
        return None

    def _participle_modifier(self, t: list[str], k: int, covered) -> bool:
        """An -ing/-ed word before a content word in a noun phrase ("the cutting board")."""
        return (len(t[k]) > 4 and t[k].endswith(("ing", "ed")) and t[k] not in self._function_words
                and t[k] not in L.PRONOUNS and k + 1 < len(t) and k + 1 not in covered
                and self._is_content(t[k + 1]))

    def _select_target(self, ctx: _Ctx, mentions: list[Mention]):
        cats = [m for m in mentions if m.is_cat]
        # a word that names both an object and a part ("blade") is a part when it follows a
        # part preposition or another object word
        resolved = []
        for m in cats:
            if m.is_part and m.start > 0:
                prev = ctx.toks[m.start - 1]
                prev2 = ctx.toks[m.start - 2] if m.start > 1 else ""
                after_obj = any(o.end == m.start and o.is_cat and o is not m for o in cats)
                same_cat = any(o is not m and not o.is_part and o.cats[:1] == m.cats[:1] for o in cats)
                if after_obj or same_cat or prev in L.PART_PREPS or prev in ("its", "their") \
                        or (prev in L.DETERMINERS and prev2 in L.PART_PREPS):
                    if any(o is not m and not o.is_part for o in cats):
                        m.cats = ()
                        continue
            resolved.append(m)
        scored = [(self._score(ctx, m, mentions), m) for m in resolved]
        best = max((s[0] for s, _ in scored), default=None)
        slot = None
        if best is None or best < 3:
            slot = self._verb_slot(ctx, mentions)
        if slot is not None and (best is None or best <= 0 or self._slot_is_verb_object(ctx, slot)):
            return self._embed_target(ctx, slot)
        if best is None or best < 0:
            if any(m.is_part for m in mentions):
                names = ", ".join(dict.fromkeys(m.surface for m in mentions if m.is_part))
                return failure(Status.INVALID_REQUEST,
                               f"instruction names a part ({names}) but no object to grasp")
            if best is not None:
                return failure(Status.INVALID_REQUEST, "every object in the instruction is negated; "
                               "nothing to grasp")
            if self._looks_foreign(ctx):
                return failure(Status.INVALID_REQUEST, "instruction does not look like English")
            return failure(Status.INVALID_REQUEST, "instruction names no object to grasp")
        top = [m for (s, _), m in scored if s == best]
        names = list(dict.fromkeys(c for m in top for c in m.cats[:1]))
        if len(names) > 1:
            return failure(Status.AMBIGUOUS,
                           f"instruction names several target objects ({', '.join(names)}); "
                           "name one object per request",
                           confidence=0.5)
        m = top[0]
        if best == 0 and len(resolved) >= 1:
            ctx.notes.append("target inferred from a reference phrase")
            ctx.confidence = min(ctx.confidence, 0.6)
        conf = 0.85 if m.corrected else 1.0
        if m.corrected:
            ctx.notes.append("corrected " + ", ".join(f"'{c.original}'->'{c.corrected}'"
                                                      for c in ctx.corrections))
        return m.cats[0], m.surface, m, conf

    def _is_compound(self, tok: str) -> bool:
        """An unknown token made of a dictionary word and a category word ("saucepot")."""
        if (tok,) in self._table or tok in self._dictionary:
            return False
        for key, e in self._table.items():
            if len(key) == 1 and e["cats"] and len(key[0]) >= 3 and tok.endswith(key[0]):
                rest = tok[:-len(key[0])]
                if len(rest) >= 3 and rest in L.english_words():
                    return True
        return False

    def _compound_head(self, tok: str) -> str | None:
        """The category whose single-word name ends ``tok`` (at least 3 letters left over)."""
        best = None
        for key, e in self._table.items():
            if len(key) == 1 and e["cats"] and len(key[0]) >= 3 and tok.endswith(key[0]) \
                    and len(tok) - len(key[0]) >= 3:
                if best is None or len(key[0]) > len(best[0]):
                    best = (key[0], e["cats"][0])
        return best[1] if best else None

    def _slot_is_verb_object(self, ctx, slot) -> bool:
        s = slot[0] - 1
        while s >= 0 and (ctx.toks[s] in _MODIFIER_SKIP or ctx.toks[s] in L.POLITE):
            s -= 1
        return s >= 0 and _grasp_verb(ctx.toks, s) is not None

    def _looks_foreign(self, ctx: _Ctx) -> bool:
        words = [w for w in ctx.raw if w.isalpha()]
        foreign = sum(1 for w in words if w in L.FOREIGN_FUNCTION_WORDS)
        if foreign >= 2 and not any(w in L.ENGLISH_FUNCTION_WORDS for w in words):
            return True
        if len(self._dictionary) < 1000:
            return False
        known = sum(1 for w in words if w in self._dictionary or (L.singular(w) or "") in self._dictionary)
        return bool(words) and known < 0.5 * len(words)

    def lexicon_category(self, phrase: str) -> str | None:
        """The category a lexicon phrase names ("tea cups" -> mug), None if it is not one."""
        toks = tuple(L.tokenise(str(phrase)))
        if not toks:
            return None
        for key in (toks, tuple(L.singular(t) or t for t in toks), ("".join(toks),)):
            e = self._table.get(key)
            if e and e["cats"]:
                return e["cats"][0]
        return None

    def wordnet_category(self, phrase: str) -> tuple[str, str] | None:
        """(category, hypernym) when WordNet files ``phrase`` under a category word within
        ``wordnet_max_depth`` levels (the parser's rule for unknown object words), else None."""
        senses = self._artefact_senses(str(phrase))
        hit = self._wordnet_category(senses, set(self.vocab.categories))
        return None if hit is None else (hit[0], hit[3])

    @property
    def wordnet(self):
        """The WordNet noun database (grasp_nodes.parsing.wordnet), None when not installed."""
        if not self._wordnet_loaded:
            self._wordnet_loaded = True
            if self.use_wordnet:
                from . import wordnet
                self._wordnet = wordnet.load(self._wordnet_dir)
                if self._wordnet is None:
                    log.warning("WordNet noun database not found (Debian package wordnet-base); "
                                "unknown object words are matched by embeddings only")
        return self._wordnet

    def _no_thing(self, ctx: _Ctx, phrase: str) -> bool:
        """No grasp verb in the instruction and WordNet knows ``phrase`` (or its last word) only
        as something that is not a physical entity ("what's the weather like today?")."""
        wn = self.wordnet
        if wn is None or any(_grasp_verb(ctx.toks, i) is not None for i in range(len(ctx.toks))):
            return False
        words = phrase.lower().split()
        for q in dict.fromkeys([" ".join(words), words[-1] if words else ""]):
            ss = wn.senses(q)
            if ss:
                return not any(any("physical_entity" in h for _, h in x.hypernyms) for x in ss)
        return False

    def _artefact_senses(self, phrase: str):
        """WordNet artefact senses of ``phrase`` (or of its last word), most frequent first."""
        wn = self.wordnet
        if wn is None:
            return []
        words = phrase.lower().split()
        for q in dict.fromkeys([" ".join(words), words[-1] if words else ""]):
            ss = [s for s in wn.senses(q) if any("artifact" in h for _, h in s.hypernyms)]
            if ss:
                return ss
        return []

    def _wordnet_category(self, senses, allowed: set[str]):
        """(category, depth, sense, hypernym lemma) of the nearest category word among the
        hypernyms of the most frequent artefact sense that has one within
        ``wordnet_max_depth``, else None."""
        for sense in senses:
            for depth, lemmas in sense.hypernyms:
                if depth > self.wordnet_max_depth:
                    break
                for lemma in lemmas:
                    e, _ = self._lookup(tuple(L.tokenise(lemma)))
                    cats = [c for c in (e or {}).get("cats", []) if c in allowed]
                    if cats:
                        return cats[0], depth, sense, lemma
        return None

    def _embed_target(self, ctx: _Ctx, slot: tuple[int, int]):
        phrase = " ".join(ctx.raw[slot[0]:slot[1]])
        if self._looks_foreign(ctx):
            return failure(Status.INVALID_REQUEST, "instruction does not look like English",
                           object_phrase=phrase)
        if slot[1] - slot[0] == 1 and not self._is_compound(ctx.toks[slot[0]]):
            # an object noun is expected here ("bowel" -> bowl)
            c = self._speller.correct(ctx.toks[slot[0]], candidates=self._cat_words,
                                      use_dictionary=False)
            if c is not None:
                name = self._table[(c.corrected,)]["cats"][0]
                ctx.notes.append(f"corrected '{c.original}'->'{c.corrected}'")
                return name, phrase, Mention(slot[0], slot[1], phrase, (name,)), 0.8
        if self._no_thing(ctx, phrase):
            return failure(Status.INVALID_REQUEST, f"instruction names no object to grasp ('{phrase}' "
                           "is no physical thing in WordNet, and no grasp verb asks for it)", object_phrase=phrase)
        allowed = self._categories_with_named_parts(ctx, slot)
        senses = self._artefact_senses(phrase)
        hit = self._wordnet_category(senses, allowed)
        if hit is not None and not self.use_embeddings:
            return self._wordnet_accept(ctx, slot, phrase, hit)
        if not self.use_embeddings:
            return failure(Status.UNKNOWN_OBJECT, f"unknown object '{phrase}' (embeddings disabled); "
                           f"known: {', '.join(self.vocab.category_names)}", object_phrase=phrase)
        try:
            head_word = ctx.raw[slot[1] - 1] if slot[1] - slot[0] > 1 else None
            mixed, raw = self.category_scores(phrase, head_word)
        except Exception as exc:   # embedder unavailable: say so, do not guess
            self._embed_error = f"{type(exc).__name__}: {exc}"
            log.warning(f"embedding unavailable: {self._embed_error}")
            return failure(Status.UNKNOWN_OBJECT, f"unknown object '{phrase}' and the embedding "
                           f"model is unavailable ({self._embed_error})", object_phrase=phrase)
        # context: a part named for the target must be a part of the category ("by its blade")
        scores = {k: v for k, v in mixed.items() if k in allowed} or mixed
        ranked = sorted(scores.items(), key=lambda kv: -kv[1])
        name, sim = ranked[0]
        margin = sim - (ranked[1][1] if len(ranked) > 1 else 0.0)
        raw_ranked = sorted(((k, v) for k, v in raw.items() if k in scores), key=lambda kv: -kv[1])
        accept = sim >= self.object_threshold and margin >= self.object_margin
        near_synonym = bool(raw_ranked) and raw_ranked[0][1] >= SYNONYM_OBJECT_THRESHOLD
        if not accept and near_synonym:
            name, sim, accept = raw_ranked[0][0], raw_ranked[0][1], True   # a near-synonym
        if hit is not None and (not near_synonym or hit[1] == 1):
            # what the word IS (a hypernym) outweighs what its vector is near
            return self._wordnet_accept(ctx, slot, phrase, hit)
        if WORDNET_VETO and hit is None and senses and accept and not near_synonym \
                and self.wordnet is not None and self.wordnet.senses(phrase.lower()):
            # WordNet knows the word as an artefact and files it under no category: what it is
            # outweighs what its vector is near ("scissors" are an edge tool, not a knife); only
            # for the whole phrase, not its last word's senses ("serving board": a board)
            kinds = ", ".join(dict.fromkeys(l for d, ls in senses[0].hypernyms if d == 1 for l in ls[:1]))
            return failure(Status.UNKNOWN_OBJECT,
                           f"unknown object '{phrase}': a kind of {kinds} in WordNet, none of the "
                           f"categories (the nearest by embedding: {name} {sim:.2f})",
                           object_phrase=phrase, confidence=float(max(sim, 0.0)))
        head = self._compound_head(ctx.toks[slot[1] - 1])
        if not accept and head is not None and head in scores and scores[head] >= COMPOUND_THRESHOLD \
                and scores[head] >= sim - self.object_margin:
            # English compounds are head-final: "stewpot" is a pot, "sledgehammer" a hammer;
            # unless the embedding clearly prefers another category
            ctx.notes.append(f"'{phrase}' read as a compound of '{head}' ({scores[head]:.2f})")
            m = Mention(slot[0], slot[1], phrase, (head,))
            return head, phrase, m, min(0.7, float(scores[head]) + 0.1)
        if not accept:
            near = ", ".join(f"{n} ({s:.2f})" for n, s in ranked[:3])
            return failure(Status.UNKNOWN_OBJECT,
                           f"unknown object '{phrase}'; nearest known categories: {near}",
                           object_phrase=phrase, confidence=float(max(sim, 0.0)))
        ctx.notes.append(f"'{phrase}' matched {name} by embedding ({sim:.2f}, margin {margin:.2f})")
        m = Mention(slot[0], slot[1], phrase, (name,))
        # confidence: 0.6 at the threshold, rising with the similarity (at most 0.95)
        return name, phrase, m, float(min(0.95, 0.6 + max(0.0, sim - self.object_threshold)))

    def _wordnet_accept(self, ctx: _Ctx, slot, phrase: str, hit):
        name, depth, sense, kind = hit
        ctx.notes.append(f"'{phrase}' is a kind of {kind} in WordNet ({sense.gloss.split(';')[0]}) -> {name}")
        m = Mention(slot[0], slot[1], phrase, (name,))
        return name, phrase, m, 0.85 if depth == 1 else 0.75

    def _categories_with_named_parts(self, ctx: _Ctx, slot: tuple[int, int]) -> set[str]:
        """Categories that have the lexicon part(s) named after the object slot ("by its blade")."""
        t = ctx.toks
        cats = set(self.vocab.categories)
        for i in range(slot[1], len(t)):
            if t[i] not in L.PART_PREPS:
                continue
            j = i + 1
            while j < len(t) and (t[j] in L.DETERMINERS or t[j] in ("both", "two", "pair")):
                j += 1
            for n in range(min(self._max_n, len(t) - j), 0, -1):
                e, _ = self._lookup(tuple(t[j:j + n]))
                if e is None:
                    continue
                if e["parts"] and not e["cats"] and (j + n >= len(t) or not self._is_noun(t[j + n])):
                    ps = set(e["parts"])
                    cats = {c for c in cats if set(self.vocab.categories[c].parts) & ps}
                break
        return cats

    # -- parts ----------------------------------------------------------------
    def _owner(self, ctx: _Ctx, pm: Mention, mentions: list[Mention], target: Mention) -> Mention | None:
        """The object mention a part mention belongs to (None: the target by default)."""
        t = ctx.toks
        for o in mentions:
            if o.is_cat and o.end == pm.start:
                return o                                    # "mug handle"
        j = pm.end
        if j < len(t) and t[j] == "of":
            for o in mentions:
                if o.is_cat and o.start > j and o.start <= j + 4:
                    return o                                # "handle of the mug"
        j = pm.start - 1
        while j >= 0 and (t[j] in L.DETERMINERS or t[j] in ("both", "two", "pair", "of")):
            j -= 1
        if j >= 0 and t[j] in L.PART_PREPS:
            return target                                   # "by its handle"
        return None

    def _parts(self, ctx: _Ctx, mentions: list[Mention], cat: Category, target: Mention):
        t = ctx.toks
        found: list[tuple[str, bool]] = []        # (part, grasp it twice)
        part_at = frozenset(j for m in mentions if m.is_part and not m.is_cat for j in range(m.start, m.end))
        last_end = None                           # where the last part asked for ended
        for pm in mentions:
            if not pm.is_part or (pm is target) or (pm.start >= target.start and pm.end <= target.end):
                continue
            if pm.is_cat and pm.cats:
                continue                          # it was used as an object word
            if pm.end - pm.start == 1 and _grasp_verb(t, pm.start) is not None and pm.end < len(t) \
                    and t[pm.end] in L.DETERMINERS:
                continue                          # "grip the kettle": the verb, not a part
            if pm.end <= target.start and self._in_another_clause(t, pm.end, target.start) \
                    and not self._after_part_prep(t, pm.start):
                ctx.notes.append(f"'{pm.surface}' is mentioned, not asked for")
                continue                          # "the pan handle is greasy, so pick the pan up ..."
            if self._negated_or_avoided(t, pm.start, part_at):
                ctx.avoided.update(pm.parts)
                ctx.notes.append(f"'{pm.surface}' is not to be held")
                continue                          # "not by the handle", "stay away from the spout"
            if self._governed_by_other_verb(t, pm.start):
                ctx.notes.append(f"'{pm.surface}' is mentioned, not asked for")
                continue                          # "... and keep clear of the blade"
            if self._after_location_word(t, pm.start):
                continue                          # "from under the monitor": a place, not a part
            if last_end is not None and self._in_another_clause(t, last_end, pm.start):
                ctx.notes.append(f"'{pm.surface}' is mentioned, not asked for")
                continue
            owner = self._owner(ctx, pm, mentions, target)
            if owner is not None and owner is not target and owner.cats[:1] != target.cats[:1]:
                continue                          # a part of a reference object
            if any(o.start == pm.end and o.is_part and not o.is_cat for o in mentions):
                continue                          # "the blade end": English compounds are head-final
            names = [p for p in cat.parts if p in pm.parts]
            if not names:
                # the word another category uses for this place: a hammer's "shaft" is its
                # handle, a bottle's "lid" its cap (the part's own name only, not its synonyms)
                word = " ".join(t[pm.start:pm.end])
                word = L.singular(word) or word
                names = [cat.same_place[q] for q in pm.parts if q == word and q in cat.same_place][:1]
                if names:
                    ctx.notes.append(f"'{pm.surface}' read as the {cat.name}'s {names[0]}")
            if not names:
                # a known part word this category lacks: a bare part name ("the bottle by its
                # handle") is NO_PART, no guessing; a synonym or a modified one ("the top" of a
                # kettle, "the sharp side" of a knife) may still fit one of its parts by meaning
                mods = self._part_modifiers(ctx, pm, mentions)
                bare = not mods and all((L.singular(w) or w) in self.vocab.part_synonyms or
                                        w in self.vocab.part_synonyms for w in t[pm.start:pm.end])
                part = None if bare else self._embed_part(
                    ctx, " ".join(ctx.raw[mods[0] if mods else pm.start:pm.end]), cat, strict=True)
                if part is None:
                    return self._no_part(cat, pm.surface)
                names = [part]
            before = t[max(0, pm.start - 2):pm.start]
            twice = (pm.plural or "both" in before or "two" in before) and names[0] in cat.repeated
            if names[0] in cat.repeated and not twice and self._one_instance(t, pm.start, target):
                ctx.one_instance = True
                ctx.notes.append(f"one {names[0]} asked for")
            found.append((names[0], twice))
            last_end = pm.end
        for span in self._unresolved_part_phrases(ctx, mentions, target):
            phrase = " ".join(ctx.raw[span[0]:span[1]])
            part = None
            if span[1] - span[0] == 1:      # a part is expected here: correct even real words
                words = {w for p in cat.parts for w in self._part_words.get(p, ())}
                c = self._speller.correct(ctx.toks[span[0]], candidates=words, use_dictionary=False)
                if c is not None:
                    part = next(p for p in cat.parts if c.corrected in self._part_words.get(p, ()))
                    ctx.notes.append(f"corrected part '{c.original}'->'{c.corrected}'")
                    ctx.confidence = min(ctx.confidence, 0.85)
            if part is None:
                part = self._embed_part(ctx, phrase, cat, strict=False)
            if part is None:
                return self._no_part(cat, phrase)
            before = t[max(0, span[0] - 2):span[0]]
            plural = L.singular(t[span[1] - 1]) is not None
            found.append((part, (plural or "both" in before or "two" in before) and part in cat.repeated))
        out: list[str] = []
        for p, twice in found:
            if twice:
                if out.count(p) < 2:
                    out += [p] * (2 - out.count(p))
            elif p not in out:
                out.append(p)
        if len(out) > 2:
            ctx.notes.append(f"more than two parts named; using {out[0]} and {out[1]}")
            out = out[:2]
        return tuple(out)

    @staticmethod
    def _in_another_clause(t: list[str], after: int, start: int) -> bool:
        """True when a clause boundary (punctuation or a clause starter) lies between the last
        part asked for (ending at ``after``) and a part mention at ``start``, no part
        preposition introduces the mention after that boundary, and the words after a
        punctuation boundary make a clause of their own (a verb or a state: "..., the spout is
        hot"), not the rest of a list ("..., cap in the other")."""
        between = t[after:start]
        cut = [k for k, w in enumerate(between) if w in L.CLAUSE_PUNCT or w in _CLAUSE_STARTERS]
        if not cut:
            return False
        if any(w in L.PART_PREPS for w in between[cut[-1] + 1:]):
            return False
        if between[cut[-1]] in _CLAUSE_STARTERS:
            return True
        if between[cut[-1] + 1:cut[-1] + 3] in (["the", "other"], ["the", "second"]) or \
                between[cut[-1] + 1:cut[-1] + 2] == ["other"]:
            return False                          # "one on the handle, the other holding the lid"
        end = next((k for k in range(start, len(t)) if t[k] in L.CLAUSE_PUNCT or t[k] in _CLAUSE_STARTERS
                    or t[k] in _BOUNDARY_WORDS), len(t))
        segment = between[cut[-1] + 1:] + t[start:end]
        return any(w in _PREDICATE_WORDS or L.verb_lemma(w, L.GRASP_VERBS | L.OTHER_VERBS) is not None
                   for w in segment)

    @staticmethod
    def _after_part_prep(t: list[str], start: int) -> bool:
        """A part preposition introduces the mention at ``start`` ("by its handle")."""
        j = start - 1
        while j >= 0 and (t[j] in L.DETERMINERS or t[j] in ("both", "two", "pair", "of")):
            j -= 1
        return j >= 0 and t[j] in L.PART_PREPS

    @staticmethod
    def _governed_by_other_verb(t: list[str], start: int) -> bool:
        """The nearest word before ``start`` that says what is done to the mention (a part
        preposition, a grasp verb, another verb or a negation), within its clause, is another
        verb or a negation: "keep clear of the blade", "touch the rim", "without touching the
        rim" name a part without asking to hold it by it."""
        j = start - 1
        while j >= 0 and t[j] not in L.CLAUSE_PUNCT:
            if t[j] in L.PART_PREPS or _grasp_verb(t, j) is not None:
                return False
            if t[j] in L.NEGATORS or t[j] in ("dont", "cant"):
                return True                       # "without touching the blade"
            if L.verb_lemma(t[j], L.OTHER_VERBS) is not None and not t[j].endswith(("ing", "ed")):
                return True                       # (a participle is an adjective: "the cutting side")
            j -= 1
        return False

    @staticmethod
    def _negated_or_avoided(t: list[str], start: int, parts_at=frozenset()) -> bool:
        """The part mention at ``start`` is one the user said not to hold: a negation before it,
        over determiners, material words, a part preposition and one grasp verb ("not by the
        handle", "don't grab the metal shaft", "never at the rim"), or an avoidance ("stay / keep
        away from the spout", "steer clear of the blade", "avoid the lid"); within its clause,
        and a coordinated part shares it ("away from the spout and the lid")."""
        j = start - 1
        verb, mods = False, 0
        while j >= 0 and t[j] not in L.CLAUSE_PUNCT:
            w = t[j]
            if w in L.DETERMINERS or w in L.FILLER_ADJ or w in ("both", "two", "of", "and", "or", "nor") \
                    or j in parts_at:
                j -= 1
                continue
            if not verb and mods < 2 and w.isalpha() and w not in L.NEGATORS and w not in L.POLITE \
                    and w not in L.RELATIONAL and w not in ("away", "clear", "dont", "cant", "wont") \
                    and L.verb_lemma(w, L.GRASP_VERBS | L.OTHER_VERBS) is None:
                mods += 1                         # "don't grab the sharp blade"
                j -= 1
                continue
            if w in L.NEGATORS or w in ("dont", "cant", "wont"):
                return True
            if w in ("away", "clear") or (w == "from" and j >= 1 and t[j - 1] in ("away", "clear")):
                return True
            if w in L.PART_PREPS and not verb:
                j -= 1
                continue
            if _grasp_verb(t, j) is not None and not verb:
                verb = True
                j -= 1
                continue
            if verb and w in ("to", "do", "please"):
                j -= 1
                continue
            return False
        return False

    @staticmethod
    def _after_location_word(t: list[str], start: int) -> bool:
        """A relational word that is no part preposition stands before the mention at ``start``
        (over determiners): "from under the monitor", "behind the lid" name a place."""
        j = start - 1
        while j >= 0 and t[j] in L.DETERMINERS:
            j -= 1
        return (j >= 0 and t[j] in L.RELATIONAL and t[j] not in L.PART_PREPS and t[j] not in ("of", "in")
                and not (j >= 1 and t[j - 1] in _HAND_PLACERS))   # "one under the body": a hand's place

    @staticmethod
    def _one_instance(t: list[str], start: int, target=None) -> bool:
        """A count of one before a part: "one/a single/either handle", "one of its handles",
        "one of the pot's handles" (over the target's own words)."""
        j = start - 1
        while j >= 0 and (t[j] in ("the", "its", "their", "his", "her", "of")
                          or (target is not None and target.start <= j < target.end)):
            if t[j] == "of":                      # "one of (its) handles"
                return j >= 1 and t[j - 1] in ("one", "either")
            j -= 1
        return j >= 0 and t[j] in _ONE_WORDS

    def _part_modifiers(self, ctx: _Ctx, pm: Mention, mentions) -> list[int]:
        """Indices of the unknown pre-modifiers of a part mention ("the *sharp* side")."""
        t = ctx.toks
        covered = {j for m in mentions for j in range(m.start, m.end)}
        out, j = [], pm.start - 1
        while j >= 0 and len(out) < 2 and t[j].isalpha() and j not in covered \
                and t[j] not in L.DETERMINERS and t[j] not in L.PART_PREPS and t[j] not in L.POLITE \
                and t[j] not in L.NEGATORS and _grasp_verb(t, j) is None:
            out.insert(0, j)
            j -= 1
        return out

    def _unresolved_part_phrases(self, ctx: _Ctx, mentions, target: Mention) -> list[tuple[int, int]]:
        t = ctx.toks
        covered = {j for m in mentions for j in range(m.start, m.end)}
        spans = []
        starts = []
        for i, w in enumerate(t):
            if w in ("by", "at") and i >= target.start:
                j = i + 1
                while j < len(t) and (t[j] in L.DETERMINERS or t[j] in ("both", "two", "pair", "of")):
                    j += 1
                if j > i + 1 or (j < len(t) and t[j] not in covered):
                    starts.append(j)
        if target.end < len(t) and self._is_content(t[target.end]) and t[target.end] not in L.POLITE \
                and not (len(t[target.end]) > 4 and t[target.end].endswith(("ing", "ed"))
                         and t[target.end] not in self._part_words_all):
            starts.append(target.end)                       # "the mug handhold", not "the knife lying ..."
        colour_at = {m.start for m in mentions if m.colour}
        for s in starts:
            while s < len(t) and (t[s] in L.FILLER_ADJ or t[s] in L.SIZE_WORDS or s in colour_at):
                s += 1                                      # "by the metal bit"
            k = s
            while k < len(t) and k - s < 3 and k not in covered and k not in ctx.consumed \
                    and self._is_noun(t[k]):
                k += 1
            if k > s and (k >= len(t) or t[k] in L.CLAUSE_PUNCT
                          or (t[k] in self._function_words and k not in covered)):
                if not any(a <= s < b for a, b in spans):
                    spans.append((s, k))
        return spans

    def _embed_part(self, ctx: _Ctx, phrase: str, cat: Category, strict: bool) -> str | None:
        if not self.use_embeddings:
            return None
        try:
            mixed, raw = self.part_scores(phrase, cat)
        except Exception as exc:
            self._embed_error = f"{type(exc).__name__}: {exc}"
            log.warning(f"embedding unavailable: {self._embed_error}")
            return None
        if not mixed:
            return None
        extra = 0.1 if strict else 0.0
        name, sim = max(mixed.items(), key=lambda kv: kv[1])
        rname, rsim = max(raw.items(), key=lambda kv: kv[1])
        if rsim >= SYNONYM_PART_THRESHOLD + extra:
            name, sim = rname, rsim               # a near-synonym of a part word
        elif sim < self.part_threshold + extra:
            return None
        ctx.notes.append(f"part '{phrase}' matched {name} by embedding ({sim:.2f})")
        ctx.confidence = min(ctx.confidence, float(sim))
        return name

    @staticmethod
    def _no_part(cat: Category, phrase: str) -> ParseResult:
        return failure(Status.NO_PART, f"a {cat.name} has no part '{phrase}'; its parts are: "
                       f"{', '.join(cat.parts)}")

    # -- attributes, mode, result ---------------------------------------------------
    def _attributes(self, ctx: _Ctx, target: Mention, mentions) -> dict:
        t = ctx.toks
        attrs = {"colour": None, "size": None, "position": None}
        colour_at = {m.start: m.colour for m in mentions if m.colour}
        j = target.start - 1
        while j >= 0:                                   # pre-modifiers: "the big red mug"
            w = t[j]
            if j in colour_at:
                attrs["colour"] = attrs["colour"] or colour_at[j]
            elif w in L.SIZE_WORDS:
                attrs["size"] = attrs["size"] or L.SIZE_WORDS[w]
            elif w in L.POSITION_WORDS and j not in ctx.consumed:
                attrs["position"] = attrs["position"] or L.POSITION_WORDS[w]
            elif not (w in L.DETERMINERS or w in L.FILLER_ADJ or (self._is_content(w) and w not in self._table)):
                break
            j -= 1
        j = target.end                                  # post-modifiers: "the mug on the left"
        while j < len(t) and j < target.end + 8:
            w = t[j]
            if w in L.CLAUSE_PUNCT or w in _BOUNDARY_WORDS:
                break
            if any(m.start == j and m.is_cat for m in mentions):
                break
            if w in L.POSITION_WORDS and j not in ctx.consumed and attrs["position"] is None:
                if w != "back" or (j > 0 and t[j - 1] in ("the", "at")):
                    attrs["position"] = L.POSITION_WORDS[w]
            if w in ("front",) and attrs["position"] is None:
                attrs["position"] = "front"
            if j in colour_at and attrs["colour"] is None and j > 0 and t[j - 1] in ("is", "in", "the"):
                attrs["colour"] = colour_at[j]
            j += 1
        return attrs

    def _assemble(self, ctx: _Ctx, cat: Category, phrase: str, target: Mention, mentions,
                  parts: tuple[str, ...], arm: str | None, mode_cue: str | None) -> ParseResult:
        named = bool(parts)
        if not parts and cat.default_part is not None:
            part = cat.default_part
            if part in ctx.avoided:              # "the mug, but not by the handle": what is left
                rest = [p for p in cat.parts if p not in ctx.avoided]
                part = "body" if "body" in rest else (rest[0] if len(rest) == 1 else None)
            if part is not None:
                parts = (part,)
                ctx.notes.append(f"no part named; {'default ' if part == cat.default_part else ''}{part}")
        if mode_cue is not None:
            mode = mode_cue
        elif named and len(parts) == 2:
            mode = "dual"
        elif ctx.one_instance:
            mode = "single"                             # "the pot by one handle"
        elif named and all(p in self.vocab.one_hand_parts for p in parts):
            mode = "single"                             # "the pot by its lid": one hand holds it
            if cat.large:
                ctx.notes.append(f"a {parts[0]} is held with one hand")
        else:
            mode = "dual" if cat.large else "single"
        if mode == "single" and len(parts) == 2:
            if parts[0] != parts[1]:
                ctx.notes.append(f"single arm requested: grasping {parts[0]} only")
            parts = parts[:1]
        if mode == "dual" and len(parts) == 1 and parts[0] in cat.repeated:
            parts = (parts[0], parts[0])                # both instances of a repeated part
        if mode == "dual":
            arm = None
        regions = regions_for(mode, parts)
        attrs = self._attributes(ctx, target, mentions)
        conf = ctx.confidence * (1.0 if named or cat.default_part is None else 0.95)
        desc = f"{cat.name}: {' + '.join(parts) if parts else 'whole object'} ({mode}" \
               f"{', ' + arm + ' arm' if arm else ''})"
        msg = desc + ("; " + "; ".join(ctx.notes) if ctx.notes else "")
        return ParseResult(Status.SUCCESS, msg, cat.name, phrase, attrs, parts, mode, arm, regions,
                           conf, "embedded")


def timed_parse(parser, text: str) -> tuple[ParseResult, float]:
    """(result, milliseconds) for benchmarks."""
    t0 = time.perf_counter()
    r = parser.parse(text)
    return r, (time.perf_counter() - t0) * 1e3


__all__ = ["EmbeddedParser", "timed_parse", "OBJECT_THRESHOLD", "PART_THRESHOLD"]
