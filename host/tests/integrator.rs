//! The generalized-α integrator on the index-3 DAE (paper eq. 6) against analytic solutions:
//! second-order convergence on an undamped oscillator, a pendulum on a revolute joint that keeps
//! its constraint and its energy, and fixed bodies that stay fixed.

use hydrofmu_host::mbd::{Joint, JointType, Load, Pto, PtoLaw, PtoLoad, RigidBody, System};
use nalgebra::{Matrix3, Vector3};

fn body(name: &str, mass: f64, cg: Vector3<f64>) -> RigidBody {
    RigidBody::new(name, mass, Matrix3::identity() * 0.1 * mass, cg)
}

/// A mass m on a spring k along z through a prismatic joint, released from z0 (initialized).
fn oscillator(m: f64, k: f64, z0: f64, rho_inf: f64, tolerance: f64) -> System {
    let mut b = body("b", m, Vector3::zeros());
    let mut kmat = [[0.0; 6]; 6];
    kmat[2][2] = k;
    b.linear_stiffness = Some(kmat);
    b.pose.r.z = z0;
    let j = Joint::new(
        "slide".into(),
        JointType::Prismatic,
        None,
        Some((0, Vector3::zeros())),
        Vector3::zeros(),
        Vector3::z(),
    );
    let mut sys = System::new(vec![b], vec![j], vec![], 0.0, rho_inf, tolerance, 20);
    sys.initialize(0.0).unwrap();
    sys
}

/// Mass–spring along z through a prismatic joint, z(t) = z0 cos(ωt); returns the error at t = 2.
fn oscillator_error(dt: f64, rho_inf: f64) -> f64 {
    let (m, k, z0) = (2.0, 50.0, 0.1);
    let mut sys = oscillator(m, k, z0, rho_inf, 1e-13);
    let steps = (2.0 / dt).round() as usize;
    for _ in 0..steps {
        sys.step(dt).unwrap();
    }
    let w = (k / m).sqrt();
    (sys.bodies[0].pose.r.z - z0 * (w * sys.t).cos()).abs()
}

/// Observed order log2(e(h)/e(h/2)) ≈ 2 (second-order accuracy of generalized-α for any ρ∞);
/// tolerance 1.8–2.2 over h = 0.02 … 0.005 at ω = 5 rad/s.
#[test]
fn test_integrator_second_order_convergence() {
    for rho in [1.0, 0.9, 0.6] {
        let e: Vec<f64> = [0.02, 0.01, 0.005]
            .iter()
            .map(|&h| oscillator_error(h, rho))
            .collect();
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            eprintln!("ρ∞ = {rho}: errors {e:?}, order {order:.3}");
            assert!(order > 1.8 && order < 2.2, "ρ∞ = {rho}: order {order}");
        }
    }
}

/// Pendulum: point mass-like body (m = 1, small inertia) on a revolute joint about y through the
/// origin, CG at (1, 0, 0), released horizontally. The joint holds to 1e-9 (index-3, positions
/// exact to the Newton tolerance) and the energy: with ρ∞ = 1 (no numerical dissipation) it stays
/// within 1e-4 of m g L; with ρ∞ = 0.8 it only decreases, by less than 2 % over 5 s at dt = 1e-3
/// (the algorithmic damping of generalized-α grows like (ωh)³).
#[test]
fn test_integrator_pendulum_constraint_and_energy() {
    for (rho, max_loss) in [(1.0, 1e-4), (0.8, 0.02)] {
        let mut b = body("bob", 1.0, Vector3::new(1.0, 0.0, 0.0));
        b.inertia_body = Matrix3::identity() * 1e-3;
        let j = Joint::new(
            "hinge".into(),
            JointType::Revolute,
            None,
            Some((0, b.equilibrium)),
            Vector3::zeros(),
            Vector3::y(),
        );
        let mut sys = System::new(vec![b], vec![j], vec![], 9.81, rho, 1e-12, 30);
        sys.initialize(0.0).unwrap();
        let e0 = sys.mechanical_energy();
        let mut worst_c = 0.0f64;
        let mut prev = e0;
        let mut max_rise = 0.0f64;
        for _ in 0..5000 {
            sys.step(1e-3).unwrap();
            worst_c = worst_c.max(sys.constraint_error());
            let e = sys.mechanical_energy();
            max_rise = max_rise.max(e - prev);
            prev = e;
            // the bob stays at distance 1 from the hinge
            assert!((sys.bodies[0].pose.r.norm() - 1.0).abs() < 1e-9);
        }
        let loss = (e0 - prev) / 9.81;
        eprintln!(
            "ρ∞ = {rho}: max |Φ| = {worst_c:.2e}, energy loss {loss:.2e} m g L, max rise per step \
             {max_rise:.2e}"
        );
        assert!(worst_c < 1e-9);
        assert!(
            loss.abs() < max_loss || (rho < 1.0 && loss >= 0.0 && loss < max_loss),
            "loss {loss}"
        );
        if rho < 1.0 {
            assert!(loss > 0.0, "numerical dissipation removes energy");
        }
    }
}

/// A fixed body stays exactly where it is, and a body welded to the ground by a fixed joint
/// stays there to the Newton tolerance, while a third body bounces on a PTO between them.
#[test]
fn test_integrator_fixed_bodies_stay_fixed() {
    let mut base = body("base", 10.0, Vector3::new(0.0, 0.0, -5.0));
    base.fixed = true;
    let welded = body("welded", 3.0, Vector3::new(2.0, 0.0, -1.0));
    let mut mover = body("mover", 1.0, Vector3::new(0.0, 0.0, 0.0));
    mover.pose.r.z = 0.2;
    let joints = vec![
        Joint::new(
            "weld".into(),
            JointType::Fixed,
            None,
            Some((1, welded.equilibrium)),
            welded.equilibrium,
            Vector3::z(),
        ),
        Joint::new(
            "slide".into(),
            JointType::Prismatic,
            Some((0, base.equilibrium)),
            Some((2, mover.equilibrium)),
            mover.equilibrium,
            Vector3::z(),
        ),
    ];
    let pto = Pto {
        name: "spring".into(),
        rotational: false,
        law: PtoLaw::Linear {
            stiffness: 40.0,
            damping: 1.0,
        },
        a: (Some(1), Vector3::new(-2.0, 0.0, 1.0)),
        b: (Some(2), Vector3::zeros()),
        axis: Vector3::z(),
        x0: 0.0,
    };
    let mut sys = System::new(
        vec![base.clone(), welded.clone(), mover],
        joints,
        vec![Box::new(PtoLoad::new(pto)) as Box<dyn Load>],
        9.81,
        0.9,
        1e-12,
        20,
    );
    sys.initialize(0.0).unwrap();
    for _ in 0..2000 {
        sys.step(0.005).unwrap();
        assert_eq!(sys.bodies[0].pose, base.pose);
        assert!((sys.bodies[1].pose.r - welded.pose.r).norm() < 1e-9);
        assert!(sys.bodies[1].pose.q.angle() < 1e-9);
        // the prismatic joint on the fixed base keeps the mover on the z axis
        assert!(sys.bodies[2].pose.r.x.abs() < 1e-9 && sys.bodies[2].pose.r.y.abs() < 1e-9);
    }
    // the spring-damper settles the mover at its static deflection −m g / k below the attachment
    let z = sys.bodies[2].pose.r.z;
    assert!((z - (-9.81 / 40.0)).abs() < 1e-2, "z = {z}");
}

/// The Newton iterations start from the quadratic extrapolation of the last three converged
/// accelerations. Its error, ≈ h³ ω⁵ z0 = 1e-7 m/s² on this mass–spring motion (ω = 1 rad/s,
/// z0 = 0.1 m, h = 0.01 s), moves the position by h²βc_a times that, 3e-12 m: below the
/// tolerance 1e-10, so a step takes one iterate (≤ 1.05 on average; the first steps take two),
/// and the motion equals the one converged to 1e-15 (two or more iterates every step) to 1e-9 m
/// — the tolerance, not the predictor, sets the accuracy. (At ω = 5 rad/s the same error is
/// 8e-9 m and steps take two iterates, as without a predictor.)
#[test]
fn test_integrator_predictor_saves_the_second_iterate() {
    let run = |tol: f64| {
        let mut sys = oscillator(2.0, 2.0, 0.1, 0.9, tol);
        let (mut iters, mut z) = (0, Vec::new());
        for _ in 0..1000 {
            iters += sys.step(0.01).unwrap().iterations;
            z.push(sys.bodies[0].pose.r.z);
        }
        (iters as f64 / 1000.0, z)
    };
    let (per_step, z) = run(1e-10);
    let (per_step_tight, z_tight) = run(1e-15);
    let worst = z
        .iter()
        .zip(&z_tight)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "iterations per step: {per_step:.3} (tolerance 1e-10), {per_step_tight:.3} (1e-15); max \
         |Δz| = {worst:.2e} m"
    );
    assert!(per_step <= 1.05, "{per_step}");
    assert!(per_step_tight >= 1.99, "{per_step_tight}");
    assert!(worst < 1e-9, "{worst}");
}

/// A chain of N = 50 masses on prismatic joints along z, each joined to the next by a spring
/// (the first to the ground): 300 dof and 250 constraint rows, solved on the sparse path with
/// its structure fixed at set-up. Released from the shape of its first mode at rest, the chain
/// oscillates in that mode, x_i(t) = sin((2j − 1) i π / (2N + 1)) cos ω₁t with
/// ω₁ = 2 √(k/m) sin(π / (2(2N + 1))) (fixed–free spring–mass chain). Checked over one period
/// with h = T/200 and ρ∞ = 1: the generalized-α phase error ≈ (ωh)²/12 gives 5e-4 of the
/// amplitude; tolerance 2e-3.
#[test]
fn test_integrator_spring_chain_first_mode_on_the_sparse_path() {
    let (n, m, k) = (50usize, 2.0f64, 800.0f64);
    let shape = |i: usize| ((i + 1) as f64 * std::f64::consts::PI / (2 * n + 1) as f64).sin();
    let w1 = 2.0 * (k / m).sqrt() * (std::f64::consts::PI / (2.0 * (2 * n + 1) as f64)).sin();
    let amp = 0.01;
    let mut bodies = Vec::new();
    let mut joints = Vec::new();
    let mut loads: Vec<Box<dyn Load>> = Vec::new();
    for i in 0..n {
        let cg = Vector3::new(i as f64, 0.0, 0.0);
        let mut b = body(&format!("b{i}"), m, cg);
        b.pose.r.z = amp * shape(i);
        bodies.push(b);
        joints.push(Joint::new(
            format!("slide{i}"),
            JointType::Prismatic,
            None,
            Some((i, cg)),
            cg,
            Vector3::z(),
        ));
        let a = if i == 0 {
            (None, cg)
        } else {
            (Some(i - 1), Vector3::new(1.0, 0.0, 0.0))
        };
        let spring = Pto {
            name: format!("k{i}"),
            rotational: false,
            law: PtoLaw::Linear {
                stiffness: k,
                damping: 0.0,
            },
            a,
            b: (Some(i), Vector3::zeros()),
            axis: Vector3::z(),
            x0: 0.0,
        };
        loads.push(Box::new(PtoLoad::new(spring)));
    }
    let mut sys = System::new(bodies, joints, loads, 0.0, 1.0, 1e-12, 20);
    assert_eq!(sys.sizes(), (300, 250));
    sys.initialize(0.0).unwrap();
    assert!(
        !sys.uses_joint_coordinates(),
        "a 550-unknown system takes the sparse path"
    );
    let period = 2.0 * std::f64::consts::PI / w1;
    let h = period / 200.0;
    let mut worst = 0.0f64;
    for _ in 0..200 {
        sys.step(h).unwrap();
        for i in [0, n / 2, n - 1] {
            let exact = amp * shape(i) * (w1 * sys.t).cos();
            worst = worst.max((sys.bodies[i].pose.r.z - exact).abs() / amp);
        }
    }
    eprintln!("spring chain: T = {period:.3} s, worst error {worst:.2e} of the amplitude");
    assert!(worst < 2e-3, "{worst}");
}
