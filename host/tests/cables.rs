//! ANCF cables in the implicit solve, against closed forms: the elastic catenary with a grounded
//! part (Irvine 1981), the taut-string and hanging-chain natural frequencies, the energy of a
//! swinging cable pendulum.

use hydrofmu_host::fea::catenary::Catenary;
use hydrofmu_host::fea::{
    Cable, CableSection, LineLoads, MorisonCoefficients, Seabed, StrainMeasure, Water,
};
use hydrofmu_host::mbd::{Attachment, Joint, JointType, Load, StaticOptions, System};
use nalgebra::Vector3;
use std::sync::Arc;

fn section(m: f64, d: f64, ea: f64, ei: f64) -> CableSection {
    CableSection {
        mass_per_length: m,
        diameter: d,
        ea,
        ei,
        damping: 0.0,
        strain: StrainMeasure::Engineering,
    }
}

/// A single cable pinned to the ground at node 0 (`a`) and, when `b` is given, at its last node.
fn pinned_line(
    cable: Cable,
    a: [f64; 3],
    b: Option<[f64; 3]>,
    loads: Vec<Box<dyn Load>>,
    gravity: f64,
    rho_inf: f64,
) -> System {
    let last = cable.n_nodes() - 1;
    let mut joints = vec![Joint::between(
        "end_a".into(),
        JointType::Spherical,
        Attachment::CableNode { cable: 0, node: 0 },
        Attachment::Ground(Vector3::from(a)),
        Vector3::z(),
    )];
    if let Some(b) = b {
        joints.push(Joint::between(
            "end_b".into(),
            JointType::Spherical,
            Attachment::CableNode {
                cable: 0,
                node: last,
            },
            Attachment::Ground(Vector3::from(b)),
            Vector3::z(),
        ));
    }
    System::with_cables(
        vec![],
        vec![cable],
        joints,
        loads,
        gravity,
        rho_inf,
        1e-10,
        30,
    )
}

/// A horizontal cable pinned at both ends under tension T = EA ε (no gravity): its transverse
/// frequencies are the taut string's, ω_n = n π c / L_s, c = √(T/μ), with the stretched length
/// L_s = L(1 + ε) and the mass per stretched length μ = m/(1 + ε). The first three (each twice:
/// in y and in z) within 1 % at 20 elements (measured: below 0.1 %).
#[test]
fn test_fea_cable_taut_string_frequencies() {
    let (l, m, ea, eps) = (100.0, 10.0, 1e8, 1e-3);
    let s = 1.0 + eps;
    let cable = Cable::new("string", section(m, 0.1, ea, 0.0), 20, l, |x| {
        ([x * s, 0.0, 0.0], [s, 0.0, 0.0])
    });
    let mut sys = pinned_line(cable, [0.0; 3], Some([l * s, 0.0, 0.0]), vec![], 0.0, 1.0);
    sys.initialize(0.0).unwrap();
    let w = sys.natural_frequencies().unwrap();
    let c = (ea * eps / (m / s)).sqrt();
    for n in 1..=3 {
        let exact = n as f64 * std::f64::consts::PI * c / (l * s);
        for k in [2 * (n - 1), 2 * (n - 1) + 1] {
            let e = (w[k] - exact).abs() / exact;
            eprintln!(
                "taut string mode {n}: {:.5} rad/s vs {exact:.5} ({:.3} %)",
                w[k],
                100.0 * e
            );
            assert!(e < 0.01, "mode {n}: {} vs {exact}", w[k]);
        }
    }
}

/// A chain hanging from a pin under gravity (EA large: inextensible): after the static solve,
/// its pendulum-like transverse frequencies are those of the hanging chain, ω_n = (j₀,ₙ/2)
/// √(g/L) with j₀,ₙ the zeros of the Bessel function J₀ (2.4048, 5.5201, 8.6537) — Bernoulli's
/// solution. Within 1 % for the first three at 20 elements.
#[test]
fn test_fea_cable_hanging_chain_frequencies() {
    let (l, m, g) = (10.0, 5.0, 9.81);
    let cable = Cable::new("chain", section(m, 0.05, 1e10, 0.0), 20, l, |x| {
        ([0.0, 0.0, -x], [0.0, 0.0, -1.0])
    });
    let mut sys = pinned_line(cable, [0.0; 3], None, vec![], g, 1.0);
    let rep = sys.solve_static(&StaticOptions::default()).unwrap();
    eprintln!(
        "hanging chain statics: {} iterations, residual {}",
        rep.iterations, rep.residual
    );
    let c = &sys.cables[0];
    eprintln!(
        "bottom z {:?}, tensions {:?}",
        c.node_position(20),
        (0..20).map(|k| c.tension(k, 0.5)).collect::<Vec<_>>()
    );
    let w = sys.natural_frequencies().unwrap();
    for (n, j0) in [
        2.404_825_557_695_773,
        5.520_078_110_286_311,
        8.653_727_912_911_012,
    ]
    .iter()
    .enumerate()
    {
        let exact = j0 / 2.0 * (g / l).sqrt();
        for k in [2 * n, 2 * n + 1] {
            let e = (w[k] - exact).abs() / exact;
            eprintln!(
                "hanging chain mode {}: {:.5} rad/s vs {exact:.5} ({:.3} %)",
                n + 1,
                w[k],
                100.0 * e
            );
            assert!(e < 0.01, "mode {}: {} vs {exact}", n + 1, w[k]);
        }
    }
}

/// A cable pendulum pinned at one end, released horizontal from rest under gravity, without
/// damping (ρ∞ = 1, the trapezoidal rule): kinetic + strain + gravity energy stays within 0.5 %
/// of m g L²/2 (the energy it converts in the swing) over 3 s at dt = 1 ms, and the pin holds.
#[test]
fn test_fea_cable_pendulum_energy() {
    let (l, m, g) = (5.0, 2.0, 9.81);
    let cable = Cable::new("pendulum", section(m, 0.02, 2e6, 20.0), 10, l, |x| {
        ([x, 0.0, 0.0], [1.0, 0.0, 0.0])
    });
    let mut sys = pinned_line(cable, [0.0; 3], None, vec![], g, 1.0);
    sys.initialize(0.0).unwrap();
    let energy = |s: &System| {
        let c = &s.cables[0];
        c.kinetic_energy() + c.strain_energy() + c.gravity_energy(g)
    };
    let e0 = energy(&sys);
    let scale = m * g * l * l / 2.0;
    let mut worst = 0.0f64;
    let mut lowest = 0.0f64;
    for _ in 0..3000 {
        sys.step(1e-3).unwrap();
        worst = worst.max((energy(&sys) - e0).abs() / scale);
        lowest = lowest.min(sys.cables[0].node_position(10)[2]);
        assert!(sys.constraint_error() < 1e-9);
    }
    eprintln!(
        "cable pendulum: energy drift {:.3e} of m g L²/2, lowest tip z {lowest:.3} m",
        worst
    );
    assert!(lowest < -0.8 * l, "the pendulum swung down ({lowest})");
    assert!(worst < 5e-3, "{worst}");
}

/// The penalty seabed of the catenary test: at `depth` (m), 3e6 Pa/m, 3e5 Pa·s/m, no friction.
fn oc4_seabed(depth: f64) -> Seabed {
    Seabed {
        depth,
        stiffness: 3e6,
        damping: 3e5,
        friction: 0.0,
        friction_velocity: 0.01,
    }
}

/// The line loads of cable 0 in still water of density `rho` (kg/m³) and `depth` (m) on
/// `seabed`, default Morison coefficients.
fn still_water_loads(rho: f64, depth: f64, seabed: Seabed) -> Vec<Box<dyn Load>> {
    let water = Arc::new(Water::still(rho, Some(depth)));
    vec![Box::new(LineLoads::new(
        0,
        water,
        Some(seabed),
        MorisonCoefficients::default(),
    ))]
}

/// The seabed's upward force on the line of diameter `d` (m), integrated over every element by
/// Gauss points (N), and the x (m) where the line first rises above the seabed at `depth`,
/// sampled at 41 points per element (NaN if it never does).
fn seabed_support(c: &Cable, seabed: &Seabed, d: f64, depth: f64) -> (f64, f64) {
    let mut support = 0.0;
    let mut lift = f64::NAN;
    for k in 0..c.n_elements() {
        for &(xi, wq) in &hydrofmu_host::fea::ancf_cable::GAUSS5 {
            let (r, v, _) = c.point(k, xi);
            support += seabed.contact(r[2], v, d).force[2] * wq * c.lengths[k];
        }
        for j in 0..=40 {
            let (r, _, _) = c.point(k, j as f64 / 40.0);
            if lift.is_nan() && r[2] > -depth {
                lift = r[0];
            }
        }
    }
    (support, lift)
}

/// The OC4 DeepCwind line (835.35 m, 113.35 kg/m, d 0.0766 m, EA 7.536e8 N; anchor on the
/// seabed at 200 m depth, fairlead 14 m below the surface) at several fairlead distances,
/// without friction, solved statically from a wrong initial shape (the catenary of a line 1.5×
/// heavier): horizontal and vertical fairlead force and the touchdown distance against the
/// elastic catenary with a grounded part (Irvine 1981) within 0.5 % at 50 elements, with the
/// errors falling from 10 to 50 elements; a fairlead far enough lifts the whole line, and the
/// anchor's uplift V − wL is checked instead of the touchdown.
///
/// The touchdown of the finite-element line is its grounded length — the part whose weight the
/// seabed and the anchor carry, (∫ f_seabed dx + anchor reaction)/w — stretched by 1 + H/EA.
/// The point where the line first rises above the seabed is within one element of it at every
/// refinement: a cubic element cannot follow the curvature jump at the touchdown more closely.
/// (The penalty seabed, 3e6 Pa/m, lets the chain sink ≈ 5 mm: negligible against 186 m.)
#[test]
fn test_fea_cable_elastic_catenary_with_seabed() {
    let (l, m, d, ea, depth, rho, g) = (835.35, 113.35, 0.0766, 7.536e8, 200.0, 1025.0, 9.81);
    let w = (m - rho * std::f64::consts::PI * d * d / 4.0) * g;
    for x in [780.0, 796.7, 810.0] {
        let z = depth - 14.0;
        let exact = Catenary::solve(x, z, l, w, ea, true).unwrap();
        let wrong = Catenary::solve(x, z, l, 1.5 * w, ea, true).unwrap();
        let mut errors = Vec::new();
        for n in [10, 20, 50] {
            let cable = Cable::new("line", section(m, d, ea, 0.0), n, l, |s| {
                let ([h, v], [dh, dv]) = wrong.shape(s);
                ([h, 0.0, -depth + v], [dh, 0.0, dv])
            });
            let seabed = oc4_seabed(depth);
            let loads = still_water_loads(rho, depth, seabed);
            let mut sys = pinned_line(
                cable,
                [0.0, 0.0, -depth],
                Some([x, 0.0, -14.0]),
                loads,
                g,
                0.9,
            );
            let rep = sys.solve_static(&StaticOptions::default()).unwrap();
            // the pin's force on the fairlead node holds the line: (H, ·, V) here
            let f = sys.joint_reaction(1);
            let (h, v) = (f[0], f[2]);
            let c = &sys.cables[0];
            let (support, lift) = seabed_support(c, &seabed, d, depth);
            let anchor = sys.joint_reaction(0)[2];
            let grounded = (support + anchor) / w;
            let td = grounded * (1.0 + h / ea);
            // a taut line (no grounded part) pulls the anchor up with V − wL instead
            let e3 = if exact.grounded > 0.0 {
                (td - exact.touchdown()).abs() / exact.touchdown()
            } else {
                (-anchor - (exact.v - w * l)).abs() / exact.v
            };
            let e = [
                (h - exact.h).abs() / exact.h,
                (v - exact.v).abs() / exact.v,
                e3,
            ];
            eprintln!(
                "catenary X = {x} m, {n} elements ({} iterations): H {h:.1} vs {:.1} N ({:.3} %), \
                 V {v:.1} vs {:.1} N ({:.3} %), touchdown {td:.2} vs {:.2} m ({:.3} %), lift-off \
                 at {lift:.2} m",
                rep.iterations,
                exact.h,
                100.0 * e[0],
                exact.v,
                100.0 * e[1],
                exact.touchdown(),
                100.0 * e[2]
            );
            assert!(
                (lift - exact.touchdown()).abs() <= l / n as f64 * (1.0 + h / ea),
                "X = {x}, {n} elements: lift-off {lift} vs touchdown {}",
                exact.touchdown()
            );
            if exact.grounded == 0.0 {
                eprintln!(
                    "  taut: anchor uplift {:.1} vs V − wL = {:.1} N",
                    -anchor,
                    exact.v - w * l
                );
            }
            errors.push(e);
        }
        for k in 0..3 {
            assert!(
                errors[2][k] < 5e-3,
                "X = {x}: 50-element error {:?}",
                errors[2]
            );
            assert!(
                errors[2][k] <= errors[0][k] + 1e-6,
                "X = {x}: no convergence {errors:?}"
            );
        }
    }
}
