"""Case files: load, inspect, check and run them, package FMUs."""

from __future__ import annotations

import copy
import os
import tomllib
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from . import _core
from ._units import column_units

#: The sections a case file may have (host/src/case.rs, `Case`).
SECTIONS = (
    "simulation", "hydro", "waves", "bodies", "joints", "ptos", "environment", "seabed",
    "line_types", "lines", "statics", "members", "beams", "wind", "rotor", "controller",
    "output",
)


class Section(Mapping):
    """A table of the case file, read-only: its keys as attributes and as items.

    Only the keys the file (or dict) gives; the defaults are in the README's case-file block.
    """

    def __init__(self, data: dict[str, Any], where: str) -> None:
        self._data = data
        self._where = where

    def __getattr__(self, key: str) -> Any:
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            return self[key]
        except KeyError:
            raise AttributeError(
                f"{self._where} has no key {key!r} (keys given: {', '.join(self._data) or 'none'})"
            ) from None

    def __getitem__(self, key: str) -> Any:
        return _wrap(self._data[key], f"{self._where}.{key}")

    def __iter__(self):
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"Section({self._where}: {self._data!r})"


def _wrap(v: Any, where: str) -> Any:
    if isinstance(v, dict):
        return Section(v, where)
    if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
        return [Section(x, f"{where}[{i}]") for i, x in enumerate(v)]
    return v


class Case:
    """A parsed and validated case (as ``hydrofmu check`` loads it).

    Make one with :meth:`from_toml` or :meth:`from_dict`. Its sections are attributes
    (``case.simulation.dt``, ``case.bodies[0].mass``; a section the case does not give is
    ``None``); :meth:`to_dict` gives a copy of the whole to change and load again with
    :meth:`from_dict`. A Case is immutable and may be run from several threads at once.
    """

    def __init__(self, loaded: _core.LoadedCase) -> None:
        self._loaded = loaded
        self._data = tomllib.loads(loaded.text)

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Case:
        """Loads the case file ``path``; its relative paths resolve against its folder.

        Raises :class:`hydrofmu.CaseError` with the message of ``hydrofmu check``.
        """
        return cls(_core.LoadedCase.load(os.fspath(path)))

    @classmethod
    def from_dict(
        cls,
        d: Mapping[str, Any],
        *,
        base_dir: str | os.PathLike[str] | None = None,
        name: str = "case",
    ) -> Case:
        """A case from a dict with the case file's keys (``{"simulation": {"dt": 0.01, ...}}``).

        The dict is written as TOML (a ``None`` value leaves its key out; NumPy values are
        taken through ``tolist()``) and parsed as the file ``<base_dir>/<name>.toml`` would be:
        its relative paths resolve against ``base_dir`` (default: the current directory), and
        ``name`` names the outputs. Raises :class:`hydrofmu.CaseError` (the messages name that
        path and the key).
        """
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        text = _core.LoadedCase.toml_text(dict(d))
        return cls(_core.LoadedCase.parse(text, os.fspath(base / f"{name}.toml")))

    def __getattr__(self, key: str) -> Any:
        if key.startswith("_"):
            raise AttributeError(key)
        if key in self._data:
            return _wrap(self._data[key], f"[{key}]")
        if key in SECTIONS:
            return None
        raise AttributeError(f"a case has no section {key!r} (sections: {', '.join(SECTIONS)})")

    def __getitem__(self, key: str) -> Any:
        return _wrap(self._data[key], f"[{key}]")

    def __repr__(self) -> str:
        return f"Case({self.name!r}, path={str(self.path)!r})"

    @property
    def name(self) -> str:
        """The case name (the file stem): names the output files."""
        return self._loaded.name

    @property
    def path(self) -> Path:
        """The case file (or, from a dict, the path it stands for)."""
        return Path(self._loaded.path)

    @property
    def text(self) -> str:
        """The case's TOML text."""
        return self._loaded.text

    def to_dict(self) -> dict[str, Any]:
        """A deep copy of the case's keys, as given (no defaults filled in)."""
        return copy.deepcopy(self._data)

    def replace(self, changes: Mapping[str, Any]) -> Case:
        """A new, validated case with the dotted keys of ``changes`` set; this one is unchanged.

        Keys as in a sweep's grid: tables by name, arrays of tables by 0-based index
        (``{"waves.period": 8.0, "ptos.0.damping": 2e5}``); missing tables are created, array
        entries must exist; an int over a float of the case is written as that float. The values
        are set by the code that sets a ``hydrofmu sweep`` point's (``grid::set``) and the case
        is parsed again, so ``case.replace({"waves.period": T})`` is the sweep's point of period
        ``T``. Raises :class:`hydrofmu.CaseError` naming the key (an index out of range, a value
        of the wrong type, an unknown key).
        """
        if not isinstance(changes, Mapping):
            raise _core.CaseError(
                f"Case.replace: expected a mapping of dotted keys to values, not a "
                f"{type(changes).__name__}"
            )
        items = []
        for key, value in changes.items():
            if not isinstance(key, str):
                raise _core.CaseError(f"Case.replace: the key {key!r} is not a string")
            items.append((key, value))
        return Case(self._loaded.replace(items))

    def statistics(
        self, result: xr.Dataset, stats: Any, *, transient: float = 50.0
    ) -> dict[str, float]:
        """The statistics ``stats`` (``"COLUMN:STAT"`` strings) of ``result``, this case's
        :meth:`run`, as :func:`hydrofmu.sweep` takes them of a point's run (the same code: equal
        bit for bit to the sweep's row of this case). Over t ≥ the wave ramp + ``transient`` s;
        ``amplitude`` and ``phase`` at the regular wave's frequency. Returns ``{"COLUMN:STAT":
        value}``; raises :class:`hydrofmu.CaseError` for a malformed request and
        :class:`hydrofmu.HydroFmuError` for a column the result lacks or an empty window.
        """
        if isinstance(stats, str):
            stats = [stats]
        stats = list(stats)
        columns = ["time", *result.data_vars]
        table = np.stack([result["time"].values, *(result[v].values for v in result.data_vars)])
        raw = np.ascontiguousarray(table, dtype=np.float64).tobytes()
        values = self._loaded.statistics(
            columns, raw, table.shape[1], stats, float(transient)
        )
        names = [f"{c.strip()}:{s.strip()}" for c, s in (x.rsplit(":", 1) for x in stats)]
        return dict(zip(names, values))

    def check(self) -> list[str]:
        """``hydrofmu check``: builds the system without running it (reads the BEM file,
        checks the bodies against it, the joints at t = 0). Returns the warnings (also issued
        as :class:`UserWarning`); raises :class:`hydrofmu.HydroFmuError`."""
        found = self._loaded.check()
        for w in found:
            warnings.warn(w, stacklevel=2)
        return found

    def run(self) -> xr.Dataset:
        """Runs the case in memory and returns its time series.

        One data variable per output column of the CSV (same names; ``time`` the coordinate),
        each with its ``units`` attribute. The dataset's attributes: ``case_name``, ``case`` (the
        TOML text), ``newton_iterations``, ``run_seconds`` (wall time inside the solver) and
        ``warnings``. Nothing is written to disk. The GIL is released while the case runs; Ctrl-C
        stops it at its next time step and raises KeyboardInterrupt (in the main thread, where
        Python sees signals). Raises :class:`hydrofmu.HydroFmuError` with the message of
        ``hydrofmu run``.
        """
        columns, raw, n_rows, found, iterations, seconds = self._loaded.run()
        for w in found:
            warnings.warn(w, stacklevel=2)
        return _recording(self, columns, raw, n_rows, found, iterations, seconds)

    def run_to(self, out: str | os.PathLike[str]) -> dict[str, Any]:
        """``hydrofmu run CASE --out OUT --quiet``: writes ``OUT/<name>.csv``, ``.h5`` and the
        plots. Returns the summary: the files (``csv``, ``h5``, ``png``, ...), ``steps``,
        ``newton_iterations``, ``wall_seconds``, ``warnings``. Ctrl-C stops the run at its next
        step (the files keep the rows so far, marked incomplete, as the command's do) and raises
        KeyboardInterrupt."""
        return self._loaded.run_to(os.fspath(out))


def _recording(case, columns, raw, n_rows, found, iterations, seconds) -> xr.Dataset:
    # one column after the other in a bytearray: the columns are writable views, no copy
    table = np.frombuffer(raw, dtype=np.float64).reshape(len(columns), n_rows)
    units = column_units(columns, case._data)
    data_vars = {
        c: ("time", table[i], {"units": units[c]}) for i, c in enumerate(columns) if i > 0
    }
    attrs = {
        "case_name": case.name,
        "case": case.text,
        "newton_iterations": iterations,
        "run_seconds": seconds,
        "warnings": "\n".join(found),
    }
    coords = {"time": ("time", table[0], {"units": "s"})}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def package_fmu(bem: str | os.PathLike[str], out: str | os.PathLike[str]) -> Path:
    """``hydrofmu fmu BEM -o OUT``: packages the coefficient file ``bem`` as an FMI 2.0
    co-simulation FMU ``out``. Returns ``out``.

    The FMU binary is ``$HYDROFMU_CDYLIB``, which the package sets to the ``libhydrofmu.so``
    inside the wheel. Raises :class:`hydrofmu.HydroFmuError`.
    """
    if not os.environ.get("HYDROFMU_CDYLIB"):
        raise _core.HydroFmuError(
            "the FMU binary libhydrofmu.so is not in this installation of the package; build it "
            "with `cargo build -p hydrofmu` and set HYDROFMU_CDYLIB to it, or install the "
            "package with the project's set-up (README, \"Python\")"
        )
    _core.package_fmu(os.fspath(bem), os.fspath(out))
    return Path(out)
