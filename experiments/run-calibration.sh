#!/usr/bin/env bash
# The calibrated reading of the paper, end to end (about 30 minutes on 2 cores):
#   1. the plant's open choices fitted to the uncompensated rows    -> results/calibration/plant
#   2. the learning setup fitted to Table 1's network rows           -> results/calibration/network
#      and experiments/paper-calibrated.toml
#   2b. the same with the network rows' E_v fitted too (evidence only) -> results/calibration/network-with-ev
#   3. rct reproduce on the calibrated experiment (Tables 2-3 predicted) -> results/calibrated
# Usage: experiments/run-calibration.sh [--quick] [RCT]   (RCT defaults to build/release/rct)
# --quick runs the files' [quick] variants into build/calibration-quick/ (stage 2 still starts from
# the committed stage 1), leaving the committed results alone.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=()
out=results
calibrated=experiments/paper-calibrated.toml
if [ "${1:-}" = "--quick" ]; then
  quick=(--quick)
  out=build/calibration-quick
  calibrated=$out/paper-calibrated.toml
  shift
fi
rct=${1:-build/release/rct}
jobs=$(nproc)
"$rct" calibrate experiments/calibrate-plant.toml "${quick[@]}" --out "$out/calibration/plant" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-network.toml "${quick[@]}" --out "$out/calibration/network" \
  --experiment-out "$calibrated" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-network-with-ev.toml "${quick[@]}" \
  --out "$out/calibration/network-with-ev" --jobs "$jobs"
[ "${#quick[@]}" -eq 0 ] || exit 0  # a quick reproduction would be the full one: skip it
"$rct" reproduce --experiment "$calibrated" --out "$out/calibrated" --jobs "$jobs"
