#!/usr/bin/env bash
# On a real Slurm: starts munged, slurmctld and slurmd for this one machine (private config,
# ports and state directory), submits the job array `rct sweep --emit slurm` writes for a small
# sweep, waits for its merge job, and checks the merged CSV equals a local `rct sweep` of the same
# file. Stops every daemon it started, by PID. It installs nothing: Debian's Slurm packages come
# from `scripts/install-deps.sh --with-slurm` (.ci/run calls it). Exit 77 (ctest: skipped) when not
# root or when those packages are not installed; with CI=true either one fails. Everything after
# those two checks is a hard failure.
set -u
rct=$1
src=$2
. "$src/tests/requirements.sh"
sweep=$src/experiments/sweep-smoke.toml
((EUID == 0)) || skip_test slurm "needs root to run Slurm's daemons"
for p in slurmctld slurmd slurm-client munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    skip_test slurm "Debian's $p is not installed: run scripts/install-deps.sh --with-slurm"
done

tmp=$(mktemp -d /tmp/rct-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/log/*.log "$tmp"/out/slurm/*.log; do [ -e "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; exit 1; }

mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 600 "$tmp/munge/munge.key"
/usr/sbin/munged -F --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/seed" >"$tmp/log/munged-out.log" 2>&1 &
pids+=($!)

host=$(hostname -s)
port=$((20000 + ($$ % 4000) * 2))
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=rcttest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=rct Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
/usr/sbin/slurmctld -D -i >"$tmp/log/slurmctld-out.log" 2>&1 &
pids+=($!)
sleep 1
/usr/sbin/slurmd -D >"$tmp/log/slurmd-out.log" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 120); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then up=1; break; fi
  sleep 0.5
done
((up)) || fail "the node did not come up"

# With site options: the array throttled to 2 tasks at once, SIGTERM asked 60 s before the limit,
# one more #SBATCH line as a site would add it.
"$rct" sweep "$sweep" --out "$tmp/out" --emit slurm --shards 3 --jobs 1 --time 00:20:00 \
  --array-parallelism 2 --signal-before 60 --sbatch=--comment=rct-slurm-test >/dev/null || fail "emit"
for line in '#SBATCH --array=1-3%2' '#SBATCH --signal=B:TERM@60' '#SBATCH --comment=rct-slurm-test'; do
  grep -qx -- "$line" "$tmp/out/slurm/sweep.sbatch" || fail "sweep.sbatch lacks '$line'"
done
sh "$tmp/out/slurm/submit.sh" >/dev/null || fail "submit"
for _ in $(seq 600); do
  [ -e "$tmp/out/merged.csv" ] && break
  sleep 0.5
done
[ -e "$tmp/out/merged.csv" ] || fail "no merged.csv after 300 s"
for k in 1 2 3; do [ -e "$tmp/out/shard-$k-of-3.csv" ] || fail "shard $k of 3 did not run"; done

"$rct" sweep "$sweep" --out "$tmp/local" --jobs 2 --quiet >/dev/null || fail "local sweep"
"$rct" merge "$tmp/local" -o "$tmp/local.csv" >/dev/null || fail "local merge"
cmp -s "$tmp/out/merged.csv" "$tmp/local.csv" || fail "the Slurm result differs from the local one"
# Preemption as a site does it: `scancel --batch --signal=TERM` reaches rct through the batch
# shell's exec; the task stops after its run in flight with whole rows and "interrupted", and
# submitting the same scripts again resumes to the merge of an uninterrupted sweep.
pre=$src/tests/data/sweep-kill.toml
"$rct" sweep "$pre" --out "$tmp/pre" --emit slurm --shards 1 --jobs 1 --time 00:20:00 >/dev/null ||
  fail "emit (preemption)"
job=$(sbatch --parsable "$tmp/pre/slurm/sweep.sbatch") || fail "submit (preemption)"
job=${job%%;*}
rows() { [ -e "$1" ] && echo $(($(grep -c '' "$1") - 1)) || echo 0; }
for _ in $(seq 600); do (($(rows "$tmp/pre/shard-1-of-1.csv") >= 3)) && break; sleep 0.2; done
scancel --batch --signal=TERM "$job" || fail "scancel --signal=TERM"
for _ in $(seq 300); do squeue -h -j "$job" 2>/dev/null | grep -q . || break; sleep 0.2; done
grep -q "interrupted: " "$tmp/pre/slurm/shard-1.log" || fail "the task was not interrupted by SIGTERM"
done_rows=$(rows "$tmp/pre/shard-1-of-1.csv")
((done_rows < 32)) || fail "the sweep ended before the signal ($done_rows rows)"
[ "$(tail -c 1 "$tmp/pre/shard-1-of-1.csv" | od -An -c | tr -d ' ')" = '\n' ] ||
  fail "the shard's last row is torn"
sh "$tmp/pre/slurm/submit.sh" >/dev/null || fail "resubmit (preemption)"
for _ in $(seq 600); do [ -e "$tmp/pre/merged.csv" ] && break; sleep 0.5; done
[ -e "$tmp/pre/merged.csv" ] || fail "no merged.csv after the resubmission"
"$rct" sweep "$pre" --out "$tmp/pre-local" --jobs 2 --quiet >/dev/null || fail "local sweep (preemption)"
"$rct" merge "$tmp/pre-local" -o "$tmp/pre-local.csv" >/dev/null || fail "local merge (preemption)"
cmp -s "$tmp/pre/merged.csv" "$tmp/pre-local.csv" || fail "the resumed Slurm sweep differs from the local one"
echo "slurm test: preempted with scancel --signal=TERM after $done_rows of 32 runs; resubmitted, its merge equals the local sweep"
echo "slurm test: 3 array tasks and the merge job ran; merged CSV ($(($(wc -l <"$tmp/local.csv") - 1)) runs) equals the local sweep"
