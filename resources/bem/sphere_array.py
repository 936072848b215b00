#!/usr/bin/env python3
"""Capytaine 3.0.0 runs for WEC farms: arrays of the IEA OES Task 10 sphere -> WEC-Sim BEMIO .h5
(resources/bem/sphere_array_1x1.h5, _2x1, _2x2, _3x3), with the full body-to-body blocks.

Device: the sphere of sphere.py (radius R = 5 m, centre on the mean waterline, mass 261.8e3 kg =
rho V, centre of gravity 2 m below the centre; ../shared/reference/README.md), one per array site.
Infinite depth, rho = 1000 kg/m^3, g = 9.81 m/s^2, waves along +x (heading 0 deg).

Layouts (issue 16 item 3): rows x columns on a square grid of spacing S = 30 m (3 diameters)
centre to centre, centred on the origin, columns along x (the wave direction), rows along y:
  1x1: the single sphere on the same mesh (the isolated device of the interaction factor);
  2x1: two spheres one behind the other along x, at x = -15, +15;
  2x2: x, y in {-15, +15};
  3x3: x, y in {-30, 0, +30}.
Bodies are numbered row by row from the most negative y, and along +x within a row: body k of
row r, column c is number r * ncols + c + 1, named `s<r+1><c+1>` (the body names in the file).

All six dofs of every body about its own centre of gravity (the file's `properties/cg`), and every
block between two bodies (the 6N x 6N added mass and damping, the excitation of each body in the
array, diffraction among them included).

Mesh: per sphere, Capytaine's mesh_sphere with resolution (16, 32) clipped to its immersed half:
8 x 32 = 256 panels, a panel about 1 m wide at the waterline (the wave length at 4 rad/s is 3.9 m,
so 4 panels per wave at the highest frequency; the sphere's heave damping there is 2 % of its
peak). Lids against irregular frequencies at z = -0.25 m (Capytaine's generate_lid). Coarse on
purpose: these files serve the array verification (the time-domain run against the frequency-domain
solution of the same coefficients), not a comparison with a finer BEM run; sphere.py has the fine
single sphere (9 920 panels).

Frequencies: 0.1 ... 4.0 rad/s, step 0.1 (40 values), and omega = inf for the infinite-frequency
added mass. No impulse response is written (the host computes K(t) from B(w) on the run's step):
that keeps the 3x3 file near 2 MB, where a 20 s K(t) at 0.01 s would add 47 MB.

Hydrostatics: one sphere's (a plain copy of the hull, about its centre of gravity, the weight term
included), the same for every body; checked against K33 = rho g A_wp and
K44 = K55 = rho g (I_wp + V (z_b - z_g)) to 1 %, A_wp and I_wp those of the mesh's waterline (a
regular 32-gon inscribed in the circle: A_wp 0.6 % below pi R^2). K33 matches to 1e-6; K44 is
0.6 % below (Capytaine's I_wp from the hull panels is 481.6 m^4, the 32-gon's 484.6). The faceted hull's volume is
1.6 % below the exact 261.8 m^3; the cases take mass = "equilibrium" (rho V of the file).

Usage:  .venv/bin/python resources/bem/sphere_array.py [--layout 1x1|2x1|2x2|3x3|all] [--spacing S]
            [--resolution NT,NP] [--output-dir DIR]
"""

import argparse
import functools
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
R = 5.0
MASS = 261.8e3                         # kg, rho V of the exact hemisphere (for Capytaine only)
CG_BELOW_CENTRE = 2.0                  # m
SPACING = 30.0                         # m, centre to centre
LID_DEPTH = 0.25                       # m
RESOLUTION = (16, 32)                  # mesh_sphere (theta, phi) of the whole sphere
OMEGAS = np.round(np.arange(1, 41) * 0.1, 10)   # 0.1 ... 4.0 rad/s
WAVE_DIRECTION_DEG = 0.0
LAYOUTS = {"1x1": (1, 1), "2x1": (1, 2), "2x2": (2, 2), "3x3": (3, 3)}   # (rows along y, columns along x)


def sites(layout, spacing):
    """[(name, x, y)] of the layout, row by row from the most negative y, +x within a row."""
    rows, cols = LAYOUTS[layout]
    xs = (np.arange(cols) - (cols - 1) / 2) * spacing
    ys = (np.arange(rows) - (rows - 1) / 2) * spacing
    return [(f"s{r + 1}{c + 1}", float(xs[c]), float(ys[r])) for r in range(rows) for c in range(cols)]


def sphere_body(name, x, y, resolution, lid=True):
    """The sphere at site (x, y): hull and lid meshed once at the origin and translated, so that
    every body of an array has the same mesh (generate_lid meshes on a grid fixed in space: made
    at each site, the lids had 66 to 89 panels and broke the layout's symmetry)."""
    cg = (x, y, -CG_BELOW_CENTRE)
    hull0 = cpt.mesh_sphere(radius=R, center=(0.0, 0.0, 0.0), resolution=resolution).immersed_part()
    hull = hull0.translated((x, y, 0.0), name=f"{name}_hull")
    lid_mesh = hull0.generate_lid(z=-LID_DEPTH).translated((x, y, 0.0), name=f"{name}_lid") if lid else None
    return cpt.FloatingBody(mesh=hull, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=cg),
                            center_of_mass=cg, mass=MASS, name=name)


def hydrostatics(resolution):
    """K_hs (6x6) about the centre of gravity with the weight term, V, centre of buoyancy (relative
    to the sphere's centre), for the sphere at the origin; stops when the analytic check fails."""
    body = sphere_body("check", 0.0, 0.0, resolution, lid=False)
    hs = body.compute_hydrostatics(rho=RHO, g=G)
    K = bh.clean(hs["hydrostatic_stiffness"].sel(influenced_dof=bh.DOF_NAMES, radiating_dof=bh.DOF_NAMES).values)
    V = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[np.abs(cb) < 1e-9] = 0.0
    # the faceted waterline is a regular polygon of resolution[1] sides on the circle of radius R
    area, i_wp = bh.polygon_area_moments(R, resolution[1])
    k33 = RHO * G * area
    k44 = RHO * G * (i_wp + V * (cb[2] + CG_BELOW_CENTRE))
    print(f"Hydrostatics: V = {V:.2f} m^3 (exact {2 / 3 * np.pi * R ** 3:.2f}), z_b = {cb[2]:.4f} m, "
          f"K33 = {K[2, 2]:.6g} (rho g A_wp = {k33:.6g}), K44 = {K[3, 3]:.6g}, K55 = {K[4, 4]:.6g} "
          f"(rho g (I_wp + V (z_b - z_g)) = {k44:.6g})")
    if not (abs(K[2, 2] / k33 - 1) < 1e-3 and abs(K[3, 3] / k44 - 1) < 1e-2 and abs(K[4, 4] / k44 - 1) < 1e-2):
        sys.exit("hydrostatic stiffness check failed")
    return K, V, cb


def solve(bodies, omegas):
    both = functools.reduce(lambda a, b: a + b, bodies)
    solver = cpt.BEMSolver(method="direct")
    # a joined body prefixes its dofs with the body names; a single body keeps the plain names
    labels = bh.dof_labels([b.name for b in bodies]) if len(bodies) > 1 else list(bh.DOF_NAMES)
    progress = sys.stderr.isatty()
    finite = xr.Dataset(coords={"omega": omegas, "radiating_dof": labels,
                                "wave_direction": [np.radians(WAVE_DIRECTION_DEG)],
                                "water_depth": [np.inf], "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(finite, both, progress_bar=progress, hydrostatics=False)
    infinite = xr.Dataset(coords={"omega": [np.inf], "radiating_dof": labels, "water_depth": [np.inf],
                                  "rho": [RHO], "g": [G]})
    ds_inf = solver.fill_dataset(infinite, both, progress_bar=False, hydrostatics=False)
    return labels, ds, ds_inf


def run(layout, spacing, resolution, out_dir):
    t0 = time.perf_counter()
    K, V, cb = hydrostatics(resolution)
    places = sites(layout, spacing)
    bodies = [sphere_body(name, x, y, resolution) for name, x, y in places]
    n_panels = sum(b.mesh.nb_faces + b.lid_mesh.nb_faces for b in bodies)
    print(f"Layout {layout}: {len(bodies)} spheres, spacing {spacing:g} m; {bodies[0].mesh.nb_faces} hull + "
          f"{bodies[0].lid_mesh.nb_faces} lid panels each, {n_panels} in all")
    labels, ds, ds_inf = solve(bodies, OMEGAS)
    w = ds.omega.values
    A = bh.as_matrix(ds.added_mass, labels)
    B = bh.as_matrix(ds.radiation_damping, labels)
    A_inf = bh.as_matrix(ds_inf.added_mass, labels)[:, :, 0]
    X = bh.as_force(ds.excitation_force, labels)
    bh.check_and_report(w, B, labels, dict((("A", A), ("B", B), ("A_inf", A_inf), ("X", X))))
    # interaction: the largest heave-heave cross damping relative to the diagonal, per pair kind
    n = len(bodies)
    b33 = np.array([[np.abs(B[6 * i + 2, 6 * j + 2]).max() for j in range(n)] for i in range(n)])
    off = b33[~np.eye(n, dtype=bool)].max() / np.diag(b33).max() if n > 1 else 0.0
    print(f"Interaction: max over pairs of max_w |B33_ij| / max_w B33_ii = {off:.3f}")
    props = [dict(name=name, cg=np.array([x, y, -CG_BELOW_CENTRE]), cb=np.array([x, y, cb[2]]), disp_vol=V, K_hs=K)
             for name, x, y in places]
    attrs = {
        "description": f"Array {layout} of the IEA OES Task 10 sphere (R 5 m), spacing {spacing:g} m, infinite "
                       "depth, rho 1000. WEC-Sim BEMIO layout, normalized values, full body-to-body blocks, "
                       "no impulse responses (see resources/bem/sphere_array.py).",
        "generated_by": "resources/bem/sphere_array.py",
        "capytaine_version": cpt.__version__,
        "bem_method": "direct",
        "mesh": f"per sphere mesh_sphere resolution {resolution} immersed: {bodies[0].mesh.nb_faces} panels, "
                f"lid {bodies[0].lid_mesh.nb_faces} panels at z = {-LID_DEPTH:g} m",
    }
    out = out_dir / f"sphere_array_{layout}.h5"
    out.parent.mkdir(parents=True, exist_ok=True)
    bh.write_bemio(out, rho=RHO, g=G, water_depth=np.inf, w=w, wave_dirs_deg=[WAVE_DIRECTION_DEG],
                   bodies=props, A=A, B=B, X=X, A_inf=A_inf, irf_rad_t=None, irf_exc_t=None, attrs=attrs)
    print(f"Wrote {out} ({out.stat().st_size / 1024:.0f} KiB) in {time.perf_counter() - t0:.1f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--layout", default="all", choices=[*LAYOUTS, "all"])
    ap.add_argument("--spacing", type=float, default=SPACING)
    ap.add_argument("--resolution", default=",".join(map(str, RESOLUTION)))
    ap.add_argument("--output-dir", type=Path, default=bh.HERE)
    args = ap.parse_args()
    cpt.set_logging("WARNING")
    resolution = tuple(int(v) for v in args.resolution.split(","))
    print(f"Capytaine {cpt.__version__}")
    for layout in (LAYOUTS if args.layout == "all" else [args.layout]):
        run(layout, args.spacing, resolution, args.output_dir)


if __name__ == "__main__":
    main()
