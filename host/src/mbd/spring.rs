//! A body's extra linear damping and stiffness (`[[bodies]] linear_damping`,
//! `linear_stiffness`): viscous damping, a linearized mooring,
//!
//!   F = −C V − K (q − q_eq),
//!
//! with V the world-frame twist and q − q_eq the displacement from equilibrium (x, y, z, Cardan
//! angles), both about the CG. Its Jacobian is R = C, K = K (the small-angle Jacobian of the
//! angles, as the hydrostatics).

use super::error::SolverError;
use super::load::Load;
use super::owner::{Krm, Pattern, Sink, View};

/// The linear spring-damper of body `body` (module docs).
pub struct BodySpring {
    /// The body (index into the system's bodies).
    pub body: usize,
    /// C (6×6), `None` = 0.
    pub damping: Option<[[f64; 6]; 6]>,
    /// K (6×6), `None` = 0.
    pub stiffness: Option<[[f64; 6]; 6]>,
}

impl BodySpring {
    /// F = −C V − K (q − q_eq) on body `b` (module docs), about its CG, world frame.
    pub fn force(&self, b: &super::body::RigidBody) -> [f64; 6] {
        let disp = if self.stiffness.is_some() {
            b.displacement()
        } else {
            [0.0; 6]
        };
        let vel = b.twist.to_array();
        std::array::from_fn(|r| {
            let mut f = 0.0;
            if let Some(c) = &self.damping {
                f -= (0..6).map(|c2| c[r][c2] * vel[c2]).sum::<f64>();
            }
            if let Some(k) = &self.stiffness {
                f -= (0..6).map(|c2| k[r][c2] * disp[c2]).sum::<f64>();
            }
            f
        })
    }
}

impl Load for BodySpring {
    fn evaluate(&mut self, view: &View, _t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        let Some(o) = view.layout.body(self.body) else {
            return Ok(());
        };
        let f = self.force(&view.bodies[self.body]);
        for r in 0..6 {
            q[o + r] += f[r];
        }
        Ok(())
    }

    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let Some(o) = view.layout.body(self.body) else {
            return;
        };
        if let Some(cm) = &self.damping {
            sink.add_block(o, o, 6, 6, cm.as_flattened(), 6, f.r);
        }
        if let Some(km) = &self.stiffness {
            sink.add_block(o, o, 6, 6, km.as_flattened(), 6, f.k);
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        if let Some(o) = view.layout.body(self.body) {
            out.block(o..o + 6, o..o + 6);
        }
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
