"""The IEA 15 MW reference turbine in HydroFMU's own files, from the numbers of its public
definition (IEA Wind TCP Task 37, Gaertner et al. 2020, NREL/TP-5000-75698), as the OpenFAST deck
and the report's tables of $HYDRO_REFERENCE_DIR/fowt/iea15_volturnus give them:

- `iea15/blade_aero.csv`: the blade's aerodynamic stations (span from the root, out-of-plane
  offset BlCrvAC, chord, twist, airfoil file) from `IEA-15-240-RWT_AeroDyn15_blade.dat`;
- `iea15/airfoils/polar_NN.csv`: the 50 airfoil tables (alpha in degrees, C_l, C_d, C_m) from
  `Airfoils/IEA-15-240-RWT_AeroDyn15_Polar_NN.dat` (their first table, AeroDyn's AFTabMod = 1);
- `../cases/iea15_fixed_*.toml`: the turbine on a fixed base, in steady wind with the shear
  exponent 0.12 of the report's environment (WT_Ontology yaml), ROSCO as the rosco wheel ships it
  for the UMaine semi (its debug files off), (tower base welded to the ground at
  15 m), with
  * the tower from the ElastoDyn tower file of the UMaine semi deck (HtFract, TMassDen, TwFAStif,
    TwSSStif; 1 % damping), its axial and torsional stiffness and rotary inertia, which ElastoDyn
    does not take, from the report's "Floating Tower Properties" sheet (the ratio EA/EI, GJ/EI and
    ρJ/μ of the sheet's section nearest in mass density);
  * the nacelle (NacMass + YawBrMass at their ElastoDyn positions, the inertia about their CM of
    the report's "Nacelle Mass Properties" sheet, row "nacelle"), the rotor apex from OverHang,
    Twr2Shft and ShftTilt, HubMass at the apex (HubCM = 0), HubIner, GenIner (direct drive,
    GBRatio = 1), GenEff;
  * the blades' structure `iea15/blade_structure.csv` (ElastoDyn blade file: BMassDen, FlpStff,
    EdgStff, StrcTwst; BeamDyn's EA, GJ, polar inertia): rigid blades (the host lumps their mass
    into the hub) in the steady cases, flexible ones (beams on pitch bearings) in the
    `_flexible` ones.

Run: HYDRO_REFERENCE_DIR=../shared/reference python resources/turbines/iea15.py (needs openpyxl for
the report's sheets; numpy is not needed).
"""

import math
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
REF = pathlib.Path(os.environ.get("HYDRO_REFERENCE_DIR", HERE / "../../../shared/reference")) / "fowt/iea15_volturnus"
DECK = REF / "OpenFAST"
SEMI = DECK / "IEA-15-240-RWT-UMaineSemi"
RWT = DECK / "IEA-15-240-RWT"


def keyed(path, key):
    """The value before `key` on its line ("value key - description")."""
    for line in open(path):
        w = line.split()
        if len(w) > 1 and w[1] == key:
            return float(w[0].strip('"'))
    sys.exit(f"{path}: no `{key}` line")


def rows_after(path, key, n, skip):
    """n numeric rows after the line of `key`, skipping `skip` header lines and comments."""
    lines = open(path).read().splitlines()
    i = next(k for k, l in enumerate(lines) if key in l.split()[1:2] or (key in l and l.split()[0].isdigit()))
    out = []
    for l in lines[i + 1 + skip:]:
        if l.strip().startswith("!") or not l.strip():
            continue
        out.append([float(x) for x in l.split()])
        if len(out) == n:
            break
    return out


def airfoil_table(path):
    lines = open(path).read().splitlines()
    i = next(k for k, l in enumerate(lines) if "NumAlf" in l)
    n = int(lines[i].split()[0])
    out = []
    for l in lines[i + 1:]:
        if l.strip().startswith("!") or not l.strip():
            continue
        out.append([float(x) for x in l.split()[:4]])
        if len(out) == n:
            break
    return out


def write_aero():
    blade = RWT / "IEA-15-240-RWT_AeroDyn15_blade.dat"
    n = int(keyed(blade, "NumBlNds"))
    rows = rows_after(blade, "NumBlNds", n, 2)
    (HERE / "iea15/airfoils").mkdir(parents=True, exist_ok=True)
    with open(HERE / "iea15/blade_aero.csv", "w") as f:
        f.write("# IEA 15 MW blade, aerodynamic stations: IEA-15-240-RWT_AeroDyn15_blade.dat (BlSpn, BlCrvAC, BlChord, BlTwist, BlAFID)\n")
        f.write("span_m,curve_m,chord_m,twist_deg,airfoil\n")
        for r in rows:
            f.write(f"{r[0]:.10g},{r[1]:.10g},{r[5]:.10g},{r[4]:.10g},airfoils/polar_{int(r[6]) - 1:02d}.csv\n")
    for k in range(n):
        src = RWT / f"Airfoils/IEA-15-240-RWT_AeroDyn15_Polar_{k:02d}.dat"
        with open(HERE / f"iea15/airfoils/polar_{k:02d}.csv", "w") as f:
            f.write(f"# IEA 15 MW airfoil table {k:02d}: {src.name} (first table)\n")
            f.write("alpha_deg,cl,cd,cm\n")
            for a in airfoil_table(src):
                f.write(",".join(f"{x:.10g}" for x in a) + "\n")


def beamdyn_stations():
    """(eta, K 6×6, M 6×6) of the BeamDyn blade file's stations."""
    path = RWT / "IEA-15-240-RWT_BeamDyn_blade.dat"
    lines = open(path).read().splitlines()
    n = int(next(l for l in lines if "station_total" in l).split()[0])
    i = next(k for k, l in enumerate(lines) if "DISTRIBUTED PROPERTIES" in l)
    words = " ".join(lines[i + 1:]).split()
    out = []
    for k in range(n):
        w = [float(x) for x in words[k * 73:(k + 1) * 73]]
        out.append((w[0], [w[1 + 6 * r:7 + 6 * r] for r in range(6)], [w[37 + 6 * r:43 + 6 * r] for r in range(6)]))
    return out


def write_structure():
    """The blade's structural stations: ElastoDyn's BMassDen, FlpStff, EdgStff, StrcTwst at its
    BlFract stations, with BeamDyn's EA (K33), GJ (K66) and polar mass moment (M66) interpolated
    there (ElastoDyn has no axial or torsion dof)."""
    ed = SEMI / "IEA-15-240-RWT-UMaineSemi_ElastoDyn.dat"
    length = keyed(ed, "TipRad") - keyed(ed, "HubRad")
    bl = RWT / "IEA-15-240-RWT_ElastoDyn_blade.dat"
    rows = rows_after(bl, "DISTRIBUTED", int(keyed(bl, "NBlInpSt")), 2)
    bd = beamdyn_stations()

    def at(eta, get):
        for a, b in zip(bd, bd[1:]):
            if a[0] <= eta <= b[0]:
                f = (eta - a[0]) / (b[0] - a[0])
                return get(a) + f * (get(b) - get(a))
        return get(bd[-1])

    with open(HERE / "iea15/blade_structure.csv", "w") as f:
        f.write("# IEA 15 MW blade, structure: IEA-15-240-RWT_ElastoDyn_blade.dat (BlFract x (TipRad - HubRad), BMassDen, FlpStff, EdgStff, StrcTwst),\n")
        f.write("# EA, GJ, torsional inertia from IEA-15-240-RWT_BeamDyn_blade.dat (K33, K66, M66) interpolated at those stations\n")
        f.write("span_m,mass_per_length,EA,EI_flap,EI_edge,GJ,torsional_inertia,structural_twist_deg\n")
        for r in rows:
            eta = r[0]
            ea, gj, rj = at(eta, lambda s: s[1][2][2]), at(eta, lambda s: s[1][5][5]), at(eta, lambda s: s[2][5][5])
            f.write(",".join(f"{x:.10g}" for x in (eta * length, r[3], ea, r[4], r[5], gj, rj, r[2])) + "\n")


def sheet(name):
    import openpyxl

    wb = openpyxl.load_workbook(REF / "Documentation/IEA-15-240-RWT_tabular.xlsx", data_only=True)
    return [r for r in wb[name].iter_rows(values_only=True)]


def tower_stations():
    tower = SEMI / "IEA-15-240-RWT-UMaineSemi_ElastoDyn_tower.dat"
    n = int(keyed(tower, "NTwInpSt"))
    rows = rows_after(tower, "DISTRIBUTED", n, 2)
    sec = [r for r in sheet("Floating Tower Properties")[1:] if r[1] is not None]
    out = []
    for h, mu, ei_fa, ei_ss in rows:
        near = min(sec, key=lambda r: abs(r[4] - mu))
        ea = ei_fa * near[10] / near[7]
        gj = ei_fa * near[9] / near[7]
        rho_j = mu * 2.0 * near[5] / near[4]
        out.append((h, mu, ea, ei_fa, ei_ss, gj, rho_j))
    return out


def case_text(name, title, wind, duration, speed_rpm, pitch_deg, rigid=True, *, base="ground", gravity=9.80665,
              header=None, platform="", environment="", controller=True, tolerance="1e-7          # Newton (m, rad): 0.1 µm on a 150 m tower and 117 m blades"):
    """A turbine case. `base` is the body the tower base is welded to; `platform` the text of
    the sections a floating case adds before the turbine (hydro, waves, the platform, lines);
    `environment` adds lines to [environment]; `header` replaces the fixed base's last comment line; without `controller` no [controller]
    (a parked rotor)."""
    ed = SEMI / "IEA-15-240-RWT-UMaineSemi_ElastoDyn.dat"
    g = gravity
    tower_top, tower_base = keyed(ed, "TowerHt"), keyed(ed, "TowerBsHt")
    overhang, twr2shft, tilt = keyed(ed, "OverHang"), keyed(ed, "Twr2Shft"), -keyed(ed, "ShftTilt")
    nac_mass, yaw_mass = keyed(ed, "NacMass"), keyed(ed, "YawBrMass")
    ncm = (keyed(ed, "NacCMxn"), keyed(ed, "NacCMyn"), keyed(ed, "NacCMzn"))
    hub_mass, hub_iner, gen_iner = keyed(ed, "HubMass"), keyed(ed, "HubIner"), keyed(ed, "GenIner")
    gbratio = keyed(ed, "GBRatio")
    sd = SEMI / "IEA-15-240-RWT-UMaineSemi_ServoDyn.dat"
    gen_eff = keyed(sd, "GenEff")
    # the nacelle body: NacMass at its CM and YawBrMass at the tower top
    m_n = nac_mass + yaw_mass
    cm_n = [nac_mass * ncm[k] / m_n for k in range(3)]
    nac = next(r for r in sheet("Nacelle Mass Properties") if r[0] == "nacelle")
    i_n = [[nac[5], nac[8], nac[9]], [nac[8], nac[6], nac[10]], [nac[9], nac[10], nac[7]]]
    i_n[0][1] = i_n[1][0] = i_n[1][2] = i_n[2][1] = 0.0  # ElastoDyn's nacelle is symmetric (NacCMyn = 0)
    # the shaft axis n (downwind, tilted: the upwind end up) and the apex
    st, ct = math.sin(math.radians(tilt)), math.cos(math.radians(tilt))
    n = (ct, 0.0, -st)
    apex = (overhang * ct, 0.0, tower_top + twr2shft - overhang * st)
    # the rotor body: the hub (HubMass at the apex, HubCM = 0; HubIner about the shaft, the
    # transverse inertia of the report's "Hub_System" row); the blades come from their structure
    hub_t = next(rr for rr in sheet("Nacelle Mass Properties") if rr[0] == "Hub_System")[6]
    inertia = [[hub_t * (1.0 if a == b else 0.0) + (hub_iner - hub_t) * n[a] * n[b] for b in range(3)] for a in range(3)]
    cone = -keyed(ed, "PreCone(1)")
    tw = tower_stations()
    height = tower_top - tower_base
    fmt = lambda v: "[" + ", ".join(f"{x:.8g}" for x in v) + "]"
    mat = lambda m: "[" + ", ".join(fmt(row) for row in m) + "]"
    st_lines = "\n".join(
        f"  {{ s = {h:.10g}, mass_per_length = {mu:.8g}, EA = {ea:.6e}, EIy = {ss:.6e}, EIz = {fa:.6e}, GJ = {gj:.6e}, torsional_inertia = {rj:.6g} }},"
        for h, mu, ea, fa, ss, gj, rj in tw
    )
    if header is None:
        header = f"# Fixed base: the tower base welded to the ground at {tower_base:g} m."
    ctrl = """[controller]
library = "../../fmpy_tests/.venv/site/rosco/lib/libdiscon.so"   # installed by .ci/setup.sh
input = "../../fmpy_tests/.venv/site/Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_DISCON.IN"
overrides = { LoggingLevel = 0 }   # no debug files (the wheel's file writes them every step)

""" if controller else ""
    return f"""# {title}
# Generated by resources/turbines/iea15.py from the IEA 15 MW reference turbine's public numbers
# (the OpenFAST deck of IEA-15-240-RWT-UMaineSemi and the report's tables; see that script):
# tower from the ElastoDyn tower file, nacelle, hub and generator from the ElastoDyn and ServoDyn
# files, the blades' structure (ElastoDyn and BeamDyn blade files), aerodynamics of the AeroDyn
# blade file and polars (resources/turbines/iea15/), ROSCO with the rosco wheel's DISCON.IN of the
# UMaine semi.
{header}

[simulation]
duration = {duration}
dt = 0.025
tolerance = {tolerance}

{platform}[environment]
gravity = {g}
{environment}
{wind}

[[bodies]]
name = "nacelle"          # NacMass + YawBrMass, CM from NacCMxn/NacCMzn (tower-top frame)
mass = {m_n:.8g}
cg = {fmt([cm_n[0], cm_n[1], tower_top + cm_n[2]])}
inertia = {mat(i_n)}

[[bodies]]
name = "rotor"            # the hub: HubMass at the apex, HubIner; the blades from [rotor] structure
mass = {hub_mass:.8g}
cg = {fmt(apex)}
inertia = {mat(inertia)}

[[beams]]
name = "tower"            # ElastoDyn tower file (HtFract, TMassDen, TwFAStif, TwSSStif)
start = [0.0, 0.0, {tower_base:g}]
end = [0.0, 0.0, {tower_top:g}]
n_elements = 10
up = [1.0, 0.0, 0.0]      # local y = world x (downwind): EIy (about it) side-side, EIz fore-aft
damping = DAMPING
base = {{ body = "{base}" }}
top = {{ body = "nacelle" }}
stations = [
{st_lines}
]

[rotor]
body = "rotor"
nacelle = "nacelle"
apex = {fmt(apex)}        # OverHang {overhang:g} m along the shaft, Twr2Shft {twr2shft:g} m above the tower top
shaft_tilt = {tilt:g}         # degrees, the upwind end up
precone = {cone:g}            # degrees, tips upwind
blades = 3
hub_radius = {keyed(ed, "HubRad"):g}
tip_radius = {keyed(ed, "TipRad"):g}
blade = "../turbines/iea15/blade_aero.csv"
structure = "../turbines/iea15/blade_structure.csv"
rigid = {"true" if rigid else "false"}             # flexible blades: rigid = false (beams, pitch bearings)
blade_elements = 10
blade_damping = {BLADE_BETA:.6g}     # β = 2ζ/ω, ζ = 0.48 % (BldFlDmp1) at the first flapwise frequency
speed = {speed_rpm:.6g}           # initial rotor speed (rpm)
pitch = {pitch_deg:.6g}           # initial collective pitch (degrees)
generator_inertia = {gen_iner:g}   # GenIner (kg m², HSS)
gearbox_ratio = {gbratio:g}
generator_efficiency = {gen_eff:g}  # GenEff (%)

{ctrl}[output]
every = 4
"""


def performance(u):
    """Rotor speed (rpm) and pitch (deg) of the report's "Rotor Performance" sheet at wind u."""
    t = [r for r in sheet("Rotor Performance")[1:] if isinstance(r[0], (int, float))]
    for a, b in zip(t, t[1:]):
        if a[0] <= u <= b[0]:
            f = (u - a[0]) / (b[0] - a[0])
            return a[5] + f * (b[5] - a[5]), a[1] + f * (b[1] - a[1])
    sys.exit(f"wind {u} outside the sheet")


# Tower damping: stiffness-proportional β = 2ζ/ω₁ with ζ = 1 % (TwrFADmp(1)) at the first
# fore-aft and side-side pair of the fixed-base turbine (rotor parked), 0.352 and 0.356 Hz
# (tests/iea15_turbine.rs, test_iea15_turbine_tower_frequencies).
TOWER_F1 = 0.354
ZETA = 0.01
# Blade damping: β = 2ζ/ω₁ with ζ = 0.48 % (BldFlDmp1) at the first flapwise frequency of the
# blade of 10 elements as a cantilever, BLADE_F1 Hz (tests/iea15_turbine.rs,
# test_iea15_turbine_blade_frequencies).
BLADE_F1 = 0.529
BLADE_BETA = 2 * 0.0048 / (2 * math.pi * BLADE_F1)


# The report's environment (WT_Ontology yaml, `environment: shear_exp`), with which its "Rotor
# Performance" table was computed.
SHEAR = 0.12


def steady_wind(u, shear=SHEAR):
    return f"""[wind]
type = "steady"
speed = {u:g}
reference_height = 150.0
shear_exponent = {shear:g}"""


if __name__ == "__main__":
    write_aero()
    write_structure()
    beta = 2 * ZETA / (2 * math.pi * TOWER_F1)
    cases = HERE.parent / "cases"
    for u in (8.0, 10.59, 12.0, 18.0):
        rpm, pitch = performance(u)
        name = f"iea15_fixed_steady_{u:g}"
        text = case_text(name, f"IEA 15 MW, fixed base, steady uniform wind {u:g} m/s, ROSCO", steady_wind(u), 300.0, rpm, pitch)
        (cases / f"{name}.toml").write_text(text.replace("DAMPING", f"{beta:.6g}"))
    rpm, pitch = performance(12.0)
    name = "iea15_fixed_flexible_12"
    text = case_text(name, "IEA 15 MW, fixed base, flexible blades (beams on pitch bearings), steady uniform wind 12 m/s, ROSCO", steady_wind(12.0), 300.0, rpm, pitch, rigid=False)
    (cases / f"{name}.toml").write_text(text.replace("DAMPING", f"{beta:.6g}"))
    rpm, pitch = performance(8.0)
    wind = """[wind]
type = "steps"
times = [0.0, 100.0, 200.0, 300.0]     # the speed changes to speeds[k] at times[k] (s)
speeds = [8.0, 10.0, 12.0, 14.0]
reference_height = 150.0
shear_exponent = 0.12"""
    text = case_text("iea15_fixed_step_wind", "IEA 15 MW, fixed base, wind steps 8 → 10 → 12 → 14 m/s every 100 s, ROSCO from below to above rated", wind, 400.0, rpm, pitch)
    (cases / "iea15_fixed_step_wind.toml").write_text(text.replace("DAMPING", f"{beta:.6g}"))
    print("wrote", HERE / "iea15", "and", cases / "iea15_fixed_*.toml")
