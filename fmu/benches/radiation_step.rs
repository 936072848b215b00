//! Benchmark (not a test): the per-step cost of the radiation force — convolution (eq. 10) and
//! the state-space realization — for 1, 2 and 3 bodies: one `force` (as a Newton iteration asks
//! it) and one `commit` per step, with random velocities, at the kernel's own step.
//!
//! Run: `cargo bench -p hydrofmu --bench radiation_step`. Data: the project's
//! `resources/bem/sphere.h5` (K(t): 2001 samples at 0.01 s). 2 and 3 bodies are synthetic: the
//! sphere's kernels repeated on the diagonal blocks (no body-to-body kernels), i.e. the work of
//! N decoupled spheres.

use hydrofmu::bem::irf::RadiationIrf;
use hydrofmu::forces::state_space::StateSpaceRadiation;
use hydrofmu::forces::Radiation;
use hydrofmu::BemData;
use ndarray::Array3;
use std::time::Instant;

fn replicate(irf: &RadiationIrf, nb: usize) -> RadiationIrf {
    let m = irf.t.len();
    let k = Array3::from_shape_fn((m, 6 * nb, 6 * nb), |(s, i, j)| {
        if i / 6 == j / 6 {
            irf.k[[s, i % 6, j % 6]]
        } else {
            0.0
        }
    });
    RadiationIrf {
        t: irf.t.clone(),
        k,
    }
}

fn main() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5");
    let d = BemData::read(&file).expect("resources/bem/sphere.h5");
    let base = d.radiation_irf.clone().expect("file has an IRF");
    let dt = base.dt();
    let steps = 20_000;
    println!(
        "{:>7} {:>14} {:>14} {:>10}",
        "bodies", "convolution", "state space", "SS states"
    );
    for nb in 1..=3 {
        let irf = replicate(&base, nb);
        let n = 6 * nb;
        let mut conv = Radiation::from_irf(&irf, n);
        let mut ss = StateSpaceRadiation::new(&irf, n).expect("fit");
        let mut v = vec![0.0; n];
        let mut f = vec![0.0; n];
        let mut state = 1u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut sink = 0.0;
        let t0 = Instant::now();
        for s in 0..steps {
            v.iter_mut().for_each(|x| *x = rnd());
            let t = s as f64 * dt;
            conv.force(t, &v, &mut f).unwrap();
            sink += f[2];
            conv.commit(t, &v).unwrap();
        }
        let c_us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
        let t0 = Instant::now();
        for s in 0..steps {
            v.iter_mut().for_each(|x| *x = rnd());
            let t = s as f64 * dt;
            ss.force(t, &v, &mut f).unwrap();
            sink += f[2];
            ss.commit(t, &v).unwrap();
        }
        let s_us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
        println!(
            "{nb:>7} {:>11.2} µs {:>11.2} µs {:>10}",
            c_us,
            s_us,
            ss.states()
        );
        std::hint::black_box(sink);
    }
}
