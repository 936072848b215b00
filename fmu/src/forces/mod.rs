//! The hydrodynamic forces, one file each. Every force works on flat 6N vectors in global dof
//! order (6·body + dof, 0-based) and writes into caller-owned buffers: no allocation per step.

pub mod excitation;
pub mod hydrostatics;
pub mod radiation;
pub mod state_space;
pub mod viscous;

pub use excitation::{Excitation, ExcitationError};
pub use hydrostatics::Hydrostatics;
pub use radiation::{Radiation, RadiationError, RadiationHistory, RadiationOptions};
