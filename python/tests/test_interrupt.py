"""Ctrl-C during a run from Python (python/src/stop.rs): Case.run, and a local hydrofmu.sweep,
stop within a fraction of a second and raise KeyboardInterrupt, where the GIL-free run used to
hold the signal until it ended (Python runs its handlers in the main thread only, between
bytecodes). A sweep's runs share one stop flag, set when the wait for them sees Ctrl-C.
Reference: the wall time from SIGINT to the exception and to the process's exit, against runs
of about 25 s each (the sphere in regular waves, 20 000 s simulated at dt 0.01: 2 million
steps)."""

import signal
import subprocess
import sys
import textwrap
import time

import pytest

# The child handles SIGINT as an interactive Python does, also when this suite runs in a
# background job (a shell starts those with SIGINT ignored, and Python then installs no handler).
CTRL_C = textwrap.dedent("""
    import signal, sys, time, hydrofmu
    signal.signal(signal.SIGINT, signal.default_int_handler)
    case = hydrofmu.Case.from_toml(sys.argv[1])
    print("running", flush=True)
    try:
        if sys.argv[2] == "run":
            case.run()
        else:
            hydrofmu.sweep(case, {"waves.period": [3.0, 4.0, 5.0]}, ["sphere.z:mean"], jobs=2)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", time.time(), flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


@pytest.fixture(scope="module")
def long_case(root, tmp_path_factory):
    """sphere_regular_1.toml for 20 000 s, every 100th row kept, its coefficient path absolute."""
    text = (root / "resources/cases/sphere_regular_1.toml").read_text()
    text = text.replace('bem = "../bem/sphere.h5"', f'bem = "{root / "resources/bem/sphere.h5"}"')
    assert "duration = 600.0" in text
    text = text.replace("duration = 600.0", "duration = 20000.0") + "\n[output]\nevery = 100\n"
    path = tmp_path_factory.mktemp("interrupt") / "long.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("what", ["run", "sweep"])
def test_ctrl_c_stops_within_a_fraction_of_a_second(long_case, what):
    """SIGINT to a Python process 1 s into Case.run (or a local sweep on both cores) of runs of
    about 25 s: KeyboardInterrupt raised within 0.5 s (the wait polls Python's signals every
    20 ms; a time step takes about 12 µs), the process gone within 2 s."""
    p = subprocess.Popen([sys.executable, "-c", CTRL_C, str(long_case), what],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "running\n", p.stderr.read()
        time.sleep(1.0)  # into the time steps
        assert p.poll() is None
        t0 = time.time()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
        exited = time.time() - t0
    finally:
        p.kill()
    assert p.returncode == 42 and out.startswith("KeyboardInterrupt "), (p.returncode, out, err)
    raised = float(out.split()[1]) - t0
    print(f"{what}: KeyboardInterrupt {1e3 * raised:.0f} ms after SIGINT, "
          f"exit {1e3 * exited:.0f} ms")
    assert raised < 0.5, raised
    assert exited < 2.0, exited
