#!/usr/bin/env bash
# Command-line behaviour of `rct`: good input works, bad input exits non-zero with one line on
# stderr naming the culprit, and no partial result files are left.
set -u
rct=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0

ok() { # ok NAME CMD...: must exit 0
  local name=$1; shift
  if "$@" >"$tmp/out" 2>"$tmp/err"; then pass=$((pass + 1)); else
    echo "FAIL $name: exit $? ($(head -c 300 "$tmp/err"))"; fail=$((fail + 1)); fi
}
bad() { # bad NAME PATTERN CMD...: must exit non-zero with one stderr line matching PATTERN
  local name=$1 pat=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if ((rc != 0)) && ((lines == 1)) && grep -Eq -- "$pat" "$tmp/err"; then pass=$((pass + 1)); else
    echo "FAIL $name: exit $rc, $lines stderr lines: $(head -c 300 "$tmp/err")"; fail=$((fail + 1)); fi
}

ok help "$rct" --help
ok model_csv "$rct" model --q 0,0.5,-0.3 --qd 0.1,0.2,0.3
grep -q '^D11,D12,D13,D22,D23,D33,Cqd1,Cqd2,Cqd3,G1,G2,G3,F1,F2,F3,x,y,z$' "$tmp/out" ||
  { echo "FAIL model_header"; fail=$((fail + 1)); }
ok model_json "$rct" model --q 0,0.5,-0.3 --format json
grep -q '"G2": ' "$tmp/out" || { echo "FAIL model_json_content"; fail=$((fail + 1)); }
bad model_bad_number "--q.*'x' is not a finite number" "$rct" model --q 0,x,0
bad model_wrong_count "--qd.*expected 3" "$rct" model --q 0,0,0 --qd 1,2
bad model_missing_q "--q is required" "$rct" model
bad model_bad_format "format" "$rct" model --q 0,0,0 --format xml
bad unknown_command "" "$rct" frobnicate

[ -f "$src/tests/cli_cases.sh" ] && . "$src/tests/cli_cases.sh"

echo "cli: $pass passed, $fail failed"
((fail == 0))
