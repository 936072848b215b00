//! A small wind turbine in the host (issue 13): a three-bladed rotor on the ground's shaft, its
//! blade-element momentum loads, the generator torque on the shaft, the wind, and the errors of
//! bad turbine input (each naming the file). References: the drivetrain's exact spin-down, the
//! steady rotor of `aero::Rotor` (the same BEM on fixed geometry), rotational symmetry.

mod common;

use hydrofmu_host::aero::blade_file::read_blade;
use hydrofmu_host::aero::{Rotor, SteadyWind, Wind, WindHistory};
use hydrofmu_host::case;
use hydrofmu_host::run::{build, run_in_memory};
use std::path::{Path, PathBuf};

fn dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("turbine")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A thin-airfoil polar: C_l = 2π sin α cos α, C_d = `cd`, C_m = 0, every 2°.
fn polar_text(cd: f64, lift: f64) -> String {
    let mut s = String::from("# test polar\nalpha_deg,cl,cd,cm\n");
    for k in -90..=90 {
        let a = (2 * k) as f64;
        let r = a.to_radians();
        s.push_str(&format!(
            "{a},{},{cd},0\n",
            lift * 2.0 * std::f64::consts::PI * r.sin() * r.cos()
        ));
    }
    s
}

/// Writes the blade (9 stations over 20 m, chord 1.5 → 0.8 m, twist 12° → 0°) and its polar.
fn write_blade(d: &Path, cd: f64, lift: f64) {
    std::fs::write(d.join("polar.csv"), polar_text(cd, lift)).unwrap();
    let mut b = String::from("span_m,curve_m,chord_m,twist_deg,airfoil\n");
    for k in 0..=8 {
        let f = k as f64 / 8.0;
        b.push_str(&format!(
            "{},0,{},{},polar.csv\n",
            20.0 * f,
            1.5 - 0.7 * f,
            12.0 * (1.0 - f)
        ));
    }
    std::fs::write(d.join("blade.csv"), b).unwrap();
}

/// The rotor (hub radius 1 m, tip 21 m, no cone or tilt) on a shaft held by the ground at 100 m,
/// in 8 m/s; J = 2e6 kg·m² about the shaft, a 5e4 kg·m² generator on a 10:1 gearbox.
const TURBINE: &str = r#"
[simulation]
duration = 5.0
dt = 0.02

[environment]
gravity = 9.81

[wind]
type = "steady"
speed = 8.0

[[bodies]]
name = "rotor"
mass = 3000.0
cg = [0.0, 0.0, 100.0]
inertia = [2e6, 1e6, 1e6]

[rotor]
body = "rotor"
nacelle = "ground"
apex = [0.0, 0.0, 100.0]
hub_radius = 1.0
tip_radius = 21.0
blade = "blade.csv"
speed = 30.0
generator_inertia = 5e4
gearbox_ratio = 10.0
"#;

fn load(d: &Path, text: &str) -> Result<case::LoadedCase, String> {
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    case::load(&path).map_err(|e| e.to_string())
}

/// The error of loading or building `text` in `d`, checked to name `file` and every needle.
fn check_error(d: &Path, text: &str, file: &Path, needles: &[&str]) {
    let msg = match load(d, text) {
        Err(e) => e,
        Ok(c) => match build(&c, d) {
            Err(e) => e,
            Ok(mut b) => b
                .integrate(1, |_, _| Ok(()))
                .expect_err("the case should be rejected"),
        },
    };
    assert!(
        msg.contains(&file.display().to_string()),
        "the message does not name {}: {msg}",
        file.display()
    );
    for n in needles {
        assert!(msg.contains(n), "missing {n:?} in: {msg}");
    }
}

/// The drivetrain alone (a polar without lift or drag: no aerodynamic torque): a constant
/// generator torque τ_g on the high-speed shaft of an N:1 gearbox spins the rotor down at
/// dΩ/dt = −N τ_g / (J + N² J_g) exactly, J_g the generator's inertia, and the outputs follow
/// (generator speed N Ω, electrical power η τ_g N Ω).
#[test]
fn test_turbine_drivetrain_spin_down_is_exact() {
    let d = dir("spin_down");
    write_blade(&d, 0.0, 0.0);
    let text = TURBINE.replace(
        "gearbox_ratio = 10.0",
        "gearbox_ratio = 10.0\ngenerator_torque = 2000.0\ngenerator_efficiency = 95.0",
    );
    let r = run_in_memory(&load(&d, &text).unwrap()).unwrap();
    let (t, w) = (r.column("time").unwrap(), r.column("rotor.speed").unwrap());
    let w0 = 30.0 * std::f64::consts::PI / 30.0;
    let rate = 10.0 * 2000.0 / (2e6 + 100.0 * 5e4);
    let k = t.len() - 1;
    let expected = w0 - rate * t[k];
    eprintln!("Ω({}) = {} rad/s, exact {expected}", t[k], w[k]);
    assert!(
        (w[k] - expected).abs() < 1e-9 * w0,
        "{} vs {expected}",
        w[k]
    );
    let (gs, gp, gt) = (
        r.column("generator.speed").unwrap(),
        r.column("generator.power").unwrap(),
        r.column("generator.torque").unwrap(),
    );
    assert!((gs[k] - 10.0 * w[k]).abs() < 1e-12 * gs[k] && (gt[k] - 2000.0).abs() < 1e-9);
    assert!((gp[k] - 0.95 * 2000.0 * 10.0 * w[k]).abs() < 1e-9 * gp[k]);
    assert!(r.column("rotor.thrust").unwrap().iter().all(|x| *x == 0.0));
}

/// The rotor at a held speed against the steady BEM of the same blade (`aero::Rotor`,
/// averaged over 36 azimuths) in uniform wind with no cone or tilt: every azimuth is alike, so
/// thrust and torque agree to round-off (1e-9), the three blades' root moments to the BEM root
/// finder's tolerance (1e-6; its φ to 1e-10 rad).
#[test]
fn test_turbine_rotor_loads_match_the_steady_rotor() {
    let d = dir("steady");
    write_blade(&d, 0.01, 1.0);
    let text = TURBINE.replace("speed = 30.0", "speed = 30.0\nfixed_speed = true");
    let r = run_in_memory(&load(&d, &text).unwrap()).unwrap();
    let last = |c: &str| *r.column(c).unwrap().last().unwrap();
    let (stations, polars) = read_blade(&d.join("blade.csv"), 20.0).unwrap();
    let rotor = Rotor {
        blades: 3,
        r_hub: 1.0,
        r_tip: 21.0,
        cone: 0.0,
        tilt: 0.0,
        stations,
        polars,
        options: Default::default(),
    };
    let omega = last("rotor.speed");
    let perf = rotor.performance(
        &SteadyWind {
            speed: 8.0,
            hub_height: 100.0,
            shear: 0.0,
        },
        omega,
        0.0,
        1.225,
        36,
    );
    eprintln!(
        "host thrust {} N, torque {} N·m; steady rotor {} N, {} N·m",
        last("rotor.thrust"),
        last("rotor.torque"),
        perf.thrust,
        perf.torque
    );
    assert!(
        (omega - std::f64::consts::PI).abs() < 1e-3,
        "held at 30 rpm: {omega}"
    );
    assert!((last("rotor.thrust") - perf.thrust).abs() < 1e-9 * perf.thrust);
    assert!((last("rotor.torque") - perf.torque).abs() < 1e-9 * perf.torque);
    assert!(perf.thrust > 0.0 && perf.torque > 0.0, "{perf:?}");
    let m: Vec<f64> = (1..=3)
        .map(|b| last(&format!("blade{b}.root_Moop")))
        .collect();
    assert!(
        m.iter().all(|x| (x - m[0]).abs() < 1e-6 * m[0].abs()) && m[0] > 0.0,
        "{m:?}"
    );
}

/// `[wind] type = "steps"`: each speed from its time on, the first before it; the shear law.
#[test]
fn test_turbine_wind_steps_and_shear() {
    let w = Wind {
        history: WindHistory::Steps(vec![0.0, 10.0, 20.0], vec![8.0, 10.0, 12.0]),
        reference_height: 100.0,
        shear: 0.2,
    };
    for (t, u) in [
        (-1.0, 8.0),
        (0.0, 8.0),
        (9.99, 8.0),
        (10.0, 10.0),
        (25.0, 12.0),
    ] {
        assert_eq!(w.reference_speed(t), u, "t = {t}");
    }
    let p = nalgebra::Vector3::new(0.0, 0.0, 50.0);
    assert!((w.at(12.0, &p).x - 10.0 * 0.5f64.powf(0.2)).abs() < 1e-12);
    assert_eq!(w.at(12.0, &nalgebra::Vector3::new(0.0, 0.0, -1.0)).x, 0.0);
}

#[test]
fn test_turbine_error_polar_out_of_order() {
    let d = dir("polar_order");
    write_blade(&d, 0.01, 1.0);
    std::fs::write(
        d.join("polar.csv"),
        "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n10,1,0.01,0\n5,0.5,0.01,0\n180,0,0.1,0\n",
    )
    .unwrap();
    check_error(
        &d,
        TURBINE,
        &d.join("polar.csv"),
        &["alpha must increase strictly"],
    );
}

#[test]
fn test_turbine_error_station_outside_the_blade() {
    let d = dir("outside");
    write_blade(&d, 0.01, 1.0);
    let b = std::fs::read_to_string(d.join("blade.csv"))
        .unwrap()
        .replace("\n20,", "\n25,");
    std::fs::write(d.join("blade.csv"), b).unwrap();
    check_error(
        &d,
        TURBINE,
        &d.join("blade.csv"),
        &["span_m = 25", "outside the blade", "20 m"],
    );
}

#[test]
fn test_turbine_error_missing_files_and_keys() {
    let d = dir("missing");
    let case = d.join("case.toml");
    check_error(
        &d,
        TURBINE,
        &case,
        &["[rotor] blade", "blade.csv", "file not found"],
    );
    write_blade(&d, 0.01, 1.0);
    check_error(
        &d,
        &TURBINE.replace("[wind]\ntype = \"steady\"\nspeed = 8.0\n", ""),
        &case,
        &["[rotor] needs a [wind]"],
    );
    check_error(
        &d,
        &TURBINE.replace(
            "hub_radius = 1.0",
            "hub_radius = 1.0\nhub_radius_typo = 2.0",
        ),
        &case,
        &["hub_radius_typo"],
    );
    check_error(
        &d,
        &TURBINE.replace("tip_radius = 21.0", "tip_radius = 0.5"),
        &case,
        &["[rotor] tip_radius = 0.5"],
    );
    // sizes refused before anything is allocated from them
    check_error(
        &d,
        &TURBINE.replace(
            "tip_radius = 21.0",
            "tip_radius = 21.0\nblades = 1000000000",
        ),
        &case,
        &["[rotor] blades = 1000000000", "1 to 20"],
    );
    check_error(
        &d,
        &TURBINE.replace(
            "tip_radius = 21.0",
            "tip_radius = 21.0\nrigid = false\nstructure = \"blade.csv\"\nblade_elements = \
             1000000000",
        ),
        &case,
        &["[rotor] blade_elements = 1000000000", "1 to 1000"],
    );
    check_error(
        &d,
        &format!(
            "{TURBINE}\n[controller]\nlibrary = \"nowhere/libdiscon.so\"\ninput = \"DISCON.IN\"\n"
        ),
        &case,
        &[
            "[controller] library",
            "nowhere/libdiscon.so",
            "file not found",
            "set-up",
        ],
    );
}

#[test]
fn test_turbine_error_library_that_does_not_load() {
    let d = dir("not_a_library");
    write_blade(&d, 0.01, 1.0);
    std::fs::write(d.join("libfake.so"), "not a shared library").unwrap();
    std::fs::write(d.join("DISCON.IN"), "1 ! Key - x\n").unwrap();
    check_error(
        &d,
        &format!("{TURBINE}\n[controller]\nlibrary = \"libfake.so\"\ninput = \"DISCON.IN\"\n"),
        &d.join("libfake.so"),
        &["cannot load the controller library"],
    );
}

/// ROSCO's own refusal of an input file (aviFAIL < 0) arrives with its message and the file.
#[test]
fn test_turbine_error_input_the_controller_rejects() {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fmpy_tests/.venv/site/rosco/lib/libdiscon.so");
    if !lib.is_file() {
        eprintln!(
            "ROSCO's libdiscon.so not in fmpy_tests/.venv/site (the README's set-up installs it): \
             skipped"
        );
        return;
    }
    let d = dir("rejected");
    write_blade(&d, 0.01, 1.0);
    std::fs::write(
        d.join("DISCON.IN"),
        "! a controller input without its keys\n0 ! LoggingLevel - none\n",
    )
    .unwrap();
    let text = format!(
        "{TURBINE}\n[controller]\nlibrary = \"{}\"\ninput = \"DISCON.IN\"\n",
        lib.display()
    );
    check_error(&d, &text, &lib, &["aviFAIL", "DISCON.IN", "ROSCO"]);
    // an override of a key the file does not have
    let text = format!("{text}overrides = {{ NoSuchKey = 1 }}\n");
    check_error(
        &d,
        &text,
        &d.join("DISCON.IN"),
        &["NoSuchKey", "is not a key"],
    );
}
