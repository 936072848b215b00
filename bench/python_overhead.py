"""Per-run overhead of the Python API (hydrofmu.Case) against the hydrofmu command (issue 15).

    fmpy_tests/.venv/bin/python bench/python_overhead.py [--runs 30] [--cli target/debug/hydrofmu]

Runs the sphere decay (resources/cases/sphere_decay.toml, plot off) for a short record (0.1 s,
10 steps: the fixed costs) and the whole 40 s (4000 rows: the cost per row), and prints medians
over --runs runs of:
- CLI: ``hydrofmu run CASE --quiet --out DIR`` as a process (its start, the case load and the
  BEM file, the run, the CSV and HDF5 files);
- Python: ``Case.from_toml(CASE).run()`` in this process (the case load, the run in memory, the
  rows turned into an xarray Dataset);
- overhead: the Python call's wall time less the solver's own inside it (``run_seconds``: the
  build and the time loop), i.e. what the binding adds: the case load, tomllib for the attribute
  access, the GIL hand-over, the columns to NumPy and xarray.
Use the command of the build the installed package was made with (the set-up's: the dev
profile, target/debug/hydrofmu). A benchmark, not a test: it asserts nothing.
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import hydrofmu

ROOT = Path(__file__).resolve().parents[1]


def case_file(tmp: Path, duration: float) -> Path:
    d = hydrofmu.Case.from_toml(ROOT / "resources/cases/sphere_decay.toml").to_dict()
    d["simulation"]["duration"] = duration
    d["output"] = {"plot": False}
    d["hydro"]["bem"] = str(ROOT / "resources/bem/sphere.h5")
    path = tmp / f"sphere_{duration:g}s.toml"
    path.write_text(hydrofmu._core.LoadedCase.toml_text(d))
    return path


def median_ms(xs):
    return 1e3 * statistics.median(xs)


def bench(cli: Path, case: Path, out: Path, runs: int) -> tuple[float, float, float, float]:
    cmd = [str(cli), "run", str(case), "--quiet", "--out", str(out)]
    subprocess.run(cmd, check=True)  # warm the page cache
    hydrofmu.Case.from_toml(case).run()
    walls_cli, walls_py, overhead = [], [], []
    for _ in range(runs):  # interleaved, so drift hits both alike
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        walls_cli.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ds = hydrofmu.Case.from_toml(case).run()
        wall = time.perf_counter() - t0
        walls_py.append(wall)
        overhead.append(wall - ds.attrs["run_seconds"])
    warm = []
    for _ in range(runs):  # Python alone, back to back: no process in between to evict caches
        t0 = time.perf_counter()
        ds = hydrofmu.Case.from_toml(case).run()
        warm.append(time.perf_counter() - t0 - ds.attrs["run_seconds"])
    return median_ms(walls_cli), median_ms(walls_py), median_ms(overhead), median_ms(warm)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=30)
    p.add_argument("--cli", type=Path, default=ROOT / "target/debug/hydrofmu")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        print(f"{'case':<22} {'rows':>5} {'CLI':>10} {'Python':>10} {'overhead':>10} {'warm':>10}")
        for duration in (0.1, 40.0):
            case = case_file(tmp, duration)
            cli, py, over, warm = bench(a.cli, case, tmp / "out", a.runs)
            rows = round(duration / 0.01) + 1
            print(
                f"{case.name:<22} {rows:>5} {cli:>7.1f} ms {py:>7.1f} ms {over:>7.2f} ms "
                f"{warm:>7.2f} ms"
            )
    print(f"(medians of {a.runs} interleaved runs; CLI = {a.cli})", file=sys.stderr)


if __name__ == "__main__":
    main()
