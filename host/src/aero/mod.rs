//! Rotor aerodynamics: blade-element momentum on the sections of a rotor.
//!
//! - [`polar`]: an airfoil's C_l, C_d, C_m against the angle of attack;
//! - [`aerodyn_files`]: readers of AeroDyn v15 airfoil, blade and main files;
//! - [`losses`]: Prandtl's tip and hub losses;
//! - [`induction`]: the axial and tangential induction at an inflow angle (momentum, Buhl's
//!   high-induction correction, the propeller brake);
//! - [`root`]: Brent's bracketed root finder;
//! - [`bem`]: one section's BEM solution by Ning's guaranteed-convergence residual;
//! - [`skew`]: Pitt & Peters' skewed-wake correction;
//! - [`rotor`]: a rotor's steady performance (thrust, torque, power and their coefficients) in
//!   sheared steady wind, with cone and shaft tilt;
//! - [`blade_file`]: the project's own blade and airfoil files (CSV);
//! - [`wind`]: the free wind of a run (steady or steps, power-law shear);
//! - [`rotor_load`]: the loads of a rigid rotor at its current pose and velocity;
//! - [`blade_load`]: the loads of flexible blades (beams) on the nodes.

pub mod aerodyn_files;
pub mod bem;
pub mod blade_file;
pub mod blade_load;
pub mod induction;
pub mod losses;
pub mod polar;
pub mod root;
pub mod rotor;
pub mod rotor_load;
pub mod skew;
pub mod wind;

pub use bem::{BemOptions, Section, SectionSolution};
pub use blade_load::{FlexibleRotorAero, StationDamping};
pub use polar::Polar;
pub use rotor::{BladeStation, Performance, Rotor, SteadyWind};
pub use rotor_load::{RigidRotorAero, RotorLoads};
pub use wind::{Wind, WindHistory};

/// Runs `jobs` (a rotor's blades) on two cores: the first on a scoped thread of its own, the
/// others on the calling thread; one job alone runs here.
pub(crate) fn on_two_threads<F: FnOnce() + Send>(jobs: impl Iterator<Item = F>) {
    std::thread::scope(|s| {
        let mut jobs = jobs.peekable();
        if let Some(first) = jobs.next() {
            if jobs.peek().is_some() {
                s.spawn(first);
            } else {
                first();
            }
        }
        jobs.for_each(|j| j());
    });
}
