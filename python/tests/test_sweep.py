"""hydrofmu.sweep, Case.replace and Ctrl-C (python/hydrofmu/_sweep.py, python/src/sweep.rs,
python/src/stop.rs).

References: (1) ``hydrofmu sweep`` of the same build on the same case file: the table's
statistics bit for bit (its CSV prints 17 significant digits, which read back to the same f64)
and its error messages exactly, since both build the points with grid::set and the case
parser and run them through sweep::run_stats; (2) the single runs of case files written with
each period, through Case.run and Case.statistics (bit for bit), and the harmonic fit by NumPy's
least squares (1e-9: another solver of the same normal equations); (3) the local sweep for the
Dask sweep on a LocalCluster of 2 worker processes (bit for bit: the same code from the same
case text), also when workers die mid-sweep.

The sphere of tests/sweep.rs (resources/cases/sphere_regular_1.toml, its PTO) over the periods
of the 10 IEA OES Task 10 regular waves, 100 s at dt 0.01 (not 200 s: the statistics window
50–100 s holds 4.5 or more periods, and the whole file stays well under a minute).
"""

import csv
import os
import re
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest
from dask.distributed import Client, LocalCluster, WorkerPlugin  # the set-up installs dask

import hydrofmu
from conftest import cli_error, run_cli

STATS = ["sphere.z:amplitude", "sphere.z:phase", "pto.power:mean"]
DURATION = 100.0
SRC_PERIOD = "period = 3.000000000563211"


def task10_periods(root):
    """The periods of the 10 Task 10 regular-wave cases, as the files write them."""
    out = []
    for k in range(1, 11):
        text = (root / f"resources/cases/sphere_regular_{k}.toml").read_text()
        line = next(ln for ln in text.splitlines() if ln.startswith("period = "))
        out.append(float(line[len("period = "):]))
    return out


def write_case(root, folder, name, period=None, duration=DURATION):
    """sphere_regular_1.toml for ``duration`` s with its coefficient path absolute; ``period``
    written into the text when given (a single run's case file)."""
    text = (root / "resources/cases/sphere_regular_1.toml").read_text()
    text = text.replace('bem = "../bem/sphere.h5"', f'bem = "{root / "resources/bem/sphere.h5"}"')
    text = text.replace("duration = 600.0", f"duration = {duration!r}")
    if period is not None:
        assert SRC_PERIOD in text
        text = text.replace(SRC_PERIOD, f"period = {period!r}")
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.int64)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("sweep")


@pytest.fixture(scope="module")
def case_file(root, sweep_dir):
    return write_case(root, sweep_dir, "sphere")


@pytest.fixture(scope="module")
def periods(root):
    return task10_periods(root)


@pytest.fixture(scope="module")
def local(case_file, periods):
    """The local sweep (both cores) and its wall time."""
    t0 = time.perf_counter()
    table = hydrofmu.sweep(case_file, {"waves.period": periods}, STATS, jobs=2)
    return table, time.perf_counter() - t0


def test_local_sweep_equals_the_cli(cli, case_file, periods, local, sweep_dir):
    """The table's columns, values and statistics are the command's, bit for bit; its CSV is
    the command's but for the wall times."""
    table, _ = local
    out = sweep_dir / "cli"
    args = ["sweep", case_file, "--vary", "waves.period=" + ",".join(map(repr, periods)),
            "-o", out, "--quiet"]
    for s in STATS:
        args += ["--stat", s]
    r = run_cli(cli, *args)
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(out / "sphere_sweep.csv")
    assert list(table.columns) == header == ["run", "waves.period", *STATS, "status", "seconds"]
    assert len(rows) == len(table) == 10
    assert list(table["status"]) == ["ok"] * 10
    assert list(table["run"]) == list(range(10))
    np.testing.assert_array_equal(bits(table["waves.period"]), bits(periods))
    for j, s in enumerate(STATS, start=2):
        cli_values = [float(row[j]) for row in rows]
        np.testing.assert_array_equal(bits(table[s]), bits(cli_values), err_msg=s)
    ours = hydrofmu.write_sweep_csv(table, sweep_dir / "ours.csv")
    strip = lambda lines: [ln.rsplit(",", 1)[0] for ln in lines]  # noqa: E731 (seconds)
    assert strip(ours.read_text().splitlines()) == strip(
        (out / "sphere_sweep.csv").read_text().splitlines()
    )
    # the sphere responds: heave amplitude per wave amplitude between 0.05 and 2
    rao = table["sphere.z:amplitude"] / (0.354 / 2)
    assert ((rao > 0.05) & (rao < 2.0)).all(), rao


def test_local_sweep_equals_single_runs(root, periods, local, sweep_dir):
    """Each row equals the statistics of the single run of a case file written with that period
    (Case.run, Case.statistics: bit for bit), and NumPy's least-squares fit of that run to 1e-9."""
    table, _ = local
    for k, p in enumerate(periods):
        case = hydrofmu.Case.from_toml(write_case(root, sweep_dir, f"single_{k}", period=p))
        ds = case.run()
        single = case.statistics(ds, STATS)
        for s in STATS:
            assert bits(single[s]) == bits(table[s][k]), (p, s, single[s], table[s][k])
        # the harmonic fit, independently: z ≈ c + a cos ωt + b sin ωt over t ≥ 50 s
        t, z = ds["time"].values, ds["sphere.z"].values
        w, keep = 2 * np.pi / p, t >= 50.0
        basis = np.stack([np.ones(keep.sum()), np.cos(w * t[keep]), np.sin(w * t[keep])], 1)
        _, a, b = np.linalg.lstsq(basis, z[keep], rcond=None)[0]
        assert abs(np.hypot(a, b) / table["sphere.z:amplitude"][k] - 1) < 1e-9
        assert abs(np.degrees(np.arctan2(-b, a)) - table["sphere.z:phase"][k]) < 1e-7
        power = ds["pto.power"].values[keep].mean()
        assert abs(power / table["pto.power:mean"][k] - 1) < 1e-9


def test_range_syntax_and_two_axes_equal_the_cli(cli, case_file, sweep_dir):
    """A --vary range string and a list of ints on a second axis (the product, first slowest;
    ints shown as the command shows them), a 10 s transient, against the command."""
    case = hydrofmu.Case.from_toml(case_file).replace({"simulation.duration": 30.0})
    table = hydrofmu.sweep(case, {"waves.period": "4:6:1", "ptos.0.damping": [100000, 400000]},
                           ["sphere.z:amplitude", "pto.power:mean"], transient=10.0)
    short = sweep_dir / "short.toml"
    short.write_text(case.text)
    r = run_cli(cli, "sweep", short, "--vary", "waves.period=4:6:1",
                "--vary", "ptos.0.damping=100000,400000", "--stat", "sphere.z:amplitude",
                "--stat", "pto.power:mean", "--transient", "10", "-o", sweep_dir / "two",
                "--quiet")
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(sweep_dir / "two/short_sweep.csv")
    assert list(table.columns) == header
    assert [row[1:3] for row in rows] == [
        ["4.0", "100000"], ["4.0", "400000"], ["5.0", "100000"], ["5.0", "400000"],
        ["6.0", "100000"], ["6.0", "400000"],
    ]
    assert list(table["ptos.0.damping"]) == [100000, 400000] * 3
    for j, s in [(3, "sphere.z:amplitude"), (4, "pto.power:mean")]:
        np.testing.assert_array_equal(bits(table[s]), bits([float(row[j]) for row in rows]))
    strip = lambda text: [ln.rsplit(",", 1)[0] for ln in text.splitlines()]  # noqa: E731
    assert strip(hydrofmu._sweep.sweep_csv(table)) == strip(
        (sweep_dir / "two/short_sweep.csv").read_text())
    # more damping, less motion
    amp = table["sphere.z:amplitude"].to_numpy().reshape(3, 2)
    assert (amp[:, 1] < amp[:, 0]).all(), amp


def test_bad_input_is_refused_with_the_cli_message(cli, case_file, sweep_dir):
    """Unknown key, zero step, wrong type, an index out of range, an unknown statistic: the
    CaseError carries the command's message, before anything runs (each of the case's runs
    would take about 25 s)."""
    long_case = hydrofmu.Case.from_toml(case_file).replace({"simulation.duration": 20000.0})
    long_file = sweep_dir / "long.toml"
    long_file.write_text(long_case.text)
    cases = [
        ({"waves.perod": [3.0, 4.0]}, STATS, ["--vary", "waves.perod=3.0,4.0"], "perod"),
        ({"waves.period": "4:16:0"}, STATS, ["--vary", "waves.period=4:16:0"], "step 0"),
        ({"waves.period": [3.0, "fast"]}, STATS, ["--vary", "waves.period=3.0,fast"],
         "waves.period = fast"),
        ({"ptos.2.damping": [1.0]}, STATS, ["--vary", "ptos.2.damping=1.0"],
         "index 2 is out of range"),
        ({"waves.period": [3.0]}, ["sphere.z:amp"], ["--vary", "waves.period=3.0"],
         "unknown statistic"),
    ]
    for grid, stats, vary, words in cases:
        t0 = time.perf_counter()
        with pytest.raises(hydrofmu.CaseError) as e:
            hydrofmu.sweep(long_file, grid, stats)
        assert time.perf_counter() - t0 < 2.0, "a run started before the error"
        stat_args = [a for s in stats for a in ("--stat", s)]
        want = cli_error(cli, "sweep", long_file, *vary, *stat_args, "-o", sweep_dir / "bad")
        assert str(e.value) == want, (grid, str(e.value), want)
        assert words in str(e.value)
    # Python's own forms, named by key and expected form
    for grid, words in [
        ({"waves.period": 8.0}, 'grid["waves.period"]: expected a list of values or a string'),
        ({"waves..period": [1.0]}, "not a dotted case-file key"),
        ({"waves.period": []}, 'grid["waves.period"]: no values'),
        ({"waves.period": [object()]}, 'grid["waves.period"][0]: a object cannot be written'),
        ({}, "grid: no axes"),
    ]:
        with pytest.raises(hydrofmu.CaseError, match=re.escape(words)):
            hydrofmu.sweep(long_file, grid, STATS)
    with pytest.raises(hydrofmu.CaseError, match="transient=-1: expected seconds ≥ 0"):
        hydrofmu.sweep(long_file, {"waves.period": [3.0]}, STATS, transient=-1.0)
    with pytest.raises(hydrofmu.CaseError, match="no statistics"):
        hydrofmu.sweep(long_file, {"waves.period": [3.0]}, [])


def test_failed_run_is_a_row(case_file):
    """A run whose statistics window is empty (20 s, t ≥ 50 s) is a row with the command's
    error and a warning naming it; the other row is kept."""
    failed = r"run 1 \(simulation\.duration = 20\.0\) failed: .*0 samples"
    with pytest.warns(UserWarning, match=failed):
        table = hydrofmu.sweep(case_file, {"simulation.duration": [60.0, 20.0]}, STATS)
    assert table["status"][0] == "ok" and np.isfinite(table["sphere.z:amplitude"][0])
    assert "0 samples" in table["status"][1] and np.isnan(table["sphere.z:amplitude"][1])
    assert ",,," in hydrofmu._sweep.sweep_csv(table).splitlines()[2]


def test_replace(case_file):
    """Case.replace sets dotted keys through grid::set into a new validated case (the sweep's
    point case), the original unchanged; bad keys are named."""
    case = hydrofmu.Case.from_toml(case_file)
    new = case.replace({"waves.period": 8, "ptos.0.damping": 2e5})
    assert new.waves.period == 8.0 and isinstance(new.waves.period, float)
    assert new.ptos[0].damping == 2e5 and new.path == case.path
    assert case.waves.period == 3.000000000563211 and case.ptos[0].damping == 398736.034
    plan = hydrofmu._core.SweepGrid.prepare(
        case._loaded, [("waves.period", [8]), ("ptos.0.damping", [2e5])], STATS, 50.0)
    assert plan.case(0).text == new.text
    for changes, words in [
        ({"ptos.3.damping": 1.0}, 'Case.replace["ptos.3.damping"]: index 3 is out of range'),
        ({"waves.perod": 1.0}, "perod"),
        ({"waves.period": "fast"}, "key `period` in [waves]: invalid type: string \"fast\""),
        ({"waves.period.x": 1.0}, 'Case.replace["waves.period.x"]: "waves.period" is not a table'),
        ({"": 1.0}, "not a dotted case-file key"),
    ]:
        with pytest.raises(hydrofmu.CaseError) as e:
            case.replace(changes)
        assert words in str(e.value), str(e.value)


def test_import_and_local_sweep_need_no_dask(case_file):
    """Dask is optional: with it made unimportable, hydrofmu imports and sweeps locally."""
    code = ("import sys; sys.modules['dask'] = sys.modules['distributed'] = None; "
            "import hydrofmu; print(hydrofmu.sweep(sys.argv[1], {'simulation.duration': [60.0]}, "
            "['sphere.z:mean'])['status'][0])")
    r = subprocess.run([sys.executable, "-c", code, str(case_file)], capture_output=True,
                       text=True)
    assert r.returncode == 0 and r.stdout == "ok\n", r.stderr


# --- Dask -----------------------------------------------------------------------------------

# A worker dies at most once per task here before Dask gives up on the task (KilledWorker):
# allowed-failures 1, so the test waits for two worker restarts, not four. worker-saturation 1:
# a single-threaded worker holds only the task it runs (default 1.1: two), so a death counts
# against that task alone.
DASK_CONFIG = {
    "distributed.scheduler.allowed-failures": 1,
    "distributed.scheduler.worker-saturation": 1.0,
}


@pytest.fixture(scope="module")
def dask_client():
    import dask

    with dask.config.set(DASK_CONFIG):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()


def test_dask_sweep_equals_local(dask_client, case_file, periods, local):
    """The LocalCluster's table (2 worker processes) equals the local one bit for bit but for
    the wall times."""
    table, local_seconds = local
    t0 = time.perf_counter()
    dask_table = hydrofmu.sweep(case_file, {"waves.period": periods}, STATS, client=dask_client)
    seconds = time.perf_counter() - t0
    print(f"10 runs: local {local_seconds:.2f} s, Dask LocalCluster {seconds:.2f} s")
    cols = [c for c in table.columns if c != "seconds"]
    pd.testing.assert_frame_equal(dask_table[cols], table[cols], check_exact=True)
    for s in STATS:
        np.testing.assert_array_equal(bits(dask_table[s]), bits(table[s]), err_msg=s)
    assert (dask_table["seconds"] > 0).all()


def test_dask_case_path_relative_to_the_caller(dask_client, root, monkeypatch, tmp_path):
    """A case loaded by a relative path runs on workers whose current directory is elsewhere
    (its BEM file "../bem/sphere.h5" found all the same), with the local table's values."""
    monkeypatch.chdir(root)
    case = hydrofmu.Case.from_toml("resources/cases/sphere_regular_1.toml").replace(
        {"simulation.duration": 30.0})
    assert not case.path.is_absolute()
    dask_client.run(os.chdir, str(tmp_path))
    assert set(dask_client.run(os.getcwd).values()) == {str(tmp_path)}
    grid, stats = {"waves.period": [4.0, 6.0]}, ["sphere.z:amplitude"]
    got = hydrofmu.sweep(case, grid, stats, transient=10.0, client=dask_client)
    want = hydrofmu.sweep(case, grid, stats, transient=10.0)
    assert list(got["status"]) == ["ok", "ok"], list(got["status"])
    np.testing.assert_array_equal(bits(got[stats[0]]), bits(want[stats[0]]))


class KillOnExecute(WorkerPlugin):
    """Test-only: kills its worker process (os._exit) as a sweep task starts executing: the runs
    in ``once`` on their first attempt, those in ``always`` on every attempt. Each kill is a
    line (the run) appended to the file ``log`` first, shared by all workers."""

    def __init__(self, log, once, always):
        self.log, self.once, self.always = log, set(once), set(always)

    def transition(self, key, start, finish, **kwargs):
        if finish != "executing" or not str(key).startswith("hydrofmu-sweep-"):
            return
        run = str(key).rsplit("-", 1)[-1]
        killed = open(self.log).read().split() if os.path.exists(self.log) else []
        if run in self.always or (run in self.once and run not in killed):
            with open(self.log, "a") as f:
                f.write(run + "\n")
            os._exit(1)


def test_dask_worker_deaths(dask_client, case_file, periods, local, tmp_path):
    """A worker dies running run 3 (once: Dask runs it again, the row is complete) and each
    worker that runs run 6 dies (twice, then KilledWorker: the row names it); every other row
    equals the local table's, nothing computed before a death lost."""
    table, _ = local
    log = tmp_path / "kills.log"
    dask_client.register_plugin(KillOnExecute(str(log), {"run3"}, {"run6"}), name="test-kill")
    try:
        t0 = time.perf_counter()
        point = re.escape(f"run 6 (waves.period = {periods[6]!r}) failed: KilledWorker")
        with pytest.warns(UserWarning, match=point):
            got = hydrofmu.sweep(case_file, {"waves.period": periods}, STATS, client=dask_client)
        seconds = time.perf_counter() - t0
    finally:
        dask_client.unregister_worker_plugin("test-kill")
    kills = log.read_text().split()
    print(f"10 runs, 3 worker deaths: {seconds:.2f} s; kills {kills}")
    assert sorted(kills) == ["run3", "run6", "run6"], kills
    assert got["status"][6].startswith("KilledWorker: ") and "-run6" in got["status"][6]
    assert got[STATS].iloc[6].isna().all()
    keep = [k for k in range(10) if k != 6]
    assert list(got["status"][keep]) == ["ok"] * 9
    for s in STATS:
        np.testing.assert_array_equal(bits(got[s][keep]), bits(table[s][keep]), err_msg=s)
    assert "KilledWorker" in hydrofmu._sweep.sweep_csv(got).splitlines()[7]
