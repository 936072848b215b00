#!/usr/bin/env bash
# All tests: set-up, the Rust workspace (unit, integration and verification tests), the
# fmpy_tests suite against the packaged FMU, and the Python package's suite (python/tests). Reference-data tests read $HYDRO_REFERENCE_DIR
# (default ../shared/reference); without it they say so in one line and pass.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source .ci/setup.sh
# the cdylib (the FMU binary) and the host binary are used by the FMU tests
cargo build --locked --workspace
cargo test --locked --workspace
if compgen -G "fmpy_tests/test_*.py" >/dev/null; then
  fmpy_tests/.venv/bin/python -m pytest -q fmpy_tests
fi
# the Python package (python/): a dev-profile wheel on this build, then its tests
hydro_python_package dev debug
fmpy_tests/.venv/bin/python -m pytest -q python/tests
