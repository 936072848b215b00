//! The IEA 15 MW turbine on the UMaine VolturnUS-S semi-submersible in one solve
//! (resources/cases/volturnus_iea15_*.toml, written by resources/turbines/volturnus.py from the
//! OpenFAST deck of IEA-15-240-RWT-UMaineSemi): the platform with our Capytaine coefficients
//! (resources/bem/volturnus.h5) and HydroDyn's quadratic drag, three 850 m chains of 50 ANCF
//! elements each with seabed contact and Morison drag, the flexible tower welded to the platform
//! at 15 m, nacelle and rotor on the low-speed shaft, BEM aerodynamics, ROSCO with its floating
//! feedback (Fl_Mode = 2).
//!
//! Runs in the test profile (opt-level 1): the decays 200–600 s, the regular-wave case 1000 s.

use hydrofmu::bem::BemData;
use hydrofmu_host::run::{build, run_in_memory, Recording};
use hydrofmu_verification::{edited_case as edited, fit_harmonic, rosco_installed, set_key as set};

/// The platform's CG z at reference (ElastoDyn PtfmCMzt): the reference point, the waterline
/// origin OpenFAST's PtfmSurge/PtfmHeave follow, is 14.4 m above it.
const CG_DEPTH: f64 = 14.4;

/// The platform reference point's (x, z) and the pitch (rad) of each row: p = r_cg + R (0,
/// 0, 14.4).
fn reference_point(r: &Recording) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let col = |n: &str| r.column(n).unwrap_or_else(|| panic!("no column {n}"));
    let (x, z, rx, ry, rz) = (
        col("platform.x"),
        col("platform.z"),
        col("platform.rx"),
        col("platform.ry"),
        col("platform.rz"),
    );
    let mut out = (Vec::new(), Vec::new(), ry.clone());
    for i in 0..x.len() {
        let q = hydrofmu_host::mbd::rotation::from_cardan_xyz([rx[i], ry[i], rz[i]]);
        let p = nalgebra::Vector3::new(x[i], 0.0, z[i])
            + q * nalgebra::Vector3::new(0.0, 0.0, CG_DEPTH);
        out.0.push(p.x);
        out.1.push(p.z);
    }
    out
}

/// Mean period (s) of `y` about `eq` from its upward crossings.
fn period(t: &[f64], y: &[f64], eq: f64) -> f64 {
    let mut c = Vec::new();
    for i in 1..y.len() {
        let (a, b) = (y[i - 1] - eq, y[i] - eq);
        if a < 0.0 && b >= 0.0 {
            c.push(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
        }
    }
    assert!(c.len() >= 3, "too few crossings ({}) for a period", c.len());
    (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
}

/// The natural frequencies of the VolturnUS-S definition report (Allen et al., NREL/TP-5000-76773,
/// 2020, table of platform natural frequencies, Hz to three decimals): surge 0.007, heave 0.049,
/// pitch 0.036 — held within 3 % or the table's rounding (±0.0005 Hz), whichever is larger.
fn within_report(f: f64, report: f64) -> bool {
    (f - report).abs() <= (0.03 * report).max(0.0005)
}

/// Free decays of the moored platform with the rotor parked (feathered, held), no wind, still
/// water, from offsets of 2 m (heave), 4° (pitch), 10 m (surge) off the moored equilibrium:
/// each natural frequency against the report. Measured: heave 20.48 s (0.04883 Hz vs 0.049,
/// −0.3 %), surge 136.2 s (0.00734 Hz vs 0.007, inside the table's rounding: 133–154 s). Pitch:
/// 28.82 s (0.0347 Hz, −3.6 %) misses, and the cause is shown: the reference deck's tower weighs
/// 1466.7 t, the report's (2020) 1263 t (reference README) — its higher centre of gravity lowers
/// the pitch restoring and raises the inertia. With the tower's mass per length scaled to the
/// report's tower, the pitch period is 27.82 s (0.0359 Hz, −0.2 %), inside the 3 %. (With the
/// deck's WAMIT coefficients: heave 20.64 s, surge 136.4 s, pitch 29.06 s / 28.05 s.)
#[test]
fn test_volturnus_decays_against_the_report() {
    let run = |name: &str, duration: f64, edit: &dyn Fn(String) -> String| {
        let c = edited(name, |t| edit(set(t, "duration", &format!("{duration}"))));
        run_in_memory(&c).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let heave = run("volturnus_iea15_decay_heave.toml", 200.0, &|t| t);
    let (t, z) = (
        heave.column("time").unwrap(),
        heave.column("platform.z").unwrap(),
    );
    let f_heave = 1.0 / period(&t, &z, z[0] - 2.0);
    let surge = run("volturnus_iea15_decay_surge.toml", 600.0, &|t| t);
    let (t, x) = (
        surge.column("time").unwrap(),
        surge.column("platform.x").unwrap(),
    );
    let f_surge = 1.0 / period(&t, &x, x[0] - 10.0);
    let pitch = run("volturnus_iea15_decay_pitch.toml", 300.0, &|t| t);
    let (t, ry) = (
        pitch.column("time").unwrap(),
        pitch.column("platform.ry").unwrap(),
    );
    let f_pitch = 1.0 / period(&t, &ry, ry[0] - 4f64.to_radians());
    // the report's lighter tower: every tower station's mass per length × 1263 / 1466.7
    let lighter = |text: String| {
        let mut in_tower = false;
        text.lines()
            .map(|l| {
                if l.starts_with("name = ") {
                    in_tower = l.starts_with("name = \"tower\"");
                }
                match (in_tower, l.find("mass_per_length = ")) {
                    (true, Some(i)) => {
                        let rest = &l[i + 18..];
                        let end = rest.find(',').unwrap();
                        let v: f64 = rest[..end].parse().unwrap();
                        format!(
                            "{}mass_per_length = {}{}",
                            &l[..i],
                            v * 1263.0 / 1466.7,
                            &rest[end..]
                        )
                    }
                    _ => l.to_string(),
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    let light = run("volturnus_iea15_decay_pitch.toml", 300.0, &lighter);
    let (t, ry) = (
        light.column("time").unwrap(),
        light.column("platform.ry").unwrap(),
    );
    let f_pitch_light = 1.0 / period(&t, &ry, ry[0] - 4f64.to_radians());
    for (what, f, report) in [
        ("heave", f_heave, 0.049),
        ("surge", f_surge, 0.007),
        ("pitch", f_pitch, 0.036),
        ("pitch, the report's 1263 t tower", f_pitch_light, 0.036),
    ] {
        eprintln!(
            "{what}: {f:.5} Hz ({:.2} s) vs the report's {report} Hz ({:+.1} %)",
            1.0 / f,
            100.0 * (f - report) / report
        );
    }
    assert!(within_report(f_heave, 0.049), "heave {f_heave} Hz");
    assert!(within_report(f_surge, 0.007), "surge {f_surge} Hz");
    assert!(
        within_report(f_pitch_light, 0.036),
        "pitch with the report's tower {f_pitch_light} Hz"
    );
    // the deck's heavier tower: the miss the module docs explain, and its direction
    assert!(
        f_pitch < f_pitch_light && !within_report(f_pitch, 0.036),
        "pitch {f_pitch} Hz with the deck's tower, {f_pitch_light} Hz with the report's"
    );
}

/// One row of Table V: (quantity, ours, HydroChrono, OpenFAST), each a (mean, amplitude) pair
/// in the quantity's unit.
type TableRow<'a> = (&'a str, (f64, f64), (f64, f64), (f64, f64));

/// The rows' means and amplitudes outside the range spanned by HydroChrono and OpenFAST widened by
/// 10 % of the larger of the two (each printed), named "<quantity> mean" or "<quantity> amplitude".
fn table_v_misses(rows: &[TableRow]) -> Vec<String> {
    let inside = |v: f64, a: f64, b: f64| {
        let w = 0.1 * a.abs().max(b.abs());
        v >= a.min(b) - w && v <= a.max(b) + w
    };
    let mut misses = Vec::new();
    for (what, ours, hc, of) in rows {
        for (k, name) in [(0, "mean"), (1, "amplitude")] {
            let pick = |p: &(f64, f64)| if k == 0 { p.0 } else { p.1 };
            let ok = inside(pick(ours), pick(hc), pick(of));
            eprintln!(
                "{what} {name}: {:.4} (HydroChrono {}, OpenFAST {}){}",
                pick(ours),
                pick(hc),
                pick(of),
                if ok {
                    ""
                } else {
                    "  ← outside the widened range"
                }
            );
            if !ok {
                misses.push(format!("{what} {name}"));
            }
        }
    }
    misses
}

/// Table V of the HydroChrono paper (values in the reference README: SEAHOWL–HydroChrono and
/// OpenFAST, mean M and amplitude A at the wave frequency): regular waves H 1.916 m, T 7.5 s,
/// steady wind 12 m/s at 150 m with shear 0.12, flexible tower and blades, ROSCO. Each quantity
/// must lie inside the range of the two codes widened by 10 % of the larger value. Motions are
/// those of the platform's reference point at the waterline (OpenFAST's PtfmSurge, PtfmHeave),
/// angles Cardan; tensions at the fairleads.
///
/// What the reference runs had, modelled here (the reference README's run of the deck): dt
/// 0.025 s; first-order potential flow only (no QTF drift); radiation memory by convolution over
/// HydroDyn's RdtnTMax = 60 s; HydroDyn's AddBQuad as the only viscous load (the deck has no
/// Morison members), as HydroDyn applies it: about the waterline reference point, on the
/// platform's own velocity (not relative to the water: `quadratic_drag_relative = false`);
/// MoorDyn's lines, 50 segments, BA/−ζ = −1, kbot/cbot, in still water
/// (WaterKin 0); ElastoDyn's platform, tower and RNA masses; ROSCO with the semi's DISCON.IN.
/// Ours differ in kind: our Capytaine coefficients for WAMIT's, corotational beams for
/// ElastoDyn's modes, ANCF cables for MoorDyn's lumped masses, BEM on the rigid-or-flexible
/// blades' sections without AeroDyn's tower shadow, dynamic inflow or unsteady aerodynamics.
///
/// Run: the case starts near its operating point (its initial offset from the moored
/// equilibrium) and is cut here to 1000 s, the statistics over the last 600 s (80 wave
/// periods) instead of the paper's 300 periods — with the case's full 3000 s, every mean and
/// amplitude over 750–3000 s and over 2500–3000 s agree to 0.1 % (rigid blades, WAMIT
/// coefficients: surge 16.668/16.670 m at the CG, pitch 3.5606/3.5607°).
///
/// Measured (our coefficients, flexible blades): surge 17.490 m / 0.2356 m, heave −0.485 m /
/// 0.0987 m, pitch 3.431° / 0.1506°, T1 3.741 / 0.0599 MN, T2 2.062 / 0.0321 MN, T3 2.058 /
/// 0.0322 MN; 7.560 rpm. Every entry inside its range except the mean pitch, 3.43° against
/// 2.981° (OpenFAST) and 3.073° (HydroChrono): the widened range ends at 3.380° (with the deck's
/// WAMIT coefficients 3.477°, their C55 1.6 % lower). The drag as HydroDyn applies it matters
/// for the amplitudes: the same matrix on the velocity relative to the water at the waterline
/// gives heave 0.122 m and T2, T3 0.037 MN, outside their ranges (the orbital velocity there,
/// 0.8 m/s, drives the platform through the drag).
///
/// The miss, taken apart (rigid blades, WAMIT coefficients, 400 s runs): it is not the
/// hydrostatics, the masses or the lines — the parked equilibrium
/// (`test_volturnus_static_pitch_of_the_overhang`) is the files' linear statics to 0.6 %, and
/// the fairlead tensions, which follow surge and the lines' vertical load, are inside their
/// ranges; nor a larger mean thrust — the surge mean is 2.5 % under OpenFAST's. What remains is
/// the wind's pitch moment per unit thrust, of which these parts were measured: the shear's
/// nodding moment +0.19° (shear 0: 3.37°), the skewed-wake correction −0.02°, flexible blades
/// −0.09°. What the two codes ran for their
/// rotor (AeroDyn's options, blade and tower dof, the controller's input) is not in the
/// reference folder, so the remaining 0.36–0.45° cannot be assigned further here. Held: the
/// miss stays under 20 % of OpenFAST's value, every other entry inside its range.
///
/// Then OpenFAST itself was run on this deck (`tests/openfast_coupling.py --full`, OpenFAST
/// v3.5.5, ROSCO 2.10.6, the last 300 wave periods of 2550 s): with its own HydroDyn + MoorDyn
/// the mean pitch is 3.535°, with HydroFMU's plugin 3.508° — outside Table V's widened range
/// just as ours. The paper's OpenFAST column (2.981°) came from another revision of the deck or
/// the code; against OpenFAST on the reference deck ours is 0.10° (2.9 %) lower, the other means
/// within 0.30 m of surge, 0.021 m of heave and 1 % of a tension, every amplitude within 3 %
/// (README, "OpenFAST with HydroFMU's platform loads").
#[test]
fn test_volturnus_table_v() {
    let test = "test_volturnus_table_v";
    if !rosco_installed(test) {
        return;
    }
    let c = edited("volturnus_iea15_regular.toml", |t| {
        set(t, "duration", "1000.0")
    });
    let r = run_in_memory(&c).unwrap();
    let t = r.column("time").unwrap();
    let from = t.iter().position(|&v| v >= 400.0).unwrap();
    let omega = 2.0 * std::f64::consts::PI / 7.5;
    let stats = |y: &[f64]| {
        let (tt, yy) = (&t[from..], &y[from..]);
        let mean = yy.iter().sum::<f64>() / yy.len() as f64;
        (mean, fit_harmonic(tt, yy, omega).0)
    };
    let (x, z, ry) = reference_point(&r);
    let deg = 180.0 / std::f64::consts::PI;
    let tension = |k: usize| {
        r.column(&format!("line{k}.tension_b"))
            .unwrap()
            .iter()
            .map(|v| v * 1e-6)
            .collect::<Vec<f64>>()
    };
    // (quantity, ours, HydroChrono, OpenFAST)
    let rows: Vec<TableRow> = vec![
        ("surge (m)", stats(&x), (17.806, 0.231), (17.946, 0.233)),
        ("heave (m)", stats(&z), (-0.443, 0.098), (-0.465, 0.098)),
        (
            "pitch (deg)",
            stats(&ry.iter().map(|v| v * deg).collect::<Vec<f64>>()),
            (3.073, 0.142),
            (2.981, 0.147),
        ),
        (
            "T1 (MN)",
            stats(&tension(1)),
            (3.852, 0.068),
            (3.775, 0.058),
        ),
        (
            "T2 (MN)",
            stats(&tension(2)),
            (2.050, 0.032),
            (2.061, 0.030),
        ),
        (
            "T3 (MN)",
            stats(&tension(3)),
            (2.040, 0.031),
            (2.051, 0.031),
        ),
    ];
    let misses = table_v_misses(&rows);
    for col in [
        "rotor.rpm",
        "generator.power",
        "rotor.thrust",
        "blade.pitch",
    ] {
        eprintln!("{col}: mean {:.4}", stats(&r.column(col).unwrap()).0);
    }
    let pitch_mean = rows[2].1 .0;
    assert!(
        misses.iter().all(|m| m == "pitch (deg) mean"),
        "outside Table V's widened ranges: {misses:?}"
    );
    assert!(
        (pitch_mean - 2.981).abs() < 0.2 * 2.981,
        "mean pitch {pitch_mean}°"
    );
}

/// The parked platform's static pitch against the files' linear statics: the rotor–nacelle
/// assembly hangs upwind of the tower (nacelle CM 4.9 m, rotor apex 12.0 m, blades further by the
/// precone), a moment M = g Σ m x about the waterline origin, held by
/// K55 = C55 (the coefficient file, buoyancy about the origin) − g Σ m z (every mass: platform,
/// tower elements, nacelle, rotor) + Σ (x F_x + z F_z) (the lines' pull F at each fairlead
/// turning with the platform; the lines' own elastic pitch stiffness, small for these
/// catenaries, left out): θ = M / K55 within 2 %, the masses where they are (the tower bends
/// under the overhang: its top 0.2 m further upwind, 3 % more moment). Measured:
/// −1.505° vs −1.514° (0.6 %: about the lines' elastic part; with the deck's WAMIT
/// coefficients −1.526° vs −1.535°).
#[test]
fn test_volturnus_static_pitch_of_the_overhang() {
    let c = edited("volturnus_iea15_decay_pitch.toml", |t| {
        set(
            set(t, "duration", "0.025"),
            "initial_offset",
            "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        )
    });
    let dir =
        std::env::temp_dir().join(format!("hydrofmu-volturnus-static-{}", std::process::id()));
    let built = build(&c, &dir).unwrap();
    let sys = &built.system;
    let g = 9.81;
    let bem_path = c.resolve_file(&c.case.hydro.as_ref().unwrap().bem).unwrap();
    let bem = BemData::read(&bem_path)
        .unwrap()
        .with_density(1025.0)
        .unwrap();
    let c55 = bem.bodies[0].k_hs[(4, 4)];
    // the masses where they are in the platform's frame, carried back to its reference pose
    // (x_ref = R_pᵀ (x − r_p) + c_p): the bodies' CGs and the tower elements' mid-points, with
    // the tower's bending under the overhang (its top 0.2 m upwind: 2.6 % of the moment)
    let p = &sys.bodies[0];
    let back = |x: nalgebra::Vector3<f64>| p.pose.q.inverse() * (x - p.pose.r) + p.equilibrium;
    let (mut m_x, mut m_z) = (0.0, 0.0);
    for b in &sys.bodies {
        let c = back(b.pose.r);
        m_x += b.mass * c.x;
        m_z += b.mass * c.z;
    }
    for beam in &sys.beams {
        for (k, e) in beam.elements.iter().enumerate() {
            let (a, b) = (back(beam.x[k]), back(beam.x[k + 1]));
            let m = e.section.mass_per_length * (b - a).norm();
            m_x += m * 0.5 * (a.x + b.x);
            m_z += m * 0.5 * (a.z + b.z);
        }
    }
    // the lines' pull on the platform at each fairlead (end B), about the platform's reference
    // point
    let origin = p.pose.r + p.pose.q * nalgebra::Vector3::new(0.0, 0.0, CG_DEPTH);
    let mut k_lines = 0.0;
    for (k, cable) in sys.cables.iter().enumerate() {
        let f = sys.joint_force_on_a(built.n_user_joints() + 2 * k + 1);
        let r = nalgebra::Vector3::from(cable.node_position(cable.n_nodes() - 1)) - origin;
        // the pin holds the node with f; the platform is pulled with −f
        k_lines += r.x * -f[0] + r.z * -f[2];
    }
    let k55 = c55 - g * m_z + k_lines;
    let theta = g * m_x / k55;
    let ours = p.pose.coordinates()[4];
    eprintln!(
        "parked static pitch {:.4}° vs M/K55 {:.4}° (M = {:.4e} N m; K55 = C55 {c55:.4e} − g Σ m z \
         {:.4e} + lines {k_lines:.4e} = {k55:.4e} N m/rad)",
        ours.to_degrees(),
        theta.to_degrees(),
        g * m_x,
        -g * m_z
    );
    assert!(
        (ours - theta).abs() < 0.02 * theta.abs(),
        "{ours} vs {theta}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The regular-wave case with `[hydro] coupling = "fmu"` against the direct coupling: the host
/// packages an FMU of the coefficients as the direct coupling uses them (moved to the CG, K(t) on
/// the run's step, written as BEMIO beside it), sets the quadratic drag as FMU parameters about
/// the waterline point, and reads `body[1].force_viscous` and the drag's damping through
/// `fmi2GetDirectionalDerivative`. 90 s (the 60 s wave ramp and two periods of full waves),
/// rigid blades (the coupling sees only the platform), Newton to 1e-12 so the two Newton paths
/// (their iteration matrices differ in rounding) end on the same answer:
/// - with the rotor at a held speed and pitch (no controller): the translations within 1e-9 of
///   their largest range (surge), the rotations of theirs (pitch); measured 3e-11 and 6e-11,
///   2e-11 and 1e-12 with flexible blades over 100 s;
/// - with ROSCO: within 1e-6 (measured 4e-9; 2e-8 with flexible blades). ROSCO's `avrSWAP` is
///   single precision: a difference of 1e-12 in the signals it reads now and then rounds to another
///   f32 (a step of 6e-8 relative), and the controller's answer moves by that step.
#[test]
fn test_volturnus_fmu_coupling_equals_direct() {
    let test = "test_volturnus_fmu_coupling_equals_direct";
    let base = |t: String| {
        set(
            set(set(t, "duration", "90.0"), "tolerance", "1e-12"),
            "rigid",
            "true",
        )
    };
    let held = |t: String| {
        let (i, j) = (t.find("[controller]").unwrap(), t.find("[output]").unwrap());
        let t = format!("{}{}", &t[..i], &t[j..]);
        t.replacen("\npitch = ", "\nfixed_speed = true\npitch = ", 1)
    };
    let fmu = |t: String| t.replacen("[hydro]\n", "[hydro]\ncoupling = \"fmu\"\n", 1);
    let platform = |r: &Recording| -> Vec<Vec<f64>> {
        ["x", "y", "z", "rx", "ry", "rz"]
            .iter()
            .map(|k| r.column(&format!("platform.{k}")).unwrap())
            .collect()
    };
    // the largest difference of the translations (rotations) over the largest range of the
    // translations (rotations): the amplitude of the motion, surge and pitch here
    let worst = |a: &Recording, b: &Recording| {
        let (pa, pb) = (platform(a), platform(b));
        let mut w: f64 = 0.0;
        for (what, group) in [("translations", 0..3), ("rotations", 3..6)] {
            let (mut d, mut range): (f64, f64) = (0.0, 0.0);
            for k in group {
                let x = &pa[k];
                assert_eq!(x.len(), pb[k].len());
                range = range.max(
                    x.iter().cloned().fold(f64::MIN, f64::max)
                        - x.iter().cloned().fold(f64::MAX, f64::min),
                );
                d = d.max(
                    x.iter()
                        .zip(&pb[k])
                        .map(|(p, q)| (p - q).abs())
                        .fold(0.0, f64::max),
                );
            }
            eprintln!("  {what}: difference {d:.3e}, range {range:.3e}");
            w = w.max(d / range);
        }
        w
    };
    let direct = run_in_memory(&edited("volturnus_iea15_regular.toml", |t| held(base(t)))).unwrap();
    let via_fmu = run_in_memory(&edited("volturnus_iea15_regular.toml", |t| {
        fmu(held(base(t)))
    }))
    .unwrap();
    assert!(
        via_fmu
            .columns
            .iter()
            .any(|c| c.starts_with("platform.F_visc")),
        "the FMU's viscous force is recorded: {:?}",
        via_fmu.columns
    );
    let w = worst(&direct, &via_fmu);
    eprintln!("held rotor: largest platform difference / range {w:.3e}");
    assert!(
        w <= 1e-9,
        "FMU vs direct coupling, held rotor: {w:e} of the range"
    );
    if !rosco_installed(test) {
        return;
    }
    let direct = run_in_memory(&edited("volturnus_iea15_regular.toml", base)).unwrap();
    let via_fmu = run_in_memory(&edited("volturnus_iea15_regular.toml", |t| fmu(base(t)))).unwrap();
    let w = worst(&direct, &via_fmu);
    eprintln!("ROSCO: largest platform difference / range {w:.3e}");
    assert!(
        w <= 1e-6,
        "FMU vs direct coupling with ROSCO: {w:e} of the range"
    );
}
