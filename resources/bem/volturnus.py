#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the UMaine VolturnUS-S semi-submersible -> WEC-Sim BEMIO .h5
(resources/bem/volturnus.h5).

Case: water depth 200 m, rho = 1025 kg/m^3, g = 9.81 m/s^2, heading 0 deg (waves along +x). One body,
six dofs about the waterline origin (0, 0, 0) (= `properties/cg` of the file, like the WAMIT reference
file, whose input put the centre of gravity at the origin; the host moves the coefficients to the CG).

Geometry: Allen, C. et al., "Definition of the UMaine VolturnUS-S Reference Platform Developed for the
IEA Wind 15-Megawatt Offshore Reference Wind Turbine", NREL/TP-5000-76773 (2020), confirmed against the
member list of the IEA-15-240-RWT_VolturnUS-S.yaml ontology (floating_platform joints and members):
  centre column: diameter 10 m on the z axis, keel at z = -20 m, through the waterline;
  outer columns:  diameter 12.5 m, keel at z = -20 m, through the waterline, axes on a circle of radius
                  51.75 m at 180 deg and +-60 deg: (-51.75, 0), (25.875, +-44.8168). One column on the
                  -x axis, as in OpenFAST's deck (MoorDyn's fairlead (-58, 0, -14) is on its wall);
  pontoons:       three rectangular pontoons 12.5 m wide x 7 m high, bottom at z = -20 m, top at
                  z = -13 m (the ontology's lower pontoons, centre line z = -16.5 m), from the centre
                  column's axis to each outer column's axis.
  The radial struts (z = 14.5 m) are above water. The pontoons are as wide as the outer columns: their
  side walls are tangent to the columns (at the columns' axes), and near the centre they meet each
  other on the mirror planes (at 7.217 m from the axis, outside the 5 m centre column): below
  z = -13 m the centre column and the inner halves of the outer columns are inside the pontoons.
  Exact immersed volume 20 206.35 m^3 (= HydroDyn's PtfmVol0, 20 206.349), z_b = -13.6261 m,
  waterplane 446.695 m^2 (the WAMIT mesh, inscribed facets: 20 132 ... 20 148 m^3, 443.05 m^2).

Mesh: only the immersed outer surface (z <= 0), built here by hand from structured patches, so that
no panel lies inside the body and the intersections are exact: the walls of the columns (z = -13 ... 0
for the centre column and the inner halves of the outer columns, z = -20 ... 0 for their outer
halves), the pontoons' side walls, the pontoons' flat top (z = -13 m, around the columns) and bottom
(z = -20 m, including the outer half-disks of the outer columns). Patches meet on shared vertex
rings where an edge is curved (the columns) and may have T-junctions where it is straight, so the
mesh is closed (no gaps or overlaps). The column facets are area-preserving (vertices on
r sqrt(dphi / sin dphi), as in oc4.py), except the vertex where a pontoon wall touches the outer
column, which stays on the circle. Panels of PANEL (1.0 m) around the columns and above
Z_FINE (-4 m), PANEL_DEEP (2.0 m) below and on the pontoons, refined to EDGE (0.25 m) at the
pontoons' convex edges and at the outer columns' keel edge, and to LID_DEPTH (0.1 m) at the
waterline. Lids against irregular frequencies: disks at z = -LID_DEPTH in each column, normals down,
their rims on the hull's vertex ring at that depth. Symmetry: the body is dihedral (D3) like OC4; only
the sector 120 deg <= theta <= 180 deg (y >= 0: half of the column on the -x axis and of its pontoon,
a sixth of the centre column) is meshed and handed to Capytaine as
RotationSymmetricMesh(ReflectionSymmetricMesh(sector, 'xOz'), n=3), hull and lid alike.
Hull 7 038 panels (1 173 per sixth), lids 1 020 (170 per sixth). Mesh error (README.md,
"VolturnUS-S"): at 0.2, 0.84 and 2 rad/s and infinity, A within +0.2 ... +0.9 % of a coarser mesh
(1.5 / 3.0 / 0.4 m) and within 0.35 % of a finer one (0.8 / 1.6 / 0.2 m); B and |X| within 1 % of
the finer one (also at 2.6 and 2.95 rad/s) where they exceed 1 % of their peaks.

BEM: direct method, the shared Green-function table (bemio_h5.green_function). The Green function of
the 200 m depth below OMEGA_DEEP = 0.5 rad/s, the infinite-depth one from there up (kh >= 5.1; the run
checks the switch at 0.5 rad/s); omega = inf in infinite depth. Capytaine 3.0.0 cannot evaluate the
finite-depth Green function below kh ~ 0.15 (0.03 rad/s at 200 m), so the file starts at 0.04 rad/s.
The zero-frequency limit is solved as well, in infinite depth only, and printed, not written.
Frequencies: 0.04, 0.05, 0.06 ... 0.20 (step 0.02), 0.25 ... 3.0 (step 0.05, the reference file's
points) with 2 pi / 7.5 s = 0.8378 rad/s (the wave of the HydroChrono paper's Table V) added:
67 values, and omega = inf.

Hydrostatics: Capytaine's, on a separate closed copy of the same hull built with fine panels
(0.5 m around the columns, 1.0 m on the walls and flat faces; 18 162 panels) and no symmetry
(merged); about the waterline origin, with the centre of mass put at the origin so that no weight
term enters (the WAMIT reference file's convention: buoyancy terms only, K44 = K55 =
rho g (I_wp + V z_b)). Checked against the exact values (V within 0.001 %, K55 within 0.04 %).

Run time: 1 070 s on the 2-core machine with another build running (see README.md, "VolturnUS-S"),
peak memory 2.0 GB, plus about 4 minutes once to build the Green-function table if it is not cached.
Capytaine 3.0.0 keeps every frequency's dihedral matrices in a class-level cache:
`patch_nested_block_circulant_cache` (the patch of oc4.py) keeps them on the matrix instead.

Usage:  .venv/bin/python resources/bem/volturnus.py [--output PATH] [--panel H] [--panel-deep H]
            [--edge H] [--omegas "w1,..."] [--depth D|inf] [--mesh-only]
        diagnostics: [--no-limits] [--lid-depth D] [--no-lid] [--inscribed] (README.md)
The run prints hydrostatic checks, damping spikes/decay, and a comparison with the WAMIT files of the
OpenFAST deck, fowt/iea15_volturnus/OpenFAST/IEA-15-240-RWT-UMaineSemi/HydroData/IEA-15-240-RWT-
UMaineSemi.{1,3,hst} of $HYDRO_REFERENCE_DIR or ../shared/reference (skipped if absent). Result
(README.md): A 0.5 ... 1.7 % below WAMIT, a gap that the same run on a WAMIT-like mesh (--panel 1.3
--panel-deep 1.3 --edge 0 --inscribed) closes to within 0.5 %; above 2 rad/s B11 and |X1| 2 ... 15 %
below WAMIT, not explained by this mesh or the lids.
"""

import argparse
import os
import resource
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # before numpy: see sphere.py / README.md
os.environ.setdefault("OMP_NUM_THREADS", "1")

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

# Geometry (NREL/TP-5000-76773; IEA-15-240-RWT_VolturnUS-S.yaml, floating_platform), m
R_OFFSET = 51.75                      # outer column axes on this circle, one on the -x axis
R_MAIN = 5.0                          # centre column radius
R_OUT = 6.25                          # outer column radius
Z_KEEL = -20.0                        # keel of the columns = bottom of the pontoons
Z_PTOP = -13.0                        # top of the pontoons
W_HALF = 6.25                         # pontoon half-width (12.5 m)
X_C1 = -R_OFFSET                      # the outer column on the -x axis: (X_C1, 0)
X_K = -W_HALF / np.tan(np.pi / 3)     # -3.608: its pontoon's wall y = W_HALF meets the mirror plane theta = 120 deg
OFFSET_AXES = [(R_OFFSET * np.cos(t), R_OFFSET * np.sin(t)) for t in (np.pi, np.pi / 3, -np.pi / 3)]

# Mesh
PANEL = 1.0          # m, panels around the columns, above Z_FINE and on the lids
PANEL_DEEP = 2.0     # m, panels below Z_FINE and on the pontoons
EDGE = 0.25          # m, first panel at the convex edges (pontoon edges, outer columns' keel edge)
Z_FINE = -4.0
LID_DEPTH = 0.1      # m, lids at z = -LID_DEPTH (lowest allowed for 3 rad/s: about -1 m)
X_SPLIT = X_C1 + R_OUT + 5.5   # the pontoon top is meshed in two patches, split at this x
H_HYDRO = 0.5        # m, the hydrostatics mesh: around the columns
H_HYDRO_FLAT = 1.0   # m, and on the flat faces and walls

# 0.04, 0.05, 0.06 ... 0.20 step 0.02; 0.25 ... 3.0 step 0.05 (the reference file's points; the columns'
# interaction makes B11 swing by a factor 3 within 0.2 rad/s from 1.1 rad/s up) and 2 pi / 7.5 s: 67 values
OMEGA_TABLE_V = 2 * np.pi / 7.5
OMEGAS = np.round(np.sort(np.concatenate([[0.04, 0.05], np.arange(3, 11) * 0.02, 0.2 + np.arange(1, 57) * 0.05,
                                          [OMEGA_TABLE_V]])), 10)
OMEGA_DEEP = 0.5     # rad/s: kh = 5.1 at 200 m
IRF_RAD_T = np.round(np.arange(0, 601) * 0.1, 10)     # 0 ... 60 s (HydroDyn's RdtnTMax of the deck)
IRF_EXC_T = np.round(np.arange(-400, 401) * 0.1, 10)  # -40 ... 40 s
COMPARE_OMEGAS = (0.2, 0.5, OMEGA_TABLE_V, 1.2, 2.0)

HERE = Path(__file__).resolve().parent
WAMIT_FILES = Path("fowt/iea15_volturnus/OpenFAST/IEA-15-240-RWT-UMaineSemi/HydroData/IEA-15-240-RWT-UMaineSemi")


# ---------------------------------------------------------------------------------------------
# Mesh: structured patches of the sector 120 <= theta <= 180 deg, y >= 0
def grid_faces(P):
    """Faces of the structured grid P (m+1, n+1, 3): quads (i, j), (i, j+1), (i+1, j+1), (i+1, j); a quad
    with a collapsed edge becomes a triangle, one collapsed to a segment or a point is dropped.
    Returns (vertices (k, 3), faces [list of 3 or 4 indices]); normals along dP/dj x dP/di."""
    m, n = P.shape[0] - 1, P.shape[1] - 1
    verts = P.reshape(-1, 3)
    idx = np.arange(verts.shape[0]).reshape(m + 1, n + 1)
    faces = []
    for i in range(m):
        for j in range(n):
            quad = [idx[i, j], idx[i, j + 1], idx[i + 1, j + 1], idx[i + 1, j]]
            keep = []
            for q in quad:
                if not keep or np.linalg.norm(verts[q] - verts[keep[-1]]) > 1e-9:
                    keep.append(q)
            if len(keep) > 1 and np.linalg.norm(verts[keep[0]] - verts[keep[-1]]) < 1e-9:
                keep.pop()
            if len(keep) >= 3:
                faces.append(keep)
    return verts, faces


def ruled(left, right, t):
    """Grid whose row i is the straight segment left[i] -> right[i], split at the fractions t."""
    left, right, t = np.asarray(left, float), np.asarray(right, float), np.asarray(t, float)
    return left[:, None, :] + t[None, :, None] * (right - left)[:, None, :]


def fractions(n):
    return np.linspace(0.0, 1.0, n + 1)


def arc(centre, phis, radii, z):
    """Points centre + radii (cos phi, sin phi) at height z."""
    return np.stack([centre[0] + radii * np.cos(phis), centre[1] + radii * np.sin(phis), np.full(len(phis), z)], axis=1)


def area_preserving_scale(dphi):
    return np.sqrt(dphi / np.sin(dphi))


def line_nodes(segments):
    """Concatenated 1-D nodes of [(a, b, size, refine_a, refine_b), ...] (each b = next a)."""
    out = []
    for k, (a, b, size, ra, rb) in enumerate(segments):
        n = bh.nodes(a, b, size, refine_a=ra, refine_b=rb)
        out.append(n if k == len(segments) - 1 else n[:-1])
    return np.concatenate(out)


class Sector:
    """Nodes of the sector mesh for the panel sizes h (columns, waterline region), h_deep (deep, the
    pontoons), edge (first panel at convex edges, None: no grading), lid_depth."""

    def __init__(self, h, h_deep, edge, lid_depth, z_fine=Z_FINE, area_preserving=True):
        edge = edge if edge else None
        self.h, self.h_deep, self.edge, self.lid_depth = h, h_deep, edge, lid_depth
        # outer column on -x: local azimuth phi from its axis, phi = 0 towards the centre (+x), pi/2 = the
        # tangent line of the pontoon wall (X_C1, W_HALF), pi = the outer side; nq panels per quarter
        self.nq = max(2, int(np.ceil(0.5 * np.pi * R_OUT / h - 1e-9)))
        self.phi = np.linspace(0.0, np.pi, 2 * self.nq + 1)
        f = np.full(len(self.phi), area_preserving_scale(np.pi / 2 / self.nq) if area_preserving else 1.0)
        f[self.nq] = 1.0                  # the tangent vertex stays on the circle (= on the pontoon wall)
        self.f_out = f
        # centre column, theta = 120 ... 180 deg
        nm = max(2, int(np.ceil(np.pi / 3 * R_MAIN / h - 1e-9)))
        self.theta = np.linspace(2 * np.pi / 3, np.pi, nm + 1)
        self.f_main = area_preserving_scale(np.pi / 3 / nm) if area_preserving else 1.0
        # vertical nodes: column walls above the pontoons (to the waterline, lid ring at -lid_depth)
        if z_fine > Z_PTOP:
            self.z_col = line_nodes([(Z_PTOP, z_fine, h_deep, None, None), (z_fine, 0.0, h, None, lid_depth)])
        else:
            self.z_col = bh.nodes(Z_PTOP, 0.0, h, refine_b=lid_depth)
        # outer half of the outer column below the pontoon top (keel edge graded), pontoon side wall
        self.z_low = bh.nodes(Z_KEEL, Z_PTOP, h_deep, refine_a=edge)
        self.z_side = bh.nodes(Z_KEEL, Z_PTOP, h_deep, refine_a=edge, refine_b=edge)
        # pontoon: x nodes of the side wall and bottom, y nodes of the bottom (graded to the edge y = W_HALF)
        self.x_pont = bh.nodes(X_C1, X_K, h_deep)
        self.y_bot = bh.nodes(0.0, W_HALF, h_deep, refine_b=edge)

    def out_ring(self, z, k0=0, k1=None, r=R_OUT):
        k1 = len(self.phi) if k1 is None else k1
        return arc((X_C1, 0.0), self.phi[k0:k1], r * self.f_out[k0:k1], z)

    def main_ring(self, z, r=R_MAIN):
        return arc((0.0, 0.0), self.theta, np.full(len(self.theta), r * self.f_main), z)

    def hull_patches(self):
        nq, hd = self.nq, self.h_deep
        p = {}
        # column walls: rows = rings at z (upwards), columns = azimuth
        p["outer column, inner half"] = np.stack([self.out_ring(z, 0, nq + 1) for z in self.z_col])
        z_back = np.concatenate([self.z_low[:-1], self.z_col])
        p["outer column, outer half"] = np.stack([self.out_ring(z, nq) for z in z_back])
        p["centre column"] = np.stack([self.main_ring(z) for z in self.z_col])
        # pontoon side wall y = W_HALF
        X, Z = np.meshgrid(self.x_pont, self.z_side)
        p["pontoon wall"] = np.stack([X, np.full_like(X, W_HALF), Z], axis=-1)
        # pontoon bottom z = Z_KEEL: rectangle X_C1 <= x <= X_K, triangle X_K <= x <= -y / tan 60 deg,
        # outer quarter disk of the outer column (rings r = y_bot, so that it meets the rectangle)
        X, Y = np.meshgrid(self.x_pont, self.y_bot)
        p["pontoon bottom"] = np.stack([X, Y, np.full_like(X, Z_KEEL)], axis=-1)
        left = np.stack([np.full(len(self.y_bot), X_K), self.y_bot, np.full(len(self.y_bot), Z_KEEL)], axis=1)
        right = np.stack([-self.y_bot / np.tan(np.pi / 3), self.y_bot, np.full(len(self.y_bot), Z_KEEL)], axis=1)
        p["pontoon bottom, centre"] = ruled(left, right, fractions(max(1, int(np.ceil(-X_K / hd - 1e-9)))))
        p["outer column, keel"] = np.stack([self.out_ring(Z_KEEL, nq, r=r) for r in self.y_bot])
        # pontoon top z = Z_PTOP, in two patches split at x = X_SPLIT:
        #   around the outer column: rows from its inner half-ring (the pontoon wall touches it at phi = pi/2)
        #   to x = X_SPLIT at the same y;
        a = self.out_ring(Z_PTOP, 0, nq + 1)
        b = a.copy()
        b[:, 0] = X_SPLIT
        p["pontoon top, outer column"] = ruled(a, b, fractions(max(1, int(np.ceil((X_SPLIT - X_C1) / hd - 1e-9)))))
        #   the rest: rows from x = X_SPLIT to the centre column's ring (theta = 180 -> 120 deg) and on along
        #   the mirror plane theta = 120 deg to the pontoon wall's corner (X_K, W_HALF), graded towards it
        ring = self.main_ring(Z_PTOP)[::-1]
        m120, k = ring[-1], np.array([X_K, W_HALF, Z_PTOP])
        s = bh.nodes(0.0, 1.0, hd / np.linalg.norm(k - m120),
                     refine_b=None if self.edge is None else self.edge / np.linalg.norm(k - m120))
        right = np.concatenate([ring, m120 + s[1:, None] * (k - m120)])
        left = right.copy()
        left[:, 0] = X_SPLIT
        p["pontoon top, centre"] = ruled(left, right, fractions(max(1, int(np.ceil((X_K - X_SPLIT) / hd - 1e-9)))))
        return p

    def lid_patches(self):
        z = -self.lid_depth
        r_out = bh.nodes(0.0, R_OUT, self.h)
        r_main = bh.nodes(0.0, R_MAIN, self.h)
        return {"lid, outer column": np.stack([self.out_ring(z, r=r) for r in r_out]),
                "lid, centre column": np.stack([self.main_ring(z, r=r) for r in r_main])}


def inside(p, r_tol=0.05):
    """Is the point inside the body (z < 0)? For the orientation check of the normals; the columns'
    radii are reduced by r_tol (beyond the facets' sagitta), so that a point of the pontoon top
    between a facet and its arc counts as outside."""
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    zin = (z > Z_KEEL) & (z < 0)
    res = (np.hypot(x, y) < R_MAIN - r_tol) & zin
    for (cx, cy) in OFFSET_AXES:
        res |= (np.hypot(x - cx, y - cy) < R_OUT - r_tol) & zin
        L = np.hypot(cx, cy)
        ex, ey = cx / L, cy / L
        s, t = x * ex + y * ey, -x * ey + y * ex
        res |= (s > 0) & (s < L) & (np.abs(t) < W_HALF) & (z > Z_KEEL) & (z < Z_PTOP)
    return res


def oriented_mesh(patches, name, *, lid=False, delta=0.3):
    """One Mesh of the patches, each turned so that its normals point out of the body (hull) or
    down (lid), by the majority of its faces; then every face is checked."""
    verts, faces, off = [], [], 0
    for key, P in patches.items():
        v, f = grid_faces(P)
        m = cpt.Mesh(vertices=v, faces=f, auto_check=False)
        c, n = m.faces_centers, m.faces_normals
        if lid:
            flip = np.sum(n[:, 2]) > 0
        else:
            vote = np.sum(inside(c - delta * n)) - np.sum(inside(c + delta * n))
            flip = vote < 0
        if flip:
            f = [fc[::-1] for fc in f]
        verts.append(v)
        faces += [[i + off for i in fc] for fc in f]
        off += len(v)
    mesh = cpt.Mesh(vertices=np.concatenate(verts), faces=faces, name=name)
    c, n = mesh.faces_centers, mesh.faces_normals
    ok = np.all(n[:, 2] < -0.999) if lid else np.all(inside(c - delta * n) & ~inside(c + delta * n))
    if not ok:
        bad = np.nonzero(~(inside(c - delta * n) & ~inside(c + delta * n)))[0]
        sys.exit(f"mesh normals check failed for {name}: {len(bad)} faces, e.g. centres {c[bad[:5]]}")
    return mesh


def d3_symmetric(sector, name):
    return bh.d3_symmetric(sector, name)


def build_bodies(h, h_deep, edge, lid_depth, area_preserving=True, with_lid=True):
    sec = Sector(h, h_deep, edge, lid_depth, area_preserving=area_preserving)
    hull_s = oriented_mesh(sec.hull_patches(), "volturnus_hull_sector")
    lid_s = oriented_mesh(sec.lid_patches(), "volturnus_lid_sector", lid=True)
    hull, lid = d3_symmetric(hull_s, "volturnus_hull"), d3_symmetric(lid_s, "volturnus_lid")
    if not with_lid:
        lid = None
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, 0.0), name="volturnus")
    # Finely panelled plain hull for the hydrostatics
    hs_sec = Sector(H_HYDRO, H_HYDRO_FLAT, None, H_HYDRO_FLAT, z_fine=Z_PTOP)
    hs_mesh = d3_symmetric(oriented_mesh(hs_sec.hull_patches(), "volturnus_hydrostatics_sector"),
                           "volturnus_hydrostatics").merged()
    return body, hull_s, lid_s, hs_mesh


def exact_hydrostatics():
    """Exact values of the circular columns and rectangular pontoons: V, z_b, waterplane area, I_wp
    (about y through the origin; = about x by the D3 symmetry)."""
    a_cols = np.pi * R_MAIN**2 + 3 * np.pi * R_OUT**2
    # plan of the pontoon level, per sixth: rectangle minus the triangle beyond theta = 120 deg, plus a quarter of
    # the outer column's disk beyond its axis
    a_plan = 6 * (R_OFFSET * W_HALF - 0.5 * W_HALF * (-X_K) + np.pi * R_OUT**2 / 4)
    v_top, v_pont = a_cols * -Z_PTOP, a_plan * (Z_PTOP - Z_KEEL)
    V = v_top + v_pont
    zb = (v_top * Z_PTOP / 2 + v_pont * (Z_PTOP + Z_KEEL) / 2) / V
    iwp = np.pi * R_MAIN**4 / 4 + sum(np.pi * R_OUT**4 / 4 + np.pi * R_OUT**2 * cx**2 for cx, _ in OFFSET_AXES)
    return V, zb, a_cols, iwp


def hydrostatics(mesh):
    """K_hs about the origin with the centre of mass at the origin (no weight term), V, cb."""
    return bh.closed_hydrostatics(mesh, rho=RHO, g=G, name="volturnus_closed")


patch_nested_block_circulant_cache = bh.patch_nested_block_circulant_cache


def solve(body, omegas, method, omega_deep, depth, with_limits=True):
    """bemio_h5.solve_dihedral with this case's rho, g and headings (oc4.py's solve)."""
    return bh.solve_dihedral(body, omegas, method, omega_deep, depth, rho=RHO, g=G, wave_directions_deg=WAVE_DIRECTIONS_DEG, with_limits=with_limits)


# ---------------------------------------------------------------------------------------------
# Comparison with the WAMIT files of the OpenFAST deck (skipped silently when absent)

def load_wamit(base, rho=RHO, g=G):
    """WAMIT .1 (A, B: A = Abar rho, B = Bbar rho omega; period -1: omega = 0, 0: omega = inf), .3
    (X = Xbar rho g per metre of wave amplitude, e^{+i omega t}, by heading in deg) and .hst
    (C = Cbar rho g), ULEN = 1, made dimensional with this script's rho and g (WAMIT ran with
    g = 9.80665: 0.03 %)."""
    rows = [l.split() for l in open(f"{base}.1") if l.strip()]
    per = np.array(sorted({float(r[0]) for r in rows if float(r[0]) > 0}, reverse=True))
    w = np.round(2 * np.pi / per, 4)     # the periods have 7 digits: omega = 0.05 k to 2e-6 rad/s
    A, B = np.zeros((6, 6, len(w))), np.zeros((6, 6, len(w)))
    A0, Ainf = np.zeros((6, 6)), np.zeros((6, 6))
    col = {p: k for k, p in enumerate(per)}
    for r in rows:
        p, i, j, a = float(r[0]), int(r[1]) - 1, int(r[2]) - 1, float(r[3])
        if p < 0:
            A0[i, j] = a * rho
        elif p == 0:
            Ainf[i, j] = a * rho
        else:
            k = col[p]
            A[i, j, k], B[i, j, k] = a * rho, float(r[4]) * rho * w[k]
    X = {}
    for l in open(f"{base}.3"):
        r = l.split()
        if not r:
            continue
        p, beta, i = float(r[0]), float(r[1]), int(r[2]) - 1
        X.setdefault(beta, np.zeros((6, len(w)), complex))[i, col[p]] = (float(r[5]) + 1j * float(r[6])) * rho * g
    C = np.zeros((6, 6))
    for l in open(f"{base}.hst"):
        r = l.split()
        if r:
            C[int(r[0]) - 1, int(r[1]) - 1] = float(r[2]) * rho * g
    return dict(w=w, A=A, B=B, A0=A0, Ainf=Ainf, X=X, C=C)


def compare(w, A, B, X, A_inf, A_zero, props, ref):
    base = ref / WAMIT_FILES
    if not Path(f"{base}.1").is_file():
        return
    from scipy.interpolate import CubicSpline
    R = load_wamit(base)
    print(f"\nComparison with the WAMIT files {base}.{{1,3,hst}} (OpenFAST deck; 200 m depth, irregular-"
          f"frequency removal, {len(R['w'])} omega {R['w'][0]:.2f} ... {R['w'][-1]:.2f} rad/s), dimensional with rho = "
          f"{RHO:g}, g = {G:g}; reference values at omega off its grid by a cubic spline; gap = this / reference - 1")

    def ref_at(M, om):
        return float(CubicSpline(R["w"], M)(om))

    terms = (("A11", A, R["A"], 0, 0), ("A33", A, R["A"], 2, 2), ("A55", A, R["A"], 4, 4), ("A15", A, R["A"], 0, 4),
             ("B11", B, R["B"], 0, 0), ("B33", B, R["B"], 2, 2), ("B55", B, R["B"], 4, 4))
    print(f"{'omega':>6} | {'term':>4} | {'this':>11} {'reference':>11} {'gap %':>7}")
    for om in COMPARE_OMEGAS:
        k = int(np.argmin(np.abs(w - om)))
        if abs(w[k] - om) > 1e-6:
            continue
        for name, M, MR, i, j in terms:
            v, r = M[i, j, k], ref_at(MR[i, j], om)
            print(f"{om:6.3f} | {name:>4} | {v:11.4e} {r:11.4e} {bh.gap(v, r):+7.1f}")
        for name, i in (("|X1|", 0), ("|X3|", 2), ("|X5|", 4)):
            v, r = abs(X[i, 0, k]), ref_at(np.abs(R["X"][0.0][i]), om)
            v180, r180 = abs(X[i, 1, k]), ref_at(np.abs(R["X"][-180.0][i]), om)
            print(f"{om:6.3f} | {name:>4} | {v:11.4e} {r:11.4e} {bh.gap(v, r):+7.1f}   (180 deg: this {v180:.4e}, "
                  f"reference {r180:.4e}, gap {bh.gap(v180, r180):+.1f} %)")
        ph = [np.degrees(np.angle(X[i, 0, k])) for i in (0, 2, 4)]
        phr = [np.degrees(np.angle(ref_at(R["X"][0.0][i].real, om) + 1j * ref_at(R["X"][0.0][i].imag, om))) for i in (0, 2, 4)]
        print(f"{om:6.3f} | phases X1, X3, X5 (deg, e^{{+i w t}}): this {ph[0]:+7.1f} {ph[1]:+7.1f} {ph[2]:+7.1f}; "
              f"reference {phr[0]:+7.1f} {phr[1]:+7.1f} {phr[2]:+7.1f}")
    print("A(inf) (kg, kg m, kg m^2): " + ", ".join(
        f"{n} {A_inf[i, j]:.4e} vs {R['Ainf'][i, j]:.4e} ({bh.gap(A_inf[i, j], R['Ainf'][i, j]):+.1f} %)"
        for n, i, j in (("A11", 0, 0), ("A33", 2, 2), ("A55", 4, 4), ("A15", 0, 4))))
    print("A(0) (this: infinite depth; reference: 200 m): " + ", ".join(
        f"{n} {A_zero[i, j]:.4e} vs {R['A0'][i, j]:.4e} ({bh.gap(A_zero[i, j], R['A0'][i, j]):+.1f} %)"
        for n, i, j in (("A11", 0, 0), ("A33", 2, 2), ("A55", 4, 4), ("A15", 0, 4))))
    for om in (0.05, 0.1):
        k, kr = int(np.argmin(np.abs(w - om))), int(np.argmin(np.abs(R["w"] - om)))
        if abs(w[k] - om) < 1e-6 and abs(R["w"][kr] - om) < 1e-6:
            print(f"omega {om:g} rad/s: " + ", ".join(f"{n} {M[i, j, k]:.4e} vs {MR[i, j, kr]:.4e}"
                                                   for n, M, MR, i, j in terms))
    # gaps on the common frequencies
    common = [(k, int(np.argmin(np.abs(R["w"] - w[k])))) for k in range(len(w)) if np.min(np.abs(R["w"] - w[k])) < 1e-6]
    xterms = tuple((f"|X{i + 1}|", np.abs(X[i, 0]), np.abs(R["X"][0.0][i])) for i in (0, 2, 4))
    for lo, hi in ((0.3, 2.0), (2.0, 3.0)):
        ks = [(k, kr) for k, kr in common if lo - 1e-9 <= w[k] <= hi + 1e-9]
        if not ks:
            continue
        line = []
        for name, M, MR, i, j in terms:
            g = [bh.gap(M[i, j, k], MR[i, j, kr]) for k, kr in ks]
            line.append(f"{name} {np.median(g):+.1f} ({min(g):+.1f} ... {max(g):+.1f})")
        for name, v, r in xterms:
            g = [bh.gap(v[k], r[kr]) for k, kr in ks]
            line.append(f"{name} {np.median(g):+.1f} ({min(g):+.1f} ... {max(g):+.1f})")
        print(f"Gaps in % on the {len(ks)} common frequencies {lo:g} ... {hi:g} rad/s, median (range): " + "; ".join(line))
    p = props[0]
    print(f"Hydrostatics: V = {p['disp_vol']:.1f} m^3 (the reference file's mesh: 20 132 ... 20 148); "
          f"C33 = {p['K_hs'][2, 2]:.5e} vs {R['C'][2, 2]:.5e} N/m ({bh.gap(p['K_hs'][2, 2], R['C'][2, 2]):+.2f} %); "
          f"C44 = {p['K_hs'][3, 3]:.5e} vs {R['C'][3, 3]:.5e}; C55 = {p['K_hs'][4, 4]:.5e} vs {R['C'][4, 4]:.5e} N m/rad "
          f"({bh.gap(p['K_hs'][4, 4], R['C'][4, 4]):+.2f} %)")


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "volturnus.h5")
    ap.add_argument("--panel", type=float, default=PANEL)
    ap.add_argument("--panel-deep", type=float, default=PANEL_DEEP)
    ap.add_argument("--edge", type=float, default=EDGE, help="first panel at the convex edges (m); 0: no grading")
    ap.add_argument("--lid-depth", type=float, default=LID_DEPTH, help="lids at z = -D (m)")
    ap.add_argument("--no-lid", action="store_true", help="no lids (diagnostics: irregular frequencies)")
    ap.add_argument("--inscribed", action="store_true",
                    help="column facets inscribed in the circles instead of area-preserving (diagnostics)")
    ap.add_argument("--method", default="direct", choices=["direct", "indirect"])
    ap.add_argument("--omegas", default=None, help="comma-separated list (tests), default: the file's grid")
    ap.add_argument("--depth", default=str(DEPTH), help="water depth in m, or 'inf' (diagnostics)")
    ap.add_argument("--omega-deep", type=float, default=OMEGA_DEEP,
                    help="from this frequency up, infinite-depth Green function (kh >= 5)")
    ap.add_argument("--no-limits", action="store_true", help="skip omega = 0 and inf (tests)")
    ap.add_argument("--mesh-only", action="store_true", help="build the meshes and the hydrostatics, then stop")
    args = ap.parse_args()
    depth = np.inf if args.depth.lower() in ("inf", "infinite") else float(args.depth)

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    patched = patch_nested_block_circulant_cache()
    print(f"Capytaine {cpt.__version__}; method {args.method}; water depth {depth} m; rho {RHO}; g {G}; "
          f"per-matrix cache of the dihedral matrices: {'on' if patched else 'off'}")
    omegas = OMEGAS if args.omegas is None else np.array(sorted(float(x) for x in args.omegas.split(",")))

    body, hull_s, lid_s, hs_mesh = build_bodies(args.panel, args.panel_deep, args.edge, args.lid_depth,
                                                area_preserving=not args.inscribed, with_lid=not args.no_lid)
    n_lid = 0 if body.lid_mesh is None else body.lid_mesh.nb_faces
    print(f"Mesh: hull {body.mesh.nb_faces} panels ({hull_s.nb_faces} per sixth), lid {n_lid} "
          f"({lid_s.nb_faces if n_lid else 0} per sixth) at z = {-args.lid_depth:g} m; panels {args.panel:g} m around the columns and "
          f"above z = {Z_FINE:g} m, {args.panel_deep:g} m below and on the pontoons, {args.edge:g} m at the edges; "
          f"normals checked")
    low = body.mesh.merged().lowest_lid_position(OMEGAS.max(), g=G)
    print(f"lowest allowed lid position for omega_max = {OMEGAS.max():g} rad/s: {low:.3f} m")
    K, V, cb, awp = hydrostatics(hs_mesh)
    Ve, zbe, awpe, iwpe = exact_hydrostatics()
    k33e, k55e = RHO * G * awpe, RHO * G * (iwpe + Ve * zbe)
    print(f"Hydrostatics ({hs_mesh.nb_faces} panels): V = {V:.2f} m^3 (exact {Ve:.2f}), z_b = {cb[2]:.4f} m "
          f"(exact {zbe:.4f}), A_wp = {awp:.3f} m^2 (exact {awpe:.3f}); K33 = {K[2, 2]:.6g} N/m (exact {k33e:.6g}), "
          f"K44 = {K[3, 3]:.6g}, K55 = {K[4, 4]:.6g} N m/rad (exact rho g (I_wp + V z_b) = {k55e:.6g})")
    if abs(V / Ve - 1) > 2e-3 or abs(K[2, 2] / k33e - 1) > 2e-3 or abs(K[4, 4] / k55e - 1) > 5e-3:
        sys.exit("hydrostatics check failed")
    Vb = body.mesh.merged().volume
    print(f"Volume of the BEM hull mesh itself: {Vb:.1f} m^3 ({bh.gap(Vb, Ve):+.2f} % from exact)")
    props = [dict(name="volturnus", cg=np.zeros(3), cb=cb, disp_vol=V, K_hs=K)]
    if args.mesh_only:
        return

    t_solve = time.perf_counter()
    labels, out, check = solve(body, omegas, args.method, args.omega_deep, depth, with_limits=not args.no_limits)
    t_solve = time.perf_counter() - t_solve
    n_sh = int(np.sum(omegas < args.omega_deep)) if np.isfinite(depth) else 0
    print(f"BEM solve: {len(omegas)} frequencies ({n_sh} at depth {depth:g} m, the others with the infinite-depth "
          f"Green function) + 0 and infinity, 6 radiation + {len(WAVE_DIRECTIONS_DEG)} diffraction problems each: "
          f"{t_solve:.1f} s")
    if check is not None:
        print(f"Depth switch at omega = {args.omega_deep} rad/s: finite vs infinite depth, max |dA|/max|A| = "
              f"{100 * check[0]:.3f} %, max |dB|/max|B| = {100 * check[1]:.3f} %")
    w, A, B, A_inf, A_zero, X, X_fk, X_sc = (out[k] for k in ("w", "A", "B", "A_inf", "A_zero", "X", "X_fk", "X_sc"))
    arrays = dict((("A", A), ("B", B), ("X", X)))
    if not args.no_limits:
        arrays.update(A_inf=A_inf, A_zero=A_zero)
    bh.check_and_report(w, B, labels, arrays)

    attrs = {
        "description": "UMaine VolturnUS-S semi-submersible (NREL/TP-5000-76773), water depth "
                       f"{depth:g} m, rho {RHO:g}, about the waterline origin. WEC-Sim BEMIO layout, normalized values.",
        "generated_by": "resources/bem/volturnus.py",
        "capytaine_version": cpt.__version__,
        "bem_method": args.method,
        "green_function": f"Delhommeau {bh.GREEN_FUNCTION_SETTINGS}",
        "mesh": f"hull {body.mesh.nb_faces} panels, lid {n_lid} at z = {-args.lid_depth:g} m "
                f"(D3 symmetry: rotation n = 3 of a xOz-mirrored sector); panels {args.panel:g} m around the columns "
                f"and above z = {Z_FINE:g} m, {args.panel_deep:g} m below and on the pontoons, {args.edge:g} m at the "
                "edges",
        "added_mass_inf_freq": "Capytaine omega = inf solve (infinite depth)",
        "water_depth_note": (f"Green function at {depth:g} m depth below {args.omega_deep} rad/s, infinite depth above "
                             "(kh >= 5)") if np.isfinite(depth) else "infinite depth",
        "hydrostatics_note": "linear_restoring_stiffness about the waterline origin, buoyancy terms only (no weight term: "
                             "the centre of mass is not at the reference point), as in the WAMIT reference file",
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    bh.write_bemio(args.output, rho=RHO, g=G, water_depth=depth, w=w, wave_dirs_deg=[WAVE_DIRECTIONS_DEG[0]],
                   bodies=props, A=A, B=B, X=X[:, :1], X_fk=X_fk[:, :1], X_sc=X_sc[:, :1],
                   A_inf=None if args.no_limits else A_inf,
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
