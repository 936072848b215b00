//! The hydrodynamic loads on a beam in the water (a spar, a monopile, the submerged part of a
//! tower or a tendon) as one load of the system: buoyancy ([`super::buoyancy`]) and Morison
//! drag, fluid inertia and added mass ([`super::morison`]) per unit length, on the part below the
//! instantaneous free surface.
//!
//! Along element k the loads act on its chord, interpolated linearly between its nodes (the
//! corotational element's own frame; its small deflections from the chord are left out of the
//! loads): x(ξ) = (1 − ξ) x₁ + ξ x₂, ẋ(ξ) likewise, tangent t = (x₂ − x₁)/|x₂ − x₁|, ξ ∈ [0, 1]
//! over the reference length l. Nodal forces on the translations only, with Nᵢ = (1 − ξ, ξ),
//!
//! ```text
//! Qᵢ = ∫₀ˡ Nᵢ f dx,   R/Mᵢⱼ = ∫₀ˡ Nᵢ Nⱼ (−∂f/∂ẋ, −∂f/∂ẍ) dx   (3 × 3 blocks),
//! ```
//!
//! by the 5-point Gauss rule (the nodal moments of a distributed load, f l²/12 on a uniform
//! element, are left out: they vanish as the mesh is refined). The diameter is the element's
//! (its section at the mid-point).

use super::ancf_cable::GAUSS5;
use super::morison::{MorisonCoefficients, MorisonForce};
use super::water::Water;
use crate::mbd::error::SolverError;
use crate::mbd::load::Load;
use crate::mbd::owner::{Krm, Pattern, Sink, View};
use std::sync::Arc;

/// Buoyancy and Morison loads on beam `beam` (module docs).
pub struct BeamLoads {
    /// The beam (index into the system's beams).
    pub beam: usize,
    /// The water.
    pub water: Arc<Water>,
    /// Hydrodynamic (volume-equivalent) diameter of each element (m).
    pub diameters: Vec<f64>,
    /// Morison coefficients.
    pub morison: MorisonCoefficients,
    /// The Morison evaluation at each Gauss point (element after element), `None` above the
    /// surface.
    points: Vec<Option<MorisonForce>>,
}

impl BeamLoads {
    /// The loads on beam `beam` with element diameters `diameters`.
    pub fn new(
        beam: usize,
        water: Arc<Water>,
        diameters: Vec<f64>,
        morison: MorisonCoefficients,
    ) -> BeamLoads {
        BeamLoads {
            beam,
            water,
            diameters,
            morison,
            points: Vec::new(),
        }
    }
}

/// Element k's nodes (x₁, x₂) and node translation velocities.
fn chord(view: &View, beam: usize, k: usize) -> ([[f64; 3]; 2], [[f64; 3]; 2]) {
    let b = &view.beams[beam];
    let x = [b.x[k], b.x[k + 1]].map(|p| [p.x, p.y, p.z]);
    let v = [0, 1].map(|i| [b.v[6 * (k + i)], b.v[6 * (k + i) + 1], b.v[6 * (k + i) + 2]]);
    (x, v)
}

fn lerp(a: &[f64; 3], b: &[f64; 3], xi: f64) -> [f64; 3] {
    [
        a[0] + xi * (b[0] - a[0]),
        a[1] + xi * (b[1] - a[1]),
        a[2] + xi * (b[2] - a[2]),
    ]
}

impl Load for BeamLoads {
    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        let b = &view.beams[self.beam];
        let o = view.layout.beam(self.beam);
        let (rho, g) = (self.water.rho, view.gravity);
        let n_el = b.elements.len();
        self.points.clear();
        self.points.resize(n_el * GAUSS5.len(), None);
        for k in 0..n_el {
            let l = b.elements[k].l0;
            let d = self.diameters[k];
            let (x, v) = chord(view, self.beam, k);
            let dx = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]];
            let len = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt();
            let tan = [dx[0] / len, dx[1] / len, dx[2] / len];
            for (gi, &(xi, w)) in GAUSS5.iter().enumerate() {
                let r = lerp(&x[0], &x[1], xi);
                let eta = self.water.elevation(r[0], r[1], t, view.statics);
                if r[2] >= eta {
                    continue;
                }
                let mut f = [
                    0.0,
                    0.0,
                    super::buoyancy::buoyancy_per_length(rho, g, d, eta - r[2]),
                ];
                if self.morison != MorisonCoefficients::default() {
                    let kin = self.water.kinematics(r, t, view.statics);
                    let mp = self.morison.force(
                        rho,
                        d,
                        tan,
                        lerp(&v[0], &v[1], xi),
                        kin.velocity,
                        kin.acceleration,
                    );
                    for a in 0..3 {
                        f[a] += mp.force[a];
                    }
                    self.points[k * GAUSS5.len() + gi] = Some(mp);
                }
                let wl = w * l;
                for (node, nv) in [(0, 1.0 - xi), (1, xi)] {
                    for a in 0..3 {
                        q[o + 6 * (k + node) + a] += wl * nv * f[a];
                    }
                }
            }
        }
        Ok(())
    }

    fn subtract_inertia(&self, view: &View, acc: &[f64], rhs: &mut [f64]) {
        if self.morison.can == 0.0 && self.morison.cat == 0.0 {
            return;
        }
        let b = &view.beams[self.beam];
        let o = view.layout.beam(self.beam);
        for k in 0..b.elements.len().min(self.points.len() / GAUSS5.len()) {
            let (l, d) = (b.elements[k].l0, self.diameters[k]);
            let base = o + 6 * k;
            let a1 = [acc[base], acc[base + 1], acc[base + 2]];
            let a2 = [acc[base + 6], acc[base + 7], acc[base + 8]];
            for (gi, &(xi, w)) in GAUSS5.iter().enumerate() {
                let Some(mp) = &self.points[k * GAUSS5.len() + gi] else {
                    continue;
                };
                let ma = self.morison.added_mass_times(
                    self.water.rho,
                    d,
                    mp.tangent,
                    lerp(&a1, &a2, xi),
                );
                for (node, nv) in [(0, 1.0 - xi), (1, xi)] {
                    for a in 0..3 {
                        rhs[base + 6 * node + a] -= w * l * nv * ma[a];
                    }
                }
            }
        }
    }

    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let b = &view.beams[self.beam];
        let o = view.layout.beam(self.beam);
        for k in 0..b.elements.len().min(self.points.len() / GAUSS5.len()) {
            let (l, d) = (b.elements[k].l0, self.diameters[k]);
            let mut block = [0.0; 144];
            let mut any = false;
            for (gi, &(xi, w)) in GAUSS5.iter().enumerate() {
                let Some(mp) = &self.points[k * GAUSS5.len() + gi] else {
                    continue;
                };
                any = true;
                let (rm, mm) = self.morison.jacobians(self.water.rho, d, mp);
                let nv = [1.0 - xi, xi];
                for i in 0..2 {
                    for j in 0..2 {
                        let nij = w * l * nv[i] * nv[j];
                        for a in 0..3 {
                            for c in 0..3 {
                                block[(6 * i + a) * 12 + 6 * j + c] +=
                                    nij * (f.r * rm[a][c] + f.m * mm[a][c]);
                            }
                        }
                    }
                }
            }
            if any {
                sink.add_block(o + 6 * k, o + 6 * k, 12, 12, &block, 12, 1.0);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        let o = view.layout.beam(self.beam);
        for k in 0..view.beams[self.beam].elements.len() {
            out.block(o + 6 * k..o + 6 * k + 12, o + 6 * k..o + 6 * k + 12);
        }
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
