"""Shared fixtures of the hydrofmu package's tests (python/tests, run by .ci/test.sh).

- ``root``: the repository; ``cli``: the ``hydrofmu`` command of the same build as the
  installed package (``$HYDROFMU_BIN``, default ``target/debug/hydrofmu``, what .ci/test.sh
  builds); ``ref``: the reference data folder ``$HYDRO_REFERENCE_DIR`` (default
  ``../shared/reference``): a test that needs it says so in one line and is skipped without it.
"""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    exe = Path(os.environ.get("HYDROFMU_BIN", ROOT / "target" / "debug" / "hydrofmu"))
    if not exe.is_file():
        pytest.fail(f"the hydrofmu command {exe} is missing: cargo build -p hydrofmu-host")
    return exe


@pytest.fixture(scope="session")
def ref() -> Path:
    d = Path(os.environ.get("HYDRO_REFERENCE_DIR", ROOT.parent / "shared" / "reference"))
    if not d.is_dir():
        pytest.skip(f"reference data folder {d} missing (HYDRO_REFERENCE_DIR)")
    return d


def run_cli(cli: Path, *args) -> subprocess.CompletedProcess:
    """The command's result, with its output as text."""
    return subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)


def cli_error(cli: Path, *args) -> str:
    """The message the command prints after ``error: `` (it must fail)."""
    r = run_cli(cli, *args)
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("error: ")]
    assert lines, r.stderr
    return r.stderr[r.stderr.index("error: ") + len("error: ") :].rstrip("\n")
