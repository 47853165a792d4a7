#!/bin/sh
# Runs every study (experiments/study-*.toml) with rct sweep and writes the report with rct report.
#   experiments/run-studies.sh [--quick] [RCT] [SWEEP_DIR] [REPORT_DIR]
# defaults: build/release/rct, build/studies (build/studies-quick), results/studies
# (build/studies-quick/report). Finished runs are kept: rerunning resumes.
set -eu
quick=
if [ "${1:-}" = "--quick" ]; then quick=--quick; shift; fi
rct=${1:-build/release/rct}
sweeps=${2:-build/studies${quick:+-quick}}
report=${3:-${quick:+$sweeps/report}}
report=${report:-results/studies}
dirs=
for f in experiments/study-*.toml; do
  name=$(basename "$f" .toml)
  name=${name#study-}
  start=$(date +%s)
  "$rct" sweep "$f" $quick --out "$sweeps/$name"
  echo "study $name: $(($(date +%s) - start)) s" >&2
  dirs="$dirs $sweeps/$name"
done
# shellcheck disable=SC2086 # the directory list is meant to split
"$rct" report $dirs --out "$report"
