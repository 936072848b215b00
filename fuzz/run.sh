#!/usr/bin/env bash
# Builds the fuzz targets and runs each in turn for SECONDS (default 3600), niced, one at a
# time (several run.sh may run side by side, each with its own scratch folder), in libFuzzer's fork mode with crashes, OOMs and timeouts ignored, so that each finding
# is saved under fuzz/artifacts/<target>/ and fuzzing goes on. Seeds are generated first into
# fuzz/corpus/<target>/ (each target's init writes them when HYDROFMU_FUZZ_SEEDS is set).
#
#   fuzz/run.sh [SECONDS] [TARGET...]      e.g. fuzz/run.sh 600 wamit_text case_toml
#
# FUZZ_NO_BUILD=1 skips the build. Needs the nightly toolchain and cargo-fuzz
# (`cargo install cargo-fuzz`). Logs: fuzz/logs/.
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-3600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(bemio_h5 capytaine_nc wamit_text case_toml fmu_state fmi_sequence)
fi
mkdir -p logs
# cmake >= 3.26 for the bundled HDF5 (exports $CMAKE when the system's is older)
HYDRO_SETUP_PYTHON=0 source ../.ci/setup.sh

# one build for all targets (FUZZ_NO_BUILD=1 runs the binaries already built)
if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
    nice -n 15 cargo +nightly fuzz build >logs/build.log 2>&1 || { tail -20 logs/build.log; exit 1; }
fi
bin=target/x86_64-unknown-linux-gnu/release
summary=()
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    HYDROFMU_FUZZ_SEEDS="corpus/$t" "$bin/$t" -runs=0 "corpus/$t" >"logs/$t.seeds.log" 2>&1 || true
    before=$(ls "artifacts/$t" | wc -l)
    start=$(date +%s)
    # each target's scratch files (fuzz/src/lib.rs `scratch`) under a folder of this run's own,
    # removed after it: runs of other targets in parallel keep theirs
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydrofmu_fuzzrun_$t.XXXXXX")
    TMPDIR="$tmp" nice -n 15 "$bin/$t" "corpus/$t" -artifact_prefix="artifacts/$t/" \
        -max_total_time="$secs" -rss_limit_mb=4096 -malloc_limit_mb=2048 -timeout=10 \
        -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 >"logs/$t.log" 2>&1 || true
    took=$(( $(date +%s) - start ))
    last=$(grep -E '^#[0-9]+: cov:' "logs/$t.log" | tail -1 || true)
    found=$(( $(ls "artifacts/$t" | wc -l) - before ))
    summary+=("$t: ${took}s, ${found} new artifact(s); ${last:-no stat line (see logs/$t.log)}")
    rm -rf "$tmp" 2>/dev/null || true
done
echo
echo "== fuzz summary (${secs}s per target) =="
printf '%s\n' "${summary[@]}"
