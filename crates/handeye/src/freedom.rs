//! What the motions leave free, and what the user fixes of it: robots that cannot turn every way.
//!
//! Theorem 4 needs two motions whose rotation axes are not parallel. When every axis is parallel to
//! one direction k (a SCARA, a palletiser: k_A in the motion frame, the same k in the other frame of
//! the pair), §3's family (Theorem 1, eq. 3.5) leaves `R_X = Rot(k_A, β) R_XP` free by β for each
//! motion, and eq. 3.9 leaves `P_X` free along k_A. Over several motions with translations the
//! rotation equations still leave β free, but the translation equations, `(R_A − I) P_X =
//! Rot(k_A, β) R_XP P_B − P_A`, are linear in (P_X⊥, cos β, sin β) and fix β: five degrees of freedom
//! are determined and one is not. In the A X = Z B form (`T6ᵢ X OBJᵢ = Z`) the free one is a shift s
//! of X's translation along k in X's parent frame together with the second constant's along k in
//! its own frame, `X ← Trans(s k) X`, `Z ← Trans(s k′) Z`, which leaves every `T6ᵢ X OBJᵢ` as it was
//! up to the same shift (`T6ᵢ Trans(s k) = Trans(s R6ᵢ k) T6ᵢ`, and `R6ᵢ k` is the same for every
//! station exactly when every motion turns about k).
//!
//! With no rotation at all (a gantry) `R6ᵢ` is one rotation: the differences of the translations,
//! `R6 R_X (t_OBJᵢ − t_OBJⱼ) = −(t6ᵢ − t6ⱼ)` eye-in-hand, fix R_X (Procrustes, two non-parallel
//! differences at least), and any shift v of X's translation with `R6 v` of the second constant's
//! leaves the data as they were: three degrees of freedom.
//!
//! Whether a run is of that kind is decided by what the data determine, not by an angle: a real
//! SCARA's axes are tilted by hundredths of a degree, which makes the free direction determined in
//! principle and by nothing in practice. The run is fitted once with the free direction held, and
//! the σ the data alone give along it (the Schur complement of the normal matrix, see
//! [`classify_parallel`]) is compared with the σ of the directions they do determine: beyond
//! [`FREE_SIGMA_RATIO`] times that it is free.
//!
//! The maximum-likelihood fit then holds what is free at what the user knows ([`Known`]: the
//! target's height along k or the sensor's offset along it; for a gantry the target's or the
//! sensor's position), as a pseudo-observation of that value (exact, or with the user's σ), or,
//! asked to, at a documented value ([`FREE_VALUE`]): the target's origin at 0 along k in the frame
//! it is fixed in.

use crate::one_equation::GeneralSolution;
use crate::refine::{self, Held, HeldObject, HeldRow, NoiseModel, Params};
use crate::rotation::{procrustes, rot};
use crate::station::{Frame, Setup, Station};
use crate::transform::Transform;
use nalgebra::{Matrix3, SMatrix, SymmetricEigen, Vector3};

/// A run is parallel-axis when the σ its data give along the free direction exceeds this many times
/// the largest σ of X's translation across it. Axes 2° apart give about 30; a SCARA's, tilted by
/// 0.05°, over a thousand; a six-axis arm's wide rotations, a few.
pub const FREE_SIGMA_RATIO: f64 = 30.0;

/// A height or an offset is read along the frame's axis nearest k when k is within this many degrees
/// of it.
pub const SNAP_DEG: f64 = 2.0;

/// The value a free direction is held at when the user gives nothing and asks for an answer anyway:
/// the target's origin at 0 along k (or, for a gantry, at the origin) of the frame it is fixed in
/// (the base eye-in-hand, the gripper eye-to-hand).
pub const FREE_VALUE: f64 = 0.0;

/// What the motions determine of X.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionClass {
    /// Rotation axes in more than one direction: X is determined (Theorem 4).
    General,
    /// Every rotation axis parallel to one direction: X's rotation is determined, its translation
    /// along the axis is not (shared with the target's along it).
    ParallelAxes(ParallelAxes),
    /// No motion rotates: X's rotation is determined by the translations, its translation not at
    /// all (shared with the target's).
    TranslationOnly,
}

impl MotionClass {
    /// `general`, `parallel-rotation-axes` or `translation-only`, as reports spell it.
    pub fn name(&self) -> &'static str {
        match self {
            MotionClass::General => "general",
            MotionClass::ParallelAxes(_) => "parallel-rotation-axes",
            MotionClass::TranslationOnly => "translation-only",
        }
    }

    /// How many degrees of freedom of X the motions leave free.
    pub fn free_dof(&self) -> usize {
        match self {
            MotionClass::General => 0,
            MotionClass::ParallelAxes(_) => 1,
            MotionClass::TranslationOnly => 3,
        }
    }
}

/// The common rotation axis of a parallel-axis run, and how free it leaves X.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallelAxes {
    /// k in the robot's base frame (unit; its largest component positive).
    pub axis_base: [f64; 3],
    /// k in the gripper frame.
    pub axis_gripper: [f64; 3],
    /// k in the sensor's frame.
    pub axis_sensor: [f64; 3],
    /// The largest angle between two motion axes, radians: how parallel they are.
    pub largest_axis_angle: f64,
    /// The σ the data alone give X's translation along k, metres (infinite for exactly parallel
    /// axes).
    pub free_sigma: f64,
    /// The largest σ of X's translation across k with it held, metres: what the noise allows.
    pub determined_sigma: f64,
}

/// What a user knows that fixes what the motions leave free, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Known {
    /// The target origin's coordinate along the common axis k, in the frame the target is fixed in
    /// (the base eye-in-hand: the board's height; the gripper eye-to-hand: its offset on the tool).
    /// Read along the frame's axis nearest k when one is within [`SNAP_DEG`] (its z for a SCARA),
    /// with that axis's sign.
    TargetHeight(f64),
    /// The sensor origin's coordinate along k, in the frame the sensor is fixed in (the gripper
    /// eye-in-hand: its offset from the flange; the base eye-to-hand: the camera's height), read
    /// as [`Known::TargetHeight`] is.
    SensorOffset(f64),
    /// The target origin's position in the frame it is fixed in (a point touched with the tool:
    /// the board's origin in the base frame eye-in-hand).
    TargetPosition([f64; 3]),
    /// The sensor origin's position in the frame it is fixed in.
    SensorPosition([f64; 3]),
}

impl Known {
    /// `target_height`, `sensor_offset`, `target_position` or `sensor_position`, as reports spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Known::TargetHeight(_) => "target_height",
            Known::SensorOffset(_) => "sensor_offset",
            Known::TargetPosition(_) => "target_position",
            Known::SensorPosition(_) => "sensor_position",
        }
    }

    fn object(&self) -> HeldObject {
        match self {
            Known::TargetHeight(_) | Known::TargetPosition(_) => HeldObject::Target,
            Known::SensorOffset(_) | Known::SensorPosition(_) => HeldObject::Sensor,
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Known::TargetHeight(v) | Known::SensorOffset(v) => v.is_finite(),
            Known::TargetPosition(p) | Known::SensorPosition(p) => p.iter().all(|v| v.is_finite()),
        }
    }
}

/// A known quantity and its σ (metres; `None`: taken as exact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// What is known.
    pub known: Known,
    /// Its 1σ, metres.
    pub sigma: Option<f64>,
}

impl Constraint {
    /// Whether its numbers are finite and its σ positive.
    pub fn is_valid(&self) -> bool {
        self.known.is_finite() && self.sigma.is_none_or(|s| s.is_finite() && s > 0.0)
    }
}

/// Where a held value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeldBy {
    /// The user gave it.
    User,
    /// Nobody: it is [`FREE_VALUE`], and the answer along it means nothing.
    Free,
}

/// One direction the motions left free and the value it was held at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldDirection {
    /// Whose translation.
    pub object: HeldObject,
    /// The frame it is expressed in (the one that object is fixed in).
    pub frame: Frame,
    /// Unit direction in that frame.
    pub direction: [f64; 3],
    /// The value held, metres.
    pub value: f64,
    /// Its σ, metres, when the user gave one (else exact, or free).
    pub sigma: Option<f64>,
    /// Who fixed it.
    pub by: HeldBy,
    /// What the user gave (none when free).
    pub known: Option<Known>,
}

/// What the motions determined and what was held: part of every calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Freedom {
    /// The class of the motions.
    pub class: MotionClass,
    /// The directions held (none for a general run).
    pub held: Vec<HeldDirection>,
    /// A constraint the user gave that the data did not need (a general run): not used.
    pub unused: Option<Constraint>,
}

impl Default for Freedom {
    fn default() -> Self {
        Freedom {
            class: MotionClass::General,
            held: vec![],
            unused: None,
        }
    }
}

impl HeldDirection {
    /// Its σ as a fit weighs it, metres: the user's, or a value far below any data's when exact.
    pub fn fit_sigma(&self) -> f64 {
        self.sigma.unwrap_or(refine::HELD_SIGMA)
    }

    /// For fits of (W = X⁻¹, Z) perturbed as the pose-level refinement perturbs them (W on the left,
    /// `(exp[ω], τ) W`; Z on the right, `Z (exp[ζ], κ)`; parameters ω, τ, ζ, κ): the held
    /// coordinate's offset from its value, metres, and its derivative.
    pub fn offset(&self, w: &Transform, z: &Transform) -> (f64, [f64; 12]) {
        let row = HeldRow {
            object: self.object,
            direction: Vector3::from(self.direction),
            value: self.value,
            sigma: self.fit_sigma(),
        };
        let (now, c) = row.linearize(w, z);
        (now - self.value, c.into())
    }
}

/// The free directions of a run, as the fit and the starts need them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gauge {
    /// Each free direction as the pair (X's translation shift, the second constant's), per metre
    /// of shift.
    pub shifts: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// The common axis in the motion frame (X's parent), for a parallel-axis run.
    pub axis: Option<Vector3<f64>>,
}

impl Gauge {
    /// A parallel-axis run's: X along `axis` (motion frame) with the second constant along
    /// `target_axis` (its own frame).
    pub(crate) fn parallel(axis: Vector3<f64>, target_axis: Vector3<f64>) -> Gauge {
        Gauge {
            shifts: vec![(axis, target_axis)],
            axis: Some(axis),
        }
    }

    /// A translation-only run's: X by v with the second constant by `R v` (R the common robot
    /// rotation, `robot_poses`' mean).
    pub(crate) fn translation_only(robot_poses: &[Transform]) -> Gauge {
        let r = Transform::mean(robot_poses).map_or_else(Matrix3::identity, |t| t.rotation);
        Gauge {
            shifts: (0..3)
                .map(|j| {
                    let e = Vector3::ith(j, 1.0);
                    (e, r * e)
                })
                .collect(),
            axis: None,
        }
    }

    /// The held rows that fix it at what the user knows (or at [`FREE_VALUE`]), and the report of
    /// them; `None` when what is known does not fix every free direction (a height for a gantry).
    pub(crate) fn held(&self, setup: Setup, constraint: Option<&Constraint>) -> Option<(Held, Vec<HeldDirection>)> {
        let by = if constraint.is_some() {
            HeldBy::User
        } else {
            HeldBy::Free
        };
        let known = constraint.map_or(Known::TargetPosition([FREE_VALUE; 3]), |c| c.known);
        let sigma = constraint.and_then(|c| c.sigma);
        let object = known.object();
        let rows: Vec<HeldRow> = match (self.axis, known) {
            (Some(_), Known::TargetHeight(v) | Known::SensorOffset(v)) => vec![(self.along(object), v)],
            (Some(_), Known::TargetPosition(p) | Known::SensorPosition(p)) => {
                let d = self.along(object);
                vec![(d, d.dot(&Vector3::from(p)))]
            }
            (None, Known::TargetPosition(p) | Known::SensorPosition(p)) => {
                (0..3).map(|j| (Vector3::ith(j, 1.0), p[j])).collect()
            }
            (None, _) => return None,
        }
        .into_iter()
        .map(|(direction, value)| HeldRow {
            object,
            direction,
            value,
            sigma: sigma.unwrap_or(refine::HELD_SIGMA),
        })
        .collect();
        let report = rows
            .iter()
            .map(|r| HeldDirection {
                object,
                frame: object.frame(setup),
                direction: r.direction.into(),
                value: r.value,
                sigma,
                by,
                known: constraint.map(|c| c.known),
            })
            .collect();
        Some((Held { rows }, report))
    }

    /// The direction a height or offset is measured along on `object`'s translation, in the frame
    /// it is fixed in: the axis of that frame nearest the free direction, when one is within
    /// [`SNAP_DEG`] (a SCARA's k is the base's z up to its tilt, and a height is read off z), else
    /// the free direction itself.
    fn along(&self, object: HeldObject) -> Vector3<f64> {
        let (x, z) = self.shifts[0];
        let k = match object {
            HeldObject::Target => z,
            HeldObject::Sensor => x,
        };
        let j = k.iamax();
        if k[j].abs() >= SNAP_DEG.to_radians().cos() {
            Vector3::ith(j, 1.0)
        } else {
            k
        }
    }

    /// (X, Z) moved along the free directions until the held rows hold.
    pub(crate) fn apply(&self, held: &Held, x: Transform, z: Transform) -> Option<(Transform, Transform)> {
        let m = self.shifts.len();
        if held.rows.len() != m {
            return Some((x, z));
        }
        let mut a = nalgebra::DMatrix::zeros(m, m);
        let mut rhs = nalgebra::DVector::zeros(m);
        for (i, row) in held.rows.iter().enumerate() {
            let now = match row.object {
                HeldObject::Target => z.translation,
                HeldObject::Sensor => x.translation,
            };
            rhs[i] = row.value - row.direction.dot(&now);
            for (j, (dx, dz)) in self.shifts.iter().enumerate() {
                a[(i, j)] = row.direction.dot(match row.object {
                    HeldObject::Target => dz,
                    HeldObject::Sensor => dx,
                });
            }
        }
        let s = a.lu().solve(&rhs)?;
        let (mut tx, mut tz) = (x.translation, z.translation);
        for (j, (dx, dz)) in self.shifts.iter().enumerate() {
            tx += s[j] * dx;
            tz += s[j] * dz;
        }
        Some((Transform::new(x.rotation, tx), Transform::new(z.rotation, tz)))
    }
}

/// The principal direction of the motions' rotation vectors θ k (of `Σ θ² k kᵀ`) and how far they
/// spread from it, `atan √(λ₂/λ₁)` radians: a motion's axis is as uncertain as its angle is small,
/// and weighing by θ² keeps small noisy turns from hiding that every large one is about one axis.
pub(crate) fn weighted_axis(families: &[GeneralSolution]) -> Option<(Vector3<f64>, f64)> {
    let scatter = families.iter().fold(Matrix3::zeros(), |m, f| {
        let r = f.a.angle * f.a.axis;
        m + r * r.transpose()
    });
    let eig = SymmetricEigen::try_new(scatter, f64::EPSILON, crate::rotation::MAX_SWEEPS)?;
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let (l1, l2) = (eig.eigenvalues[order[0]], eig.eigenvalues[order[1]].max(0.0));
    if l1 <= 0.0 {
        return None;
    }
    let v: Vector3<f64> = eig.eigenvectors.column(order[0]).into();
    let v = if v[v.iamax()] < 0.0 { -v } else { v };
    Some((v, (l2 / l1).sqrt().atan()))
}

/// The common axis of parallel motion axes: k in the motion frame (X's parent) and k′ in the second
/// constant's frame (`R6ᵢ k` for the setup's T6, averaged), signed so that k in the base frame has
/// its largest component positive.
pub(crate) fn common_axes(
    principal: Vector3<f64>,
    setup: Setup,
    robot_poses: &[Transform],
) -> (Vector3<f64>, Vector3<f64>) {
    let sum: Vector3<f64> = robot_poses.iter().map(|t| t.rotation * principal).sum();
    let other = sum.try_normalize(f64::EPSILON).unwrap_or(principal);
    let base = match setup {
        Setup::EyeInHand => other,
        Setup::EyeToHand => principal,
    };
    if base[base.iamax()] < 0.0 {
        (-principal, -other)
    } else {
        (principal, other)
    }
}

/// The linear start of a parallel-axis run (see the module notes), X's translation along `k` at 0:
/// `R_X = Rot(k, β) R_XP` with `R_XP` eq. 3.17's rotation of k_B onto k, and (P_X⊥, cos β, sin β)
/// from eq. 3.9 of every motion by least squares. `None` when the translations do not fix β (every
/// motion a turn about one line: then the rotation about k is free too).
pub(crate) fn parallel_start(families: &[GeneralSolution], k: &Vector3<f64>) -> Option<Transform> {
    let sign = |f: &GeneralSolution| f.a.axis.dot(k).signum();
    let k_b = families
        .iter()
        .map(|f| sign(f) * f.b.axis)
        .sum::<Vector3<f64>>()
        .try_normalize(f64::EPSILON)?;
    // Eq. 3.17: Rot(v, ω), v = k_B × k_A, ω their angle; a half-turn about any perpendicular when
    // they are opposite.
    let v = k_b.cross(k);
    let omega = v.norm().atan2(k_b.dot(k));
    let axis = v.try_normalize(1e-12).unwrap_or_else(|| {
        let helper = if k.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        helper.cross(k).normalize()
    });
    let r_xp = rot(&axis, omega);
    // Unknowns (P_X, c, s): (R_A − I) P_X − c v⊥ − s (k × v) = (k·v) k − P_A, v = R_XP P_B; and k·P_X = 0.
    let mut normal = SMatrix::<f64, 5, 5>::zeros();
    let mut rhs = SMatrix::<f64, 5, 1>::zeros();
    let mut scale = 0.0f64;
    for f in families {
        let v = r_xp * f.p_b;
        let along = k.dot(&v);
        let perp = v - along * k;
        let mut m = SMatrix::<f64, 3, 5>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(f.r_a - Matrix3::identity()));
        m.set_column(3, &-perp);
        m.set_column(4, &-k.cross(&v));
        normal += m.transpose() * m;
        rhs += m.transpose() * (along * k - f.p_a);
        scale = scale.max(perp.norm_squared());
    }
    let mut gauge = SMatrix::<f64, 1, 5>::zeros();
    gauge.fixed_view_mut::<1, 3>(0, 0).copy_from(&k.transpose());
    normal += gauge.transpose() * gauge;
    // β is fixed only where the sensor's translations have a part across k.
    if scale < 1e-12 {
        return None;
    }
    let sol = normal.cholesky()?.solve(&rhs);
    let (c, s) = (sol[3], sol[4]);
    let rho = c.hypot(s);
    if !(0.5..2.0).contains(&rho) {
        return None;
    }
    let r_x = rot(k, s.atan2(c)) * r_xp;
    Some(Transform::new(r_x, Vector3::new(sol[0], sol[1], sol[2])))
}

/// The linear start of a translation-only run, X's translation at 0: `R_X (t_OBJᵢ − t̄) = −R6ᵢᵀ (t6ᵢ −
/// t̄6)` by Procrustes. `None` when the translations do not span a plane.
pub(crate) fn translation_start(robot_poses: &[Transform], stations: &[Station]) -> Option<Transform> {
    let n = robot_poses.len() as f64;
    let mean6 = robot_poses.iter().map(|t| t.translation).sum::<Vector3<f64>>() / n;
    let mean_obj = stations
        .iter()
        .map(|s| s.sensor_T_target.translation)
        .sum::<Vector3<f64>>()
        / n;
    let r_x = procrustes(robot_poses.iter().zip(stations).map(|(t6, s)| {
        (
            -(t6.rotation.transpose() * (t6.translation - mean6)),
            s.sensor_T_target.translation - mean_obj,
            1.0,
        )
    }))?;
    Some(Transform::new(r_x, Vector3::zeros()))
}

/// The second constant implied by X: the mean of `T6ᵢ X OBJᵢ`.
pub(crate) fn second_constant(robot_poses: &[Transform], stations: &[Station], x: &Transform) -> Option<Transform> {
    Transform::mean(
        &robot_poses
            .iter()
            .zip(stations)
            .map(|(t6, s)| *t6 * *x * s.sensor_T_target)
            .collect::<Vec<_>>(),
    )
}

/// The start of a held fit: the linear start of the run's class, moved along the free directions to
/// the held values.
pub(crate) fn start(
    families: &[GeneralSolution],
    robot_poses: &[Transform],
    stations: &[Station],
    gauge: &Gauge,
    held: &Held,
) -> Option<(Transform, Transform)> {
    let x = match gauge.axis {
        Some(k) => parallel_start(families, &k)?,
        None => translation_start(robot_poses, stations)?,
    };
    let z = second_constant(robot_poses, stations, &x)?;
    gauge.apply(held, x, z)
}

/// Decides whether near-parallel axes leave X's translation along their common axis free (see the
/// module notes). The run is fitted with it held at 0 under the noise its residuals show; the σ the
/// data alone give along it is `1 / √(gᵀNg − gᵀNQ (QᵀNQ)⁻¹ QᵀNg)`, g the free direction in the fit's
/// twelve parameters and Q an orthonormal basis of the held row's null space. `None` when the
/// translations do not fix the rotation about the axis either (truly degenerate).
pub(crate) fn classify_parallel(
    families: &[GeneralSolution],
    robot_poses: &[Transform],
    stations: &[Station],
    setup: Setup,
    principal: Vector3<f64>,
    largest_axis_angle: f64,
) -> Option<MotionClass> {
    let (k, k_target) = common_axes(principal, setup, robot_poses);
    let gauge = Gauge::parallel(k, k_target);
    let held = Held {
        rows: vec![HeldRow {
            object: HeldObject::Sensor,
            direction: k,
            value: 0.0,
            sigma: refine::HELD_SIGMA,
        }],
    };
    let (x, z) = start(families, robot_poses, stations, &gauge, &held)?;
    let obs = refine::observations(robot_poses, stations, setup);
    let ones = vec![1.0; obs.len()];
    let noise_at = |w: &Transform, z: &Transform| {
        let res = refine::residuals(&obs, w, z);
        let dof = (3.0 * obs.len() as f64 - 5.0).max(1.0);
        let (r2, t2) = res.iter().fold((0.0, 0.0), |(a, b), r| {
            (
                a + r.fixed_rows::<3>(0).norm_squared(),
                b + r.fixed_rows::<3>(3).norm_squared(),
            )
        });
        NoiseModel {
            sensor_rot: (r2 / dof).sqrt().max(1e-10),
            sensor_trans: (t2 / dof).sqrt().max(1e-10),
            ..NoiseModel::default()
        }
    };
    let (w0, z0) = (x.inverse(), z);
    let noise = noise_at(&w0, &z0);
    let info = refine::information(&obs, &w0, &z0, &noise);
    let f = refine::fit(&obs, &info, &ones, &held, (w0, z0), &crate::lm::LmOptions::default());
    let noise = noise_at(&f.w, &f.z);
    let info = refine::information(&obs, &f.w, &f.z, &noise);
    let data = refine::normal_matrix(&obs, &info, &ones, &Held::default(), &f.w, &f.z);
    // The free direction g per metre of shift, and the held row's gradient c (X's translation along k).
    let mut g = Params::zeros();
    g.fixed_rows_mut::<3>(3).copy_from(&-(f.w.rotation * k));
    g.fixed_rows_mut::<3>(9)
        .copy_from(&(f.z.rotation.transpose() * k_target));
    let c = held.rows[0].linearize(&f.w, &f.z).1;
    let q = complement(&c)?;
    let qnq = q.transpose() * data * q;
    let qnq_inv = qnq.try_inverse()?;
    let ng = data * g;
    let qng = q.transpose() * ng;
    let schur = g.dot(&ng) - (qng.transpose() * qnq_inv * qng)[0];
    let free_sigma = if schur > 0.0 {
        schur.sqrt().recip()
    } else {
        f64::INFINITY
    };
    // X's translation covariance with the direction held: Q (QᵀNQ)⁻¹ Qᵀ, its (ω_t) block mapped to X.
    let cov = q * qnq_inv * q.transpose();
    let r_x = f.w.rotation.transpose();
    let t_cov: Matrix3<f64> = r_x * cov.fixed_view::<3, 3>(3, 3) * r_x.transpose();
    let across = Matrix3::identity() - k * k.transpose();
    let determined = SymmetricEigen::new(across * t_cov * across)
        .eigenvalues
        .max()
        .max(0.0)
        .sqrt();
    if free_sigma <= FREE_SIGMA_RATIO * determined {
        return Some(MotionClass::General);
    }
    let x = f.w.inverse();
    let base = match setup {
        Setup::EyeInHand => k_target,
        Setup::EyeToHand => k,
    };
    let gripper = match setup {
        Setup::EyeInHand => k,
        Setup::EyeToHand => k_target,
    };
    Some(MotionClass::ParallelAxes(ParallelAxes {
        axis_base: base.into(),
        axis_gripper: gripper.into(),
        axis_sensor: (x.rotation.transpose() * k).into(),
        largest_axis_angle,
        free_sigma,
        determined_sigma: determined,
    }))
}

/// An orthonormal basis (12 × 11) of the vectors orthogonal to `c`, by a Householder reflection.
fn complement(c: &Params) -> Option<SMatrix<f64, 12, 11>> {
    let u = c.try_normalize(f64::MIN_POSITIVE)?;
    let e = Params::ith(0, 1.0);
    let v = if u[0] > 0.0 { u + e } else { u - e };
    let h = SMatrix::<f64, 12, 12>::identity() - 2.0 * v * v.transpose() / v.norm_squared();
    Some(h.fixed_view::<12, 11>(0, 1).into_owned())
}

/// Whether the robot's translations span a plane at least (two non-parallel differences), which a
/// translation-only run needs to determine R_X.
pub(crate) fn translations_span_a_plane(robot_poses: &[Transform]) -> bool {
    let n = robot_poses.len() as f64;
    if n < 3.0 {
        return false;
    }
    let mean = robot_poses.iter().map(|t| t.translation).sum::<Vector3<f64>>() / n;
    let scatter = robot_poses.iter().fold(Matrix3::zeros(), |s, t| {
        let d = t.translation - mean;
        s + d * d.transpose()
    });
    let mut ev: Vec<f64> = SymmetricEigen::new(scatter).eigenvalues.iter().copied().collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    // The second spread at least a millimetre and a hundredth of the first.
    ev[1] > (1e-3f64).powi(2) * n && ev[1] > 1e-4 * ev[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibration::{SolveOptions, calibrate};
    use crate::error::{HandEyeError, Undetermined};
    use crate::refine::NoiseModel;
    use crate::simulate::{SimulatedRobot, SimulationConfig, simulate};

    const TILT: f64 = 0.05 * std::f64::consts::PI / 180.0;

    fn run(robot: SimulatedRobot, setup: Setup, noise: NoiseModel, seed: u64) -> crate::Simulation {
        simulate(&SimulationConfig {
            stations: 15,
            setup,
            noise,
            seed,
            robot,
            outlier_fraction: 0.0,
        })
        .unwrap()
    }

    /// The truth's height (the target's, eye-in-hand; the camera's, eye-to-hand) or offset (the
    /// sensor's from the flange, the target's on the tool) along z, as a user would give it.
    fn known(sim: &crate::Simulation, setup: Setup, target: bool) -> Constraint {
        let (z_target, z_sensor) = (sim.target.translation.z, sim.transform.translation.z);
        let _ = setup;
        Constraint {
            known: if target {
                Known::TargetHeight(z_target)
            } else {
                Known::SensorOffset(z_sensor)
            },
            sigma: None,
        }
    }

    fn with(constraint: Constraint) -> SolveOptions {
        SolveOptions {
            constraint: Some(constraint),
            ..SolveOptions::default()
        }
    }

    #[test]
    fn exact_scara_runs_are_recovered_with_one_height_or_offset() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            for tilt in [0.0, TILT] {
                for target in [true, false] {
                    let sim = run(SimulatedRobot::Scara { tilt }, setup, NoiseModel::default(), 3);
                    let c = known(&sim, setup, target);
                    let cal = calibrate(&sim.stations, setup, &with(c)).unwrap();
                    let case = format!("{setup}, tilt {tilt}, {:?}", c.known);
                    assert!(cal.transform.rotation_distance(&sim.transform) < 1e-9, "{case}");
                    assert!(cal.transform.translation_distance(&sim.transform) < 1e-9, "{case}");
                    assert!(cal.target.translation_distance(&sim.target) < 1e-9, "{case}");
                    assert!(matches!(cal.freedom.class, MotionClass::ParallelAxes(_)), "{case}");
                    let held = cal.freedom.held[0];
                    assert_eq!((held.by, held.sigma), (HeldBy::User, None), "{case}");
                    // Read along the frame's z, which the SCARA's k is within its tilt of.
                    assert_eq!(held.direction, [0.0, 0.0, 1.0], "{case}");
                }
            }
        }
    }

    #[test]
    fn without_what_is_free_the_refusal_names_it_and_answering_anyway_holds_it_at_zero() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let sim = run(SimulatedRobot::Scara { tilt: TILT }, setup, NoiseModel::default(), 4);
            let e = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap_err();
            let HandEyeError::Undetermined(Undetermined::FreeAlongAxis { axes, .. }) = &e else {
                panic!("{e}");
            };
            assert!(axes.axis_base[2] > 0.999_99, "{:?}", axes.axis_base);
            assert!(axes.free_sigma > FREE_SIGMA_RATIO * axes.determined_sigma);
            assert!(e.to_string().contains("translation along k is not"), "{e}");
            let cal = calibrate(
                &sim.stations,
                setup,
                &SolveOptions {
                    allow_undetermined: true,
                    ..SolveOptions::default()
                },
            )
            .unwrap();
            let held = cal.freedom.held[0];
            assert_eq!(
                (held.object, held.by, held.value),
                (HeldObject::Target, HeldBy::Free, 0.0)
            );
            assert!(cal.target.translation.z.abs() < 1e-9, "{setup}");
            // The five determined degrees of freedom are right; the sixth is not (the truth's
            // target is not at 0).
            assert!(
                cal.transform.rotation_distance(&sim.transform) < 1e-5,
                "{setup}: {}",
                cal.transform.rotation_distance(&sim.transform)
            );
            let off = cal.transform.translation - sim.transform.translation;
            // Across k to the tilt times the shift held (0.05° × 6 cm is 5 µm).
            assert!(off.x.hypot(off.y) < 1e-4 && off.z.abs() > 1e-3, "{setup}: {off:?}");
        }
    }

    #[test]
    fn a_gantry_needs_a_position_and_is_exact_with_one() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let sim = run(SimulatedRobot::Gantry, setup, NoiseModel::default(), 5);
            let e = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap_err();
            assert!(
                matches!(e, HandEyeError::Undetermined(Undetermined::FreeTranslation { .. })),
                "{e}"
            );
            let height = known(&sim, setup, true);
            assert!(calibrate(&sim.stations, setup, &with(height)).is_err(), "{setup}");
            for c in [
                Known::TargetPosition(sim.target.translation.into()),
                Known::SensorPosition(sim.transform.translation.into()),
            ] {
                let cal = calibrate(&sim.stations, setup, &with(Constraint { known: c, sigma: None })).unwrap();
                assert_eq!(cal.freedom.class, MotionClass::TranslationOnly);
                assert_eq!(cal.freedom.held.len(), 3);
                assert!(cal.transform.rotation_distance(&sim.transform) < 1e-9, "{setup} {c:?}");
                assert!(
                    cal.transform.translation_distance(&sim.transform) < 1e-9,
                    "{setup} {c:?}"
                );
            }
        }
    }

    /// Noisy runs, the robot's noise dominant: a SCARA's is named parallel-axis however its axes
    /// are tilted, an arm's never; the determined part is within its σ, the held one is the user's.
    #[test]
    fn noisy_runs_are_classified_by_what_the_data_determine() {
        let noise = NoiseModel {
            sensor_rot: 0.02f64.to_radians(),
            sensor_trans: 0.1e-3,
            robot_rot: 0.1f64.to_radians(),
            robot_trans: 0.5e-3,
        };
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            for seed in 0..3 {
                let arm = run(SimulatedRobot::Arm, setup, noise, seed);
                let cal = calibrate(&arm.stations, setup, &with(known(&arm, setup, true))).unwrap();
                assert_eq!(cal.freedom.class, MotionClass::General, "{setup} {seed}");
                assert!(cal.freedom.unused.is_some() && cal.freedom.held.is_empty());
                let sim = run(SimulatedRobot::Scara { tilt: TILT }, setup, noise, seed);
                let cal = calibrate(&sim.stations, setup, &with(known(&sim, setup, true))).unwrap();
                assert!(
                    matches!(cal.freedom.class, MotionClass::ParallelAxes(_)),
                    "{setup} {seed}"
                );
                let u = cal.refinement.as_ref().and_then(|r| r.uncertainty).unwrap();
                let rot = cal.transform.rotation_distance(&sim.transform);
                let largest = u.rotation_1sigma.max();
                assert!(
                    rot < 5.0 * largest && largest < 0.5f64.to_radians(),
                    "{setup} {seed}: {rot} {largest}"
                );
                let off = cal.transform.translation - sim.transform.translation;
                let s = u.translation_1sigma;
                assert!(
                    off.x.abs() < 5.0 * s.x && off.y.abs() < 5.0 * s.y,
                    "{setup} {seed}: {off:?} {s:?}"
                );
                assert!(s.max() < 0.02, "{setup} {seed}: {s:?}");
            }
        }
    }

    #[test]
    fn outlier_stations_of_a_scara_are_left_out() {
        let noise = NoiseModel {
            sensor_rot: 0.05f64.to_radians(),
            sensor_trans: 0.3e-3,
            ..NoiseModel::default()
        };
        let sim = simulate(&SimulationConfig {
            stations: 20,
            setup: Setup::EyeInHand,
            noise,
            seed: 9,
            robot: SimulatedRobot::Scara { tilt: TILT },
            outlier_fraction: 0.15,
        })
        .unwrap();
        let cal = calibrate(
            &sim.stations,
            Setup::EyeInHand,
            &with(known(&sim, Setup::EyeInHand, true)),
        )
        .unwrap();
        let r = cal.refinement.unwrap();
        assert_eq!(r.outliers, sim.outliers);
        assert!(cal.transform.translation_distance(&sim.transform) < 3e-3);
    }
}
