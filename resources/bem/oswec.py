#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the OSWEC (flap hinged on a fixed base) -> WEC-Sim BEMIO .h5 (resources/bem/oswec.h5).

Case: water depth 10.9 m, rho = 1000 kg/m^3, g = 9.81 m/s^2, heading 0 deg (waves along +x, normal
to the flap). Body1 "flap": mass 127 000 kg, centre of gravity (0, 0, -3.9) m (hinge at (0, 0, -8.9),
not used by the BEM); body2 "base": fixed on the sea floor, reference point (0, 0, -10.9) m, mass
taken = rho V (neutrally buoyant, as in the reference Capytaine run; the base is fixed anyway).
Masses, CG and hinge: WEC-Sim OSWEC tutorial (docs/man/tutorials.rst) and the reference README.
All six dofs of each body, about its own reference point (= `properties/cg` of the file).

Geometry (WEC-Sim OSWEC; dimensions read from the public WEC-Sim geometry `examples/OSWEC/geometry/flap.stl`,
written about the flap CG; no mesh copied):
  flap: 18 m wide (y), 1.8 m thick (x), from above the waterline (top 2.1 m above it, not meshed) down
        to z = -8.5 m with flat faces, then a rounded bottom: a half-cylinder of radius 0.9 m (axis
        along y at z = -8.5 m, lowest point z = -9.4 m), whose two ends (|y| > 8.1 m) are also rounded
        with radius 0.9 m in the y-z plane (the bottom is the intersection of the two round-ended slabs).
        Exact volume 297.96 m^3, z_b = -4.600 m.
  base: a box 18 m (y) x 1.8 m (x) x 1.5 m from the sea floor (z = -10.9 m) up to z = -9.4 m: the
        reference volume 48.71 m^3 and centre of buoyancy 0.75 m above the sea floor
        (reference/bem/capytaine/oswec/Hydrostatics_1.dat; WAMIT: 48.708 m^3, z_b = -10.15 m) fit a
        1.5 m high prism of 32.47 m^2, i.e. the flap's 18 x 1.8 m footprint (48.6 m^3, 0.2 % less); the
        exact shape of WEC-Sim's base is not public in text form, so it is an assumption. Its bottom
        (on the sea floor) is not meshed; its top touches the lowest line of the flap.
  Check: reference Capytaine 2.3.1 flap V = 297.38 m^3, z_b = -4.5915 m; WAMIT 297.01 m^3, z_b = -4.586 m.

Mesh: the quarter x >= 0, y >= 0 of each body, with the xOz and yOz reflection symmetries
(nested capytaine.ReflectionSymmetricMesh; 4 blocks). Lid against irregular frequencies on the flap's
waterplane at z = -LID_DEPTH, meshed on the same grid as the flap's waterline.
Hydrostatics on plain (merged) closed hulls; the flap's stiffness includes the weight term about the
CG (zero lever there), so K55 < 0 about the CG, as in WAMIT's and the reference's files.

Frequencies: 0.15 ... 3.0 rad/s step 0.05, 3.1 ... 5.0 step 0.1, and omega = inf at 10.9 m depth.

Usage:  .venv/bin/python resources/bem/oswec.py [--output PATH] [--panel H] [--panel-base H]
            [--base-top Z] [--omegas "w1,..."] [--method direct|indirect] [--no-lid]
The run prints hydrostatic checks, damping spikes/decay, and a comparison with the reference
Capytaine 2.3.1 OSWEC run ($HYDRO_REFERENCE_DIR or ../shared/reference; skipped if absent).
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
RHO = 1000.0
G = 9.81
DEPTH = 10.9
WAVE_DIRECTION_DEG = 0.0
FLAP = dict(name="flap", mass=127_000.0, cog=np.array([0.0, 0.0, -3.9]))
BASE = dict(name="base", mass=None, cog=np.array([0.0, 0.0, -10.9]))   # mass = rho V (set below)

HALF_WIDTH = 9.0        # m (flap and base are 18 m wide)
HALF_THICK = 0.9        # m (1.8 m thick)
R_BOTTOM = 0.9          # m, radius of the rounded bottom
Z_ROUND = -8.5          # m, axis of the rounded bottom
Y_CORNER = HALF_WIDTH - R_BOTTOM
Z_BASE_TOP = -9.4       # m
LID_DEPTH = 0.05        # m

# 0.15 ... 3.0 rad/s step 0.05, then 3.1 ... 5.0 rad/s step 0.1 (78 values); omega = inf as well.
# Capytaine 3.0.0's finite-depth Green function refuses kh < 0.1 and its Prony decomposition fails
# below kh ~ 0.15 (omega = 0.1: kh = 0.106, 0.12: 0.127 fail; 0.15: 0.159 works) at 10.9 m.
OMEGAS = np.round(np.concatenate([np.arange(3, 61) * 0.05, 3.0 + np.arange(1, 21) * 0.1]), 10)
PANEL = 0.45            # m, nominal panel size on the flap and the lid
PANEL_BASE = 0.9        # m, nominal panel size on the base
IRF_RAD_T = np.round(np.arange(0, 1001) * 0.04, 10)   # 0 ... 40 s
IRF_EXC_T = np.round(np.arange(-400, 401) * 0.1, 10)  # -40 ... 40 s

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------------------------
# Mesh (quarter x >= 0, y >= 0)
def flap_quarter(h, lid_depth):
    R = R_BOTTOM
    n_phi = max(3, int(np.ceil(0.5 * np.pi * R / h)))          # quarter circle of the bottom
    n_s = max(2, int(np.ceil(R / h)))                           # across the corner / the half thickness
    zs = np.concatenate([bh.nodes(Z_ROUND, -lid_depth, h, refine_b=1.5 * lid_depth), [0.0]])
    ys = np.concatenate([bh.nodes(0.0, Y_CORNER, h)[:-1], np.linspace(Y_CORNER, HALF_WIDTH, n_s + 1)])
    xs = np.linspace(0.0, HALF_THICK, n_s + 1)
    phis = np.linspace(0.0, 0.5 * np.pi, n_phi + 1)
    s = np.linspace(0.0, 1.0, n_s + 1)
    y_mid = ys[ys <= Y_CORNER + 1e-12]

    def front(Y, Z):      # x = +0.9
        return np.stack([np.full_like(Y, HALF_THICK), Y, Z], axis=-1)

    def end(X, Z):        # y = +9
        return np.stack([X, np.full_like(X, HALF_WIDTH), Z], axis=-1)

    def cylinder(P, Y):   # half-cylinder along y, phi from the bottom (x = 0) to the side (x = R)
        return np.stack([R * np.sin(P), Y, Z_ROUND - R * np.cos(P)], axis=-1)

    def corner_a(P, S):   # on the x-z cylinder, |y| - 8.1 <= x
        return np.stack([R * np.sin(P), Y_CORNER + S * R * np.sin(P), Z_ROUND - R * np.cos(P)], axis=-1)

    def corner_b(P, S):   # on the y-z cylinder, x <= |y| - 8.1
        return np.stack([S * R * np.sin(P), Y_CORNER + R * np.sin(P), Z_ROUND - R * np.cos(P)], axis=-1)

    hull = bh.assemble([bh.grid_patch(front, ys, zs), bh.grid_patch(end, xs, zs),
                        bh.grid_patch(cylinder, phis, y_mid), bh.grid_patch(corner_a, phis, s),
                        bh.grid_patch(corner_b, phis, s)],
                       interior=(0.0, 0.0, -4.0), name="flap_quarter")
    lid = bh.assemble([bh.grid_patch(lambda X, Y: np.stack([X, Y, np.full_like(X, -lid_depth)], axis=-1), xs, ys)],
                      down=True, name="flap_lid_quarter")
    return hull, lid


def base_quarter(h, closed=False, z_top=Z_BASE_TOP):
    z0, z1 = -DEPTH, z_top
    xs = bh.nodes(0.0, HALF_THICK, h)
    ys = bh.nodes(0.0, HALF_WIDTH, h)
    zs = bh.nodes(z0, z1, h)
    patches = [bh.grid_patch(lambda X, Y: np.stack([X, Y, np.full_like(X, z1)], axis=-1), xs, ys),
               bh.grid_patch(lambda Y, Z: np.stack([np.full_like(Y, HALF_THICK), Y, Z], axis=-1), ys, zs),
               bh.grid_patch(lambda X, Z: np.stack([X, np.full_like(X, HALF_WIDTH), Z], axis=-1), xs, zs)]
    if closed:      # bottom face on the sea floor: only for the hydrostatics
        patches.append(bh.grid_patch(lambda X, Y: np.stack([X, Y, np.full_like(X, z0)], axis=-1), xs, ys))
    return bh.assemble(patches, interior=(0.0, 0.0, 0.5 * (z0 + z1)), name="base_quarter")


def build_bodies(h, lid_depth, lids=True, h_base=PANEL_BASE, z_base_top=Z_BASE_TOP):
    fq, lq = flap_quarter(h, lid_depth)
    bq = base_quarter(h_base, z_top=z_base_top)
    flap_mesh = bh.quarter_symmetric(fq, name="flap_hull")
    flap_lid = bh.quarter_symmetric(lq, name="flap_lid")
    base_mesh = bh.quarter_symmetric(bq, name="base_hull")
    base_closed = bh.quarter_symmetric(base_quarter(h_base, closed=True, z_top=z_base_top)).merged()
    # Base mass = rho V of the closed box
    v_base = float(cpt.FloatingBody(mesh=base_closed).volume)
    BASE["mass"] = RHO * v_base
    flap = cpt.FloatingBody(mesh=flap_mesh, lid_mesh=flap_lid if lids else None,
                            dofs=cpt.rigid_body_dofs(rotation_center=FLAP["cog"]),
                            center_of_mass=FLAP["cog"], mass=FLAP["mass"], name=FLAP["name"])
    base = cpt.FloatingBody(mesh=base_mesh, dofs=cpt.rigid_body_dofs(rotation_center=BASE["cog"]),
                            center_of_mass=BASE["cog"], mass=BASE["mass"], name=BASE["name"])
    return [flap, base], [flap_mesh.merged(), base_closed]


def hydrostatics(mesh, spec, checks):
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=spec["cog"]),
                            center_of_mass=spec["cog"], mass=spec["mass"], name=spec["name"] + "_closed")
    hs = body.compute_hydrostatics(rho=RHO, g=G)
    K = bh.clean(hs["hydrostatic_stiffness"].sel(influenced_dof=bh.DOF_NAMES, radiating_dof=bh.DOF_NAMES).values)
    V = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[:2] = np.where(np.abs(cb[:2]) < 1e-9, 0.0, cb[:2])
    area, ix, iy = checks
    k33 = RHO * G * area
    k44 = RHO * G * (ix + V * (cb[2] - spec["cog"][2]))
    k55 = RHO * G * (iy + V * (cb[2] - spec["cog"][2]))
    ok = (abs(K[2, 2] - k33) <= 1e-6 * max(1.0, abs(k33)) and abs(K[3, 3] / k44 - 1) < 3e-3
          and abs(K[4, 4] / k55 - 1) < 3e-3)
    return K, V, cb, ok, (k33, k44, k55)


# ---------------------------------------------------------------------------------------------
def solve(bodies, omegas, method):
    both = bodies[0] + bodies[1]
    m = both.mesh_including_lid
    assert isinstance(m, cpt.ReflectionSymmetricMesh) and isinstance(m.half, cpt.ReflectionSymmetricMesh), \
        "symmetry lost when joining"
    solver = cpt.BEMSolver(method=method, green_function=bh.green_function())
    labels = bh.dof_labels([b.name for b in bodies])
    progress = sys.stderr.isatty()
    finite = xr.Dataset(coords={"omega": omegas, "radiating_dof": labels,
                                "wave_direction": [np.radians(WAVE_DIRECTION_DEG)],
                                "water_depth": [DEPTH], "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(finite, both, progress_bar=progress, hydrostatics=False)
    ds_inf = None
    try:
        infinite = xr.Dataset(coords={"omega": [np.inf], "radiating_dof": labels, "water_depth": [DEPTH],
                                      "rho": [RHO], "g": [G]})
        ds_inf = solver.fill_dataset(infinite, both, progress_bar=False, hydrostatics=False)
    except Exception as e:      # noqa: BLE001 - report and go on without A(inf)
        print(f"omega = inf not solved at depth {DEPTH} m: {type(e).__name__}: {e}")
    return both, labels, ds, ds_inf


# ---------------------------------------------------------------------------------------------
def compare(w, A, B, X, A_inf, props, ref):
    nc = ref / "bem" / "capytaine" / "oswec" / "oswec_hydrodynamics.nc"
    if not nc.is_file():
        return
    ds = xr.open_dataset(nc)
    wr = ds.omega.values
    Ar = ds.added_mass.transpose("influenced_dof", "radiating_dof", "omega").values
    Br = ds.radiation_damping.transpose("influenced_dof", "radiating_dof", "omega").values
    Xr = (ds.excitation_force.sel(complex="re") + 1j * ds.excitation_force.sel(complex="im")).sel(
        wave_direction=0.0).transpose("influenced_dof", "omega").values
    good = np.all(np.isfinite(Ar.reshape(-1, len(wr))), axis=0)

    def at(M, i, j, om):
        return float(np.interp(om, wr[good], M[i, j, good]))

    print(f"\nComparison with the reference Capytaine 2.3.1 run ({nc}; no lid, rotation centres at the "
          "same points), gaps in %")
    print(f"{'omega':>5} | {'term':>4} | {'A this':>10} {'A ref':>10} {'gap':>6} | {'B this':>10} {'B ref':>10} {'gap':>6}")
    def picks(oms):
        ks = []
        for om in oms:
            k = int(np.argmin(np.abs(w - om)))
            if abs(w[k] - om) < 0.05 and k not in ks:
                ks.append(k)
        return ks

    for k in picks((0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0)):
        for name, (i, j) in (("55", (4, 4)), ("11", (0, 0)), ("15", (0, 4)), ("33", (2, 2))):
            a, b = A[i, j, k], B[i, j, k]
            ar, br = at(Ar, i, j, w[k]), at(Br, i, j, w[k])
            print(f"{w[k]:5.2f} | {name:>4} | {a:10.4g} {ar:10.4g} {bh.gap(a, ar):+6.1f} | {b:10.4g} {br:10.4g} {bh.gap(b, br):+6.1f}")
    d = FLAP["cog"][2] - (-8.9)      # CG above the hinge (m)
    print(f"\n{'omega':>5} | {'|X5| this':>10} {'ref':>10} {'gap':>6} | {'|X1| this':>10} {'ref':>10} {'gap':>6} | "
          f"{'phase X5 this/ref (deg)':>24} | {'|X5 hinge| this':>15} {'ref':>10} {'gap':>6}")
    for k in picks((0.26, 0.5, 0.8, 1.0, 1.26, 1.57, 2.0, 3.0)):
        x5, x1 = X[4, 0, k], X[0, 0, k]
        # the reference is in Capytaine's convention: conjugate for WAMIT's
        x5r = np.conj(np.interp(w[k], wr[good], Xr[4, good].real) + 1j * np.interp(w[k], wr[good], Xr[4, good].imag))
        x1r = np.conj(np.interp(w[k], wr[good], Xr[0, good].real) + 1j * np.interp(w[k], wr[good], Xr[0, good].imag))
        xh, xhr = abs(x5 + d * x1), abs(x5r + d * x1r)       # moment about the hinge: M_cg + d F_x
        print(f"{w[k]:5.2f} | {abs(x5):10.4g} {abs(x5r):10.4g} {bh.gap(abs(x5), abs(x5r)):+6.1f} | {abs(x1):10.4g} "
              f"{abs(x1r):10.4g} {bh.gap(abs(x1), abs(x1r)):+6.1f} | {np.degrees(np.angle(x5)):10.1f} {np.degrees(np.angle(x5r)):10.1f}"
              f" | {xh:15.4g} {xhr:10.4g} {bh.gap(xh, xhr):+6.1f}")
    # About the hinge: the flap pitch added inertia and damping that the 1-dof model sees
    print("\nFlap pitch about the hinge (A55 + 2 d A15 + d^2 A11 with d = z_cg - z_hinge = 5 m; this / reference):")
    for k in picks((0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0)):
        def hinge(M, get):
            return get(M, 4, 4) + 2 * d * get(M, 0, 4) + d * d * get(M, 0, 0)
        ah = hinge(A, lambda M, i, j: M[i, j, k])
        bhh = hinge(B, lambda M, i, j: M[i, j, k])
        ahr = hinge(Ar, lambda M, i, j: at(M, i, j, w[k]))
        bhr = hinge(Br, lambda M, i, j: at(M, i, j, w[k]))
        print(f"  omega {w[k]:4.2f}: A_h {ah:.4g} / {ahr:.4g} ({bh.gap(ah, ahr):+.1f} %), "
              f"B_h {bhh:.4g} / {bhr:.4g} ({bh.gap(bhh, bhr):+.1f} %)")

    for k in (0, 1):
        f = ref / "bem" / "capytaine" / "oswec" / f"Hydrostatics_{k}.dat"
        kh = ref / "bem" / "capytaine" / "oswec" / f"KH_{k}.dat"
        if f.is_file() and kh.is_file():
            txt = f.read_text()
            vol = float(txt.split("Displacement =")[1].split()[0])
            zb = float(txt.split("XF =")[3].split()[0])
            khm = np.loadtxt(kh)
            p = props[k]
            print(f"  {p['name']}: V = {p['disp_vol']:.2f} m^3 vs {vol:.2f} ({bh.gap(p['disp_vol'], vol):+.2f} %), "
                  f"z_b = {p['cb'][2]:.4f} vs {zb:.4f} m, K33 = {p['K_hs'][2, 2]:.5g} vs {khm[2, 2]:.5g}, "
                  f"K44 = {p['K_hs'][3, 3]:.5g} vs {khm[3, 3]:.5g}, K55 = {p['K_hs'][4, 4]:.5g} vs {khm[4, 4]:.5g}")


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "oswec.h5")
    ap.add_argument("--panel", type=float, default=PANEL)
    ap.add_argument("--panel-base", type=float, default=PANEL_BASE)
    ap.add_argument("--base-top", type=float, default=Z_BASE_TOP, help="z of the base top (tests)")
    ap.add_argument("--method", default="direct", choices=["direct", "indirect"])
    ap.add_argument("--omegas", default=None, help="comma-separated list (tests), default: the file's grid")
    ap.add_argument("--no-lid", action="store_true")
    args = ap.parse_args()

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    print(f"Capytaine {cpt.__version__}; method {args.method}; water depth {DEPTH} m")
    omegas = OMEGAS if args.omegas is None else np.array([float(x) for x in args.omegas.split(",")])

    bodies, closed = build_bodies(args.panel, LID_DEPTH, lids=not args.no_lid, h_base=args.panel_base,
                                  z_base_top=args.base_top)
    for b in bodies:
        lid_txt = f", lid {b.lid_mesh.nb_faces} panels at z = {-LID_DEPTH:g} m" if b.lid_mesh is not None else ""
        print(f"Mesh {b.name}: hull {b.mesh.nb_faces} panels ({b.mesh.half.half.nb_faces} per quarter){lid_txt}")
    print(f"lowest allowed lid position for omega_max = {omegas.max():g} rad/s: "
          f"{closed[0].lowest_lid_position(omegas.max()):.3f} m")

    props = []
    flap_checks = (4 * HALF_WIDTH * HALF_THICK, (2 * HALF_THICK) * (2 * HALF_WIDTH) ** 3 / 12,
                   (2 * HALF_WIDTH) * (2 * HALF_THICK) ** 3 / 12)
    for spec, mesh, checks in ((FLAP, closed[0], flap_checks), (BASE, closed[1], (0.0, 0.0, 0.0))):
        K, V, cb, ok, (k33, k44, k55) = hydrostatics(mesh, spec, checks)
        print(f"Hydrostatics {spec['name']}: V = {V:.3f} m^3, cb = {cb.round(4)}, K33 = {K[2, 2]:.6g} N/m (rho g A_wp = "
              f"{k33:.6g}), K44 = {K[3, 3]:.6g} ({k44:.6g}), K55 = {K[4, 4]:.6g} N·m/rad ({k55:.6g}); "
              f"mass {spec['mass']:.6g} kg, rho V = {RHO * V:.6g} kg")
        if not ok:
            sys.exit("hydrostatic stiffness check failed")
        props.append(dict(name=spec["name"], cg=spec["cog"], cb=cb, disp_vol=V, K_hs=K))

    t_solve = time.perf_counter()
    both, labels, ds, ds_inf = solve(bodies, omegas, args.method)
    t_solve = time.perf_counter() - t_solve
    print(f"BEM solve: {len(omegas)} frequencies{' + infinity' if ds_inf is not None else ''}, 12 radiation + 1 "
          f"diffraction problems each: {t_solve:.1f} s")

    w = ds.omega.values
    A = bh.as_matrix(ds.added_mass, labels)
    B = bh.as_matrix(ds.radiation_damping, labels)
    A_inf = bh.as_matrix(ds_inf.added_mass, labels)[:, :, 0] if ds_inf is not None else None
    X = bh.as_force(ds.excitation_force, labels)
    X_fk = bh.as_force(ds.Froude_Krylov_force, labels)
    X_sc = bh.as_force(ds.diffraction_force, labels)
    bh.check_and_report(w, B, labels, dict((("A", A), ("B", B), ("X", X)) + ((("A_inf", A_inf),) if A_inf is not None else ())))

    attrs = {
        "description": "OSWEC: flap (18 x 1.8 m, rounded bottom) on a fixed base, water depth 10.9 m, rho 1000. "
                       "WEC-Sim BEMIO layout, normalized values.",
        "generated_by": "resources/bem/oswec.py",
        "capytaine_version": cpt.__version__,
        "bem_method": args.method,
        "green_function": f"Delhommeau {bh.GREEN_FUNCTION_SETTINGS}",
        "mesh": "; ".join(f"{b.name}: {b.mesh.nb_faces} panels" + (f", lid {b.lid_mesh.nb_faces} panels at z = "
                                                                   f"{-LID_DEPTH:g} m" if b.lid_mesh is not None else "")
                          for b in bodies) + " (xOz and yOz symmetries)",
        "added_mass_inf_freq": "Capytaine omega = inf solve" if A_inf is not None else "absent",
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    bh.write_bemio(args.output, rho=RHO, g=G, water_depth=DEPTH, w=w, wave_dirs_deg=[WAVE_DIRECTION_DEG],
                   bodies=props, A=A, B=B, X=X, X_fk=X_fk, X_sc=X_sc, A_inf=A_inf,
                   irf_rad_t=IRF_RAD_T, irf_exc_t=IRF_EXC_T, attrs=attrs)
    print(f"Wrote {args.output} ({args.output.stat().st_size / 1024:.0f} KiB); total run time "
          f"{time.perf_counter() - t0:.1f} s")

    ref = bh.reference_dir()
    if ref is not None:
        compare(w, A, B, X, A_inf, props, ref)


if __name__ == "__main__":
    main()
