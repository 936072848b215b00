"""Coefficient files as Capytaine-style xarray Datasets, and back to BEMIO."""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import xarray as xr

from . import _core

#: Capytaine's dof names, in HydroFMU's order within a body.
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


def dof_labels(names: list[str]) -> list[str]:
    """Capytaine's dof labels: ``Heave`` for one body, ``<body>__Heave`` for several.

    Bodies without a name, or sharing one, are called ``body1``, ``body2``, ... (1-based).
    """
    if len(names) == 1:
        return list(DOFS)
    if len(set(names)) < len(names) or not all(names):
        names = [f"body{i + 1}" for i in range(len(names))]
    return [f"{b}__{d}" for b in names for d in DOFS]


def _f64(raw: bytes, shape: tuple[int, ...]) -> np.ndarray:
    return np.frombuffer(raw, dtype=np.float64).reshape(shape).copy()


def read_bem(path: str | os.PathLike[str]) -> xr.Dataset:
    """Reads a coefficient file into a Dataset with Capytaine's names and conventions.

    Every format the ``hydrofmu`` readers know: WEC-Sim BEMIO ``.h5`` (every layout), Capytaine
    NetCDF ``.nc`` (with its ``Hydrostatics*.dat`` sidecars), WAMIT ``.out`` (with ``.1``,
    ``.3``, ``.hst`` beside it). The values are the Rust readers' (``hydrofmu bem info``),
    dimensional and SI, arranged as Capytaine 2.x arranges them:

    - ``added_mass``, ``radiation_damping`` (omega, radiating_dof, influenced_dof): the force on
      ``influenced_dof`` due to the motion of ``radiating_dof`` (kg, kg/s and their rotational
      analogues);
    - ``excitation_force`` (omega, wave_direction, influenced_dof), complex, per metre of wave
      amplitude, in Capytaine's e^{-iωt} convention (the conjugate of HydroFMU's e^{+iωt});
    - ``added_mass_inf`` (radiating_dof, influenced_dof): A∞ (not a Capytaine variable:
      Capytaine stores it as an ω = ∞ row);
    - ``hydrostatic_stiffness`` (influenced_dof, radiating_dof): the bodies' K_hs blocks;
    - per ``body``: ``rotation_center`` (the reference point, m), ``center_of_buoyancy``,
      ``disp_mass`` (ρV, kg), Capytaine 3's names;
    - coordinates ``omega`` (rad/s), ``period`` (s), ``wave_direction`` (rad), ``radiating_dof``
      and ``influenced_dof`` (``Heave`` or ``<body>__Heave``), scalars ``g``, ``rho``,
      ``water_depth`` (``inf`` for deep water);
    - ``radiation_irf`` (irf_time, radiating_dof, influenced_dof) and ``excitation_irf``
      (excitation_irf_time, wave_direction, influenced_dof), when the file has them;
    - attributes ``source``, ``code`` and ``warnings`` (the reader's, one per line).

    Raises :class:`hydrofmu.BemError` with the message of ``hydrofmu bem info``.
    """
    d = _core.read_bem(os.fspath(path))
    return _dataset(d)


def _dataset(d: dict[str, Any]) -> xr.Dataset:
    omega = _f64(d["omega"], (-1,))
    beta = _f64(d["headings"], (-1,))
    bodies = d["bodies"]
    nw, nb, n = len(omega), len(bodies), 6 * len(bodies)
    labels = dof_labels([b["name"] for b in bodies])
    rad_inf = ("radiating_dof", "influenced_dof")
    # HydroFMU: [w, force, motion] -> Capytaine: [w, radiating = motion, influenced = force]
    am = _f64(d["added_mass"], (nw, n, n)).transpose(0, 2, 1)
    rd = _f64(d["radiation_damping"], (nw, n, n)).transpose(0, 2, 1)
    ainf = _f64(d["added_mass_inf"], (n, n)).T
    shape = tuple(d["excitation_shape"])
    # HydroFMU: [force, heading, w], e^{+iωt} -> Capytaine: [w, heading, influenced], e^{-iωt}
    x = _f64(d["excitation_re"], shape) - 1j * _f64(d["excitation_im"], shape)
    khs = np.zeros((n, n))
    for i, b in enumerate(bodies):
        khs[6 * i : 6 * i + 6, 6 * i : 6 * i + 6] = _f64(b["k_hs"], (6, 6))
    names = [b["name"] or f"body{i + 1}" for i, b in enumerate(bodies)]
    nan3 = [np.nan] * 3
    data_vars: dict[str, Any] = {
        "added_mass": (("omega",) + rad_inf, am),
        "radiation_damping": (("omega",) + rad_inf, rd),
        "added_mass_inf": (rad_inf, ainf),
        "excitation_force": (
            ("omega", "wave_direction", "influenced_dof"),
            np.ascontiguousarray(x.transpose(2, 1, 0)),
        ),
        "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), khs),
        "rotation_center": (("body", "space_coordinate"), [b["cg"] for b in bodies]),
        "center_of_buoyancy": (
            ("body", "space_coordinate"),
            [b["cb"] if b["cb"] is not None else nan3 for b in bodies],
        ),
        "disp_mass": (("body",), [d["rho"] * b["disp_vol"] for b in bodies]),
    }
    coords: dict[str, Any] = {
        "omega": ("omega", omega, {"units": "rad/s"}),
        "period": ("omega", 2 * np.pi / omega, {"units": "s"}),
        "wave_direction": ("wave_direction", beta, {"units": "rad"}),
        "radiating_dof": ("radiating_dof", labels),
        "influenced_dof": ("influenced_dof", labels),
        "body": ("body", names),
        "space_coordinate": ("space_coordinate", ["x", "y", "z"]),
        "g": d["g"],
        "rho": d["rho"],
        "water_depth": np.inf if d["water_depth"] is None else d["water_depth"],
    }
    _irfs(d, data_vars, coords, n, nb, len(beta))
    attrs = {"source": d["source"], "code": d["code"], "warnings": "\n".join(d["warnings"])}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _irfs(d, data_vars, coords, n, nb, nbeta) -> None:
    """The impulse responses of the file, when it has them, Capytaine-arranged."""
    if d["radiation_irf"] is not None:
        t = _f64(d["radiation_irf"][0], (-1,))
        k = _f64(d["radiation_irf"][1], (len(t), n, n)).transpose(0, 2, 1)
        coords["irf_time"] = ("irf_time", t, {"units": "s"})
        data_vars["radiation_irf"] = (("irf_time", "radiating_dof", "influenced_dof"), k)
    if d["excitation_irf"] is not None:
        t = _f64(d["excitation_irf"][0], (-1,))
        k = _f64(d["excitation_irf"][1], (len(t), n, nbeta)).transpose(0, 2, 1)
        coords["excitation_irf_time"] = ("excitation_irf_time", t, {"units": "s"})
        data_vars["excitation_irf"] = (
            ("excitation_irf_time", "wave_direction", "influenced_dof"),
            k,
        )


# Variables read_bem adds that are no Capytaine input (write_bemio leaves them out).
_DERIVED = {"period", "added_mass_inf", "radiation_irf", "excitation_irf"}
_FREQUENCY_VARS = ("added_mass", "radiation_damping")
_EXCITATION_VARS = ("excitation_force", "diffraction_force", "Froude_Krylov_force")


def write_bemio(
    ds: xr.Dataset,
    path: str | os.PathLike[str],
    *,
    hydrostatics_dir: str | os.PathLike[str] | None = None,
    irf: bool = True,
) -> list[str]:
    """Writes a Capytaine dataset as a BEMIO ``.h5`` (the layout ``hydrofmu bem convert`` writes).

    ``ds`` is what Capytaine's ``assemble_dataset`` returns (complex variables) or what
    ``xarray.open_dataset`` gives of a saved one (a ``complex`` dimension), or a dataset of
    :func:`read_bem`. Its variables go through the Capytaine reader (the same conventions,
    checks and warnings as a ``.nc`` file): the body's reference point and volume come from
    ``rotation_center`` / ``center_of_mass`` and ``disp_mass`` when the dataset has them, else
    from the ``Hydrostatics*.dat`` / ``KH*.dat`` files in ``hydrostatics_dir`` (Capytaine's
    ``export_hydrostatics``), else (0, 0, 0) and no volume, with a warning. A∞ is the ω = ∞
    entry (or ``added_mass_inf``), else estimated, with a warning. ``irf``: the radiation and
    excitation impulse responses are computed and written (as ``hydrofmu bem convert``).

    Returns the reader's warnings. Raises :class:`hydrofmu.BemError`.
    """
    numeric, text = _variables(ds)
    source = ds.attrs.get("source") or "<xarray.Dataset>"
    sidecars = None if hydrostatics_dir is None else os.fspath(hydrostatics_dir)
    return _core.write_bemio(numeric, text, f"{source} (dataset)", sidecars, irf, os.fspath(path))


def _variables(ds: xr.Dataset) -> tuple[list, list]:
    """The dataset's variables as (name, dims, shape, f64 bytes) and (name, dims, strings)."""
    ds = _with_infinite_frequency(ds)
    numeric: list = []
    text: list = []
    split_complex = False
    for name, var in list(ds.coords.items()) + list(ds.data_vars.items()):
        name = str(name)
        if name in _DERIVED:
            continue
        dims = [str(x) for x in var.dims]
        values = var.values
        kind = values.dtype.kind
        if kind == "c":
            values = np.stack([values.real, values.imag])
            dims = ["complex"] + dims
            split_complex = True
        elif kind in "OUS":
            strings = [v.decode() if isinstance(v, bytes) else str(v) for v in values.ravel()]
            text.append((name, dims, strings))
            continue
        elif kind not in "fiub":
            continue
        a = np.array(values, dtype=np.float64, order="C")
        numeric.append((name, dims, list(a.shape), a.tobytes()))
    if split_complex and "complex" not in ds.coords:
        text.append(("complex", ["complex"], ["re", "im"]))
    return numeric, text


def _with_infinite_frequency(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with ``added_mass_inf`` as the ω = ∞ row Capytaine stores A∞ as, when it has the
    variable but no such row (a dataset of :func:`read_bem`); else ``ds``."""
    if "added_mass_inf" not in ds or "omega" not in ds.dims or np.isinf(ds.omega.values).any():
        return ds
    row: dict[str, Any] = {}
    am = ds["added_mass"]
    row["added_mass"] = ds["added_mass_inf"].transpose(*[d for d in am.dims if d != "omega"])
    row["radiation_damping"] = xr.zeros_like(row["added_mass"])
    for v in _EXCITATION_VARS:
        if v in ds:
            row[v] = xr.full_like(ds[v].isel(omega=0), np.nan)
    inf = xr.Dataset(row).expand_dims(omega=[np.inf])
    keep = [v for v in row if v in ds]
    extended = xr.concat([ds[keep].drop_vars("period", errors="ignore"), inf], dim="omega")
    out = ds.drop_vars(keep + ["period", "added_mass_inf"], errors="ignore")
    out = out.drop_dims("omega").merge(extended)
    return out
