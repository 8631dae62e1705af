#!/usr/bin/env bash
# Regenerates the bundled bag suite in bags/ (grasp_nodes/bags/suite.py; deterministic for its seeds).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
"$PY" -m grasp_nodes.bags.suite bags
