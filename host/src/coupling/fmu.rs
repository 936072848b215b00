//! `coupling = "fmu"`: a packaged `.fmu` imported with the `fmi` crate and driven per the FMU
//! contract (docs/contracts.md): parameters (`wave.*`) set before initialization; per Newton
//! iteration Set `body[i].position[k]`, `body[i].velocity[k]` and Get the force outputs at the
//! FMU's current time; per step Set the converged inputs and `fmi2DoStep(t, h)`. `added_mass[r,c]`
//! is read once after initialization.
//!
//! Viscous loads ([`FmuViscous`]) are FMU parameters too (`body[i].quadratic_drag[r,c]`,
//! `viscous.members`, `viscous.stretching`); their force is read from `body[i].force_viscous[k]`
//! and their damping R = −∂F/∂V for the iteration matrix from `fmi2GetDirectionalDerivative`
//! (square 6×6 calls per body, one column each).

use super::{HydroCoupling, HydroOut};
use crate::case::{SpectrumName, WaveKind, Waves};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use ndarray::Array2;
use std::ffi::CString;
use std::path::Path;

/// The viscous loads a case gives the FMU (the same as the direct coupling's model options).
#[derive(Clone, Debug, Default)]
pub struct FmuViscous {
    /// Per BEM body, its quadratic drag matrix and point.
    pub quadratic_drag: Vec<Option<hydrofmu::forces::viscous::QuadraticDrag>>,
    /// Morison members (BEM body indices, 0-based).
    pub members: Vec<hydrofmu::forces::viscous::Member>,
    /// Water kinematics above the mean level.
    pub stretching: hydrofmu::waves::Stretching,
}

impl FmuViscous {
    fn is_empty(&self) -> bool {
        self.members.is_empty() && self.quadratic_drag.iter().all(|q| q.is_none())
    }
}

/// The hydrodynamics of a packaged `.fmu` (`coupling = "fmu"`): an FMI 2.0 co-simulation
/// instance with the case's waves and viscous loads as parameters (module docs), the added mass
/// and the hydrostatic stiffness (by unit differences) found once after initialization.
pub struct FmuHydro {
    // `inst` must drop before `_import` (which owns the unpacked folder): field order matters.
    inst: InstanceCS,
    _import: Fmi2Import,
    n: usize,
    added_mass: Array2<f64>,
    equilibrium: Vec<[f64; 6]>,
    stiffness: Vec<[[f64; 6]; 6]>,
    vr_pos: Vec<u32>,
    vr_vel: Vec<u32>,
    vr_total: Vec<u32>,
    vr_hs: Vec<u32>,
    vr_rad: Vec<u32>,
    vr_exc: Vec<u32>,
    /// `body[i].force_viscous[k]` when the case has viscous loads (else empty).
    vr_visc: Vec<u32>,
    vr_eta: u32,
    time: f64,
}

fn vr(import: &Fmi2Import, name: &str) -> Result<u32, String> {
    import
        .model_description()
        .model_variable_by_name(name)
        .map(|v| v.value_reference)
        .map_err(|_| format!("the FMU has no variable `{name}` (is it a HydroFMU .fmu?)"))
}

/// `r` with a failure reported as `what` and the FMU's own log text ([`super::fmu_log`]).
fn st<T>(r: Result<T, fmi::fmi2::Fmi2Error>, what: &str) -> Result<T, String> {
    r.map_err(|e| super::fmu_log::failure(what, e))
}

/// The value references of `body[b].<what>[k]` for b = 1..=n, k = 1..=6 (6n, body by body).
fn body_refs(import: &Fmi2Import, n: usize, what: &str) -> Result<Vec<u32>, String> {
    let mut v = Vec::with_capacity(6 * n);
    for b in 1..=n {
        for k in 1..=6 {
            v.push(vr(import, &format!("body[{b}].{what}[{k}]"))?);
        }
    }
    Ok(v)
}

/// The number of bodies: how many `body[i].position[1]` inputs the FMU has (at least one).
fn count_bodies(import: &Fmi2Import) -> Result<usize, String> {
    let mut n = 0;
    while import
        .model_description()
        .model_variable_by_name(&format!("body[{}].position[1]", n + 1))
        .is_ok()
    {
        n += 1;
    }
    if n == 0 {
        return Err("the FMU has no `body[1].position[1]` input (is it a HydroFMU .fmu?)".into());
    }
    Ok(n)
}

/// The value references of `added_mass[r,c]`, row-major over the 6n × 6n matrix.
fn added_mass_refs(import: &Fmi2Import, n: usize) -> Result<Vec<u32>, String> {
    let mut am_vr = Vec::with_capacity(36 * n * n);
    for r in 1..=6 * n {
        for c in 1..=6 * n {
            am_vr.push(vr(import, &format!("added_mass[{r},{c}]"))?);
        }
    }
    Ok(am_vr)
}

/// fmi2SetReal of the variable `name`.
fn set_r(import: &Fmi2Import, inst: &mut InstanceCS, name: &str, v: f64) -> Result<(), String> {
    st(
        inst.set_real(&[vr(import, name)?], &[v]),
        &format!("fmi2SetReal({name})"),
    )
    .map(|_| ())
}

/// fmi2SetInteger of the variable `name`.
fn set_i(import: &Fmi2Import, inst: &mut InstanceCS, name: &str, v: i32) -> Result<(), String> {
    st(
        inst.set_integer(&[vr(import, name)?], &[v]),
        &format!("fmi2SetInteger({name})"),
    )
    .map(|_| ())
}

/// Sets the wave parameters of the case (`wave.*`, and `radiation.method = 1` when
/// `state_space`) before initialization; an imported elevation is `elevation_resource`.
fn set_waves(
    import: &Fmi2Import,
    inst: &mut InstanceCS,
    waves: &Waves,
    elevation_resource: Option<&str>,
    state_space: bool,
) -> Result<(), String> {
    let set_r = |inst: &mut InstanceCS, name: &str, v: f64| set_r(import, inst, name, v);
    let set_i = |inst: &mut InstanceCS, name: &str, v: i32| set_i(import, inst, name, v);
    let kind = match waves.kind {
        WaveKind::Still => 0,
        WaveKind::Regular => 1,
        WaveKind::Irregular => 2,
        WaveKind::Elevation => 3,
    };
    set_i(inst, "wave.type", kind)?;
    if state_space {
        set_i(inst, "radiation.method", 1)?;
    }
    set_r(inst, "wave.direction", waves.direction.unwrap_or(0.0))?;
    set_r(inst, "wave.ramp", waves.ramp.unwrap_or(0.0))?;
    if let Some(h) = waves.height {
        set_r(inst, "wave.height", h)?;
    }
    if let Some(p) = waves.period {
        set_r(inst, "wave.period", p)?;
    }
    if let Some(h) = waves.hs {
        set_r(inst, "wave.Hs", h)?;
    }
    if let Some(t) = waves.tp {
        set_r(inst, "wave.Tp", t)?;
    }
    if let Some(g) = waves.gamma {
        set_r(inst, "wave.gamma", g)?;
    }
    if let Some(s) = waves.spectrum {
        set_i(
            inst,
            "wave.spectrum",
            if s == SpectrumName::PM { 0 } else { 1 },
        )?;
    }
    if let Some(s) = waves.seed {
        set_i(
            inst,
            "wave.seed",
            i32::try_from(s)
                .map_err(|_| format!("wave.seed = {s} does not fit the FMU's Integer"))?,
        )?;
    }
    if let Some(nf) = waves.n_frequencies {
        set_i(inst, "wave.n_frequencies", nf as i32)?;
    }
    if waves.omega_min.is_some() || waves.omega_max.is_some() {
        return Err(
            "[waves] omega_min/omega_max are not FMU parameters; remove them or use \
             coupling = \"direct\""
                .into(),
        );
    }
    if waves.kind == WaveKind::Elevation {
        let res = elevation_resource.ok_or(
            "[waves] type = \"elevation\": the FMU reads its record from its resources/ folder, \
             and none was packaged with it",
        )?;
        let name = "wave.elevation_file";
        let c = CString::new(res)
            .map_err(|_| format!("elevation resource name {res:?} holds a NUL"))?;
        st(
            inst.set_string(&[vr(import, name)?], &[c]),
            &format!("fmi2SetString({name} = {res:?})"),
        )?;
    }
    Ok(())
}

/// Sets the viscous loads' parameters (module docs) and returns the value references of their
/// force outputs `body[i].force_viscous[k]` (empty without viscous loads).
fn set_viscous(
    import: &Fmi2Import,
    inst: &mut InstanceCS,
    n: usize,
    viscous: &FmuViscous,
) -> Result<Vec<u32>, String> {
    let set_r = |inst: &mut InstanceCS, name: &str, v: f64| set_r(import, inst, name, v);
    let set_i = |inst: &mut InstanceCS, name: &str, v: i32| set_i(import, inst, name, v);
    let mut vr_visc = Vec::new();
    if !viscous.is_empty() {
        if viscous.quadratic_drag.len() > n || viscous.members.iter().any(|m| m.body >= n) {
            return Err(format!(
                "the viscous loads name more bodies than the FMU's {n}"
            ));
        }
        for (b, q) in viscous.quadratic_drag.iter().enumerate() {
            let Some(q) = q else { continue };
            if !q.relative {
                let name = format!("body[{}].quadratic_drag_relative", b + 1);
                st(
                    inst.set_boolean(&[vr(import, &name)?], &[0]),
                    &format!("fmi2SetBoolean({name})"),
                )?;
            }
            if let Some(p) = q.point {
                for (k, &x) in p.iter().enumerate() {
                    set_r(
                        inst,
                        &format!("body[{}].quadratic_drag_point[{}]", b + 1, k + 1),
                        x,
                    )?;
                }
            }
            for (r, row) in q.matrix.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    if x != 0.0 {
                        set_r(
                            inst,
                            &format!("body[{}].quadratic_drag[{},{}]", b + 1, r + 1, c + 1),
                            x,
                        )?;
                    }
                }
            }
        }
        if !viscous.members.is_empty() {
            let name = "viscous.members";
            let text = CString::new(hydrofmu::fmi2::params::format_members(&viscous.members))
                .expect("numbers only");
            st(
                inst.set_string(&[vr(import, name)?], &[text]),
                &format!("fmi2SetString({name})"),
            )?;
        }
        let stretching = match viscous.stretching {
            hydrofmu::waves::Stretching::None => 0,
            hydrofmu::waves::Stretching::Vertical => 1,
            hydrofmu::waves::Stretching::Wheeler => 2,
        };
        if stretching != 0 {
            set_i(inst, "viscous.stretching", stretching)?;
        }
        vr_visc = body_refs(import, n, "force_viscous")?;
    }
    Ok(vr_visc)
}

/// The hydrostatic stiffness (6×6 per body) by unit differences of the (affine) hydrostatic
/// force about the positions `q0` — exact; the positions are set back to `q0` afterwards.
fn hydrostatic_stiffness(
    inst: &mut InstanceCS,
    vr_pos: &[u32],
    vr_hs: &[u32],
    q0: &[f64],
    n: usize,
) -> Result<Vec<[[f64; 6]; 6]>, String> {
    let mut f0 = vec![0.0; 6 * n];
    let mut f1 = vec![0.0; 6 * n];
    let mut stiffness = vec![[[0.0; 6]; 6]; n];
    st(
        inst.get_real(vr_hs, &mut f0),
        "fmi2GetReal(force_hydrostatic)",
    )?;
    for b in 0..n {
        for k in 0..6 {
            let mut q = q0.to_vec();
            q[6 * b + k] += 1e-3;
            st(inst.set_real(vr_pos, &q), "fmi2SetReal(position)")?;
            st(
                inst.get_real(vr_hs, &mut f1),
                "fmi2GetReal(force_hydrostatic)",
            )?;
            for r in 0..6 {
                stiffness[b][r][k] = -(f1[6 * b + r] - f0[6 * b + r]) / 1e-3;
            }
        }
    }
    st(inst.set_real(vr_pos, q0), "fmi2SetReal(position)")?;
    Ok(stiffness)
}

impl FmuHydro {
    /// Imports `fmu`, sets the wave parameters of the case (and `radiation.method = 1` when
    /// `state_space`) and its viscous loads, and initializes it at t = 0. An imported elevation
    /// is `elevation_resource`, the name of the record inside the FMU's `resources/`.
    pub fn new(
        fmu: &Path,
        waves: &Waves,
        elevation_resource: Option<&str>,
        state_space: bool,
        viscous: &FmuViscous,
    ) -> Result<Self, String> {
        super::fmu_log::install();
        let _ = super::fmu_log::take(); // an earlier instance's messages are not this one's
        let import: Fmi2Import =
            fmi::import::from_path(fmu).map_err(|e| format!("cannot import: {e}"))?;
        let n = count_bodies(&import)?;
        let names = |what: &str| body_refs(&import, n, what);
        let (vr_pos, vr_vel) = (names("position")?, names("velocity")?);
        let (vr_total, vr_hs, vr_rad, vr_exc) = (
            names("force")?,
            names("force_hydrostatic")?,
            names("force_radiation")?,
            names("force_excitation")?,
        );
        let vr_eta = vr(&import, "wave.elevation")?;
        let am_vr = added_mass_refs(&import, n)?;
        let mut inst = import
            .instantiate_cs("hydro", false, false)
            .map_err(|e| super::fmu_log::failure("fmi2Instantiate", e))?;
        // wave parameters
        set_waves(&import, &mut inst, waves, elevation_resource, state_space)?;
        let vr_visc = set_viscous(&import, &mut inst, n, viscous)?;
        st(
            inst.setup_experiment(None, 0.0, None),
            "fmi2SetupExperiment",
        )?;
        st(
            inst.enter_initialization_mode(),
            "fmi2EnterInitializationMode",
        )?;
        st(
            inst.exit_initialization_mode(),
            "fmi2ExitInitializationMode",
        )?;
        let mut am = vec![0.0; am_vr.len()];
        st(inst.get_real(&am_vr, &mut am), "fmi2GetReal(added_mass)")?;
        let added_mass = Array2::from_shape_vec((6 * n, 6 * n), am).expect("square");
        // equilibrium = the start values of the position inputs
        let mut q0 = vec![0.0; 6 * n];
        st(inst.get_real(&vr_pos, &mut q0), "fmi2GetReal(position)")?;
        let equilibrium: Vec<[f64; 6]> = (0..n)
            .map(|b| std::array::from_fn(|k| q0[6 * b + k]))
            .collect();
        // hydrostatic stiffness by unit differences of the (affine) hydrostatic force — exact
        let stiffness = hydrostatic_stiffness(&mut inst, &vr_pos, &vr_hs, &q0, n)?;
        Ok(FmuHydro {
            inst,
            _import: import,
            n,
            added_mass,
            equilibrium,
            stiffness,
            vr_pos,
            vr_vel,
            vr_total,
            vr_hs,
            vr_rad,
            vr_exc,
            vr_visc,
            vr_eta,
            time: 0.0,
        })
    }
}

impl HydroCoupling for FmuHydro {
    fn n_bodies(&self) -> usize {
        self.n
    }
    fn added_mass(&self) -> &Array2<f64> {
        &self.added_mass
    }
    fn equilibrium(&self, b: usize) -> [f64; 6] {
        self.equilibrium[b]
    }
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut HydroOut) -> Result<(), String> {
        if (t - self.time).abs() > 1e-9 * t.abs().max(1.0) {
            return Err(format!(
                "FMU is at t = {}, forces asked at t = {t}",
                self.time
            ));
        }
        st(self.inst.set_real(&self.vr_pos, q), "fmi2SetReal(position)")?;
        st(self.inst.set_real(&self.vr_vel, v), "fmi2SetReal(velocity)")?;
        st(
            self.inst.get_real(&self.vr_total, &mut out.total),
            "fmi2GetReal(force)",
        )?;
        st(
            self.inst.get_real(&self.vr_hs, &mut out.hydrostatic),
            "fmi2GetReal(force_hydrostatic)",
        )?;
        st(
            self.inst.get_real(&self.vr_rad, &mut out.radiation),
            "fmi2GetReal(force_radiation)",
        )?;
        st(
            self.inst.get_real(&self.vr_exc, &mut out.excitation),
            "fmi2GetReal(force_excitation)",
        )?;
        if !self.vr_visc.is_empty() {
            st(
                self.inst.get_real(&self.vr_visc, &mut out.viscous),
                "fmi2GetReal(force_viscous)",
            )?;
        }
        let mut eta = [0.0];
        st(
            self.inst.get_real(&[self.vr_eta], &mut eta),
            "fmi2GetReal(wave.elevation)",
        )?;
        out.elevation = eta[0];
        Ok(())
    }
    fn commit(&mut self, t: f64, q: &[f64], v: &[f64], h: f64) -> Result<(), String> {
        st(self.inst.set_real(&self.vr_pos, q), "fmi2SetReal(position)")?;
        st(self.inst.set_real(&self.vr_vel, v), "fmi2SetReal(velocity)")?;
        st(self.inst.do_step(t, h, true), "fmi2DoStep")?;
        self.time = t + h;
        Ok(())
    }
    fn stiffness(&self, b: usize) -> [[f64; 6]; 6] {
        self.stiffness[b]
    }
    fn has_viscous(&self) -> bool {
        !self.vr_visc.is_empty()
    }
    /// R = −∂F_visc/∂V of body `b` at the inputs last set, column by column from
    /// `fmi2GetDirectionalDerivative` (zero when the FMU refuses: the matrix is only the Newton
    /// iteration's, so a worse one costs iterations, not accuracy).
    fn viscous_damping(&self, b: usize) -> [[f64; 6]; 6] {
        let mut r = [[0.0; 6]; 6];
        if self.vr_visc.is_empty() {
            return r;
        }
        let (unknowns, knowns) = (
            &self.vr_visc[6 * b..6 * b + 6],
            &self.vr_vel[6 * b..6 * b + 6],
        );
        let mut col = [0.0; 6];
        for k in 0..6 {
            let mut dv = [0.0; 6];
            dv[k] = 1.0;
            if self
                .inst
                .get_directional_derivative(unknowns, knowns, &dv, &mut col)
                .is_err()
            {
                return [[0.0; 6]; 6];
            }
            for i in 0..6 {
                r[i][k] = -col[i];
            }
        }
        r
    }
}
