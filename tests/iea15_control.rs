//! ROSCO (the `rosco` 2.10.6 wheel's `libdiscon.so`, installed by the set-up) in-process through
//! `hydrofmu_host::control::Discon`, closing the loop on the IEA 15 MW rotor of
//! tests/iea15_rotor.rs with the wheel's `DISCON.IN` of the UMaine semi (TSR tracking with the
//! wind-speed estimator, constant torque above rated; the reference deck's DISCON.IN is older
//! than this ROSCO and is refused by it):
//!
//! - the drivetrain J Ω̇ = Q_aero(U, Ω, β) − Q_gen (direct drive, J = WE_Jtot of the DISCON.IN,
//!   3.1246e8 kg·m²), the aerodynamic torque from this project's BEM of the rotor (a C_Q table
//!   over TSR and pitch computed once, bilinear between its points), the pitch and torque
//!   demands applied as they come (ideal actuators), steady uniform wind, fixed base;
//! - above rated (12 m/s): the rotor settles at 7.56 rpm (VS_RefSpd 0.79168 rad/s) and the
//!   electrical power at 15 MW (VS_RtPwr), 0.5 % (the averages of the last 60 s of 400 s);
//! - below rated (8 m/s): the rotor runs at the DISCON.IN's optimal tip-speed ratio 9 (1 %), and
//!   its generator torque is the k ω² law of VS_Rgn2K within 10 % (ROSCO tracks the TSR here,
//!   VS_ControlMode = 2, so the torque is our rotor's aerodynamic torque at TSR 9, which k ω²
//!   gives with the toolbox's C_P);
//! - a missing library, a file that is no library, an input file the controller rejects
//!   (aviFAIL < 0 and its message): errors naming the file.

use hydrofmu_host::aero::aerodyn_files::{read_airfoil, read_blade, read_main};
use hydrofmu_host::aero::{BemOptions, BladeStation, Rotor, SteadyWind};
use hydrofmu_host::control::{Discon, Measurements};
use hydrofmu_verification::reference_dir;
use std::path::{Path, PathBuf};

/// The rosco wheel's site-packages folder in the project's venv (its `rosco/lib/libdiscon.so`
/// and its example decks), or None with a one-line note.
fn rosco_site() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let site = std::fs::read_dir(root.join("fmpy_tests/.venv/lib"))
        .ok()
        .and_then(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.path().join("site-packages"))
                .find(|p| p.join("rosco/lib/libdiscon.so").is_file())
        });
    if site.is_none() {
        eprintln!(
            "ROSCO's libdiscon.so not found in fmpy_tests/.venv (the README's set-up installs the \
             rosco wheel): skipped"
        );
    }
    site
}

/// The wheel's DISCON.IN of the IEA 15 MW on the UMaine semi (ROSCO 2.10.6's inputs; the
/// reference deck's older one lacks keys this version needs).
fn discon_in(site: &Path) -> PathBuf {
    site.join(
        "Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-UMaineSemi/\
         IEA-15-240-RWT-UMaineSemi_DISCON.IN",
    )
}

/// A number of the DISCON.IN ("value ! key - description").
fn discon_value(path: &Path, key: &str) -> f64 {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .find_map(|l| {
            let (v, rest) = l.split_once('!')?;
            (rest.split_whitespace().next()? == key).then(|| v.trim().parse().unwrap())
        })
        .unwrap_or_else(|| panic!("{key} not in {}", path.display()))
}

fn rotor(deck: &Path) -> Rotor {
    let main =
        read_main(&deck.join("IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_AeroDyn15.dat"))
            .unwrap();
    let polars = main
        .airfoil_files
        .iter()
        .map(|p| read_airfoil(p).unwrap())
        .collect();
    let stations = read_blade(&main.blade_files[0])
        .unwrap()
        .iter()
        .map(|n| BladeStation {
            span: n.span,
            curve: n.curve,
            chord: n.chord,
            twist: n.twist,
            airfoil: n.airfoil,
        })
        .collect();
    Rotor {
        blades: 3,
        r_hub: 3.97,
        r_tip: 120.97,
        cone: 4f64.to_radians(),
        tilt: 6f64.to_radians(),
        stations,
        polars,
        options: BemOptions::default(),
    }
}

/// C_Q(TSR, pitch) of the rotor on a grid, bilinear between points.
struct CqTable {
    tsr: Vec<f64>,
    pitch: Vec<f64>,
    cq: Vec<Vec<f64>>,
}

impl CqTable {
    fn new(rotor: &Rotor, rho: f64) -> CqTable {
        let tsr: Vec<f64> = (0..=48).map(|i| 2.0 + 0.25 * i as f64).collect();
        let pitch: Vec<f64> = (0..=64)
            .map(|j| (-2.0 + 0.5 * j as f64).to_radians())
            .collect();
        let wind = SteadyWind {
            speed: 10.0,
            hub_height: 150.0,
            shear: 0.0,
        };
        let cq = tsr
            .iter()
            .map(|&t| {
                pitch
                    .iter()
                    .map(|&b| {
                        rotor
                            .performance(&wind, t * 10.0 / rotor.r_tip, b, rho, 1)
                            .cq
                    })
                    .collect()
            })
            .collect();
        CqTable { tsr, pitch, cq }
    }

    fn at(&self, tsr: f64, pitch: f64) -> f64 {
        let locate = |v: &[f64], x: f64| {
            let i = v.partition_point(|&y| y <= x).clamp(1, v.len() - 1) - 1;
            (i, ((x - v[i]) / (v[i + 1] - v[i])).clamp(0.0, 1.0))
        };
        let (i, fi) = locate(&self.tsr, tsr);
        let (j, fj) = locate(&self.pitch, pitch);
        let c = &self.cq;
        (1.0 - fi) * ((1.0 - fj) * c[i][j] + fj * c[i][j + 1])
            + fi * ((1.0 - fj) * c[i + 1][j] + fj * c[i + 1][j + 1])
    }
}

/// The DISCON.IN's values the loop and the checks use.
struct Settings {
    input: PathBuf,
    inertia: f64,
    efficiency: f64,
    rated_speed: f64,
    rated_power: f64,
    tsr: f64,
    k: f64,
}

impl Settings {
    fn read(input: PathBuf) -> Settings {
        let v = |k: &str| discon_value(&input, k);
        Settings {
            inertia: v("WE_Jtot"),
            efficiency: v("VS_GenEff") / 100.0,
            rated_speed: v("VS_RefSpd"),
            rated_power: v("VS_RtPwr"),
            tsr: v("VS_TSRopt"),
            k: v("VS_Rgn2K"),
            input,
        }
    }
}

/// The closed loop for `duration` s at wind speed `u`; returns (time, Ω, generator torque,
/// electrical power, pitch) per step.
fn closed_loop(
    lib: &Path,
    s: &Settings,
    table: &CqTable,
    rotor: &Rotor,
    u: f64,
    duration: f64,
    tag: &str,
) -> Vec<[f64; 5]> {
    let (rho, dt) = (1.225, 0.025);
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("iea15_control_{tag}.RO"));
    let mut c = Discon::load(lib, &s.input, &out).unwrap();
    let rr = rotor.r_tip * rotor.cone.cos();
    let area = std::f64::consts::PI * rr * rr;
    let (mut omega, mut pitch, mut torque) =
        ((s.tsr * u / rotor.r_tip).min(s.rated_speed), 0.0f64, 0.0f64);
    let mut rec = Vec::new();
    let n = (duration / dt) as usize;
    for k in 0..=n {
        let t = k as f64 * dt;
        let q_aero = 0.5 * rho * u * u * area * rr * table.at(omega * rotor.r_tip / u, pitch);
        let m = Measurements {
            time: t,
            dt,
            pitch: [pitch; 3],
            blades: 3,
            rotor_speed: omega,
            generator_speed: omega,
            generator_torque: torque,
            shaft_power: q_aero * omega,
            electrical_power: torque * omega * s.efficiency,
            wind_speed: u,
            nacelle_angular_acceleration: 0.0,
            tower_top_acceleration: [0.0; 2],
        };
        let d = c.step(&m).unwrap();
        pitch = d.pitch;
        torque = d.generator_torque;
        rec.push([t, omega, torque, torque * omega * s.efficiency, pitch]);
        omega += dt * (q_aero - torque) / s.inertia;
    }
    c.finish(&Measurements {
        time: duration,
        dt,
        blades: 3,
        ..Default::default()
    })
    .unwrap();
    rec
}

fn mean(rec: &[[f64; 5]], from: f64, k: usize) -> f64 {
    let v: Vec<f64> = rec.iter().filter(|r| r[0] >= from).map(|r| r[k]).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn test_iea15_rosco_closed_loop_above_and_below_rated() {
    let Some(r) = reference_dir("test_iea15_rosco_closed_loop_above_and_below_rated") else {
        return;
    };
    let Some(site) = rosco_site() else { return };
    let lib = site.join("rosco/lib/libdiscon.so");
    let s = Settings::read(discon_in(&site));
    let rotor = rotor(&r.join("fowt/iea15_volturnus/OpenFAST"));
    let table = CqTable::new(&rotor, 1.225);
    // above rated
    let rec = closed_loop(&lib, &s, &table, &rotor, 12.0, 400.0, "12");
    let (w, p, b) = (
        mean(&rec, 340.0, 1),
        mean(&rec, 340.0, 3),
        mean(&rec, 340.0, 4),
    );
    eprintln!(
        "12 m/s: rotor speed {:.4} rpm (VS_RefSpd {:.4}), electrical power {:.4} MW (VS_RtPwr {}), \
         pitch {:.3}°",
        w * 30.0 / std::f64::consts::PI,
        s.rated_speed * 30.0 / std::f64::consts::PI,
        p / 1e6,
        s.rated_power / 1e6,
        b.to_degrees()
    );
    assert!(
        (w - s.rated_speed).abs() < 5e-3 * s.rated_speed
            && (p - s.rated_power).abs() < 5e-3 * s.rated_power,
        "{w} rad/s, {p} W"
    );
    assert!(b > 0.0, "above rated the blades pitch: {b}");
    // below rated
    let u = 8.0;
    let rec = closed_loop(&lib, &s, &table, &rotor, u, 400.0, "8");
    let (w, q) = (mean(&rec, 340.0, 1), mean(&rec, 340.0, 2));
    let tsr = w * rotor.r_tip / u;
    let kw2 = s.k * w * w;
    eprintln!(
        "8 m/s: rotor speed {:.4} rpm, TSR {tsr:.3} (VS_TSRopt {}), generator torque {:.4} MN·m vs \
         VS_Rgn2K ω² {:.4} MN·m ({:+.2} %)",
        w * 30.0 / std::f64::consts::PI,
        s.tsr,
        q / 1e6,
        kw2 / 1e6,
        100.0 * (q - kw2) / kw2
    );
    assert!((tsr - s.tsr).abs() < 0.01 * s.tsr, "TSR {tsr}");
    assert!((q - kw2).abs() < 0.1 * kw2, "torque {q} vs {kw2}");
}

#[test]
fn test_iea15_rosco_errors() {
    let Some(site) = rosco_site() else { return };
    let lib = site.join("rosco/lib/libdiscon.so");
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let input = discon_in(&site);
    let e = Discon::load(&tmp.join("no_such_libdiscon.so"), &input, &tmp.join("x.RO"))
        .err()
        .unwrap();
    assert!(
        e.contains("no_such_libdiscon.so") && e.contains("does not exist"),
        "{e}"
    );
    let not_a_lib = tmp.join("not_a_library.so");
    std::fs::write(&not_a_lib, "text").unwrap();
    let e = Discon::load(&not_a_lib, &input, &tmp.join("x.RO"))
        .err()
        .unwrap();
    assert!(
        e.contains("not_a_library.so") && e.contains("cannot load"),
        "{e}"
    );
    // an input file the controller rejects: aviFAIL < 0 with its message
    let bad = tmp.join("bad_DISCON.IN");
    std::fs::write(&bad, "! not a ROSCO input\n").unwrap();
    let mut c = Discon::load(&lib, &bad, &tmp.join("bad.RO")).unwrap();
    let e = c
        .step(&Measurements {
            dt: 0.025,
            blades: 3,
            ..Default::default()
        })
        .err()
        .unwrap();
    eprintln!("{e}");
    assert!(e.contains("aviFAIL") && e.contains("bad_DISCON.IN"), "{e}");
}
