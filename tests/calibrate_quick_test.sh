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

echo "calibrate_quick: $pass passed, $fail failed"
((fail == 0))
