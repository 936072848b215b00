//! The hydrodynamics of a case: the BEM coefficients adapted to the case (density, displaced
//! volumes, reference points, the radiation kernel's step) and the coupling that computes the
//! hydrodynamic loads, in-process ([`DirectHydro`]) or through an imported FMU.

use super::{err, wave_spec};
use crate::case::{Coupling, Hydro, LoadedCase, WaveKind};
use crate::coupling::direct::DirectHydro;
use crate::coupling::HydroCoupling;
use hydrofmu::bem::irf::{IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use hydrofmu::model::{HydroModel, HydroModelOptions};
use hydrofmu::waves::{Ramp, WaveField, WaveSpec};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// The warning for diagonal kernels `bad` (dof, fraction of the peak left over the last 10 %) of
/// a K(t) cut at `t_end` before it has decayed ([`hydrofmu::bem::irf::RadiationIrf::undecayed`]).
fn undecayed_warning(path: &Path, bad: &[(usize, f64)], t_end: f64) -> Option<String> {
    const DOF: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let &(i, r) = bad.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    Some(format!(
        "{}: the radiation kernel K(t) has not decayed by t = {} s on {} diagonal dof(s) (worst: \
         body {} {}, \
         still {:.0} % of its peak over the last 10 %): the cut kernel can add energy and a free \
          decay may grow; \
         set [hydro] irf_duration longer",
        path.display(),
        t_end,
        bad.len(),
        i / 6 + 1,
        DOF[i % 6],
        100.0 * r
    ))
}

/// A copy of `d` without its coefficient arrays (A(ω), B(ω), X(ω), the IRFs; A∞ is kept).
fn without_coefficients(d: &BemData) -> BemData {
    BemData {
        source: d.source.clone(),
        code: d.code.clone(),
        rho: d.rho,
        g: d.g,
        water_depth: d.water_depth,
        omega: Vec::new(),
        headings: d.headings.clone(),
        bodies: d.bodies.clone(),
        added_mass: ndarray::Array3::zeros((0, 0, 0)),
        added_mass_inf: d.added_mass_inf.clone(),
        radiation_damping: ndarray::Array3::zeros((0, 0, 0)),
        excitation: ndarray::Array3::zeros((0, 0, 0)),
        radiation_irf: None,
        excitation_irf: None,
        warnings: Vec::new(),
    }
}

/// The coefficients for the case's water density (`[environment] rho`), bodies' displaced
/// volumes (`displaced_volume`) and centres of gravity (a hydro body's `cg` below or above the
/// file's reference point moves the coefficients there, [`BemData::move_reference_point`]), and
/// without the bodies' radiation interaction when `[hydro] body_to_body = false`
/// ([`BemData::without_body_interaction`]). True when anything changed.
fn adapt_coefficients(case: &LoadedCase, data: &mut BemData) -> Result<bool, String> {
    let c = &case.case;
    let mut changed = false;
    if c.hydro.as_ref().is_some_and(|h| !h.body_to_body) {
        changed |= data.without_body_interaction();
    }
    if let Some(rho) = c.environment.as_ref().and_then(|e| e.rho) {
        if rho != data.rho {
            let d = std::mem::replace(data, without_coefficients(data));
            *data = d
                .with_density(rho)
                .map_err(|e| err(case, format!("[environment] rho: {e}")))?;
            changed = true;
        }
    }
    for b in &c.bodies {
        if let (Some(i), Some(v)) = (b.bem_body, b.displaced_volume) {
            if i >= 1 && i <= data.n_bodies() && data.bodies[i - 1].disp_vol != v {
                data.bodies[i - 1].disp_vol = v;
                changed = true;
            }
        }
    }
    for (k, b) in c.bodies.iter().enumerate() {
        let (Some(i), Some(cg)) = (b.bem_body, b.cg) else {
            continue;
        };
        if i == 0 || i > data.n_bodies() {
            continue; // reported with the body
        }
        if data.bodies[i - 1].cg != cg {
            data.move_reference_point(i - 1, cg).map_err(|e| {
                err(
                    case,
                    format!("[[bodies]] #{} ({}) `cg` = {cg:?}: {e}", k + 1, b.name),
                )
            })?;
            changed = true;
        }
    }
    Ok(changed)
}

/// The coefficients of the case's `[hydro] bem` as its runs use them ([`adapt_coefficients`]),
/// with their arrays: for frequency-domain solutions of the same model.
pub(crate) fn adapted_coefficients(case: &LoadedCase) -> Result<BemData, String> {
    let h = case.case.hydro.as_ref().ok_or_else(|| {
        err(
            case,
            "the frequency-domain response needs a [hydro] section",
        )
    })?;
    let path = case
        .resolve_file(&h.bem)
        .map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
    let mut data = BemData::read(&path).map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
    adapt_coefficients(case, &mut data)?;
    Ok(data)
}

/// The viscous loads of the case for the hydro model: per BEM body its `quadratic_drag` about
/// the coefficient file's own reference point `file_refs` (HydroDyn's `AddBQuad` is about the
/// WAMIT reference point; it stays there when the coefficients move to the body's `cg`), and
/// the `[[members]]` (on BEM body indices).
fn viscous_options(
    case: &LoadedCase,
    data: &BemData,
    file_refs: &[[f64; 3]],
) -> (
    Vec<Option<hydrofmu::forces::viscous::QuadraticDrag>>,
    Vec<hydrofmu::forces::viscous::Member>,
) {
    let c = &case.case;
    let mut quadratic = vec![None; data.n_bodies()];
    for b in &c.bodies {
        if let (Some(i), Some(q)) = (b.bem_body, &b.quadratic_drag) {
            if i >= 1 && i <= data.n_bodies() {
                let relative = b.quadratic_drag_relative.unwrap_or(true);
                quadratic[i - 1] = Some(hydrofmu::forces::viscous::QuadraticDrag {
                    matrix: q.matrix(),
                    point: Some(file_refs[i - 1]),
                    relative,
                });
            }
        }
    }
    let members = c
        .members
        .iter()
        .filter_map(|m| {
            let bem = c.bodies.iter().find(|b| b.name == m.body)?.bem_body?;
            Some(hydrofmu::forces::viscous::Member {
                body: bem - 1,
                ends: [m.end1, m.end2],
                diameter: m.diameter,
                cd: m.cd,
                axial_cd: m.axial_cd,
                strip_length: m.strip_length,
            })
        })
        .collect();
    (quadratic, members)
}

/// The coefficients of `[hydro] bem` and the hydrodynamic coupling ([`build_hydro`]).
type HydroParts = (Option<BemData>, Option<Box<dyn HydroCoupling>>);

/// The coefficients of `[hydro] bem` (adapted, [`adapt_coefficients`]; without the arrays when
/// the direct coupling holds them) and the hydrodynamic coupling; both `None` without
/// `[hydro]`. `out_dir` receives a packaged FMU for `coupling = "fmu"` when the case names none.
pub(super) fn build_hydro(
    case: &LoadedCase,
    out_dir: &Path,
    warnings: &mut Vec<String>,
) -> Result<HydroParts, String> {
    let c = &case.case;
    let Some(h) = &c.hydro else {
        return Ok((None, None));
    };
    let path = case
        .resolve_file(&h.bem)
        .map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
    let mut data = BemData::read(&path).map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
    let file_refs: Vec<[f64; 3]> = data.bodies.iter().map(|b| b.cg).collect();
    let moved = adapt_coefficients(case, &mut data)?;
    if moved && h.coupling == Coupling::Fmu && h.fmu.is_some() {
        return Err(err(
            case,
            "[hydro] fmu: a named FMU uses its file's coefficients as they are, \
         but [environment] rho, a body `cg` other than the file's reference point or \
         body_to_body = false changes them: \
          leave out `fmu` (the host then packages one from the adapted coefficients) or use \
           coupling = \"direct\"",
        ));
    }
    warnings.extend(data.warnings.iter().cloned());
    // the file's K(t) on another step than the run's: resampled once onto the run's step, so
    // the convolution runs on its own grid (the fast path) instead of interpolating the
    // history at every evaluation (20× slower; [`RadiationIrf::resampled`] for the accuracy)
    check_kernel_sizes(case, h, &data)?;
    let resampled = resample_irf(h, c.simulation.dt, &mut data);
    let w = &c.waves;
    let spec = wave_spec(case)?;
    let field = WaveField::new(
        spec,
        Ramp::new(w.ramp.unwrap_or(0.0)),
        data.water_depth,
        data.g,
    )
    .map_err(|e| err(case, format!("[waves]: {e}")))?;
    check_captured_variance(case, &field)?;
    check_wave_range(case, &field, &data)?;
    let opts = model_options(case, h, &data, &file_refs);
    // the direct coupling's model takes the coefficient arrays; the rest of the set-up reads
    // only the file's description (bodies, ρ, g, name) from this copy without them
    let header = without_coefficients(&data);
    let mut data = Some(data);
    let hydro: Box<dyn HydroCoupling> = match h.coupling {
        Coupling::Direct => {
            let model = data.take().expect("coefficients");
            direct_coupling(case, &path, model, field, opts, warnings)?
        }
        Coupling::Fmu => {
            let d = data.as_ref().expect("coefficients");
            fmu_coupling(case, out_dir, &path, d, &opts, moved || resampled, warnings)?
        }
    };
    Ok((Some(data.unwrap_or(header)), Some(hydro)))
}

/// Checks the radiation kernel the run will tabulate against the case's size limits
/// ([`crate::case::limits`]) before it is allocated: the file's K(t) resampled onto the run's
/// step, or K(t) recomputed from B(ω) over `irf_duration` (else the file's IRF length, else
/// 20 s) on `irf_dt` (else the run's step when the file holds no IRF).
fn check_kernel_sizes(case: &LoadedCase, h: &Hydro, data: &BemData) -> Result<(), String> {
    let dt = case.case.simulation.dt;
    let file_len = data
        .radiation_irf
        .as_ref()
        .and_then(|k| k.t.last().copied());
    let (samples, what) = match (h.irf_duration, h.irf_dt, file_len) {
        (None, None, Some(len)) => (len / dt, "the BEM file's K(t) on [simulation] dt"),
        (d, s, _) => (
            d.or(file_len)
                .unwrap_or(IrfOptions::default().radiation_duration)
                / s.unwrap_or(if file_len.is_none() {
                    dt
                } else {
                    IrfOptions::default().radiation_dt
                }),
            "K(t) recomputed from B(ω) ([hydro] irf_duration / irf_dt, else [simulation] dt)",
        ),
    };
    let sizes = crate::case::limits::Sizes {
        kernel_samples: samples,
        hydro_bodies: data.bodies.len() as f64,
        ..Default::default()
    };
    case.limits
        .check_memory(what, &sizes)
        .map_err(|e| err(case, e))
}

/// Refuses waves outside the BEM file's frequency range: a regular wave's ω = 2π/T, or more than
/// 1 % of an irregular sea's variance in components outside it (the coefficients there would be
/// extrapolated). Still water and imported records pass.
fn check_wave_range(case: &LoadedCase, field: &WaveField, data: &BemData) -> Result<(), String> {
    let (Some(&lo), Some(&hi)) = (data.omega.first(), data.omega.last()) else {
        return Ok(());
    };
    let slack = 1e-9 * hi;
    let inside = |w: f64| w >= lo - slack && w <= hi + slack;
    let range = format!(
        "the BEM file's frequency range [{lo}, {hi}] rad/s (periods {:.4} to {:.4} s)",
        2.0 * std::f64::consts::PI / hi,
        2.0 * std::f64::consts::PI / lo
    );
    match field.spec() {
        WaveSpec::Regular { period, .. } => {
            let w = 2.0 * std::f64::consts::PI / period;
            if !inside(w) {
                let p = if (1e-4..1e15).contains(&period.abs()) {
                    format!("{period}")
                } else {
                    format!("{period:e}")
                };
                let m = format!("[waves] period = {p} s is ω = {w:.6e} rad/s, outside {range}");
                return Err(err(case, m));
            }
        }
        WaveSpec::Irregular { hs, .. } => {
            let m0 = hs * hs / 16.0;
            let outside: f64 = field
                .components()
                .iter()
                .filter(|c| !inside(c.omega))
                .map(|c| 0.5 * c.amplitude * c.amplitude)
                .sum();
            if outside > MAX_VARIANCE_MISSED * m0 {
                let m = format!(
                    "[waves]: {:.3} % of the sea's variance Hs²/16 lies in components outside \
                     {range} (at most {} % may): narrow omega_min and omega_max to the file's \
                     range or use a file that covers the sea",
                    100.0 * outside / m0,
                    100.0 * MAX_VARIANCE_MISSED
                );
                return Err(err(case, m));
            }
        }
        _ => {}
    }
    Ok(())
}

/// The largest share of an irregular sea's variance m₀ = Hs²/16 that its components may miss,
/// or hold outside the BEM file's frequency range: 1 %.
pub const MAX_VARIANCE_MISSED: f64 = 0.01;

/// Refuses an irregular sea whose components Σ aᵢ²/2 miss more than [`MAX_VARIANCE_MISSED`] of
/// m₀ = Hs²/16 (e.g. `omega_max = 1e6` with 1000 components: every component lies far above the
/// peak and the elevation is zero), naming the keys that set the discretization.
fn check_captured_variance(case: &LoadedCase, field: &WaveField) -> Result<(), String> {
    let WaveSpec::Irregular { hs, .. } = field.spec() else {
        return Ok(());
    };
    let m0 = hs * hs / 16.0;
    let held: f64 = field
        .components()
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude)
        .sum();
    let share = held / m0;
    if (1.0 - share).abs() <= MAX_VARIANCE_MISSED {
        return Ok(());
    }
    let w = &case.case.waves;
    Err(err(
        case,
        format!(
            "[waves]: the {} components between omega_min = {} and omega_max = {} rad/s hold \
             {:.3} % of the spectrum's variance Hs²/16 = {m0:.4e} m² (at most {} % may be \
             missed): set n_frequencies, omega_min and omega_max so that they resolve the \
             spectrum around its peak ω_p = {:.4} rad/s",
            field.components().len(),
            w.omega_min.unwrap_or(hydrofmu::waves::DEFAULT_OMEGA_MIN),
            w.omega_max.unwrap_or(hydrofmu::waves::DEFAULT_OMEGA_MAX),
            100.0 * share,
            100.0 * MAX_VARIANCE_MISSED,
            2.0 * std::f64::consts::PI / w.tp.unwrap_or(f64::NAN)
        ),
    ))
}

/// Resamples the file's K(t) onto the run's step `dt` when the case sets no IRF of its own and
/// the file's is on another step; true when it did.
fn resample_irf(h: &Hydro, dt: f64, data: &mut BemData) -> bool {
    let resampled = h.irf_dt.is_none()
        && h.irf_duration.is_none()
        && data.radiation_irf.as_ref().is_some_and(|k| !k.on_step(dt));
    if resampled {
        let k = data.radiation_irf.as_ref().expect("checked").resampled(dt);
        data.radiation_irf = Some(k);
    }
    resampled
}

/// The hydro model's options of the case: the radiation kernel to recompute (if any), the
/// radiation method, the viscous loads and the wave stretching.
fn model_options(
    case: &LoadedCase,
    h: &Hydro,
    data: &BemData,
    file_refs: &[[f64; 3]],
) -> HydroModelOptions {
    let c = &case.case;
    // K(t) on the run's own step when it has to be computed anyway (the file holds no IRF): the
    // convolution then runs on the kernel grid, without interpolating the history each step.
    let irf_dt = h.irf_dt.or(if data.radiation_irf.is_none() {
        Some(c.simulation.dt)
    } else {
        None
    });
    let radiation_irf = match (h.irf_duration, irf_dt) {
        (None, None) => None,
        (d, s) => Some(IrfOptions {
            // recomputed on another step: keep the file's IRF length when it has one
            radiation_duration: d
                .or(data
                    .radiation_irf
                    .as_ref()
                    .and_then(|k| k.t.last().copied()))
                .unwrap_or(IrfOptions::default().radiation_duration),
            radiation_dt: s.unwrap_or(IrfOptions::default().radiation_dt),
            ..IrfOptions::default()
        }),
    };
    let radiation_method = match h.radiation {
        crate::case::RadiationChoice::Convolution => hydrofmu::model::RadiationMethod::Convolution,
        crate::case::RadiationChoice::StateSpace => hydrofmu::model::RadiationMethod::StateSpace,
    };
    let (quadratic_drag, members) = viscous_options(case, data, file_refs);
    let stretching = match c
        .environment
        .as_ref()
        .and_then(|e| e.wave_stretching)
        .unwrap_or_default()
    {
        crate::case::mooring::StretchingName::None => hydrofmu::waves::Stretching::None,
        crate::case::mooring::StretchingName::Vertical => hydrofmu::waves::Stretching::Vertical,
        crate::case::mooring::StretchingName::Wheeler => hydrofmu::waves::Stretching::Wheeler,
    };
    HydroModelOptions {
        radiation_irf,
        radiation_method,
        quadratic_drag,
        members,
        stretching,
        ..HydroModelOptions::default()
    }
}

/// The in-process coupling: the hydro model on the adapted coefficients `data` (from `path`).
fn direct_coupling(
    case: &LoadedCase,
    path: &Path,
    data: BemData,
    field: WaveField,
    opts: HydroModelOptions,
    warnings: &mut Vec<String>,
) -> Result<Box<dyn HydroCoupling>, String> {
    // locked dofs' constraint round-off counts as rest (no state restore here)
    let opts = HydroModelOptions {
        radiation_rest_relative: hydrofmu::forces::radiation::REST_RELATIVE,
        ..opts
    };
    let model =
        HydroModel::new(data, field, opts).map_err(|e| err(case, format!("[hydro]: {e}")))?;
    let (bad, t_end) = model.undecayed_kernels();
    warnings.extend(undecayed_warning(path, bad, t_end));
    if let (Some(ss), n) = (model.state_space(), model.convolved_kernels()) {
        if n > 0 {
            warnings.push(format!(
                "{}: radiation = \"state_space\": {n} kernels cannot be fitted to its criterion \
                 (`hydrofmu bem fit` lists them; body-to-body kernels of an array are delayed, \
                 dispersive wave trains) and are convolved; {} kernels run on {} states",
                path.display(),
                ss.fits().len(),
                ss.states()
            ));
        }
    }
    Ok(Box::new(DirectHydro::new(model)))
}

/// The FMU coupling: the case's FMU, or one packaged into `out_dir` from the coefficients `d`
/// (adapted when `changed`: density, reference points, a resampled K(t)).
fn fmu_coupling(
    case: &LoadedCase,
    out_dir: &Path,
    path: &Path,
    d: &BemData,
    opts: &HydroModelOptions,
    changed: bool,
    warnings: &mut Vec<String>,
) -> Result<Box<dyn HydroCoupling>, String> {
    let c = &case.case;
    let h = c.hydro.as_ref().expect("[hydro]");
    // the kernel the FMU convolves (it computes its own): the same check
    let k = RadiationIrf::resolve(d, opts.radiation_irf.as_ref())
        .map_err(|e| err(case, format!("[hydro]: {e}")))?;
    warnings.extend(undecayed_warning(
        path,
        &k.undecayed(),
        k.t.last().copied().unwrap_or(0.0),
    ));
    let elevation = elevation_record(case)?;
    let adapted = changed || opts.radiation_irf.is_some();
    let fmu = match &h.fmu {
        Some(p) => named_fmu(case, p, elevation.is_some(), opts)?,
        None => packaged_fmu(case, out_dir, path, d, k, adapted, &elevation)?,
    };
    let viscous = crate::coupling::fmu::FmuViscous {
        quadratic_drag: opts.quadratic_drag.clone(),
        members: opts.members.clone(),
        stretching: opts.stretching,
    };
    let resource = elevation.as_ref().map(|(n, _)| n.as_str());
    Ok(Box::new(
        crate::coupling::fmu::FmuHydro::new(
            &fmu,
            &c.waves,
            resource,
            opts.radiation_method == hydrofmu::model::RadiationMethod::StateSpace,
            &viscous,
        )
        .map_err(|e| err(case, format!("[hydro] fmu {}: {e}", fmu.display())))?,
    ))
}

/// An elevation record to pack into the FMU (`[waves] type = "elevation"`): an imported
/// elevation travels inside the FMU (it reads only its resources/).
fn elevation_record(case: &LoadedCase) -> Result<Option<(String, Vec<u8>)>, String> {
    let c = &case.case;
    Ok(match (&c.waves.kind, &c.waves.file) {
        (WaveKind::Elevation, Some(f)) => {
            let p = case
                .resolve_file(f)
                .map_err(|e| err(case, format!("[waves] file: {e}")))?;
            let bytes = std::fs::read(&p)
                .map_err(|e| err(case, format!("[waves] file {}: {e}", p.display())))?;
            Some(("elevation_record.txt".to_string(), bytes))
        }
        _ => None,
    })
}

/// The FMU the case names (`[hydro] fmu`): only for a case whose record and K(t) it holds.
fn named_fmu(
    case: &LoadedCase,
    p: &Path,
    elevation: bool,
    opts: &HydroModelOptions,
) -> Result<PathBuf, String> {
    if elevation {
        return Err(err(
            case,
            "[hydro] fmu: a named FMU reads `wave.elevation_file` from its own \
         resources/, which hold no record of this case: leave out `fmu` (the host then packages \
          the record with the coefficients) or use coupling = \"direct\"",
        ));
    }
    if opts.radiation_irf.is_some() {
        return Err(err(
            case,
            "[hydro] fmu: a named FMU computes its own K(t): `irf_duration` and \
         `irf_dt` need the host to package the FMU (leave out `fmu`) or coupling = \"direct\"",
        ));
    }
    case.resolve_file(p)
        .map_err(|e| err(case, format!("[hydro] fmu: {e}")))
}

/// Packages an FMU into `out_dir` from the coefficients `d` at `path`, or (when `adapted`) from
/// them with the kernel `k`, written as BEMIO next to it; with the elevation record, if any.
fn packaged_fmu(
    case: &LoadedCase,
    out_dir: &Path,
    path: &Path,
    d: &BemData,
    k: Cow<'_, RadiationIrf>,
    adapted: bool,
    elevation: &Option<(String, Vec<u8>)>,
) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let p = out_dir.join(format!("{}.fmu", case.name));
    // coefficients the case changed (ρ, reference point at `cg`) or a K(t) of
    // its own (`irf_duration`, `irf_dt`, or resampled onto the run's step):
    // the FMU gets exactly what the direct
    // coupling would use, written as BEMIO next to it
    let source = if adapted {
        let mut adapted_data = d.clone();
        adapted_data.radiation_irf = Some(k.into_owned());
        let h5 = out_dir.join(format!("{}_coefficients.h5", case.name));
        hydrofmu::bem::bemio_write::write(&adapted_data, &h5).map_err(|e| {
            err(
                case,
                format!("[hydro] writing the adapted coefficients for the FMU: {e}"),
            )
        })?;
        h5
    } else {
        path.to_path_buf()
    };
    crate::package::package_fmu_with(&source, &p, elevation.as_slice())
        .map_err(|e| err(case, format!("[hydro] packaging the FMU: {e}")))?;
    Ok(p)
}
