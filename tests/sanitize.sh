#!/usr/bin/env bash
# tests/sanitize.sh [--quick] [CTEST_ARGS...]: builds raytree, its CLI and the test suite with AddressSanitizer
# and UndefinedBehaviorSanitizer (gcc, -DRAYTREE_SANITIZE=ON) in build-asan/ and runs the whole ctest suite there.
# Any ASan, LSan or UBSan report fails the test it happens in. The only suppressions are those of
# tests/sanitizers/, each for a report proven to be inside PoCL, LLVM or the OpenCL ICD loader, with its reason.
# --quick (for CI) leaves out the suites that only repeat host code the others run, on more or larger scenes:
# Parity, Robustness, Determinism, ManySpheres, Bench, SceneFeatures.SpecializedKernels*, the region test over every
# shipped scene and the Slurm farm (whose tasks run the CLI the others test; about 60% of the suite's time under
# ASan; their numerical checks run in the normal ctest). Other arguments go to ctest.
# Always left out: the tests of other OpenCL implementations (Devices.PoclAndIntelsRuntime: this suite sees PoCL
# alone, below; Intel's runtime and the ICD loader it ships leak at exit, LSan's reports all inside libintelocl.so and
# its libOpenCL.so) and of the installed library and the Python module (Install.*, Python.*: they build and load
# libraytree and the module, which this build does not make; the API's own tests run here).
set -euo pipefail
cd "$(dirname "$0")/.."
always='^Devices\.PoclAndIntelsRuntime$|^Install\.|^Python\.'
subset=(-E "$always")
if [[ "${1:-}" == --quick ]]; then
  subset=(-E "$always|^(Parity|Robustness|Determinism|ManySpheres|Bench)\.|^SceneFeatures\.SpecializedKernels|^Farm\.Slurm$|^Region/RegionOnScene\.EveryPixel")
  shift
fi
sup=$PWD/tests/sanitizers
mkdir -p build-asan
cache=()  # the normal build's kernel binary cache, if there is one: the same programs, built without ASan
[[ -d build/test-cache ]] && cache=(-DRAYTREE_TEST_CACHE="$PWD/build/test-cache")
{ cmake -S . -B build-asan -DRAYTREE_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo "${cache[@]}" &&
  cmake --build build-asan -j2 --target raytree raytree_tests; } > build-asan/build.log 2>&1 || { tail -50 build-asan/build.log; exit 1; }

# The OpenCL runtime loads PoCL (and PoCL its LLVM) into the process, uninstrumented; see tests/sanitizers/. Only
# PoCL: the other implementations .ci/install adds for the device matrix (tests/devices.sh) are not what this suite
# checks, and Mesa's rusticl leaks a little at exit by design.
icd=$(mktemp -d)
trap 'rm -rf "$icd"' EXIT
cp /etc/OpenCL/vendors/pocl.icd "$icd/"
export OCL_ICD_VENDORS=$icd
# use_sigaltstack=0: PoCL's LLVM installs an alternate signal stack of its own (malloc'd, LLVM's CreateSigAltStack)
# on the thread that first compiles a kernel, and gcc 12's ASan munmaps whatever stack is installed when a thread ends:
# "AddressSanitizer failed to deallocate ... unable to unmap", an abort, where that thread is one that exits (the
# viewer's render thread). google/sanitizers#1152, fixed in compiler-rt by llvm/llvm-project#179000.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:use_sigaltstack=0:suppressions=$sup/asan.supp"
export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$sup/ubsan.supp"
ctest --test-dir build-asan --output-on-failure -j2 "${subset[@]}" "$@"
