#!/bin/sh
# Measures tuner budgets and algorithms on the real job: runs `rct reproduce` once per variant of
# experiments/paper.toml's [tuner] and summarises, per variant, the simulations spent and how far
# each configuration's tuned E_p is from the best any variant found. Claims are judged at one seed
# (claim_seeds = 1): the other seeds' runs are not the tuner's.
#   experiments/compare-tuners.sh [RCT] [OUT_DIR]     (default build/release/rct, build/tuners)
# Prints the summary (results/tuner-comparison.csv) and writes OUT_DIR/rows.csv, every row's E_p
# per variant and its ratio to the default's (results/tuner-comparison-rows.csv).
set -eu
rct=${1:-build/release/rct}
out=${2:-build/tuners}
mkdir -p "$out"
# name  global_algorithm  global_evals  local_algorithm  local_evals  log10_lo  log10_hi
variants='default GN_DIRECT_L 18 LN_BOBYQA 10 -6 -1
half GN_DIRECT_L 9 LN_BOBYQA 5 -6 -1
double GN_DIRECT_L 36 LN_BOBYQA 20 -6 -1
global-only GN_DIRECT_L 28 LN_BOBYQA 0 -6 -1
direct GN_DIRECT 18 LN_BOBYQA 10 -6 -1
crs2 GN_CRS2_LM 18 LN_BOBYQA 10 -6 -1
cobyla GN_DIRECT_L 18 LN_COBYLA 10 -6 -1
neldermead GN_DIRECT_L 18 LN_NELDERMEAD 10 -6 -1
wide-bounds GN_DIRECT_L 18 LN_BOBYQA 10 -7 0
grid11-golden10 GRID 11 GOLDEN 10 -6 -1
grid11-golden14 GRID 11 GOLDEN 14 -6 -1
grid21-golden8 GRID 21 GOLDEN 8 -6 -1'
echo "$variants" | while read -r name ga ge la le lo hi; do
  sed -e "s/^log10_lo = .*/log10_lo = $lo/" -e "s/^log10_hi = .*/log10_hi = $hi/" \
      -e "s/^claim_seeds = .*/claim_seeds = 1/" \
      -e "s/^global_evals = .*/global_evals = $ge\nglobal_algorithm = \"$ga\"/" \
      -e "s/^local_evals = .*/local_evals = $le\nlocal_algorithm = \"$la\"/" \
      experiments/paper.toml >"experiments/.tuner-$name.toml"
  "$rct" reproduce --experiment "experiments/.tuner-$name.toml" --out "$out/$name" --quiet \
      --no-plots >/dev/null
  rm -f "experiments/.tuner-$name.toml"
  echo "done $name" >&2
done
python3 - "$out" $(echo "$variants" | cut -d' ' -f1) <<'PY'
import csv, json, math, os, sys
out, names = sys.argv[1], sys.argv[2:]
ep, sims, wall = {}, {}, {}
for n in names:
    d = os.path.join(out, n)
    run = json.load(open(os.path.join(d, "run.json")))
    wall[n] = run["wall_s"]
    # Table 3 repeats rows of Tables 1-2; those run once, so count each distinct one once.
    distinct = {}
    for c in run["configurations"]:
        p = dict(c["parameters"])
        p.pop("learning.eta", None)
        distinct[json.dumps(p, sort_keys=True)] = c["tune_evaluations"]
    sims[n] = sum(distinct.values())
    for t in (1, 2, 3):
        for r in csv.DictReader(open(os.path.join(d, "table%d.csv" % t))):
            if r["eta"] in ("", "nan"):
                continue
            k = (t, r["gains"], r["scheme"], r["signal"])
            ep.setdefault(k, {})[n] = float(r["Ep"]) if r["status"] == "ok" else math.inf
best = {k: min(v.values()) for k, v in ep.items()}
# Adoption asks for a variant equal to or better than the default on every row.
print("variant,tuning_simulations,wall_s,configs_within_10pct_of_best,worst_ratio_to_best,"
      "geomean_ratio_to_best,rows_equal_or_better_than_default,worst_ratio_to_default")
for n in names:
    ratios = [ep[k][n] / best[k] for k in ep]
    within = sum(r <= 1.1 for r in ratios)
    geo = math.exp(sum(math.log(r) for r in ratios) / len(ratios))
    to_default = [ep[k][n] / ep[k]["default"] for k in ep]
    print("%s,%d,%.3g,%d/%d,%.3g,%.3g,%d/%d,%.3g" % (
        n, sims[n], wall[n], within, len(ratios), max(ratios), geo,
        sum(r <= 1.0 for r in to_default), len(to_default), max(to_default)))
with open(os.path.join(out, "rows.csv"), "w") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["table", "gains", "scheme", "signal"] + ["Ep_" + n for n in names] +
               ["ratio_to_default_" + n for n in names if n != "default"])
    for k in sorted(ep):
        w.writerow(list(k) + ["%.6g" % ep[k][n] for n in names] +
                   ["%.4g" % (ep[k][n] / ep[k]["default"]) for n in names if n != "default"])
PY
