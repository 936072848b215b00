#!/usr/bin/env python3
"""Writes resources/cases/array_<layout>_irregular.toml (layouts 1x1, 2x1, 2x2, 3x3): the sphere
arrays of resources/bem/sphere_array.py, same sites and body names, each sphere on a prismatic
joint and its own PTO to the ground. Run from anywhere: python3 resources/cases/array_cases.py
(standard library only)."""
from pathlib import Path

HERE = Path(__file__).resolve().parent


def grid(n, spacing):
    return [(k - (n - 1) / 2) * spacing for k in range(n)]


LAYOUTS = {"1x1": (1, 1), "2x1": (1, 2), "2x2": (2, 2), "3x3": (3, 3)}
S = 30.0
for lay, (rows, cols) in LAYOUTS.items():
    xs, ys = grid(cols, S), grid(rows, S)
    sites = [(f"s{r+1}{c+1}", xs[c], ys[r]) for r in range(rows) for c in range(cols)]
    n = len(sites)
    what = (f"{lay} array of the IEA OES Task 10 sphere (R 5 m), spacing 30 m," if n > 1 else
            "the isolated IEA OES Task 10 sphere (R 5 m) on the array files' mesh,")
    out = [f"""# WEC farm: {what} in an irregular
# sea (issue 16 item 3). Coefficients: resources/bem/sphere_array_{lay}.h5 (resources/bem/
# sphere_array.py: Capytaine 3.0.0, full body-to-body blocks, no K(t) in the file: it is computed
# from B(w) on the run's step). Each sphere heaves on a prismatic joint to the ground with its own
# linear PTO damper of 1e5 N·s/m (about the single sphere's B33 near its 4.5 s heave resonance).
# JONSWAP Hs 1.5 m, Tp 6 s, gamma 3.3, waves along +x; 636 components on omega_k = k · 2π/1000
# (k = 1 … 636, up to 4.0 rad/s, the file's last frequency): the sea repeats every 1000 s.
# Set body_to_body = false under [hydro] for WEC-Sim's default (simu.b2b = 0).
[simulation]
duration = 1150.0
dt = 0.05

[hydro]
bem = "../bem/sphere_array_{lay}.h5"

[waves]
type = "irregular"
Hs = 1.5
Tp = 6.0
spectrum = "JONSWAP"
gamma = 3.3
seed = 1
ramp = 100.0
n_frequencies = 636
omega_min = 0.006283185307179587
omega_max = 3.996105855366217

[output]
every = 2
"""]
    for k, (name, x, y) in enumerate(sites):
        out.append(f"""
[[bodies]]
name = "{name}"
bem_body = {k + 1}
mass = "equilibrium"
# 2/5 m R² (solid sphere); irrelevant here: the prismatic joint allows heave only
inertia = [2.618e6, 2.618e6, 2.618e6]

[[joints]]
name = "{name}_heave"
type = "prismatic"
body1 = "ground"
body2 = "{name}"
point = [{x:.1f}, {y:.1f}, -2.0]
axis = [0.0, 0.0, 1.0]

[[ptos]]
name = "pto_{name}"
type = "linear"
body1 = "ground"
body2 = "{name}"
point = [{x:.1f}, {y:.1f}, -2.0]
axis = [0.0, 0.0, 1.0]
damping = 1.0e5
""")
    (HERE / f"array_{lay}_irregular.toml").open("w").write("".join(out))
