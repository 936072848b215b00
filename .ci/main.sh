#!/usr/bin/env bash
# The main job: set-up, release build, and the IEA OES Task 10 sphere heave decay on the project's
# own coefficients (resources/bem/sphere.h5) → out/sphere_decay.{csv,h5,png}, and the FMU of those
# coefficients → out/sphere.fmu (the product's other face).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
HYDRO_SETUP_PYTHON=0 source .ci/setup.sh
# -p hydrofmu puts the FMU binary (the cdylib) at target/release/libhydrofmu.so, where
# `hydrofmu fmu` looks for it (the host links the same crate as an rlib)
cargo build --release --locked -p hydrofmu-host -p hydrofmu
out="${1:-out}"
target/release/hydrofmu run resources/cases/sphere_decay.toml --out "$out"
target/release/hydrofmu fmu resources/bem/sphere.h5 -o "$out/sphere.fmu"
