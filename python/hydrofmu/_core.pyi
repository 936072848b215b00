"""Type stubs of the extension module hydrofmu._core (python/src/). Use the package's API
(hydrofmu.read_bem, hydrofmu.Case, ...); this module is its Rust half."""

from os import PathLike
from typing import Any

__version__: str

class HydroFmuError(Exception):
    """An error of hydrofmu; its message is the one the `hydrofmu` command prints."""

class CaseError(HydroFmuError):
    """A case file (or dict) that does not load: names the file and the key or value."""

class BemError(HydroFmuError):
    """A coefficient file (or dataset) that cannot be read or written."""

def read_bem(path: str | PathLike[str]) -> dict[str, Any]:
    """The coefficient file's BemData as a dict of scalars, lists and f64 bytes (row-major):
    source, code, rho, g, water_depth (None = infinite), omega, headings, bodies (name, cg, cb,
    disp_vol, k_hs), added_mass and radiation_damping (Nω, 6N, 6N) [ω, force, motion],
    added_mass_inf (6N, 6N), excitation_re / excitation_im (excitation_shape = (6N, Nβ, Nω),
    e^{+iωt}), radiation_irf / excitation_irf ((t, k) or None), warnings."""

def write_bemio(
    numeric: list[tuple[str, list[str], list[int], bytes]],
    text: list[tuple[str, list[str], list[str]]],
    source: str,
    sidecar_dir: str | None,
    irf: bool,
    out: str,
) -> list[str]:
    """Writes the BEMIO .h5 `out` from Capytaine variables (name, dims, shape, f64 bytes) and
    text variables (name, dims, strings) through the Capytaine reader. Returns its warnings."""

def package_fmu(bem: str, out: str) -> None:
    """`hydrofmu fmu BEM -o OUT` (the binary from $HYDROFMU_CDYLIB)."""

# one run of a sweep: (statistics or None, the run's error or None, wall seconds)
PointResult = tuple[list[float] | None, str | None, float]

def sweep_csv(
    keys: list[str],
    stats: list[str],
    rows: list[tuple[list[Any], list[float] | None, str | None, float]],
) -> str:
    """The command's <case>_sweep.csv of a table: per run (its axis values, its statistics or
    None, its error or None, its wall seconds), in run order (Sweep::csv)."""

class StopFlag:
    """A request to stop runs at their next time step (Ctrl-C in a local sweep)."""

    def __init__(self) -> None: ...
    def set(self) -> None:
        """Asks every run holding the flag to stop."""
    def is_set(self) -> bool:
        """True once set."""

class SweepGrid:
    """`hydrofmu sweep`'s grid over a case, every point's case built and checked."""

    @staticmethod
    def prepare(
        case: LoadedCase, grid: list[tuple[str, Any]], stats: list[str], transient: float
    ) -> SweepGrid:
        """The grid of (key, values list or --vary text); raises CaseError as the command."""
    @property
    def keys(self) -> list[str]:
        """The axes' keys, first slowest."""
    @property
    def stats(self) -> list[str]:
        """The statistics, COLUMN:STAT."""
    @property
    def transient(self) -> float:
        """Seconds after the ramp before the statistics."""
    def __len__(self) -> int: ...
    def values(self, k: int) -> list[Any]:
        """Point k's value of each axis."""
    def case(self, k: int) -> LoadedCase:
        """Point k's case."""
    def run(self, k: int, stop: StopFlag | None = None) -> PointResult:
        """Runs point k (GIL released, Ctrl-C honoured)."""

class LoadedCase:
    """A parsed, validated case; immutable."""

    @staticmethod
    def load(path: str) -> LoadedCase:
        """Reads, parses and validates a case file."""
    @staticmethod
    def parse(text: str, path: str) -> LoadedCase:
        """Parses and validates TOML text as if read from `path`."""
    @staticmethod
    def toml_text(d: dict[str, Any]) -> str:
        """The dict written as TOML (None values left out)."""
    @property
    def path(self) -> str:
        """The case file's path."""
    @property
    def text(self) -> str:
        """The case text."""
    @property
    def name(self) -> str:
        """The case name (file stem)."""
    def check(self) -> list[str]:
        """Builds the system without running it; returns the warnings."""
    def run(self) -> tuple[list[str], bytearray, int, list[str], int, float]:
        """Runs in memory: (columns, the values as f64 column after column, number of rows,
        warnings, Newton iterations, wall seconds inside Rust)."""
    def run_to(self, out: str) -> dict[str, Any]:
        """Runs into the folder `out` (CSV, HDF5, plots); returns the summary."""
    def run_stats(
        self, stats: list[str], transient: float, stop: StopFlag | None = None
    ) -> PointResult:
        """One run's statistics, as a sweep's point."""
    def statistics(
        self, columns: list[str], data: bytes, n_rows: int, stats: list[str], transient: float
    ) -> list[float]:
        """The statistics of a recorded run (columns, f64 column after column)."""
    def replace(self, changes: list[tuple[str, Any]]) -> LoadedCase:
        """The case with the dotted keys set (grid::set) and parsed again."""
