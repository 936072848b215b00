//! The solver's typed errors, so that step control and diagnostics can tell a singular matrix
//! from a Newton iteration that did not converge, from bad input or a failing load (the
//! hydrodynamic coupling, a controller). `Display` gives the message the command prints.

/// Why a solve, a step or a set-up of the multibody system failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The Newton (or static) matrix could not be factored: a body without mass or inertia, a
    /// free node without mass or stiffness, or redundant joints. `detail` says where it was found.
    Singular {
        /// What was being solved and what is likely wrong.
        detail: String,
    },
    /// Newton's iteration did not reach the tolerance in the iteration limit.
    NotConverged {
        /// Time the step was to reach (s).
        t: f64,
        /// Last position update (m or rad, scaled as the convergence test scales it).
        update: f64,
        /// Last constraint violation max |Φ| (m or rad).
        violation: f64,
        /// Iterations taken.
        iterations: usize,
    },
    /// Bad input found by the solver (a node index out of range, an entry outside the matrix
    /// pattern, a joint type an attachment cannot take).
    Input(String),
    /// A load failed to evaluate (the hydrodynamic coupling, an FMU call).
    Load(String),
}

impl SolverError {
    /// The usual singular-matrix error of the Newton step.
    pub fn singular() -> SolverError {
        SolverError::Singular {
            detail: "a body without mass or inertia, or redundant joints".into(),
        }
    }
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::Singular { detail } => {
                write!(f, "the system matrix is singular ({detail})")
            }
            SolverError::NotConverged {
                t,
                update,
                violation,
                iterations,
            } => write!(
                f,
                "Newton did not converge at t = {t}: position update {update:.3e}, constraint \
                 violation {violation:.3e} after {iterations} iterations (try a smaller dt)"
            ),
            SolverError::Input(m) | SolverError::Load(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for SolverError {}

impl From<SolverError> for String {
    fn from(e: SolverError) -> String {
        e.to_string()
    }
}
