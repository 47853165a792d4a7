#!/usr/bin/env bash
# Installs the Debian 12 packages rct-bench needs to build, test, and draw its figures.
# Idempotent and quiet: it only calls apt-get when a package is missing.
#   scripts/install-deps.sh               build, test, figures
#   scripts/install-deps.sh --with-slurm  also a single-node Slurm (tests/slurm_test.sh uses it)
#   scripts/install-deps.sh --with-fuzz   also clang 14 and libFuzzer (the fuzz preset)
# The two options may be given together.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev        # Eigen 3.4: fixed-size linear algebra for the model and the network
  libsundials-dev      # SUNDIALS 6.4: CVODE integrates the plant
  libnlopt-dev libnlopt-cxx-dev  # NLopt 2.7: eta tuning (nlopt.hpp ships in -cxx-dev)
  libcli11-dev         # CLI11: the command line
  libtomlplusplus-dev  # toml++: experiment files
  nlohmann-json3-dev   # nlohmann/json: run.json, typed
  liburdfdom-dev       # urdfdom: URDF robot descriptions
  libgtest-dev         # GoogleTest: the test suite
  liborocos-kdl-dev    # Orocos KDL: the tests' independent truth for every shipped arm's dynamics
  libkdl-parser-dev    # kdl_parser: KDL reads the same URDFs in those tests
  libbenchmark-dev     # Google Benchmark: rct_bench
  python3 python3-matplotlib  # plots/*.py
  pybind11-dev python3-dev python3-numpy  # the Python module (build/<preset>/python/rct)
  python3-pytest python3-pandas  # its tests (tests/python), Result.to_pandas, read_sweep
  python3-nbclient python3-nbformat python3-ipykernel  # runs examples/getting-started.ipynb
  python3-sympy        # tests/generated_dynamics_test.sh reruns the dynamics generator (the build does not)
  clang-format         # tests/format_test.sh: every C++ source is formatted (.clang-format)
)
for option in "$@"; do
  case "$option" in
    --with-slurm) packages+=(slurmctld slurmd slurm-client munge) ;;
    --with-fuzz) packages+=(clang-14 libclang-rt-14-dev libfuzzer-14-dev) ;;
    *) echo "install-deps: unknown option '$option' (--with-slurm, --with-fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
((${#missing[@]} == 0)) && exit 0

if ((EUID != 0)); then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root (or install them)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
log=$(mktemp)
if ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >"$log" 2>&1; then
  grep -E '^(E:|dpkg:|su:|Errors|  *[a-z0-9.+-]+$)' "$log" >&2 || tail -n 20 "$log" >&2
  rm -f "$log"
  echo "install-deps: apt-get could not install ${missing[*]} (its errors above)" >&2
  exit 1
fi
rm -f "$log"
