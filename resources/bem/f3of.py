#!/usr/bin/env python3
"""Capytaine 3.0.0 run for the F3OF (base + fore flap + aft flap) -> WEC-Sim BEMIO .h5 (resources/bem/f3of.h5).

Case: water depth 200 m, rho = 1025 kg/m^3, g = 9.81 m/s^2, heading 0 deg (waves along +x).
Bodies, each with six dofs about its own centre of gravity (= `properties/cg` of the file):
  body1 "base":      mass 1 089 825 kg, CG (0, 0, -9) m;
  body2 "flap_fore": mass   179 250 kg, CG (-12.5, 0, -5.5) m (up-wave: the waves reach it first);
  body3 "flap_aft":  mass   179 250 kg, CG (+12.5, 0, -5.5) m.
  The flaps are hinged to the base on the axes (+-12.5, y, -9) m (not used by the BEM).
  Masses, CGs, hinges: the NumWEC F3OF benchmark as set up in HydroChrono (demos/yaml/f3of/f3of.model.yaml:
  "Front Flap" at x = -12.5) and the reference README.

Geometry (NumWEC F3OF; dimensions read from the public HydroChrono meshes
tests/regression/f3of/geometry/base.obj and data/yaml/f3of/f3of_geometry/flap.obj; no mesh copied):
  flaps: each flap is two slabs 2 m thick (x), 9.5 m long (1 <= |y| <= 10.5 m), from above the
        waterline down to z = -9 m with a semicircular bottom of radius 1 m around the hinge axis
        (lowest point z = -10 m). Exact volume 2 x 185.92 = 371.8 m^3 per flap.
  base: four vertical columns of radius 1.5 m at (+-12.5, +-12.5) m from z = -12 m to above the
        waterline; at each corner a node box 3 x 3 x 2 m (z -10...-8 m) around the column;
        horizontal tubes of radius 1 m with their axes at z = -9 m: two pontoons along x at
        y = +-12.5 m, a spine along x at y = 0 and two cross tubes along y at x = +-4 m; 2 x 2 x 2 m
        junction blocks where the tubes meet (x = +-4 m, y = 0 and +-12.5 m); hinge blocks 2 x 2 x 2 m
        under the flaps' central gap (|y| <= 1 m) and 2 x 0.5 x 2 m blocks between each flap end and
        the node box (10.5 <= |y| <= 11 m), both at 11.5 <= |x| <= 13.5 m, z -10...-8 m.
  Simplifications (stated): the blocks and node boxes are made 5 cm larger on each side than the
  tubes and columns they surround, and the spine's radius is 0.95 m, so that no tube or column is
  tangent to a block face (tangencies make degenerate panels). The semicircular hinge trough of
  base.obj coincides with the flaps' rounded bottoms: that surface is the flaps' (given to the base,
  tried, the flaps lose all heave force and added mass, against every NumWEC code). Faces where two
  bodies touch (flap ends against the hinge blocks) are not meshed (contact).
  The columns are circular here; NumWEC_data/Fe.dat corresponds to octagonal columns (waterplane
  25.46 m^2 instead of 28.27 m^2), WaveDyn's HDB to circular ones (28.2 m^2).

Mesh: built with gmsh (OpenCASCADE booleans of the primitives, half model y >= 0, quads and
triangles), mirrored by Capytaine's xOz reflection symmetry (ReflectionSymmetricMesh); lids made by
Capytaine's generate_lid at z = -LID_DEPTH on the waterplanes of the four columns and the four flap
slabs (lids on the waterplane z = 0 itself, tried, left strong irregular-frequency spikes).

BEM: direct method, the shared Green-function table; at 200 m depth below 0.5 rad/s, with the
infinite-depth Green function from 0.5 rad/s up (kh >= 5.1; the run checks the switch at 0.5 rad/s).
Frequencies: 0.05 ... 1.0 rad/s step 0.05, 1.025 ... 2.0 step 0.025, 2.05 ... 2.5 step 0.05, and
omega = inf.

Usage:  .venv/bin/python resources/bem/f3of.py [--output PATH] [--panel H] [--panel-deep H]
            [--n-curv N] [--omegas "w1,..."] [--omega-deep W] [--mesh-only]
Needs:  .venv/bin/pip install gmsh==4.15.2
The run prints hydrostatic checks, damping spikes/decay, and a comparison with the NumWEC WaveDyn and
ProteusDS hydrodynamic databases ($HYDRO_REFERENCE_DIR or ../shared/reference; skipped if absent).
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
RHO = 1025.0
G = 9.81
DEPTH = 200.0
WAVE_DIRECTION_DEG = 0.0
BASE = dict(name="base", mass=1_089_825.0, cog=np.array([0.0, 0.0, -9.0]))
FORE = dict(name="flap_fore", mass=179_250.0, cog=np.array([-12.5, 0.0, -5.5]))
AFT = dict(name="flap_aft", mass=179_250.0, cog=np.array([12.5, 0.0, -5.5]))

X_FLAP = 12.5          # |x| of the flap axes and of the columns
FLAP_HALF_THICK = 1.0
FLAP_Y = (1.0, 10.5)
Z_HINGE = -9.0
R_COL = 1.5
Y_COL = 12.5
Z_COL_BOTTOM = -12.0
R_TUBE = 1.0
R_SPINE = 0.95
Z_TUBE = -9.0
X_CROSS = 4.0
CLEAR = 0.05           # block half-sizes exceed the tube / column radius by this
LID_DEPTH = 0.1        # m

# 0.05 ... 1.0 rad/s step 0.05, 1.025 ... 2.0 step 0.025 (the standing-wave resonances between the
# flaps at 1.3 and 1.7 rad/s are sharp), 2.05 ... 2.5 step 0.05 (69 values); omega = inf as well
OMEGAS = np.round(np.concatenate([np.arange(1, 21) * 0.05, 1.0 + np.arange(1, 41) * 0.025,
                                  2.0 + np.arange(1, 11) * 0.05]), 10)
OMEGA_DEEP = 0.5       # rad/s: kh = 5.1 at 200 m
PANEL = 1.0            # m, panel size above z = -3 m (columns, flaps)
PANEL_DEEP = 2.0       # m, panel size below
N_CURV = 8             # panels per 2 pi on the curved surfaces (tubes r = 1 m: 0.79 m, columns: limited by PANEL)
H_HYDRO, N_CURV_HYDRO = 2.0, 48   # coarse flat panels but finely faceted curves: hydrostatics only
IRF_RAD_T = np.round(np.arange(0, 501) * 0.1, 10)     # 0 ... 50 s
IRF_EXC_T = np.round(np.arange(-300, 301) * 0.1, 10)  # -30 ... 30 s

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------------------------
# Geometry and mesh (gmsh / OpenCASCADE), half model y >= 0
def build_meshes(h, h_deep, n_curv, verbose=False, z_fine=-3.0):
    """Half-model (y >= 0) meshes. Panel size h above z_fine (the surface-piercing columns and flaps),
    h_deep below, at most 2 pi r / n_curv on the curved surfaces."""
    import gmsh
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 1 if verbose else 0)
        gmsh.model.add("f3of")
        occ = gmsh.model.occ

        def box(x0, x1, y0, y1, z0, z1):
            return (3, occ.addBox(x0, y0, z0, x1 - x0, y1 - y0, z1 - z0))

        def cyl(x, y, z, dx, dy, dz, r):
            return (3, occ.addCylinder(x, y, z, dx, dy, dz, r))

        hb = R_TUBE + CLEAR                 # half size of the 2 m blocks (+ clearance)
        hn = R_COL + CLEAR                  # half size of the 3 m node boxes
        zb0, zb1 = Z_TUBE - hb, Z_TUBE + hb
        base = []
        for sx in (-1, 1):
            for sy in (-1, 1):
                base.append(cyl(sx * X_FLAP, sy * Y_COL, Z_COL_BOTTOM, 0, 0, 1.0 - Z_COL_BOTTOM, R_COL))
                base.append(box(sx * X_FLAP - hn, sx * X_FLAP + hn, sy * Y_COL - hn, sy * Y_COL + hn, zb0, zb1))
                # junction blocks of the pontoons and cross tubes
                base.append(box(sx * X_CROSS - hb, sx * X_CROSS + hb, sy * Y_COL - hb, sy * Y_COL + hb, zb0, zb1))
                # hinge-end blocks between the flap ends and the node boxes
                y_in, y_out = FLAP_Y[1], Y_COL - hn
                base.append(box(sx * X_FLAP - FLAP_HALF_THICK, sx * X_FLAP + FLAP_HALF_THICK,
                                min(sy * y_in, sy * y_out), max(sy * y_in, sy * y_out), Z_TUBE - 1.0, Z_TUBE + 1.0))
            # spine blocks, cross tubes, hinge blocks under the flaps' central gap
            base.append(box(sx * X_CROSS - hb, sx * X_CROSS + hb, -hb, hb, zb0, zb1))
            base.append(cyl(sx * X_CROSS, -(Y_COL - hb), Z_TUBE, 0, 2 * (Y_COL - hb), 0, R_TUBE))
            base.append(box(sx * X_FLAP - FLAP_HALF_THICK, sx * X_FLAP + FLAP_HALF_THICK, -FLAP_Y[0], FLAP_Y[0],
                            Z_TUBE - 1.0, Z_TUBE + 1.0))
        for sy in (-1, 1):      # pontoons along x
            base.append(cyl(-(X_FLAP - hn), sy * Y_COL, Z_TUBE, 2 * (X_FLAP - hn), 0, 0, R_TUBE))
        base.append(cyl(-(X_FLAP - FLAP_HALF_THICK), 0, Z_TUBE, 2 * (X_FLAP - FLAP_HALF_THICK), 0, 0, R_SPINE))
        base_vol, _ = occ.fuse(base[:1], base[1:])

        flaps = {}
        for name, xc in (("flap_fore", -X_FLAP), ("flap_aft", X_FLAP)):
            parts = []
            for sy in (-1, 1):
                y0, y1 = sorted((sy * FLAP_Y[0], sy * FLAP_Y[1]))
                b = box(xc - FLAP_HALF_THICK, xc + FLAP_HALF_THICK, y0, y1, Z_HINGE, 1.0)
                c = cyl(xc, y0, Z_HINGE, 0, y1 - y0, 0, FLAP_HALF_THICK)
                fused, _ = occ.fuse([b], [c])
                parts += fused
            flaps[name] = parts

        # Keep y >= 0, z <= 0
        def clip(vols):
            keep = box(-60, 60, 0, 60, -60, 0)
            out, _ = occ.intersect(vols, [keep], removeObject=True, removeTool=True)
            return out
        groups = {"base": clip(base_vol)}
        for name in flaps:
            groups[name] = clip(flaps[name])
        occ.synchronize()

        # Fragment all volumes together so that contact faces are shared
        all_vols = sum(groups.values(), [])
        _, out_map = occ.fragment(all_vols, [])
        occ.synchronize()
        owner = {}
        k = 0
        for name, vols in groups.items():
            for _ in vols:
                for (d, t) in out_map[k]:
                    owner[t] = name
                k += 1

        field = gmsh.model.mesh.field
        fb = field.add("Box")
        field.setNumber(fb, "VIn", h)
        field.setNumber(fb, "VOut", h_deep)
        for key, val in (("XMin", -60), ("XMax", 60), ("YMin", -60), ("YMax", 60), ("ZMin", z_fine), ("ZMax", 1.0),
                         ("Thickness", 2.0)):
            field.setNumber(fb, key, val)
        field.setAsBackgroundMesh(fb)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h_deep)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.02)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", n_curv)
        gmsh.option.setNumber("Mesh.Algorithm", 8)
        gmsh.option.setNumber("Mesh.RecombineAll", 1)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
        gmsh.model.mesh.generate(2)

        node_tags, coords, _ = gmsh.model.mesh.getNodes()
        xyz = np.asarray(coords).reshape(-1, 3)
        index = {int(t): i for i, t in enumerate(node_tags)}

        # Count the volumes bounding each surface
        bounding = {}
        for vol, name in owner.items():
            for (d, s) in gmsh.model.getBoundary([(3, vol)], oriented=True, combined=False):
                bounding.setdefault(abs(s), []).append((name, 1 if s > 0 else -1))

        def element_faces(surface):
            faces = []
            types, _, nodes = gmsh.model.mesh.getElements(2, surface)
            for t, nd in zip(types, nodes):
                nn = {2: 3, 3: 4}[int(t)]
                for f in np.asarray(nd, dtype=np.int64).reshape(-1, nn):
                    faces.append([index[int(n)] for n in f])
            return faces

        def oriented(faces, vol, delta=0.2):
            """Faces turned so that their normals point out of volume `vol`: gmsh's isInside test at
            c -+ delta n on a few faces of the surface (gmsh orients all the elements of a surface
            alike); delta exceeds the sagitta of the flat panels on the curved surfaces."""
            votes = 0
            for f in faces[:: max(1, len(faces) // 7)][:7]:
                p = xyz[f]
                c = p.mean(axis=0)
                n = np.cross(p[2] - p[0], p[-1] - p[1]) if len(f) == 4 else np.cross(p[1] - p[0], p[2] - p[0])
                n /= np.linalg.norm(n)
                votes += int(gmsh.model.isInside(3, vol, list(c - delta * n))) - \
                    int(gmsh.model.isInside(3, vol, list(c + delta * n)))
            if votes == 0:
                raise RuntimeError(f"cannot orient a surface of volume {vol}")
            return faces if votes > 0 else [f[::-1] for f in faces]

        volumes = {name: 0.0 for name in groups}
        for vol, name in owner.items():
            volumes[name] += gmsh.model.occ.getMass(3, vol)

        hulls = {name: [] for name in groups}       # wetted faces
        closed = {name: [] for name in groups}      # wetted + contact faces (closed hulls)
        lids = {name: [] for name in groups}
        for s, users in bounding.items():
            xmin, ymin, zmin, xmax, ymax, zmax = gmsh.model.getBoundingBox(2, s)
            if ymax < 1e-6:
                continue                            # on the symmetry plane y = 0
            faces = element_faces(s)
            if zmin > -1e-6:                        # on the waterplane z = 0: a lid, normals down
                p = xyz[faces[0]]
                nz = np.cross(p[2] - p[0], p[-1] - p[1])[2] if len(faces[0]) == 4 else np.cross(p[1] - p[0], p[2] - p[0])[2]
                lids[users[0][0]] += [f[::-1] for f in faces] if nz > 0 else faces
                continue
            vols = [v for v, nm in owner.items() if any(u[0] == nm for u in users)]
            for name, _ in users:
                own = [v for v in owner if owner[v] == name and any(abs(b[1]) == s for b in
                       gmsh.model.getBoundary([(3, v)], oriented=False, combined=False))]
                f = oriented(faces, own[0])
                closed[name] += f
                if len(users) == 1:
                    hulls[name] += f
            del vols
        print("gmsh volumes (half model, m^3): " + ", ".join(f"{k} {2 * v:.3f}" for k, v in volumes.items()))
        return xyz, hulls, closed, lids
    finally:
        gmsh.finalize()


def half_mesh(xyz, faces, name):
    used = sorted({i for f in faces for i in f})
    remap = {old: new for new, old in enumerate(used)}
    return cpt.Mesh(vertices=xyz[used], faces=[[remap[i] for i in f] for f in faces], name=name)


def build_bodies(h, h_deep, n_curv, verbose=False):
    """Bodies for the BEM (mesh h, h_deep, n_curv) and closed hulls for the hydrostatics, meshed
    separately and finer (H_HYDRO, N_CURV_HYDRO) so that the faceting of the columns does not bias
    the waterplane (a 16-gon has 2.6 % less area than its circle)."""
    xyz, hulls, _, lids = build_meshes(h, h_deep, n_curv, verbose)
    xyz_h, _, closed, _ = build_meshes(H_HYDRO, H_HYDRO, N_CURV_HYDRO, verbose)
    bodies, closed_meshes = [], []
    for spec in (BASE, FORE, AFT):
        n = spec["name"]
        hull = bh.half_symmetric(half_mesh(xyz, hulls[n], f"{n}_half"), name=f"{n}_hull")
        half = half_mesh(xyz, hulls[n], f"{n}_half")
        lid = bh.half_symmetric(half.generate_lid(z=-LID_DEPTH, faces_max_radius=0.5 * h), name=f"{n}_lid")
        bodies.append(cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=spec["cog"]),
                                       center_of_mass=spec["cog"], mass=spec["mass"], name=n))
        closed_meshes.append(bh.half_symmetric(half_mesh(xyz_h, closed[n], f"{n}_closed_half")).merged())
    return bodies, closed_meshes


def hydrostatics(mesh, spec):
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=spec["cog"]),
                            center_of_mass=spec["cog"], mass=spec["mass"], name=spec["name"] + "_closed")
    hs = body.compute_hydrostatics(rho=RHO, g=G)
    K = bh.clean(hs["hydrostatic_stiffness"].sel(influenced_dof=bh.DOF_NAMES, radiating_dof=bh.DOF_NAMES).values)
    V = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[np.abs(cb) < 1e-9] = 0.0
    return K, V, cb, float(hs["waterplane_area"])


# ---------------------------------------------------------------------------------------------
def solve(bodies, omegas, method, omega_deep):
    """Finite depth (200 m) below omega_deep, Capytaine's infinite-depth Green function from omega_deep
    up (there kh >= 5: tanh(kh) = 1 - 1e-4 and the sea floor changes the results by O(exp(-2 kh)));
    omega = inf in infinite depth (its limit does not depend on the depth)."""
    allb = bodies[0] + bodies[1] + bodies[2]
    assert isinstance(allb.mesh_including_lid, cpt.ReflectionSymmetricMesh), "symmetry lost when joining"
    solver = cpt.BEMSolver(method=method, green_function=bh.green_function())
    labels = bh.dof_labels([b.name for b in bodies])
    progress = sys.stderr.isatty()

    def run(oms, depth, with_waves=True):
        coords = {"omega": oms, "radiating_dof": labels, "water_depth": [depth], "rho": [RHO], "g": [G]}
        if with_waves:
            coords["wave_direction"] = [np.radians(WAVE_DIRECTION_DEG)]
        return solver.fill_dataset(xr.Dataset(coords=coords), allb, progress_bar=progress, hydrostatics=False)

    parts = []
    shallow = omegas[omegas < omega_deep]
    deep = omegas[omegas >= omega_deep]
    if len(shallow):
        parts.append(run(shallow, DEPTH))
    if len(deep):
        parts.append(run(deep, np.inf))
    out = bh.concatenated(parts, labels)
    ds_inf = run([np.inf], np.inf, with_waves=False)
    out["A_inf"] = bh.as_matrix(ds_inf.added_mass, labels)[:, :, 0]
    # the switch of Green functions checked: omega_deep solved both ways
    check = bh.depth_switch_check(run, out, labels, omega_deep, DEPTH, deep) if len(shallow) else None
    return labels, out, check


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", type=Path, default=HERE / "f3of.h5")
    ap.add_argument("--panel", type=float, default=PANEL)
    ap.add_argument("--panel-deep", type=float, default=PANEL_DEEP)
    ap.add_argument("--n-curv", type=float, default=N_CURV)
    ap.add_argument("--method", default="direct", choices=["direct", "indirect"])
    ap.add_argument("--omegas", default=None, help="comma-separated list (tests), default: the file's grid")
    ap.add_argument("--mesh-only", action="store_true", help="build the meshes and the hydrostatics, then stop")
    ap.add_argument("--omega-deep", type=float, default=OMEGA_DEEP,
                    help="from this frequency up, infinite-depth Green function (kh >= 5)")
    args = ap.parse_args()

    t0 = time.perf_counter()
    cpt.set_logging("WARNING")
    print(f"Capytaine {cpt.__version__}; method {args.method}; water depth {DEPTH} m; rho {RHO}")
    omegas = OMEGAS if args.omegas is None else np.array([float(x) for x in args.omegas.split(",")])

    bodies, closed = build_bodies(args.panel, args.panel_deep, args.n_curv)
    for b in bodies:
        print(f"Mesh {b.name}: hull {b.mesh.nb_faces} panels ({b.mesh.half.nb_faces} per half), "
              f"lid {b.lid_mesh.nb_faces} panels at z = {-LID_DEPTH:g} m")
    props = []
    for spec, mesh in zip((BASE, FORE, AFT), closed):
        K, V, cb, awp = hydrostatics(mesh, spec)
        print(f"Hydrostatics {spec['name']}: V = {V:.3f} m^3, cb = {cb.round(4)}, A_wp = {awp:.3f} m^2, "
              f"K33 = {K[2, 2]:.6g} N/m, K44 = {K[3, 3]:.6g}, K55 = {K[4, 4]:.6g} N·m/rad; mass {spec['mass']:.6g} kg, "
              f"rho V = {RHO * V:.6g} kg")
        props.append(dict(name=spec["name"], cg=spec["cog"], cb=cb, disp_vol=V, K_hs=K))
    total_v = sum(p["disp_vol"] for p in props)
    total_m = sum(s["mass"] for s in (BASE, FORE, AFT))
    print(f"Whole device: rho V = {RHO * total_v:.6g} kg vs total mass {total_m:.6g} kg "
          f"({bh.gap(RHO * total_v, total_m):+.2f} %)")
    if args.mesh_only:
        return

    t_solve = time.perf_counter()
    labels, out, check = solve(bodies, omegas, args.method, args.omega_deep)
    t_solve = time.perf_counter() - t_solve
    print(f"BEM solve: {len(omegas)} frequencies ({int(np.sum(omegas < args.omega_deep))} at depth {DEPTH:g} m, the "
          f"others with the infinite-depth Green function) + infinity, 18 radiation + 1 diffraction problems each: "
          f"{t_solve:.1f} s")
    if check is not None:
        print(f"Depth switch at omega = {args.omega_deep} rad/s: finite vs infinite depth, max |dA|/max|A| = "
              f"{100 * check[0]:.3f} %, max |dB|/max|B| = {100 * check[1]:.3f} %")
    w, A, B, A_inf, X, X_fk, X_sc = (out[k] for k in ("w", "A", "B", "A_inf", "X", "X_fk", "X_sc"))
    bh.check_and_report(w, B, labels, dict((("A", A), ("B", B), ("X", X)) + ((("A_inf", A_inf),) if A_inf is not None else ())))

    attrs = {
        "description": "F3OF: base + fore flap (x = -12.5 m) + aft flap (x = +12.5 m), water depth 200 m, rho 1025. "
                       "WEC-Sim BEMIO layout, normalized values.",
        "generated_by": "resources/bem/f3of.py",
        "capytaine_version": cpt.__version__,
        "bem_method": args.method,
        "green_function": f"Delhommeau {bh.GREEN_FUNCTION_SETTINGS}",
        "mesh": "; ".join(f"{b.name}: {b.mesh.nb_faces} panels, lid {b.lid_mesh.nb_faces}" for b in bodies)
                + " (gmsh, xOz symmetry)",
        "added_mass_inf_freq": "Capytaine omega = inf solve (infinite depth)",
        "water_depth_note": f"Green function at 200 m depth below {args.omega_deep} rad/s, infinite depth above (kh >= 5)",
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


def load_wdn(folder):
    """WaveDyn HDB (NumWEC): bodies Flap1, Flap2, Base; A/rho, B/(rho w), |X|/(rho g), phase (deg)."""
    T = np.loadtxt(folder / "PeriodB_Ma_Mainf.dat")
    fin = T > 0
    w = 2 * np.pi / T[fin]
    A = np.concatenate([np.loadtxt(folder / f"Ma{k}ij.dat").reshape(-1, 6, 18) for k in (1, 2, 3)], axis=1)
    B = np.concatenate([np.loadtxt(folder / f"B{k}ij.dat").reshape(-1, 6, 18) for k in (1, 2, 3)], axis=1)
    A = A[fin] * RHO
    B = B[fin] * RHO * w[:, None, None]
    Tf = np.loadtxt(folder / "PeriodFe.dat")
    wf = 2 * np.pi / Tf
    Xm = np.loadtxt(folder / "FeMod.dat") * RHO * G
    order = np.argsort(w)
    orderf = np.argsort(wf)
    return dict(w=w[order], A=A[order], B=B[order], wf=wf[orderf], Xmag=Xm[orderf])


def load_pds(folder):
    """ProteusDS HDB (NumWEC): Body0 = base, Body1 = flap1, Body2 = flap2; dimensional."""
    n = 3
    def mat(kind):
        blocks = None
        for i in range(n):
            for j in range(n):
                d = np.loadtxt(folder / f"PDS_F3OF_HDB_{kind}_Body{i}Body{j}.dat", comments="#")
                if blocks is None:
                    w = d[:, 0]
                    blocks = np.zeros((len(w), 6 * n, 6 * n))
                blocks[:, 6 * i:6 * i + 6, 6 * j:6 * j + 6] = d[:, 1:].reshape(-1, 6, 6)
        return w, blocks
    w, A = mat("Maij")
    _, B = mat("Bij")
    X = []
    for b in ("Body0", "flap1", "flap2"):
        parts = []
        for kind in ("Inc", "Diff"):
            amp = np.loadtxt(folder / f"PDS_F3OF_HDB_{kind}Amp_{b}.dat")
            ph = np.loadtxt(folder / f"PDS_F3OF_HDB_{kind}Phase_{b}.dat")
            parts.append((amp[:, 0], amp[:, 1:] * np.exp(1j * ph[:, 1:])))
        assert np.allclose(parts[0][0], parts[1][0])
        X.append(parts[0][1] + parts[1][1])
        wx = parts[0][0]
    X = np.concatenate(X, axis=1)
    o, ox = np.argsort(w), np.argsort(wx)
    return dict(w=w[o], A=A[o], B=B[o], wx=wx[ox], X=X[ox])


def compare(w, A, B, X, A_inf, props, ref):
    folder = ref / "timeseries" / "f3of" / "numwec"
    if not (folder / "WDN" / "HDB" / "Ma1ij.dat").is_file():
        return
    wdn = load_wdn(folder / "WDN" / "HDB")
    pds = load_pds(folder / "PDS" / "HDB") if (folder / "PDS" / "HDB").is_dir() else None
    # Our dof blocks: base 0-5, fore 6-11, aft 12-17. WaveDyn: Flap1 0-5, Flap2 6-11, Base 12-17.
    # ProteusDS: Body0 (base) 0-5, flap1 6-11, flap2 12-17.
    ours = {"base": 0, "flap_fore": 6, "flap_aft": 12}

    def interp(wr, M, i, j, om):
        return float(np.interp(om, wr, M[:, i, j]))

    # Which of Flap1 / Flap2 is up-wave: compare the surge excitation magnitudes (the down-wave flap is
    # shaded at short waves) with ours
    sel = (w >= 0.8) & (w <= 2.0)
    r_ours = np.mean(np.abs(X[6, 0, sel]) / np.abs(X[12, 0, sel]))
    x1 = np.interp(w[sel], wdn["wf"], wdn["Xmag"][:, 0])
    x2 = np.interp(w[sel], wdn["wf"], wdn["Xmag"][:, 6])
    r_wdn = np.mean(x1 / x2)
    flap1_is_fore = (r_ours - 1) * (r_wdn - 1) > 0
    print(f"\nUp-wave flap: mean |X1 fore| / |X1 aft| over 0.8-2 rad/s = {r_ours:.3f} here; WaveDyn |X1 Flap1| / "
          f"|X1 Flap2| = {r_wdn:.3f} -> WaveDyn's Flap1 is the {'fore' if flap1_is_fore else 'aft'} flap")
    wd = {"base": 12, "flap_fore": 0 if flap1_is_fore else 6, "flap_aft": 6 if flap1_is_fore else 0}
    pd = {"base": 0, "flap_fore": 6, "flap_aft": 12}
    if pds is not None:
        xs = np.mean(np.interp(w[sel], pds["wx"], np.abs(pds["X"][:, 6])) /
                     np.interp(w[sel], pds["wx"], np.abs(pds["X"][:, 12])))
        p1_fore = (r_ours - 1) * (xs - 1) > 0
        pd = {"base": 0, "flap_fore": 6 if p1_fore else 12, "flap_aft": 12 if p1_fore else 6}
        print(f"  ProteusDS |X1 flap1| / |X1 flap2| = {xs:.3f} -> ProteusDS's flap1 is the {'fore' if p1_fore else 'aft'} flap")

    print(f"\nComparison with the NumWEC HDBs (WaveDyn, ProteusDS); heave and surge terms (independent of the "
          "reference point), dimensional, gaps in %")
    def picks(oms):
        ks = []
        for om in oms:
            k = int(np.argmin(np.abs(w - om)))
            if abs(w[k] - om) < 0.05 and k not in ks:
                ks.append(k)
        return ks

    print(f"{'omega':>5} | {'body':>9} {'term':>4} | {'this':>10} {'WaveDyn':>10} {'gap':>6} | {'ProteusDS':>10} {'gap':>6}")
    for k in picks((0.3, 0.5, 0.8, 1.0, 1.5, 2.0)):
        for body in ("base", "flap_fore", "flap_aft"):
            for name, d, M in (("A33", 2, A), ("B33", 2, B), ("A11", 0, A), ("B11", 0, B)):
                i = ours[body] + d
                v = M[i, i, k]
                key = name[0]
                vw = interp(wdn["w"], wdn[key], wd[body] + d, wd[body] + d, w[k])
                line = f"{w[k]:5.2f} | {body:>9} {name:>4} | {v:10.4g} {vw:10.4g} {bh.gap(v, vw):+6.1f} |"
                if pds is not None:
                    vp = interp(pds["w"], pds[key], pd[body] + d, pd[body] + d, w[k])
                    line += f" {vp:10.4g} {bh.gap(v, vp):+6.1f}"
                print(line)
    print(f"\n{'omega':>5} | {'body':>9} {'term':>4} | {'|X| this':>10} {'WaveDyn':>10} {'gap':>6} | {'ProteusDS':>10} {'gap':>6}")
    for k in picks((0.3, 0.5, 0.8, 1.0, 1.5, 2.0)):
        for body in ("base", "flap_fore", "flap_aft"):
            for name, d in (("X3", 2), ("X1", 0)):
                v = abs(X[ours[body] + d, 0, k])
                vw = float(np.interp(w[k], wdn["wf"], wdn["Xmag"][:, wd[body] + d]))
                line = f"{w[k]:5.2f} | {body:>9} {name:>4} | {v:10.4g} {vw:10.4g} {bh.gap(v, vw):+6.1f} |"
                if pds is not None:
                    vp = float(np.interp(w[k], pds["wx"], np.abs(pds["X"][:, pd[body] + d])))
                    line += f" {vp:10.4g} {bh.gap(v, vp):+6.1f}"
                print(line)
    print("\nHydrostatics: " + "; ".join(f"{p['name']} V = {p['disp_vol']:.2f} m^3, K33 = {p['K_hs'][2, 2]:.5g} N/m "
                                        f"(WaveDyn rho g A_wp from |X3| at its longest period: "
                                        f"{wdn['Xmag'][0, wd[p['name']] + 2]:.5g})" for p in props))


if __name__ == "__main__":
    main()
