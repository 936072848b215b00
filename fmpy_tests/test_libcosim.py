"""A second, independent importer: OSP's libcosim through libcosimpy (PyPI). Same FMU, same
inputs, same parameters as through fmpy → the same forces (bit for bit: both call the same pure
function of (history, time, inputs); the only freedom is the importer's call order).

Inputs: a heave offset and a constant heave velocity from t = 0 (set as initial values), changed
through libcosim's override manipulator at step 50 (fmpy: SetReal at the same communication
point), in a regular wave. Outputs are compared right after each step, where both importers
sample them."""

import numpy as np
import pytest

from support import Slave

libcosim = pytest.importorskip("libcosimpy.CosimExecution")
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

DT = 0.015
N = 120
OUT = ["body[1].force[1]", "body[1].force[3]", "body[1].force_hydrostatic[3]", "body[1].force_radiation[3]", "body[1].force_excitation[1]", "body[1].force_excitation[3]", "wave.elevation", "added_mass[3,3]"]
PARAMS = {"wave.type": 1, "wave.height": 1.2, "wave.period": 7.5}


def test_libcosim_same_forces_as_fmpy(any_fmu):
    ref = Slave(any_fmu)
    z0 = float(ref.vars["body[1].position[3]"].start)
    inputs = {"body[1].position[3]": z0 + 0.25, "body[1].velocity[3]": 0.1}
    change = {"body[1].velocity[3]": -0.2}

    # fmpy
    ref.init(params=PARAMS, inputs=inputs)
    want = []
    for k in range(N):
        if k == 50:
            ref.set(change)
        ref.step(DT)
        want.append(ref.get(OUT))
    ref.free()
    want = np.array(want)

    # libcosim
    ex = CosimExecution.from_step_size(step_size=int(round(DT * 1e9)))
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(any_fmu), instance_name="hydro"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    man = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=man)
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    for n, x in PARAMS.items():
        if n == "wave.type":
            assert ex.integer_initial_value(idx, vr[n], int(x))
        else:
            assert ex.real_initial_value(idx, vr[n], float(x))
    for n, x in inputs.items():
        assert ex.real_initial_value(idx, vr[n], x)
    got, times = [], []
    for k in range(N):
        if k == 50:
            for n, x in change.items():
                assert man.slave_real_values(idx, [vr[n]], [x])
        assert ex.step(), f"libcosim step {k} failed"
        times.append(ex.status().current_time * 1e-9)
        got.append(obs.last_real_values(idx, [vr[n] for n in OUT]))
    got = np.array(got)
    assert np.allclose(times, DT * np.arange(1, N + 1), atol=1e-9)
    assert np.abs(got[:, 3]).max() > 100.0, "radiation force present"
    assert np.abs(got[:, 5]).max() > 1e3, "excitation present"
    diff = np.abs(got - want).max(axis=0)
    print("max |libcosim − fmpy| per output:", dict(zip(OUT, diff)))
    assert np.allclose(got, want, rtol=1e-12, atol=1e-9)
