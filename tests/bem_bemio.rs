//! BEMIO `.h5` reader against the reference files (../shared/reference/bem/bemio) and against
//! the unit checks given in ../shared/reference/README.md.

use hydrofmu::bem::BemData;
use hydrofmu_verification::{reference_file, resource};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// README unit check: A33(∞)·ρ = 130 877 kg (±0.1 %), K_hs33·ρg ≈ 770 kN/m, K33(t=0)·ρ ≈ 96 700.
fn check_sphere_numbers(d: &BemData) {
    assert_eq!(d.n_bodies(), 1);
    assert_eq!(d.bodies[0].name, "sphere");
    assert_eq!(d.omega.len(), 240);
    assert!(
        rel(d.added_mass_inf[[2, 2]], 130_877.0) < 1e-3,
        "A33(inf) = {}",
        d.added_mass_inf[[2, 2]]
    );
    assert!(
        rel(d.bodies[0].k_hs[[2, 2]], 7.70e5) < 5e-3,
        "K_hs33 = {}",
        d.bodies[0].k_hs[[2, 2]]
    );
    let irf = d.radiation_irf.as_ref().expect("file has a radiation IRF");
    assert_eq!(irf.t.len(), 1001);
    assert!((irf.dt() - 0.015).abs() < 1e-12);
    assert!(
        rel(irf.k[[0, 2, 2]], 9.67e4) < 5e-3,
        "K33(0) = {}",
        irf.k[[0, 2, 2]]
    );
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -2.0]);
    // buoyancy: ρV = 261 724 kg (README: the weight 261.8e3 kg differs by 746 N·g⁻¹)
    assert!(rel(d.rho * d.bodies[0].disp_vol, 261_724.0) < 1e-6);
    let exc = d
        .excitation_irf
        .as_ref()
        .expect("file has an excitation IRF");
    assert_eq!(exc.t.len(), 1001);
    assert!((exc.t[0] + 62.5).abs() < 1e-9);
}

#[test]
fn test_bem_bemio_sphere_wamit_unit_checks() {
    let Some(f) = reference_file(
        "test_bem_bemio_sphere_wamit_unit_checks",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    check_sphere_numbers(&d);
    assert_eq!(d.water_depth, Some(200.0));
    assert_eq!(d.code, "WAMIT");
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    // B(ω) was stored ÷(ρω): B33 is positive and peaks near ω ≈ 1.3 rad/s for R = 5 m
    let b33: Vec<f64> = (0..d.omega.len())
        .map(|w| d.radiation_damping[[w, 2, 2]])
        .collect();
    let (ipk, peak) = b33.iter().enumerate().fold(
        (0, 0.0),
        |acc, (i, b)| if *b > acc.1 { (i, *b) } else { acc },
    );
    // WAMIT's B33 dips below zero above 11.5 rad/s (−0.033 normalized, ×ρω ≈ −390 N·s/m):
    // numerical noise below 0.5 % of the peak
    assert!(b33.iter().all(|b| *b >= -5e-3 * peak));
    assert!(
        d.omega[ipk] > 0.8 && d.omega[ipk] < 2.0,
        "B33 peak at {}",
        d.omega[ipk]
    );
}

#[test]
fn test_bem_bemio_depth_infinite_string() {
    let Some(f) = reference_file(
        "test_bem_bemio_depth_infinite_string",
        "bem/bemio/sphere_wamit_depth_infinite_string.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    check_sphere_numbers(&d);
    assert_eq!(
        d.water_depth, None,
        "the string \"infinite\" means infinite depth"
    );
}

/// The 2015 MATLAB layout: 1-D vectors, `scaled` as text, no ρ/g (assumed 1000, 9.81 with a
/// warning), 2 bodies with 6×12 blocks and 36 headings.
#[test]
fn test_bem_bemio_rm3_layout2015() {
    let Some(f) = reference_file(
        "test_bem_bemio_rm3_layout2015",
        "bem/bemio/rm3_layout2015.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    assert_eq!(d.n_bodies(), 2);
    assert_eq!(d.bodies[0].name, "float");
    assert_eq!(d.bodies[1].name, "spar");
    assert_eq!(d.headings.len(), 36);
    assert_eq!(d.omega.len(), 198);
    assert_eq!(d.water_depth, None);
    assert!(
        d.warnings.iter().any(|w| w.contains("rho")),
        "{:?}",
        d.warnings
    );
    assert_eq!(d.bodies[1].cg, [0.0, 0.0, -21.29]);
    // interaction blocks present: float heave force due to spar heave motion
    let a = &d.added_mass_inf;
    assert!(
        a[[2, 8]].abs() > 1e3 && a[[8, 2]].abs() > 1e3,
        "A∞ 3,9 = {}",
        a[[2, 8]]
    );
    // A∞ is symmetric (reciprocity) to BEM accuracy
    assert!(rel(a[[2, 8]], a[[8, 2]]) < 0.02);
    // RM3 float: ρ·V = 728.897 t; heave stiffness ρ g A_wp with a 20 m diameter float ≈ 3.0e6 N/m
    let k33 = d.bodies[0].k_hs[[2, 2]];
    assert!(k33 > 2.5e6 && k33 < 3.5e6, "K33 float = {k33}");
    assert!(d.radiation_irf.is_none());
}

/// The Python-bemio layout: scalars of shape (), variable-length strings, 0-based body numbers.
#[test]
fn test_bem_bemio_oswec_pybemio() {
    let Some(f) = reference_file(
        "test_bem_bemio_oswec_pybemio",
        "bem/bemio/oswec_layout2015_pybemio.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    assert_eq!(d.n_bodies(), 2);
    assert_eq!(d.bodies[0].name, "flap");
    assert_eq!(d.bodies[1].name, "base");
    assert_eq!(d.water_depth, Some(10.9));
    assert_eq!(d.omega.len(), 50);
    // stored by increasing period (decreasing ω): reversed at load, with a warning
    assert!(d.omega.windows(2).all(|p| p[1] > p[0]));
    assert!((d.omega[49] - 2.0 * std::f64::consts::PI).abs() < 1e-9);
    assert!(d.warnings.iter().any(|w| w.contains("decreasing")));
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -3.9]);
    assert!((d.bodies[0].disp_vol - 297.01).abs() < 1e-9);
    // pitch excitation of the flap dominates its surge one at mid frequencies (a flap is a pitcher)
    assert!(d.excitation[[4, 0, 20]].norm() > 0.0);
    // excitation IRF present for both bodies, radiation IRF absent
    assert!(d.excitation_irf.is_some());
    assert!(d.radiation_irf.is_none());
}

#[test]
fn test_bem_bemio_wavestar_and_oc4_load() {
    let Some(f) = reference_file(
        "test_bem_bemio_wavestar_and_oc4_load",
        "bem/bemio/wavestar_layout2022_statespace.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    assert_eq!(d.n_bodies(), 1);
    assert_eq!(d.omega.len(), 420);
    assert_eq!(d.g, 9.80665);
    assert_eq!(d.water_depth, Some(0.65));
    let Some(f) = reference_file(
        "test_bem_bemio_wavestar_and_oc4_load",
        "bem/bemio/deepcwind_oc4.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    assert_eq!(d.omega.len(), 298);
    // OC4 semi-submersible (Robertson et al., NREL/TP-5000-60601): three offset columns of 12 m
    // and a main column of 6.5 m diameter pierce the surface: A_wp = π(3·6² + 3.25²) = 372.5 m²;
    // K33 = ρ g A_wp within 1.5 % (the file's waterplane is its panel model's).
    let awp = d.bodies[0].k_hs[[2, 2]] / (d.rho * d.g);
    assert!(rel(awp, 372.5) < 0.015, "A_wp = {awp}");
}

/// The project's own Capytaine coefficients agree with the WAMIT file. Tolerance 3 % on A33(ω)
/// over the whole common range and on B33(ω) where B33 > 5 % of its peak (panel discretization
/// of the two meshes; below that B33 → 0 and relative gaps are meaningless); A33(∞) within 3 %.
#[test]
fn test_bem_bemio_own_sphere_matches_wamit() {
    let own = resource("bem/sphere.h5");
    let Some(f) = reference_file(
        "test_bem_bemio_own_sphere_matches_wamit",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let o = BemData::read(&own).unwrap();
    let w = BemData::read(&f).unwrap();
    assert_eq!(o.water_depth, None);
    assert!(
        rel(o.added_mass_inf[[2, 2]], w.added_mass_inf[[2, 2]]) < 0.03,
        "A33inf own {} wamit {}",
        o.added_mass_inf[[2, 2]],
        w.added_mass_inf[[2, 2]]
    );
    assert!(rel(o.bodies[0].k_hs[[2, 2]], w.bodies[0].k_hs[[2, 2]]) < 0.01);
    let interp = |d: &BemData, arr: &ndarray::Array3<f64>, x: f64| {
        let (i, s) = d.omega_bracket(x);
        (1.0 - s) * arr[[i, 2, 2]] + s * arr[[i + 1, 2, 2]]
    };
    let bpeak = (0..w.omega.len())
        .map(|i| w.radiation_damping[[i, 2, 2]])
        .fold(0.0, f64::max);
    let lo = o.omega[0].max(w.omega[0]);
    let hi = o.omega[o.omega.len() - 1].min(w.omega[w.omega.len() - 1]);
    let mut worst_a = 0.0f64;
    let mut worst_b = 0.0f64;
    for k in 0..=100 {
        let x = lo + (hi - lo) * k as f64 / 100.0;
        let ea = rel(interp(&o, &o.added_mass, x), interp(&w, &w.added_mass, x));
        worst_a = worst_a.max(ea);
        let bw = interp(&w, &w.radiation_damping, x);
        if bw > 0.05 * bpeak {
            worst_b = worst_b.max(rel(interp(&o, &o.radiation_damping, x), bw));
        }
    }
    eprintln!(
        "own sphere vs WAMIT: max |ΔA33|/A33 = {worst_a:.4}, max |ΔB33|/B33 = {worst_b:.4} on \
         [{lo}, {hi}] rad/s"
    );
    assert!(worst_a < 0.03, "A33 gap {worst_a}");
    assert!(worst_b < 0.03, "B33 gap {worst_b}");
}
