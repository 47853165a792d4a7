#!/usr/bin/env bash
# The committed closed-form dynamics are what the generator writes today. Skipped (77) where
# Debian's python3-sympy is absent (scripts/install-deps.sh installs it; with CI=true its absence
# fails; the build never needs it).
src=$1
. "$src/tests/requirements.sh"
python=/usr/bin/python3
"$python" -c 'import sympy' 2>/dev/null || skip_test generated_dynamics "no python3-sympy"
cd "$src" || exit 1
if ! "$python" scripts/generate_puma3_dynamics.py 2>/dev/null | diff -q - src/rct/robot/puma3_closed_form.cpp >/dev/null; then
  echo "src/rct/robot/puma3_closed_form.cpp differs from scripts/generate_puma3_dynamics.py's output: regenerate it"
  exit 1
fi
echo "generated dynamics: src/rct/robot/puma3_closed_form.cpp is the generator's output"
