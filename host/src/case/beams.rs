//! `[[beams]]`: flexible beams (towers, blades) of corotational Euler–Bernoulli elements
//! ([`crate::fea::beam`]), straight at reference from `start` to `end`, with section properties
//! interpolated linearly between stations, each end optionally welded (a fixed joint) to the
//! ground or to a body.
//!
//! ```toml
//! [[beams]]
//! name = "tower"
//! start = [0.0, 0.0, 15.0]          # the base node (m, world at reference)
//! end = [0.0, 0.0, 144.4]           # the top node
//! n_elements = 20
//! up = [1.0, 0.0, 0.0]              # the local y axis: the part of `up` normal to the axis
//! damping = 0.005                   # stiffness-proportional β (s); default 0
//! base = { body = "platform" }      # weld the base node to a body or "ground"; default free
//! top = { body = "nacelle" }        # weld the top node; default free
//! stations = [                      # s from 0 (start) to 1 (end), increasing
//!   { s = 0.0, mass_per_length = 5590.0, EA = 1.1e11, EIy = 8.0e11, EIz = 8.0e11,
//!     GJ = 6.2e11, torsional_inertia = 2.6e4 },
//!   { s = 1.0, mass_per_length = 2530.0, EA = 5.0e10, EIy = 1.6e11, EIz = 1.6e11,
//!     GJ = 1.3e11, torsional_inertia = 5.3e3 },
//! ]
//! ```
//!
//! Offsets (a blade's sections): `elastic_center = [y, z]` and `mass_center = [y, z]` at a
//! station (m, local frame; default [0, 0]): EIy, EIz about the elastic centre, torsional_inertia
//! about the mass centre ([`crate::fea::corotational_beam`]); `EIyz` (N·m², default 0) the
//! product of the bending stiffness when the principal axes are turned from the local ones.
//!
//! In the water: a `diameter` at every station gives the beam buoyancy (below the free surface)
//! and, with `Cdn`, `Cdt`, `Can`, `Cat` (beam keys, as `[[line_types]]`), Morison drag, fluid
//! inertia and added mass ([`crate::fea::beam_loads`]).
//!
//! Defaults: `up` = world z, or world x when the axis is within 1° of vertical; `damping` 0;
//! ends free. Validation: a unique name (not a body, joint, PTO or line name, not "ground");
//! start ≠ end, finite; n_elements ≥ 1; `up` finite and not along the axis; damping finite
//! ≥ 0;
//! at least one station, s strictly increasing from 0 to 1 (a single station at any s is a
//! uniform beam); every section property finite > 0; a diameter at all stations or none,
//! finite and positive; Morison coefficients finite ≥ 0, only with a diameter; an end's body
//! "ground" or a body name.
//! Outputs: `<beam>.base_Fx … base_Mz`, `<beam>.top_Fx … top_Mz` — the force and moment the
//! beam applies to what holds each end, in the end element's frame (x along the axis).

use serde::Deserialize;

/// `[[beams]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// `name`: the beam's name (output column prefix); required, unique among all names.
    pub name: String,
    /// The first node at reference (m, world).
    pub start: [f64; 3],
    /// The last node at reference (m, world).
    pub end: [f64; 3],
    /// Number of elements (≥ 1).
    pub n_elements: usize,
    /// Fixes the local y axis (the part of `up` normal to the axis). Default: world z, or
    /// world x for a vertical beam.
    pub up: Option<[f64; 3]>,
    /// Stiffness-proportional damping β (s). Default 0.
    #[serde(default)]
    pub damping: f64,
    /// Section properties along the beam.
    pub stations: Vec<StationSpec>,
    /// Weld of the first node. Default free.
    pub base: Option<BeamEndSpec>,
    /// Weld of the last node. Default free.
    pub top: Option<BeamEndSpec>,
    /// Morison coefficients of the part in the water (with the stations' `diameter`; as
    /// `[[line_types]]`): normal and tangential drag, normal and tangential added mass.
    /// Default 0.
    #[serde(rename = "Cdn", default)]
    pub cdn: f64,
    /// `Cdt`: tangential drag coefficient (≥ 0). Default 0.
    #[serde(rename = "Cdt", default)]
    pub cdt: f64,
    /// `Can`: normal added-mass coefficient (≥ 0). Default 0.
    #[serde(rename = "Can", default)]
    pub can: f64,
    /// `Cat`: tangential added-mass coefficient (≥ 0). Default 0.
    #[serde(rename = "Cat", default)]
    pub cat: f64,
}

/// One station of `[[beams]] stations`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StationSpec {
    /// Position along the beam, 0 at `start` to 1 at `end`.
    pub s: f64,
    /// ρA (kg/m).
    pub mass_per_length: f64,
    /// `EA`: axial stiffness (N, > 0); required.
    #[serde(rename = "EA")]
    pub ea: f64,
    /// Bending stiffness about the local y axis (bending in the axis–z plane) (N·m²).
    #[serde(rename = "EIy")]
    pub eiy: f64,
    /// Bending stiffness about the local z axis (bending in the axis–y plane) (N·m²).
    #[serde(rename = "EIz")]
    pub eiz: f64,
    /// `GJ`: torsional stiffness (N·m², > 0); required.
    #[serde(rename = "GJ")]
    pub gj: f64,
    /// ρI_p: rotary inertia about the axis per unit length (kg·m).
    pub torsional_inertia: f64,
    /// Hydrodynamic (volume-equivalent) diameter (m): given at every station, the beam takes
    /// buoyancy and Morison loads below the free surface ([`crate::fea::beam_loads`]). Default
    /// none (a beam in air).
    pub diameter: Option<f64>,
    /// Offset [y, z] of the elastic (tension) centre from the beam's axis, in its local frame
    /// (m); EIy, EIz are about it. Default [0, 0].
    pub elastic_center: Option<[f64; 2]>,
    /// Offset [y, z] of the mass centre from the beam's axis, in its local frame (m);
    /// `torsional_inertia` is about it. Default [0, 0].
    pub mass_center: Option<[f64; 2]>,
    /// Product ∫E y z dA of the bending stiffness about the elastic centre (N·m², principal
    /// axes turned from the local ones). Default 0.
    #[serde(rename = "EIyz")]
    pub eiyz: Option<f64>,
}

/// a + f (b − a) for offsets (absent = [0, 0]).
fn lerp2(a: Option<[f64; 2]>, b: Option<[f64; 2]>, f: f64) -> [f64; 2] {
    let (a, b) = (a.unwrap_or([0.0; 2]), b.unwrap_or([0.0; 2]));
    [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
}

/// `[[beams]] base` / `top`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BeamEndSpec {
    /// "ground" or a body name.
    pub body: String,
}

impl BeamSpec {
    /// The axis direction (unit) and the `up` vector in use (module docs).
    pub fn axis_and_up(&self) -> ([f64; 3], [f64; 3]) {
        let d: Vec<f64> = (0..3).map(|k| self.end[k] - self.start[k]).collect();
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let a = [d[0] / n, d[1] / n, d[2] / n];
        let up = self.up.unwrap_or(if a[2].abs() > 1f64.to_radians().cos() {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        });
        (a, up)
    }

    /// The section properties at s ∈ [0, 1], linear between stations (constant beyond the
    /// first and last).
    pub fn station_at(&self, s: f64) -> StationSpec {
        let st = &self.stations;
        if st.len() == 1 || s <= st[0].s {
            return StationSpec { s, ..st[0] };
        }
        for w in st.windows(2) {
            if s <= w[1].s {
                let f = (s - w[0].s) / (w[1].s - w[0].s);
                let lerp = |a: f64, b: f64| a + f * (b - a);
                return StationSpec {
                    s,
                    mass_per_length: lerp(w[0].mass_per_length, w[1].mass_per_length),
                    ea: lerp(w[0].ea, w[1].ea),
                    eiy: lerp(w[0].eiy, w[1].eiy),
                    eiz: lerp(w[0].eiz, w[1].eiz),
                    gj: lerp(w[0].gj, w[1].gj),
                    torsional_inertia: lerp(w[0].torsional_inertia, w[1].torsional_inertia),
                    diameter: w[0].diameter.zip(w[1].diameter).map(|(a, b)| lerp(a, b)),
                    elastic_center: Some(lerp2(w[0].elastic_center, w[1].elastic_center, f)),
                    mass_center: Some(lerp2(w[0].mass_center, w[1].mass_center, f)),
                    eiyz: Some(lerp(w[0].eiyz.unwrap_or(0.0), w[1].eiyz.unwrap_or(0.0))),
                };
            }
        }
        StationSpec {
            s,
            ..st[st.len() - 1]
        }
    }
}

/// Validates `[[beams]]` (module docs); `bodies` are the body names, `taken` the other column
/// prefixes (bodies, joints, PTOs, lines).
pub fn check(case: &super::Case, bodies: &[&str], taken: &[String]) -> Result<(), String> {
    let mut names: Vec<&str> = Vec::new();
    for (k, b) in case.beams.iter().enumerate() {
        let sec = format!("[[beams]] #{} ({})", k + 1, b.name);
        if b.name.is_empty()
            || names.contains(&b.name.as_str())
            || taken.iter().any(|t| t == &b.name)
            || b.name == super::GROUND
        {
            return Err(format!(
                "{sec}: name = \"{}\" must be non-empty and unique among bodies, \
             joints, PTOs, lines and beams (and not \"ground\")",
                b.name
            ));
        }
        names.push(&b.name);
        check_shape(&sec, b)?;
        let with_d = check_stations(&sec, b)?;
        check_morison_and_ends(&sec, b, with_d, bodies)?;
    }
    Ok(())
}

/// A beam's ends, element count, damping and `up`: finite, a length, ≥ 1 element, β ≥ 0, `up`
/// not along the axis.
fn check_shape(sec: &str, b: &BeamSpec) -> Result<(), String> {
    for (key, p) in [("start", &b.start), ("end", &b.end)] {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "{sec} {key} = {p:?}: every component must be finite"
            ));
        }
    }
    if b.start == b.end {
        return Err(format!(
            "{sec}: start = end = {:?}: a beam needs a length",
            b.start
        ));
    }
    if b.n_elements == 0 {
        return Err(format!("{sec} n_elements = 0: must be ≥ 1"));
    }
    if !(b.damping.is_finite() && b.damping >= 0.0) {
        return Err(format!(
            "{sec} damping = {}: must be a finite number ≥ 0 (β, s)",
            b.damping
        ));
    }
    let (a, up) = b.axis_and_up();
    let un = (up[0] * up[0] + up[1] * up[1] + up[2] * up[2]).sqrt();
    let cross = [
        a[1] * up[2] - a[2] * up[1],
        a[2] * up[0] - a[0] * up[2],
        a[0] * up[1] - a[1] * up[0],
    ];
    let cn = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    if !up.iter().all(|x| x.is_finite()) || !(un > 0.0) || cn < 1e-6 * un {
        return Err(format!(
            "{sec} up = {up:?}: must be finite and not along the beam's axis {a:?}"
        ));
    }
    Ok(())
}

/// A beam's stations: at least one, s from 0 to 1, positive properties, a diameter at all or
/// none; returns how many have a diameter.
fn check_stations(sec: &str, b: &BeamSpec) -> Result<usize, String> {
    if b.stations.is_empty() {
        return Err(format!(
            "{sec} stations: give at least one station \
         {{ s, mass_per_length, EA, EIy, EIz, GJ, torsional_inertia }}"
        ));
    }
    if b.stations.len() > 1 {
        let s: Vec<f64> = b.stations.iter().map(|x| x.s).collect();
        if s[0] != 0.0 || s[s.len() - 1] != 1.0 || s.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(format!(
                "{sec} stations: s = {s:?} must increase strictly from 0 (start) to 1 (end)"
            ));
        }
    }
    for (i, st) in b.stations.iter().enumerate() {
        for (key, v) in [
            ("s", st.s),
            ("mass_per_length", st.mass_per_length),
            ("EA", st.ea),
            ("EIy", st.eiy),
            ("EIz", st.eiz),
            ("GJ", st.gj),
            ("torsional_inertia", st.torsional_inertia),
        ] {
            let ok = if key == "s" {
                v.is_finite()
            } else {
                v.is_finite() && v > 0.0
            };
            if !ok {
                return Err(format!(
                    "{sec} stations[{i}] {key} = {v}: must be a finite number{}",
                    if key == "s" { "" } else { " > 0" }
                ));
            }
        }
    }
    let with_d = b.stations.iter().filter(|st| st.diameter.is_some()).count();
    if with_d != 0 && with_d != b.stations.len() {
        return Err(format!(
            "{sec} stations: diameter is given at {with_d} of {} stations: give it \
         at every station (a beam in the water) or at none",
            b.stations.len()
        ));
    }
    for (i, st) in b.stations.iter().enumerate() {
        if let Some(p) = st.eiyz {
            if !(p.is_finite() && p * p < st.eiy * st.eiz) {
                return Err(format!(
                    "{sec} stations[{i}] EIyz = {p}: must be finite with EIyz² < \
                 EIy·EIz (a positive definite bending stiffness)"
                ));
            }
        }
        if let Some(d) = st.diameter {
            super::positive(&format!("{sec} stations[{i}] diameter"), d)?;
        }
        for (key, off) in [
            ("elastic_center", st.elastic_center),
            ("mass_center", st.mass_center),
        ] {
            if let Some(o) = off {
                if !o.iter().all(|x| x.is_finite()) {
                    return Err(format!(
                        "{sec} stations[{i}] {key} = {o:?}: must be [y, z], finite (m)"
                    ));
                }
            }
        }
    }
    Ok(with_d)
}

/// A beam's Morison coefficients (≥ 0, only with a diameter) and its end bodies.
fn check_morison_and_ends(
    sec: &str,
    b: &BeamSpec,
    with_d: usize,
    bodies: &[&str],
) -> Result<(), String> {
    for (key, v) in [
        ("Cdn", b.cdn),
        ("Cdt", b.cdt),
        ("Can", b.can),
        ("Cat", b.cat),
    ] {
        super::non_negative(&format!("{sec} {key}"), v)?;
        if v != 0.0 && with_d == 0 {
            return Err(format!(
                "{sec} {key} = {v}: Morison coefficients need the stations' diameter (m)"
            ));
        }
    }
    for (key, end) in [("base", &b.base), ("top", &b.top)] {
        if let Some(e) = end {
            if e.body != super::GROUND && !bodies.contains(&e.body.as_str()) {
                return Err(format!(
                    "{sec} {key}.body = \"{}\" is neither \"ground\" nor a body (known: {})",
                    e.body,
                    bodies.join(", ")
                ));
            }
        }
    }
    Ok(())
}
