//! The report page's 3-D view of the cell: the base, every station's gripper, the sensor at X, the
//! target and the working points with their ellipsoids, drawn in orthographic projection from three
//! fixed viewpoints (top, front, side), as inline SVG with every frame labelled. A camera behind the
//! robot or a board under the table shows at a glance.

use super::model::Report;
use handeye::{Setup, Transform};
use nalgebra::{Matrix3, SymmetricEigen, Vector2, Vector3};
use std::fmt::Write;

macro_rules! put {
    ($out:expr, $($arg:tt)*) => {
        let _ = write!($out, $($arg)*);
    };
}

/// A view: which base axes go right and up, and its name.
struct View {
    name: &'static str,
    right: Vector3<f64>,
    up: Vector3<f64>,
    axes: (&'static str, &'static str),
}

const VIEWS: [View; 3] = [
    View {
        name: "top (looking down −z)",
        right: Vector3::new(1.0, 0.0, 0.0),
        up: Vector3::new(0.0, 1.0, 0.0),
        axes: ("x", "y"),
    },
    View {
        name: "front (looking along +y)",
        right: Vector3::new(1.0, 0.0, 0.0),
        up: Vector3::new(0.0, 0.0, 1.0),
        axes: ("x", "z"),
    },
    View {
        name: "side (looking along −x)",
        right: Vector3::new(0.0, 1.0, 0.0),
        up: Vector3::new(0.0, 0.0, 1.0),
        axes: ("y", "z"),
    },
];

/// What the view draws, in the base frame.
struct Scene {
    /// Every station's gripper.
    grippers: Vec<Transform>,
    /// The sensor, and the station whose pose puts it there (eye-in-hand).
    sensor: Transform,
    /// The target.
    target: Transform,
    /// Working points and their covariance, m².
    points: Vec<(Vector3<f64>, Matrix3<f64>)>,
    /// The middle of everything drawn.
    centre: Vector3<f64>,
    /// How far the drawing reaches from it: the frames' triads are a tenth of it.
    extent: f64,
}

fn scene(report: &Report) -> Option<Scene> {
    if report.robot_poses.is_empty() {
        return None;
    }
    let x = report.transform.transform();
    let z = report.target.transform();
    // Eye-in-hand the sensor rides on a gripper: the prediction's station, else the first.
    let k = report
        .prediction
        .as_ref()
        .and_then(|p| p.station)
        .and_then(|s| report.robot_poses.iter().position(|(n, _)| *n == s))
        .unwrap_or(0);
    let at = report.robot_poses.get(k).map(|(_, t)| *t)?;
    let (sensor, target) = match report.setup {
        Setup::EyeInHand => (at * x, z),
        Setup::EyeToHand => (x, at * z),
    };
    let points: Vec<(Vector3<f64>, Matrix3<f64>)> = report
        .prediction
        .iter()
        .flat_map(|p| &p.points)
        .map(|p| {
            (
                Vector3::from(p.base_point),
                Matrix3::from_fn(|i, j| p.covariance_mm2[i][j] * 1e-6),
            )
        })
        .collect();
    let mut all: Vec<Vector3<f64>> = report.robot_poses.iter().map(|(_, t)| t.translation).collect();
    all.extend([Vector3::zeros(), sensor.translation, target.translation]);
    all.extend(points.iter().map(|p| p.0));
    let low = all.iter().fold(Vector3::repeat(f64::INFINITY), |m, p| m.inf(p));
    let high = all.iter().fold(Vector3::repeat(f64::NEG_INFINITY), |m, p| m.sup(p));
    let centre = (low + high) / 2.0;
    let extent = ((high - low) / 2.0).amax().max(0.05);
    if !extent.is_finite() || !centre.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(Scene {
        grippers: report.robot_poses.iter().map(|(_, t)| *t).collect(),
        sensor,
        target,
        points,
        centre,
        extent,
    })
}

/// The scale that makes the largest ellipsoid visible: a power of ten, so that the caption can say
/// it.
fn ellipse_scale(points: &[(Vector3<f64>, Matrix3<f64>)], extent: f64) -> f64 {
    let largest = points
        .iter()
        .map(|(_, c)| c.diagonal().amax().max(0.0).sqrt())
        .fold(0.0, f64::max);
    if largest <= 0.0 {
        return 1.0;
    }
    let want = extent * 0.04;
    10f64.powf((want / largest).log10().floor()).max(1.0)
}

/// The 3-D view of `report`'s cell, or nothing when the report has no station poses.
pub(super) fn scene_svg(report: &Report) -> String {
    let Some(s) = scene(report) else {
        return String::new();
    };
    let scale = ellipse_scale(&s.points, s.extent);
    let mut out = String::new();
    put!(
        out,
        "<p>The cell from three sides, base frame, metres: the base (origin), each station's gripper (dots, \
         their z axis drawn), the sensor at X{} and the target; axes x red, y green, z blue. The working \
         points' 1σ ellipses are drawn ×{scale}.</p><div id=\"scene\">",
        if report.setup == Setup::EyeInHand {
            " (on the station the prediction is seen from)"
        } else {
            ""
        }
    );
    for view in &VIEWS {
        out.push_str(&view_svg(&s, view, scale));
    }
    out.push_str("</div>");
    out
}

fn view_svg(s: &Scene, view: &View, scale: f64) -> String {
    let size = 250.0;
    let half = size / 2.0;
    let k = (half - 20.0) / s.extent;
    let at = |p: &Vector3<f64>| {
        let d = p - s.centre;
        Vector2::new(half + k * d.dot(&view.right), half - k * d.dot(&view.up))
    };
    let mut out = String::new();
    put!(
        out,
        "<svg class=\"scene\" viewBox=\"0 0 {size} {size}\" width=\"{size}\" height=\"{size}\" role=\"img\" \
         aria-label=\"{}\" style=\"display:inline-block;border:1px solid #ddd;margin-right:.5em\">",
        view.name
    );
    put!(out, "<rect width=\"{size}\" height=\"{size}\" fill=\"#fff\"/>");
    put!(out, "<text x=\"4\" y=\"12\" font-size=\"10\">{}</text>", view.name);
    // The view's own axes, bottom left.
    put!(
        out,
        "<text x=\"{}\" y=\"{}\" font-size=\"9\">→ {}  ↑ {}</text>",
        4.0,
        size - 4.0,
        view.axes.0,
        view.axes.1
    );
    let triad = |out: &mut String, t: &Transform, length: f64, label: &str| {
        let o = at(&t.translation);
        for (i, colour) in ["#d33", "#3a3", "#33d"].iter().enumerate() {
            let e = at(&(t.translation + t.rotation.column(i) * length));
            put!(
                out,
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"1.5\"/>",
                o.x,
                o.y,
                e.x,
                e.y
            );
        }
        put!(
            out,
            "<text class=\"frame\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\">{label}</text>",
            o.x + 3.0,
            o.y - 3.0
        );
    };
    let len = s.extent * 0.1;
    triad(&mut out, &Transform::identity(), len * 1.5, "base");
    for (i, g) in s.grippers.iter().enumerate() {
        let o = at(&g.translation);
        let e = at(&(g.translation + g.rotation.column(2) * len * 0.5));
        put!(
            out,
            "<g class=\"gripper\"><title>gripper, station {}</title><circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2\" fill=\"#888\"/>\
             <line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#33d\" opacity=\".5\"/></g>",
            i + 1,
            o.x,
            o.y,
            o.x,
            o.y,
            e.x,
            e.y
        );
    }
    if let Some(g) = s.grippers.first() {
        let o = at(&g.translation);
        put!(
            out,
            "<text class=\"frame\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"#666\">gripper</text>",
            o.x + 3.0,
            o.y + 10.0
        );
    }
    // The sensor as a frustum along its z axis, with its triad.
    let c = s.sensor.translation;
    let corner = |u: f64, v: f64| {
        s.sensor
            .transform_point(&Vector3::new(u * len * 0.6, v * len * 0.45, len * 1.2))
    };
    let apex = at(&c);
    for (u, v) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let q = at(&corner(u, v));
        put!(
            out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#555\"/>",
            apex.x,
            apex.y,
            q.x,
            q.y
        );
    }
    triad(&mut out, &s.sensor, len, "sensor");
    triad(&mut out, &s.target, len, "target");
    for (i, (p, cov)) in s.points.iter().enumerate() {
        out.push_str(&ellipse(&at(p), cov, view, k * scale));
        let q = at(p);
        put!(
            out,
            "<text class=\"frame\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"#a40\">point {}</text>",
            q.x + 4.0,
            q.y + 12.0,
            i + 1
        );
    }
    out.push_str("</svg>");
    out
}

/// The 1σ ellipse of a covariance projected on a view, `k` pixels a metre.
fn ellipse(centre: &Vector2<f64>, cov: &Matrix3<f64>, view: &View, k: f64) -> String {
    // The projection flips the vertical (SVG's y runs down).
    let p = nalgebra::Matrix2x3::from_rows(&[view.right.transpose(), -view.up.transpose()]);
    let c2 = p * cov * p.transpose();
    let Some(eig) = SymmetricEigen::try_new(c2, f64::EPSILON, handeye::geometry::MAX_SWEEPS) else {
        return String::new();
    };
    let (a, b) = (
        eig.eigenvalues[0].max(0.0).sqrt() * k,
        eig.eigenvalues[1].max(0.0).sqrt() * k,
    );
    let v = eig.eigenvectors.column(0);
    let angle = v[1].atan2(v[0]).to_degrees();
    format!(
        "<ellipse cx=\"{:.1}\" cy=\"{:.1}\" rx=\"{:.2}\" ry=\"{:.2}\" transform=\"rotate({angle:.1} {:.1} {:.1})\" \
         fill=\"#f80\" fill-opacity=\".35\" stroke=\"#a40\"/>",
        centre.x,
        centre.y,
        a.max(1.0),
        b.max(1.0),
        centre.x,
        centre.y
    )
}
