//! Where forward kinematics come from: a URDF robot description, a DH table in YAML, or a built-in
//! model ([`handeye::kinematics::RobotModel`]); and the joint-angle layout of a station file's
//! robot columns.

mod dh_file;
mod model;
mod urdf;

pub use dh_file::parse_dh_table;
pub use model::Kinematics;
pub use urdf::parse_urdf;

use crate::error::InputError;
use crate::read::station_file::{InputKind, read_input_text};
use handeye::Transform;
use handeye::kinematics::{DhConvention, DhTable, RobotModel};
use std::path::{Path, PathBuf};

/// Where the kinematics are to be read from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum KinematicsSpec {
    /// A URDF (`.urdf`, `.xml`, or any file starting with `<`) or a DH table (YAML).
    File {
        /// The file.
        path: PathBuf,
        /// URDF: the link the poses are in (default: the root).
        base_link: Option<String>,
        /// URDF: the link the poses are of (default: the only leaf below the base).
        tip_link: Option<String>,
    },
    /// A built-in model.
    Model(RobotModel),
}

impl KinematicsSpec {
    /// The kinematics, read and checked, with a DH table read in `convention` instead of its own
    /// when given.
    pub fn load(&self, convention: Option<DhConvention>) -> Result<Kinematics, InputError> {
        let in_convention = |table: DhTable| match convention {
            Some(c) => DhTable { convention: c, ..table },
            None => table,
        };
        match self {
            KinematicsSpec::Model(model) => {
                let table = in_convention(model.table());
                Ok(Kinematics {
                    chain: table.chain(),
                    table: Some(table),
                    origin: model.name().to_string(),
                })
            }
            KinematicsSpec::File {
                path,
                base_link,
                tip_link,
            } => {
                let file = path.display().to_string();
                let text = read_input_text(path, InputKind::Kinematics)?;
                if is_urdf(path, &text) {
                    parse_urdf(&file, &text, base_link.as_deref(), tip_link.as_deref())
                } else {
                    let table = in_convention(parse_dh_table(&file, &text)?);
                    Ok(Kinematics {
                        chain: table.chain(),
                        table: Some(table),
                        origin: file,
                    })
                }
            }
        }
    }
}

/// A URDF by its extension, or by its first character for other names.
fn is_urdf(path: &Path, text: &str) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "urdf" | "xml" => true,
        "yaml" | "yml" => false,
        _ => text.trim_start().starts_with('<'),
    }
}

/// How the robot columns of a station file hold joint values.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLayout {
    /// The kinematics that turn them into `base_T_gripper`.
    pub kinematics: KinematicsSpec,
    /// Revolute values in degrees (else radians).
    pub degrees: bool,
    /// Prismatic values in millimetres (else metres).
    pub millimetres: bool,
    /// A tool fixed to the chain's tip (`tip_T_tool`, metres): the poses are then the tool's.
    pub tool: Option<Transform>,
    /// Read a DH table in this convention instead of its own (how `check` tries the other one).
    pub dh_convention: Option<DhConvention>,
}

impl JointLayout {
    /// The kinematics, with the tool appended.
    pub fn load(&self) -> Result<Kinematics, InputError> {
        let mut k = self.kinematics.load(self.dh_convention)?;
        if let Some(tool) = self.tool {
            k.chain = k.chain.with_tool(tool, "tool");
        }
        Ok(k)
    }
}

/// The generic joint columns, `joint_1` … `joint_n`.
pub fn generic_joint_columns(n: usize) -> Vec<String> {
    (1..=n).map(|k| format!("joint_{k}")).collect()
}
