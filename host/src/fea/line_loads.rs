//! The distributed loads on a cable as one load of the system: buoyancy ([`super::buoyancy`];
//! and ρ g V at the nodes of clump weights and buoys with a volume V, below the free surface),
//! seabed contact with friction ([`super::seabed`]) and Morison drag, fluid inertia and added
//! mass ([`super::morison`]), each a force per unit length f(x) at a point of the line, turned
//! into consistent nodal forces and Jacobian blocks with the element's shape functions Sᵢ by the
//! 5-point Gauss rule of the element:
//!
//! ```text
//! Qᵢ = ∫₀ᴸ Sᵢ f dx,   K/R/Mᵢⱼ = ∫₀ᴸ Sᵢ Sⱼ (−∂f/∂r, −∂f/∂ṙ, −∂f/∂r̈) dx   (3 × 3 blocks).
//! ```
//!
//! The water (η, particle kinematics) is the case's wave field; in a static solve it is still.

use super::ancf_cable::GAUSS5;
use super::cable::Cable;
use super::morison::{MorisonCoefficients, MorisonForce};
use super::seabed::Seabed;
use super::water::Water;
use super::PARALLEL_PART;
use crate::mbd::error::SolverError;
use crate::mbd::load::Load;
use crate::mbd::owner::{Krm, Pattern, Sink, View};
use crate::mbd::worker::{split_mut, Balance, Scratch};
use std::sync::Arc;

/// What the tangent and the inertia need at one Gauss point (from the last evaluation): the
/// seabed's Jacobians and the Morison point (its Jacobians follow from it when the matrix is
/// assembled; its added mass in every iteration).
#[derive(Clone, Copy, Debug, Default)]
struct PointJacobian {
    /// Seabed −∂f_z/∂z, −∂f_z/∂ż and the horizontal friction block.
    k_zz: f64,
    r_zz: f64,
    r_h: [[f64; 2]; 2],
    /// The submerged point's Morison evaluation, if any.
    morison: Option<MorisonForce>,
}

/// Buoyancy, seabed and Morison loads on cable `cable` (module docs).
pub struct LineLoads {
    /// The cable (index into the system's cables).
    pub cable: usize,
    /// The water.
    pub water: Arc<Water>,
    /// The seabed, `None` without one (infinite depth, or a line that never reaches it).
    pub seabed: Option<Seabed>,
    /// Morison coefficients of the line type.
    pub morison: MorisonCoefficients,
    /// Displaced volumes at nodes (node, m³) — clump weights and buoys: ρ g V up at a node
    /// below the free surface.
    pub point_volumes: Vec<(usize, f64)>,
    elements: Vec<ElementLoads>,
    /// Where the element loops of the loads, the added mass and the tangent are split between
    /// the cores.
    split_loads: Balance,
    split_inertia: Balance,
    split_tangent: Balance,
    /// The elements' M a entries of the added mass (kept: no allocation per iterate).
    scratch: Scratch<([f64; 12], bool)>,
}

impl LineLoads {
    /// The loads on cable `cable`.
    pub fn new(
        cable: usize,
        water: Arc<Water>,
        seabed: Option<Seabed>,
        morison: MorisonCoefficients,
    ) -> LineLoads {
        LineLoads {
            cable,
            water,
            seabed,
            morison,
            point_volumes: Vec::new(),
            elements: Vec::new(),
            split_loads: Balance::new(),
            split_inertia: Balance::new(),
            split_tangent: Balance::new(),
            scratch: Scratch::new(),
        }
    }
}

/// One element's part of the last evaluation: its Gauss points' Jacobians and its 12 nodal
/// forces (summed here, then into the global vector in element order).
#[derive(Clone, Copy, Debug, Default)]
struct ElementLoads {
    points: [PointJacobian; 5],
    q: [f64; 12],
}

/// What the evaluation of one element needs, shared by both cores.
struct Context<'a> {
    cable: &'a Cable,
    water: &'a Water,
    seabed: Option<&'a Seabed>,
    morison: &'a MorisonCoefficients,
    gravity: f64,
    t: f64,
    statics: bool,
}

impl Context<'_> {
    /// Element k's point loads f(x) and their consistent nodal forces Σ w l Sᵢ f (module docs).
    fn element(&self, k: usize, out: &mut ElementLoads) {
        let c = self.cable;
        let d = c.section.diameter;
        let (rho, g, t, statics) = (self.water.rho, self.gravity, self.t, self.statics);
        let has_morison = *self.morison != MorisonCoefficients::default();
        let gs = c.gauss(k);
        out.q = [0.0; 12];
        for gi in 0..GAUSS5.len() {
            let (r, v, rx) = c.gauss_point(k, gi);
            let mut f = [0.0; 3];
            let mut jac = PointJacobian::default();
            // η only where the point can be above the surface (0 stands for it below: only the
            // sign of η − z is used)
            let eta = if self.water.surely_submerged(r[2], statics) {
                0.0
            } else {
                self.water.elevation(r[0], r[1], t, statics)
            };
            f[2] += super::buoyancy::buoyancy_per_length(rho, g, d, eta - r[2]);
            if let Some(sb) = self.seabed {
                let ct = sb.contact(r[2], v, d);
                for a in 0..3 {
                    f[a] += ct.force[a];
                }
                jac.k_zz = ct.k_zz;
                jac.r_zz = ct.r_zz;
                jac.r_h = ct.r_h;
            }
            if has_morison && r[2] < eta {
                let lam = (rx[0] * rx[0] + rx[1] * rx[1] + rx[2] * rx[2]).sqrt();
                if lam > 0.0 {
                    let tan = [rx[0] / lam, rx[1] / lam, rx[2] / lam];
                    let kin = self.water.kinematics(r, t, statics);
                    let mp = self
                        .morison
                        .force(rho, d, tan, v, kin.velocity, kin.acceleration);
                    for a in 0..3 {
                        f[a] += mp.force[a];
                    }
                    jac.morison = Some(mp);
                }
            }
            out.points[gi] = jac;
            let (s, wl) = (gs.s[gi], gs.wl[gi]);
            for i in 0..4 {
                for a in 0..3 {
                    out.q[3 * i + a] += wl * s[i] * f[a];
                }
            }
        }
    }
}

impl Load for LineLoads {
    /// The elements are shared with the second core ([`crate::mbd::worker`]); each sums its
    /// Gauss points into its own 12 forces, added into `q` in element order afterwards.
    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        let c = &view.cables[self.cable];
        let o = view.layout.cable(self.cable);
        let (rho, g) = (self.water.rho, view.gravity);
        self.elements
            .resize(c.n_elements(), ElementLoads::default());
        let ctx = Context {
            cable: c,
            water: &self.water,
            seabed: self.seabed.as_ref(),
            morison: &self.morison,
            gravity: g,
            t,
            statics: view.statics,
        };
        split_mut(
            &mut self.elements,
            PARALLEL_PART,
            &self.split_loads,
            |first, part| {
                for (i, el) in part.iter_mut().enumerate() {
                    ctx.element(first + i, el);
                }
            },
        );
        for (k, el) in self.elements.iter().enumerate() {
            for (x, v) in q[o + 6 * k..o + 6 * k + 12].iter_mut().zip(&el.q) {
                *x += v;
            }
        }
        for &(node, volume) in &self.point_volumes {
            let r = c.node_position(node);
            let eta = self.water.elevation(r[0], r[1], t, view.statics);
            if r[2] < eta {
                q[o + 6 * node + 2] += rho * g * volume;
            }
        }
        Ok(())
    }

    /// Each element's M a on the second core too; subtracted in element order, as one by one.
    fn subtract_inertia(&self, view: &View, acc: &[f64], rhs: &mut [f64]) {
        let c = &view.cables[self.cable];
        let o = view.layout.cable(self.cable);
        if self.morison.can == 0.0 && self.morison.cat == 0.0 {
            return;
        }
        let (rho, d) = (self.water.rho, c.section.diameter);
        let n = c.n_elements().min(self.elements.len());
        // per element: its 12 entries of M a, and whether any point contributed
        self.scratch.with(n, ([0.0; 12], false), |re| {
            split_mut(re, PARALLEL_PART, &self.split_inertia, |first, part| {
                for (i, (re, any)) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let gs = c.gauss(k);
                    let base = o + 6 * k;
                    let ae: &[f64; 12] = acc[base..base + 12].try_into().expect("element dof");
                    for gi in 0..GAUSS5.len() {
                        let Some(mp) = &self.elements[k].points[gi].morison else {
                            continue;
                        };
                        *any = true;
                        let (s, wl) = (gs.s[gi], gs.wl[gi]);
                        let ap = super::ancf_cable::interpolate(&s, ae);
                        let ma = self.morison.added_mass_times(rho, d, mp.tangent, ap);
                        for i in 0..4 {
                            for a in 0..3 {
                                re[3 * i + a] += wl * s[i] * ma[a];
                            }
                        }
                    }
                }
            });
            for (k, (re, any)) in re.iter().enumerate() {
                if *any {
                    let base = o + 6 * k;
                    for (r, v) in rhs[base..base + 12].iter_mut().zip(re) {
                        *r -= v;
                    }
                }
            }
        });
    }

    /// The element blocks on both cores ([`crate::mbd::worker`]), written into the sink in
    /// element order: the same sums as one by one.
    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let c = &view.cables[self.cable];
        let o = view.layout.cable(self.cable);
        let n = c.n_elements().min(self.elements.len());
        // per element: its block, and whether any point contributed
        let mut blocks = vec![([0.0; 144], false); n];
        split_mut(
            &mut blocks,
            PARALLEL_PART,
            &self.split_tangent,
            |first, part| {
                for (i, (block, any)) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let gs = c.gauss(k);
                    for gi in 0..GAUSS5.len() {
                        let p = &self.elements[k].points[gi];
                        let mut b3 = [[0.0; 3]; 3];
                        b3[2][2] = f.k * p.k_zz + f.r * p.r_zz;
                        for a in 0..2 {
                            for b in 0..2 {
                                b3[a][b] += f.r * p.r_h[a][b];
                            }
                        }
                        if let Some(mp) = &p.morison {
                            let (rm, mm) =
                                self.morison
                                    .jacobians(self.water.rho, c.section.diameter, mp);
                            for a in 0..3 {
                                for b in 0..3 {
                                    b3[a][b] += f.r * rm[a][b] + f.m * mm[a][b];
                                }
                            }
                        }
                        if b3.iter().flatten().all(|x| *x == 0.0) {
                            continue;
                        }
                        *any = true;
                        let (s, wl) = (gs.s[gi], gs.wl[gi]);
                        for i in 0..4 {
                            for j in 0..4 {
                                let sij = wl * s[i] * s[j];
                                for a in 0..3 {
                                    for b in 0..3 {
                                        block[(3 * i + a) * 12 + 3 * j + b] += sij * b3[a][b];
                                    }
                                }
                            }
                        }
                    }
                }
            },
        );
        for (k, (block, any)) in blocks.iter().enumerate() {
            if *any {
                sink.add_block(o + 6 * k, o + 6 * k, 12, 12, block, 12, 1.0);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        let c = &view.cables[self.cable];
        let o = view.layout.cable(self.cable);
        for k in 0..c.n_elements() {
            out.block(o + 6 * k..o + 6 * k + 12, o + 6 * k..o + 6 * k + 12);
        }
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
