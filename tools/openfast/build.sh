#!/usr/bin/env bash
# Build OpenFAST from its public source into a cache folder, for the OpenFAST coupling test
# (tests/openfast_coupling.py) and the decks of tools/openfast/deck.py. Not part of the default
# test run: `.ci/run` runs the coupling test only when this cache exists.
#
#   bash tools/openfast/build.sh            # the pinned release, v3.5.5 (see README, "OpenFAST")
#   bash tools/openfast/build.sh v5.0.0     # v5 with tools/openfast/v5-orca-jacobian.patch
#
# Source: $OPENFAST_SRC (a checkout or a bare git directory), else the local mirror
# /work/.mirror/OpenFAST+openfast/repo, else a shallow clone of github.com/OpenFAST/openfast.
# Cache:  $HYDROFMU_OPENFAST_CACHE (default ~/.cache/hydrofmu/openfast)/<tag>/bin/openfast.
# Needs Debian's gfortran, liblapack-dev and cmake (installed here when missing).
set -euo pipefail
# The pinned release: the newest whose glue code runs the OrcaFlex interface (CompMooring = 4)
# and that reads the reference IEA 15 MW VolturnUS-S deck as it ships (v3.5 input format).
TAG="${1:-v3.5.5}"
HERE="$(cd "$(dirname "$0")" && pwd)"
CACHE="${HYDROFMU_OPENFAST_CACHE:-$HOME/.cache/hydrofmu/openfast}/$TAG"
JOBS="${JOBS:-$(nproc)}"

if [ -x "$CACHE/bin/openfast" ]; then
    echo "OpenFAST $TAG already built: $CACHE/bin/openfast"
    exit 0
fi

need=()
command -v gfortran > /dev/null || need+=(gfortran)
command -v cmake > /dev/null || need+=(cmake)
dpkg -s liblapack-dev > /dev/null 2>&1 || need+=(liblapack-dev libblas-dev)
if [ ${#need[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq && $SUDO apt-get install -y -qq "${need[@]}"
fi

SRC="$CACHE/src"
rm -rf "$SRC" "$CACHE/build"
mkdir -p "$SRC"
MIRROR="${OPENFAST_SRC:-/work/.mirror/OpenFAST+openfast/repo}"
# Only what the build reads: a mirror may hold the documentation's large files as absent blobs.
PARTS=(CMakeLists.txt LICENSE cmake glue-codes modules share)
if [ -d "$MIRROR" ] && git --git-dir="$MIRROR" rev-parse -q --verify "$TAG^{commit}" > /dev/null 2>&1; then
    git --git-dir="$MIRROR" archive "$TAG" -- "${PARTS[@]}" | tar -x -C "$SRC"
elif [ -d "$MIRROR/.git" ]; then
    git -C "$MIRROR" archive "$TAG" -- "${PARTS[@]}" | tar -x -C "$SRC"
else
    git clone -q --depth 1 --branch "$TAG" https://github.com/OpenFAST/openfast "$SRC"
fi
case "$TAG" in
    v5.*) patch -d "$SRC" -p1 < "$HERE/v5-orca-jacobian.patch" ;;
esac

START=$(date +%s)
cmake -S "$SRC" -B "$CACHE/build" -DCMAKE_BUILD_TYPE=Release -DDOUBLE_PRECISION=ON \
    -DBUILD_SHARED_LIBS=OFF -DVARIABLE_TRACKING=OFF -DBUILD_TESTING=OFF \
    -DCMAKE_INSTALL_PREFIX="$CACHE" > "$CACHE/cmake.log"
cmake --build "$CACHE/build" --target openfast -j "$JOBS" > "$CACHE/build.log" 2>&1 || {
    tail -40 "$CACHE/build.log"; exit 1; }
mkdir -p "$CACHE/bin"
cp "$CACHE/build/glue-codes/openfast/openfast" "$CACHE/bin/openfast.tmp"
mv "$CACHE/bin/openfast.tmp" "$CACHE/bin/openfast"
echo "OpenFAST $TAG built in $(( $(date +%s) - START )) s: $CACHE/bin/openfast"
