//! A board to print: any [`Target`] drawn at true scale on a sheet, with a 100 mm check bar (print
//! at 100 %, then measure it) and the spec printed under the board, so that the spec to give is on
//! the paper. The pattern is the one the renderer paints for simulated runs (a test holds the two
//! together), so a printed board is detected as the rendered ones the tests detect.
//!
//! Sheets are written as SVG (millimetre units), PDF (one page of vector rectangles and Helvetica
//! text) or PNG (300 dpi, its pixel density recorded, the spec in a text chunk too).

use crate::target::Target;

/// Sheet margin, millimetres.
const MARGIN_MM: f64 = 10.0;
/// The check bar's length, millimetres.
pub const CHECK_BAR_MM: f64 = 100.0;
/// PNG resolution, dots per inch.
pub const PNG_DPI: f64 = 300.0;
const MM_PER_INCH: f64 = 25.4;

/// A black rectangle on the sheet, millimetres from its top-left corner, x right, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
}

/// What a sheet holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    /// Width, millimetres.
    pub width_mm: f64,
    /// Height, millimetres.
    pub height_mm: f64,
    /// Every black area: the board's squares and markers, the check bar and its ticks.
    pub black: Vec<Rect>,
    /// The board's white paper, outlined thinly so that it can be cut out.
    pub paper: Rect,
    /// The lines of text under the bar, and where the first one's baseline is (mm from the top).
    pub text: Vec<String>,
    /// The first text line's baseline, millimetres from the top.
    pub text_top_mm: f64,
    /// Text size, millimetres.
    pub text_mm: f64,
}

/// The board's black areas in its own frame (metres; x along the columns, y along the rows, the
/// frame of its corners), and the extent of the white paper around them, `(x0, y0, x1, y1)`.
pub(crate) fn board_pattern(target: &Target) -> (Vec<Rect>, [f64; 4]) {
    let mut black = Vec::new();
    let square_at = |black: &mut Vec<Rect>, x: f64, y: f64, side: f64| {
        black.push(Rect {
            x,
            y,
            width: side,
            height: side,
        })
    };
    match *target {
        Target::Chessboard { cols, rows, square } => {
            // Squares from one before corner 0 to one after the last; the one between corners 0, 1,
            // COLS and COLS + 1 is black.
            for j in 0..=rows as i64 {
                for i in 0..=cols as i64 {
                    if (i + j) % 2 == 0 {
                        square_at(&mut black, (i - 1) as f64 * square, (j - 1) as f64 * square, square);
                    }
                }
            }
            (black, crate::render::paper(target))
        }
        Target::Charuco {
            cols,
            rows,
            square,
            marker,
            dictionary,
        } => {
            let codes =
                calib_targets::aruco::builtins::builtin_dictionary(dictionary).map(|d| (d.marker_size(), d.codes()));
            for j in 0..rows as usize {
                for i in 0..cols as usize {
                    let (x, y) = (i as f64 * square, j as f64 * square);
                    if (i + j) % 2 == 0 {
                        square_at(&mut black, x, y, square);
                        continue;
                    }
                    let Some((bits, codes)) = codes else {
                        continue;
                    };
                    let inset = 0.5 * (square - marker);
                    let cell = marker / (bits + 2) as f64;
                    let code = codes
                        .get(crate::render::charuco_marker_id(cols as usize, i, j))
                        .copied()
                        .unwrap_or(0);
                    for cy in 0..bits + 2 {
                        for cx in 0..bits + 2 {
                            if crate::render::marker_cell_black(code, bits, cx, cy) {
                                black.push(Rect {
                                    x: x + inset + cx as f64 * cell,
                                    y: y + inset + cy as f64 * cell,
                                    width: cell,
                                    height: cell,
                                });
                            }
                        }
                    }
                }
            }
            (black, crate::render::paper(target))
        }
    }
}

/// The sheet of `target`: its paper at true scale, the check bar under it, and the spec.
pub fn sheet(target: &Target) -> Sheet {
    let (pattern, [x0, y0, x1, y1]) = board_pattern(target);
    let mm = 1000.0;
    let (paper_w, paper_h) = ((x1 - x0) * mm, (y1 - y0) * mm);
    let at = |x: f64, y: f64| (MARGIN_MM + (x - x0) * mm, MARGIN_MM + (y - y0) * mm);
    let mut black: Vec<Rect> = pattern
        .iter()
        .map(|r| {
            let (x, y) = at(r.x, r.y);
            Rect {
                x,
                y,
                width: r.width * mm,
                height: r.height * mm,
            }
        })
        .collect();
    // The check bar: 100 mm, a tick every 10 mm.
    let bar_top = MARGIN_MM + paper_h + 8.0;
    black.push(Rect {
        x: MARGIN_MM,
        y: bar_top,
        width: CHECK_BAR_MM,
        height: 2.0,
    });
    for k in 0..=10 {
        black.push(Rect {
            x: MARGIN_MM + k as f64 * 10.0 - if k == 10 { 0.3 } else { 0.0 },
            y: bar_top + 2.0,
            width: 0.3,
            height: if k % 5 == 0 { 4.0 } else { 2.5 },
        });
    }
    let text_mm = 3.5;
    let text_top_mm = bar_top + 6.0 + 6.0;
    let text = vec![
        target.to_string(),
        format!(
            "Print at 100 % (no fit to page): the bar is {CHECK_BAR_MM:.0} mm, the squares {:.3} mm. Measure both before use.",
            target.square() * mm
        ),
    ];
    Sheet {
        width_mm: (paper_w.max(CHECK_BAR_MM + 60.0)) + 2.0 * MARGIN_MM,
        height_mm: text_top_mm + text_mm * 1.6 * text.len() as f64 + MARGIN_MM,
        black,
        paper: Rect {
            x: MARGIN_MM,
            y: MARGIN_MM,
            width: paper_w,
            height: paper_h,
        },
        text,
        text_top_mm,
        text_mm,
    }
}

/// `text` for XML.
fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The sheet as SVG, in millimetres: printed at 100 %, it is true scale.
pub fn sheet_svg(s: &Sheet) -> String {
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}mm\" height=\"{h}mm\" \
         viewBox=\"0 0 {w} {h}\">\n<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n\
         <rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#c0c0c0\" stroke-width=\"0.1\"/>\n",
        s.paper.x,
        s.paper.y,
        s.paper.width,
        s.paper.height,
        w = s.width_mm,
        h = s.height_mm
    );
    for r in &s.black {
        out.push_str(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#000000\"/>\n",
            r.x, r.y, r.width, r.height
        ));
    }
    for (k, line) in s.text.iter().enumerate() {
        out.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"{}\">{}</text>\n",
            s.paper.x,
            s.text_top_mm + k as f64 * s.text_mm * 1.6,
            s.text_mm,
            xml(line)
        ));
    }
    out.push_str("</svg>\n");
    out
}

/// `text` as a PDF string literal's contents (ASCII; anything else as `?`).
fn pdf_string(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '(' | ')' | '\\' => format!("\\{c}"),
            c if c.is_ascii() && !c.is_ascii_control() => c.to_string(),
            _ => "?".into(),
        })
        .collect()
}

/// The sheet as a one-page PDF, the page the sheet's size (points: 72 per inch).
pub fn sheet_pdf(s: &Sheet) -> Vec<u8> {
    let pt = 72.0 / MM_PER_INCH;
    let (w, h) = (s.width_mm * pt, s.height_mm * pt);
    // A rectangle's `x y width height` in points; PDF's y runs up from the bottom.
    let re = |r: &Rect| {
        format!(
            "{:.4} {:.4} {:.4} {:.4} re",
            r.x * pt,
            h - (r.y + r.height) * pt,
            r.width * pt,
            r.height * pt
        )
    };
    let mut content = String::from("0 g\n");
    for r in &s.black {
        content.push_str(&format!("{} f\n", re(r)));
    }
    let p = &s.paper;
    content.push_str(&format!("0.75 G 0.28 w {} S\n", re(p)));
    for (k, line) in s.text.iter().enumerate() {
        content.push_str(&format!(
            "BT /F1 {:.3} Tf {:.4} {:.4} Td ({}) Tj ET\n",
            s.text_mm * pt,
            p.x * pt,
            h - (s.text_top_mm + k as f64 * s.text_mm * 1.6) * pt,
            pdf_string(line)
        ));
    }
    let objects = [
        "<< /Type /Catalog /Pages 2 0 R >>".to_string(),
        "<< /Type /Pages /Kids [3 0 R] /Count 1 >>".to_string(),
        format!(
            "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {w:.4} {h:.4}] /Resources << /Font << /F1 5 0 R >> >> \
             /Contents 4 0 R >>"
        ),
        format!("<< /Length {} >>\nstream\n{content}endstream", content.len()),
        "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica >>".to_string(),
    ];
    let mut out = String::from("%PDF-1.4\n");
    let mut offsets = Vec::new();
    for (k, object) in objects.iter().enumerate() {
        offsets.push(out.len());
        out.push_str(&format!("{} 0 obj\n{object}\nendobj\n", k + 1));
    }
    let xref = out.len();
    out.push_str(&format!("xref\n0 {}\n0000000000 65535 f \n", objects.len() + 1));
    for o in offsets {
        out.push_str(&format!("{o:010} 00000 n \n"));
    }
    out.push_str(&format!(
        "trailer\n<< /Size {} /Root 1 0 R >>\nstartxref\n{xref}\n%%EOF\n",
        objects.len() + 1
    ));
    out.into_bytes()
}

/// Why a sheet cannot be drawn as PNG.
#[derive(Debug, thiserror::Error)]
pub enum SheetError {
    /// More pixels than a PNG of a sheet should have.
    #[error(
        "the sheet would be {width} × {height} px at {PNG_DPI} dpi, beyond the {MAX_PNG_SIDE} px a side allowed: write SVG or PDF"
    )]
    TooLarge {
        /// Width, pixels.
        width: u64,
        /// Height, pixels.
        height: u64,
    },
    /// The encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
}

/// The longest PNG side drawn, pixels (1.7 m at 300 dpi).
pub const MAX_PNG_SIDE: u64 = 20_000;

/// The sheet as a 300 dpi greyscale PNG, its density recorded (so that it prints at true scale) and
/// the spec in its text; each pixel is black where its centre is.
pub fn sheet_png(s: &Sheet) -> Result<Vec<u8>, SheetError> {
    let px = PNG_DPI / MM_PER_INCH;
    let (width, height) = ((s.width_mm * px).ceil() as u64, (s.height_mm * px).ceil() as u64);
    if width > MAX_PNG_SIDE || height > MAX_PNG_SIDE {
        return Err(SheetError::TooLarge { width, height });
    }
    let (w, h) = (width as usize, height as usize);
    let mut grey = vec![255u8; w * h];
    let mut fill = |r: &Rect, level: u8| {
        let span = |a: f64, len: f64, n: usize| {
            let lo = ((a * px - 0.5).ceil().max(0.0) as usize).min(n);
            let hi = (((a + len) * px - 0.5).ceil().max(0.0) as usize).min(n);
            lo..hi
        };
        for y in span(r.y, r.height, h) {
            for x in span(r.x, r.width, w) {
                grey[y * w + x] = level;
            }
        }
    };
    let p = &s.paper;
    let line = 0.2;
    for edge in [
        Rect { height: line, ..*p },
        Rect {
            y: p.y + p.height - line,
            height: line,
            ..*p
        },
        Rect { width: line, ..*p },
        Rect {
            x: p.x + p.width - line,
            width: line,
            ..*p
        },
    ] {
        fill(&edge, 192);
    }
    for r in &s.black {
        fill(r, 0);
    }
    for (k, line) in s.text.iter().enumerate() {
        crate::glyphs::draw(
            &mut grey,
            w,
            line,
            (p.x * px) as usize,
            ((s.text_top_mm + k as f64 * s.text_mm * 1.6) * px) as usize,
            (s.text_mm * px) as usize,
        );
    }
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width as u32, height as u32);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Eight);
        let per_metre = (PNG_DPI / MM_PER_INCH * 1000.0).round() as u32;
        encoder.set_pixel_dims(Some(png::PixelDimensions {
            xppu: per_metre,
            yppu: per_metre,
            unit: png::Unit::Meter,
        }));
        encoder
            .add_text_chunk("Description".into(), s.text.join("\n"))
            .map_err(|e| SheetError::Encode(e.to_string()))?;
        let mut writer = encoder.write_header().map_err(|e| SheetError::Encode(e.to_string()))?;
        writer
            .write_image_data(&grey)
            .map_err(|e| SheetError::Encode(e.to_string()))?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn targets() -> Vec<Target> {
        [
            "chessboard:9x6:0.025",
            "chessboard:4x3:0.04",
            "charuco:7x5:0.03:0.022:DICT_4X4_50",
            "charuco:6x6:0.02:0.015:DICT_APRILTAG_36h11",
        ]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect()
    }

    /// The printed pattern is the renderer's: at random points of the paper, black exactly where the
    /// renderer paints black (the detector is tested on the renderer's pictures).
    #[test]
    fn the_sheet_is_the_board_the_renderer_paints() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for target in targets() {
            let printed = crate::render::Printed::new(&target);
            let (black, [x0, y0, x1, y1]) = board_pattern(&target);
            let mut disagree = 0;
            for _ in 0..20_000 {
                let q = nalgebra::Vector2::new(rng.random_range(x0..x1), rng.random_range(y0..y1));
                let ours = black
                    .iter()
                    .any(|r| q.x >= r.x && q.x < r.x + r.width && q.y >= r.y && q.y < r.y + r.height);
                let theirs = printed.shade(&q) < 128.0;
                if ours != theirs {
                    disagree += 1;
                }
            }
            // Points on an edge may fall either way in floating point.
            assert!(disagree <= 2, "{target}: {disagree} points disagree");
        }
    }

    #[test]
    fn the_check_bar_is_100_mm_and_the_board_true_scale() {
        let target: Target = "chessboard:9x6:0.025".parse().unwrap();
        let s = sheet(&target);
        assert!(s.black.iter().any(|r| (r.width - 100.0).abs() < 1e-12));
        // 10 × 7 squares of 25 mm, half a square of white paper round them.
        assert!((s.paper.width - 11.0 * 25.0).abs() < 1e-9 && (s.paper.height - 8.0 * 25.0).abs() < 1e-9);
        let squares: Vec<&Rect> = s.black.iter().filter(|r| (r.width - 25.0).abs() < 1e-9).collect();
        assert_eq!(squares.len(), 35);
        assert_eq!(s.text[0], "chessboard:9x6:0.025");
        let svg = sheet_svg(&s);
        assert!(svg.contains(&format!("width=\"{}mm\"", s.width_mm)) && svg.contains(">chessboard:9x6:0.025</text>"));
        let pdf = sheet_pdf(&s);
        let text = String::from_utf8_lossy(&pdf);
        assert!(
            text.starts_with("%PDF-1.4") && text.ends_with("%%EOF\n") && text.contains("(chessboard:9x6:0.025) Tj")
        );
        // The xref's offsets point at the objects.
        let xref = text.rfind("xref\n").unwrap();
        for (k, entry) in text[xref..].lines().skip(3).take(5).enumerate() {
            let at: usize = entry[..10].parse().unwrap();
            assert!(text[at..].starts_with(&format!("{} 0 obj", k + 1)), "object {}", k + 1);
        }
    }
}
