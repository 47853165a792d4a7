#!/usr/bin/env bash
# The shipped calibration stages in their --quick variants (what CI runs of them), the same
# files with --jobs 1 and --jobs 2 (the calibrated reading's two stages), each best.toml read back
# by rct as an experiment, and bad input: one stderr line naming file, line and key, and no output
# directory.
set -u
rct=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if "$@"; then pass=$((pass + 1)); else echo "FAIL: $*"; fail=$((fail + 1)); fi; }

. "$src/tests/requirements.sh"
plots=--no-plots
have_matplotlib "calibrate quick" && plots=
for stage in plant network sensing-plant sensing-network; do
  f="$src/experiments/calibrate-$stage.toml"
  check "$rct" calibrate "$f" --quick --out "$tmp/$stage" --jobs 2 --quiet $plots
  for file in fit.csv combinations.csv profile.csv identifiability.csv cells.csv residuals.md \
    best.toml; do
    check test -s "$tmp/$stage/$file"
  done
  check grep -q '^- Objective: \*\*' "$tmp/$stage/residuals.md"
  check grep -q '^## Local identifiability' "$tmp/$stage/residuals.md"
  check grep -q '^- Local starts: ' "$tmp/$stage/residuals.md"
  [ -z "$plots" ] && check test -s "$tmp/$stage/profile.png"
  # The calibrated experiment is one rct accepts: best.toml read back as an experiment (parsed
  # and validated, every row resolved, nothing run).
  check "$rct" reproduce --experiment "$tmp/$stage/best.toml" --dry-run --out "$tmp/$stage-rp"
  check test ! -e "$tmp/$stage-rp"
  case $stage in sensing-*) continue ;; esac
  # The same fit with one job as with two.
  check "$rct" calibrate "$f" --quick --out "$tmp/$stage-j1" --jobs 1 --quiet --no-plots
  check cmp -s "$tmp/$stage/fit.csv" "$tmp/$stage-j1/fit.csv"
  check cmp -s "$tmp/$stage/best.toml" "$tmp/$stage-j1/best.toml"
done
check grep -q 'fitted = \["Ep", "Ev", "Ec"\]' "$tmp/network/best.toml"
check grep -q '^## Held-out cells' "$tmp/network/residuals.md"
# The sensing reading's eta scale is the experiment's own key, not a [base] one; Table 2's
# uncompensated row is held out of its plant stage.
check grep -q '^paper_eta_scale = ' "$tmp/sensing-network/best.toml"
check grep -q '^claim_seeds = 10$' "$tmp/sensing-network/best.toml"
check grep -q '^| 2/low/uncompensated | Ep |' "$tmp/sensing-plant/residuals.md"

# Bad input: one line, non-zero, nothing written.
printf 'experiment = "%s"\n[[target]]\ntable = 1\ngains = "high"\nscheme = "uncompensated"\n[free]\n"sim.sample_time_s" = { values = [3e-3] }\n' \
  "$src/experiments/paper.toml" >"$tmp/bad.toml"
"$rct" calibrate "$tmp/bad.toml" --out "$tmp/badout" >"$tmp/out" 2>"$tmp/err"
rc=$?
check test "$rc" -ne 0
check test "$(wc -l <"$tmp/err")" -eq 1
check grep -q 'bad.toml:7: free.sim.sample_time_s: value 0.003' "$tmp/err"
check test ! -e "$tmp/badout"
"$rct" calibrate "$tmp/none.toml" --out "$tmp/badout" >"$tmp/out" 2>"$tmp/err"
check grep -q 'cannot read calibration file' "$tmp/err"

# Preemption: SIGTERM (what Slurm's --signal and scancel send) and SIGKILL in the middle of the
# plant stage, then the same command: the same files as the uninterrupted run above (the wall
# time aside), from the runs kept in DIR/.runs-journal.csv and the rest run.
f="$src/experiments/calibrate-plant.toml"
journal_lines() { cat "$1/.runs-journal.csv" 2>/dev/null | wc -l; }
same_outputs() { # same_outputs DIR: DIR's files are those of $tmp/plant
  local file
  for file in fit.csv combinations.csv profile.csv identifiability.csv cells.csv best.toml; do
    cmp -s "$tmp/plant/$file" "$1/$file" || { echo "differs: $1/$file"; return 1; }
  done
  cmp -s <(sed 's/simulations, [0-9.]* s$/simulations/' "$tmp/plant/residuals.md") \
    <(sed 's/simulations, [0-9.]* s$/simulations/' "$1/residuals.md")
}
for sig in TERM KILL; do
  d="$tmp/plant-$sig"
  "$rct" calibrate "$f" --quick --out "$d" --jobs 2 --quiet --no-plots >/dev/null 2>"$tmp/err" &
  pid=$!
  for _ in $(seq 600); do (($(journal_lines "$d") >= 40)) && break; sleep 0.05; done
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  check test ! -e "$d/fit.csv"  # stopped before its end: nothing but the journal written
  if [ "$sig" = TERM ]; then
    check test "$rc" -eq 130
    check grep -q "^rct: interrupted: [0-9]* runs kept in $d/.runs-journal.csv; run the same command to resume$" "$tmp/err"
  fi
  kept=$(journal_lines "$d")
  "$rct" calibrate "$f" --quick --out "$d" --jobs 2 --no-plots >/dev/null 2>"$tmp/err"
  check test $? -eq 0
  check grep -q "^calibrate: resuming with $((kept - 2)) runs kept in " "$tmp/err"
  check same_outputs "$d"
done
# Two processes on one directory: the second is refused while the first holds the journal.
d="$tmp/plant-two"
"$rct" calibrate "$f" --quick --out "$d" --jobs 1 --quiet --no-plots >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do (($(journal_lines "$d") >= 3)) && break; sleep 0.05; done
"$rct" calibrate "$f" --quick --out "$d" --jobs 1 --quiet --no-plots >/dev/null 2>"$tmp/err"
check test $? -ne 0
check grep -q "runs-journal.csv: in use by another rct process; wait for it to end, or stop it" "$tmp/err"
kill -KILL "$pid"
wait "$pid" 2>/dev/null
# A journal of another build, and a garbled line: refused, naming the file and what to do.
d="$tmp/plant-TERM"
cp "$d/.runs-journal.csv" "$tmp/journal"
sed -i '1s/ build [0-9a-f]*$/ build 0123456789abcdef/' "$d/.runs-journal.csv"  # a rebuild
"$rct" calibrate "$f" --quick --out "$d" --quiet --no-plots >/dev/null 2>"$tmp/err"
check test $? -ne 0
check test "$(wc -l <"$tmp/err")" -eq 1
check grep -q "runs-journal.csv: the runs of another build of rct (rct-calibration-journal 1 rct .* build 0123456789abcdef), which may compute them differently; delete it to rerun them" "$tmp/err"
cp "$tmp/journal" "$d/.runs-journal.csv"
sed -i '5s/,/;/' "$d/.runs-journal.csv"
"$rct" calibrate "$f" --quick --out "$d" --quiet --no-plots >/dev/null 2>"$tmp/err"
check test $? -ne 0
check grep -q "runs-journal.csv:5: not a line as rct writes them (garbled?); delete that line to rerun its run" "$tmp/err"

echo "calibrate_quick: $pass passed, $fail failed"
((fail == 0))
