#!/usr/bin/env bash
# run.sh BUILD SOURCE PYTHON: the Python tests (tests/python/test_raytree.py) with pytest, in a venv in BUILD/pyvenv that sees
# Debian's python3-numpy and python3-pytest (--system-site-packages; pip installs them from PyPI when they are not
# there; numpy below 2, whose array layout Debian 12's pybind11 2.10 predates), with PYTHON, the interpreter the module
# was built for. Exit 77 (ctest: skipped) with "skipped: X missing" when the module, numpy or pytest cannot be had.
set -uo pipefail
build=$1 source=$2
shopt -s nullglob
module=("$build"/python/raytree*.so)
((${#module[@]})) || { echo "skipped: pybind11 missing (no Python module built; Debian python3-pybind11)"; exit 77; }
python=${3:-python3}
venv=$build/pyvenv
if [[ ! -x $venv/bin/python ]]; then
  "$python" -m venv --system-site-packages "$venv" || { echo "skipped: python3-venv missing"; exit 77; }
fi
for pkg in numpy pytest; do
  "$venv/bin/python" -c "import $pkg" 2>/dev/null && continue
  spec=$pkg
  [[ $pkg == numpy ]] && spec="numpy<2"
  "$venv/bin/python" -m pip install -q "$spec" >/dev/null 2>&1 || { echo "skipped: $pkg missing"; exit 77; }
done
export PYTHONPATH=$build/python RAYTREE_EXE=$build/raytree RAYTREE_SCENES=$source/scenes
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider "$source/tests/python"
