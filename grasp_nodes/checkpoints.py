"""Loading checkpoints without running code from them.

A ``torch.load`` with ``weights_only=False`` unpickles whatever the file holds: a replaced
weights file would run its code in the node. Every checkpoint here stores only tensors and plain
containers of numbers, strings and lists (dicts, lists, tuples), which ``weights_only=True``
accepts; the committed files under weights/ load that way unchanged (test/unit/test_checkpoints.py).

* :func:`load_state` is the loader for code in this package.
* :func:`weights_only_loads` makes every ``torch.load`` inside a ``with`` block weights-only,
  whatever its call site passes (torch's ``TORCH_FORCE_WEIGHTS_ONLY_LOAD``, read per call): the
  nodes load their models inside one, so a loader they call into is safe too.
* :func:`enforce_weights_only` sets the same for the whole process: every node process does at
  start (``nodes.common.run``), and bringup and the launch file put it in every node's
  environment.
"""
from __future__ import annotations

import contextlib
import os
import pickle
from pathlib import Path

FORCE_VAR = "TORCH_FORCE_WEIGHTS_ONLY_LOAD"


def enforce_weights_only() -> None:
    """Make every later torch.load of this process weights-only (torch reads it per call)."""
    os.environ[FORCE_VAR] = "1"


@contextlib.contextmanager
def weights_only_loads():
    """Every torch.load in the block is weights-only (the variable is restored after it)."""
    before = os.environ.get(FORCE_VAR)
    os.environ[FORCE_VAR] = "1"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(FORCE_VAR, None)
        else:
            os.environ[FORCE_VAR] = before


def load_state(path: str | Path, device: str = "cpu"):
    """``torch.load(path, weights_only=True)``; a file that holds anything else (an object
    whose unpickling would run code) raises ValueError naming the path."""
    import torch
    try:
        return torch.load(Path(path), map_location=device, weights_only=True)
    except pickle.UnpicklingError as e:
        first = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise ValueError(f"{path} holds more than tensors and plain data: refused ({first[:200]})") from None
