//! `[wind]`, `[rotor]`, `[controller]` into the low-speed shaft (a revolute joint), the rotor
//! body's generator inertia and initial spin, and one load, [`TurbineLoad`]: the rotor's
//! aerodynamics ([`crate::aero::rotor_load`]), the generator torque
//! ([`crate::control::generator`]) and the controller ([`crate::control::discon`]).
//!
//! Time stepping (loose coupling, as a wind-turbine code calls its controller): at the start of
//! each step, at the converged state of t_n, the controller is called once with the measured
//! rotor and generator speeds, pitch, torque, power and hub-height wind; its pitch and torque
//! demands apply as they come (ideal actuators: the `DISCON.IN` of the IEA 15 MW sets PA_Mode = 0,
//! and ROSCO limits the pitch rate itself); then the aerodynamic loads are computed at that state
//! with the new pitch, and held over the step — for flexible blades with their velocity part
//! implicit (f = f_n + D (v − v_n), [`crate::aero::blade_load`]) and the pitch bearings turned to
//! the new pitch. The generator torque is evaluated at every Newton iterate (with its damping
//! in the iteration matrix when the speed is held).
//!
//! Output columns: `rotor.speed` (rad/s), `rotor.rpm`, `rotor.azimuth` (deg, blade 1, 0 up),
//! `rotor.thrust` (N), `rotor.torque` (aerodynamic, N·m), `rotor.power` (aerodynamic, W),
//! `generator.speed` (rad/s, HSS), `generator.torque` (N·m, HSS), `generator.power` (electrical,
//! W), `blade.pitch` (rad), `wind.speed` (free wind at the apex, m/s), `blade<k>.root_Moop` and
//! `blade<k>.root_Mip` (aerodynamic root moments out of and in the rotor plane, N·m); flexible
//! blades add `blade<k>.tip_oop`, `blade<k>.tip_ip` (the tip's deflection from the undeformed
//! blade on the moving hub, along the shaft axis and along the blade's direction of motion, m)
//! and, as beams, `blade<k>.base_Fx … base_Mz` (the root section loads, x along the blade).

use crate::aero::blade_file::read_blade;
use crate::aero::{
    BemOptions, FlexibleRotorAero, RigidRotorAero, Rotor, RotorLoads, StationDamping, Wind,
    WindHistory,
};
use crate::case::turbine::{ControllerSpec, RotorSpec, WindKind, WindSpec};
use crate::case::{LoadedCase, GROUND};
use crate::control::generator::HOLD_GAIN;
use crate::control::{Discon, Generator, GeneratorLaw, Measurements};
use crate::fea::{Beam, BladeStructure};
use crate::mbd::owner::{Krm, Pattern, Sink, View};
use crate::mbd::{Attachment, Drive, Joint, JointType, Load, RigidBody, SolverError, System};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::path::Path;
use std::sync::Arc;

/// The torsional stiffness (N·m/rad) of the spring that holds the shaft at its azimuth in a
/// static solve ([`TurbineLoad::evaluate`]): a blade's sag torque of 10⁵ N·m turns it 10⁻⁴
/// rad.
const STATIC_SHAFT_STIFFNESS: f64 = 1e9;

/// Rigid or flexible blades' aerodynamics.
enum Aero {
    /// Rigid blades: one aerodynamic model turning with the rotor body.
    Rigid(RigidRotorAero),
    /// Flexible blades: the aerodynamics on the blades' beam nodes.
    Flexible(FlexibleRotorAero),
}

impl Aero {
    fn rotor(&self) -> &Rotor {
        match self {
            Aero::Rigid(a) => &a.rotor,
            Aero::Flexible(a) => &a.rotor,
        }
    }
    fn axis(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        match self {
            Aero::Rigid(a) => a.axis(q),
            Aero::Flexible(a) => a.axis(q),
        }
    }
    fn apex(&self, r: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        match self {
            Aero::Rigid(a) => a.apex(r, q),
            Aero::Flexible(a) => a.apex(r, q),
        }
    }
    fn blade1_radial(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        match self {
            Aero::Rigid(a) => a.blade1_radial(q),
            Aero::Flexible(a) => a.blade1_radial(q),
        }
    }
}

/// The rotor, its drivetrain and controller as one load (module docs).
pub struct TurbineLoad {
    aero: Aero,
    /// Flexible blades: the pitch the beams were built at, the pitch bearings' drives and the
    /// held nodal loads (per blade, 6 per node).
    pitch_ref: f64,
    drives: Vec<Arc<Drive>>,
    nodal: Vec<Vec<f64>>,
    /// The stations' aerodynamic damping and the node velocities they were linearized at.
    damping: Vec<Vec<StationDamping>>,
    v_held: Vec<Vec<f64>>,
    /// The sections' inflow angles of the last solution (warm starts of the BEM root search).
    phis: Vec<Vec<f64>>,
    wind: Wind,
    rho: f64,
    rotor: usize,
    nacelle: Option<usize>,
    generator: Generator,
    controller: Option<Discon>,
    pitch: f64,
    /// The aerodynamic loads held over the step (None before the first evaluation), and
    /// whether a step has committed them.
    held: Option<RotorLoads>,
    committed: bool,
    /// Shaft axis and the upward normal to it at reference (for the azimuth).
    n0: Vector3<f64>,
    up0: Vector3<f64>,
    // outputs at the last evaluation
    omega: f64,
    /// Flexible blades' tip deflections (out of plane along the shaft axis, in plane along the
    /// blade's direction of motion), per blade.
    tips: Vec<f64>,
    axis: Vector3<f64>,
    azimuth: f64,
    last: Measurements,
    /// The nacelle's angular and linear velocity in its own axes at the last commit, and its
    /// time (the accelerations the controller reads are their backward differences).
    nacelle_rates: Option<(f64, Vector3<f64>, Vector3<f64>)>,
}

impl TurbineLoad {
    fn state(&self, bodies: &[RigidBody]) -> (f64, Vector3<f64>) {
        let r = &bodies[self.rotor];
        let n = self.aero.axis(&r.pose.q);
        let wn = self.nacelle.map(|i| bodies[i].twist.w).unwrap_or_default();
        ((r.twist.w - wn).dot(&n), n)
    }

    /// The aerodynamic loads at the current state, held over the step (with the flexible
    /// blades' damping and the node velocities it is linearized at).
    fn hold(&mut self, view: &View, t: f64) {
        let r = &view.bodies[self.rotor];
        let l = match &self.aero {
            Aero::Rigid(a) => a.loads(
                &r.pose.r,
                &r.pose.q,
                &r.twist.v,
                &r.twist.w,
                &self.wind,
                t,
                self.pitch,
                self.rho,
                &mut self.phis,
            ),
            Aero::Flexible(a) => {
                for (v, blade) in self.v_held.iter_mut().zip(&a.blades) {
                    v.copy_from_slice(&view.beams[blade.beam].v);
                }
                a.loads(
                    &r.pose.r,
                    &r.pose.q,
                    (&r.twist.v, &r.twist.w),
                    view.beams,
                    &self.wind,
                    t,
                    self.pitch,
                    self.pitch_ref,
                    self.rho,
                    &mut self.nodal,
                    &mut self.damping,
                    &mut self.phis,
                )
            }
        };
        self.held = Some(l);
    }

    fn hub_wind(&self, bodies: &[RigidBody], t: f64) -> f64 {
        let r = &bodies[self.rotor];
        self.wind.at(t, &self.aero.apex(&r.pose.r, &r.pose.q)).x
    }

    /// The controller's measurements at the current state.
    fn measurements(&self, bodies: &[RigidBody], t: f64, dt: f64) -> Measurements {
        let (omega, _) = self.state(bodies);
        let g = &self.generator;
        Measurements {
            time: t,
            dt,
            pitch: [self.pitch; 3],
            blades: self.aero.rotor().blades,
            rotor_speed: omega,
            generator_speed: g.ratio * omega,
            generator_torque: g.generator_torque(omega),
            shaft_power: g.shaft_torque(omega) * omega,
            electrical_power: g.electrical_power(omega),
            wind_speed: self.hub_wind(bodies, t),
            nacelle_angular_acceleration: 0.0,
            tower_top_acceleration: [0.0; 2],
        }
    }
    /// A static solve: no rotor loads (and none kept for the run); the shaft held at its
    /// azimuth by a torsional spring, τ = −k_s φ n, φ the rotor's turn about the shaft relative
    /// to the nacelle (a parking brake: the flexible blades' sag leaves a small torque).
    fn parking_brake(&self, view: &View, q: &mut [f64]) {
        let qn = self
            .nacelle
            .map(|i| view.bodies[i].pose.q)
            .unwrap_or_else(UnitQuaternion::identity);
        let rel = qn.inverse() * view.bodies[self.rotor].pose.q;
        let tau = -STATIC_SHAFT_STIFFNESS * rel.scaled_axis().dot(&self.n0) * (qn * self.n0);
        for (body, sign) in [(Some(self.rotor), 1.0), (self.nacelle, -1.0)] {
            if let Some(o) = body.and_then(|i| view.layout.body(i)) {
                for d in 0..3 {
                    q[o + 3 + d] += sign * tau[d];
                }
            }
        }
    }

    /// Flexible blades: the held nodal loads, plus each station's aerodynamic damping
    /// f = f_n + D (v − v_n), shared by the element's two nodes.
    fn add_blade_loads(&self, view: &View, q: &mut [f64]) {
        let Aero::Flexible(a) = &self.aero else {
            return;
        };
        for (b, blade) in a.blades.iter().enumerate() {
            let o = view.layout.beam(blade.beam);
            for (k, v) in self.nodal[b].iter().enumerate() {
                q[o + k] += v;
            }
            // f = f_n + D (v − v_n) at each station
            let (v, v0) = (&view.beams[blade.beam].v, &self.v_held[b]);
            for sd in &self.damping[b] {
                let (e, xi) = (sd.element, sd.xi);
                let dv = Vector3::from_fn(|c, _| {
                    (1.0 - xi) * (v[6 * e + c] - v0[6 * e + c])
                        + xi * (v[6 * e + 6 + c] - v0[6 * e + 6 + c])
                });
                let df = sd.d * dv;
                for (node, share) in [(e, 1.0 - xi), (e + 1, xi)] {
                    for c in 0..3 {
                        q[o + 6 * node + c] += share * df[c];
                    }
                }
            }
        }
    }

    /// Flexible blades: each tip's deflection (out of plane along n, in plane) from where the
    /// undeformed blade would be on the moving hub, for the output columns.
    fn update_tips(&mut self, view: &View, n: Vector3<f64>) {
        let Aero::Flexible(a) = &self.aero else {
            return;
        };
        let hub = &view.bodies[self.rotor];
        self.tips.clear();
        for blade in &a.blades {
            let x = view.beams[blade.beam].x.last().copied().unwrap_or_default();
            let rigid = hub.pose.r
                + hub.pose.q * (blade.nodes.last().copied().unwrap_or_default() - hub.equilibrium);
            let et = hub.pose.q
                * n.cross(&(blade.axis - self.n0 * blade.axis.dot(&self.n0)).normalize());
            let d = x - rigid;
            self.tips.push(d.dot(&n));
            self.tips.push(d.dot(&et));
        }
    }

    /// Blade 1's azimuth (deg, 0…360) relative to the nacelle, from the rotor's up direction.
    fn update_azimuth(&mut self, view: &View) {
        let r = &view.bodies[self.rotor];
        let e = self.aero.blade1_radial(&r.pose.q);
        let e = self
            .nacelle
            .map(|i| view.bodies[i].pose.q.inverse() * e)
            .unwrap_or(e);
        self.azimuth = e
            .dot(&self.n0.cross(&self.up0))
            .atan2(e.dot(&self.up0))
            .to_degrees()
            .rem_euclid(360.0);
    }
}

impl Drop for TurbineLoad {
    fn drop(&mut self) {
        let m = self.last;
        if let Some(c) = self.controller.as_mut() {
            let _ = c.finish(&m);
        }
    }
}

impl Load for TurbineLoad {
    /// Refused: a DISCON controller's internal state cannot be read back (not supported yet).
    fn save_state(&mut self, _w: &mut crate::checkpoint::StateWriter) -> Result<(), String> {
        Err(
            "checkpoints of cases with a wind turbine are not supported yet (a DISCON \
             controller's internal state cannot be saved)"
                .into(),
        )
    }

    fn restore_state(&mut self, _r: &mut crate::checkpoint::StateReader) -> Result<(), String> {
        Err("checkpoints of cases with a wind turbine are not supported yet".into())
    }

    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        if view.statics {
            self.parking_brake(view, q);
            return Ok(());
        }
        if !self.committed {
            // before the first step (a static solve's last evaluation, the initial
            // accelerations): the loads of the current state
            self.hold(view, t);
            self.last.wind_speed = self.hub_wind(view.bodies, t);
        }
        let (omega, n) = self.state(view.bodies);
        let tau = self.generator.shaft_torque(omega);
        if let Some(o) = view.layout.body(self.rotor) {
            let l = self.held.as_ref().expect("held loads");
            let rigid = matches!(self.aero, Aero::Rigid(_));
            for d in 0..3 {
                if rigid {
                    q[o + d] += l.force[d];
                    q[o + 3 + d] += l.moment[d];
                }
                q[o + 3 + d] -= tau * n[d];
            }
        }
        self.add_blade_loads(view, q);
        if let Some(o) = self.nacelle.and_then(|i| view.layout.body(i)) {
            for d in 0..3 {
                q[o + 3 + d] += tau * n[d];
            }
        }
        self.omega = omega;
        self.axis = n;
        self.update_tips(view, n);
        self.update_azimuth(view);
        Ok(())
    }

    /// R = D n nᵀ (rotor, rotor), −D n nᵀ (rotor, nacelle), … of a held speed (in a static
    /// solve K = k_s n nᵀ likewise, `STATIC_SHAFT_STIFFNESS`); R = −D s_i s_j
    /// of the flexible blades' stations (their aerodynamic damping, shared by the nodes).
    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        if let Aero::Flexible(a) = &self.aero {
            if f.r != 0.0 {
                for (b, blade) in a.blades.iter().enumerate() {
                    let o = view.layout.beam(blade.beam);
                    for sd in &self.damping[b] {
                        let block: Vec<f64> = (0..9).map(|k| -sd.d[(k / 3, k % 3)]).collect();
                        let shares = [(sd.element, 1.0 - sd.xi), (sd.element + 1, sd.xi)];
                        for (ni, si) in shares {
                            for (nj, sj) in shares {
                                sink.add_block(
                                    o + 6 * ni,
                                    o + 6 * nj,
                                    3,
                                    3,
                                    &block,
                                    3,
                                    f.r * si * sj,
                                );
                            }
                        }
                    }
                }
            }
        }
        // a static solve: the shaft's parking spring ([`TurbineLoad::evaluate`])
        let k = if view.statics {
            STATIC_SHAFT_STIFFNESS * f.k
        } else {
            0.0
        };
        let d = self.generator.damping() * f.r + k;
        if d == 0.0 {
            return;
        }
        let n = if view.statics {
            self.nacelle
                .map(|i| view.bodies[i].pose.q * self.n0)
                .unwrap_or(self.n0)
        } else {
            self.axis
        };
        let nn = n * n.transpose() * d;
        let local: Vec<f64> = (0..9).map(|k| nn[(k / 3, k % 3)]).collect();
        let sides = [(Some(self.rotor), 1.0), (self.nacelle, -1.0)];
        for (bi, si) in sides {
            let Some(oi) = bi.and_then(|i| view.layout.body(i)) else {
                continue;
            };
            for (bj, sj) in sides {
                let Some(oj) = bj.and_then(|i| view.layout.body(i)) else {
                    continue;
                };
                sink.add_block(oi + 3, oj + 3, 3, 3, &local, 3, si * sj);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        if let Aero::Flexible(a) = &self.aero {
            for blade in &a.blades {
                let o = view.layout.beam(blade.beam);
                let nodes = view.beams[blade.beam].n_nodes();
                for e in 0..nodes - 1 {
                    out.block(o + 6 * e..o + 6 * e + 9, o + 6 * e..o + 6 * e + 9);
                }
            }
        }
        let offsets: Vec<usize> = [Some(self.rotor), self.nacelle]
            .iter()
            .filter_map(|b| b.and_then(|i| view.layout.body(i)))
            .collect();
        for &oi in &offsets {
            for &oj in &offsets {
                out.block(oi + 3..oi + 6, oj + 3..oj + 6);
            }
        }
    }

    /// The controller's call and the aerodynamic loads at t_n (module docs).
    fn commit(&mut self, view: &View, t: f64, h: f64) -> Result<(), SolverError> {
        let mut m = self.measurements(view.bodies, t, h);
        if let Some(b) = self.nacelle.map(|i| &view.bodies[i]) {
            // a_k ≈ (v_k − v_{k−1}) / (t_k − t_{k−1}) in the nacelle's axes: what an
            // IMU on it
            // reads
            // (its CG; gravity left out), one step behind the state
            let (w, v) = (
                b.pose.q.inverse() * b.twist.w,
                b.pose.q.inverse() * b.twist.v,
            );
            if let Some((t0, w0, v0)) = self.nacelle_rates.filter(|(t0, _, _)| t > *t0) {
                m.nacelle_angular_acceleration = (w.y - w0.y) / (t - t0);
                m.tower_top_acceleration = [(v.x - v0.x) / (t - t0), (v.y - v0.y) / (t - t0)];
            }
            self.nacelle_rates = Some((t, w, v));
        }
        if let Some(c) = self.controller.as_mut() {
            let d = c.step(&m).map_err(SolverError::Load)?;
            self.pitch = d.pitch;
            self.generator.law = GeneratorLaw::Torque(d.generator_torque);
        }
        for d in &self.drives {
            // the pitch bearing turns the blade toward feather: −Δβ about its root-to-tip axis
            d.set(-(self.pitch - self.pitch_ref));
        }
        self.last = m;
        self.hold(view, t);
        self.committed = true;
        Ok(())
    }

    fn columns(&self, out: &mut Vec<String>) {
        for s in [
            "rotor.speed",
            "rotor.rpm",
            "rotor.azimuth",
            "rotor.thrust",
            "rotor.torque",
            "rotor.power",
            "generator.speed",
            "generator.torque",
            "generator.power",
            "blade.pitch",
            "wind.speed",
        ] {
            out.push(s.to_string());
        }
        for b in 1..=self.aero.rotor().blades {
            out.push(format!("blade{b}.root_Moop"));
            out.push(format!("blade{b}.root_Mip"));
        }
        if matches!(self.aero, Aero::Flexible(_)) {
            for b in 1..=self.aero.rotor().blades {
                out.push(format!("blade{b}.tip_oop"));
                out.push(format!("blade{b}.tip_ip"));
            }
        }
    }

    fn write(&self, out: &mut Vec<f64>) {
        let l = self.held.clone().unwrap_or_default();
        let g = &self.generator;
        let w = self.omega;
        out.extend_from_slice(&[
            w,
            w * 30.0 / std::f64::consts::PI,
            self.azimuth,
            l.thrust,
            l.torque,
            l.torque * w,
            g.ratio * w,
            g.generator_torque(w),
            g.electrical_power(w),
            self.pitch,
            self.last.wind_speed,
        ]);
        for b in 0..self.aero.rotor().blades {
            out.push(l.root_out_of_plane.get(b).copied().unwrap_or(0.0));
            out.push(l.root_in_plane.get(b).copied().unwrap_or(0.0));
        }
        out.extend_from_slice(&self.tips);
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// What [`build_turbine`] adds to the system.
pub struct Turbine {
    /// The rotor's aerodynamic, generator and controller load (after the PTOs).
    pub load: TurbineLoad,
    /// The low-speed shaft (after the case's joints).
    pub shaft: Joint,
    /// Flexible blades (after the case's beams) and their pitch bearings (with the beams' welds).
    pub blades: Vec<Beam>,
    /// One pitch bearing per flexible blade, welding it to the hub.
    pub pitch_bearings: Vec<Joint>,
    /// The rotor body's index.
    pub hub: usize,
}

/// Adds the blades' structural mass to the rotor body `b` (rigid blades; module docs of
/// [`crate::case::turbine`]): each blade a line mass along its coned axis from the hub radius
/// to the tip, with its rotary inertia about that axis.
fn lump_blades(
    b: &mut RigidBody,
    structure: &BladeStructure,
    rotor: &Rotor,
    apex: Vector3<f64>,
    azimuth: f64,
) {
    let (m_b, s1, s2) = structure.mass_moments(rotor.r_hub);
    let (j_axis, _, _) = {
        let polar = BladeStructure {
            stations: structure
                .stations
                .iter()
                .map(|s| crate::fea::blade_structure::StructureStation {
                    mass_per_length: s.torsional_inertia,
                    ..*s
                })
                .collect(),
        };
        polar.mass_moments(rotor.r_hub)
    };
    let mut parts: Vec<(f64, Vector3<f64>, Matrix3<f64>)> =
        vec![(b.mass, b.equilibrium, b.inertia_body)];
    for k in 0..rotor.blades {
        let (n, er, _) = rotor.turning_frame(azimuth, k);
        let (s_axis, _) = rotor.blade_axes(&n, &er);
        let cg = apex + s_axis * (s1 / m_b);
        // about the apex S2 (I − s sᵀ), about the blade's CG by the parallel-axis theorem
        let e = cg - apex;
        let about_apex = (Matrix3::identity() - s_axis * s_axis.transpose()) * s2
            + s_axis * s_axis.transpose() * j_axis;
        let own = about_apex - (Matrix3::identity() * e.norm_squared() - e * e.transpose()) * m_b;
        parts.push((m_b, cg, own));
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let cg = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass;
    let inertia = parts
        .iter()
        .map(|(m, c, j)| {
            let f = c - cg;
            j + (Matrix3::identity() * f.norm_squared() - f * f.transpose()) * *m
        })
        .sum::<Matrix3<f64>>();
    let shift = b.pose.q * (cg - b.equilibrium);
    b.mass = mass;
    b.inertia_body = inertia;
    b.equilibrium = cg;
    b.pose.r += shift;
    b.pose_n = b.pose;
}

/// After a static solve (which leaves the meshes at rest): every flexible blade node moves with
/// the hub's rigid motion, v = v_hub + ω × (x − r_hub), spin ω.
pub fn spin_blades(system: &mut System, hub: usize, blades: std::ops::Range<usize>) {
    let (r, tw) = (system.bodies[hub].pose.r, system.bodies[hub].twist);
    for beam in &mut system.beams[blades] {
        for i in 0..beam.n_nodes() {
            let v = tw.v + tw.w.cross(&(beam.x[i] - r));
            beam.v[6 * i..6 * i + 3].copy_from_slice(v.as_slice());
            beam.v[6 * i + 3..6 * i + 6].copy_from_slice(tw.w.as_slice());
        }
    }
}

/// The case's turbine, if it has a `[rotor]`: the blades' mass (rigid) or beams (flexible, the
/// system's beams `first_beam…`), the generator inertia and initial spin of the rotor body, the
/// shaft and pitch-bearing joints and the load. `out_dir` receives the controller's own files
/// (`<case>.RO*`, the input copy).
pub fn build_turbine(
    case: &LoadedCase,
    bodies: &mut [RigidBody],
    first_beam: usize,
    out_dir: &Path,
) -> Result<Option<Turbine>, String> {
    let c = &case.case;
    let Some(r) = &c.rotor else { return Ok(None) };
    let w = c.wind.as_ref().expect("validated: [rotor] has [wind]");
    let e = |m: String| format!("{}: {m}", case.path.display());
    let rotor = rotor_model(case, r, &e)?;
    let k = bodies
        .iter()
        .position(|b| b.name == r.body)
        .expect("validated rotor body");
    let nacelle = if r.nacelle == GROUND {
        None
    } else {
        Some(
            bodies
                .iter()
                .position(|b| b.name == r.nacelle)
                .expect("validated nacelle"),
        )
    };
    let apex = Vector3::from(r.apex);
    let (st, ct) = rotor.tilt.sin_cos();
    let n = Vector3::new(ct, 0.0, -st);
    let up = Vector3::new(st, 0.0, ct);
    let structure = read_structure(case, r, &e)?;
    let pitch_ref = r.pitch.to_radians();
    let parts = blade_parts(r, rotor, structure.as_ref(), bodies, k, apex, n, first_beam);
    let BladeParts {
        aero,
        blades,
        pitch_bearings,
        drives,
    } = parts;
    let nodal: Vec<Vec<f64>> = blades.iter().map(|b| vec![0.0; 6 * b.n_nodes()]).collect();
    let v_held = nodal.clone();
    let damping = vec![Vec::new(); blades.len()];
    let blade_count = r.blades;
    let (omega, j_axis) = spin_up(&mut bodies[k], r, n, apex);
    let shaft = shaft_joint(r, bodies, nacelle, k, blades.is_empty(), apex, n);
    let generator = generator(r, omega, j_axis);
    let controller = match &c.controller {
        Some(ct) => Some(load_controller(case, ct, out_dir, &e)?),
        None => None,
    };
    let wind = wind_model(w, apex);
    let load = TurbineLoad {
        aero,
        pitch_ref,
        drives,
        nodal,
        phis: vec![Vec::new(); blade_count],
        damping,
        v_held,
        wind,
        rho: w.air_density,
        rotor: k,
        nacelle,
        generator,
        controller,
        pitch: r.pitch.to_radians(),
        held: None,
        committed: false,
        tips: Vec::new(),
        n0: n,
        up0: up,
        omega,
        axis: n,
        azimuth: r.azimuth,
        last: Measurements::default(),
        nacelle_rates: None,
    };
    Ok(Some(Turbine {
        load,
        shaft,
        blades,
        pitch_bearings,
        hub: k,
    }))
}

/// The `[rotor]`'s aerodynamic model: the blade file's stations and polars, the geometry
/// (cone, tilt in radians) and the BEM switches.
fn rotor_model(
    case: &LoadedCase,
    r: &RotorSpec,
    e: &dyn Fn(String) -> String,
) -> Result<Rotor, String> {
    let blade = case
        .resolve_file(&r.blade)
        .map_err(|m| e(format!("[rotor] blade: {m}")))?;
    let (stations, polars) = read_blade(&blade, r.tip_radius - r.hub_radius)
        .map_err(|m| e(format!("[rotor] blade: {m}")))?;
    let options = BemOptions {
        tip_loss: r.tip_loss,
        hub_loss: r.hub_loss,
        tangential_induction: r.tangential_induction,
        drag_in_axial_induction: r.drag_in_induction,
        drag_in_tangential_induction: r.drag_in_induction,
        skewed_wake: r.skewed_wake,
    };
    Ok(Rotor {
        blades: r.blades,
        r_hub: r.hub_radius,
        r_tip: r.tip_radius,
        cone: r.precone.to_radians(),
        tilt: r.shaft_tilt.to_radians(),
        stations,
        polars,
        options,
    })
}

/// The `[rotor] structure` file, when given.
fn read_structure(
    case: &LoadedCase,
    r: &RotorSpec,
    e: &dyn Fn(String) -> String,
) -> Result<Option<BladeStructure>, String> {
    match &r.structure {
        Some(f) => {
            let path = case
                .resolve_file(f)
                .map_err(|m| e(format!("[rotor] structure: {m}")))?;
            Ok(Some(
                BladeStructure::read(&path, r.tip_radius - r.hub_radius)
                    .map_err(|m| e(format!("[rotor] structure: {m}")))?,
            ))
        }
        None => Ok(None),
    }
}

/// What [`blade_parts`] makes: the aerodynamic model and, for flexible blades, their beams,
/// pitch-bearing joints and pitch drives (empty for a rigid rotor).
struct BladeParts {
    aero: Aero,
    blades: Vec<Beam>,
    pitch_bearings: Vec<Joint>,
    drives: Vec<Arc<Drive>>,
}

/// The blades: rigid (their mass lumped into the rotor body when a structure is given) or
/// flexible (one beam per blade on a driven pitch bearing welded to the rotor body).
#[allow(clippy::too_many_arguments)]
fn blade_parts(
    r: &RotorSpec,
    rotor: Rotor,
    structure: Option<&BladeStructure>,
    bodies: &mut [RigidBody],
    k: usize,
    apex: Vector3<f64>,
    n: Vector3<f64>,
    first_beam: usize,
) -> BladeParts {
    let azimuth = r.azimuth.to_radians();
    let pitch_ref = r.pitch.to_radians();
    let mut blades = Vec::new();
    let mut pitch_bearings = Vec::new();
    let mut drives = Vec::new();
    let aero = match (structure, r.rigid) {
        (Some(s), true) => {
            lump_blades(&mut bodies[k], s, &rotor, apex, azimuth);
            Aero::Rigid(RigidRotorAero::new(
                rotor,
                apex,
                bodies[k].equilibrium,
                azimuth,
            ))
        }
        (None, _) => Aero::Rigid(RigidRotorAero::new(
            rotor,
            apex,
            bodies[k].equilibrium,
            azimuth,
        )),
        (Some(s), false) => {
            let a = FlexibleRotorAero::new(
                rotor,
                k,
                apex,
                bodies[k].equilibrium,
                azimuth,
                first_beam,
                r.blade_elements,
            );
            let length = r.tip_radius - r.hub_radius;
            for (i, bl) in a.blades.iter().enumerate() {
                // each element's section averaged over its span (f its mid-point fraction)
                let half = 0.5 * length / r.blade_elements as f64;
                blades.push(Beam::through(
                    format!("blade{}", i + 1),
                    bl.nodes.clone(),
                    n,
                    |f| {
                        s.element_section(
                            f * length - half,
                            f * length + half,
                            pitch_ref,
                            r.blade_damping,
                        )
                    },
                ));
                let drive = Arc::new(Drive::default());
                let mut j = Joint::between(
                    format!("{}.pitch{}", r.body, i + 1),
                    JointType::Fixed,
                    Attachment::Body {
                        body: k,
                        s: bl.root - bodies[k].equilibrium,
                    },
                    Attachment::BeamNode {
                        beam: first_beam + i,
                        node: 0,
                    },
                    bl.axis,
                );
                j.drive = Some(drive.clone());
                drives.push(drive);
                pitch_bearings.push(j);
            }
            Aero::Flexible(a)
        }
    };
    BladeParts {
        aero,
        blades,
        pitch_bearings,
        drives,
    }
}

/// The generator's inertia on the low-speed shaft, J_gen·N², added to the rotor body about the
/// shaft axis n, and the initial spin ω = rpm·π/30 about +n through the apex. Returns ω (rad/s)
/// and the rotor's inertia about n.
fn spin_up(b: &mut RigidBody, r: &RotorSpec, n: Vector3<f64>, apex: Vector3<f64>) -> (f64, f64) {
    b.inertia_body += n * n.transpose() * (r.generator_inertia * r.gearbox_ratio * r.gearbox_ratio);
    let omega = r.speed * std::f64::consts::PI / 30.0;
    b.twist.w += n * omega;
    b.twist.v += (n * omega).cross(&(b.pose.r - apex));
    let j_axis = (n.transpose() * b.inertia_body * n)[0];
    (omega, j_axis)
}

/// The low-speed shaft: a revolute joint about n through the apex, `<body>.shaft`.
///
/// The shaft's rows: the axis on one side, its two normals on the other. With rigid blades
/// the axis goes on the rotor and the normals on the nacelle, so that no row turns with the
/// spin and kept factors stay exact (with its normals on the rotor, factors kept over 10
/// steps of a rotor turning 0.02 rad a step contract the updates by only ~0.2 an iterate).
/// Flexible blades keep the normals on the rotor: their turning group turns the kept factors'
/// rotor blocks, which then matches those rows' rotor columns.
fn shaft_joint(
    r: &RotorSpec,
    bodies: &[RigidBody],
    nacelle: Option<usize>,
    k: usize,
    rigid_blades: bool,
    apex: Vector3<f64>,
    n: Vector3<f64>,
) -> Joint {
    let (nac, hub) = (
        nacelle.map(|i| (i, bodies[i].equilibrium)),
        Some((k, bodies[k].equilibrium)),
    );
    let (side_a, side_b) = if rigid_blades { (hub, nac) } else { (nac, hub) };
    Joint::new(
        format!("{}.shaft", r.body),
        JointType::Revolute,
        side_a,
        side_b,
        apex,
        n,
    )
}

/// The generator: its torque law (held speed with gain [`HOLD_GAIN`]·J, or a constant torque),
/// gearbox ratio and efficiency (percent in the case file, a fraction here).
fn generator(r: &RotorSpec, omega: f64, j_axis: f64) -> Generator {
    let law = if r.fixed_speed {
        GeneratorLaw::Hold {
            speed: omega,
            gain: HOLD_GAIN * j_axis,
        }
    } else {
        GeneratorLaw::Torque(r.generator_torque)
    };
    Generator {
        law,
        ratio: r.gearbox_ratio,
        efficiency: r.generator_efficiency / 100.0,
    }
}

/// The `[controller]`'s DISCON library, loaded with its input file (or a copy with the
/// `overrides`, `<case>.DISCON.IN` in `out_dir`); its own files go to `out_dir/<case>.RO*`.
fn load_controller(
    case: &LoadedCase,
    ct: &ControllerSpec,
    out_dir: &Path,
    e: &dyn Fn(String) -> String,
) -> Result<Discon, String> {
    let lib = case
        .resolve_file(&ct.library)
        .map_err(|m| e(format!("[controller] library: {m}")))?;
    let input = case
        .resolve_file(&ct.input)
        .map_err(|m| e(format!("[controller] input: {m}")))?;
    std::fs::create_dir_all(out_dir).map_err(|m| format!("{}: {m}", out_dir.display()))?;
    let input = if ct.overrides.is_empty() {
        input
    } else {
        let o: Vec<(String, crate::control::discon_input::Value)> = ct
            .overrides
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        crate::control::discon_input::write_with_overrides(
            &input,
            &o,
            &out_dir.join(format!("{}.DISCON.IN", case.name)),
        )
        .map_err(e)?
    };
    Discon::load(&lib, &input, &out_dir.join(format!("{}.RO", case.name)))
        .map_err(|m| e(format!("[controller]: {m}")))
}

/// The `[wind]`: steady or steps, the shear's reference height (default the rotor apex).
fn wind_model(w: &WindSpec, apex: Vector3<f64>) -> Wind {
    let history = match w.kind {
        WindKind::Steady => WindHistory::Steady(w.speed.expect("validated")),
        WindKind::Steps => WindHistory::Steps(
            w.times.clone().expect("validated"),
            w.speeds.clone().expect("validated"),
        ),
    };
    Wind {
        history,
        reference_height: w.reference_height.unwrap_or(apex.z),
        shear: w.shear_exponent,
    }
}
