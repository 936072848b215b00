//! `[[bodies]]`: rigid bodies, their mass properties, initial state, extra linear and quadratic
//! loads and imposed motions.

use serde::Deserialize;

use super::checks::{all_finite, finite3, fmt3, number_or_word, positive, Names};
use super::{Case, GROUND};

/// A 3×3 inertia given as its diagonal [Ixx, Iyy, Izz] or as a full matrix (kg·m², about the CG,
/// world axes at the initial orientation).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Inertia {
    /// [Ixx, Iyy, Izz] (kg·m²).
    Diagonal([f64; 3]),
    /// A full symmetric positive-definite 3×3 (kg·m²).
    Full([[f64; 3]; 3]),
}

/// A body mass: a number (kg) or "equilibrium" (WEC-Sim's `mass = 'equilibrium'`): ρV of the BEM
/// file's displaced volume, so the body floats at its reference point whatever the mesh's volume
/// error (only for a body with `bem_body`).
#[derive(Clone, Debug, PartialEq)]
pub enum Mass {
    /// A mass in kg (> 0).
    Value(f64),
    /// "equilibrium": ρV of the BEM body's displaced volume.
    Equilibrium,
}

impl<'de> Deserialize<'de> for Mass {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        number_or_word(
            d,
            "a number (kg) or \"equilibrium\"",
            "equilibrium",
            Mass::Value,
            Mass::Equilibrium,
        )
    }
}

/// A 6×6 matrix given as its diagonal (6 values) or in full (6 rows of 6).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
// reason: a case-file value, parsed once; boxing `Full` would change the pub pattern
// `Matrix6::Full(m)` its users match on.
#[allow(clippy::large_enum_variant)]
pub enum Matrix6 {
    /// The 6 diagonal entries.
    Diagonal([f64; 6]),
    /// 6 rows of 6 entries.
    Full([[f64; 6]; 6]),
}

/// `[[bodies]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Body name (CSV column prefix; joints and PTOs refer to it). Required, unique, not "ground".
    pub name: String,
    /// 1-based body index in the BEM file. Default: no hydrodynamics on this body.
    pub bem_body: Option<usize>,
    /// Mass (kg) or "equilibrium" (ρV of the BEM file, a body with `bem_body` only); required
    /// for a free body.
    pub mass: Option<Mass>,
    /// Inertia about the CG (kg·m²).
    pub inertia: Option<Inertia>,
    /// Centre of gravity = body reference point at equilibrium (m). Default: the BEM file's `cg`
    /// for a hydro body; required otherwise. For a hydro body it must equal the file's `cg`.
    pub cg: Option<[f64; 3]>,
    /// Initial displacement from equilibrium [dx, dy, dz, rx, ry, rz] (m, rad). Default 0. The
    /// rotation (Cardan XYZ angles) turns the body about `initial_rotation_point`, then the
    /// translation is added.
    pub initial_offset: Option<[f64; 6]>,
    /// Point (world, m, in the equilibrium configuration) the initial rotation turns the body
    /// about,
    /// e.g. a hinge: r0 = p + R (cg − p) + [dx, dy, dz]. Default: the CG (the rotation leaves the
    /// CG in place).
    pub initial_rotation_point: Option<[f64; 3]>,
    /// Initial velocity [vx, vy, vz, wx, wy, wz] (m/s, rad/s, world). Default 0.
    pub initial_velocity: Option<[f64; 6]>,
    /// Welded to the ground (no dof). Default false.
    #[serde(default)]
    pub fixed: bool,
    /// Extra linear damping matrix (6×6 or its diagonal), F = −C q̇ (viscous, mooring).
    /// Default 0.
    pub linear_damping: Option<Matrix6>,
    /// Extra linear stiffness matrix (6×6 or its diagonal), F = −K (q − q_eq) (mooring).
    /// Default 0.
    pub linear_stiffness: Option<Matrix6>,
    /// Quadratic drag matrix (6×6 or its diagonal), F_i = −Σ_j B_ij |V_j| V_j on the velocity
    /// relative to the water (HydroDyn's `AddBQuad`; a body with `bem_body` only), about the
    /// coefficient file's reference point of the body (as HydroDyn's, about the WAMIT reference
    /// point: it stays there when `cg` moves the coefficients). Default none.
    pub quadratic_drag: Option<Matrix6>,
    /// Whether `quadratic_drag` acts on the velocity relative to the water (true) or on the
    /// body's own velocity (false: what HydroDyn's `AddBQuad` and WEC-Sim's `quadDrag` do).
    /// Default true.
    pub quadratic_drag_relative: Option<bool>,
    /// Displaced volume at equilibrium (m³) for the buoyancy ρgV, instead of the BEM file's
    /// (HydroDyn's `PtfmVol0`, when the file's mesh volume is off). Default: the file's.
    pub displaced_volume: Option<f64>,
    /// An imposed motion: the body owns no dof and moves as q(t) = offset + amplitude ·
    /// sin(2π t/period + phase) from its equilibrium (a platform driving its fairleads, a forced
    /// oscillation). Default none.
    pub prescribed_motion: Option<PrescribedMotion>,
    /// The body's motion is set from outside, step by step (the platform of the OpenFAST
    /// plugin, crate `hydrofmu-openfast`): it owns no dof, starts at its `initial_offset` with
    /// its `initial_velocity`, and its loads are evaluated on the motion it is given. Default
    /// false.
    #[serde(default)]
    pub external_motion: bool,
}

/// `[[bodies]] prescribed_motion`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PrescribedMotion {
    /// Mean displacement [dx, dy, dz, rx, ry, rz] (m, rad). Default 0.
    #[serde(default)]
    pub offset: [f64; 6],
    /// Amplitude per dof (m, rad). Default 0.
    #[serde(default)]
    pub amplitude: [f64; 6],
    /// Period (s), required.
    pub period: f64,
    /// Phase (rad). Default 0.
    #[serde(default)]
    pub phase: f64,
}

impl Inertia {
    /// The full 3×3 matrix (a diagonal input gives diag(Ixx, Iyy, Izz)).
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        match self {
            Inertia::Diagonal(d) => [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
            Inertia::Full(m) => *m,
        }
    }
}

impl Matrix6 {
    /// The full 6×6 matrix (a diagonal input gives a diagonal matrix).
    pub fn matrix(&self) -> [[f64; 6]; 6] {
        match self {
            Matrix6::Diagonal(d) => {
                let mut m = [[0.0; 6]; 6];
                for i in 0..6 {
                    m[i][i] = d[i];
                }
                m
            }
            Matrix6::Full(m) => *m,
        }
    }
}

/// Checks `[[bodies]]` (first part): at least one; names; bem_body; mass, inertia, cg, initial
/// state and linear matrices.
pub(super) fn check(c: &Case, names: &mut Names) -> Result<(), String> {
    if c.bodies.is_empty() {
        return Err("no [[bodies]]: a case needs at least one body".into());
    }
    // bem_body → the section that uses it (hashed: validation linear in the body count)
    let mut bem_used: std::collections::HashMap<usize, String> = Default::default();
    for (i, b) in c.bodies.iter().enumerate() {
        let sec = format!("[[bodies]] #{}", i + 1);
        check_name(&sec, b)?;
        let sec = format!("{sec} \"{}\"", b.name);
        names.claim_body(&b.name, sec.clone())?;
        if let Some(k) = b.bem_body {
            if k == 0 {
                return Err(format!(
                    "{sec}: bem_body = 0: body indices in the BEM file are 1-based (≥ 1)"
                ));
            }
            if let Some(other) = bem_used.get(&k) {
                return Err(format!("{sec}: bem_body = {k} is already used by {other}"));
            }
            bem_used.insert(k, sec.clone());
        }
        check_mass(&sec, b)?;
        check_inertia(&sec, b)?;
        check_state(&sec, b)?;
        check_linear(&sec, b)?;
    }
    Ok(())
}

/// A body name: non-empty, not "ground", without commas, quotes or line breaks.
fn check_name(sec: &str, b: &BodySpec) -> Result<(), String> {
    if b.name.trim().is_empty() {
        return Err(format!("{sec}: name = \"{}\" must not be empty", b.name));
    }
    if b.name.eq_ignore_ascii_case(GROUND) {
        return Err(format!(
            "{sec}: name = \"{}\" is reserved for the fixed world frame",
            b.name
        ));
    }
    if b.name.contains([',', '"', '\n', '\r']) {
        return Err(format!(
            "{sec}: name = {:?} must not contain commas, quotes or line breaks \
             (it names CSV columns)",
            b.name
        ));
    }
    Ok(())
}

/// `mass`: > 0, "equilibrium" only with bem_body, required for a free body.
fn check_mass(sec: &str, b: &BodySpec) -> Result<(), String> {
    match &b.mass {
        Some(Mass::Value(m)) => positive(&format!("{sec} mass"), *m)?,
        Some(Mass::Equilibrium) if b.bem_body.is_none() => {
            return Err(format!(
                "{sec} mass = \"equilibrium\" needs `bem_body` \
                 (the mass is ρV of the BEM file's body)"
            ));
        }
        None if !b.fixed && b.prescribed_motion.is_none() && !b.external_motion => {
            return Err(format!(
                "{sec}: a free body (fixed = false) needs `mass` (kg)"
            ))
        }
        Some(Mass::Equilibrium) | None => {}
    }
    Ok(())
}

/// `inertia`: required for a free body; a positive diagonal or a symmetric positive-definite
/// 3×3.
fn check_inertia(sec: &str, b: &BodySpec) -> Result<(), String> {
    match &b.inertia {
        None if !b.fixed && b.prescribed_motion.is_none() && !b.external_motion => {
            return Err(format!(
                "{sec}: a free body (fixed = false) needs `inertia` \
                 ([Ixx, Iyy, Izz] or 3×3, kg·m²)"
            ))
        }
        None => {}
        Some(Inertia::Diagonal(d)) if !d.iter().all(|x| x.is_finite() && *x > 0.0) => {
            return Err(format!(
                "{sec} inertia = {}: the moments must be finite and > 0",
                fmt3(d)
            ));
        }
        Some(Inertia::Diagonal(_)) => {}
        Some(Inertia::Full(m)) => check_full_inertia(sec, m)?,
    }
    Ok(())
}

/// A full 3×3 `inertia`: finite, symmetric, positive definite.
fn check_full_inertia(sec: &str, m: &[[f64; 3]; 3]) -> Result<(), String> {
    let what = format!(
        "{sec} inertia = [{}, {}, {}]",
        fmt3(&m[0]),
        fmt3(&m[1]),
        fmt3(&m[2])
    );
    if !m.iter().all(|r| all_finite(r)) {
        return Err(format!("{what}: entries must be finite"));
    }
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for r in 0..3 {
        for q in 0..r {
            if (m[r][q] - m[q][r]).abs() > 1e-12 * scale {
                return Err(format!(
                    "{what}: not symmetric (row {}, column {} differs from row {}, column {})",
                    r + 1,
                    q + 1,
                    q + 1,
                    r + 1
                ));
            }
        }
    }
    // Sylvester's criterion: the leading principal minors are positive.
    let d1 = m[0][0];
    let d2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let d3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if !(d1 > 0.0 && d2 > 0.0 && d3 > 0.0) {
        return Err(format!("{what}: not positive definite"));
    }
    Ok(())
}

/// `cg` (required without bem_body), `initial_offset`, `initial_rotation_point`,
/// `initial_velocity` (zero for a fixed body): finite.
fn check_state(sec: &str, b: &BodySpec) -> Result<(), String> {
    match &b.cg {
        Some(cg) => finite3(&format!("{sec} cg"), cg)?,
        None if b.bem_body.is_none() => {
            return Err(format!(
                "{sec}: a body without bem_body needs `cg` ([x, y, z], m; the reference point)"
            ))
        }
        None => {}
    }
    if let Some(v) = &b.initial_offset {
        if !all_finite(v) {
            return Err(format!(
                "{sec} initial_offset = {v:?}: every component must be finite"
            ));
        }
    }
    if let Some(v) = &b.initial_rotation_point {
        finite3(&format!("{sec} initial_rotation_point"), v)?;
    }
    if let Some(v) = &b.initial_velocity {
        if !all_finite(v) {
            return Err(format!(
                "{sec} initial_velocity = {v:?}: every component must be finite"
            ));
        }
        if b.fixed && v.iter().any(|x| *x != 0.0) {
            return Err(format!(
                "{sec} initial_velocity = {v:?}: a fixed body cannot move"
            ));
        }
    }
    Ok(())
}

/// `linear_damping`, `linear_stiffness`: finite (a diagonal ≥ 0).
fn check_linear(sec: &str, b: &BodySpec) -> Result<(), String> {
    for (key, m) in [
        ("linear_damping", &b.linear_damping),
        ("linear_stiffness", &b.linear_stiffness),
    ] {
        match m {
            Some(Matrix6::Diagonal(d)) if !d.iter().all(|x| x.is_finite() && *x >= 0.0) => {
                return Err(format!(
                    "{sec} {key} = {d:?}: the diagonal must be finite and ≥ 0"
                ));
            }
            Some(Matrix6::Full(rows)) if !rows.iter().all(|r| all_finite(r)) => {
                return Err(format!("{sec} {key}: entries must be finite"));
            }
            None | Some(Matrix6::Diagonal(_) | Matrix6::Full(_)) => {}
        }
    }
    Ok(())
}

/// Checks `[[bodies]]` (second part, after the other sections): prescribed_motion,
/// displaced_volume, quadratic_drag(_relative).
pub(super) fn check_loads(c: &Case) -> Result<(), String> {
    for (i, b) in c.bodies.iter().enumerate() {
        if let Some(p) = &b.prescribed_motion {
            let sec = format!("[[bodies]] #{} \"{}\" prescribed_motion", i + 1, b.name);
            positive(&format!("{sec} period"), p.period)?;
            if !(p.offset.iter().chain(&p.amplitude).all(|x| x.is_finite()) && p.phase.is_finite())
            {
                return Err(format!("{sec}: offset, amplitude and phase must be finite"));
            }
            if b.fixed {
                return Err(format!(
                    "{sec}: a fixed body cannot move (remove `fixed` or the motion)"
                ));
            }
        }
        if b.external_motion && (b.fixed || b.prescribed_motion.is_some()) {
            return Err(format!(
                "[[bodies]] #{} \"{}\" external_motion = true: the motion comes from outside; \
                 remove `fixed` and `prescribed_motion`",
                i + 1,
                b.name
            ));
        }
        if let Some(v) = b.displaced_volume {
            let sec = format!("[[bodies]] #{} \"{}\" displaced_volume", i + 1, b.name);
            if b.bem_body.is_none() {
                return Err(format!(
                    "{sec}: needs `bem_body` (it replaces the BEM file's volume)"
                ));
            }
            positive(&sec, v)?;
        }
        if b.quadratic_drag_relative.is_some() && b.quadratic_drag.is_none() {
            return Err(format!(
                "[[bodies]] #{} \"{}\" quadratic_drag_relative: needs `quadratic_drag`",
                i + 1,
                b.name
            ));
        }
        if let Some(q) = &b.quadratic_drag {
            let sec = format!("[[bodies]] #{} \"{}\" quadratic_drag", i + 1, b.name);
            if b.bem_body.is_none() {
                return Err(format!("{sec}: needs `bem_body` (a hydrodynamic load)"));
            }
            if !q.matrix().iter().flatten().all(|x| x.is_finite()) {
                return Err(format!("{sec}: entries must be finite"));
            }
        }
    }
    Ok(())
}
