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
//! The assembly runs over "items that own degrees of freedom" ([`item::DofItem`]); rigid bodies
//! are the first kind, finite elements (beams, mooring lines) plug in the same way.

pub mod body;
pub mod integrator;
pub mod item;
pub mod joint;
pub mod linsolve;
pub mod pto;
pub mod reduced;
pub mod rotation;
pub mod system;

pub use body::{Pose, RigidBody, Twist};
pub use integrator::GeneralizedAlpha;
pub use joint::{Joint, JointType};
pub use pto::{Pto, PtoLaw};
pub use system::{StepReport, System};
