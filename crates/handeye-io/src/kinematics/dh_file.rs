//! DH tables in YAML:
//!
//! ```yaml
//! convention: standard        # or modified (Craig's)
//! angles: rad                 # the table's α, θ and revolute limits: rad (default) or deg
//! lengths: m                  # its a, d and prismatic limits: m (default) or mm
//! base_frame: base            # optional names of frame 0 and the last frame
//! tip_frame: tool0
//! joints:
//!   - name: shoulder_pan_joint  # optional: joint_k by default
//!     type: revolute            # revolute (default), prismatic, or fixed (a flange offset)
//!     a: 0
//!     alpha: 1.5707963267948966
//!     d: 0.1625
//!     theta: 0                  # the joint value is added to θ (revolute) or to d (prismatic)
//!     limits: [-6.2832, 6.2832] # optional, in the unit of the joint's value
//! ```
//!
//! `offset` may be given instead of the field the joint value is added to (θ for a revolute row, d
//! for a prismatic one), as many tables call it.

use crate::error::{ChainProblem, InputError, Reason};
use handeye::kinematics::{DhConvention, DhJoint, DhKind, DhTable, JointLimits};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    convention: String,
    #[serde(default)]
    angles: Option<String>,
    #[serde(default)]
    lengths: Option<String>,
    #[serde(default)]
    base_frame: Option<String>,
    #[serde(default)]
    tip_frame: Option<String>,
    joints: Vec<RowFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RowFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default, rename = "type")]
    kind: Option<KindFile>,
    a: f64,
    alpha: f64,
    #[serde(default)]
    d: Option<f64>,
    #[serde(default)]
    theta: Option<f64>,
    #[serde(default)]
    offset: Option<f64>,
    #[serde(default)]
    limits: Option<[f64; 2]>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum KindFile {
    Revolute,
    Prismatic,
    Fixed,
}

/// Reads a DH table written as above.
pub fn parse_dh_table(file: &str, text: &str) -> Result<DhTable, InputError> {
    let refused = |line: Option<usize>, error: String| InputError::new(file, line, Reason::DhTable { error });
    crate::check_yaml_nesting(text).map_err(|e| InputError::new(file, Some(e.line), Reason::TooDeep))?;
    let t: TableFile = yaml_serde::from_str(text).map_err(|e| {
        // The parser quotes the value it met; a file that is one long string (any text file
        // named by mistake) would be quoted whole.
        let words = e.to_string();
        let words = match words.strip_prefix("invalid type: string") {
            Some(_) => "the file is plain text, not a YAML mapping with convention: and joints:".to_string(),
            None => words,
        };
        refused(e.location().map(|l| l.line()), words)
    })?;
    let convention: DhConvention = t
        .convention
        .parse()
        .map_err(|e: handeye::kinematics::UnknownDhConvention| refused(None, e.to_string()))?;
    let degrees = match t.angles.as_deref() {
        None | Some("rad") => false,
        Some("deg") => true,
        Some(other) => return Err(refused(None, format!("angles: '{other}': use rad or deg"))),
    };
    let millimetres = match t.lengths.as_deref() {
        None | Some("m") => false,
        Some("mm") => true,
        Some(other) => return Err(refused(None, format!("lengths: '{other}': use m or mm"))),
    };
    let angle = |v: f64| if degrees { v.to_radians() } else { v };
    let length = |v: f64| if millimetres { v * 1e-3 } else { v };
    let mut joints = Vec::with_capacity(t.joints.len());
    for (k, row) in t.joints.iter().enumerate() {
        let name = row.name.clone().unwrap_or_else(|| format!("joint_{}", k + 1));
        let kind = match row.kind.unwrap_or(KindFile::Revolute) {
            KindFile::Revolute => DhKind::Revolute,
            KindFile::Prismatic => DhKind::Prismatic,
            KindFile::Fixed => DhKind::Fixed,
        };
        let (mut theta, mut d) = (row.theta, row.d);
        if let Some(offset) = row.offset {
            let target = match kind {
                DhKind::Prismatic => &mut d,
                _ => &mut theta,
            };
            if target.is_some() {
                let field = if kind == DhKind::Prismatic { "d" } else { "theta" };
                return Err(refused(
                    None,
                    format!("joint {} ({name}): give offset or {field}, not both", k + 1),
                ));
            }
            *target = Some(offset);
        }
        let (theta, d) = (theta.unwrap_or(0.0), d.unwrap_or(0.0));
        let numbers = [row.a, row.alpha, d, theta];
        if !numbers.iter().chain(row.limits.iter().flatten()).all(|v| v.is_finite()) {
            return Err(InputError::new(
                file,
                None,
                Reason::Chain(Box::new(ChainProblem::NotFinite { joint: name })),
            ));
        }
        if length(row.a).abs().max(length(d).abs()) > handeye::MAX_TRANSLATION_M
            || angle(row.alpha).abs().max(angle(theta).abs()) > crate::MAX_ANGLE_RAD
        {
            return Err(InputError::new(
                file,
                None,
                Reason::Chain(Box::new(ChainProblem::AbsurdLength { joint: name })),
            ));
        }
        let limits = match row.limits {
            None => None,
            Some([lower, upper]) if lower > upper => {
                return Err(InputError::new(
                    file,
                    None,
                    Reason::Chain(Box::new(ChainProblem::Limits {
                        joint: name,
                        lower,
                        upper,
                    })),
                ));
            }
            Some([lower, upper]) => {
                let unit = |v| if kind == DhKind::Prismatic { length(v) } else { angle(v) };
                Some(JointLimits {
                    lower: unit(lower),
                    upper: unit(upper),
                })
            }
        };
        joints.push(DhJoint {
            name,
            kind,
            a: length(row.a),
            alpha: angle(row.alpha),
            d: length(d),
            theta: angle(theta),
            limits,
        });
    }
    if !joints.iter().any(|j| j.kind != DhKind::Fixed) {
        return Err(refused(
            None,
            "no row is a joint that moves (revolute or prismatic)".into(),
        ));
    }
    Ok(DhTable {
        convention,
        joints,
        base_frame: t.base_frame.unwrap_or_else(|| "base".into()),
        tip_frame: t.tip_frame.unwrap_or_else(|| "flange".into()),
    })
}
