//! `handeye bag`: stations from a ROS bag or two timestamped streams, and `--list`.

use crate::args::{BagArgs, Format};
use crate::commands::{Failure, exit_status, write_stdout};
use crate::files;
use handeye_io::bag::BagError;
use handeye_request::{BagOptions, Destination, ErrorClass, ExtractError, Recording, RequestError, extract};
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

/// `handeye bag --list`: the topics, the tf tree and the span, as text, JSON or YAML.
fn list(path: &Path, format: &Format) -> Result<(), Failure> {
    let listing = handeye_request::list_recording(path).map_err(bag_failure)?;
    let out = match format {
        Format::Json => handeye_io::to_json(&listing).map_err(|e| written(anyhow::anyhow!("{e}")))?,
        Format::Yaml => handeye_io::to_yaml(&listing).map_err(|e| written(anyhow::anyhow!("{e}")))?,
        Format::Text => handeye_io::listing_text(&listing),
        Format::Ros2 | Format::Urdf => {
            return Err(crate::commands::usage(&format!(
                "--list prints text, json or yaml, not --format {}",
                value_name(format)
            )));
        }
    };
    write_stdout(&out).map_err(written)
}

fn options(args: &BagArgs) -> Result<BagOptions, Failure> {
    let camera = match &args.camera {
        Some(path) => Some(handeye_vision::read_camera(path).map_err(|error| RequestError::Camera {
            path: path.clone(),
            error,
        })?),
        None => None,
    };
    let chain = handeye_request::recording_chain(
        args.kinematics.as_deref(),
        args.robot_model,
        args.base_frame.as_deref(),
        args.gripper_frame.as_deref(),
    )
    .map_err(|e| Failure {
        status: exit_status(handeye_request::class_of_input(&e)),
        message: e.to_string(),
    })?;
    Ok(BagOptions {
        joint_states: args.joint_states.clone(),
        chain,
        robot_pose_topic: args.robot_pose_topic.clone(),
        sensor_pose_topic: args.sensor_pose_topic.clone(),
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
        return list(path, &args.format);
    }
    if matches!(args.format, Format::Ros2 | Format::Urdf) && !args.solve {
        return Err(crate::commands::usage(&format!(
            "--format {} prints X: it needs --solve",
            value_name(&args.format)
        )));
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
    let recording = match (&args.robot_stream, &args.sensor_stream, &args.recording) {
        (Some(robot), Some(sensor), _) => Recording::Streams { robot, sensor },
        (None, None, Some(path)) => Recording::Bag(path),
        _ => return Err(crate::commands::usage("a recording is needed")),
    };
    let destination = Destination {
        folder: Some(&out_dir),
        replace: args.force,
        keep_pictures: false,
    };
    let mut extracted = extract(recording, &request, &destination).map_err(|e| match e {
        ExtractError::Output(o @ handeye_io::OutputError::Exists { .. }) => written(files::spelled(o)),
        e => Failure {
            status: exit_status(e.class()),
            message: e.to_string(),
        },
    })?;
    let found = &extracted.found;
    if let Some(d) = &found.damage {
        crate::progress::say(format_args!(
            "handeye: warning: the recording is damaged; read up to it: {d}"
        ));
    }
    let pictures = found.camera.is_some();
    let stations_path = extracted.stations_file.clone().unwrap_or_default();
    let camera_path = extracted.camera_file.clone().unwrap_or_default();
    if args.out_dir.is_none() {
        // A temporary folder is gone when the command ends: not worth naming.
        extracted.report.stations_file = None;
        extracted.report.camera_file = None;
    }
    let report = extracted.report;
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
    if matches!(args.format, Format::Ros2 | Format::Urdf) {
        // The frames X joins, as the recording names them: the gripper (or the base) and the sensor.
        let parent = match args.setup {
            crate::args::SetupArg::EyeToHand => &request.base_frame,
            _ => &request.gripper_frame,
        };
        // A name the recording holds that is not a ROS name is left to solve's default, and said.
        let mut frame = |option: &str, name: &str| match handeye_io::frame_name(name) {
            Ok(_) if !name.is_empty() => {
                solve.push(option.into());
                solve.push(name.to_string());
            }
            Ok(_) => {}
            Err(e) => crate::progress::say(format_args!("handeye: warning: {e}; {option} left at its default")),
        };
        frame("--parent-frame", parent.trim_start_matches('/'));
        if let Some(child) = &found.sensor_frame_id {
            frame("--child-frame", child);
        }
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
