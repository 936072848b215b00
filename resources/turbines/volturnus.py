"""The IEA 15 MW turbine on the UMaine VolturnUS-S semi-submersible in HydroFMU's own case files,
from the numbers of the public OpenFAST deck in $HYDRO_REFERENCE_DIR/fowt/iea15_volturnus
(IEA-15-240-RWT-UMaineSemi: ElastoDyn, HydroDyn, MoorDyn) and the turbine of iea15.py:

- the platform (ElastoDyn): PtfmMass, PtfmCMzt, PtfmRIner / PtfmPIner / PtfmYIner about its CM;
  HydroDyn's PtfmVol0 as the displaced volume (its excess buoyancy over the mass is carried by
  the lines), AddBQuad as the quadratic drag matrix (about the platform reference point, the
  waterline origin, HydroDyn's units; on the platform's own velocity, as HydroDyn applies it,
  not relative to the water); the coefficients `../bem/volturnus.h5` (our Capytaine run,
  resources/bem/volturnus.py), K(t) over HydroDyn's RdtnTMax = 60 s on the run's step;
- the mooring (MoorDyn): three chains of 850 m, diameter 0.333 m, 685 kg/m, EA 3.27e9 N, Cd 2.0,
  Ca 0.82, CdAx 0.4, CaAx 0.27, BA/-zeta = -1 (critical damping of a segment's axial mode on
  MoorDyn's 50 segments), seabed kbot 3e6 Pa/m, cbot 3e5 Pa s/m; 50 ANCF elements per line, the
  anchors and fairleads of its POINTS table; the lines in still water (the file sets no
  WaterKin: MoorDyn's default 0);
- the turbine of iea15.py (tower from the ElastoDyn tower file of the semi deck, nacelle, hub,
  blades, ROSCO with the rosco wheel's DISCON.IN of the semi: Fl_Mode = 2, the nacelle's pitch
  acceleration fed back), the tower base welded to the platform at TowerBsHt = 15 m;
- environment of the .fst: g 9.81, rho 1025, depth 200 m.

Cases written to ../cases/:
- volturnus_iea15_regular.toml: the HydroChrono paper's Table V case (regular waves H 1.916 m,
  T 7.5 s, steady wind 12 m/s at 150 m with shear exponent 0.12);
- volturnus_iea15_irregular.toml: JONSWAP Hs 1.1 m, Tp 8.52 s (the deck's HydroDyn sea state),
  the same wind;
- volturnus_iea15_decay_{surge,heave,pitch}.toml: free decays of the moored platform with the
  rotor parked (feathered at 90 deg, held still), no wind, still water.

Run: HYDRO_REFERENCE_DIR=../shared/reference python resources/turbines/volturnus.py [--bem PATH]
(needs openpyxl, as iea15.py; --bem writes another coefficient file into the cases, e.g. a WAMIT
run, for comparisons).
"""

import argparse
import math

import iea15
from iea15 import SEMI, keyed

ED = SEMI / "IEA-15-240-RWT-UMaineSemi_ElastoDyn.dat"
HD = SEMI / "IEA-15-240-RWT-UMaineSemi_HydroDyn.dat"
MD = SEMI / "IEA-15-240-RWT-UMaineSemi_MoorDyn.dat"

# Tower damping on the platform: stiffness-proportional beta = 2 zeta / omega_1 with zeta = 1 %
# (ElastoDyn TwrFADmp(1)) at the first tower bending pair on the floating platform, 0.49 Hz (the
# HydroChrono paper's FOWT case; the reference README).
TOWER_F1_FLOATING = 0.49


def add_b_quad():
    """HydroDyn's AddBQuad (6 rows after its first line)."""
    lines = open(HD).read().splitlines()
    i = next(k for k, l in enumerate(lines) if "AddBQuad" in l)
    return [[float(x) for x in lines[i + r].split()[:6]] for r in range(6)]


def keyed_hd(key):
    for line in open(HD):
        w = line.split()
        if len(w) > 1 and w[1] == key:
            return float(w[0])
    raise SystemExit(f"{HD}: no {key}")


def mooring():
    """(line type row, points {id: (kind, xyz)}, lines [(anchor id, fairlead id, length, segments)],
    kbot, cbot) of the MoorDyn file."""
    lines = open(MD).read().splitlines()
    sec = {}
    cur = None
    for l in lines:
        if l.startswith("---"):
            cur = l.strip("- ").split()[0]
            sec[cur] = []
        elif cur is not None:
            sec[cur].append(l.split())
    lt = [r for r in sec["LINE"] if r and r[0] == "main"][0]
    points = {int(r[0]): (r[1], [float(x) for x in r[2:5]]) for r in sec["POINTS"] if r and r[0].isdigit()}
    ls = [(int(r[2]), int(r[3]), float(r[4]), int(r[5])) for r in sec["LINES"] if r and r[0].isdigit()]
    solver = {r[1]: float(r[0]) for r in sec["SOLVER"] if len(r) > 1}
    return lt, points, ls, solver["kbot"], solver["cbot"]


def platform_text(bem, waves, offset=None, duration_note=""):
    mass, czt = keyed(ED, "PtfmMass"), keyed(ED, "PtfmCMzt")
    iner = [keyed(ED, k) for k in ("PtfmRIner", "PtfmPIner", "PtfmYIner")]
    vol = keyed_hd("PtfmVol0")
    tmax = keyed_hd("RdtnTMax")
    bq = add_b_quad()
    lt, points, ls, kbot, cbot = mooring()
    d, mpl, ea, ba = float(lt[1]), float(lt[2]), float(lt[3]), float(lt[4])
    cd, ca, cdax, caax = (float(x) for x in lt[6:10])
    length, segs = ls[0][2], ls[0][3]
    assert all(l[2] == length and l[3] == segs for l in ls)
    # BA/-zeta < 0: zeta of a MoorDyn segment's axial mode, BA = zeta (L / N) sqrt(EA m)
    damping = -ba * (length / segs) * math.sqrt(ea * mpl)
    fmt = lambda v: "[" + ", ".join(f"{x:.8g}" for x in v) + "]"
    rows = ",\n  ".join(fmt(r) for r in bq)
    off = f"initial_offset = {fmt(offset)}\n" if offset else ""
    text = f"""[hydro]
bem = "{bem}"
# K(t) over HydroDyn's RdtnTMax = {tmax:g} s, on the run's step (the convolution's fast path)
irf_duration = {tmax:g}
irf_dt = 0.025

{waves}

[seabed]
stiffness = {kbot:g}    # MoorDyn kbot (Pa/m)
damping = {cbot:g}      # MoorDyn cbot (Pa s/m)

[statics]
equilibrium_first = true

[[bodies]]
name = "platform"         # ElastoDyn PtfmMass, PtfmCMzt, PtfmR/P/YIner (about the CM)
bem_body = 1
mass = {mass:.8g}
cg = [0.0, 0.0, {czt:g}]
inertia = {fmt(iner)}
displaced_volume = {vol:.10g}   # HydroDyn PtfmVol0
{off}# HydroDyn AddBQuad, about the reference point (the waterline origin)
quadratic_drag = [
  {rows},
]
quadratic_drag_relative = false   # HydroDyn: -AddBQuad |qdot| qdot on the platform's own velocity

[[line_types]]
name = "chain"            # MoorDyn line type "main"
diameter = {d:g}
mass_per_length = {mpl:g}
EA = {ea:g}
damping = {damping:.6g}         # BA/-zeta = {ba:g}: ({length:g}/{segs}) sqrt(EA m)
Cdn = {cd:g}
Cdt = {cdax:g}
Can = {ca:g}
Cat = {caax:g}
"""
    for k, (a, b, _, _) in enumerate(ls, 1):
        text += f"""
[[lines]]
name = "line{k}"
type = "chain"
length = {length:g}
n_elements = {segs}
end_a = {{ body = "ground", point = {fmt(points[a][1])} }}
end_b = {{ body = "platform", point = {fmt(points[b][1])} }}
"""
    return text + "\n"


# The deck's MoorDyn file sets no WaterKin: its lines are in still water (MoorDyn's default).
ENVIRONMENT = "water_depth = 200.0\nrho = 1025.0\nlines_in_waves = false   # MoorDyn WaterKin = 0 (the deck's default): the lines in still water\n"


# The cases in wind start near their operating point, displaced from the moored equilibrium
# (no wind) by the mean offset 12 m/s of wind gives (surge, heave, roll, pitch of the CG: a run
# of the regular case), so that the lightly damped surge (143 s) settles within ~400 s instead
# of ~1000 s; the turbine moves with the platform.
OPERATING_POINT = [15.9, 0.0, -0.1, 0.009, 0.0635, 0.0]


def write(cases, name, title, *, bem, waves, wind, duration, rpm, pitch, offset=None, parked=False, rigid=True):
    header = "# Floating: the tower base welded to the platform at 15 m; the platform moored by three chains."
    text = iea15.case_text(name, title, wind, duration, rpm, pitch, rigid=rigid, base="platform", gravity=keyed(SEMI / "IEA-15-240-RWT-UMaineSemi.fst", "Gravity"),
                           header=header, platform=platform_text(bem, waves, offset), environment=ENVIRONMENT, controller=not parked)
    beta = 2 * iea15.ZETA / (2 * math.pi * TOWER_F1_FLOATING)
    text = text.replace("DAMPING", f"{beta:.6g}")
    text = text.replace("# Generated by resources/turbines/iea15.py from", "# Generated by resources/turbines/volturnus.py (and iea15.py) from")
    if parked:
        text = text.replace("gearbox_ratio = 1\n", "gearbox_ratio = 1\nfixed_speed = true        # parked: held still\n")
    (cases / f"{name}.toml").write_text(text)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bem", default="../bem/volturnus.h5")
    args = ap.parse_args()
    cases = iea15.HERE.parent / "cases"
    rpm, pitch = iea15.performance(12.0)
    wind = iea15.steady_wind(12.0)
    regular = """[waves]
type = "regular"
height = 1.916
period = 7.5
ramp = 60.0"""
    write(cases, "volturnus_iea15_regular", "IEA 15 MW on the VolturnUS-S, regular waves H 1.916 m, T 7.5 s, steady wind 12 m/s (the HydroChrono paper's Table V)",
          bem=args.bem, waves=regular, wind=wind, duration=3000.0, rpm=rpm, pitch=pitch, offset=OPERATING_POINT, rigid=False)
    irregular = f"""[waves]
type = "irregular"
spectrum = "JONSWAP"      # HydroDyn WaveMod 2, WavePkShp DEFAULT (gamma from Tp/sqrt(Hs): 3.3 here)
Hs = {keyed_hd("WaveHs"):g}
Tp = {keyed_hd("WaveTp"):g}
gamma = 3.3
omega_min = {keyed_hd("WvLowCOff"):g}
omega_max = {keyed_hd("WvHiCOff"):g}
seed = 1
ramp = 60.0"""
    write(cases, "volturnus_iea15_irregular", "IEA 15 MW on the VolturnUS-S, JONSWAP Hs 1.1 m, Tp 8.52 s (the deck's sea state), steady wind 12 m/s",
          bem=args.bem, waves=irregular, wind=wind, duration=3600.0, rpm=rpm, pitch=pitch, offset=OPERATING_POINT, rigid=False)
    still = """[waves]
type = "still\""""
    calm = """[wind]
type = "steady"
speed = 0.0"""
    for dof, off, dur in (("surge", [10.0, 0, 0, 0, 0, 0], 1000.0), ("heave", [0, 0, 2.0, 0, 0, 0], 200.0), ("pitch", [0, 0, 0, 0, math.radians(4.0), 0], 300.0)):
        write(cases, f"volturnus_iea15_decay_{dof}", f"IEA 15 MW on the VolturnUS-S, free {dof} decay, rotor parked, no wind",
              bem=args.bem, waves=still, wind=calm, duration=dur, rpm=0.0, pitch=90.0, offset=off, parked=True)
    print("wrote", cases / "volturnus_iea15_*.toml")
