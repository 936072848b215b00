//! The water of a case's lines and of its beams in the water: density, depth, the waves of the
//! hydrodynamics and the wave stretching.

use super::{err, lines, wave_spec};
use crate::case::{Environment, LoadedCase};
use crate::fea::Water;
use crate::mbd::RigidBody;
use hydrofmu::bem::BemData;
use hydrofmu::waves::{Ramp, WaveField, WaveSpec};
use std::sync::Arc;

/// The water, its depth (m) and density (kg/m³) ([`build_water`]).
type WaterParts = (Option<Arc<Water>>, Option<f64>, f64);

/// The water of the lines and of beams in it (`None` when neither is in the water), its depth
/// (m, `None` = infinite; `[environment] water_depth`, else the BEM file's) and density
/// (kg/m³; `[environment] rho`, else the BEM file's, else 1025).
pub(super) fn build_water(
    case: &LoadedCase,
    env: &Environment,
    bem: Option<&BemData>,
    gravity: f64,
) -> Result<WaterParts, String> {
    let c = &case.case;
    // the water of the lines and of beams in it (its waves those of the hydrodynamics)
    let in_water = !c.lines.is_empty()
        || c.beams
            .iter()
            .any(|b| b.stations.iter().any(|st| st.diameter.is_some()));
    let depth = match env.water_depth {
        Some(crate::case::Depth::Value(d)) => Some(d),
        Some(crate::case::Depth::Infinite) => None,
        None => bem.and_then(|b| b.water_depth),
    };
    let rho = env.rho.or(bem.map(|b| b.rho)).unwrap_or(1025.0);
    let mut water = None;
    if in_water {
        let field = match wave_spec(case)? {
            WaveSpec::Still => None,
            spec => Some(Arc::new(
                WaveField::new(spec, Ramp::new(c.waves.ramp.unwrap_or(0.0)), depth, gravity)
                    .map_err(|e| err(case, format!("[waves]: {e}")))?,
            )),
        };
        let stretching = match env.wave_stretching.unwrap_or_default() {
            crate::case::mooring::StretchingName::None => hydrofmu::waves::Stretching::None,
            crate::case::mooring::StretchingName::Vertical => hydrofmu::waves::Stretching::Vertical,
            crate::case::mooring::StretchingName::Wheeler => hydrofmu::waves::Stretching::Wheeler,
        };
        water = Some(Arc::new(Water {
            rho,
            depth,
            waves: field,
            stretching,
        }));
    }
    Ok((water, depth, rho))
}

/// The lines of `[[lines]]` in `water` (in still water when `[environment] lines_in_waves =
/// false`); none without lines or water.
pub(super) fn build_lines_in(
    case: &LoadedCase,
    env: &Environment,
    bodies: &[RigidBody],
    water: &Option<Arc<Water>>,
    (depth, rho, gravity): (Option<f64>, f64, f64),
) -> Result<lines::BuiltLines, String> {
    let c = &case.case;
    // `[environment] lines_in_waves = false`: the lines in still water (MoorDyn's WaterKin = 0)
    let line_water = match water.clone() {
        Some(w) if env.lines_in_waves == Some(false) => Some(Arc::new(Water {
            waves: None,
            ..(*w).clone()
        })),
        w => w,
    };
    let Some(water) = line_water.filter(|_| !c.lines.is_empty()) else {
        return Ok(lines::BuiltLines::default());
    };
    let line_env = lines::LineEnvironment {
        rho,
        gravity,
        depth,
        infinite_on_purpose: matches!(env.water_depth, Some(crate::case::Depth::Infinite)),
        water,
        seabed: c.seabed.clone().unwrap_or_default(),
    };
    lines::build_lines(case, bodies, &line_env)
}
