#!/usr/bin/env bash
# The performance table of README.md (issue 6), one command:
#
#   bash bench/run.sh            # RUNS=5 whole-process runs per case (median), all rows below
#   RUNS=7 LONG_RUNS=5 CONV_RUNS=3 bash bench/run.sh   # CONV_RUNS: the 3-hour convolution case
#   DECAY_RUNS=100 bash bench/run.sh                   # the sphere decay's runs (default 50)
#
# Rows: whole-process wall time (median of RUNS, LONG_RUNS for the 3-hour cases), CPU time and
# peak memory (max RSS of the child, wait4/getrusage) of `hydrofmu run` for the 40 s sphere decay
# (resources/cases/sphere_decay.toml, dt 0.01; DECAY_RUNS runs, issue 16's target ≤ 5 ms median,
# then its `--timings` parts over as many runs, median and min, with the load average) and the
# 3-hour RM3 irregular sea state
# (bench/rm3_irregular_3h{_ss,}.toml: Hs 2.5 m, Tp 8 s, dt 0.01, PTO 1.2e6 N·s/m, state space and
# convolution, every step written to CSV + HDF5: 1.08 M rows); the memory check 3 h vs 10 min
# (bench/rm3_irregular_10min_ss.toml, flat = within 10 %); then the per-step radiation benches
# (cargo bench --bench radiation_step) and one FMU round (cargo bench --bench fmu_round).
# Issue 12 rows: the 1000 s moored OC4 surge decay, the 600 s VolturnUS-S mooring driven by a
# prescribed surge (bench/volturnus_mooring_prescribed.toml), memory 1000 s vs 100 s, and the
# `--timings` breakdown of both. Issue 16: the step-size table (bench/irf_steps.py) and the WEC
# farms (1, 2, 4, 9 spheres, 3 h; and the cost per step against N, plotted: benches/farm_cost.rs). Issue 13 rows: 600 s of the IEA 15 MW turbine on a fixed base at
# 12 m/s with ROSCO, rigid and flexible blades, and their `--timings`. Issue 14 rows: 1000 s of
# the turbine on the VolturnUS-S (the Table V case), flexible and rigid blades, and `--timings`.
# Needs $HYDRO_REFERENCE_DIR (default ../shared/reference) for the RM3 WAMIT coefficients.
# The release binary is copied to a private directory first, so a shared target dir cannot
# swap it mid-measurement. Defaults: RUNS=5, LONG_RUNS=5, OUT=a fresh temporary directory.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
export HYDRO_REFERENCE_DIR="${HYDRO_REFERENCE_DIR:-$ROOT/../shared/reference}"
RUNS=${RUNS:-5}
DECAY_RUNS=${DECAY_RUNS:-50}
LONG_RUNS=${LONG_RUNS:-5}
CONV_RUNS=${CONV_RUNS:-$LONG_RUNS}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
WORK=$(mktemp -d)
OUT=${OUT:-$WORK/out}
mkdir -p "$OUT"
trap 'rm -rf "$WORK"' EXIT

echo "building (release)…" >&2
cargo build --release -q -p hydrofmu-host
cp "$TARGET/release/hydrofmu" "$WORK/hydrofmu"

# measure LABEL RUNS CASE → one table row: median and min wall time, max RSS over the runs
measure() {
    python3 - "$WORK/hydrofmu" "$OUT" "$@" <<'EOF'
import os, resource, statistics, subprocess, sys, time
exe, out, label, runs, case = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
walls, cpus, rss = [], [], 0
for _ in range(runs):
    t0 = time.perf_counter()
    # posix_spawn (a vfork in glibc): the time is the child's, not that of copying this
    # interpreter's page tables in a fork (≈ 1–2 ms here: /bin/true 2.8 ms forked, 0.9 ms spawned)
    pid = os.posix_spawn(exe, [exe, "run", case, "--out", out, "--quiet"], os.environ,
                         file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                                       (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)])
    _, status, ru = os.wait4(pid, 0)
    walls.append(time.perf_counter() - t0)
    if status != 0:
        sys.exit(f"{label}: hydrofmu run {case} failed (status {status}); run it by hand to see why")
    cpus.append(ru.ru_utime + ru.ru_stime)
    rss = max(rss, ru.ru_maxrss)  # KiB
def fmt(x):
    return f"{1e3 * x:.1f} ms" if x < 1 else f"{x:.2f} s"
med = statistics.median(walls)
print(f"| {label} | {fmt(med)} (min {fmt(min(walls))}, {runs} runs) | {fmt(statistics.median(cpus))} | {rss / 1024:.1f} MiB |")
EOF
}

# peak RSS of one run (KiB), for the flat-memory check
rss_of() {
    python3 - "$WORK/hydrofmu" "$OUT" "$1" <<'EOF'
import os, subprocess, sys
exe, out, case = sys.argv[1:4]
pid = os.posix_spawn(exe, [exe, "run", case, "--out", out, "--quiet"], os.environ,
                     file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                                   (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)])
_, status, ru = os.wait4(pid, 0)
if status != 0:
    sys.exit(f"hydrofmu run {case} failed (status {status})")
print(ru.ru_maxrss)
EOF
}

# flat_memory LABEL LONG_CASE SHORT_CASE → one table row: the peak RSS of the long run against
# the short one (flat = within 10 %)
flat_memory() {
    local long short
    long=$(rss_of "$2")
    short=$(rss_of "$3")
    python3 -c "
l, s = $long, $short
r = l / s - 1
print(f'| peak memory, $1 | | | {l / 1024:.1f} MiB vs {s / 1024:.1f} MiB: {100 * r:+.1f} % ({\"flat\" if abs(r) <= 0.10 else \"NOT flat\"}, bound 10 %) |')"
}

echo
echo "| case (whole process: read coefficients, integrate, write CSV + HDF5) | wall time, median | CPU time (user + sys), median | peak memory |"
echo "|---|---|---|---|"
measure "40 s sphere decay, dt 0.01 (resources/cases/sphere_decay.toml; target ≤ 5 ms)" "$DECAY_RUNS" resources/cases/sphere_decay.toml
# the floor under that row: starting and ending a process, spawned the same way
python3 - "$WORK/hydrofmu" "$DECAY_RUNS" <<'EOF'
import os, statistics, sys, time
exe, runs = sys.argv[1], int(sys.argv[2])
def spawned(argv):
    w = []
    for _ in range(runs):
        t0 = time.perf_counter()
        pid = os.posix_spawn(argv[0], argv, os.environ,
                             file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0)])
        os.wait4(pid, 0)
        w.append(time.perf_counter() - t0)
    return f"{1e3 * statistics.median(w):.2f} ms (min {1e3 * min(w):.2f} ms)"
print(f"| (process start and exit alone, {runs} runs: /bin/true {spawned(['/bin/true'])}, hydrofmu --version {spawned([exe, '--version'])}) | | | |")
EOF
if [ -f "$HYDRO_REFERENCE_DIR/bem/wamit/rm3/rm3.out" ]; then
    measure "3 h RM3 irregular, dt 0.01, state space (bench/rm3_irregular_3h_ss.toml)" "$LONG_RUNS" bench/rm3_irregular_3h_ss.toml
    measure "3 h RM3 irregular, dt 0.01, convolution (bench/rm3_irregular_3h.toml)" "$CONV_RUNS" bench/rm3_irregular_3h.toml
    flat_memory "3 h vs 10 min (state space)" bench/rm3_irregular_3h_ss.toml bench/rm3_irregular_10min_ss.toml
else
    echo "| 3 h RM3 | skipped: $HYDRO_REFERENCE_DIR/bem/wamit/rm3/rm3.out not found | | |"
fi
if [ -f "$HYDRO_REFERENCE_DIR/bem/bemio/deepcwind_oc4.h5" ]; then
    # issue 12: the moored OC4 (3 × 50 ANCF elements with seabed and Morison, the platform with
    # BEM and Morison members, one implicit solve; target ≤ 10 s) and the VolturnUS-S mooring
    # driven by a prescribed surge (target ≤ 2 s)
    measure "1000 s moored OC4 surge decay, dt 0.025, 3 × 50 cable elements (resources/cases/oc4_surge_decay.toml)" "$LONG_RUNS" resources/cases/oc4_surge_decay.toml
    measure "600 s VolturnUS-S mooring, prescribed surge, dt 0.025, 3 × 50 elements (bench/volturnus_mooring_prescribed.toml)" "$LONG_RUNS" bench/volturnus_mooring_prescribed.toml
    # the same on one core: the element worker off (host/src/mbd/worker.rs; the same CSV)
    HYDROFMU_THREADS=1 measure "the same on one core (HYDROFMU_THREADS=1)" "$LONG_RUNS" bench/volturnus_mooring_prescribed.toml
    sed -e 's/^duration = 1000.0/duration = 100.0/' resources/cases/oc4_surge_decay.toml > "$WORK/oc4_surge_100s.toml"
    flat_memory "OC4 1000 s vs 100 s" resources/cases/oc4_surge_decay.toml "$WORK/oc4_surge_100s.toml"
    echo
    echo "where the time goes (hydrofmu run --timings):"
    for c in resources/cases/oc4_surge_decay.toml bench/volturnus_mooring_prescribed.toml; do
        echo "    $c:"
        "$WORK/hydrofmu" run "$c" --out "$OUT" --quiet --timings 2>&1 | grep '^timings' | sed 's/^/        /'
    done
else
    echo "| moored OC4 / VolturnUS-S mooring | skipped: $HYDRO_REFERENCE_DIR/bem/bemio/deepcwind_oc4.h5 not found | | |"
fi
# issue 13: the IEA 15 MW turbine on a fixed base, 600 s at 12 m/s, dt 0.025, ROSCO every step,
# BEM on the 50 stations of each blade; flexible tower (10 elements) and blades (3 × 10 elements
# on pitch bearings, target ≤ 30 s; measured 13.3 s) or rigid blades (target ≤ 6 s; 4.7 s). The cases' relative paths
# are made absolute for the copies in $WORK.
if compgen -G "fmpy_tests/.venv/site/rosco/lib/libdiscon.so" >/dev/null; then
    for kind in steady flexible; do
        sed -e 's/^duration = 300.0/duration = 600.0/' -e "s|\"../../fmpy_tests/|\"$ROOT/fmpy_tests/|" -e "s|\"../turbines/|\"$ROOT/resources/turbines/|" \
            "resources/cases/iea15_fixed_${kind}_12.toml" > "$WORK/iea15_600s_$kind.toml"
    done
    measure "600 s IEA 15 MW, fixed base, 12 m/s, rigid blades, ROSCO (resources/cases/iea15_fixed_steady_12.toml, 600 s)" "$LONG_RUNS" "$WORK/iea15_600s_steady.toml"
    measure "600 s IEA 15 MW, fixed base, 12 m/s, flexible tower and blades, ROSCO (resources/cases/iea15_fixed_flexible_12.toml, 600 s)" "$LONG_RUNS" "$WORK/iea15_600s_flexible.toml"
    echo
    echo "where the time goes (hydrofmu run --timings):"
    for kind in steady flexible; do
        echo "    iea15_fixed_${kind}_12, 600 s:"
        "$WORK/hydrofmu" run "$WORK/iea15_600s_$kind.toml" --out "$OUT" --quiet --timings 2>&1 | grep '^timings' | sed 's/^/        /'
    done
    # issue 14: the IEA 15 MW on the VolturnUS-S, the Table V case, 1000 s at dt 0.025: flexible
    # tower and blades (target ≤ 100 s; measured 41.2 s) and rigid blades (target ≤ 20 s; 15.6 s),
    # 3 × 50 ANCF line elements, BEM on the 50 stations of each blade, ROSCO every step
    for kind in flexible rigid; do
        sed -e 's/^duration = 3000.0/duration = 1000.0/' -e "s|\"../../fmpy_tests/|\"$ROOT/fmpy_tests/|" -e "s|\"../turbines/|\"$ROOT/resources/turbines/|" \
            -e "s|\"../bem/|\"$ROOT/resources/bem/|" resources/cases/volturnus_iea15_regular.toml > "$WORK/volturnus_1000s_$kind.toml"
    done
    sed -i 's/^rigid = false /rigid = true /' "$WORK/volturnus_1000s_rigid.toml"
    measure "1000 s IEA 15 MW on the VolturnUS-S, regular waves, 12 m/s, flexible tower and blades, 3 × 50 line elements, ROSCO (resources/cases/volturnus_iea15_regular.toml, 1000 s)" "$LONG_RUNS" "$WORK/volturnus_1000s_flexible.toml"
    measure "the same, rigid blades" "$LONG_RUNS" "$WORK/volturnus_1000s_rigid.toml"
    echo
    echo "where the time goes (hydrofmu run --timings):"
    for kind in flexible rigid; do
        echo "    volturnus_iea15_regular, $kind blades, 1000 s:"
        "$WORK/hydrofmu" run "$WORK/volturnus_1000s_$kind.toml" --out "$OUT" --quiet --timings 2>&1 | grep '^timings' | sed 's/^/        /'
    done
else
    echo "| IEA 15 MW turbine | skipped: ROSCO's libdiscon.so not in fmpy_tests/.venv/site (bash .ci/setup.sh installs it) | | |"
fi
# issue 16 item 2: the sphere decay's parts (`--timings`: set-up, the time steps, completing the
# files; the rest of the whole process is its start and exit), median and min of DECAY_RUNS runs
echo
python3 - "$WORK/hydrofmu" "$OUT" "$DECAY_RUNS" <<'EOF'
import re, statistics, subprocess, sys, time
exe, out, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
pat = re.compile(r"set-up ([\d.]+) ms, time steps ([\d.]+) ms, completing the files ([\d.]+) ms, total ([\d.]+) ms")
parts, walls = [], []
load = open("/proc/loadavg").read().split()[0]
for _ in range(runs):
    t0 = time.perf_counter()
    p = subprocess.run([exe, "run", "resources/cases/sphere_decay.toml", "--out", out, "--quiet", "--timings"],
                       capture_output=True, text=True, check=True)
    walls.append(1e3 * (time.perf_counter() - t0))
    parts.append([float(x) for x in pat.search(p.stderr).groups()])
cols = list(zip(*parts))
f = lambda v: f"{statistics.median(v):.2f} / {min(v):.2f}"
print(f"40 s sphere decay, {runs} runs with --timings (load {load} at the start), median / min ms: set-up {f(cols[0])}, "
      f"time steps {f(cols[1])}, completing the files {f(cols[2])}, total {f(cols[3])}; whole process {f(walls)} "
      f"(target ≤ 5 ms median: {'met' if statistics.median(walls) <= 5 else 'not met'})")
EOF
# issue 16: no step-size cliff — the sphere decay with K(t) on 0.01/0.015/0.05 s or none, on
# the steps 0.005–0.1 s (bench/irf_steps.py: integrator time per cell, ratio to the matched cell,
# heave difference from it)
if [ -f "$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5" ]; then
    echo
    echo "40 s sphere decay, time of the steps (hydrofmu run --timings) by the file's K(t) step and the run's step:"
    python3 bench/irf_steps.py "$WORK/hydrofmu" "$WORK/irf_steps" "$RUNS"
fi
# issue 16 item 3: WEC farms, the sphere arrays of resources/cases/array_*_irregular.toml (a PTO per
# sphere, full body-to-body radiation) over 3 h at dt 0.05, rows every 20 steps; the 3x3 target is
# ≤ 60 s. The cost per step by the number of bodies N = 1, 2, 4, 9 follows from the same runs.
echo
echo "| WEC farm, 3 h JONSWAP Hs 1.5 m Tp 6 s, dt 0.05 (216 000 steps) | wall time, median | CPU time (user + sys), median | peak memory |"
echo "|---|---|---|---|"
for lay in 1x1 2x1 2x2 3x3; do
    sed -e 's/^duration = 1150.0/duration = 10800.0/' -e 's/^every = 2/every = 20/' \
        -e "s|\"../bem/|\"$ROOT/resources/bem/|" "resources/cases/array_${lay}_irregular.toml" > "$WORK/array_${lay}_3h.toml"
    measure "$lay sphere array (resources/cases/array_${lay}_irregular.toml, 3 h)" "$LONG_RUNS" "$WORK/array_${lay}_3h.toml"
done
# issue 15: the sphere swept over the 10 IEA Task 10 regular-wave periods (600 s each, dt 0.01),
# one worker against all cores (target: 2 cores ≤ 0.6 × one after another)
periods=$(for k in $(seq 1 10); do sed -n 's/^period = //p' "resources/cases/sphere_regular_$k.toml"; done | paste -sd, -)
sed -e "s|\"../bem/|\"$ROOT/resources/bem/|" resources/cases/sphere_regular_1.toml > "$WORK/sweep_sphere.toml"
sweep_time() {
    python3 - "$WORK/hydrofmu" "$WORK/sweep_sphere.toml" "$OUT/sweep_j$1" "$periods" "$1" "$RUNS" <<'EOF2'
import statistics, subprocess, sys, time
exe, case, out, periods, jobs, runs = sys.argv[1:7]
walls = []
for _ in range(int(runs)):
    t0 = time.perf_counter()
    subprocess.run([exe, "sweep", case, "--vary", f"waves.period={periods}", "--stat", "sphere.z:amplitude",
                    "--stat", "pto.power:mean", "-o", out, "-q", "-j", jobs], check=True, capture_output=True)
    walls.append(time.perf_counter() - t0)
print(f"{statistics.median(walls):.3f}")
EOF2
}
t1=$(sweep_time 1)
t2=$(sweep_time 0)
echo
echo "sweep of the sphere over the 10 Task 10 periods (600 s each): one worker ${t1} s, all cores ${t2} s, ratio $(python3 -c "print(f'{$t2/$t1:.2f}')") (target ≤ 0.6 on 2 cores)"
# issue 15: a sweep of 1000 short runs holds memory flat: peak RSS of 100 and 1000 runs (30 s
# each, statistics over the whole record)
sweep_rss() {
    /usr/bin/time -f "%M" "$WORK/hydrofmu" sweep "$WORK/sweep_sphere.toml" --vary "waves.period=$1" \
        --vary simulation.duration=30 --transient 0 --stat sphere.z:amplitude -o "$OUT/sweep_rss" -q \
        2>&1 >/dev/null | tail -n 1
}
r100=$(sweep_rss 3:12.9:0.1)
r1000=$(sweep_rss 3:12.99:0.01)
echo
echo "sweep memory: 100 runs peak ${r100} KB, 1000 runs peak ${r1000} KB ($(python3 -c "print(f'{($r1000-$r100)/900:.1f}')") KB per extra run: the checked cases and their rows; the runs' records are dropped)"
echo
echo "farm cost per step against N, convolution and state space (cargo bench -p hydrofmu-host --bench farm_cost; plot $OUT/farm_cost.png):"
FARM_PLOT_DIR="$OUT" cargo bench -q -p hydrofmu-host --bench farm_cost 2>/dev/null | sed 's/^/    /'
echo
echo "radiation force per step (cargo bench -p hydrofmu --bench radiation_step):"
cargo bench -q -p hydrofmu --bench radiation_step 2>/dev/null | sed 's/^/    /'
echo
echo "one FMU round, one body (cargo bench -p hydrofmu --bench fmu_round):"
cargo bench -q -p hydrofmu --bench fmu_round 2>/dev/null | sed 's/^/    /'
