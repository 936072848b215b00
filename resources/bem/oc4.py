#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the OC4 DeepCwind semi-submersible (columns only) -> WEC-Sim BEMIO .h5
(resources/bem/oc4.h5).

Case: water depth 200 m, rho = 1025 kg/m^3, g = 9.81 m/s^2, heading 0 deg (waves along +x). One body,
six dofs about the waterline origin (0, 0, 0) (= `properties/cg` of the file, like the WAMIT reference
file; the host moves the coefficients to the CG, z = -7.53 m).

Geometry: Robertson, A. et al., "Definition of the Semisubmersible Floating System for Phase II of
OC4", NREL/TP-5000-60601 (2014), Table 3-1 and Fig. 3-1. Only the columns, as in NREL's WAMIT model
(the pontoons and braces are Morison members in HydroDyn):
  main column:   diameter 6.5 m, axis (0, 0), from z = -20 m through the waterline;
  upper columns: diameter 12 m, from z = -14 m through the waterline, axes on a circle of radius
                 50/sqrt(3) = 28.8675 m (50 m between the columns): (-28.8675, 0), (14.4338, +-25);
  base columns:  diameter 24 m (heave plates), z = -20 ... -14 m, same axes: a flat bottom at
                 z = -20 m and a closed annular top (r = 6 ... 12 m) at z = -14 m.
  Orientation as in OpenFAST's OC4 deck: one column on the -x axis (MoorDyn's fairlead (-40.868, 0,
  -14) is 12 m beyond its axis). Exact immersed volume 13 556.8 m^3, waterplane 372.47 m^2.

Mesh: only the immersed part (z <= 0), built here from meridian profiles of each column (structured
quadrilateral strips around the column's own axis, triangles at the centres of the bottom disks; the
azimuthal count of each strip follows its radius, so the strips need not be conforming). The
vertices sit on area-preserving radii (r sqrt(dphi / sin dphi)), so that each faceted section has
the circle's area. With inscribed polygons A33(0) converges from below (1.418e7 kg on this mesh,
1.440e7 on the finest tried), with these radii from above (1.459e7 here, 1.453e7 on the finest).
Panels of PANEL (1.0 m) above z = Z_FINE (-4 m), PANEL_DEEP (2.0 m) below, refined to EDGE (0.25 m)
at the sharp edges of the heave plates and of the main column's bottom, and to LID_DEPTH (0.1 m) at
the waterline: 4 488 hull panels. Lids against irregular frequencies (the columns' interior
eigenfrequencies are at 1.7-2.4 rad/s): disks at z = -LID_DEPTH in each column, normals down, their
rims on the hull's vertex ring at that depth, 474 panels. Symmetry: the body is dihedral (D3:
three-fold rotation about Oz, mirror y -> -y). The script meshes only the sector 120 deg <= theta <=
180 deg (y >= 0: half of the column on the -x axis, a sixth of the main column) and hands Capytaine
RotationSymmetricMesh(ReflectionSymmetricMesh(sector, 'xOz'), n=3) for the hull and for the lid;
the solver then builds 1/6 of the influence matrices and solves three blocks of 1/3 of the size.
Mesh convergence (README.md): A11, A33, A55 within 0.7 % of a coarser mesh (1.5 / 3.0 / 0.4 m) and
within 0.3 % of a finer one (1.0 / 1.4 / 0.15 m) at 0.05, 0.6 and 1.5 rad/s.

BEM: direct method, the shared Green-function table (bemio_h5.green_function). The Green function of
the 200 m depth below OMEGA_DEEP = 0.5 rad/s, the infinite-depth one from there up (kh >= 5.1; the run
checks the switch at 0.5 rad/s); omega = inf in infinite depth. Capytaine 3.0.0 cannot evaluate the
finite-depth Green function below kh ~ 0.15 (0.03 rad/s at 200 m), so the file starts at 0.04 rad/s.
The zero-frequency limit is solved as well, in infinite depth only (Capytaine has no finite-depth
omega = 0), and printed, not written.
Frequencies: 0.04, 0.05, 0.06 ... 0.20 (step 0.02), 0.25 ... 2.0 (step 0.05), 2.1 ... 3.0 (step 0.1)
rad/s: 56 values, and omega = inf.

Hydrostatics: Capytaine's, on a finely faceted, watertight copy of the same hull (0.3 m facets around,
0.5 m radial steps on the horizontal faces) without symmetry; about the waterline origin, with the centre of mass put at the origin so that no weight
term enters (the WAMIT reference file's convention: buoyancy terms only, K44 = K55 = rho g (I_wp +
V z_b)). Checked against the exact circular values.

Run time: 413 s on the 2-core machine with another build running (see README.md, "OC4"), peak
memory 0.9 GB, plus about 4 minutes once to build the Green-function table if it is not cached.
Capytaine 3.0.0 keeps every frequency's dihedral matrices in a class-level cache (0.3-0.6 GB per
frequency here): `patch_nested_block_circulant_cache` keeps them on the matrix instead.

Usage:  .venv/bin/python resources/bem/oc4.py [--output PATH] [--panel H] [--panel-deep H] [--edge H]
            [--omegas "w1,..."] [--depth D|inf] [--mesh-only]
The run prints hydrostatic checks, damping spikes/decay, and a comparison with the WAMIT/BEMIO file
bem/bemio/deepcwind_oc4.h5 of $HYDRO_REFERENCE_DIR or ../shared/reference (skipped if absent).
"""

import argparse
import os
import resource
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # before numpy: see sphere.py / README.md

import h5py
import numpy as np
import xarray as xr

import capytaine as cpt

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bemio_h5 as bh   # noqa: E402

# ---------------------------------------------------------------------------------------------
RHO = 1025.0
G = 9.81
DEPTH = 200.0
WAVE_DIRECTIONS_DEG = (0.0, 180.0)    # 0 deg is written; 180 deg only for the comparison (orientation)

# Geometry (NREL/TP-5000-60601, Table 3-1), m
R_OFFSET = 50.0 / np.sqrt(3.0)        # 28.8675: column axes on this circle, one on the -x axis
R_MAIN, Z_MAIN = 3.25, -20.0          # main column radius, bottom
R_UPPER, Z_UPPER = 6.0, -14.0         # upper columns radius, bottom (= top of the base columns)
R_BASE, Z_BASE = 12.0, -20.0          # base columns radius, bottom
OFFSET_AXES = [(R_OFFSET * np.cos(t), R_OFFSET * np.sin(t)) for t in (np.pi, -np.pi / 3, np.pi / 3)]

# Mesh
PANEL = 1.0          # m, panels above Z_FINE (the waterline region) and on the lids
PANEL_DEEP = 2.0     # m, panels below Z_FINE
EDGE = 0.25          # m, first panel at the heave plates' and the main column's sharp edges
Z_FINE = -4.0
LID_DEPTH = 0.1      # m, lids at z = -LID_DEPTH (lowest allowed for 3 rad/s: about -1.0 m)
H_HYDRO = 0.3        # m, azimuthal facet size of the hydrostatics mesh (the 12 m and 3.25 m radii)
H_HYDRO_RADIAL = 0.5 # m, its radial step on the horizontal faces

# 0.04, 0.05, 0.06 ... 0.20 step 0.02; 0.25 ... 2.0 step 0.05 (the columns' interaction makes B11 and B55
# vary by a factor 2 within 0.2 rad/s between 0.9 and 2 rad/s); 2.1 ... 3.0 step 0.1: 56 values
OMEGAS = np.round(np.concatenate([[0.04, 0.05], np.arange(3, 11) * 0.02, 0.2 + np.arange(1, 37) * 0.05,
                                  2.0 + np.arange(1, 11) * 0.1]), 10)
OMEGA_DEEP = 0.5     # rad/s: kh = 5.1 at 200 m
IRF_RAD_T = np.round(np.arange(0, 601) * 0.1, 10)     # 0 ... 60 s (HydroDyn's RdtnTMax of the OC4 deck)
IRF_EXC_T = np.round(np.arange(-400, 401) * 0.1, 10)  # -40 ... 40 s
COMPARE_OMEGAS = (0.05, 0.1, 0.2, 0.4, 0.6, 1.0, 1.5)

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------------------------
# Mesh: surfaces of revolution about each column's own axis
def revolution_faces(rz, centre, phi0, phi1, h_az, *, n_min=1, uniform=False, area_preserving=True):
    """Faces of the surface swept by the (r, z) polyline `rz` around the vertical axis through
    `centre` (x, y), for azimuths phi0 ... phi1 (rad). Each strip between consecutive profile points
    gets its own azimuthal count, ceil((phi1 - phi0) * r_max / h_az) (at least n_min), so strips of a
    wall are conforming and rings of a disk are not (not needed with constant panels). A strip that
    starts or ends on the axis (r = 0) is made of triangles.

    Normals: outward when the profile goes counterclockwise in the (r, z) half-plane (body on the
    left), i.e. normal = dP/dphi x dP/ds; a horizontal profile towards larger r has downward normals.
    uniform: one azimuthal count for all strips (that of the largest radius): a watertight mesh.
    area_preserving: the vertices sit on the radius r sqrt(dphi / sin(dphi)), so that the polygon
    (azimuthal step dphi) has the area of the circle of radius r (an inscribed polygon of 38 sides
    has 0.45 % less area, and the heave plates' added mass, ~ r^3, 0.7 % less).
    Returns (vertices (n, 3), faces [list of 3 or 4 indices])."""
    rz = np.asarray(rz, float)
    verts, faces = [], []
    r_all = rz[:, 0].max()
    for (r0, z0), (r1, z1) in zip(rz[:-1], rz[1:]):
        n = max(n_min, int(np.ceil((phi1 - phi0) * (r_all if uniform else max(r0, r1)) / h_az - 1e-9)))
        phi = np.linspace(phi0, phi1, n + 1)
        dphi = (phi1 - phi0) / n
        scale = np.sqrt(dphi / np.sin(dphi)) if area_preserving else 1.0
        base = len(verts)
        for r, z in ((r0 * scale, z0), (r1 * scale, z1)):
            for p in phi:
                verts.append((centre[0] + r * np.cos(p), centre[1] + r * np.sin(p), z))
        for i in range(n):
            a, b = base + i, base + i + 1                       # on (r0, z0)
            c, d = base + n + 1 + i + 1, base + n + 1 + i       # on (r1, z1)
            # quad (phi_i, s0), (phi_i+1, s0), (phi_i+1, s1), (phi_i, s1): normal dP/dphi x dP/ds
            if r0 < 1e-12:
                faces.append([a, c, d])
            elif r1 < 1e-12:
                faces.append([a, b, d])
            else:
                faces.append([a, b, c, d])
    return np.array(verts), faces


def offset_column_profile(h, h_deep, edge, lid_depth):
    """Meridian (r, z) of an offset column, counterclockwise (outward normals): bottom disk, base
    wall, annular top of the base, upper-column wall up to the waterline."""
    s = bh.profile_points
    return s([
        ((0.0, Z_BASE), (R_BASE, Z_BASE), h_deep, dict(refine_end=edge)),
        ((R_BASE, Z_BASE), (R_BASE, Z_UPPER), h_deep, dict(refine_start=edge, refine_end=edge)),
        ((R_BASE, Z_UPPER), (R_UPPER, Z_UPPER), h_deep, dict(refine_start=edge)),
        ((R_UPPER, Z_UPPER), (R_UPPER, Z_FINE), h_deep, dict()),
        ((R_UPPER, Z_FINE), (R_UPPER, 0.0), h, dict(refine_end=lid_depth)),
    ])


def main_column_profile(h, h_deep, edge, lid_depth):
    s = bh.profile_points
    return s([
        ((0.0, Z_MAIN), (R_MAIN, Z_MAIN), h_deep, dict(refine_end=edge)),
        ((R_MAIN, Z_MAIN), (R_MAIN, Z_FINE), h_deep, dict(refine_start=edge)),
        ((R_MAIN, Z_FINE), (R_MAIN, 0.0), h, dict(refine_end=lid_depth)),
    ])


def sector_mesh(parts, name):
    """One Mesh from [(vertices, faces), ...] (duplicate vertices merged by Capytaine's cleaning)."""
    verts, faces, off = [], [], 0
    for v, f in parts:
        verts.append(v)
        faces += [[i + off for i in face] for face in f]
        off += len(v)
    return cpt.Mesh(vertices=np.concatenate(verts), faces=faces, name=name)


def build_sector(h, h_deep, edge, lid_depth):
    """Hull and lid of the sector 120 <= theta <= 180 deg, y >= 0: the half (local azimuth 0...pi) of
    the column on the -x axis and the sixth (theta 120...180 deg) of the main column. Azimuthal panel
    size: PANEL on the upper column (r = 6 m, the waterline), PANEL_DEEP on the base (r = 12 m)."""
    xc = (-R_OFFSET, 0.0)
    prof = offset_column_profile(h, h_deep, edge, lid_depth)
    k_split = int(np.nonzero(np.isclose(prof[:, 0], R_UPPER) & np.isclose(prof[:, 1], Z_UPPER))[0][0])
    hull = [revolution_faces(prof[:k_split + 1], xc, 0.0, np.pi, h_deep, n_min=2),
            revolution_faces(prof[k_split:], xc, 0.0, np.pi, h, n_min=2),
            revolution_faces(main_column_profile(h, h_deep, edge, lid_depth), (0.0, 0.0), 2 * np.pi / 3, np.pi, h)]
    lid_prof_off = bh.profile_points([((0.0, -lid_depth), (R_UPPER, -lid_depth), h, dict())])
    lid_prof_main = bh.profile_points([((0.0, -lid_depth), (R_MAIN, -lid_depth), h, dict())])
    lid = [revolution_faces(lid_prof_off, xc, 0.0, np.pi, h, n_min=2),
           revolution_faces(lid_prof_main, (0.0, 0.0), 2 * np.pi / 3, np.pi, h)]
    return sector_mesh(hull, "oc4_hull_sector"), sector_mesh(lid, "oc4_lid_sector")


def hydrostatics_sector(h_az):
    """Watertight, finely faceted sector of the hull for the hydrostatics: one azimuthal count per
    column (facets of h_az at r = 12 m and r = 3.25 m), radial steps of H_HYDRO_RADIAL on the
    horizontal faces (the one-point quadrature of the x^2 moment errs by about A dr^2 / 24)."""
    hr, hv = H_HYDRO_RADIAL, 2.0      # radial step on the horizontal faces, vertical step on the walls
    pp = bh.profile_points
    offset = pp([((0.0, Z_BASE), (R_BASE, Z_BASE), hr, {}), ((R_BASE, Z_BASE), (R_BASE, Z_UPPER), hv, {}),
                 ((R_BASE, Z_UPPER), (R_UPPER, Z_UPPER), hr, {}), ((R_UPPER, Z_UPPER), (R_UPPER, 0.0), hv, {})])
    main = pp([((0.0, Z_MAIN), (R_MAIN, Z_MAIN), hr, {}), ((R_MAIN, Z_MAIN), (R_MAIN, 0.0), hv, {})])
    hull = [revolution_faces(offset, (-R_OFFSET, 0.0), 0.0, np.pi, h_az, uniform=True),
            revolution_faces(main, (0.0, 0.0), 2 * np.pi / 3, np.pi, h_az, uniform=True)]
    return sector_mesh(hull, "oc4_hydrostatics_sector")


def d3_symmetric(sector, name):
    return bh.d3_symmetric(sector, name)


def inside(p):
    """Is the point inside the columns (z < 0)? For the orientation check of the normals."""
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    res = (np.hypot(x, y) < R_MAIN) & (z > Z_MAIN) & (z < 0)
    for (cx, cy) in OFFSET_AXES:
        r = np.hypot(x - cx, y - cy)
        res |= (((r < R_UPPER) & (z > Z_UPPER)) | ((r < R_BASE) & (z > Z_BASE) & (z <= Z_UPPER))) & (z < 0)
    return res


def check_normals(mesh, *, lid=False, delta=0.3):
    """Every face normal points out of the body (hull) or downwards (lid); delta exceeds the sagitta
    of the faceted walls (0.16 m at r = 12 m)."""
    c, n = mesh.faces_centers, mesh.faces_normals
    if lid:
        return bool(np.all(n[:, 2] < -0.999))
    return bool(np.all(inside(c - delta * n) & ~inside(c + delta * n)))


def build_bodies(h, h_deep, edge, lid_depth):
    hull_s, lid_s = build_sector(h, h_deep, edge, lid_depth)
    hull, lid = d3_symmetric(hull_s, "oc4_hull"), d3_symmetric(lid_s, "oc4_lid")
    ok = check_normals(hull.merged()) and check_normals(lid.merged(), lid=True)
    if not ok:
        sys.exit("mesh normals check failed")
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, 0.0), name="oc4")
    # Finely faceted plain hull for the hydrostatics
    hs_mesh = d3_symmetric(hydrostatics_sector(H_HYDRO), "oc4_hydrostatics").merged()
    return body, hull_s, lid_s, hs_mesh


def exact_hydrostatics():
    """Exact circular-column values: V, z_b, waterplane area, I_wp (about y through the origin)."""
    vols = [(np.pi * R_MAIN**2 * -Z_MAIN, Z_MAIN / 2)]
    for _ in OFFSET_AXES:
        vols.append((np.pi * R_UPPER**2 * -Z_UPPER, Z_UPPER / 2))
        vols.append((np.pi * R_BASE**2 * (Z_UPPER - Z_BASE), (Z_UPPER + Z_BASE) / 2))
    V = sum(v for v, _ in vols)
    zb = sum(v * z for v, z in vols) / V
    awp = np.pi * R_MAIN**2 + 3 * np.pi * R_UPPER**2
    iwp = np.pi * R_MAIN**4 / 4 + sum(np.pi * R_UPPER**4 / 4 + np.pi * R_UPPER**2 * cx**2 for cx, _ in OFFSET_AXES)
    return V, zb, awp, iwp


def hydrostatics(mesh):
    """K_hs about the origin with the centre of mass at the origin (no weight term), V, cb."""
    return bh.closed_hydrostatics(mesh, rho=RHO, g=G, name="oc4_closed")


# ---------------------------------------------------------------------------------------------
patch_nested_block_circulant_cache = bh.patch_nested_block_circulant_cache


def solve(body, omegas, method, omega_deep, depth):
    """bemio_h5.solve_dihedral with this case's rho, g and headings."""
    return bh.solve_dihedral(body, omegas, method, omega_deep, depth, rho=RHO, g=G, wave_directions_deg=WAVE_DIRECTIONS_DEG)


# ---------------------------------------------------------------------------------------------
# Comparison with the WAMIT -> BEMIO reference file (skipped silently when absent)
def load_reference(path, rho=RHO):
    """deepcwind_oc4.h5 (normalized with the file's rho = 1000 and g): dimensional with `rho`."""
    with h5py.File(path, "r") as f:
        g = float(f["simulation_parameters/g"][()].ravel()[0])
        w = f["simulation_parameters/w"][()].ravel()
        hc = "body1/hydro_coeffs"
        A = f[f"{hc}/added_mass/all"][()] * rho
        B = f[f"{hc}/radiation_damping/all"][()] * rho * w[None, None, :]
        A_inf = f[f"{hc}/added_mass/inf_freq"][()] * rho
        X = (f[f"{hc}/excitation/re"][()] + 1j * f[f"{hc}/excitation/im"][()]) * rho * g
        K = f[f"{hc}/linear_restoring_stiffness"][()] * rho * g
        V = float(f["body1/properties/disp_vol"][()].ravel()[0])
        cb = f["body1/properties/cb"][()].ravel()
        info = dict(rho_file=float(f["simulation_parameters/rho"][()].ravel()[0]), g=g,
                    depth=f["simulation_parameters/water_depth"][()],
                    wave_dir=f["simulation_parameters/wave_dir"][()].ravel())
    return dict(w=w, A=A, B=B, A_inf=A_inf, X=X, K=K, V=V, cb=cb, info=info)


def kk_low_frequency(w, B, i, j):
    """(2/pi) int B_ij / w^2 dw over the file's frequencies (trapezoid): A_ij(0) - A_ij(inf) by the
    Kramers-Kronig relation, truncated to the file's range."""
    return float((2 / np.pi) * np.sum(bh.trapezoid_weights(w) * B[i, j] / w**2))


def compare(w, A, B, X, A_inf, A_zero, props, ref):
    path = ref / "bem" / "bemio" / "deepcwind_oc4.h5"
    if not path.is_file():
        return
    R = load_reference(path)
    print(f"\nComparison with {path} (WAMIT -> BEMIO; file rho = {R['info']['rho_file']:g}, g = {R['info']['g']:g}, "
          f"water_depth = {R['info']['depth']!r}, wave_dir = {R['info']['wave_dir']} deg), both dimensional "
          f"with rho = {RHO:g} kg/m^3; gap = this / reference - 1")

    def ref_at(key, i, j, om):
        return float(np.interp(om, R["w"], R[key][i, j, :]))

    terms = (("A11", "A", 0, 0), ("A33", "A", 2, 2), ("A55", "A", 4, 4), ("A15", "A", 0, 4),
             ("B11", "B", 0, 0), ("B33", "B", 2, 2), ("B55", "B", 4, 4))
    print(f"{'omega':>5} | {'term':>4} | {'this':>11} {'reference':>11} {'gap %':>7}")
    for om in COMPARE_OMEGAS:
        k = int(np.argmin(np.abs(w - om)))
        if abs(w[k] - om) > 1e-6:
            continue
        for name, key, i, j in terms:
            v = (A if key == "A" else B)[i, j, k]
            r = ref_at(key, i, j, om)
            print(f"{om:5.2f} | {name:>4} | {v:11.4e} {r:11.4e} {bh.gap(v, r):+7.1f}")
        for name, i in (("|X1|", 0), ("|X3|", 2), ("|X5|", 4)):
            v = abs(X[i, 0, k])
            r = float(np.interp(om, R["w"], np.abs(R["X"][i, 0, :])))
            v180 = abs(X[i, 1, k]) if X.shape[1] > 1 else np.nan
            print(f"{om:5.2f} | {name:>4} | {v:11.4e} {r:11.4e} {bh.gap(v, r):+7.1f}   (this at 180 deg: {v180:.4e}, "
                  f"gap {bh.gap(v180, r):+.1f} %)")
        ph = [np.degrees(np.angle(X[i, 0, k])) for i in (0, 2, 4)]
        phr = [np.degrees(np.angle(np.interp(om, R["w"], R["X"][i, 0, :].real) + 1j * np.interp(om, R["w"], R["X"][i, 0, :].imag)))
               for i in (0, 2, 4)]
        print(f"{om:5.2f} | phases X1, X3, X5 (deg, e^{{+i w t}}): this {ph[0]:+7.1f} {ph[1]:+7.1f} {ph[2]:+7.1f}; "
              f"reference {phr[0]:+7.1f} {phr[1]:+7.1f} {phr[2]:+7.1f}")
    print("\nLow frequencies, A11 (kg):")
    for om in w[w <= 0.2 + 1e-9]:
        print(f"  omega {om:5.2f}: this {A[0, 0, np.argmin(np.abs(w - om))]:.4e}, reference {ref_at('A', 0, 0, om):.4e}")
    print(f"  omega 0 (this, infinite depth, double-body limit): A11 {A_zero[0, 0]:.4e}, A33 {A_zero[2, 2]:.4e}, "
          f"A55 {A_zero[4, 4]:.4e}, A15 {A_zero[0, 4]:.4e}; reference at its lowest omega {R['w'][0]:.3f}: "
          f"A11 {R['A'][0, 0, 0]:.4e}, A33 {R['A'][2, 2, 0]:.4e}, A55 {R['A'][4, 4, 0]:.4e}, A15 {R['A'][0, 4, 0]:.4e}")
    print("A(inf) (kg, kg m, kg m^2): " + ", ".join(
        f"{n} {A_inf[i, j]:.4e} vs {R['A_inf'][i, j]:.4e} ({bh.gap(A_inf[i, j], R['A_inf'][i, j]):+.1f} %)"
        for n, i, j in (("A11", 0, 0), ("A33", 2, 2), ("A55", 4, 4), ("A15", 0, 4))))
    print(f"Reference at its highest omega {R['w'][-1]:.2f}: A11 {R['A'][0, 0, -1]:.4e}, A33 {R['A'][2, 2, -1]:.4e}")
    for n, i, j in (("11", 0, 0), ("33", 2, 2), ("55", 4, 4)):
        kk = kk_low_frequency(w, B, i, j)
        kr = kk_low_frequency(R["w"], R["B"], i, j)
        print(f"Kramers-Kronig A{n}(0) - A{n}(inf) = (2/pi) int B/w^2 dw: this {kk:.4e} (its A(w_min) - A(inf) "
              f"{A[i, j, 0] - A_inf[i, j]:.4e}, A(0) - A(inf) {A_zero[i, j] - A_inf[i, j]:.4e}); reference {kr:.4e} "
              f"(its A(w_min) - A(inf) {R['A'][i, j, 0] - R['A_inf'][i, j]:.4e})")
    p = props[0]
    print(f"Hydrostatics: V = {p['disp_vol']:.1f} m^3 vs {R['V']:.1f}; z_b = {p['cb'][2]:.4f} vs {R['cb'][2]:.4f} m; "
          f"C33 = {p['K_hs'][2, 2]:.5e} vs {R['K'][2, 2]:.5e} N/m; C55 = {p['K_hs'][4, 4]:.5e} vs {R['K'][4, 4]:.5e} N m/rad")


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "oc4.h5")
    ap.add_argument("--panel", type=float, default=PANEL)
    ap.add_argument("--panel-deep", type=float, default=PANEL_DEEP)
    ap.add_argument("--edge", type=float, default=EDGE)
    ap.add_argument("--method", default="direct", choices=["direct", "indirect"])
    ap.add_argument("--omegas", default=None, help="comma-separated list (tests), default: the file's grid")
    ap.add_argument("--depth", default=str(DEPTH), help="water depth in m, or 'inf' (diagnostics)")
    ap.add_argument("--omega-deep", type=float, default=OMEGA_DEEP,
                    help="from this frequency up, infinite-depth Green function (kh >= 5)")
    ap.add_argument("--mesh-only", action="store_true", help="build the meshes and the hydrostatics, then stop")
    args = ap.parse_args()
    depth = np.inf if args.depth.lower() in ("inf", "infinite") else float(args.depth)

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    patched = patch_nested_block_circulant_cache()
    print(f"Capytaine {cpt.__version__}; method {args.method}; water depth {depth} m; rho {RHO}; g {G}; "
          f"per-matrix cache of the dihedral matrices: {'on' if patched else 'off'}")
    omegas = OMEGAS if args.omegas is None else np.array(sorted(float(x) for x in args.omegas.split(",")))

    body, hull_s, lid_s, hs_mesh = build_bodies(args.panel, args.panel_deep, args.edge, LID_DEPTH)
    print(f"Mesh: hull {body.mesh.nb_faces} panels ({hull_s.nb_faces} per sixth), lid {body.lid_mesh.nb_faces} "
          f"({lid_s.nb_faces} per sixth) at z = {-LID_DEPTH:g} m; panels {args.panel:g} m above z = {Z_FINE:g} m, "
          f"{args.panel_deep:g} m below, {args.edge:g} m at the edges; normals checked")
    low = body.mesh.merged().lowest_lid_position(OMEGAS.max(), g=G)
    print(f"lowest allowed lid position for omega_max = {OMEGAS.max():g} rad/s: {low:.3f} m")
    K, V, cb, awp = hydrostatics(hs_mesh)
    Ve, zbe, awpe, iwpe = exact_hydrostatics()
    k33e, k55e = RHO * G * awpe, RHO * G * (iwpe + Ve * zbe)
    print(f"Hydrostatics (faceted {hs_mesh.nb_faces} panels): V = {V:.2f} m^3 (exact {Ve:.2f}), z_b = {cb[2]:.4f} m "
          f"(exact {zbe:.4f}), A_wp = {awp:.3f} m^2 (exact {awpe:.3f}); K33 = {K[2, 2]:.6g} N/m (exact {k33e:.6g}), "
          f"K44 = {K[3, 3]:.6g}, K55 = {K[4, 4]:.6g} N m/rad (exact rho g (I_wp + V z_b) = {k55e:.6g})")
    if abs(V / Ve - 1) > 2e-3 or abs(K[2, 2] / k33e - 1) > 2e-3 or abs(K[4, 4] / k55e - 1) > 5e-3:
        sys.exit("hydrostatics check failed")
    props = [dict(name="oc4", cg=np.zeros(3), cb=cb, disp_vol=V, K_hs=K)]
    if args.mesh_only:
        return

    t_solve = time.perf_counter()
    labels, out, check = solve(body, omegas, args.method, args.omega_deep, depth)
    t_solve = time.perf_counter() - t_solve
    n_sh = int(np.sum(omegas < args.omega_deep)) if np.isfinite(depth) else 0
    print(f"BEM solve: {len(omegas)} frequencies ({n_sh} at depth {depth:g} m, the others with the infinite-depth "
          f"Green function) + 0 and infinity, 6 radiation + {len(WAVE_DIRECTIONS_DEG)} diffraction problems each: "
          f"{t_solve:.1f} s")
    if check is not None:
        print(f"Depth switch at omega = {args.omega_deep} rad/s: finite vs infinite depth, max |dA|/max|A| = "
              f"{100 * check[0]:.3f} %, max |dB|/max|B| = {100 * check[1]:.3f} %")
    w, A, B, A_inf, A_zero, X, X_fk, X_sc = (out[k] for k in ("w", "A", "B", "A_inf", "A_zero", "X", "X_fk", "X_sc"))
    bh.check_and_report(w, B, labels, dict((("A", A), ("B", B), ("X", X), ("A_inf", A_inf), ("A_zero", A_zero))))

    attrs = {
        "description": "OC4 DeepCwind semi-submersible, columns only (NREL/TP-5000-60601 Table 3-1), water depth "
                       f"{depth:g} m, rho {RHO:g}, about the waterline origin. WEC-Sim BEMIO layout, normalized values.",
        "generated_by": "resources/bem/oc4.py",
        "capytaine_version": cpt.__version__,
        "bem_method": args.method,
        "green_function": f"Delhommeau {bh.GREEN_FUNCTION_SETTINGS}",
        "mesh": f"hull {body.mesh.nb_faces} panels, lid {body.lid_mesh.nb_faces} at z = {-LID_DEPTH:g} m "
                f"(D3 symmetry: rotation n = 3 of a xOz-mirrored sector); panels {args.panel:g} m above z = "
                f"{Z_FINE:g} m, {args.panel_deep:g} m below, {args.edge:g} m at the edges",
        "added_mass_inf_freq": "Capytaine omega = inf solve (infinite depth)",
        "water_depth_note": (f"Green function at {depth:g} m depth below {args.omega_deep} rad/s, infinite depth above "
                             "(kh >= 5)") if np.isfinite(depth) else "infinite depth",
        "hydrostatics_note": "linear_restoring_stiffness about the waterline origin, buoyancy terms only (no weight term: "
                             "the centre of mass is not at the reference point), as in the WAMIT reference file",
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    bh.write_bemio(args.output, rho=RHO, g=G, water_depth=depth, w=w, wave_dirs_deg=[WAVE_DIRECTIONS_DEG[0]],
                   bodies=props, A=A, B=B, X=X[:, :1], X_fk=X_fk[:, :1], X_sc=X_sc[:, :1], A_inf=A_inf,
                   irf_rad_t=IRF_RAD_T, irf_exc_t=IRF_EXC_T, attrs=attrs,
                   stiffness_note="about the body reference point properties/cg (the waterline origin), buoyancy "
                                  "terms only: no weight term (rho g (I_wp + V z_b) in roll and pitch)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"Wrote {args.output} ({args.output.stat().st_size / 1024:.0f} KiB); total run time "
          f"{time.perf_counter() - t0:.1f} s; peak memory {peak:.0f} MiB")

    ref = bh.reference_dir()
    if ref is not None:
        compare(w, A, B, X, A_inf, A_zero, props, ref)


if __name__ == "__main__":
    main()
