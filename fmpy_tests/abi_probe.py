"""Raw-pointer misuse of the FMU's C ABI, run in a subprocess by test_errors.py (a crash here must
not take pytest down). Usage: ``python abi_probe.py UNZIPPED_DIR GUID``. Prints one JSON object:
each case's return value and the messages the FMU logged for it."""

import ctypes
import json
import sys
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p  # noqa: F401
from pathlib import Path

from fmpy.fmi2 import defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

d, guid = Path(sys.argv[1]).resolve(), sys.argv[2].encode()
lib = ctypes.CDLL(str(d / "binaries" / "linux64" / "hydrofmu.so"))
res = {}
log = []


def logger(env, name, status, cat, msg):
    log.append([status, (msg or b"").decode().replace("%%", "%")])


cb = fmi2CallbackFunctions()
cb.logger = fmi2CallbackLoggerTYPE(logger)
cb.allocateMemory = defaultCallbacks.allocateMemory
cb.freeMemory = defaultCallbacks.freeMemory
no_logger = fmi2CallbackFunctions()

inst = lib.fmi2Instantiate
inst.restype = c_void_p
inst.argtypes = [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int]
uri = (d / "resources").as_uri().encode()


def case(name, f):
    log.clear()
    try:
        r = f()
    except Exception as e:  # a Python-side problem, not a crash
        r = f"exception: {e}"
    res[name] = {"ret": r, "log": list(log)}


def mk(u=uri, g=guid, kind=1, name=b"probe", cbp=None):
    return inst(name, kind, g, u, ctypes.cast(byref(cb), c_void_p) if cbp is None else cbp, 0, 0)


case("null_callbacks", lambda: inst(b"x", 1, guid, uri, None, 0, 0))
case("null_logger", lambda: inst(b"x", 1, guid, uri, ctypes.cast(byref(no_logger), c_void_p), 0, 0))
case("null_name", lambda: mk(name=None))
case("empty_name", lambda: mk(name=b""))
case("null_guid", lambda: mk(g=None))
case("null_resources", lambda: mk(u=None))
case("model_exchange", lambda: mk(kind=0))
case("http_uri", lambda: mk(u=b"http://example.invalid/resources"))
case("missing_dir", lambda: mk(u=b"file:///nonexistent/resources"))
case("uri_file_colon_slash", lambda: mk(u=b"file:" + str(d / "resources").encode()))
case("uri_localhost", lambda: mk(u=b"file://localhost" + str(d / "resources").encode()))
lib.fmi2FreeInstance.argtypes = [c_void_p]
for k in ("uri_file_colon_slash", "uri_localhost"):
    if res[k]["ret"]:
        lib.fmi2FreeInstance(res[k]["ret"])

c = mk()
res["instance_ok"] = bool(c)
vr = (c_uint * 1)(3)
val = (c_double * 1)()
lib.fmi2GetReal.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]
lib.fmi2SetReal.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]
for f in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2CancelStep"):
    getattr(lib, f).argtypes = [c_void_p]
lib.fmi2DoStep.argtypes = [c_void_p, c_double, c_double, c_int]
case("null_component_get", lambda: lib.fmi2GetReal(None, vr, 1, val))
case("null_component_step", lambda: lib.fmi2DoStep(None, 0.0, 0.1, 1))
case("null_component_enter", lambda: lib.fmi2EnterInitializationMode(None))
case("null_component_free", lambda: lib.fmi2FreeInstance(None) or 0)
case("enter", lambda: lib.fmi2EnterInitializationMode(c))
case("null_vr", lambda: lib.fmi2GetReal(c, None, 1, val))
case("null_value", lambda: lib.fmi2SetReal(c, vr, 1, None))
case("zero_len_null", lambda: lib.fmi2GetReal(c, None, 0, None))
case("exit", lambda: lib.fmi2ExitInitializationMode(c))
lib.fmi2SetFMUstate.argtypes = [c_void_p, c_void_p]
lib.fmi2FreeFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
lib.fmi2GetFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
lib.fmi2SerializedFMUstateSize.argtypes = [c_void_p, c_void_p, POINTER(c_size_t)]
lib.fmi2SerializeFMUstate.argtypes = [c_void_p, c_void_p, c_char_p, c_size_t]
garbage = c_void_p(0x1234)
case("set_garbage_state", lambda: lib.fmi2SetFMUstate(c, garbage))
case("free_garbage_state", lambda: lib.fmi2FreeFMUstate(c, byref(c_void_p(0x1234))))
case("get_state_null_slot", lambda: lib.fmi2GetFMUstate(c, None))
st = c_void_p()
case("get_state", lambda: lib.fmi2GetFMUstate(c, byref(st)))
size = c_size_t()
case("state_size", lambda: lib.fmi2SerializedFMUstateSize(c, st, byref(size)))
buf = ctypes.create_string_buffer(16)
case("serialize_small_buffer", lambda: lib.fmi2SerializeFMUstate(c, st, buf, 16))
lib.fmi2SetDebugLogging.argtypes = [c_void_p, c_int, c_size_t, POINTER(c_char_p)]
cats = (c_char_p * 1)(b"noSuchCategory")
case("unknown_category", lambda: lib.fmi2SetDebugLogging(c, 1, 1, cats))
case("cancel_step", lambda: lib.fmi2CancelStep(c))
lib.fmi2GetRealOutputDerivatives.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int), POINTER(c_double)]
case("output_derivatives", lambda: lib.fmi2GetRealOutputDerivatives(c, vr, 1, (c_int * 1)(1), val))
lib.fmi2GetDirectionalDerivative.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_uint), c_size_t, POINTER(c_double), POINTER(c_double)]
case("dirder_bad_unknown", lambda: lib.fmi2GetDirectionalDerivative(c, (c_uint * 1)(100), 1, (c_uint * 1)(1002), 1, (c_double * 1)(1.0), val))
lib.fmi2GetRealStatus.argtypes = [c_void_p, c_int, POINTER(c_double)]
case("last_successful_time", lambda: [lib.fmi2GetRealStatus(c, 2, val), val[0]])
case("step_ok", lambda: lib.fmi2DoStep(c, 0.0, 0.1, 1))
lib.fmi2FreeFMUstate(c, byref(st))
lib.fmi2FreeInstance(c)
print(json.dumps(res))
