//! A wind-turbine controller in a shared library with the Bladed-style interface that wind
//! turbine codes call once per time step (ROSCO's `libdiscon.so`, DTU's, …):
//!
//! ```c
//! void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE, char *avcOUTNAME,
//!             char *avcMSG);
//! ```
//!
//! `avrSWAP` is a 1-based array of f32 exchanged both ways (the entries used here, from the
//! Bladed manual and ROSCO's `ReadAvrSWAP`): in — 1 status (0 first call, 1 running, −1 last),
//! 2 time (s), 3 step (s), 4/33/34 blade pitch (rad), 14 shaft power, 15 electrical power (W),
//! 20 generator speed, 21 rotor speed (rad/s), 23 measured generator torque (N·m), 27 hub-height
//! wind speed (m/s), 49 the message buffer's length, 50 the input file name's (with its NUL),
//! 51 the output name buffer's (Bladed's records; ROSCO reads the name with 50), 61 number of
//! blades, 53/54 tower-top fore-aft and side-side acceleration (m/s²), 83 nacelle angular
//! (pitch) acceleration (rad/s²), 1001… the extended interface's platform motions (zero here:
//! the IEA 15 MW `DISCON.IN`s do not read them, Ext_Interface off); out — 45 collective pitch
//! demand (rad), 47 generator torque demand (N·m). 10 (pitch as angles) and 28 (no individual
//! pitch) are 0. `aviFAIL` < 0 is an error with its message in `avcMSG`.
//!
//! A library keeps one controller state per loaded file, so each [`Discon`] loads its own copy
//! (a file in the temporary folder, removed once loaded); the original is loaded once for the
//! process, which puts its dependencies (ROSCO's bundled Fortran runtime, found by its RPATH)
//! in place for the copies. Calls are made one at a time in the process (the copies share the
//! runtime's file units).

use std::ffi::{c_char, c_float, c_int, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The library's `DISCON` entry point (module docs), called through the C ABI.
///
/// # Safety
///
/// A call must pass `avrSWAP` with at least as many f32 entries as the controller reads
/// ([`SWAP_LENGTH`]), a writable `aviFAIL`, `accINFILE` NUL-terminated with its length (NUL
/// included) in entry 50, and `avcOUTNAME` and `avcMSG` writable for the lengths announced in
/// entries 51 and 49; the library the pointer came from must still be loaded. The copies of a
/// library share its language runtime, so calls must not overlap (the `CALLS` lock).
type DisconFn =
    unsafe extern "C" fn(*mut c_float, *mut c_int, *const c_char, *mut c_char, *mut c_char);

/// Entries of the swap array `avrSWAP` (1-based, as the Bladed manual numbers its records;
/// [`Discon`] stores them 0-based). "In" entries are written by the simulation before each
/// call, "out" entries read after it; every entry is an f32.
pub mod swap {
    /// avrSWAP(1), in: the call's status — 0 the first call (the controller reads its input
    /// file), 1 a running step, −1 the last call (it closes its files).
    pub const STATUS: usize = 1;
    /// avrSWAP(2), in: the current simulation time (s).
    pub const TIME: usize = 2;
    /// avrSWAP(3), in: the communication interval, the time step between calls (s).
    pub const DT: usize = 3;
    /// avrSWAP(4), in: blade 1's measured pitch angle (rad, positive toward feather).
    pub const PITCH_1: usize = 4;
    /// avrSWAP(14), in: the measured shaft power, low-speed-shaft torque × rotor speed (W).
    pub const SHAFT_POWER: usize = 14;
    /// avrSWAP(15), in: the measured electrical power output (W).
    pub const ELECTRICAL_POWER: usize = 15;
    /// avrSWAP(20), in: the measured generator (high-speed-shaft) speed (rad/s).
    pub const GENERATOR_SPEED: usize = 20;
    /// avrSWAP(21), in: the measured rotor (low-speed-shaft) speed (rad/s).
    pub const ROTOR_SPEED: usize = 21;
    /// avrSWAP(23), in: the measured generator torque on the high-speed shaft (N·m).
    pub const GENERATOR_TORQUE: usize = 23;
    /// avrSWAP(27), in: the hub-height wind speed (m/s; ROSCO's `HorWindV`).
    pub const WIND_SPEED: usize = 27;
    /// avrSWAP(33), in: blade 2's measured pitch angle (rad).
    pub const PITCH_2: usize = 33;
    /// avrSWAP(34), in: blade 3's measured pitch angle (rad).
    pub const PITCH_3: usize = 34;
    /// avrSWAP(45), out: the demanded collective pitch angle (rad).
    pub const PITCH_DEMAND: usize = 45;
    /// avrSWAP(47), out: the demanded generator torque on the high-speed shaft (N·m).
    pub const TORQUE_DEMAND: usize = 47;
    /// avrSWAP(49), in: the length of the `avcMSG` buffer (characters, with its NUL).
    pub const MESSAGE_LENGTH: usize = 49;
    /// avrSWAP(50), in: the length of the `accINFILE` string (characters, with its NUL; ROSCO
    /// reads the input file name with this length).
    pub const INFILE_LENGTH: usize = 50;
    /// avrSWAP(51), in: the length of the `avcOUTNAME` buffer (characters, with its NUL).
    pub const OUTNAME_LENGTH: usize = 51;
    /// avrSWAP(53), in: the tower top's fore-aft acceleration (m/s², ROSCO's `FA_Acc_TT`).
    pub const TOWER_TOP_FA_ACCELERATION: usize = 53;
    /// avrSWAP(54), in: the tower top's side-side acceleration (m/s², ROSCO's `SS_Acc_TT`).
    pub const TOWER_TOP_SS_ACCELERATION: usize = 54;
    /// avrSWAP(61), in: the number of blades (a count, as an f32).
    pub const BLADES: usize = 61;
    /// avrSWAP(83), in: the nacelle's angular (pitch, nodding) acceleration (rad/s², ROSCO's
    /// `NacIMU_FA_RAcc`).
    pub const NACELLE_ANGULAR_ACCELERATION: usize = 83;
}

/// Length of the swap array (entries; ROSCO reads up to the extended interface's ~1020).
pub const SWAP_LENGTH: usize = 3000;
/// Length of the message and output-name buffers (bytes, with the NUL; avrSWAP(49), (51)).
pub const TEXT_LENGTH: usize = 1024;

/// What the controller reads each step: the measured state written into `avrSWAP` before the
/// call (each field names its entry, [`swap`]). Angles and speeds are SI (rad, rad/s), the
/// default all zeros.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurements {
    /// Simulation time (s), avrSWAP(2).
    pub time: f64,
    /// Time step between calls (s), avrSWAP(3).
    pub dt: f64,
    /// Blade pitch (rad, positive toward feather), per blade: avrSWAP(4), (33), (34).
    pub pitch: [f64; 3],
    /// Number of blades, avrSWAP(61).
    pub blades: usize,
    /// Rotor (low-speed-shaft) speed Ω (rad/s), avrSWAP(21).
    pub rotor_speed: f64,
    /// Generator (high-speed-shaft) speed N Ω (rad/s), avrSWAP(20).
    pub generator_speed: f64,
    /// Generator torque on the high-speed shaft (N·m), avrSWAP(23).
    pub generator_torque: f64,
    /// Shaft power, low-speed-shaft torque × Ω (W), avrSWAP(14).
    pub shaft_power: f64,
    /// Electrical power (W), avrSWAP(15).
    pub electrical_power: f64,
    /// Hub-height wind speed (m/s), avrSWAP(27).
    pub wind_speed: f64,
    /// The nacelle's angular acceleration about its lateral (y) axis, nose down positive
    /// (rad/s², ROSCO's NacIMU_FA_RAcc: Fl_Mode = 2), avrSWAP(83).
    pub nacelle_angular_acceleration: f64,
    /// The tower top's fore-aft (x, downwind) and side-side (y) accelerations in the nacelle's
    /// axes (m/s², ROSCO's FA_Acc_TT and SS_Acc_TT: Fl_Mode = 1, tower dampers), avrSWAP(53)
    /// and avrSWAP(54).
    pub tower_top_acceleration: [f64; 2],
}

/// What it commands: the demands read from `avrSWAP` after the call.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demands {
    /// Collective pitch (rad), avrSWAP(45).
    pub pitch: f64,
    /// Generator torque on the high-speed shaft (N·m), avrSWAP(47).
    pub generator_torque: f64,
}

/// A loaded controller (module docs).
pub struct Discon {
    /// `DISCON` of the private copy `_lib`: valid while `_lib` is loaded, i.e. for the whole
    /// life of this value (the library is unloaded only when the `Discon` is dropped).
    func: DisconFn,
    /// The private copy of the library, kept loaded for `func`.
    _lib: libloading::Library,
    /// `avrSWAP`, [`SWAP_LENGTH`] entries (entry i of the module docs at index i − 1).
    swap: Vec<f32>,
    /// `accINFILE`: the input file's path, NUL-terminated.
    infile: CString,
    /// `avcOUTNAME`: the output name, NUL-padded to [`TEXT_LENGTH`] bytes (at least one NUL).
    outname: Vec<u8>,
    /// `avcMSG`: [`TEXT_LENGTH`] bytes, zeroed before each call.
    message: Vec<u8>,
    /// The library's path as the case gave it (for the error messages).
    library: PathBuf,
    /// Calls made so far (the first has status 0).
    calls: usize,
    /// Whether the last call (status −1) was made.
    finished: bool,
}

/// The originals loaded for the process (their dependencies stay in place for the copies), and
/// a counter naming the copies.
static ORIGINALS: Mutex<Vec<(PathBuf, libloading::Library)>> = Mutex::new(Vec::new());
/// One call at a time in the process: the copies share their language runtime (ROSCO's Fortran
/// I/O units), which is not safe for concurrent use.
static CALLS: Mutex<()> = Mutex::new(());
/// The number of copies made in the process, which names the next one.
static COPIES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

impl Discon {
    /// Loads a private copy of `library` with the controller input file `input` (its path is
    /// passed as `accINFILE`); the controller's own outputs go to `out_name` (e.g.
    /// `out/case.RO`: ROSCO writes `out/case.RO.dbg`). Errors name the file.
    pub fn load(library: &Path, input: &Path, out_name: &Path) -> Result<Discon, String> {
        if !library.is_file() {
            return Err(format!(
                "{}: the controller library does not exist",
                library.display()
            ));
        }
        if !input.is_file() {
            return Err(format!(
                "{}: the controller input file does not exist",
                input.display()
            ));
        }
        let canonical = library
            .canonicalize()
            .map_err(|e| format!("{}: {e}", library.display()))?;
        load_original(library, &canonical)?;
        let lib = load_copy(library, &canonical)?;
        // SAFETY: `DISCON` has the Bladed signature (module docs; a library without the symbol is
        // refused), the symbol name is NUL-terminated, and the copied fn pointer is stored next
        // to `lib` in the `Discon`, so it is never called after the library is unloaded.
        let func: DisconFn = unsafe {
            *lib.get::<DisconFn>(b"DISCON\0")
                .map_err(|e| format!("{}: no DISCON function: {e}", library.display()))?
        };
        let infile = CString::new(input.display().to_string())
            .map_err(|_| format!("{}: the path has a NUL byte", input.display()))?;
        let mut outname = out_name.display().to_string().into_bytes();
        if outname.len() >= TEXT_LENGTH {
            return Err(format!(
                "{}: the output name is longer than {} bytes",
                out_name.display(),
                TEXT_LENGTH - 1
            ));
        }
        outname.resize(TEXT_LENGTH, 0);
        Ok(Discon {
            func,
            _lib: lib,
            swap: vec![0.0; SWAP_LENGTH],
            infile,
            outname,
            message: vec![0; TEXT_LENGTH],
            library: library.to_path_buf(),
            calls: 0,
            finished: false,
        })
    }

    /// Writes avrSWAP(i) (1-based, [`swap`]) as f32.
    fn set(&mut self, i: usize, v: f64) {
        self.swap[i - 1] = v as f32;
    }

    /// Reads avrSWAP(i) (1-based, [`swap`]).
    fn get(&self, i: usize) -> f64 {
        self.swap[i - 1] as f64
    }

    /// One call with status `status` (0 first, 1 running, −1 last).
    fn call(&mut self, status: f64, m: &Measurements) -> Result<Demands, String> {
        use swap::*;
        self.set(STATUS, status);
        self.set(TIME, m.time);
        self.set(DT, m.dt);
        self.set(PITCH_1, m.pitch[0]);
        self.set(PITCH_2, m.pitch[1]);
        self.set(PITCH_3, m.pitch[2]);
        self.set(SHAFT_POWER, m.shaft_power);
        self.set(ELECTRICAL_POWER, m.electrical_power);
        self.set(GENERATOR_SPEED, m.generator_speed);
        self.set(ROTOR_SPEED, m.rotor_speed);
        self.set(GENERATOR_TORQUE, m.generator_torque);
        self.set(WIND_SPEED, m.wind_speed);
        self.set(BLADES, m.blades as f64);
        self.set(NACELLE_ANGULAR_ACCELERATION, m.nacelle_angular_acceleration);
        self.set(TOWER_TOP_FA_ACCELERATION, m.tower_top_acceleration[0]);
        self.set(TOWER_TOP_SS_ACCELERATION, m.tower_top_acceleration[1]);
        // avrSWAP(10) = 0: pitch demanded as angles (not rates); avrSWAP(28) = 0: collective
        // pitch (no individual pitch control)
        self.set(10, 0.0);
        self.set(28, 0.0);
        self.set(INFILE_LENGTH, (self.infile.as_bytes().len() + 1) as f64);
        self.set(OUTNAME_LENGTH, TEXT_LENGTH as f64);
        self.set(MESSAGE_LENGTH, TEXT_LENGTH as f64);
        let mut fail: c_int = 0;
        self.message.iter_mut().for_each(|b| *b = 0);
        let _one_at_a_time = CALLS.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: `func` comes from `self._lib`, still loaded (it lives as long as `self`).
        // `swap` has SWAP_LENGTH f32 entries, more than the controller reads (ROSCO: ~1020);
        // `infile` is a CString (NUL-terminated, its length with the NUL in entry 50);
        // `outname` and `message` are TEXT_LENGTH bytes, the lengths in entries 51 and 49,
        // `outname` NUL-terminated (shorter than TEXT_LENGTH, checked in `load`); `fail` is a
        // live c_int; CALLS is held, so no other call runs in the shared runtime.
        unsafe {
            (self.func)(
                self.swap.as_mut_ptr(),
                &mut fail,
                self.infile.as_ptr(),
                self.outname.as_mut_ptr() as *mut c_char,
                self.message.as_mut_ptr() as *mut c_char,
            )
        };
        self.calls += 1;
        if fail < 0 {
            let end = self
                .message
                .iter()
                .position(|&b| b == 0)
                .unwrap_or(self.message.len());
            let msg = String::from_utf8_lossy(&self.message[..end])
                .trim()
                .to_string();
            return Err(format!(
                "{}: the controller failed (aviFAIL = {fail}) at t = {} s \
                 with input {}: {msg}",
                self.library.display(),
                m.time,
                self.infile.to_string_lossy()
            ));
        }
        let d = Demands {
            pitch: self.get(PITCH_DEMAND),
            generator_torque: self.get(TORQUE_DEMAND),
        };
        if !(d.pitch.is_finite() && d.generator_torque.is_finite()) {
            return Err(format!(
                "{}: the controller returned a pitch of {} rad and a torque of {} N·m at t = {} s",
                self.library.display(),
                d.pitch,
                d.generator_torque,
                m.time
            ));
        }
        Ok(d)
    }

    /// The demands for the measurements of this step (the first call initializes the
    /// controller).
    pub fn step(&mut self, m: &Measurements) -> Result<Demands, String> {
        let status = if self.calls == 0 { 0.0 } else { 1.0 };
        self.call(status, m)
    }

    /// The last call (status −1: the controller closes its files).
    pub fn finish(&mut self, m: &Measurements) -> Result<(), String> {
        if self.finished || self.calls == 0 {
            return Ok(());
        }
        self.finished = true;
        self.call(-1.0, m).map(|_| ())
    }
}

/// Loads the original `canonical` (of `library`, as the case names it) once for the process,
/// which puts its dependencies in place for the copies (module docs).
fn load_original(library: &Path, canonical: &Path) -> Result<(), String> {
    let mut originals = ORIGINALS
        .lock()
        .map_err(|_| "the controller registry is poisoned".to_string())?;
    if !originals.iter().any(|(p, _)| p == canonical) {
        // SAFETY: loading runs the library's initializers; a controller library is
        // trusted code the case names, as an FMU is. The handle is kept in ORIGINALS for
        // the rest of the process, so the original is never unloaded under a copy.
        let lib = unsafe { libloading::Library::new(canonical) }.map_err(|e| {
            format!(
                "{}: cannot load the controller library: {e}",
                library.display()
            )
        })?;
        originals.push((canonical.to_path_buf(), lib));
    }
    Ok(())
}

/// Loads a private copy of `canonical` (of `library`, as the case names it): a file in the
/// temporary folder, removed once loaded (module docs).
fn load_copy(library: &Path, canonical: &Path) -> Result<libloading::Library, String> {
    let n = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = canonical
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "discon.so".into());
    let copy = std::env::temp_dir().join(format!("hydrofmu-{}-{n}-{name}", std::process::id()));
    std::fs::copy(canonical, &copy).map_err(|e| {
        format!(
            "{}: cannot copy the controller library to {}: {e}",
            library.display(),
            copy.display()
        )
    })?;
    // SAFETY: as in `load_original`, for the private copy; `Discon::load` moves its handle
    // into the returned `Discon` (`_lib`), which keeps it loaded as long as `func` can be
    // called. Removing the file once loaded leaves the mapping in place.
    let lib = unsafe { libloading::Library::new(&copy) };
    let _ = std::fs::remove_file(&copy);
    lib.map_err(|e| {
        format!(
            "{}: cannot load the controller library (copy {}): {e}",
            library.display(),
            copy.display()
        )
    })
}
