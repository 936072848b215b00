#!/usr/bin/env bash
# The main job: set-up, release build, and the IEA OES Task 10 sphere heave decay on the project's
# own coefficients (resources/bem/sphere.h5) → out/sphere_decay.{csv,h5,png}.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
HYDRO_SETUP_PYTHON=0 source .ci/setup.sh
cargo build --release --locked -p hydrofmu-host
target/release/hydrofmu run resources/cases/sphere_decay.toml --out "${1:-out}"
