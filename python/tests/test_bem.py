"""read_bem and write_bemio against the Rust readers (python/src/bem.rs, python/hydrofmu/_bem.py).

Reference: the Rust readers' values. ``hydrofmu bem convert IN -o OUT --no-irf`` reads IN with
the same reader and writes the values with the BEMIO writer in its documented layout
(fmu/src/bem/bemio_write.rs: normalized by ρ, ρω, ρg; (6, 6N, Nω) blocks per body; e^{+iωt});
OUT is read here independently with h5py and the normalization undone. read_bem must give the
same numbers, rearranged to Capytaine's dims and e^{-iωt}, to 1e-12 of each array's largest
magnitude (only the rounding of the ×/÷ρ, ρω, ρg round trip separates them). Files: the
BEMIO, WAMIT and Capytaine files under $HYDRO_REFERENCE_DIR/bem (reference README) and the
project's resources/bem/sphere.h5.
"""

import h5py
import numpy as np
import pytest
import xarray as xr

import hydrofmu
from conftest import cli_error, run_cli

REFERENCE_FILES = [
    "bemio/sphere_wamit.h5",
    "bemio/sphere_wamit_depth_infinite_string.h5",
    "bemio/rm3_layout2015.h5",
    "bemio/oswec_layout2015_pybemio.h5",
    "wamit/rm3/rm3.out",
    "wamit/sphere/sphere.out",
    "capytaine/sphere/sphere_hydrodynamics.nc",
    "capytaine/rm3/rm3_hydrodynamics.nc",
    "capytaine/oswec/oswec_hydrodynamics.nc",
]
CAPYTAINE = ["sphere", "rm3", "oswec"]


def close(a, b, tol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(np.abs(a).max(initial=0.0), np.abs(b).max(initial=0.0), 1e-300)
    err = np.abs(a - b).max(initial=0.0)
    assert err <= tol * scale, f"max |difference| {err:.3e} > {tol} × {scale:.3e}"


def bemio_arrays(path):
    """The dimensional arrays of a BEMIO file the Rust writer wrote, in HydroFMU's order:
    A, B (ω, force, motion), A∞, X (force, heading, ω) e^{+iωt}, K_hs blocks, cg, V."""
    with h5py.File(path, "r") as f:
        sp = f["simulation_parameters"]
        rho, g = float(sp["rho"][()].squeeze()), float(sp["g"][()].squeeze())
        w = sp["w"][()].ravel()
        nb = len([k for k in f if k.startswith("body")])
        n = 6 * nb
        out = {"rho": rho, "g": g, "omega": w, "wave_dir": np.deg2rad(sp["wave_dir"][()].ravel())}
        am, rd, ainf, x, khs, cg, vol = [], [], [], [], [], [], []
        for b in range(nb):
            hc = f[f"body{b + 1}/hydro_coeffs"]
            am.append(hc["added_mass/all"][()] * rho)
            rd.append(hc["radiation_damping/all"][()] * rho * w)
            ainf.append(hc["added_mass/inf_freq"][()] * rho)
            x.append((hc["excitation/re"][()] + 1j * hc["excitation/im"][()]) * rho * g)
            khs.append(hc["linear_restoring_stiffness"][()] * rho * g)
            pr = f[f"body{b + 1}/properties"]
            cg.append(pr["cg"][()].ravel())
            vol.append(float(pr["disp_vol"][()].squeeze()))
        out["added_mass"] = np.concatenate(am).transpose(2, 0, 1)  # (ω, force, motion)
        out["radiation_damping"] = np.concatenate(rd).transpose(2, 0, 1)
        out["added_mass_inf"] = np.concatenate(ainf)
        out["excitation"] = np.concatenate(x)
        out["k_hs"], out["cg"], out["disp_vol"] = khs, np.array(cg), np.array(vol)
        assert out["added_mass"].shape[1:] == (n, n)
        return out


@pytest.mark.parametrize("name", REFERENCE_FILES)
def test_read_bem_equals_the_rust_reader(name, ref, cli, tmp_path):
    src = ref / "bem" / name
    out = tmp_path / "converted.h5"
    r = run_cli(cli, "bem", "convert", src, "-o", out, "--no-irf")
    assert r.returncode == 0, r.stderr
    want = bemio_arrays(out)
    ds = hydrofmu.read_bem(src)
    assert ds.rho.item() == want["rho"] and ds.g.item() == want["g"]
    close(ds.omega, want["omega"])
    close(ds.wave_direction, want["wave_dir"])
    # Capytaine's (ω, radiating, influenced) = HydroFMU's (ω, motion, force) transposed
    close(ds.added_mass.transpose("omega", "influenced_dof", "radiating_dof"), want["added_mass"])
    close(
        ds.radiation_damping.transpose("omega", "influenced_dof", "radiating_dof"),
        want["radiation_damping"],
    )
    close(ds.added_mass_inf.transpose("influenced_dof", "radiating_dof"), want["added_mass_inf"])
    # Capytaine's e^{-iωt} excitation is the conjugate of HydroFMU's e^{+iωt}
    x = ds.excitation_force.transpose("influenced_dof", "wave_direction", "omega")
    close(np.conj(x.values), want["excitation"])
    for b, k in enumerate(want["k_hs"]):
        block = ds.hydrostatic_stiffness.values[6 * b : 6 * b + 6, 6 * b : 6 * b + 6]
        close(block, k)
    close(ds.rotation_center, want["cg"])
    close(ds.disp_mass / ds.rho, want["disp_vol"])


def test_read_bem_units_on_the_wamit_sphere(ref):
    """sphere_wamit.h5 (reference README): A33(∞)·ρ = 130 877 kg, K_hs33·ρg ≈ 770 kN/m; the
    README's figures are rounded to 6 and 2 digits."""
    ds = hydrofmu.read_bem(ref / "bem/bemio/sphere_wamit.h5")
    a33 = ds.added_mass_inf.sel(radiating_dof="Heave", influenced_dof="Heave").item()
    assert a33 == pytest.approx(130_877, rel=5e-6)
    k33 = ds.hydrostatic_stiffness.sel(radiating_dof="Heave", influenced_dof="Heave").item()
    assert k33 == pytest.approx(770e3, rel=5e-3)
    assert ds.water_depth.item() == 200.0
    assert "radiation_irf" in ds and ds.irf_time.size == 1001


@pytest.mark.parametrize("body", CAPYTAINE)
def test_read_bem_of_a_capytaine_file_is_capytaine_s_dataset(body, ref):
    """The Capytaine 2.3.1 files (reference README) opened with xarray: read_bem's variables
    equal the file's own at the frequencies the reader keeps (it drops ω = 0, ∞ and the
    unsolved rows), with the same names, labels and e^{-iωt} convention."""
    nc = ref / f"bem/capytaine/{body}/{body}_hydrodynamics.nc"
    raw = xr.open_dataset(nc, engine="scipy").load()
    ds = hydrofmu.read_bem(nc)
    sel = raw.sel(
        omega=ds.omega.values,
        radiating_dof=ds.radiating_dof.values,
        influenced_dof=ds.influenced_dof.values,
        wave_direction=ds.wave_direction.values,
    )
    for var in ("added_mass", "radiation_damping"):
        close(ds[var], sel[var].transpose(*ds[var].dims))
    exc = sel.excitation_force.sel(complex="re") + 1j * sel.excitation_force.sel(complex="im")
    close(ds.excitation_force, exc.transpose(*ds.excitation_force.dims))
    assert set(ds.radiating_dof.values) == {str(v) for v in raw.radiating_dof.values}


def merged_complex(ds: xr.Dataset) -> xr.Dataset:
    """What Capytaine's merge_complex_values does: a ``complex`` dim back to complex dtype."""
    out = ds.copy()
    for name, var in ds.data_vars.items():
        if "complex" in var.dims:
            out[name] = var.sel(complex="re") + 1j * var.sel(complex="im")
    return out.drop_dims("complex")


@pytest.mark.parametrize("body", CAPYTAINE)
@pytest.mark.parametrize("form", ["saved", "complex"])
def test_write_bemio_round_trips_a_capytaine_dataset(body, form, ref, tmp_path):
    """A Capytaine dataset (as saved, with a ``complex`` dim, and as Capytaine holds it in
    memory, complex dtype) written with write_bemio reads back through the Rust BEMIO reader
    equal to the Rust Capytaine reader's values of the .nc, to 1e-12 (the BEMIO normalization
    by ρ, ρω, ρg and back is the only difference)."""
    nc = ref / f"bem/capytaine/{body}/{body}_hydrodynamics.nc"
    ds = xr.open_dataset(nc, engine="scipy").load()
    if form == "complex":
        ds = merged_complex(ds)
    out = tmp_path / f"{body}.h5"
    hydrofmu.write_bemio(ds, out, hydrostatics_dir=nc.parent, irf=False)
    assert_same_bem(hydrofmu.read_bem(out), hydrofmu.read_bem(nc))


def assert_same_bem(got: xr.Dataset, want: xr.Dataset) -> None:
    for var in (
        "omega", "wave_direction", "added_mass", "radiation_damping", "added_mass_inf",
        "excitation_force", "hydrostatic_stiffness", "rotation_center", "disp_mass",
    ):
        close(got[var], want[var])
    assert got.rho.item() == want.rho.item() and got.g.item() == want.g.item()
    assert got.water_depth.item() == want.water_depth.item()
    assert list(got.radiating_dof.values) == list(want.radiating_dof.values)


def test_write_bemio_round_trips_read_bem(root, tmp_path):
    """read_bem's own dataset (A∞ as ``added_mass_inf``, body properties as Capytaine 3
    variables) goes back to BEMIO without sidecars; with irf=True the file has K(t)."""
    src = root / "resources/bem/rm3.h5"
    want = hydrofmu.read_bem(src)
    out = tmp_path / "rm3.h5"
    hydrofmu.write_bemio(want, out)
    got = hydrofmu.read_bem(out)
    assert_same_bem(got, want)
    assert "radiation_irf" in got and "excitation_irf" in got


def test_read_bem_missing_file_raises_the_cli_message(cli, tmp_path):
    missing = tmp_path / "nope.h5"
    with pytest.raises(hydrofmu.BemError) as e:
        hydrofmu.read_bem(missing)
    assert str(e.value) == cli_error(cli, "bem", "info", missing)


def test_write_bemio_bad_dataset_raises(tmp_path):
    ds = xr.Dataset({"omega": ("omega", [1.0, 2.0])})
    with pytest.raises(hydrofmu.BemError, match="added_mass"):
        hydrofmu.write_bemio(ds, tmp_path / "x.h5")
