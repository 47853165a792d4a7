# Sourced by the shell tests: what a test does when something the README's install step provides
# is missing. Outside CI it skips (exit 77, ctest's "skipped") or leaves a check out, saying so; with
# CI=true it fails instead, so that CI never passes with fewer tests than the README promises.

# skip_test TEST REASON: exit 77 with "TEST: skipped (REASON)", or exit 1 when CI=true (unless
# .ci/run allowed this test to skip, in CI_ALLOWED_SKIPS, having said why).
skip_test() {
  if [ "${CI:-}" = true ] && [[ " ${CI_ALLOWED_SKIPS:-} " != *" $1 "* ]]; then
    echo "$1: FAIL: $2 (CI=true: a dependency of the install step is missing)"
    exit 1
  fi
  echo "$1: skipped ($2)"
  exit 77
}

# have_matplotlib TEST: status 0 when Debian's matplotlib imports (the plot checks run); otherwise
# a note and status 1 (the plot checks are left out), or, when CI=true, a failure (exit 1).
have_matplotlib() {
  /usr/bin/python3 -c 'import matplotlib' 2>/dev/null && return 0
  if [ "${CI:-}" = true ]; then
    echo "$1: FAIL: /usr/bin/python3 cannot import matplotlib (CI=true: scripts/install-deps.sh installs python3-matplotlib)"
    exit 1
  fi
  echo "$1: note: the figure checks are left out (no matplotlib for /usr/bin/python3)"
  return 1
}
