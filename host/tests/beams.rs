//! Corotational beams in the implicit solve (`hydrofmu_host::fea::{Beam, BeamSection}`), a
//! cantilever welded to the ground at its base node, against closed forms:
//! - tip deflection and rotation under a small tip load: PL³/(3EI), PL²/(2EI) (0.5 %);
//! - large deflection: a tip moment M = πEI/L bends it into a half circle of radius EI/M
//!   (exact elastica, 0.5 % of L), and a tip force PL²/EI = 2 against the elastica integrated
//!   here by shooting (0.5 % of L);
//! - natural frequencies at 20 elements: the first two bending ones in each plane
//!   (1.8751², 4.6941² · √(EI/(m L⁴))) and the first torsional one ((π/2) √(GJ/ρI_p)/L) within
//!   0.5 %; with a tip mass, as a point mass and as a rigid body welded to the tip node, against
//!   the frequency equation 1 + cos β cosh β + μβ (cos β sinh β − sin β cosh β) = 0 (0.5 %);
//! - the time integration of the free vibration: the period 2π/ω₁ within 0.5 %.
//!
//! (The rigid-motion, gradient and tangent checks of the element are its unit tests.)

mod common;

use hydrofmu_host::fea::{Beam, BeamSection};
use hydrofmu_host::mbd::owner::{Krm, Pattern, Sink, View};
use hydrofmu_host::mbd::{
    Attachment, Joint, JointType, Load, RigidBody, SolverError, StaticOptions, System,
};
use nalgebra::{Matrix3, Vector3};
use std::sync::{Arc, Mutex};

const L: f64 = 10.0;
const N: usize = 20;

fn section() -> BeamSection {
    BeamSection {
        mass_per_length: 10.0,
        torsional_inertia: 0.2,
        ea: 1e9,
        eiy: 3e6,
        eiz: 2e6,
        gj: 1e6,
        damping: 0.0,
        elastic_center: [0.0; 2],
        mass_center: [0.0; 2],
        eiyz: 0.0,
    }
}

/// A constant force and moment (world) on a beam node, times a shared scale (load stepping).
struct NodeLoad {
    node: usize,
    load: [f64; 6],
    scale: Arc<Mutex<f64>>,
}

impl Load for NodeLoad {
    fn evaluate(&mut self, view: &View, _t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        let o = view.layout.beam(0) + 6 * self.node;
        let s = *self.scale.lock().unwrap();
        for k in 0..6 {
            q[o + k] += s * self.load[k];
        }
        Ok(())
    }
    fn tangent(&self, _view: &View, _f: Krm, _sink: &mut dyn Sink) {}
    fn pattern(&self, _view: &View, _out: &mut Pattern) {}
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// The beam along x from the origin (local y = world z, so EI_z bends it in the x–z plane),
/// welded to the ground at node 0, with `loads` and `bodies` (and their `joints`).
fn cantilever(
    loads: Vec<Box<dyn Load>>,
    bodies: Vec<RigidBody>,
    mut joints: Vec<Joint>,
    beam: Beam,
) -> System {
    joints.insert(
        0,
        Joint::between(
            "base".into(),
            JointType::Fixed,
            Attachment::BeamNode { beam: 0, node: 0 },
            Attachment::Ground(Vector3::zeros()),
            Vector3::x(),
        ),
    );
    System::with_meshes(
        bodies,
        vec![],
        vec![beam],
        joints,
        loads,
        0.0,
        0.9,
        1e-10,
        40,
    )
}

fn straight() -> Beam {
    Beam::straight(
        "beam",
        Vector3::zeros(),
        Vector3::new(L, 0.0, 0.0),
        Vector3::z(),
        N,
        |_| section(),
    )
}

/// The static tip position and rotation under `load` at the tip, applied in `steps` equal
/// increments.
fn static_tip(load: [f64; 6], steps: usize) -> (Vector3<f64>, Vector3<f64>) {
    let scale = Arc::new(Mutex::new(0.0));
    let mut sys = cantilever(
        vec![Box::new(NodeLoad {
            node: N,
            load,
            scale: scale.clone(),
        })],
        vec![],
        vec![],
        straight(),
    );
    for k in 1..=steps {
        *scale.lock().unwrap() = k as f64 / steps as f64;
        sys.solve_static(&StaticOptions {
            tolerance: 1e-10,
            max_iterations: 200,
            hold_bodies: true,
        })
        .unwrap();
    }
    let b = &sys.beams[0];
    (b.x[N], b.rot[N].scaled_axis())
}

#[test]
fn test_beam_cantilever_tip_load() {
    let (ei, p) = (section().eiz, 100.0);
    let (tip, rot) = static_tip([0.0, 0.0, -p, 0.0, 0.0, 0.0], 1);
    let (w, th) = (p * L.powi(3) / (3.0 * ei), p * L * L / (2.0 * ei));
    let (ew, et) = ((-tip.z - w).abs() / w, (rot.y - th).abs() / th);
    eprintln!(
        "cantilever tip load: deflection {:.6e} m vs PL³/3EI {w:.6e} ({:.4} %), rotation {:.6e} vs \
         PL²/2EI {th:.6e} ({:.4} %)",
        -tip.z,
        100.0 * ew,
        rot.y,
        100.0 * et
    );
    assert!(ew < 5e-3 && et < 5e-3, "{ew} {et}");
}

/// Principal axes turned by α from the local ones (a blade's structural twist): with the
/// principal stiffnesses F (deflection along η = cos α ŷ + sin α ẑ) and G (along ζ), the section
/// takes EI_z = F cos²α + G sin²α, EI_y = F sin²α + G cos²α, EI_yz = (F − G) sin α cos α, and a
/// tip load P along −ŷ deflects the tip along both local axes as the principal compliances say:
/// −ŷ by PL³/3 (cos²α/F + sin²α/G) and ẑ by PL³/3 sin α cos α (1/G − 1/F) (0.5 %; measured
/// 0.000 %: the Hermite element is exact for a tip load).
#[test]
fn test_beam_principal_axes_turned_couple_the_bending_planes() {
    let (f, g, a, p) = (2e6, 5e6, 30f64.to_radians(), 100.0);
    let (sa, ca) = a.sin_cos();
    let sec = BeamSection {
        eiz: f * ca * ca + g * sa * sa,
        eiy: f * sa * sa + g * ca * ca,
        eiyz: (f - g) * sa * ca,
        ..section()
    };
    let scale = Arc::new(Mutex::new(1.0));
    let beam = Beam::straight(
        "beam",
        Vector3::zeros(),
        Vector3::new(L, 0.0, 0.0),
        Vector3::z(),
        N,
        |_| sec,
    );
    // local y = world z, local z = x × y = −world y
    let mut sys = cantilever(
        vec![Box::new(NodeLoad {
            node: N,
            load: [0.0, 0.0, -p, 0.0, 0.0, 0.0],
            scale,
        })],
        vec![],
        vec![],
        beam,
    );
    sys.solve_static(&StaticOptions {
        tolerance: 1e-10,
        max_iterations: 200,
        hold_bodies: true,
    })
    .unwrap();
    let tip = sys.beams[0].x[N];
    let c = p * L.powi(3) / 3.0;
    let (along_y, along_z) = (
        -c * (ca * ca / f + sa * sa / g),
        c * sa * ca * (1.0 / g - 1.0 / f),
    );
    let (ey, ez) = ((tip.z - along_y) / along_y, (-tip.y - along_z) / along_z);
    eprintln!(
        "turned principal axes: local y {:.6e} vs {along_y:.6e} ({:+.3} %), local z {:.6e} vs \
         {along_z:.6e} ({:+.3} %)",
        tip.z,
        100.0 * ey,
        -tip.y,
        100.0 * ez
    );
    assert!(ey.abs() < 5e-3 && ez.abs() < 5e-3);
}

#[test]
fn test_beam_large_deflection_tip_moment_half_circle() {
    let ei = section().eiz;
    let m = std::f64::consts::PI * ei / L;
    // a moment about −y turns the tip from x towards +z
    let (tip, _) = static_tip([0.0, 0.0, 0.0, 0.0, -m, 0.0], 10);
    let r = ei / m;
    let exact = Vector3::new(r * (L / r).sin(), 0.0, r * (1.0 - (L / r).cos()));
    let e = (tip - exact).norm() / L;
    eprintln!(
        "tip moment πEI/L: tip {tip:?} vs the half circle {exact:?} ({:.4} % of L)",
        100.0 * e
    );
    assert!(e < 5e-3, "{e}");
}

/// The elastica of a cantilever under a dead tip load P downwards: EI θ'' = P cos θ,
/// θ(0) = 0, θ'(L) = 0 (θ the slope angle from x towards z), integrated by RK4 and solved for
/// θ'(0) by bisection; returns the tip (x, z).
fn elastica_tip(p: f64, ei: f64) -> (f64, f64) {
    let shoot = |k0: f64| {
        let n = 4000;
        let h = L / n as f64;
        let f = |y: [f64; 4]| [y[1], p / ei * y[0].cos(), y[0].cos(), y[0].sin()];
        let mut y = [0.0, k0, 0.0, 0.0];
        for _ in 0..n {
            let k1 = f(y);
            let k2 = f(std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
            let k3 = f(std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
            let k4 = f(std::array::from_fn(|i| y[i] + h * k3[i]));
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        y
    };
    let (mut lo, mut hi) = (-p * L / ei, 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid)[1] > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let y = shoot(0.5 * (lo + hi));
    (y[2], y[3])
}

#[test]
fn test_beam_large_deflection_tip_force_elastica() {
    let ei = section().eiz;
    let p = 2.0 * ei / (L * L);
    let (tip, _) = static_tip([0.0, 0.0, -p, 0.0, 0.0, 0.0], 8);
    let (x, z) = elastica_tip(p, ei);
    let e = ((tip.x - x).powi(2) + (tip.z - z).powi(2)).sqrt() / L;
    eprintln!(
        "tip force PL²/EI = 2: tip ({:.4}, {:.4}) m vs elastica ({x:.4}, {z:.4}) m ({:.4} % of L)",
        tip.x,
        tip.z,
        100.0 * e
    );
    assert!(e < 5e-3, "{e}");
}

/// Each expected frequency has a computed one within `tol` (relative); returns the worst.
fn match_frequencies(w: &[f64], expected: &[(&str, f64)], tol: f64) -> f64 {
    let mut worst = 0.0f64;
    for (name, we) in expected {
        let best = w
            .iter()
            .map(|x| (x - we).abs() / we)
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "  {name}: {we:.4} rad/s, nearest computed within {:.4} %",
            100.0 * best
        );
        assert!(best < tol, "{name}: {best}");
        worst = worst.max(best);
    }
    worst
}

#[test]
fn test_beam_cantilever_frequencies() {
    let s = section();
    let mut sys = cantilever(vec![], vec![], vec![], straight());
    let w = sys.natural_frequencies().unwrap();
    let m = s.mass_per_length;
    let bend = |ei: f64, beta: f64| beta * beta * (ei / (m * L.powi(4))).sqrt();
    eprintln!("cantilever, {N} elements:");
    match_frequencies(
        &w,
        &[
            ("bending 1 (EI_z)", bend(s.eiz, 1.875_104_068_7)),
            ("bending 2 (EI_z)", bend(s.eiz, 4.694_091_133_0)),
            ("bending 1 (EI_y)", bend(s.eiy, 1.875_104_068_7)),
            ("bending 2 (EI_y)", bend(s.eiy, 4.694_091_133_0)),
            (
                "torsion 1",
                std::f64::consts::FRAC_PI_2 * (s.gj / s.torsional_inertia).sqrt() / L,
            ),
        ],
        5e-3,
    );
}

/// The first root β of 1 + cos β cosh β + μβ (cos β sinh β − sin β cosh β) = 0 (a cantilever
/// with a tip mass μ m L), by bisection on (0, 1.8752].
fn tip_mass_beta(mu: f64) -> f64 {
    let f = |b: f64| 1.0 + b.cos() * b.cosh() + mu * b * (b.cos() * b.sinh() - b.sin() * b.cosh());
    let (mut lo, mut hi) = (1e-3, 1.8752);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo).signum() == f(mid).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn test_beam_tip_mass_point_and_welded_body() {
    let s = section();
    let mt = 50.0; // μ = 0.5
    let beta = tip_mass_beta(mt / (s.mass_per_length * L));
    let exact = beta * beta * (s.eiz / (s.mass_per_length * L.powi(4))).sqrt();
    // as a point mass at the tip node
    let mut beam = straight();
    beam.point_masses.push((N, mt));
    let w_point = cantilever(vec![], vec![], vec![], beam)
        .natural_frequencies()
        .unwrap();
    // as a rigid body (negligible rotary inertia) welded to the tip node
    let body = RigidBody::new(
        "nacelle",
        mt,
        Matrix3::identity() * 1e-4,
        Vector3::new(L, 0.0, 0.0),
    );
    let weld = Joint::between(
        "weld".into(),
        JointType::Fixed,
        Attachment::BeamNode { beam: 0, node: N },
        Attachment::Body {
            body: 0,
            s: Vector3::zeros(),
        },
        Vector3::x(),
    );
    let w_body = cantilever(vec![], vec![body], vec![weld], straight())
        .natural_frequencies()
        .unwrap();
    eprintln!("tip mass μ = 0.5: β = {beta:.6}, ω₁ = {exact:.5} rad/s");
    eprintln!(" point mass:");
    match_frequencies(&w_point, &[("bending 1 (EI_z)", exact)], 5e-3);
    eprintln!(" welded body:");
    match_frequencies(&w_body, &[("bending 1 (EI_z)", exact)], 5e-3);
}

#[test]
fn test_beam_free_vibration_period() {
    let s = section();
    let w1 = 1.875_104_068_7f64.powi(2) * (s.eiz / (s.mass_per_length * L.powi(4))).sqrt();
    let period = 2.0 * std::f64::consts::PI / w1;
    // the static shape under a small tip load, then released
    let scale = Arc::new(Mutex::new(1.0));
    let mut sys = cantilever(
        vec![Box::new(NodeLoad {
            node: N,
            load: [0.0, 0.0, -100.0, 0.0, 0.0, 0.0],
            scale: scale.clone(),
        })],
        vec![],
        vec![],
        straight(),
    );
    sys.solve_static(&StaticOptions {
        tolerance: 1e-12,
        max_iterations: 50,
        hold_bodies: true,
    })
    .unwrap();
    *scale.lock().unwrap() = 0.0;
    let h = period / 100.0;
    sys.initialize(0.0).unwrap();
    let (mut t, mut z) = (vec![0.0], vec![sys.beams[0].x[N].z]);
    for _ in 0..350 {
        sys.step(h).unwrap();
        t.push(sys.t);
        z.push(sys.beams[0].x[N].z);
    }
    // upward zero crossings of the tip's z
    let c: Vec<f64> = (1..z.len())
        .filter(|&i| z[i - 1] < 0.0 && z[i] >= 0.0)
        .map(|i| t[i - 1] - z[i - 1] * (t[i] - t[i - 1]) / (z[i] - z[i - 1]))
        .collect();
    let measured = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    let e = (measured - period).abs() / period;
    eprintln!(
        "free vibration: period {measured:.5} s vs 2π/ω₁ {period:.5} s ({:.4} %), {} crossings",
        100.0 * e,
        c.len()
    );
    assert!(c.len() >= 3 && e < 5e-3, "{e}");
}

/// A case file with a tower (`[[beams]]`) welded to the ground and a nacelle body welded to its
/// top, its CG 2 m off the axis: after the static solve, the base loads equal the statics of
/// the whole (`[statics] equilibrium_first`: the nacelle free on the tower; the axial force the
/// weight W of tower and nacelle within 1e-6, the bending moment between the nacelle's m g
/// (2 m + δ) and that plus the tower's weight times δ, δ the top's deflection) and the columns
/// `tower.base_Fx … top_Mz` are written.
#[test]
fn test_beam_case_tower_with_nacelle() {
    let text = r#"
[simulation]
duration = 0.5
dt = 0.01

[environment]
gravity = 9.81

[statics]
equilibrium_first = true

[[bodies]]
name = "nacelle"
mass = 1000.0
inertia = [500.0, 500.0, 500.0]
cg = [2.0, 0.0, 50.0]

[[beams]]
name = "tower"
start = [0.0, 0.0, 0.0]
end = [0.0, 0.0, 50.0]
n_elements = 10
base = { body = "ground" }
top = { body = "nacelle" }
stations = [
  { s = 0.0, mass_per_length = 300.0, EA = 5e10, EIy = 5e10, EIz = 5e10, GJ = 4e10,
    torsional_inertia = 100.0 },
  { s = 1.0, mass_per_length = 100.0, EA = 2e10, EIy = 1e10, EIz = 1e10, GJ = 1e10,
    torsional_inertia = 30.0 },
]
"#;
    let c = hydrofmu_host::case::parse(text, std::path::Path::new("tower.toml")).unwrap();
    let rec = hydrofmu_host::run::run_in_memory(&c).unwrap();
    let col = |n: &str| rec.column(n).unwrap_or_else(|| panic!("no column {n}"))[0];
    let w = (0.5 * (300.0 + 100.0) * 50.0 + 1000.0) * 9.81;
    let (fx, my) = (
        col("tower.base_Fx"),
        col("tower.base_My").abs().max(col("tower.base_Mz").abs()),
    );
    let m_expected = 1000.0 * 9.81 * 2.0;
    eprintln!(
        "tower base: axial {fx:.3} N vs −W {:.3} N; bending {my:.3} N·m vs m g d {m_expected:.3} \
         N·m",
        -w
    );
    assert!((fx + w).abs() < 1e-6 * w, "{fx} vs {}", -w);
    // the top has bent towards the nacelle by δ (its CG now at x = 2 + δ): the base moment is
    // the nacelle's m g (2 + δ) plus the tower's own weight on arms between 0 and δ
    let xn = col("nacelle.x");
    let (delta, w_tower) = (xn - 2.0, 0.5 * (300.0 + 100.0) * 50.0 * 9.81);
    let (lo, hi) = (1000.0 * 9.81 * xn, 1000.0 * 9.81 * xn + w_tower * delta);
    eprintln!("  top deflection δ {delta:.4e} m: base moment within [{lo:.3}, {hi:.3}] N·m");
    assert!(
        delta > 0.0 && my >= lo - 1e-9 * lo && my <= hi + 1e-9 * hi,
        "{my} not in [{lo}, {hi}]"
    );
    for k in ["top_Fx", "top_Fy", "top_Fz", "top_Mx", "top_My", "top_Mz"] {
        assert!(rec.column(&format!("tower.{k}")).is_some());
    }
}

#[test]
fn test_beam_case_errors() {
    let base = r#"
[simulation]
duration = 1.0
dt = 0.01

[[bodies]]
name = "b"
mass = 1.0
inertia = [1.0, 1.0, 1.0]
cg = [0.0, 0.0, 0.0]

[[beams]]
name = "tower"
start = [0.0, 0.0, 0.0]
end = [0.0, 0.0, 10.0]
n_elements = 4
base = { body = "ground" }
stations = [{ s = 0.0, mass_per_length = 1.0, EA = 1.0, EIy = 1.0, EIz = 1.0, GJ = 1.0,
  torsional_inertia = 1.0 }]
"#;
    for (edit, needle) in [
        (("n_elements = 4", "n_elements = 0"), "n_elements = 0"),
        (("EA = 1.0", "EA = -1.0"), "stations[0] EA = -1"),
        (
            ("body = \"ground\"", "body = \"nowhere\""),
            "base.body = \"nowhere\"",
        ),
        (
            ("end = [0.0, 0.0, 10.0]", "end = [0.0, 0.0, 0.0]"),
            "a beam needs a length",
        ),
        (
            ("name = \"tower\"", "name = \"b\""),
            "must be non-empty and unique",
        ),
        (
            ("n_elements = 4", "n_elements = 4\nup = [0.0, 0.0, 2.0]"),
            "not along the beam's axis",
        ),
        (
            ("n_elements = 4", "n_elements = 4\nlength = 3.0"),
            "unknown key `length`",
        ),
        (
            ("n_elements = 4", "n_elements = 4\nCdn = 1.0"),
            "Cdn = 1: Morison coefficients need the stations' diameter",
        ),
        (
            (
                "torsional_inertia = 1.0 }]",
                "torsional_inertia = 1.0, elastic_center = [nan, 0.0] }]",
            ),
            "stations[0] elastic_center = [NaN, 0.0]: must be [y, z], finite",
        ),
        (
            (
                "torsional_inertia = 1.0 }]",
                "torsional_inertia = 1.0, diameter = 0.0 }]",
            ),
            "stations[0] diameter = 0",
        ),
        (
            (
                "torsional_inertia = 1.0 }]",
                "torsional_inertia = 1.0, diameter = 2.0 }, { s = 1.0, mass_per_length = 1.0, EA = \
                 1.0, EIy = 1.0, EIz = 1.0, GJ = 1.0, torsional_inertia = 1.0 }]",
            ),
            "diameter is given at 1 of 2 stations",
        ),
    ] {
        let text = base.replace(edit.0, edit.1);
        let e = hydrofmu_host::case::parse(&text, std::path::Path::new("beam.toml"))
            .expect_err("rejected")
            .to_string();
        assert!(
            e.starts_with("beam.toml") && e.contains(needle),
            "{needle:?} not in: {e}"
        );
    }
}

/// `hydrofmu static` with a beam welded on a moored buoy: the beam's welds come after the
/// lines' pins in the joint list, and the report still reads the pins — with a beam of
/// negligible weight (1e-6 of the buoy's line tension scale) the line tensions and the buoy's
/// equilibrium are those of the case without it (1e-6 relative).
#[test]
fn test_beam_static_report_with_lines() {
    let text = |with_beam: bool| {
        let mut t = common::BUOY_WITH_LINE.to_string();
        if with_beam {
            t.push_str(
                r#"
[[beams]]
name = "mast"
start = [0.0, 0.0, 0.0]
end = [0.0, 0.0, 10.0]
n_elements = 4
base = { body = "buoy" }
stations = [{ s = 0.0, mass_per_length = 1e-3, EA = 1e9, EIy = 1e8, EIz = 1e8, GJ = 1e8,
  torsional_inertia = 1e-3 }]
"#,
            );
        }
        t
    };
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("beam_static_report");
    let report = |with_beam: bool| {
        let c = hydrofmu_host::case::parse(&text(with_beam), std::path::Path::new("buoy.toml"))
            .unwrap();
        hydrofmu_host::statics_report::static_case(&c, &out).unwrap()
    };
    let (a, b) = (report(false), report(true));
    let (la, lb) = (&a.lines[0], &b.lines[0]);
    eprintln!(
        "line tensions without / with the mast: A {:.3} / {:.3} N, B {:.3} / {:.3} N",
        la.tension_a, lb.tension_a, la.tension_b, lb.tension_b
    );
    assert!(
        (la.tension_a - lb.tension_a).abs() < 1e-6 * la.tension_a
            && (la.tension_b - lb.tension_b).abs() < 1e-6 * la.tension_b
    );
    for k in 0..3 {
        assert!(
            (a.bodies[0].1[k] - b.bodies[0].1[k]).abs() < 1e-6,
            "{:?} vs {:?}",
            a.bodies[0].1,
            b.bodies[0].1
        );
    }
}

/// An offset elastic centre (a blade section): a tension P at the tip of the reference axis
/// acts off the elastic axis and bends the cantilever at a constant curvature, so the tip
/// deflects by P y_e L²/(2 EI_z) in the local y direction (world z here) for an offset y_e, and
/// by P z_e L²/(2 EI_y) in local z (world −y) for z_e, while the reference axis stretches by
/// P L (1/EA + y_e²/EI_z) or P L (1/EA + z_e²/EI_y) (the energy ½ ∫ [EA ε_e² + EI κ²] with ε_e the
/// elastic centre's strain): 0.1 % (measured 0.02 % at P = 10 N and 0.2 % at 100 N: the tension's
/// geometric stiffening, PL²/EI = 5e-4 here).
#[test]
fn test_beam_elastic_center_offset_tension_bends() {
    let p = 10.0;
    for (off, which) in [([0.2, 0.0], "y_e"), ([0.0, 0.2], "z_e")] {
        let sec = BeamSection {
            elastic_center: off,
            ..section()
        };
        let beam = Beam::straight(
            "beam",
            Vector3::zeros(),
            Vector3::new(L, 0.0, 0.0),
            Vector3::z(),
            N,
            |_| sec,
        );
        let scale = Arc::new(Mutex::new(1.0));
        let mut sys = cantilever(
            vec![Box::new(NodeLoad {
                node: N,
                load: [p, 0.0, 0.0, 0.0, 0.0, 0.0],
                scale,
            })],
            vec![],
            vec![],
            beam,
        );
        sys.solve_static(&StaticOptions {
            tolerance: 1e-12,
            max_iterations: 50,
            hold_bodies: true,
        })
        .unwrap();
        let tip = sys.beams[0].x[N];
        let (bend, expect, stretch_expect) = if which == "y_e" {
            (
                tip.z,
                p * off[0] * L * L / (2.0 * sec.eiz),
                p * L * (1.0 / sec.ea + off[0] * off[0] / sec.eiz),
            )
        } else {
            (
                -tip.y,
                p * off[1] * L * L / (2.0 * sec.eiy),
                p * L * (1.0 / sec.ea + off[1] * off[1] / sec.eiy),
            )
        };
        let stretch = tip.x - L;
        let (eb, es) = (
            (bend - expect).abs() / expect,
            (stretch - stretch_expect).abs() / stretch_expect,
        );
        eprintln!(
            "elastic centre offset {which}: tip deflection {bend:.6e} m vs {expect:.6e} ({:.4} %), \
             stretch {stretch:.6e} vs {stretch_expect:.6e} ({:.4} %)",
            100.0 * eb,
            100.0 * es
        );
        assert!(eb < 1e-3 && es < 1e-3, "{eb} {es}");
    }
}

/// An offset mass centre: the weight of a horizontal cantilever acts off its axis, a
/// distributed torque t = m g z_m (mass centre at local z = world −y), and twists the tip by
/// t L²/(2 GJ) (stiff in bending so that the twist's axis stays put; 0.5 %); the tip deflection
/// is still w L⁴/(8 EI) (0.5 %).
#[test]
fn test_beam_mass_center_offset_weight_twists() {
    let (zm, g) = (0.1, 9.81);
    let sec = BeamSection {
        mass_center: [0.0, zm],
        eiy: 3e8,
        eiz: 2e8,
        ..section()
    };
    let beam = Beam::straight(
        "beam",
        Vector3::zeros(),
        Vector3::new(L, 0.0, 0.0),
        Vector3::z(),
        N,
        |_| sec,
    );
    let joints = vec![Joint::between(
        "base".into(),
        JointType::Fixed,
        Attachment::BeamNode { beam: 0, node: 0 },
        Attachment::Ground(Vector3::zeros()),
        Vector3::x(),
    )];
    let mut sys = System::with_meshes(
        vec![],
        vec![],
        vec![beam],
        joints,
        vec![],
        g,
        0.9,
        1e-10,
        40,
    );
    sys.solve_static(&StaticOptions {
        tolerance: 1e-12,
        max_iterations: 50,
        hold_bodies: true,
    })
    .unwrap();
    let b = &sys.beams[0];
    let twist = b.rot[N].scaled_axis().x;
    let t = sec.mass_per_length * g * zm;
    let expect = t * L * L / (2.0 * sec.gj);
    let w = sec.mass_per_length * g * L.powi(4) / (8.0 * sec.eiz);
    let (et, ew) = ((twist - expect).abs() / expect, (-b.x[N].z - w).abs() / w);
    eprintln!(
        "mass centre offset: tip twist {twist:.6e} rad vs t L²/2GJ {expect:.6e} ({:.4} %); \
         deflection {:.6e} vs wL⁴/8EI {w:.6e} ({:.4} %)",
        100.0 * et,
        -b.x[N].z,
        100.0 * ew
    );
    assert!(et < 5e-3 && ew < 5e-3, "{et} {ew}");
}
