//! URDF robot descriptions: the chain from a base link to a tip link, fixed joints folded into the
//! next joint's origin. The XML is parsed with `roxmltree`, and the elements a chain needs (`<link
//! name>`, `<joint name type>` with `<parent link>`, `<child link>`, `<origin xyz rpy>`, `<axis
//! xyz>`, `<limit lower upper>`, `<mimic>`) are read from it here, so that every problem is placed
//! at its element's line. (`urdf-rs`, read before, gave no lines, and with its XML and regex stack
//! was an eighth of a cold build.)

use super::model::Kinematics;
use crate::error::{ChainProblem, InputError, LinkRole, MAX_ANGLE_RAD, Reason, UnsupportedJoint};
use crate::read::station_file::LineIndex;
use handeye::Transform;
use handeye::kinematics::{Chain, Joint, JointKind, JointLimits};
use nalgebra::{Rotation3, Vector3};
use std::collections::{BTreeSet, HashMap, HashSet};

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

    fn not_finite(&self, j: &UrdfJoint) -> InputError {
        self.at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() })
    }

    /// The origin [`origin_of`] refused: not finite, or beyond what a robot has.
    fn bad_origin(&self, j: &UrdfJoint) -> InputError {
        if j.origin.xyz.iter().chain(&j.origin.rpy).all(|v| v.is_finite()) {
            self.at_joint(&j.name, ChainProblem::AbsurdLength { joint: j.name.clone() })
        } else {
            self.not_finite(j)
        }
    }
}

/// A joint's type, as URDF names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JointType {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
    Floating,
    Planar,
    Spherical,
}

/// `<origin xyz rpy>`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pose {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

/// What a chain needs of a `<joint>`.
#[derive(Debug, Clone, PartialEq)]
struct UrdfJoint {
    name: String,
    joint_type: JointType,
    parent: String,
    child: String,
    origin: Pose,
    axis: [f64; 3],
    /// `<limit lower upper>`, 0 … 0 when absent (as URDF's defaults).
    limit: (f64, f64),
    mimic: bool,
}

/// The links' names and the joints.
struct Robot {
    links: Vec<String>,
    joints: Vec<UrdfJoint>,
}

/// `n`'s first child element named `tag`.
fn child<'a, 'input>(n: roxmltree::Node<'a, 'input>, tag: &str) -> Option<roxmltree::Node<'a, 'input>> {
    n.children().find(|c| c.has_tag_name(tag))
}

/// The XML parsed, its root checked to be `<robot>`, and its links and joints read.
fn read<'a>(file: &'a str, text: &str) -> Result<(Robot, Places<'a>), InputError> {
    crate::check_xml_nesting(text).map_err(|e| InputError::new(file, Some(e.line), Reason::TooDeep))?;
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| InputError::new(file, Some(e.pos().row as usize), Reason::Xml { error: e.to_string() }))?;
    // roxmltree's own `text_pos_at` counts from the start each time, quadratic over a long chain.
    let lines = LineIndex::new(text);
    let line = |n: roxmltree::Node| lines.line(n.range().start);
    let bad = |n: roxmltree::Node, error: String| InputError::new(file, Some(line(n)), Reason::Urdf { error });
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(bad(
            root,
            format!("the root element is <{}>, not <robot>", root.tag_name().name()),
        ));
    }
    let attribute = |n: roxmltree::Node, name: &str| -> Result<String, InputError> {
        n.attribute(name)
            .map(str::to_string)
            .ok_or_else(|| bad(n, format!("<{}> has no {name}=\"…\" attribute", n.tag_name().name())))
    };
    // Three numbers, as `xyz="0 0 0.1"`; `default` when the attribute is absent.
    let triple = |n: roxmltree::Node, name: &str, default: [f64; 3]| -> Result<[f64; 3], InputError> {
        let Some(text) = n.attribute(name) else {
            return Ok(default);
        };
        let values: Option<Vec<f64>> = text.split_whitespace().map(|v| v.parse().ok()).collect();
        match values.as_deref() {
            Some(&[a, b, c]) => Ok([a, b, c]),
            _ => Err(bad(
                n,
                format!("{name}=\"{text}\" of <{}> is not three numbers", n.tag_name().name()),
            )),
        }
    };
    let number = |n: roxmltree::Node, name: &str| -> Result<f64, InputError> {
        match n.attribute(name) {
            None => Ok(0.0),
            Some(text) => text.trim().parse().map_err(|_| {
                bad(
                    n,
                    format!("{name}=\"{text}\" of <{}> is not a number", n.tag_name().name()),
                )
            }),
        }
    };
    let mut links = Vec::new();
    let mut link_names = HashSet::new();
    let mut joints = Vec::new();
    let mut joint_lines = HashMap::new();
    for n in root.children().filter(roxmltree::Node::is_element) {
        match n.tag_name().name() {
            "link" => {
                let name = attribute(n, "name")?;
                if !link_names.insert(name.clone()) {
                    return Err(bad(n, format!("a second link named '{name}'")));
                }
                links.push(name);
            }
            "joint" => {
                let name = attribute(n, "name")?;
                let type_name = attribute(n, "type")?;
                let joint_type = match type_name.as_str() {
                    "fixed" => JointType::Fixed,
                    "revolute" => JointType::Revolute,
                    "continuous" => JointType::Continuous,
                    "prismatic" => JointType::Prismatic,
                    "floating" => JointType::Floating,
                    "planar" => JointType::Planar,
                    "spherical" => JointType::Spherical,
                    other => return Err(bad(n, format!("joint '{name}' has the unknown type '{other}'"))),
                };
                let link_of = |tag: &str| -> Result<String, InputError> {
                    let element = child(n, tag).ok_or_else(|| bad(n, format!("joint '{name}' has no <{tag}>")))?;
                    attribute(element, "link")
                };
                let origin = match child(n, "origin") {
                    Some(o) => Pose {
                        xyz: triple(o, "xyz", [0.0; 3])?,
                        rpy: triple(o, "rpy", [0.0; 3])?,
                    },
                    None => Pose {
                        xyz: [0.0; 3],
                        rpy: [0.0; 3],
                    },
                };
                let axis = match child(n, "axis") {
                    Some(a) => triple(a, "xyz", [1.0, 0.0, 0.0])?,
                    None => [1.0, 0.0, 0.0],
                };
                let limit = match child(n, "limit") {
                    Some(l) => (number(l, "lower")?, number(l, "upper")?),
                    None => (0.0, 0.0),
                };
                if joint_lines.insert(name.clone(), line(n)).is_some() {
                    return Err(bad(
                        n,
                        format!("a second joint named '{name}': one joint column would drive both"),
                    ));
                }
                joints.push(UrdfJoint {
                    parent: link_of("parent")?,
                    child: link_of("child")?,
                    name,
                    joint_type,
                    origin,
                    axis,
                    limit,
                    mimic: child(n, "mimic").is_some(),
                });
            }
            _ => {}
        }
    }
    Ok((Robot { links, joints }, Places { file, joint_lines }))
}

/// The links and joints as a tree: each link's joint to its parent, and its children.
struct Tree<'r> {
    joints: usize,
    parent_joint: HashMap<&'r str, &'r UrdfJoint>,
    children: HashMap<&'r str, Vec<&'r str>>,
    known: BTreeSet<&'r str>,
}

impl<'r> Tree<'r> {
    fn new(robot: &'r Robot, places: &Places) -> Result<Self, InputError> {
        let mut parent_joint: HashMap<&str, &UrdfJoint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
        for j in &robot.joints {
            if parent_joint.insert(j.child.as_str(), j).is_some() {
                return Err(places.at_joint(&j.name, ChainProblem::TwoParents { link: j.child.clone() }));
            }
            children.entry(j.parent.as_str()).or_default().push(j.child.as_str());
        }
        let known = robot
            .links
            .iter()
            .map(String::as_str)
            .chain(robot.joints.iter().flat_map(|j| [j.parent.as_str(), j.child.as_str()]))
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
    fn up(&self, from: &str) -> Vec<&'r UrdfJoint> {
        let mut joints: Vec<&UrdfJoint> = Vec::new();
        let mut link = from;
        while let Some(j) = self.parent_joint.get(link) {
            if joints.len() > self.joints {
                break;
            }
            joints.push(j);
            link = j.parent.as_str();
        }
        joints
    }

    /// The joints from the lowest link both hang from down to the tip, and where the base is from
    /// that link. The base may hang from it by fixed joints (ur_description's `base`, the
    /// controller's frame, is such a sibling of the arm): the poses are then in the base's frame,
    /// that fixed transform undone.
    fn path(&self, base: &str, tip: &str, places: &Places) -> Result<(Transform, Vec<&'r UrdfJoint>), InputError> {
        let (tip_up, base_up) = (self.up(tip), self.up(base));
        let parent_of = |j: &UrdfJoint| j.parent.clone();
        let tip_and_above: Vec<String> = std::iter::once(tip.to_string())
            .chain(tip_up.iter().map(|j| parent_of(j)))
            .collect();
        let above_tip: HashSet<&str> = tip_and_above.iter().map(String::as_str).collect();
        let meet = std::iter::once(base.to_string())
            .chain(base_up.iter().map(|j| parent_of(j)))
            .position(|l| above_tip.contains(l.as_str()));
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
        if base_side.iter().any(|j| j.joint_type != JointType::Fixed) {
            return Err(not_below());
        }
        let common = if meet == 0 {
            base.to_string()
        } else {
            parent_of(base_side[meet - 1])
        };
        let mut meet_t_base = Transform::identity();
        for j in base_side.iter().rev() {
            meet_t_base = meet_t_base * origin_of(&j.origin).ok_or_else(|| places.bad_origin(j))?;
        }
        let down = tip_and_above.iter().position(|l| *l == common).unwrap_or(0);
        let mut path: Vec<&UrdfJoint> = tip_up[..down].to_vec();
        path.reverse();
        Ok((meet_t_base, path))
    }
}

/// The moving joints of `path` (top down), each fixed joint folded into the next one's origin
/// (`pending` starts as the transform before the first), and what is left past the last: the tip's
/// offset.
fn fold_fixed_joints(
    mut pending: Transform,
    path: &[&UrdfJoint],
    places: &Places,
) -> Result<(Vec<Joint>, Transform), InputError> {
    let mut joints = Vec::new();
    for j in path {
        let origin = origin_of(&j.origin).ok_or_else(|| places.bad_origin(j))?;
        let Some(kind) = moving_kind(j, places)? else {
            pending = pending * origin;
            continue;
        };
        let axis = Vector3::from(j.axis);
        if !axis.iter().all(|v| v.is_finite()) {
            return Err(places.not_finite(j));
        }
        // Scaled by its largest entry first: the norm of `1e200 0 0` overflows, of `1e-200 0 0`
        // underflows, and both are directions.
        let largest = axis.amax();
        if largest < 1e-12 {
            return Err(places.at_joint(&j.name, ChainProblem::ZeroAxis { joint: j.name.clone() }));
        }
        let axis = axis / largest;
        let length = axis.norm();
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
fn moving_kind(j: &UrdfJoint, places: &Places) -> Result<Option<JointKind>, InputError> {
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
        JointType::Fixed => return Ok(None),
        JointType::Revolute | JointType::Continuous => JointKind::Revolute,
        JointType::Prismatic => JointKind::Prismatic,
        JointType::Floating => return Err(unsupported(UnsupportedJoint::Floating)),
        JointType::Planar => return Err(unsupported(UnsupportedJoint::Planar)),
        JointType::Spherical => return Err(unsupported(UnsupportedJoint::Spherical)),
    };
    if j.mimic {
        return Err(places.at_joint(&j.name, ChainProblem::MimicJoint { joint: j.name.clone() }));
    }
    Ok(Some(kind))
}

/// A moving joint's limits.
fn limits_of(j: &UrdfJoint, places: &Places) -> Result<Option<JointLimits>, InputError> {
    match j.joint_type {
        // An absent <limit> reads as 0 … 0; a joint that cannot move has no use on a chain one
        // calibrates with, so that is taken as no limits.
        JointType::Continuous => Ok(None),
        _ if j.limit == (0.0, 0.0) => Ok(None),
        _ => {
            let (lower, upper) = j.limit;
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
fn origin_of(pose: &Pose) -> Option<Transform> {
    let (xyz, rpy) = (pose.xyz, pose.rpy);
    if !xyz.iter().chain(&rpy).all(|v| v.is_finite()) {
        return None;
    }
    if xyz.iter().any(|v| v.abs() > handeye::MAX_TRANSLATION_M) || rpy.iter().any(|v| v.abs() > MAX_ANGLE_RAD) {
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
