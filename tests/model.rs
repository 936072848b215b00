//! `HydroModel` (paper eqs. 7–9): the force sum, hydrostatics with buoyancy, A∞ kept out of the
//! force, and input checks. Reference: ../shared/reference/bem/bemio/sphere_wamit.h5.

use hydrofmu::bem::BemData;
use hydrofmu::model::{HydroForces, HydroModel, HydroModelOptions};
use hydrofmu::waves::{Ramp, WaveField, WaveSpec};
use hydrofmu_verification::reference_file;

fn model(test: &str, opts: HydroModelOptions) -> Option<HydroModel> {
    let d = BemData::read(reference_file(test, "bem/bemio/sphere_wamit.h5")?).unwrap();
    let w = WaveField::new(WaveSpec::Still, Ramp::none(), d.water_depth, d.g).unwrap();
    Some(HydroModel::new(d, w, opts).unwrap())
}

/// Eq. 9 at a static offset: F3 = ρgV − K33 Δz, M5 = −K55 θ. And K55 about the CG is the full
/// restoring term ρg(I_wp + V(z_b − z_g)) with I_wp = πR⁴/4 (R = 5 m), z_b = −1.874766 (file cb),
/// z_g = −2: the file's matrix includes the weight moment arm (docs/architecture.md), within 1 %.
#[test]
fn test_model_hydrostatics_static_offset() {
    let Some(mut m) = model(
        "test_model_hydrostatics_static_offset",
        HydroModelOptions::default(),
    ) else {
        return;
    };
    let d = m.bem().clone();
    let (rho, g, v) = (d.rho, d.g, d.bodies[0].disp_vol);
    let k = d.bodies[0].k_hs.clone();
    let mut f = HydroForces::zeros(6);
    let mut q = m.equilibrium_positions();
    m.evaluate(0.0, &q, &[0.0; 6], None, &mut f).unwrap();
    assert!(
        (f.hydrostatic[2] - rho * g * v).abs() < 1e-6,
        "buoyancy at rest"
    );
    assert!(f
        .hydrostatic
        .iter()
        .enumerate()
        .all(|(i, x)| i == 2 || x.abs() < 1e-9));
    q[2] += 0.3;
    q[4] += 0.05;
    m.evaluate(0.0, &q, &[0.0; 6], None, &mut f).unwrap();
    assert!((f.hydrostatic[2] - (rho * g * v - k[[2, 2]] * 0.3 - k[[2, 4]] * 0.05)).abs() < 1e-6);
    assert!((f.hydrostatic[4] - (-k[[4, 4]] * 0.05 - k[[4, 2]] * 0.3)).abs() < 1e-6);
    let iwp = std::f64::consts::PI * 5f64.powi(4) / 4.0;
    let k55 = rho * g * (iwp + v * (-1.874766 - -2.0));
    assert!(
        (k[[4, 4]] - k55).abs() < 0.01 * k55,
        "K55 {} vs {k55}",
        k[[4, 4]]
    );
}

/// A∞ is exposed as a 6N×6N matrix and never applied as a force — unless `added_mass_in_force`,
/// where total = F_h − A∞ q̈ exactly.
#[test]
fn test_model_added_mass_not_a_force() {
    let Some(mut m) = model(
        "test_model_added_mass_not_a_force",
        HydroModelOptions::default(),
    ) else {
        return;
    };
    assert_eq!(m.added_mass().shape(), &[6, 6]);
    assert!((m.added_mass()[[2, 2]] - 130_877.0).abs() < 131.0);
    let q = m.equilibrium_positions();
    let v = [0.0, 0.0, 0.2, 0.0, 0.0, 0.0];
    let a = [1.0, 2.0, 30.0, 0.1, 0.2, 0.3];
    let (mut f1, mut f2) = (HydroForces::zeros(6), HydroForces::zeros(6));
    m.evaluate(0.0, &q, &v, Some(&a), &mut f1).unwrap();
    m.evaluate(0.0, &q, &v, None, &mut f2).unwrap();
    assert_eq!(f1, f2, "acceleration ignored without added_mass_in_force");
    let Some(mut mi) = model(
        "test_model_added_mass_not_a_force",
        HydroModelOptions {
            added_mass_in_force: true,
            ..Default::default()
        },
    ) else {
        return;
    };
    let mut f3 = HydroForces::zeros(6);
    mi.evaluate(0.0, &q, &v, Some(&a), &mut f3).unwrap();
    for i in 0..6 {
        let am: f64 = (0..6).map(|j| mi.added_mass()[[i, j]] * a[j]).sum();
        assert!((f3.total[i] - (f1.total[i] - am)).abs() <= 1e-9 * am.abs().max(1.0));
    }
}

/// Total = hydrostatic + radiation + excitation, and evaluation has no side effect.
#[test]
fn test_model_sum_and_purity() {
    let Some(d) = reference_file("test_model_sum_and_purity", "bem/bemio/sphere_wamit.h5") else {
        return;
    };
    let d = BemData::read(d).unwrap();
    let w = WaveField::new(
        WaveSpec::Regular {
            height: 1.0,
            period: 7.0,
            direction: 0.0,
        },
        Ramp::none(),
        d.water_depth,
        d.g,
    )
    .unwrap();
    let mut m = HydroModel::new(d, w, HydroModelOptions::default()).unwrap();
    let mut q = m.equilibrium_positions();
    let mut f = HydroForces::zeros(6);
    let mut first = None;
    for s in 0..300 {
        let t = s as f64 * 0.01;
        q[2] = -2.0 + 0.1 * (t).sin();
        let v = [0.0, 0.0, 0.1 * t.cos(), 0.0, 0.0, 0.0];
        m.evaluate(t, &q, &v, None, &mut f).unwrap();
        let again = {
            let mut g = HydroForces::zeros(6);
            m.evaluate(t, &q, &v, None, &mut g).unwrap();
            g
        };
        assert_eq!(f, again);
        for i in 0..6 {
            assert_eq!(
                f.total[i],
                f.hydrostatic[i] + f.radiation[i] + f.excitation[i]
            );
        }
        if s == 299 {
            first = Some(f.radiation[2]);
        }
        m.commit(t, &v).unwrap();
    }
    assert!(first.unwrap().abs() > 0.0, "radiation acts after motion");
    m.reset();
    m.evaluate(0.0, &m.equilibrium_positions(), &[0.0; 6], None, &mut f)
        .unwrap();
    assert_eq!(f.radiation, vec![0.0; 6], "reset forgets the history");
}

/// Bad inputs are errors naming the quantity: wrong length, NaN, time before the history.
#[test]
fn test_model_rejects_bad_input() {
    let Some(mut m) = model("test_model_rejects_bad_input", HydroModelOptions::default()) else {
        return;
    };
    let mut f = HydroForces::zeros(6);
    let q = m.equilibrium_positions();
    let e = m
        .evaluate(0.0, &q[..5], &[0.0; 6], None, &mut f)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("position") && e.contains('5') && e.contains('6'),
        "{e}"
    );
    let mut v = [0.0; 6];
    v[3] = f64::NAN;
    let e = m
        .evaluate(0.0, &q, &v, None, &mut f)
        .unwrap_err()
        .to_string();
    assert!(e.contains("velocity[3]") && e.contains("NaN"), "{e}");
    let e = m
        .evaluate(f64::INFINITY, &q, &[0.0; 6], None, &mut f)
        .unwrap_err()
        .to_string();
    assert!(e.contains("inf"), "{e}");
    m.commit(2.0, &[0.0; 6]).unwrap();
    let e = m
        .evaluate(1.0, &q, &[0.0; 6], None, &mut f)
        .unwrap_err()
        .to_string();
    assert!(e.contains("before"), "{e}");
}
