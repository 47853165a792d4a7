#!/usr/bin/env bash
# scripts/check-results.py, the comparison CI uses to prove that committed results regenerate:
# it passes what is the same result and fails every kind of difference it claims to catch.
set -u
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
others=(--other other) # the folder of "another experiment" in the fixtures below
same() { # same NAME: the comparison of $tmp/a with $tmp/b passes
  if python3 "$src/scripts/check-results.py" "$tmp/a" "$tmp/b" "${others[@]}" "${@:2}" >"$tmp/out" 2>&1; then
    pass=$((pass + 1))
  else
    echo "FAIL $1 (should match): $(cat "$tmp/out")"; fail=$((fail + 1))
  fi
}
differs() { # differs NAME PATTERN: the comparison fails and names the difference
  if ! python3 "$src/scripts/check-results.py" "$tmp/a" "$tmp/b" "${others[@]}" >"$tmp/out" 2>&1 &&
    grep -q -- "$2" "$tmp/out"; then
    pass=$((pass + 1))
  else
    echo "FAIL $1 (should differ with '$2'): $(cat "$tmp/out")"; fail=$((fail + 1))
  fi
}
fresh() { # two equal folders
  rm -rf "$tmp/a" "$tmp/b"
  mkdir -p "$tmp/a/timeseries" "$tmp/a/figures" "$tmp/a/other"
  printf 'id,Ep,status\nx,0.001,ok\ny,nan,diverged\n' >"$tmp/a/table1.csv"
  printf 't,q\n0,1.5\n' >"$tmp/a/timeseries/t.csv"
  printf '{"wall_s": 1.5, "git_commit": "abc", "runs": [{"eta": 0.1}]}\n' >"$tmp/a/run.json"
  printf '# Tables\n\n| a | b |\n' >"$tmp/a/tables.md"
  printf 'x' >"$tmp/a/figures/f.png"
  printf 'another experiment\n' >"$tmp/a/other/x.md"
  cp -r "$tmp/a" "$tmp/b"
  rm -r "$tmp/b/figures" "$tmp/b/other"
}

fresh
same identical
printf 'id,Ep,status\nx,1e-3,ok\ny,NaN,diverged\n' >"$tmp/b/table1.csv"
same equal_numbers_written_differently
printf '{"wall_s": 99, "git_commit": "def", "runs": [{"eta": 0.1}]}\n' >"$tmp/b/run.json"
same wall_time_and_commit_masked

fresh
printf 'id,Ep,status\nx,0.0010000001,ok\ny,nan,diverged\n' >"$tmp/b/table1.csv"
differs changed_cell "table1.csv:2: column Ep"
fresh
printf 'id,Ep,status\nx,0.001,ok\n' >"$tmp/b/table1.csv"
differs missing_row "table1.csv: 2 lines regenerated, 3 committed"
fresh
printf 'id,Ep,status\nx,0.001,diverged\ny,nan,diverged\n' >"$tmp/b/table1.csv"
differs changed_text_cell "column status"
fresh
printf '{"wall_s": 1.5, "git_commit": "abc", "runs": [{"eta": 0.2}]}\n' >"$tmp/b/run.json"
differs changed_json "runs\[0\]/eta"
fresh
printf '# Tables\n\n| a | c |\n' >"$tmp/b/tables.md"
differs changed_markdown "tables.md:3"
fresh
rm "$tmp/b/timeseries/t.csv"
differs no_longer_produced "committed but no longer produced"
fresh
rm -r "$tmp/b/timeseries"
differs folder_no_longer_produced "timeseries/t.csv: committed but no longer produced"
fresh
rm "$tmp/b/tables.md"
same not_regenerated_allowed --not-regenerated tables.md
fresh
others=()
differs another_experiment_not_named "other/x.md: committed but no longer produced"
others=(--other other)
printf 'new\n' >"$tmp/b/extra.md"
differs not_committed "regenerated but not committed"

echo "check-results: $pass passed, $fail failed"
((fail == 0))
