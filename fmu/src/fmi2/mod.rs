//! The FMI 2.0 co-simulation C ABI of HydroFMU: a thin adapter between an importer and
//! [`crate::model::HydroModel`]. The variables are those of [`model_description`] (the same
//! table the packager writes into modelDescription.xml).
//!
//! | file | concept |
//! |---|---|
//! | [`types`] | the C types of the FMI 2.0 headers |
//! | [`logger`] | the importer's logger: pre-formatted, `%`-escaped messages, debug filter |
//! | [`uri`] | `fmuResourceLocation` (file URI) → directory |
//! | [`params`] | parameter values, checks, conversion to `WaveSpec`/options, elevation files |
//! | [`instance`] | one instance: lifecycle state machine, Set/Get, DoStep, lazy outputs |
//! | [`state`] | FMU state snapshots (Get/Set/Free FMUstate) |
//! | [`serialize`] | the serialized byte format of a state |
//! | [`derivative`] | directional derivatives ∂force/∂position, ∂force/∂velocity |
//! | [`exports`] | the 34 exported `fmi2*` functions (catch_unwind, NULL checks), FFI contract |
//! | `live` (private) | the registry of live instances: stale/foreign pointers → fmi2Error |
//!
//! Semantics (docs/contracts.md, "FMU contract"): outputs are a pure function of (committed
//! history, time, current inputs) — Set/Get repeatedly at one communication point has no side
//! effect; `fmi2DoStep(t, h)` commits the inputs last set at t to the radiation history and
//! advances to t + h; variable step sizes are accepted. Instances are independent heap objects,
//! safe to use from different threads (one thread per instance at a time, as FMI requires); the
//! only global state is the registry of live instance addresses, which lets every call reject a
//! freed or foreign `fmi2Component` before touching it.

pub mod derivative;
pub mod exports;
pub mod instance;
mod live;
pub mod logger;
pub mod params;
pub mod serialize;
pub mod state;
pub mod types;
pub mod uri;

pub use instance::{Instance, Lifecycle};
pub use state::FmuState;
pub use types::{fmi2CallbackFunctions, Fmi2Status};
