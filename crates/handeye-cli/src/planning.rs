//! `plan` and `ik`: which stations to record, and the joint values of given poses.

use crate::args::{CheckFormat, IkArgs, PlanArgs};
use crate::commands::{Failure, exit_status, usage, write_stdout};
use crate::files::{refuse_overwrite, write_file};
use anyhow::Context;
use handeye::kinematics::InverseKinematics;
use handeye_io::{InputError, Layout, Reason};
use handeye_request::{ErrorClass, PlanRequest};
use std::path::{Path, PathBuf};

fn failure(class: ErrorClass, message: String) -> Failure {
    Failure {
        status: exit_status(class),
        message,
    }
}

/// `plan`.
pub fn plan(args: &PlanArgs) -> Result<(), Failure> {
    for p in [&args.out, &args.urscript].into_iter().flatten() {
        refuse_overwrite(p, args.force)?;
    }
    let Some(layout) = args.kinematics() else {
        return Err(usage("plan needs --kinematics or --robot-model"));
    };
    let kinematics = layout.load()?;
    let camera = handeye_request::plan_camera(args.camera.as_deref(), args.fov_deg, args.resolution.as_deref())?;
    let recorded = match &args.next {
        Some(path) => handeye_request::read_recording(path, &args.target, &camera).map_err(|e| match e {
            handeye_request::RecordingError::Input(e) => Failure::from(e),
            handeye_request::RecordingError::Pictures(file, e) => crate::commands::picture_failure(&file, e),
        })?,
        None => vec![],
    };
    let setup: handeye::Setup = args.setup.into();
    let request = PlanRequest {
        setup,
        stations: args.stations,
        until_mm: args.until_mm,
        x: args.x,
        board_pose: args.board_pose,
        start_joints_deg: args.start_joints_deg.as_ref().map(|j| j.0.clone()),
        max_tilt_deg: args.max_tilt_deg,
        min_square_px: args.min_square_px,
        margin_px: args.margin_px,
        pixel_noise_px: args.pixel_noise,
        robot_rot_deg: args.robot_rot_noise_deg,
        robot_trans_mm: args.robot_trans_noise_mm,
        floor_z: args.floor_z,
        keep_out: args.keep_out,
        seed: args.seed,
        at: args.at,
    };
    let (mut cell, settings) = request.cell(&kinematics.chain, args.model(), camera, args.target.clone())?;
    if !recorded.is_empty() {
        // What the recording says X and the board are replaces the rough guesses: the next station
        // is chosen for the cell as it is.
        match handeye::calibrate(&recorded, setup, &handeye::SolveOptions::default()) {
            Ok(cal) => {
                cell.x = cal.transform;
                cell.target_pose = cal.target;
            }
            Err(e) => crate::progress::say(format_args!(
                "handeye: warning: the recording gives no X yet ({e}); planning with the rough X and board pose"
            )),
        }
    }
    let plan = crate::progress::with_spinner("planning", || handeye_vision::plan(&cell, &settings, &recorded))
        .map_err(|e| failure(ErrorClass::Failure, e.to_string()))?;
    let report = plan.report(&cell, &settings, &kinematics.origin, recorded.len());
    if let Some(p) = &args.out {
        write_file(p, handeye_io::plan_csv(&report).as_bytes(), args.force)?;
    }
    if let Some(p) = &args.urscript {
        let Some(script) = handeye_io::urscript(&report) else {
            return Err(usage(
                "--urscript writes movej for six-joint arms; this robot has another number of joints",
            ));
        };
        write_file(p, script.as_bytes(), args.force)?;
    }
    let text = match args.format {
        CheckFormat::Json => handeye_io::to_json(&report).map_err(anyhow::Error::from)?,
        CheckFormat::Yaml => handeye_io::to_yaml(&report).map_err(anyhow::Error::from)?,
        CheckFormat::Text => handeye_io::plan_text(&report),
    };
    write_stdout(&text)?;
    Ok(())
}

/// `ik`: joint values for the robot poses of `file`, each the solution nearest the previous.
pub fn ik(file: PathBuf, args: &IkArgs, out: Option<&Path>, force: bool) -> Result<(), Failure> {
    if let Some(p) = out {
        refuse_overwrite(p, force)?;
    }
    let Some(layout) = args.kinematics() else {
        return Err(usage("ik needs --kinematics or --robot-model"));
    };
    let kinematics = layout.load()?;
    let chain = &kinematics.chain;
    let millimetres = args.units.is_millimetres();
    let degrees = args.angles.is_degrees();
    let columns = Layout {
        robot_format: args.robot_format.into(),
        robot: handeye_io::PoseSpec {
            millimetres,
            ..handeye_io::PoseSpec::CORE
        },
        ..Layout::CORE
    };
    let poses = handeye_io::read_robot_poses(&file, &columns)?;
    let scales = handeye_request::joint_scales(chain, degrees, millimetres);
    let given = args.seed.as_ref().map(|j| j.0.as_slice());
    let Some(mut seed) = handeye_request::joint_seed(chain, args.model(), given, &scales) else {
        return Err(usage(&format!(
            "--seed: {} values for a robot of {} joints, each a finite number",
            given.map_or(0, <[f64]>::len),
            chain.joints.len()
        )));
    };
    let ik = InverseKinematics::new(chain);
    let names: Vec<&str> = chain.joint_names();
    let mut csv = names.join(",") + "\n";
    for (pose, &line) in poses.robot.iter().zip(&poses.lines) {
        let q = ik.solve(pose, &seed).map_err(|e| {
            Failure::from(InputError::new(
                &poses.file,
                Some(line),
                Reason::Unreachable { why: e.to_string() },
            ))
        })?;
        csv += &(q
            .iter()
            .enumerate()
            .map(|(k, v)| (v * scales[k]).to_string())
            .collect::<Vec<_>>()
            .join(",")
            + "\n");
        seed = q;
    }
    match out {
        Some(p) => write_file(p, csv.as_bytes(), force).context("writing the joint values")?,
        None => write_stdout(&csv)?,
    }
    Ok(())
}

/// The robot poses of a plan (or any station file's robot columns), for `simulate --plan`.
pub fn plan_poses(path: &Path) -> Result<Vec<handeye::Transform>, Failure> {
    Ok(handeye_io::read_robot_poses(path, &Layout::CORE)?.robot)
}
