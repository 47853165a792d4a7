#!/usr/bin/env bash
# Every C++ source is clang-formatted (.clang-format). Skipped (77) where clang-format is absent
# (scripts/install-deps.sh installs it; with CI=true its absence fails).
src=$1
. "$src/tests/requirements.sh"
command -v clang-format >/dev/null || skip_test format "no clang-format"
cd "$src" || exit 1
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' 2>/dev/null || find src tests bench -name '*.[ch]pp')
clang-format --dry-run -Werror "${files[@]}" && echo "format: ${#files[@]} files clean"
