"""Instruction parsing: free text -> object, parts, mode (SINGLE/DUAL), arm, per-arm regions.

    from grasp_nodes.parsing import make_parser
    parser = make_parser("embedded")          # or make_parser("vlm", endpoint=..., model=...)
    result = parser.parse("lift the pot with both hands by its handles")
    result.status, result.object, result.parts, result.mode, result.regions

Core module: no rclpy, no *_msgs.  See docs/parser.md.
"""
from __future__ import annotations

from .embedded import OBJECT_THRESHOLD, PART_THRESHOLD, EmbeddedParser
from .embedding import CachedEmbedder, Embedder, HashEmbedder, MiniLMEmbedder, PhraseIndex
from .result import ParseResult, Region, regions_for
from .vlm import FALLBACK, VLMBackend

BACKENDS = ("embedded", "vlm")


def make_parser(backend: str = "embedded", **kw):
    """An instruction parser: ``"embedded"`` -> EmbeddedParser(**kw), ``"vlm"`` -> VLMBackend(**kw)."""
    if backend == "embedded":
        return EmbeddedParser(**kw)
    if backend == "vlm":
        return VLMBackend(**kw)
    raise ValueError(f"unknown parser backend {backend!r}; known: {', '.join(BACKENDS)}")


__all__ = ["ParseResult", "Region", "regions_for", "EmbeddedParser", "VLMBackend", "make_parser",
           "Embedder", "MiniLMEmbedder", "HashEmbedder", "CachedEmbedder", "PhraseIndex",
           "OBJECT_THRESHOLD", "PART_THRESHOLD", "FALLBACK", "BACKENDS"]
