"""Fixtures of the HydroFMU fmpy suite.

Builds the FMU binary and the packager once per session (``cargo build --workspace``: the
whole workspace, as ``.ci/test.sh`` builds it, so that the features cargo unifies are the same
and the build is a no-op after it — ``-p hydrofmu -p hydrofmu-host`` resolved shared crates
without the Python module's features and recompiled them, 91 s in CI; skipped with
``HYDROFMU_NO_BUILD=1``), then packages one FMU per coefficient file with the CLI
``target/debug/hydrofmu fmu BEM_FILE -o OUT.fmu``.

Coefficient files (parametrized as ``bem``):
- ``project``: ``resources/bem/sphere.h5`` (the project's own Capytaine run);
- ``reference``: ``$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5`` (WAMIT, IEA OES Task 10).
A case whose file is absent skips with one line (the reference folder is absent in a user's fresh
clone; CI exports ``HYDRO_REFERENCE_DIR``).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from support import ROOT, reference_dir  # noqa: E402

CARGO_TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
HYDROFMU = CARGO_TARGET / "debug" / "hydrofmu"


def _bem_files():
    ref = reference_dir()
    return {
        "project": ROOT / "resources" / "bem" / "sphere.h5",
        "reference": (ref / "bem" / "bemio" / "sphere_wamit.h5") if ref else None,
    }


@pytest.fixture(scope="session")
def built():
    """Builds the cdylib and the CLI (once per session)."""
    if os.environ.get("HYDROFMU_NO_BUILD") != "1":
        r = subprocess.run(["cargo", "build", "--workspace"], cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            pytest.fail("cargo build --workspace failed:\n" + r.stderr[-4000:])
    assert HYDROFMU.is_file(), f"{HYDROFMU} missing after the build"
    return HYDROFMU


@pytest.fixture(scope="session")
def package(built, tmp_path_factory):
    """``package(bem_path) -> Path`` of the packaged .fmu (cached per file)."""
    out_dir = tmp_path_factory.mktemp("fmus")
    cache = {}

    def make(bem_path):
        bem_path = Path(bem_path)
        if bem_path not in cache:
            out = out_dir / (bem_path.stem + ".fmu")
            r = subprocess.run([str(built), "fmu", str(bem_path), "-o", str(out)], capture_output=True, text=True)
            assert r.returncode == 0 and out.is_file(), f"hydrofmu fmu {bem_path} failed ({r.returncode}): {r.stdout}{r.stderr}"
            cache[bem_path] = out
        return cache[bem_path]

    return make


@pytest.fixture(params=["project", "reference"])
def bem(request):
    """Path of a coefficient file (skips when it is absent)."""
    p = _bem_files()[request.param]
    if p is None:
        pytest.skip(f"reference data not found (set HYDRO_REFERENCE_DIR); {request.param} case skipped")
    if not p.is_file():
        pytest.skip(f"{p} not found; {request.param} case skipped")
    return p


@pytest.fixture
def fmu(bem, package):
    """The packaged .fmu of ``bem``."""
    return package(bem)


@pytest.fixture(scope="session")
def any_bem():
    """One available coefficient file (the project's, else the reference), for tests of the ABI."""
    for key in ("project", "reference"):
        p = _bem_files()[key]
        if p is not None and p.is_file():
            return p
    pytest.skip("no coefficient file available (resources/bem/sphere.h5 and the reference folder are both absent)")


@pytest.fixture(scope="session")
def any_fmu(any_bem, package):
    return package(any_bem)


@pytest.fixture
def unpacked(tmp_path):
    """``unpacked(fmu) -> Path``: a private extracted copy (tests may break its files)."""

    def make(fmu_path):
        d = tmp_path / ("unz_" + Path(fmu_path).stem)
        if d.exists():
            shutil.rmtree(d)
        shutil.unpack_archive(str(fmu_path), str(d), "zip")
        return d

    return make
