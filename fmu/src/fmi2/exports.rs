//! The exported FMI 2.0 co-simulation functions (`#[no_mangle] extern "C"`): the full CS set
//! of `fmi2FunctionTypes.h` — 9 common functions, 8 get/set, 6 FMU-state, 1 directional
//! derivative, 10 co-simulation.
//!
//! Every entry point:
//! - runs its body inside `catch_unwind`: a Rust panic becomes fmi2Error (the instance goes to
//!   `Error`) plus a logged message, and never unwinds into the importer;
//! - checks every pointer for NULL, looks instance pointers up in the registry of live instances
//!   and state pointers in their instance's set of states before it dereferences them;
//! - on failure logs a message naming the call and the cause (value reference, variable, file,
//!   state) through the importer's logger — errors always, other messages only with debug
//!   logging on.
//!
//! Each `fmi2Component` is an independent `Box<Instance>`; the only global state is the
//! registry of live instance addresses (the private module `live`).
//!
//! # FFI contract
//!
//! What every exported `unsafe extern "C"` function requires of its caller (the importer, as
//! FMI 2.0 §2.1 requires it anyway) and what it checks itself. The `# Safety` section of each
//! function names the arguments it concerns.
//!
//! - **Instance pointers** (`c: fmi2Component`): any value is checked. NULL is fmi2Error with
//!   nothing to log through (fmi2FreeInstance: ignored). Any other pointer is looked up in the
//!   registry of live instances (inserted by [`fmi2Instantiate`], removed by
//!   [`fmi2FreeInstance`] before the drop) before it is dereferenced: a freed or foreign
//!   pointer gets fmi2Error and a line on stderr — its logger would be behind the pointer, so
//!   nothing is logged through the importer. The instance's [`INSTANCE_MAGIC`] is then checked
//!   as well. **The caller's duty that remains**: a freed instance's address may be given to a
//!   new instance by the allocator; a stale pointer equal to it then reaches the new instance
//!   (indistinguishable, though memory-safe). Do not use a pointer after fmi2FreeInstance.
//! - **Threads**: at most one call per instance at a time (FMI 2.0 §2.1.5); different instances
//!   may be used from different threads at once. A call on an instance that another call is
//!   still running on (a second thread, or the logger callback calling back into the FMU) is
//!   refused with fmi2Error and a line on stderr instead of aliasing the instance;
//!   fmi2FreeInstance of such an instance frees nothing.
//! - **Arrays**: an array argument with a length argument (`vr`/`value` with `nvr`,
//!   `categories` with `nCategories`, `vUnknown_ref`/`dvUnknown` with `nUnknown`,
//!   `vKnown_ref`/`dvKnown` with `nKnown`, `serializedState` with `size`) points to at least
//!   that many initialised elements, readable for inputs and writable for outputs, valid for the
//!   duration of the call; an output array overlaps no other argument. NULL is accepted with
//!   length 0 and is fmi2Error otherwise. A length above [`MAX_ARRAY_LEN`] is fmi2Error before
//!   the array is touched, and what is allocated from a length is allocated fallibly.
//! - **Strings** (`fmi2String` arguments, also the elements of string arrays): NULL or
//!   NUL-terminated, valid for the duration of the call; the FMU copies what it keeps. The
//!   strings fmi2GetString returns stay valid until the next fmi2GetString or fmi2FreeInstance
//!   on that instance (FMI 2.0 promises only: until the next call on it); the strings of
//!   fmi2GetTypesPlatform, fmi2GetVersion and fmi2GetStringStatus are static.
//! - **Out-pointers** (`value` of the `fmi2Get*Status` functions, `size`, the state slot
//!   `FMUstate: *mut fmi2FMUstate`): NULL (fmi2Error, or nothing to do for fmi2FreeFMUstate) or
//!   valid for reads and writes of one element.
//! - **FMU states** (`FMUstate: fmi2FMUstate`): NULL or any value; the instance looks it up in
//!   the set of states it allocated (and not yet freed) before it dereferences it, so a freed
//!   or foreign state is fmi2Error.
//! - **Callbacks**: `functions` of fmi2Instantiate is NULL or points to a valid
//!   [`fmi2CallbackFunctions`] (copied at the call); its logger and `componentEnvironment` stay
//!   callable until fmi2FreeInstance. The logger is called with a pre-formatted, `%`-escaped
//!   message and no variadic argument.

#![allow(non_snake_case)]

use super::instance::{Instance, INSTANCE_MAGIC};
use super::live;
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

/// The C string at `p`, copied (invalid UTF-8 replaced), or `None` for NULL.
///
/// # Safety
/// `p` must be NULL or a NUL-terminated string valid for reads for the duration of the call.
unsafe fn cstr(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: not NULL, and NUL-terminated and readable by this function's contract.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

/// Most elements an array argument (`nvr`, `nCategories`) may announce: 2²⁶ ≈ 6.7·10⁷, above
/// the variable count of any FMU this library packages (a 100-body FMU has 3.6·10⁵ added-mass
/// outputs). A larger count is fmi2Error before any slice is formed or anything allocated.
pub const MAX_ARRAY_LEN: usize = 1 << 26;

/// [`MAX_ARRAY_LEN`] checked for an array argument `what` of `n` announced elements.
fn check_len(n: usize, what: &str) -> Result<(), String> {
    if n > MAX_ARRAY_LEN {
        return Err(format!(
            "{what}: {n} elements announced, more than the limit of {MAX_ARRAY_LEN} \
            (MAX_ARRAY_LEN; no FMU has that many variables)"
        ));
    }
    Ok(())
}

/// An empty vector with room for `n` elements, or an error naming `what` when the allocator
/// refuses (nothing aborts).
fn vec_for<T>(n: usize, what: &str) -> Result<Vec<T>, String> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|e| format!("{what}: cannot allocate {n} elements: {e}"))?;
    Ok(v)
}

/// A slice from (pointer, length); NULL with length 0 is the empty slice, NULL otherwise an error,
/// and so is a length above [`MAX_ARRAY_LEN`].
///
/// # Safety
/// When `n > 0` and `p` is not NULL, `p` must point to `n` initialised `T`, readable and not
/// written through another pointer for the lifetime `'a` the caller picks.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    check_len(n, what)?;
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but {n} values were announced"))
    } else {
        // SAFETY: not NULL, `n` readable elements by this function's contract.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// [`slice`] for an output array.
///
/// # Safety
/// When `n > 0` and `p` is not NULL, `p` must point to `n` initialised `T`, writable and not
/// accessed through any other pointer for the lifetime `'a` the caller picks.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    check_len(n, what)?;
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but {n} values were announced"))
    } else {
        // SAFETY: not NULL, `n` writable, unaliased elements by this function's contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The message logged when a Rust panic was caught inside `call`.
fn panic_message(call: &str, p: Box<dyn std::any::Any + Send>) -> String {
    format!(
        "{call}: internal error (Rust panic: {}); the instance is now in the error state — \
         call fmi2Reset or fmi2FreeInstance",
        panic_text(p)
    )
}

/// Runs `f` on the instance behind `c`: NULL → fmi2Error; a pointer that is not a live
/// instance, or one a call is still running on → fmi2Error and a line on stderr (the pointer is
/// not dereferenced); `Err(msg)` → fmi2Error with `call: msg` logged; a panic → fmi2Error,
/// instance state `Error`, logged.
///
/// Safe for any `c`: it is dereferenced only after [`live::Busy::acquire`] found it live and
/// idle.
fn with_instance(
    c: fmi2Component,
    call: &'static str,
    f: impl FnOnce(&mut Instance) -> Result<Fmi2Status, String>,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error; // nothing to log through
    }
    // held until the end of the call: no other call and no fmi2FreeInstance gets the instance
    let _busy = match live::Busy::acquire(c as usize) {
        Ok(b) => b,
        Err(why) => {
            live::report(call, c as usize, why);
            return Fmi2Status::Error;
        }
    };
    let inst = c as *mut Instance;
    // SAFETY: `c` is registered as live: a `Box::into_raw(Box<Instance>)` of fmi2Instantiate
    // that fmi2FreeInstance has not freed (it unregisters before the drop and refuses a busy
    // instance); `_busy` excludes every other access until this function returns.
    if unsafe { (*inst).magic } != INSTANCE_MAGIC {
        return Fmi2Status::Error; // defence in depth: cannot happen for a registered instance
    }
    // SAFETY: as above: live, and `_busy` makes this the only reference; it ends with `f`.
    let r = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut *inst })));
    // SAFETY: as above; the borrow handed to `f` has ended.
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
            let m = panic_message(call, p);
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.error(&m)));
            Fmi2Status::Error
        }
    }
}

fn ok(r: Result<(), String>) -> Result<Fmi2Status, String> {
    r.map(|_| Fmi2Status::OK)
}

// ---- common functions ---------------------------------------------------------------------

/// `fmi2GetTypesPlatform`: `"default"` (the standard `fmi2TypesPlatform.h`); a static string.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`, the FMI version of the headers; a static string.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: debug logging on/off for `nCategories` log categories (0 = all of
/// modelDescription.xml's `LogCategories`); an unknown category name is fmi2Error.
///
/// # Safety
/// `c`: an instance pointer; `categories`: `nCategories` strings (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", |inst| {
        // SAFETY: `categories` points to `nCategories` strings (caller contract).
        let cats = unsafe { slice(categories, nCategories, "categories") }?;
        let mut names = vec_for(cats.len(), "categories")?;
        for (i, &p) in cats.iter().enumerate() {
            // SAFETY: each element is NULL or a NUL-terminated string (caller contract).
            names.push(unsafe { cstr(p) }.ok_or_else(|| format!("categories[{i}] is NULL"))?);
        }
        ok(inst
            .logger
            .set_debug_logging(loggingOn != fmi2False, &names))
    })
}

/// The coefficient files `resources/*.{h5,hdf5,nc}` (extension case-insensitive), sorted; an
/// error when the folder cannot be listed or holds none.
fn bem_candidates(resources: &Path) -> Result<Vec<PathBuf>, String> {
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
        return Err(format!(
            "the resources folder {} holds no coefficient file (*.h5, *.hdf5, *.nc); \
             the packaged BEM file is missing",
            resources.display()
        ));
    }
    Ok(candidates)
}

/// Finds the packaged coefficient file among `resources/*.{h5,hdf5,nc}`: the one whose content
/// GUID equals the importer's; with a single candidate, that one (the GUID check then names it).
fn instantiate_model(
    resources: &Path,
    guid: &str,
) -> Result<(VariableTable, String, BemData, String), String> {
    let candidates = bem_candidates(resources)?;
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
        "GUID mismatch: the importer passed fmuGUID {guid}, but this binary computes {} from \
         the variable table and the coefficient file — modelDescription.xml, the binary and \
         resources/ do not belong together (repackage with `hydrofmu fmu`)",
        computed.join(", ")
    );
    if let Some(e) = last_err {
        msg.push_str(&format!("; also: {e}"));
    }
    Err(msg)
}

/// `fmi2Instantiate`: a new co-simulation instance from the FMU unpacked at
/// `fmuResourceLocation` (a `file:` URI of its `resources/` folder), or NULL with the reason
/// logged (stderr when there is no logger). `fmuGUID` must equal the content GUID this binary
/// computes from the packaged coefficient file; `visible` is ignored.
///
/// # Safety
/// `instanceName`, `fmuGUID`, `fmuResourceLocation`: strings; `functions`: NULL or a valid
/// callback struct whose logger stays callable until fmi2FreeInstance (module doc, FFI
/// contract).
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
            eprintln!(
                "hydrofmu: fmi2Instantiate: the callback functions pointer is NULL; \
                 no instance created"
            );
            return std::ptr::null_mut();
        }
        // SAFETY: not NULL, and a valid struct by the caller contract.
        let cb = unsafe { *functions }; // copy the fields: the importer may free its struct
        if cb.logger.is_none() {
            eprintln!("hydrofmu: fmi2Instantiate: functions->logger is NULL; no instance created");
            return std::ptr::null_mut();
        }
        // SAFETY: `instanceName` is NULL or a NUL-terminated string (caller contract).
        let name = unsafe { cstr(instanceName) };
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
            return fail(format!(
                "fmuType = {fmuType}: this FMU implements co-simulation only \
                 (fmi2CoSimulation = {FMI2_CO_SIMULATION})"
            ));
        }
        // SAFETY: NULL or a NUL-terminated string (caller contract).
        let Some(guid) = (unsafe { cstr(fmuGUID) }) else {
            return fail("fmuGUID is NULL".into());
        };
        // SAFETY: NULL or a NUL-terminated string (caller contract).
        let Some(loc) = (unsafe { cstr(fmuResourceLocation) }) else {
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
        publish(inst)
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

/// Moves `inst` to the heap, registers it as live and returns it as the importer's handle;
/// NULL (logged) when the registry is unusable.
fn publish(inst: Instance) -> fmi2Component {
    let p = Box::into_raw(Box::new(inst));
    match live::register(p as usize) {
        Ok(()) => p as fmi2Component,
        Err(why) => {
            // SAFETY: `p` comes from `Box::into_raw` just above and was handed to nobody.
            let b = unsafe { Box::from_raw(p) };
            b.logger.error(&format!(
                "fmi2Instantiate: the new instance {why}; no instance created"
            ));
            std::ptr::null_mut()
        }
    }
}

/// fmi2FreeInstance with a result: fmi2OK when `c` was a live, idle instance and is freed now
/// (with its FMU states); fmi2Error, nothing freed and (except for NULL) a line on stderr
/// otherwise.
fn free_instance(c: fmi2Component) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    // removed before the drop: from here on no call can reach the instance
    if let Err(why) = live::unregister(c as usize) {
        live::report("fmi2FreeInstance", c as usize, why);
        return Fmi2Status::Error;
    }
    let inst = c as *mut Instance;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` was registered and idle: a `Box::into_raw` of fmi2Instantiate, not freed
        // before; unregistering it just now gave this function the only access, once.
        let mut b = unsafe { Box::from_raw(inst) };
        b.magic = 0;
        for s in b.states.drain() {
            // SAFETY: the instance's state set holds exactly the `Box::into_raw` pointers of
            // its live states; each is removed from the set here, so it is freed once.
            let mut st = unsafe { Box::from_raw(s as *mut FmuState) };
            st.magic = 0;
        }
        drop(b);
    }));
    if r.is_ok() {
        Fmi2Status::OK
    } else {
        Fmi2Status::Error
    }
}

/// `fmi2FreeInstance`: drops the instance and every FMU state it still owns. NULL is ignored;
/// a pointer that is not a live instance (already freed, foreign) or that a call is still
/// running on is left alone with a line on stderr.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract); the FMU states and the strings the
/// instance returned must not be used afterwards, nor `c` once another instance may have been
/// given its address.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = free_instance(c);
}

/// `fmi2SetupExperiment`: tolerance (unused, kept for the log), start time and optional stop
/// time in s; only in state `Instantiated`.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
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
        inst.logger.call(|| {
            format!(
                "fmi2SetupExperiment(toleranceDefined={toleranceDefined}, \
                 tolerance={tolerance}, startTime={startTime}, \
                 stopTimeDefined={stopTimeDefined}, stopTime={stopTime})"
            )
        });
        ok(inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        ))
    })
}

/// `fmi2EnterInitializationMode`: `Instantiated` → `InitializationMode`.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2EnterInitializationMode", |inst| {
        inst.logger.call(|| "fmi2EnterInitializationMode()".into());
        ok(inst.enter_initialization_mode())
    })
}

/// `fmi2ExitInitializationMode`: `InitializationMode` → `StepComplete`; builds the model from
/// the parameters and commits the start inputs to the radiation history.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", |inst| {
        inst.logger.call(|| "fmi2ExitInitializationMode()".into());
        ok(inst.exit_initialization_mode())
    })
}

/// `fmi2Terminate`: `StepComplete` → `Terminated` (Get* still allowed).
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Terminate", |inst| {
        inst.logger.call(|| "fmi2Terminate()".into());
        ok(inst.terminate())
    })
}

/// `fmi2Reset`: back to `Instantiated` ([`Instance::reset`]); FMU states stay allocated.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", |inst| {
        inst.logger.call(|| "fmi2Reset()".into());
        inst.reset();
        Ok(Fmi2Status::OK)
    })
}

// ---- get / set ----------------------------------------------------------------------------

/// `fmi2GetReal`: the values of `nvr` Real variables (outputs, inputs, parameters) in SI units.
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` elements each, `value` writable (module
/// doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetReal", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` writable elements overlapping nothing else (caller
        // contract).
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        ok(inst.get_real(vrs, out))
    })
}

/// `fmi2GetInteger`: the values of `nvr` Integer variables.
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` elements each, `value` writable (module
/// doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2GetInteger", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` writable elements overlapping nothing else (caller
        // contract).
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        ok(inst.get_integer(vrs, out))
    })
}

/// `fmi2GetBoolean`: the values of `nvr` Boolean variables (`fmi2True`/`fmi2False`).
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` elements each, `value` writable (module
/// doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBoolean", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` writable elements overlapping nothing else (caller
        // contract).
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        let mut b = vec_for(nvr, "value")?;
        b.resize(nvr, false);
        inst.get_boolean(vrs, &mut b)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = if x { fmi2True } else { fmi2False };
        }
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2GetString`: the values of `nvr` String variables; the returned strings are owned by
/// the instance and valid until its next fmi2GetString or fmi2FreeInstance.
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` elements each, `value` writable (module
/// doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetString", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` writable elements overlapping nothing else (caller
        // contract).
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        inst.strings = inst.get_string(vrs)?;
        for (o, s) in out.iter_mut().zip(&inst.strings) {
            *o = s.as_ptr();
        }
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2SetReal`: sets `nvr` Real inputs or parameters (SI units); NaN and out-of-range values
/// are fmi2Error and change nothing.
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` readable elements each (module doc, FFI
/// contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2SetReal", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` readable elements (caller contract).
        let vals = unsafe { slice(value, nvr, "value") }?;
        ok(inst.set_real(vrs, vals))
    })
}

/// `fmi2SetInteger`: sets `nvr` Integer parameters.
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` readable elements each (module doc, FFI
/// contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2SetInteger", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` readable elements (caller contract).
        let vals = unsafe { slice(value, nvr, "value") }?;
        ok(inst.set_integer(vrs, vals))
    })
}

/// `fmi2SetBoolean`: sets `nvr` Boolean parameters (any nonzero value is true).
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` readable elements each (module doc, FFI
/// contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2SetBoolean", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` readable elements (caller contract).
        let raw = unsafe { slice(value, nvr, "value") }?;
        let mut vals: Vec<bool> = vec_for(nvr, "value")?;
        vals.extend(raw.iter().map(|&b| b != fmi2False));
        ok(inst.set_boolean(vrs, &vals))
    })
}

/// `fmi2SetString`: sets `nvr` String parameters (copied; a NULL element is fmi2Error).
///
/// # Safety
/// `c`: an instance pointer; `vr` and `value`: `nvr` readable elements each, every `value[i]`
/// NULL or a string (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetString", |inst| {
        // SAFETY: `vr` points to `nvr` readable elements (caller contract).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` points to `nvr` readable elements (caller contract).
        let ptrs = unsafe { slice(value, nvr, "value") }?;
        let mut vals = vec_for(nvr, "value")?;
        for (i, &p) in ptrs.iter().enumerate() {
            // SAFETY: each element is NULL or a NUL-terminated string (caller contract).
            vals.push(unsafe { cstr(p) }.ok_or_else(|| {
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
///
/// The returned borrow is unbounded: the caller uses it only while `inst` keeps the state (no
/// fmi2FreeFMUstate in between), and takes no second borrow of the same state.
fn own_state<'a>(inst: &Instance, s: fmi2FMUstate, call: &str) -> Result<&'a mut FmuState, String> {
    if s.is_null() {
        return Err(format!("{call}: FMUstate is NULL"));
    }
    if !inst.states.contains(&(s as usize)) {
        return Err(format!(
            "{call}: FMUstate {s:p} was not allocated by this instance (or was freed)"
        ));
    }
    // SAFETY: `s` is in the instance's set of live states: a `Box::into_raw` pointer of an
    // `FmuState` not yet freed (only fmi2FreeFMUstate / fmi2FreeInstance free them, and they
    // remove it from the set first or together).
    let st = unsafe { &mut *(s as *mut FmuState) };
    if st.magic != STATE_MAGIC {
        return Err(format!("{call}: FMUstate {s:p} is corrupt"));
    }
    Ok(st)
}

/// Stores `state` into `*slot`: overwrites the state there when this instance owns it, else
/// allocates a new one.
///
/// # Safety
/// `slot` must be valid for reads and writes of one `fmi2FMUstate`.
unsafe fn store_state(inst: &mut Instance, slot: *mut fmi2FMUstate, state: FmuState) {
    // SAFETY: `slot` is readable (this function's contract).
    let cur = unsafe { *slot };
    if !cur.is_null() && inst.states.contains(&(cur as usize)) {
        // SAFETY: `cur` is one of this instance's live `Box<FmuState>` pointers (set checked).
        unsafe { *(cur as *mut FmuState) = state };
    } else {
        let p = Box::into_raw(Box::new(state)) as fmi2FMUstate;
        inst.states.insert(p as usize);
        // SAFETY: `slot` is writable (this function's contract).
        unsafe { *slot = p };
    }
}

/// `fmi2GetFMUstate`: a snapshot of the instance ([`FmuState`]) into `*FMUstate`; a state this
/// instance already owns there is overwritten, otherwise a new one is allocated.
///
/// # Safety
/// `c`: an instance pointer; `FMUstate`: NULL or a readable, writable state slot (module doc,
/// FFI contract).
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
        // SAFETY: `FMUstate` is not NULL and a valid slot (caller contract).
        unsafe { store_state(inst, FMUstate, s) };
        // SAFETY: as above; store_state has just written it.
        let p = unsafe { *FMUstate };
        inst.logger
            .call(|| format!("fmi2GetFMUstate -> {p:p} at t = {}", inst.time));
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2SetFMUstate`: restores a state of this instance (bit-identical continuation).
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract); `FMUstate` may be any value (checked).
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

/// `fmi2FreeFMUstate`: frees `*FMUstate` (a state of this instance) and sets the slot to NULL;
/// a NULL slot or NULL state is a no-op.
///
/// # Safety
/// `c`: an instance pointer; `FMUstate`: NULL or a readable, writable state slot (module doc,
/// FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> Fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", |inst| {
        // SAFETY: `FMUstate` is checked for NULL first, then a readable slot (caller contract).
        if FMUstate.is_null() || unsafe { (*FMUstate).is_null() } {
            return Ok(Fmi2Status::OK); // nothing to free
        }
        // SAFETY: as above.
        let p = unsafe { *FMUstate };
        own_state(inst, p, "fmi2FreeFMUstate")?;
        inst.states.remove(&(p as usize));
        // SAFETY: `p` was in the live-state set (own_state checked), i.e. a `Box::into_raw`
        // pointer not yet freed; it is removed from the set above, so it is freed once.
        let mut b = unsafe { Box::from_raw(p as *mut FmuState) };
        b.magic = 0;
        drop(b);
        // SAFETY: `FMUstate` is a writable slot (caller contract).
        unsafe { *FMUstate = std::ptr::null_mut() };
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2SerializedFMUstateSize`: the size in bytes of the serialized state ([`serialize`]).
///
/// # Safety
/// `c`: an instance pointer; `size`: NULL or writable (module doc, FFI contract).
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
        // SAFETY: `size` is not NULL and writable (caller contract).
        unsafe { *size = serialize::to_bytes(s).len() };
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2SerializeFMUstate`: writes the serialized state into `serializedState` (at least
/// fmi2SerializedFMUstateSize bytes).
///
/// # Safety
/// `c`: an instance pointer; `serializedState`: `size` writable bytes (module doc, FFI
/// contract).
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
        // SAFETY: `serializedState` holds `size` ≥ `bytes.len()` writable bytes (caller
        // contract, size checked above).
        let out = unsafe { slice_mut(serializedState as *mut u8, bytes.len(), "serializedState") }?;
        out.copy_from_slice(&bytes);
        Ok(Fmi2Status::OK)
    })
}

/// `fmi2DeSerializeFMUstate`: a new state (or the one this instance owns in `*FMUstate`,
/// overwritten) from `size` serialized bytes; a wrong magic number, version, GUID or size is
/// fmi2Error.
///
/// # Safety
/// `c`: an instance pointer; `serializedState`: `size` readable bytes; `FMUstate`: NULL or a
/// readable, writable state slot (module doc, FFI contract).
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
        // SAFETY: `serializedState` points to `size` readable bytes (caller contract).
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState") }?;
        let s = serialize::from_bytes(bytes, &inst.guid, inst.table.n_dof())?;
        // SAFETY: `FMUstate` is not NULL and a valid slot (caller contract).
        unsafe { store_state(inst, FMUstate, s) };
        Ok(Fmi2Status::OK)
    })
}

// ---- directional derivative ---------------------------------------------------------------

/// `fmi2GetDirectionalDerivative`: `dvUnknown = J · dvKnown` for the force outputs
/// `vUnknown_ref` and the position/velocity inputs `vKnown_ref` ([`super::derivative`]).
///
/// # Safety
/// `c`: an instance pointer; `vUnknown_ref`, `dvUnknown`: `nUnknown` elements each
/// (`dvUnknown` writable); `vKnown_ref`, `dvKnown`: `nKnown` readable elements each (module
/// doc, FFI contract).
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
        // SAFETY: `nUnknown` readable elements (caller contract).
        let unk = unsafe { slice(vUnknown_ref, nUnknown, "vUnknown_ref") }?;
        // SAFETY: `nKnown` readable elements (caller contract).
        let kn = unsafe { slice(vKnown_ref, nKnown, "vKnown_ref") }?;
        // SAFETY: `nKnown` readable elements (caller contract).
        let dk = unsafe { slice(dvKnown, nKnown, "dvKnown") }?;
        // SAFETY: `nUnknown` writable elements overlapping nothing else (caller contract).
        let du = unsafe { slice_mut(dvUnknown, nUnknown, "dvUnknown") }?;
        ok(inst.directional_derivative(unk, kn, dk, du))
    })
}

// ---- co-simulation ------------------------------------------------------------------------

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`): fmi2Error.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract); the arrays are not read.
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

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`): fmi2Error.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract); the arrays are not touched.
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

/// `fmi2DoStep`: commits the inputs last set at `currentCommunicationPoint` (s) to the
/// radiation history and advances by `communicationStepSize` (s, > 0; variable steps allowed).
/// `noSetFMUStatePriorToCurrentPoint` is ignored.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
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

/// `fmi2CancelStep`: fmi2Error — every fmi2DoStep is synchronous, there is nothing to cancel.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract).
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2CancelStep", |_| {
        Err("nothing to cancel: fmi2DoStep is synchronous (canRunAsynchronuously=\"false\")".into())
    })
}

/// `fmi2GetStatus`: only `fmi2DoStepStatus` (always fmi2OK: steps complete synchronously).
///
/// # Safety
/// `c`: an instance pointer; `value`: NULL or writable (module doc, FFI contract).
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
                // SAFETY: not NULL and writable (caller contract).
                unsafe { *value = Fmi2Status::OK as c_int }; // every DoStep completes synchronously
                Ok(Fmi2Status::OK)
            }
            FMI2_PENDING_STATUS | FMI2_LAST_SUCCESSFUL_TIME | FMI2_TERMINATED => Err(format!(
                "status kind {s} is not an fmi2Status kind (use the typed fmi2Get*Status)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

/// `fmi2GetRealStatus`: only `fmi2LastSuccessfulTime`, the time in s after the last step.
///
/// # Safety
/// `c`: an instance pointer; `value`: NULL or writable (module doc, FFI contract).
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
                // SAFETY: not NULL and writable (caller contract).
                unsafe { *value = inst.time };
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS | FMI2_TERMINATED => Err(format!(
                "status kind {s} has no Real value (only fmi2LastSuccessfulTime = 2)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

/// `fmi2GetIntegerStatus`: fmi2Error — FMI 2.0 defines no Integer status.
///
/// # Safety
/// `c`: an instance pointer (module doc, FFI contract); `value` is not touched.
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

/// `fmi2GetBooleanStatus`: only `fmi2Terminated` (always `fmi2False`: the FMU never asks to
/// end the simulation).
///
/// # Safety
/// `c`: an instance pointer; `value`: NULL or writable (module doc, FFI contract).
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
                // SAFETY: not NULL and writable (caller contract).
                unsafe { *value = fmi2False }; // the FMU never asks to end the simulation
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS | FMI2_LAST_SUCCESSFUL_TIME => Err(format!(
                "status kind {s} has no Boolean value (only fmi2Terminated = 3)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

/// `fmi2GetStringStatus`: only `fmi2PendingStatus` (a static string: no step is pending).
///
/// # Safety
/// `c`: an instance pointer; `value`: NULL or writable (module doc, FFI contract).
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
                // SAFETY: not NULL and writable (caller contract); the string is static.
                unsafe { *value = c"no asynchronous step is pending".as_ptr() };
                Ok(Fmi2Status::OK)
            }
            FMI2_DO_STEP_STATUS | FMI2_LAST_SUCCESSFUL_TIME | FMI2_TERMINATED => Err(format!(
                "status kind {s} has no String value (only fmi2PendingStatus = 1)"
            )),
            _ => Err(format!("unknown fmi2StatusKind {s}")),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{BodyGroup, VarId};

    /// A live instance of the project's one-body sphere (`resources/bem/sphere.h5`), built the
    /// way fmi2Instantiate builds it but with no logger callback, and published (registered).
    fn sphere_instance() -> fmi2Component {
        let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5");
        let bem = BemData::read(&f).unwrap();
        let info = ModelInfo {
            bem_file: "sphere.h5".into(),
            bodies: bem
                .bodies
                .iter()
                .map(|b| BodyInfo {
                    name: b.name.clone(),
                    cg: b.cg,
                })
                .collect(),
        };
        let table = VariableTable::new(&info).unwrap();
        let g = content_guid(&table, &std::fs::read(&f).unwrap());
        let logger = Logger::new(None, std::ptr::null_mut(), "unit", false);
        let res = f.parent().unwrap().to_path_buf();
        let inst = Instance::new(
            logger,
            "unit".into(),
            g,
            res,
            table,
            "sphere.h5".into(),
            bem,
        );
        let c = publish(inst);
        assert!(!c.is_null());
        c
    }

    /// GetReal and DoStep(t, 0.1) on `c`, each expected to return `want`.
    fn calls_on(c: fmi2Component, vr: u32, t: f64, want: Fmi2Status) {
        let mut y = f64::NAN;
        // SAFETY: `vr` and `y` are one element each; `c` may be anything (checked by the call).
        unsafe {
            assert_eq!(fmi2GetReal(c, &vr, 1, &mut y), want);
            assert_eq!(fmi2DoStep(c, t, 0.1, fmi2True), want);
        }
    }

    /// A freed instance pointer, NULL and pointers that never were instances get fmi2Error from
    /// DoStep, GetReal and FreeInstance — nothing is dereferenced, nothing crashes — and a busy
    /// instance (a call still running on it) is refused and not freed.
    #[test]
    fn test_exports_stale_and_foreign_instance_pointers() {
        let c = sphere_instance();
        let vr = VarId::Body {
            body: 0,
            group: BodyGroup::Position,
            dof: 2,
        }
        .value_reference(1);
        // SAFETY: `c` is a live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::OK);
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
        }
        // live: both calls work
        calls_on(c, vr, 0.0, Fmi2Status::OK);
        // busy: every call and the free are refused, the instance stays usable
        let busy = live::Busy::acquire(c as usize).unwrap();
        calls_on(c, vr, 0.1, Fmi2Status::Error);
        assert_eq!(free_instance(c), Fmi2Status::Error);
        drop(busy);
        calls_on(c, vr, 0.1, Fmi2Status::OK);
        // freed: its memory is gone, the calls answer from the registry
        assert_eq!(free_instance(c), Fmi2Status::OK);
        calls_on(c, vr, 0.2, Fmi2Status::Error);
        assert_eq!(free_instance(c), Fmi2Status::Error);
        // SAFETY: a stale pointer is checked, not dereferenced.
        unsafe { fmi2FreeInstance(c) };
        // NULL and pointers that never were instances
        let mut not_an_instance = [0u64; 64];
        let foreign = [
            std::ptr::null_mut(),
            not_an_instance.as_mut_ptr() as fmi2Component,
            0xdead_beef_usize as fmi2Component,
            usize::MAX as fmi2Component,
        ];
        for p in foreign {
            calls_on(p, vr, 0.0, Fmi2Status::Error);
            assert_eq!(free_instance(p), Fmi2Status::Error);
            // SAFETY: checked, not dereferenced.
            unsafe { fmi2FreeInstance(p) };
        }
        assert_eq!(not_an_instance, [0u64; 64]);
    }
}
