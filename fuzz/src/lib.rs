//! What the fuzz targets share: a scratch folder per process, the seed writer, a tiny BEMIO file
//! cut from the project's own `resources/bem/sphere.h5`, and an unpacked FMU around that file
//! driven through the exported FMI 2.0 functions (as `fmu/tests/fmi2_abi.rs` does).
//!
//! Seeds: when `HYDROFMU_FUZZ_SEEDS` names a folder, a target's `init` writes its seed inputs
//! there (`run.sh` does that before each run, so nothing generated is committed).

use hydrofmu::bem::irf::{ExcitationIrf, IrfOptions, RadiationIrf};
use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu::BemData;
use model_description::{content_guid, BodyInfo, ModelInfo, VariableTable};
use ndarray::Axis;
use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The repository root (the folder above `fuzz/`).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The reference folder (`$HYDRO_REFERENCE_DIR`, else `../shared/reference` next to the
/// repository), when it exists. Read for seeds only; nothing from it is committed.
pub fn reference() -> Option<PathBuf> {
    let d = std::env::var_os("HYDRO_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("../shared/reference"));
    d.is_dir().then_some(d)
}

/// This process's scratch folder (`$TMPDIR/hydrofmu_fuzz_<pid>`), created on first use.
pub fn scratch() -> &'static Path {
    static D: OnceLock<PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("hydrofmu_fuzz_{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("scratch folder");
        d
    })
}

/// Writes `bytes` to `scratch()/name` (replacing the file, so HDF5 never sees a stale inode).
pub fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let p = scratch().join(name);
    let _ = std::fs::remove_file(&p);
    std::fs::write(&p, bytes).expect("scratch write");
    p
}

/// Writes the seed `name` into `$HYDROFMU_FUZZ_SEEDS` when that is set.
pub fn seed(name: &str, bytes: &[u8]) {
    if let Some(d) = std::env::var_os("HYDROFMU_FUZZ_SEEDS") {
        let d = PathBuf::from(d);
        std::fs::create_dir_all(&d).expect("seed folder");
        std::fs::write(d.join(name), bytes).expect("seed write");
    }
}

/// True when seeds are being written (skip expensive seed generation otherwise).
pub fn seeding() -> bool {
    std::env::var_os("HYDROFMU_FUZZ_SEEDS").is_some()
}

/// Prints `what` when `HYDROFMU_FUZZ_VERBOSE` is set (to check that the seeds are accepted).
pub fn verbose(what: impl FnOnce() -> String) {
    if std::env::var_os("HYDROFMU_FUZZ_VERBOSE").is_some() {
        eprintln!("{}", what());
    }
}

/// The sphere's coefficients cut to 10 frequencies, with impulse responses of 4 s on a 0.2 s
/// grid: small enough that reading it and building the model take milliseconds.
pub fn tiny_bem() -> BemData {
    let mut d = BemData::read(repo().join("resources/bem/sphere.h5")).expect("sphere.h5");
    let nw = d.omega.len();
    let mut keep: Vec<usize> = (0..10).map(|k| k * (nw - 1) / 9).collect();
    keep.dedup();
    d.omega = keep.iter().map(|&w| d.omega[w]).collect();
    d.added_mass = d.added_mass.select(Axis(0), &keep);
    d.radiation_damping = d.radiation_damping.select(Axis(0), &keep);
    d.excitation = d.excitation.select(Axis(2), &keep);
    let opts = IrfOptions {
        radiation_duration: 4.0,
        radiation_dt: 0.2,
        excitation_half_duration: 4.0,
        excitation_dt: 0.2,
    };
    d.radiation_irf = Some(RadiationIrf::compute(&d, &opts));
    d.excitation_irf = Some(ExcitationIrf::compute(&d, &opts));
    d.validate().expect("tiny sphere valid");
    d
}

/// The bytes of [`tiny_bem`] as a BEMIO `.h5` (written once per process).
pub fn tiny_h5() -> &'static [u8] {
    static B: OnceLock<Vec<u8>> = OnceLock::new();
    B.get_or_init(|| {
        let p = scratch().join("tiny_sphere.h5");
        hydrofmu::bem::bemio_write::write(&tiny_bem(), &p).expect("write tiny h5");
        std::fs::read(&p).expect("read tiny h5")
    })
}

/// File name of the coefficient file inside the fuzzed FMU's `resources/`.
pub const BEM_NAME: &str = "tiny_sphere.h5";

/// An unpacked FMU: `resources/` holding [`tiny_h5`], its GUID, its variable table.
pub struct Fmu {
    /// `file://` URI of the resources folder.
    pub uri: CString,
    /// The content GUID the FMU expects.
    pub guid: CString,
    /// The variables (value references, types, causalities).
    pub table: VariableTable,
}

/// The FMU of this process (set up once).
pub fn fmu() -> &'static Fmu {
    static F: OnceLock<Fmu> = OnceLock::new();
    F.get_or_init(|| {
        let res = scratch().join("fmu/resources");
        std::fs::create_dir_all(&res).expect("resources");
        let bytes = tiny_h5();
        std::fs::write(res.join(BEM_NAME), bytes).expect("resources/bem");
        let data = BemData::read(res.join(BEM_NAME)).expect("tiny h5 readable");
        let info = ModelInfo {
            bem_file: BEM_NAME.into(),
            bodies: data
                .bodies
                .iter()
                .map(|b| BodyInfo {
                    name: b.name.clone(),
                    cg: b.cg,
                })
                .collect(),
        };
        let table = VariableTable::new(&info).expect("table");
        let guid = CString::new(content_guid(&table, bytes)).unwrap();
        let uri = CString::new(format!("file://{}", res.display())).unwrap();
        Fmu { uri, guid, table }
    })
}

extern "C" fn logger(
    _env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: Fmi2Status,
    _category: fmi2String,
    msg: fmi2String,
) {
    let s = status as i32;
    assert!((0..=5).contains(&s), "logger called with status {s}");
    assert!(!msg.is_null(), "logger called with a NULL message");
    if std::env::var_os("HYDROFMU_FUZZ_VERBOSE").is_some() {
        // SAFETY: the FMU passes a NUL-terminated message that lives for the call (checked
        // non-NULL above).
        let m = unsafe { CStr::from_ptr(msg) };
        eprintln!("fmu log [{s}]: {}", m.to_string_lossy());
    }
}

/// The callbacks handed to fmi2Instantiate (a logger that checks its arguments).
pub fn callbacks() -> fmi2CallbackFunctions {
    // SAFETY: a non-variadic logger called through the variadic pointer type; on x86-64 System
    // V that call is ABI-compatible for these pointer/int arguments (as in fmu/tests/fmi2_abi.rs).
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
    fmi2CallbackFunctions {
        logger: lg,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// A new co-simulation instance of [`fmu`] (NULL when instantiation failed).
pub fn instantiate(logging: bool) -> fmi2Component {
    let f = fmu();
    let cb = callbacks();
    // SAFETY: the strings are NUL-terminated and outlive the call; `cb` holds a logger that is
    // a plain function.
    unsafe {
        fmi2Instantiate(
            c"fuzz".as_ptr(),
            FMI2_CO_SIMULATION,
            f.guid.as_ptr(),
            f.uri.as_ptr(),
            &cb,
            0,
            logging as fmi2Boolean,
        )
    }
}

/// Checks an FMI status is one of fmi2OK..fmi2Pending and returns it as its code.
pub fn status(s: Fmi2Status, call: &str) -> i32 {
    let c = s as i32;
    assert!((0..=5).contains(&c), "{call} returned status {c}");
    c
}

/// FNV-1a 64 (the checksum of serialized FMU states, fmu/src/fmi2/serialize.rs).
pub fn fnv64(b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &x in b {
        h ^= x as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Makes a mutated serialized state pass the header checks: patches the total size (bytes
/// 12..20) to the length and recomputes the trailing checksum, so the fuzzer reaches the field
/// parser instead of being stopped by the checksum.
pub fn fix_state_header(b: &mut [u8]) {
    let n = b.len();
    if n < 28 {
        return;
    }
    b[12..20].copy_from_slice(&(n as u64).to_le_bytes());
    let c = fnv64(&b[..n - 8]);
    b[n - 8..].copy_from_slice(&c.to_le_bytes());
}

/// A little reader of fuzz bytes: values run out as zeros.
pub struct Bytes<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// Reads `b` from the start.
    pub fn new(b: &'a [u8]) -> Self {
        Bytes { b, pos: 0 }
    }
    /// True when every byte was read.
    pub fn done(&self) -> bool {
        self.pos >= self.b.len()
    }
    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let x = self.b.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        x
    }
    /// The next 4 bytes, little-endian.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// The next 8 bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }
    /// A real: one byte picks a value from a table of edge cases and usual step sizes, or
    /// (≥ 0x80) takes the next 8 bytes as raw bits.
    pub fn f64(&mut self) -> f64 {
        const T: [f64; 24] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.2,
            0.01,
            0.05,
            1e-3,
            1e-6,
            1e-12,
            7.0,
            1.5,
            100.0,
            1e9,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            5e-324,
            0.3,
            2.5,
        ];
        let k = self.u8();
        if k >= 0x80 {
            f64::from_bits(self.u64())
        } else {
            T[k as usize % T.len()]
        }
    }
    /// An i32: small values mostly, raw bits for ≥ 0xf0.
    pub fn i32(&mut self) -> i32 {
        let k = self.u8();
        if k >= 0xf0 {
            self.u32() as i32
        } else {
            k as i32 - 8
        }
    }
    /// Up to `max` bytes (length byte first).
    pub fn bytes(&mut self, max: usize) -> &'a [u8] {
        let n = (self.u8() as usize % (max + 1)).min(self.b.len().saturating_sub(self.pos));
        let s = &self.b[self.pos.min(self.b.len())..(self.pos + n).min(self.b.len())];
        self.pos += n;
        s
    }
}

/// The value reference of parameter `p`.
pub fn param_vr(p: model_description::Param) -> u32 {
    model_description::VarId::Param(p).value_reference(fmu().table.n_bodies)
}

/// The value references of every Real output (forces, accelerations, added mass, elevation).
pub fn real_outputs() -> Vec<u32> {
    use model_description::{Causality, ScalarType};
    fmu()
        .table
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.scalar_type == ScalarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// fmi2SetupExperiment(start 0, no stop), Enter- and ExitInitializationMode, with the Integer
/// and Real parameters given set in initialization mode; the status of each call, in order.
pub fn initialize(
    c: fmi2Component,
    ints: &[(model_description::Param, i32)],
    reals: &[(model_description::Param, f64)],
) -> Vec<i32> {
    let mut st = Vec::new();
    // SAFETY: `c` is a live instance (or NULL, which every call checks); the value arrays have
    // as many elements as their value references.
    unsafe {
        st.push(status(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup"));
        st.push(status(fmi2EnterInitializationMode(c), "enter"));
        for &(p, x) in ints {
            let vr = [param_vr(p)];
            st.push(status(
                fmi2SetInteger(c, vr.as_ptr(), 1, [x].as_ptr()),
                "setint",
            ));
        }
        for &(p, x) in reals {
            let vr = [param_vr(p)];
            st.push(status(
                fmi2SetReal(c, vr.as_ptr(), 1, [x].as_ptr()),
                "setreal",
            ));
        }
        st.push(status(fmi2ExitInitializationMode(c), "exit"));
    }
    st
}

/// Serializes the state in `s` of instance `c` (None when a call fails).
pub fn serialize(c: fmi2Component, s: fmi2FMUstate) -> Option<Vec<u8>> {
    let mut n = 0usize;
    // SAFETY: `c` is a live instance, `n` a writable size, `s` any state value (checked by the
    // FMU); the buffer has the `n` bytes the FMU reported.
    unsafe {
        if status(fmi2SerializedFMUstateSize(c, s, &mut n), "size") != 0 {
            return None;
        }
        let mut b = vec![0u8; n];
        if status(
            fmi2SerializeFMUstate(c, s, b.as_mut_ptr() as *mut _, n),
            "serialize",
        ) != 0
        {
            return None;
        }
        Some(b)
    }
}
