#!/usr/bin/env bash
# Python tests of the `fishpolo` package on a fresh machine: a virtual environment with the pinned
# versions of requirements-test.txt, the package built by maturin and installed with pip
# (`pip install ./crates/polo-py`), then pytest. Exits non-zero on any failure, including "no tests ran"
# (pytest's exit code 5).
#
# Environment: CARGO_TARGET_DIR (the venv and the build go under it; default <workspace>/target),
# FISHPOLO_VENV (another venv path), PYTHON (the interpreter that creates the venv; default python3).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
venv="${FISHPOLO_VENV:-$CARGO_TARGET_DIR/polo-py-venv}"
python="${PYTHON:-python3}"

echo "== fishpolo (Python): venv $venv"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$here/requirements-test.txt"

echo "== fishpolo (Python): build and install (maturin, release)"
# maturin is the pinned one of the venv: no build isolation, so nothing unpinned is fetched.
PATH="$venv/bin:$PATH" "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    --no-build-isolation --no-deps --force-reinstall "$here"

echo "== fishpolo (Python): pytest"
cd "$here"
# Import the installed package, not the source folder.
"$venv/bin/python" -m pytest -q -p no:cacheprovider tests
