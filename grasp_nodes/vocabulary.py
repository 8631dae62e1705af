"""The category/part vocabulary shared by the object library, parser and grounding.

Loaded from config/vocabulary.yaml; see that file for the schema.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .paths import config_dir


@dataclass(frozen=True)
class Category:
    name: str
    parts: tuple[str, ...]          # index = part label
    repeated: tuple[str, ...] = ()
    synonyms: tuple[str, ...] = ()
    large: bool = False
    default_part: str | None = None
    description: str | None = None   # optional gloss the parser embeds ("a mug: a drinking cup ...")
    mass_kg: tuple[float, float] | None = None   # real mass range (sourced in docs/judge.md), kg
    same_place: dict = field(default_factory=dict)   # another category's part word -> this part

    def part_index(self, part: str) -> int:
        return self.parts.index(part)


@dataclass(frozen=True)
class Vocabulary:
    categories: dict[str, Category]
    part_synonyms: dict[str, tuple[str, ...]]
    colours: tuple[str, ...] = field(default=())
    part_descriptions: dict[str, str] = field(default_factory=dict)   # optional, per part name
    one_hand_parts: frozenset = field(default_factory=frozenset)     # parts held with one hand

    @property
    def category_names(self) -> tuple[str, ...]:
        return tuple(self.categories)

    @property
    def part_names(self) -> tuple[str, ...]:
        return tuple(self.part_synonyms)


def parse_vocabulary(data: dict) -> Vocabulary:
    """Build and validate a Vocabulary from the YAML structure; raises ValueError."""
    if not isinstance(data, dict) or "categories" not in data or "parts" not in data:
        raise ValueError("vocabulary needs top-level 'categories' and 'parts'")
    parts, part_desc, one_hand = {}, {}, set()
    for name, spec in data["parts"].items():
        syn = tuple((spec or {}).get("synonyms", [])) or (name,)
        parts[str(name)] = syn
        if (spec or {}).get("one_hand"):
            one_hand.add(str(name))
        d = _description((spec or {}).get("description"), f"part {name!r}")
        if d:
            part_desc[str(name)] = d
    cats = {}
    for name, spec in data["categories"].items():
        cparts = tuple(spec.get("parts", []))
        if not cparts:
            raise ValueError(f"category {name!r} has no parts")
        for p in cparts:
            if p not in parts:
                raise ValueError(f"category {name!r} uses part {p!r} missing from 'parts'")
        rep = tuple(spec.get("repeated", []))
        dp = spec.get("default_part")
        if dp is not None and dp not in cparts:
            raise ValueError(f"category {name!r}: default_part {dp!r} is not one of its parts")
        for r in rep:
            if r not in cparts:
                raise ValueError(f"category {name!r}: repeated part {r!r} is not one of its parts")
        mass = spec.get("mass_kg")
        if mass is not None:
            mass = tuple(float(v) for v in mass)
            if len(mass) != 2 or not 0 < mass[0] <= mass[1] < 100:
                raise ValueError(f"category {name!r}: mass_kg must be [low, high] kg with 0 < low <= high")
        same = {str(k): str(v) for k, v in (spec.get("same_place") or {}).items()}
        for word, p in same.items():
            if word not in parts or p not in cparts or word in cparts:
                raise ValueError(f"category {name!r}: same_place {word!r} -> {p!r} must map another "
                                 "category's part name to one of this category's parts")
        cats[str(name)] = Category(str(name), cparts, rep, tuple(spec.get("synonyms", [name])),
                                   bool(spec.get("large", False)), dp,
                                   _description(spec.get("description"), f"category {name!r}"), mass, same)
    return Vocabulary(cats, parts, tuple(data.get("colours", [])), part_desc, frozenset(one_hand))


def _description(value, what: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str):
        raise ValueError(f"{what}: description must be a string")
    return value.strip() or None


@functools.lru_cache(maxsize=8)
def load_vocabulary(path: str | None = None) -> Vocabulary:
    p = Path(path) if path else config_dir() / "vocabulary.yaml"
    with open(p, encoding="utf-8") as fh:
        return parse_vocabulary(yaml.safe_load(fh))
