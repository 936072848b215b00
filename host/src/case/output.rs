//! `[output]`: how often rows and fields are written, and whether plots are drawn.

use serde::Deserialize;

/// `[output]` (extension).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Write every n-th step. Default 1.
    #[serde(default = "default_every")]
    pub every: usize,
    /// Write the PNG plot. Default true.
    #[serde(default = "default_true")]
    pub plot: bool,
    /// Lines: write the node positions and element tensions to the HDF5 file every n-th
    /// output row. Default 10.
    #[serde(default = "default_fields_every")]
    pub fields_every: usize,
    /// Write a checkpoint of the solver state every this many seconds of simulated time
    /// (rounded to whole steps, at least one), to `DIR/<case>.checkpoint`, so that
    /// `hydrofmu run CASE --resume DIR` can continue a run that was stopped or killed
    /// ([`crate::resume`]). Default: none. Simulated, not wall-clock, time: a run and its
    /// resumed continuation write their checkpoints at the same steps, which keeps the two
    /// bit-identical.
    #[serde(default)]
    pub checkpoint_every: Option<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            every: 1,
            plot: true,
            fields_every: default_fields_every(),
            checkpoint_every: None,
        }
    }
}

fn default_every() -> usize {
    1
}
fn default_true() -> bool {
    true
}
/// `true`, for serde defaults of other modules.
pub fn default_true_pub() -> bool {
    true
}
fn default_fields_every() -> usize {
    10
}

/// Checks `[output]`: every, fields_every ≥ 1; checkpoint_every finite and > 0.
pub(super) fn check(o: &OutputSpec) -> Result<(), String> {
    if let Some(s) = o.checkpoint_every {
        if !(s.is_finite() && s > 0.0) {
            return Err(format!(
                "[output] checkpoint_every = {s}: must be a positive number of seconds of \
                 simulated time"
            ));
        }
    }
    if o.every == 0 {
        return Err("[output] every = 0: must be ≥ 1".into());
    }
    if o.fields_every == 0 {
        return Err("[output] fields_every = 0: must be ≥ 1".into());
    }
    Ok(())
}
