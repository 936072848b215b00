//! Benchmark (not a test): the cost of one co-simulation round of a one-body FMU — fmi2SetReal of
//! the 12 position/velocity inputs, fmi2GetReal of the 24 force outputs, fmi2DoStep — and of the
//! 9-body FMU of the 3 × 3 sphere array (108 inputs, 216 outputs), calling the
//! exported `fmi2*` functions in-process through the Rust ABI (no dlopen, no Python).
//!
//! Run: `cargo bench -p hydrofmu --bench fmu_round` (release profile). Data: the reference sphere
//! `$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5` (radiation IRF 1001 samples), else the
//! project's `resources/bem/sphere.h5`. Prints µs per round for still water, a regular wave and
//! an irregular sea of 1000 components, each with `radiation.method` = 0 (convolution) and 1
//! (state space), and for comparison the physics alone
//! (`HydroModel::evaluate` + `commit`, no ABI). `FMU_ROUND_ONLY=<text>` runs only the rounds whose
//! label (body count and case, e.g. `9 bodies still water, convolution`) contains the text, for a
//! profiler.

use hydrofmu::fmi2::exports::*;
use hydrofmu::fmi2::types::*;
use hydrofmu::BemData;
use model_description::{
    content_guid, BodyGroup, BodyInfo, ModelInfo, Param, VarId, VariableTable,
};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::time::Instant;

extern "C" fn quiet_logger(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    _: Fmi2Status,
    _: fmi2String,
    msg: fmi2String,
) {
    // SAFETY: the FMU passes a valid NUL-terminated message that lives for the call.
    let m = unsafe { std::ffi::CStr::from_ptr(msg) };
    eprintln!("FMU: {}", m.to_string_lossy());
}

fn bem_file() -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let refdir = std::env::var_os("HYDRO_REFERENCE_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_relative() { root.join(p) } else { p })
        .unwrap_or_else(|| root.join("../shared/reference"));
    [
        refdir.join("bem/bemio/sphere_wamit.h5"),
        root.join("resources/bem/sphere.h5"),
    ]
    .into_iter()
    .find(|p| p.is_file())
}

/// The one-body FMU unpacked in a temp dir (resources/<file>), its GUID and resource URI, the
/// callbacks with the quiet logger, and the value references of the 12 inputs (position,
/// velocity) and the 24 outputs (force, hydrostatic, radiation, excitation).
struct Bench {
    dir: PathBuf,
    data: BemData,
    nb: usize,
    guid: CString,
    uri: CString,
    cb: fmi2CallbackFunctions,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
}

/// The value references of dofs 0..6 of every body in each of `groups`: group-major, then
/// body, then dof (index `(g · nb + b) · 6 + k`).
fn body_refs(nb: usize, groups: &[BodyGroup]) -> Vec<u32> {
    let vr = |id: VarId| id.value_reference(nb);
    groups
        .iter()
        .flat_map(|&g| {
            (0..nb).flat_map(move |b| {
                (0..6).map(move |k| VarId::Body {
                    body: b,
                    group: g,
                    dof: k,
                })
            })
        })
        .map(vr)
        .collect()
}

impl Bench {
    fn new(bem: &Path) -> Self {
        let dir = std::env::temp_dir().join(format!("hydrofmu_bench_{}", std::process::id()));
        let res = dir.join("resources");
        std::fs::create_dir_all(&res).unwrap();
        let name = bem.file_name().unwrap().to_str().unwrap().to_string();
        std::fs::copy(bem, res.join(&name)).unwrap();
        let data = BemData::read(bem).unwrap();
        let info = ModelInfo {
            bem_file: name.clone(),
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
        let uri = CString::new(format!("file://{}", res.display())).unwrap();
        // SAFETY: (bench only) a non-variadic logger called through the variadic pointer type;
        // on x86-64 System V that call is ABI-compatible for these pointer/int arguments.
        let logger: fmi2CallbackLogger = Some(unsafe {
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
            >(quiet_logger)
        });
        let cb = fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let nb = table.n_bodies;
        let inputs = body_refs(nb, &[BodyGroup::Position, BodyGroup::Velocity]);
        let outputs = body_refs(
            nb,
            &[
                BodyGroup::Force,
                BodyGroup::ForceHydrostatic,
                BodyGroup::ForceRadiation,
                BodyGroup::ForceExcitation,
            ],
        );
        Bench {
            dir,
            data,
            nb,
            guid,
            uri,
            cb,
            inputs,
            outputs,
        }
    }

    /// Times 20 000 rounds of step `dt` (s) after 2 000 warm-up rounds, with `wave.type` =
    /// `wave_type` and `radiation.method` = `method`, and prints µs per round: the median of
    /// 10 batches of 2 000 rounds, and the fastest batch.
    fn time_rounds(&self, label: &str, wave_type: i32, method: i32, dt: f64) {
        let full = format!(
            "{} bod{} {label}",
            self.nb,
            if self.nb == 1 { "y" } else { "ies" }
        );
        if std::env::var("FMU_ROUND_ONLY").is_ok_and(|o| !full.contains(&o)) {
            return;
        }
        let vr = |id: VarId| id.value_reference(self.nb);
        let (inputs, outputs) = (&self.inputs, &self.outputs);
        // SAFETY: `c` is checked non-null and used only until fmi2FreeInstance; every array
        // pointer passed with a count points to at least that many elements, and the GUID, URI
        // and callbacks outlive the instance.
        unsafe {
            let c = fmi2Instantiate(
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                self.uri.as_ptr(),
                &self.cb,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::OK);
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::OK);
            let wt = [vr(VarId::Param(Param::WaveType))];
            assert_eq!(
                fmi2SetInteger(c, wt.as_ptr(), 1, [wave_type].as_ptr()),
                Fmi2Status::OK
            );
            let rm = [vr(VarId::Param(Param::RadiationMethod))];
            assert_eq!(
                fmi2SetInteger(c, rm.as_ptr(), 1, [method].as_ptr()),
                Fmi2Status::OK
            );
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::OK);
            let nb = self.nb;
            // every body heaves ±0.5 m about its reference point (positions, then velocities)
            let mut x = vec![0.0f64; 12 * nb];
            for (b, body) in self.data.bodies.iter().enumerate() {
                x[6 * b..6 * b + 3].copy_from_slice(&body.cg);
            }
            let mut y = vec![0.0f64; 24 * nb];
            let rounds = 20_000;
            let mut t = 0.0;
            let mut sink = 0.0;
            let mut run = |n: usize, t: &mut f64| {
                for k in 0..n {
                    let s = (k as f64 * dt).sin();
                    for b in 0..nb {
                        x[6 * b + 2] = self.data.bodies[b].cg[2] + 0.5 * s;
                        x[6 * (nb + b) + 2] = 0.5 * (k as f64 * dt).cos();
                    }
                    assert_eq!(
                        fmi2SetReal(c, inputs.as_ptr(), x.len(), x.as_ptr()),
                        Fmi2Status::OK
                    );
                    assert_eq!(
                        fmi2GetReal(c, outputs.as_ptr(), y.len(), y.as_mut_ptr()),
                        Fmi2Status::OK
                    );
                    sink += y[2];
                    assert_eq!(fmi2DoStep(c, *t, dt, 1), Fmi2Status::OK);
                    *t += dt;
                }
            };
            run(2_000, &mut t); // warm-up, fills the IRF window
                                // 10 batches of 2000 rounds: the median batch, and the fastest (this VM's neighbours
                                // slow single batches by up to 1.5x)
            let mut batch: Vec<f64> = (0..10)
                .map(|_| {
                    let t0 = Instant::now();
                    run(rounds / 10, &mut t);
                    t0.elapsed().as_secs_f64() * 1e6 / (rounds / 10) as f64
                })
                .collect();
            batch.sort_by(f64::total_cmp);
            let (med, min) = (0.5 * (batch[4] + batch[5]), batch[0]);
            println!(
                "  {label:<28} {med:8.2} µs/round (min {min:.2})   (dt {dt} s; checksum {sink:.3e})"
            );
            fmi2FreeInstance(c);
        }
    }
}

/// The same physics without the ABI: HydroModel::evaluate + commit (still water), µs per round.
fn time_model(data: BemData) {
    let waves = hydrofmu::waves::WaveField::new(
        hydrofmu::waves::WaveSpec::Still,
        hydrofmu::waves::Ramp::none(),
        data.water_depth,
        data.g,
    )
    .unwrap();
    let mut m = hydrofmu::HydroModel::new(data, waves, Default::default()).unwrap();
    let (pairs, len) = (m.radiation().active_pairs(), m.radiation().len());
    let n = m.n_dof();
    let mut q = m.equilibrium_positions();
    let mut v = vec![0.0; n];
    let mut f = hydrofmu::model::HydroForces::zeros(n);
    let dt = 0.015;
    let rounds = 20_000;
    let t0 = Instant::now();
    for k in 0..rounds + 2000 {
        let t = k as f64 * dt;
        q[2] = -2.0 + 0.5 * t.sin();
        v[2] = 0.5 * t.cos();
        m.evaluate(t, &q, &v, None, &mut f).unwrap();
        m.commit(t, &v).unwrap();
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / (rounds + 2000) as f64;
    println!(
        "  HydroModel evaluate+commit   {us:8.2} µs/round   (radiation: {pairs} active dof pairs × \
         {len} IRF samples)"
    );
}

fn main() {
    let Some(bem) = bem_file() else {
        eprintln!(
            "fmu_round: no coefficient file (reference folder or resources/bem/sphere.h5); nothing \
             to measure"
        );
        return;
    };
    let b = Bench::new(&bem);
    println!(
        "fmu_round: {} ({} body), Set 12 + Get 24 + DoStep per round",
        bem.display(),
        b.nb
    );
    // then the convolution on other communication steps than the file's K(t) grid (0.015 s for
    // the reference sphere): the FMU resamples K onto its first step, so each costs the samples
    // of its own grid (T/h), without the interpolating path's 20x (issue 16)
    for (label, wave_type, method, dt) in [
        ("still water, convolution", 0, 0, 0.015),
        ("still water, state space", 0, 1, 0.015),
        ("regular wave, convolution", 1, 0, 0.015),
        ("regular wave, state space", 1, 1, 0.015),
        ("irregular 1000, convolution", 2, 0, 0.015),
        ("irregular 1000, state space", 2, 1, 0.015),
        ("still, convolution, h 0.01", 0, 0, 0.01),
        ("still, convolution, h 0.025", 0, 0, 0.025),
        ("still, convolution, h 0.1", 0, 0, 0.1),
    ] {
        b.time_rounds(label, wave_type, method, dt);
    }
    let Bench { dir, data, .. } = b;
    if std::env::var_os("FMU_ROUND_ONLY").is_none() {
        time_model(data);
    }
    let _ = std::fs::remove_dir_all(&dir);
    // issue 16: a 9-body FMU (the 3 × 3 sphere array, 54 × 54 radiation blocks; its file has no
    // K(t): the FMU computes it from B(ω) on the first step), every body heaving; target ≤ 50 µs
    let farm =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere_array_3x3.h5");
    let b = Bench::new(&farm);
    println!(
        "fmu_round: {} ({} bodies), Set {} + Get {} + DoStep per round",
        farm.display(),
        b.nb,
        12 * b.nb,
        24 * b.nb
    );
    for (label, wave_type, method, dt) in [
        ("still water, convolution", 0, 0, 0.05),
        ("irregular 1000, convolution", 2, 0, 0.05),
        ("still water, state space", 0, 1, 0.05),
        ("irregular 1000, state space", 2, 1, 0.05),
    ] {
        b.time_rounds(label, wave_type, method, dt);
    }
    let _ = std::fs::remove_dir_all(&b.dir);
}
