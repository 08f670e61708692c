//! Helpers shared by the integration tests: stations built straight from the setup equations, not
//! through `handeye::simulate`, so the two check each other.
#![allow(dead_code)]

use handeye::{Setup, Station, Transform};
use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// `Rot(k, θ)` by nalgebra, not by the crate under test.
pub(crate) fn rot(k: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_normalize(*k), theta).matrix()
}

/// A rotation drawn uniformly from SO(3) (a normalised 4-D Gaussian is a uniform unit quaternion).
pub(crate) fn random_rotation(rng: &mut impl Rng) -> Matrix3<f64> {
    let mut g = || rng.sample::<f64, _>(StandardNormal);
    let q = Quaternion::new(g(), g(), g(), g());
    *UnitQuaternion::from_quaternion(q).to_rotation_matrix().matrix()
}

/// A uniformly random rotation with a translation in [−reach, reach]³.
pub(crate) fn random_transform(rng: &mut impl Rng, reach: f64) -> Transform {
    Transform::new(
        random_rotation(rng),
        Vector3::from_fn(|_, _| rng.random_range(-reach..reach)),
    )
}

/// A station consistent with X and the other constant C, from a robot pose, per the setup's own
/// equation (eye-in-hand: T6 X OBJ = C; eye-to-hand: T6 C = X OBJ).
pub(crate) fn station(setup: Setup, x: &Transform, c: &Transform, base_t_gripper: Transform) -> Station {
    let sensor_t_target = match setup {
        Setup::EyeInHand => x.inverse() * base_t_gripper.inverse() * *c,
        Setup::EyeToHand => x.inverse() * base_t_gripper * *c,
    };
    Station {
        base_T_gripper: base_t_gripper,
        sensor_T_target: sensor_t_target,
    }
}

/// n exact stations at random robot poses, with random X and C: (stations, X, C).
pub(crate) fn exact_run(seed: u64, n: usize, setup: Setup) -> (Vec<Station>, Transform, Transform) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let x = random_transform(&mut rng, 0.5);
    let c = random_transform(&mut rng, 1.0);
    let stations = (0..n)
        .map(|_| station(setup, &x, &c, random_transform(&mut rng, 1.0)))
        .collect();
    (stations, x, c)
}
