#!/usr/bin/env bash
# Regenerates the bundled scene bags in bags/ (deterministic for the seeds given).
set -euo pipefail
cd "$(dirname "$0")/.."
GN=${GN:-.venv/bin/grasp-nodes}
rm -rf bags/mug_handle bags/pot_handles
$GN scenes --out bags/mug_handle --target mug --seed 5 --frames 3 \
  --instruction "pick up the mug by its handle"
$GN scenes --out bags/pot_handles --target pot --seed 3 --frames 3 \
  --instruction "lift the pot with both hands by its handles"
