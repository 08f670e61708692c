//! `calibrate` with every method, both setups, on arbitrary finite poses (2 to 10 stations): an
//! error or a finite X whose report prints no NaN or inf, never a panic.
#![no_main]

#[path = "common.rs"]
mod common;

use handeye::{Method, Setup, SolveOptions, Station, Transform, calibrate};
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fn pose(v: &[f64; 7]) -> Option<Transform> {
    let q = [v[3], v[4], v[5], v[6]];
    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 1e-6) {
        return None;
    }
    Transform::from_quaternion(Vector3::new(v[0], v[1], v[2]), q.map(|x| x / norm)).ok()
}

fuzz_target!(|input: (u8, Vec<([f64; 7], [f64; 7])>)| {
    let (byte, raw) = input;
    if raw.len() < 2 || raw.len() > 10 || raw.iter().flat_map(|(a, b)| a.iter().chain(b)).any(|v| !v.is_finite()) {
        return;
    }
    let Some(stations) = raw
        .iter()
        .map(|(r, s)| Some(Station { base_T_gripper: pose(r)?, sensor_T_target: pose(s)? }))
        .collect::<Option<Vec<_>>>()
    else {
        return;
    };
    let setup = if byte & 1 == 0 { Setup::EyeInHand } else { Setup::EyeToHand };
    let method = Method::ALL[(byte as usize >> 1) % Method::ALL.len()];
    let options = SolveOptions { method, ..SolveOptions::default() };
    if let Ok(cal) = calibrate(&stations, setup, &options) {
        common::check_calibration(&cal);
    }
});
