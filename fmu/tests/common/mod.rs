//! What the FMI tests share: the reference coefficient file, a logger that keeps each
//! instance's messages, and an unpacked FMU in a temporary folder instantiated through the
//! exported functions (no dlopen).
//! Reference: `$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5` (tests skip with one line when
//! it is absent).
// Each test file uses its own subset of these helpers.
#![allow(dead_code)]

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu::BemData;
use model_description::{
    content_guid, BodyGroup, BodyInfo, ModelInfo, Param, VarId, VariableTable,
};
use std::ffi::{CStr, CString};
use std::path::PathBuf;
use std::sync::Mutex;

/// The reference sphere file, or `None` (with one line naming `test`) when it is absent.
pub fn reference(test: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::var_os("HYDRO_REFERENCE_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_relative() { root.join(p) } else { p })
        .unwrap_or_else(|| root.join("../shared/reference"));
    let f = dir.join("bem/bemio/sphere_wamit.h5");
    if f.is_file() {
        Some(f)
    } else {
        eprintln!(
            "{test}: reference data not found at {} (set HYDRO_REFERENCE_DIR); skipped",
            dir.display()
        );
        None
    }
}

/// Log messages of one instance: the logger's componentEnvironment points here.
pub type Log = Mutex<Vec<(Fmi2Status, String)>>;

pub extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _: fmi2String,
    status: Fmi2Status,
    _: fmi2String,
    msg: fmi2String,
) {
    // SAFETY: `env` is the componentEnvironment `Fmu::instantiate` set, a `&Log` that outlives
    // the instance.
    let log = unsafe { &*(env as *const Log) };
    // SAFETY: the FMU passes a valid NUL-terminated message that lives for the call.
    let m = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .replace("%%", "%");
    log.lock().unwrap().push((status, m));
}

/// An unpacked FMU in a temp dir: resources/<file>, the GUID, the table.
pub struct Fmu {
    pub dir: PathBuf,
    pub uri: CString,
    pub guid: CString,
    pub table: VariableTable,
    pub bem: BemData,
}

impl Fmu {
    pub fn new(test: &str, bem: &std::path::Path) -> Self {
        let dir = std::env::temp_dir().join(format!("hydrofmu_{test}_{}", std::process::id()));
        let res = dir.join("resources");
        std::fs::create_dir_all(&res).unwrap();
        let name = bem.file_name().unwrap().to_str().unwrap();
        std::fs::copy(bem, res.join(name)).unwrap();
        let data = BemData::read(bem).unwrap();
        let info = ModelInfo {
            bem_file: name.into(),
            bodies: data
                .bodies
                .iter()
                .map(|b| BodyInfo {
                    name: b.name.clone(),
                    cg: b.cg,
                })
                .collect(),
        };
        let table = VariableTable::new(&info).unwrap();
        let guid = CString::new(content_guid(&table, &std::fs::read(bem).unwrap())).unwrap();
        // percent-encoded, as importers write it
        let uri = CString::new(format!(
            "file://{}",
            res.display().to_string().replace('_', "%5F")
        ))
        .unwrap();
        Fmu {
            dir,
            uri,
            guid,
            table,
            bem: data,
        }
    }

    pub fn instantiate(&self, log: &Log) -> fmi2Component {
        // SAFETY: (test only) a non-variadic logger called through the variadic pointer type; on
        // x86-64 System V that call is ABI-compatible for these pointer/int arguments.
        let lg: fmi2CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                extern "C" fn(_, _, _, _, _),
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    Fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(logger)
        });
        let cb = fmi2CallbackFunctions {
            logger: lg,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: log as *const Log as *mut _,
        };
        // SAFETY: the name, GUID and URI are NUL-terminated and outlive the call, and `cb` holds
        // `log`, which the tests keep alive until they free the instance.
        unsafe {
            fmi2Instantiate(
                c"test".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                self.uri.as_ptr(),
                &cb,
                0,
                0,
            )
        }
    }

    pub fn vr(&self, id: VarId) -> u32 {
        id.value_reference(self.table.n_bodies)
    }

    /// The value reference of parameter `p`, as the one-element array the setters take.
    pub fn param(&self, p: Param) -> [u32; 1] {
        [self.vr(VarId::Param(p))]
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

pub fn body(group: BodyGroup, dof: usize) -> VarId {
    VarId::Body {
        body: 0,
        group,
        dof,
    }
}

pub fn last_error(log: &Log) -> String {
    log.lock()
        .unwrap()
        .iter()
        .rev()
        .find(|(s, _)| *s >= Fmi2Status::Error)
        .map(|(_, m)| m.clone())
        .unwrap_or_default()
}
