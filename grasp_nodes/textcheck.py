"""Text fields of requests: the one rule for what a node accepts (free of ROS).

An instruction may hold tab, newline and carriage return; a name (object, colour, position,
part, split) may not. Control characters (Unicode Cc) and unpaired surrogates (Cs) are refused
everywhere. A NUL never reaches a Python node: the sender's rosidl C conversion ends the string
there (`rosidl_runtime_c__String__assign` copies up to the first NUL), so the server sees a
shorter text; clients written here refuse it before sending (:func:`text_error` on their side).
"""
from __future__ import annotations

import unicodedata

WHITESPACE_CONTROLS = "\t\n\r"


def text_error(text, field: str, max_chars: int, whitespace: bool = False) -> str | None:
    """Why ``text`` is not acceptable as ``field``, or None. ``whitespace``: tab, newline and
    carriage return are allowed (free text); every other control character is refused."""
    if not isinstance(text, str):
        return f"{field} must be a string, got {type(text).__name__}"
    if len(text) > max_chars:
        return f"{field} has {len(text)} characters, more than {max_chars}"
    allowed = WHITESPACE_CONTROLS if whitespace else ""
    bad = [c for c in text if unicodedata.category(c) in ("Cc", "Cs") and c not in allowed]
    if bad:
        return f"{field} contains {len(bad)} control character(s), e.g. {bad[0]!r}"
    return None
