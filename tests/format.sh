#!/usr/bin/env bash
# tests/format.sh [--fix]: checks that every C++ and OpenCL source of the repository is formatted by
# clang-format with the checked-in .clang-format (ctest runs it as Format.Clean); --fix formats them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "clang-format missing (Debian package clang-format)"; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cl' 2>/dev/null || find host kernels tests bench -name '*.cpp' -o -name '*.h' -o -name '*.cl')
if [[ "${1:-}" == --fix ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  printf 'not formatted (run tests/format.sh --fix): %s\n' "${bad[@]}"
  exit 1
fi
echo "${#files[@]} files formatted"
