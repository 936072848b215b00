//! A wind-turbine controller in a shared library with the Bladed-style interface that wind
//! turbine codes call once per time step (ROSCO's `libdiscon.so`, DTU's, …):
//!
//! ```c
//! void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE, char *avcOUTNAME, char *avcMSG);
//! ```
//!
//! `avrSWAP` is a 1-based array of f32 exchanged both ways (the entries used here, from the
//! Bladed manual and ROSCO's `ReadAvrSWAP`): in — 1 status (0 first call, 1 running, −1 last), 2
//! time (s), 3 step (s), 4/33/34 blade pitch (rad), 14 shaft power, 15 electrical power (W), 20
//! generator speed, 21 rotor speed (rad/s), 23 measured generator torque (N·m), 27 hub-height
//! wind speed (m/s), 49 the message buffer's length, 50 the input file name's (with its NUL),
//! 51 the output name buffer's (Bladed's records; ROSCO reads the name with 50), 61 number of
//! blades, 53/54 tower-top fore-aft and side-side acceleration (m/s²), 83 nacelle angular
//! (pitch) acceleration (rad/s²), 1001… the extended interface's platform motions (zero here:
//! the IEA 15 MW `DISCON.IN`s do not read them, Ext_Interface off); out — 45 collective pitch demand (rad), 47 generator torque demand
//! (N·m). 10 (pitch as angles) and 28 (no individual pitch) are 0. `aviFAIL` < 0 is an error
//! with its message in `avcMSG`.
//!
//! A library keeps one controller state per loaded file, so each [`Discon`] loads its own copy
//! (a file in the temporary folder, removed once loaded); the original is loaded once for the
//! process, which puts its dependencies (ROSCO's bundled Fortran runtime, found by its RPATH)
//! in place for the copies. Calls are made one at a time in the process (the copies share the
//! runtime's file units).

use std::ffi::{c_char, c_float, c_int, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

type DisconFn =
    unsafe extern "C" fn(*mut c_float, *mut c_int, *const c_char, *mut c_char, *mut c_char);

/// Entries of the swap array (1-based; [`Discon`] stores them 0-based).
pub mod swap {
    pub const STATUS: usize = 1;
    pub const TIME: usize = 2;
    pub const DT: usize = 3;
    pub const PITCH_1: usize = 4;
    pub const SHAFT_POWER: usize = 14;
    pub const ELECTRICAL_POWER: usize = 15;
    pub const GENERATOR_SPEED: usize = 20;
    pub const ROTOR_SPEED: usize = 21;
    pub const GENERATOR_TORQUE: usize = 23;
    pub const WIND_SPEED: usize = 27;
    pub const PITCH_2: usize = 33;
    pub const PITCH_3: usize = 34;
    pub const PITCH_DEMAND: usize = 45;
    pub const TORQUE_DEMAND: usize = 47;
    pub const MESSAGE_LENGTH: usize = 49;
    pub const INFILE_LENGTH: usize = 50;
    pub const OUTNAME_LENGTH: usize = 51;
    pub const TOWER_TOP_FA_ACCELERATION: usize = 53;
    pub const TOWER_TOP_SS_ACCELERATION: usize = 54;
    pub const BLADES: usize = 61;
    pub const NACELLE_ANGULAR_ACCELERATION: usize = 83;
}

/// Length of the swap array (ROSCO reads up to the extended interface's ~1020 entries).
pub const SWAP_LENGTH: usize = 3000;
/// Length of the message and output-name buffers (with the NUL).
pub const TEXT_LENGTH: usize = 1024;

/// What the controller reads each step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurements {
    pub time: f64,
    pub dt: f64,
    /// Blade pitch (rad), per blade.
    pub pitch: [f64; 3],
    pub blades: usize,
    pub rotor_speed: f64,
    pub generator_speed: f64,
    pub generator_torque: f64,
    pub shaft_power: f64,
    pub electrical_power: f64,
    pub wind_speed: f64,
    /// The nacelle's angular acceleration about its lateral (y) axis, nose down positive
    /// (rad/s², ROSCO's NacIMU_FA_RAcc: Fl_Mode = 2).
    pub nacelle_angular_acceleration: f64,
    /// The tower top's fore-aft (x, downwind) and side-side (y) accelerations in the nacelle's
    /// axes (m/s², ROSCO's FA_Acc_TT and SS_Acc_TT: Fl_Mode = 1, tower dampers).
    pub tower_top_acceleration: [f64; 2],
}

/// What it commands.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demands {
    /// Collective pitch (rad).
    pub pitch: f64,
    /// Generator torque (N·m).
    pub generator_torque: f64,
}

/// A loaded controller (module docs).
pub struct Discon {
    func: DisconFn,
    _lib: libloading::Library,
    swap: Vec<f32>,
    infile: CString,
    outname: Vec<u8>,
    message: Vec<u8>,
    library: PathBuf,
    calls: usize,
    finished: bool,
}

/// The originals loaded for the process (their dependencies stay in place for the copies), and
/// a counter naming the copies.
static ORIGINALS: Mutex<Vec<(PathBuf, libloading::Library)>> = Mutex::new(Vec::new());
/// One call at a time in the process: the copies share their language runtime (ROSCO's Fortran
/// I/O units), which is not safe for concurrent use.
static CALLS: Mutex<()> = Mutex::new(());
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
        {
            let mut originals = ORIGINALS
                .lock()
                .map_err(|_| "the controller registry is poisoned".to_string())?;
            if !originals.iter().any(|(p, _)| p == &canonical) {
                // SAFETY: loading runs the library's initializers; a controller library is
                // trusted code the case names, as an FMU is.
                let lib = unsafe { libloading::Library::new(&canonical) }.map_err(|e| {
                    format!(
                        "{}: cannot load the controller library: {e}",
                        library.display()
                    )
                })?;
                originals.push((canonical.clone(), lib));
            }
        }
        let n = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let name = canonical
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "discon.so".into());
        let copy = std::env::temp_dir().join(format!("hydrofmu-{}-{n}-{name}", std::process::id()));
        std::fs::copy(&canonical, &copy).map_err(|e| {
            format!(
                "{}: cannot copy the controller library to {}: {e}",
                library.display(),
                copy.display()
            )
        })?;
        // SAFETY: as above, for the private copy.
        let lib = unsafe { libloading::Library::new(&copy) };
        let _ = std::fs::remove_file(&copy);
        let lib = lib.map_err(|e| {
            format!(
                "{}: cannot load the controller library (copy {}): {e}",
                library.display(),
                copy.display()
            )
        })?;
        // SAFETY: `DISCON` has the Bladed signature (module docs); a library without it is refused.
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

    fn set(&mut self, i: usize, v: f64) {
        self.swap[i - 1] = v as f32;
    }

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
        self.set(10, 0.0);
        self.set(28, 0.0);
        self.set(INFILE_LENGTH, (self.infile.as_bytes().len() + 1) as f64);
        self.set(OUTNAME_LENGTH, TEXT_LENGTH as f64);
        self.set(MESSAGE_LENGTH, TEXT_LENGTH as f64);
        let mut fail: c_int = 0;
        self.message.iter_mut().for_each(|b| *b = 0);
        let _one_at_a_time = CALLS.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: the buffers have the lengths announced in entries 49–51 and SWAP_LENGTH entries.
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
                "{}: the controller failed (aviFAIL = {fail}) at t = {} s with input {}: {msg}",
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
