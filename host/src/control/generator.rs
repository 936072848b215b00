//! The generator's torque on the low-speed shaft of a direct-drive or geared drivetrain, between
//! the rotor body and the nacelle, about the shaft axis n:
//!
//!   τ = N τ_g   (the high-speed-shaft torque τ_g of the controller's demand, or a constant),
//!   τ = D (Ω − Ω₀)   (a speed held at Ω₀: a stiff regulator, D = [`HOLD_GAIN`] J, J the
//!                     rotor's inertia about n, so its time constant is 1/HOLD_GAIN s),
//!
//! with Ω = (ω_rotor − ω_nacelle)·n the rotor speed and N the gearbox ratio. It acts as
//! −τ n on the rotor and +τ n on the nacelle; the generator speed is N Ω, the mechanical power
//! τ Ω and the electrical power η τ Ω (η the generator efficiency). The generator's inertia
//! J_g, seen on the low-speed shaft as N² J_g, is part of the rotor body's.

/// D/J of the held speed (1/s): the regulator's time constant is 1 ms, far below any step, and
/// the steady speed error is Q_aero/D (1e-4 rad/s for the IEA 15 MW at rated).
pub const HOLD_GAIN: f64 = 1000.0;

/// How the torque is set (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GeneratorLaw {
    /// τ_g on the high-speed shaft (N·m): a constant, or the controller's last demand.
    Torque(f64),
    /// The speed held by a stiff regulator, τ = D (Ω − Ω₀) (a case's fixed rotor speed).
    Hold {
        /// Ω₀, the held rotor speed (rad/s).
        speed: f64,
        /// D, the regulator's gain (N·m·s; [`HOLD_GAIN`] times the rotor's inertia).
        gain: f64,
    },
}

/// The drivetrain (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Generator {
    /// How the torque is set: the controller's (or a constant) demand, or a held speed.
    pub law: GeneratorLaw,
    /// Gearbox ratio N (generator speed over rotor speed; 1 for a direct drive, > 0).
    pub ratio: f64,
    /// Generator efficiency η, a fraction in (0, 1] (the case's percentage / 100).
    pub efficiency: f64,
}

impl Generator {
    /// The low-speed-shaft torque τ at rotor speed Ω (rad/s).
    pub fn shaft_torque(&self, omega: f64) -> f64 {
        match self.law {
            GeneratorLaw::Torque(tg) => self.ratio * tg,
            GeneratorLaw::Hold { speed, gain } => gain * (omega - speed),
        }
    }

    /// ∂τ/∂Ω (the damping the iteration matrix takes).
    pub fn damping(&self) -> f64 {
        match self.law {
            GeneratorLaw::Torque(_) => 0.0,
            GeneratorLaw::Hold { gain, .. } => gain,
        }
    }

    /// The high-speed-shaft torque τ/N (N·m) at rotor speed Ω.
    pub fn generator_torque(&self, omega: f64) -> f64 {
        self.shaft_torque(omega) / self.ratio
    }

    /// Electrical power η τ Ω (W).
    pub fn electrical_power(&self, omega: f64) -> f64 {
        self.efficiency * self.shaft_torque(omega) * omega
    }
}
