"""Closed-loop sphere heave decay with a plain numpy integrator around the FMU — the IEA OES
Task 10 decay of HydroChrono's regression set
(``$HYDRO_REFERENCE_DIR/timeseries/sphere/hc_ref_sphere_decay.txt``: mass 261.8e3 kg, z from −1 m,
equilibrium −2 m, dt 0.015 s, 40 s; HydroChrono's own criterion: RMS-relative error ≤ 2 %).

Equation of motion (heave only, the other dofs held at equilibrium; paper eq. 7):

    (m + A∞33) z̈ = F3(t, z, ż) − m g,

F3 = the FMU's ``body[1].force[3]`` (hydrostatics incl. buoyancy + radiation memory), A∞33 = the
FMU's ``added_mass[3,3]`` output (kept on the solver side). Trapezoidal rule, made implicit by a
fixed-point iteration at each new communication point (Set/Get repeatedly at t_{n+1} without side
effects, then DoStep commits):

    v_{n+1} = v_n + dt/2 (a_n + a_{n+1}),   z_{n+1} = z_n + dt/2 (v_n + v_{n+1}).
"""

import numpy as np
import pytest

from support import Slave, read_table, reference_dir, rms_relative

MASS = 261.8e3
DT = 0.015
T_END = 40.0


def run_decay(fmu, g):
    s = Slave(fmu).init()
    zeq_file = s.get(["body[1].position[3]"])[0]
    ainf = s.get(["added_mass[3,3]"])[0]
    m = MASS + ainf
    n = int(round(T_END / DT))
    z = np.empty(n + 1)
    z[0], v = zeq_file + 1.0, 0.0  # +1 m above the equilibrium (z = −1 for the sphere)

    def accel(zz, vv):
        s.set({"body[1].position[3]": zz, "body[1].velocity[3]": vv})
        return (s.get(["body[1].force[3]"])[0] - MASS * g) / m

    a = accel(z[0], v)
    for k in range(n):
        s.step(DT)  # commits ż_k at t_k
        zn, vn, an = z[k] + DT * v, v + DT * a, a  # explicit predictor
        for _ in range(4):
            an = accel(zn, vn)
            vn = v + 0.5 * DT * (a + an)
            zn = z[k] + 0.5 * DT * (v + vn)
        an = accel(zn, vn)  # inputs at t_{k+1} = the converged state
        z[k + 1], v, a = zn, vn, an
    s.free()
    return np.arange(n + 1) * DT, z, zeq_file


def test_decay_sphere_heave_matches_hydrochrono(fmu, bem):
    ref = reference_dir()
    if ref is None:
        pytest.skip("reference data not found (set HYDRO_REFERENCE_DIR); decay comparison skipped")
    tab = read_table(ref / "timeseries/sphere/hc_ref_sphere_decay.txt")
    from support import Bemio

    c = Bemio(bem)
    t, z, zeq = run_decay(fmu, c.g)
    assert zeq == pytest.approx(-2.0)
    zi = np.interp(tab[:, 0], t, z)
    err = rms_relative(zi, tab[:, 1])
    # the stricter view: the error of the oscillation about equilibrium
    err_dev = rms_relative(zi - zeq, tab[:, 1] - zeq)
    print(f"{bem.name}: RMS-relative error {100 * err:.3f} % (of z), {100 * err_dev:.2f} % (of z − z_eq)")
    # HydroChrono's criterion (RMS-relative ≤ 2 %) applied to the oscillation about equilibrium, not
    # to z (whose −2 m offset would hide errors): 2 % with the WAMIT file HydroChrono itself used;
    # 3 % with the project's Capytaine file, whose A33 is 0.6 % and B33 0.3 % above WAMIT's near the
    # 1.4 rad/s natural frequency (resources/bem/README.md) — a period shift measured at 2.5 %.
    limit = 0.02 if bem.name == "sphere_wamit.h5" else 0.03
    assert err_dev <= limit
    assert err <= 0.02
    # the physics the numbers rest on: it decays, and the first trough is below equilibrium
    assert abs(z[-1] - zeq) < 0.05 and z.min() < zeq - 0.3
