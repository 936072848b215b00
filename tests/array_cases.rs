//! WEC farms (issue 16 item 3): arrays of the IEA OES Task 10 sphere with hydrodynamic
//! interaction (resources/cases/array_<layout>_irregular.toml, coefficients
//! resources/bem/sphere_array_<layout>.h5 by resources/bem/sphere_array.py), each sphere heaving
//! on its own PTO, checked against the multibody frequency-domain solution of the same
//! coefficients; the interaction factor q = P_array / (N · P_isolated) reported per layout
//! against the single sphere of the same mesh (sphere_array_1x1.h5).
//!
//! The frequency-domain solution is that of the time-domain model itself
//! ([`response_of_kernel`]: A∞ and the kernel K(t) the run convolves, computed from B(ω) on the
//! run's 0.05 s step over 20 s, as the host does for a file without K(t)), over the run's own
//! wave components: σ_i² = Σ_k |ẑ_i(ω_k)|² a_k²/2 and P_i = Σ_k ½ c ω_k² |ẑ_i(ω_k)|² a_k².
//! Statistics over one repeat period of the component grid (1000 s, after the 100 s ramp and
//! 50 s of transients), where the components' cross terms cancel: 1 % is the bound.

use hydrofmu::bem::irf::{IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use hydrofmu::waves::{Ramp, Spectrum, WaveField, WaveSpec};
use hydrofmu_host::case::LoadedCase;
use hydrofmu_host::run::run_in_memory;
use hydrofmu_verification::frequency_domain::{response_of_kernel, rigid_mass};
use hydrofmu_verification::{load_edited_case, resource};

/// PTO damping of every sphere (N·s/m), as in the cases.
const PTO_DAMPING: f64 = 1.0e5;

/// Per body: heave standard deviation (m) and mean PTO power (W).
type Stats = Vec<(f64, f64)>;

/// The case of `layout`, with `body_to_body = false` when `b2b` is false.
fn farm_case(layout: &str, b2b: bool) -> LoadedCase {
    load_edited_case(&format!("array_{layout}_irregular.toml"), |text| {
        let bem = resource(&format!("bem/sphere_array_{layout}.h5"));
        let hydro = format!(
            "[hydro]\nbem = {:?}\nbody_to_body = {b2b}\n",
            bem.display().to_string()
        );
        text.replace(
            &format!("[hydro]\nbem = \"../bem/sphere_array_{layout}.h5\"\n"),
            &hydro,
        )
    })
}

/// Heave std and mean PTO power of each body over 150 s < t ≤ 1150 s of the run.
fn time_domain(c: &LoadedCase) -> Stats {
    let rec = run_in_memory(c).unwrap();
    let time = rec.column("time").unwrap();
    let sel: Vec<usize> = (0..time.len())
        .filter(|&i| time[i] > 150.0 && time[i] <= 1150.0)
        .collect();
    let mean = |y: &[f64]| sel.iter().map(|&i| y[i]).sum::<f64>() / sel.len() as f64;
    c.case
        .bodies
        .iter()
        .map(|b| {
            let z = rec.column(&format!("{}.z", b.name)).unwrap();
            let m = mean(&z);
            let var = sel.iter().map(|&i| (z[i] - m).powi(2)).sum::<f64>() / sel.len() as f64;
            let p = rec.column(&format!("pto_{}.power", b.name)).unwrap();
            (var.sqrt(), mean(&p).abs())
        })
        .collect()
}

/// The frequency-domain statistics of the case's sea for the coefficients `d` (heave only,
/// each body on a PTO to the ground).
fn frequency_domain(c: &LoadedCase, d: &BemData) -> Stats {
    let n = d.n_bodies();
    let dt = c.case.simulation.dt;
    let irf = RadiationIrf::compute(
        d,
        &IrfOptions {
            radiation_dt: dt,
            ..IrfOptions::default()
        },
    );
    let rho = d.rho;
    let mass: Vec<_> = d
        .bodies
        .iter()
        .map(|b| rigid_mass(rho * b.disp_vol, [2.618e6; 3]))
        .collect();
    let mut g = vec![vec![0.0; n]; 6 * n];
    for i in 0..n {
        g[6 * i + 2][i] = 1.0;
    }
    let k_q = vec![vec![0.0; n]; n];
    let mut c_q = vec![vec![0.0; n]; n];
    for (i, row) in c_q.iter_mut().enumerate() {
        row[i] = PTO_DAMPING;
    }
    let w = &c.case.waves;
    let spec = WaveSpec::Irregular {
        spectrum: Spectrum::Jonswap {
            gamma: w.gamma.unwrap(),
        },
        hs: w.hs.unwrap(),
        tp: w.tp.unwrap(),
        direction: 0.0,
        seed: w.seed.unwrap(),
        n_frequencies: w.n_frequencies.unwrap(),
        omega_min: w.omega_min.unwrap(),
        omega_max: w.omega_max.unwrap(),
    };
    let field = WaveField::new(spec, Ramp::none(), d.water_depth, d.g).unwrap();
    let mut out = vec![(0.0, 0.0); n];
    for comp in field.components() {
        let q = response_of_kernel(d, &irf, comp.omega, 0, &mass, &g, &k_q, &c_q);
        for (i, o) in out.iter_mut().enumerate() {
            let z = q[i].norm() * comp.amplitude;
            o.0 += z * z / 2.0;
            o.1 += 0.5 * PTO_DAMPING * (comp.omega * z).powi(2);
        }
    }
    out.into_iter().map(|(v, p)| (v.sqrt(), p)).collect()
}

/// Runs `layout` and checks every body's heave std and PTO power within 1 % of the frequency
/// domain; returns (time-domain, frequency-domain) statistics.
fn check_layout(layout: &str, b2b: bool) -> (Stats, Stats) {
    let c = farm_case(layout, b2b);
    let td = time_domain(&c);
    let mut d = BemData::read(resource(&format!("bem/sphere_array_{layout}.h5"))).unwrap();
    if !b2b {
        d.without_body_interaction();
    }
    let fd = frequency_domain(&c, &d);
    for (b, (t, f)) in c.case.bodies.iter().zip(td.iter().zip(&fd)) {
        eprintln!(
            "array {layout} (body_to_body = {b2b}) {}: heave std {:.4} m (FD {:.4}, {:+.3} %), \
             PTO power {:.2} kW (FD {:.2} kW, {:+.3} %)",
            b.name,
            t.0,
            f.0,
            100.0 * (t.0 / f.0 - 1.0),
            t.1 / 1e3,
            f.1 / 1e3,
            100.0 * (t.1 / f.1 - 1.0)
        );
        assert!((t.0 / f.0 - 1.0).abs() <= 0.01, "{layout} {}: std", b.name);
        assert!(
            (t.1 / f.1 - 1.0).abs() <= 0.01,
            "{layout} {}: power",
            b.name
        );
    }
    (td, fd)
}

/// The mean PTO power of the single sphere (sphere_array_1x1.h5) in the same sea, frequency
/// domain (its own time-domain run is checked like the arrays); computed once for all tests.
fn isolated_power() -> f64 {
    static P1: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *P1.get_or_init(|| check_layout("1x1", true).1[0].1)
}

/// Reports q = Σ P_i / (N · P_isolated) of the time-domain and frequency-domain runs.
fn report_q(layout: &str, td: &Stats, fd: &Stats, p1: f64) -> (f64, f64) {
    let n = td.len() as f64;
    let q_td = td.iter().map(|s| s.1).sum::<f64>() / (n * p1);
    let q_fd = fd.iter().map(|s| s.1).sum::<f64>() / (n * p1);
    eprintln!("array {layout}: interaction factor q = {q_td:.4} (frequency domain {q_fd:.4})");
    (q_td, q_fd)
}

/// Two spheres one behind the other along the waves, with and without body-to-body radiation:
/// each within 1 % of its own frequency-domain solution, and the two differ by more than 1 % in
/// the lee sphere's heave (the interaction the switch drops is seen).
#[test]
fn test_array_2x1_matches_frequency_domain_with_and_without_interaction() {
    let p1 = isolated_power();
    let (td, fd) = check_layout("2x1", true);
    report_q("2x1", &td, &fd, p1);
    let (td0, _) = check_layout("2x1", false);
    let lee = (td[1].0 / td0[1].0 - 1.0).abs();
    assert!(lee > 0.01, "the interaction is seen: {lee}");
}

/// Checks `layout` with interaction against the frequency domain (every sphere within 1 %) and
/// its time-domain interaction factor q within 1 % of the frequency domain's.
fn check_farm(layout: &str) {
    let p1 = isolated_power();
    let (td, fd) = check_layout(layout, true);
    let (q_td, q_fd) = report_q(layout, &td, &fd, p1);
    assert!((q_td / q_fd - 1.0).abs() <= 0.01);
}

/// The 2 × 2 array: every sphere within 1 % of the frequency domain; q reported.
#[test]
fn test_array_2x2_matches_frequency_domain() {
    check_farm("2x2");
}

/// The 3 × 3 array (54 × 54 radiation blocks): every sphere within 1 % of the frequency
/// domain; q reported.
#[test]
fn test_array_3x3_matches_frequency_domain() {
    check_farm("3x3");
}
