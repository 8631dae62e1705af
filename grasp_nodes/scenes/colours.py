"""Colour names (from the vocabulary) -> linear albedo, and per-part materials."""
from __future__ import annotations

import numpy as np

from ..vocabulary import load_vocabulary

# sRGB-ish albedo in [0, 1]
COLOUR_RGB: dict[str, tuple[float, float, float]] = {
    "red": (0.80, 0.10, 0.10), "green": (0.15, 0.60, 0.20), "blue": (0.15, 0.30, 0.80),
    "yellow": (0.90, 0.80, 0.15), "white": (0.92, 0.92, 0.90), "black": (0.08, 0.08, 0.09),
    "grey": (0.50, 0.50, 0.52), "gray": (0.50, 0.50, 0.52), "orange": (0.95, 0.50, 0.10),
    "purple": (0.50, 0.20, 0.65), "pink": (0.95, 0.55, 0.70), "brown": (0.45, 0.28, 0.15),
    "silver": (0.75, 0.76, 0.78),
}
TABLE_RGB = (0.62, 0.50, 0.36)
BACKGROUND_RGB = (0.16, 0.16, 0.17)
# Parts that are bare metal whatever the object's colour (the colour names the rest).
METAL_PARTS = {("knife", "blade"), ("screwdriver", "shaft"), ("hammer", "head")}


def scene_colours() -> tuple[str, ...]:
    """Distinct colour names usable for scene objects (synonyms like gray dropped)."""
    out = []
    for c in load_vocabulary().colours:
        if c in COLOUR_RGB and COLOUR_RGB[c] not in [COLOUR_RGB[o] for o in out]:
            out.append(c)
    return tuple(out)


def part_albedo(category: str, part_names, colour: str, secondary_shade: float = 0.85) -> np.ndarray:
    """(P,3) float32 albedo per part label: the object's colour, secondary parts a little
    darker (x `secondary_shade`, clipped to the colour range), metal parts silver."""
    base = np.array(COLOUR_RGB[colour], dtype=np.float32)
    out = np.empty((len(part_names), 3), dtype=np.float32)
    for i, p in enumerate(part_names):
        if (category, p) in METAL_PARTS:
            out[i] = COLOUR_RGB["silver"]
        else:
            out[i] = np.minimum(base * (1.0 if i == 0 else secondary_shade), 1.0)
    return out
