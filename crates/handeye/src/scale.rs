//! The scale of the sensor's translations against the robot's. A board's square size given wrong
//! (or printed scaled) scales every `sensor_T_target` translation by the same factor and leaves
//! its rotations alone, so X's rotation is still right while its translation, and the fit of the
//! rest, go wrong in ways that look like noise. The translation part of every motion's A X = X B
//! (eq. 3.9 before the paper sets the scale to one), R_A t_X + t_A = s R_X t_B + t_X, is linear in
//! (t_X, s) once R_X is known: least squares gives s and its σ.

use crate::motion::{motions, select_pairs};
use crate::station::{Setup, Station};
use nalgebra::{Matrix3, Matrix4, Vector4};

/// Motions used at most: the estimate is four numbers.
const MAX_MOTIONS: usize = 2000;

/// The factor the sensor's translations are off by, as the motions tell it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorScale {
    /// The factor s that makes the sensor's translations fit the robot's: s = 25 when they read 25
    /// times too short (a square size given 25 times too small).
    pub scale: f64,
    /// Its 1σ, from the residuals.
    pub sigma: f64,
}

/// The scale of the sensor's translations given X's rotation `rotation`; `None` when the motions do
/// not determine it (too few, or no translation at all).
pub fn sensor_scale(stations: &[Station], setup: Setup, rotation: &Matrix3<f64>) -> Option<SensorScale> {
    let pairs = select_pairs(stations, MAX_MOTIONS);
    let (mut jtj, mut jtr) = (Matrix4::<f64>::zeros(), Vector4::<f64>::zeros());
    let mut rows = 0usize;
    let mut equations = Vec::with_capacity(pairs.len());
    for m in motions(stations, setup, &pairs) {
        let ra = m.a.rotation - Matrix3::identity();
        let rb_t = rotation * m.b.translation;
        for i in 0..3 {
            let row = Vector4::new(ra[(i, 0)], ra[(i, 1)], ra[(i, 2)], -rb_t[i]);
            let rhs = -m.a.translation[i];
            jtj += row * row.transpose();
            jtr += row * rhs;
            equations.push((row, rhs));
            rows += 1;
        }
    }
    if rows <= 4 {
        return None;
    }
    let inverse = jtj.try_inverse()?;
    let solution = inverse * jtr;
    let ssr: f64 = equations
        .iter()
        .map(|(row, rhs)| (row.dot(&solution) - rhs).powi(2))
        .sum();
    let variance = ssr / (rows - 4) as f64;
    let sigma = (variance * inverse[(3, 3)]).sqrt();
    let scale = solution[3];
    (scale.is_finite() && sigma.is_finite()).then_some(SensorScale { scale, sigma })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SimulationConfig, simulate};

    #[test]
    fn a_scaled_sensor_is_measured() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let sim = simulate(&SimulationConfig {
                stations: 12,
                setup,
                seed: 5,
                ..Default::default()
            })
            .unwrap();
            let r = sim.transform.rotation;
            let exact = sensor_scale(&sim.stations, setup, &r).unwrap();
            assert!((exact.scale - 1.0).abs() < 1e-9, "{setup}: {exact:?}");
            let shrunk: Vec<Station> = sim
                .stations
                .iter()
                .map(|s| Station {
                    sensor_T_target: crate::Transform::new(
                        s.sensor_T_target.rotation,
                        s.sensor_T_target.translation / 25.0,
                    ),
                    ..*s
                })
                .collect();
            let got = sensor_scale(&shrunk, setup, &r).unwrap();
            assert!((got.scale - 25.0).abs() < 1e-6, "{setup}: {got:?}");
        }
    }
}
