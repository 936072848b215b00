"""FMU state save/restore and instance independence (docs/contracts.md: canGetAndSetFMUstate,
canSerializeFMUstate, no global state — several instances per process)."""

import threading

import numpy as np

from support import Slave, body_names

POS, VEL = body_names("position"), body_names("velocity")
OUT = body_names("force") + body_names("force_radiation") + body_names("force_excitation") + ["wave.elevation"]
WAVES = {"wave.type": 2, "wave.Hs": 2.0, "wave.Tp": 9.0, "wave.n_frequencies": 200, "wave.ramp": 5.0}
DT = 0.02


def motion(k, amp=0.3, w=0.9):
    t = k * DT
    return amp * np.sin(w * t), amp * w * np.cos(w * t)


def drive(s, k0, k1, z0, amp=0.3, w=0.9):
    """Forced heave and surge from step k0 to k1; returns the outputs at every point."""
    out = []
    for k in range(k0, k1):
        dz, vz = motion(k, amp, w)
        s.set({POS[2]: z0 + dz, VEL[2]: vz, POS[0]: 0.2 * dz, VEL[0]: 0.2 * vz})
        out.append(s.get(OUT))
        s.step(DT)
    return np.array(out)


def test_state_serialize_continue_deserialize_bit_identical(any_fmu):
    """Serialize at t1, continue 150 steps (outputs A); deserialize + SetFMUstate, continue the
    same 150 steps (outputs B): A == B bit for bit. The same bytes restored into a fresh,
    only-instantiated instance give A too (the state carries lifecycle, time, stop time,
    parameters and the radiation history — fmpy's simulate_fmu(fmu_state=…) relies on that)."""
    s = Slave(any_fmu).init(params=WAVES, stop=100.0)
    z0 = s.get([POS[2]])[0]
    drive(s, 0, 200, z0)
    state = s.fmu.getFMUState()
    blob = s.fmu.serializeFMUState(state)
    s.fmu.freeFMUState(state)
    t1 = s.time
    a = drive(s, 200, 350, z0)
    st2 = s.fmu.deserializeFMUState(blob)
    s.fmu.setFMUState(st2)
    s.fmu.freeFMUState(st2)
    s.time = t1
    b = drive(s, 200, 350, z0)
    assert np.array_equal(a, b)
    # in-memory Get/Set (no serialization) as well
    st3 = s.fmu.getFMUState()
    t3 = s.time
    c1 = drive(s, 350, 400, z0)
    s.fmu.setFMUState(st3)
    s.time = t3
    c2 = drive(s, 350, 400, z0)
    assert np.array_equal(c1, c2)
    s.fmu.freeFMUState(st3)
    s.free()

    fresh = Slave(any_fmu, name="fresh")  # instantiated only: no SetupExperiment, no init
    st = fresh.fmu.deserializeFMUState(blob)
    fresh.fmu.setFMUState(st)
    fresh.fmu.freeFMUState(st)
    fresh.time = t1
    assert np.array_equal(drive(fresh, 200, 350, z0), a)
    fresh.free()


def test_state_two_instances_do_not_interfere(any_fmu):
    """Two instances in one process, interleaved call by call with different motions and sea
    states, reproduce their solo runs bit for bit."""

    def solo(amp, w, params):
        s = Slave(any_fmu).init(params=params)
        z0 = s.get([POS[2]])[0]
        r = drive(s, 0, 300, z0, amp, w)
        s.free()
        return r

    pa, pb = dict(WAVES), {"wave.type": 1, "wave.height": 1.5, "wave.period": 6.0}
    ra, rb = solo(0.3, 0.9, pa), solo(0.7, 1.7, pb)
    a, b = Slave(any_fmu, "a").init(params=pa), Slave(any_fmu, "b").init(params=pb)
    z0 = a.get([POS[2]])[0]
    ia, ib = [], []
    for k in range(300):
        ia.append(drive(a, k, k + 1, z0, 0.3, 0.9)[0])
        ib.append(drive(b, k, k + 1, z0, 0.7, 1.7)[0])
    a.free()
    b.free()
    assert np.array_equal(np.array(ia), ra)
    assert np.array_equal(np.array(ib), rb)


def test_state_two_threads_do_not_interfere(any_fmu):
    """Two instances driven from two threads at once (ctypes releases the GIL during each FMI
    call) give the same outputs as sequential runs."""
    cases = [(0.3, 0.9, dict(WAVES)), (0.7, 1.7, {"wave.type": 1, "wave.height": 1.5, "wave.period": 6.0})]

    def run(amp, w, params, name):
        s = Slave(any_fmu, name).init(params=params)
        z0 = s.get([POS[2]])[0]
        r = drive(s, 0, 400, z0, amp, w)
        s.free()
        return r

    seq = [run(*c, f"seq{i}") for i, c in enumerate(cases)]
    res = [None, None]

    def worker(i):
        res[i] = run(*cases[i], f"thr{i}")

    th = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in th:
        t.start()
    for t in th:
        t.join()
    for i in range(2):
        assert np.array_equal(res[i], seq[i])
