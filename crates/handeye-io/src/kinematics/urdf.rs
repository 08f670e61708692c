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
    // The line of a joint's element, for its problems.
    let joint_lines: HashMap<&str, usize> = root
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .filter_map(|n| Some((n.attribute("name")?, doc.text_pos_at(n.range().start).row as usize)))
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
    let at_file = |problem| InputError::new(file, None, Reason::Chain(Box::new(problem)));
    let at_joint =
        |name: &str, problem| InputError::new(file, joint_lines.get(name).copied(), Reason::Chain(Box::new(problem)));

    let links: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
    let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
    for j in &robot.joints {
        if parent_joint.insert(j.child.link.as_str(), j).is_some() {
            return Err(at_joint(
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
    let known: BTreeSet<&str> = links
        .iter()
        .map(String::as_str)
        .chain(
            robot
                .joints
                .iter()
                .flat_map(|j| [j.parent.link.as_str(), j.child.link.as_str()]),
        )
        .collect();
    let unknown = |link: &str, role| {
        at_file(ChainProblem::UnknownLink {
            link: link.to_string(),
            role,
            links: known.iter().map(|s| s.to_string()).collect(),
        })
    };
    let base = match base_link {
        Some(b) if known.contains(b) => b.to_string(),
        Some(b) => return Err(unknown(b, LinkRole::Base)),
        None => {
            let roots: Vec<String> = known
                .iter()
                .filter(|l| !parent_joint.contains_key(**l))
                .map(|s| s.to_string())
                .collect();
            match roots.as_slice() {
                [one] => one.clone(),
                [] => return Err(at_file(ChainProblem::NoRoot)),
                _ => return Err(at_file(ChainProblem::SeveralRoots { roots })),
            }
        }
    };
    let tip = match tip_link {
        Some(t) if known.contains(t) => t.to_string(),
        Some(t) => return Err(unknown(t, LinkRole::Tip)),
        None => {
            let leaves = leaves_below(&base, &children);
            match leaves.as_slice() {
                [one] => one.clone(),
                _ => return Err(at_file(ChainProblem::NoUniqueLeaf { leaves })),
            }
        }
    };
    // The joints from a link up to the root, nearest first (a cycle is cut at the number of joints).
    let up = |from: &str| {
        let mut joints: Vec<&urdf_rs::Joint> = Vec::new();
        let mut link = from;
        while let Some(j) = parent_joint.get(link) {
            if joints.len() > robot.joints.len() {
                break;
            }
            joints.push(j);
            link = j.parent.link.as_str();
        }
        joints
    };
    let (tip_up, base_up) = (up(&tip), up(&base));
    // The chain runs down from the lowest link both hang from. The base may hang from it by fixed
    // joints (ur_description's `base`, the controller's frame, is such a sibling of the arm): the
    // poses are then in the base's frame, that fixed transform undone.
    let parent_of = |j: &urdf_rs::Joint| j.parent.link.clone();
    let tip_and_above: Vec<String> = std::iter::once(tip.clone())
        .chain(tip_up.iter().map(|j| parent_of(j)))
        .collect();
    let meet = std::iter::once(base.clone())
        .chain(base_up.iter().map(|j| parent_of(j)))
        .position(|l| tip_and_above.contains(&l));
    let not_below = || {
        at_file(ChainProblem::NotBelow {
            tip: tip.clone(),
            base: base.clone(),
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
        base.clone()
    } else {
        parent_of(base_side[meet - 1])
    };
    let mut meet_t_base = Transform::identity();
    for j in base_side.iter().rev() {
        let origin =
            origin_of(&j.origin).ok_or_else(|| at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() }))?;
        meet_t_base = meet_t_base * origin;
    }
    let down = tip_and_above.iter().position(|l| *l == common).unwrap_or(0);
    let mut path: Vec<&urdf_rs::Joint> = tip_up[..down].to_vec();
    path.reverse();

    let mut pending = meet_t_base.inverse();
    let mut joints = Vec::new();
    for j in path {
        let origin =
            origin_of(&j.origin).ok_or_else(|| at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() }))?;
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => {
                pending = pending * origin;
                continue;
            }
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Floating => return Err(unsupported(&at_joint, j, UnsupportedJoint::Floating)),
            urdf_rs::JointType::Planar => return Err(unsupported(&at_joint, j, UnsupportedJoint::Planar)),
            urdf_rs::JointType::Spherical => return Err(unsupported(&at_joint, j, UnsupportedJoint::Spherical)),
        };
        if j.mimic.is_some() {
            return Err(at_joint(&j.name, ChainProblem::MimicJoint { joint: j.name.clone() }));
        }
        let axis = Vector3::from(j.axis.xyz.0);
        if !axis.iter().all(|v| v.is_finite()) {
            return Err(at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() }));
        }
        let length = axis.norm();
        if length < 1e-12 {
            return Err(at_joint(&j.name, ChainProblem::ZeroAxis { joint: j.name.clone() }));
        }
        let limits = match j.joint_type {
            // urdf-rs reads an absent <limit> as 0 … 0; a joint that cannot move has no use on a
            // chain one calibrates with, so that is taken as no limits.
            urdf_rs::JointType::Continuous => None,
            _ if j.limit.lower == 0.0 && j.limit.upper == 0.0 => None,
            _ => {
                let (lower, upper) = (j.limit.lower, j.limit.upper);
                if !(lower.is_finite() && upper.is_finite()) {
                    return Err(at_joint(&j.name, ChainProblem::NotFinite { joint: j.name.clone() }));
                }
                if lower > upper {
                    return Err(at_joint(
                        &j.name,
                        ChainProblem::Limits {
                            joint: j.name.clone(),
                            lower,
                            upper,
                        },
                    ));
                }
                Some(JointLimits { lower, upper })
            }
        };
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            origin: pending * origin,
            axis: axis / length,
            offset: 0.0,
            limits,
        });
        pending = Transform::identity();
    }
    if joints.is_empty() {
        return Err(at_file(ChainProblem::NoJoints {
            base: base.clone(),
            tip: tip.clone(),
        }));
    }
    Ok(Kinematics {
        chain: Chain {
            base_frame: base,
            tip_frame: tip,
            joints,
            tip: pending,
        },
        table: None,
        origin: file.to_string(),
    })
}

fn unsupported(
    at_joint: &impl Fn(&str, ChainProblem) -> InputError,
    j: &urdf_rs::Joint,
    kind: UnsupportedJoint,
) -> InputError {
    at_joint(
        &j.name,
        ChainProblem::UnsupportedJoint {
            joint: j.name.clone(),
            kind,
        },
    )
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
