//! The BEMIO `.h5` reader (`hydrofmu::bem::bemio::read`) on arbitrary file bytes: every input
//! must give `Ok` or a `BemError`, never a panic, abort or hang. Seeds: the tiny sphere cut from
//! resources/bem/sphere.h5 and that file's head cropped at a few lengths.
#![no_main]

use hydrofmu_fuzz::{scratch_file, seed, seeding, tiny_h5, verbose};
use libfuzzer_sys::fuzz_target;

fuzz_target!(
    init: {
        if seeding() {
            let b = tiny_h5();
            seed("tiny_sphere.h5", b);
            for n in [96, 512, 2048, b.len() / 2] {
                seed(&format!("tiny_sphere_head_{n}.h5"), &b[..n.min(b.len())]);
            }
        }
    },
    |data: &[u8]| {
        let p = scratch_file("input.h5", data);
        let r = hydrofmu::bem::bemio::read(&p);
        verbose(|| format!("bemio_h5: {:?}", r.as_ref().map(|d| d.omega.len())));
    }
);
