//! URDF robot descriptions, read with `urdf-rs`: the chain from a base link to a tip link, fixed
//! joints folded into the next joint's origin. `urdf-rs` reports no lines, so the XML is first
//! parsed with `roxmltree`, whose errors carry one, and a joint's problems are placed at its
//! `<joint>` element.

use super::model::Kinematics;
use crate::error::{ChainProblem, InputError, LinkRole, Reason, UnsupportedJoint};
use handeye::Transform;
use handeye::kinematics::{Chain, Joint, JointKind, JointLimits};
use nalgebra::{Rotation3, Vector3};
use std::collections::{BTreeSet, HashMap};

/// The chain of a URDF from `base_link` (default: the root) to `tip_link` (default: the only leaf
/// below the base).
pub fn parse_urdf(
    file: &str,
    text: &str,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> Result<Kinematics, InputError> {
    let (robot, places) = read(file, text)?;
    let tree = Tree::new(&robot, &places)?;
    let base = tree.base(base_link, &places)?;
    let tip = tree.tip(tip_link, &base, &places)?;
    let (meet_t_base, path) = tree.path(&base, &tip, &places)?;
    let (joints, tip_offset) = fold_fixed_joints(meet_t_base.inverse(), &path, &places)?;
    if joints.is_empty() {
        return Err(places.at_file(ChainProblem::NoJoints { base, tip }));
    }
    Ok(Kinematics {
        chain: Chain {
            base_frame: base,
            tip_frame: tip,
            joints,
            tip: tip_offset,
        },
        table: None,
        origin: file.to_string(),
    })
}

/// Where a URDF's problems are: the file, and each joint's `<joint>` line.
struct Places<'a> {
    file: &'a str,
    joint_lines: HashMap<String, usize>,
}

impl Places<'_> {
    fn at_file(&self, problem: ChainProblem) -> InputError {
        InputError::new(self.file, None, Reason::Chain(Box::new(problem)))
    }

    fn at_joint(&self, name: &str, problem: ChainProblem) -> InputError {
        InputError::new(
            self.file,
            self.joint_lines.get(name).copied(),
            Reason::Chain(Box::new(problem)),
        )
    }

    fn not_finite(&self, j: &urdf_rs::Joint) -> InputError {
        self.at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() })
    }
}

/// The XML read twice: by `roxmltree`, for the lines `urdf-rs` does not give, and by `urdf-rs`.
fn read<'a>(file: &'a str, text: &str) -> Result<(urdf_rs::Robot, Places<'a>), InputError> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| InputError::new(file, Some(e.pos().row as usize), Reason::Xml { error: e.to_string() }))?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(InputError::new(
            file,
            Some(doc.text_pos_at(root.range().start).row as usize),
            Reason::Urdf {
                error: format!("the root element is <{}>, not <robot>", root.tag_name().name()),
            },
        ));
    }
    let joint_lines = root
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .filter_map(|n| {
            Some((
                n.attribute("name")?.to_string(),
                doc.text_pos_at(n.range().start).row as usize,
            ))
        })
        .collect();
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        InputError::new(
            file,
            None,
            Reason::Urdf {
                error: e.to_string().trim_start_matches("custom: ").to_string(),
            },
        )
    })?;
    Ok((robot, Places { file, joint_lines }))
}

/// The links and joints as a tree: each link's joint to its parent, and its children.
struct Tree<'r> {
    joints: usize,
    parent_joint: HashMap<&'r str, &'r urdf_rs::Joint>,
    children: HashMap<&'r str, Vec<&'r str>>,
    known: BTreeSet<&'r str>,
}

impl<'r> Tree<'r> {
    fn new(robot: &'r urdf_rs::Robot, places: &Places) -> Result<Self, InputError> {
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
        for j in &robot.joints {
            if parent_joint.insert(j.child.link.as_str(), j).is_some() {
                return Err(places.at_joint(
                    &j.name,
                    ChainProblem::TwoParents {
                        link: j.child.link.clone(),
                    },
                ));
            }
            children
                .entry(j.parent.link.as_str())
                .or_default()
                .push(j.child.link.as_str());
        }
        let known = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .chain(
                robot
                    .joints
                    .iter()
                    .flat_map(|j| [j.parent.link.as_str(), j.child.link.as_str()]),
            )
            .collect();
        Ok(Tree {
            joints: robot.joints.len(),
            parent_joint,
            children,
            known,
        })
    }

    fn unknown(&self, link: &str, role: LinkRole, places: &Places) -> InputError {
        places.at_file(ChainProblem::UnknownLink {
            link: link.to_string(),
            role,
            links: self.known.iter().map(|s| s.to_string()).collect(),
        })
    }

    /// The link asked for, or the only root.
    fn base(&self, asked: Option<&str>, places: &Places) -> Result<String, InputError> {
        match asked {
            Some(b) if self.known.contains(b) => Ok(b.to_string()),
            Some(b) => Err(self.unknown(b, LinkRole::Base, places)),
            None => {
                let roots: Vec<String> = self
                    .known
                    .iter()
                    .filter(|l| !self.parent_joint.contains_key(**l))
                    .map(|s| s.to_string())
                    .collect();
                match roots.as_slice() {
                    [one] => Ok(one.clone()),
                    [] => Err(places.at_file(ChainProblem::NoRoot)),
                    _ => Err(places.at_file(ChainProblem::SeveralRoots { roots })),
                }
            }
        }
    }

    /// The link asked for, or the only leaf below the base.
    fn tip(&self, asked: Option<&str>, base: &str, places: &Places) -> Result<String, InputError> {
        match asked {
            Some(t) if self.known.contains(t) => Ok(t.to_string()),
            Some(t) => Err(self.unknown(t, LinkRole::Tip, places)),
            None => {
                let leaves = leaves_below(base, &self.children);
                match leaves.as_slice() {
                    [one] => Ok(one.clone()),
                    _ => Err(places.at_file(ChainProblem::NoUniqueLeaf { leaves })),
                }
            }
        }
    }

    /// The joints from a link up to the root, nearest first (a cycle is cut at the number of joints).
    fn up(&self, from: &str) -> Vec<&'r urdf_rs::Joint> {
        let mut joints: Vec<&urdf_rs::Joint> = Vec::new();
        let mut link = from;
        while let Some(j) = self.parent_joint.get(link) {
            if joints.len() > self.joints {
                break;
            }
            joints.push(j);
            link = j.parent.link.as_str();
        }
        joints
    }

    /// The joints from the lowest link both hang from down to the tip, and where the base is from
    /// that link. The base may hang from it by fixed joints (ur_description's `base`, the
    /// controller's frame, is such a sibling of the arm): the poses are then in the base's frame,
    /// that fixed transform undone.
    fn path(&self, base: &str, tip: &str, places: &Places) -> Result<(Transform, Vec<&'r urdf_rs::Joint>), InputError> {
        let (tip_up, base_up) = (self.up(tip), self.up(base));
        let parent_of = |j: &urdf_rs::Joint| j.parent.link.clone();
        let tip_and_above: Vec<String> = std::iter::once(tip.to_string())
            .chain(tip_up.iter().map(|j| parent_of(j)))
            .collect();
        let meet = std::iter::once(base.to_string())
            .chain(base_up.iter().map(|j| parent_of(j)))
            .position(|l| tip_and_above.contains(&l));
        let not_below = || {
            places.at_file(ChainProblem::NotBelow {
                tip: tip.to_string(),
                base: base.to_string(),
            })
        };
        let Some(meet) = meet else {
            return Err(not_below());
        };
        let base_side = &base_up[..meet];
        if base_side.iter().any(|j| j.joint_type != urdf_rs::JointType::Fixed) {
            return Err(not_below());
        }
        let common = if meet == 0 {
            base.to_string()
        } else {
            parent_of(base_side[meet - 1])
        };
        let mut meet_t_base = Transform::identity();
        for j in base_side.iter().rev() {
            meet_t_base = meet_t_base * origin_of(&j.origin).ok_or_else(|| places.not_finite(j))?;
        }
        let down = tip_and_above.iter().position(|l| *l == common).unwrap_or(0);
        let mut path: Vec<&urdf_rs::Joint> = tip_up[..down].to_vec();
        path.reverse();
        Ok((meet_t_base, path))
    }
}

/// The moving joints of `path` (top down), each fixed joint folded into the next one's origin
/// (`pending` starts as the transform before the first), and what is left past the last: the tip's
/// offset.
fn fold_fixed_joints(
    mut pending: Transform,
    path: &[&urdf_rs::Joint],
    places: &Places,
) -> Result<(Vec<Joint>, Transform), InputError> {
    let mut joints = Vec::new();
    for j in path {
        let origin = origin_of(&j.origin).ok_or_else(|| places.not_finite(j))?;
        let Some(kind) = moving_kind(j, places)? else {
            pending = pending * origin;
            continue;
        };
        let axis = Vector3::from(j.axis.xyz.0);
        if !axis.iter().all(|v| v.is_finite()) {
            return Err(places.not_finite(j));
        }
        let length = axis.norm();
        if length < 1e-12 {
            return Err(places.at_joint(&j.name, ChainProblem::ZeroAxis { joint: j.name.clone() }));
        }
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            origin: pending * origin,
            axis: axis / length,
            offset: 0.0,
            limits: limits_of(j, places)?,
        });
        pending = Transform::identity();
    }
    Ok((joints, pending))
}

/// A joint's kind on the chain: `None` for a fixed joint; refused when it is none a chain has.
fn moving_kind(j: &urdf_rs::Joint, places: &Places) -> Result<Option<JointKind>, InputError> {
    let unsupported = |kind| {
        places.at_joint(
            &j.name,
            ChainProblem::UnsupportedJoint {
                joint: j.name.clone(),
                kind,
            },
        )
    };
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => return Ok(None),
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Floating => return Err(unsupported(UnsupportedJoint::Floating)),
        urdf_rs::JointType::Planar => return Err(unsupported(UnsupportedJoint::Planar)),
        urdf_rs::JointType::Spherical => return Err(unsupported(UnsupportedJoint::Spherical)),
    };
    if j.mimic.is_some() {
        return Err(places.at_joint(&j.name, ChainProblem::MimicJoint { joint: j.name.clone() }));
    }
    Ok(Some(kind))
}

/// A moving joint's limits.
fn limits_of(j: &urdf_rs::Joint, places: &Places) -> Result<Option<JointLimits>, InputError> {
    match j.joint_type {
        // urdf-rs reads an absent <limit> as 0 … 0; a joint that cannot move has no use on a chain
        // one calibrates with, so that is taken as no limits.
        urdf_rs::JointType::Continuous => Ok(None),
        _ if j.limit.lower == 0.0 && j.limit.upper == 0.0 => Ok(None),
        _ => {
            let (lower, upper) = (j.limit.lower, j.limit.upper);
            if !(lower.is_finite() && upper.is_finite()) {
                return Err(places.not_finite(j));
            }
            if lower > upper {
                return Err(places.at_joint(
                    &j.name,
                    ChainProblem::Limits {
                        joint: j.name.clone(),
                        lower,
                        upper,
                    },
                ));
            }
            Ok(Some(JointLimits { lower, upper }))
        }
    }
}

/// A joint's `<origin xyz rpy>`: URDF's roll, pitch, yaw about the fixed x, y, z axes,
/// `R = Rz(yaw) · Ry(pitch) · Rx(roll)`; `None` when a number is not finite.
fn origin_of(pose: &urdf_rs::Pose) -> Option<Transform> {
    let (xyz, rpy) = (pose.xyz.0, pose.rpy.0);
    if !xyz.iter().chain(&rpy).all(|v| v.is_finite()) {
        return None;
    }
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy[2])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), rpy[1])
        * Rotation3::from_axis_angle(&Vector3::x_axis(), rpy[0]);
    Some(Transform::new(*r.matrix(), Vector3::from(xyz)))
}

/// The leaf links at or below `base`, in a stable order.
fn leaves_below(base: &str, children: &HashMap<&str, Vec<&str>>) -> Vec<String> {
    let mut leaves = BTreeSet::new();
    let mut stack = vec![base];
    let mut seen = BTreeSet::new();
    while let Some(link) = stack.pop() {
        if !seen.insert(link) {
            continue;
        }
        match children.get(link) {
            Some(c) if !c.is_empty() => stack.extend(c.iter().copied()),
            _ => {
                leaves.insert(link.to_string());
            }
        }
    }
    leaves.into_iter().collect()
}
