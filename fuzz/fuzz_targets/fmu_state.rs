//! `fmi2DeSerializeFMUstate` through the C ABI on a fresh instance of the tiny-sphere FMU, with
//! the header's total size and FNV-1a checksum patched to match the mutated bytes (so the
//! fuzzer reaches the field parser, not the checksum check). An accepted state must serialize
//! to bytes that read back and serialize to themselves, restore with fmi2SetFMUstate or be refused with fmi2Error, and the
//! restored instance must take fmi2GetReal / fmi2DoStep without a panic or an abort. Seeds:
//! real states serialized after a few steps in still water, regular and irregular waves, the
//! state-space radiation method, and in initialization mode.
#![no_main]

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu_fuzz::*;
use libfuzzer_sys::fuzz_target;
use model_description::Param as P;

/// A seed: an instance with these parameters after `steps` steps of 0.1 s (None: left in
/// initialization mode).
fn make_seed(name: &str, ints: &[(P, i32)], reals: &[(P, f64)], steps: Option<usize>) {
    let c = instantiate(false);
    assert!(!c.is_null(), "seed instance");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `c` is live; `s` a writable state slot; arrays as long as their counts.
    unsafe {
        match steps {
            Some(n) => {
                initialize(c, ints, reals);
                let vr = [real_inputs()[2], real_inputs()[8]];
                for k in 0..n {
                    let x = [0.1 * k as f64, -0.05];
                    fmi2SetReal(c, vr.as_ptr(), 2, x.as_ptr());
                    fmi2DoStep(c, 0.1 * k as f64, 0.1, 1);
                }
            }
            None => {
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 10.0);
                fmi2EnterInitializationMode(c);
            }
        }
        assert_eq!(status(fmi2GetFMUstate(c, &mut s), "get"), 0);
        seed(name, &serialize(c, s).expect("serialize seed"));
        fmi2FreeInstance(c);
    }
}

/// The Real inputs (positions, velocities, accelerations).
fn real_inputs() -> Vec<u32> {
    use model_description::{Causality, ScalarType};
    fmu()
        .table
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.scalar_type == ScalarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// The time field of a serialized state (after the 20-byte header, the GUID and the lifecycle).
fn state_time(b: &[u8]) -> Option<f64> {
    let g = u32::from_le_bytes(b.get(20..24)?.try_into().ok()?) as usize;
    let at = 24usize.checked_add(g)?.checked_add(1)?;
    Some(f64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

fuzz_target!(
    init: {
        if seeding() {
            make_seed("still_3_steps", &[], &[], Some(3));
            make_seed(
                "regular_5_steps",
                &[(P::WaveType, 1)],
                &[(P::WaveHeight, 1.5), (P::WavePeriod, 7.0), (P::WaveRamp, 0.3)],
                Some(5),
            );
            make_seed(
                "irregular_4_steps",
                &[(P::WaveType, 2), (P::WaveNFrequencies, 8), (P::WaveSeed, 3)],
                &[(P::WaveHs, 2.0), (P::WaveTp, 8.0)],
                Some(4),
            );
            make_seed("state_space_6_steps", &[(P::RadiationMethod, 1)], &[], Some(6));
            make_seed("init_mode", &[], &[], None);
        }
    },
    |data: &[u8]| {
        let mut b = data.to_vec();
        fix_state_header(&mut b);
        let c = instantiate(false);
        assert!(!c.is_null(), "instance");
        initialize(c, &[], &[]);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `c` is live; `b` has `b.len()` bytes; `s` is a writable state slot; the
        // output buffer is as long as the value references.
        unsafe {
            let st = status(
                fmi2DeSerializeFMUstate(c, b.as_ptr() as *const _, b.len(), &mut s),
                "deserialize",
            );
            verbose(|| format!("fmu_state: deserialize -> {st}"));
            if st == 0 {
                // the encoding is not canonical (the stop-time value when its flag is 0, the
                // order of the drag entries), so the property is: the re-serialized bytes are
                // accepted and serialize to themselves
                let back = serialize(c, s).expect("an accepted state serializes");
                let mut s2: fmi2FMUstate = std::ptr::null_mut();
                let st2 = fmi2DeSerializeFMUstate(c, back.as_ptr() as *const _, back.len(), &mut s2);
                assert_eq!(status(st2, "deserialize again"), 0, "serialize(deserialize(b)) refused");
                let again = serialize(c, s2).expect("serializes again");
                if let Some(i) = (0..back.len().max(again.len())).find(|&i| back.get(i) != again.get(i)) {
                    panic!(
                        "serialize is not idempotent: {} vs {} bytes, first difference at byte {i}",
                        back.len(),
                        again.len()
                    );
                }
                status(fmi2FreeFMUstate(c, &mut s2), "free state");
                let st = status(fmi2SetFMUstate(c, s), "set");
                verbose(|| format!("fmu_state: set -> {st}"));
                if st == 0 {
                    let outs = real_outputs();
                    let mut y = vec![0.0; outs.len()];
                    status(fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), "get");
                    let t = state_time(&b).unwrap_or(0.0);
                    let st = status(fmi2DoStep(c, t, 0.1, 1), "step");
                    verbose(|| format!("fmu_state: step -> {st}"));
                    status(fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), "get");
                    status(fmi2DoStep(c, t + 0.1, 0.05, 1), "step");
                }
                status(fmi2FreeFMUstate(c, &mut s), "free state");
            }
            fmi2FreeInstance(c);
        }
    }
);
