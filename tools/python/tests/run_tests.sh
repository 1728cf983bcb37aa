#!/usr/bin/env bash
# The CTest entry pytest_python: install the package into the venv with the
# documented pip command, then run its tests on a snapshot of what was
# installed. Usage: run_tests.sh PYTHON BUILD_DIR PACKAGE_DIR TESTS_DIR
#   - the install holds a lock on the venv (flock), so checkouts sharing one
#     venv do not install over each other;
#   - the tests (and the Dask worker processes they start, which import
#     gearc afresh) read a copy of the installed package in BUILD_DIR, so a
#     later install by another checkout cannot change the package under a
#     running test.
set -euo pipefail
py=$1 build=$2 pkg=$3 tests=$4
lock="$(dirname "$py")/.gearc-python.lock"
snapshot="$build/python-test"
# the install and the snapshot under one hold of the lock: between two
# holds another checkout could install its build, and this one's tests
# would then run that (seen: a key only this checkout's build has, missing)
exec 9>"$lock"
flock 9
"$py" -m pip install -q --disable-pip-version-check --no-build-isolation \
  --no-deps --force-reinstall -C build-dir="$build/python-build" "$pkg"
rm -rf "$snapshot"
mkdir -p "$snapshot"
"$py" -c 'import os, shutil, sys, gearc
shutil.copytree(os.path.dirname(gearc.__file__), os.path.join(sys.argv[1], "gearc"))' "$snapshot"
flock -u 9
exec 9>&-
cd "$build"
PYTHONPATH="$snapshot${PYTHONPATH:+:$PYTHONPATH}" exec "$py" -m pytest -q -p no:cacheprovider "$tests"
