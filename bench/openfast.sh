#!/usr/bin/env bash
# Issue 19's timing row: OpenFAST v3.5.5 on the IEA 15 MW VolturnUS-S deck in the Table V
# condition (regular waves 1.916 m / 7.5 s, 12 m/s, ROSCO), 1000 s simulated, with HydroFMU's
# plugin (CompHydro = 0, CompMooring = 4) and with its own HydroDyn + MoorDyn; RUNS of each,
# interleaved, wall time of the whole openfast process, median. Needs the OpenFAST build of
# tools/openfast/build.sh (else it says so and stops) and the release plugin (built here).
#
#   bash bench/openfast.sh          # RUNS=3
set -euo pipefail
cd "$(dirname "$0")/.."
export HYDRO_REFERENCE_DIR="${HYDRO_REFERENCE_DIR:-$PWD/../shared/reference}"
source .ci/setup.sh
cargo build --release --locked -p hydrofmu-openfast
fmpy_tests/.venv/bin/python tests/openfast_coupling.py --cases --timing "${RUNS:-3}" \
  --out "${OUT:-target/openfast_timing}"
