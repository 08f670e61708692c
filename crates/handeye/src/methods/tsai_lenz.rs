//! Tsai & Lenz, "A New Technique for Fully Autonomous and Efficient 3D Robotics Hand/Eye Calibration",
//! IEEE Trans. Robotics and Automation 5(3), 1989. Method name `tsai`.
//!
//! Rotation: with the modified Rodrigues vectors `P = 2 sin(θ/2) k` of each robot motion (P_A) and
//! sensor motion (P_B), every motion gives `skew(P_A + P_B) x = P_B − P_A` for `x = tan(θ_X/2) k_X`
//! (their closed-form rotation step); all motions are solved together by linear least squares, and
//! `R_X = Rot(x/|x|, 2 atan |x|)`. Translation: `(R_A − I) t_X = R_X t_B − t_A`, stacked over all
//! motions and solved by least squares (the same system as Shiu & Ahmad's eq. 4.7–4.8).
//!
//! The method's own weaknesses, handled explicitly:
//! - `x = tan(θ_X/2) k_X` is infinite at θ_X = 180° and ill-conditioned near it. When the direct
//!   solution rotates by more than 90°, or the direct system is singular, the sensor frame is first
//!   rotated by the rough R_X that the motion axes give (`Problem::reference_rotation`): solving
//!   `A X′ = X′ (C B C⁻¹)` for `X′ = X C⁻¹`, which rotates by little, then `X = X′ C`. The equations
//!   are Tsai's, only written in a better frame; the report notes when this happened.
//! - Motions with small rotations carry little: P is proportional to sin(θ/2). They are excluded by
//!   the shared selection below its minimum motion angle, as for every method.
//! - All pairs of stations are used (OpenCV uses consecutive ones), so 3 stations give 3 motions.

use crate::linear::translation_least_squares;
use crate::one_equation::GeneralSolution;
use crate::rotation::{rot, skew};
use crate::solver::{LinearSystem, MethodNote, Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use nalgebra::{Matrix3, Vector3};

/// Tsai's rotation step in a sensor frame pre-rotated by `c`: returns x for X′ = X C⁻¹.
fn rodrigues_least_squares(families: &[GeneralSolution], c: &Matrix3<f64>) -> Option<Vector3<f64>> {
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for f in families {
        let p_a = 2.0 * (f.a.angle / 2.0).sin() * f.a.axis;
        let p_b = 2.0 * (f.b.angle / 2.0).sin() * (c * f.b.axis);
        let s = skew(&(p_a + p_b));
        normal += s.transpose() * s;
        rhs += s.transpose() * (p_b - p_a);
    }
    normal.cholesky().map(|ch| ch.solve(&rhs))
}

fn rotation_of(x: &Vector3<f64>) -> Matrix3<f64> {
    let n = x.norm();
    if n == 0.0 {
        Matrix3::identity()
    } else {
        rot(&(x / n), 2.0 * n.atan())
    }
}

const SINGULAR_ROTATION: SolverError = SolverError::Singular {
    system: LinearSystem::TsaiRotation,
};

/// Tsai & Lenz as a [`Solver`].
pub(super) struct TsaiLenz;

impl Solver for TsaiLenz {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let families = &problem.families;
        let direct = rodrigues_least_squares(families, &Matrix3::identity());
        let mut notes = vec![];
        let r_x = match (direct, problem.reference_rotation) {
            // |x| ≤ 1 ⇔ θ_X ≤ 90°: far enough from Tsai's singularity.
            (Some(x), _) if x.norm() <= 1.0 => rotation_of(&x),
            (_, Some(c)) => {
                let x = rodrigues_least_squares(families, &c).ok_or(SINGULAR_ROTATION)?;
                notes.push(MethodNote::TsaiPreRotated {
                    mounting_angle: crate::rotation::angle(&c),
                });
                rotation_of(&x) * c
            }
            (Some(x), None) => rotation_of(&x),
            (None, None) => return Err(SINGULAR_ROTATION),
        };
        let t = translation_least_squares(families, &r_x).ok_or(SolverError::Singular {
            system: LinearSystem::Translation,
        })?;
        Ok(Solution {
            transform: Transform::new(r_x, t),
            target: None,
            notes,
            refinement: None,
        })
    }
}
