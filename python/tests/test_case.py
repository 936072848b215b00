"""Case, run, check and package_fmu against the hydrofmu command (python/src/case.rs,
python/hydrofmu/_case.py).

Reference: the command of the same build. Case.run() must give the CSV of ``hydrofmu run`` of
the same case file, column for column and bit for bit (the CSV prints the shortest text that
reads back to the same f64, host/src/output.rs), since both run host's run loop on the same
parsed case; errors must carry the message the command prints after ``error: ``.
"""

import csv
import threading
import zipfile

import numpy as np
import pytest

import hydrofmu
from conftest import cli_error, run_cli

SHORT = {"simulation": {"duration": 2.0, "dt": 0.01}, "output": {"plot": False}}


def sphere_dict(root, **simulation):
    case = hydrofmu.Case.from_toml(root / "resources/cases/sphere_decay.toml").to_dict()
    case["simulation"].update(SHORT["simulation"] | simulation)
    case["output"] = dict(SHORT["output"])
    return case


def test_attribute_access(root):
    case = hydrofmu.Case.from_toml(root / "resources/cases/sphere_decay.toml")
    assert case.name == "sphere_decay"
    assert case.simulation.duration == 40.0 and case.simulation.dt == 0.01
    assert case.hydro.bem == "../bem/sphere.h5"
    assert case.bodies[0].name == "sphere" and case.bodies[0].mass == 261.8e3
    assert case.joints[0].axis == [0.0, 0.0, 1.0]
    assert case["waves"]["type"] == "still"
    assert case.lines is None  # a section the case does not give
    with pytest.raises(AttributeError, match="no key 'bogus'"):
        _ = case.simulation.bogus
    with pytest.raises(AttributeError, match="no section"):
        _ = case.bogus


def test_run_equals_the_cli_csv(root, cli, tmp_path):
    """The whole sphere decay (40 s, 4000 steps): every column equal to the CSV's."""
    path = root / "resources/cases/sphere_decay.toml"
    r = run_cli(cli, "run", path, "--quiet", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "sphere_decay.csv") as f:
        rows = list(csv.reader(f))
    header, table = rows[0], np.array(rows[1:], dtype=float)
    ds = hydrofmu.Case.from_toml(path).run()
    assert ["time", *ds.data_vars] == header
    np.testing.assert_array_equal(ds.time.values, table[:, 0])
    for i, name in enumerate(header[1:], 1):
        np.testing.assert_array_equal(ds[name].values, table[:, i], err_msg=name)
    assert ds.time.attrs["units"] == "s"
    assert ds["sphere.z"].attrs["units"] == "m"
    assert ds["sphere.wy"].attrs["units"] == "rad/s"
    assert ds["sphere.F_rad[3]"].attrs["units"] == "N"
    assert ds["sphere.F_hs[5]"].attrs["units"] == "N·m"
    assert ds["heave.Mz"].attrs["units"] == "N·m"
    assert all(ds[v].attrs["units"] for v in ds.data_vars), "a column without a unit"
    assert ds.attrs["case_name"] == "sphere_decay" and ds.attrs["newton_iterations"] > 0


def test_from_dict_equals_from_toml(root):
    """A dict with the file's keys (relative paths against base_dir) runs the same case."""
    d = sphere_dict(root)
    base = root / "resources/cases"
    a = hydrofmu.Case.from_dict(d, base_dir=base, name="short").run()
    b = hydrofmu.Case.from_dict(hydrofmu.Case.from_dict(d, base_dir=base).to_dict(),
                                base_dir=base).run()
    assert a.sizes["time"] == 201
    for v in a.data_vars:
        np.testing.assert_array_equal(a[v].values, b[v].values)
    # numpy values go in through tolist(); None leaves a key out
    d["bodies"][0]["initial_offset"] = np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0])
    d["bodies"][0]["cg"] = None
    c = hydrofmu.Case.from_dict(d, base_dir=base)
    assert c.bodies[0].initial_offset[2] == 0.5 and "cg" not in c.bodies[0]


def test_check(root):
    assert hydrofmu.Case.from_toml(root / "resources/cases/sphere_decay.toml").check() == []


def test_run_releases_the_gil(root):
    """While one thread runs a case, the other keeps running Python (it could not if the run
    held the GIL: the main thread would not get it back before the run ended)."""
    # 200 000 steps (≈ 0.5 s in the dev build), every 100th written
    d = sphere_dict(root, duration=2000.0)
    d["output"]["every"] = 100
    case = hydrofmu.Case.from_dict(d, base_dir=root / "resources/cases")
    done = []
    t = threading.Thread(target=lambda: done.append(case.run()))
    ticks = 0
    t.start()
    while t.is_alive():
        ticks += 1
        threading.Event().wait(0.001)
    t.join()
    assert done and done[0].sizes["time"] == 2001
    assert ticks > 10, f"the main thread ran {ticks} times during the run"


def test_threads_run_cases_in_parallel(root):
    """Two threads, two cases at once (run_in_memory keeps their files apart): each result
    equals the one run alone."""
    base = root / "resources/cases"
    cases = [hydrofmu.Case.from_dict(sphere_dict(root, dt=dt), base_dir=base) for dt in (0.01, 0.02)]
    alone = [c.run() for c in cases]
    out = [None, None]
    threads = [threading.Thread(target=lambda i=i: out.__setitem__(i, cases[i].run())) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, out):
        np.testing.assert_array_equal(a["sphere.z"].values, b["sphere.z"].values)


def test_unknown_key_raises_the_cli_message(root, cli, tmp_path):
    d = sphere_dict(root)
    d["simulation"]["duraton"] = 3.0
    path = tmp_path / "typo.toml"
    d["hydro"]["bem"] = str(root / "resources/bem/sphere.h5")
    path.write_text(_toml(d))
    with pytest.raises(hydrofmu.CaseError) as e:
        hydrofmu.Case.from_toml(path)
    msg = cli_error(cli, "check", path)
    assert str(e.value) == msg
    assert "duraton" in msg
    # the same dict: the message names the path the dict stands for
    with pytest.raises(hydrofmu.CaseError, match="duraton") as e2:
        hydrofmu.Case.from_dict(d, base_dir=tmp_path, name="typo")
    assert str(e2.value) == msg


def test_missing_files_raise_the_cli_message(root, cli, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(hydrofmu.CaseError) as e:
        hydrofmu.Case.from_toml(missing)
    assert str(e.value) == cli_error(cli, "check", missing)
    d = sphere_dict(root)
    d["hydro"]["bem"] = "no_such.h5"
    path = tmp_path / "nobem.toml"
    path.write_text(_toml(d))
    with pytest.raises(hydrofmu.CaseError) as e:
        hydrofmu.Case.from_toml(path)
    assert str(e.value) == cli_error(cli, "check", path)
    assert "no_such.h5" in str(e.value)


def _toml(d):
    from hydrofmu import _core

    return _core.LoadedCase.toml_text(d)


def test_bad_value_type_raises(root):
    d = sphere_dict(root)
    d["simulation"]["dt"] = object()
    with pytest.raises(hydrofmu.CaseError, match=r"simulation\.dt: a object"):
        hydrofmu.Case.from_dict(d)


def test_package_fmu_equals_the_cli(root, cli, tmp_path):
    """The same archive as ``hydrofmu fmu`` (members and modelDescription.xml; the binary is the
    wheel's copy of the same build's libhydrofmu.so)."""
    bem = root / "resources/bem/sphere.h5"
    a, b = tmp_path / "py.fmu", tmp_path / "cli.fmu"
    assert hydrofmu.package_fmu(bem, a) == a
    r = run_cli(cli, "fmu", bem, "-o", b)
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(a) as za, zipfile.ZipFile(b) as zb:
        assert za.namelist() == zb.namelist()
        assert za.read("modelDescription.xml") == zb.read("modelDescription.xml")
        assert za.read("resources/sphere.h5") == zb.read("resources/sphere.h5")


def test_package_fmu_error_raises_the_cli_message(root, cli, tmp_path):
    bem = tmp_path / "nope.h5"
    with pytest.raises(hydrofmu.HydroFmuError) as e:
        hydrofmu.package_fmu(bem, tmp_path / "x.fmu")
    assert str(e.value) == cli_error(cli, "fmu", bem, "-o", tmp_path / "x.fmu")
