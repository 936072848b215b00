//! The FMU parameters (`causality="parameter" variability="fixed"`): their values, typed
//! setters that check ranges and name the parameter, and the conversion to the physics inputs
//! ([`WaveSpec`], [`Ramp`], [`HydroModelOptions`]).
//!
//! Defaults are the table's start values ([`Param::default_start`]), so the XML, `fmi2Reset`
//! and a fresh instance agree.
//!
//! Files named by `bem_file` and `wave.elevation_file` must be plain names of files inside
//! `resources/`: nothing outside that folder is read.

use crate::forces::viscous::{Member, QuadraticDrag};
use crate::model::{HydroModelOptions, RadiationMethod};
use crate::waves::{Ramp, Spectrum, Stretching, WaveSpec, DEFAULT_OMEGA_MAX, DEFAULT_OMEGA_MIN};
use model_description::{Param, ScalarType, Start};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

// The parameter bounds live with the variable table (they are also the XML's `min`/`max`).
pub use model_description::table::{
    MAX_WAVE_FREQUENCIES, MAX_WAVE_GAMMA, MAX_WAVE_HEIGHT, MAX_WAVE_PERIOD, MIN_WAVE_PERIOD,
};

/// Values of all parameters. Defaults: the start values of the variable table
/// ([`Params::defaults`], the same as modelDescription.xml).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// `wave.type`: 0 still water, 1 regular, 2 irregular, 3 imported elevation.
    pub wave_type: i32,
    /// `wave.height`: regular wave height H (m, > 0).
    pub height: f64,
    /// `wave.period`: regular wave period T (s, > 0).
    pub period: f64,
    /// `wave.Hs`: significant wave height of the irregular sea (m, > 0).
    pub hs: f64,
    /// `wave.Tp`: peak period of the irregular sea (s, > 0).
    pub tp: f64,
    /// `wave.spectrum`: the irregular-sea spectrum code (Pierson–Moskowitz or JONSWAP).
    pub spectrum: i32,
    /// `wave.gamma`: JONSWAP peak enhancement factor γ.
    pub gamma: f64,
    /// `wave.seed`: seed of the irregular sea's random phases.
    pub seed: i32,
    /// `wave.n_frequencies`: number of components of the irregular sea.
    pub n_frequencies: i32,
    /// `wave.direction`: wave heading (deg).
    pub direction_deg: f64,
    /// `wave.ramp`: duration of the excitation ramp-up (s).
    pub ramp: f64,
    /// `added_mass_in_force`: include −A∞ q̈ in `force`.
    pub added_mass_in_force: bool,
    /// `bem_file`: the coefficient file in `resources/` (default: the packaged one).
    pub bem_file: String,
    /// `wave.elevation_file`: the imported elevation record in `resources/` (wave.type 3).
    pub elevation_file: String,
    /// `radiation.method`: 0 convolution, 1 state space.
    pub radiation_method: i32,
    /// `viscous.members` as set (checked by [`parse_members`] when set).
    pub members: String,
    /// `viscous.stretching`: 0 none, 1 vertical, 2 Wheeler.
    pub stretching: i32,
    /// `body[i].quadratic_drag[r,c]` (0-based (body, r, c)): the nonzero entries only, so that
    /// equal matrices compare equal however they were set. Default none.
    pub quadratic_drag: BTreeMap<(usize, usize, usize), f64>,
    /// `body[i].quadratic_drag_point[k]` (0-based (body, k)) as set; unset = the reference point.
    pub quadratic_drag_point: BTreeMap<(usize, usize), f64>,
    /// The bodies whose `body[i].quadratic_drag_relative` is false (0-based). Default none.
    pub quadratic_drag_absolute: std::collections::BTreeSet<usize>,
}

/// A positive wave height (`wave.height`, `wave.Hs`, m) checked against [`MAX_WAVE_HEIGHT`].
fn wave_height(p: Param, x: f64) -> Result<f64, String> {
    if x > MAX_WAVE_HEIGHT {
        return Err(format!(
            "{} = {x} m is above the limit of {MAX_WAVE_HEIGHT} m (MAX_WAVE_HEIGHT)",
            p.name()
        ));
    }
    Ok(x)
}

/// A positive wave period (`wave.period`, `wave.Tp`, s) checked against [`MIN_WAVE_PERIOD`]
/// and [`MAX_WAVE_PERIOD`].
fn wave_period(p: Param, x: f64) -> Result<f64, String> {
    if !(MIN_WAVE_PERIOD..=MAX_WAVE_PERIOD).contains(&x) {
        return Err(format!(
            "{} = {x} s is outside [{MIN_WAVE_PERIOD}, {MAX_WAVE_PERIOD}] s (omega = 2 pi / T \
            = {:e} rad/s; MIN_WAVE_PERIOD, MAX_WAVE_PERIOD)",
            p.name(),
            2.0 * std::f64::consts::PI / x
        ));
    }
    Ok(x)
}

fn type_error(p: Param, setter: &str) -> String {
    format!(
        "{} is {} parameter; {setter} cannot access it",
        p.name(),
        article(p.scalar_type())
    )
}

fn article(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "a Real",
        ScalarType::Integer => "an Integer",
        ScalarType::Boolean => "a Boolean",
        ScalarType::String => "a String",
    }
}

impl Params {
    /// The start values of the variable table; `bem_file` = the packaged file name.
    pub fn defaults(bem_file: &str) -> Self {
        let mut p = Params {
            wave_type: 0,
            height: 0.0,
            period: 0.0,
            hs: 0.0,
            tp: 0.0,
            spectrum: 0,
            gamma: 0.0,
            seed: 0,
            n_frequencies: 0,
            direction_deg: 0.0,
            ramp: 0.0,
            added_mass_in_force: false,
            bem_file: String::new(),
            elevation_file: String::new(),
            radiation_method: 0,
            members: String::new(),
            stretching: 0,
            quadratic_drag: BTreeMap::new(),
            quadratic_drag_point: BTreeMap::new(),
            quadratic_drag_absolute: Default::default(),
        };
        for q in Param::ALL {
            let r = match q.default_start(bem_file) {
                Start::Real(x) => p.set_real(q, x),
                Start::Integer(i) => p.set_integer(q, i),
                Start::Boolean(b) => p.set_boolean(q, b),
                Start::String(s) => p.set_string(q, &s),
            };
            r.expect("table defaults are valid");
        }
        p
    }

    /// Sets a Real parameter. Non-finite values and values outside the range are rejected
    /// with a message naming the parameter; nothing changes then.
    pub fn set_real(&mut self, p: Param, x: f64) -> Result<(), String> {
        if p.scalar_type() != ScalarType::Real {
            return Err(type_error(p, "fmi2SetReal"));
        }
        if !x.is_finite() {
            return Err(format!("{} = {x} is not finite", p.name()));
        }
        let positive = |x: f64| {
            if x > 0.0 {
                Ok(x)
            } else {
                Err(format!(
                    "{} = {x} must be > 0 ({})",
                    p.name(),
                    p.unit().unwrap_or("")
                ))
            }
        };
        match p {
            Param::WaveHeight => self.height = wave_height(p, positive(x)?)?,
            Param::WavePeriod => self.period = wave_period(p, positive(x)?)?,
            Param::WaveHs => self.hs = wave_height(p, positive(x)?)?,
            Param::WaveTp => self.tp = wave_period(p, positive(x)?)?,
            Param::WaveGamma => {
                if !(1.0..=MAX_WAVE_GAMMA).contains(&x) {
                    return Err(format!(
                        "wave.gamma = {x} must be in [1, {MAX_WAVE_GAMMA}] (JONSWAP peak \
                        enhancement; 1 = Pierson-Moskowitz)"
                    ));
                }
                self.gamma = x
            }
            Param::WaveDirection => self.direction_deg = x,
            Param::WaveRamp => {
                if x < 0.0 {
                    return Err(format!("wave.ramp = {x} must be >= 0 (s)"));
                }
                self.ramp = x
            }
            _ => unreachable!("Real parameters are listed above"),
        }
        Ok(())
    }

    /// Sets an Integer parameter; out-of-range codes are rejected with a message naming the
    /// parameter and the valid values; nothing changes then.
    pub fn set_integer(&mut self, p: Param, i: i32) -> Result<(), String> {
        if p.scalar_type() != ScalarType::Integer {
            return Err(type_error(p, "fmi2SetInteger"));
        }
        match p {
            Param::WaveType => {
                if !(0..=3).contains(&i) {
                    return Err(format!(
                        "wave.type = {i} must be 0 (still water), 1 (regular), 2 \
                        (irregular) or 3 (imported elevation)"
                    ));
                }
                self.wave_type = i
            }
            Param::WaveSpectrum => {
                if !(0..=1).contains(&i) {
                    return Err(format!(
                        "wave.spectrum = {i} must be 0 (Pierson-Moskowitz) or 1 (JONSWAP)"
                    ));
                }
                self.spectrum = i
            }
            Param::WaveSeed => {
                if i < 0 {
                    return Err(format!("wave.seed = {i} must be >= 0"));
                }
                self.seed = i
            }
            Param::WaveNFrequencies => {
                if !(2..=MAX_WAVE_FREQUENCIES).contains(&i) {
                    return Err(format!(
                        "wave.n_frequencies = {i} must be in [2, {MAX_WAVE_FREQUENCIES}] \
                        (MAX_WAVE_FREQUENCIES)"
                    ));
                }
                self.n_frequencies = i
            }
            Param::RadiationMethod => {
                if !(0..=1).contains(&i) {
                    return Err(format!(
                        "radiation.method = {i} must be 0 (convolution) or 1 (state_space)"
                    ));
                }
                self.radiation_method = i
            }
            Param::ViscousStretching => {
                if !(0..=2).contains(&i) {
                    return Err(format!(
                        "viscous.stretching = {i} must be 0 (none), 1 (vertical) or 2 (Wheeler)"
                    ));
                }
                self.stretching = i
            }
            _ => unreachable!("Integer parameters are listed above"),
        }
        Ok(())
    }

    /// Sets a Boolean parameter (a type mismatch is an error).
    pub fn set_boolean(&mut self, p: Param, b: bool) -> Result<(), String> {
        if p.scalar_type() != ScalarType::Boolean {
            return Err(type_error(p, "fmi2SetBoolean"));
        }
        self.added_mass_in_force = b;
        Ok(())
    }

    /// Sets a String parameter (checked where it has a syntax, e.g. `viscous.members`).
    pub fn set_string(&mut self, p: Param, s: &str) -> Result<(), String> {
        if p.scalar_type() != ScalarType::String {
            return Err(type_error(p, "fmi2SetString"));
        }
        if p == Param::ViscousMembers {
            parse_members(s)?;
            self.members = s.to_string();
            return Ok(());
        }
        if !s.is_empty() {
            check_file_name(p.name(), s)?;
        } else if p == Param::BemFile {
            return Err("bem_file must not be empty".into());
        }
        match p {
            Param::BemFile => self.bem_file = s.to_string(),
            Param::WaveElevationFile => self.elevation_file = s.to_string(),
            _ => unreachable!("String parameters are listed above"),
        }
        Ok(())
    }

    /// The value of a Real parameter (a type mismatch is an error).
    pub fn get_real(&self, p: Param) -> Result<f64, String> {
        Ok(match p {
            Param::WaveHeight => self.height,
            Param::WavePeriod => self.period,
            Param::WaveHs => self.hs,
            Param::WaveTp => self.tp,
            Param::WaveGamma => self.gamma,
            Param::WaveDirection => self.direction_deg,
            Param::WaveRamp => self.ramp,
            _ => return Err(type_error(p, "fmi2GetReal")),
        })
    }

    /// The value of an Integer parameter (a type mismatch is an error).
    pub fn get_integer(&self, p: Param) -> Result<i32, String> {
        Ok(match p {
            Param::WaveType => self.wave_type,
            Param::WaveSpectrum => self.spectrum,
            Param::WaveSeed => self.seed,
            Param::WaveNFrequencies => self.n_frequencies,
            Param::RadiationMethod => self.radiation_method,
            Param::ViscousStretching => self.stretching,
            _ => return Err(type_error(p, "fmi2GetInteger")),
        })
    }

    /// The value of a Boolean parameter (a type mismatch is an error).
    pub fn get_boolean(&self, p: Param) -> Result<bool, String> {
        match p {
            Param::AddedMassInForce => Ok(self.added_mass_in_force),
            _ => Err(type_error(p, "fmi2GetBoolean")),
        }
    }

    /// The value of a String parameter (a type mismatch is an error).
    pub fn get_string(&self, p: Param) -> Result<&str, String> {
        match p {
            Param::BemFile => Ok(&self.bem_file),
            Param::WaveElevationFile => Ok(&self.elevation_file),
            Param::ViscousMembers => Ok(&self.members),
            _ => Err(type_error(p, "fmi2GetString")),
        }
    }

    /// Sets `body[body+1].quadratic_drag[row+1,col+1]` (finite; any sign: off-diagonal
    /// couplings may be negative). A zero removes the entry.
    pub fn set_quadratic_drag(
        &mut self,
        body: usize,
        row: usize,
        col: usize,
        x: f64,
    ) -> Result<(), String> {
        if !x.is_finite() {
            return Err(format!(
                "body[{}].quadratic_drag[{},{}] = {x} is not finite",
                body + 1,
                row + 1,
                col + 1
            ));
        }
        if x == 0.0 {
            self.quadratic_drag.remove(&(body, row, col));
        } else {
            self.quadratic_drag.insert((body, row, col), x);
        }
        Ok(())
    }

    /// Sets `body[body+1].quadratic_drag_point[k+1]` (finite, m).
    pub fn set_quadratic_drag_point(
        &mut self,
        body: usize,
        k: usize,
        x: f64,
    ) -> Result<(), String> {
        if !x.is_finite() {
            return Err(format!(
                "body[{}].quadratic_drag_point[{}] = {x} is not finite",
                body + 1,
                k + 1
            ));
        }
        self.quadratic_drag_point.insert((body, k), x);
        Ok(())
    }

    /// Sets `body[body+1].quadratic_drag_relative`.
    pub fn set_quadratic_drag_relative(&mut self, body: usize, relative: bool) {
        if relative {
            self.quadratic_drag_absolute.remove(&body);
        } else {
            self.quadratic_drag_absolute.insert(body);
        }
    }

    /// `body[body+1].quadratic_drag_relative`.
    pub fn quadratic_drag_relative(&self, body: usize) -> bool {
        !self.quadratic_drag_absolute.contains(&body)
    }

    /// `body[body+1].quadratic_drag_point[k+1]`, or `reference` (the body's reference point
    /// coordinate) when unset.
    pub fn quadratic_drag_point(&self, body: usize, k: usize, reference: f64) -> f64 {
        self.quadratic_drag_point
            .get(&(body, k))
            .copied()
            .unwrap_or(reference)
    }

    /// `body[body+1].quadratic_drag[row+1,col+1]` (0 when unset).
    pub fn quadratic_drag(&self, body: usize, row: usize, col: usize) -> f64 {
        self.quadratic_drag
            .get(&(body, row, col))
            .copied()
            .unwrap_or(0.0)
    }

    /// Model options from the parameters, for an FMU whose bodies have the reference points
    /// `refs`. Errors: a member on a body this FMU does not have.
    pub fn model_options(&self, refs: &[[f64; 3]]) -> Result<HydroModelOptions, String> {
        let n_bodies = refs.len();
        let radiation_method = if self.radiation_method == 1 {
            RadiationMethod::StateSpace
        } else {
            RadiationMethod::Convolution
        };
        let mut quadratic_drag: Vec<Option<QuadraticDrag>> = vec![None; n_bodies];
        for (&(b, r, c), &x) in &self.quadratic_drag {
            let point = (0..3)
                .any(|k| self.quadratic_drag_point.contains_key(&(b, k)))
                .then(|| std::array::from_fn(|k| self.quadratic_drag_point(b, k, refs[b][k])));
            let relative = self.quadratic_drag_relative(b);
            quadratic_drag[b]
                .get_or_insert(QuadraticDrag {
                    matrix: [[0.0; 6]; 6],
                    point,
                    relative,
                })
                .matrix[r][c] = x;
        }
        let members = parse_members(&self.members)?;
        if let Some((k, m)) = members.iter().enumerate().find(|(_, m)| m.body >= n_bodies) {
            return Err(format!(
                "viscous.members record {}: body {} is out of range: this FMU \
                has {n_bodies} bod{} (1-based)",
                k + 1,
                m.body + 1,
                if n_bodies == 1 { "y" } else { "ies" }
            ));
        }
        let stretching = match self.stretching {
            1 => Stretching::Vertical,
            2 => Stretching::Wheeler,
            _ => Stretching::None,
        };
        // excitation by the direct sum: FMU state restores must replay bit-identically
        Ok(HydroModelOptions {
            added_mass_in_force: self.added_mass_in_force,
            radiation_method,
            excitation_direct: true,
            quadratic_drag,
            members,
            stretching,
            ..Default::default()
        })
    }

    /// The wave description and ramp. `wave.type = 3` reads `resources/<wave.elevation_file>`.
    pub fn wave_spec(&self, resources: &Path) -> Result<(WaveSpec, Ramp), String> {
        let direction = self.direction_deg.to_radians();
        let spec = match self.wave_type {
            0 => WaveSpec::Still,
            1 => WaveSpec::Regular {
                height: self.height,
                period: self.period,
                direction,
            },
            2 => WaveSpec::Irregular {
                spectrum: if self.spectrum == 1 {
                    Spectrum::Jonswap { gamma: self.gamma }
                } else {
                    Spectrum::PiersonMoskowitz
                },
                hs: self.hs,
                tp: self.tp,
                direction,
                seed: self.seed as u64,
                n_frequencies: self.n_frequencies as usize,
                omega_min: DEFAULT_OMEGA_MIN,
                omega_max: DEFAULT_OMEGA_MAX,
            },
            3 => {
                if self.elevation_file.is_empty() {
                    return Err(
                        "wave.type = 3 (imported elevation) needs wave.elevation_file, \
                        the name of a file inside resources/"
                            .into(),
                    );
                }
                let path = resource_file(resources, "wave.elevation_file", &self.elevation_file)?;
                let (times, eta) = read_elevation(&path)?;
                WaveSpec::Elevation {
                    times,
                    eta,
                    direction,
                }
            }
            t => return Err(format!("wave.type = {t} must be 0..3")),
        };
        Ok((spec, Ramp::new(self.ramp)))
    }
}

/// Parses `viscous.members`: records separated by `;` or new lines, each
/// `body x1 y1 z1 x2 y2 z2 D Cd [AxCd1 AxCd2 [strip]]` (whitespace or `,` between the numbers;
/// blank records and `#` comments skipped). `body` is 1-based; D > 0, Cd ≥ 0, AxCd ≥ 0 (default
/// 0), strip length > 0 (default 1 m, HydroDyn's `MDivSize`); the ends must differ.
pub fn parse_members(text: &str) -> Result<Vec<Member>, String> {
    const FORM: &str = "expected 'body x1 y1 z1 x2 y2 z2 D Cd [AxCd1 AxCd2 [strip]]'";
    let mut out = Vec::new();
    for (k, rec) in text
        .split([';', '\n'])
        .map(|r| r.split('#').next().unwrap_or("").trim())
        .filter(|r| !r.is_empty())
        .enumerate()
    {
        let at = || format!("viscous.members record {} ({rec:?})", k + 1);
        let nums: Vec<f64> = rec
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .map(|f| {
                f.parse::<f64>()
                    .map_err(|_| format!("{}: {f:?} is not a number; {FORM}", at()))
            })
            .collect::<Result<_, _>>()?;
        if !(9..=12).contains(&nums.len()) || nums.len() == 10 {
            return Err(format!("{}: {} numbers; {FORM}", at(), nums.len()));
        }
        if let Some(x) = nums.iter().find(|x| !x.is_finite()) {
            return Err(format!("{}: {x} is not finite", at()));
        }
        let body = nums[0];
        if body < 1.0 || body.fract() != 0.0 || body > 1e6 {
            return Err(format!(
                "{}: body = {body} must be a 1-based body index",
                at()
            ));
        }
        let ends = [[nums[1], nums[2], nums[3]], [nums[4], nums[5], nums[6]]];
        if ends[0] == ends[1] {
            return Err(format!("{}: the two ends coincide", at()));
        }
        let (diameter, cd) = (nums[7], nums[8]);
        let axial_cd = if nums.len() >= 11 {
            [nums[9], nums[10]]
        } else {
            [0.0; 2]
        };
        let strip_length = if nums.len() == 12 { nums[11] } else { 1.0 };
        if diameter <= 0.0
            || cd < 0.0
            || axial_cd[0] < 0.0
            || axial_cd[1] < 0.0
            || strip_length <= 0.0
        {
            return Err(format!(
                "{}: needs D > 0, Cd >= 0, AxCd >= 0 and strip > 0",
                at()
            ));
        }
        out.push(Member {
            body: body as usize - 1,
            ends,
            diameter,
            cd,
            axial_cd,
            strip_length,
        });
    }
    Ok(out)
}

/// The `viscous.members` text of `members` ([`parse_members`] reads it back exactly: Rust's
/// shortest round-trip form of each number).
pub fn format_members(members: &[Member]) -> String {
    let rec = |m: &Member| {
        let [a, b] = m.ends;
        format!(
            "{} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            m.body + 1,
            a[0],
            a[1],
            a[2],
            b[0],
            b[1],
            b[2],
            m.diameter,
            m.cd,
            m.axial_cd[0],
            m.axial_cd[1],
            m.strip_length
        )
    };
    members.iter().map(rec).collect::<Vec<_>>().join("; ")
}

/// `name` must be a plain file name: no directory part, not `.`/`..`, no control characters.
pub fn check_file_name(param: &str, name: &str) -> Result<(), String> {
    if name.is_empty()
        || name == "."
        || name == ".."
        || name.contains(['/', '\\'])
        || name.chars().any(|c| c.is_control())
    {
        return Err(format!(
            "{param} = {name:?} must be the plain name of a file inside \
            resources/ (no directory part)"
        ));
    }
    Ok(())
}

/// `resources/<name>`, checked to be a plain name of an existing file.
pub fn resource_file(resources: &Path, param: &str, name: &str) -> Result<PathBuf, String> {
    check_file_name(param, name)?;
    let p = resources.join(name);
    if !p.is_file() {
        return Err(format!(
            "{param} = {name:?}: file {} not found",
            p.display()
        ));
    }
    Ok(p)
}

/// Reads an elevation record: one sample per line, `t eta` or `t : eta` (also `,`/`;`
/// separated). Lines before the first sample that do not parse are a header and skipped; blank
/// lines and lines starting with `#` or `%` are skipped anywhere; any other line that is not
/// exactly two numbers is an error naming the file and line.
pub fn read_elevation(path: &Path) -> Result<(Vec<f64>, Vec<f64>), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("wave.elevation_file {}: {e}", path.display()))?;
    let (mut t, mut eta) = (Vec::new(), Vec::new());
    for (ln, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with('%') {
            continue;
        }
        let fields: Vec<&str> = l
            .split(|c: char| c.is_whitespace() || c == ':' || c == ',' || c == ';')
            .filter(|s| !s.is_empty())
            .collect();
        let nums: Option<Vec<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        match nums {
            Some(v) if v.len() == 2 => {
                t.push(v[0]);
                eta.push(v[1]);
            }
            _ if t.is_empty() => continue, // header
            _ => {
                return Err(format!(
                    "wave.elevation_file {} line {}: expected 't eta' or 't : eta', got {line:?}",
                    path.display(),
                    ln + 1
                ))
            }
        }
    }
    if t.len() < 2 {
        return Err(format!(
            "wave.elevation_file {}: needs at least 2 samples, found {}",
            path.display(),
            t.len()
        ));
    }
    Ok((t, eta))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Defaults equal the table's start values; setters check type and range and name the
    /// parameter; nothing changes on error.
    #[test]
    fn test_params_defaults_and_checks() {
        let mut p = Params::defaults("s.h5");
        assert_eq!(p.wave_type, 0);
        assert_eq!(p.bem_file, "s.h5");
        assert_eq!(p.n_frequencies, 1000);
        let e = p.set_real(Param::WaveHs, f64::NAN).unwrap_err();
        assert!(e.contains("wave.Hs"), "{e}");
        let e = p.set_integer(Param::WaveType, 7).unwrap_err();
        assert!(e.contains("wave.type = 7"), "{e}");
        let e = p.set_integer(Param::RadiationMethod, 2).unwrap_err();
        assert!(e.contains("radiation.method = 2"), "{e}");
        assert_eq!(p.radiation_method, 0, "default convolution");
        let e = p.set_integer(Param::WaveHeight, 1).unwrap_err();
        assert!(e.contains("wave.height is a Real"), "{e}");
        let e = p.set_string(Param::BemFile, "../etc/passwd").unwrap_err();
        assert!(e.contains("bem_file"), "{e}");
        assert_eq!(p, Params::defaults("s.h5"));
        p.set_real(Param::WaveDirection, 30.0).unwrap();
        assert_eq!(p.get_real(Param::WaveDirection).unwrap(), 30.0);
    }

    /// Members parse with their defaults; every malformed record is refused naming the record
    /// and the expected form; drag entries are canonical (a zero removes one).
    #[test]
    fn test_params_viscous() {
        let m =
            parse_members("1 0 0 -5  0 0 -20  10 0.8 ; # none\n2, 0,0,0, 1,0,0, 2, 1, 4.8, 0, 0.5")
                .unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(
            (m[0].body, m[0].axial_cd, m[0].strip_length),
            (0, [0.0; 2], 1.0)
        );
        assert_eq!(
            (m[1].body, m[1].ends[1], m[1].axial_cd, m[1].strip_length),
            (1, [1.0, 0.0, 0.0], [4.8, 0.0], 0.5)
        );
        for (bad, what) in [
            ("1 0 0 0 0 0 1 2", "8 numbers"),
            ("1 0 0 0 0 0 1 2 1 3", "10 numbers"),
            ("0 0 0 0 0 0 1 2 1", "1-based"),
            ("1 0 0 0 0 0 0 2 1", "coincide"),
            ("1 0 0 0 0 0 1 -2 1", "D > 0"),
            ("1 0 0 0 0 0 1 x 1", "\"x\" is not a number"),
            ("1 0 0 0 0 0 1 2 nan", "not finite"),
        ] {
            let e = parse_members(&format!("1 0 0 0 0 0 1 2 1; {bad}")).unwrap_err();
            assert!(
                e.contains("viscous.members record 2") && e.contains(what),
                "{bad}: {e}"
            );
        }
        assert_eq!(parse_members(&format_members(&m)).unwrap(), m, "round trip");
        let mut p = Params::defaults("s.h5");
        let e = p.set_string(Param::ViscousMembers, "1 2").unwrap_err();
        assert!(e.contains("expected 'body x1"), "{e}");
        assert_eq!(p.members, "");
        assert!(p
            .set_integer(Param::ViscousStretching, 3)
            .unwrap_err()
            .contains("viscous.stretching = 3"));
        p.set_quadratic_drag(0, 0, 0, 9.2e5).unwrap();
        assert_ne!(p, Params::defaults("s.h5"));
        p.set_quadratic_drag(0, 0, 0, 0.0).unwrap();
        assert_eq!(p, Params::defaults("s.h5"));
        p.set_quadratic_drag(1, 2, 2, 2.3e6).unwrap();
        p.set_string(Param::ViscousMembers, "1 0 0 -5 0 0 -20 10 0.8")
            .unwrap();
        let refs = [[0.0, 0.0, -2.0], [10.0, 0.0, -14.4]];
        let o = p.model_options(&refs).unwrap();
        assert_eq!(o.quadratic_drag[0], None);
        assert_eq!(o.quadratic_drag[1].unwrap().matrix[2][2], 2.3e6);
        assert_eq!(o.quadratic_drag[1].unwrap().point, None);
        assert!(o.quadratic_drag[1].unwrap().relative);
        p.set_quadratic_drag_relative(1, false);
        assert!(
            !p.model_options(&refs).unwrap().quadratic_drag[1]
                .unwrap()
                .relative
        );
        p.set_quadratic_drag_point(1, 2, 0.0).unwrap();
        assert_eq!(
            p.model_options(&refs).unwrap().quadratic_drag[1]
                .unwrap()
                .point,
            Some([10.0, 0.0, 0.0])
        );
        assert_eq!(o.members.len(), 1);
        p.set_string(Param::ViscousMembers, "3 0 0 -5 0 0 -20 10 0.8")
            .unwrap();
        let e = p.model_options(&refs).unwrap_err();
        assert!(
            e.contains("body 3 is out of range: this FMU has 2 bodies"),
            "{e}"
        );
    }

    /// Both record formats of the reference data (`t eta`, `t : eta`), headers, and a bad line.
    #[test]
    fn test_params_read_elevation() {
        let d = std::env::temp_dir().join(format!("hydrofmu_elev_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("e.txt");
        std::fs::write(&f, "time eta\n0 : 0\n0.5 : 0.25\n# c\n1.0 0.5\n").unwrap();
        let (t, e) = read_elevation(&f).unwrap();
        assert_eq!(t, vec![0.0, 0.5, 1.0]);
        assert_eq!(e, vec![0.0, 0.25, 0.5]);
        std::fs::write(&f, "0 0\n1 x\n").unwrap();
        let err = read_elevation(&f).unwrap_err();
        assert!(err.contains("line 2"), "{err}");
        std::fs::remove_dir_all(&d).ok();
    }
}
