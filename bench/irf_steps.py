"""The step-size table of README.md (issue 16): the 40 s sphere decay (resources/cases/sphere_decay.toml)
with the reference sphere coefficients carrying K(t) on 0.01, 0.015 (the file as it is) and
0.05 s, or none, each run on the steps 0.005, 0.01, 0.015, 0.025 and 0.1 s.

Per cell: the median over RUNS of the integrator's time (`hydrofmu run --timings`, "time steps"),
its ratio to the matched cell (the file's K(t) on the run's own step, or computed on it when no
file has that step) scaled by the step count, and the largest heave difference from that
matched run (same step, same output times) over the decay's first swing (1 m).

Usage: python3 bench/irf_steps.py HYDROFMU_EXE WORK_DIR [RUNS]   (bench/run.sh calls it)
"""
import csv
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

exe, work = sys.argv[1], Path(sys.argv[2])
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
ref = Path(os.environ["HYDRO_REFERENCE_DIR"]) / "bem/bemio/sphere_wamit.h5"
root = Path(__file__).resolve().parent.parent
work.mkdir(parents=True, exist_ok=True)

files = {"0.015": ref}
for s in ("0.01", "0.05"):
    files[s] = work / f"sphere_irf_{s}.h5"
    subprocess.run([exe, "bem", "convert", str(ref), "-o", str(files[s]), "--irf-dt", s], check=True, capture_output=True)
files["none"] = work / "sphere_irf_none.h5"
subprocess.run([exe, "bem", "convert", str(ref), "-o", str(files["none"]), "--no-irf"], check=True, capture_output=True)

steps = ["0.005", "0.01", "0.015", "0.025", "0.1"]
base = (root / "resources/cases/sphere_decay.toml").read_text()


def run(irf, dt):
    text = re.sub(r'bem = "[^"]*"', f'bem = "{files[irf]}"', base)
    text = re.sub(r"(?m)^dt = .*$", f"dt = {dt}", text)
    case = work / f"sd_{irf}_{dt}.toml"
    case.write_text(text)
    out = work / "out"
    times = []
    for _ in range(runs):
        r = subprocess.run([exe, "run", str(case), "--out", str(out), "--quiet", "--timings"], capture_output=True, text=True, check=True)
        m = re.search(r"time steps ([0-9.]+) ms", r.stderr)
        times.append(float(m.group(1)))
    with open(out / f"{case.stem}.csv") as f:
        rows = list(csv.reader(f))
    i = rows[0].index("sphere.z")
    z = [float(r[i]) for r in rows[1:]]
    return statistics.median(times), z


cells = {(irf, dt): run(irf, dt) for irf in files for dt in steps}
rows = ["| file's K(t) step \\ run step | " + " | ".join(f"{dt} s" for dt in steps) + " |", "|---|" + "---|" * len(steps)]
for irf in files:
    line = [f"{irf} s" if irf != "none" else "none (computed on the run's step)"]
    for dt in steps:
        matched = dt if dt in files else "none"
        t, z = cells[(irf, dt)]
        t0, z0 = cells[(matched, dt)]
        ratio = t / t0
        z_eq = z0[-1]
        swing = max(abs(v - z_eq) for v in z0)
        dz = max(abs(a - b) for a, b in zip(z, z0))
        line.append(f"{t:.1f} ms ({ratio:.2f}×; Δz {dz / swing:.0e})" if (irf, dt) != (matched, dt) else f"{t:.1f} ms (matched)")
    rows.append("| " + " | ".join(line) + " |")
print("\n".join(rows))
