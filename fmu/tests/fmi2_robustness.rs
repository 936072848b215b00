//! Bad calls and bad values through the exported FMI functions return fmi2Error with a logged
//! message naming the cause, and nothing aborts (issue 17): parameter sizes and wave parameters
//! are bounded, array lengths (`nvr`) are checked before any slice is formed or anything
//! allocated, fmi2DoStep refuses a non-finite end time and a first step too small for the
//! radiation kernel, non-finite outputs are fmi2Error, and a serialized FMU state with a valid
//! checksum but inconsistent contents is refused.
//! Reference: `$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5` (skipped with one line when absent).
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::params::{MAX_WAVE_FREQUENCIES, MAX_WAVE_HEIGHT, MIN_WAVE_PERIOD};
use hydrofmu::fmi2::types::*;
use model_description::{BodyGroup, Param, VarId};

mod common;
use common::*;

/// Asserts fmi2Error and that the last error message contains every one of `words`.
fn assert_error(status: Fmi2Status, log: &Log, words: &[&str]) {
    assert_eq!(status, Fmi2Status::Error, "{}", last_error(log));
    let m = last_error(log);
    for w in words {
        assert!(m.contains(w), "message {m:?} does not name {w:?}");
    }
    log.lock().unwrap().clear();
}

/// An instance in initialization mode (start time `t0`, stop time `stop` when given).
fn in_init(fmu: &Fmu, log: &Log, t0: f64, stop: Option<f64>) -> fmi2Component {
    let c = fmu.instantiate(log);
    assert!(!c.is_null(), "{}", last_error(log));
    // SAFETY: `c` is a live instance from fmi2Instantiate.
    unsafe {
        let (has, s) = (stop.is_some() as fmi2Boolean, stop.unwrap_or(0.0));
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, t0, has, s), Fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
    }
    c
}

/// `wave.n_frequencies = 2^31 − 1` (which aborted the importer at ExitInitializationMode) and
/// 10⁶ are fmi2Error naming the parameter and MAX_WAVE_FREQUENCIES; the default still works.
#[test]
fn test_fmi2_n_frequencies_bounded() {
    let Some(f) = reference("test_fmi2_n_frequencies_bounded") else {
        return;
    };
    let fmu = Fmu::new("nfreq", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 0.0, None);
    let nf = fmu.param(Param::WaveNFrequencies);
    let wt = fmu.param(Param::WaveType);
    let limit = MAX_WAVE_FREQUENCIES.to_string();
    // SAFETY: `c` is live; each array holds the one element announced.
    unsafe {
        assert_eq!(fmi2SetInteger(c, wt.as_ptr(), 1, &2), Fmi2Status::OK);
        for n in [i32::MAX, 1_000_000, MAX_WAVE_FREQUENCIES + 1] {
            let s = fmi2SetInteger(c, nf.as_ptr(), 1, &n);
            assert_error(s, &log, &["wave.n_frequencies", &n.to_string(), &limit]);
        }
        assert_eq!(fmi2SetInteger(c, nf.as_ptr(), 1, &200), Fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        fmi2FreeInstance(c);
    }
}

/// `wave.period = 1e-300`, `wave.Tp = 1e-300` and `wave.Hs = 1e300` (NaN forces with fmi2OK
/// before) are fmi2Error naming the parameter and its bound.
#[test]
fn test_fmi2_wave_parameters_bounded() {
    let Some(f) = reference("test_fmi2_wave_parameters_bounded") else {
        return;
    };
    let fmu = Fmu::new("wavepar", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 0.0, None);
    let min_t = MIN_WAVE_PERIOD.to_string();
    let max_h = MAX_WAVE_HEIGHT.to_string();
    // SAFETY: `c` is live; each array holds the one element announced.
    unsafe {
        for (p, x, bound) in [
            (Param::WavePeriod, 1e-300, &min_t),
            (Param::WaveTp, 1e-300, &min_t),
            (Param::WavePeriod, 1e300, &"10000".to_string()),
            (Param::WaveHs, 1e300, &max_h),
            (Param::WaveHeight, 1e300, &max_h),
        ] {
            let vr = fmu.param(p);
            let s = fmi2SetReal(c, vr.as_ptr(), 1, &x);
            assert_error(s, &log, &[p.name(), bound]);
        }
        // plausible values still pass
        let vr = [fmu.param(Param::WavePeriod)[0], fmu.param(Param::WaveHs)[0]];
        assert_eq!(
            fmi2SetReal(c, vr.as_ptr(), 2, [0.5, 15.0].as_ptr()),
            Fmi2Status::OK
        );
        fmi2FreeInstance(c);
    }
}

/// The safety net: an output that would be non-finite (a position of 1e308 m makes the
/// hydrostatic force overflow) is fmi2Error naming the output, never NaN/inf with fmi2OK.
#[test]
fn test_fmi2_non_finite_output_is_error() {
    let Some(f) = reference("test_fmi2_non_finite_output_is_error") else {
        return;
    };
    let fmu = Fmu::new("nanout", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 0.0, None);
    let z = [fmu.vr(VarId::Body {
        body: 0,
        group: BodyGroup::Position,
        dof: 2,
    })];
    let fz = [fmu.vr(VarId::Body {
        body: 0,
        group: BodyGroup::Force,
        dof: 2,
    })];
    // SAFETY: `c` is live; each array holds the one element announced.
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        assert_eq!(fmi2SetReal(c, z.as_ptr(), 1, &1e308), Fmi2Status::OK);
        let mut y = 0.0;
        let s = fmi2GetReal(c, fz.as_ptr(), 1, &mut y);
        assert_error(s, &log, &["fmi2GetReal", "not finite", "body[1].force"]);
        let s = fmi2DoStep(c, 0.0, 0.1, 1);
        assert_error(s, &log, &["fmi2DoStep", "not finite"]);
        fmi2FreeInstance(c);
    }
}

/// nvr = 2⁴⁰ on every array entry point (and nCategories = 2⁴⁰ on fmi2SetDebugLogging) is
/// fmi2Error naming the count and the limit: no slice of that length is formed, nothing is
/// allocated (before: an allocation of 2⁴⁰ elements, abort).
#[test]
fn test_fmi2_huge_array_lengths_refused() {
    let Some(f) = reference("test_fmi2_huge_array_lengths_refused") else {
        return;
    };
    let fmu = Fmu::new("nvr", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 0.0, None);
    let n: usize = 1 << 40;
    let words = ["1099511627776", "MAX_ARRAY_LEN"];
    let vr = [0u32; 4];
    let mut r = [0.0f64; 4];
    let mut i = [0i32; 4];
    let mut s: [fmi2String; 4] = [std::ptr::null(); 4];
    let cats: [fmi2String; 1] = [c"logAll".as_ptr()];
    // SAFETY: `c` is live; the FMU must refuse the announced lengths before reading the arrays
    // (the point of the test), so the short buffers are never accessed past their length.
    unsafe {
        assert_error(fmi2SetReal(c, vr.as_ptr(), n, r.as_ptr()), &log, &words);
        assert_error(fmi2GetReal(c, vr.as_ptr(), n, r.as_mut_ptr()), &log, &words);
        assert_error(fmi2SetInteger(c, vr.as_ptr(), n, i.as_ptr()), &log, &words);
        assert_error(
            fmi2GetInteger(c, vr.as_ptr(), n, i.as_mut_ptr()),
            &log,
            &words,
        );
        assert_error(fmi2SetBoolean(c, vr.as_ptr(), n, i.as_ptr()), &log, &words);
        assert_error(
            fmi2GetBoolean(c, vr.as_ptr(), n, i.as_mut_ptr()),
            &log,
            &words,
        );
        assert_error(fmi2SetString(c, vr.as_ptr(), n, s.as_ptr()), &log, &words);
        assert_error(
            fmi2GetString(c, vr.as_ptr(), n, s.as_mut_ptr()),
            &log,
            &words,
        );
        assert_error(fmi2SetDebugLogging(c, 1, n, cats.as_ptr()), &log, &words);
        // the instance is unharmed
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        let _ = (&mut r, &mut i, &mut s);
        fmi2FreeInstance(c);
    }
}

/// fmi2DoStep(1e308, 1e308) from a start time of 1e308 (time became +inf with fmi2OK before),
/// a negative or zero step, a communication point that is not the current time, and a first
/// step so small that the resampled radiation kernel would have 10²⁹⁹ samples: fmi2Error, each
/// message naming the cause; the instance then still steps.
#[test]
fn test_fmi2_do_step_arguments_checked() {
    let Some(f) = reference("test_fmi2_do_step_arguments_checked") else {
        return;
    };
    let fmu = Fmu::new("dostep", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 1e308, None);
    // SAFETY: `c` is live until freed at the end.
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        let s = fmi2DoStep(c, 1e308, 1e308, 1);
        assert_error(s, &log, &["t + h", "not finite"]);
        fmi2FreeInstance(c);
    }
    let c = in_init(&fmu, &log, 0.0, None);
    // SAFETY: `c` is live until freed at the end.
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        assert_error(
            fmi2DoStep(c, 0.0, -0.1, 1),
            &log,
            &["communicationStepSize", "-0.1"],
        );
        assert_error(
            fmi2DoStep(c, 0.0, 0.0, 1),
            &log,
            &["communicationStepSize", "> 0"],
        );
        assert_error(
            fmi2DoStep(c, 5.0, 0.1, 1),
            &log,
            &["currentCommunicationPoint = 5", "current time 0"],
        );
        let s = fmi2DoStep(c, 0.0, 1e-300, 1);
        let msg = last_error(&log);
        assert_error(
            s,
            &log,
            &["communicationStepSize = 1e-300", "MAX_KERNEL_ELEMENTS"],
        );
        // half the smallest first step the message names: ≈ 3.4·10⁷ elements of the 6×6
        // kernel, fewer than the 4.2·10⁶ samples the old limit allowed, but over 300 s of
        // resampling under ASan (fuzz/regressions/fmi_sequence/first_step_tiny_resample)
        let smallest: f64 = msg
            .split("the smallest first step is ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("names the smallest first step: {msg}"));
        assert!(smallest > 1e-6 && smallest < 1e-3, "{msg}");
        assert_error(
            fmi2DoStep(c, 0.0, 0.5 * smallest, 1),
            &log,
            &["samples of 6×6", "MAX_KERNEL_ELEMENTS = 16777216"],
        );
        // a first step longer than K(t) (fuzz/regressions/fmi_sequence: it panicked)
        assert_error(
            fmi2DoStep(c, 0.0, 1000.0, 1),
            &log,
            &[
                "communicationStepSize = 1000 s",
                "longer than the radiation kernel",
            ],
        );
        assert_eq!(
            fmi2DoStep(c, 0.0, 0.1, 1),
            Fmi2Status::OK,
            "{}",
            last_error(&log)
        );
        fmi2FreeInstance(c);
    }
}

/// FNV-1a 64, the checksum of the serialized state (serialize.rs).
fn fnv64(b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &x in b {
        h ^= x as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// `bytes` with a valid checksum again after an edit.
fn resealed(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = bytes.len();
    let sum = fnv64(&bytes[..n - 8]);
    bytes[n - 8..].copy_from_slice(&sum.to_le_bytes());
    bytes
}

/// The serialized state of `c`.
fn serialized(c: fmi2Component) -> Vec<u8> {
    // SAFETY: `c` is live; `buf` holds the `size` bytes the FMU asked for.
    unsafe {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), Fmi2Status::OK);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut size), Fmi2Status::OK);
        let mut buf = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, st, buf.as_mut_ptr() as *mut fmi2Byte, size),
            Fmi2Status::OK
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut st), Fmi2Status::OK);
        buf
    }
}

/// fmi2DeSerializeFMUstate of `bytes` on `c`; the state is freed when it was accepted.
fn deserialize(c: fmi2Component, bytes: &[u8]) -> Fmi2Status {
    // SAFETY: `c` is live; `bytes` holds the length passed.
    unsafe {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st);
        if s == Fmi2Status::OK {
            let r = fmi2SetFMUstate(c, st);
            fmi2FreeFMUstate(c, &mut st);
            return r;
        }
        s
    }
}

/// Byte offsets of the fields the crafted-state test edits in a serialized state.
struct Offsets {
    lifecycle: usize,
    time: usize,
    n_freq: usize,
    t_c: usize,
    dt: usize,
}

/// The [`Offsets`] of `good`, a serialized state of an FMU whose GUID has `g` bytes.
fn offsets(good: &[u8], g: usize) -> Offsets {
    // offsets (serialize.rs module doc): header 20, GUID 4 + g, lifecycle 1, time 8, start 8,
    // stop flag 1 + 8, wave.type 4, height/period/Hs/Tp 32, spectrum 4, gamma 8, seed 4
    let lifecycle = 20 + 4 + g;
    let time = lifecycle + 1;
    let n_freq = time + 8 + 8 + 1 + 8 + 4 + 32 + 4 + 8 + 4;
    // the end: … t_c (8), v_c (6 × 8), committed (1), state-space count (8, = 0), checksum (8)
    let t_c = good.len() - 8 - 8 - 1 - 48 - 8;
    assert_eq!(
        i32::from_le_bytes(good[n_freq..n_freq + 4].try_into().unwrap()),
        1000,
        "the default wave.n_frequencies sits at the computed offset"
    );
    // before t_c: the grid index (1 + 8), the n·M ring, the step Δ (8), n and M (u64 each)
    let u64_at = |at: usize| u64::from_le_bytes(good[at..at + 8].try_into().unwrap());
    let dt = (1..(t_c / 48))
        .map(|m| t_c - 9 - 48 * m - 8)
        .find(|&at| u64_at(at - 16) == 6 && u64_at(at - 8) as usize == (t_c - 9 - at - 8) / 48)
        .expect("the history step's offset");
    Offsets {
        lifecycle,
        time,
        n_freq,
        t_c,
        dt,
    }
}

/// Crafted serialized states with a valid checksum: n_frequencies = 2³¹ − 1, a time after the
/// stop time, a last committed time after the current time, a radiation history in
/// initialization mode, a history step of 1e-300 s (a kernel of 10³⁰¹ samples) or −0.1 s. Each is fmi2Error naming the field; the untouched state is accepted.
#[test]
fn test_fmi2_crafted_states_refused() {
    let Some(f) = reference("test_fmi2_crafted_states_refused") else {
        return;
    };
    let fmu = Fmu::new("states", &f);
    let log = Log::default();
    let c = in_init(&fmu, &log, 0.0, Some(10.0));
    // SAFETY: `c` is live until freed at the end.
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        for k in 0..3 {
            assert_eq!(fmi2DoStep(c, 0.1 * k as f64, 0.1, 1), Fmi2Status::OK);
        }
    }
    let good = serialized(c);
    assert_eq!(
        deserialize(c, &good),
        Fmi2Status::OK,
        "{}",
        last_error(&log)
    );
    let Offsets {
        lifecycle,
        time,
        n_freq,
        t_c,
        dt,
    } = offsets(&good, fmu.guid.as_bytes().len());
    let edit = |at: usize, bytes: &[u8]| {
        let mut b = good.clone();
        b[at..at + bytes.len()].copy_from_slice(bytes);
        resealed(b)
    };
    let cases: [(Vec<u8>, &[&str]); 7] = [
        (
            edit(dt, &1e-300f64.to_le_bytes()),
            &["radiation history step = 1e-300", "MAX_KERNEL_ELEMENTS"],
        ),
        (
            edit(dt, &(-0.1f64).to_le_bytes()),
            &["radiation history step -0.1", "> 0"],
        ),
        (
            // fuzz/regressions/fmu_state: a history step longer than K(t) panicked
            edit(dt, &2.4e225f64.to_le_bytes()),
            &["radiation history step", "longer than the radiation kernel"],
        ),
        (
            edit(n_freq, &i32::MAX.to_le_bytes()),
            &["wave.n_frequencies", "2147483647", "20000"],
        ),
        (
            edit(time, &20.0f64.to_le_bytes()),
            &["stop time 10", "time 20"],
        ),
        (
            edit(t_c, &5.0f64.to_le_bytes()),
            &["last committed communication time 5", "after the time"],
        ),
        (
            edit(lifecycle, &[1]),
            &["radiation history", "InitializationMode"],
        ),
    ];
    for (bytes, words) in cases {
        let s = deserialize(c, &bytes);
        assert_error(s, &log, words);
    }
    // still usable, and the good state still restores
    assert_eq!(
        deserialize(c, &good),
        Fmi2Status::OK,
        "{}",
        last_error(&log)
    );
    // SAFETY: `c` is live and not used after this.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.3, 0.1, 1), Fmi2Status::OK);
        fmi2FreeInstance(c);
    }
}
