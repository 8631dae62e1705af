"""Typed output of every instruction parser backend."""
from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

from ..status import Status

MODES = ("single", "dual")
ARMS = ("left", "right")
SPLITS = ("half_a", "half_b")
SIZES = ("small", "large")
POSITIONS = ("left", "right", "front", "back", "nearest", "middle")
BACKENDS = ("embedded", "vlm", "vlm->embedded fallback")


def empty_attributes() -> dict:
    return {"colour": None, "size": None, "position": None}


@dataclass(frozen=True)
class Region:
    """Where one arm grasps: a semantic part (None = whole object), optionally one geometric half.

    ``split`` is None (the whole part), "half_a" or "half_b": the grounding node splits the
    part's points into two halves along their principal axis and gives one half to each arm.
    A repeated part (a pot's two handles) is split the same way, which separates the instances.
    """

    part: str | None
    split: str | None = None

    def to_json_dict(self) -> dict:
        return {"part": self.part, "split": self.split}


@dataclass(frozen=True)
class ParseResult:
    """One parsed instruction; the payload fields are valid only when status is SUCCESS.

    object:        category name from the vocabulary, "" when not resolved
    object_phrase: the words of the instruction that named the object ("" when none)
    attributes:    colour (str|None), size ("small"|"large"|None),
                   position ("left"|"right"|"front"|"back"|"nearest"|"middle"|None)
    parts:         0-2 part names; a repeated part grasped twice appears twice
    mode:          "single" | "dual"
    arm:           "left" | "right" | None (no preference)
    regions:       one Region for SINGLE, two for DUAL (unordered w.r.t. the arms unless ``arm``)
    confidence:    0..1, the weakest link of the resolution (1.0 = exact lexicon match)
    backend:       "embedded" | "vlm" | "vlm->embedded fallback"
    """

    status: Status
    message: str
    object: str = ""
    object_phrase: str = ""
    attributes: Mapping[str, str | None] = field(default_factory=empty_attributes)
    parts: tuple[str, ...] = ()
    mode: str = "single"
    arm: str | None = None
    regions: tuple[Region, ...] = ()
    confidence: float = 0.0
    backend: str = "embedded"

    def __post_init__(self):
        object.__setattr__(self, "status", Status(self.status))
        attrs = empty_attributes()
        attrs.update(dict(self.attributes or {}))
        object.__setattr__(self, "attributes", MappingProxyType(attrs))
        object.__setattr__(self, "parts", tuple(self.parts))
        object.__setattr__(self, "regions", tuple(self.regions))
        object.__setattr__(self, "confidence", float(min(1.0, max(0.0, self.confidence))))
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if self.arm is not None and self.arm not in ARMS:
            raise ValueError(f"arm must be one of {ARMS} or None, got {self.arm!r}")
        if len(self.parts) > 2:
            raise ValueError(f"at most 2 parts, got {self.parts!r}")

    @property
    def ok(self) -> bool:
        return self.status == Status.SUCCESS

    def to_json_dict(self) -> dict:
        return {
            "status": self.status.name,
            "message": self.message,
            "object": self.object,
            "object_phrase": self.object_phrase,
            "attributes": dict(self.attributes),
            "parts": list(self.parts),
            "mode": self.mode,
            "arm": self.arm,
            "regions": [r.to_json_dict() for r in self.regions],
            "confidence": round(self.confidence, 4),
            "backend": self.backend,
        }

    def replace(self, **changes) -> "ParseResult":
        import dataclasses
        return dataclasses.replace(self, **changes)


def failure(status: Status, message: str, backend: str = "embedded", **kw) -> ParseResult:
    """A non-SUCCESS result (payload left empty unless given for diagnostics)."""
    return ParseResult(status=status, message=message, backend=backend, **kw)


def regions_for(mode: str, parts: tuple[str, ...]) -> tuple[Region, ...]:
    """The per-arm region spec implied by the mode and the part list (see docs/parser.md)."""
    if mode == "single":
        return (Region(parts[0] if parts else None, None),)
    if len(parts) == 2 and parts[0] != parts[1]:
        return (Region(parts[0]), Region(parts[1]))
    part = parts[0] if parts else None
    return (Region(part, "half_a"), Region(part, "half_b"))
