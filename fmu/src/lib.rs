//! # hydrofmu — linear potential-flow hydrodynamics for WECs and floating wind
//!
//! BEM coefficients in (WEC-Sim BEMIO `.h5`, Capytaine NetCDF), forces out:
//! hydrostatics (paper eq. 9), radiation by impulse-response convolution (eqs. 10–11) and wave
//! excitation (regular, irregular from Pierson–Moskowitz / JONSWAP spectra, imported elevation;
//! eqs. 12–18), plus the dense 6N×6N infinite-frequency added-mass matrix for the solver's mass
//! matrix. Equation numbers refer to Ogden et al., "HydroChrono", EWTEC 2023.
//!
//! Layout: [`bem`] reads coefficient files into one dimensional [`bem::BemData`]; [`waves`] holds
//! spectra and wave fields; [`forces`] has one file per force; [`model::HydroModel`] sums them for
//! N bodies. Nothing in those modules knows about FMI; the FMI 2.0 co-simulation C ABI is the thin
//! adapter [`fmi2`].

pub mod bem;
pub mod dot;
pub mod fmi2;
pub mod forces;
pub mod model;
pub mod waves;

pub use bem::{BemData, BemError};
pub use model::{HydroModel, HydroModelOptions};
