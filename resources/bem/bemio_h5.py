"""Shared tools for the Capytaine 3.0.0 scripts in resources/bem/ (rm3.py, oswec.py, f3of.py).

- `write_bemio`: a multi-body writer for WEC-Sim's BEMIO .h5 layout (the current MATLAB writer's
  layout, as read by WEC-Sim, HydroChrono and this project), generalized from sphere.py.
- `patch_block_circulant_matvec`: the FFT block-circulant product for rotation-symmetric meshes
  (same patch as sphere.py; see README.md, "Run time").
- Axisymmetric mesh building from an ordered meridian profile (`profile_points`, `axisymmetric_mesh`),
  since `RotationSymmetricMesh.from_profile_points` sorts the points by z and so cannot mesh a
  profile that goes down and up again (an annular float, a plate).
- Matrix extraction from Capytaine datasets, impulse response functions, reference-folder lookup.

The scripts must set OPENBLAS_NUM_THREADS=1 before numpy is imported (see sphere.py); this module
sets it too, in case it is imported first.
"""

import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from pathlib import Path   # noqa: E402

import h5py                # noqa: E402
import numpy as np         # noqa: E402

import capytaine as cpt    # noqa: E402

DOF_NAMES = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
HERE = Path(__file__).resolve().parent
PROJECT_ROOT = HERE.parent.parent


# ---------------------------------------------------------------------------------------------
# Speed-up for Capytaine 3.0.0's rotation-symmetric solver (identical to sphere.py's patch)
def patch_block_circulant_matvec():
    """Replace BlockCirculantMatrix @ vector by an FFT-based product (same result to round-off).

    Capytaine 3.0.0 multiplies a block-circulant matrix by a vector with n^2 small block products in
    a Python loop (n = number of azimuthal panels). A block-circulant product is a circular
    convolution over the block index, i.e. a batched product of the FFTs. The patch is checked
    against Capytaine's own product before use and applied only to Capytaine 3.0.0. Matrices with
    at most 3 blocks (the 2-block matrices of a reflection symmetry) keep Capytaine's product.
    """
    from capytaine.tools import block_circulant_matrices as bcm
    if cpt.__version__ != "3.0.0":
        return False
    if getattr(bcm.BlockCirculantMatrix, "_sphere_py_patched", False):
        return True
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
# Green function
GREEN_FUNCTION_SETTINGS = dict(tabulation_nr=1500, tabulation_nz=1000, tabulation_nb_integration_points=2001)


def green_function():
    """Capytaine's Delhommeau Green function with a finer tabulation than the default (676 x 372
    points in (kR, kz), 1001 integration points).

    With the default table, the RM3 spar's heave and pitch damping had a narrow false dip at
    0.64 rad/s (B99 half of its Haskind value, between 0.635 and 0.645 rad/s; the same with the
    direct and the indirect method, with or without lid, on every mesh tried) and wiggles near
    1.2 rad/s; a 1000 x 600 table removed those but left a +5 % bump at 0.96 rad/s, which the
    1500 x 1000 table removes. Building this table takes about 4 minutes once; Capytaine caches it
    on disk (its default cache folder, ~/.cache/capytaine) for the next runs.
    """
    return cpt.Delhommeau(**GREEN_FUNCTION_SETTINGS)


# ---------------------------------------------------------------------------------------------
# Axisymmetric meshes from an ordered meridian profile
def segment_points(p0, p1, size, *, refine_start=None, refine_end=None, growth=1.5):
    """Points from p0 to p1 (2-D (r, z)), excluding p1, with nominal spacing `size`.

    `refine_start` / `refine_end`: a first (last) step of that length, the steps then growing by
    `growth` up to `size` (used at the waterline, where a lid rim must meet a vertex ring, and at
    sharp edges).
    """
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    length = np.linalg.norm(p1 - p0)

    def graded(first):
        steps = [first]
        while steps[-1] * growth < size and sum(steps) + steps[-1] * growth < length / 2:
            steps.append(steps[-1] * growth)
        return steps

    head = graded(refine_start) if refine_start else []
    tail = graded(refine_end)[::-1] if refine_end else []
    middle = length - sum(head) - sum(tail)
    if middle < -1e-9:
        raise ValueError("segment too short for the requested refinement")
    n_mid = max(1, int(np.ceil(middle / size - 1e-9))) if middle > 1e-9 else 0
    steps = head + [middle / n_mid] * n_mid + tail if n_mid else head + tail
    s = np.concatenate([[0.0], np.cumsum(steps)[:-1]]) / length
    return p0 + s[:, None] * (p1 - p0)


def profile_points(segments):
    """Concatenate segments [(p0, p1, size, kwargs), ...] (each p1 = next p0) into one (r, z) polyline."""
    pts = [segment_points(p0, p1, size, **kw) for (p0, p1, size, kw) in segments]
    pts.append(np.asarray(segments[-1][1], float)[None, :])
    out = np.concatenate(pts)
    for k in range(len(segments) - 1):
        if not np.allclose(segments[k][1], segments[k + 1][0]):
            raise ValueError(f"segments {k} and {k+1} are not contiguous")
    return out


def axisymmetric_mesh(rz, n, *, name=None):
    """RotationSymmetricMesh of the meridian polyline rz (M, 2) = (r, z), repeated n times around Oz.

    The polyline is used in the given order (no sorting). The normal of each panel is
    (azimuthal direction) x (direction along the profile): traverse the section counterclockwise
    (r to the right, z up), i.e. with the body on the left, for outward normals; a horizontal profile
    traversed towards larger r has downward normals (a lid).
    """
    rz = np.asarray(rz, float)
    pts = np.stack([rz[:, 0], np.zeros(len(rz)), rz[:, 1]], axis=1)
    c, s = np.cos(2 * np.pi / n), np.sin(2 * np.pi / n)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    m = len(pts)
    vertices = np.concatenate([pts, pts @ rot.T])
    faces = np.array([(i, i + m, i + m + 1, i + 1) for i in range(m - 1)])
    wedge = cpt.Mesh(vertices=vertices, faces=faces)
    return cpt.RotationSymmetricMesh(wedge=wedge, n=n, name=name)


def nodes(a, b, size, *, refine_a=None, refine_b=None, growth=1.5):
    """1-D node coordinates from a to b (both included), nominal spacing `size`, optionally graded
    from a first step `refine_a` at a / a last step `refine_b` at b."""
    p = segment_points((a, 0.0), (b, 0.0), size, refine_start=refine_a, refine_end=refine_b, growth=growth)
    return np.concatenate([p[:, 0], [b]])


def grid_patch(fun, us, vs):
    """Quadrilateral patch of the parametric surface fun(U, V) -> (..., 3) over the node arrays us, vs.
    Returns (vertices (nu*nv, 3), faces (n, 4)); the face normal is along dP/du x dP/dv."""
    U, V = np.meshgrid(np.asarray(us, float), np.asarray(vs, float), indexing="ij")
    P = np.asarray(fun(U, V), float).reshape(len(us) * len(vs), 3)
    nv = len(vs)
    faces = [(i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1)
             for i in range(len(us) - 1) for j in range(nv - 1)]
    return P, np.array(faces)


def assemble(patches, *, interior=None, down=False, name=None):
    """One Mesh from grid patches [(vertices, faces), ...]. Each patch is oriented so that its normals
    point away from the point `interior` (convex bodies), or downwards if `down` (lids).
    Duplicate vertices are merged by Capytaine's mesh cleaning."""
    all_v, all_f, offset = [], [], 0
    for v, f in patches:
        quad = v[f]                                          # (n, 4, 3)
        nrm = np.cross(quad[:, 2] - quad[:, 0], quad[:, 3] - quad[:, 1])
        ok = np.linalg.norm(nrm, axis=1) > 1e-14
        if down:
            flip = np.sum(nrm[ok, 2]) > 0
        else:
            centre = quad.mean(axis=1)
            flip = np.sum(np.einsum("ij,ij->i", nrm[ok], centre[ok] - np.asarray(interior))) < 0
        if flip:
            f = f[:, ::-1]
        all_v.append(v)
        all_f.append(f + offset)
        offset += len(v)
    return cpt.Mesh(vertices=np.concatenate(all_v), faces=np.concatenate(all_f), name=name)


def quarter_symmetric(mesh, *, name=None):
    """The mesh of x >= 0, y >= 0 -> ReflectionSymmetricMesh(ReflectionSymmetricMesh(., 'xOz'), 'yOz')."""
    return cpt.ReflectionSymmetricMesh(cpt.ReflectionSymmetricMesh(mesh, plane="xOz"), plane="yOz", name=name)


def half_symmetric(mesh, *, name=None):
    """The mesh of y >= 0 -> ReflectionSymmetricMesh(., 'xOz') (mirror y -> -y)."""
    return cpt.ReflectionSymmetricMesh(mesh, plane="xOz", name=name)


def polygon_area_moments(r, n):
    """Area and second moment I_x (= I_y) of the regular n-gon of circumradius r centred on the axis."""
    theta = 2 * np.pi * np.arange(n) / n
    x, y = r * np.cos(theta), r * np.sin(theta)
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    return 0.5 * cross.sum(), np.sum(cross * (x**2 + x * x1 + x1**2)) / 12.0


# ---------------------------------------------------------------------------------------------
# Results -> arrays
def dof_labels(body_names):
    return [f"{b}__{d}" for b in body_names for d in DOF_NAMES]


def as_matrix(da, labels):
    """(omega, influenced_dof, radiating_dof) -> numpy (6N, 6N, Nw): row = force dof, column = radiating dof."""
    return da.transpose("influenced_dof", "radiating_dof", "omega").sel(
        influenced_dof=labels, radiating_dof=labels).values


def as_force(da, labels):
    """(omega, wave_direction, influenced_dof) complex -> (6N, Ndir, Nw), in WAMIT's e^{+i omega t} convention."""
    x = da.transpose("influenced_dof", "wave_direction", "omega").sel(influenced_dof=labels).values
    return np.conj(x)    # Capytaine: e^{-i omega t}; WAMIT/BEMIO: e^{+i omega t}


def trapezoid_weights(w):
    """Weights q such that sum(q * f) is the trapezoid rule for int f dw over the samples w."""
    q = np.zeros_like(w)
    dw = np.diff(w)
    q[:-1] += dw / 2
    q[1:] += dw / 2
    return q


def radiation_irf(w, B, t):
    """K(t) = (2/pi) int B(w) cos(w t) dw, trapezoid over the given frequencies. B: (n, m, Nw)."""
    kernel = trapezoid_weights(w)[:, None] * np.cos(np.outer(w, t))          # (Nw, Nt)
    return (2.0 / np.pi) * np.einsum("ijw,wt->ijt", B, kernel)


def excitation_irf(w, X, t):
    """K_e(t) = (1/pi) int Re{X(w) e^{i w t}} dw, trapezoid. X: (n, Ndir, Nw), WAMIT convention."""
    kernel = trapezoid_weights(w)[:, None] * np.exp(1j * np.outer(w, t))     # (Nw, Nt)
    return (1.0 / np.pi) * np.real(np.einsum("ijw,wt->ijt", X, kernel))


def damping_decay_report(w, B, labels, threshold=0.01):
    """For every diagonal and coupling term of B (6N, 6N, Nw) with a non-negligible peak, the last
    frequency where |B| exceeds `threshold` x its peak. Returns (rows, worst) with rows sorted by
    that ratio at the last frequency."""
    n = B.shape[0]
    diag = np.abs(np.einsum("iiw->iw", B)).max(axis=1)
    active = diag > 1e-6 * diag.max()          # dofs with a real damping (not yaw of an axisymmetric body)
    scale = np.sqrt(diag)
    rows = []
    for i in range(n):
        for j in range(i, n):
            b = B[i, j]
            peak = np.abs(b).max()
            if not (active[i] and active[j]) or peak < 1e-3 * scale[i] * scale[j] or peak == 0:
                continue       # negligible term (a zero by symmetry)
            above = np.nonzero(np.abs(b) > threshold * peak)[0]
            rows.append((labels[i], labels[j], peak, float(w[above[-1]]), abs(b[-1]) / peak))
    rows.sort(key=lambda r: -r[4])
    return rows


def spike_report(w, B, labels, threshold=0.02):
    """Diagonal damping samples that stand out from the mean of their two neighbours by more than
    `threshold` x the peak (irregular frequencies, mesh resonances). Returns [(label, omega, ratio)]."""
    out = []
    for i in range(B.shape[0]):
        b = B[i, i]
        peak = np.abs(b).max()
        if peak == 0 or len(b) < 3:
            continue
        # second difference relative to a linear interpolation between neighbours (non-uniform w)
        wl, wc, wr = w[:-2], w[1:-1], w[2:]
        lin = b[:-2] + (b[2:] - b[:-2]) * (wc - wl) / (wr - wl)
        dev = np.abs(b[1:-1] - lin) / peak
        for k in np.nonzero(dev > threshold)[0]:
            out.append((labels[i], float(wc[k]), float(dev[k])))
    return out


# ---------------------------------------------------------------------------------------------
# Write the BEMIO .h5 (multi-body)


def concatenated(datasets, labels):
    """A, B, X, X_fk, X_sc and w of Capytaine datasets solved over consecutive frequency ranges
    (e.g. finite depth below a switch frequency, infinite above), joined along frequency."""
    arrays = [dict(A=as_matrix(d.added_mass, labels), B=as_matrix(d.radiation_damping, labels),
                   X=as_force(d.excitation_force, labels), X_fk=as_force(d.Froude_Krylov_force, labels),
                   X_sc=as_force(d.diffraction_force, labels), w=d.omega.values) for d in datasets]
    return {k: np.concatenate([a[k] for a in arrays], axis=-1) for k in arrays[0]}


def depth_switch_check(run, out, labels, omega_deep, depth, deep):
    """The relative change of A and B at `omega_deep` solved in finite depth (`run([w], depth)`)
    against the infinite-depth value in `out`, where the solve switches Green functions; None
    when there is no switch (max |dA| / max |A|, max |dB| / max |B|)."""
    if not (np.isfinite(depth) and np.any(np.isclose(deep, omega_deep))):
        return None
    a = run([omega_deep], depth)
    A1, B1 = as_matrix(a.added_mass, labels)[:, :, 0], as_matrix(a.radiation_damping, labels)[:, :, 0]
    k = int(np.argmin(np.abs(out["w"] - omega_deep)))
    A2, B2 = out["A"][:, :, k], out["B"][:, :, k]
    return (float(np.max(np.abs(A1 - A2)) / np.max(np.abs(A1))), float(np.max(np.abs(B1 - B2)) / np.max(np.abs(B1))))

def check_and_report(w, B, labels, arrays):
    """Stops on non-finite values in any of `arrays` (name -> array), then prints the diagonal
    radiation damping's checks: negative values beyond 0.1 % of its peak, spikes (|B - mean of
    neighbours| > 2 % of the peak) and how fast it decays (the slowest eight terms)."""
    for name, arr in arrays.items():
        if not np.all(np.isfinite(arr)):
            sys.exit(f"non-finite values in {name}")
    b_diag = np.einsum("iiw->iw", B)
    peak = np.abs(b_diag).max(axis=1)
    neg = [(labels[i], float(w[k]), float(b_diag[i, k])) for i, k in zip(*np.nonzero(b_diag < -1e-3 * peak[:, None]))]
    print("Negative diagonal radiation damping (beyond 0.1 % of its peak): " + (", ".join(
        f"{d} at {om:g} rad/s ({v:.3g})" for d, om, v in neg) if neg else "none"))
    spikes = spike_report(w, B, labels)
    print("Spikes in the diagonal damping (|B - mean of neighbours| > 2 % of peak): " + (", ".join(
        f"{d} at {om:g} rad/s ({100 * r:.1f} %)" for d, om, r in spikes) if spikes else "none"))
    print("Damping decay (last frequency where |B| > 1 % of its peak; |B(w_max)|/peak), slowest terms:")
    for a, b, pk, w1, ratio in damping_decay_report(w, B, labels)[:8]:
        print(f"  {a} / {b}: peak {pk:.3g}, > 1 % up to {w1:.2f} rad/s, B(w_max)/peak = {100 * ratio:.1f} %")

def write_bemio(path, *, rho, g, water_depth, w, wave_dirs_deg, bodies, A, B, X, X_fk=None, X_sc=None,
                A_inf=None, irf_rad_t, irf_exc_t, attrs, stiffness_note="about the body reference point "
                "properties/cg, including the weight term"):
    """Write WEC-Sim's BEMIO .h5 layout (current MATLAB writer) for N bodies.

    bodies: list of dicts with keys name, cg (3,), cb (3,), disp_vol, K_hs (6, 6) dimensional.
    A, B: (6N, 6N, Nw) dimensional, row = force dof, column = radiating dof. A_inf: (6N, 6N) or None.
    X, X_fk, X_sc: (6N, Ndir, Nw) complex, dimensional per metre of wave amplitude, WAMIT convention.
    water_depth: a number in m, or np.inf (written as the string "infinite").
    """
    w = np.asarray(w, float)
    nb = len(bodies)
    n = 6 * nb
    assert A.shape == (n, n, len(w)) and B.shape == A.shape and X.shape[0] == n

    def dset(group, name, data, description):
        d = group.create_dataset(name, data=np.asarray(data, dtype=np.float64))
        d.attrs["description"] = np.bytes_(description)
        return d

    def col(v):
        return np.asarray(v, dtype=np.float64).reshape(-1, 1)

    def force_group(group, F, what):
        F = F / (rho * g)
        dset(group, "re", F.real, f"Real component of {what}, normalized by rho*g, per metre of wave "
             "amplitude, WAMIT convention F(t) = Re{(re + i*im)*a*exp(i*w*t)}")
        dset(group, "im", F.imag, f"Imaginary component of {what}, normalized by rho*g, per metre of wave "
             "amplitude, WAMIT convention exp(+i*w*t)")
        dset(group, "mag", np.abs(F), f"Magnitude of {what}, normalized by rho*g, per metre of wave amplitude")
        dset(group, "phase", np.angle(F), f"Phase angle of {what} (rad), atan2(im, re), WAMIT convention "
             "exp(+i*w*t)")

    # irf_rad_t / irf_exc_t None: no impulse response written (the readers then compute K(t) from
    # B(w) on the run's step; sphere_array.py keeps its files small this way)
    K_rad = None if irf_rad_t is None else radiation_irf(w, B, irf_rad_t) / rho
    K_exc = None if irf_exc_t is None else excitation_irf(w, X, irf_exc_t) / (rho * g)

    with h5py.File(path, "w") as f:
        for k, v in attrs.items():
            f.attrs[k] = np.bytes_(str(v))

        sp = f.create_group("simulation_parameters")
        dset(sp, "rho", [[rho]], "Water density (kg/m^3)")
        dset(sp, "g", [[g]], "Gravitational acceleration (m/s^2)")
        if np.isinf(water_depth):
            d = sp.create_dataset("water_depth", data=np.bytes_("infinite"))
            d.attrs["description"] = np.bytes_("Water depth: infinite")
        else:
            dset(sp, "water_depth", [[float(water_depth)]], "Water depth (m)")
        dset(sp, "w", col(w), "Wave frequencies (rad/s)")
        dset(sp, "T", col(2 * np.pi / w), "Wave periods (s), 2*pi/w")
        dset(sp, "wave_dir", col(wave_dirs_deg), "Wave direction (deg)")
        dset(sp, "scaled", [[0.0]], "0: coefficients are stored normalized (divided by rho, rho*w or rho*g)")

        bd = f.create_group("bem_data")
        bd.create_dataset("code", data=np.bytes_("Capytaine"))

        for k, b in enumerate(bodies):
            r = slice(6 * k, 6 * k + 6)
            body = f.create_group(f"body{k + 1}")
            pr = body.create_group("properties")
            pr.create_dataset("name", data=np.bytes_(b["name"]))
            dset(pr, "body_number", [[k + 1.0]], "Number of rigid body from the BEM simulation")
            dset(pr, "cg", col(b["cg"]), "Center of gravity (m); body reference point and rotation centre "
                 "of the coefficients")
            dset(pr, "cb", col(b["cb"]), "Center of buoyancy (m)")
            dset(pr, "disp_vol", [[b["disp_vol"]]], "Displaced volume (m^3)")
            dset(pr, "dof", [[6.0]], "Degrees of freedom")
            dset(pr, "dof_start", [[6.0 * k + 1]], "First degree of freedom of this body")
            dset(pr, "dof_end", [[6.0 * k + 6]], "Last degree of freedom of this body")

            hc = body.create_group("hydro_coeffs")
            am = hc.create_group("added_mass")
            dset(am, "all", A[r] / rho, "Added mass, normalized by rho; (6, 6*Nbodies, Nw): row = force dof "
                 "of this body, column = radiating dof over all bodies")
            if A_inf is not None:
                dset(am, "inf_freq", A_inf[r] / rho, "Infinite frequency added mass, normalized by rho; "
                     "(6, 6*Nbodies)")

            rd = hc.create_group("radiation_damping")
            dset(rd, "all", B[r] / (rho * w[None, None, :]), "Radiation damping, normalized by rho*w; "
                 "(6, 6*Nbodies, Nw): row = force dof of this body, column = radiating dof over all bodies")
            if K_rad is not None:
                irf = rd.create_group("impulse_response_fun")
                dset(irf, "K", K_rad[r], "Radiation impulse response function, normalized by rho: "
                     "K(t) = (2/pi) int B(w) cos(w t) dw (trapezoid over w); (6, 6*Nbodies, Nt)")
                dset(irf, "t", col(irf_rad_t), "Time vector for the impulse response function (s)")
                dset(irf, "w", col(w), "Frequencies used to compute the impulse response function (rad/s); "
                     "the file's own frequencies, no interpolation")

            dset(hc, "linear_restoring_stiffness", b["K_hs"] / (rho * g), "Hydrostatic stiffness matrix, "
                 f"normalized by rho*g, {stiffness_note}")

            ex = hc.create_group("excitation")
            force_group(ex, X[r], "excitation force")
            if X_fk is not None:
                force_group(ex.create_group("froude-krylov"), X_fk[r], "Froude-Krylov force")
            if X_sc is not None:
                force_group(ex.create_group("scattering"), X_sc[r], "scattering (diffraction) force")
            if K_exc is not None:
                eirf = ex.create_group("impulse_response_fun")
                dset(eirf, "f", K_exc[r], "Excitation impulse response function, normalized by rho*g: "
                     "K_e(t) = (1/pi) int Re{X(w) exp(i w t)} dw (trapezoid over w, WAMIT convention); "
                     "(6, Nheadings, Nt)")
                dset(eirf, "t", col(irf_exc_t), "Time vector for the impulse response function (s)")
                dset(eirf, "w", col(w), "Frequencies used to compute the impulse response function (rad/s); "
                     "the file's own frequencies, no interpolation")


# ---------------------------------------------------------------------------------------------
def reference_dir():
    """The shared reference folder ($HYDRO_REFERENCE_DIR, else ../shared/reference next to the
    project root), or None when absent."""
    base = os.environ.get("HYDRO_REFERENCE_DIR")
    candidates = [Path(base)] if base else []
    candidates += [PROJECT_ROOT.parent / "shared" / "reference"]
    for c in candidates:
        if c.is_dir():
            return c
    return None


def clean(M, rel=1e-9):
    """Zero the round-off entries of a matrix (|m| < rel * max|M|)."""
    M = np.array(M, dtype=float)
    return np.where(np.abs(M) < rel * np.abs(M).max(), 0.0, M)


def gap(a, b):
    """Relative gap a/b - 1 in % (nan if b == 0)."""
    return 100.0 * (a / b - 1.0) if b != 0 else float("nan")


def d3_symmetric(sector, name):
    """RotationSymmetricMesh(ReflectionSymmetricMesh(sector, 'xOz'), n=3): the dihedral mesh (the
    semi-submersibles of oc4.py and volturnus.py)."""
    return cpt.RotationSymmetricMesh(cpt.ReflectionSymmetricMesh(sector, plane="xOz"), n=3, name=name)


def patch_nested_block_circulant_cache():
    """Capytaine 3.0.0 caches NestedBlockCirculantMatrix.to_BlockCirculantMatrix with a class-level
    functools.lru_cache (128 entries), which keeps every frequency's S and K matrices alive: with the
    OC4 mesh 0.6 GB per frequency, and the first full run was killed by the kernel's out-of-memory
    killer at 24 GB. The patch keeps the converted matrix on the instance instead (same result,
    freed with the matrix). Applied only to Capytaine 3.0.0."""
    from capytaine.tools import block_circulant_matrices as bcm
    if cpt.__version__ != "3.0.0":
        return False
    inner = getattr(bcm.NestedBlockCirculantMatrix.to_BlockCirculantMatrix, "__wrapped__", None)
    if inner is None:
        return False

    def to_block_circulant(self):
        converted = self.__dict__.get("_converted")
        if converted is None:
            converted = inner(self)
            self._converted = converted
        return converted

    bcm.NestedBlockCirculantMatrix.to_BlockCirculantMatrix = to_block_circulant
    return True


def solve_dihedral(body, omegas, method, omega_deep, depth, *, rho, g, wave_directions_deg, with_limits=True):
    """One D3-symmetric body (oc4.py, volturnus.py): finite depth below omega_deep, the
    infinite-depth Green function from omega_deep up (kh >= 5 at 200 m); omega = inf and omega = 0
    in infinite depth (with_limits; else NaN). depth = np.inf: all in infinite depth. Returns the
    dof labels, the dataset with A_zero and A_inf, and the depth switch's check."""
    import xarray as xr
    m = body.mesh_including_lid
    assert isinstance(m, cpt.RotationSymmetricMesh) and isinstance(m.wedge, cpt.ReflectionSymmetricMesh), \
        "symmetry lost when joining hull and lid"
    solver = cpt.BEMSolver(method=method, green_function=green_function())
    labels = list(DOF_NAMES)          # one body: Capytaine's plain dof names
    progress = sys.stderr.isatty()

    def run(oms, d, with_waves=True):
        coords = {"omega": oms, "radiating_dof": labels, "water_depth": [d], "rho": [rho], "g": [g]}
        if with_waves:
            coords["wave_direction"] = np.radians(wave_directions_deg)
        return solver.fill_dataset(xr.Dataset(coords=coords), body, progress_bar=progress, hydrostatics=False)

    if np.isinf(depth):
        omega_deep = 0.0
    parts = []
    shallow, deep = omegas[omegas < omega_deep], omegas[omegas >= omega_deep]
    if len(shallow):
        parts.append(run(shallow, depth))
    if len(deep):
        parts.append(run(deep, np.inf))
    out = concatenated(parts, labels)
    if with_limits:
        lim = run([0.0, np.inf], np.inf, with_waves=False)
        A_lim = as_matrix(lim.added_mass, labels)
        out["A_zero"], out["A_inf"] = A_lim[:, :, 0], A_lim[:, :, 1]
    else:
        out["A_zero"] = out["A_inf"] = np.full((6, 6), np.nan)
    # the switch of Green functions checked: omega_deep solved both ways
    check = depth_switch_check(run, out, labels, omega_deep, depth, deep) if len(shallow) else None
    return labels, out, check


def closed_hydrostatics(mesh, *, rho, g, name):
    """Capytaine's hydrostatics of a closed mesh about the origin with the centre of mass put at
    the origin (no weight term, the WAMIT files' convention): K_hs (6x6), V, the centre of
    buoyancy and the waterplane area (oc4.py, volturnus.py)."""
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, 0.0), name=name)
    body.mass = rho * body.volume
    hs = body.compute_hydrostatics(rho=rho, g=g)
    K = clean(hs["hydrostatic_stiffness"].sel(influenced_dof=DOF_NAMES, radiating_dof=DOF_NAMES).values)
    V = float(hs["disp_volume"])
    cb = np.asarray(hs["center_of_buoyancy"], dtype=float)
    cb[np.abs(cb) < 1e-9] = 0.0
    return K, V, cb, float(hs["waterplane_area"])
