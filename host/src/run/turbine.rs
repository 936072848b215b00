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
//! with the new pitch, and held over the step. The generator torque is evaluated at every Newton
//! iterate (with its damping in the iteration matrix when the speed is held).
//!
//! Output columns: `rotor.speed` (rad/s), `rotor.rpm`, `rotor.azimuth` (deg, blade 1, 0 up),
//! `rotor.thrust` (N), `rotor.torque` (aerodynamic, N·m), `rotor.power` (aerodynamic, W),
//! `generator.speed` (rad/s, HSS), `generator.torque` (N·m, HSS), `generator.power` (electrical,
//! W), `blade.pitch` (rad), `wind.speed` (free wind at the apex, m/s), `blade<k>.root_Moop` and
//! `blade<k>.root_Mip` (aerodynamic root moments out of and in the rotor plane, N·m).

use crate::aero::blade_file::read_blade;
use crate::aero::{BemOptions, RigidRotorAero, Rotor, RotorLoads, Wind, WindHistory};
use crate::case::turbine::WindKind;
use crate::case::{LoadedCase, GROUND};
use crate::control::generator::HOLD_GAIN;
use crate::control::{Discon, Generator, GeneratorLaw, Measurements};
use crate::mbd::owner::{Krm, Pattern, Sink, View};
use crate::mbd::{Joint, JointType, Load, RigidBody, SolverError};
use nalgebra::Vector3;
use std::path::Path;

/// The rotor, its drivetrain and controller as one load (module docs).
pub struct TurbineLoad {
    aero: RigidRotorAero,
    wind: Wind,
    rho: f64,
    rotor: usize,
    nacelle: Option<usize>,
    generator: Generator,
    controller: Option<Discon>,
    pitch: f64,
    /// The aerodynamic loads held over the step (None before the first evaluation).
    held: Option<RotorLoads>,
    /// Shaft axis and the upward normal to it at reference (for the azimuth).
    n0: Vector3<f64>,
    up0: Vector3<f64>,
    // outputs at the last evaluation
    omega: f64,
    axis: Vector3<f64>,
    azimuth: f64,
    last: Measurements,
}

impl TurbineLoad {
    fn state(&self, bodies: &[RigidBody]) -> (f64, Vector3<f64>) {
        let r = &bodies[self.rotor];
        let n = self.aero.axis(&r.pose.q);
        let wn = self.nacelle.map(|i| bodies[i].twist.w).unwrap_or_default();
        ((r.twist.w - wn).dot(&n), n)
    }

    fn aero_loads(&self, bodies: &[RigidBody], t: f64) -> RotorLoads {
        let r = &bodies[self.rotor];
        self.aero.loads(&r.pose.r, &r.pose.q, &r.twist.v, &r.twist.w, &self.wind, t, self.pitch, self.rho)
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
            blades: self.aero.rotor.blades,
            rotor_speed: omega,
            generator_speed: g.ratio * omega,
            generator_torque: g.generator_torque(omega),
            shaft_power: g.shaft_torque(omega) * omega,
            electrical_power: g.electrical_power(omega),
            wind_speed: self.hub_wind(bodies, t),
            nacelle_angular_acceleration: 0.0,
        }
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
    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        if view.statics {
            // a static solve holds the bodies: no rotor loads (and none kept for the run)
            return Ok(());
        }
        if self.held.is_none() {
            self.held = Some(self.aero_loads(view.bodies, t));
            self.last.wind_speed = self.hub_wind(view.bodies, t);
        }
        let (omega, n) = self.state(view.bodies);
        let tau = self.generator.shaft_torque(omega);
        if let Some(o) = view.layout.body(self.rotor) {
            let l = self.held.as_ref().expect("held loads");
            for d in 0..3 {
                q[o + d] += l.force[d];
                q[o + 3 + d] += l.moment[d] - tau * n[d];
            }
        }
        if let Some(o) = self.nacelle.and_then(|i| view.layout.body(i)) {
            for d in 0..3 {
                q[o + 3 + d] += tau * n[d];
            }
        }
        self.omega = omega;
        self.axis = n;
        let r = &view.bodies[self.rotor];
        let e = self.aero.blade1_radial(&r.pose.q);
        let e = self.nacelle.map(|i| view.bodies[i].pose.q.inverse() * e).unwrap_or(e);
        self.azimuth = e.dot(&self.n0.cross(&self.up0)).atan2(e.dot(&self.up0)).to_degrees().rem_euclid(360.0);
        Ok(())
    }

    /// R = D n nᵀ (rotor, rotor), −D n nᵀ (rotor, nacelle), … of a held speed.
    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let d = self.generator.damping() * f.r;
        if d == 0.0 {
            return;
        }
        let n = self.axis;
        let nn = n * n.transpose() * d;
        let local: Vec<f64> = (0..9).map(|k| nn[(k / 3, k % 3)]).collect();
        let sides = [(Some(self.rotor), 1.0), (self.nacelle, -1.0)];
        for (bi, si) in sides {
            let Some(oi) = bi.and_then(|i| view.layout.body(i)) else { continue };
            for (bj, sj) in sides {
                let Some(oj) = bj.and_then(|i| view.layout.body(i)) else { continue };
                sink.add_block(oi + 3, oj + 3, 3, 3, &local, 3, si * sj);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        if self.generator.damping() == 0.0 {
            return;
        }
        let offsets: Vec<usize> = [Some(self.rotor), self.nacelle].iter().filter_map(|b| b.and_then(|i| view.layout.body(i))).collect();
        for &oi in &offsets {
            for &oj in &offsets {
                out.block(oi + 3..oi + 6, oj + 3..oj + 6);
            }
        }
    }

    /// The controller's call and the aerodynamic loads at t_n (module docs).
    fn commit(&mut self, view: &View, t: f64, h: f64) -> Result<(), SolverError> {
        let m = self.measurements(view.bodies, t, h);
        if let Some(c) = self.controller.as_mut() {
            let d = c.step(&m).map_err(SolverError::Load)?;
            self.pitch = d.pitch;
            self.generator.law = GeneratorLaw::Torque(d.generator_torque);
        }
        self.last = m;
        self.held = Some(self.aero_loads(view.bodies, t));
        Ok(())
    }

    fn columns(&self, out: &mut Vec<String>) {
        for s in ["rotor.speed", "rotor.rpm", "rotor.azimuth", "rotor.thrust", "rotor.torque", "rotor.power", "generator.speed", "generator.torque", "generator.power", "blade.pitch", "wind.speed"] {
            out.push(s.to_string());
        }
        for b in 1..=self.aero.rotor.blades {
            out.push(format!("blade{b}.root_Moop"));
            out.push(format!("blade{b}.root_Mip"));
        }
    }

    fn write(&self, out: &mut Vec<f64>) {
        let l = self.held.clone().unwrap_or_default();
        let g = &self.generator;
        let w = self.omega;
        out.extend_from_slice(&[w, w * 30.0 / std::f64::consts::PI, self.azimuth, l.thrust, l.torque, l.torque * w, g.ratio * w, g.generator_torque(w), g.electrical_power(w), self.pitch, self.last.wind_speed]);
        for b in 0..self.aero.rotor.blades {
            out.push(l.root_out_of_plane.get(b).copied().unwrap_or(0.0));
            out.push(l.root_in_plane.get(b).copied().unwrap_or(0.0));
        }
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// The case's turbine, if it has a `[rotor]`: adds the shaft joint to `joints`, the generator
/// inertia and initial spin to the rotor body, and returns the load. `out_dir` receives the
/// controller's own files (`<case>.RO*`).
pub fn build_turbine(case: &LoadedCase, bodies: &mut [RigidBody], joints: &mut Vec<Joint>, out_dir: &Path) -> Result<Option<TurbineLoad>, String> {
    let c = &case.case;
    let Some(r) = &c.rotor else { return Ok(None) };
    let w = c.wind.as_ref().expect("validated: [rotor] has [wind]");
    let e = |m: String| format!("{}: {m}", case.path.display());
    let blade = case.resolve_file(&r.blade).map_err(|m| e(format!("[rotor] blade: {m}")))?;
    let (stations, polars) = read_blade(&blade, r.tip_radius - r.hub_radius).map_err(|m| e(format!("[rotor] blade: {m}")))?;
    let options = BemOptions { tip_loss: r.tip_loss, hub_loss: r.hub_loss, tangential_induction: r.tangential_induction, drag_in_axial_induction: r.drag_in_induction, drag_in_tangential_induction: r.drag_in_induction };
    let rotor = Rotor { blades: r.blades, r_hub: r.hub_radius, r_tip: r.tip_radius, cone: r.precone.to_radians(), tilt: r.shaft_tilt.to_radians(), stations, polars, options };
    let k = bodies.iter().position(|b| b.name == r.body).expect("validated rotor body");
    let nacelle = if r.nacelle == GROUND { None } else { Some(bodies.iter().position(|b| b.name == r.nacelle).expect("validated nacelle")) };
    let apex = Vector3::from(r.apex);
    let (st, ct) = rotor.tilt.sin_cos();
    let n = Vector3::new(ct, 0.0, -st);
    let up = Vector3::new(st, 0.0, ct);
    let aero = RigidRotorAero::new(rotor, apex, bodies[k].equilibrium, r.azimuth.to_radians());
    // the generator's inertia on the low-speed shaft, the initial spin about +n through the apex
    let b = &mut bodies[k];
    b.inertia_body += n * n.transpose() * (r.generator_inertia * r.gearbox_ratio * r.gearbox_ratio);
    let omega = r.speed * std::f64::consts::PI / 30.0;
    b.twist.w += n * omega;
    b.twist.v += (n * omega).cross(&(b.pose.r - apex));
    let j_axis = (n.transpose() * b.inertia_body * n)[0];
    joints.push(Joint::new(format!("{}.shaft", r.body), JointType::Revolute, nacelle.map(|i| (i, bodies[i].equilibrium)), Some((k, bodies[k].equilibrium)), apex, n));
    let law = if r.fixed_speed { GeneratorLaw::Hold { speed: omega, gain: HOLD_GAIN * j_axis } } else { GeneratorLaw::Torque(r.generator_torque) };
    let generator = Generator { law, ratio: r.gearbox_ratio, efficiency: r.generator_efficiency / 100.0 };
    let controller = match &c.controller {
        Some(ct) => {
            let lib = case.resolve_file(&ct.library).map_err(|m| e(format!("[controller] library: {m}")))?;
            let input = case.resolve_file(&ct.input).map_err(|m| e(format!("[controller] input: {m}")))?;
            std::fs::create_dir_all(out_dir).map_err(|m| format!("{}: {m}", out_dir.display()))?;
            let input = if ct.overrides.is_empty() {
                input
            } else {
                let o: Vec<(String, crate::control::discon_input::Value)> = ct.overrides.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
                crate::control::discon_input::write_with_overrides(&input, &o, &out_dir.join(format!("{}.DISCON.IN", case.name))).map_err(|m| e(m))?
            };
            Some(Discon::load(&lib, &input, &out_dir.join(format!("{}.RO", case.name))).map_err(|m| e(format!("[controller]: {m}")))?)
        }
        None => None,
    };
    let history = match w.kind {
        WindKind::Steady => WindHistory::Steady(w.speed.expect("validated")),
        WindKind::Steps => WindHistory::Steps(w.times.clone().expect("validated"), w.speeds.clone().expect("validated")),
    };
    let wind = Wind { history, reference_height: w.reference_height.unwrap_or(apex.z), shear: w.shear_exponent };
    Ok(Some(TurbineLoad {
        aero,
        wind,
        rho: w.air_density,
        rotor: k,
        nacelle,
        generator,
        controller,
        pitch: r.pitch.to_radians(),
        held: None,
        n0: n,
        up0: up,
        omega,
        axis: n,
        azimuth: r.azimuth,
        last: Measurements::default(),
    }))
}
