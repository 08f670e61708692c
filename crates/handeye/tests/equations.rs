//! Property tests of the paper's equations over random transforms, each against a computation that
//! does not share the code under test.

use handeye::Transform;
use handeye::motion::Motion;
use handeye::one_equation::GeneralSolution;
use handeye::rotation::{axis_angle, rot};
use handeye::shiu_ahmad::{solve_two_motions, two_motion_system};
use handeye::uniqueness::{det_ctc, det_ctc_closed_form};
use nalgebra::{Rotation3, Unit, Vector3, Vector4};
use proptest::prelude::*;
use std::f64::consts::PI;

fn unit() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

fn transform() -> impl Strategy<Value = Transform> {
    (unit(), 0.0..PI, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_map(|(k, a, x, y, z)| Transform::new(rot(&k, a), Vector3::new(x, y, z)))
}

/// A motion consistent with X: B given, A = X B X⁻¹.
fn motion(x: &Transform, b: Transform) -> Motion {
    Motion {
        from: 0,
        to: 1,
        a: *x * b * x.inverse(),
        b,
    }
}

proptest! {
    #[test]
    fn rot_is_nalgebras_axis_angle(k in unit(), theta in 0.0..PI) {
        let theirs = Rotation3::from_axis_angle(&Unit::new_unchecked(k), theta);
        prop_assert!((rot(&k, theta) - theirs.matrix()).abs().max() < 1e-15);
    }

    #[test]
    fn axis_angle_inverts_rot(k in unit(), theta in prop_oneof![0.0..PI, 0.0..1e-6, (PI - 1e-6)..PI]) {
        let aa = axis_angle(&rot(&k, theta));
        prop_assert!((aa.angle - theta).abs() < 1e-15);
        // At θ the matrix determines its axis to about 1e-16/sin θ; near π only up to sign.
        let tol = (4e-16 / theta.sin().max(1e-300)).max(1e-14);
        let err = if theta > PI / 2.0 { (aa.axis - k).norm().min((aa.axis + k).norm()) } else { (aa.axis - k).norm() };
        prop_assert!(err < tol.min(1.0), "θ = {theta}: error {err:e}");
        prop_assert!((rot(&aa.axis, aa.angle) - rot(&k, theta)).abs().max() < 1e-15);
    }

    /// §3: every member of the two-parameter family solves A X = X B, and R_XP maps k_B onto k_A.
    #[test]
    fn the_family_solves_the_equation(x in transform(), b in transform(), beta in -PI..PI, t in -2.0..2.0f64) {
        prop_assume!(axis_angle(&b.rotation).angle > 1e-3);
        let m = motion(&x, b);
        let g = GeneralSolution::new(&m);
        prop_assert!((g.particular_rotation * g.b.axis - g.a.axis).norm() < 1e-12);
        let r = g.rotation(beta);
        let line = g.translation(&r);
        let cand = Transform::new(r, line.point + t * line.direction);
        let err = ((m.a * cand).to_matrix() - (cand * m.b).to_matrix()).abs().max();
        prop_assert!(err < 1e-11, "residual {err:e}");
        let s = g.solvability();
        prop_assert!(s.angle_mismatch.abs() < 1e-12 && s.axial_mismatch.abs() < 1e-12);
    }

    /// §4: the true (cos β, sin β) of both families satisfy eq. 4.5, and eq. 4.6–4.8 give back X.
    #[test]
    fn two_motions_give_x(x in transform(), b1 in transform(), b2 in transform()) {
        let (a1, a2) = (axis_angle(&b1.rotation), axis_angle(&b2.rotation));
        prop_assume!(a1.angle > 0.1 && a2.angle > 0.1 && a1.angle < PI - 0.1 && a2.angle < PI - 0.1);
        prop_assume!(a1.axis.cross(&a2.axis).norm() > 0.1);
        let (m1, m2) = (motion(&x, b1), motion(&x, b2));
        let (f1, f2) = (GeneralSolution::new(&m1), GeneralSolution::new(&m2));
        let (c1, c2) = (f1.beta_nearest(&x.rotation), f2.beta_nearest(&x.rotation));
        let y = Vector4::new(c1.cos(), c1.sin(), c2.cos(), c2.sin());
        let (c, d) = two_motion_system(&f1, &f2);
        prop_assert!((c * y - d).abs().max() < 1e-12);
        let got = solve_two_motions(&m1, &m2).unwrap();
        prop_assert!((got.to_matrix() - x.to_matrix()).abs().max() < 1e-9);
    }

    /// Theorem 4: det(C′ᵀC′) of the matrix equals the closed form of eq. 4.14.
    #[test]
    fn determinant_closed_form(k1 in unit(), k2 in unit()) {
        let numeric = det_ctc(&k1, &k2);
        let closed = det_ctc_closed_form(&k1, &k2);
        prop_assert!((numeric - closed).abs() < 1e-11 * closed.abs().max(1.0), "{numeric} vs {closed}");
        prop_assert!((-1e-12..=12.0 + 1e-9).contains(&numeric));
    }
}
