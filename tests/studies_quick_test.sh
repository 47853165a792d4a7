#!/usr/bin/env bash
# The --quick variant of every study (experiments/study-*.toml) through rct sweep and rct report:
# what CI runs of the studies. Checks the report names every study, tallies the claims, and (where
# Debian's matplotlib is installed) draws a figure per study.
set -u
rct=$(realpath "$1")
src=$(realpath "$2")
# From the source tree, as experiments/run-studies.sh: a study's robot and path files are named
# relative to the current directory (docs/model.md, Robot files).
cd "$src" || exit 1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
dirs=()
for f in "$src"/experiments/study-*.toml; do
  name=$(basename "$f" .toml)
  name=${name#study-}
  if ! "$rct" sweep "$f" --quick --out "$tmp/$name" --jobs 2 --quiet >/dev/null; then
    echo "FAIL sweep --quick $f"; fail=$((fail + 1))
  fi
  dirs+=("$tmp/$name")
done
. "$src/tests/requirements.sh"
plots=--no-plots
have_matplotlib "studies quick" && plots=
"$rct" report "${dirs[@]}" --out "$tmp/report" $plots >/dev/null || { echo "FAIL report"; fail=$((fail + 1)); }
for d in "${dirs[@]}"; do
  name=$(basename "$d")
  grep -q "^## $name\$" "$tmp/report/README.md" || { echo "FAIL report lacks $name"; fail=$((fail + 1)); }
  [ -s "$tmp/report/$name.csv" ] || { echo "FAIL no $name.csv"; fail=$((fail + 1)); }
  if [ -z "$plots" ] && ! ls "$tmp/report/$name"-*.png >/dev/null 2>&1; then
    echo "FAIL no figure for $name"; fail=$((fail + 1))
  fi
done
# Several arms: a figure per arm (plots/report_figures.py).
if [ -z "$plots" ]; then
  for arm in puma560 panda; do
    [ -s "$tmp/report/arms-$arm.png" ] || { echo "FAIL no figure arms-$arm.png"; fail=$((fail + 1)); }
  done
fi
grep -q "^| 1\. Every NN scheme" "$tmp/report/README.md" || { echo "FAIL no claims table"; fail=$((fail + 1)); }
# Without an interpreter (or matplotlib): a warning, the report all the same, no figure links.
"$rct" report "${dirs[@]}" --out "$tmp/report3" --python "$tmp/no-python" >/dev/null 2>"$tmp/err" ||
  { echo "FAIL report without python"; fail=$((fail + 1)); }
grep -q "warning: figures not drawn" "$tmp/err" || { echo "FAIL no warning: $(cat "$tmp/err")"; fail=$((fail + 1)); }
if grep -q '\.png)' "$tmp/report3/README.md"; then echo "FAIL figure links without figures"; fail=$((fail + 1)); fi
# An unfinished sweep is refused, and nothing is written.
"$rct" sweep "$src/experiments/study-seeds.toml" --quick --out "$tmp/half" --shard 1/3 --quiet >/dev/null
if "$rct" report "$tmp/half" --out "$tmp/report2" --no-plots >/dev/null 2>"$tmp/err" || [ -e "$tmp/report2" ]; then
  echo "FAIL report of an unfinished sweep"; fail=$((fail + 1))
fi
grep -q "runs have no row yet" "$tmp/err" || { echo "FAIL message: $(cat "$tmp/err")"; fail=$((fail + 1)); }
echo "studies quick: ${#dirs[@]} studies, $fail failures"
((fail == 0))
