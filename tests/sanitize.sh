#!/usr/bin/env bash
# tests/sanitize.sh [CTEST_ARGS...]: builds raytree, its CLI and the test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (gcc, -DRAYTREE_SANITIZE=ON) in build-asan/ and runs the whole ctest suite there.
# Any ASan, LSan or UBSan report fails the test it happens in. The only suppressions are those of
# tests/sanitizers/, each for a report proven to be inside PoCL, LLVM or the OpenCL ICD loader, with its reason.
# Extra arguments go to ctest (e.g. -R Scene to run a subset).
set -euo pipefail
cd "$(dirname "$0")/.."
sup=$PWD/tests/sanitizers
mkdir -p build-asan
{ cmake -S . -B build-asan -DRAYTREE_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo &&
  cmake --build build-asan -j2 --target raytree raytree_tests; } > build-asan/build.log 2>&1 || { tail -50 build-asan/build.log; exit 1; }

# The OpenCL runtime loads PoCL (and PoCL its LLVM) into the process, uninstrumented; see tests/sanitizers/.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:suppressions=$sup/asan.supp"
export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$sup/ubsan.supp"
ctest --test-dir build-asan --output-on-failure -j2 --timeout 600 "$@"
