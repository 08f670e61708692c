//! Camera files: OpenCV's FileStorage YAML, ROS `camera_info` YAML and ViSP's camera XML, read; the
//! first two written.
//!
//! - **OpenCV** (`cv::FileStorage`, as `calibrateCamera` samples write it): a `%YAML:1.0` header
//!   (not YAML 1.x syntax, so it is dropped before parsing), `image_width`, `image_height`,
//!   `camera_matrix` and `distortion_coefficients` as `!!opencv-matrix` maps of `rows`, `cols`, `dt`,
//!   `data`.
//! - **ROS** (`sensor_msgs/CameraInfo` as `camera_calibration_parsers` writes it): `image_width`,
//!   `image_height`, `camera_matrix: {rows, cols, data}`, `distortion_model: plumb_bob` and
//!   `distortion_coefficients: {rows, cols, data}` (k1 k2 p1 p2 k3, OpenCV's order).
//! - **ViSP** (`vpXmlParserCamera`): `<root><camera>` with `<image_width>`, `<image_height>` and
//!   `<model>` elements. `perspectiveProjWithoutDistortion` gives `<px> <py> <u0> <v0>`, the focal
//!   lengths and principal point. `perspectiveProjWithDistortion` adds `<kud>` and `<kdu>`: ViSP
//!   distorts normalized coordinates by one radial term, u = u0 + px·x·(1 + kud·r²) (and likewise v),
//!   which is this crate's model with k1 = kud and k2 = p1 = p2 = k3 = 0; `kdu` is ViSP's
//!   approximate inverse of it and is not needed. The distorted model is taken when both are present.
//!
//! Five distortion coefficients at most are read; OpenCV's longer rational models are refused unless
//! the extra terms are zero.

use crate::camera::{Camera, PARAMETERS};
use crate::picture::{MAX_PIXELS, MAX_SIDE};
use handeye_io::CameraModel;
use std::fmt::Write as _;
use std::path::Path;
use thiserror::Error;

/// A camera file that cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CameraFileError {
    /// The file could not be read.
    #[error("cannot read: {0}")]
    Read(String),
    /// Neither YAML nor XML of a known shape.
    #[error("not a camera file ({0}); expected OpenCV FileStorage YAML, ROS camera_info YAML or ViSP XML")]
    Syntax(String),
    /// A key the format needs is missing.
    #[error("missing key '{0}'")]
    MissingKey(&'static str),
    /// A value of the wrong shape or range.
    #[error("{key}: {problem}")]
    BadValue {
        /// The key.
        key: &'static str,
        /// What is wrong.
        problem: ValueProblem,
    },
}

/// What is wrong with a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Error)]
#[non_exhaustive]
pub enum ValueProblem {
    /// Not a finite number.
    #[error("not a finite number")]
    NotANumber,
    /// Not a positive whole number.
    #[error("not a positive whole number")]
    NotACount,
    /// A matrix with the wrong number of entries.
    #[error("wrong number of entries")]
    Shape,
    /// Distortion terms beyond k3 that are not zero.
    #[error("only k1 k2 p1 p2 k3 are supported; the further terms must be zero")]
    Rational,
    /// Focal lengths must be positive.
    #[error("the focal lengths must be positive")]
    Focal,
    /// A distortion model other than plumb_bob.
    #[error("only the plumb_bob (k1 k2 p1 p2 k3) model is supported")]
    Model,
    /// A picture side beyond [`MAX_SIDE`] or a picture beyond [`MAX_PIXELS`].
    #[error("beyond the largest picture read ({MAX_SIDE} pixels a side, {} megapixels)", MAX_PIXELS / 1_000_000)]
    Size,
    /// Focal lengths that give no field of view a pinhole lens has.
    #[error(
        "the focal lengths (fx, fy) must be between 0.044 and 300 times the picture's longest side, in pixels \
         (a field of view of 170° to 0.2°)"
    )]
    FocalRange,
    /// A principal point far outside the picture.
    #[error("the principal point (cx, cy) is more than a picture's width or height outside the picture")]
    PrincipalPoint,
    /// A camera matrix not of the form [fx 0 cx; 0 fy cy; 0 0 1].
    #[error("not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1] (skew, or a last row other than 0 0 1)")]
    NotPinhole,
    /// Distortion terms beyond any lens.
    #[error("k1 k2 k3 beyond ±10000 or p1 p2 beyond ±1: no lens distorts so")]
    DistortionRange,
    /// A ViSP file without a perspective projection model.
    #[error("no perspectiveProjWithDistortion or perspectiveProjWithoutDistortion model")]
    NoModel,
}

fn bad(key: &'static str, problem: ValueProblem) -> CameraFileError {
    CameraFileError::BadValue { key, problem }
}

/// Reads a camera file in any of the three formats.
pub fn read_camera(path: &Path) -> Result<Camera, CameraFileError> {
    let text = handeye_io::read_input_text(path, handeye_io::InputKind::Camera).map_err(|e| match e.reason {
        handeye_io::Reason::CannotRead { error } => CameraFileError::Read(error),
        _ => CameraFileError::Read(e.message()),
    })?;
    parse_camera(&text)
}

/// Parses a camera file's text in any of the three formats.
pub fn parse_camera(text: &str) -> Result<Camera, CameraFileError> {
    let too_deep = |e: handeye_io::TooDeep| CameraFileError::Syntax(format!("line {}: {e}", e.line));
    if text.len() as u64 > handeye_io::InputKind::Camera.max_bytes() {
        return Err(CameraFileError::Syntax("longer than any camera file".into()));
    }
    if text.trim_start().starts_with('<') {
        handeye_io::check_xml_nesting(text).map_err(too_deep)?;
        parse_visp(text)
    } else {
        handeye_io::check_yaml_nesting(text).map_err(too_deep)?;
        parse_yaml(text)
    }
}

fn number(v: &yaml_serde::Value) -> Option<f64> {
    match v {
        yaml_serde::Value::Number(n) => n.as_f64(),
        yaml_serde::Value::Tagged(t) => number(&t.value),
        _ => None,
    }
    .filter(|x| x.is_finite())
}

/// A value with any tag (`!!opencv-matrix`) taken off.
fn untagged(v: &yaml_serde::Value) -> &yaml_serde::Value {
    match v {
        yaml_serde::Value::Tagged(t) => untagged(&t.value),
        other => other,
    }
}

fn matrix(doc: &yaml_serde::Value, key: &'static str) -> Result<Vec<f64>, CameraFileError> {
    let m = untagged(doc.get(key).ok_or(CameraFileError::MissingKey(key))?);
    let data = m
        .get("data")
        .and_then(|d| d.as_sequence())
        .ok_or(bad(key, ValueProblem::Shape))?;
    data.iter()
        .map(|v| number(v).ok_or(bad(key, ValueProblem::NotANumber)))
        .collect()
}

fn count(doc: &yaml_serde::Value, key: &'static str) -> Result<u32, CameraFileError> {
    let v = doc.get(key).ok_or(CameraFileError::MissingKey(key))?;
    untagged(v)
        .as_u64()
        .filter(|n| *n > 0)
        .ok_or(bad(key, ValueProblem::NotACount))
        .and_then(|n| side(key, n))
}

/// A picture's side, checked against [`MAX_SIDE`].
fn side(key: &'static str, n: u64) -> Result<u32, CameraFileError> {
    u32::try_from(n)
        .ok()
        .filter(|n| *n <= MAX_SIDE)
        .ok_or(bad(key, ValueProblem::Size))
}

fn camera_from(width: u32, height: u32, k: &[f64], d: &[f64]) -> Result<Camera, CameraFileError> {
    if k.len() != 9 {
        return Err(bad("camera_matrix", ValueProblem::Shape));
    }
    if !matches!(d.len(), 0 | 4 | 5 | 8 | 12 | 14) {
        return Err(bad("distortion_coefficients", ValueProblem::Shape));
    }
    if d.iter().skip(5).any(|x| *x != 0.0) {
        return Err(bad("distortion_coefficients", ValueProblem::Rational));
    }
    let mut distortion = [0.0; 5];
    for (slot, v) in distortion.iter_mut().zip(d) {
        *slot = *v;
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(bad("image_width", ValueProblem::Size));
    }
    if !(k[0] > 0.0 && k[4] > 0.0) {
        return Err(bad("camera_matrix", ValueProblem::Focal));
    }
    // A field of view between 0.2° and 170°, and a principal point within a picture's width of the
    // picture: a lens outside them is not a pinhole camera, and the numbers are a mistake (a focal
    // length in metres, an exponent lost).
    let longest = f64::from(width.max(height));
    let focal_ok = |f: f64| f >= longest / (2.0 * 85f64.to_radians().tan()) && f <= longest * 300.0;
    if !(focal_ok(k[0]) && focal_ok(k[4])) {
        return Err(bad("camera_matrix", ValueProblem::FocalRange));
    }
    let (w, h) = (f64::from(width), f64::from(height));
    if !((-w..=2.0 * w).contains(&k[2]) && (-h..=2.0 * h).contains(&k[5])) {
        return Err(bad("camera_matrix", ValueProblem::PrincipalPoint));
    }
    if k[1].abs() > 1e-6 * k[0] || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0 {
        return Err(bad("camera_matrix", ValueProblem::NotPinhole));
    }
    // OpenCV's fits of the widest lenses it models reach k3 of some hundreds; tangential terms
    // are a few thousandths.
    if distortion[..2].iter().chain(&distortion[4..]).any(|k| k.abs() > 1e4)
        || distortion[2..4].iter().any(|p| p.abs() > 1.0)
    {
        return Err(bad("distortion_coefficients", ValueProblem::DistortionRange));
    }
    Ok(Camera {
        width,
        height,
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
        distortion,
    })
}

fn parse_yaml(text: &str) -> Result<Camera, CameraFileError> {
    // OpenCV writes `%YAML:1.0`, which no YAML parser takes; the directive says nothing needed here.
    let body: String = text
        .lines()
        .skip_while(|l| l.trim_start().starts_with("%YAML"))
        .collect::<Vec<_>>()
        .join("\n");
    let doc: yaml_serde::Value = yaml_serde::from_str(&body).map_err(|e| CameraFileError::Syntax(e.to_string()))?;
    if !doc.is_mapping() {
        return Err(CameraFileError::Syntax("not a mapping".into()));
    }
    if let Some(model) = doc.get("distortion_model")
        && model.as_str().and_then(CameraModel::from_name) != Some(CameraModel::PlumbBob)
    {
        return Err(bad("distortion_model", ValueProblem::Model));
    }
    let width = count(&doc, "image_width")?;
    let height = count(&doc, "image_height")?;
    let k = matrix(&doc, "camera_matrix")?;
    let d = matrix(&doc, "distortion_coefficients")?;
    camera_from(width, height, &k, &d)
}

/// The text of `node`'s child element `key`.
fn child<'a>(node: roxmltree::Node<'a, '_>, key: &'static str) -> Result<&'a str, CameraFileError> {
    node.children()
        .find(|c| c.has_tag_name(key))
        .and_then(|c| c.text())
        .map(str::trim)
        .ok_or(CameraFileError::MissingKey(key))
}

fn parse_visp(text: &str) -> Result<Camera, CameraFileError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| CameraFileError::Syntax(e.to_string()))?;
    let camera = doc
        .descendants()
        .find(|n| n.has_tag_name("camera"))
        .ok_or(CameraFileError::MissingKey("camera"))?;
    let value = |node, key| -> Result<f64, CameraFileError> {
        child(node, key)?
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or(bad(key, ValueProblem::NotANumber))
    };
    let size = |key| -> Result<u32, CameraFileError> {
        child(camera, key)?
            .parse::<u32>()
            .ok()
            .filter(|n| *n > 0)
            .ok_or(bad(key, ValueProblem::NotACount))
    };
    let (width, height) = (size("image_width")?, size("image_height")?);
    let (width, height) = (side("image_width", width.into())?, side("image_height", height.into())?);
    let models: Vec<(String, roxmltree::Node)> = camera
        .children()
        .filter(|c| c.has_tag_name("model"))
        .filter_map(|m| child(m, "type").ok().map(|t| (t.to_string(), m)))
        .collect();
    let pick = |name: &str| models.iter().find(|(t, _)| t == name).map(|(_, m)| *m);
    let (model, kud) = match (
        pick("perspectiveProjWithDistortion"),
        pick("perspectiveProjWithoutDistortion"),
    ) {
        (Some(m), _) => (m, value(m, "kud")?),
        (None, Some(m)) => (m, 0.0),
        (None, None) => return Err(bad("model", ValueProblem::NoModel)),
    };
    let k = [
        value(model, "px")?,
        0.0,
        value(model, "u0")?,
        0.0,
        value(model, "py")?,
        value(model, "v0")?,
        0.0,
        0.0,
        1.0,
    ];
    camera_from(width, height, &k, &[kud, 0.0, 0.0, 0.0, 0.0])
}

/// A file name as it may stand in a YAML comment: every character YAML takes as a line break
/// (`\n`, `\r`, U+0085, U+2028, U+2029), every other control character and quotes replaced, so
/// that no name ends the comment and starts a key.
fn comment_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}' | '\u{feff}' | '"' | '\\') {
                '_'
            } else {
                c
            }
        })
        .collect()
}

/// The format a camera is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CameraFormat {
    /// OpenCV FileStorage YAML.
    Opencv,
    /// ROS camera_info YAML.
    Ros,
}

/// What an estimated camera carries besides itself.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraNotes<'a> {
    /// 1σ of each parameter, [`PARAMETERS`] order.
    pub sigma: &'a [f64; 9],
    /// RMS reprojection error over all corners, pixels.
    pub rms: f64,
    /// Each picture's file and RMS, pixels.
    pub views: &'a [(String, f64)],
}

fn yaml_list(values: &[f64]) -> String {
    values.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", ")
}

/// A camera file's text.
pub fn write_camera(camera: &Camera, format: CameraFormat, notes: &CameraNotes) -> String {
    let k = camera.matrix();
    let mut out = String::new();
    let names: Vec<String> = notes.views.iter().map(|(f, _)| comment_safe(f)).collect();
    let view_rms: Vec<f64> = notes.views.iter().map(|v| v.1).collect();
    match format {
        CameraFormat::Opencv => {
            let matrix = |rows: usize, cols: usize, data: &[f64]| {
                format!(
                    "!!opencv-matrix\n   rows: {rows}\n   cols: {cols}\n   dt: d\n   data: [ {} ]\n",
                    yaml_list(data)
                )
            };
            let _ = write!(
                out,
                "%YAML:1.0\n---\nimage_width: {}\nimage_height: {}\ncamera_matrix: {}distortion_coefficients: {}\
                 avg_reprojection_error: {:e}\n",
                camera.width,
                camera.height,
                matrix(3, 3, &k),
                matrix(5, 1, &camera.distortion),
                notes.rms
            );
            let _ = write!(out, "parameter_sigma: {}", matrix(9, 1, notes.sigma));
            let _ = write!(
                out,
                "per_view_reprojection_errors: {}",
                matrix(view_rms.len(), 1, &view_rms)
            );
        }
        CameraFormat::Ros => {
            let _ = write!(
                out,
                "image_width: {}\nimage_height: {}\ncamera_name: camera\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [{}]\n\
                 distortion_model: {}\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [{}]\n\
                 rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n\
                 projection_matrix:\n  rows: 3\n  cols: 4\n  data: [{}, 0, 0, {}, 0, 0, 0, 1, 0]\n",
                camera.width,
                camera.height,
                yaml_list(&k),
                CameraModel::PlumbBob.name(),
                yaml_list(&camera.distortion),
                yaml_list(&[camera.fx, 0.0, camera.cx]),
                yaml_list(&[camera.fy, camera.cy])
            );
            let _ = writeln!(out, "# RMS reprojection error: {} px", notes.rms);
        }
    }
    let _ = writeln!(
        out,
        "# 1σ: {}",
        PARAMETERS
            .iter()
            .zip(notes.sigma)
            .map(|(n, s)| format!("{n} {s:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (name, rms) in names.iter().zip(&view_rms) {
        let _ = writeln!(out, "# {name}: {rms:.4} px");
    }
    out
}

#[cfg(test)]
mod tests {
    // The literals are OpenCV's own file, digit for digit.
    #![allow(clippy::excessive_precision)]

    use super::*;
    use approx::assert_relative_eq;

    /// OpenCV's own file of the left camera, as shipped in tests/data.
    #[test]
    fn reads_opencvs_own_file() {
        let text = include_str!("../../../tests/data/opencv-stereo-chessboard/left_intrinsics.yml");
        let cam = parse_camera(text).unwrap();
        assert_eq!((cam.width, cam.height), (640, 480));
        assert_relative_eq!(cam.fx, 5.3591573396163199e+02);
        assert_relative_eq!(cam.fy, 5.3591573396163199e+02);
        assert_relative_eq!(cam.cx, 3.4228315473308373e+02);
        assert_relative_eq!(cam.cy, 2.3557082909788173e+02);
        assert_relative_eq!(cam.distortion[0], -2.6637260909660682e-01);
        assert_relative_eq!(cam.distortion[4], 2.3839153080878486e-01);
    }

    /// A ROS camera_info file, written from the layout camera_calibration_parsers documents.
    #[test]
    fn reads_ros_camera_info() {
        let text = "image_width: 640\nimage_height: 480\ncamera_name: narrow_stereo\ncamera_matrix:\n  rows: 3\n  cols: 3\n  \
                    data: [535.9, 0, 342.3, 0, 536.1, 235.6, 0, 0, 1]\ndistortion_model: plumb_bob\n\
                    distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.266, -0.039, 0.0018, -0.0003, 0.238]\n\
                    rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
        let cam = parse_camera(text).unwrap();
        assert_eq!((cam.fx, cam.fy, cam.cx, cam.cy), (535.9, 536.1, 342.3, 235.6));
        assert_eq!(cam.distortion, [-0.266, -0.039, 0.0018, -0.0003, 0.238]);
        let fisheye = text.replace("plumb_bob", "equidistant");
        assert_eq!(
            parse_camera(&fisheye),
            Err(bad("distortion_model", ValueProblem::Model))
        );
        let missing = text.replace("camera_matrix", "K");
        assert_eq!(
            parse_camera(&missing),
            Err(CameraFileError::MissingKey("camera_matrix"))
        );
    }

    /// ViSP's XML, both models, written from vpXmlParserCamera's documented layout.
    #[test]
    fn reads_visp_xml() {
        let text = r#"<?xml version="1.0"?>
<root>
  <camera>
    <name>Camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>536.0</px>
      <py>535.0</py>
      <u0>342.0</u0>
      <v0>235.0</v0>
    </model>
    <model>
      <type>perspectiveProjWithDistortion</type>
      <px>537.0</px>
      <py>536.0</py>
      <u0>341.0</u0>
      <v0>236.0</v0>
      <kud>-0.21</kud>
      <kdu>0.22</kdu>
    </model>
  </camera>
</root>"#;
        let cam = parse_camera(text).unwrap();
        assert_eq!((cam.fx, cam.fy, cam.cx, cam.cy), (537.0, 536.0, 341.0, 236.0));
        assert_eq!(cam.distortion, [-0.21, 0.0, 0.0, 0.0, 0.0]);
        let plain = text.replace("perspectiveProjWithDistortion", "other");
        let cam = parse_camera(&plain).unwrap();
        assert_eq!((cam.fx, cam.distortion), (536.0, [0.0; 5]));
        assert_eq!(
            parse_camera(&text.replace("<image_width>640</image_width>", "")),
            Err(CameraFileError::MissingKey("image_width"))
        );
    }

    /// What is written reads back, in both formats.
    #[test]
    fn written_files_read_back() {
        let cam = Camera {
            distortion: [-0.26, -0.04, 0.0018, -0.0003, 0.24],
            ..Camera::pinhole(640, 480, 536.1, 535.9, 342.3, 235.6)
        };
        let notes = CameraNotes {
            sigma: &[0.4; 9],
            rms: 0.19,
            views: &[("left01.jpg".into(), 0.2)],
        };
        for format in [CameraFormat::Opencv, CameraFormat::Ros] {
            let text = write_camera(&cam, format, &notes);
            assert_eq!(parse_camera(&text).unwrap(), cam, "{format:?}:\n{text}");
        }
    }

    /// Issue 19: picture names with `\r`, U+0085, U+2028 or U+2029 (YAML line breaks, which the
    /// sanitiser let through) ended the comment they were written in and started a key.
    #[test]
    fn picture_names_cannot_write_keys() {
        let cam = Camera::pinhole(640, 480, 536.1, 535.9, 342.3, 235.6);
        for brk in ["\r", "\u{85}", "\u{2028}", "\u{2029}", "\n", "\u{feff}", "\u{1b}"] {
            let views = [(format!("a.png{brk}image_width: 9"), 0.2)];
            let notes = CameraNotes {
                sigma: &[0.4; 9],
                rms: 0.19,
                views: &views,
            };
            for format in [CameraFormat::Opencv, CameraFormat::Ros] {
                let text = write_camera(&cam, format, &notes);
                assert_eq!(parse_camera(&text).unwrap(), cam, "{brk:?} {format:?}:\n{text}");
                assert!(
                    !text.lines().any(|l| l.starts_with("image_width: 9")),
                    "{brk:?} {format:?}:\n{text}"
                );
                if brk != "\n" {
                    assert!(!text.contains(brk), "{brk:?} {format:?}");
                }
            }
        }
    }

    #[test]
    fn deep_and_large_camera_files_are_refused() {
        let deep = format!("{}{}", "<a>".repeat(20_000), "</a>".repeat(20_000));
        assert!(matches!(parse_camera(&deep), Err(CameraFileError::Syntax(m)) if m.contains("nested more than")));
        let flow = format!("image_width: {}", "[".repeat(200_000));
        assert!(matches!(parse_camera(&flow), Err(CameraFileError::Syntax(m)) if m.contains("nested more than")));
        let long = format!("image_width: 640\ndata: [{}]\n", "0, ".repeat(1 << 19));
        assert!(matches!(parse_camera(&long), Err(CameraFileError::Syntax(m)) if m.contains("longer than")));
    }
}
