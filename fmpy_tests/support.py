"""Helpers of the fmpy suite: where the data is, a BEMIO reader (h5py), a thin driver over
fmpy's ``FMU2Slave`` that records the FMU's log messages, and fitting/error norms."""

import os
import shutil
import tempfile
from pathlib import Path

import h5py
import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

ROOT = Path(__file__).resolve().parent.parent


def reference_dir():
    """``$HYDRO_REFERENCE_DIR`` (relative paths from the repository root), default
    ``../shared/reference``; ``None`` when absent."""
    d = Path(os.environ.get("HYDRO_REFERENCE_DIR", "../shared/reference"))
    if not d.is_absolute():
        d = ROOT / d
    return d if d.is_dir() else None


# ---- BEMIO coefficients (undoing the normalization) -----------------------------------------

class Bemio:
    """Dimensional coefficients of body 1 of a BEMIO .h5 file (WEC-Sim writer layout):
    A(ω) = ρ·Â, A∞ = ρ·Â∞, B(ω) = ρω·B̂, K_hs = ρg·K̂, X(ω) = ρg·X̂ (WAMIT e^{+iωt}), when
    ``simulation_parameters/scaled`` = 0 (normalized); as stored when it is 1."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            sp = f["simulation_parameters"]
            self.rho = float(np.ravel(sp["rho"][()])[0])
            self.g = float(np.ravel(sp["g"][()])[0])
            self.w = np.ravel(sp["w"][()]).astype(float)
            scaled = float(np.ravel(sp["scaled"][()])[0]) if "scaled" in sp else 0.0
            b = f["body1"]
            hc = b["hydro_coeffs"]
            self.cg = np.ravel(b["properties/cg"][()]).astype(float)
            self.vol = float(np.ravel(b["properties/disp_vol"][()])[0])
            A = hc["added_mass/all"][()]          # (6, 6N, Nw)
            Ainf = hc["added_mass/inf_freq"][()]  # (6, 6N)
            B = hc["radiation_damping/all"][()]
            K = hc["linear_restoring_stiffness"][()]
            X = hc["excitation/re"][()] + 1j * hc["excitation/im"][()]  # (6, Nh, Nw)
        if scaled == 0:
            A = A * self.rho
            Ainf = Ainf * self.rho
            B = B * self.rho * self.w[None, None, :]
            K = K * self.rho * self.g
            X = X * self.rho * self.g
        self.A, self.Ainf, self.B, self.K, self.X = A, Ainf, B, K, X

    def nearest(self, omega):
        """Index of the file frequency nearest to ``omega``."""
        return int(np.argmin(np.abs(self.w - omega)))


# ---- driving an FMU through fmpy ------------------------------------------------------------

_extract_cache = {}


class InstantiateError(Exception):
    """fmi2Instantiate returned NULL; ``messages`` holds what the FMU logged."""

    def __init__(self, messages):
        super().__init__("fmi2Instantiate returned NULL: " + " | ".join(m for _, _, m in messages))
        self.messages = messages


def extract(fmu_path):
    """Extracted folder of an .fmu (cached per file, shared by the instances of a test session)."""
    fmu_path = Path(fmu_path)
    if fmu_path not in _extract_cache:
        d = Path(tempfile.mkdtemp(prefix="hydrofmu_"))
        shutil.unpack_archive(str(fmu_path), str(d), "zip")
        _extract_cache[fmu_path] = d
    return _extract_cache[fmu_path]


class Slave:
    """One FMU instance via fmpy's low-level ``FMU2Slave``, addressed by variable name.

    ``messages`` collects ``(status, category, message)`` of every logger call (``%%`` unescaped
    to ``%``, as a printf-style logger would print it)."""

    def __init__(self, fmu_or_dir, name="hydro", logging=False, guid=None):
        p = Path(fmu_or_dir)
        self.dir = p if p.is_dir() else extract(p)
        self.md = read_model_description(str(self.dir))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self.messages = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        cb = fmi2CallbackFunctions()
        cb.logger = self._logger
        cb.allocateMemory = defaultCallbacks.allocateMemory
        cb.freeMemory = defaultCallbacks.freeMemory
        self._callbacks = cb
        self.fmu = FMU2Slave(guid=guid or self.md.guid, unzipDirectory=str(self.dir), modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.time = 0.0
        try:
            self.fmu.instantiate(callbacks=cb, loggingOn=logging)
        except Exception:
            self.fmu.freeLibrary()
            raise InstantiateError(self.messages) from None

    def _log(self, env, instance, status, category, message):
        self.messages.append((status, (category or b"").decode(), (message or b"").decode().replace("%%", "%")))

    def errors(self):
        return [m for s, _, m in self.messages if s >= 3]

    def init(self, params=None, inputs=None, start=0.0, stop=None):
        """SetupExperiment, EnterInitializationMode, Set (parameters/inputs by name), Exit."""
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.set_params(params or {})
        if inputs:
            self.set(inputs)
        self.fmu.exitInitializationMode()
        self.time = start
        return self

    def set_params(self, params):
        for n, x in params.items():
            t = self.vars[n].type
            if t == "Integer":
                self.fmu.setInteger([self.vr[n]], [int(x)])
            elif t == "Boolean":
                self.fmu.setBoolean([self.vr[n]], [bool(x)])
            elif t == "String":
                self.fmu.setString([self.vr[n]], [str(x)])
            else:
                self.fmu.setReal([self.vr[n]], [float(x)])

    def set(self, values):
        """Set Reals by name: ``{"body[1].position[3]": -1.0, ...}``."""
        names = list(values)
        self.fmu.setReal([self.vr[n] for n in names], [float(values[n]) for n in names])

    def get(self, names):
        return np.array(self.fmu.getReal([self.vr[n] for n in names]))

    def step(self, h):
        self.fmu.doStep(self.time, h)
        self.time += h

    def free(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()


def body_names(kind, body=1):
    """``["body[1].<kind>[1]", …, "body[1].<kind>[6]"]``."""
    return [f"body[{body}].{kind}[{k}]" for k in range(1, 7)]


# ---- fits and norms -------------------------------------------------------------------------

def fit_harmonic(t, y, omega):
    """Least squares y ≈ c + a cos ωt + b sin ωt; returns (c, a, b)."""
    M = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    c, a, b = np.linalg.lstsq(M, y, rcond=None)[0]
    return c, a, b


def rms_relative(a, b):
    """‖a − b‖₂ / ‖b‖₂ (HydroChrono's regression criterion)."""
    a, b = np.asarray(a), np.asarray(b)
    return float(np.sqrt(np.sum((a - b) ** 2) / np.sum(b ** 2)))


def read_table(path):
    """Numeric rows of a whitespace/colon separated text file (header lines skipped)."""
    rows = []
    for line in Path(path).read_text().splitlines():
        parts = line.replace(":", " ").replace(",", " ").split()
        try:
            rows.append([float(x) for x in parts])
        except ValueError:
            continue
    return np.array([r for r in rows if r])
