"""Static checks of the packaged FMU: fmpy's validator, fmu-manipulation-toolbox's checker, the
archive layout, and that the binary needs no libhdf5 (docs/contracts.md, "FMU contract")."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from support import Bemio


def test_validate_fmpy_no_problem(fmu):
    """fmpy 0.3's validate_fmu (XSD, structured names, ModelStructure, start values, units)."""
    assert validate_fmu(str(fmu)) == []


def test_validate_fmutool_check(fmu):
    """``fmutool -input X.fmu -check`` (fmu-manipulation-toolbox) reports compliance."""
    exe = Path(sys.executable).parent / "fmutool"
    cmd = [str(exe)] if exe.exists() else [shutil.which("fmutool") or "fmutool"]
    r = subprocess.run(cmd + ["-input", str(fmu), "-check"], capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "compliant with FMI-2.0" in out and "No semantic error" in out, out
    assert "ERROR" not in out, out


def test_validate_archive_layout_and_variables(fmu, bem):
    """modelDescription.xml + binaries/linux64/hydrofmu.so + resources/<bem file>; N bodies from
    the file; the contract's names and start values (position = cg)."""
    with zipfile.ZipFile(fmu) as z:
        names = sorted(z.namelist())
        assert names == sorted(["modelDescription.xml", "binaries/linux64/hydrofmu.so", f"resources/{bem.name}"])
        assert z.read(f"resources/{bem.name}") == bem.read_bytes()
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0" and md.variableNamingConvention == "structured"
    cs = md.coSimulation
    assert cs.modelIdentifier == "hydrofmu"
    for flag in ("canHandleVariableCommunicationStepSize", "canGetAndSetFMUstate", "canSerializeFMUstate", "providesDirectionalDerivative", "canNotUseMemoryManagementFunctions"):
        assert getattr(cs, flag) is True, flag
    assert cs.needsExecutionTool is False and cs.canBeInstantiatedOnlyOncePerProcess is False
    v = {x.name: x for x in md.modelVariables}
    cg = Bemio(bem).cg
    for k in range(3):
        assert float(v[f"body[1].position[{k + 1}]"].start) == pytest.approx(cg[k], abs=0)
    assert "body[2].position[1]" not in v, "one body in the sphere file"
    assert v["bem_file"].start == bem.name
    assert v["wave.type"].start == "0"
    am = [u for u in md.outputs if u.variable.name.startswith("added_mass")]
    assert len(am) == 36 and all(u.dependencies == [] for u in am)
    f = [u for u in md.outputs if u.variable.name == "body[1].force[3]"][0]
    assert {d.name for d in f.dependencies} >= {"body[1].position[3]", "body[1].velocity[3]"}
    assert md.defaultExperiment.stepSize == "0.01" or float(md.defaultExperiment.stepSize) == 0.01


def test_validate_binary_needs_no_libhdf5(fmu, tmp_path):
    """ldd of the packaged .so lists only the C runtime (HDF5 is linked statically)."""
    with zipfile.ZipFile(fmu) as z:
        z.extract("binaries/linux64/hydrofmu.so", tmp_path)
    r = subprocess.run(["ldd", str(tmp_path / "binaries/linux64/hydrofmu.so")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    libs = [line.split()[0] for line in r.stdout.splitlines() if line.strip()]
    allowed = ("linux-vdso", "libc.so", "libm.so", "libgcc_s.so", "ld-linux", "/lib64/ld-linux", "libpthread.so", "libdl.so", "librt.so")
    bad = [l for l in libs if not l.startswith(allowed)]
    assert not bad, f"unexpected run-time dependencies: {bad}\n{r.stdout}"
    assert "hdf5" not in r.stdout


def test_validate_two_body_fmu(package):
    """One FMU per coefficient file, N from the file: the two-body RM3 file (2015 layout) gives
    body[1..2] variables and the full 12×12 A∞ with its body-to-body blocks; it validates."""
    from support import Slave, reference_dir

    import h5py
    import numpy as np

    ref = reference_dir()
    if ref is None:
        pytest.skip("reference data not found (set HYDRO_REFERENCE_DIR); two-body FMU skipped")
    bem = ref / "bem/bemio/rm3_layout2015.h5"
    fmu = package(bem)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    names = {v.name for v in md.modelVariables}
    # 17 parameters, wave.elevation, per body 40 drag parameters and 8 groups of 6, the 12×12 A∞
    assert len(md.modelVariables) == 17 + 1 + 2 * (40 + 48) + 144
    assert "body[2].force_radiation[6]" in names and "added_mass[12,12]" in names and "body[3].position[1]" not in names
    with h5py.File(bem, "r") as f:
        # the 2015 layout stores no rho; the reader then assumes 1000 kg/m³ (and warns)
        rho = float(np.ravel(f["simulation_parameters/rho"][()])[0]) if "rho" in f["simulation_parameters"] else 1000.0
        ainf = np.vstack([f[f"body{b}/hydro_coeffs/added_mass/inf_freq"][()] for b in (1, 2)]) * rho
    s = Slave(fmu).init()
    am = s.get([f"added_mass[{r},{c}]" for r in range(1, 13) for c in range(1, 13)]).reshape(12, 12)
    s.free()
    assert abs(ainf[2, 8]) > 1e3, "heave coupling block present in the file"
    assert np.allclose(am, ainf, rtol=1e-12, atol=1e-6)
