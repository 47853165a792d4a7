#!/usr/bin/env bash
# Command-line behaviour of `rct`: good input works, bad input exits non-zero with one line on
# stderr naming the culprit, and no partial result files are left.
set -u
rct=$1
src=$2
. "$src/tests/requirements.sh"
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
ok version "$rct" --version
grep -Eq '^rct [0-9.]+ \(commit [^;]+; SUNDIALS 6\.[0-9.]+, NLopt 2\.[0-9.]+, Eigen 3\.[0-9.]+\)$' "$tmp/out" ||
  { echo "FAIL version line: $(cat "$tmp/out")"; fail=$((fail + 1)); }
# rct params: aligned text, CSV, and TOML that rct run --config accepts unchanged.
ok params_text "$rct" params
awk '{ print index($0, $2) }' "$tmp/out" | sort -u | wc -l | grep -qx 1 ||
  { echo "FAIL params: defaults not in one column"; fail=$((fail + 1)); }
grep -Eq '^task.centre_m +0.5,0.15,0.1 +circle centre' "$tmp/out" ||
  { echo "FAIL params: shortest numbers"; fail=$((fail + 1)); }
ok params_csv "$rct" params --format csv
head -1 "$tmp/out" | grep -qx 'key,default,description' && grep -q '^task.centre_m,"0.5,0.15,0.1",' "$tmp/out" ||
  { echo "FAIL params csv"; fail=$((fail + 1)); }
"$rct" params --format toml >"$tmp/params.toml"
ok params_toml_runs "$rct" run --config "$tmp/params.toml" --cycles 1 --set sim.measure_cycle=1
grep -q 'scheme=uncompensated gains=high' "$tmp/out" || { echo "FAIL params toml run: $(cat "$tmp/out")"; fail=$((fail + 1)); }
bad params_bad_format "format" "$rct" params --format yaml
# rct formats: docs/formats.md is its output, so the docs list exactly the keys the readers take.
ok formats "$rct" formats
diff -q "$tmp/out" "$src/docs/formats.md" >/dev/null ||
  { echo "FAIL formats: docs/formats.md differs from \`rct formats\` (regenerate it)"; fail=$((fail + 1)); }
ok formats_one "$rct" formats sweep
grep -q '^## \[quick\]' "$tmp/out" && ! grep -q '^## \[\[config\]\]' "$tmp/out" ||
  { echo "FAIL formats sweep"; fail=$((fail + 1)); }
bad formats_unknown "yaml" "$rct" formats yaml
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

ok list "$rct" list
for name in A B C feedforward uncompensated pid slotine_li lewis_nn ilc v vPD vP; do
  grep -Eq "^(scheme|signal) +$name " "$tmp/out" || { echo "FAIL list lacks $name"; fail=$((fail + 1)); }
done
grep -Eq "^scheme +pid .*; tunes pid.ki$" "$tmp/out" && grep -Eq "^scheme +B .*; tunes learning.eta$" "$tmp/out" &&
  ! grep -Eq "^scheme +uncompensated .*tunes" "$tmp/out" || { echo "FAIL list's tuned gains"; fail=$((fail + 1)); }
ok params "$rct" params

# rct run: a result row, a time series, and divergence as a result.
ok run_uncompensated "$rct" run --scheme uncompensated --gains high --cycles 1 --set sim.measure_cycle=1 --out "$tmp/r1" --timeseries
grep -q '^Ep,Ev,Ec,' "$tmp/r1/metrics.csv" && [ "$(wc -l <"$tmp/r1/metrics.csv")" -eq 2 ] &&
  [ "$(wc -l <"$tmp/r1/timeseries.csv")" -eq 4002 ] || { echo "FAIL run files"; fail=$((fail + 1)); }
ok run_diverges "$rct" run --kp 1e7 --kd 1e4 --cycles 1 --set sim.measure_cycle=1 --out "$tmp/r2" --timeseries
# The time series of a diverged run ends at the divergence: a header and fewer than the 4001
# samples of the whole cycle.
grep -q 'status=diverged: diverged at t = ' "$tmp/out" && grep -q ',diverged,' "$tmp/r2/metrics.csv" &&
  [ "$(wc -l <"$tmp/r2/timeseries.csv")" -gt 1 ] && [ "$(wc -l <"$tmp/r2/timeseries.csv")" -lt 4002 ] ||
  { echo "FAIL divergence result"; fail=$((fail + 1)); }
ls "$tmp/r2" | grep -q tmp && { echo "FAIL temporary file left"; fail=$((fail + 1)); }
# rct run --check-steps: silent on rk4x2, one warning on stderr for one RK4 step a sample, the same
# time series either way, and refused for an adaptive integrator.
ok check_steps_quiet "$rct" run --set integrator.method=rk4x2 --cycles 1 --set sim.measure_cycle=1 --check-steps
[ ! -s "$tmp/err" ] || { echo "FAIL check_steps_quiet warned: $(cat "$tmp/err")"; fail=$((fail + 1)); }
ok check_steps_plain "$rct" run --set integrator.method=rk4 --cycles 1 --set sim.measure_cycle=1 --out "$tmp/cs1" --timeseries
ok check_steps_warns "$rct" run --set integrator.method=rk4 --cycles 1 --set sim.measure_cycle=1 --out "$tmp/cs2" --timeseries --check-steps
[ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q '^rct run: warning: the step-doubling error estimate is .* against the accuracy rule.s 15' "$tmp/err" &&
  cmp -s "$tmp/cs1/timeseries.csv" "$tmp/cs2/timeseries.csv" ||
  { echo "FAIL check_steps_warns: $(cat "$tmp/err")"; fail=$((fail + 1)); }
bad check_steps_adaptive "--check-steps: integrator.method adams controls its own error" "$rct" run --check-steps
bad run_unknown_scheme "unknown scheme 'D'; valid: A, B, C, feedforward" "$rct" run --scheme D --out "$tmp/r3"
[ ! -e "$tmp/r3" ] || { echo "FAIL unknown scheme wrote files"; fail=$((fail + 1)); }
bad run_unknown_signal "unknown training signal 'vQ'" "$rct" run --scheme B --signal vQ
bad run_negative_gain "gains.kp: must be positive" "$rct" run --kp -5
bad run_bad_T "sim.sample_time_s: .*whole number of samples" "$rct" run --T 0.003
bad run_bad_set "unknown parameter 'sim.bogus'" "$rct" run --set sim.bogus=1
bad run_bad_set_value "learning.alpha: 'x' is not a finite number" "$rct" run --set learning.alpha=x
printf '[sim]\nsample_time_s = "fast"\n' >"$tmp/bad1.toml"
bad config_wrong_type "bad1.toml:2: sim.sample_time_s: 'fast' is not a finite number" "$rct" run --config "$tmp/bad1.toml"
printf '[sim]\ncycles = 2\nbogus = 1\n' >"$tmp/bad2.toml"
bad config_unknown_key "bad2.toml:3: unknown parameter 'sim.bogus'" "$rct" run --config "$tmp/bad2.toml"
printf '[sim\n' >"$tmp/bad3.toml"
bad config_syntax "bad3.toml:1: " "$rct" run --config "$tmp/bad3.toml"
bad config_missing "cannot read config file" "$rct" run --config "$tmp/none.toml"

# rct tune and rct reproduce
ok tune_small "$rct" tune --scheme B --gains high --cycles 1 --set sim.measure_cycle=1 --global-evals 4 --local-evals 2 --trace "$tmp/trace.csv"
grep -q "^best learning.eta=" "$tmp/out" && [ "$(wc -l <"$tmp/trace.csv")" -ge 5 ] || { echo "FAIL tune output"; fail=$((fail + 1)); }
bad tune_no_network "has no learning gain" "$rct" tune --scheme uncompensated
ok tune_pid "$rct" tune --scheme pid --gains high --cycles 1 --set sim.measure_cycle=1 --global-evals 3 --local-evals 1 --lo 2 --hi 3
grep -q "^best pid.ki=" "$tmp/out" || { echo "FAIL tune pid output"; fail=$((fail + 1)); }
bad tune_bad_objective "objective" "$rct" tune --scheme B --objective Eq
bad reproduce_missing "cannot read experiment file" "$rct" reproduce --experiment "$tmp/none.toml" --out "$tmp/rep"
printf '[[config]]\ntable = 1\ngains = "high"\nscheme = "Z"\n' >"$tmp/badplan.toml"
bad reproduce_bad_scheme "badplan.toml:4: config.scheme: unknown scheme 'Z'" "$rct" reproduce --experiment "$tmp/badplan.toml" --out "$tmp/rep"
[ ! -e "$tmp/rep" ] || { echo "FAIL bad plan wrote files"; fail=$((fail + 1)); }
bad reproduce_bad_jobs "--jobs must be at least 1" "$rct" reproduce --jobs 0 --out "$tmp/rep"
ok reproduce_no_plots "$rct" reproduce --experiment "$src/tests/data/short_reproduce.toml" --out "$tmp/rp" --no-plots --quiet
# run.json: valid JSON for Python's json module, typed values equal to the runs' parameters.
/usr/bin/python3 - "$tmp/rp/run.json" <<'PY' || { echo "FAIL run.json"; fail=$((fail + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
c = d["configurations"]
assert [x["table"] for x in c] == [1, 1], c
p = c[0]["parameters"]
assert p["scheme"] == "B" and p["sim.cycles"] == 1 and p["sim.sample_time_s"] == 0.001, p
assert p["task.centre_m"] == [0.5, 0.15, 0.1] and p["model.friction"] is True, p
assert c[0]["gain_tuned"] is True and isinstance(p["learning.eta"], float), p
assert c[1]["parameters"]["scheme"] == "uncompensated"
assert d["versions"]["sundials"].startswith("6.") and isinstance(d["wall_s"], float), d
PY
[ -e "$tmp/rp/table1.csv" ] && [ -e "$tmp/rp/timeseries/table1_uncompensated.csv" ] && [ ! -e "$tmp/rp/figures" ] ||
  { echo "FAIL reproduce --no-plots files"; fail=$((fail + 1)); }
# --dry-run: the experiment read and checked, nothing run or written.
ok reproduce_dry_run "$rct" reproduce --experiment "$src/tests/data/short_reproduce.toml" --out "$tmp/rd" --dry-run
grep -Eq 'short_reproduce.toml: [0-9]+ configurations \([0-9]+ with the learning gain tuned' "$tmp/out" && [ ! -e "$tmp/rd" ] ||
  { echo "FAIL reproduce --dry-run: $(cat "$tmp/out")"; fail=$((fail + 1)); }
bad reproduce_dry_run_bad "gains.kp: must be positive" "$rct" reproduce --experiment "$src/tests/data/short_reproduce.toml" --out "$tmp/rd" --dry-run --set gains.kp=-1
[ ! -e "$tmp/rd" ] || { echo "FAIL reproduce --dry-run wrote $tmp/rd"; fail=$((fail + 1)); }
ok reproduce_no_python "$rct" reproduce --experiment "$src/tests/data/short_reproduce.toml" --out "$tmp/rq" --quiet --python "$tmp/no-python"
grep -q "warning: figures not drawn" "$tmp/err" && [ -e "$tmp/rq/table1.csv" ] ||
  { echo "FAIL reproduce without python: $(cat "$tmp/err")"; fail=$((fail + 1)); }
# The plot script itself, wherever Debian's matplotlib is installed (the project's install step).
if have_matplotlib cli; then
  ok plot_script /usr/bin/python3 "$src/plots/reproduce_figures.py" "$tmp/rq"
  [ -s "$tmp/rq/figures/ep_ours_vs_paper.png" ] || { echo "FAIL plot script output"; fail=$((fail + 1)); }
fi
bad reproduce_bad_plots_dir "plot script .* not found" "$rct" reproduce --experiment "$src/tests/data/short_reproduce.toml" --out "$tmp/rr" --quiet --plots-dir "$tmp"
[ ! -e "$tmp/rr" ] || { echo "FAIL missing plot script still ran"; fail=$((fail + 1)); }

# Robot files: the shipped PUMA file runs to the built-in arm's numbers; a refused file is one line
# naming file, line and key, with nothing written.
ok robot_builtin "$rct" run --scheme A
cp "$tmp/out" "$tmp/robot_builtin.out"
ok robot_file "$rct" run --scheme A --robot "$src/robots/puma560-3.toml"
cmp -s "$tmp/out" "$tmp/robot_builtin.out" ||
  { echo "FAIL robot file: $(cat "$tmp/out") against $(cat "$tmp/robot_builtin.out")"; fail=$((fail + 1)); }
ok model_robot "$rct" model --q 0,0.5,-0.3 --robot "$src/robots/puma560-3.toml"
cp "$tmp/out" "$tmp/model_robot.out"
ok model_builtin "$rct" model --q 0,0.5,-0.3
cmp -s "$tmp/out" "$tmp/model_robot.out" || { echo "FAIL model --robot"; fail=$((fail + 1)); }
sed 's/mass_kg = 17.4/mass_kg = -17.4/' "$src/robots/puma560-3.toml" >"$tmp/arm.toml"
bad robot_bad_mass "robot: .*arm\.toml:[0-9]+: joint\[2\]\.mass_kg: must be >= 0" \
  "$rct" run --set robot="$tmp/arm.toml" --out "$tmp/rb"
[ ! -e "$tmp/rb" ] || { echo "FAIL a refused robot file wrote files"; fail=$((fail + 1)); }
bad robot_missing "cannot read robot file '$tmp/none.toml'" "$rct" run --set robot="$tmp/none.toml"
bad model_robot_bad "arm\.toml:[0-9]+: joint\[2\]\.mass_kg" "$rct" model --q 0,0,0 --robot "$tmp/arm.toml"
# A sweep over arms: the file is one more value of the robot axis, its run its own id and row.
cat >"$tmp/arms.toml" <<EOF
[sweep]
description = "Scheme A on the built-in arm and on its file"
[base]
"sim.cycles" = 1
"sim.measure_cycle" = 1
scheme = "A"
[axes]
robot = ["puma560-3", "$src/robots/puma560-3.toml"]
EOF
ok sweep_robot "$rct" sweep "$tmp/arms.toml" --out "$tmp/arms"
ok merge_robot "$rct" merge "$tmp/arms" -o "$tmp/arms.csv"
python3 - "$tmp/arms.csv" "$src/robots/puma560-3.toml" <<'PY' || { echo "FAIL sweep over robots"; fail=$((fail + 1)); }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert sorted(r["robot"] for r in rows) == sorted(["puma560-3", sys.argv[2]]), rows
assert len({r["id"] for r in rows}) == 2 and len({r["Ep"] for r in rows}) == 1, rows
PY
# Arms of other joint counts: rct model reads them, a run refuses them naming the file.
ok model_six "$rct" model --robot "$src/robots/puma560.toml" --q 0,0.1,0.2,0.3,0.4,0.5
head -1 "$tmp/out" | tr ',' '\n' | wc -l | grep -qx 42 && head -1 "$tmp/out" | grep -q ',D66,Cqd1,' ||
  { echo "FAIL model of six joints: $(head -1 "$tmp/out")"; fail=$((fail + 1)); }
ok model_two "$rct" model --robot "$src/robots/planar2.toml" --q 0,0
head -1 "$tmp/out" | grep -qx 'D11,D12,D22,Cqd1,Cqd2,G1,G2,F1,F2,x,y,z' ||
  { echo "FAIL model of two joints: $(head -1 "$tmp/out")"; fail=$((fail + 1)); }
# At q = 0 both links lie along x: D = (m1 lc1^2 + m2 (l1 + lc2)^2, m2 lc2 (l1 + lc2), m2 lc2^2)
# = (2.5, 0.75, 0.25), G = ((m1 lc1 + m2 l1) g + m2 lc2 g, m2 lc2 g) = (19.6, 4.9), the tip at x = 2.
python3 - "$tmp/out" <<'PY' || { echo "FAIL model of two joints: $(sed -n 2p "$tmp/out")"; fail=$((fail + 1)); }
import csv, sys
row = {k: float(v) for k, v in next(csv.DictReader(open(sys.argv[1]))).items()}
want = dict(D11=2.5, D12=0.75, D22=0.25, Cqd1=0, Cqd2=0, G1=19.6, G2=4.9, F1=0, F2=0, x=2, y=0, z=0)
assert all(abs(row[k] - v) < 1e-12 for k, v in want.items()), row
PY
bad model_six_count "--q: expected 6 comma-separated values \(one per joint\), got 3" \
  "$rct" model --robot "$src/robots/puma560.toml" --q 0,0,0
# The six-joint PUMA runs; a per-joint key of another count than its six is one line, no files.
ok run_six "$rct" run --robot "$src/robots/puma560.toml" --cycles 1 --set sim.measure_cycle=1 \
  --set task.ik_start_rad=0.3,-0.6,2.6,0,0.4,0 --out "$tmp/six-run"
python3 - "$tmp/six-run/metrics.csv" <<'PY' || { echo "FAIL run_six metrics"; fail=$((fail + 1)); }
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert row["status"] == "ok" and row["robot"].endswith("puma560.toml"), row
assert row["sensing.encoder_counts"] == "0,0,0,0,0,0" and row["gains.kp"] == "625", row
PY
bad run_six_count "sim.q0_offset_rad: 3 numbers for an arm of 6 joints \(one number sets every joint\)" \
  "$rct" run --robot "$src/robots/puma560.toml" --set sim.q0_offset_rad=0.1,0,0 --out "$tmp/six"
[ ! -e "$tmp/six" ] || { echo "FAIL a refused arm wrote files"; fail=$((fail + 1)); }
ok formats_robot "$rct" formats robot
grep -q '^## \[\[joint\]\]' "$tmp/out" || { echo "FAIL formats robot"; fail=$((fail + 1)); }
# URDF: rct model reads the Panda's (its flange at q = 0 where Franka puts it), URDF arms run,
# and a bad URDF is one line with no files.
ok model_urdf "$rct" model --robot "$src/robots/panda.urdf" --q 0,0,0,0,0,0,0
python3 - "$tmp/out" <<'PY' || { echo "FAIL model of the Panda URDF: $(sed -n 2p "$tmp/out")"; fail=$((fail + 1)); }
import csv, sys
row = {k: float(v) for k, v in next(csv.DictReader(open(sys.argv[1]))).items()}
assert abs(row["x"] - 0.088) < 1e-12 and abs(row["y"]) < 1e-12 and abs(row["z"] - 0.926) < 1e-12, row
PY
ok run_urdf "$rct" run --robot "$src/robots/puma560-3-urdf.toml" --set model.dynamics=rne --cycles 1 \
  --set sim.measure_cycle=1 --out "$tmp/urdf-run"
python3 - "$tmp/urdf-run/metrics.csv" <<'PY' || { echo "FAIL URDF run's metrics"; fail=$((fail + 1)); }
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert row["status"] == "ok" and row["robot"].endswith("puma560-3-urdf.toml"), row
PY
# The seven-joint Panda's URDF runs, its time series one column per joint.
ok run_urdf_seven "$rct" run --robot "$src/robots/panda.urdf" --scheme B --cycles 1 \
  --set sim.measure_cycle=1 --set task.centre_m=0.45,0,0.45 --set task.diameter_m=0.2 \
  --set task.tilt_deg=30 --set task.ik_start_rad=0,-0.785,0,-2.356,0,1.571,0.785 \
  --out "$tmp/panda-run" --timeseries
head -1 "$tmp/panda-run/timeseries.csv" | grep -q ',q_7,qdot_des_1,.*,nn_14$' ||
  { echo "FAIL run_urdf_seven columns: $(head -1 "$tmp/panda-run/timeseries.csv")"; fail=$((fail + 1)); }
# The URDF arm keeps the DH arm's singularity margin (its reach counts the joint origins): the
# same small circle near the shoulder axis is refused by both at the same point and bound.
near_axis=(--cycles 1 --set sim.measure_cycle=1 --set task.centre_m=0.1,0.15,0.1 --set task.diameter_m=0.1)
singular="circle passes too close to a singularity at t = 1\.76111 s \(\|det J\| = 0\.00496531 m\^3, below 0\.005\)"
bad run_singular_dh "$singular" "$rct" run "${near_axis[@]}"
bad run_singular_urdf "$singular" "$rct" run --robot "$src/robots/puma560-3-urdf.toml" \
  --set model.dynamics=rne --set task.ik_start_rad=0.45,0.86,-2.94 "${near_axis[@]}"
sed 's/type="continuous"/type="prismatic"/' "$src/robots/puma560-3.urdf" >"$tmp/prismatic.urdf"
bad run_urdf_prismatic "robot: .*prismatic\.urdf: not a URDF urdfdom reads: Joint \[joint1\] is of type PRISMATIC" \
  "$rct" run --robot "$tmp/prismatic.urdf" --out "$tmp/prismatic-run"
# Path files: waypoints and joint angles, a period the file sets, and bad rows named.
ok path_waypoints "$rct" run --scheme B --cycles 2 --set task.shape="$src/paths/square.csv" --out "$tmp/pw"
python3 - "$tmp/pw/metrics.csv" "$src/paths/square.csv" <<'PY' || { echo "FAIL path file not in metrics.csv"; fail=$((fail + 1)); }
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert row["task.shape"] == sys.argv[2] and row["status"] == "ok", row
PY
ok path_joints "$rct" run --scheme A --cycles 1 --set sim.measure_cycle=1 --set task.shape="$src/paths/joint-sway.csv" --out "$tmp/pj"
python3 - "$tmp/pj/metrics.csv" <<'PY' || { echo "FAIL joint path's metrics"; fail=$((fail + 1)); }
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert row["status"] == "ok" and 0 < float(row["Ep"]) < 1, row
PY
printf '# two angles\nt,q_1,q_2\n0,0.3,-0.6\n2,0.5,-0.5\n4,0.3,-0.6\n' >"$tmp/two.csv"
bad path_joint_count "task.shape: .*two\.csv:2: 2 joint angles a row, and the arm puma560-3 has 3 joints" \
  "$rct" run --set task.shape="$tmp/two.csv" --out "$tmp/p2"
[ ! -e "$tmp/p2" ] || { echo "FAIL a refused joint count wrote files"; fail=$((fail + 1)); }
printf 't,q_1,q_2,q_3\n0,0.3,-0.6,1.2\n3,0.5,-0.5,1.0\n6,0.3,-0.6,1.2\n' >"$tmp/slow.csv"
bad path_period "task.shape: .*slow\.csv's cycle lasts 6 s .* set task.period_s = 6" \
  "$rct" run --set task.shape="$tmp/slow.csv" --out "$tmp/pp"
[ ! -e "$tmp/pp" ] || { echo "FAIL a refused path wrote files"; fail=$((fail + 1)); }
ok path_period_set "$rct" run --cycles 1 --set sim.measure_cycle=1 --set task.shape="$tmp/slow.csv" --set task.period_s=6
printf 't,x,y,z\n0,0.6,0.1,0.1\n1,0.5,abc,0.2\n2,0.6,0.1,0.1\n' >"$tmp/badrow.csv"
bad path_bad_row "task.shape: .*badrow\.csv:3: y: 'abc' is not a finite number" \
  "$rct" run --set task.shape="$tmp/badrow.csv" --out "$tmp/pb"
[ ! -e "$tmp/pb" ] || { echo "FAIL a refused path file wrote files"; fail=$((fail + 1)); }
printf 't,x,y,z\n0,0.6,0.1,0.1\n1,2.5,0.1,0.2\n2,0.6,0.1,0.1\n' >"$tmp/far.csv"
bad path_unreachable "far\.csv is unreachable at t = .* s \(.*far\.csv lines [0-9]+-[0-9]+\)" \
  "$rct" run --set task.shape="$tmp/far.csv" --set task.period_s=2 --out "$tmp/pu"
[ ! -e "$tmp/pu" ] || { echo "FAIL an unreachable path wrote files"; fail=$((fail + 1)); }
bad path_missing "cannot read path file '$tmp/none.csv'" "$rct" run --set task.shape="$tmp/none.csv" --out "$tmp/pm"
[ ! -e "$tmp/pm" ] || { echo "FAIL a missing path file wrote files"; fail=$((fail + 1)); }
# The circle given as 256 waypoints is the circle to the spline's error: Scheme B's measures agree
# to 1e-4 relative (measured 5e-6).
python3 - "$tmp/circle256.csv" <<'PY'
import math, sys
u, v = (1, 0, 0), (0, math.cos(math.pi / 4), math.sin(math.pi / 4))
with open(sys.argv[1], "w") as f:
    f.write("t,x,y,z\n")
    for i in range(257):
        ph = 2 * math.pi * (i % 256) / 256
        p = [c + 0.15 * (math.cos(ph) * a + math.sin(ph) * b) for c, a, b in zip((0.5, 0.15, 0.1), u, v)]
        f.write("%r,%s\n" % (4.0 * i / 256, ",".join(repr(x) for x in p)))
PY
ok path_circle "$rct" run --scheme B --cycles 2 --out "$tmp/pc_file" --set task.shape="$tmp/circle256.csv"
ok path_circle_ref "$rct" run --scheme B --cycles 2 --out "$tmp/pc_ref"
python3 - "$tmp/pc_file/metrics.csv" "$tmp/pc_ref/metrics.csv" <<'PY' || { echo "FAIL circle as waypoints"; fail=$((fail + 1)); }
import csv, sys
a, b = (next(csv.DictReader(open(p))) for p in sys.argv[1:])
for k in ("Ep", "Ev", "Ec"):
    assert abs(float(a[k]) / float(b[k]) - 1) < 1e-4, (k, a[k], b[k])
PY

# results/readings.md is what plots/compare_readings.py makes of the committed readings.
ok compare_readings python3 "$src/plots/compare_readings.py" "$tmp/readings.md" \
  default="$src/results" calibrated="$src/results/calibrated" sensing="$src/results/sensing"
# The directories as given differ (absolute here); nothing else may.
sed 's#(`[^`]*`)##g' "$tmp/readings.md" >"$tmp/readings.a"
sed 's#(`[^`]*`)##g' "$src/results/readings.md" >"$tmp/readings.b"
cmp -s "$tmp/readings.a" "$tmp/readings.b" ||
  { echo "FAIL results/readings.md does not regenerate"; fail=$((fail + 1)); }

echo "cli: $pass passed, $fail failed"
((fail == 0))
