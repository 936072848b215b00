//! The joint-coordinate Newton step (host/src/mbd/reduced.rs) against the full saddle-point
//! solve, on the project's own cases: the same generalized-α equations, so every output column
//! — positions, velocities, hydro forces, PTO power and the joint reactions recovered from the
//! multipliers — must agree to the Newton tolerance (1e-10 m on positions; the two paths may
//! stop after different numbers of iterates in a step, as each starts from the extrapolated
//! acceleration). Bound: 1e-7 of the peak of each quantity (a wrong projection or a wrong
//! multiplier formula shows up at 1e-3 or worse).

use hydrofmu_host::case::LoadedCase;
use hydrofmu_host::run::build;
use hydrofmu_verification::load_edited_case;

/// Columns and rows of a run, with the joint-coordinate path allowed or not; also whether it
/// was used.
fn run(case: &LoadedCase, joint_coordinates: bool) -> (Vec<String>, Vec<Vec<f64>>, bool) {
    let dir = std::env::temp_dir().join(format!("hydrofmu-jc-{}", std::process::id()));
    let mut built = build(case, &dir).unwrap();
    built.system.joint_coordinates = joint_coordinates;
    let mut rows = Vec::new();
    built
        .integrate(1, |r, _| {
            rows.push(r.to_vec());
            Ok(())
        })
        .unwrap();
    let used = built.system.uses_joint_coordinates();
    (built.columns.clone(), rows, used)
}

/// The quantity a column belongs to: `<b>.F_rad[k]` → `<b>.F_rad`, the pose and twist columns
/// of a body → `<b>.pose` / `<b>.twist`, a joint's six reaction columns → `<j>.reaction`.
fn quantity(name: &str) -> String {
    let (obj, q) = name.split_once('.').unwrap_or(("", name));
    let q = q.split('[').next().unwrap_or(q);
    let kind = match q {
        "x" | "y" | "z" | "rx" | "ry" | "rz" => "pose",
        "vx" | "vy" | "vz" | "wx" | "wy" | "wz" => "twist",
        "Fx" | "Fy" | "Fz" | "Mx" | "My" | "Mz" => "reaction",
        other => other,
    };
    format!("{obj}.{kind}")
}

/// max over columns of max_t |a − b| / scale, scale = the largest |a| over all columns of the
/// same quantity (a pitch moment that stays at round-off is measured against the body's heave
/// force), at least `floor`; with the worst column's name.
fn worst_relative(columns: &[String], a: &[Vec<f64>], b: &[Vec<f64>], floor: f64) -> (f64, String) {
    assert_eq!(a.len(), b.len());
    let peak = |j: usize| a.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
    let mut worst = (0.0f64, String::new());
    for (j, name) in columns.iter().enumerate() {
        let q = quantity(name);
        let scale = (0..columns.len())
            .filter(|&k| quantity(&columns[k]) == q)
            .map(peak)
            .fold(floor, f64::max);
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x[j] - y[j]).abs())
            .fold(0.0, f64::max)
            / scale;
        if d > worst.0 {
            worst = (d, name.clone());
        }
    }
    worst
}

/// The sphere on its heave joint (1 coordinate, 5 multipliers): the joint-coordinate step is
/// taken, and the run equals the full solve.
#[test]
fn test_joint_coordinates_sphere_decay_equals_full_solve() {
    let case = load_edited_case("sphere_decay.toml", |t| {
        t.replace(
            "../bem/",
            &format!("{}/resources/bem/", env!("CARGO_MANIFEST_DIR")),
        )
    });
    let (cols, fast, used) = run(&case, true);
    let (_, full, used_full) = run(&case, false);
    assert!(used && !used_full);
    // the reaction moments and lateral forces stay at round-off (≈ 1e-11 N): floor 1 N
    let (w, name) = worst_relative(&cols, &fast, &full, 1.0);
    eprintln!("sphere decay, joint coordinates vs full solve: worst {w:.3e} of the peak ({name})");
    assert!(w < 1e-7, "{name}: {w}");
    // the decay really moved: heave from −1 m (CG) through the equilibrium at −2 m
    let z = cols.iter().position(|c| c == "sphere.z").unwrap();
    assert!(fast.iter().any(|r| r[z] < -2.5));
}

/// RM3 in regular waves with its PTO: the spar on a heave joint to the ground and the float on
/// a heave joint to the spar (2 coordinates, 10 multipliers, a lever arm that changes every
/// step): the same run as the full solve, PTO power and both joints' reactions included.
#[test]
fn test_joint_coordinates_rm3_regular_equals_full_solve() {
    let case = load_edited_case("rm3_regular.toml", |t| {
        t.replace(
            "../bem/",
            &format!("{}/resources/bem/", env!("CARGO_MANIFEST_DIR")),
        )
        .replace("duration = ", "duration = 20.0\n#")
    });
    let (cols, fast, used) = run(&case, true);
    let (_, full, _) = run(&case, false);
    assert!(used);
    // motion, hydro forces and PTO: round-off
    let reaction = |c: &str| c.starts_with("spar_heave.") || c.starts_with("float_slide.");
    let keep: Vec<usize> = (0..cols.len()).filter(|&j| !reaction(&cols[j])).collect();
    let pick = |rows: &[Vec<f64>], idx: &[usize]| {
        rows.iter()
            .map(|r| idx.iter().map(|&j| r[j]).collect())
            .collect::<Vec<Vec<f64>>>()
    };
    let names: Vec<String> = keep.iter().map(|&j| cols[j].clone()).collect();
    let (w, name) = worst_relative(&names, &pick(&fast, &keep), &pick(&full, &keep), 1.0);
    eprintln!(
        "RM3 regular wave, joint coordinates vs full solve: worst {w:.3e} of the peak ({name})"
    );
    assert!(w < 1e-7, "{name}: {w}");
    // joint reactions: the full solve's multipliers carry the error of its last Newton update
    // (the lever arm of the float-on-spar joint moves with it): 4.4e-8 of the peak (spar_heave.My)
    // with two iterates per step; here they come from the exact first block row of the
    // converged step. Bound 1e-6 of the peak.
    let react: Vec<usize> = (0..cols.len()).filter(|&j| reaction(&cols[j])).collect();
    let names: Vec<String> = react.iter().map(|&j| cols[j].clone()).collect();
    let (w, name) = worst_relative(&names, &pick(&fast, &react), &pick(&full, &react), 1.0);
    eprintln!("RM3 regular wave, joint reactions: worst {w:.3e} of the peak ({name})");
    assert!(w < 1e-6, "{name}: {w}");
    let p = cols.iter().position(|c| c.ends_with(".power")).unwrap();
    assert!(
        fast.iter().any(|r| r[p].abs() > 1e3),
        "the PTO absorbs power"
    );
}

/// The OSWEC flap on its hinge rotates: Φ_q changes along the motion, so the full solve is kept.
#[test]
fn test_joint_coordinates_not_used_for_a_hinge() {
    let case = load_edited_case("oswec_decay.toml", |t| {
        t.replace(
            "../bem/",
            &format!("{}/resources/bem/", env!("CARGO_MANIFEST_DIR")),
        )
        .replace("duration = ", "duration = 0.5\n#")
    });
    let (_, rows, used) = run(&case, true);
    assert!(!used);
    assert!(rows.len() > 10);
}

/// A pose pushed off the joint (1e-6 m sideways, far past the 1e-10 tolerance) is not left to
/// drift: the joint-coordinate step sees |Φ| > tolerance and that step takes the full solve,
/// which puts the body back on the joint; the next steps run in joint coordinates again.
#[test]
fn test_joint_coordinates_fall_back_when_off_the_joint() {
    let case = load_edited_case("sphere_decay.toml", |t| {
        t.replace(
            "../bem/",
            &format!("{}/resources/bem/", env!("CARGO_MANIFEST_DIR")),
        )
    });
    let dir = std::env::temp_dir().join(format!("hydrofmu-jc-{}", std::process::id()));
    let mut built = build(&case, &dir).unwrap();
    let dt = built.dt;
    let sys = &mut built.system;
    sys.initialize(0.0).unwrap();
    for _ in 0..10 {
        sys.commit_hydro(dt).unwrap();
        sys.step(dt).unwrap();
    }
    assert!(sys.uses_joint_coordinates());
    sys.bodies[0].pose.r.x += 1e-6;
    assert!(sys.constraint_error() > 9e-7);
    sys.commit_hydro(dt).unwrap();
    let rep = sys.step(dt).unwrap();
    let after = sys.constraint_error();
    eprintln!(
        "after the fallback step: |Φ| = {after:.3e} ({} iterations)",
        rep.iterations
    );
    assert!(after <= 1e-10, "{after}");
    for _ in 0..10 {
        sys.commit_hydro(dt).unwrap();
        sys.step(dt).unwrap();
        assert!(sys.constraint_error() <= 1e-10);
    }
}
