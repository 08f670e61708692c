//! Every robot format and generic layout (named as a user names them) on arbitrary finite values:
//! an error or a finite rotation, never a panic.
#![no_main]

#[path = "common.rs"]
mod common;

use handeye::PoseSide;
use handeye_io::{PoseSpec, RotationSpec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|input: (String, bool, bool, u8, Vec<f64>)| {
    let (name, millimetres, degrees, byte, values) = input;
    let values: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
    if let Ok(rotation) = RotationSpec::parse(&name) {
        let spec = PoseSpec { rotation, millimetres, degrees };
        let needed = spec.columns(PoseSide::Sensor).len();
        if values.len() >= needed {
            if let Ok(t) = spec.pose(PoseSide::Sensor, &values[..needed]) {
                assert!(common::finite_transform(&t), "{name}: {t:?} from {values:?}");
            }
        }
    }
    let layout = common::layout(byte);
    let needed = layout.columns().len();
    if values.len() >= needed {
        if let Ok(station) = layout.station(&values[..needed]) {
            assert!(common::finite_transform(&station.base_T_gripper), "{layout:?}: {values:?}");
            assert!(common::finite_transform(&station.sensor_T_target), "{layout:?}: {values:?}");
        }
    }
});
