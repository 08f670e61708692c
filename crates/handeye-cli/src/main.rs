//! `handeye`: hand-eye calibration from recorded robot and sensor poses.

mod input;
mod output;
mod progress;
mod report;

use anyhow::{Context, bail};
use clap::{Parser, Subcommand, ValueEnum};
use handeye::maximum_likelihood::NoiseSpec;
use handeye::simulate::{SimulationConfig, simulate};
use handeye::{HandEyeError, Method, Setup, SolveOptions, calibrate, calibrate_all};
use input::{COLUMNS, InputError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit status when the data do not determine X (parallel motion axes, no rotation).
const EXIT_NOT_UNIQUE: u8 = 3;
/// Exit status for bad input or any other failure.
const EXIT_FAILURE: u8 = 1;
/// Exit status for a command line that cannot be carried out (as clap uses for its own errors).
const EXIT_USAGE: u8 = 2;

const EXIT_HELP: &str = "Exit status: 0 success; 1 bad input (FILE:LINE: what is wrong) or other failure; \
2 bad command line; 3 the motions do not determine the answer (all rotation axes parallel, or no rotation).";

#[derive(Parser)]
#[command(name = "handeye", version, about = "Hand-eye calibration (AX = XB, Shiu & Ahmad)", after_help = EXIT_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum SetupArg {
    /// The sensor rides on the gripper; X = gripper_T_sensor.
    EyeInHand,
    /// The sensor is fixed, the target rides on the gripper; X = base_T_sensor.
    EyeToHand,
}

impl From<SetupArg> for Setup {
    fn from(s: SetupArg) -> Setup {
        match s {
            SetupArg::EyeInHand => Setup::EyeInHand,
            SetupArg::EyeToHand => Setup::EyeToHand,
        }
    }
}

/// How the station file's columns are written (shared by solve, check and report).
#[derive(clap::Args)]
struct ColumnArgs {
    /// How the robot pose columns are written: the core (or generic) columns, or a controller's own
    /// convention: ur, kuka, abb, fanuc (see README).
    #[arg(long, value_enum, default_value = "quaternion")]
    robot_format: input::RobotFormat,
    /// Rotation columns of the robot pose when no controller is named: quaternion (_qw _qx _qy _qz),
    /// quaternion-wxyz / quaternion-xyzw (_q1.._q4), rotvec (_rx _ry _rz), euler-zyx-intrinsic and the
    /// like (_a1 _a2 _a3), matrix3 (_r11.._r33), matrix4 (_m11.._m44).
    #[arg(long, default_value = "quaternion", value_parser = input::RotationSpec::parse)]
    robot_rotation: input::RotationSpec,
    /// Rotation columns of the sensor pose, as for --robot-rotation.
    #[arg(long, default_value = "quaternion", value_parser = input::RotationSpec::parse)]
    sensor_rotation: input::RotationSpec,
    /// Unit of the generic translation columns (robot unless a controller is named, and sensor).
    #[arg(long, value_enum, default_value = "m")]
    units: Units,
    /// Unit of generic rotation vectors and Euler angles.
    #[arg(long, value_enum, default_value = "rad")]
    angles: Angles,
    /// Read the sensor poses from this CSV file instead; FILE then holds the robot poses.
    #[arg(long)]
    sensor_file: Option<PathBuf>,
    /// With --sensor-file: pair rows by position (row) or by the value of this column in both files.
    #[arg(long, default_value = "row", value_parser = parse_join)]
    join: input::Join,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Units {
    /// Metres.
    M,
    /// Millimetres.
    Mm,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Angles {
    /// Radians.
    Rad,
    /// Degrees.
    Deg,
}

impl ColumnArgs {
    fn input<'a>(&'a self, file: &'a Path) -> Input<'a> {
        let spec = |rotation| input::PoseSpec {
            rotation,
            millimetres: self.units == Units::Mm,
            degrees: self.angles == Angles::Deg,
        };
        Input {
            file,
            layout: input::Layout {
                robot_format: self.robot_format,
                robot: spec(self.robot_rotation),
                sensor: spec(self.sensor_rotation),
            },
            sensor_file: self.sensor_file.as_deref(),
            join: self.join.clone(),
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    /// For a person.
    Text,
    /// One JSON object on stdout.
    Json,
    /// The JSON report's keys, as YAML.
    Yaml,
    /// A ROS 2 static_transform_publisher command and launch snippet publishing X.
    Ros2,
    /// A URDF fixed joint placing the sensor by X.
    Urdf,
}

#[derive(Subcommand)]
enum Command {
    /// Find X from a station file (CSV with a header, or .json).
    #[command(after_help = EXIT_HELP)]
    Solve {
        /// Station file: one row per station with robot_tx robot_ty robot_tz robot_qw robot_qx robot_qy robot_qz
        /// (base_T_gripper) and sensor_tx … sensor_qz (sensor_T_target); metres, unit quaternions.
        file: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// The solver: ml (maximum likelihood, with uncertainty and outlier rejection), shiu-ahmad, tsai,
        /// park, horaud, andreff, daniilidis (A X = X B), shah, li (A X = Z B), or all of them side by side.
        #[arg(long, default_value = "ml", value_parser = parse_method)]
        method: MethodChoice,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        /// Parent frame name for --format ros2|urdf (default: tool0 eye-in-hand, base_link eye-to-hand).
        #[arg(long)]
        parent_frame: Option<String>,
        /// Child frame name for --format ros2|urdf (default: camera).
        #[arg(long, default_value = "camera")]
        child_frame: String,
        /// Leave out motions that rotate less than this, degrees.
        #[arg(long, default_value_t = handeye::calibration::DEFAULT_MIN_MOTION_ANGLE_DEG, value_parser = parse_non_negative)]
        min_rotation_deg: f64,
        /// Sensor rotation noise σ per axis, degrees (ml; estimated from the residuals if not given).
        #[arg(long, value_parser = parse_positive)]
        rot_noise_deg: Option<f64>,
        /// Sensor translation noise σ per axis, millimetres (ml; estimated if not given).
        #[arg(long, value_parser = parse_positive)]
        trans_noise_mm: Option<f64>,
        /// Robot rotation noise σ per axis, degrees (ml; 0 if not given).
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        robot_rot_noise_deg: f64,
        /// Robot translation noise σ per axis, millimetres (ml; 0 if not given).
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        robot_trans_noise_mm: f64,
    },
    /// Diagnose a station file before trusting an answer: coverage, parallel axes, unit and convention
    /// mistakes, bad stations. Exits 0 whatever the verdict (it is in the output); 1 on unreadable input.
    Check {
        /// Station file, as for solve.
        file: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// Output format: text or json.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Write one self-contained HTML page with the result, its uncertainty, the residuals, the motion
    /// axes, every method side by side and the diagnosis.
    Report {
        /// Station file, as for solve.
        file: PathBuf,
        /// Where to write the page.
        #[arg(long)]
        html: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// Replace the page if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Write a simulated run (the same CSV format) and its true transforms.
    Simulate {
        /// Number of stations.
        #[arg(long)]
        stations: usize,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        /// Sensor rotation noise σ per axis, degrees.
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        rot_noise_deg: f64,
        /// Sensor translation noise σ per axis, millimetres.
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        trans_noise_mm: f64,
        /// Robot rotation noise σ per axis, degrees.
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        robot_rot_noise_deg: f64,
        /// Robot translation noise σ per axis, millimetres.
        #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
        robot_trans_noise_mm: f64,
        /// Fraction of stations whose sensor pose is corrupted (up to 20° and 50 mm off), as a
        /// mis-detected target would be; the truth file lists them.
        #[arg(long, default_value_t = 0.0, value_parser = parse_fraction)]
        outliers: f64,
        /// Random seed: the same seed gives the same run.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write the stations here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the true transforms here, as JSON.
        #[arg(long)]
        truth: Option<PathBuf>,
        /// Replace --out and --truth files that already exist.
        #[arg(long)]
        force: bool,
    },
}

/// One method, or every method for comparison.
#[derive(Clone, Copy)]
enum MethodChoice {
    One(Method),
    All,
}

fn parse_method(s: &str) -> Result<MethodChoice, String> {
    if s == "all" {
        return Ok(MethodChoice::All);
    }
    s.parse::<Method>()
        .map(MethodChoice::One)
        .map_err(|e| format!("{e}, all"))
}

fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("'{s}' is not a finite number > 0")),
    }
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (0.0..=1.0).contains(&x) => Ok(x),
        _ => Err(format!("'{s}' is not a fraction between 0 and 1")),
    }
}

fn parse_non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("'{s}' is not a finite number ≥ 0")),
    }
}

/// A failure with the exit status it deserves.
struct Failure {
    status: u8,
    message: String,
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure {
            status: EXIT_FAILURE,
            message: format!("{e:#}"),
        }
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure {
            status: EXIT_FAILURE,
            message: e.to_string(),
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Solve {
            file,
            setup,
            columns,
            method,
            format,
            parent_frame,
            child_frame,
            min_rotation_deg,
            rot_noise_deg,
            trans_noise_mm,
            robot_rot_noise_deg,
            robot_trans_noise_mm,
        } => {
            let options = SolveOptions {
                min_motion_angle: min_rotation_deg.to_radians(),
                noise: NoiseSpec {
                    sensor_rot: rot_noise_deg.map(f64::to_radians),
                    sensor_trans: trans_noise_mm.map(|v| v * 1e-3),
                    robot_rot: robot_rot_noise_deg.to_radians(),
                    robot_trans: robot_trans_noise_mm * 1e-3,
                },
                ..Default::default()
            };
            let setup: Setup = setup.into();
            let parent = parent_frame.unwrap_or_else(|| {
                match setup {
                    Setup::EyeInHand => "tool0",
                    Setup::EyeToHand => "base_link",
                }
                .to_string()
            });
            let frames = output::Frames {
                parent: &parent,
                child: &child_frame,
            };
            solve(&columns.input(&file), setup, method, &options, format, &frames)
        }
        Command::Report {
            file,
            html,
            setup,
            columns,
            force,
        } => write_report(&columns.input(&file), setup.into(), &html, force),
        Command::Check {
            file,
            setup,
            columns,
            format,
        } => check(&columns.input(&file), setup.into(), format),
        Command::Simulate {
            stations,
            setup,
            rot_noise_deg,
            trans_noise_mm,
            robot_rot_noise_deg,
            robot_trans_noise_mm,
            outliers,
            seed,
            out,
            truth,
            force,
        } => {
            let config = SimulationConfig {
                stations,
                setup: setup.into(),
                sensor_rot_noise_deg: rot_noise_deg,
                sensor_trans_noise_mm: trans_noise_mm,
                robot_rot_noise_deg,
                robot_trans_noise_mm,
                seed,
                outlier_fraction: outliers,
            };
            run_simulate(&config, out.as_deref(), truth.as_deref(), force).map_err(Failure::from)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("handeye: {}", f.message);
            ExitCode::from(f.status)
        }
    }
}

/// Maps a library error to the exit status and `FILE:LINE:` message it deserves.
fn failure(data: &input::StationFile, e: HandEyeError) -> Failure {
    let status = match e {
        HandEyeError::ParallelAxes { .. } | HandEyeError::NoRotation { .. } => EXIT_NOT_UNIQUE,
        _ => EXIT_FAILURE,
    };
    let located = match &e {
        HandEyeError::NonFinite { station, .. } | HandEyeError::InvalidRotation { station, .. } => {
            data.error_at(*station, e.to_string())
        }
        HandEyeError::TooFewStations { got, need } => InputError {
            file: data.file.clone(),
            line: Some(data.last_line),
            message: format!(
                "only {got} stations; at least {need} are needed (two motions with non-parallel rotation axes)"
            ),
        },
        _ => InputError {
            file: data.file.clone(),
            line: None,
            message: e.to_string(),
        },
    };
    Failure {
        status,
        message: located.to_string(),
    }
}

/// Where the stations come from and how they are written.
struct Input<'a> {
    file: &'a Path,
    layout: input::Layout,
    sensor_file: Option<&'a Path>,
    join: input::Join,
}

impl Input<'_> {
    fn read(&self) -> Result<input::StationFile, InputError> {
        match self.sensor_file {
            Some(sensor) => input::read_joined(self.file, sensor, &self.layout, &self.join),
            None => input::read_stations(self.file, &self.layout),
        }
    }
}

fn parse_join(s: &str) -> Result<input::Join, String> {
    match s {
        "row" => Ok(input::Join::Row),
        "" => Err("--join needs 'row' or a column name".into()),
        name => Ok(input::Join::Column(name.to_string())),
    }
}

fn solve(
    input: &Input,
    setup: Setup,
    method: MethodChoice,
    options: &SolveOptions,
    format: Format,
    frames: &output::Frames,
) -> Result<(), Failure> {
    if matches!(method, MethodChoice::All) && matches!(format, Format::Ros2 | Format::Urdf) {
        return Err(Failure {
            status: EXIT_USAGE,
            message: "--format ros2 and urdf publish one transform: pick one --method, not all".into(),
        });
    }
    let data = input.read()?;
    let (text, warnings) = match method {
        MethodChoice::One(method) => {
            let options = SolveOptions { method, ..*options };
            let calibration = progress::with_spinner("calibrating", || calibrate(&data.stations, setup, &options))
                .map_err(|e| failure(&data, e))?;
            let text = match format {
                Format::Json => pretty(&output::json_report(&calibration))?,
                Format::Yaml => yaml(&output::json_report(&calibration))?,
                Format::Text => output::text_report(&calibration),
                Format::Ros2 => output::ros2_report(&calibration, frames),
                Format::Urdf => output::urdf_report(&calibration, frames),
            };
            (text, calibration.warnings)
        }
        MethodChoice::All => {
            let all = progress::with_spinner("calibrating with every method", || {
                calibrate_all(&data.stations, setup, options)
            })
            .map_err(|e| failure(&data, e))?;
            let warnings = all
                .iter()
                .flatten()
                .next()
                .map(|c| c.warnings.clone())
                .unwrap_or_default();
            let text = match format {
                Format::Json => pretty(&output::json_comparison(&all))?,
                Format::Yaml => yaml(&output::json_comparison(&all))?,
                Format::Text | Format::Ros2 | Format::Urdf => output::text_comparison(&all),
            };
            (text, warnings)
        }
    };
    write_stdout(&text)?;
    if !matches!(format, Format::Text) {
        for w in &warnings {
            eprintln!("handeye: warning: {}", w.message);
        }
    }
    Ok(())
}

fn write_report(input: &Input, setup: Setup, html: &Path, force: bool) -> Result<(), Failure> {
    refuse_overwrite(html, force)?;
    let data = input.read()?;
    let page = progress::with_spinner("building the report", || -> Result<String, HandEyeError> {
        let budget = SolveOptions {
            max_motions: handeye::calibration::ML_MAX_MOTIONS,
            ..SolveOptions::default()
        };
        let all = calibrate_all(&data.stations, setup, &budget)?;
        // The page's result is the default method's, the first of every method computed anyway:
        // Method::ALL starts with ml, so the first result is always there.
        let cal = all[0].clone()?;
        let diagnosis = handeye::diagnosis::diagnose(&data.stations, setup);
        let prepared = handeye::calibration::prepare(&data.stations, setup, &budget)?;
        let axes: Vec<[f64; 3]> = prepared
            .problem
            .families
            .iter()
            .map(|f| [f.a.axis.x, f.a.axis.y, f.a.axis.z])
            .collect();
        Ok(report::html(&data.file, &cal, &all, &diagnosis, &axes))
    })
    .map_err(|e| failure(&data, e))?;
    std::fs::write(html, page).with_context(|| format!("{}: cannot write", html.display()))?;
    Ok(())
}

fn check(input: &Input, setup: Setup, format: Format) -> Result<(), Failure> {
    let data = input.read()?;
    let diagnosis = progress::with_spinner("checking", || handeye::diagnosis::diagnose(&data.stations, setup));
    let text = match format {
        Format::Json => pretty(&output::check_json(&diagnosis, setup))?,
        Format::Yaml => yaml(&output::check_json(&diagnosis, setup))?,
        Format::Text => output::check_text(&diagnosis, setup),
        Format::Ros2 | Format::Urdf => {
            return Err(Failure {
                status: EXIT_USAGE,
                message: "check reports as text, json or yaml".into(),
            });
        }
    };
    write_stdout(&text)?;
    Ok(())
}

fn yaml(value: &serde_json::Value) -> anyhow::Result<String> {
    yaml_serde::to_string(value).context("formatting the YAML report")
}

fn pretty(value: &serde_json::Value) -> anyhow::Result<String> {
    Ok(serde_json::to_string_pretty(value).context("formatting the JSON report")? + "\n")
}

fn write_stdout(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .context("writing to stdout")
}

fn refuse_overwrite(path: &Path, force: bool) -> anyhow::Result<()> {
    if path.exists() && !force {
        bail!(
            "{}: already exists; not overwriting it (pass --force to replace it)",
            path.display()
        );
    }
    Ok(())
}

fn run_simulate(
    config: &SimulationConfig,
    out: Option<&Path>,
    truth: Option<&Path>,
    force: bool,
) -> anyhow::Result<()> {
    if let (Some(o), Some(t)) = (out, truth)
        && o == t
    {
        bail!("--out and --truth name the same file {}", o.display());
    }
    for p in [out, truth].into_iter().flatten() {
        refuse_overwrite(p, force)?;
    }
    let sim = simulate(config)?;
    let mut csv = String::new();
    csv.push_str(&COLUMNS.join(","));
    csv.push('\n');
    for s in &sim.stations {
        let mut fields = Vec::with_capacity(14);
        for t in [&s.base_T_gripper, &s.sensor_T_target] {
            fields.extend(t.translation.iter().copied());
            fields.extend(t.quaternion_wxyz());
        }
        csv.push_str(&fields.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        csv.push('\n');
    }
    match out {
        Some(p) => std::fs::write(p, csv).with_context(|| format!("{}: cannot write", p.display()))?,
        None => write_stdout(&csv)?,
    }
    if let Some(p) = truth {
        let doc = serde_json::json!({
            "setup": config.setup.name(),
            "stations": config.stations,
            "seed": config.seed,
            "sensor_rot_noise_deg": config.sensor_rot_noise_deg,
            "sensor_trans_noise_mm": config.sensor_trans_noise_mm,
            "robot_rot_noise_deg": config.robot_rot_noise_deg,
            "robot_trans_noise_mm": config.robot_trans_noise_mm,
            "outliers": sim.outliers.iter().map(|i| i + 1).collect::<Vec<_>>(),
            "transform": output::transform_json(config.setup.transform_name(), &sim.transform),
            "target": output::transform_json(config.setup.target_name(), &sim.target),
        });
        std::fs::write(p, serde_json::to_string_pretty(&doc)? + "\n")
            .with_context(|| format!("{}: cannot write", p.display()))?;
    }
    Ok(())
}
