"""HydroFMU from Python: coefficient files as xarray Datasets, case runs, FMUs.

- :func:`read_bem` reads any coefficient file the readers know (WEC-Sim BEMIO ``.h5``,
  Capytaine ``.nc``, WAMIT ``.out``) into an :class:`xarray.Dataset` with Capytaine's names;
  :func:`write_bemio` writes a Capytaine dataset as a BEMIO ``.h5``.
- :class:`Case` loads a case file (:meth:`Case.from_toml`) or a dict (:meth:`Case.from_dict`),
  gives its keys as attributes, checks it and runs it (:meth:`Case.run` returns the time series
  as an :class:`xarray.Dataset`; the GIL is released while it runs, so threads run cases in
  parallel).
- :meth:`Case.replace` gives a new case with dotted keys set (``{"waves.period": 8.0}``).
- :func:`sweep` runs a case over a grid of values (``hydrofmu sweep``'s grid, statistics and
  table, bit for bit) on local threads or, with a ``dask.distributed.Client``, on a Dask
  cluster, into a :class:`pandas.DataFrame`; :func:`write_sweep_csv` writes it as the command's
  CSV. Dask is optional: only a sweep given a client uses it.
- :func:`package_fmu` packages a coefficient file as an FMI 2.0 co-simulation FMU.

Every error is a :class:`HydroFmuError` (:class:`CaseError`, :class:`BemError`) whose message is
the one the ``hydrofmu`` command prints after ``error:``.

The FMU binary: the wheel built by the project's set-up carries ``libhydrofmu.so`` beside this
file; at import ``HYDROFMU_CDYLIB`` is set to it unless already set (the variable the ``hydrofmu``
command reads too), so :func:`package_fmu` and ``coupling = "fmu"`` runs find it.
"""

import os as _os
from pathlib import Path as _Path

from ._core import BemError, CaseError, HydroFmuError, __version__
from ._bem import read_bem, write_bemio
from ._case import Case, Section, package_fmu
from ._sweep import sweep, write_sweep_csv

_BUNDLED = _Path(__file__).with_name("libhydrofmu.so")
if _BUNDLED.is_file():
    _os.environ.setdefault("HYDROFMU_CDYLIB", str(_BUNDLED))

__all__ = [
    "BemError",
    "Case",
    "CaseError",
    "HydroFmuError",
    "Section",
    "__version__",
    "package_fmu",
    "read_bem",
    "sweep",
    "write_bemio",
    "write_sweep_csv",
]
