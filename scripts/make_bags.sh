#!/usr/bin/env bash
# Regenerates the bundled scene bags in bags/ (deterministic for the seeds given).
set -euo pipefail
cd "$(dirname "$0")/.."
GN=${GN:-.venv/bin/grasp-nodes}
rm -rf bags/mug_handle bags/basin_rim bags/pot_handles
$GN scenes --out bags/mug_handle --target mug --seed 5 --frames 3 \
  --instruction "pick up the mug by its handle"
$GN scenes --out bags/basin_rim --target basin --seed 2 --frames 3 --min-objects 2 --max-objects 3 \
  --instruction "lift the basin with both hands by its rim"
