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

/// Where the blades are split between the cores (one rotor a run).
static BLADES: crate::mbd::worker::Balance = crate::mbd::worker::Balance::new();

/// Runs `jobs` (a rotor's blades) on two cores: the calling thread and the persistent worker
/// ([`crate::mbd::worker`]; a scoped thread cost ≈ 55 µs a call) each take consecutive jobs;
/// one job alone runs here. Each job writes only its own results, so the sharing changes no
/// bit.
pub(crate) fn on_two_threads<F: FnOnce() + Send>(jobs: impl Iterator<Item = F>) {
    let mut jobs: Vec<Option<F>> = jobs.map(Some).collect();
    crate::mbd::worker::split_mut(&mut jobs, 1, &BLADES, |_, part| {
        for job in part.iter_mut() {
            if let Some(j) = job.take() {
                j();
            }
        }
    });
}
