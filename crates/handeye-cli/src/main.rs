//! `handeye`: hand-eye calibration from recorded robot and sensor poses. Argument parsing and thin
//! commands; the work is in the `handeye` library, files and reports in `handeye-io`.

mod accuracy;
mod args;
mod commands;
mod files;
mod pictures;
mod planning;
mod progress;
mod recordings;

use args::{Cli, Command};
use clap::Parser;
use commands::Failure;
use handeye_io::Frames;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return refused_arguments(&e),
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            progress::say(format_args!("handeye: {}", f.message));
            ExitCode::from(f.status)
        }
    }
}

/// clap's refusal (or help) printed as clap prints it, with every control character of the values it
/// echoes escaped: `--method $'\e[31m'` must not drive the terminal.
fn refused_arguments(e: &clap::Error) -> ExitCode {
    if !e.use_stderr() {
        // Help and version: our own words, printed as they are.
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    eprint!("{}", handeye_io::printable(&e.render().to_string()));
    ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
}

/// The command, as its options say: each builds its request, calls the libraries, and writes.
fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Solve {
            file,
            setup,
            columns,
            method,
            format,
            parent_frame,
            child_frame,
            body_frame,
            min_rotation_deg,
            noise,
            determination,
            pictures,
            accuracy,
            output,
        } => {
            let setup = setup.into();
            if let Some(out) = &output.out {
                files::refuse_overwrite(out, output.force)?;
            }
            let output = (output.out.as_deref(), output.force);
            let source = columns.source(file)?;
            // The robot's frames only when no parent is named: for a URDF they cost its reading.
            let robot_frames = parent_frame.is_none().then(|| source.robot_frames()).flatten();
            let (default_parent, default_child) =
                handeye_io::default_frames(setup, robot_frames.as_ref(), pictures.target.is_some());
            let parent = parent_frame.unwrap_or(default_parent);
            let child = child_frame.unwrap_or(default_child);
            if let Some(body) = &body_frame
                && (body == &parent || body == &child)
            {
                return Err(commands::usage(&format!(
                    "--body-frame {body} must differ from the parent ({parent}) and child ({child}) frames"
                )));
            }
            let frames = Frames {
                parent: &parent,
                child: &child,
                body: body_frame.as_deref(),
            };
            let options = determination.solve_options(args::solve_options(min_rotation_deg, &noise)?)?;
            let limits = determination.limits()?;
            match &pictures.target {
                Some(target) => pictures::solve_pictures(
                    &source,
                    setup,
                    method,
                    &options,
                    format,
                    &frames,
                    &pictures.pixel_options(noise.request().robot())?,
                    &pictures,
                    target,
                    (limits, &accuracy.request()),
                    output,
                ),
                None => commands::solve(
                    &source,
                    setup,
                    method,
                    &options,
                    (format, output),
                    &frames,
                    (limits, &accuracy.request()),
                ),
            }
        }
        Command::Report {
            file,
            html,
            setup,
            columns,
            force,
            pictures,
            determination,
            accuracy,
        } => {
            let limits = determination.limits()?;
            let options = determination.solve_options(handeye::SolveOptions::side_by_side())?;
            match &pictures.target {
                Some(target) => pictures::report(
                    &columns.source(file)?,
                    setup.into(),
                    (&html, force),
                    &pictures,
                    target,
                    &options,
                    (limits, &accuracy.request()),
                ),
                None => commands::report(
                    &columns.source(file)?,
                    setup.into(),
                    (&html, force),
                    &options,
                    (limits, &accuracy.request()),
                ),
            }
        }
        Command::Check {
            file,
            setup,
            columns,
            format,
        } => commands::check(&columns.source(file)?, setup.into(), format),
        Command::Fk {
            file,
            args,
            robot_format,
            out,
            force,
        } => commands::fk(
            &args.source(file),
            (robot_format.into(), args.robot_millimetres()),
            out.as_deref(),
            force,
        ),
        Command::Detect {
            file,
            target,
            camera,
            refinement,
            columns,
            out,
            corners,
            force,
        } => pictures::detect(
            &columns.source(file)?,
            &target,
            refinement.refinement()?,
            &camera,
            &out,
            corners.as_deref(),
            force,
        ),
        Command::Camera {
            images,
            target,
            out,
            format,
            flags,
            refinement,
            force,
        } => pictures::camera(
            &images,
            &target,
            refinement.refinement()?,
            &out,
            format.into(),
            flags.flags(),
            force,
        ),
        Command::Board { target, out, force } => pictures::board(&target, &out, force),
        Command::Plan { args } => planning::plan(&args),
        Command::Bag { args } => recordings::bag(&args),
        Command::SimulateBag {
            out,
            storage,
            time_offset,
        } => recordings::simulate_bag(&out, storage.into(), time_offset),
        Command::Ik { file, args, out, force } => planning::ik(file, &args, out.as_deref(), force),
        Command::Simulate {
            run,
            plan,
            out,
            truth,
            force,
            pictures,
        } => {
            let config = run.config()?;
            let planned = match &plan.plan {
                Some(path) => Some(planning::plan_poses(path)?),
                None => None,
            };
            let truth_poses = plan.x.zip(plan.board_pose);
            match &pictures.images {
                Some(dir) => pictures::simulate(
                    &config,
                    planned.as_deref().zip(truth_poses),
                    dir,
                    &pictures,
                    out.as_deref(),
                    truth.as_deref(),
                    force,
                ),
                None => commands::simulate(&config, out.as_deref(), truth.as_deref(), force).map_err(Failure::from),
            }
        }
        Command::Compare {
            a,
            b,
            at,
            max_sigma,
            format,
        } => accuracy::compare(&a, &b, &at, max_sigma, format),
        Command::Locate {
            calibration,
            image,
            robot_pose,
            stations,
            columns,
            target,
            camera,
            corner,
            refinement,
            format,
        } => {
            let pictures = match (image, stations) {
                (Some(image), _) => accuracy::Pictures::One { image, robot_pose },
                (None, Some(file)) => accuracy::Pictures::File(Box::new(columns.source(file)?)),
                (None, None) => {
                    return Err(commands::usage(
                        "name a picture (--image) or a station file (--stations)",
                    ));
                }
            };
            accuracy::locate(
                &calibration,
                &pictures,
                (&target, &camera),
                &corner,
                refinement.refinement()?,
                format,
            )
        }
        Command::Verify {
            calibration,
            touches,
            target,
            camera,
            columns,
            refinement,
            max_sigma,
            format,
        } => accuracy::verify(
            &calibration,
            &columns.source(touches)?,
            &target,
            &camera,
            refinement.refinement()?,
            max_sigma,
            format,
        ),
    }
}
