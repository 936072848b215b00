//! Blade-element momentum loads on flexible blades: each blade a beam mesh
//! ([`crate::fea::Beam`]) from its root on the hub to its tip along the coned pitch axis, curved
//! by the blade's prebend (its nodes at κ(ℓ) x_c off the axis), the aerodynamic stations of the
//! blade file placed on it, so the sections see the blades' own deflection and vibration, the
//! hub's rotation and any motion of the tower or platform:
//!
//! - station k at span ℓ_k lies in element e at ξ (ℓ_k = (e + ξ) ℓ_e): its point on the
//!   axis is x = (1 − ξ) x_e + ξ x_{e+1}, its rotation R the normalized blend of the two nodes'
//!   quaternions, its velocity and spin the blend of theirs;
//! - the aerodynamic centre sits off the element's chord by the prebend the chord does not
//!   follow, d = R ((κ_k − κ̄) x_c) (x_c the reference out-of-plane direction, κ̄ the
//!   chord's prebend at ξ), and moves with v + ω × d;
//! - the section's flow directions are those of the reference, x_l and e_t ([`super::rotor`]),
//!   turned by the section's rotation without its pitch: R Rot(a, Δβ) (a the blade's reference
//!   pitch axis, Δβ the pitch beyond the reference at which the blade was built — the pitch
//!   bearing turns the blade by −Δβ about a, toward feather);
//! - the section's BEM solution ([`super::bem`]) at θ = twist + pitch gives the loads per unit
//!   span f = N′ x_l + T′ e_t, weighted by the trapezoidal rule over the stations (w_k); the
//!   station's force goes to the element's two nodes as (1 − ξ) f, ξ f, and its moment about
//!   the axis point, d × f, likewise;
//! - the rotor totals are those of [`super::rotor_load`]: thrust along the hub's shaft axis,
//!   torque about it through the apex, the aerodynamic root moments.
//!
//! Held over a time step, the loads would drive the blades' light outboard sections unstable (the
//! aerodynamic damping of a tip section, ½ρWc dC_l/dα, is large against its mass): each
//! station's frozen-wake damping D = ∂f/∂v ([`StationDamping`]) makes the velocity part
//! implicit, f = f_n + D (v − v_n) over the step, D in the iteration matrix.
//!
//! The sections' induction takes the skewed-wake correction as in [`super::rotor_load`]; their
//! twist under load (elastic torsion) does not change their angle of attack, and the pitching
//! moment (C_m) is left out.

use super::bem::frozen_wake_jacobian;
use super::rotor::Rotor;
use super::rotor_load::{BladeTotals, RotorLoads};
use super::skew::Skew;
use super::wind::Wind;
use crate::fea::Beam;
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};

#[derive(Clone, Copy, Debug)]
struct StationRef {
    element: usize,
    xi: f64,
    offset: Vector3<f64>,
    xl: Vector3<f64>,
    et: Vector3<f64>,
    weight: f64,
}

/// One blade at reference: its beam's index in the system, its pitch axis, its stations.
#[derive(Clone, Debug)]
pub struct BladeRef {
    /// The blade's beam: an index into the system's beams.
    pub beam: usize,
    /// The blade's pitch axis s at reference (unit, world; coned, root to tip).
    pub axis: Vector3<f64>,
    /// Root and tip at reference (world), and the beam's nodes: on the pitch axis plus the
    /// prebend κ x_c interpolated at the node's span (a curved beam along the blade's axis).
    pub root: Vector3<f64>,
    /// The tip on the pitch axis at reference (world, m): apex + R s.
    pub tip: Vector3<f64>,
    /// The beam's nodes at reference (world, m), root to tip, prebend included.
    pub nodes: Vec<Vector3<f64>>,
    et_root: Vector3<f64>,
    stations: Vec<StationRef>,
}

/// A station's aerodynamic damping D = ∂f/∂v (3 × 3, world; the frozen-wake linearization
/// of [`super::bem::frozen_wake_jacobian`], times its trapezoidal weight) on the element
/// `element` at ξ: its force changes by D ((1 − ξ) δv_e + ξ δv_{e+1}), shared by the nodes
/// as the force.
#[derive(Clone, Copy, Debug)]
pub struct StationDamping {
    /// The beam element e the station lies in (0-based from the root; nodes e and e + 1).
    pub element: usize,
    /// The station's position ξ in the element, 0 at node e to 1 at node e + 1.
    pub xi: f64,
    /// D = ∂f/∂v (N·s/m, world frame): the weighted station force's change per unit change
    /// of the section's velocity.
    pub d: Matrix3<f64>,
}

/// Flexible blades' aerodynamics (module docs).
#[derive(Clone, Debug)]
pub struct FlexibleRotorAero {
    /// The rotor's geometry, airfoils and BEM options.
    pub rotor: Rotor,
    /// The hub body's index in the system.
    pub hub: usize,
    /// The shaft axis n at reference (unit, world).
    n0: Vector3<f64>,
    /// The apex's offset from the hub's CG at reference (world, m).
    apex: Vector3<f64>,
    /// The blades at reference, blade 1 first.
    pub blades: Vec<BladeRef>,
}

impl FlexibleRotorAero {
    /// The rotor `rotor` (its `tilt`, `cone` used) with its apex at `apex` on the hub body `hub`
    /// (CG `cg`, world at reference), blade 1 at azimuth `azimuth` (rad, 0 = up), blade b the
    /// beam `first_beam + b` of `n_elements` equal elements from the root to the tip.
    pub fn new(
        rotor: Rotor,
        hub: usize,
        apex: Vector3<f64>,
        cg: Vector3<f64>,
        azimuth: f64,
        first_beam: usize,
        n_elements: usize,
    ) -> FlexibleRotorAero {
        let n = rotor.turning_frame(azimuth, 0).0;
        let stations = &rotor.stations;
        let length = rotor.r_tip - rotor.r_hub;
        let le = length / n_elements as f64;
        let weights = rotor.station_weights();
        let blades = (0..rotor.blades)
            .map(|b| {
                let (_, er, et) = rotor.turning_frame(azimuth, b);
                let (s_axis, xc) = rotor.blade_axes(&n, &er);
                // the prebend at a span, linear between the stations
                let curve = |l: f64| {
                    let k = stations
                        .partition_point(|s| s.span <= l)
                        .clamp(1, stations.len() - 1);
                    let (a, c) = (&stations[k - 1], &stations[k]);
                    a.curve
                        + (c.curve - a.curve) * ((l - a.span) / (c.span - a.span)).clamp(0.0, 1.0)
                };
                // the root node on the pitch axis: the prebend relative to the root's
                let node_curve: Vec<f64> = (0..=n_elements)
                    .map(|i| curve(i as f64 * le) - curve(0.0))
                    .collect();
                let refs = (0..stations.len())
                    .map(|k| {
                        let (_, xl, _) = rotor.node_geometry(k, &s_axis, &xc, &n);
                        let e = ((stations[k].span / le).floor() as usize).min(n_elements - 1);
                        let xi = stations[k].span / le - e as f64;
                        // the aerodynamic centre's offset from the curved beam's chord
                        let on_beam = node_curve[e] * (1.0 - xi) + node_curve[e + 1] * xi;
                        StationRef {
                            element: e,
                            xi,
                            offset: xc * (stations[k].curve - curve(0.0) - on_beam),
                            xl,
                            et,
                            weight: weights[k],
                        }
                    })
                    .collect();
                let nodes = (0..=n_elements)
                    .map(|i| apex + s_axis * (rotor.r_hub + i as f64 * le) + xc * node_curve[i])
                    .collect();
                BladeRef {
                    beam: first_beam + b,
                    axis: s_axis,
                    root: apex + s_axis * rotor.r_hub,
                    tip: apex + s_axis * rotor.r_tip,
                    nodes,
                    et_root: et,
                    stations: refs,
                }
            })
            .collect();
        FlexibleRotorAero {
            rotor,
            hub,
            n0: n,
            apex: apex - cg,
            blades,
        }
    }

    /// The shaft axis at the hub's orientation q.
    pub fn axis(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        q * self.n0
    }

    /// The apex at the hub's pose (r, q).
    pub fn apex(&self, r: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        r + q * self.apex
    }

    /// Blade 1's radial direction at the hub's orientation q, its cone removed.
    pub fn blade1_radial(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        let e = q * self.blades[0].axis;
        let n = self.axis(q);
        (e - n * e.dot(&n)).normalize()
    }

    /// The loads (module docs) with the hub at pose (r, q) and the blades' beams `beams`, at
    /// time t, collective pitch `pitch` (rad), the blades built at `pitch_ref`, air density
    /// rho: the rotor totals and, per blade, the force and moment on each node (6 per node) and
    /// the stations' aerodynamic damping.
    ///
    /// `phis` keeps each blade's sections' inflow angles between calls (as in
    /// [`super::rotor_load::RigidRotorAero::loads`]).
    #[allow(clippy::too_many_arguments)]
    pub fn loads(
        &self,
        r: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
        hub_velocity: (&Vector3<f64>, &Vector3<f64>),
        beams: &[Beam],
        wind: &Wind,
        t: f64,
        pitch: f64,
        pitch_ref: f64,
        rho: f64,
        nodal: &mut [Vec<f64>],
        damping: &mut [Vec<StationDamping>],
        phis: &mut [Vec<f64>],
    ) -> RotorLoads {
        let n = self.axis(q);
        let apex = self.apex(r, q);
        // the inflow's skew at the hub (the wind there relative to the moving apex)
        let (v, w) = hub_velocity;
        let skew = Skew::of(&(wind.at(t, &apex) - (v + w.cross(&(apex - r)))), &n);
        // the blades on two cores (`super::on_two_threads`; each writes only its own loads)
        let mut parts: Vec<BladeTotals> = vec![BladeTotals::default(); self.blades.len()];
        let jobs = self
            .blades
            .iter()
            .zip(nodal.iter_mut())
            .zip(damping.iter_mut())
            .zip(parts.iter_mut())
            .zip(phis.iter_mut());
        super::on_two_threads(jobs.map(|((((blade, nodal), damping), part), phis)| {
            let skew = skew.as_ref();
            move || {
                *part = self.blade_loads(
                    blade, r, q, &n, &apex, skew, beams, wind, t, pitch, pitch_ref, rho, nodal,
                    damping, phis,
                )
            }
        }));
        RotorLoads::sum(&parts, &n)
    }

    /// One blade's loads (module docs) into `nodal` and `damping`, and its totals.
    #[allow(clippy::too_many_arguments)]
    fn blade_loads(
        &self,
        blade: &BladeRef,
        r: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
        n: &Vector3<f64>,
        apex: &Vector3<f64>,
        skew: Option<&Skew>,
        beams: &[Beam],
        wind: &Wind,
        t: f64,
        pitch: f64,
        pitch_ref: f64,
        rho: f64,
        nodal: &mut [f64],
        damping: &mut Vec<StationDamping>,
        phis: &mut Vec<f64>,
    ) -> BladeTotals {
        if phis.len() != blade.stations.len() {
            phis.clear();
        }
        let ro = &self.rotor;
        let beam = &beams[blade.beam];
        nodal.iter_mut().for_each(|x| *x = 0.0);
        damping.clear();
        let unpitch =
            UnitQuaternion::from_axis_angle(&Unit::new_unchecked(blade.axis), pitch - pitch_ref);
        let root = beam.x[0];
        let mut m_root = Vector3::zeros();
        let mut out = BladeTotals::default();
        // the blade's radial direction (its root's, on the turning hub) for the skew correction
        let er = (q * blade.et_root).cross(n);
        for (k, sr) in blade.stations.iter().enumerate() {
            let st = &ro.stations[k];
            let (e, xi) = (sr.element, sr.xi);
            let x = beam.x[e] * (1.0 - xi) + beam.x[e + 1] * xi;
            let rot = beam.rot[e].nlerp(&beam.rot[e + 1], xi);
            let vel = |i: usize, d: usize| {
                Vector3::new(
                    beam.v[6 * i + d],
                    beam.v[6 * i + d + 1],
                    beam.v[6 * i + d + 2],
                )
            };
            let v = vel(e, 0) * (1.0 - xi) + vel(e + 1, 0) * xi;
            let w = vel(e, 3) * (1.0 - xi) + vel(e + 1, 3) * xi;
            let d = rot * sr.offset;
            let frame = rot * unpitch;
            let (xl, et) = (frame * sr.xl, frame * sr.et);
            let p = x + d;
            let vrel = wind.at(t, &p) - (v + w.cross(&d));
            let (vx, vy) = (vrel.dot(&xl), -vrel.dot(&et));
            let (sec, sol) =
                ro.solve_station(k, vx, vy, pitch, rho, phis, k, skew.map(|s| (s, &er)));
            let f = (xl * sol.np + et * sol.tp) * sr.weight;
            // ∂V_x/∂v = −x_lᵀ, ∂V_y/∂v = e_tᵀ
            let j = frozen_wake_jacobian(&sec, &ro.polars[st.airfoil], &sol, vx, vy, rho);
            let dn = -xl * j[0][0] + et * j[0][1];
            let dt = -xl * j[1][0] + et * j[1][1];
            damping.push(StationDamping {
                element: e,
                xi,
                d: (xl * dn.transpose() + et * dt.transpose()) * sr.weight,
            });
            let m = d.cross(&f);
            for (node, share) in [(e, 1.0 - xi), (e + 1, xi)] {
                for c in 0..3 {
                    nodal[6 * node + c] += share * f[c];
                    nodal[6 * node + 3 + c] += share * m[c];
                }
            }
            out.force += f;
            out.moment += (p - r).cross(&f);
            out.torque += (p - apex).cross(&f).dot(n);
            m_root += (p - root).cross(&f);
        }
        let et_root = q * blade.et_root;
        out.root_out_of_plane = -m_root.dot(&et_root);
        out.root_in_plane = m_root.dot(n);
        out
    }
}
