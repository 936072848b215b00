//! The byte format of a serialized FMU state (`fmi2SerializeFMUstate`), little-endian:
//!
//! ```text
//! offset  size  field
//! 0       8     magic "HFMUSTAT"
//! 8       4     format version (u32) = 3
//! 12      8     total size in bytes, this header and the checksum included (u64)
//! 20      4+g   GUID: length (u32) and UTF-8 bytes
//! …             lifecycle (u8), time, start time (f64), stop time (u8 flag + f64),
//!               parameters (wave.type i32, height, period, Hs, Tp f64, spectrum i32, gamma f64,
//!               seed i32, n_frequencies i32, direction, ramp f64, added_mass_in_force u8,
//!               bem_file and wave.elevation_file as u32 length + UTF-8, radiation.method i32,
//!               viscous.stretching i32, viscous.members (u32 length + UTF-8), the nonzero
//!               quadratic drag entries (u32 count; each body u32, row u8, col u8, value f64),
//!               the quadratic drag point coordinates set (u32 count; body u32, k u8, f64),
//!               the bodies whose drag ignores the water (u32 count; body u32 each)),
//!               positions, velocities, accelerations (u32 count + f64 each),
//!               radiation history (u8 flag; then n, M (u64), Δ (f64), n·M f64 ring,
//!               newest grid index (u8 flag + i64), last commit time (f64), its n velocities,
//!               committed-once (u8), state-space mode states (u64 count + f64 each))
//! size−8  8     FNV-1a 64 checksum of all preceding bytes
//! ```
//!
//! Deserialization checks, in this order, and names what failed: length, magic, version, total
//! size, checksum, GUID, then every field (lengths against this FMU's 6N, finiteness, codes,
//! parameters through the same setters and bounds as fmi2Set*), that nothing is left over, and
//! the consistency of the whole ([`FmuState::check`]: start ≤ time ≤ stop time, the last commit
//! not after the time, a history only in a stepped lifecycle state). Garbage, and a crafted
//! state with a valid checksum, is rejected with a message, never a crash.

use super::instance::Lifecycle;
use super::params::Params;
use super::state::{FmuState, STATE_MAGIC};
use crate::forces::RadiationHistory;

/// The first 8 bytes of every serialized state.
pub const MAGIC: &[u8; 8] = b"HFMUSTAT";
/// 2: adds `radiation.method` and the state-space mode states; 3: the viscous parameters
/// (older versions are refused; their FMUs have another GUID anyway).
pub const VERSION: u32 = 3;
const HEADER: usize = 8 + 4 + 8;

fn fnv64(b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &x in b {
        h ^= x as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

struct W(Vec<u8>);

impl W {
    fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn i32(&mut self, x: i32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn i64(&mut self, x: i64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u32(v.len() as u32);
        for &x in v {
            self.f64(x);
        }
    }
}

/// The serialized bytes of `s`.
pub fn to_bytes(s: &FmuState) -> Vec<u8> {
    let mut w = W(Vec::with_capacity(
        256 + s.history.as_ref().map_or(0, |h| 8 * h.hist.len()),
    ));
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.u64(0); // total size, patched below
    w.str(&s.guid);
    w.u8(s.lifecycle.code());
    w.f64(s.time);
    w.f64(s.start_time);
    w.u8(s.stop_time.is_some() as u8);
    w.f64(s.stop_time.unwrap_or(0.0));
    let p = &s.params;
    w.i32(p.wave_type);
    w.f64(p.height);
    w.f64(p.period);
    w.f64(p.hs);
    w.f64(p.tp);
    w.i32(p.spectrum);
    w.f64(p.gamma);
    w.i32(p.seed);
    w.i32(p.n_frequencies);
    w.f64(p.direction_deg);
    w.f64(p.ramp);
    w.u8(p.added_mass_in_force as u8);
    w.str(&p.bem_file);
    w.str(&p.elevation_file);
    w.i32(p.radiation_method);
    w.i32(p.stretching);
    w.str(&p.members);
    w.u32(p.quadratic_drag.len() as u32);
    for (&(b, r, c), &x) in &p.quadratic_drag {
        w.u32(b as u32);
        w.u8(r as u8);
        w.u8(c as u8);
        w.f64(x);
    }
    w.u32(p.quadratic_drag_point.len() as u32);
    for (&(b, k), &x) in &p.quadratic_drag_point {
        w.u32(b as u32);
        w.u8(k as u8);
        w.f64(x);
    }
    w.u32(p.quadratic_drag_absolute.len() as u32);
    for &b in &p.quadratic_drag_absolute {
        w.u32(b as u32);
    }
    w.f64s(&s.q);
    w.f64s(&s.v);
    w.f64s(&s.a);
    match &s.history {
        None => w.u8(0),
        Some(h) => {
            w.u8(1);
            w.u64(h.n as u64);
            w.u64(h.m as u64);
            w.f64(h.dt);
            for &x in &h.hist {
                w.f64(x);
            }
            w.u8(h.last_grid.is_some() as u8);
            w.i64(h.last_grid.unwrap_or(0));
            w.f64(h.t_c);
            for &x in &h.v_c {
                w.f64(x);
            }
            w.u8(h.committed_once as u8);
            w.u64(h.state_space.len() as u64);
            for &x in &h.state_space {
                w.f64(x);
            }
        }
    }
    let total = (w.0.len() + 8) as u64;
    w.0[12..20].copy_from_slice(&total.to_le_bytes());
    let c = fnv64(&w.0);
    w.u64(c);
    w.0
}

struct R<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> R<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.b.len() - self.pos < n {
            return Err(format!(
                "serialized FMU state is truncated: {what} needs {n} bytes at offset {}, {} left",
                self.pos,
                self.b.len() - self.pos
            ));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }
    fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!(
                "serialized FMU state: {what} flag is {x}, expected 0 or 1"
            )),
        }
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }
    fn i64(&mut self, what: &str) -> Result<i64, String> {
        Ok(i64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn finite(&mut self, what: &str) -> Result<f64, String> {
        let x = self.f64(what)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("serialized FMU state: {what} = {x} is not finite"))
        }
    }
    fn str(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec())
            .map_err(|_| format!("serialized FMU state: {what} is not UTF-8"))
    }
    fn f64s(&mut self, what: &str, want: usize) -> Result<Vec<f64>, String> {
        let n = self.u32(what)? as usize;
        if n != want {
            return Err(format!(
                "serialized FMU state: {what} has {n} values, this FMU has {want}"
            ));
        }
        (0..n).map(|_| self.finite(what)).collect()
    }
}

/// Checks the header (length, magic, version, total size) and the checksum of `b`.
fn check_header(b: &[u8]) -> Result<(), String> {
    if b.len() < HEADER + 8 {
        return Err(format!(
            "serialized FMU state of {} bytes is too short to be one (a HydroFMU state starts \
             with a {HEADER}-byte header)",
            b.len()
        ));
    }
    if &b[..8] != MAGIC {
        return Err(format!(
            "not a HydroFMU FMU state: magic number {:02x?} is not {:?}",
            &b[..8],
            std::str::from_utf8(MAGIC).unwrap()
        ));
    }
    let version = u32::from_le_bytes(b[8..12].try_into().unwrap());
    if version != VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}; this binary reads version \
             {VERSION}"
        ));
    }
    let total = u64::from_le_bytes(b[12..20].try_into().unwrap());
    if total != b.len() as u64 {
        return Err(format!(
            "serialized FMU state says it is {total} bytes long, but {} bytes were given",
            b.len()
        ));
    }
    let body = &b[..b.len() - 8];
    let stored = u64::from_le_bytes(b[b.len() - 8..].try_into().unwrap());
    if fnv64(body) != stored {
        return Err("serialized FMU state is corrupt: checksum mismatch".into());
    }
    Ok(())
}

/// Parses bytes written by [`to_bytes`] for an FMU with GUID `guid` and `n_dof` = 6N dof.
pub fn from_bytes(b: &[u8], guid: &str, n_dof: usize) -> Result<FmuState, String> {
    check_header(b)?;
    let body = &b[..b.len() - 8];
    let mut r = R {
        b: body,
        pos: HEADER,
    };
    let g = r.str("GUID")?;
    if g != guid {
        return Err(format!(
            "serialized FMU state belongs to an FMU with GUID {g}, this FMU has GUID {guid}"
        ));
    }
    let lc = r.u8("lifecycle")?;
    let lifecycle = Lifecycle::from_code(lc)
        .ok_or_else(|| format!("serialized FMU state: lifecycle code {lc} is unknown"))?;
    let time = r.finite("time")?;
    let start_time = r.finite("start time")?;
    let has_stop = r.flag("stop time")?;
    let stop = r.f64("stop time")?;
    let stop_time = if has_stop {
        if !stop.is_finite() {
            return Err(format!(
                "serialized FMU state: stop time = {stop} is not finite"
            ));
        }
        Some(stop)
    } else {
        None
    };
    let mut p = Params::defaults("x");
    read_scalar_params(&mut r, &mut p)?;
    read_drag_params(&mut r, &mut p, n_dof)?;
    let q = r.f64s("positions", n_dof)?;
    let v = r.f64s("velocities", n_dof)?;
    let a = r.f64s("accelerations", n_dof)?;
    let history = if r.flag("radiation history")? {
        Some(read_history(&mut r, n_dof, body.len(), b.len())?)
    } else {
        None
    };
    if r.pos != body.len() {
        return Err(format!(
            "serialized FMU state has {} unexpected trailing bytes",
            body.len() - r.pos
        ));
    }
    let state = FmuState {
        magic: STATE_MAGIC,
        guid: g,
        lifecycle,
        start_time,
        stop_time,
        time,
        params: p,
        q,
        v,
        a,
        history,
    };
    state
        .check()
        .map_err(|e| format!("serialized FMU state: {e}"))?;
    Ok(state)
}

/// Reads the scalar parameters (wave.*, added_mass_in_force, bem_file, wave.elevation_file,
/// radiation.method, viscous.stretching, viscous.members) into `p`, in the format's order.
fn read_scalar_params(r: &mut R, p: &mut Params) -> Result<(), String> {
    use model_description::Param as P;
    let name = |x: P| x.name();
    let wave_type = r.i32(name(P::WaveType))?;
    p.set_integer(P::WaveType, wave_type)?;
    for q in [P::WaveHeight, P::WavePeriod, P::WaveHs, P::WaveTp] {
        let x = r.f64(q.name())?;
        p.set_real(q, x)?;
    }
    let sp = r.i32(name(P::WaveSpectrum))?;
    p.set_integer(P::WaveSpectrum, sp)?;
    let gamma = r.f64(name(P::WaveGamma))?;
    p.set_real(P::WaveGamma, gamma)?;
    let seed = r.i32(name(P::WaveSeed))?;
    p.set_integer(P::WaveSeed, seed)?;
    let nf = r.i32(name(P::WaveNFrequencies))?;
    p.set_integer(P::WaveNFrequencies, nf)?;
    let dir = r.f64(name(P::WaveDirection))?;
    p.set_real(P::WaveDirection, dir)?;
    let ramp = r.f64(name(P::WaveRamp))?;
    p.set_real(P::WaveRamp, ramp)?;
    let amif = r.flag(name(P::AddedMassInForce))?;
    p.set_boolean(P::AddedMassInForce, amif)?;
    let bf = r.str(name(P::BemFile))?;
    p.set_string(P::BemFile, &bf)?;
    let ef = r.str(name(P::WaveElevationFile))?;
    p.set_string(P::WaveElevationFile, &ef)?;
    let rm = r.i32(name(P::RadiationMethod))?;
    p.set_integer(P::RadiationMethod, rm)?;
    let st = r.i32(name(P::ViscousStretching))?;
    p.set_integer(P::ViscousStretching, st)?;
    let members = r.str(name(P::ViscousMembers))?;
    p.set_string(P::ViscousMembers, &members)?;
    Ok(())
}

/// Reads the quadratic drag entries, drag point coordinates and the bodies whose drag ignores
/// the water into `p`, each list checked against the `n_dof / 6` bodies of this FMU.
fn read_drag_params(r: &mut R, p: &mut Params, n_dof: usize) -> Result<(), String> {
    let n_drag = r.u32("quadratic drag entry count")? as usize;
    if n_drag > 36 * (n_dof / 6) {
        return Err(format!(
            "serialized FMU state: {n_drag} quadratic drag entries, this FMU has at most {}",
            36 * (n_dof / 6)
        ));
    }
    for _ in 0..n_drag {
        let (b, row, col) = (
            r.u32("quadratic drag body")? as usize,
            r.u8("quadratic drag row")? as usize,
            r.u8("quadratic drag column")? as usize,
        );
        if b >= n_dof / 6 || row >= 6 || col >= 6 {
            return Err(format!(
                "serialized FMU state: quadratic drag entry body {} [{},{}] is out of range \
                 for {} bodies",
                b + 1,
                row + 1,
                col + 1,
                n_dof / 6
            ));
        }
        let x = r.finite("quadratic drag value")?;
        p.set_quadratic_drag(b, row, col, x)?;
    }
    let n_point = r.u32("quadratic drag point count")? as usize;
    if n_point > 3 * (n_dof / 6) {
        return Err(format!(
            "serialized FMU state: {n_point} quadratic drag point coordinates, this FMU has at \
             most {}",
            3 * (n_dof / 6)
        ));
    }
    for _ in 0..n_point {
        let (b, k) = (
            r.u32("quadratic drag point body")? as usize,
            r.u8("quadratic drag point coordinate")? as usize,
        );
        if b >= n_dof / 6 || k >= 3 {
            return Err(format!(
                "serialized FMU state: quadratic drag point body {} [{}] is out of range for {} \
                 bodies",
                b + 1,
                k + 1,
                n_dof / 6
            ));
        }
        let x = r.finite("quadratic drag point value")?;
        p.set_quadratic_drag_point(b, k, x)?;
    }
    let n_abs = r.u32("quadratic drag relative-flag count")? as usize;
    if n_abs > n_dof / 6 {
        return Err(format!(
            "serialized FMU state: {n_abs} quadratic drag relative flags, this FMU has {} bodies",
            n_dof / 6
        ));
    }
    for _ in 0..n_abs {
        let b = r.u32("quadratic drag relative-flag body")? as usize;
        if b >= n_dof / 6 {
            return Err(format!(
                "serialized FMU state: quadratic drag relative flag of body {} is out of range \
                 for {} bodies",
                b + 1,
                n_dof / 6
            ));
        }
        p.set_quadratic_drag_relative(b, false);
    }
    Ok(())
}

/// Reads a radiation history (after its presence flag) for `n_dof` dof; `body_len` (bytes
/// before the checksum) bounds the announced sizes, `total_len` (the whole state) is named in
/// the messages.
fn read_history(
    r: &mut R,
    n_dof: usize,
    body_len: usize,
    total_len: usize,
) -> Result<RadiationHistory, String> {
    let n = r.u64("history dof count")? as usize;
    let m = r.u64("history length")? as usize;
    if n != n_dof {
        return Err(format!(
            "serialized FMU state: radiation history has {n} dof, this FMU has {n_dof}"
        ));
    }
    if m == 0
        || m.checked_mul(n)
            .is_none_or(|nm| nm.saturating_mul(8) > body_len)
    {
        return Err(format!(
            "serialized FMU state: radiation history length {m} is impossible for a state of \
             {total_len} bytes"
        ));
    }
    let dt = r.finite("history step")?;
    let hist = (0..n * m)
        .map(|_| r.finite("history sample"))
        .collect::<Result<Vec<_>, _>>()?;
    let has_lg = r.flag("history grid index")?;
    let lg = r.i64("history grid index")?;
    let t_c = r.f64("last commit time")?;
    let v_c = (0..n)
        .map(|_| r.finite("last committed velocity"))
        .collect::<Result<Vec<_>, _>>()?;
    let committed_once = r.flag("committed")?;
    let ns = r.u64("state-space mode count")? as usize;
    if ns.saturating_mul(8) > body_len {
        return Err(format!(
            "serialized FMU state: {ns} state-space values are impossible for a state of \
             {total_len} bytes"
        ));
    }
    let state_space = (0..ns)
        .map(|_| r.finite("state-space mode state"))
        .collect::<Result<Vec<_>, _>>()?;
    if t_c.is_nan() || (committed_once && !t_c.is_finite()) {
        return Err(format!(
            "serialized FMU state: last commit time {t_c} is invalid"
        ));
    }
    Ok(RadiationHistory {
        n,
        m,
        dt,
        hist,
        last_grid: has_lg.then_some(lg),
        t_c,
        v_c,
        committed_once,
        state_space,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> FmuState {
        FmuState {
            magic: STATE_MAGIC,
            guid: "{g}".into(),
            lifecycle: Lifecycle::StepComplete,
            start_time: 0.0,
            stop_time: Some(10.0),
            time: 1.25,
            params: Params::defaults("s.h5"),
            q: vec![0.5; 6],
            v: vec![-0.1; 6],
            a: vec![0.0; 6],
            history: Some(RadiationHistory {
                n: 6,
                m: 3,
                dt: 0.015,
                hist: (0..18).map(|i| i as f64).collect(),
                last_grid: Some(83),
                t_c: 1.25,
                v_c: vec![0.3; 6],
                committed_once: true,
                state_space: vec![0.5, -0.25],
            }),
        }
    }

    /// Round trip is exact; every corruption is rejected with a message naming what failed.
    #[test]
    fn test_serialize_round_trip_and_rejections() {
        let s = state();
        let b = to_bytes(&s);
        assert_eq!(from_bytes(&b, "{g}", 6).unwrap(), s);
        let mut none = s.clone();
        none.history = None;
        none.stop_time = None;
        assert_eq!(from_bytes(&to_bytes(&none), "{g}", 6).unwrap(), none);
        // the viscous parameters travel with the state
        let mut drag = s.clone();
        drag.params.set_quadratic_drag(0, 4, 4, 2.5e9).unwrap();
        drag.params.set_quadratic_drag_point(0, 2, 0.0).unwrap();
        drag.params.set_quadratic_drag_relative(0, false);
        drag.params
            .set_string(
                model_description::Param::ViscousMembers,
                "1 0 0 -5 0 0 -20 10 0.8",
            )
            .unwrap();
        drag.params
            .set_integer(model_description::Param::ViscousStretching, 2)
            .unwrap();
        assert_eq!(from_bytes(&to_bytes(&drag), "{g}", 6).unwrap(), drag);

        let err = |b: &[u8], guid: &str| from_bytes(b, guid, 6).unwrap_err();
        assert!(err(&b[..10], "{g}").contains("too short"));
        let mut m = b.clone();
        m[0] = b'X';
        assert!(err(&m, "{g}").contains("magic"));
        let mut m = b.clone();
        m[8] = 9;
        assert!(err(&m, "{g}").contains("version 9"));
        assert!(err(&b[..b.len() - 1], "{g}").contains("bytes long"));
        let mut m = b.clone();
        let k = m.len() - 30;
        m[k] ^= 1;
        assert!(err(&m, "{g}").contains("checksum"));
        assert!(err(&b, "{other}").contains("GUID"));
        assert!(from_bytes(&b, "{g}", 12)
            .unwrap_err()
            .contains("positions has 6 values, this FMU has 12"));
        let garbage: Vec<u8> = (0..1000u32)
            .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
            .collect();
        assert!(err(&garbage, "{g}").contains("magic"));
    }
}
