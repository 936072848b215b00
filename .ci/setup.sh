#!/usr/bin/env bash
# Installs what HydroFMU needs on a fresh Debian 12 machine with Rust and Python 3.11, and nothing
# when it is already there. Sourced by main.sh and test.sh.
#   - cmake >= 3.26: builds the bundled static HDF5 2.x (hdf5-metno-sys `static`), so the FMU
#     needs no libhdf5 (from PyPI into target/cmake-venv when the system's is older);
#   - libclang-dev: bindgen in the `fmi` crate (the host's FMU import);
#   - fmpy_tests/.venv: fmpy, fmu-manipulation-toolbox, libcosimpy, numpy, h5py, pytest,
#     dask[distributed] (pinned: the Python package's Dask sweep test runs a LocalCluster), and the
#     rosco wheel (its controller library libdiscon.so, without its Python dependencies); and,
#     called by test.sh after the cargo build, the project's own Python package `hydrofmu`
#     (python/, `hydro_python_package`).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

need=()
command -v cmake >/dev/null 2>&1 || need+=(cmake)
command -v python3 >/dev/null 2>&1 || need+=(python3)
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
command -v c++ >/dev/null 2>&1 || need+=(g++)
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing ${need[*]} (Debian packages)"
  sudo_=""
  [ "$(id -u)" -ne 0 ] && sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${need[@]}" >/dev/null
fi

# cmake >= 3.26: the bundled HDF5 2.x (hdf5-metno-sys `static`) refuses older ones, and
# Debian 12 ships 3.25. When the system's is older, cmake from PyPI goes into a venv of its own
# under target/ and the `cmake` crate of the HDF5 build finds it through $CMAKE.
cmake_ok() { "$1" --version 2>/dev/null | awk 'NR==1 { split($3, v, "."); exit !(v[1] > 3 || (v[1] == 3 && v[2] >= 26)) }'; }
if [ -z "${CMAKE:-}" ] && ! cmake_ok cmake; then
  cvenv="$root/target/cmake-venv"
  if ! cmake_ok "$cvenv/bin/cmake"; then
    echo "setup: system cmake is older than 3.26; installing cmake from PyPI into $cvenv"
    python3 -m venv "$cvenv"
    "$cvenv/bin/pip" install -q "cmake>=3.26,<5"
  fi
  export CMAKE="$cvenv/bin/cmake"
fi

if [ "${HYDRO_SETUP_PYTHON:-1}" = 1 ] && [ -f "$root/fmpy_tests/requirements.txt" ]; then
  venv="$root/fmpy_tests/.venv"
  req="$root/fmpy_tests/requirements.txt"
  stamp="$venv/.requirements.sha"
  want="$(sha1sum "$req" | cut -d' ' -f1)"
  if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "setup: creating $venv (fmpy and the other importers, from PyPI)"
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip
    "$venv/bin/pip" install -q -r "$req"
    echo "$want" > "$stamp"
  fi
  # ROSCO's controller library and example decks (the wheel only: its Python dependencies,
  # WISDEM among them, are not needed to call libdiscon.so)
  if ! compgen -G "$venv/lib/python3*/site-packages/rosco/lib/libdiscon.so" >/dev/null; then
    echo "setup: installing the rosco 2.10.6 wheel (ROSCO's libdiscon.so) into $venv"
    "$venv/bin/pip" install -q --no-deps rosco==2.10.6
  fi
  # a fixed path to the venv's site-packages for the turbine cases' [controller] keys
  # (resources/cases/iea15_*.toml: fmpy_tests/.venv/site/rosco/lib/libdiscon.so)
  if [ ! -e "$venv/site" ]; then
    ln -s "$(cd "$venv" && ls -d lib/python3*/site-packages | head -n 1)" "$venv/site"
  fi
fi

# The Python package `hydrofmu` (python/, issue 15) into fmpy_tests/.venv: `pip install ./python`
# (maturin, from PyPI, builds the wheel) with the cargo profile $1 (test.sh: dev, which reuses
# the artifacts its `cargo build --workspace` left in target/debug), and the FMU binary of that
# build, target/$2/libhydrofmu.so, copied into the wheel (python/hydrofmu/, git-ignored).
# Rebuilt only when the sources it is made of changed (a stamp of their hashes, like the
# requirements' above). Defined here, called after the cargo build.
hydro_python_package() {
  local profile="$1" venv="$root/fmpy_tests/.venv"
  local stamp="$venv/.hydrofmu-python.sha" lib="$root/target/$2/libhydrofmu.so"
  local dest="$root/python/hydrofmu/libhydrofmu.so"
  cmp -s "$lib" "$dest" || cp "$lib" "$dest"
  local want
  want="$(cd "$root" && { echo "$profile"; find Cargo.toml Cargo.lock .cargo python/Cargo.toml \
    python/pyproject.toml python/src python/hydrofmu fmu/Cargo.toml fmu/src host/Cargo.toml \
    host/src modelDescription/Cargo.toml modelDescription/src -type f ! -name '*.pyc' -print0 \
    | sort -z | xargs -0 sha1sum; } | sha1sum | cut -d' ' -f1)"
  if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "setup: building the hydrofmu Python package ($profile profile) into $venv"
    # pip rebuilds and reinstalls a local folder every time; its dependencies (xarray, and
    # pytest, scipy for the tests) only when missing
    MATURIN_PEP517_ARGS="--profile $profile" "$venv/bin/pip" install -q "$root/python[test]"
    echo "$want" > "$stamp"
  fi
}
