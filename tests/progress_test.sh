#!/usr/bin/env bash
# Progress on stderr: in a log (stderr a file) whole lines, no carriage return, the first and the
# final state among them; on a terminal (a pty, through script(1)) one line rewritten with \r.
#   tests/progress_test.sh RCT SOURCE_DIR
set -euo pipefail
rct=$1 source=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "progress_test: FAIL: $*"; exit 1; }

"$rct" sweep "$source/experiments/sweep-smoke.toml" --out "$tmp/log" --jobs 2 2>"$tmp/log.err" >/dev/null
grep -q $'\r' "$tmp/log.err" && fail "a carriage return in the sweep's log"
grep -q '^sweep: 0/[0-9]* runs, 0 diverged, 0.0 runs/s, 0 s left$' "$tmp/log.err" ||
  fail "no first progress line in the log: $(cat "$tmp/log.err")"
total=$(sed -n 's|^sweep: 0/\([0-9]*\) runs.*|\1|p' "$tmp/log.err")
grep -q "^sweep: $total/$total runs, " "$tmp/log.err" || fail "no final progress line in the log"
[ "$(grep -c '^sweep: ' "$tmp/log.err")" -le 4 ] || fail "more than a few lines for a short sweep"

if script -qec true /dev/null >/dev/null 2>&1; then
  script -qec "'$rct' sweep '$source/experiments/sweep-smoke.toml' --out '$tmp/tty'" /dev/null \
    >"$tmp/tty.out" 2>&1 </dev/null
  grep -q $'\rsweep: ' "$tmp/tty.out" || fail "no rewritten line on a terminal"
else
  echo "progress_test: note: script(1) cannot open a pty here: the terminal case is left out"
fi
echo "progress_test: ok"
