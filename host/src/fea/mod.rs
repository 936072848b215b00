//! Finite elements in the same implicit solve as the rigid bodies and A∞: meshes are dof owners
//! ([`crate::mbd::owner::DofOwner`]), their loads are loads ([`crate::mbd::load::Load`]), their
//! ends are joint attachments ([`crate::mbd::joint::Attachment::CableNode`],
//! [`crate::mbd::joint::Attachment::BeamNode`]).
//!
//! - [`ancf_cable`]: the gradient-deficient ANCF cable element (position and slope per node);
//! - [`cable`]: a cable mesh (a mooring line) owning its nodes;
//! - [`corotational_beam`]: the corotational 3-D Euler–Bernoulli beam element (position and
//!   rotation per node), with [`dual`] numbers for its exact deformation gradient;
//! - [`beam`]: a beam mesh (a tower, a blade) owning its nodes;
//! - [`point_mass`]: point masses at either mesh's nodes (clump weights, lumped masses);
//! - [`catenary`]: the closed-form elastic catenary with a grounded part (initial shapes, checks);
//! - [`line_loads`]: the distributed loads on a cable — [`buoyancy`], [`seabed`] contact with
//!   friction, [`morison`] drag, fluid inertia and added mass — in the [`water`] of the case;
//! - [`beam_loads`]: buoyancy and Morison loads on a beam in the water;
//! - [`blade_structure`]: a blade's distributed structure and its beam sections.

pub mod ancf_cable;
pub mod beam;
pub mod beam_loads;
pub mod blade_structure;
pub mod buoyancy;
pub mod cable;
pub mod catenary;
pub mod corotational_beam;
pub mod dual;
pub mod line_loads;
pub mod morison;
pub mod point_mass;
pub mod seabed;
pub mod water;

pub use ancf_cable::{CableSection, StrainMeasure};
pub use beam::Beam;
pub use beam_loads::BeamLoads;
pub use blade_structure::BladeStructure;
pub use cable::Cable;
pub use corotational_beam::{BeamElement, BeamSection};
pub use line_loads::LineLoads;
pub use morison::MorisonCoefficients;
pub use seabed::Seabed;
pub use water::Water;

/// Fewest elements of a mesh's element loop on each core ([`crate::mbd::worker::split_mut`]);
/// a mesh of fewer than twice as many stays on one core. Default 5: ≈ 1.5 µs of a cable's work,
/// well above the hand-over.
pub const PARALLEL_PART: usize = 5;
