//! Blade-element momentum loads on a rotor that moves as one rigid body (rigid blades on the
//! hub), at its current pose and velocity, in a wind that varies in space and time:
//!
//! - geometry at reference (blade 1 at azimuth ψ₀, blade b at ψ₀ + 2π(b−1)/B, ψ = 0 up):
//!   the shaft axis n (downwind, tilted by τ, the upwind end up), the radial direction
//!   e_r(ψ) = cos ψ u + sin ψ (n × u) of the blade (u the upward normal to n), its direction of
//!   motion e_t = n × e_r (the rotor turns about +n: clockwise seen from upwind), and each node's
//!   position, element normal x_l and cone and prebend as in [`super::rotor`];
//! - at a pose (r, R) and twist (v, ω) of the body: node k of blade b is at p = r + R s_k, moves
//!   with v + ω × R s_k, and its section sees V_rel = V_wind(p, t) − v_k, the inflow
//!   V_x = V_rel·R x_l normal to its element plane and V_y = −V_rel·R e_t in it (the speed of
//!   the blade into the air) — so the rotor sees its own rotation and any motion of the tower or
//!   platform under it;
//! - each section's BEM solution ([`super::bem`], pitch β added to the twist) gives the loads
//!   per unit span f_k = N′ R x_l + T′ R e_t; they are summed over the nodes by the
//!   trapezoidal rule (weights w_k), as in [`super::rotor`], into the force F = Σ w_k f_k and
//!   the moment M = Σ w_k (R s_k) × f_k about the body's reference point (its CG);
//! - rotor thrust T = F·Rn, aerodynamic torque Q = Σ w_k (p_k − apex) × f_k · Rn, power Q Ω;
//!   the aerodynamic moment at each blade root (about the root point, aerodynamic part only),
//!   out of the rotor plane (about −R e_t: flapwise, positive when the thrust bends the blade
//!   downwind) and in it (about Rn: edgewise, positive when the lift drives the rotor).
//!
//! With the option on, each section's induction takes Pitt & Peters' skewed-wake correction for
//! the inflow's skew at the hub ([`super::skew`]). Not included: the sections' pitching moment
//! (C_m; it loads the pitch bearing, not the rigid rotor), dynamic inflow and unsteady airfoil
//! aerodynamics, tower shadow.

use super::rotor::Rotor;
use super::skew::Skew;
use super::wind::Wind;
use nalgebra::{UnitQuaternion, Vector3};

/// One node at reference: its offset from the body's CG (world), element normal x_l, direction
/// of motion e_t and trapezoidal weight (m).
#[derive(Clone, Copy, Debug)]
struct NodeRef {
    s: Vector3<f64>,
    xl: Vector3<f64>,
    et: Vector3<f64>,
    weight: f64,
}

/// The loads of [`RigidRotorAero::loads`] (and of
/// [`super::blade_load::FlexibleRotorAero::loads`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RotorLoads {
    /// The aerodynamic force F on the rotor (N, world frame).
    pub force: Vector3<f64>,
    /// The moment about the (hub) body's CG, its pose's point r (N·m, world frame).
    pub moment: Vector3<f64>,
    /// Rotor thrust T = F·n along the current shaft axis (N, downwind positive).
    pub thrust: f64,
    /// Aerodynamic torque Q about the shaft axis through the apex (N·m, positive driving the
    /// rotor about +n).
    pub torque: f64,
    /// Per blade, blade 1 first: the aerodynamic out-of-plane (flapwise) root moment about −e_t
    /// (N·m, positive when the thrust bends the blade downwind).
    pub root_out_of_plane: Vec<f64>,
    /// Per blade, blade 1 first: the aerodynamic in-plane (edgewise) root moment about n (N·m,
    /// positive when the lift drives the rotor).
    pub root_in_plane: Vec<f64>,
}

/// A rigid rotor's aerodynamics (module docs).
#[derive(Clone, Debug)]
pub struct RigidRotorAero {
    /// The rotor's geometry, airfoils and BEM options.
    pub rotor: Rotor,
    /// Shaft axis and apex offset from the CG at reference.
    n0: Vector3<f64>,
    apex: Vector3<f64>,
    /// Per blade: its root's offset from the CG and its nodes.
    roots: Vec<Vector3<f64>>,
    nodes: Vec<Vec<NodeRef>>,
}

impl RigidRotorAero {
    /// The rotor `rotor` (its `tilt` and `cone` used) with its apex at `apex` and the body's CG at
    /// `cg` (world, at reference), blade 1 at azimuth `azimuth` (rad, 0 = up).
    pub fn new(rotor: Rotor, apex: Vector3<f64>, cg: Vector3<f64>, azimuth: f64) -> RigidRotorAero {
        let stations = &rotor.stations;
        let weights = rotor.station_weights();
        let mut roots = Vec::new();
        let mut nodes = Vec::new();
        let n = rotor.turning_frame(azimuth, 0).0;
        for b in 0..rotor.blades {
            let (_, er, et) = rotor.turning_frame(azimuth, b);
            let (s_axis, xc) = rotor.blade_axes(&n, &er);
            roots.push(apex + s_axis * rotor.r_hub - cg);
            nodes.push(
                (0..stations.len())
                    .map(|k| {
                        let (p, xl, _) = rotor.node_geometry(k, &s_axis, &xc, &n);
                        NodeRef {
                            s: apex + p - cg,
                            xl,
                            et,
                            weight: weights[k],
                        }
                    })
                    .collect(),
            );
        }
        RigidRotorAero {
            rotor,
            n0: n,
            apex: apex - cg,
            roots,
            nodes,
        }
    }

    /// The shaft axis at orientation q.
    pub fn axis(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        q * self.n0
    }

    /// The apex at pose (r, q).
    pub fn apex(&self, r: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        r + q * self.apex
    }

    /// Blade 1's radial direction at orientation q (for the azimuth), its cone removed.
    pub fn blade1_radial(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        let e = q * (self.roots[0] - self.apex);
        let n = self.axis(q);
        (e - n * e.dot(&n)).normalize()
    }

    /// The loads (module docs) at pose (r, q), velocity (v, ω), time t, collective pitch (rad),
    /// air density rho, the blades on two cores (`on_two_threads`, the element worker).
    ///
    /// `phis` keeps each blade's sections' inflow angles from one call to the next: a section
    /// starts its root search near its angle ([`super::bem::solve_section_near`]); an empty
    /// list is filled by a full search.
    #[allow(clippy::too_many_arguments)]
    pub fn loads(
        &self,
        r: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        wind: &Wind,
        t: f64,
        pitch: f64,
        rho: f64,
        phis: &mut [Vec<f64>],
    ) -> RotorLoads {
        let n = self.axis(q);
        let apex = q * self.apex;
        // the inflow's skew at the hub (the wind there relative to the moving apex)
        let skew = Skew::of(&(wind.at(t, &(r + apex)) - (v + w.cross(&apex))), &n);
        let mut parts = vec![BladeTotals::default(); self.nodes.len()];
        let jobs = self
            .nodes
            .iter()
            .zip(&self.roots)
            .zip(parts.iter_mut())
            .zip(phis.iter_mut());
        super::on_two_threads(jobs.map(|(((blade, root), part), phis)| {
            let skew = skew.as_ref();
            move || {
                *part = self.blade_loads(
                    blade, root, r, q, v, w, &n, &apex, skew, wind, t, pitch, rho, phis,
                )
            }
        }));
        RotorLoads::sum(&parts, &n)
    }

    /// One blade's share of the loads (module docs).
    #[allow(clippy::too_many_arguments)]
    fn blade_loads(
        &self,
        blade: &[NodeRef],
        root: &Vector3<f64>,
        r: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        n: &Vector3<f64>,
        apex: &Vector3<f64>,
        skew: Option<&Skew>,
        wind: &Wind,
        t: f64,
        pitch: f64,
        rho: f64,
        phis: &mut Vec<f64>,
    ) -> BladeTotals {
        let ro = &self.rotor;
        if phis.len() != blade.len() {
            phis.clear();
        }
        let root = q * root;
        let mut out = BladeTotals::default();
        let mut m_root = Vector3::zeros();
        for (k, nd) in blade.iter().enumerate() {
            let s = q * nd.s;
            let (xl, et) = (q * nd.xl, q * nd.et);
            let vrel = wind.at(t, &(r + s)) - (v + w.cross(&s));
            let er = et.cross(n);
            let (_, sol) = ro.solve_station(
                k,
                vrel.dot(&xl),
                -vrel.dot(&et),
                pitch,
                rho,
                phis,
                k,
                skew.map(|s| (s, &er)),
            );
            let f = (xl * sol.np + et * sol.tp) * nd.weight;
            out.force += f;
            out.moment += s.cross(&f);
            out.torque += (s - apex).cross(&f).dot(n);
            m_root += (s - root).cross(&f);
        }
        let et_root = q * blade[0].et;
        out.root_out_of_plane = -m_root.dot(&et_root);
        out.root_in_plane = m_root.dot(n);
        out
    }
}

/// One blade's share of a rotor's loads (force and moment, torque about the shaft, the
/// aerodynamic root moments).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct BladeTotals {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    pub torque: f64,
    pub root_out_of_plane: f64,
    pub root_in_plane: f64,
}

impl RotorLoads {
    /// The rotor's loads from its blades' shares, thrust along the shaft axis `n`.
    pub(crate) fn sum(parts: &[BladeTotals], n: &Vector3<f64>) -> RotorLoads {
        let mut out = RotorLoads::default();
        for p in parts {
            out.force += p.force;
            out.moment += p.moment;
            out.torque += p.torque;
            out.root_out_of_plane.push(p.root_out_of_plane);
            out.root_in_plane.push(p.root_in_plane);
        }
        out.thrust = out.force.dot(n);
        out
    }
}
