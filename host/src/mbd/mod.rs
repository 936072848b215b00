//! Multibody core: rigid bodies on R³ × SO(3), joints as holonomic constraints, PTOs and linear
//! springs/dampers, hydrodynamic coupling with the full A∞ in the mass matrix, and a
//! generalized-α (HHT-α as the special case α_m = 0) integrator on the index-3 DAE with Newton
//! iterations (paper eqs. 6–7):
//!
//!   (M + A∞) q̈ + Φ_qᵀ λ = Q + F_h,   Φ(q) = 0.
//!
//! Systems whose joints lock every rotation (bodies on prismatic joints: the heaving sphere,
//! RM3) step in joint coordinates instead, a k × k solve with the multipliers recovered after
//! convergence ([`reduced`]); the same equations, so the same results to round-off.
//!
//! The assembly runs over dof owners ([`owner::DofOwner`]: rigid bodies, finite-element
//! meshes) and contributors — loads ([`load::Load`]: the hydrodynamics, PTOs, springs) and
//! joints between attachments ([`joint::Attachment`]) — that write into one sink scaled by the
//! integrator's factors ([`owner::Krm`]); the sparse structure is fixed at set-up. The element
//! loops of a mesh's residual share a Newton iterate with a second core ([`worker`]).

pub mod body;
pub mod error;
pub mod integrator;
pub mod joint;
pub mod linsolve;
pub mod load;
pub mod modal;
pub mod owner;
pub mod pto;
pub mod reduced;
pub mod rotation;
pub mod spring;
pub mod system;
pub mod worker;

pub use body::{Harmonic, Pose, Prescribed, RigidBody, Track, Twist};
pub use error::SolverError;
pub use integrator::GeneralizedAlpha;
pub use joint::{Attachment, Drive, Joint, JointType};
pub use load::Load;
pub use pto::{Pto, PtoLaw, PtoLoad};
pub use system::{Linearization, StaticOptions, StaticReport, StepReport, System};
