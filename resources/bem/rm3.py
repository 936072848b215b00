#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the RM3 two-body point absorber -> WEC-Sim BEMIO .h5 (resources/bem/rm3.h5).

Bodies (axisymmetric, infinite depth, rho = 1000 kg/m^3, g = 9.81 m/s^2, heading 0 deg):
  body1 "float": mass 725 834 kg, centre of gravity (0, 0, -0.72) m;
  body2 "spar" (spar + reaction plate): mass 886 691 kg, centre of gravity (0, 0, -21.29) m.
  Masses and CGs: WEC-Sim RM3 tutorial (docs/man/tutorials.rst) and the reference README.
  All six dofs of each body, about its own CG (= `properties/cg` of the file).

Geometry (immersed part; the public RM3 description, Neary et al. 2014, SAND2014-9040, as meshed for
WAMIT and used by WEC-Sim; dimensions as given by the MDOcean project, symbiotic-engineering/MDOcean,
`dev/geometry/float_volume.m` "to match the WAMIT gdf" and `mdocean/inputs/parameters.m` + `var_bounds.m`):
  float: annulus of outer diameter 20 m around the 6 m spar, freeboard 2 m (not meshed), vertical
         outer wall down to z = -2 m, then a conical bottom from diameter 20 m at z = -2 m to
         diameter 10 m at z = -3 m, then a flat annular bottom from diameter 10 m to 6 m at z = -3 m;
  spar:  vertical column of diameter 6 m from the waterline down to the reaction plate; plate of
         diameter 30 m and thickness 0.1 m, bottom at z = -29 m (spar draft 29 m).
  Check (exact geometry): float V = 726.76 m^3, z_b = -1.293 m; spar V = 887.82 m^3, z_b = -15.605 m;
  WAMIT's 72-sided meshes give 725.83 and 886.69 m^3 (0.13 % less: polygon area factor 0.99873),
  with z_b -1.2927 and -15.6045 m (reference/bem/capytaine/rm3/Hydrostatics_{0,1}.dat, rm3.out).

Contact between float and spar: the float's inner wall (r = 3 m) and the spar's column coincide from
the waterline down to the float bottom (z = -3 m); no water is between them. The BEM mesh leaves this
shared wall out (float: outer wall, cone and bottom; spar: column below z = -3 m and the plate), so
the union of the two meshes is the wetted surface of the float + spar assembly. Two coincident
panel sheets with opposite normals would make the BEM problem ill-posed (tried: the diagonal terms
come closer to WAMIT's but the float-spar couplings are erratic). The assembly's combined surge and
pitch coefficients are the same either way; the per-body surge/pitch split differs (README.md).
The hydrostatics are computed on the closed hulls (float with its inner wall, full spar column).

Mesh: axisymmetric (capytaine.RotationSymmetricMesh), built from the ordered meridian profile by
bemio_h5.axisymmetric_mesh (from_profile_points sorts by z, which breaks these profiles). Lids
against irregular frequencies: an annulus r = 3...10 m on the float and a disk r < 3 m on the spar,
at z = -LID_DEPTH, with the same azimuthal division as the hulls (keeps the symmetry).
BEM: Capytaine's direct method (the indirect method's spar heave damping disagreed with its own
Haskind value by up to 40 % at 0.3 rad/s on the thin plate; the direct method's agrees), with a finer
Green-function table than Capytaine's default (bemio_h5.green_function: the default table put false
dips into the spar's heave and pitch damping at 0.64 and 0.96 rad/s).

Frequencies: 0.04 ... 5.0 rad/s, step 0.04, and omega = inf (added_mass/inf_freq).

Usage:  .venv/bin/python resources/bem/rm3.py [--output PATH] [--azimuth N] [--panel H]
            [--panel-plate H] [--panel-column H] [--omegas "w1,w2,..."] [--method direct|indirect]
            [--no-lid] [--no-fft-patch]
The run prints hydrostatic checks, damping spikes/decay, and a comparison with WAMIT's RM3 files and
the reference Capytaine 2.3.1 run ($HYDRO_REFERENCE_DIR or ../shared/reference; skipped if absent).
"""

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # before numpy: see sphere.py / README.md

import numpy as np
import xarray as xr

import capytaine as cpt

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bemio_h5 as bh   # noqa: E402

# ---------------------------------------------------------------------------------------------
# Case definition
RHO = 1000.0
G = 9.81
WAVE_DIRECTION_DEG = 0.0
FLOAT = dict(name="float", mass=725_834.0, cog=np.array([0.0, 0.0, -0.72]))
SPAR = dict(name="spar", mass=886_691.0, cog=np.array([0.0, 0.0, -21.29]))

R_SPAR = 3.0          # m, spar column radius = float inner radius
R_FLOAT = 10.0        # m, float outer radius
Z_FLOAT_WALL = -2.0   # m, bottom of the float's vertical outer wall
R_FLOAT_BOTTOM = 5.0  # m, radius at the bottom of the cone
Z_FLOAT_BOTTOM = -3.0  # m, float draft
R_PLATE = 15.0        # m
Z_PLATE_BOTTOM = -29.0
PLATE_THICKNESS = 0.1

LID_DEPTH = 0.05      # m; lids at z = -LID_DEPTH (above lowest_lid_position(omega_max))

# Frequencies: 0.04 ... 5 rad/s, step 0.04 (125 values); omega = inf as well
OMEGAS = np.round(np.arange(1, 126) * 0.04, 10)

# Default mesh resolution (see README.md)
N_AZIMUTH = 160       # panels around the axis
PANEL = 0.35          # m, nominal panel size on the float, the lids and the top of the spar
PANEL_PLATE = 0.5     # m, nominal panel size on the plate faces
PANEL_COLUMN = 1.0    # m, nominal panel size on the spar column below the float
EDGE = 0.05           # m, panel size at the plate edge

IRF_RAD_T = np.round(np.arange(0, 1001) * 0.04, 10)          # 0 ... 40 s, step 0.04 s
IRF_EXC_T = np.round(np.arange(-400, 401) * 0.1, 10)         # -40 ... 40 s, step 0.1 s

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------------------------
# Mesh
def seg(p0, p1, size, **kw):
    return (p0, p1, size, kw)


def float_profile(h, lid_depth, with_inner_wall):
    """Meridian of the immersed float, counterclockwise in (r, z) (outward normals)."""
    segs = []
    if with_inner_wall:   # closed hull for the hydrostatics
        segs.append(seg((R_SPAR, 0.0), (R_SPAR, Z_FLOAT_BOTTOM), h))
    segs += [seg((R_SPAR, Z_FLOAT_BOTTOM), (R_FLOAT_BOTTOM, Z_FLOAT_BOTTOM), h),
             seg((R_FLOAT_BOTTOM, Z_FLOAT_BOTTOM), (R_FLOAT, Z_FLOAT_WALL), h),
             seg((R_FLOAT, Z_FLOAT_WALL), (R_FLOAT, -lid_depth), h, refine_end=lid_depth),
             seg((R_FLOAT, -lid_depth), (R_FLOAT, 0.0), lid_depth)]
    return bh.profile_points(segs)


def spar_profile(h, h_plate, h_column, edge, lid_depth, full_column):
    """Meridian of the immersed spar + plate, counterclockwise in (r, z)."""
    z_top = Z_PLATE_BOTTOM + PLATE_THICKNESS
    segs = [seg((0.0, Z_PLATE_BOTTOM), (R_PLATE, Z_PLATE_BOTTOM), h_plate, refine_end=edge),
            seg((R_PLATE, Z_PLATE_BOTTOM), (R_PLATE, z_top), edge),
            seg((R_PLATE, z_top), (R_SPAR, z_top), h_plate, refine_start=edge),
            seg((R_SPAR, z_top), (R_SPAR, Z_FLOAT_BOTTOM), h_column, refine_start=h_plate, refine_end=h)]
    if full_column:       # closed hull for the hydrostatics
        segs.append(seg((R_SPAR, Z_FLOAT_BOTTOM), (R_SPAR, 0.0), h))
    return bh.profile_points(segs)


def build_bodies(n_az, h, lid_depth, h_plate=PANEL_PLATE, h_column=PANEL_COLUMN, edge=EDGE, lids=True):
    float_hull = bh.axisymmetric_mesh(float_profile(h, lid_depth, False), n_az, name="float_hull")
    spar_hull = bh.axisymmetric_mesh(spar_profile(h, h_plate, h_column, edge, lid_depth, False), n_az, name="spar_hull")
    float_lid = bh.axisymmetric_mesh(bh.profile_points([seg((R_SPAR, -lid_depth), (R_FLOAT, -lid_depth), h)]),
                                     n_az, name="float_lid")
    spar_lid = bh.axisymmetric_mesh(bh.profile_points([seg((0.0, -lid_depth), (R_SPAR, -lid_depth), h)]),
                                    n_az, name="spar_lid")
    bodies = []
    for spec, hull, lid in ((FLOAT, float_hull, float_lid), (SPAR, spar_hull, spar_lid)):
        bodies.append(cpt.FloatingBody(mesh=hull, lid_mesh=lid if lids else None, dofs=cpt.rigid_body_dofs(rotation_center=spec["cog"]),
                                       center_of_mass=spec["cog"], mass=spec["mass"], name=spec["name"]))
    # Closed hulls (plain meshes) for the hydrostatics
    closed = [bh.axisymmetric_mesh(float_profile(h, lid_depth, True), n_az).merged(),
              bh.axisymmetric_mesh(spar_profile(h, h_plate, h_column, edge, lid_depth, True), n_az).merged()]
    return bodies, closed


def hydrostatics(mesh, spec, n_az, waterplane):
    """K_hs (6x6, about the CG, weight term included), V, cb from the closed hull; checked against
    the waterplane polygons: waterplane = list of (radius, sign) rings."""
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=spec["cog"]),
                            center_of_mass=spec["cog"], mass=spec["mass"], name=spec["name"] + "_closed")
    hs = body.compute_hydrostatics(rho=RHO, g=G)
    K = bh.clean(hs["hydrostatic_stiffness"].sel(influenced_dof=bh.DOF_NAMES, radiating_dof=bh.DOF_NAMES).values)
    V = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[:2] = np.where(np.abs(cb[:2]) < 1e-9, 0.0, cb[:2])
    area = sum(s * bh.polygon_area_moments(r, n_az)[0] for r, s in waterplane)
    i_wp = sum(s * bh.polygon_area_moments(r, n_az)[1] for r, s in waterplane)
    k33 = RHO * G * area
    k44 = RHO * G * (i_wp + V * (cb[2] - spec["cog"][2]))
    ok = abs(K[2, 2] / k33 - 1) < 1e-6 and abs(K[3, 3] / k44 - 1) < 1e-3 and abs(K[4, 4] / k44 - 1) < 1e-3
    return K, V, cb, ok, (k33, k44)


# ---------------------------------------------------------------------------------------------
def solve(bodies, omegas, method):
    both = bodies[0] + bodies[1]
    assert isinstance(both.mesh_including_lid, cpt.RotationSymmetricMesh), "symmetry lost when joining"
    solver = cpt.BEMSolver(method=method, green_function=bh.green_function())
    labels = bh.dof_labels([b.name for b in bodies])
    progress = sys.stderr.isatty()
    finite = xr.Dataset(coords={"omega": omegas, "radiating_dof": labels,
                                "wave_direction": [np.radians(WAVE_DIRECTION_DEG)],
                                "water_depth": [np.inf], "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(finite, both, progress_bar=progress, hydrostatics=False)
    infinite = xr.Dataset(coords={"omega": [np.inf], "radiating_dof": labels, "water_depth": [np.inf],
                                  "rho": [RHO], "g": [G]})
    ds_inf = solver.fill_dataset(infinite, both, progress_bar=False, hydrostatics=False)
    return both, labels, ds, ds_inf


# ---------------------------------------------------------------------------------------------
# Comparison with the reference data (skipped silently when the reference folder is absent)
def load_wamit(base, n, rho=RHO, g=G):
    """WAMIT .1 / .3 numeric files (ULEN = 1) -> dimensional A, B, A(inf), X (heading 0) on increasing w."""
    rows = []
    with open(str(base) + ".1") as fh:
        next(fh)
        for line in fh:
            v = [float(x) for x in line.split()]
            rows.append(v + [0.0] * (5 - len(v)))
    d = np.array(rows)
    per = d[:, 0]
    w = np.sort(np.unique(2 * np.pi / per[per > 0]))
    A = np.zeros((n, n, len(w)))
    B = np.zeros_like(A)
    A_inf = np.zeros((n, n))
    for p, i, j, a, b in d:
        i, j = int(i) - 1, int(j) - 1
        if p > 0:
            om = 2 * np.pi / p
            k = np.argmin(np.abs(w - om))
            A[i, j, k], B[i, j, k] = a * rho, b * rho * om
        elif p == 0:                      # WAMIT: PER = 0 is the infinite-frequency limit
            A_inf[i, j] = a * rho
    X = np.zeros((n, len(w)), complex)
    with open(str(base) + ".3") as fh:
        next(fh)
        for line in fh:
            v = [float(x) for x in line.split()]
            if v[1] != 0.0:
                continue
            k = np.argmin(np.abs(w - 2 * np.pi / v[0]))
            X[int(v[2]) - 1, k] = (v[5] + 1j * v[6]) * rho * g
    return dict(w=w, A=A, B=B, A_inf=A_inf, X=X)


def compare(w, A, B, X, A_inf, props, ref):
    wam_base = ref / "bem" / "wamit" / "rm3" / "rm3"
    if not Path(str(wam_base) + ".1").is_file():
        return
    W = load_wamit(wam_base, 12)
    capy_nc = ref / "bem" / "capytaine" / "rm3" / "rm3_hydrodynamics.nc"
    C = None
    if capy_nc.is_file():
        ds = xr.open_dataset(capy_nc)
        C = dict(w=ds.omega.values,
                 A=ds.added_mass.transpose("influenced_dof", "radiating_dof", "omega").values,
                 B=ds.radiation_damping.transpose("influenced_dof", "radiating_dof", "omega").values)

    def at(d, key, i, j, om):
        return float(np.interp(om, d["w"], d[key][i, j, :]))

    print(f"\nComparison with WAMIT ({wam_base}.1/.3) and Capytaine 2.3.1 ({capy_nc.name}), gaps in %")
    print(f"{'omega':>5} | {'term':>4} | {'A this':>10} {'A WAMIT':>10} {'gap':>6} {'A capy2.3':>10} | "
          f"{'B this':>10} {'B WAMIT':>10} {'gap':>6} {'B capy2.3':>10}")
    for om in (0.5, 1.0, 1.5, 2.0, 3.0):
        k = int(np.argmin(np.abs(w - om)))
        for name, (i, j) in (("A33", (2, 2)), ("A99", (8, 8)), ("A39", (2, 8)), ("A11", (0, 0)), ("A55", (4, 4))):
            a, b = A[i, j, k], B[i, j, k]
            aw, bw = at(W, "A", i, j, w[k]), at(W, "B", i, j, w[k])
            ac = f"{at(C, 'A', i, j, w[k]):10.4g}" if C else " " * 10
            bc = f"{at(C, 'B', i, j, w[k]):10.4g}" if C else " " * 10
            print(f"{w[k]:5.2f} | {name[1:]:>4} | {a:10.4g} {aw:10.4g} {bh.gap(a, aw):+6.1f} {ac} | "
                  f"{b:10.4g} {bw:10.4g} {bh.gap(b, bw):+6.1f} {bc}")
    print(f"\n{'omega':>5} | {'|X3| this':>10} {'WAMIT':>10} {'gap':>6} | {'|X9| this':>10} {'WAMIT':>10} {'gap':>6} | "
          f"{'|X1| this':>10} {'WAMIT':>10} {'gap':>6} | assembly surge A11+A17+A71+A77 this / WAMIT, gap")
    for om in (0.5, 1.0, 1.5, 2.0, 3.0):
        k = int(np.argmin(np.abs(w - om)))
        out = []
        for i in (2, 8, 0):
            x = abs(X[i, 0, k])
            xw = float(np.interp(w[k], W["w"], np.abs(W["X"][i])))
            out.append(f"{x:10.4g} {xw:10.4g} {bh.gap(x, xw):+6.1f}")
        s = A[0, 0, k] + A[0, 6, k] + A[6, 0, k] + A[6, 6, k]
        sw = sum(at(W, "A", i, j, w[k]) for i, j in ((0, 0), (0, 6), (6, 0), (6, 6)))
        print(f"{w[k]:5.2f} | " + " | ".join(out) + f" | {s:10.4g} {sw:10.4g} {bh.gap(s, sw):+6.1f}")

    # Range where WAMIT's B exceeds 5 % of its peak
    print("\nLargest gap where WAMIT's B exceeds 5 % of its peak (this file's frequencies within WAMIT's range):")
    inside = w <= W["w"].max()
    for name, (i, j) in (("33", (2, 2)), ("99", (8, 8)), ("39", (2, 8)), ("55", (4, 4)), ("11", (0, 0))):
        bw = np.interp(w, W["w"], W["B"][i, j])
        sel = inside & (np.abs(bw) > 0.05 * np.abs(W["B"][i, j]).max())
        aw = np.interp(w, W["w"], W["A"][i, j])
        ga = A[i, j, sel] / aw[sel] - 1
        gb = B[i, j, sel] / bw[sel] - 1
        ka, kb = np.argmax(np.abs(ga)), np.argmax(np.abs(gb))
        print(f"  {name}: omega {w[sel][0]:.2f}...{w[sel][-1]:.2f}: A max |gap| {100*abs(ga[ka]):.1f} % "
              f"(at {w[sel][ka]:.2f}, mean {100*ga.mean():+.1f} %), B max |gap| {100*abs(gb[kb]):.1f} % "
              f"(at {w[sel][kb]:.2f}, mean {100*gb.mean():+.1f} %)")
    print("  A(inf): " + ", ".join(f"A{n}(inf) {A_inf[i, i]:.4g} vs {W['A_inf'][i, i]:.4g} ({bh.gap(A_inf[i, i], W['A_inf'][i, i]):+.1f} %)"
                                  for n, i in (("33", 2), ("99", 8), ("11", 0), ("55", 4))))

    # Hydrostatics vs the reference Capytaine 2.3.1 text files and WAMIT's .hst
    hs_ref = []
    for k in (0, 1):
        f = ref / "bem" / "capytaine" / "rm3" / f"Hydrostatics_{k}.dat"
        kh = ref / "bem" / "capytaine" / "rm3" / f"KH_{k}.dat"
        if f.is_file() and kh.is_file():
            txt = f.read_text()
            vol = float(txt.split("Displacement =")[1].split()[0])
            zb = float(txt.split("XF =")[3].split()[0])
            hs_ref.append((vol, zb, np.loadtxt(kh)))
    print("\nHydrostatics (this / reference Capytaine 2.3.1 Hydrostatics_k.dat, KH_k.dat):")
    for k, p in enumerate(props):
        line = f"  {p['name']}: V = {p['disp_vol']:.2f} m^3, z_b = {p['cb'][2]:.4f} m, K33 = {p['K_hs'][2, 2]:.5g} N/m, " \
               f"K44 = {p['K_hs'][3, 3]:.5g} N·m/rad"
        if k < len(hs_ref):
            vol, zb, khm = hs_ref[k]
            line += f"  |  ref V = {vol:.2f} ({bh.gap(p['disp_vol'], vol):+.2f} %), z_b = {zb:.4f}, K33 = {khm[2, 2]:.5g} " \
                    f"({bh.gap(p['K_hs'][2, 2], khm[2, 2]):+.2f} %), K44 = {khm[3, 3]:.5g} ({bh.gap(p['K_hs'][3, 3], khm[3, 3]):+.2f} %)"
        print(line)


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "rm3.h5")
    ap.add_argument("--azimuth", type=int, default=N_AZIMUTH)
    ap.add_argument("--panel", type=float, default=PANEL)
    ap.add_argument("--panel-plate", type=float, default=PANEL_PLATE)
    ap.add_argument("--panel-column", type=float, default=PANEL_COLUMN)
    ap.add_argument("--method", default="direct", choices=["direct", "indirect"])
    ap.add_argument("--omegas", default=None, help="comma-separated list (tests), default: the file's grid")
    ap.add_argument("--no-fft-patch", action="store_true")
    ap.add_argument("--no-lid", action="store_true", help="no lids (tests of irregular frequencies)")
    args = ap.parse_args()

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    patched = False if args.no_fft_patch else bh.patch_block_circulant_matvec()
    print(f"Capytaine {cpt.__version__}; FFT block-circulant product: {'on' if patched else 'off'}; method {args.method}")
    omegas = OMEGAS if args.omegas is None else np.array([float(x) for x in args.omegas.split(",")])

    bodies, closed = build_bodies(args.azimuth, args.panel, LID_DEPTH, h_plate=args.panel_plate,
                                  h_column=args.panel_column, lids=not args.no_lid)
    for b in bodies:
        lid_txt = (f"lid {b.lid_mesh.nb_faces} panels ({b.lid_mesh.wedge.nb_faces} x {args.azimuth}) at z = {-LID_DEPTH:g} m"
                   if b.lid_mesh is not None else "no lid")
        print(f"Mesh {b.name}: hull {b.mesh.nb_faces} panels ({b.mesh.wedge.nb_faces} x {args.azimuth}), {lid_txt}")
    low = min(m.lowest_lid_position(omegas.max()) for m in closed)
    print(f"lowest allowed lid position for omega_max = {omegas.max():g} rad/s: {low:.3f} m")

    props = []
    for spec, mesh, wp in ((FLOAT, closed[0], [(R_FLOAT, 1), (R_SPAR, -1)]), (SPAR, closed[1], [(R_SPAR, 1)])):
        K, V, cb, ok, (k33, k44) = hydrostatics(mesh, spec, args.azimuth, wp)
        print(f"Hydrostatics {spec['name']}: V = {V:.3f} m^3, cb = {cb.round(4)}, K33 = {K[2, 2]:.6g} N/m "
              f"(rho g A_wp = {k33:.6g}), K44 = {K[3, 3]:.6g}, K55 = {K[4, 4]:.6g} N·m/rad "
              f"(rho g (I_wp + V (z_b - z_g)) = {k44:.6g}); rho V = {RHO * V:.6g} kg vs mass {spec['mass']:.6g} kg")
        if not ok:
            sys.exit("hydrostatic stiffness check failed")
        props.append(dict(name=spec["name"], cg=spec["cog"], cb=cb, disp_vol=V, K_hs=K))

    t_solve = time.perf_counter()
    both, labels, ds, ds_inf = solve(bodies, omegas, args.method)
    t_solve = time.perf_counter() - t_solve
    print(f"BEM solve: {len(omegas)} frequencies + infinity, 12 radiation + 1 diffraction problems each: {t_solve:.1f} s")

    w = ds.omega.values
    A = bh.as_matrix(ds.added_mass, labels)
    B = bh.as_matrix(ds.radiation_damping, labels)
    A_inf = bh.as_matrix(ds_inf.added_mass, labels)[:, :, 0]
    X = bh.as_force(ds.excitation_force, labels)
    X_fk = bh.as_force(ds.Froude_Krylov_force, labels)
    X_sc = bh.as_force(ds.diffraction_force, labels)
    bh.check_and_report(w, B, labels, dict((("A", A), ("B", B), ("A_inf", A_inf), ("X", X))))

    if True:
        attrs = {
            "description": "RM3 two-body point absorber (float + spar/reaction plate), infinite depth, rho 1000. "
                           "WEC-Sim BEMIO layout, normalized values. Float-spar contact wall not meshed (see "
                           "resources/bem/rm3.py).",
            "generated_by": "resources/bem/rm3.py",
            "capytaine_version": cpt.__version__,
            "bem_method": args.method,
            "green_function": f"Delhommeau {bh.GREEN_FUNCTION_SETTINGS}",
            "mesh": "; ".join(f"{b.name}: hull {b.mesh.wedge.nb_faces} x {args.azimuth}" + (
                f", lid {b.lid_mesh.wedge.nb_faces} x {args.azimuth} at z = {-LID_DEPTH:g} m" if b.lid_mesh is not None else "")
                for b in bodies),
        }
        args.output.parent.mkdir(parents=True, exist_ok=True)
        bh.write_bemio(args.output, rho=RHO, g=G, water_depth=np.inf, w=w, wave_dirs_deg=[WAVE_DIRECTION_DEG],
                       bodies=props, A=A, B=B, X=X, X_fk=X_fk, X_sc=X_sc, A_inf=A_inf,
                       irf_rad_t=IRF_RAD_T, irf_exc_t=IRF_EXC_T, attrs=attrs)
        print(f"Wrote {args.output} ({args.output.stat().st_size / 1024:.0f} KiB); "
              f"total run time {time.perf_counter() - t0:.1f} s")

    ref = bh.reference_dir()
    if ref is not None:
        compare(w, A, B, X, A_inf, props, ref)


if __name__ == "__main__":
    main()
