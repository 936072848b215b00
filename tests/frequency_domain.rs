//! `hydrofmu_host::frequency_domain` — the linear frequency-domain response of a case built from
//! its own system (the linearization K, R, M, Φ_q of the host, the null space of the joints) —
//! against the hand-written oracle of `tests/support/frequency_domain.rs` (the joint kinematics
//! G, PTO damping and geometric stiffness written out per case): the IEA Task 10 sphere on its
//! heave joint with a PTO, RM3's two bodies on two prismatic joints with the PTO between them
//! (with and without body-to-body radiation), the OSWEC flap on its hinge (its stiffness from
//! the hinge's reaction), and an irregular sea.
//!
//! Both solve the same linear system by different routes (a null-space basis of Φ_q from an
//! eigen-decomposition vs. the explicit G; LU of a 12 × 12 vs. a 1 × 1 or 2 × 2 system), so they
//! agree to round-off: 1e-9 relative.

use hydrofmu::bem::BemData;
use hydrofmu_host::case::LoadedCase;
use hydrofmu_host::frequency_domain::FrequencyDomain;
use hydrofmu_host::sweep::stats::parse_stat;
use hydrofmu_verification::frequency_domain::{body_motion, response, rigid_mass};
use hydrofmu_verification::{load_edited_case, resource, set_key};
use std::f64::consts::PI;

/// Round-off agreement of two solutions of the same linear system (module docs).
const TOL: f64 = 1e-9;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// `resources/cases/<name>` with its coefficient file absolute and `edit` applied.
fn case(name: &str, bem: &str, edit: impl Fn(String) -> String) -> LoadedCase {
    load_edited_case(name, |t| {
        edit(t.replace(
            &format!("bem = \"../bem/{bem}\""),
            &format!(
                "bem = {:?}",
                resource(&format!("bem/{bem}")).display().to_string()
            ),
        ))
    })
}

/// The value of `COLUMN:STAT` by the host's frequency-domain model.
fn fd_stat(fd: &FrequencyDomain, spec: &str) -> f64 {
    fd.statistic(&parse_stat(spec).unwrap())
        .unwrap()
        .unwrap_or_else(|| panic!("{spec}: no frequency-domain value"))
}

/// The sphere (sphere_regular_1.toml: heave joint, PTO 398736.034 N·s/m to the ground) at the
/// periods 2–16 s: heave amplitude and phase and mean PTO power against the oracle with G = e_z.
#[test]
fn test_sphere_heave_and_power_match_the_oracle() {
    const C: f64 = 398736.034;
    let d = BemData::read(resource("bem/sphere.h5")).unwrap();
    let mut g = vec![vec![0.0]; 6];
    g[2][0] = 1.0;
    let m = [rigid_mass(261.8e3, [2.618e6; 3])];
    for period in [2.0, 3.0, 4.5, 6.0, 9.0, 16.0] {
        let c = case("sphere_regular_1.toml", "sphere.h5", |t| {
            set_key(t, "period", &format!("{period:?}"))
        });
        let fd = FrequencyDomain::of_case(&c).unwrap();
        let (omega, a) = (2.0 * PI / period, 0.5 * c.case.waves.height.unwrap());
        let q = response(&d, omega, 0, &m, &g, &[vec![0.0]], &[vec![C]])[0];
        let amp = fd_stat(&fd, "sphere.z:amplitude");
        let phase = fd_stat(&fd, "sphere.z:phase");
        let power = fd_stat(&fd, "pto.power:mean");
        let p_ref = 0.5 * C * (omega * q.norm() * a).powi(2);
        eprintln!(
            "sphere T {period} s: |z| {amp:.6e} m (oracle {:.6e}), phase {phase:.4}° ({:.4}°), \
             P {power:.6e} W ({p_ref:.6e})",
            q.norm() * a,
            q.arg().to_degrees()
        );
        assert!(rel(amp, q.norm() * a) < TOL, "T {period}: amplitude");
        assert!(
            (phase - q.arg().to_degrees()).abs() < 1e-7,
            "T {period}: phase"
        );
        assert!(rel(power, p_ref) < TOL, "T {period}: power");
        // velocities are iω times the positions
        let v = fd_stat(&fd, "sphere.vz:amplitude");
        assert!(rel(v, omega * amp) < TOL);
    }
}

/// RM3 (rm3_regular.toml: spar on a heave joint, float sliding on the spar, PTO between): float
/// and spar heave and PTO power against the oracle's 12-dof system in the joint coordinates
/// (spar heave, float stroke), with the full float–spar radiation blocks and without them
/// (`body_to_body = false`, the oracle given the file without its cross blocks).
#[test]
fn test_rm3_two_bodies_match_the_oracle() {
    const C: f64 = 1.2e6;
    for b2b in [true, false] {
        let mut d = BemData::read(resource("bem/rm3.h5")).unwrap();
        if !b2b {
            assert!(d.without_body_interaction());
        }
        let mut g = vec![vec![0.0; 2]; 12];
        g[8][0] = 1.0;
        g[2][0] = 1.0;
        g[2][1] = 1.0;
        let mass = |b: usize| d.rho * d.bodies[b].disp_vol;
        let m = [
            rigid_mass(mass(0), [20907301.0, 21306090.66, 37085481.11]),
            rigid_mass(mass(1), [94419614.57, 94407091.24, 28542224.82]),
        ];
        let kq = vec![vec![0.0; 2]; 2];
        let cq = vec![vec![0.0, 0.0], vec![0.0, C]];
        for period in [5.0, 8.0, 11.0] {
            let c = case("rm3_regular.toml", "rm3.h5", |t| {
                let t = set_key(t, "period", &format!("{period:?}"));
                if b2b {
                    t
                } else {
                    t.replacen("[hydro]\n", "[hydro]\nbody_to_body = false\n", 1)
                }
            });
            let fd = FrequencyDomain::of_case(&c).unwrap();
            let (omega, a) = (2.0 * PI / period, 0.5 * c.case.waves.height.unwrap());
            let q = response(&d, omega, 0, &m, &g, &kq, &cq);
            let x = body_motion(&g, &q);
            let cases = [
                ("float.z:amplitude", x[2].norm() * a),
                ("spar.z:amplitude", x[8].norm() * a),
                ("float.z:phase", x[2].arg().to_degrees()),
                (
                    "pto.power:mean",
                    0.5 * C * (omega * q[1].norm() * a).powi(2),
                ),
            ];
            for (spec, want) in cases {
                let got = fd_stat(&fd, spec);
                eprintln!("RM3 b2b {b2b} T {period} s: {spec} {got:.6e} (oracle {want:.6e})");
                assert!(
                    rel(got, want) < TOL,
                    "{spec} T {period} b2b {b2b}: {got} vs {want}"
                );
            }
        }
    }
}

/// The OSWEC flap on its hinge at z = −8.9 m (oswec_regular_1.toml, no PTO): pitch per metre of
/// wave against the oracle with G = (z_cg − z_hinge, 0, 0, 0, 1, 0) and the geometric stiffness
/// (ρgV − mg)(z_cg − z_hinge) of the constant net vertical force at the CG swinging about the
/// hinge, which the host has from the hinge's reaction (`System::geometric_stiffness`); without it
/// the response near resonance would be off by a factor of ten (printed). Tolerance 1e-7: the
/// host takes that stiffness by central differences (ε = 1e-6, ≤ 1e-10 relative) and the
/// response near resonance magnifies it ~100×.
#[test]
fn test_oswec_hinge_matches_the_oracle() {
    const MASS: f64 = 127_000.0;
    const LEVER: f64 = -3.9 - -8.9;
    let d = BemData::read(resource("bem/oswec.h5")).unwrap();
    let mut g = vec![vec![0.0]; 12];
    g[0][0] = LEVER;
    g[4][0] = 1.0;
    let k_geo = (d.rho * d.g * d.bodies[0].disp_vol - MASS * d.g) * LEVER;
    let m = [rigid_mass(MASS, [1.85e6; 3]), [[0.0; 6]; 6]];
    for period in [4.0, 10.0, 20.0] {
        let c = case("oswec_regular_1.toml", "oswec.h5", |t| {
            set_key(t, "period", &format!("{period:?}"))
        });
        let fd = FrequencyDomain::of_case(&c).unwrap();
        let (omega, a) = (2.0 * PI / period, 0.5 * c.case.waves.height.unwrap());
        let q = response(&d, omega, 0, &m, &g, &[vec![k_geo]], &[vec![0.0]])[0];
        let without = response(&d, omega, 0, &m, &g, &[vec![0.0]], &[vec![0.0]])[0];
        let got = fd_stat(&fd, "flap.ry:amplitude");
        eprintln!(
            "OSWEC T {period} s: |θ| {got:.6e} rad (oracle {:.6e}; without the geometric \
             stiffness {:.6e})",
            q.norm() * a,
            without.norm() * a,
        );
        assert!(rel(got, q.norm() * a) < 1e-7, "T {period}");
        let surge = fd_stat(&fd, "flap.x:amplitude");
        assert!(
            rel(surge, LEVER * q.norm() * a) < 1e-7,
            "T {period}: surge of the CG"
        );
    }
}

/// RM3 in rm3_irregular.toml's JONSWAP sea: the std of the float's heave and the mean PTO power
/// are the sums over the run's own wave components of the oracle's |x̂|² a²/2 and ½cω²|ŝ|²a²;
/// the amplitude at "the" wave frequency has no value in an irregular sea.
#[test]
fn test_rm3_irregular_sums_over_the_components() {
    const C: f64 = 1.2e6;
    let d = BemData::read(resource("bem/rm3.h5")).unwrap();
    let c = case("rm3_irregular.toml", "rm3.h5", |t| t);
    let fd = FrequencyDomain::of_case(&c).unwrap();
    let mut g = vec![vec![0.0; 2]; 12];
    g[8][0] = 1.0;
    g[2][0] = 1.0;
    g[2][1] = 1.0;
    let mass = |b: usize| d.rho * d.bodies[b].disp_vol;
    // (the inertias do not enter: nothing rotates)
    let m = [rigid_mass(mass(0), [1.0; 3]), rigid_mass(mass(1), [1.0; 3])];
    let (kq, cq) = (vec![vec![0.0; 2]; 2], vec![vec![0.0, 0.0], vec![0.0, C]]);
    let (mut var, mut power) = (0.0, 0.0);
    assert!(fd.components().len() > 100);
    for comp in fd.components() {
        let q = response(&d, comp.omega, 0, &m, &g, &kq, &cq);
        let x = body_motion(&g, &q);
        var += (x[2].norm() * comp.amplitude).powi(2) / 2.0;
        power += 0.5 * C * (comp.omega * q[1].norm() * comp.amplitude).powi(2);
    }
    let (std, p) = (fd_stat(&fd, "float.z:std"), fd_stat(&fd, "pto.power:mean"));
    eprintln!(
        "RM3 irregular: std float heave {std:.6} m (oracle {:.6}), power {p:.1} W ({power:.1})",
        var.sqrt()
    );
    assert!(rel(std, var.sqrt()) < TOL && rel(p, power) < TOL);
    assert!(rel(fd_stat(&fd, "float.z:significant"), 4.0 * var.sqrt()) < TOL);
    let amp = fd.statistic(&parse_stat("float.z:amplitude").unwrap());
    assert_eq!(amp, Ok(None));
}
