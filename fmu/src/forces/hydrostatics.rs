//! Linear hydrostatics with buoyancy (paper eq. 9).

use crate::bem::BemData;
use ndarray::Array2;

/// Linear hydrostatic restoring force of each body about its reference point.
#[derive(Clone, Debug)]
pub struct Hydrostatics {
    /// Per body: equilibrium q0 = (cg, 0, 0, 0).
    q0: Vec<[f64; 6]>,
    /// Per body: K_hs (6×6) as the file stores it.
    k_hs: Vec<Array2<f64>>,
    /// Per body: buoyancy ρ g V (N).
    buoyancy: Vec<f64>,
}

impl Hydrostatics {
    /// The restoring of `bem`'s bodies: per body the equilibrium q0 = (cg, 0, 0, 0) (m, rad),
    /// K_hs (6×6) as the file stores it (`linear_restoring_stiffness`, about cg) and the
    /// buoyancy ρ g V (N) from the file's ρ, g and displaced volume.
    pub fn new(bem: &BemData) -> Self {
        Hydrostatics {
            q0: bem
                .bodies
                .iter()
                .map(|b| [b.cg[0], b.cg[1], b.cg[2], 0.0, 0.0, 0.0])
                .collect(),
            k_hs: bem.bodies.iter().map(|b| b.k_hs.clone()).collect(),
            buoyancy: bem
                .bodies
                .iter()
                .map(|b| bem.rho * bem.g * b.disp_vol)
                .collect(),
        }
    }

    /// Equilibrium position q0 of body `b`: reference point = `cg`, zero angles.
    pub fn equilibrium(&self, b: usize) -> [f64; 6] {
        self.q0[b]
    }

    /// Buoyancy ρgV of body `b` (N).
    pub fn buoyancy(&self, b: usize) -> f64 {
        self.buoyancy[b]
    }

    /// Paper eq. 9, for each body:
    ///   F_hs = ρ g V e_z − K_hs (q − q0),
    /// q = (x, y, z, roll, pitch, yaw) of the reference point (Cardan XYZ angles relative to the
    /// equilibrium orientation), q0 = (cg, 0, 0, 0). K_hs is the complete linear restoring matrix
    /// (waterplane plus the buoyancy/weight moment-arm terms), so buoyancy is a pure vertical force
    /// and gravity must be applied by the solver at the CG as a pure force.
    /// `q` and `out` are 6N long.
    pub fn force(&self, q: &[f64], out: &mut [f64]) {
        for (b, (q0, k)) in self.q0.iter().zip(&self.k_hs).enumerate() {
            let r = 6 * b;
            let mut dq = [0.0; 6];
            for d in 0..6 {
                dq[d] = q[r + d] - q0[d];
            }
            for i in 0..6 {
                let mut f = 0.0;
                for j in 0..6 {
                    f -= k[[i, j]] * dq[j];
                }
                out[r + i] = f;
            }
            out[r + 2] += self.buoyancy[b];
        }
    }

    /// ∂F_hs/∂q: the block-diagonal −K_hs (6N×6N), for directional derivatives.
    pub fn jacobian(&self) -> Array2<f64> {
        let n = 6 * self.k_hs.len();
        let mut j = Array2::zeros((n, n));
        for (b, k) in self.k_hs.iter().enumerate() {
            for r in 0..6 {
                for c in 0..6 {
                    j[[6 * b + r, 6 * b + c]] = -k[[r, c]];
                }
            }
        }
        j
    }
}
