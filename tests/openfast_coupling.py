#!/usr/bin/env python3
"""OpenFAST with HydroFMU's platform loads against OpenFAST with its own HydroDyn + MoorDyn, on the
IEA 15 MW VolturnUS-S deck (../shared/reference/fowt/iea15_volturnus), and both against the
HydroChrono paper's Table V.

    python3 tests/openfast_coupling.py [--full] [--out DIR] [--cases ...] [--timing N]

Needs the OpenFAST build of tools/openfast/build.sh (its cache, or $HYDROFMU_OPENFAST = the
binary); without it, says so in one line and exits 0. Builds the plugin
(target/release/libhydrofmu_openfast.so) when it is missing. Numpy only.

What is asserted (issue 19):
- free decays in still water, no wind, rotor parked (surge 10 m, heave 2 m, pitch 4°): natural
  periods within 2 % and the first three amplitudes (half swings) within 5 % between the two;
- the Table V condition (regular waves H 1.916 m, T 7.5 s, steady wind 12 m/s at 150 m, shear
  0.12): the means and wave-frequency amplitudes of surge, heave, pitch and the three fairlead
  tensions, each code inside Table V's range (SEAHOWL–HydroChrono to OpenFAST) widened by 10 %
  of the larger value, for the channels where OpenFAST's own HydroDyn + MoorDyn is inside it;
  and HydroFMU vs HydroDyn + MoorDyn within the tolerances of TOL (their reasons there).
The default run is 800 s of the Table V condition (statistics over the last 500 s, 66 periods);
--full runs 2550 s and takes the last 300 periods, as the paper.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DECK = "IEA-15-240-RWT-UMaineSemi"
TAG = "v3.5.5"

# Table V (../shared/reference/README.md): (SEAHOWL–HydroChrono M, A), (OpenFAST M, A)
TABLE5 = {
    "surge": ((17.806, 0.231), (17.946, 0.233)),
    "heave": ((-0.443, 0.098), (-0.465, 0.098)),
    "pitch": ((3.073, 0.142), (2.981, 0.147)),
    "T1": ((3.852, 0.068), (3.775, 0.058)),
    "T2": ((2.050, 0.032), (2.061, 0.030)),
    "T3": ((2.040, 0.031), (2.051, 0.031)),
}


def in_table5(k, which, value):
    """Inside Table V's range for channel k (which 0 = mean, 1 = amplitude), widened by 10 % of
    the larger magnitude (issue 14's criterion)."""
    a, b = TABLE5[k][0][which], TABLE5[k][1][which]
    w = 0.1 * max(abs(a), abs(b))
    return min(a, b) - w <= value <= max(a, b) + w


# HydroFMU vs HydroDyn + MoorDyn in the Table V condition, (mean, amplitude), absolute in the
# channel's units (m, deg, MN). Both sides share ElastoDyn, AeroDyn, ServoDyn + ROSCO; they
# differ in the platform loads only: our Capytaine coefficients vs the deck's WAMIT files
# (resources/bem/README.md: C55 1.6 % apart, |X| and B a few % near 0.84 rad/s), excitation
# summed directly vs HydroDyn's DFT of the wave, the same 60 s convolution, and 3 × 50 ANCF
# elements (implicit, 0.025 s) vs MoorDyn's lumped masses (dtM 0.001 s). Measured on v3.5.5
# (800 s, last 500 s): surge 17.752 / 17.682 m, pitch 3.517 / 3.544°, T1 3.778 / 3.772 MN, the
# amplitudes within 3 % (surge 0.239 / 0.232 m, T1 0.0634 / 0.0615 MN). The bounds are about
# three times those differences: 1 % of surge's mean, 3 % of pitch's, 1 % of a tension; 10 % of
# an amplitude.
TOL = {
    "surge": (0.2, 0.02),
    "heave": (0.02, 0.01),
    "pitch": (0.1, 0.015),
    "T1": (0.04, 0.007),
    "T2": (0.02, 0.003),
    "T3": (0.02, 0.003),
}


def openfast_binary(tag=TAG):
    env = os.environ.get("HYDROFMU_OPENFAST")
    if env and tag == TAG:
        return Path(env)
    cache = Path(os.environ.get("HYDROFMU_OPENFAST_CACHE", Path.home() / ".cache/hydrofmu/openfast"))
    return cache / tag / "bin" / "openfast"


def plugin_library(given=None):
    if given:
        if not given.exists():
            sys.exit(f"openfast_coupling: no plugin at {given} (cargo build -p hydrofmu-openfast)")
        return given
    lib = ROOT / "target" / "release" / "libhydrofmu_openfast.so"
    if not lib.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "hydrofmu-openfast"], cwd=ROOT, check=True)
    return lib


def read_out(path: Path):
    """OpenFAST's text output: {channel: numpy array}."""
    import numpy as np
    lines = path.read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.split() and l.split()[0] == "Time")
    names = lines[k].split()
    data = np.array([[float(v) for v in l.split()] for l in lines[k + 2:] if l.strip()])
    return {n: data[:, i] for i, n in enumerate(names)}


def read_csv(path: Path):
    import numpy as np
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def run_case(exe: Path, out: Path, platform: str, case: str, tmax: float, plugin: Path, extra=(), tag=""):
    work = out / f"{case}_{platform}{tag}"
    cmd = [sys.executable, str(ROOT / "tools/openfast/deck.py"), str(work), "--platform", platform,
           "--case", case, "--tmax", str(tmax), "--plugin", str(plugin), *extra]
    fst = Path(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip())
    t0 = time.monotonic()
    r = subprocess.run([str(exe), fst.name], cwd=fst.parent, capture_output=True, text=True)
    wall = time.monotonic() - t0
    (work / "openfast.log").write_text(r.stdout + r.stderr)
    if r.returncode != 0 or "OpenFAST terminated normally" not in r.stdout:
        tail = "\n".join((r.stdout + r.stderr).splitlines()[-25:])
        raise SystemExit(f"openfast_coupling: {case} with {platform} failed (log {work / 'openfast.log'}):\n{tail}")
    ch = read_out(fst.with_suffix(".out"))
    if platform == "hydrofmu":
        rec = read_csv(fst.parent / f"{DECK}.hydrofmu.csv")
        import numpy as np
        for k in (1, 2, 3):
            ch[f"T{k}"] = np.interp(ch["Time"], rec["time"], rec[f"line{k}.tension_b"]) / 1e6
        log = (fst.parent / f"{DECK}.hydrofmu.log").read_text()
        if "ERROR" in log:
            raise SystemExit(f"openfast_coupling: the plugin reported an error:\n{log}")
    else:
        for k in (1, 2, 3):
            ch[f"T{k}"] = ch[f"FAIRTEN{k}"] / 1e6
    return ch, wall


def decay_stats(t, y):
    """Natural period and the first three amplitudes of a free decay released at rest: the
    extrema alternate from y(0); an amplitude is half a swing |e_k - e_(k+1)| (independent of
    where the equilibrium is), the period twice the mean spacing of the first five extrema."""
    import numpy as np
    # hysteresis: an extremum is the running max (min) once the signal has come back from it by
    # 2 % of the whole swing, so small wiggles of coupled motions are not taken for turns
    thr = 0.02 * float(np.max(np.abs(y - y[0])))
    # released at rest: y(0) is the first extremum, a maximum if the body then moves down
    first = int(np.argmax(np.abs(y - y[0]) > thr))
    ext, m = [0], first
    looking_min = y[first] < y[0]
    for i in range(first, len(y)):
        if looking_min:
            if y[i] < y[m]:
                m = i
            elif y[i] > y[m] + thr:
                ext.append(m)
                looking_min, m = False, i
        else:
            if y[i] > y[m]:
                m = i
            elif y[i] < y[m] - thr:
                ext.append(m)
                looking_min, m = True, i
    if len(ext) < 5:
        return float("nan"), []
    te = t[ext[:5]]
    period = float(2.0 * np.mean(np.diff(te)))
    amps = [float(abs(y[ext[k]] - y[ext[k + 1]]) / 2.0) for k in range(3)]
    return period, amps


def harmonic(t, y, omega):
    """Mean and amplitude at omega of a least-squares fit a + b cos ωt + c sin ωt."""
    import numpy as np
    A = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return float(c[0]), float(math.hypot(c[1], c[2]))


def channels(ch):
    return {"surge": ch["PtfmSurge"], "heave": ch["PtfmHeave"], "pitch": ch["PtfmPitch"],
            "T1": ch["T1"], "T2": ch["T2"], "T3": ch["T3"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "target" / "openfast_coupling")
    ap.add_argument("--full", action="store_true", help="Table V over the last 300 wave periods (2550 s)")
    ap.add_argument("--cases", nargs="*", default=["decay_surge", "decay_heave", "decay_pitch", "table5"])
    ap.add_argument("--ci", action="store_true",
                    help="the short set .ci/test.sh runs: the heave and pitch decays (and v5's pitch decay when built)")
    ap.add_argument("--plugin", type=Path, default=None, help="the plugin library (default target/release, built if missing)")
    ap.add_argument("--timing", type=int, default=0, help="also time N runs of 1000 s of the Table V case per platform")
    a = ap.parse_args()
    exe = openfast_binary()
    if not exe.exists():
        print(f"openfast_coupling: skipped (no OpenFAST build at {exe}; bash tools/openfast/build.sh makes one)")
        return 0
    ref = Path(os.environ.get("HYDRO_REFERENCE_DIR") or ROOT.parent / "shared" / "reference")
    if not (ref / "fowt" / "iea15_volturnus").is_dir():
        print(f"openfast_coupling: skipped (no reference deck under {ref}/fowt/iea15_volturnus)")
        return 0
    os.environ["HYDRO_REFERENCE_DIR"] = str(ref.resolve())
    import numpy as np
    plugin = plugin_library(a.plugin)
    if a.ci:
        a.cases = ["decay_heave", "decay_pitch", "v5_decay_pitch"]
    a.out.mkdir(parents=True, exist_ok=True)
    failures, summary = [], {"openfast": str(exe), "cases": {}}
    decay_len = {"decay_surge": 450.0, "decay_heave": 100.0, "decay_pitch": 200.0}
    dof = {"decay_surge": "PtfmSurge", "decay_heave": "PtfmHeave", "decay_pitch": "PtfmPitch"}
    for case in a.cases:
        if case in decay_len:
            res = {}
            for platform in ("hydrodyn", "hydrofmu"):
                ch, wall = run_case(exe, a.out, platform, case, decay_len[case], plugin)
                period, peaks = decay_stats(ch["Time"], ch[dof[case]])
                res[platform] = {"period": period, "peaks": peaks, "wall": wall}
            hd, hf = res["hydrodyn"], res["hydrofmu"]
            dp = abs(hf["period"] - hd["period"]) / hd["period"]
            dk = max(abs(x - y) / abs(y) for x, y in zip(hf["peaks"], hd["peaks"]))
            res["period_diff"], res["peak_diff"] = dp, dk
            print(f"{case}: period {hf['period']:.2f} s (HydroFMU) vs {hd['period']:.2f} s (HydroDyn+MoorDyn), "
                  f"{100 * dp:.2f} %; amplitudes {[round(x, 4) for x in hf['peaks']]} vs {[round(x, 4) for x in hd['peaks']]}, worst {100 * dk:.2f} %; "
                  f"wall {hf['wall']:.1f} s vs {hd['wall']:.1f} s")
            if not dp <= 0.02:
                failures.append(f"{case}: natural period differs by {100 * dp:.2f} % (> 2 %)")
            if not dk <= 0.05:
                failures.append(f"{case}: amplitudes differ by {100 * dk:.2f} % (> 5 %)")
            summary["cases"][case] = res
        elif case == "v5_decay_pitch":
            # the v5 patch (tools/openfast/v5-orca-jacobian.patch): the same pitch decay with the
            # plugin on v5.0.0, loose and tight coupling, against v3.5.5's (the same plugin and
            # ElastoDyn model: within 1 % in period and amplitudes)
            exe5 = openfast_binary("v5.0.0")
            if not exe5.exists():
                print(f"openfast_coupling: v5 check skipped (no patched v5.0.0 build at {exe5}; "
                      "bash tools/openfast/build.sh v5.0.0 makes one)")
                continue
            ch, _ = run_case(exe, a.out, "hydrofmu", "decay_pitch", decay_len["decay_pitch"], plugin)
            ref = decay_stats(ch["Time"], ch["PtfmPitch"])
            res = {"v3.5.5": ref}
            for coupling in (1, 3):
                ch, wall = run_case(exe5, a.out, "hydrofmu", "decay_pitch", decay_len["decay_pitch"], plugin,
                                    ["--format", "v5", "--coupling", str(coupling)], f"_v5_c{coupling}")
                got = decay_stats(ch["Time"], ch["PtfmPitch"])
                res[f"v5.0.0 ModCoupling {coupling}"] = got
                dp = abs(got[0] - ref[0]) / ref[0]
                dk = max(abs(x - y) / abs(y) for x, y in zip(got[1], ref[1]))
                print(f"v5.0.0 (patched), ModCoupling {coupling}: pitch period {got[0]:.2f} s vs {ref[0]:.2f} s on "
                      f"v3.5.5 ({100 * dp:.2f} %), amplitudes {[round(x, 4) for x in got[1]]} ({100 * dk:.2f} %), wall {wall:.1f} s")
                if not (dp <= 0.01 and dk <= 0.01):
                    failures.append(f"v5 ModCoupling {coupling}: pitch decay differs from v3.5.5's ({100 * dp:.2f} %, {100 * dk:.2f} %)")
            summary["cases"][case] = res
        elif case == "table5":
            tmax, keep = (2550.0, 300 * 7.5) if a.full else (800.0, 500.0)
            omega = 2 * math.pi / 7.5
            res = {}
            for platform in ("hydrodyn", "hydrofmu"):
                ch, wall = run_case(exe, a.out, platform, case, tmax, plugin)
                t = ch["Time"]
                sel = t >= t[-1] - keep
                res[platform] = {k: harmonic(t[sel], v[sel], omega) for k, v in channels(ch).items()}
                res[platform]["wall"] = wall
            for k, (hc, _) in TABLE5.items():
                (m_hd, a_hd), (m_hf, a_hf) = res["hydrodyn"][k], res["hydrofmu"][k]
                print(f"table5 {k}: HydroFMU M {m_hf:.3f} A {a_hf:.4f} | HydroDyn+MoorDyn M {m_hd:.3f} A {a_hd:.4f} "
                      f"| SEAHOWL-HC M {hc[0]:.3f} A {hc[1]:.4f}")
                for which, name in ((0, "mean"), (1, "amplitude")):
                    v_hf, v_hd = res["hydrofmu"][k][which], res["hydrodyn"][k][which]
                    if in_table5(k, which, v_hd) and not in_table5(k, which, v_hf):
                        failures.append(f"table5 {k}: HydroFMU's {name} {v_hf:.4f} outside Table V's widened range "
                                        f"(HydroDyn+MoorDyn's {v_hd:.4f} is inside)")
                tm, ta = TOL[k]
                if abs(m_hf - m_hd) > tm:
                    failures.append(f"table5 {k}: mean {m_hf:.3f} vs {m_hd:.3f} (> {tm})")
                if abs(a_hf - a_hd) > ta:
                    failures.append(f"table5 {k}: amplitude {a_hf:.4f} vs {a_hd:.4f} (> {ta})")
            print(f"table5: wall {res['hydrofmu']['wall']:.1f} s (HydroFMU) vs {res['hydrodyn']['wall']:.1f} s "
                  f"(HydroDyn+MoorDyn) for {tmax:.0f} s")
            summary["cases"][case] = res
    if a.timing:
        # interleaved, so that whatever else loads the machine falls on both alike
        walls = {"hydrodyn": [], "hydrofmu": []}
        for k in range(a.timing):
            for platform in walls:
                walls[platform].append(run_case(exe, a.out, platform, "table5", 1000.0, plugin, tag=f"_timing{k}")[1])
        walls = {p: sorted(w) for p, w in walls.items()}
        med = {p: w[len(w) // 2] for p, w in walls.items()}
        print(f"timing, 1000 s of the Table V case, median of {a.timing}: HydroFMU {med['hydrofmu']:.1f} s, "
              f"HydroDyn+MoorDyn {med['hydrodyn']:.1f} s")
        summary["timing"] = walls
    (a.out / "summary.json").write_text(json.dumps(summary, indent=1))
    if failures:
        print("openfast_coupling: FAILED\n  " + "\n  ".join(failures))
        return 1
    print(f"openfast_coupling: passed ({a.out / 'summary.json'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
