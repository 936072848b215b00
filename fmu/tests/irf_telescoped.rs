//! The radiation IRF's shared-cosine (telescoped) evaluation (`RadiationIrf::compute`) equals the
//! per-interval Filon rule (`cos_sin_transform`, the module's definition of the quadrature) for
//! every kernel and every 7th sample — same sum, so the bound is rounding: 1e-10 of the kernel
//! matrix's largest value. Data: `resources/bem/sphere.h5` and, with `$HYDRO_REFERENCE_DIR`, the
//! two-body WAMIT RM3 run (144 kernels, many small cross terms).

use hydrofmu::bem::irf::{cos_sin_transform, IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use std::f64::consts::PI;
use std::path::PathBuf;

#[test]
fn test_irf_telescoped_equals_per_interval_rule() {
    let mut files =
        vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5")];
    match std::env::var_os("HYDRO_REFERENCE_DIR") {
        Some(d) => files.push(PathBuf::from(d).join("bem/wamit/rm3/rm3.out")),
        None => eprintln!("HYDRO_REFERENCE_DIR not set: RM3 case skipped"),
    }
    for path in files {
        let bem = BemData::read(&path).unwrap();
        let irf = RadiationIrf::compute(&bem, &IrfOptions::default());
        let n = bem.n_dof();
        let scale = irf.k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut worst: f64 = 0.0;
        for i in 0..n {
            for j in 0..n {
                let f: Vec<f64> = (0..bem.omega.len())
                    .map(|q| bem.radiation_damping[[q, i, j]])
                    .collect();
                for (m, &t) in irf.t.iter().enumerate().step_by(7) {
                    let want = if f.iter().all(|v| *v == 0.0) {
                        0.0
                    } else {
                        2.0 / PI * cos_sin_transform(&bem.omega, &f, t).0
                    };
                    worst = worst.max((irf.k[[m, i, j]] - want).abs());
                }
            }
        }
        eprintln!(
            "{}: max |telescoped − per-interval| = {worst:e} (max |K| = {scale:e})",
            path.display()
        );
        assert!(
            scale > 0.0 && worst <= 1e-10 * scale,
            "{}: {worst:e} vs {scale:e}",
            path.display()
        );
    }
}
