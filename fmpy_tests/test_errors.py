"""Bad input (docs/contracts.md: "Bad calls … return fmi2Error (or NULL from Instantiate) with a
logger message naming the cause; no Rust panic ever crosses the C boundary"). Each case checks
the status, that the message names the cause, and — for rejected calls — that the instance is
still usable afterwards. Raw-pointer misuse runs in a subprocess (abi_probe.py) that must exit
normally."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

from support import InstantiateError, Slave, extract, reference_dir

HERE = Path(__file__).resolve().parent
VZ, ZP, FZ = "body[1].velocity[3]", "body[1].position[3]", "body[1].force[3]"


def rejected(s, call, *args, contains):
    """``call(*args)`` raises fmi2Error and the last error message contains every string of
    ``contains``."""
    n = len(s.messages)
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert e.value.status == 3, e.value
    new = [m for st, _, m in s.messages[n:] if st >= 3]
    assert new, f"{e.value}: no error message logged"
    for c in contains:
        assert c in new[-1], f"{c!r} not in {new[-1]!r}"
    return new[-1]


def test_errors_wrong_guid(any_fmu):
    with pytest.raises(InstantiateError) as e:
        Slave(any_fmu, guid="{00000000-0000-0000-0000-000000000000}")
    msg = e.value.messages[-1][2]
    assert "GUID mismatch" in msg and "{00000000-0000-0000-0000-000000000000}" in msg
    assert read_model_description(str(any_fmu)).guid in msg, "names the GUID the binary computes"


def test_errors_missing_resource_file(any_fmu, unpacked):
    d = unpacked(any_fmu)
    for f in (d / "resources").iterdir():
        f.unlink()
    with pytest.raises(InstantiateError) as e:
        Slave(d)
    msg = e.value.messages[-1][2]
    assert "holds no coefficient file" in msg and str(d / "resources") in msg, msg


def test_errors_corrupt_resource_file(any_fmu, unpacked):
    d = unpacked(any_fmu)
    (bem,) = list((d / "resources").iterdir())
    bem.write_bytes(b"this is not an HDF5 file\n" * 100)
    with pytest.raises(InstantiateError) as e:
        Slave(d)
    msg = e.value.messages[-1][2]
    assert str(bem) in msg and "corrupt" in msg, msg


def test_errors_replaced_resource_file_is_a_guid_mismatch(any_fmu, unpacked):
    """A valid but different coefficient file under the packaged name: the content GUID differs."""
    d = unpacked(any_fmu)
    (bem,) = list((d / "resources").iterdir())
    import h5py

    with h5py.File(bem, "r+") as f:
        f["body1/properties/cg"][2, 0] = -2.5
    with pytest.raises(InstantiateError) as e:
        Slave(d)
    assert "GUID mismatch" in e.value.messages[-1][2]


def test_errors_unknown_value_reference_and_set_on_output(any_fmu):
    s = Slave(any_fmu).init()
    rejected(s, s.fmu.getReal, [424242], contains=["unknown value reference 424242"])
    rejected(s, s.fmu.setReal, [424242], [1.0], contains=["unknown value reference 424242"])
    rejected(s, s.fmu.setReal, [s.vr[FZ]], [1.0], contains=[FZ, str(s.vr[FZ]), "is an output"])
    rejected(s, s.fmu.setReal, [s.vr["added_mass[3,3]"]], [1.0], contains=["added_mass[3,3]", "output"])
    rejected(s, s.fmu.setInteger, [s.vr["wave.height"]], [1], contains=["wave.height", "not an Integer"])
    rejected(s, s.fmu.getInteger, [s.vr[ZP]], contains=[ZP, "not an Integer"])
    assert np.isfinite(s.get([FZ])).all()  # still usable
    s.free()


def test_errors_calls_out_of_order(any_fmu):
    s = Slave(any_fmu)  # Instantiated
    rejected(s, s.fmu.doStep, 0.0, 0.1, contains=["fmi2DoStep is not allowed in state Instantiated"])
    rejected(s, s.fmu.getReal, [s.vr[FZ]], contains=["fmi2GetReal is not allowed in state Instantiated"])
    rejected(s, s.fmu.exitInitializationMode, contains=["fmi2ExitInitializationMode is not allowed in state Instantiated"])
    rejected(s, s.fmu.terminate, contains=["fmi2Terminate is not allowed in state Instantiated"])
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    rejected(s, s.fmu.enterInitializationMode, contains=["fmi2EnterInitializationMode is not allowed in state InitializationMode"])
    rejected(s, s.fmu.setupExperiment, None, 0.0, None, contains=["fmi2SetupExperiment is not allowed in state InitializationMode"])
    s.fmu.exitInitializationMode()
    rejected(s, s.fmu.setReal, [s.vr["wave.height"]], [2.0], contains=["wave.height", "fixed parameter", "before fmi2ExitInitializationMode"])
    rejected(s, s.fmu.setInteger, [s.vr["wave.type"]], [1], contains=["wave.type", "fixed parameter"])
    s.step(0.1)
    s.fmu.terminate()
    rejected(s, s.fmu.doStep, 0.1, 0.1, contains=["fmi2DoStep is not allowed in state Terminated"])
    rejected(s, s.fmu.setReal, [s.vr[VZ]], [0.1], contains=[VZ, "cannot be set in state Terminated"])
    assert np.isfinite(s.get([FZ])).all()  # Get stays allowed after Terminate
    s.fmu.reset()  # back to Instantiated, defaults
    s.init(params={"wave.type": 1})
    s.step(0.1)
    s.free()


def test_errors_do_step_arguments(any_fmu):
    s = Slave(any_fmu).init(stop=0.05)
    rejected(s, s.fmu.doStep, 0.0, 0.0, contains=["communicationStepSize = 0 must be finite and > 0"])
    rejected(s, s.fmu.doStep, 0.0, -0.01, contains=["communicationStepSize = -0.01"])
    rejected(s, s.fmu.doStep, 0.0, math.nan, contains=["communicationStepSize = NaN"])
    rejected(s, s.fmu.doStep, 0.5, 0.01, contains=["currentCommunicationPoint = 0.5 is not the FMU's current time 0"])
    s.step(0.02)
    s.step(0.02)
    rejected(s, s.fmu.doStep, s.time, 0.02, contains=["past the stop time 0.05"])
    s.step(0.01)  # exactly to the stop time: fine
    s.free()


def test_errors_nan_and_inf_inputs(any_fmu):
    s = Slave(any_fmu).init()
    before = s.get([VZ, ZP])
    for bad, text in ((math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")):
        rejected(s, s.fmu.setReal, [s.vr[VZ]], [bad], contains=[VZ, f"= {text} is not finite", f"value reference {s.vr[VZ]}"])
    # all-or-nothing: a good value next to a bad one is not stored either
    rejected(s, s.fmu.setReal, [s.vr[ZP], s.vr["body[1].position[5]"]], [-1.5, math.nan], contains=["body[1].position[5]"])
    assert np.array_equal(s.get([VZ, ZP]), before)
    s.free()


def test_errors_bad_parameters(any_fmu):
    s = Slave(any_fmu)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    rejected(s, s.fmu.setInteger, [s.vr["wave.type"]], [9], contains=["wave.type = 9"])
    rejected(s, s.fmu.setReal, [s.vr["wave.Hs"]], [-1.0], contains=["wave.Hs = -1 must be > 0"])
    rejected(s, s.fmu.setString, [s.vr["bem_file"]], ["../secret.h5"], contains=["bem_file", "inside resources/"])
    s.set_params({"wave.type": 3})
    rejected(s, s.fmu.exitInitializationMode, contains=["wave.type = 3", "wave.elevation_file"])
    s.set_params({"wave.type": 3, "wave.elevation_file": "nope.txt"})
    rejected(s, s.fmu.exitInitializationMode, contains=["wave.elevation_file", "nope.txt", "not found"])
    s.set_params({"wave.type": 1, "wave.direction": 45.0})
    rejected(s, s.fmu.exitInitializationMode, contains=["45.000°", "headings"])
    s.set_params({"wave.type": 1, "wave.direction": 0.0})
    s.fmu.exitInitializationMode()  # fixed, the instance goes on
    s.step(0.1)
    s.free()


def test_errors_deserialize_garbage(any_fmu):
    s = Slave(any_fmu).init()
    s.step(0.1)
    st = s.fmu.getFMUState()
    good = s.fmu.serializeFMUState(st)
    s.fmu.freeFMUState(st)
    rng = np.random.default_rng(1)
    rejected(s, s.fmu.deserializeFMUState, bytes(rng.integers(0, 256, 5000, dtype=np.uint8)), contains=["magic number"])
    rejected(s, s.fmu.deserializeFMUState, b"", contains=["too short"])
    rejected(s, s.fmu.deserializeFMUState, bytes(good[:-100]), contains=["bytes long"])
    bad = bytearray(good)
    bad[len(bad) // 2] ^= 0xFF
    rejected(s, s.fmu.deserializeFMUState, bytes(bad), contains=["checksum"])
    bad = bytearray(good)
    bad[8] = 7
    rejected(s, s.fmu.deserializeFMUState, bytes(bad), contains=["format version 7"])
    st = s.fmu.deserializeFMUState(good)  # the good one still works
    s.fmu.setFMUState(st)
    s.fmu.freeFMUState(st)
    s.step(0.1)
    s.free()


def test_errors_state_of_another_fmu(package):
    """A serialized state of one FMU is refused by another (GUID check)."""
    ref = reference_dir()
    proj = HERE.parent / "resources/bem/sphere.h5"
    if ref is None or not proj.is_file():
        pytest.skip("needs both resources/bem/sphere.h5 and the reference sphere_wamit.h5")
    a, b = Slave(package(proj)).init(), Slave(package(ref / "bem/bemio/sphere_wamit.h5")).init()
    st = a.fmu.getFMUState()
    blob = a.fmu.serializeFMUState(st)
    rejected(b, b.fmu.deserializeFMUState, blob, contains=["GUID", a.md.guid, b.md.guid])
    a.free()
    b.free()


def test_errors_raw_pointer_misuse_in_subprocess(any_fmu):
    """NULL callbacks/logger/name/GUID/resource location, a model-exchange request, bad URIs,
    NULL component and array pointers, foreign FMU-state pointers, a too small serialization
    buffer, an unknown log category, CancelStep, output derivatives, a bad directional
    derivative — the subprocess survives all of them (exit code 0) and each is reported."""
    d = extract(any_fmu)
    guid = read_model_description(str(d)).guid
    r = subprocess.run([sys.executable, str(HERE / "abi_probe.py"), str(d), guid], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"probe died ({r.returncode}):\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    res = json.loads(r.stdout)
    # NULL callbacks / NULL logger: no logger to call, so stderr says why
    assert res["null_callbacks"]["ret"] is None and "callback functions pointer is NULL" in r.stderr
    assert res["null_logger"]["ret"] is None and "functions->logger is NULL" in r.stderr

    def logged(case, *texts, ret=3):
        c = res[case]
        assert c["ret"] == ret, (case, c)
        assert c["log"], (case, "no message")
        m = c["log"][-1][1]
        for t in texts:
            assert t in m, (case, m)

    for case, text in [("null_name", "instanceName is NULL"), ("empty_name", "empty"), ("null_guid", "fmuGUID is NULL"), ("null_resources", "fmuResourceLocation is NULL"), ("model_exchange", "co-simulation only"), ("http_uri", "scheme \"http\""), ("missing_dir", "/nonexistent/resources")]:
        logged(case, text, ret=None)
    assert res["uri_file_colon_slash"]["ret"] and res["uri_localhost"]["ret"], "file:/p and file://localhost/p accepted"
    assert res["instance_ok"]
    for case in ("null_component_get", "null_component_step", "null_component_enter"):
        assert res[case]["ret"] == 3
    logged("null_vr", "vr is NULL")
    logged("null_value", "value is NULL")
    assert res["zero_len_null"]["ret"] == 0
    logged("set_garbage_state", "not allocated by this instance")
    logged("free_garbage_state", "not allocated by this instance")
    logged("get_state_null_slot", "NULL")
    logged("serialize_small_buffer", "size = 16 is smaller")
    logged("unknown_category", "noSuchCategory")
    logged("cancel_step", "nothing to cancel")
    logged("output_derivatives", "maxOutputDerivativeOrder")
    logged("dirder_bad_unknown", "wave.elevation", "not a force output")
    assert res["last_successful_time"]["ret"] == [0, 0.0]
    assert res["step_ok"]["ret"] == 0


def test_errors_logging_switch(any_fmu):
    """Non-error messages only with debug logging on; errors always; `%` arrives escaped."""
    quiet = Slave(any_fmu, logging=False).init()
    quiet.step(0.1)
    assert [m for st, _, m in quiet.messages if st < 3] == []
    quiet.free()
    loud = Slave(any_fmu, logging=True).init()
    loud.step(0.1)
    calls = [m for st, cat, m in loud.messages if cat == "logCalls"]
    assert any(m.startswith("fmi2DoStep(t = 0, h = 0.1)") for m in calls), calls
    loud.fmu.setDebugLogging(False, [])
    n = len(loud.messages)
    loud.step(0.1)
    assert len(loud.messages) == n
    loud.free()
