//! Recordings in time: pose tracks, a tf tree, the moments the robot stands still and the offset
//! between two clocks.
//!
//! - [`PoseTrack`]: poses at increasing stamps, read between them by SLERP of the rotation and
//!   linear interpolation of the translation (as tf2 does), never beyond the first or last.
//! - [`TfTree`]: frames joined by static and dynamic edges; [`TfTree::lookup`] chains any path of
//!   them, up to the common ancestor and down, at one stamp.
//! - [`stillness`]: how fast the robot moves around a stamp, and [`stops`]: one picture per stop.
//! - [`offset_from_speeds`]: the offset between the sensor's and the robot's clocks from their
//!   angular speeds, which are the same whatever X is (A = X B X⁻¹ turns by B's angle; eye-to-hand
//!   alike), and [`offset_with_x`], which refines it against a solved X.
//!
//! Stamps are nanoseconds (`i64`); the clock offset is `robot time = sensor time + offset`.

use crate::Transform;
use crate::rotation::{exp_rotation, log_rotation};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Nanoseconds in a second.
pub const NS: f64 = 1e9;

/// Poses at strictly increasing stamps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseTrack {
    stamps: Vec<i64>,
    poses: Vec<Transform>,
}

/// Why a track cannot be made or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrackError {
    /// A stamp earlier than the one before it.
    #[error("the stamp {at} s comes after {before} s: stamps go backwards")]
    Backwards {
        /// The earlier stamp, seconds.
        before: f64,
        /// The later one, seconds.
        at: f64,
    },
}

impl PoseTrack {
    /// An empty track.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a pose after the last; the same stamp again replaces it (a republished transform), an
    /// earlier one is refused.
    pub fn push(&mut self, stamp_ns: i64, pose: Transform) -> Result<(), TrackError> {
        match self.stamps.last() {
            Some(&last) if stamp_ns < last => Err(TrackError::Backwards {
                before: last as f64 / NS,
                at: stamp_ns as f64 / NS,
            }),
            Some(&last) if stamp_ns == last => {
                if let Some(p) = self.poses.last_mut() {
                    *p = pose;
                }
                Ok(())
            }
            _ => {
                self.stamps.push(stamp_ns);
                self.poses.push(pose);
                Ok(())
            }
        }
    }

    /// The stamps.
    pub fn stamps(&self) -> &[i64] {
        &self.stamps
    }

    /// The poses, one per stamp.
    pub fn poses(&self) -> &[Transform] {
        &self.poses
    }

    /// How many poses.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }

    /// The first and last stamps.
    pub fn span(&self) -> Option<(i64, i64)> {
        Some((*self.stamps.first()?, *self.stamps.last()?))
    }

    /// The pose at `t`, interpolated between the two around it; `None` outside the track.
    pub fn at(&self, t: i64) -> Option<Transform> {
        let (first, last) = self.span()?;
        if t < first || t > last {
            return None;
        }
        let i = self.stamps.partition_point(|&s| s <= t);
        if i == 0 {
            return None;
        }
        let (t0, p0) = (self.stamps[i - 1], &self.poses[i - 1]);
        if t0 == t || i == self.stamps.len() {
            return Some(*p0);
        }
        let (t1, p1) = (self.stamps[i], &self.poses[i]);
        let s = (t - t0) as f64 / (t1 - t0) as f64;
        Some(interpolate(p0, p1, s))
    }

    /// The poses with stamps in `[from, to]` (with their stamps).
    pub fn within(&self, from: i64, to: i64) -> impl Iterator<Item = (i64, &Transform)> {
        let a = self.stamps.partition_point(|&s| s < from);
        let b = self.stamps.partition_point(|&s| s <= to);
        self.stamps[a..b.max(a)].iter().copied().zip(&self.poses[a..b.max(a)])
    }
}

/// SLERP of the rotation, linear in the translation: `s` = 0 gives `a`, 1 gives `b`.
pub fn interpolate(a: &Transform, b: &Transform, s: f64) -> Transform {
    // SLERP as the geodesic a · exp(s · log(aᵀ b)): closed forms, where a quaternion from each matrix
    // would be an iterative fit per lookup (the clock search makes millions of them).
    let step = log_rotation(&(a.rotation.transpose() * b.rotation));
    Transform::new(
        a.rotation * exp_rotation(&(step * s)),
        a.translation + (b.translation - a.translation) * s,
    )
}

#[derive(Debug, Clone)]
enum Edge {
    Static(Transform),
    Dynamic(PoseTrack),
}

/// A tf tree: each frame's parent and the transform `parent_T_child`, static or over time.
#[derive(Debug, Clone, Default)]
pub struct TfTree {
    edges: BTreeMap<String, (String, Edge)>,
}

/// One edge of a [`TfTree`], as a listing shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TfEdge<'a> {
    /// The parent frame.
    pub parent: &'a str,
    /// The child frame.
    pub child: &'a str,
    /// Static, or dynamic with its samples.
    pub kind: TfEdgeKind,
}

/// Whether a tf edge is static (`/tf_static`) or dynamic (`/tf`, over time).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TfEdgeKind {
    /// One transform for all time.
    Static,
    /// Samples over time.
    Dynamic {
        /// How many.
        samples: usize,
        /// The first stamp, ns (0 without samples).
        first_ns: i64,
        /// The last stamp, ns.
        last_ns: i64,
    },
}

/// Why a lookup failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LookupError {
    /// A frame no transform names.
    #[error("no transform names the frame '{frame}'; the tree is:\n{tree}")]
    UnknownFrame {
        /// The frame.
        frame: String,
        /// [`TfTree::describe`].
        tree: String,
    },
    /// Two frames in different trees.
    #[error("'{from}' and '{to}' are not connected; the tree is:\n{tree}")]
    NotConnected {
        /// One frame.
        from: String,
        /// The other.
        to: String,
        /// [`TfTree::describe`].
        tree: String,
    },
    /// A stamp outside the span of a dynamic edge on the path.
    #[error("{parent} → {child} is known from {first} s to {last} s, not at {at} s")]
    OutOfRange {
        /// The edge's parent.
        parent: String,
        /// The edge's child.
        child: String,
        /// Its first stamp, seconds.
        first: f64,
        /// Its last stamp, seconds.
        last: f64,
        /// The stamp asked for, seconds.
        at: f64,
    },
}

/// Why a transform cannot join the tree.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EdgeError {
    /// A frame given a second parent.
    #[error("'{child}' has parent '{old}' and now '{new}': a frame has one parent")]
    SecondParent {
        /// The frame.
        child: String,
        /// Its parent so far.
        old: String,
        /// The new one.
        new: String,
    },
    /// A stamp earlier than the edge's last.
    #[error("{parent} → {child}: {source}")]
    Backwards {
        /// The parent.
        parent: String,
        /// The child.
        child: String,
        /// The stamps.
        source: TrackError,
    },
    /// A frame its own parent.
    #[error("'{0}' is given as its own parent")]
    SelfParent(String),
}

impl TfTree {
    /// An empty tree.
    pub fn new() -> Self {
        Self::default()
    }

    fn check_parent(&self, parent: &str, child: &str) -> Result<(), EdgeError> {
        if parent == child {
            return Err(EdgeError::SelfParent(child.to_string()));
        }
        if let Some((old, _)) = self.edges.get(child)
            && old != parent
        {
            return Err(EdgeError::SecondParent {
                child: child.to_string(),
                old: old.clone(),
                new: parent.to_string(),
            });
        }
        Ok(())
    }

    /// A static transform `parent_T_child` (a later one replaces it).
    pub fn insert_static(&mut self, parent: &str, child: &str, pose: Transform) -> Result<(), EdgeError> {
        self.check_parent(parent, child)?;
        self.edges
            .insert(child.to_string(), (parent.to_string(), Edge::Static(pose)));
        Ok(())
    }

    /// A dynamic transform `parent_T_child` at `stamp_ns`.
    pub fn insert(&mut self, parent: &str, child: &str, stamp_ns: i64, pose: Transform) -> Result<(), EdgeError> {
        self.check_parent(parent, child)?;
        let entry = self
            .edges
            .entry(child.to_string())
            .or_insert_with(|| (parent.to_string(), Edge::Dynamic(PoseTrack::new())));
        match &mut entry.1 {
            Edge::Dynamic(track) => track.push(stamp_ns, pose).map_err(|source| EdgeError::Backwards {
                parent: parent.to_string(),
                child: child.to_string(),
                source,
            }),
            // A static edge republished on /tf stays static.
            Edge::Static(p) => {
                *p = pose;
                Ok(())
            }
        }
    }

    /// Whether a frame is in the tree.
    pub fn has(&self, frame: &str) -> bool {
        self.edges.contains_key(frame) || self.edges.values().any(|(p, _)| p == frame)
    }

    /// Every edge, by child frame: parent, child, and for a dynamic one its samples and span.
    pub fn edges(&self) -> impl Iterator<Item = TfEdge<'_>> {
        self.edges.iter().map(|(child, (parent, edge))| TfEdge {
            parent,
            child,
            kind: match edge {
                Edge::Static(_) => TfEdgeKind::Static,
                Edge::Dynamic(t) => {
                    let (first_ns, last_ns) = t.span().unwrap_or((0, 0));
                    TfEdgeKind::Dynamic {
                        samples: t.len(),
                        first_ns,
                        last_ns,
                    }
                }
            },
        })
    }

    /// The tree, one frame a line, indented under its parent, with each dynamic edge's count and
    /// span.
    pub fn describe(&self) -> String {
        let mut children: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
        for (child, (parent, _)) in &self.edges {
            children.entry(parent.as_str()).or_default().push(child.as_str());
        }
        let roots: Vec<&str> = children
            .keys()
            .copied()
            .filter(|p| !self.edges.contains_key(*p))
            .collect();
        let mut out = String::new();
        fn walk(tree: &TfTree, children: &BTreeMap<&str, Vec<&str>>, frame: &str, depth: usize, out: &mut String) {
            if depth > 64 {
                return;
            }
            let what = match tree.edges.get(frame) {
                None => String::new(),
                Some((_, Edge::Static(_))) => " (static)".to_string(),
                Some((_, Edge::Dynamic(t))) => match t.span() {
                    Some((a, b)) => format!(
                        " ({} samples, {:.3} s to {:.3} s)",
                        t.len(),
                        a as f64 / NS,
                        b as f64 / NS
                    ),
                    None => String::new(),
                },
            };
            out.push_str(&format!("{}{frame}{what}\n", "  ".repeat(depth + 1)));
            for c in children.get(frame).into_iter().flatten() {
                walk(tree, children, c, depth + 1, out);
            }
        }
        for r in roots {
            walk(self, &children, r, 0, &mut out);
        }
        out
    }

    /// The frames from `frame` up to its root, itself first.
    fn ancestry<'a>(&'a self, frame: &'a str) -> Vec<&'a str> {
        let mut out = vec![frame];
        let mut at = frame;
        while let Some((parent, _)) = self.edges.get(at) {
            if out.contains(&parent.as_str()) || out.len() > self.edges.len() {
                break;
            }
            out.push(parent);
            at = parent;
        }
        out
    }

    /// `parent_T_child` of one edge at `t`.
    fn edge_at(&self, child: &str, t: i64) -> Result<Transform, LookupError> {
        match self.edges.get(child) {
            Some((_, Edge::Static(p))) => Ok(*p),
            Some((parent, Edge::Dynamic(track))) => track.at(t).ok_or_else(|| {
                let (a, b) = track.span().unwrap_or((0, 0));
                LookupError::OutOfRange {
                    parent: parent.clone(),
                    child: child.to_string(),
                    first: a as f64 / NS,
                    last: b as f64 / NS,
                    at: t as f64 / NS,
                }
            }),
            None => Ok(Transform::identity()),
        }
    }

    /// `target_T_source` at `t`: up from `source` to the common ancestor, down to `target`.
    pub fn lookup(&self, target: &str, source: &str, t: i64) -> Result<Transform, LookupError> {
        for f in [target, source] {
            if !self.has(f) {
                return Err(LookupError::UnknownFrame {
                    frame: f.to_string(),
                    tree: self.describe(),
                });
            }
        }
        let up_source = self.ancestry(source);
        let up_target = self.ancestry(target);
        let Some(common) = up_source.iter().find(|f| up_target.contains(f)) else {
            return Err(LookupError::NotConnected {
                from: target.to_string(),
                to: source.to_string(),
                tree: self.describe(),
            });
        };
        // common_T_source, then common_T_target.
        let mut common_t_source = Transform::identity();
        for f in up_source.iter().take_while(|f| *f != common) {
            common_t_source = self.edge_at(f, t)? * common_t_source;
        }
        let mut common_t_target = Transform::identity();
        for f in up_target.iter().take_while(|f| *f != common) {
            common_t_target = self.edge_at(f, t)? * common_t_target;
        }
        Ok(common_t_target.inverse() * common_t_source)
    }

    /// The stamps of the dynamic edges on the path between two frames, merged, within the span
    /// they all cover: where a lookup needs no extrapolation and sees every sample.
    pub fn stamps_between(&self, target: &str, source: &str) -> Vec<i64> {
        let up_source = self.ancestry(source);
        let up_target = self.ancestry(target);
        let common = up_source.iter().find(|f| up_target.contains(f)).copied();
        let path = up_source
            .iter()
            .take_while(|f| Some(**f) != common)
            .chain(up_target.iter().take_while(|f| Some(**f) != common));
        let mut stamps: Vec<i64> = Vec::new();
        let (mut lo, mut hi) = (i64::MIN, i64::MAX);
        for f in path {
            if let Some((_, Edge::Dynamic(track))) = self.edges.get(*f)
                && let Some((a, b)) = track.span()
            {
                lo = lo.max(a);
                hi = hi.min(b);
                stamps.extend_from_slice(track.stamps());
            }
        }
        stamps.retain(|&s| s >= lo && s <= hi);
        stamps.sort_unstable();
        stamps.dedup();
        stamps
    }

    /// The track of `target_T_source` at [`TfTree::stamps_between`].
    pub fn track(&self, target: &str, source: &str) -> Result<PoseTrack, LookupError> {
        let mut track = PoseTrack::new();
        let stamps = self.stamps_between(target, source);
        if stamps.is_empty() {
            // Static all the way: one pose, good at any time.
            self.lookup(target, source, 0)?;
            return Ok(track);
        }
        for t in stamps {
            let pose = self.lookup(target, source, t)?;
            // Stamps are sorted and unique: push cannot fail.
            let _ = track.push(t, pose);
        }
        Ok(track)
    }
}

/// How still the robot must be for a picture to count: its speed, over the exposure and a margin
/// either side, below both limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stillness {
    /// Largest translational speed, m/s.
    pub max_speed_m_s: f64,
    /// Largest angular speed, rad/s.
    pub max_speed_rad_s: f64,
    /// Half the window speeds are measured over, each side of the stamp, ns.
    pub half_window_ns: i64,
}

/// The default stillness: 1 mm/s and 0.1°/s over ±50 ms.
pub const DEFAULT_STILLNESS: Stillness = Stillness {
    max_speed_m_s: 1e-3,
    max_speed_rad_s: 0.1 * std::f64::consts::PI / 180.0,
    half_window_ns: 50_000_000,
};

/// The robot's speed around `t`: the largest move of a pose within `[t - w, t + w]` from the pose at
/// `t`, over `w` (translational m/s, angular rad/s). `None` where the track does not cover the window.
pub fn speed_around(track: &PoseTrack, t: i64, half_window_ns: i64) -> Option<(f64, f64)> {
    let w = half_window_ns.max(1);
    let here = track.at(t)?;
    track.at(t - w)?;
    track.at(t + w)?;
    let mut worst = (0.0f64, 0.0f64);
    let ends = [track.at(t - w)?, track.at(t + w)?];
    for pose in track.within(t - w, t + w).map(|(_, p)| *p).chain(ends) {
        worst.0 = worst.0.max(pose.translation_distance(&here));
        worst.1 = worst.1.max(pose.rotation_distance(&here));
    }
    let secs = w as f64 / NS;
    Some((worst.0 / secs, worst.1 / secs))
}

/// Whether the robot stands still at `t`: `Some(true)` still, `Some(false)` moving (with its speeds),
/// `None` outside the track.
pub fn stillness(track: &PoseTrack, t: i64, limits: &Stillness) -> Option<Result<(), (f64, f64)>> {
    let (v, w) = speed_around(track, t, limits.half_window_ns)?;
    Some(if v <= limits.max_speed_m_s && w <= limits.max_speed_rad_s {
        Ok(())
    } else {
        Err((v, w))
    })
}

/// A picture's verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// The one kept for its stop.
    Kept,
    /// Still, but another picture of the same stop is kept.
    SameStop,
    /// Taken while the robot moved, at these speeds (m/s, rad/s).
    Moving(f64, f64),
    /// Outside the robot's track (before its first pose or after its last).
    Uncovered,
}

/// One picture per stop: of the pictures (their stamps, in the sensor's clock, increasing) that are
/// still at `stamp + offset`, the middle of each run of consecutive still pictures between which the
/// robot did not move.
pub fn stops(track: &PoseTrack, stamps: &[i64], offset_ns: i64, limits: &Stillness) -> Vec<Verdict> {
    let mut out: Vec<Verdict> = stamps
        .iter()
        .map(|&s| match stillness(track, s + offset_ns, limits) {
            None => Verdict::Uncovered,
            Some(Ok(())) => Verdict::SameStop,
            Some(Err((v, w))) => Verdict::Moving(v, w),
        })
        .collect();
    let mut i = 0;
    while i < out.len() {
        if out[i] != Verdict::SameStop {
            i += 1;
            continue;
        }
        let mut j = i + 1;
        while j < out.len()
            && out[j] == Verdict::SameStop
            && same_place(track, stamps[j - 1] + offset_ns, stamps[j] + offset_ns, limits)
        {
            j += 1;
        }
        out[(i + j - 1) / 2] = Verdict::Kept;
        i = j;
    }
    out
}

/// Whether the robot stayed put between two stamps (moved by less than the stillness allows over
/// one window).
fn same_place(track: &PoseTrack, a: i64, b: i64, limits: &Stillness) -> bool {
    let secs = limits.half_window_ns as f64 / NS;
    let (Some(pa), Some(pb)) = (track.at(a), track.at(b)) else {
        return false;
    };
    let mut worst = (pa.translation_distance(&pb), pa.rotation_distance(&pb));
    for (_, p) in track.within(a, b) {
        worst.0 = worst.0.max(p.translation_distance(&pa));
        worst.1 = worst.1.max(p.rotation_distance(&pa));
    }
    worst.0 <= limits.max_speed_m_s * secs && worst.1 <= limits.max_speed_rad_s * secs
}

/// An estimated clock offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockOffset {
    /// `robot time = sensor time + offset`, seconds.
    pub offset_s: f64,
    /// Its standard deviation, seconds.
    pub sigma_s: f64,
    /// How many sensor samples it rests on.
    pub samples: usize,
}

/// The angular speed of a track between consecutive samples, at their midpoints (stamp ns, rad/s).
fn angular_speeds(samples: &[(i64, Transform)]) -> Vec<(i64, f64)> {
    samples
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| {
            let dt = (w[1].0 - w[0].0) as f64 / NS;
            ((w[0].0 + w[1].0) / 2, w[1].1.rotation_distance(&w[0].1) / dt)
        })
        .collect()
}

/// The robot's angular speed at `t` over the same interval `dt` the sensor's was measured over.
fn robot_speed(track: &PoseTrack, t: i64, dt: i64) -> Option<f64> {
    let a = track.at(t - dt / 2)?;
    let b = track.at(t + dt / 2)?;
    Some(b.rotation_distance(&a) / (dt as f64 / NS))
}

/// A cost over offsets, its minimum on a grid then refined by a parabola, and the curvature there.
fn minimise(cost: &dyn Fn(i64) -> Option<(f64, usize)>, range_ns: i64, step_ns: i64) -> Option<(f64, f64, usize)> {
    let mut best: Option<(i64, f64, usize)> = None;
    let mut d = -range_ns;
    while d <= range_ns {
        if let Some((c, n)) = cost(d)
            && best.is_none_or(|b| c < b.1)
        {
            best = Some((d, c, n));
        }
        d += step_ns;
    }
    let (d0, c0, n) = best?;
    let h = (step_ns / 4).max(1);
    let (cm, _) = cost(d0 - h)?;
    let (cp, _) = cost(d0 + h)?;
    let curvature = (cp - 2.0 * c0 + cm) / ((h as f64 / NS).powi(2));
    let shift = if curvature > 0.0 {
        -((cp - cm) / (2.0 * h as f64 / NS)) / curvature
    } else {
        0.0
    };
    let shift = shift.clamp(-(h as f64) / NS, h as f64 / NS);
    // Never beyond the range searched (a minimum at its edge refined outward; found by fuzzing).
    let range_s = range_ns as f64 / NS;
    Some(((d0 as f64 / NS + shift).clamp(-range_s, range_s), curvature, n))
}

/// The offset between the sensor's clock and the robot's from their angular speeds: the sensor
/// samples (stamp in its clock, pose) against the robot's track, searched over ±`range_ns`. Needs
/// the robot to have turned during the samples; `None` when too few overlap.
pub fn offset_from_speeds(track: &PoseTrack, sensor: &[(i64, Transform)], range_ns: i64) -> Option<ClockOffset> {
    let speeds = angular_speeds(sensor);
    let dts: Vec<i64> = sensor
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| w[1].0 - w[0].0)
        .collect();
    let cost = |d: i64| -> Option<(f64, usize)> {
        let mut sum = 0.0;
        let mut n = 0usize;
        for (&(t, w), &dt) in speeds.iter().zip(&dts) {
            if let Some(r) = robot_speed(track, t + d, dt) {
                sum += (w - r).powi(2);
                n += 1;
            }
        }
        // Offsets that leave few samples overlapping are not compared with ones that keep them.
        (n * 2 >= speeds.len() && n >= 4).then(|| (sum / n as f64, n))
    };
    let (offset_s, curvature, n) = minimise(&cost, range_ns, 1_000_000)?;
    // Gauss–Newton: the cost is mean squared residual, so its curvature is 2 JᵀJ / n and the
    // residual variance is the cost itself.
    let c = cost((offset_s * NS) as i64)?.0;
    let jtj = curvature * n as f64 / 2.0;
    let sigma_s = if jtj > 0.0 { (c / jtj).sqrt() } else { f64::INFINITY };
    Some(ClockOffset {
        offset_s,
        sigma_s,
        samples: n,
    })
}

/// Where the sensor sits, to refine the offset against: X, `gripper_T_sensor` eye-in-hand
/// (A X = X B with A = T6ᵢ⁻¹ T6ⱼ), `base_T_sensor` eye-to-hand (A = T6ᵢ T6ⱼ⁻¹); B = OBJᵢ OBJⱼ⁻¹.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed {
    /// Eye-in-hand (or eye-to-hand).
    pub eye_in_hand: bool,
    /// `gripper_T_sensor` or `base_T_sensor`.
    pub x: Transform,
}

/// The longest gap between two sensor samples taken as one short motion.
const SHORT_MOTION_NS: i64 = 200_000_000;

/// How far the short motion between two sensor samples (stamps `ti`, `tj` in the robot's clock) is
/// from what the robot's motion then predicts through X, as a 6-vector (rotation rad, translation
/// m over `lever` m): the seed's A X = X B on a motion of tens of milliseconds.
fn misfit(
    track: &PoseTrack,
    fixed: &Fixed,
    (ti, si): (i64, &Transform),
    (tj, sj): (i64, &Transform),
    lever: f64,
) -> Option<[f64; 6]> {
    let (ri, rj) = (track.at(ti)?, track.at(tj)?);
    let a = if fixed.eye_in_hand {
        ri.inverse() * rj
    } else {
        ri * rj.inverse()
    };
    let b = *si * sj.inverse();
    let e = fixed.x.inverse() * a.inverse() * fixed.x * b;
    let r = log_rotation(&e.rotation);
    let p: Vector3<f64> = e.translation / lever;
    Some([r.x, r.y, r.z, p.x, p.y, p.z])
}

/// The offset refined against a solved X: the one that makes the sensor's short motions (between
/// consecutive samples, stamp in its clock) agree best with the robot's through X, searched over
/// ±`range_ns` around `start_s`. Short motions, not absolute poses: an error of the robot's
/// reported poses that changes slowly (a controller's kinematic error, different at each stop)
/// cancels in them, where against absolute poses it pulled the offset by 3 ms in a 10-minute
/// recording with 0.1° and 0.5 mm of it. Translations count over `lever` metres (the target's
/// distance) against rotations.
pub fn offset_with_x(
    track: &PoseTrack,
    sensor: &[(i64, Transform)],
    fixed: &Fixed,
    start_s: f64,
    range_ns: i64,
    lever: f64,
) -> Option<ClockOffset> {
    let start = (start_s * NS) as i64;
    let lever = lever.max(1e-3);
    // Each sample with the last one within SHORT_MOTION_NS after it: as long a motion as the
    // robot's slow error allows, so that the sensor's noise weighs less against it.
    type Sample = (i64, Transform);
    let pairs: Vec<(&Sample, &Sample)> = sensor
        .iter()
        .enumerate()
        .filter_map(|(k, a)| {
            let b = sensor[k + 1..]
                .iter()
                .take_while(|b| b.0 - a.0 <= SHORT_MOTION_NS)
                .last()?;
            (b.0 > a.0).then_some((a, b))
        })
        .collect();
    let cost = |d: i64| -> Option<(f64, usize)> {
        let mut sum = 0.0;
        let mut n = 0usize;
        for ((ti, si), (tj, sj)) in &pairs {
            if let Some(m) = misfit(track, fixed, (ti + start + d, si), (tj + start + d, sj), lever) {
                sum += m.iter().map(|v| v * v).sum::<f64>();
                n += 1;
            }
        }
        (n * 2 >= pairs.len() && n >= 4).then(|| (sum / n as f64, n))
    };
    let (d, curvature, n) = minimise(&cost, range_ns, (range_ns / 50).max(100_000))?;
    let c = cost((d * NS) as i64)?.0;
    // Six residuals a sample; the cost is their mean squared sum over samples.
    let jtj = curvature * n as f64 / 2.0;
    let sigma_s = if jtj > 0.0 {
        (c / 6.0 * 6.0 / jtj).sqrt()
    } else {
        f64::INFINITY
    };
    Some(ClockOffset {
        offset_s: start_s + d,
        sigma_s,
        samples: n,
    })
}

/// Frames of a sensor stream worth posing to find the clock offset: those within `reach_ns` of a
/// moment the robot starts or stops turning (where the angular speed crosses half its peak), at
/// most `most`, spread over the recording.
pub fn around_motion_changes(track: &PoseTrack, stamps: &[i64], reach_ns: i64, most: usize) -> Vec<usize> {
    let samples: Vec<(i64, Transform)> = track
        .stamps()
        .iter()
        .copied()
        .zip(track.poses().iter().copied())
        .collect();
    // Speeds over ~20 ms steps, whatever the track's rate.
    let step = samples
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .filter(|&d| d > 0)
        .min()
        .unwrap_or(1)
        .max(1);
    let stride = ((20_000_000 / step) as usize).max(1);
    let coarse: Vec<(i64, Transform)> = samples.iter().step_by(stride).copied().collect();
    let speeds = angular_speeds(&coarse);
    let peak = speeds.iter().map(|s| s.1).fold(0.0, f64::max);
    if peak <= 0.0 {
        return Vec::new();
    }
    let moving: Vec<bool> = speeds.iter().map(|s| s.1 > peak / 2.0).collect();
    let changes: Vec<i64> = speeds
        .windows(2)
        .zip(moving.windows(2))
        .filter(|(_, m)| m[0] != m[1])
        .map(|(s, _)| s[1].0)
        .collect();
    let mut near: Vec<usize> = stamps
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            let i = changes.partition_point(|c| c < s);
            [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .filter_map(|i| changes.get(i))
                .any(|c| (c - **s).abs() <= reach_ns)
        })
        .map(|(i, _)| i)
        .collect();
    if near.len() > most && most > 0 {
        // Whole runs of consecutive frames are needed for speeds: keep every k-th change's frames.
        let per_change = near.len() as f64 / changes.len().max(1) as f64;
        let keep = ((most as f64 / per_change).floor() as usize).max(1);
        let stride = changes.len().div_ceil(keep).max(1);
        let kept: Vec<i64> = changes.iter().step_by(stride).copied().collect();
        near.retain(|&i| kept.iter().any(|c| (c - stamps[i]).abs() <= reach_ns));
        near.truncate(most);
    }
    near
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(angle: f64, x: f64) -> Transform {
        Transform::new(exp_rotation(&Vector3::new(0.0, 0.0, angle)), Vector3::new(x, 0.0, 0.0))
    }

    #[test]
    fn a_track_interpolates_by_slerp_and_refuses_to_extrapolate() {
        let mut t = PoseTrack::new();
        t.push(0, pose(0.0, 0.0)).unwrap();
        t.push(1_000, pose(1.0, 2.0)).unwrap();
        let mid = t.at(250).unwrap();
        assert!((mid.rotation_distance(&pose(0.25, 0.5))) < 1e-12);
        assert!((mid.translation.x - 0.5).abs() < 1e-12);
        assert_eq!(t.at(-1), None);
        assert_eq!(t.at(1_001), None);
        assert!(matches!(t.push(999, pose(0.0, 0.0)), Err(TrackError::Backwards { .. })));
    }

    proptest::proptest! {
        /// The geodesic form agrees with nalgebra's quaternion SLERP, an independent implementation.
        #[test]
        fn interpolation_is_nalgebras_slerp(a in crate::testing::transform(), b in crate::testing::transform(), s in 0.0..1.0f64) {
            let got = interpolate(&a, &b, s);
            let qa = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(a.rotation));
            let qb = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(b.rotation));
            // Away from half a turn, where the shorter way round is not one way.
            proptest::prop_assume!(qa.angle_to(&qb) < 3.0);
            let want = qa.slerp(&qb, s);
            let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(got.rotation));
            proptest::prop_assert!(q.angle_to(&want) < 1e-9, "{}", q.angle_to(&want));
            proptest::prop_assert!((got.translation - (a.translation * (1.0 - s) + b.translation * s)).norm() < 1e-12);
        }
    }

    #[test]
    fn a_lookup_chains_up_and_down_the_tree() {
        let mut tree = TfTree::new();
        let world_base = pose(0.3, 1.0);
        tree.insert_static("world", "base", world_base).unwrap();
        tree.insert_static("world", "camera", pose(-0.2, 0.5)).unwrap();
        for i in 0..=10 {
            tree.insert("base", "tool0", i * 100, pose(0.1 * i as f64, 0.01 * i as f64))
                .unwrap();
        }
        let got = tree.lookup("camera", "tool0", 550).unwrap();
        let expected = pose(-0.2, 0.5).inverse() * world_base * pose(0.55, 0.055);
        assert!(got.rotation_distance(&expected) < 1e-12 && got.translation_distance(&expected) < 1e-12);
        tree.insert_static("elsewhere", "marker", pose(0.0, 0.0)).unwrap();
        let e = tree.lookup("base", "marker", 0).unwrap_err();
        assert!(
            e.to_string().contains("not connected") && e.to_string().contains("tool0 (11 samples"),
            "{e}"
        );
        assert!(matches!(
            tree.lookup("base", "tool0", 2_000),
            Err(LookupError::OutOfRange { .. })
        ));
        assert!(matches!(
            tree.insert_static("camera", "tool0", pose(0.0, 0.0)),
            Err(EdgeError::SecondParent { .. })
        ));
    }

    /// A robot that stops at 0, 2, 4 … s for a second and turns 0.3 rad (and moves 0.1 m) in
    /// between, sampled every 2 ms.
    fn stop_and_go() -> PoseTrack {
        let mut t = PoseTrack::new();
        for i in 0..=5_000i64 {
            let s = i as f64 * 0.002;
            let k = (s / 2.0).floor();
            let f = (s - 2.0 * k - 1.0).clamp(0.0, 1.0);
            let smooth = f * f * (3.0 - 2.0 * f);
            let a = 0.3 * (k + smooth);
            t.push(i * 2_000_000, pose(a, 0.1 * (k + smooth))).unwrap();
        }
        t
    }

    #[test]
    fn one_picture_is_kept_a_stop_and_none_while_moving() {
        let track = stop_and_go();
        let stamps: Vec<i64> = (0..300).map(|i| 100_000_000 + i * 33_333_333).collect();
        let v = stops(&track, &stamps, 0, &DEFAULT_STILLNESS);
        let kept: Vec<f64> = stamps
            .iter()
            .zip(&v)
            .filter(|(_, v)| **v == Verdict::Kept)
            .map(|(s, _)| *s as f64 / NS)
            .collect();
        // Stops are [0, 1], [2, 3] … ; each kept picture lies in one, one per stop.
        assert_eq!(kept.len(), 5, "{kept:?}");
        for (k, s) in kept.iter().enumerate() {
            assert!(*s > 2.0 * k as f64 && *s < 2.0 * k as f64 + 1.0, "{kept:?}");
        }
        for (s, v) in stamps.iter().zip(&v) {
            let phase = (*s as f64 / NS) % 2.0;
            if phase > 1.06 && phase < 1.94 {
                assert!(matches!(v, Verdict::Moving(..)), "{} s", *s as f64 / NS);
            }
        }
    }

    /// An eye-in-hand camera's X, and what it sees of the board at z of a robot moving as `track`
    /// at 30 Hz, its clock `offset_s` behind the robot's: its stamp t was taken at robot time
    /// t + offset.
    fn camera_on(track: &PoseTrack, offset_s: f64) -> (Transform, Vec<(i64, Transform)>) {
        let x = Transform::new(
            exp_rotation(&Vector3::new(0.4, -0.2, 0.1)),
            Vector3::new(0.02, 0.05, 0.1),
        );
        let z = Transform::new(exp_rotation(&Vector3::new(0.1, 0.2, 0.0)), Vector3::new(0.5, 0.0, -0.3));
        let sensor = (0..280)
            .map(|i| 100_000_000 + i * 33_333_333)
            .map(|t: i64| {
                let robot = track.at(t + (offset_s * NS) as i64).unwrap();
                (t, (robot * x).inverse() * z)
            })
            .collect();
        (x, sensor)
    }

    #[test]
    fn the_clock_offset_is_found_from_speeds_and_refined_with_x() {
        let track = stop_and_go();
        let truth = 0.037;
        let (x, sensor) = camera_on(&track, truth);
        let coarse = offset_from_speeds(&track, &sensor, 200_000_000).unwrap();
        assert!((coarse.offset_s - truth).abs() < 2e-3, "{coarse:?}");
        let fixed = Fixed { eye_in_hand: true, x };
        let fine = offset_with_x(&track, &sensor, &fixed, coarse.offset_s, 10_000_000, 0.5).unwrap();
        assert!((fine.offset_s - truth).abs() < 1e-4, "{fine:?}");
        let near = around_motion_changes(
            &track,
            &sensor.iter().map(|s| s.0).collect::<Vec<_>>(),
            300_000_000,
            1000,
        );
        assert!(!near.is_empty() && near.len() < sensor.len());
    }

    /// A true offset beyond the range searched gives an estimate at its edge, never beyond it (the
    /// parabola's refinement had stepped past it: found by the bag_stations fuzz target).
    #[test]
    fn the_offset_stays_within_the_range_searched() {
        let track = stop_and_go();
        let (_, sensor) = camera_on(&track, 0.3);
        let o = offset_from_speeds(&track, &sensor, 200_000_000).unwrap();
        assert!(o.offset_s.abs() <= 0.2, "{o:?}");
    }

    /// A controller whose reported poses are off by a different 0.1° and 0.5 mm at each stop (and
    /// in between, the error blended as the poses are): the offset refined with X stays within
    /// 0.1 ms (0.016 ms), where fitting absolute poses was pulled by 0.55 ms.
    #[test]
    fn a_slow_robot_error_does_not_pull_the_refined_offset() {
        let truth_track = stop_and_go();
        let error = |k: f64| {
            Transform::new(
                exp_rotation(&Vector3::new(
                    0.1f64.to_radians() * (k * 1.7).sin(),
                    0.1f64.to_radians() * (k * 2.3).cos(),
                    0.0,
                )),
                Vector3::new(5e-4 * (k * 0.9).cos(), 5e-4 * (k * 1.3).sin(), -5e-4 * (k * 0.7).sin()),
            )
        };
        let mut reported = PoseTrack::new();
        for (&t, p) in truth_track.stamps().iter().zip(truth_track.poses()) {
            let s = t as f64 / NS;
            let k = (s / 2.0).floor();
            let f = (s - 2.0 * k - 1.0).clamp(0.0, 1.0);
            let blended = interpolate(&error(k), &error(k + 1.0), f * f * (3.0 - 2.0 * f));
            reported.push(t, *p * blended).unwrap();
        }
        let truth = 0.037;
        let (x, sensor) = camera_on(&truth_track, truth);
        let fixed = Fixed { eye_in_hand: true, x };
        let fine = offset_with_x(&reported, &sensor, &fixed, truth + 0.004, 10_000_000, 0.5).unwrap();
        assert!((fine.offset_s - truth).abs() < 1e-4, "{fine:?}");
    }
}
