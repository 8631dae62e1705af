#!/usr/bin/env python3
"""Train the part-grounding network (see grasp_nodes/grounding/train.py and docs/grounding.md)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from grasp_nodes.grounding.train import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main())
