"""Checkpoints load weights-only: the committed weights do as they are, and a file whose
unpickling would run code is refused before any of it runs, by the package's loader and by the
diffusion loader when called as the nodes call it (inside weights_only_loads)."""
from __future__ import annotations

from pathlib import Path

import pytest
import torch

from grasp_nodes.checkpoints import FORCE_VAR, load_state, weights_only_loads
from grasp_nodes.diffusion.model import load_generator
from grasp_nodes.grounding.model import load_checkpoint
from grasp_nodes.vocabulary import load_vocabulary

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = [ROOT / "weights" / "diffusion" / "generator.pt", ROOT / "weights" / "grounding" / "model.pt"]


class Payload:
    """Unpickling this touches a file: the stand-in for code in a replaced weights file."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


@pytest.fixture
def evil(tmp_path):
    marker = tmp_path / "payload_ran"
    path = tmp_path / "evil.pt"
    torch.save({"config": {}, "model": {}, "state_dict": {}, "x": Payload(marker)}, path)
    return path, marker


@pytest.mark.parametrize("path", COMMITTED, ids=lambda p: p.parent.name)
def test_committed_weights_are_plain_tensors_and_data(path):
    state = load_state(path)
    assert isinstance(state, dict) and state


def test_package_loader_refuses_code(evil):
    path, marker = evil
    with pytest.raises(ValueError, match="refused"):
        load_state(path)
    with pytest.raises(ValueError):
        load_checkpoint(path, load_vocabulary())
    assert not marker.exists()


def test_the_nodes_way_of_loading_the_generator_refuses_code(evil, monkeypatch):
    path, marker = evil
    monkeypatch.delenv(FORCE_VAR, raising=False)
    with weights_only_loads():
        with pytest.raises(ValueError, match="not a grasp energy checkpoint"):
            load_generator(path)
    assert not marker.exists()
    import os
    assert FORCE_VAR not in os.environ          # restored after the block
    # and the real one still loads that way
    with weights_only_loads():
        assert load_generator(COMMITTED[0]).cfg is not None
