#!/usr/bin/env bash
# Checks that the committed results are what this code produces; CI runs it after the tests.
#   scripts/check-committed-results.sh [BUILD_DIR [PART...]]   (default build/release, every part)
# PART: default calibrated sensing baselines baselines-sensing studies sweeps calibration (the
# headings below).
# Each result is regenerated into a temporary folder and compared with the committed one by
# scripts/check-results.py (CSV cells equal after parsing; run.json's wall time and commit masked).
#
# Regenerated in full:
#   results/                  rct reproduce, experiments/paper.toml
#   results/calibrated/       rct reproduce, experiments/paper-calibrated.toml
# Too slow to regenerate in full here (minutes to an hour), so checked in part:
#   results/sensing/          (2.3 min) the same experiment at claim_seeds = 1: every table,
#                             tables.md, cycles.csv, paper_eta.csv and the time series; the
#                             ten-seed claim_seeds.csv and claims.md, and run.json, are not rerun
#   results/baselines/        (30 min) four rows of Table 1 (uncompensated, A at its own seed,
#                             pid, slotine_li) in table1.csv and tuned_gains.csv; the other rows,
#                             seeds and tables, and tables.md, cycles.csv, converged.csv,
#                             seed_cycles.csv, claim_seeds.csv and run.json, which hold them all,
#                             are not rerun
#   results/baselines-sensing/  the same four rows under experiments/baselines-sensing.toml
#   results/studies/          (2.5 min) every 25th run of each study (at least one; of the arms
#                             study every 78th, four runs of 312, each a 30-cycle search on a
#                             full arm; of low-gains every 53rd) rerun, the rest
#                             taken from the committed CSV: the sweep must accept those rows as its
#                             own (same ids, same columns) and the rerun rows must come out as
#                             committed; then the whole report regenerates from the merged CSVs
#   results/fidelity/         low-gains-ablation.md from those studies and the committed stability
#                             edges (low-gains-edges.csv, bisected by experiments/low-gains-ablation.py
#                             with the Python module in about 1.5 min: not rerun)
#   results/sweeps/           the same for sweep-gains.csv
#   results/calibration/      (18 min with the two reproductions) not rerun: only
#                             experiments/paper-calibrated.toml and paper-sensing.toml must be the
#                             network and sensing-network fits' best.toml (the reproductions above
#                             are checked from them). The stages' own files are guarded only by
#                             the tests: the synthetic recoveries and every stage's --quick variant
#                             (ctest calibrate_quick)
#   results/readings.md       regenerated from the committed readings by the tests (ctest cli)
#   results/tuner-comparison.csv, -rows.csv  (twelve reproductions) not checked
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
(($#)) && shift
all_parts=(default calibrated sensing baselines baselines-sensing studies sweeps calibration)
parts=("${@:-${all_parts[@]}}")
for part in "${parts[@]}"; do
  [[ " ${all_parts[*]} " == *" $part "* ]] ||
    { echo "check-committed-results: unknown part '$part' (${all_parts[*]})" >&2; exit 2; }
done
rct=$build/rct
[ -x "$rct" ] || { echo "check-committed-results: $rct not found: build first" >&2; exit 2; }
jobs=$(nproc)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rct-check-results.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0
compare() { # compare COMMITTED REGENERATED [check-results options]
  python3 scripts/check-results.py "$@" || failed=1
}
timed() { # timed LABEL COMMAND...: runs the command, then prints how long it took
  local label=$1 start=$SECONDS
  shift
  "$@"
  echo "check-committed-results: $label took $((SECONDS - start)) s"
}
reproduce() { # reproduce EXPERIMENT OUT
  "$rct" reproduce --experiment "$1" --out "$2" --jobs "$jobs" --no-plots --quiet >/dev/null
}
# A copy of an experiment file with its paper values found from anywhere and a line changed.
experiment_copy() { # experiment_copy FILE OUT SED-EXPRESSION
  sed -e "s#^paper_values = \"paper_tables.csv\"#paper_values = \"$PWD/experiments/paper_tables.csv\"#" \
    -e "$3" "$1" >"$2"
}

# --- in full ---
part_default() {
  timed reproduce reproduce experiments/paper.toml "$tmp/default"
  compare results "$tmp/default" --not-regenerated readings.md --not-regenerated tuner-comparison.csv \
    --not-regenerated tuner-comparison-rows.csv \
    --other baselines --other baselines-sensing --other calibrated --other calibration \
    --other sensing --other studies \
    --other sweeps --other fidelity
}
part_calibrated() {
  timed reproduce-calibrated reproduce experiments/paper-calibrated.toml "$tmp/calibrated"
  compare results/calibrated "$tmp/calibrated"
}

# --- in part ---
part_sensing() {
  experiment_copy experiments/paper-sensing.toml "$tmp/sensing.toml" 's/^claim_seeds = .*/claim_seeds = 1/'
  grep -qx 'claim_seeds = 1' "$tmp/sensing.toml" ||
    { echo "experiments/paper-sensing.toml: no claim_seeds line to set to 1"; failed=1; return; }
  timed reproduce-sensing-one-seed reproduce "$tmp/sensing.toml" "$tmp/sensing"
  # tables.md names the file it was run from: the copy's name is the one difference allowed.
  sed -i "s#\`$tmp/sensing.toml\`#\`experiments/paper-sensing.toml\`#" "$tmp/sensing/tables.md"
  rm -f "$tmp/sensing/claim_seeds.csv" "$tmp/sensing/claims.md" "$tmp/sensing/run.json"
  compare results/sensing "$tmp/sensing" --not-regenerated claim_seeds.csv \
    --not-regenerated claims.md --not-regenerated run.json
}

# Baselines: four rows of Table 1 (uncompensated, RCT A, pid, Slotine-Li: a network row at its
# seeds, the guard's E_v bound and its margin at work), against the same rows of the committed
# files. The sensing variant extends the same four-row file.
baselines_four_rows() { # baselines_four_rows COMMITTED_DIR COMMITTED_COPY
  python3 - experiments/baselines.toml "$tmp/baselines.toml" "$1" "$2" <<'PY'
import csv, io, os, re, sys
keep = {"uncompensated", "A", "pid", "slotine_li"}
text = open(sys.argv[1]).read()
head, *blocks = re.split(r"(?m)^\[\[config\]\]\n", text)
def field(block, key):
    m = re.search(rf'(?m)^{key} = "?([^"\n]*)"?\s*$', block)
    return m.group(1) if m else None
rows = [b for b in blocks if field(b, "table") == "1" and field(b, "scheme") in keep]
assert len(rows) == len(keep) and not re.search(r"(?m)^paper_values", head), \
    "baselines.toml changed shape: update scripts/check-committed-results.sh"
# One seed: a row's own seed runs as it does among five (the other seeds feed only files that
# hold every row, which are not compared).
head, n = re.subn(r"(?m)^claim_seeds = \d+$", "claim_seeds = 1", head)
assert n == 1, "baselines.toml: no claim_seeds line to set to 1"
open(sys.argv[2], "w").write(head + "".join("[[config]]\n" + b for b in rows))
os.makedirs(sys.argv[4])
for name in ("table1.csv", "tuned_gains.csv"):
    table = list(csv.reader(open(os.path.join(sys.argv[3], name))))
    col = table[0].index("scheme")
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(
        [table[0]] + [r for r in table[1:] if r[0] == "1" and r[col] in keep])
    open(os.path.join(sys.argv[4], name), "w").write(out.getvalue())
PY
}
baselines_generated_in_part() { # what the four rows cannot regenerate
  (cd "$1" && rm -f tables.md cycles.csv converged.csv run.json)
}
part_baselines() {
  baselines_four_rows results/baselines "$tmp/baselines-committed"
  timed reproduce-baselines-table-1-four-rows reproduce "$tmp/baselines.toml" "$tmp/baselines"
  baselines_generated_in_part "$tmp/baselines"
  compare "$tmp/baselines-committed" "$tmp/baselines"
}
part_baselines-sensing() {
  baselines_four_rows results/baselines-sensing "$tmp/baselines-sensing-committed"
  sed "s#^extends = \"baselines.toml\"#extends = \"$tmp/baselines.toml\"#" \
    experiments/baselines-sensing.toml >"$tmp/baselines-sensing.toml"
  grep -q "^extends = \"$tmp/baselines.toml\"" "$tmp/baselines-sensing.toml" ||
    { echo "experiments/baselines-sensing.toml: no extends line to redirect"; failed=1; return; }
  timed reproduce-baselines-sensing-table-1-four-rows reproduce "$tmp/baselines-sensing.toml" \
    "$tmp/baselines-sensing"
  baselines_generated_in_part "$tmp/baselines-sensing"
  compare "$tmp/baselines-sensing-committed" "$tmp/baselines-sensing"
}

# A sweep resumed from its committed merged CSV with every STRIDE-th run dropped (25 unless
# given) reruns those runs.
resumed_sweep() { # resumed_sweep SWEEP_FILE COMMITTED_CSV DIR [STRIDE]
  mkdir -p "$3"
  awk -v stride="${4:-25}" 'NR == 1 || (NR - 2) % stride != 0' "$2" >"$3/shard-1-of-1.csv"
  local kept dropped said
  kept=$(($(wc -l <"$3/shard-1-of-1.csv") - 1))
  dropped=$(($(wc -l <"$2") - 1 - kept))
  said=$("$rct" sweep "$1" --out "$3" --jobs "$jobs" --quiet)
  if [[ $said != *"($kept already done, $dropped run now"* ]]; then
    echo "$1: expected $kept runs taken from $2 and $dropped rerun; rct sweep said: $said"
    failed=1
  fi
}
# The arms study's runs are each a 30-cycle search on a six- or seven-joint arm (about 20 times a
# two-cycle search on the paper's arm): every 78th, four of its 312, keeps CI's time; of the
# low-gain ablations' searches every 53rd (11 of 592).
declare -A study_stride=([arms]=78 [low-gains]=53)
studies_in_part() {
  local dirs=() f name
  for f in experiments/study-*.toml; do
    name=$(basename "$f" .toml)
    name=${name#study-}
    resumed_sweep "$f" "results/studies/$name.csv" "$tmp/studies/$name" "${study_stride[$name]:-25}"
    dirs+=("$tmp/studies/$name")
  done
  "$rct" report "${dirs[@]}" --out "$tmp/studies-report" >/dev/null
  # The ablations' table from the regenerated studies and the committed stability edges.
  python3 experiments/low-gains-ablation.py --studies "$tmp/studies-report" \
    --edges-from results/fidelity/low-gains-edges.csv "$tmp/fidelity" >/dev/null
}
part_studies() {
  timed studies-in-part studies_in_part
  compare results/studies "$tmp/studies-report"
  compare results/fidelity "$tmp/fidelity" --not-regenerated low-gains-edges.csv
}
sweep_in_part() {
  resumed_sweep experiments/sweep-gains.toml results/sweeps/sweep-gains.csv "$tmp/sweep-gains"
  mkdir -p "$tmp/sweeps"
  "$rct" merge "$tmp/sweep-gains" -o "$tmp/sweeps/sweep-gains.csv" >/dev/null
}
part_sweeps() {
  timed sweep-gains-every-25th-run sweep_in_part
  compare results/sweeps "$tmp/sweeps"
}

# The calibrated experiments are the fits' own output.
part_calibration() {
  local pair best experiment
  for pair in network:paper-calibrated sensing-network:paper-sensing; do
    best=results/calibration/${pair%%:*}/best.toml
    experiment=experiments/${pair##*:}.toml
    if ! diff <(grep -v '^paper_values = ' "$best") <(grep -v '^paper_values = ' "$experiment") >/dev/null; then
      echo "$experiment is not $best (apart from paper_values): rerun experiments/run-calibration.sh"
      failed=1
    else
      echo "check-results: $experiment is $best"
    fi
  done
}

for part in "${parts[@]}"; do "part_$part"; done
if ((failed)); then
  echo "check-committed-results: the committed results do not match this code" >&2
  exit 1
fi
echo "check-committed-results: the committed results checked (${parts[*]}) match this code"
