"""Generate benchmarks/data/instructions.yaml, the parser evaluation set (seeded, reproducible).

    .venv/bin/python benchmarks/data/make_instructions.py

Expected labels follow the rules in docs/parser.md and are computed here from the
vocabulary, independently of the parser code:
  * target object = the object of the (main-clause) grasp verb;
  * no part named -> the category's default part;
  * mode: explicit cue ("both hands" / "one hand" / a named arm) > two parts named > large flag;
  * DUAL with a repeated default/named part -> the part twice (["handle", "handle"]);
  * SINGLE keeps one part; a named arm forces SINGLE.
split: "main" (lexicon words, paraphrases, typos, distractors...) or "heldout" (object or part
words that are deliberately NOT in config/vocabulary.yaml, so only the embedding path or the
compound rule can resolve them).  The held-out words were fixed before measuring the parser.
"""
from __future__ import annotations

import random
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from grasp_nodes.vocabulary import load_vocabulary  # noqa: E402

V = load_vocabulary(str(ROOT / "config" / "vocabulary.yaml"))
rng = random.Random(20240611)

# natural part words per category (all lexicon words): part -> phrasings
PART_WORDS = {
    "mug": {"handle": ["handle", "grip", "ear"], "body": ["body", "side"]},
    "pan": {"handle": ["handle", "grip", "long handle"], "body": ["body"]},
    "pot": {"handle": ["handle", "lugs"], "lid": ["lid", "cover"], "body": ["body", "sides"]},
    "kettle": {"handle": ["handle", "grip"], "spout": ["spout", "nozzle"], "lid": ["lid"],
               "body": ["body"]},
    "knife": {"handle": ["handle", "hilt", "grip"], "blade": ["blade", "cutting edge"]},
    "spatula": {"handle": ["handle", "grip"], "head": ["head", "flat end"]},
    "hammer": {"handle": ["handle", "haft", "grip"], "head": ["head"]},
    "bottle": {"cap": ["cap", "top", "screw cap"], "body": ["body"]},
    "bowl": {"rim": ["rim", "edge", "lip"], "body": ["body", "side"]},
    "basin": {"rim": ["rim", "edge", "brim"], "body": ["sides", "body"]},
    "keyboard": {"base": ["base", "frame", "bottom"], "keys": ["keys"]},
    "laptop": {"base": ["base", "bottom half"], "screen": ["screen", "display", "lid"]},
    "tray": {"handle": ["handle", "handles"], "base": ["base", "bottom"]},
    "screwdriver": {"handle": ["handle", "grip"], "shaft": ["shaft", "tip"]},
}
# held-out words (not in the vocabulary): category -> names; part words per category
HELDOUT_OBJECTS = {
    "mug": ["tankard", "stein", "espresso mug holder"],
    "pan": ["griddle", "sautepan", "grill skillet pan"],
    "pot": ["stewpot", "saucepot", "crockpot"],
    "kettle": ["samovar", "percolator"],
    "knife": ["machete", "penknife", "dagger"],
    "spatula": ["fish slice", "egg lifter"],
    "hammer": ["sledgehammer", "gavel"],
    "bottle": ["thermos", "canteen", "decanter"],
    "bowl": ["ramekin", "porringer", "tureen"],
    "basin": ["washbowl", "bathtub", "pail"],
    "keyboard": ["qwerty board", "typing pad"],
    "laptop": ["chromebook", "ultrabook", "portable computer"],
    "tray": ["salver", "serving board"],
    "screwdriver": ["turnscrew", "phillips"],
}
HELDOUT_PARTS = {
    "mug": ("handle", ["handhold", "loop"]),
    "pan": ("handle", ["handhold", "holder"]),
    "pot": ("lid", ["knob", "topper"]),
    "kettle": ("lid", ["top"]),
    "knife": ("blade", ["sharp side", "cutting side"]),
    "hammer": ("head", ["striking face", "hammerhead"]),
    "bottle": ("cap", ["lid", "closure"]),
    "bowl": ("rim", ["outer edge", "circumference"]),
    "laptop": ("screen", ["monitor panel", "lcd"]),
    "screwdriver": ("shaft", ["metal bit", "spindle"]),
    "keyboard": ("keys", ["keycap", "key caps"]),
    "spatula": ("head", ["blade end", "flipping surface"]),
}
UNKNOWN = ["banana", "stapler", "tennis ball", "toothbrush", "rubber duck", "smartphone",
           "hairbrush", "pillow", "sock", "vase", "candle", "teddy bear", "pliers", "scissors",
           "wallet", "sunglasses", "umbrella", "book", "remote control", "plush toy", "sponge",
           "shoe", "tape measure", "calculator", "lightbulb", "pineapple", "headphones",
           "wrench", "fork", "spoon"]
COLOURS = ["red", "blue", "green", "white", "black", "yellow", "grey", "orange"]
POSITIONS = [("on the left", "left"), ("on the right", "right"), ("in the middle", "middle"),
             ("at the back", "back"), ("in front", "front"), ("closest to you", "nearest")]
GRASP = ["pick up", "grab", "grasp", "lift", "take", "hold", "get", "raise", "fetch", "seize"]
POLITE = ["please {}", "could you {}?", "can you please {}", "would you {} for me",
          "I need you to {}", "kindly {}", "{}, please", "robot, {}", "hey, {} thanks",
          "go ahead and {}", "I'd like you to {}", "{} now"]
DUAL_CUES = ["with both hands", "using both arms", "with two arms", "bimanually", "together",
             "with both grippers", "using two hands", "two-handed"]
SINGLE_CUES = ["with one hand", "using a single arm", "with just one gripper", "one-handed"]
TYPOS = {  # hand-made realistic typos (transpositions, drops, doublings, neighbours)
    "mug": ["mgu", "mugg", "nug"], "pan": ["pna", "pann"], "pot": ["pto", "poot"],
    "kettle": ["kettel", "ketle", "kettke"], "knife": ["knfie", "knif", "kinfe"],
    "spatula": ["spatual", "sptula", "spatulla"], "hammer": ["hammr", "hamer", "hmamer"],
    "bottle": ["botle", "bottel", "bittle"], "bowl": ["bwol", "bowel"],
    "basin": ["basn", "bsain"], "keyboard": ["keybord", "keybaord", "kayboard"],
    "laptop": ["laptpo", "labtop", "lapop"], "tray": ["tary", "trya"],
    "screwdriver": ["screwdirver", "scrwedriver", "screwdriwer"],
}
PART_TYPOS = {"handle": ["hadnle", "handel", "handl"], "spout": ["sput", "spuot"],
              "blade": ["bldae"], "lid": ["lid"], "cap": ["cpa"], "screen": ["scren"],
              "rim": ["rmi"], "shaft": ["shfat"]}


def cat(name):
    return V.categories[name]


def expected(obj, parts=(), cue=None, arm=None, status="SUCCESS"):
    """Labels from the documented rules (see module docstring)."""
    if status != "SUCCESS":
        return {"object": obj if status == "NO_PART" else "", "parts": [], "mode": "single",
                "arm": None, "status": status}
    c = cat(obj)
    named = list(parts)
    ps = named or ([c.default_part] if c.default_part else [])
    if arm:
        cue = "single"
    one_hand = bool(named) and all(p in V.one_hand_parts for p in named)
    mode = cue or ("dual" if len(named) == 2 else "single" if one_hand else "dual" if c.large else "single")
    if mode == "single":
        ps = ps[:1]
    elif len(ps) == 1 and ps[0] in c.repeated:
        ps = [ps[0], ps[0]]
    return {"object": obj, "parts": ps, "mode": mode, "arm": arm if mode == "single" else None,
            "status": "SUCCESS"}


items: list[dict] = []


def add(text, exp, split="main", tags=(), **attrs):
    d = {"text": text, **exp, "split": split, "tags": list(tags)}
    if attrs:
        d["attributes"] = attrs
    items.append(d)


def syn(c):
    """A lexicon name for category c (the canonical one half of the time)."""
    s = [x for x in cat(c).synonyms]
    return c if rng.random() < 0.5 else rng.choice(s)


def pw(c, p):
    return rng.choice(PART_WORDS[c][p])


def polite(s):
    return rng.choice(POLITE).format(s)


def art(word):
    return "an" if word[0] in "aeiou" else "a"


cats = list(V.categories)
for c in cats:
    C = cat(c)
    parts = list(PART_WORDS[c])
    # 1. plain "by its part"
    for _ in range(2):
        p = rng.choice(parts)
        w = pw(c, p)
        plural = w.endswith("s") and p in C.repeated and w not in ("sides",)
        ex = expected(c, [p, p] if plural else [p])
        add(f"{rng.choice(GRASP)} the {syn(c)} by its {w}", ex, tags=["part"])
    # 2. terse
    p = rng.choice(parts)
    add(f"{syn(c)} {pw(c, p)}".replace("handles", "handle"), expected(c, [p]), tags=["terse"])
    # 3. polite, no part -> default
    add(polite(f"{rng.choice(GRASP)} the {syn(c)}"), expected(c), tags=["polite", "default_part"])
    # 4. colour + position attributes
    col = rng.choice(COLOURS)
    pos, posv = rng.choice(POSITIONS)
    p = rng.choice(parts)
    add(f"{rng.choice(GRASP)} the {col} {syn(c)} {pos} by the {pw(c, p).replace('handles', 'handle')}",
        expected(c, [p]), tags=["attributes"], colour=col, position=posv)
    # 5. multi-clause with a distractor object (the target is the grasp verb's object)
    d = rng.choice([x for x in cats if x != c])
    p = rng.choice(parts)
    form = rng.choice([
        "after the {dc} {d}, {g} the {x} by the {p}",
        "{g} the {x} next to the {d} by its {p}",
        "don't touch the {d}; {g} the {x} by the {p} instead",
        "put the {d} aside and {g} the {x} by its {p}",
        "{g} the {x} that is behind the {d}, by the {p}",
        "leave the {d} where it is and {g} the {x} by the {p}",
        "once you have moved the {d}, {g} the {x} at the {p}",
    ])
    txt = form.format(dc=rng.choice(COLOURS), d=d, g=rng.choice(GRASP), x=syn(c),
                      p=pw(c, p).replace("handles", "handle"))
    add(txt, expected(c, [p]), tags=["multi_clause", "distractor"])
    # 6. arm preference
    armv = rng.choice(["left", "right"])
    form = rng.choice(["{g} the {x} with your {a} hand", "use your {a} arm to {g} the {x}",
                       "{g} the {x} using the {a} gripper", "with the {a} arm, {g} the {x}"])
    add(form.format(g=rng.choice(GRASP), x=syn(c), a=armv), expected(c, arm=armv), tags=["arm"])
    # 7. dual cue / single cue
    cue = rng.choice(DUAL_CUES)
    add(f"{rng.choice(GRASP)} the {syn(c)} {cue}", expected(c, cue="dual"), tags=["dual_cue"])
    if C.large:
        add(f"{rng.choice(GRASP)} the {syn(c)} {rng.choice(SINGLE_CUES)}", expected(c, cue="single"),
            tags=["single_cue"])
        add(f"{rng.choice(['lift', 'carry', 'raise', 'pick up'])} the {rng.choice(['big', 'large', 'heavy', ''])} "
            f"{syn(c)}".replace("  ", " "), expected(c), tags=["large_default"])
    # 8. two parts
    if len(parts) >= 2:
        p1, p2 = rng.sample(parts, 2)
        form = rng.choice(["hold the {x} by the {a} and the {b}", "grab the {x} at its {a} and its {b}",
                           "take the {x}, one hand on the {a} and the other on the {b}"])
        add(form.format(x=syn(c), a=pw(c, p1).replace("handles", "handle"),
                        b=pw(c, p2).replace("handles", "handle")), expected(c, [p1, p2]),
            tags=["two_parts"])
    if C.repeated:
        r = C.repeated[0]
        for form in ["lift the {x} by both {r}s", "carry the {x} by its two {r}s",
                     "grab the {x} by the {r}s"]:
            add(form.format(x=syn(c), r=r), expected(c, [r, r]), tags=["repeated_part"])
    # 9. typos (object, sometimes part)
    for t in TYPOS[c][:2]:
        p = C.default_part
        tp = rng.choice(PART_TYPOS.get(p, [p])) if rng.random() < 0.4 else p
        form = rng.choice(["{g} the {x}", "{g} the {x} by the {p}", "{x} {p}"])
        add(form.format(g=rng.choice(GRASP), x=t, p=tp), expected(c), tags=["typo"])
    # 10. "the part of the object", possessive, distractor words
    p = rng.choice(parts)
    form = rng.choice(["{g} the {p} of the {x}", "take hold of the {x}'s {p}",
                       "carefully {g} the old {x} by the {p}, it is fragile",
                       "I think you should {g} that {x} by the {p} right now"])
    add(form.format(g=rng.choice(GRASP), p=pw(c, p).replace("handles", "handle"), x=syn(c)),
        expected(c, [p]), tags=["paraphrase"])
    # 11. size attribute
    sz, szv = rng.choice([("small", "small"), ("big", "large"), ("little", "small"), ("large", "large")])
    add(f"{rng.choice(GRASP)} the {sz} {syn(c)}", expected(c), tags=["attributes"], size=szv)

# held-out objects (embedding path): 2-3 phrasings each
for c, names in HELDOUT_OBJECTS.items():
    for n in names:
        form = rng.choice(["{g} the {x}", "please {g} the {x}", "could you {g} that {x}?",
                           "{g} the {col} {x}"])
        add(form.format(g=rng.choice(GRASP), x=n, col=rng.choice(COLOURS)), expected(c),
            split="heldout", tags=["heldout_object"])
    n = names[0]
    p = cat(c).default_part
    add(f"{rng.choice(GRASP)} the {n} by the {pw(c, p).replace('handles', 'handle')}",
        expected(c, [p]), split="heldout", tags=["heldout_object", "part"])
# held-out part words
for c, (p, words) in HELDOUT_PARTS.items():
    for w in words:
        form = rng.choice(["{g} the {x} by its {w}", "{g} the {x} by the {w}", "hold the {x} at the {w}"])
        add(form.format(g=rng.choice(GRASP), x=syn(c), w=w), expected(c, [p]), split="heldout",
            tags=["heldout_part"])

# unknown objects
for u in UNKNOWN:
    form = rng.choice(["{g} the {x}", "please {g} the {x}", "{g} the {x} by the handle",
                       "could you {g} the {col} {x}?", "{g} the {x} with both hands"])
    add(form.format(g=rng.choice(GRASP), x=u, col=rng.choice(COLOURS)),
        expected("", status="UNKNOWN_OBJECT"), tags=["unknown_object"])

# parts the category does not have
for c, p in [("mug", "spout"), ("mug", "lid"), ("bowl", "handle"), ("knife", "cap"),
             ("bottle", "handle"), ("laptop", "keys"), ("spatula", "blade"), ("hammer", "spout"),
             ("pan", "lid"), ("screwdriver", "blade"), ("tray", "rim"), ("keyboard", "screen"),
             ("basin", "handle"), ("pot", "spout"), ("kettle", "cap"), ("bottle", "keys"),
             ("mug", "shaft"), ("knife", "rim")]:
    form = rng.choice(["{g} the {x} by its {p}", "{g} the {x} by the {p}", "hold the {x} at the {p}"])
    same = cat(c).same_place.get(p)      # another category's word for one of its parts
    add(form.format(g=rng.choice(GRASP), x=syn(c), p=p),
        expected(c, parts=[same]) if same else expected(c, status="NO_PART"),
        tags=["same_place"] if same else ["no_part"])

# invalid / no object / not English
for t in ["", "   ", "hello", "pick it up", "grab it by the handle", "do something useful",
          "asdf qwer zxcv", "prends la tasse par l'anse", "nimm die Tasse am Henkel",
          "toma la taza por el asa", "コップを取ってください", "возьми кружку", "!!!???", "12345",
          "grab the handle", "\x00\x07 grab the mug", "thanks, that's all"]:
    add(t, expected("", status="INVALID_REQUEST"), tags=["invalid"])

# ambiguous requests (two target objects)
for t in ["grab the mug and the bowl", "pick up the knife or the spatula",
          "lift the pot and the pan", "take the bottle and the cup",
          "grab the hammer, then grab the screwdriver"]:
    add(t, expected("", status="AMBIGUOUS"), tags=["ambiguous"])

# hand-written harder paraphrases
HAND = [
    ("yo robot, snag me that mug by the handle", expected("mug", ["handle"])),
    ("the kettle, by its spout please", expected("kettle", ["spout"])),
    ("i want the frying pan lifted by the handle", expected("pan", ["handle"])),
    ("lift the keyboard, it is long so use both hands", expected("keyboard", cue="dual")),
    ("lift the laptop with a single arm", expected("laptop", cue="single")),
    ("get the pot off the stove using both its handles", expected("pot", ["handle", "handle"])),
    ("pick up the tray by the handles with both arms", expected("tray", ["handle", "handle"])),
    ("grab the basin by the rim with your left hand", expected("basin", ["rim"], arm="left")),
    ("using your right gripper, take the knife by its handle", expected("knife", ["handle"], arm="right")),
    ("grab the teapot by its spout and the handle", expected("kettle", ["spout", "handle"])),
    ("carefully grab the chef knife by the hilt, not the blade", expected("knife", ["handle"])),
    ("move the salad bowl? no, just grab the mug", expected("mug")),
    ("lift the water bottle by its cap", expected("bottle", ["cap"])),
    ("pick up the claw hammer from the table by the handle", expected("hammer", ["handle"])),
    ("grasp the keyboard by its keys with one hand", expected("keyboard", ["keys"], cue="single")),
    ("hold the notebook computer by the screen and the base", expected("laptop", ["screen", "base"])),
    ("bring me the blue coffee cup", expected("mug")),
    ("hold the serving tray with both hands", expected("tray", cue="dual")),
    ("pick up the cooking pot", expected("pot")),
    ("take the driver by the handle", expected("screwdriver", ["handle"])),
    ("with your left hand grab the skillet", expected("pan", arm="left")),
    ("grab the pan that is next to the kettle by its handle", expected("pan", ["handle"])),
    ("before you pick up the bottle, grab the mug", expected("mug")),
    ("the spatula, grab it by the head", expected("spatula", ["head"])),
    ("grab the wash tub by the rim together", expected("basin", ["rim"], cue="dual")),
]
for t, ex in HAND:
    add(t, ex, tags=["hand_written"])

if __name__ == "__main__":
    rng.shuffle(items)          # so that the quick benchmark (first 60) is a mixed sample
    out = ROOT / "benchmarks" / "data" / "instructions.yaml"
    header = ("# Parser evaluation set, generated by benchmarks/data/make_instructions.py "
              "(do not edit by hand; rerun it).\n# Labels follow docs/parser.md. split: main | heldout "
              "(words not in config/vocabulary.yaml).\n")
    with open(out, "w", encoding="utf-8") as fh:
        fh.write(header)
        yaml.safe_dump({"instructions": items}, fh, sort_keys=False, allow_unicode=True, width=120)
    n_h = sum(1 for i in items if i["split"] == "heldout")
    print(f"wrote {len(items)} instructions ({n_h} held-out) to {out}")
