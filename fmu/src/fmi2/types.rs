//! The C types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), written
//! out by hand. `fmi2Boolean` is a C `int`; enums received from C (fmi2Type, fmi2StatusKind) are
//! taken as `c_int` and checked, never transmuted.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the opaque instance handle (here a `Box<Instance>` pointer).
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer, passed back to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the opaque FMU-state handle (here a `Box<FmuState>` pointer).
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`: a variable's `valueReference` (C `unsigned int`).
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`: C `double`.
pub type fmi2Real = f64;
/// `fmi2Integer`: C `int`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`: C `int`, [`fmi2False`] = 0, anything else true.
pub type fmi2Boolean = c_int;
/// `fmi2Char`: C `char`.
pub type fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated C string `const fmi2Char*`.
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`: C `char`, the element of a serialized FMU state.
pub type fmi2Byte = c_char;

/// `fmi2True` = 1.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False` = 0.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fmi2Status {
    /// `fmi2OK`: all well.
    OK = 0,
    /// `fmi2Warning`: done, but something is questionable (see the log).
    Warning = 1,
    /// `fmi2Discard`: the step could not be carried out (co-simulation).
    Discard = 2,
    /// `fmi2Error`: the call failed; the instance may still be usable (see the log).
    Error = 3,
    /// `fmi2Fatal`: the instance (or all instances) can no longer be used.
    Fatal = 4,
    /// `fmi2Pending`: an asynchronous step is still running (never returned here).
    Pending = 5,
}

impl Fmi2Status {
    /// The C name of the status (`"fmi2OK"` …), for messages.
    pub fn name(self) -> &'static str {
        match self {
            Fmi2Status::OK => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type` `fmi2ModelExchange` = 0 (not implemented by this FMU).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` `fmi2CoSimulation` = 1.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` `fmi2DoStepStatus` = 0.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2StatusKind` `fmi2PendingStatus` = 1.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2StatusKind` `fmi2LastSuccessfulTime` = 2.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind` `fmi2Terminated` = 3.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: printf-style and variadic; HydroFMU passes a pre-formatted,
/// `%`-escaped message and no variadic arguments.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: Fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`: `calloc`-like (unused: the FMU allocates with Rust's allocator).
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(n: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`: `free`-like (unused).
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished`: completion callback of an asynchronous step (unused: steps are
/// synchronous).
pub type fmi2StepFinished =
    Option<unsafe extern "C" fn(env: fmi2ComponentEnvironment, status: Fmi2Status)>;

/// `fmi2CallbackFunctions` (passed by pointer to `fmi2Instantiate`; the FMU copies the fields).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// `logger`: required (fmi2Instantiate refuses NULL).
    pub logger: fmi2CallbackLogger,
    /// `allocateMemory`: may be NULL (unused).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// `freeMemory`: may be NULL (unused).
    pub freeMemory: fmi2CallbackFreeMemory,
    /// `stepFinished`: may be NULL (unused).
    pub stepFinished: fmi2StepFinished,
    /// `componentEnvironment`: passed as the first argument of every `logger` call.
    pub componentEnvironment: fmi2ComponentEnvironment,
}
