#!/usr/bin/env bash
# Every C++ source is clang-formatted (.clang-format). Skipped (77) where clang-format is absent.
src=$1
command -v clang-format >/dev/null || { echo "format: skipped (no clang-format)"; exit 77; }
cd "$src" || exit 1
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' 2>/dev/null || find src tests bench -name '*.[ch]pp')
clang-format --dry-run -Werror "${files[@]}" && echo "format: ${#files[@]} files clean"
