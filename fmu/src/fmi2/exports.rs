//! The exported FMI 2.0 co-simulation functions (`#[no_mangle] extern "C"`): the full CS set
//! of `fmi2FunctionTypes.h` — 9 common functions, 8 get/set, 6 FMU-state, 1 directional
//! derivative, 10 co-simulation.
//!
//! Every entry point:
//! - runs its body inside `catch_unwind`: a Rust panic becomes fmi2Error (the instance goes to
//!   `Error`) plus a logged message, and never unwinds into the importer;
//! - checks every pointer for NULL (and the instance/state pointers for their magic number)
//!   before use;
//! - on failure logs a message naming the call and the cause (value reference, variable, file,
//!   state) through the importer's logger — errors always, other messages only with debug
//!   logging on.
//!
//! There is no global mutable state: each `fmi2Component` is an independent `Box<Instance>`.

#![allow(non_snake_case, clippy::missing_safety_doc)]

use super::instance::{Instance, INSTANCE_MAGIC};
use super::logger::Logger;
use super::serialize;
use super::state::{FmuState, STATE_MAGIC};
use super::types::*;
use crate::bem::BemData;
use model_description::{content_guid, BodyInfo, ModelInfo, VariableTable};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// File extensions recognised as coefficient files in `resources/`.
pub const BEM_EXTENSIONS: &[&str] = &["h5", "hdf5", "nc"];

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// # Safety
/// `p` must be NULL or a NUL-terminated string.
unsafe fn cstr(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

/// A slice from (pointer, length); NULL with length 0 is the empty slice, NULL otherwise an error.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but {n} values were announced"))
    } else {
        Ok(std::slice::from_raw_parts(p, n))
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but {n} values were announced"))
    } else {
        Ok(std::slice::from_raw_parts_mut(p, n))
    }
}

/// Runs `f` on the instance behind `c`: NULL/foreign pointers → fmi2Error; `Err(msg)` →
/// fmi2Error with `call: msg` logged; a panic → fmi2Error, instance state `Error`, logged.
fn with_instance(
    c: fmi2Component,
    call: &'static str,
    f: impl FnOnce(&mut Instance) -> Result<Fmi2Status, String>,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error; // nothing to log through
    }
    let inst = c as *mut Instance;
    // SAFETY: the importer passes a pointer returned by fmi2Instantiate; the magic check
    // rejects (most) other pointers before any other field is used.
    if unsafe { (*inst).magic } != INSTANCE_MAGIC {
        return Fmi2Status::Error;
    }
    let r = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut *inst })));
    let inst = unsafe { &mut *inst };
    match r {
        Ok(Ok(s)) => s,
        Ok(Err(msg)) => {
            let m = if msg.starts_with(call) {
                msg
            } else {
                format!("{call}: {msg}")
            };
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.error(&m)));
            Fmi2Status::Error
        }
        Err(p) => {
            inst.lifecycle = super::instance::Lifecycle::Error;
            let m = format!("{call}: internal error (Rust panic: {}); the instance is now in the error state — call fmi2Reset or fmi2FreeInstance", panic_text(p));
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.error(&m)));
            Fmi2Status::Error
        }
    }
}

fn ok(r: Result<(), String>) -> Result<Fmi2Status, String> {
    r.map(|_| Fmi2Status::OK)
}

// ---- common functions ---------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", |inst| {
        let cats = slice(categories, nCategories, "categories")?;
        let mut names = Vec::with_capacity(cats.len());
        for (i, &p) in cats.iter().enumerate() {
            names.push(cstr(p).ok_or_else(|| format!("categories[{i}] is NULL"))?);
        }
        ok(inst
            .logger
            .set_debug_logging(loggingOn != fmi2False, &names))
    })
}

/// Finds the packaged coefficient file among `resources/*.{h5,hdf5,nc}`: the one whose content
/// GUID equals the importer's; with a single candidate, that one (the GUID check then names it).
fn instantiate_model(
    resources: &Path,
    guid: &str,
) -> Result<(VariableTable, String, BemData, String), String> {
    let entries = std::fs::read_dir(resources).map_err(|e| {
        format!(
            "cannot list the resources folder {}: {e}",
            resources.display()
        )
    })?;
    let mut candidates: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_file()
                && p.extension()
                    .and_then(|x| x.to_str())
                    .is_some_and(|x| BEM_EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e)))
        })
        .collect();
    candidates.sort();
    if candidates.is_empty() {
        return Err(format!("the resources folder {} holds no coefficient file (*.h5, *.hdf5, *.nc); the packaged BEM file is missing", resources.display()));
    }
    let mut computed = Vec::new();
    let mut last_err = None;
    for path in &candidates {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("")
            .to_string();
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => {
                last_err = Some(format!("cannot read the BEM file {}: {e}", path.display()));
                continue;
            }
        };
        let bem = match BemData::read(path) {
            Ok(b) => b,
            Err(e) => {
                last_err = Some(format!(
                    "the BEM file {} is unreadable or corrupt: {e}",
                    path.display()
                ));
                continue;
            }
        };
        let info = ModelInfo {
            bem_file: name.clone(),
            bodies: bem
                .bodies
                .iter()
                .map(|b| BodyInfo {
                    name: b.name.clone(),
                    cg: b.cg,
                })
                .collect(),
        };
        let table = match VariableTable::new(&info) {
            Ok(t) => t,
            Err(e) => {
                last_err = Some(e);
                continue;
            }
        };
        let g = content_guid(&table, &bytes);
        if g == guid.trim() {
            return Ok((table, name, bem, g));
        }
        computed.push(format!("{} → {g}", path.display()));
    }
    if computed.is_empty() {
        return Err(last_err.unwrap_or_else(|| "no usable BEM file".into()));
    }
    let mut msg = format!(
        "GUID mismatch: the importer passed fmuGUID {guid}, but this binary computes {} from the variable table and the coefficient file — modelDescription.xml, the binary and resources/ do not belong together (repackage with `hydrofmu fmu`)",
        computed.join(", ")
    );
    if let Some(e) = last_err {
        msg.push_str(&format!("; also: {e}"));
    }
    Err(msg)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: c_int,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = visible;
    let r = catch_unwind(AssertUnwindSafe(|| -> fmi2Component {
        if functions.is_null() {
            eprintln!("hydrofmu: fmi2Instantiate: the callback functions pointer is NULL; no instance created");
            return std::ptr::null_mut();
        }
        let cb = *functions; // copy the fields: the importer may free its struct
        if cb.logger.is_none() {
            eprintln!("hydrofmu: fmi2Instantiate: functions->logger is NULL; no instance created");
            return std::ptr::null_mut();
        }
        let name = cstr(instanceName);
        let logger = Logger::new(
            cb.logger,
            cb.componentEnvironment,
            name.as_deref().unwrap_or("?"),
            loggingOn != fmi2False,
        );
        let fail = |m: String| -> fmi2Component {
            logger.error(&format!("fmi2Instantiate: {m}"));
            std::ptr::null_mut()
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return fail("instanceName is NULL or empty".into());
        };
        if fmuType != FMI2_CO_SIMULATION {
            return fail(format!("fmuType = {fmuType}: this FMU implements co-simulation only (fmi2CoSimulation = {FMI2_CO_SIMULATION})"));
        }
        let Some(guid) = cstr(fmuGUID) else {
            return fail("fmuGUID is NULL".into());
        };
        let Some(loc) = cstr(fmuResourceLocation) else {
            return fail(
                "fmuResourceLocation is NULL; the FMU needs its resources/ folder (the BEM file)"
                    .into(),
            );
        };
        let resources = match super::uri::resource_dir(&loc) {
            Ok(p) => p,
            Err(e) => return fail(e),
        };
        if !resources.is_dir() {
            return fail(format!(
                "the resources folder {} (fmuResourceLocation {loc:?}) does not exist",
                resources.display()
            ));
        }
        let (table, bem_name, bem, g) = match instantiate_model(&resources, &guid) {
            Ok(x) => x,
            Err(e) => return fail(e),
        };
        logger.call(|| {
            format!(
                "fmi2Instantiate: {name}: {} bod{} from resources/{bem_name}, GUID {g}",
                table.n_bodies,
                if table.n_bodies == 1 { "y" } else { "ies" }
            )
        });
        let inst = Instance::new(logger, name, g, resources, table, bem_name, bem);
        Box::into_raw(Box::new(inst)) as fmi2Component
    }));
    match r {
        Ok(c) => c,
        Err(p) => {
            eprintln!(
                "hydrofmu: fmi2Instantiate: internal error (Rust panic: {}); no instance created",
                panic_text(p)
            );
            std::ptr::null_mut()
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let inst = c as *mut Instance;
    if (*inst).magic != INSTANCE_MAGIC {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let mut b = Box::from_raw(inst);
        b.magic = 0;
        for s in b.states.drain() {
            let mut st = Box::from_raw(s as *mut FmuState);
            st.magic = 0;
        }
        drop(b);
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |inst| {
        inst.logger.call(|| format!("fmi2SetupExperiment(toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime})"));
        ok(inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2EnterInitializationMode", |inst| {
        inst.logger.call(|| "fmi2EnterInitializationMode()".into());
        ok(inst.enter_initialization_mode())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", |inst| {
        inst.logger.call(|| "fmi2ExitInitializationMode()".into());
        ok(inst.exit_initialization_mode())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Terminate", |inst| {
        inst.logger.call(|| "fmi2Terminate()".into());
        ok(inst.terminate())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", |inst| {
        inst.logger.call(|| "fmi2Reset()".into());
        inst.reset();
        Ok(Fmi2Status::OK)
    })
}

// ---- get / set ----------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetReal", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        ok(inst.get_real(vrs, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2GetInteger", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        ok(inst.get_integer(vrs, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBoolean", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        let mut b = vec![false; nvr];
        inst.get_boolean(vrs, &mut b)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = if x { fmi2True } else { fmi2False };
        }
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetString", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        inst.strings = inst.get_string(vrs)?;
        for (o, s) in out.iter_mut().zip(&inst.strings) {
            *o = s.as_ptr();
        }
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2SetReal", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let vals = slice(value, nvr, "value")?;
        ok(inst.set_real(vrs, vals))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2SetInteger", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let vals = slice(value, nvr, "value")?;
        ok(inst.set_integer(vrs, vals))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2SetBoolean", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let vals: Vec<bool> = slice(value, nvr, "value")?
            .iter()
            .map(|&b| b != fmi2False)
            .collect();
        ok(inst.set_boolean(vrs, &vals))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetString", |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let ptrs = slice(value, nvr, "value")?;
        let mut vals = Vec::with_capacity(nvr);
        for (i, &p) in ptrs.iter().enumerate() {
            vals.push(cstr(p).ok_or_else(|| {
                format!(
                    "fmi2SetString: value[{i}] (value reference {}) is NULL",
                    vrs[i]
                )
            })?);
        }
        ok(inst.set_string(vrs, &vals))
    })
}

// ---- FMU state ----------------------------------------------------------------------------

/// The state behind `s`, if this instance allocated it.
unsafe fn own_state<'a>(
    inst: &Instance,
    s: fmi2FMUstate,
    call: &str,
) -> Result<&'a mut FmuState, String> {
    if s.is_null() {
        return Err(format!("{call}: FMUstate is NULL"));
    }
    if !inst.states.contains(&(s as usize)) {
        return Err(format!(
            "{call}: FMUstate {s:p} was not allocated by this instance (or was freed)"
        ));
    }
    let st = &mut *(s as *mut FmuState);
    if st.magic != STATE_MAGIC {
        return Err(format!("{call}: FMUstate {s:p} is corrupt"));
    }
    Ok(st)
}

/// Stores `state` into `*slot`: overwrites the state there when this instance owns it, else
/// allocates a new one.
unsafe fn store_state(inst: &mut Instance, slot: *mut fmi2FMUstate, state: FmuState) {
    let cur = *slot;
    if !cur.is_null() && inst.states.contains(&(cur as usize)) {
        *(cur as *mut FmuState) = state;
    } else {
        let p = Box::into_raw(Box::new(state)) as fmi2FMUstate;
        inst.states.insert(p as usize);
        *slot = p;
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> Fmi2Status {
    with_instance(c, "fmi2GetFMUstate", |inst| {
        if FMUstate.is_null() {
            return Err("FMUstate (the pointer to the state slot) is NULL".into());
        }
        let s = inst.capture();
        store_state(inst, FMUstate, s);
        inst.logger
            .call(|| format!("fmi2GetFMUstate -> {:p} at t = {}", *FMUstate, inst.time));
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> Fmi2Status {
    with_instance(c, "fmi2SetFMUstate", |inst| {
        let s = own_state(inst, FMUstate, "fmi2SetFMUstate")?.clone();
        inst.restore(&s)?;
        inst.logger
            .call(|| format!("fmi2SetFMUstate({FMUstate:p}) -> t = {}", inst.time));
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> Fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", |inst| {
        if FMUstate.is_null() || (*FMUstate).is_null() {
            return Ok(Fmi2Status::OK); // nothing to free
        }
        let p = *FMUstate;
        own_state(inst, p, "fmi2FreeFMUstate")?;
        inst.states.remove(&(p as usize));
        let mut b = Box::from_raw(p as *mut FmuState);
        b.magic = 0;
        drop(b);
        *FMUstate = std::ptr::null_mut();
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", |inst| {
        if size.is_null() {
            return Err("size is NULL".into());
        }
        let s = own_state(inst, FMUstate, "fmi2SerializedFMUstateSize")?;
        *size = serialize::to_bytes(s).len();
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", |inst| {
        let s = own_state(inst, FMUstate, "fmi2SerializeFMUstate")?;
        let bytes = serialize::to_bytes(s);
        if size < bytes.len() {
            return Err(format!(
                "size = {size} is smaller than the {} bytes fmi2SerializedFMUstateSize reports",
                bytes.len()
            ));
        }
        let out = slice_mut(serializedState as *mut u8, bytes.len(), "serializedState")?;
        out.copy_from_slice(&bytes);
        Ok(Fmi2Status::OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> Fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", |inst| {
        if FMUstate.is_null() {
            return Err("FMUstate (the pointer to the state slot) is NULL".into());
        }
        let bytes = slice(serializedState as *const u8, size, "serializedState")?;
        let s = serialize::from_bytes(bytes, &inst.guid, inst.table.n_dof())?;
        store_state(inst, FMUstate, s);
        Ok(Fmi2Status::OK)
    })
}

// ---- directional derivative ---------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetDirectionalDerivative", |inst| {
        let unk = slice(vUnknown_ref, nUnknown, "vUnknown_ref")?;
        let kn = slice(vKnown_ref, nKnown, "vKnown_ref")?;
        let dk = slice(dvKnown, nKnown, "dvKnown")?;
        let du = slice_mut(dvUnknown, nUnknown, "dvUnknown")?;
        ok(inst.directional_derivative(unk, kn, dk, du))
    })
}

// ---- co-simulation ------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> Fmi2Status {
    let _ = (vr, nvr, order, value);
    with_instance(c, "fmi2SetRealInputDerivatives", |_| {
        Err(
            "not supported: canInterpolateInputs=\"false\" (inputs are held constant over a step)"
                .into(),
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> Fmi2Status {
    let _ = (vr, nvr, order, value);
    with_instance(c, "fmi2GetRealOutputDerivatives", |_| {
        Err("not supported: maxOutputDerivativeOrder=\"0\"".into())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> Fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    with_instance(c, "fmi2DoStep", |inst| {
        inst.logger.call(|| {
            format!("fmi2DoStep(t = {currentCommunicationPoint}, h = {communicationStepSize})")
        });
        ok(inst.do_step(currentCommunicationPoint, communicationStepSize))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2CancelStep", |_| {
        Err("nothing to cancel: fmi2DoStep is synchronous (canRunAsynchronuously=\"false\")".into())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    with_instance(c, "fmi2GetStatus", |_inst| {
        if value.is_null() {
            return Err("value is NULL".into());
        }
        match s {
            FMI2_DO_STEP_STATUS => {
                *value = Fmi2Status::OK as c_int; // every DoStep completes synchronously
                Ok(Fmi2Status::OK)
            }
            FMI2_PENDING_STATUS | FMI2_LAST_SUCCESSFUL_TIME | FMI2_TERMINATED => Err(format!(
                "status kind {s} is not an fmi2Status kind (use the typed fmi2Get*Status)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetRealStatus", |inst| {
        if value.is_null() {
            return Err("value is NULL".into());
        }
        match s {
            FMI2_LAST_SUCCESSFUL_TIME => {
                *value = inst.time;
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS | FMI2_TERMINATED => Err(format!(
                "status kind {s} has no Real value (only fmi2LastSuccessfulTime = 2)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Integer,
) -> Fmi2Status {
    let _ = value;
    with_instance(c, "fmi2GetIntegerStatus", |_| {
        Err(format!(
            "status kind {s}: FMI 2.0 defines no Integer status"
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBooleanStatus", |_| {
        if value.is_null() {
            return Err("value is NULL".into());
        }
        match s {
            FMI2_TERMINATED => {
                *value = fmi2False; // the FMU never asks to end the simulation
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS | FMI2_LAST_SUCCESSFUL_TIME => Err(format!(
                "status kind {s} has no Boolean value (only fmi2Terminated = 3)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetStringStatus", |_| {
        if value.is_null() {
            return Err("value is NULL".into());
        }
        match s {
            FMI2_PENDING_STATUS => {
                *value = c"no asynchronous step is pending".as_ptr();
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_LAST_SUCCESSFUL_TIME | FMI2_TERMINATED => Err(format!(
                "status kind {s} has no String value (only fmi2PendingStatus = 1)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}
