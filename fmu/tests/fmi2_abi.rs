//! The FMI 2.0 C ABI driven in-process through the exported functions (no dlopen): the adapter
//! is thin (its outputs equal `HydroModel::evaluate` bit for bit), states round-trip exactly, and
//! bad calls return fmi2Error with a message naming the cause. The fmpy suite (fmpy_tests/)
//! covers the packaged .fmu from Python; this file keeps the same guarantees under `cargo test`.
//! Reference: `$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5` (skipped with one line when absent).
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu::model::{HydroForces, HydroModel};
use hydrofmu::waves::{Ramp, WaveField, WaveSpec};
use hydrofmu::BemData;
use model_description::{BodyGroup, Param, VarId};
use std::ffi::{CStr, CString};

mod common;
use common::*;

/// The coefficients as an FMU whose first fmi2DoStep has size `h` uses them: K(t) resampled onto h.
fn on_first_step(bem: &BemData, h: f64) -> BemData {
    let mut b = bem.clone();
    let k = b
        .radiation_irf
        .as_ref()
        .expect("the reference sphere file holds K(t)");
    assert!(!k.on_step(h), "the test needs another step than the file's");
    b.radiation_irf = Some(k.resampled(h));
    b
}

/// Initialization of `c` for a regular wave of H 1.5 m, T 7 s, ramp 3 s, no stop time.
fn init_regular_wave(fmu: &Fmu, c: fmi2Component) {
    // SAFETY: `c` is a live instance from fmi2Instantiate, not yet freed; every pointer
    // argument points to at least as many elements as the count passed with it.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
        let p = [fmu.vr(VarId::Param(Param::WaveType))];
        assert_eq!(
            fmi2SetInteger(c, p.as_ptr(), 1, [1].as_ptr()),
            Fmi2Status::OK
        );
        let p = [
            fmu.vr(VarId::Param(Param::WaveHeight)),
            fmu.vr(VarId::Param(Param::WavePeriod)),
            fmu.vr(VarId::Param(Param::WaveRamp)),
        ];
        assert_eq!(
            fmi2SetReal(c, p.as_ptr(), 3, [1.5, 7.0, 3.0].as_ptr()),
            Fmi2Status::OK
        );
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
    }
}

/// The value references of body 0's total, hydrostatic, radiation and excitation forces, dofs
/// 0..6 each, in that order.
fn force_outputs(fmu: &Fmu) -> Vec<u32> {
    [
        BodyGroup::Force,
        BodyGroup::ForceHydrostatic,
        BodyGroup::ForceRadiation,
        BodyGroup::ForceExcitation,
    ]
    .iter()
    .flat_map(|&g| (0..6).map(move |k| body(g, k)))
    .map(|id| fmu.vr(id))
    .collect()
}

/// The model's forces in the order of `force_outputs`.
fn forces_flat(f_ref: &HydroForces) -> Vec<f64> {
    [
        &f_ref.total,
        &f_ref.hydrostatic,
        &f_ref.radiation,
        &f_ref.excitation,
    ]
    .iter()
    .flat_map(|x| x.iter().copied())
    .collect()
}

/// The adapter adds nothing: forced heave + surge in a regular wave through Set/DoStep/Get gives
/// exactly (bit for bit) what `HydroModel::evaluate` + `commit` give for the same sequence — with
/// the file's K(t) (Δ = 0.015 s) resampled onto the first step, 0.02 s, as the FMU does (the
/// outputs before that first step are on the file's grid); the later steps of 0.011 s take the
/// interpolating path.
#[test]
fn test_fmi2_outputs_equal_the_model() {
    let Some(f) = reference("test_fmi2_outputs_equal_the_model") else {
        return;
    };
    let fmu = Fmu::new("model", &f);
    let log = Log::default();
    let c = fmu.instantiate(&log);
    assert!(!c.is_null(), "{}", last_error(&log));
    let spec = WaveSpec::Regular {
        height: 1.5,
        period: 7.0,
        direction: 0.0,
    };
    let waves = WaveField::new(spec, Ramp::new(3.0), fmu.bem.water_depth, fmu.bem.g).unwrap();
    // before the first fmi2DoStep the FMU cannot know h: it evaluates on the file's grid
    let mut m0 = HydroModel::new(fmu.bem.clone(), waves.clone(), Default::default()).unwrap();
    let mut m = HydroModel::new(on_first_step(&fmu.bem, 0.02), waves, Default::default()).unwrap();
    init_regular_wave(&fmu, c);
    let ins: Vec<u32> = [
        (BodyGroup::Position, 0),
        (BodyGroup::Position, 2),
        (BodyGroup::Velocity, 0),
        (BodyGroup::Velocity, 2),
    ]
    .iter()
    .map(|&(g, k)| fmu.vr(body(g, k)))
    .collect();
    let outs = force_outputs(&fmu);
    let mut q = m.equilibrium_positions();
    let mut v = vec![0.0; 6];
    let mut f_ref = HydroForces::zeros(6);
    let mut y = vec![0.0; 24];
    let mut t: f64 = 0.0;
    for k in 0..600 {
        let h = if k % 3 == 0 { 0.02 } else { 0.011 }; // variable steps
        let (s, co) = (0.8 * t).sin_cos();
        q[0] = 0.1 * s;
        q[2] = -2.0 + 0.4 * s;
        v[0] = 0.08 * co;
        v[2] = 0.32 * co;
        // SAFETY: `c` is a live instance from fmi2Instantiate, freed only at the end; every pointer
        // argument points to at least as many elements as the count passed with it.
        unsafe {
            assert_eq!(
                fmi2SetReal(c, ins.as_ptr(), 4, [q[0], q[2], v[0], v[2]].as_ptr()),
                Fmi2Status::OK
            );
            assert_eq!(
                fmi2GetReal(c, outs.as_ptr(), 24, y.as_mut_ptr()),
                Fmi2Status::OK
            );
        }
        if k == 0 { &mut m0 } else { &mut m }
            .evaluate(t, &q, &v, None, &mut f_ref)
            .unwrap();
        let want = forces_flat(&f_ref);
        assert_eq!(y, want, "step {k}, t = {t}");
        m.commit(t, &v).unwrap();
        // SAFETY: `c` is live until the fmi2FreeInstance below.
        unsafe { assert_eq!(fmi2DoStep(c, t, h, 1), Fmi2Status::OK) };
        t += h;
    }
    // SAFETY: `c` is live and not used after this.
    unsafe { fmi2FreeInstance(c) };
}

/// `n` steps of 0.02 s from `*t` with the heave velocity sin(0.7 (t + k·1e-3)) set on `vz`:
/// the heave force on `fz` before each step.
fn run_steps(c: fmi2Component, vz: [u32; 1], fz: [u32; 1], t: &mut f64, n: usize) -> Vec<f64> {
    // SAFETY: `c` is a live, initialized instance; every pointer argument points to one element.
    unsafe {
        let mut out = Vec::new();
        for k in 0..n {
            let v = (0.7 * (*t + k as f64 * 1e-3)).sin();
            assert_eq!(fmi2SetReal(c, vz.as_ptr(), 1, &v), Fmi2Status::OK);
            let mut y = 0.0;
            assert_eq!(fmi2GetReal(c, fz.as_ptr(), 1, &mut y), Fmi2Status::OK);
            out.push(y);
            // 0.02 s, not the file's 0.015: the kernel is resampled at the first step
            assert_eq!(fmi2DoStep(c, *t, 0.02, 1), Fmi2Status::OK);
            *t += 0.02;
        }
        out
    }
}

/// The instance's state through fmi2GetFMUstate and fmi2SerializeFMUstate (the state freed).
fn serialized_state(c: fmi2Component) -> Vec<u8> {
    // SAFETY: `c` is a live instance; `buf` holds the `size` bytes the FMU asked for.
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
        assert!(st.is_null());
        buf
    }
}

/// Initialization of `c` with a stop time of 50 s (still water).
fn init_stop_at_50(c: fmi2Component) {
    // SAFETY: `c` is a live instance from fmi2Instantiate, not yet initialized.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 50.0), Fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
    }
}

/// Get/Serialize → continue → DeSerialize/Set → continue: bit-identical outputs; garbage and
/// foreign states are refused with a message.
#[test]
fn test_fmi2_state_round_trip() {
    let Some(f) = reference("test_fmi2_state_round_trip") else {
        return;
    };
    let fmu = Fmu::new("state", &f);
    let log = Log::default();
    let c = fmu.instantiate(&log);
    assert!(!c.is_null(), "{}", last_error(&log));
    let vz = [fmu.vr(body(BodyGroup::Velocity, 2))];
    let fz = [fmu.vr(body(BodyGroup::Force, 2))];
    // SAFETY: `c` (and `c2` below) are live instances from fmi2Instantiate until their
    // fmi2FreeInstance; every pointer argument points to at least as many elements as the count
    // passed with it, and the states come from fmi2DeSerializeFMUstate of the same FMU.
    unsafe {
        init_stop_at_50(c);
        let mut t = 0.0;
        let run = |c: fmi2Component, t: &mut f64, n: usize| run_steps(c, vz, fz, t, n);
        run(c, &mut t, 300);
        let buf = serialized_state(c);
        let size = buf.len();
        let t1 = t;
        let a = run(c, &mut t, 200);
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, buf.as_ptr() as *const fmi2Byte, size, &mut st2),
            Fmi2Status::OK
        );
        assert_eq!(fmi2SetFMUstate(c, st2), Fmi2Status::OK);
        t = t1;
        let b = run(c, &mut t, 200);
        assert_eq!(a, b);
        let t_end = t;
        // into a fresh instance that never stepped: it resamples onto the history's grid
        let log2 = Log::default();
        let c2 = fmu.instantiate(&log2);
        init_stop_at_50(c2);
        let mut st4: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c2, buf.as_ptr() as *const fmi2Byte, size, &mut st4),
            Fmi2Status::OK
        );
        assert_eq!(
            fmi2SetFMUstate(c2, st4),
            Fmi2Status::OK,
            "{}",
            last_error(&log2)
        );
        t = t1;
        let b2 = run(c2, &mut t, 200);
        assert_eq!(a, b2);
        fmi2FreeInstance(c2);
        t = t_end;
        let mut real = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut real),
            Fmi2Status::OK
        );
        assert_eq!(real, t);
        // garbage
        let junk = vec![0x5au8; 4096];
        let mut st3: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, junk.as_ptr() as *const fmi2Byte, junk.len(), &mut st3),
            Fmi2Status::Error
        );
        assert!(
            last_error(&log).contains("magic number"),
            "{}",
            last_error(&log)
        );
        assert!(st3.is_null());
        // past the stop time (50 s)
        assert_eq!(fmi2DoStep(c, t, 100.0, 1), Fmi2Status::Error);
        assert!(
            last_error(&log).contains("past the stop time 50"),
            "{}",
            last_error(&log)
        );
        fmi2FreeInstance(c); // frees st2 too
    }
}

/// Bad calls: status fmi2Error, a message naming the cause, and the instance still usable.
#[test]
fn test_fmi2_bad_calls_are_named() {
    let Some(f) = reference("test_fmi2_bad_calls_are_named") else {
        return;
    };
    let fmu = Fmu::new("bad", &f);
    let log = Log::default();
    let c = fmu.instantiate(&log);
    assert!(!c.is_null(), "{}", last_error(&log));
    let vz = fmu.vr(body(BodyGroup::Velocity, 2));
    let fz = fmu.vr(body(BodyGroup::Force, 2));
    let check = |status: Fmi2Status, texts: &[&str]| {
        assert_eq!(status, Fmi2Status::Error);
        let m = last_error(&log);
        for t in texts {
            assert!(m.contains(t), "{t:?} not in {m:?}");
        }
    };
    // SAFETY: `c` is a live instance from fmi2Instantiate until the fmi2FreeInstance at the end
    // of this block; every pointer argument points to one element (the bad value references are
    // the point of the test: the FMU looks them up, it does not index with them), and the version
    // strings are static NUL-terminated strings.
    unsafe {
        check(
            fmi2DoStep(c, 0.0, 0.1, 1),
            &["fmi2DoStep is not allowed in state Instantiated"],
        );
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        // a list set and read before is decoded once (Instance::vr_cache): the values still
        // land, and its errors below are the full path's
        let mut got = 0.0;
        for x in [0.3, 0.4] {
            assert_eq!(fmi2SetReal(c, &vz, 1, &x), Fmi2Status::OK);
            assert_eq!(fmi2GetReal(c, &vz, 1, &mut got), Fmi2Status::OK);
            assert_eq!(got, x);
        }
        check(
            fmi2SetReal(c, &vz, 1, &f64::NAN),
            &["body[1].velocity[3]", "NaN is not finite"],
        );
        assert_eq!(fmi2GetReal(c, &vz, 1, &mut got), Fmi2Status::OK);
        assert_eq!(got, 0.4, "a refused value changes nothing");
        check(
            fmi2SetReal(c, &fz, 1, &1.0),
            &["body[1].force[3]", "is an output"],
        );
        check(
            fmi2GetReal(c, &77777, 1, &mut 0.0),
            &["unknown value reference 77777"],
        );
        check(fmi2DoStep(c, 0.0, -1.0, 1), &["communicationStepSize = -1"]);
        check(
            fmi2DoStep(c, 3.0, 0.1, 1),
            &["currentCommunicationPoint = 3"],
        );
        check(fmi2CancelStep(c), &["nothing to cancel"]);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), Fmi2Status::OK);
        assert_eq!(fmi2Terminate(c), Fmi2Status::OK);
        check(
            fmi2SetReal(c, &vz, 1, &0.5),
            &["body[1].velocity[3]", "cannot be set in state Terminated"],
        );
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
        fmi2FreeInstance(c);
    }
    // wrong GUID → NULL with a message naming both GUIDs
    let mut bad = Fmu::new("badguid", &f);
    bad.guid = CString::new("{nope}").unwrap();
    let log2 = Log::default();
    assert!(bad.instantiate(&log2).is_null());
    let m = last_error(&log2);
    assert!(m.contains("GUID mismatch") && m.contains("{nope}"), "{m}");
}

/// Quadratic drag `entries` (row, column, N·s²/m² or the rotational units) about (0, 0, 0.5) on
/// the velocity relative to the water, the member of `test_fmi2_viscous_loads_and_their_derivative`
/// (z −6 to 1 m, d 1.5 m, Cd 0.9, axial Cd 4.8 at its lower end, 0.5 m strips), vertical
/// stretching, direct excitation.
fn viscous_options(entries: &[(usize, usize, f64)]) -> hydrofmu::HydroModelOptions {
    use hydrofmu::forces::viscous::{Member, QuadraticDrag};
    let mut b = [[0.0; 6]; 6];
    for &(r, k, x) in entries {
        b[r][k] = x;
    }
    hydrofmu::HydroModelOptions {
        excitation_direct: true,
        quadratic_drag: vec![Some(QuadraticDrag {
            matrix: b,
            point: Some([0.0, 0.0, 0.5]),
            relative: true,
        })],
        members: vec![Member {
            body: 0,
            ends: [[0.0, 0.0, -6.0], [0.0, 0.0, 1.0]],
            diameter: 1.5,
            cd: 0.9,
            axial_cd: [4.8, 0.0],
            strip_length: 0.5,
        }],
        stretching: hydrofmu::waves::Stretching::Vertical,
        ..Default::default()
    }
}

/// Initialization of `c` for the viscous test: a regular wave (H 1.5 m, T 7 s, ramp 3 s),
/// vertical stretching, the drag `entries` about z = 0.5 m, the `members` text — after a bad
/// members text refused naming its record.
fn init_viscous(
    fmu: &Fmu,
    c: fmi2Component,
    log: &Log,
    entries: &[(usize, usize, f64)],
    members: &str,
) {
    // SAFETY: `c` is a live instance from fmi2Instantiate, not yet initialized; every pointer
    // argument points to at least as many elements as the count passed with it.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
        let p = [
            fmu.vr(VarId::Param(Param::WaveType)),
            fmu.vr(VarId::Param(Param::ViscousStretching)),
        ];
        assert_eq!(
            fmi2SetInteger(c, p.as_ptr(), 2, [1, 1].as_ptr()),
            Fmi2Status::OK
        );
        let p = [
            fmu.vr(VarId::Param(Param::WaveHeight)),
            fmu.vr(VarId::Param(Param::WavePeriod)),
            fmu.vr(VarId::Param(Param::WaveRamp)),
        ];
        assert_eq!(
            fmi2SetReal(c, p.as_ptr(), 3, [1.5, 7.0, 3.0].as_ptr()),
            Fmi2Status::OK
        );
        let p: Vec<u32> = entries
            .iter()
            .map(|&(r, k, _)| {
                fmu.vr(VarId::QuadraticDrag {
                    body: 0,
                    row: r,
                    col: k,
                })
            })
            .collect();
        let x: Vec<f64> = entries.iter().map(|e| e.2).collect();
        assert_eq!(
            fmi2SetReal(c, p.as_ptr(), p.len(), x.as_ptr()),
            Fmi2Status::OK
        );
        // about a point 0.5 m above the origin (x, y stay the reference point's start values)
        let p = [fmu.vr(VarId::QuadraticDragPoint { body: 0, dof: 2 })];
        assert_eq!(
            fmi2SetReal(c, p.as_ptr(), 1, [0.5].as_ptr()),
            Fmi2Status::OK
        );
        let p = [fmu.vr(VarId::Param(Param::ViscousMembers))];
        let bad = CString::new("1 0 0 -6 0 0 1 1.5 0.9; 1 0 0").unwrap();
        assert_eq!(
            fmi2SetString(c, p.as_ptr(), 1, [bad.as_ptr()].as_ptr()),
            Fmi2Status::Error
        );
        let e = last_error(log);
        assert!(
            e.contains("viscous.members record 2") && e.contains("3 numbers"),
            "{e}"
        );
        let good = CString::new(members).unwrap();
        assert_eq!(
            fmi2SetString(c, p.as_ptr(), 1, [good.as_ptr()].as_ptr()),
            Fmi2Status::OK
        );
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
    }
}

/// ∂F_visc/∂u_j at (t, q, v) from fmi2GetDirectionalDerivative of `visc` (refs[2]) for every
/// position (refs[0]) and velocity (refs[1]) input against central differences of the model `m`.
fn check_derivatives(
    c: fmi2Component,
    log: &Log,
    m: &mut HydroModel,
    t: f64,
    (q, v): (&[f64], &[f64]),
    [pos, vel, visc]: [&[u32]; 3],
) {
    // ∂F_visc/∂u_j by central differences of the model (δ small against the motion)
    for (knowns, is_pos) in [(&vel, false), (&pos, true)] {
        for j in 0..6 {
            let mut d = vec![0.0; 6];
            // SAFETY: `c` is live; `d` holds the 6 unknowns, one known and its seed.
            unsafe {
                assert_eq!(
                    fmi2GetDirectionalDerivative(
                        c,
                        visc.as_ptr(),
                        6,
                        [knowns[j]].as_ptr(),
                        1,
                        [1.0].as_ptr(),
                        d.as_mut_ptr()
                    ),
                    Fmi2Status::OK,
                    "{}",
                    last_error(log)
                )
            };
            let delta = 1e-5;
            let (mut fp, mut fm) = (HydroForces::zeros(6), HydroForces::zeros(6));
            let (mut qq, mut vv) = (q.to_vec(), v.to_vec());
            let u = if is_pos { &mut qq } else { &mut vv };
            u[j] += delta;
            m.evaluate(t, &qq, &vv, None, &mut fp).unwrap();
            let u = if is_pos { &mut qq } else { &mut vv };
            u[j] -= 2.0 * delta;
            m.evaluate(t, &qq, &vv, None, &mut fm).unwrap();
            let scale = 1e-6
                * (0..6)
                    .map(|i| ((fp.viscous[i] - fm.viscous[i]) / (2.0 * delta)).abs())
                    .fold(1.0, f64::max);
            for i in 0..6 {
                let fd = (fp.viscous[i] - fm.viscous[i]) / (2.0 * delta);
                assert!(
                    (d[i] - fd).abs() <= scale.max(1e-6 * fd.abs()),
                    "t = {t}: d F_visc[{i}] / d {}[{j}] = {} vs central difference {fd}",
                    if is_pos { "position" } else { "velocity" },
                    d[i]
                );
            }
        }
    }
}

/// The viscous parameters (`body[1].quadratic_drag[r,c]` about `body[1].quadratic_drag_point`,
/// `viscous.members`, `viscous.stretching`) give exactly the model's viscous loads in
/// `force_viscous` (and in `force`), and `fmi2GetDirectionalDerivative` of `force_viscous` matches
/// central differences of the model: the drag is not affine, so a unit step would be wrong by O(1).
/// Bad member text is refused naming the record.
#[test]
fn test_fmi2_viscous_loads_and_their_derivative() {
    let Some(f) = reference("test_fmi2_viscous_loads_and_their_derivative") else {
        return;
    };
    let fmu = Fmu::new("viscous", &f);
    let log = Log::default();
    let c = fmu.instantiate(&log);
    assert!(!c.is_null(), "{}", last_error(&log));
    // diagonal drag with a surge–pitch coupling, and a vertical member through the sphere
    // with a heave plate at its lower end
    let entries = [
        (0, 0, 9.2e4),
        (2, 2, 2.3e5),
        (4, 4, 3.0e6),
        (0, 4, -1.5e4),
        (4, 0, -1.5e4),
    ];
    let members = "1  0 0 -6  0 0 1  1.5 0.9 4.8 0 0.5";
    let cg = fmu.bem.bodies[0].cg;
    let opts = viscous_options(&entries);
    let spec = WaveSpec::Regular {
        height: 1.5,
        period: 7.0,
        direction: 0.0,
    };
    let waves = WaveField::new(spec, Ramp::new(3.0), fmu.bem.water_depth, fmu.bem.g).unwrap();
    let mut m0 = HydroModel::new(fmu.bem.clone(), waves.clone(), opts.clone()).unwrap();
    let mut m = HydroModel::new(on_first_step(&fmu.bem, 0.02), waves, opts).unwrap();
    init_viscous(&fmu, c, &log, &entries, members);
    let group = |g: BodyGroup| -> Vec<u32> { (0..6).map(|k| fmu.vr(body(g, k))).collect() };
    let (pos, vel) = (group(BodyGroup::Position), group(BodyGroup::Velocity));
    let (visc, tot) = (group(BodyGroup::ForceViscous), group(BodyGroup::Force));
    let (mut q, mut v) = (m.equilibrium_positions(), vec![0.0; 6]);
    let mut f_ref = HydroForces::zeros(6);
    let (mut y, mut yt) = (vec![0.0; 6], vec![0.0; 6]);
    let (h, mut t) = (0.02, 0.0_f64);
    let mut checked = 0;
    for k in 0..400 {
        let (s, co) = (0.9 * t).sin_cos();
        q[0] = cg[0] + 0.3 * s;
        q[2] = cg[2] + 0.5 * s;
        q[4] = 0.05 * s;
        v[0] = 0.27 * co;
        v[2] = 0.45 * co;
        v[4] = 0.045 * co;
        // SAFETY: `c` is live until the fmi2FreeInstance below; each array holds 6 elements.
        unsafe {
            assert_eq!(fmi2SetReal(c, pos.as_ptr(), 6, q.as_ptr()), Fmi2Status::OK);
            assert_eq!(fmi2SetReal(c, vel.as_ptr(), 6, v.as_ptr()), Fmi2Status::OK);
            assert_eq!(
                fmi2GetReal(c, visc.as_ptr(), 6, y.as_mut_ptr()),
                Fmi2Status::OK
            );
            assert_eq!(
                fmi2GetReal(c, tot.as_ptr(), 6, yt.as_mut_ptr()),
                Fmi2Status::OK
            );
        }
        if k == 0 { &mut m0 } else { &mut m }
            .evaluate(t, &q, &v, None, &mut f_ref)
            .unwrap();
        assert_eq!(y, f_ref.viscous, "step {k}, t = {t}");
        assert_eq!(yt, f_ref.total, "step {k}, t = {t}");
        if k % 50 == 25 {
            assert!(
                f_ref.viscous.iter().any(|x| x.abs() > 1e3),
                "the drag is exercised: {:?}",
                f_ref.viscous
            );
            check_derivatives(c, &log, &mut m, t, (&q, &v), [&pos, &vel, &visc]);
            checked += 1;
        }
        m.commit(t, &v).unwrap();
        // SAFETY: `c` is live until the fmi2FreeInstance below.
        unsafe { assert_eq!(fmi2DoStep(c, t, h, 1), Fmi2Status::OK) };
        t += h;
    }
    assert_eq!(checked, 8);
    // SAFETY: `c` is live and not used after this.
    unsafe { fmi2FreeInstance(c) };
}

/// `radiation.method` = 1 on the 2 × 1 sphere array (resources/bem/sphere_array_2x1.h5, no K(t)
/// in the file): the state space fits what it can and convolves the body-to-body kernels it
/// cannot (the hybrid of `HydroModel`), on the first step's grid (0.02 s, the kernel computed
/// on 0.01 s and regridded). Its state round-trips bit for bit, also into a fresh instance, and
/// its heave radiation force follows the convolution FMU's within 1 % of that force's range (the fit's
/// criterion: R² ≥ 0.9999 or an RMS residual ≤ 1e-3 of the kernel scale, per kernel).
#[test]
fn test_fmi2_state_space_hybrid_on_an_array() {
    let bem = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../resources/bem/sphere_array_2x1.h5");
    let fmu = Fmu::new("hybrid", &bem);
    let vz = [fmu.vr(body(BodyGroup::Velocity, 2))];
    let fz = [fmu.vr(body(BodyGroup::ForceRadiation, 2))];
    let method = fmu.param(Param::RadiationMethod);
    // SAFETY: every instance is live from fmi2Instantiate until its fmi2FreeInstance; every
    // pointer argument points to at least as many elements as the count passed with it, and
    // the states come from fmi2DeSerializeFMUstate of the same FMU.
    unsafe {
        let start = |m: i32, log: &Log| {
            let c = fmu.instantiate(log);
            assert!(!c.is_null(), "{}", last_error(log));
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 50.0), Fmi2Status::OK);
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
            assert_eq!(fmi2SetInteger(c, method.as_ptr(), 1, &m), Fmi2Status::OK);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
            c
        };
        let (log, logc) = (Log::default(), Log::default());
        let (c, conv) = (start(1, &log), start(0, &logc));
        let mut t = 0.0;
        let first = run_steps(c, vz, fz, &mut t, 300);
        // the same inputs: run_steps's velocity depends on its own start time
        let mut tc = 0.0;
        let mut reference = run_steps(conv, vz, fz, &mut tc, 300);
        reference.extend(run_steps(conv, vz, fz, &mut tc, 200));
        let buf = serialized_state(c);
        let t1 = t;
        let a = run_steps(c, vz, fz, &mut t, 200);
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let p = buf.as_ptr() as *const fmi2Byte;
        assert_eq!(
            fmi2DeSerializeFMUstate(c, p, buf.len(), &mut st),
            Fmi2Status::OK
        );
        assert_eq!(
            fmi2SetFMUstate(c, st),
            Fmi2Status::OK,
            "{}",
            last_error(&log)
        );
        t = t1;
        assert_eq!(a, run_steps(c, vz, fz, &mut t, 200));
        // a fresh instance that never stepped regrids onto the state's step and refits
        let log2 = Log::default();
        let c2 = start(1, &log2);
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c2, p, buf.len(), &mut st2),
            Fmi2Status::OK
        );
        assert_eq!(
            fmi2SetFMUstate(c2, st2),
            Fmi2Status::OK,
            "{}",
            last_error(&log2)
        );
        t = t1;
        assert_eq!(a, run_steps(c2, vz, fz, &mut t, 200));
        let hybrid: Vec<f64> = first.iter().chain(&a).copied().collect();
        let range = reference.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        let worst = hybrid
            .iter()
            .zip(&reference)
            .fold(0.0f64, |m, (h, r)| m.max((h - r).abs()));
        eprintln!(
            "2x1 array, heave radiation force of body 1: hybrid state space vs convolution, worst {:.3e} N \
             of {range:.3e} N ({:.4} %)",
            worst,
            100.0 * worst / range
        );
        assert!(worst <= 0.01 * range);
        for i in [c, c2, conv] {
            fmi2FreeInstance(i);
        }
    }
}
