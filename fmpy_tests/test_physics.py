"""The FMU's forces against the frequency-domain coefficients of its own coefficient file (read
with h5py, normalization undone): radiation (paper eqs. 10-11), hydrostatics (eq. 9), regular-wave
excitation (eq. 18 with one component), A∞, and the directional derivatives."""

import numpy as np
import pytest

from support import Bemio, Slave, body_names, fit_harmonic

POS, VEL, ACC = body_names("position"), body_names("velocity"), body_names("acceleration")
F, FHS, FRAD, FEXC = body_names("force"), body_names("force_hydrostatic"), body_names("force_radiation"), body_names("force_excitation")


@pytest.mark.parametrize("omega_target,dt", [(0.6, 0.015), (1.0, 0.015), (1.5, 0.01)])
def test_physics_forced_heave_radiation(fmu, bem, omega_target, dt):
    """Forced heave z = z0 + a sin ωt through the inputs: once the start-up transient has left
    the IRF window (15 s for these files), F_rad,3 = −(A33(ω) − A∞33) q̈ − B33(ω) q̇, i.e. the
    sin and cos parts equal (A − A∞) a ω² and −B a ω. Tolerance 2 % of the amplitude
    (the issue's bound: IRF truncation at T_irf and the trapezoid rule; dt = 0.01 is off the
    IRF grid and exercises the history interpolation)."""
    c = Bemio(bem)
    i = c.nearest(omega_target)
    w = c.w[i]
    a = 0.5
    s = Slave(fmu).init()
    z0 = s.get([POS[2]])[0]
    T = 2 * np.pi / w
    n = int(round((20.0 + 6 * T) / dt))
    t = np.arange(n) * dt
    f = np.empty(n)
    f_total = np.empty(n)
    for k in range(n):
        s.set({POS[2]: z0 + a * np.sin(w * t[k]), VEL[2]: a * w * np.cos(w * t[k])})
        f[k], f_total[k] = s.get([FRAD[2], F[2]])
        s.step(dt)
    s.free()
    sel = t >= t[-1] - 4 * T
    _, fc, fs = fit_harmonic(t[sel], f[sel], w)
    exp_s = (c.A[2, 2, i] - c.Ainf[2, 2]) * a * w**2
    exp_c = -c.B[2, 2, i] * a * w
    err = abs(complex(fc, fs) - complex(exp_c, exp_s)) / abs(complex(exp_c, exp_s))
    print(f"ω = {w:.3f} rad/s, dt = {dt}: fit (cos, sin) = ({fc:.1f}, {fs:.1f}) N, theory ({exp_c:.1f}, {exp_s:.1f}) N, error {100 * err:.2f} %")
    assert err < 0.02
    # total = hydrostatic + radiation (still water): hydrostatic part is −K33 Δz + ρgV
    hs = c.rho * c.g * c.vol - c.K[2, 2] * a * np.sin(w * t)
    assert np.allclose(f_total - f, hs, rtol=0, atol=1e-6 * abs(hs).max())


def test_physics_hydrostatic_static_offset(fmu, bem):
    """A static offset Δq of all six dof: F_hs = ρgV e_z − K_hs Δq (eq. 9) exactly (1e-9
    relative: only rounding), and radiation/excitation zero at rest in still water."""
    c = Bemio(bem)
    dq = np.array([0.1, -0.05, 0.3, 0.02, -0.03, 0.01])
    s = Slave(fmu).init()
    q0 = s.get(POS)
    assert np.allclose(q0, np.r_[c.cg, 0, 0, 0], atol=0)
    s.set(dict(zip(POS, q0 + dq)))
    for _ in range(3):  # the same at several communication points
        fhs, frad, fexc, ftot = s.get(FHS), s.get(FRAD), s.get(FEXC), s.get(F)
        exp = -c.K @ dq
        exp[2] += c.rho * c.g * c.vol
        assert np.allclose(fhs, exp, rtol=0, atol=1e-9 * abs(exp).max()), (fhs, exp)
        assert np.all(frad == 0) and np.all(fexc == 0)
        assert np.array_equal(ftot, fhs)
        s.step(0.05)
    s.free()


def test_physics_regular_wave_excitation_fixed_body(fmu, bem):
    """Regular wave of height H and ω on the file's grid, body held at equilibrium: the
    excitation is Re{X(ω) (H/2) e^{iωt}} (WAMIT convention), so its amplitude is |X(ω)|·H/2 and
    its phase arg X — surge, heave and pitch within 0.1 % (fit of a pure sinusoid; no
    interpolation in ω) — and wave.elevation = (H/2) cos ωt."""
    c = Bemio(bem)
    i = c.nearest(0.9)
    w = c.w[i]
    H = 2.0
    T = 2 * np.pi / w
    s = Slave(fmu).init(params={"wave.type": 1, "wave.height": H, "wave.period": T, "wave.direction": 0.0})
    dt = T / 60
    n = 3 * 60
    t = np.arange(n) * dt
    fx = np.empty((n, 6))
    eta = np.empty(n)
    for k in range(n):
        fx[k] = s.get(FEXC)
        eta[k] = s.get(["wave.elevation"])[0]
        s.step(dt)
    s.free()
    assert np.allclose(eta, H / 2 * np.cos(w * t), atol=1e-9)
    for d in (0, 2, 4):
        _, fa, fb = fit_harmonic(t, fx[:, d], w)
        amp = np.hypot(fa, fb)
        X = c.X[d, 0, i]
        print(f"dof {d + 1}: |F| = {amp:.1f} N, |X| H/2 = {abs(X) * H / 2:.1f} N")
        assert amp == pytest.approx(abs(X) * H / 2, rel=1e-3)
        assert np.angle(complex(fa, -fb)) == pytest.approx(np.angle(X), abs=1e-3)


def test_physics_added_mass_equals_file_ainf(fmu, bem):
    """added_mass[r,c] = A∞ of the file (ρ·inf_freq), all 36 entries, to rounding."""
    c = Bemio(bem)
    s = Slave(fmu).init()
    names = [f"added_mass[{r},{k}]" for r in range(1, 7) for k in range(1, 7)]
    am = s.get(names).reshape(6, 6)
    s.free()
    assert np.allclose(am, c.Ainf, rtol=1e-12, atol=1e-9)
    assert am[2, 2] == pytest.approx(c.Ainf[2, 2])


def test_physics_added_mass_in_force(fmu, bem):
    """With ``added_mass_in_force`` the total force adds −A∞ q̈ (the acceleration inputs)."""
    c = Bemio(bem)
    s = Slave(fmu).init(params={"added_mass_in_force": True})
    acc = np.array([0.1, 0.0, 2.0, 0.0, 0.05, 0.0])
    base = s.get(F)
    s.set(dict(zip(ACC, acc)))
    f = s.get(F)
    s.free()
    assert np.allclose(f - base, -c.Ainf @ acc, rtol=1e-9, atol=1e-6)


def test_physics_directional_derivative(fmu, bem):
    """∂force/∂position and ∂force/∂velocity from fmi2GetDirectionalDerivative: ∂F_hs/∂q = −K_hs
    exactly; every column equals a central difference of Set/Get outputs (1e-6 relative: the
    forces are affine in v, and in q apart from the excitation phase)."""
    c = Bemio(bem)
    s = Slave(fmu).init(params={"wave.type": 1, "wave.height": 1.0, "wave.period": 7.0})
    vz = [0.0, 0.0, 0.2, 0.0, 0.05, 0.0]
    for k in range(40):  # some radiation history
        s.set({VEL[2]: 0.2 * np.sin(0.5 * k * 0.05)})
        s.step(0.05)
    s.set(dict(zip(VEL, vz)))
    vr = s.vr
    unknowns = [vr[n] for n in F + FHS + FRAD + FEXC]
    J = np.empty((24, 12))
    for j, name in enumerate(POS + VEL):
        J[:, j] = s.fmu.getDirectionalDerivative(unknowns, [vr[name]], [1.0])
    assert np.allclose(J[6:12, :6], -c.K, rtol=0, atol=1e-9 * abs(c.K).max())
    # several knowns at once = the sum of the single columns
    seed = np.linspace(-1, 1, 12)
    combined = s.fmu.getDirectionalDerivative(unknowns, [vr[n] for n in POS + VEL], list(seed))
    assert np.allclose(combined, J @ seed, rtol=1e-9, atol=1e-6)
    # against central differences through Set/Get
    x0 = s.get(POS + VEL)
    for j, name in enumerate(POS + VEL):
        h = 1e-3
        s.set({name: x0[j] + h})
        fp = s.get(F + FHS + FRAD + FEXC)
        s.set({name: x0[j] - h})
        fm = s.get(F + FHS + FRAD + FEXC)
        s.set({name: x0[j]})
        fd = (fp - fm) / (2 * h)
        scale = max(abs(J[:, j]).max(), 1.0)
        assert np.allclose(J[:, j], fd, rtol=0, atol=1e-6 * scale + 1e-3), name
    s.free()


def test_physics_imported_elevation_record(fmu, bem, unpacked):
    """wave.type = 3 (extension: wave.elevation_file inside resources/, lines ``t : eta``) with a
    sinusoidal record η = a cos ωt.

    (a) The FMU evaluates paper eq. 12, F(t) = ∫ K_e(τ) η(t − τ) dτ, with the file's excitation
        IRF exactly: it equals a numpy trapezoid convolution of the same data (1e-9 relative).
    (b) Physics: once the IRF window lies inside the record, F ≈ Re{X(ω) a e^{iωt}} (eq. 18).
        Bound 2 % of the amplitude when the file's K_e has decayed below 1 % of its peak at the
        window ends (WAMIT file, ±62.5 s); 5 % otherwise — the project's sphere.h5 stores K_e on
        ±30 s only, where the heave kernel is still ≈ 2.5 % of its peak (deep-water dispersion
        tail), which costs ≈ 3 %.
    wave.elevation reproduces the record exactly."""
    import h5py

    c = Bemio(bem)
    i = c.nearest(0.9)
    w, a = c.w[i], 0.75
    d = unpacked(fmu)
    t_rec = np.arange(0.0, 300.0 + 1e-9, 0.05)
    eta_rec = np.array([float(f"{a * np.cos(w * t):.12g}") for t in t_rec])
    (d / "resources" / "eta.txt").write_text("time eta\n" + "".join(f"{t:.2f} : {e:.12g}\n" for t, e in zip(t_rec, eta_rec)))
    s = Slave(d).init(params={"wave.type": 3, "wave.elevation_file": "eta.txt"}, start=120.0)
    dt = 0.05
    T = 2 * np.pi / w
    n = int(round(3 * T / dt))
    t = 120.0 + np.arange(n) * dt
    fx, eta = np.empty((n, 6)), np.empty(n)
    for k in range(n):
        fx[k] = s.get(FEXC)
        eta[k] = s.get(["wave.elevation"])[0]
        s.step(dt)
    s.free()
    assert np.allclose(eta, a * np.cos(w * t), atol=1e-9)
    with h5py.File(bem, "r") as f:
        e = f["body1/hydro_coeffs/excitation/impulse_response_fun"]
        tau = np.ravel(e["t"][()])
        ke = e["f"][()][:, 0, :] * c.rho * c.g  # (6, Nt), dimensional
    wts = np.full(tau.size, tau[1] - tau[0])
    wts[[0, -1]] *= 0.5
    decayed = abs(ke[2, [0, -1]]).max() < 0.01 * abs(ke[2]).max()
    for dof in (0, 2, 4):
        conv = np.array([np.sum(wts * ke[dof] * np.interp(tk - tau, t_rec, eta_rec, left=0.0, right=0.0)) for tk in t])
        assert np.allclose(fx[:, dof], conv, rtol=0, atol=1e-9 * abs(conv).max()), f"dof {dof + 1}: eq. 12 with the file's IRF"
        want = np.real(c.X[dof, 0, i] * a * np.exp(1j * w * t))
        err = np.abs(fx[:, dof] - want).max() / np.abs(want).max()
        print(f"{bem.name} dof {dof + 1}: max error vs X(ω) {100 * err:.2f} % of the amplitude (K_e window ±{tau[-1]:g} s)")
        assert err < (0.02 if decayed else 0.05)


def test_physics_viscous_drag_parameters(fmu, bem):
    """The viscous loads set as FMU parameters (HydroFMU extension): a quadratic drag matrix
    about a point 14.4 m above the reference point (HydroDyn's AddBQuad about a waterline point)
    and a submerged vertical Morison member, in still water at a surge velocity U:
    F_visc,1 = −B11 U² − ½ρ Cd D L U², the pitch moment about the reference point
    −B51 U² + 14.4 (−B11 U²) + (z_c − z_ref)(−½ρ Cd D L U²) with z_c the member's centre;
    force includes force_viscous; ∂F_visc,1/∂U = −2 B11 U − ρ Cd D L U from
    fmi2GetDirectionalDerivative (the drag is not affine in U: a unit step would give
    −B11 (2U + 1) − ...). Tolerance 1e-9 relative (strips of 0.5 m sum the member exactly)."""
    c = Bemio(bem)
    B11, B51, B15, B55 = 9.23e5, -8.92e6, -8.92e6, 1.68e10
    D, Cd, (z1, z2) = 2.0, 0.9, (c.cg[2] - 6.0, c.cg[2] - 1.0)
    params = {
        "body[1].quadratic_drag[1,1]": B11, "body[1].quadratic_drag[5,1]": B51,
        "body[1].quadratic_drag[1,5]": B15, "body[1].quadratic_drag[5,5]": B55,
        "body[1].quadratic_drag_point[3]": c.cg[2] + 14.4,
        "viscous.members": f"1 {c.cg[0]} {c.cg[1]} {z1} {c.cg[0]} {c.cg[1]} {z2} {D} {Cd} 0 0 0.5",
        "body[1].quadratic_drag_relative": False,  # still water: the same either way
    }
    if z2 >= 0:
        pytest.skip("the member would reach the surface for this body's reference point")
    s = Slave(fmu).init(params=params)
    U = 0.7
    s.set({VEL[0]: U})
    fv = s.get(body_names("force_viscous"))
    parts = s.get(F + FHS + FRAD + FEXC).reshape(4, 6)
    member = -0.5 * c.rho * Cd * D * (z2 - z1) * U * U
    fx = -B11 * U * U + member
    my = -B51 * U * U + 14.4 * (-B11 * U * U) + (0.5 * (z1 + z2) - c.cg[2]) * member
    assert fv[0] == pytest.approx(fx, rel=1e-9)
    assert fv[4] == pytest.approx(my, rel=1e-9)
    assert abs(fv[1]) + abs(fv[2]) + abs(fv[3]) + abs(fv[5]) < 1e-9 * abs(fx)
    assert parts[0] == pytest.approx(parts[1] + parts[2] + parts[3] + fv, rel=1e-12, abs=1e-6)
    d = s.fmu.getDirectionalDerivative([s.vr[body_names("force_viscous")[0]]], [s.vr[VEL[0]]], [1.0])[0]
    assert d == pytest.approx(-2 * B11 * U - c.rho * Cd * D * (z2 - z1) * U, rel=1e-9)
    assert s.get(["body[1].quadratic_drag[5,1]"])[0] == B51
    assert s.fmu.getBoolean([s.vr["body[1].quadratic_drag_relative"]]) == [False]
    s.free()
