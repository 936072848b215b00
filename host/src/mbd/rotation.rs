//! Rotations on the manifold: world-frame rotation increments through the exponential map, and
//! the Cardan angles reported to the hydrodynamics and the outputs.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Skew matrix \[w\]× with \[w\]× x = w × x.
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// R ← exp(\[Δθ\]×) R: a world-frame rotation increment Δθ (rad) applied on the manifold. A zero
/// increment returns R itself (exp(0) = I exactly, so the product would too).
pub fn rotate_world(q: &UnitQuaternion<f64>, dtheta: &Vector3<f64>) -> UnitQuaternion<f64> {
    if dtheta.x == 0.0 && dtheta.y == 0.0 && dtheta.z == 0.0 {
        return *q;
    }
    UnitQuaternion::from_scaled_axis(*dtheta) * q
}

/// Cardan angles (roll φ, pitch θ, yaw ψ) of R, intrinsic x-y′-z″ convention:
///   R = Rx(φ) · Ry(θ) · Rz(ψ),
/// so that for small angles R ≈ I + [(φ, θ, ψ)]×, the rotation-vector order of the BEM dof 4–6.
pub fn cardan_xyz(q: &UnitQuaternion<f64>) -> [f64; 3] {
    let r = q.to_rotation_matrix();
    let m = r.matrix();
    // R = Rx Ry Rz: m[(0,2)] = sin θ, m[(1,2)] = −sin φ cos θ, m[(2,2)] = cos φ cos θ,
    // m[(0,1)] = −cos θ sin ψ, m[(0,0)] = cos θ cos ψ
    let s = m[(0, 2)].clamp(-1.0, 1.0);
    let pitch = s.asin();
    let roll = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let yaw = (-m[(0, 1)]).atan2(m[(0, 0)]);
    [roll, pitch, yaw]
}

/// The quaternion of Cardan angles (roll, pitch, yaw), R = Rx(φ) Ry(θ) Rz(ψ).
pub fn from_cardan_xyz(a: [f64; 3]) -> UnitQuaternion<f64> {
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a[0]);
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a[1]);
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a[2]);
    rx * ry * rz
}

/// Two unit vectors that complete `a` (unit) to a right-handed orthonormal frame (a, b, c).
pub fn complete_frame(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let trial = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let b = a.cross(&trial).normalize();
    let c = a.cross(&b);
    (b, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_rotation_cardan_roundtrip() {
        for a in [[0.1, -0.2, 0.3], [0.0, 0.0, 0.0], [-1.0, 0.5, 2.5]] {
            let q = from_cardan_xyz(a);
            let b = cardan_xyz(&q);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-12, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn test_rotation_small_angles_are_rotation_vector() {
        let d = Vector3::new(1e-4, -2e-4, 3e-4);
        let q = rotate_world(&UnitQuaternion::identity(), &d);
        let a = cardan_xyz(&q);
        for k in 0..3 {
            assert!((a[k] - d[k]).abs() < 1e-7);
        }
    }

    #[test]
    fn test_rotation_frame_is_orthonormal() {
        for a in [
            Vector3::x(),
            Vector3::z(),
            Vector3::new(1.0, 2.0, 3.0).normalize(),
        ] {
            let (b, c) = complete_frame(&a);
            assert!(a.dot(&b).abs() < 1e-14 && a.dot(&c).abs() < 1e-14 && b.dot(&c).abs() < 1e-14);
            assert!((a.cross(&b) - c).norm() < 1e-14);
        }
    }
}
