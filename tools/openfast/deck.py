#!/usr/bin/env python3
"""Prepare the IEA 15 MW VolturnUS-S OpenFAST deck (v3.5 input format) for one of HydroFMU's
comparison runs, in a work folder of its own.

    python3 tools/openfast/deck.py OUT_DIR --platform hydrodyn|hydrofmu --case CASE
        [--tmax T] [--dt DT] [--plugin LIB] [--discon LIB] [--discon-in FILE]

CASE is one of
  table5        regular waves H 1.916 m, T 7.5 s, steady wind 12 m/s at 150 m, shear 0.12
                (the HydroChrono paper's Table V condition), ROSCO controlling;
  decay_surge, decay_heave, decay_pitch
                still water, no wind, no aerodynamics or controller, the rotor parked (generator
                dof off, 0 rpm); the platform released from the offsets of the host's decay
                cases (resources/cases/volturnus_iea15_decay_*.toml).
Platform loads:
  hydrodyn      OpenFAST's own HydroDyn (WAMIT coefficients of the deck, convolution radiation,
                DFT excitation, AddBQuad) and MoorDyn (the deck's lines, lumped masses);
  hydrofmu      CompHydro = 0, CompMooring = 4: the OrcaFlex interface with HydroFMU's plugin
                (libhydrofmu_openfast.so), whose case <root>.hydrofmu.toml is
                resources/cases/openfast/volturnus_platform.hydrofmu.toml with the run's waves.
Both: second-order wave loads off (the paper's condition), text output, the ROSCO library and
its DISCON.IN from the `rosco` wheel (the venv of .ci/setup.sh).

The deck is read from $HYDRO_REFERENCE_DIR/fowt/iea15_volturnus/OpenFAST (the reference data
stay there; the work folder gets a copy). Prints the .fst path.
"""
import argparse
import os
import re
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DECK = "IEA-15-240-RWT-UMaineSemi"

# The host's decay offsets (resources/cases/volturnus_iea15_decay_*.toml `initial_offset`), in
# ElastoDyn's units (m, deg).
DECAYS = {
    "decay_surge": {"PtfmSurge": 10.0},
    "decay_heave": {"PtfmHeave": 2.0},
    "decay_pitch": {"PtfmPitch": 4.0},
}
# Table V's sea state and wind (../shared/reference/README.md).
TABLE5 = {"H": 1.916, "T": 7.5, "wind": 12.0, "ref_height": 150.0, "shear": 0.12}


def set_keys(path: Path, values: dict):
    """Set `value  Key  - description` lines of an OpenFAST input file; every key must exist."""
    lines = path.read_text().splitlines()
    left = dict(values)
    for i, line in enumerate(lines):
        m = re.match(r'^(\s*)("[^"]*"|\S+)(\s+)(\S+)(.*)$', line)
        if not m:
            continue
        key = m.group(4)
        for k in list(left):
            if key.lower() == k.lower():
                v = left.pop(k)
                lines[i] = f"{m.group(1)}{v}{m.group(3)}{key}{m.group(5)}"
    if left:
        sys.exit(f"deck.py: {path.name}: keys not found: {sorted(left)}")
    path.write_text("\n".join(lines) + "\n")


def quoted(p) -> str:
    return f'"{p}"'


def venv_site() -> Path:
    return ROOT / "fmpy_tests" / ".venv" / "site"


def orca_file(work: Path, plugin: Path) -> str:
    """The OrcaFlex interface's input file (OrcaFlexInterface.f90 ReadPrimaryFile)."""
    text = (
        "------- OrcaFlex Interface INPUT FILE --------------------------------------------\n"
        "HydroFMU as OpenFAST's platform loads (hydrodynamics and mooring)\n"
        "---------------------- SIMULATION CONTROL --------------------------------------\n"
        "False          Echo          - Echo input data to <RootName>.ech (flag)\n"
        f'"{DECK}"      DirRoot       - root of the plugin\'s files: <DirRoot>.hydrofmu.toml (relative to this file)\n'
        f'"{plugin}"    DLL_FileName  - the plugin library\n'
    )
    name = f"{DECK}_HydroFMU.dat"
    (work / name).write_text(text)
    return name


def plugin_case(work: Path, waves: str):
    """<root>.hydrofmu.toml: the project's plugin case with an absolute BEM path and the waves."""
    src = ROOT / "resources" / "cases" / "openfast" / "volturnus_platform.hydrofmu.toml"
    text = src.read_text()
    bem = (ROOT / "resources" / "bem" / "volturnus.h5").resolve()
    old = 'bem = "../../bem/volturnus.h5"'
    if old not in text:
        sys.exit(f"deck.py: {src}: expected the line {old}")
    text = text.replace(old, f'bem = "{bem}"') + "\n" + waves
    (work / f"{DECK}.hydrofmu.toml").write_text(text)


def insert_after(path: Path, key: str, new_lines: list, before=False):
    """Insert lines after (or before) the line of an OpenFAST input file whose key is `key`."""
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        w = line.split()
        if len(w) >= 2 and w[1].lower() == key.lower():
            at = i if before else i + 1
            lines[at:at] = new_lines
            path.write_text("\n".join(lines) + "\n")
            return
    sys.exit(f"deck.py: {path.name}: key {key} not found")


def to_v5(work: Path, fst: Path, tmax: float, dt: float, mooring_file: str, coupling: int):
    """The decay deck with HydroFMU's platform loads in OpenFAST v5's input format (api_change.rst
    of v5.0.0, every change since v3.5.5 that these files meet): the .fst written anew (no
    aerodynamics, inflow, servo, sea state or HydroDyn: only ElastoDyn and the OrcaFlex
    interface), the ElastoDyn file with the lines v4.0-v5.0 added (PitchDOF, PtfmRefxt/yt,
    PBrIner, BlPIner, HubIner_Teeter, PtfmXY/YZ/XZIner, the yaw-friction section)."""
    ed = f"{DECK}_ElastoDyn.dat"
    v = lambda val, key, desc="": f"{val!s:<22} {key:<12} - {desc}"
    text = [
        "------- OpenFAST INPUT FILE -------------------------------------------",
        "IEA 15 MW on the VolturnUS-S, platform loads by HydroFMU (OpenFAST v5 format, written by tools/openfast/deck.py)",
        "---------------------- SIMULATION CONTROL --------------------------------------",
        v("False", "Echo"), v('"FATAL"', "AbortLevel"), v(tmax, "TMax"), v(dt, "DT"),
        v(coupling, "ModCoupling", "{1=loose; 2=tight with fixed Jacobian updates (DT_UJac); 3=tight with automatic Jacobian updates}"),
        v(2, "InterpOrder"), v(0, "NumCrctn"), v(1.0, "RhoInf"), v(1e-4, "ConvTol"), v(6, "MaxConvIter"),
        v(99999.0, "DT_UJac"), v(1e6, "UJacSclFact"),
        "---------------------- FEATURE SWITCHES AND FLAGS ------------------------------",
        v(1, "NRotors"), v(1, "CompElast"), v(0, "CompInflow"), v(0, "CompAero"), v(0, "CompServo"),
        v(0, "CompSeaSt"), v(0, "CompHydro"), v(0, "CompSub"), v(4, "CompMooring"), v(0, "CompIce"),
        v(0, "CompSoil"), v(0, "MHK"), v("False", "MirrorRotor"),
        "---------------------- ENVIRONMENTAL CONDITIONS --------------------------------",
        v(9.81, "Gravity"), v(1.225, "AirDens"), v(1025, "WtrDens"), v(1.464e-05, "KinVisc"),
        v(335, "SpdSound"), v(103500, "Patm"), v(1700, "Pvap"), v(200, "WtrDpth"), v(0, "MSL2SWL"),
        "---------------------- INPUT FILES ---------------------------------------------",
        v(f'"{ed}"', "EDFile"), v('""', "BDBldFile(1)"), v('""', "BDBldFile(2)"), v('""', "BDBldFile(3)"),
        v('"unused"', "InflowFile"), v('"unused"', "AeroFile"), v('"unused"', "ServoFile(1)"),
        v('"unused"', "SeaStFile"), v('"unused"', "HydroFile"), v('"unused"', "SubFile"),
        v(f'"{mooring_file}"', "MooringFile"), v('"unused"', "IceFile"), v('"unused"', "SoilFile"),
        "---------------------- OUTPUT --------------------------------------------------",
        v("False", "SumPrint"), v(100.0, "SttsTime"), v(99999.0, "ChkptTime"), v("default", "DT_Out"),
        v(0.0, "TStart"), v(1, "OutFileFmt"), v("True", "TabDelim"), v('"ES10.3E2"', "OutFmt"),
        "---------------------- LINEARIZATION -------------------------------------------",
        v("False", "Linearize"), v("False", "CalcSteady"), v(3, "TrimCase"), v(0.001, "TrimTol"),
        v(0.01, "TrimGain"), v(0, "Twr_Kdmp"), v(0, "Bld_Kdmp"), v(1, "NLinTimes"), v(30.0, "LinTimes"),
        v(1, "LinInputs"), v(1, "LinOutputs"), v("False", "LinOutJac"), v("False", "LinOutMod"),
        "---------------------- VISUALIZATION ------------------------------------------",
        v(0, "WrVTK"), v(2, "VTK_type"), v("False", "VTK_fields"), v(15, "VTK_fps"),
    ]
    fst.write_text("\n".join(text) + "\n")
    edp = work / ed
    insert_after(edp, "EdgeDOF", [v("False", "PitchDOF", "Blade pitch DOF (flag)")])
    insert_after(edp, "PtfmRefzt", [v(0, "PtfmRefxt"), v(0, "PtfmRefyt")], before=True)
    insert_after(edp, "TipMass(3)", [v(0, f"PBrIner({k})") for k in (1, 2, 3)] + [v(0, f"BlPIner({k})") for k in (1, 2, 3)])
    insert_after(edp, "HubIner", [v(0, "HubIner_Teeter")])
    insert_after(edp, "PtfmYIner", [v(0, "PtfmXYIner"), v(0, "PtfmYZIner"), v(0, "PtfmXZIner")])
    insert_after(edp, "TeetHSSp", ["---------------------- YAW-FRICTION --------------------------------------------",
                                   v(0, "YawFrctMod"), v(300, "M_CSmax"), v(0, "M_FCSmax"), v(0, "M_MCSmax"),
                                   v(40, "M_CD"), v(0, "M_FCD"), v(0, "M_MCD"), v(0, "sig_v"), v(0, "sig_v2"),
                                   v(0, "OmgCut")])


def controller_input(work: Path, src: Path) -> str:
    """The wheel's DISCON.IN copied beside the deck, writing no debug files (LoggingLevel 0, as
    the host's cases override it) and with its performance table by absolute path."""
    out = []
    for line in src.read_text().splitlines():
        m = re.match(r'^(\s*)("[^"]*"|\S+)(\s+!\s*)(\w+)(.*)$', line)
        if m and m.group(4) == "LoggingLevel":
            line = f"{m.group(1)}0{m.group(3)}{m.group(4)}{m.group(5)}"
        elif m and m.group(4) == "PerfFileName":
            perf = (src.parent / m.group(2).strip('"')).resolve()
            line = f'{m.group(1)}"{perf}"{m.group(3)}{m.group(4)}{m.group(5)}'
        out.append(line)
    name = f"{DECK}_DISCON.IN"
    (work / name).write_text("\n".join(out) + "\n")
    return name


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--platform", choices=["hydrodyn", "hydrofmu"], required=True)
    ap.add_argument("--case", choices=["table5", *DECAYS], required=True)
    ap.add_argument("--tmax", type=float, default=None, help="run length (s); default 600 for table5, 200 for decays")
    ap.add_argument("--dt", type=float, default=0.025, help="OpenFAST DT (s), default 0.025 (the paper's)")
    ap.add_argument("--plugin", type=Path, default=ROOT / "target" / "release" / "libhydrofmu_openfast.so")
    ap.add_argument("--format", choices=["v3.5", "v5"], default="v3.5",
                    help="the deck's input format: v3.5 (the reference deck, OpenFAST v3.5.5) or v5 (decays with hydrofmu only)")
    ap.add_argument("--coupling", type=int, default=1, help="v5's ModCoupling (1 loose, 2/3 tight)")
    ap.add_argument("--discon", type=Path, default=venv_site() / "rosco" / "lib" / "libdiscon.so")
    ap.add_argument("--discon-in", type=Path, default=venv_site() / "Examples" / "Test_Cases" / "IEA-15-240-RWT" / DECK / f"{DECK}_DISCON.IN")
    a = ap.parse_args()

    ref = os.environ.get("HYDRO_REFERENCE_DIR")
    if not ref:
        sys.exit("deck.py: HYDRO_REFERENCE_DIR is not set (../shared/reference)")
    src = Path(ref) / "fowt" / "iea15_volturnus" / "OpenFAST"
    if not (src / DECK / f"{DECK}.fst").exists():
        sys.exit(f"deck.py: {src / DECK / (DECK + '.fst')} not found")
    shutil.rmtree(a.out, ignore_errors=True)
    a.out.mkdir(parents=True)
    for d in (DECK, "IEA-15-240-RWT"):
        # the airfoils, blade and HydroData files are read in place (copied: OpenFAST resolves
        # the deck's relative paths)
        shutil.copytree(src / d, a.out / d)
    # the polars include airfoil shape files the reference data leave out (only aeroacoustics
    # and visualization read them): NumCoords = 0
    for polar in (a.out / "IEA-15-240-RWT" / "Airfoils").glob("*Polar*.dat"):
        text = polar.read_text()
        fixed = re.sub(r'^@"[^"]*"(\s+NumCoords)', r"0\1", text, flags=re.M)
        if fixed != text:
            polar.write_text(fixed)
    work = a.out / DECK
    fst = work / f"{DECK}.fst"
    decay = a.case in DECAYS
    tmax = a.tmax if a.tmax is not None else (200.0 if decay else 600.0)

    fst_keys = {"TMax": tmax, "DT": a.dt, "OutFileFmt": 1, "SttsTime": 100.0, "DT_Out": "default"}
    if decay:
        fst_keys.update({"CompInflow": 0, "CompAero": 0, "CompServo": 0})
    if a.platform == "hydrofmu":
        if not a.plugin.exists():
            sys.exit(f"deck.py: the plugin {a.plugin} is not built (cargo build --release -p hydrofmu-openfast)")
        fst_keys.update({"CompHydro": 0, "CompMooring": 4,
                         "MooringFile": quoted(orca_file(work, a.plugin.resolve()))})
    set_keys(fst, fst_keys)

    # waves: HydroDyn's and the plugin's
    if decay:
        hd_waves = {"WaveMod": 0}
        toml_waves = '[waves]\ntype = "still"\n'
    else:
        # HydroDyn rounds a regular wave's frequency to its IFFT grid 2π/WaveTMax: a whole
        # number of periods keeps T = 7.5 s exactly (the deck's 850 s gives 7.522 s)
        hd_waves = {"WaveMod": 1, "WaveHs": TABLE5["H"], "WaveTp": TABLE5["T"], "WaveDir": 0.0,
                    "WaveTMax": 120 * TABLE5["T"]}
        toml_waves = (f'[waves]\ntype = "regular"\nheight = {TABLE5["H"]}\nperiod = {TABLE5["T"]}\n'
                      'ramp = 0.0   # as HydroDyn, which has none\n')
    # second-order loads off in both (the paper's condition)
    hd_waves.update({"WvDiffQTF": "False", "WvSumQTF": "False", "DiffQTF": 0, "SumQTF": 0,
                     "MnDrift": 0, "NewmanApp": 0})
    set_keys(work / f"{DECK}_HydroDyn.dat", hd_waves)
    if a.platform == "hydrofmu":
        plugin_case(work, toml_waves)

    # no per-node blade outputs (the deck's 912 channels made a 321 MB .out for 800 s)
    set_keys(work / f"{DECK}_ElastoDyn.dat", {"BldNd_BladesOut": 0})
    if decay:
        ed = {"GenDOF": "False", "RotSpeed": 0.0, "PtfmSurge": 0.0, "PtfmHeave": 0.0, "PtfmPitch": 0.0}
        ed.update(DECAYS[a.case])
        set_keys(work / f"{DECK}_ElastoDyn.dat", ed)
    else:
        set_keys(work / f"{DECK}_AeroDyn15.dat", {"BldNd_BladesOut": 0})
        set_keys(a.out / "IEA-15-240-RWT" / "IEA-15-240-RWT_InflowFile.dat",
                 {"WindType": 1, "HWindSpeed": TABLE5["wind"], "RefHt": TABLE5["ref_height"],
                  "PLexp": TABLE5["shear"]})
        for p in (a.discon, a.discon_in):
            if not p.exists():
                sys.exit(f"deck.py: {p} not found (the rosco wheel: bash .ci/setup.sh)")
        discon_in = controller_input(work, a.discon_in.resolve())
        set_keys(work / f"{DECK}_ServoDyn.dat",
                 {"DLL_FileName": quoted(a.discon.resolve()), "DLL_InFile": quoted(discon_in)})
    if a.format == "v5":
        if a.platform != "hydrofmu" or not decay:
            sys.exit("deck.py: --format v5 is written for the decays with --platform hydrofmu only")
        to_v5(work, fst, tmax, a.dt, f"{DECK}_HydroFMU.dat", a.coupling)
    print(fst)


if __name__ == "__main__":
    main()
