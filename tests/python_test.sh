#!/usr/bin/env bash
# The Python module's tests (pytest, tests/python) on the build tree's module.
#   tests/python_test.sh BUILD_DIR SOURCE_DIR RCT_CLI [RCT_BUILD_PYTHON [PYTHON]]
set -euo pipefail
build=$1 source=$2 cli=$3 built=${4:-ON} python=${5:-/usr/bin/python3}
[ -n "$python" ] || python=/usr/bin/python3
. "$source/tests/requirements.sh"
[ "$built" = ON ] && [ -d "$build/python/rct" ] ||
  skip_test python "the module was not built (pybind11-dev, python3-dev: scripts/install-deps.sh)"
"$python" -c 'import pytest, numpy, pandas, matplotlib, nbclient, ipykernel' 2>/dev/null ||
  skip_test python "$python lacks pytest, numpy, pandas, matplotlib, nbclient or ipykernel"
export PYTHONDONTWRITEBYTECODE=1 PYDEVD_DISABLE_FILE_VALIDATION=1
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}" RCT_CLI="$cli" RCT_SOURCE_DIR="$source" RCT_BUILD_DIR="$build"
exec "$python" -m pytest -q -p no:cacheprovider "$source/tests/python"
