//! The linear frequency-domain response of a case — its RAOs and the mean power its PTOs absorb
//! — from the same coefficients, bodies, joints and PTOs its time-domain runs use: the curve a
//! sweep's statistics are drawn against.
//!
//! The case's system is built and linearized about its initial state
//! ([`System::linearization`]: K = −∂Q/∂q + K_c, R = −∂Q/∂v, M (the bodies' and meshes' mass
//! and A∞), Φ_q). For a wave of unit amplitude e^{iωt} from the case's direction β, with the
//! coefficient file's A(ω), B(ω) (linear in ω between the file's frequencies) and X(ω, β) (as
//! the time-domain excitation interpolates it, [`excitation_coefficients`]):
//!
//! ```text
//!   Z(ω) = K − ω² (M − A∞ + A(ω)) + iω (R + B(ω)),
//!   (Nᵀ Z N) ŷ = Nᵀ F(ω),   q̂ = N ŷ,   F = X(ω, β) on the dof of the hydro bodies,
//! ```
//!
//! N an orthonormal basis of the null space of Φ_q ([`constraint_basis`]): the motions the joints
//! allow. A, B, A∞ and X act on the dof of the free hydro bodies with their body-to-body blocks
//! (none with `[hydro] body_to_body = false`, as in the runs). A column's complex amplitude per
//! metre of wave: position columns `<body>.x` … `.rz` are q̂ of their dof (rotations: small
//! angles), velocity columns `.vx` … `.wz` are iω q̂. The mean power a PTO absorbs in the
//! component (ω, a):
//!
//! ```text
//!   P = ½ ω² Re(q̂ᴴ R_p q̂) a²,
//! ```
//!
//! R_p its damping tangent ([`System::load_tangent`]; c jᵀj for a linear damper); over the
//! components of an irregular sea the powers and the variances (|ĉ|² a²/2) add.
//!
//! K holds the joints' geometric stiffness K_c = ∂(Φ_qᵀλ)/∂q of the reactions at rest
//! ([`System::geometric_stiffness`]), which the time step's Newton matrix leaves out: a hinged
//! flap whose CG swings under the net vertical force ρgV − mg gets its stiffness (ρgV − mg)·lever
//! from it (OSWEC: without it the pitch near resonance is off by a factor of ten).
//!
//! What it leaves out, by construction: the time-domain radiation's truncations (the kernel's
//! length, B(ω) beyond the file's last frequency), quadratic drag (its linearization at rest is
//! zero), the slope of nonlinear PTO tables beyond the initial state, the ramp and transients.
//!
//! [`System::linearization`]: crate::mbd::System::linearization
//! [`System::load_tangent`]: crate::mbd::System::load_tangent
//! [`System::geometric_stiffness`]: crate::mbd::System::geometric_stiffness

use crate::case::LoadedCase;
use crate::coupling::load::HydroLoad;
use crate::mbd::modal::constraint_basis;
use crate::mbd::owner::Krm;
use crate::mbd::pto::PtoLoad;
use crate::sweep::stats::{Stat, StatSpec};
use hydrofmu::bem::BemData;
use hydrofmu::forces::excitation::excitation_coefficients;
use hydrofmu::waves::{Ramp, WaveComponent, WaveField};
use nalgebra::{Complex, DMatrix, DVector};

/// A complex amplitude.
pub type C64 = Complex<f64>;

/// What a column's amplitude is made of: a dof's position or its velocity.
#[derive(Clone, Copy, Debug)]
enum Quantity {
    Position(usize),
    Velocity(usize),
}

/// A case linearized for frequency-domain solutions (module docs).
pub struct FrequencyDomain {
    /// Number of dof n.
    n: usize,
    /// K (n × n).
    k: DMatrix<f64>,
    /// R (n × n).
    r: DMatrix<f64>,
    /// M − A∞ (n × n): the mass without the radiation's infinite-frequency part.
    mass: DMatrix<f64>,
    /// N (n × n_free).
    basis: DMatrix<f64>,
    /// The coefficients as the runs use them.
    bem: BemData,
    /// (BEM body, first dof) of each free hydro body.
    hydro: Vec<(usize, usize)>,
    /// β (rad).
    beta: f64,
    /// The wave components of the case's sea (regular: one; still water: none).
    components: Vec<WaveComponent>,
    /// Output columns with a frequency-domain amplitude.
    columns: Vec<(String, Quantity)>,
    /// Per PTO: its power column and its damping tangent R_p (n × n).
    dampers: Vec<(String, DMatrix<f64>)>,
}

fn err(case: &LoadedCase, msg: impl std::fmt::Display) -> String {
    format!("{}: frequency-domain response: {msg}", case.path.display())
}

impl FrequencyDomain {
    /// Builds and linearizes `case` (module docs). Err when the case has no `[hydro]`, when its
    /// coefficients or waves do not load, or when the linearization fails.
    pub fn of_case(case: &LoadedCase) -> Result<FrequencyDomain, String> {
        let bem = crate::run::hydro::adapted_coefficients(case)?;
        let scratch = std::env::temp_dir();
        let mut built = crate::run::build(case, &scratch)?;
        let sys = &mut built.system;
        let lin = sys.linearization().map_err(|e| err(case, e))?;
        let n = lin.n;
        let kc = sys.geometric_stiffness().map_err(|e| err(case, e))?;
        let basis = constraint_basis(n, lin.m, &lin.jacobian).map_err(|e| err(case, e))?;
        let layout = sys.layout();
        let mut mass = DMatrix::from_row_slice(n, n, &lin.mass);
        let mut hydro = Vec::new();
        let mut dampers = Vec::new();
        for (index, load) in sys.loads.iter().enumerate() {
            if let Some(h) = load.as_any().downcast_ref::<HydroLoad>() {
                hydro = h
                    .body_of_bem
                    .iter()
                    .enumerate()
                    .filter_map(|(b, &s)| layout.body(s).map(|o| (b, o)))
                    .collect();
                let a_inf = h.coupling.added_mass();
                for &(bi, oi) in &hydro {
                    for &(bj, oj) in &hydro {
                        for r in 0..6 {
                            for c in 0..6 {
                                mass[(oi + r, oj + c)] -= a_inf[[6 * bi + r, 6 * bj + c]];
                            }
                        }
                    }
                }
            } else if let Some(p) = load.as_any().downcast_ref::<PtoLoad>() {
                let f = Krm {
                    k: 0.0,
                    r: 1.0,
                    m: 0.0,
                };
                let rp = DMatrix::from_row_slice(n, n, &sys.load_tangent(index, f));
                dampers.push((format!("{}.power", p.pto.name), rp));
            }
        }
        let mut columns = Vec::new();
        for (i, b) in sys.bodies.iter().enumerate() {
            let Some(o) = layout.body(i) else { continue };
            for (d, s) in ["x", "y", "z", "rx", "ry", "rz"].iter().enumerate() {
                columns.push((format!("{}.{s}", b.name), Quantity::Position(o + d)));
            }
            for (d, s) in ["vx", "vy", "vz", "wx", "wy", "wz"].iter().enumerate() {
                columns.push((format!("{}.{s}", b.name), Quantity::Velocity(o + d)));
            }
        }
        let spec = crate::run::wave_spec(case)?;
        let field = WaveField::new(spec, Ramp::none(), bem.water_depth, bem.g)
            .map_err(|e| err(case, format!("[waves]: {e}")))?;
        if field.elevation_record().is_some() {
            return Err(err(
                case,
                "an imported elevation record has no wave components; use regular or irregular \
                 waves",
            ));
        }
        Ok(FrequencyDomain {
            n,
            k: DMatrix::from_row_slice(n, n, &lin.k) + DMatrix::from_row_slice(n, n, &kc),
            r: DMatrix::from_row_slice(n, n, &lin.r),
            mass,
            basis,
            bem,
            hydro,
            beta: field.direction(),
            components: field.components().to_vec(),
            columns,
            dampers,
        })
    }

    /// The wave components of the case's sea (ω, amplitude, phase, k).
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// q̂ (n dof) per metre of wave amplitude at `omega` (rad/s), the wave's phase 0 at the
    /// origin (module docs). Err when Nᵀ Z N is singular there or the heading is not in the file.
    pub fn response(&self, omega: f64) -> Result<DVector<C64>, String> {
        let (n, d) = (self.n, &self.bem);
        let w2 = omega * omega;
        let mut z = DMatrix::from_fn(n, n, |r, c| {
            C64::new(
                self.k[(r, c)] - w2 * self.mass[(r, c)],
                omega * self.r[(r, c)],
            )
        });
        let (i, s) = d.omega_bracket(omega);
        let lin = |a: f64, b: f64| (1.0 - s) * a + s * b;
        let x = excitation_coefficients(d, omega, self.beta).map_err(|e| e.to_string())?;
        let mut f = DVector::from_element(n, C64::new(0.0, 0.0));
        for &(bi, oi) in &self.hydro {
            for r in 0..6 {
                f[oi + r] = x[6 * bi + r];
            }
            for &(bj, oj) in &self.hydro {
                for r in 0..6 {
                    for c in 0..6 {
                        let (rr, cc) = (6 * bi + r, 6 * bj + c);
                        let a = lin(d.added_mass[[i, rr, cc]], d.added_mass[[i + 1, rr, cc]]);
                        let b = lin(
                            d.radiation_damping[[i, rr, cc]],
                            d.radiation_damping[[i + 1, rr, cc]],
                        );
                        z[(oi + r, oj + c)] += C64::new(-w2 * a, omega * b);
                    }
                }
            }
        }
        let nb = self.basis.map(|v| C64::new(v, 0.0));
        let zr = nb.transpose() * z * &nb;
        let y = zr
            .lu()
            .solve(&(nb.transpose() * f))
            .ok_or_else(|| format!("the constrained system is singular at ω = {omega} rad/s"))?;
        Ok(nb * y)
    }

    /// The complex amplitude of output `column` in the motion `q` at `omega` (module docs); None
    /// for a column that is not a body position or velocity.
    pub fn column(&self, q: &DVector<C64>, omega: f64, column: &str) -> Option<C64> {
        let (_, quantity) = self.columns.iter().find(|(c, _)| c == column)?;
        Some(match *quantity {
            Quantity::Position(d) => q[d],
            Quantity::Velocity(d) => C64::new(0.0, omega) * q[d],
        })
    }

    /// The mean power (W per m² of wave amplitude) the PTO of power column `column`
    /// (`<pto>.power`) absorbs in the motion `q` at `omega`: ½ ω² Re(q̂ᴴ R_p q̂); None for another
    /// column.
    pub fn power(&self, q: &DVector<C64>, omega: f64, column: &str) -> Option<f64> {
        let (_, rp) = self.dampers.iter().find(|(c, _)| c == column)?;
        let rq = rp.map(|v| C64::new(v, 0.0)) * q;
        let e: C64 = q.iter().zip(rq.iter()).map(|(a, b)| a.conj() * b).sum();
        Some(0.5 * omega * omega * e.re)
    }

    /// The frequency-domain value of a sweep statistic of the case's sea (the steady state, no
    /// transient): amplitude |ĉ| a and phase arg ĉ (degrees, relative to the wave's cos ωt at
    /// the origin) in a regular wave; std √(Σ |ĉ_c|² a_c²/2) and significant 4·std; mean of a
    /// PTO power column Σ P_c; mean of a motion column 0 (the linear response has none). None
    /// where the theory gives no value (max, min; amplitude and phase in an irregular sea; a
    /// column it does not model). Err when a solve fails.
    pub fn statistic(&self, spec: &StatSpec) -> Result<Option<f64>, String> {
        self.statistic_in(spec, &self.components)
    }

    /// [`FrequencyDomain::statistic`] in another sea of the same direction: `comps` (ω,
    /// amplitude, phase; k is not used) — e.g. one regular wave of any period.
    pub fn statistic_in(
        &self,
        spec: &StatSpec,
        comps: &[WaveComponent],
    ) -> Result<Option<f64>, String> {
        let regular = comps.len() == 1;
        let mut var = 0.0;
        let mut power = 0.0;
        let mut first = None;
        for c in comps {
            let q = self.response(c.omega)?;
            if let Some(p) = self.power(&q, c.omega, &spec.column) {
                power += p * c.amplitude * c.amplitude;
                continue;
            }
            let Some(z) = self.column(&q, c.omega, &spec.column) else {
                return Ok(None);
            };
            let z = z * C64::from_polar(c.amplitude, c.phase);
            var += 0.5 * z.norm_sqr();
            first.get_or_insert(z);
        }
        let is_power = self.dampers.iter().any(|(c, _)| *c == spec.column);
        Ok(match spec.stat {
            Stat::Mean => Some(if is_power { power } else { 0.0 }),
            Stat::Std if !is_power => Some(var.sqrt()),
            Stat::Significant if !is_power => Some(4.0 * var.sqrt()),
            Stat::Amplitude if regular && !is_power => first.map(|z| z.norm()),
            Stat::Phase if regular && !is_power => first.map(|z| z.arg().to_degrees()),
            _ => None,
        })
    }
}
