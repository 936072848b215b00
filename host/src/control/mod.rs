//! Wind-turbine control: [`discon`], a controller library with the Bladed-style DISCON
//! interface (ROSCO), called in-process once per step; [`generator`], the generator torque on
//! the low-speed shaft; [`discon_input`], a controller input file with some values replaced.

pub mod discon;
pub mod discon_input;
pub mod generator;

pub use discon::{Demands, Discon, Measurements};
pub use generator::{Generator, GeneratorLaw};
