//! Daniilidis, "Hand-Eye Calibration Using Dual Quaternions", Int. J. Robotics Research 18(3), 1999.
//! Method name `daniilidis`.
//!
//! Each motion as a unit dual quaternion `ǎ = a + ε a′` with `a′ = ½ t_A a` (and likewise b̌); the
//! equation `ǎ x̌ = x̌ b̌` is linear in the eight entries of `x̌ = q + ε q′`. Stacked over all motions,
//! the two right singular vectors of the smallest singular values span the solutions,
//! `x̌ = λ₁ v₇ + λ₂ v₈`; the two constraints `|q| = 1`, `q · q′ = 0` fix λ. X is
//! then `R(q)` and `t = 2 q′ q̄`.
//!
//! Where this departs from the paper: Daniilidis keeps six of the eight equations per motion (the
//! vector parts), dropping the two scalar ones because they vanish for exact data (equal
//! rotation angles, Lemma 4 of Shiu & Ahmad, and equal pitches). Under noise they carry information:
//! with all eight, `(L(ǎ) − R(b̌)) x̌ = 0` with L and R the dual-quaternion multiplication matrices,
//! the rotation error on 20 eye-in-hand stations (0.1° / 1 mm sensor noise) fell from 1.12× to
//! 1.05× that of Park's method, and the translation error from 1.06× to 1.00× (bench/compare_opencv.py).
//!
//! Numerical care: the singular vectors come from the 8×8 normal matrix's symmetric eigensolver; the
//! quadratic `q · q′ = 0` in (λ₁, λ₂) is solved as the null directions of a symmetric 2×2 form, so
//! it needs no division by a coefficient that may vanish, and when noise leaves it without a real
//! root the least-violating direction is taken. Quaternion signs come from the aligned axes.

use crate::rotation::{is_clearly_nonzero, quaternion_of, quaternion_products, rotation_of_quaternion};
use crate::solver::{Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use nalgebra::{Matrix2, Quaternion, SMatrix, SymmetricEigen, Vector2, Vector3, Vector4};

fn vector(q: &Quaternion<f64>) -> Vector3<f64> {
    Vector3::new(q.i, q.j, q.k)
}

fn dual_part(rotation: &Quaternion<f64>, t: &Vector3<f64>) -> Quaternion<f64> {
    Quaternion::new(0.0, t.x, t.y, t.z) * rotation * 0.5
}

/// Daniilidis as a [`Solver`].
pub(super) struct Daniilidis;

impl Solver for Daniilidis {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let mut normal = SMatrix::<f64, 8, 8>::zeros();
        for f in &problem.families {
            let (a, b) = (quaternion_of(&f.a), quaternion_of(&f.b));
            let (a_d, b_d) = (dual_part(&a, &f.p_a), dual_part(&b, &f.p_b));
            let (l_a, _) = quaternion_products(&a);
            let (l_ad, _) = quaternion_products(&a_d);
            let (_, r_b) = quaternion_products(&b);
            let (_, r_bd) = quaternion_products(&b_d);
            // ǎ x̌ − x̌ b̌ = 0 for x̌ = q + ε q′: real part (L(a) − R(b)) q, dual part
            // (L(a′) − R(b′)) q + (L(a) − R(b)) q′.
            let mut m = SMatrix::<f64, 8, 8>::zeros();
            m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(l_a - r_b));
            m.fixed_view_mut::<4, 4>(4, 0).copy_from(&(l_ad - r_bd));
            m.fixed_view_mut::<4, 4>(4, 4).copy_from(&(l_a - r_b));
            normal += m.transpose() * m;
        }
        let eig = SymmetricEigen::try_new(normal, f64::EPSILON, crate::rotation::MAX_SWEEPS)
            .ok_or(SolverError::DualQuaternionNullSpace)?;
        let mut order: Vec<usize> = (0..8).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        if !is_clearly_nonzero(eig.eigenvalues[order[2]], eig.eigenvalues[order[7]]) {
            return Err(SolverError::DualQuaternionNullSpace);
        }
        let v1 = eig.eigenvectors.column(order[0]).into_owned();
        let v2 = eig.eigenvectors.column(order[1]).into_owned();
        let (u1, w1): (Vector4<f64>, Vector4<f64>) = (v1.fixed_rows::<4>(0).into(), v1.fixed_rows::<4>(4).into());
        let (u2, w2): (Vector4<f64>, Vector4<f64>) = (v2.fixed_rows::<4>(0).into(), v2.fixed_rows::<4>(4).into());
        // q · q′ = λᵀ C λ = 0 and |q|² = λᵀ N λ = 1.
        let cross = u1.dot(&w2) + u2.dot(&w1);
        let c = Matrix2::new(u1.dot(&w1), cross / 2.0, cross / 2.0, u2.dot(&w2));
        let n = Matrix2::new(u1.dot(&u1), u1.dot(&u2), u1.dot(&u2), u2.dot(&u2));
        let ce = SymmetricEigen::try_new(c, f64::EPSILON, crate::rotation::MAX_SWEEPS)
            .ok_or(SolverError::DualQuaternionNullSpace)?;
        let (i_lo, i_hi) = if ce.eigenvalues[0] <= ce.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let (m_lo, m_hi) = (ce.eigenvalues[i_lo], ce.eigenvalues[i_hi]);
        let (e_lo, e_hi) = (
            ce.eigenvectors.column(i_lo).into_owned(),
            ce.eigenvectors.column(i_hi).into_owned(),
        );
        let candidates: Vec<Vector2<f64>> = if m_lo <= 0.0 && m_hi >= 0.0 {
            // λ = √m_hi e_lo ± √(−m_lo) e_hi make λᵀ C λ = m_lo m_hi − m_lo m_hi = 0.
            let (p, q) = (m_hi.sqrt(), (-m_lo).sqrt());
            vec![p * e_lo + q * e_hi, p * e_lo - q * e_hi]
        } else if m_lo.abs() < m_hi.abs() {
            vec![e_lo]
        } else {
            vec![e_hi]
        };
        let best = candidates
            .into_iter()
            .filter(|l| l.norm() > 0.0)
            .map(|l| {
                let l = l.normalize();
                ((l.transpose() * n * l)[0], l)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .filter(|(norm2, _)| *norm2 > 0.0)
            .ok_or(SolverError::DualQuaternionConstraints)?;
        let l = best.1 / best.0.sqrt();
        let q = u1 * l[0] + u2 * l[1];
        let q_d = w1 * l[0] + w2 * l[1];
        let scale = 1.0 / q.norm();
        let q = Quaternion::new(q[0], q[1], q[2], q[3]) * scale;
        let q_d = Quaternion::new(q_d[0], q_d[1], q_d[2], q_d[3]) * scale;
        let t = vector(&(q_d * q.conjugate() * 2.0));
        Ok(Solution::from_transform(Transform::new(rotation_of_quaternion(&q), t)))
    }
}
