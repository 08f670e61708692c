//! Helpers shared by the integration tests: stations built straight from the setup equations, not
//! through `handeye::simulate`, so the two check each other.
#![allow(dead_code)]

use handeye::simulate::random_rotation;
use handeye::{Setup, Station, Transform};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A uniformly random rotation with a translation in [−reach, reach]³.
pub fn random_transform(rng: &mut impl Rng, reach: f64) -> Transform {
    Transform::new(
        random_rotation(rng),
        Vector3::from_fn(|_, _| rng.random_range(-reach..reach)),
    )
}

/// A station consistent with X and the other constant C, from a robot pose, per the setup's own
/// equation (eye-in-hand: T6 X OBJ = C; eye-to-hand: T6 C = X OBJ).
pub fn station(setup: Setup, x: &Transform, c: &Transform, base_t_gripper: Transform) -> Station {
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
pub fn exact_run(seed: u64, n: usize, setup: Setup) -> (Vec<Station>, Transform, Transform) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let x = random_transform(&mut rng, 0.5);
    let c = random_transform(&mut rng, 1.0);
    let stations = (0..n)
        .map(|_| station(setup, &x, &c, random_transform(&mut rng, 1.0)))
        .collect();
    (stations, x, c)
}
