//! `handeye bag`: stations from a ROS bag or two timestamped streams, and `--list`.

use crate::args::{BagArgs, Format};
use crate::commands::{Failure, exit_status, write_stdout};
use crate::files;
use handeye::timeline::{NS, PoseTrack, TfTree};
use handeye_io::bag::{Bag, BagError, StreamSide, read_pose_stream};
use handeye_request::{BagOptions, ErrorClass, RequestError, class_of_input};
use handeye_vision::bag::{BagStations, stations_from_bag, stations_from_streams};
use std::path::{Path, PathBuf};

fn bag_failure(e: BagError) -> Failure {
    Failure {
        status: exit_status(ErrorClass::Input),
        message: e.to_string(),
    }
}

fn written(e: anyhow::Error) -> Failure {
    Failure {
        status: exit_status(ErrorClass::Failure),
        message: format!("{e:#}"),
    }
}

/// `handeye bag --list`: the topics, the tf tree and the span.
fn list(path: &Path) -> Result<(), Failure> {
    let bag = Bag::open(path).map_err(bag_failure)?;
    let file = path.display().to_string();
    let mut tree = TfTree::new();
    let end = bag
        .read(&|t| t == "/tf" || t == "/tf_static", &mut |m| {
            for t in m.transforms(&file, "")? {
                let (parent, child) = (t.parent.trim_start_matches('/'), t.child.trim_start_matches('/'));
                let [x, y, z, w] = t.rotation_xyzw;
                let n = (x * x + y * y + z * z + w * w).sqrt();
                let Ok(pose) = handeye::Transform::from_quaternion(t.translation.into(), [w / n, x / n, y / n, z / n])
                else {
                    continue;
                };
                // A listing shows what is there: an edge that cannot join is left for `bag` to name.
                let _ = if m.topic == "/tf_static" {
                    tree.insert_static(parent, child, pose)
                } else {
                    tree.insert(parent, child, t.stamp_ns, pose)
                };
            }
            Ok(())
        })
        .map_err(bag_failure)?;
    let mut out = format!("Recording: {} ({})\n", file, bag.format().name());
    for f in bag.files() {
        out += &format!("  file {}\n", f.display());
    }
    let spans: Vec<(i64, i64)> = end
        .topics
        .iter()
        .filter(|t| t.count > 0)
        .map(|t| (t.first_ns, t.last_ns))
        .collect();
    if let (Some(a), Some(b)) = (spans.iter().map(|s| s.0).min(), spans.iter().map(|s| s.1).max()) {
        out += &format!(
            "Span: {:.3} s to {:.3} s ({:.3} s)\n",
            a as f64 / NS,
            b as f64 / NS,
            (b - a) as f64 / NS
        );
    }
    out += "Topics:\n";
    for t in &end.topics {
        let rate = if t.count > 1 && t.last_ns > t.first_ns {
            format!(
                ", {:.1} Hz",
                (t.count - 1) as f64 / ((t.last_ns - t.first_ns) as f64 / NS)
            )
        } else {
            String::new()
        };
        out += &format!("  {} [{}]: {} messages{rate}\n", t.name, t.msg_type, t.count);
    }
    out += "tf tree:\n";
    out += &tree.describe();
    if let Some(d) = &end.damage {
        out += &format!("Warning: the recording is damaged; read up to it: {d}\n");
    }
    write_stdout(&handeye_io::printable(&out)).map_err(written)
}

fn options(args: &BagArgs) -> Result<BagOptions, Failure> {
    let camera = match &args.camera {
        Some(path) => Some(handeye_vision::read_camera(path).map_err(|error| RequestError::Camera {
            path: path.clone(),
            error,
        })?),
        None => None,
    };
    Ok(BagOptions {
        base_frame: args.base_frame.clone(),
        gripper_frame: args.gripper_frame.clone(),
        image_topic: args.image_topic.clone(),
        camera_info_topic: args.camera_info_topic.clone(),
        target: args.target.clone(),
        camera,
        sensor_frame: args.sensor_frame.clone(),
        tracked_frame: args.tracked_frame.clone(),
        setup: Some(args.setup.into()),
        time_offset_s: args.time_offset,
        max_time_offset_s: args.max_time_offset,
        all_frames: args.all_frames,
        still_mm_s: args.still_mm_s,
        still_deg_s: args.still_deg_s,
        still_window_ms: args.still_window_ms,
    })
}

/// `handeye bag`.
pub fn bag(args: &BagArgs) -> Result<(), Failure> {
    if args.list {
        let Some(path) = &args.recording else {
            return Err(crate::commands::usage("--list needs a recording"));
        };
        return list(path);
    }
    let streams = args.robot_stream.is_some();
    let request = options(args)?.request(streams)?;
    // Where the files go: --out-dir, or (with --solve alone) a temporary folder.
    let scratch;
    let out_dir: PathBuf = match (&args.out_dir, args.solve) {
        (Some(d), _) => d.clone(),
        (None, true) => {
            scratch = tempfile::tempdir().map_err(|e| written(e.into()))?;
            scratch.path().to_path_buf()
        }
        (None, false) => {
            return Err(crate::commands::usage(
                "bag needs --out-dir (where stations.csv and the pictures go), or --solve",
            ));
        }
    };
    if std::fs::symlink_metadata(&out_dir).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(crate::commands::usage(&format!(
            "--out-dir {}: is a symbolic link; name the folder itself",
            out_dir.display()
        )));
    }
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| written(anyhow::anyhow!("{}: cannot create: {e}", out_dir.display())))?;
    let stations_path = out_dir.join("stations.csv");
    files::refuse_overwrite(&stations_path, args.force).map_err(written)?;
    let image_name = |index: usize| format!("frame{:06}.png", index + 1);
    let (found, recording, format) = if let (Some(robot), Some(sensor)) = (&args.robot_stream, &args.sensor_stream) {
        let robot_samples = read_pose_stream(robot, StreamSide::Robot).map_err(|e| Failure {
            status: exit_status(class_of_input(&e)),
            message: e.to_string(),
        })?;
        let sensor_samples = read_pose_stream(sensor, StreamSide::Sensor).map_err(|e| Failure {
            status: exit_status(class_of_input(&e)),
            message: e.to_string(),
        })?;
        let mut track = PoseTrack::new();
        for (t, p) in robot_samples {
            // Stamps were checked to increase as they were read.
            let _ = track.push(t, p);
        }
        (
            stations_from_streams(&track, &sensor_samples, &request),
            robot.display().to_string(),
            "CSV streams".to_string(),
        )
    } else {
        let path = args
            .recording
            .as_ref()
            .ok_or_else(|| crate::commands::usage("a recording is needed"))?;
        let bag = Bag::open(path).map_err(bag_failure)?;
        let force = args.force;
        let found = stations_from_bag(&bag, &request, &mut |station, picture| {
            let png = picture.to_png().map_err(|e| BagError {
                file: out_dir.display().to_string(),
                place: None,
                what: e.to_string(),
            })?;
            let target = out_dir.join(image_name(station.index));
            files::write_file(&target, &png, force).map_err(|e| BagError {
                file: target.display().to_string(),
                place: None,
                what: format!("{e:#}"),
            })
        })
        .map_err(bag_failure)?;
        (found, path.display().to_string(), bag.format().name().to_string())
    };
    if let Some(d) = &found.damage {
        crate::progress::say(format_args!(
            "handeye: warning: the recording is damaged; read up to it: {d}"
        ));
    }
    let pictures = found.camera.is_some();
    let csv = stations_file(&found, pictures, &image_name);
    files::write_file(&stations_path, csv.as_bytes(), args.force).map_err(written)?;
    let camera_path = out_dir.join("camera.yaml");
    if let Some(camera) = &found.camera
        && args.camera.is_none()
    {
        let text = handeye_vision::write_camera(
            camera,
            handeye_vision::CameraFormat::Ros,
            &handeye_vision::CameraNotes {
                sigma: &[0.0; 9],
                rms: 0.0,
                views: &[],
            },
        );
        // The notes of an estimated camera do not apply to one read from camera_info.
        let text: String = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| format!("{l}\n"))
            .collect();
        files::write_file(&camera_path, text.as_bytes(), args.force).map_err(written)?;
    }
    let report = found.report(
        &recording,
        &format,
        &request,
        &|s| pictures.then(|| image_name(s.index)),
        (
            args.out_dir.as_ref().map(|_| stations_path.display().to_string()),
            (pictures && args.camera.is_none() && args.out_dir.is_some()).then(|| camera_path.display().to_string()),
        ),
    );
    let summary = match args.format {
        Format::Json => handeye_io::to_json(&report).map_err(|e| written(anyhow::anyhow!("{e}")))?,
        Format::Yaml => handeye_io::to_yaml(&report).map_err(|e| written(anyhow::anyhow!("{e}")))?,
        _ => handeye_io::recording_text(&report),
    };
    if !args.solve {
        return write_stdout(&summary).map_err(written);
    }
    crate::progress::say(format_args!("{}", handeye_io::recording_text(&report).trim_end()));
    let mut solve: Vec<String> = vec![
        "handeye".into(),
        "solve".into(),
        stations_path.display().to_string(),
        "--setup".into(),
        value_name(&args.setup),
        "--format".into(),
        value_name(&args.format),
    ];
    if let Some(target) = &args.target
        && pictures
    {
        solve.push("--target".into());
        solve.push(target.to_string());
        solve.push("--camera".into());
        solve.push(args.camera.as_ref().unwrap_or(&camera_path).display().to_string());
    }
    let cli = <crate::args::Cli as clap::Parser>::try_parse_from(&solve)
        .map_err(|e| crate::commands::usage(&e.to_string()))?;
    crate::run(cli.command)
}

/// An option's value as the command line spells it.
fn value_name(v: &impl clap::ValueEnum) -> String {
    v.to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default()
}

/// The station file: pictures (robot poses and `image`) for `solve --target`, or the core layout.
fn stations_file(found: &BagStations, pictures: bool, image_name: &dyn Fn(usize) -> String) -> String {
    if pictures {
        let names: Vec<String> = found.stations.iter().map(|s| image_name(s.index)).collect();
        handeye_io::picture_stations_csv(
            found
                .stations
                .iter()
                .zip(&names)
                .map(|(s, name)| handeye_io::PictureRow {
                    base_t_gripper: &s.base_T_gripper,
                    sensor_t_target: None,
                    image: name,
                }),
        )
    } else {
        let stations: Vec<handeye::Station> = found
            .stations
            .iter()
            .filter_map(|s| {
                Some(handeye::Station {
                    base_T_gripper: s.base_T_gripper,
                    sensor_T_target: s.sensor_T_target?,
                })
            })
            .collect();
        handeye_io::stations_csv(&stations)
    }
}

/// `handeye simulate-bag`: the example recording, written where nothing is yet.
pub fn simulate_bag(out: &Path, format: handeye_io::bag::BagFormat, time_offset: f64) -> Result<(), Failure> {
    files::refuse_overwrite(out, false).map_err(written)?;
    let spec = handeye_vision::recording::example(time_offset);
    let truth = handeye_vision::recording::write_recording(out, format, &spec).map_err(bag_failure)?;
    crate::progress::say(format_args!(
        "Wrote {} ({}): {} pictures, {} stops, camera clock {:+.3} s behind the robot's",
        out.display(),
        format.name(),
        truth.frames,
        truth.stops_ns.len(),
        time_offset
    ));
    Ok(())
}
