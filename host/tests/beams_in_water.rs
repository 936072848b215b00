//! Beams in the water (`hydrofmu_host::fea::BeamLoads`): buoyancy and Morison loads on the part
//! below the free surface, against closed forms:
//! - a vertical column welded to the seabed through the surface, in still water: the weld holds
//!   it with its weight less the buoyancy of the submerged part, m g L − ρ g A h
//!   (1e-9: the surface falls on a node, so the quadrature is exact);
//! - a submerged horizontal cantilever with normal added mass: its bending frequencies are the
//!   dry cantilever's with m + ρ A C_an per length (1.8751², 4.6941² √(EI/((m + m_a) L⁴)); 0.5 %
//!   at 20 elements, as the dry ones), its torsional frequency unchanged (C_at acts along the
//!   axis only);
//! - a stiff vertical cylinder in regular waves: the base shear is Morison's force integrated
//!   over the wetted length (below the instantaneous surface) with the same wave kinematics,
//!   ∫ [ρ A (1 + C_an) a_w + ½ ρ d C_dn |u| u] dz (2.5 %, measured 1.8 % in the troughs: a Gauss
//!   point of the element the surface cuts is wholly in or out, up to a quarter of that 1 m
//!   element's load; 0.002 % while the crest is above the mean level and no element is cut).

mod common;

use hydrofmu_host::fea::{Beam, BeamLoads, BeamSection, MorisonCoefficients, Water};
use hydrofmu_host::mbd::{Attachment, Joint, JointType, Load, StaticOptions, System};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::sync::Arc;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn welded(
    beam: Beam,
    base: Vector3<f64>,
    axis: Vector3<f64>,
    loads: Vec<Box<dyn Load>>,
    gravity: f64,
) -> System {
    let joints = vec![Joint::between(
        "base".into(),
        JointType::Fixed,
        Attachment::BeamNode { beam: 0, node: 0 },
        Attachment::Ground(base),
        axis,
    )];
    System::with_meshes(
        vec![],
        vec![],
        vec![beam],
        joints,
        loads,
        gravity,
        0.9,
        1e-10,
        40,
    )
}

#[test]
fn test_beam_in_water_buoyancy_of_a_column() {
    let sec = BeamSection {
        mass_per_length: 2000.0,
        torsional_inertia: 100.0,
        ea: 1e11,
        eiy: 1e11,
        eiz: 1e11,
        gj: 1e11,
        damping: 0.0,
        elastic_center: [0.0; 2],
        mass_center: [0.0; 2],
        eiyz: 0.0,
    };
    let (n, d, depth, height) = (20, 2.0, 30.0, 10.0);
    let (a, b) = (
        Vector3::new(0.0, 0.0, -depth),
        Vector3::new(0.0, 0.0, height),
    );
    let beam = Beam::straight("column", a, b, Vector3::x(), n, |_| sec);
    let water = Arc::new(Water::still(RHO, Some(depth)));
    let loads: Vec<Box<dyn Load>> = vec![Box::new(BeamLoads::new(
        0,
        water,
        vec![d; n],
        MorisonCoefficients::default(),
    ))];
    let mut sys = welded(beam, a, Vector3::z(), loads, G);
    sys.solve_static(&StaticOptions {
        tolerance: 1e-12,
        max_iterations: 50,
        hold_bodies: true,
    })
    .unwrap();
    // the weld's force on the base node (the whole beam's load ends there; the end element's
    // own force leaves out the half element lumped at the node)
    let f = sys.joint_force_on_a(0);
    let weight = sec.mass_per_length * G * (depth + height);
    let buoyancy = RHO * G * PI * d * d / 4.0 * depth;
    eprintln!(
        "column: the weld holds it with {:.3} N (weight {weight:.3} N − buoyancy {buoyancy:.3} N = \
         {:.3} N), horizontal {:.2e} {:.2e}",
        f[2],
        weight - buoyancy,
        f[0],
        f[1]
    );
    assert!(
        (f[2] - (weight - buoyancy)).abs() < 1e-9 * weight,
        "{} vs {}",
        f[2],
        weight - buoyancy
    );
    assert!(f[0].abs() < 1e-6 && f[1].abs() < 1e-6);
}

#[test]
fn test_beam_in_water_added_mass_frequencies() {
    let sec = BeamSection {
        mass_per_length: 100.0,
        torsional_inertia: 2.0,
        ea: 1e10,
        eiy: 3e7,
        eiz: 2e7,
        gj: 1e7,
        damping: 0.0,
        elastic_center: [0.0; 2],
        mass_center: [0.0; 2],
        eiyz: 0.0,
    };
    let (n, l, d, can) = (20, 10.0, 0.5, 1.0);
    let a = Vector3::new(0.0, 0.0, -20.0);
    let beam = Beam::straight(
        "arm",
        a,
        a + Vector3::new(l, 0.0, 0.0),
        Vector3::z(),
        n,
        |_| sec,
    );
    let water = Arc::new(Water::still(RHO, Some(50.0)));
    let morison = MorisonCoefficients {
        cdn: 0.0,
        cdt: 0.0,
        can,
        cat: 0.5,
    };
    let loads: Vec<Box<dyn Load>> = vec![Box::new(BeamLoads::new(0, water, vec![d; n], morison))];
    let mut sys = welded(beam, a, Vector3::x(), loads, 0.0);
    let w = sys.natural_frequencies().unwrap();
    let m = sec.mass_per_length + RHO * PI * d * d / 4.0 * can;
    let bend = |ei: f64, beta: f64| beta * beta * (ei / (m * l.powi(4))).sqrt();
    let expected = [
        ("bending 1 (EI_z)", bend(sec.eiz, 1.875_104_068_7)),
        ("bending 2 (EI_z)", bend(sec.eiz, 4.694_091_133_0)),
        ("bending 1 (EI_y)", bend(sec.eiy, 1.875_104_068_7)),
        ("bending 2 (EI_y)", bend(sec.eiy, 4.694_091_133_0)),
        (
            "torsion 1",
            PI / 2.0 * (sec.gj / sec.torsional_inertia).sqrt() / l,
        ),
    ];
    for (name, we) in expected {
        let best = w
            .iter()
            .map(|x| (x - we).abs() / we)
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "submerged cantilever {name}: {we:.4} rad/s (with m + ρAC_an = {m:.1} kg/m), nearest \
             computed within {:.4} %",
            100.0 * best
        );
        assert!(best < 5e-3, "{name}: {best}");
    }
    // the dry frequency is not among them: the added mass is in
    let dry = 1.875_104_068_7f64.powi(2) * (sec.eiz / (sec.mass_per_length * l.powi(4))).sqrt();
    assert!(
        w.iter().all(|x| (x - dry).abs() / dry > 0.05),
        "a dry bending frequency {dry} remains"
    );
}

/// A stiff column welded to the seabed, 1 m across, through the surface of 20 m of water in a
/// regular wave (H 2 m, T 8 s, ramped over one period), Cdn 1.0, Can 1.0, from a case file (so
/// the case keys are in the check).
const COLUMN_IN_WAVES: &str = r#"
[simulation]
duration = 24.0
dt = 0.02

[environment]
water_depth = 20.0
rho = 1025.0

[waves]
type = "regular"
height = 2.0
period = 8.0
ramp = 8.0

[[bodies]]
name = "buoy"
mass = 1e5
inertia = [1e6, 1e6, 1e6]
cg = [50.0, 0.0, 0.0]
fixed = true

[[beams]]
name = "column"
start = [0.0, 0.0, -20.0]
end = [0.0, 0.0, 5.0]
n_elements = 25
damping = 0.002
base = { body = "ground" }
Cdn = 1.0
Can = 1.0
stations = [{ s = 0.0, mass_per_length = 500.0, EA = 1e12, EIy = 1e12, EIz = 1e12, GJ = 1e12,
  torsional_inertia = 100.0, diameter = 1.0 }]
"#;

#[test]
fn test_beam_in_water_morison_base_shear_in_waves() {
    let case = common::load_case_text("beams_in_water", "column", COLUMN_IN_WAVES);
    let rec = hydrofmu_host::run::run_in_memory(&case).unwrap();
    let (t, fx) = (
        rec.column("time").unwrap(),
        rec.column("column.base_Fy").unwrap(),
    );
    // Morison's force on the rigid column from the same wave field, integrated by the midpoint
    // rule over its wetted length z ∈ [−20, min(η, 0)] (below the instantaneous surface; no
    // stretching: the kinematics are zero above the mean level)
    let field = hydrofmu::waves::WaveField::new(
        hydrofmu::waves::WaveSpec::Regular {
            height: 2.0,
            period: 8.0,
            direction: 0.0,
        },
        hydrofmu::waves::Ramp::new(8.0),
        Some(20.0),
        9.81,
    )
    .unwrap();
    let (dia, cd, ca) = (1.0, 1.0, 1.0);
    let area = PI * dia * dia / 4.0;
    let morison = |time: f64| {
        let nz = 2000;
        let top = field.elevation(0.0, 0.0, time).min(0.0);
        let dz = (top + 20.0) / nz as f64;
        (0..nz)
            .map(|i| {
                let z = -20.0 + dz * (i as f64 + 0.5);
                let k = field.kinematics(0.0, 0.0, z, time, hydrofmu::waves::Stretching::None);
                let u = k.velocity[0];
                (RHO * area * (1.0 + ca) * k.acceleration[0] + 0.5 * RHO * dia * cd * u.abs() * u)
                    * dz
            })
            .sum::<f64>()
    };
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for (ti, fi) in t.iter().zip(&fx).filter(|(ti, _)| **ti >= 16.0) {
        let e = morison(*ti);
        worst = worst.max((fi - e).abs());
        peak = peak.max(e.abs());
    }
    eprintln!(
        "column in waves, t ∈ [16, 24] s: base shear vs Morison's integral: largest difference \
         {worst:.1} N of a peak {peak:.1} N ({:.3} %)",
        100.0 * worst / peak
    );
    assert!(peak > 1e4, "the wave loads are missing: peak {peak}");
    assert!(worst < 0.025 * peak, "{worst} of {peak}");
}
