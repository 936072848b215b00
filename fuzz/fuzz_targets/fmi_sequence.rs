//! A sequence of FMI 2.0 calls through the C ABI, decoded from the input bytes: instantiate
//! (also with a wrong type, GUID or URI), setup experiment, enter/exit initialization,
//! Set/Get Real, Integer, Boolean and String with arbitrary value references (up to 8 per
//! call), DoStep with an arbitrary step, Get/Set/Free/Serialize/DeSerialize state, directional
//! derivatives, status queries, Reset, Terminate and FreeInstance, in any order. Asserted: no
//! panic (the fuzzer's panic hook aborts even on panics the FMU catches), no abort, every
//! status a valid fmi2Status, and fmi2Instantiate with the right arguments never NULL.
#![no_main]

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu_fuzz::*;
use libfuzzer_sys::fuzz_target;
use std::ffi::CString;

/// The harness's view of the instance: its handle, its state slots, the time it is at.
struct Run {
    c: fmi2Component,
    states: [fmi2FMUstate; 4],
    state_time: [f64; 4],
    t: f64,
    start: f64,
}

impl Run {
    fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: `c` is the live instance of this run; its states die with it.
            unsafe { fmi2FreeInstance(self.c) };
        }
        self.c = std::ptr::null_mut();
        self.states = [std::ptr::null_mut(); 4];
    }
}

/// A value reference: mostly one of the table's, sometimes a raw 32-bit value.
fn vr(r: &mut Bytes) -> u32 {
    let vars = &fmu().table.variables;
    let k = r.u8() as usize;
    if k < 0xf8 {
        vars[(k * 7 + r.u8() as usize) % vars.len()].value_reference
    } else {
        r.u32()
    }
}

fn vrs(r: &mut Bytes) -> Vec<u32> {
    let n = r.u8() as usize % 9;
    (0..n).map(|_| vr(r)).collect()
}

/// A string value: the packaged file name, empty, paths, or raw bytes (NUL dropped).
fn string(r: &mut Bytes) -> CString {
    let s: Vec<u8> = match r.u8() % 8 {
        0 => BEM_NAME.into(),
        1 => Vec::new(),
        2 => b"missing.h5".to_vec(),
        3 => b"../resources/tiny_sphere.h5".to_vec(),
        4 => b"/etc/hostname".to_vec(),
        5 => b"body[1]".to_vec(),
        _ => r.bytes(24).to_vec(),
    };
    CString::new(s.into_iter().filter(|&b| b != 0).collect::<Vec<u8>>()).unwrap()
}

/// One call decoded from `r`; false to stop.
#[allow(clippy::too_many_lines)] // one match arm per FMI call reads as the call table
unsafe fn step(run: &mut Run, r: &mut Bytes) {
    let c = run.c;
    let op = r.u8() % 24;
    // SAFETY (whole body): `c` is the live instance or NULL (every export checks NULL); every
    // array passed has as many elements as the count passed with it; state slots are this
    // run's and are cleared when the instance is freed.
    unsafe {
        match op {
            0 => {
                if c.is_null() {
                    let f = fmu();
                    let cb = callbacks();
                    let bad = r.u8();
                    let guid = if bad % 5 == 1 {
                        CString::new("{00000000-0000-0000-0000-000000000000}").unwrap()
                    } else {
                        f.guid.clone()
                    };
                    let uri = if bad % 5 == 2 {
                        CString::new("file:///nonexistent/resources").unwrap()
                    } else if bad % 5 == 3 {
                        string(r)
                    } else {
                        f.uri.clone()
                    };
                    let ty = if bad % 5 == 4 { 0 } else { FMI2_CO_SIMULATION };
                    run.c = fmi2Instantiate(
                        c"seq".as_ptr(),
                        ty,
                        guid.as_ptr(),
                        uri.as_ptr(),
                        &cb,
                        0,
                        (bad >> 4) as fmi2Boolean & 1,
                    );
                    assert!(
                        bad % 5 != 0 || !run.c.is_null(),
                        "a good fmi2Instantiate failed"
                    );
                    run.t = 0.0;
                    run.start = 0.0;
                }
            }
            1 => {
                let (td, tol, start, sd, stop) =
                    (r.u8() & 1, r.f64(), r.f64(), r.u8() & 1, r.f64());
                let s = status(
                    fmi2SetupExperiment(c, td as fmi2Boolean, tol, start, sd as fmi2Boolean, stop),
                    "setup",
                );
                if s == 0 {
                    run.t = start;
                    run.start = start;
                }
            }
            2 => {
                status(fmi2EnterInitializationMode(c), "enter");
            }
            3 => {
                status(fmi2ExitInitializationMode(c), "exit");
            }
            4 => {
                let v = vrs(r);
                let x: Vec<f64> = v.iter().map(|_| r.f64()).collect();
                status(fmi2SetReal(c, v.as_ptr(), v.len(), x.as_ptr()), "setreal");
            }
            5 => {
                let v = vrs(r);
                let mut x = vec![0.0; v.len()];
                status(
                    fmi2GetReal(c, v.as_ptr(), v.len(), x.as_mut_ptr()),
                    "getreal",
                );
            }
            6 => {
                let v = vrs(r);
                let x: Vec<i32> = v.iter().map(|_| r.i32()).collect();
                status(fmi2SetInteger(c, v.as_ptr(), v.len(), x.as_ptr()), "setint");
            }
            7 => {
                let v = vrs(r);
                let mut x = vec![0; v.len()];
                status(
                    fmi2GetInteger(c, v.as_ptr(), v.len(), x.as_mut_ptr()),
                    "getint",
                );
            }
            8 => {
                let v = vrs(r);
                let x: Vec<fmi2Boolean> = v.iter().map(|_| r.u8() as fmi2Boolean % 3).collect();
                status(
                    fmi2SetBoolean(c, v.as_ptr(), v.len(), x.as_ptr()),
                    "setbool",
                );
            }
            9 => {
                let v = vrs(r);
                let mut x: Vec<fmi2Boolean> = vec![0; v.len()];
                status(
                    fmi2GetBoolean(c, v.as_ptr(), v.len(), x.as_mut_ptr()),
                    "getbool",
                );
            }
            10 => {
                let v = vrs(r);
                let s: Vec<CString> = v.iter().map(|_| string(r)).collect();
                let p: Vec<fmi2String> = s.iter().map(|x| x.as_ptr()).collect();
                status(
                    fmi2SetString(c, v.as_ptr(), v.len(), p.as_ptr()),
                    "setstring",
                );
            }
            11 => {
                let v = vrs(r);
                let mut p: Vec<fmi2String> = vec![std::ptr::null(); v.len()];
                if status(
                    fmi2GetString(c, v.as_ptr(), v.len(), p.as_mut_ptr()),
                    "getstring",
                ) <= 1
                {
                    for &q in &p {
                        assert!(!q.is_null(), "fmi2GetString OK with a NULL string");
                        let _ = std::ffi::CStr::from_ptr(q).to_bytes().len();
                    }
                }
            }
            12 | 13 => {
                let exact = r.u8() % 4 != 0;
                let t = if exact { run.t } else { r.f64() };
                let h = r.f64();
                if status(fmi2DoStep(c, t, h, 0), "dostep") == 0 {
                    run.t = t + h;
                }
            }
            14 => {
                let k = r.u8() as usize % 4;
                if status(fmi2GetFMUstate(c, &mut run.states[k]), "getstate") == 0 {
                    run.state_time[k] = run.t;
                }
            }
            15 => {
                let k = r.u8() as usize % 4;
                if status(fmi2SetFMUstate(c, run.states[k]), "setstate") == 0 {
                    run.t = run.state_time[k];
                }
            }
            16 => {
                let k = r.u8() as usize % 4;
                status(fmi2FreeFMUstate(c, &mut run.states[k]), "freestate");
            }
            17 => {
                let (k, j) = (r.u8() as usize % 4, r.u8() as usize % 4);
                if !c.is_null() {
                    if let Some(mut b) = serialize(c, run.states[k]) {
                        if !b.is_empty() && r.u8() % 2 == 1 {
                            let at = r.u32() as usize % b.len();
                            b[at] ^= r.u8() | 1;
                            fix_state_header(&mut b);
                        }
                        let s = fmi2DeSerializeFMUstate(
                            c,
                            b.as_ptr() as *const _,
                            b.len(),
                            &mut run.states[j],
                        );
                        if status(s, "deserialize") == 0 {
                            run.state_time[j] = run.state_time[k];
                        }
                    }
                }
            }
            18 => {
                let unk = vrs(r);
                let kn = vrs(r);
                let dk: Vec<f64> = kn.iter().map(|_| r.f64()).collect();
                let mut du = vec![0.0; unk.len()];
                let s = fmi2GetDirectionalDerivative(
                    c,
                    unk.as_ptr(),
                    unk.len(),
                    kn.as_ptr(),
                    kn.len(),
                    dk.as_ptr(),
                    du.as_mut_ptr(),
                );
                status(s, "derivative");
            }
            19 => {
                let kind = r.u8() as i32 % 6 - 1;
                let mut s = 0;
                status(fmi2GetStatus(c, kind, &mut s), "getstatus");
                let mut x = 0.0;
                status(fmi2GetRealStatus(c, kind, &mut x), "getrealstatus");
                let mut q: fmi2String = std::ptr::null();
                if status(fmi2GetStringStatus(c, kind, &mut q), "getstringstatus") == 0 {
                    assert!(!q.is_null(), "fmi2GetStringStatus OK with a NULL string");
                }
                status(fmi2CancelStep(c), "cancel");
            }
            20 => {
                if status(fmi2Reset(c), "reset") == 0 {
                    run.t = 0.0;
                    run.start = 0.0;
                }
            }
            21 => {
                status(fmi2Terminate(c), "terminate");
            }
            22 => run.free(),
            _ => {
                let on = r.u8() & 1;
                let cats = [c"logAll".as_ptr(), c"logError".as_ptr()];
                let n = r.u8() as usize % 3;
                status(
                    fmi2SetDebugLogging(c, on as fmi2Boolean, n, cats.as_ptr()),
                    "debuglogging",
                );
            }
        }
    }
}

fuzz_target!(
    init: {
        let _ = fmu();
        if seeding() {
            // instantiate, setup, enter, set wave.type = 1, exit, 5 x (set inputs, step 0.1),
            // get state, step, set state, serialize/deserialize, terminate, free
            let wt = fmu().table.variables.iter().position(|v| v.name == "wave.type").unwrap();
            let mut s = vec![0, 0, 1, 0, 0, 0, 0, 0, 2, 6, 1, (wt / 7) as u8, (wt % 7) as u8, 10, 3];
            for _ in 0..5 {
                s.extend_from_slice(&[4, 2, 0xf7, 0, 0xf7, 1, 4, 22, 12, 1, 5]);
                s.extend_from_slice(&[5, 3, 0, 1, 0, 2, 0, 3]);
            }
            s.extend_from_slice(&[14, 0, 12, 1, 5, 15, 0, 17, 0, 1, 0, 15, 1, 12, 1, 11]);
            s.extend_from_slice(&[18, 2, 10, 11, 2, 0, 1, 2, 2, 19, 1, 21, 20, 22]);
            seed("regular_steps_states", &s);
            seed("instantiate_step", &[0, 0, 1, 0, 0, 0, 0, 0, 2, 3, 12, 1, 6, 12, 1, 5, 22]);
        }
    },
    |data: &[u8]| {
        let mut r = Bytes::new(data);
        let mut run = Run {
            c: std::ptr::null_mut(),
            states: [std::ptr::null_mut(); 4],
            state_time: [0.0; 4],
            t: 0.0,
            start: 0.0,
        };
        let mut n = 0;
        while !r.done() && n < 64 {
            // SAFETY: see `step`.
            unsafe { step(&mut run, &mut r) };
            n += 1;
        }
        run.free();
    }
);
