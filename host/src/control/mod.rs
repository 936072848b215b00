//! Wind-turbine control: [`discon`], a controller library with the Bladed-style DISCON
//! interface (ROSCO), called in-process once per step.

pub mod discon;

pub use discon::{Demands, Discon, Measurements};
