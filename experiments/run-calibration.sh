#!/usr/bin/env bash
# The two fitted readings of the paper, end to end (about 18 minutes on 2 cores).
# The calibrated reading:
#   1. the plant's open choices fitted to the uncompensated rows    -> results/calibration/plant
#   2. the learning setup fitted to Table 1's network rows           -> results/calibration/network
#      and experiments/paper-calibrated.toml
#   2b. the same with the network rows' E_v fitted too (evidence only) -> results/calibration/network-with-ev
#   3. rct reproduce on the calibrated experiment (Tables 2-3 predicted) -> results/calibrated
# The sensing reading:
#   4. the plant fitted to Table 1's uncompensated row alone          -> results/calibration/sensing-plant
#   5. the encoders, the velocity filter's cutoff and the paper's eta scale fitted to Table 1's network rows (all
#      three measures, three seeds)   -> results/calibration/sensing-network, experiments/paper-sensing.toml
#   6. rct reproduce on it (Tables 2-3 and Table 2's uncompensated row predicted) -> results/sensing
# and the readings side by side (with the default one, results/)  -> results/readings.md
# Usage: experiments/run-calibration.sh [--quick] [RCT]   (RCT defaults to build/release/rct)
# --quick runs the files' [quick] variants into build/calibration-quick/ (stages 2 and 5 still start from
# the committed stages 1 and 4), leaving the committed results alone.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=()
out=results
calibrated=experiments/paper-calibrated.toml
sensing=experiments/paper-sensing.toml
if [ "${1:-}" = "--quick" ]; then
  quick=(--quick)
  out=build/calibration-quick
  calibrated=$out/paper-calibrated.toml
  sensing=$out/paper-sensing.toml
  shift
fi
rct=${1:-build/release/rct}
jobs=$(nproc)
"$rct" calibrate experiments/calibrate-plant.toml "${quick[@]}" --out "$out/calibration/plant" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-network.toml "${quick[@]}" --out "$out/calibration/network" \
  --experiment-out "$calibrated" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-network-with-ev.toml "${quick[@]}" \
  --out "$out/calibration/network-with-ev" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-sensing-plant.toml "${quick[@]}" \
  --out "$out/calibration/sensing-plant" --jobs "$jobs"
"$rct" calibrate experiments/calibrate-sensing-network.toml "${quick[@]}" \
  --out "$out/calibration/sensing-network" --experiment-out "$sensing" --jobs "$jobs"
[ "${#quick[@]}" -eq 0 ] || exit 0  # a quick reproduction would be the full one: skip it
"$rct" reproduce --experiment "$calibrated" --out "$out/calibrated" --jobs "$jobs"
"$rct" reproduce --experiment "$sensing" --out "$out/sensing" --jobs "$jobs"
python3 plots/compare_readings.py "$out/readings.md" default="$out" calibrated="$out/calibrated" \
  sensing="$out/sensing"
