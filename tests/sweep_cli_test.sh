#!/usr/bin/env bash
# `rct sweep` and `rct merge` as real processes: SIGKILL at arbitrary moments and SIGINT, then
# resume, must give the merged CSV of an uninterrupted run byte for byte; shards merge to the
# same; bad input fails with one line and writes nothing; the Slurm scripts are well formed.
set -u
rct=$1
src=$2
sweep=$src/tests/data/sweep-kill.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { # check NAME CONDITION-EXIT-STATUS
  if [ "$2" -eq 0 ]; then pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi
}

# The reference: one uninterrupted run.
"$rct" sweep "$sweep" --out "$tmp/ref" --jobs 2 --quiet >/dev/null 2>&1
"$rct" merge "$tmp/ref" -o "$tmp/ref.csv" >/dev/null
check reference_rows $([ "$(wc -l <"$tmp/ref.csv")" -eq 33 ]; echo $?)

# Signals are sent on events, not after fixed sleeps: once the shard file has grown to a given
# number of rows (polled), with a bounded wait, so a fast machine cannot finish first and a slow
# (sanitizer) build is not killed before its first row.
shard_rows() { # rows in a shard file (its header excluded; a torn last line is not counted)
  if [ -f "$1" ]; then echo $(($(wc -l <"$1") - 1)); else echo -1; fi
}
wait_for() { # wait_for PID CONDITION...: until the condition holds (0), PID ends or 120 s pass (1)
  local pid=$1 deadline=$((SECONDS + 120))
  shift
  until "$@"; do
    kill -0 "$pid" 2>/dev/null && ((SECONDS < deadline)) || return 1
    sleep 0.01
  done
}
has_rows() { (($(shard_rows "$1") >= $2)); }

# SIGKILL at several moments, resuming each time, until the sweep completes: once as soon as the
# manifest exists, then each time two more rows have landed.
shard=$tmp/killed/shard-1-of-1.csv
kills=0 attempts=0
for step in manifest 2 2 2 2 2; do
  "$rct" sweep "$sweep" --out "$tmp/killed" --jobs 2 --quiet >/dev/null 2>&1 &
  pid=$!
  attempts=$((attempts + 1))
  if [ "$step" = manifest ]; then
    wait_for "$pid" test -e "$tmp/killed/manifest.txt"
  else
    wait_for "$pid" has_rows "$shard" $(($(shard_rows "$shard") + step))
  fi
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  [ $? -eq 137 ] && kills=$((kills + 1))
done
check every_kill_landed_mid_sweep $([ "$kills" -eq "$attempts" ] && [ "$(shard_rows "$shard")" -lt 32 ]; echo $?)
"$rct" sweep "$sweep" --out "$tmp/killed" --jobs 2 --quiet >/dev/null 2>&1
check resume_after_sigkill_completes $?
"$rct" merge "$tmp/killed" -o "$tmp/killed.csv" >/dev/null
cmp -s "$tmp/ref.csv" "$tmp/killed.csv"
check sigkill_resume_identical $?

# SIGINT, and SIGTERM (what a cluster sends before its SIGKILL: Slurm at --signal-before or on
# preemption), once the first row has landed: stops after the runs in flight with status 130,
# keeps whole rows, then resumes to the same bytes.
for sig in INT TERM; do
  d=$tmp/sig$sig
  "$rct" sweep "$sweep" --out "$d" --jobs 1 >/dev/null 2>"$d.err" &
  pid=$!
  wait_for "$pid" has_rows "$d/shard-1-of-1.csv" 1
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  check "sig${sig}_status_130" $([ "$rc" -eq 130 ]; echo $?)
  grep -q "interrupted: .* run the same command to resume" "$d.err"
  check "sig${sig}_message" $?
  rows=$(shard_rows "$d/shard-1-of-1.csv")
  check "sig${sig}_kept_whole_rows" $([ "$rows" -ge 1 ] && [ "$rows" -lt 32 ] && [ "$(tail -c 1 "$d/shard-1-of-1.csv" | od -An -c | tr -d ' ')" = '\n' ]; echo $?)
  "$rct" sweep "$sweep" --out "$d" --jobs 2 --quiet >/dev/null 2>&1
  "$rct" merge "$d" -o "$d.csv" >/dev/null
  cmp -s "$tmp/ref.csv" "$d.csv"
  check "sig${sig}_resume_identical" $?
done

# Shards, one process each, merge to the same bytes.
for k in 1 2 3 4 5; do "$rct" sweep "$sweep" --out "$tmp/sh" --shard "$k/5" --jobs 1 --quiet >/dev/null 2>&1; done
"$rct" merge "$tmp/sh" -o "$tmp/sh.csv" >/dev/null
cmp -s "$tmp/ref.csv" "$tmp/sh.csv"
check shards_merge_identical $?

# Missing shards: merge refuses (one line, no file); --partial writes with a warning.
"$rct" sweep "$sweep" --out "$tmp/half" --shard 1/2 --jobs 2 --quiet >/dev/null 2>&1
"$rct" merge "$tmp/half" -o "$tmp/half.csv" >/dev/null 2>"$tmp/err"
check merge_missing_fails $([ $? -ne 0 ] && [ ! -e "$tmp/half.csv" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "runs have no row yet" "$tmp/err"; echo $?)
"$rct" merge "$tmp/half" -o "$tmp/half.csv" --partial >/dev/null 2>"$tmp/err"
check merge_partial $([ $? -eq 0 ] && grep -q "warning" "$tmp/err" && [ -s "$tmp/half.csv" ]; echo $?)

# Bad input: one line on stderr, non-zero, nothing written.
printf '[axes]\nscheme = ["A", "Q"]\n' >"$tmp/bad.toml"
"$rct" sweep "$tmp/bad.toml" --out "$tmp/bad" >/dev/null 2>"$tmp/err"
check bad_sweep $([ $? -ne 0 ] && [ ! -e "$tmp/bad" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "scheme=Q" "$tmp/err"; echo $?)
"$rct" sweep "$sweep" --out "$tmp/bad2" --shard 3/2 >/dev/null 2>"$tmp/err"
check bad_shard $([ $? -ne 0 ] && [ ! -e "$tmp/bad2" ] && grep -q -- "--shard '3/2'" "$tmp/err"; echo $?)
"$rct" sweep "$sweep" --out "$tmp/ref" --no-resume >/dev/null 2>"$tmp/err"
check no_resume_refuses $([ $? -ne 0 ] && grep -q "already holds a sweep" "$tmp/err"; echo $?)
cp "$tmp/ref/manifest.txt" "$tmp/manifest.before"
"$rct" sweep "$src/experiments/sweep-smoke.toml" --out "$tmp/ref" --quiet >/dev/null 2>"$tmp/err"
check another_sweeps_dir_refused $([ $? -ne 0 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "manifest.txt: the manifest of another sweep" "$tmp/err" && cmp -s "$tmp/ref/manifest.txt" "$tmp/manifest.before"; echo $?)
"$rct" sweep "$sweep" --dry-run --shard 2/3 --jobs 2 >"$tmp/dry" 2>"$tmp/err"
check dry_run_times $([ $? -eq 0 ] && [ "$(grep -c '^shard [123]/3: [0-9]* runs, about [0-9.]* \(s\|min\|h\) at --jobs 2 (' "$tmp/dry")" -eq 3 ] && grep -q "^cost per sample: " "$tmp/dry"; echo $?)
"$rct" merge "$tmp/none" -o "$tmp/none.csv" >/dev/null 2>"$tmp/err"
check merge_not_a_sweep $([ $? -ne 0 ] && grep -q "no sweep manifest" "$tmp/err"; echo $?)

# Slurm scripts: an array over the shards and a merge job that depends on it.
"$rct" sweep "$sweep" --out "$tmp/sl" --emit slurm --shards 4 --jobs 2 >/dev/null
check slurm_emitted $([ -s "$tmp/sl/slurm/sweep.sbatch" ] && [ -s "$tmp/sl/slurm/merge.sbatch" ] && [ -s "$tmp/sl/slurm/submit.sh" ]; echo $?)
grep -q '^#SBATCH --array=1-4$' "$tmp/sl/slurm/sweep.sbatch" &&
  grep -q -- '--shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"' "$tmp/sl/slurm/sweep.sbatch" &&
  grep -q -- '--dependency=afterok:' "$tmp/sl/slurm/submit.sh"
check slurm_content $?
sh -n "$tmp/sl/slurm/sweep.sbatch" && sh -n "$tmp/sl/slurm/merge.sbatch" && sh -n "$tmp/sl/slurm/submit.sh"
check slurm_syntax $?

echo "sweep cli: $pass passed, $fail failed"
((fail == 0))
