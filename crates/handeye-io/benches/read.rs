//! Reading station files: the same 10,000 simulated stations as CSV, as indented JSON (one key a
//! line, the layout that made line numbering quadratic: 12.7 s before, against 0.10 s for CSV) and
//! as YAML; and the same stations' robot poses as UR5e joint angles, read through forward
//! kinematics.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a benchmark: a failed unwrap stops it, as it should

use criterion::{Criterion, criterion_group, criterion_main};
use handeye::{SimulationConfig, simulate};
use handeye_io::{Layout, parse_csv, parse_json, parse_yaml, stations_csv};
use std::hint::black_box;

/// The CSV's rows as a list of objects keyed by its header, in JSON and in YAML.
fn documents(csv: &str) -> (String, String) {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let mut json = String::from("[\n");
    let mut yaml = String::new();
    for (k, row) in rows.iter().enumerate() {
        json.push_str("  {\n");
        for (i, (key, value)) in header.iter().zip(row).enumerate() {
            let comma = if i + 1 < header.len() { "," } else { "" };
            json.push_str(&format!("    \"{key}\": {value}{comma}\n"));
            yaml.push_str(&format!("{} {key}: {value}\n", if i == 0 { "-" } else { " " }));
        }
        json.push_str(if k + 1 < rows.len() { "  },\n" } else { "  }\n" });
    }
    json.push_str("]\n");
    (json, yaml)
}

fn read(c: &mut Criterion) {
    let sim = simulate(&SimulationConfig {
        stations: 10_000,
        noise: handeye::NoiseModel {
            sensor_rot: 0.1f64.to_radians(),
            sensor_trans: 1e-3,
            ..Default::default()
        },
        seed: 42,
        ..Default::default()
    })
    .expect("valid simulation");
    let csv = stations_csv(&sim.stations);
    let (json, yaml) = documents(&csv);
    let layout = Layout::CORE;
    for (name, text) in [("csv", &csv), ("json", &json), ("yaml", &yaml)] {
        let parsed = match name {
            "csv" => parse_csv("bench", text, &layout),
            "json" => parse_json("bench", text, &layout),
            _ => parse_yaml("bench", text, &layout),
        };
        assert_eq!(parsed.map(|f| f.stations.len()).ok(), Some(10_000), "{name}");
    }
    let mut group = c.benchmark_group("read_10000_stations");
    group.sample_size(10);
    group.bench_function("csv", |b| b.iter(|| parse_csv("bench", black_box(&csv), &layout)));
    group.bench_function("json_indented", |b| {
        b.iter(|| parse_json("bench", black_box(&json), &layout))
    });
    group.bench_function("yaml", |b| b.iter(|| parse_yaml("bench", black_box(&yaml), &layout)));
    group.finish();
    joints(c, &csv);
}

/// The same file with the robot poses as UR5e joint angles (degrees) instead: reading it with the
/// built-in model, forward kinematics included, against reading the poses from the same disk.
fn joints(c: &mut Criterion, csv: &str) {
    let dir = std::env::temp_dir().join(format!("handeye-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let (poses, joints) = (dir.join("poses.csv"), dir.join("joints.csv"));
    std::fs::write(&poses, csv).expect("written");
    let mut text = String::from("joint_1,joint_2,joint_3,joint_4,joint_5,joint_6,");
    text.push_str(&handeye_io::COLUMNS[7..].join(","));
    text.push('\n');
    for (k, row) in csv.lines().skip(1).enumerate() {
        let sensor: Vec<&str> = row.split(',').skip(7).collect();
        let q: Vec<String> = (0..6)
            .map(|j| format!("{:.6}", 10.0 * ((k * 7 + j * 13) % 31) as f64 - 150.0))
            .collect();
        text.push_str(&format!("{},{}\n", q.join(","), sensor.join(",")));
    }
    std::fs::write(&joints, text).expect("written");
    let by_joints = handeye_io::StationSource {
        joints: Some(handeye_io::JointLayout {
            kinematics: handeye_io::KinematicsSpec::Model(handeye::kinematics::RobotModel::Ur5e),
            degrees: true,
            millimetres: false,
            tool: None,
            dh_convention: None,
        }),
        ..handeye_io::StationSource::file(&joints)
    };
    let by_poses = handeye_io::StationSource::file(&poses);
    assert_eq!(by_joints.read().map(|f| f.stations.len()).ok(), Some(10_000));
    let mut group = c.benchmark_group("read_10000_stations_from_disk");
    group.sample_size(10);
    group.bench_function("poses_csv", |b| b.iter(|| black_box(&by_poses).read()));
    group.bench_function("ur5e_joints_csv", |b| b.iter(|| black_box(&by_joints).read()));
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, read);
criterion_main!(benches);
