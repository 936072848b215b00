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
# OpenFAST with HydroFMU's plugin (tests/openfast_coupling.py, issue 19): only where the OpenFAST
# build of tools/openfast/build.sh is cached; otherwise it says so in one line. The short set (the
# heave and pitch decays, v5's with the patch when built) on the dev-profile plugin built above.
fmpy_tests/.venv/bin/python tests/openfast_coupling.py --ci --plugin target/debug/libhydrofmu_openfast.so \
  --out target/openfast_coupling_ci
