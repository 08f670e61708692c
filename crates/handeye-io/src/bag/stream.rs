//! Timestamped CSV streams: a controller's log of wrist poses, or a tracker's of target poses, each
//! with a `time` column (seconds, any clock, any rate) and the pose's seven columns of the core
//! layout (`robot_tx … robot_qz` or `sensor_tx … sensor_qz`).

use crate::{InputError, InputKind, Reason};
use handeye::Transform;
use nalgebra::Vector3;

/// Which pose a stream holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StreamSide {
    /// `robot_*`: `base_T_gripper`.
    Robot,
    /// `sensor_*`: `sensor_T_target`.
    Sensor,
}

impl StreamSide {
    fn prefix(self) -> &'static str {
        match self {
            StreamSide::Robot => "robot",
            StreamSide::Sensor => "sensor",
        }
    }
}

/// The stream's samples: stamps (ns) and poses, stamps increasing.
pub fn read_pose_stream(path: &std::path::Path, side: StreamSide) -> Result<Vec<(i64, Transform)>, InputError> {
    let file = path.display().to_string();
    let text = crate::read_input_text(path, InputKind::Stations)?;
    let bad = |line: u64, what: String| InputError::new(&file, Some(line as usize), Reason::Stream(what));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| bad(1, e.to_string()))?.clone();
    let p = side.prefix();
    let names = ["time".to_string()]
        .into_iter()
        .chain(
            ["tx", "ty", "tz", "qw", "qx", "qy", "qz"]
                .iter()
                .map(|c| format!("{p}_{c}")),
        )
        .collect::<Vec<_>>();
    let columns = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or_else(|| bad(1, format!("no '{n}' column (a stream has time and {p}_tx … {p}_qz)")))
        })
        .collect::<Result<Vec<usize>, _>>()?;
    let mut out: Vec<(i64, Transform)> = Vec::new();
    for (i, row) in reader.records().enumerate() {
        let line = row
            .as_ref()
            .ok()
            .and_then(|r| r.position())
            .map_or(i as u64 + 2, |p| p.line());
        let row = row.map_err(|e| bad(line, e.to_string()))?;
        let mut v = [0.0; 8];
        for (k, &c) in columns.iter().enumerate() {
            let cell = row.get(c).unwrap_or("");
            v[k] = cell.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                bad(
                    line,
                    format!("{} is '{}', not a number", names[k], crate::bounded(cell, 40)),
                )
            })?;
        }
        if v[0].abs() > 1e10 {
            return Err(bad(
                line,
                format!("time {} s is not a stamp (beyond the year 2286)", v[0]),
            ));
        }
        let stamp = (v[0] * 1e9).round() as i64;
        if let Some(&(last, _)) = out.last()
            && stamp < last
        {
            return Err(bad(
                line,
                format!(
                    "time {} s comes after {} s: stamps go backwards",
                    v[0],
                    last as f64 / 1e9
                ),
            ));
        }
        if v[1..4].iter().any(|t| t.abs() > handeye::MAX_TRANSLATION_M) {
            return Err(bad(line, "a translation beyond 1000 km: not metres".into()));
        }
        let pose = Transform::from_quaternion(Vector3::new(v[1], v[2], v[3]), [v[4], v[5], v[6], v[7]])
            .map_err(|e| bad(line, e.to_string()))?;
        out.push((stamp, pose));
    }
    if out.len() < 2 {
        return Err(InputError::new(
            &file,
            None,
            Reason::Stream("fewer than two samples".into()),
        ));
    }
    Ok(out)
}
