#!/usr/bin/env bash
# install_test.sh BUILD SOURCE: installs BUILD into a temporary prefix (cmake --install --prefix), then builds the
# README's library example (the ```cpp block after "<!-- library example -->" in SOURCE/README.md) against it twice,
# through find_package(raytree) (tests/install/CMakeLists.txt) and through pkg-config, and runs both: each must render
# on the OpenCL device (the kernels travel inside the library) and hit with the first ray and miss with the second.
set -euo pipefail
build=$1 source=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for f in bin/raytree include/raytree/raytree.h include/raytree/errors.h lib/cmake/raytree/raytreeConfig.cmake \
         lib/pkgconfig/raytree.pc; do
  [[ -e $tmp/prefix/$f ]] || { echo "not installed: $f"; exit 1; }
done
ls "$tmp"/prefix/lib/libraytree.so* >/dev/null
mkdir "$tmp/src"
cp "$source/tests/install/CMakeLists.txt" "$tmp/src/"
awk '/<!-- library example -->/{found=1; next} found && /^```cpp/{on=1; next} on && /^```/{exit} on{print}' \
  "$source/README.md" >"$tmp/src/example.cpp"
lines=$(wc -l <"$tmp/src/example.cpp")
((lines > 5)) || { echo "README.md has no library example (<!-- library example --> then a cpp block)"; exit 1; }
cmake -S "$tmp/src" -B "$tmp/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/b" >/dev/null
PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig" c++ "$tmp/src/example.cpp" -o "$tmp/example-pc" \
  $(PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig" pkg-config --cflags --libs raytree) -Wl,-rpath,"$tmp/prefix/lib"
check() {
  local out
  out=$("$@" "$source/scenes/teapot.json" opencl)
  echo "$out"
  grep -q "^64x48 image" <<<"$out" || { echo "FAIL: no 64x48 image"; exit 1; }
  grep -Eq "^ray 0: t [0-9.]+ primitive [0-9]+ " <<<"$out" || { echo "FAIL: ray 0 must hit"; exit 1; }
  grep -q "^ray 1: t inf primitive -1 object -1" <<<"$out" || { echo "FAIL: ray 1 must miss"; exit 1; }
}
check "$tmp/b/example"
check "$tmp/example-pc"
# Bad input: the InputError's message and exit 2, as the CLI.
set +e
"$tmp/b/example" "$tmp/missing.json" 2>"$tmp/err"
code=$?
set -e
[[ $code == 2 ]] && grep -q "missing.json" "$tmp/err" || { echo "FAIL: missing scene: exit $code, $(cat "$tmp/err")"; exit 1; }
echo "install test: ok ($lines-line example, find_package and pkg-config)"
