#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the IEA OES Task 10 sphere -> WEC-Sim BEMIO .h5 (resources/bem/sphere.h5).

Body: sphere of radius 5 m, centre on the mean waterline (0, 0, 0), mass 261.8e3 kg, centre of
gravity (0, 0, -2) m. Infinite water depth, rho = 1000 kg/m^3, g = 9.81 m/s^2. All six rigid-body
dofs, with the rotation centre at the centre of gravity (= the body reference point `cg` of the file).

Mesh: the immersed hemisphere as an axisymmetric mesh (capytaine.RotationSymmetricMesh), built from
a meridian profile, plus an axisymmetric lid against irregular frequencies at z = -LID_DEPTH. The
meridian has a vertex ring exactly at the lid depth (a thin strip of hull panels between z = 0 and
z = -LID_DEPTH, then panels growing geometrically to the nominal size), so the lid's rim meets hull
vertices. The lid is a disk meshed with the same azimuthal division as the hull (a requirement for
Capytaine to keep the symmetry when it joins the hull and the lid; `generate_lid()` returns an empty
lid on axisymmetric meshes in 3.0.0).

Hydrostatics are computed on a plain (merged) copy of the hull mesh: Capytaine 3.0.0's hydrostatics
fail on the symmetric hull + lid body ("unbound method set.intersection() needs an argument").

Output layout: WEC-Sim's MATLAB BEMIO writer (as read by WEC-Sim and HydroChrono), normalized values
(`simulation_parameters/scaled` = 0), excitation in WAMIT's e^{+i omega t} convention. See README.md.

Usage:  .venv/bin/python resources/bem/sphere.py [--output PATH] [--meridian N] [--azimuth N]
                                                 [--lid-depth D] [--no-fft-patch]
"""

import argparse
import os
import sys
import time
from pathlib import Path

# The BEM problems here are many small dense blocks (one per azimuthal Fourier mode): multi-threaded
# BLAS only adds overhead there and fights with the Green function's OpenMP threads (measured: a
# 100x100 LU 5-100x slower with 2 BLAS threads). Must be set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import h5py
import numpy as np
import xarray as xr

import capytaine as cpt

# ---------------------------------------------------------------------------------------------
# Case definition
RADIUS = 5.0                      # m
RHO = 1000.0                      # kg/m^3
G = 9.81                          # m/s^2
MASS = 261.8e3                    # kg
COG = np.array([0.0, 0.0, -2.0])  # m; also the rotation centre and the file's body reference point
LID_DEPTH = 0.01 * RADIUS         # m; lid at z = -LID_DEPTH. Must stay above
                                  # mesh.lowest_lid_position(omega_max) (about -0.088 m for 10 rad/s),
                                  # or the thin layer above the lid brings its own irregular frequencies.
OMEGAS = np.linspace(0.05, 10.0, 200)   # rad/s, step 0.05; omega = inf is solved as well
WAVE_DIRECTION_DEG = 0.0
DOF_NAMES = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]

# Default mesh resolution (see README.md for the convergence study)
N_MERIDIAN = 60    # nominal number of panels along the immersed meridian (waterline -> bottom)
N_AZIMUTH = 160    # number of panels around the vertical axis (the symmetry order)

# Impulse response functions
IRF_RAD_T = np.round(np.arange(0, 2001) * 0.01, 10)          # 0 ... 20 s, step 0.01 s
IRF_EXC_T = np.round(np.arange(-600, 601) * 0.05, 10)        # -30 ... 30 s, step 0.05 s

HERE = Path(__file__).resolve().parent
PROJECT_ROOT = HERE.parent.parent


# ---------------------------------------------------------------------------------------------
# Speed-up for Capytaine 3.0.0's rotation-symmetric solver
def patch_block_circulant_matvec():
    """Replace BlockCirculantMatrix @ vector by an FFT-based product (same result to round-off).

    Capytaine 3.0.0 multiplies a block-circulant matrix by a vector with n^2 small block products in
    a Python loop (n = number of azimuthal panels). For this mesh that product (potential = S @ sources,
    once per problem) took ~90 % of the run time. A block-circulant product is a circular convolution
    over the block index, i.e. a batched product of the FFTs. The patch is checked against Capytaine's
    own product before use and applied only to Capytaine 3.0.0.
    """
    from capytaine.tools import block_circulant_matrices as bcm
    if cpt.__version__ != "3.0.0" or getattr(bcm.BlockCirculantMatrix, "_sphere_py_patched", False):
        return False
    original = bcm.BlockCirculantMatrix.__matmul__

    def fft_matmul(self, other):
        blocks = self.blocks
        if (isinstance(other, np.ndarray) and other.ndim == 1 and self.nb_blocks > 3
                and isinstance(blocks, np.ndarray) and blocks.ndim == 3):
            fb = getattr(self, "_fft_blocks", None)
            if fb is None:
                fb = np.fft.fft(blocks, axis=0)
                self._fft_blocks = fb
            n, p, q = blocks.shape
            y = np.fft.ifft(np.einsum("mij,mj->mi", fb, np.fft.fft(other.reshape(n, q), axis=0)), axis=0)
            y = y.reshape(n * p)
            return y if (np.iscomplexobj(blocks) or np.iscomplexobj(other)) else y.real
        return original(self, other)

    rng = np.random.default_rng(1)
    test = bcm.BlockCirculantMatrix(rng.standard_normal((12, 5, 5)) + 1j * rng.standard_normal((12, 5, 5)))
    x = rng.standard_normal(60) + 1j * rng.standard_normal(60)
    if not np.allclose(fft_matmul(test, x), original(test, x), rtol=1e-12, atol=1e-12):
        return False
    bcm.BlockCirculantMatrix.__matmul__ = fft_matmul
    bcm.BlockCirculantMatrix._sphere_py_patched = True
    return True


# ---------------------------------------------------------------------------------------------
# Mesh
def meridian_angles(n_meridian, lid_depth, radius=RADIUS, growth=1.5):
    """Angles phi (0 at the waterline, pi/2 at the bottom) of the meridian vertex rings.

    The first ring sits exactly at z = -lid_depth; the steps then grow geometrically (factor
    `growth`) up to the nominal step (pi/2)/n_meridian, and the rest is divided uniformly.
    """
    nominal = 0.5 * np.pi / n_meridian
    phi_lid = np.arcsin(lid_depth / radius)
    steps = [phi_lid]
    while steps[-1] * growth < nominal:
        steps.append(steps[-1] * growth)
    remaining = 0.5 * np.pi - sum(steps)
    n_uniform = max(1, int(np.ceil(remaining / nominal - 1e-9)))
    steps += [remaining / n_uniform] * n_uniform
    return np.concatenate([[0.0], np.cumsum(steps)])


def build_hull(n_meridian, n_azimuth, lid_depth):
    phi = meridian_angles(n_meridian, lid_depth)
    points = np.stack([RADIUS * np.cos(phi), np.zeros_like(phi), -RADIUS * np.sin(phi)], axis=1)
    points[-1, 0] = 0.0          # the pole exactly on the axis
    points[0, 2] = 0.0           # the waterline exactly at z = 0
    return cpt.RotationSymmetricMesh.from_profile_points(points, n_azimuth, name="sphere_hull")


def build_lid(n_azimuth, lid_depth, panel_size):
    """Axisymmetric disk at z = -lid_depth, normals pointing down (as Capytaine wants lids)."""
    lid_radius = np.sqrt(RADIUS**2 - lid_depth**2)    # = radius of the hull's vertex ring there
    n_radial = max(1, int(np.ceil(lid_radius / panel_size)))
    up = cpt.mesh_disk(radius=lid_radius, center=(0.0, 0.0, -lid_depth), normal=(0.0, 0.0, 1.0),
                       resolution=(n_radial, n_azimuth), axial_symmetry=True)
    # Flip the wedge's faces ourselves (keeps the symmetry, and avoids Capytaine's warning when
    # FloatingBody flips an upward lid).
    wedge = cpt.Mesh(vertices=up.wedge.vertices, faces=up.wedge.faces[:, ::-1])
    return cpt.RotationSymmetricMesh(wedge=wedge, n=n_azimuth, axis="z+", name="sphere_lid"), n_radial


def waterplane_second_moment(n_azimuth):
    """I_x = I_y of the waterplane polygon (the hull's waterline ring: n_azimuth vertices on r = R)."""
    theta = 2 * np.pi * np.arange(n_azimuth) / n_azimuth
    x, y = RADIUS * np.cos(theta), RADIUS * np.sin(theta)
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    return np.sum(cross * (x**2 + x * x1 + x1**2)) / 12.0


# ---------------------------------------------------------------------------------------------
# Solve
def solve(body, n_jobs):
    solver = cpt.BEMSolver()
    dofs = list(body.dofs)
    progress = sys.stderr.isatty()
    finite = xr.Dataset(coords={
        "omega": OMEGAS, "radiating_dof": dofs, "wave_direction": [np.radians(WAVE_DIRECTION_DEG)],
        "water_depth": [np.inf], "rho": [RHO], "g": [G]})
    infinite = xr.Dataset(coords={
        "omega": [np.inf], "radiating_dof": dofs, "water_depth": [np.inf], "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(finite, body, n_jobs=n_jobs, progress_bar=progress, hydrostatics=False)
    ds_inf = solver.fill_dataset(infinite, body, n_jobs=n_jobs, progress_bar=False, hydrostatics=False)
    return ds, ds_inf


def as_matrix(da):
    """(omega, influenced_dof, radiating_dof) -> numpy (6, 6, Nw): row = force dof, column = radiating dof."""
    return da.transpose("influenced_dof", "radiating_dof", "omega").sel(
        influenced_dof=DOF_NAMES, radiating_dof=DOF_NAMES).values


def as_force(da):
    """(omega, wave_direction, influenced_dof) complex -> (6, Ndir, Nw), converted to WAMIT's convention."""
    x = da.transpose("influenced_dof", "wave_direction", "omega").sel(influenced_dof=DOF_NAMES).values
    return np.conj(x)    # Capytaine: e^{-i omega t}; WAMIT/BEMIO: e^{+i omega t}


def trapezoid_weights(w):
    """Weights q such that sum(q * f) is the trapezoid rule for int f dw over the samples w."""
    q = np.zeros_like(w)
    dw = np.diff(w)
    q[:-1] += dw / 2
    q[1:] += dw / 2
    return q


def radiation_irf(w, B, t):
    """K(t) = (2/pi) int B(w) cos(w t) dw, trapezoid over the given frequencies. B: (6, 6, Nw)."""
    kernel = trapezoid_weights(w)[:, None] * np.cos(np.outer(w, t))          # (Nw, Nt)
    return (2.0 / np.pi) * np.einsum("ijw,wt->ijt", B, kernel)


def excitation_irf(w, X, t):
    """K_e(t) = (1/pi) int Re{X(w) e^{i w t}} dw, trapezoid. X: (6, Ndir, Nw), WAMIT convention."""
    kernel = trapezoid_weights(w)[:, None] * np.exp(1j * np.outer(w, t))     # (Nw, Nt)
    return (1.0 / np.pi) * np.real(np.einsum("ijw,wt->ijt", X, kernel))


# ---------------------------------------------------------------------------------------------
# Write
def write_bemio(path, *, w, A, A_inf, B, K_hs, X, X_fk, X_sc, cg, cb, disp_vol, attrs):
    def dset(group, name, data, description):
        d = group.create_dataset(name, data=np.asarray(data, dtype=np.float64))
        d.attrs["description"] = np.bytes_(description)
        return d

    def col(v):
        return np.asarray(v, dtype=np.float64).reshape(-1, 1)

    def force_group(group, F, what):
        F = F / (RHO * G)
        dset(group, "re", F.real, f"Real component of {what}, normalized by rho*g, per metre of wave "
             "amplitude, WAMIT convention F(t) = Re{(re + i*im)*a*exp(i*w*t)}")
        dset(group, "im", F.imag, f"Imaginary component of {what}, normalized by rho*g, per metre of wave "
             "amplitude, WAMIT convention exp(+i*w*t)")
        dset(group, "mag", np.abs(F), f"Magnitude of {what}, normalized by rho*g, per metre of wave amplitude")
        dset(group, "phase", np.angle(F), f"Phase angle of {what} (rad), atan2(im, re), WAMIT convention "
             "exp(+i*w*t)")

    with h5py.File(path, "w") as f:
        for k, v in attrs.items():
            f.attrs[k] = np.bytes_(str(v))

        sp = f.create_group("simulation_parameters")
        dset(sp, "rho", [[RHO]], "Water density (kg/m^3)")
        dset(sp, "g", [[G]], "Gravitational acceleration (m/s^2)")
        d = sp.create_dataset("water_depth", data=np.bytes_("infinite"))
        d.attrs["description"] = np.bytes_("Water depth: infinite")
        dset(sp, "w", col(w), "Wave frequencies (rad/s)")
        dset(sp, "T", col(2 * np.pi / w), "Wave periods (s), 2*pi/w")
        dset(sp, "wave_dir", [[WAVE_DIRECTION_DEG]], "Wave direction (deg)")
        dset(sp, "scaled", [[0.0]], "0: coefficients are stored normalized (divided by rho, rho*w or rho*g)")

        bd = f.create_group("bem_data")
        bd.create_dataset("code", data=np.bytes_("Capytaine"))

        body = f.create_group("body1")
        pr = body.create_group("properties")
        pr.create_dataset("name", data=np.bytes_("sphere"))
        dset(pr, "body_number", [[1.0]], "Number of rigid body from the BEM simulation")
        dset(pr, "cg", col(cg), "Center of gravity (m); body reference point and rotation centre of the "
             "coefficients")
        dset(pr, "cb", col(cb), "Center of buoyancy (m)")
        dset(pr, "disp_vol", [[disp_vol]], "Displaced volume (m^3)")
        dset(pr, "dof", [[6.0]], "Degrees of freedom")
        dset(pr, "dof_start", [[1.0]], "First degree of freedom of this body")
        dset(pr, "dof_end", [[6.0]], "Last degree of freedom of this body")

        hc = body.create_group("hydro_coeffs")
        am = hc.create_group("added_mass")
        dset(am, "all", A / RHO, "Added mass, normalized by rho; (6, 6*Nbodies, Nw): row = force dof, "
             "column = radiating dof")
        dset(am, "inf_freq", A_inf / RHO, "Infinite frequency added mass, normalized by rho")

        rd = hc.create_group("radiation_damping")
        dset(rd, "all", B / (RHO * w[None, None, :]), "Radiation damping, normalized by rho*w; "
             "(6, 6*Nbodies, Nw): row = force dof, column = radiating dof")
        irf = rd.create_group("impulse_response_fun")
        dset(irf, "K", radiation_irf(w, B, IRF_RAD_T) / RHO, "Radiation impulse response function, "
             "normalized by rho: K(t) = (2/pi) int B(w) cos(w t) dw (trapezoid over w)")
        dset(irf, "t", col(IRF_RAD_T), "Time vector for the impulse response function (s)")
        dset(irf, "w", col(w), "Frequencies used to compute the impulse response function (rad/s); "
             "the file's own frequencies, no interpolation")

        dset(hc, "linear_restoring_stiffness", K_hs / (RHO * G), "Hydrostatic stiffness matrix, normalized "
             "by rho*g, about the centre of gravity, including the weight term")

        ex = hc.create_group("excitation")
        force_group(ex, X, "excitation force")
        force_group(ex.create_group("froude-krylov"), X_fk, "Froude-Krylov force")
        force_group(ex.create_group("scattering"), X_sc, "scattering (diffraction) force")
        eirf = ex.create_group("impulse_response_fun")
        dset(eirf, "f", excitation_irf(w, X, IRF_EXC_T) / (RHO * G), "Excitation impulse response "
             "function, normalized by rho*g: K_e(t) = (1/pi) int Re{X(w) exp(i w t)} dw (trapezoid over w, "
             "WAMIT convention)")
        dset(eirf, "t", col(IRF_EXC_T), "Time vector for the impulse response function (s)")
        dset(eirf, "w", col(w), "Frequencies used to compute the impulse response function (rad/s); "
             "the file's own frequencies, no interpolation")


# ---------------------------------------------------------------------------------------------
# Comparison with the WAMIT reference file (skipped silently when the reference folder is absent)
def reference_file():
    base = os.environ.get("HYDRO_REFERENCE_DIR")
    candidates = [Path(base)] if base else []
    candidates += [PROJECT_ROOT.parent / "shared" / "reference", Path("/work/shared/reference")]
    for c in candidates:
        p = c / "bem" / "bemio" / "sphere_wamit.h5"
        if p.is_file():
            return p
    return None


def compare(out_path):
    ref = reference_file()
    if ref is None:
        return
    with h5py.File(ref, "r") as r, h5py.File(out_path, "r") as o:
        def load(f):
            rho = f["simulation_parameters/rho"][0, 0]
            g = f["simulation_parameters/g"][0, 0]
            w = f["simulation_parameters/w"][:, 0]
            hc = f["body1/hydro_coeffs"]
            A = hc["added_mass/all"][()] * rho
            B = hc["radiation_damping/all"][()] * rho * w
            X = (hc["excitation/re"][:, 0, :] + 1j * hc["excitation/im"][:, 0, :]) * rho * g
            return dict(w=w, A=A, B=B, X=X, Ainf=hc["added_mass/inf_freq"][()] * rho,
                        K=hc["linear_restoring_stiffness"][()] * rho * g,
                        V=f["body1/properties/disp_vol"][0, 0],
                        K0=hc["radiation_damping/impulse_response_fun/K"][2, 2, 0] * rho)
        c, wm = load(o), load(r)

    def at(d, key, i, j, om):
        v = d[key][i, j, :] if key in ("A", "B") else d[key][i, :]
        if np.iscomplexobj(v):
            return np.interp(om, d["w"], v.real) + 1j * np.interp(om, d["w"], v.imag)
        return np.interp(om, d["w"], v)

    print(f"\nComparison with {ref} (WAMIT; its file says water_depth = 200 m)")
    print(f"{'omega':>6} | {'A33 capy':>10} {'A33 wamit':>10} {'gap':>6} | {'B33 capy':>10} {'B33 wamit':>10} "
          f"{'gap':>6} | {'|X3| capy':>10} {'|X3| wamit':>10} {'gap':>6} | {'ph3 capy':>8} {'ph3 wamit':>9}")
    for om in (0.5, 1.0, 1.5, 2.0, 3.0):
        a1, a2 = at(c, "A", 2, 2, om), at(wm, "A", 2, 2, om)
        b1, b2 = at(c, "B", 2, 2, om), at(wm, "B", 2, 2, om)
        x1, x2 = at(c, "X", 2, None, om), at(wm, "X", 2, None, om)
        print(f"{om:6.2f} | {a1:10.4g} {a2:10.4g} {100*(a1/a2-1):5.2f}% | {b1:10.4g} {b2:10.4g} "
              f"{100*(b1/b2-1):5.2f}% | {abs(x1):10.4g} {abs(x2):10.4g} {100*(abs(x1)/abs(x2)-1):5.2f}% | "
              f"{np.degrees(np.angle(x1)):7.2f}° {np.degrees(np.angle(x2)):8.2f}°")

    # Range where the WAMIT B33 exceeds 5 % of its peak, on this file's frequencies
    w = c["w"]
    B33w = np.interp(w, wm["w"], wm["B"][2, 2, :])
    sel = B33w > 0.05 * wm["B"][2, 2, :].max()
    print(f"\nMax relative gap where B33 > 5 % of its peak (omega {w[sel][0]:.2f} ... {w[sel][-1]:.2f} rad/s, "
          f"{sel.sum()} frequencies):")
    for name, (i, j) in (("A33", (2, 2)), ("B33", (2, 2)), ("A11", (0, 0)), ("B11", (0, 0)),
                         ("A55", (4, 4)), ("B55", (4, 4)), ("A15", (0, 4)), ("B15", (0, 4))):
        key = name[0]
        ref_v = np.interp(w, wm["w"], wm[key][i, j, :])
        gap = c[key][i, j, :] / ref_v - 1
        k = np.argmax(np.abs(gap[sel]))
        print(f"  {name}: max |gap| {100*abs(gap[sel][k]):.2f} % at omega = {w[sel][k]:.2f} rad/s "
              f"(mean {100*gap[sel].mean():+.2f} %)")
    Xr = np.interp(w, wm["w"], np.abs(wm["X"][2, :]))
    gx = np.abs(c["X"][2, :]) / Xr - 1
    print(f"  |X3|: max |gap| {100*np.abs(gx[sel]).max():.2f} % (mean {100*gx[sel].mean():+.2f} %)")
    print(f"  A33(inf): {c['Ainf'][2, 2]:.5g} vs {wm['Ainf'][2, 2]:.5g} kg ({100*(c['Ainf'][2,2]/wm['Ainf'][2,2]-1):+.2f} %)")
    print(f"  K33: {c['K'][2, 2]:.5g} vs {wm['K'][2, 2]:.5g} N/m; K55: {c['K'][4, 4]:.5g} vs {wm['K'][4, 4]:.5g} N·m/rad")
    print(f"  disp_vol: {c['V']:.5g} vs {wm['V']:.5g} m^3; K33(t=0): {c['K0']:.5g} vs {wm['K0']:.5g} N/(m·s)")


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "sphere.h5")
    ap.add_argument("--meridian", type=int, default=N_MERIDIAN, help="nominal panels along the meridian")
    ap.add_argument("--azimuth", type=int, default=N_AZIMUTH, help="panels around the axis")
    ap.add_argument("--lid-depth", type=float, default=LID_DEPTH, help="lid at z = -LID_DEPTH (m)")
    ap.add_argument("--n-jobs", type=int, default=1, help="joblib jobs (needs joblib if > 1)")
    ap.add_argument("--no-fft-patch", action="store_true",
                    help="use Capytaine's own block-circulant product (~10x slower, same results)")
    args = ap.parse_args()

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    patched = False if args.no_fft_patch else patch_block_circulant_matvec()
    print(f"Capytaine {cpt.__version__}; FFT block-circulant product: {'on' if patched else 'off'}")

    lid_depth = args.lid_depth
    hull = build_hull(args.meridian, args.azimuth, lid_depth)
    nominal_panel = 0.5 * np.pi * RADIUS / args.meridian
    lid, n_lid_radial = build_lid(args.azimuth, lid_depth, nominal_panel)
    dofs = cpt.rigid_body_dofs(rotation_center=COG)
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=dofs, center_of_mass=COG, mass=MASS, name="sphere")
    assert isinstance(body.mesh_including_lid, cpt.RotationSymmetricMesh), "symmetry lost when adding the lid"
    print(f"Mesh: hull {hull.nb_faces} panels ({hull.wedge.nb_faces} meridian x {args.azimuth} azimuth), "
          f"lid {lid.nb_faces} panels ({n_lid_radial} radial x {args.azimuth}) at z = {-lid_depth:g} m; "
          f"lowest allowed lid position for omega_max: {hull.lowest_lid_position(OMEGAS.max()):.3f} m")

    # Hydrostatics on a plain copy of the hull (Capytaine 3.0.0 fails on the symmetric hull + lid body)
    plain = cpt.FloatingBody(mesh=hull.merged(), dofs=cpt.rigid_body_dofs(rotation_center=COG),
                             center_of_mass=COG, mass=MASS, name="sphere_plain")
    hs = plain.compute_hydrostatics(rho=RHO, g=G)
    K_hs = hs["hydrostatic_stiffness"].sel(influenced_dof=DOF_NAMES, radiating_dof=DOF_NAMES).values
    K_hs = np.where(np.abs(K_hs) < 1e-9 * np.abs(K_hs).max(), 0.0, K_hs)   # clean round-off
    disp_vol = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[:2] = np.where(np.abs(cb[:2]) < 1e-9, 0.0, cb[:2])
    i_wp = waterplane_second_moment(args.azimuth)
    k55_check = RHO * G * (i_wp + disp_vol * (cb[2] - COG[2]))
    print(f"Hydrostatics: V = {disp_vol:.4f} m^3 (exact hemisphere {2/3*np.pi*RADIUS**3:.4f}), "
          f"cb = {cb.round(5)}, K33 = {K_hs[2, 2]:.6g} N/m, K44 = K55 = {K_hs[4, 4]:.6g} N·m/rad "
          f"(rho g (I_wp + V (z_b - z_g)) = {k55_check:.6g})")
    if abs(K_hs[4, 4] / k55_check - 1) > 1e-3 or abs(K_hs[3, 3] / k55_check - 1) > 1e-3:
        sys.exit("hydrostatic stiffness check failed")

    t_solve = time.perf_counter()
    ds, ds_inf = solve(body, args.n_jobs)
    t_solve = time.perf_counter() - t_solve
    print(f"BEM solve: {len(OMEGAS)} frequencies + infinity, 6 radiation + 1 diffraction problems each: "
          f"{t_solve:.1f} s")

    w = ds.omega.values
    assert np.all(np.diff(w) > 0)
    A = as_matrix(ds.added_mass)
    B = as_matrix(ds.radiation_damping)
    A_inf = as_matrix(ds_inf.added_mass)[:, :, 0]
    X = as_force(ds.excitation_force)
    X_fk = as_force(ds.Froude_Krylov_force)
    X_sc = as_force(ds.diffraction_force)
    for name, arr in (("A", A), ("B", B), ("A_inf", A_inf), ("X", X)):
        if not np.all(np.isfinite(arr)):
            sys.exit(f"non-finite values in {name}")
    b_diag = np.einsum("iiw->iw", B)
    neg = [(DOF_NAMES[i], float(w[k]), float(b_diag[i, k])) for i, k in zip(*np.nonzero(b_diag < 0))]
    print("Negative diagonal radiation damping: " + (", ".join(
        f"{d} at {om:g} rad/s ({v:.3g} N·s/m)" for d, om, v in neg) if neg else "none"))

    attrs = {
        "description": "IEA OES Task 10 sphere (R = 5 m, centre on the waterline, CG (0,0,-2), "
                       "mass 261.8e3 kg), infinite depth. WEC-Sim BEMIO layout, normalized values.",
        "generated_by": "resources/bem/sphere.py",
        "capytaine_version": cpt.__version__,
        "mesh": f"axisymmetric hemisphere, {hull.wedge.nb_faces} x {args.azimuth} panels; lid "
                f"{n_lid_radial} x {args.azimuth} panels at z = {-lid_depth:g} m",
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    write_bemio(args.output, w=w, A=A, A_inf=A_inf, B=B, K_hs=K_hs, X=X, X_fk=X_fk, X_sc=X_sc,
                cg=COG, cb=cb, disp_vol=disp_vol, attrs=attrs)
    print(f"Wrote {args.output} ({args.output.stat().st_size / 1024:.0f} KiB); "
          f"total run time {time.perf_counter() - t0:.1f} s")

    compare(args.output)


if __name__ == "__main__":
    main()
