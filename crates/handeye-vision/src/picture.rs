//! A grey-level picture: what the detector, the corner refiners, the renderer and the overlays
//! share. Pixel centres are at integer coordinates, as in OpenCV.

use calib_targets::image::{self, GrayImage};
use nalgebra::Vector2;
use std::path::Path;
use thiserror::Error;

/// The longest side of a picture, pixels: twice that of the largest sensors sold (150 MP, 14,204 ×
/// 10,652), with [`MAX_PIXELS`] the bound of what is decoded.
pub const MAX_SIDE: u32 = 30_000;

/// The most pixels a picture may have: a 250 MP picture is 250 MB of grey levels.
pub const MAX_PIXELS: u64 = 250_000_000;

/// A grayscale picture.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture(pub(crate) GrayImage);

/// A picture that could not be read or written.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct PictureFileError(String);

/// A picture file read but not decoded: its size is known from its header, so that a picture of
/// the wrong size (or of absurd size) is refused before its pixels cost time and memory.
#[derive(Debug, Clone)]
pub struct PictureFile {
    bytes: Vec<u8>,
    format: image::ImageFormat,
    width: u32,
    height: u32,
}

impl PictureFile {
    /// Reads a picture file (a regular file of at most 512 MiB, as every input) and its header.
    pub fn read(path: &Path) -> Result<Self, PictureFileError> {
        let bytes = handeye_io::read_input_bytes(path, handeye_io::InputKind::Picture).map_err(|e| match e.reason {
            handeye_io::Reason::CannotRead { error } => PictureFileError(error),
            _ => PictureFileError(e.message()),
        })?;
        Self::from_bytes(bytes)
    }

    /// The same for a picture already in memory.
    pub fn from_bytes(bytes: Vec<u8>) -> Result<Self, PictureFileError> {
        let format = image::guess_format(&bytes)
            .map_err(|_| PictureFileError("not a picture of a known format (PNG, JPEG, BMP, TIFF, …)".into()))?;
        let mut reader = image::ImageReader::with_format(std::io::Cursor::new(&bytes), format);
        reader.no_limits();
        let (width, height) = reader.into_dimensions().map_err(|e| PictureFileError(e.to_string()))?;
        if width == 0 || height == 0 {
            return Err(PictureFileError(format!(
                "its header declares {width} × {height} pixels"
            )));
        }
        Ok(Self {
            bytes,
            format,
            width,
            height,
        })
    }

    /// Width, pixels, as the header declares.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height, pixels, as the header declares.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The picture's grey levels, refused beyond [`MAX_PIXELS`](MAX_PIXELS) before any is
    /// decoded. A JPEG cut short is refused: its decoder fills what is missing with grey and says
    /// nothing, and the corners found on the edge of the fill are off.
    pub fn decode(self) -> Result<Picture, PictureFileError> {
        let (width, height) = (self.width, self.height);
        if u64::from(width) * u64::from(height) > MAX_PIXELS || width.max(height) > MAX_SIDE {
            return Err(PictureFileError(format!(
                "its header declares {width} × {height} pixels, beyond the largest picture read ({} pixels a \
                 side, {} megapixels)",
                MAX_SIDE,
                MAX_PIXELS / 1_000_000
            )));
        }
        if self.format == image::ImageFormat::Jpeg && !jpeg_is_whole(&self.bytes) {
            return Err(PictureFileError(
                "the JPEG is cut short (no end-of-image marker after its last scan): the file is incomplete".into(),
            ));
        }
        let mut reader = image::ImageReader::with_format(std::io::Cursor::new(&self.bytes), self.format);
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(self.width);
        limits.max_image_height = Some(self.height);
        // Room for the decoded picture in the widest form a decoder uses (RGBA, 16 bits), and no more.
        limits.max_alloc = Some(u64::from(self.width) * u64::from(self.height) * 8 + (16 << 20));
        reader.limits(limits);
        let img = reader.decode().map_err(|e| PictureFileError(e.to_string()))?;
        Ok(Picture(img.to_luma8()))
    }
}

/// Whether a JPEG has an end-of-image marker after the start of its last scan. Markers cannot
/// occur inside entropy-coded data (0xFF there is followed by 0x00 or a restart marker), so the
/// last start-of-scan is the main picture's (after any thumbnail in its EXIF header).
fn jpeg_is_whole(bytes: &[u8]) -> bool {
    let last_scan = bytes.windows(2).rposition(|w| w == [0xFF, 0xDA]);
    let last_end = bytes.windows(2).rposition(|w| w == [0xFF, 0xD9]);
    matches!((last_scan, last_end), (Some(s), Some(e)) if e > s)
}

impl Picture {
    /// Reads a picture (JPEG, PNG, …) as grey levels: [`PictureFile::read`], then decoded.
    pub fn open(path: &Path) -> Result<Self, PictureFileError> {
        PictureFile::read(path)?.decode()
    }

    /// A picture from grey levels, row by row.
    pub fn from_gray(width: u32, height: u32, pixels: Vec<u8>) -> Option<Self> {
        GrayImage::from_raw(width, height, pixels).map(Self)
    }

    /// Width, pixels.
    pub fn width(&self) -> u32 {
        self.0.width()
    }

    /// Height, pixels.
    pub fn height(&self) -> u32 {
        self.0.height()
    }

    /// The grey levels, row by row.
    pub fn pixels(&self) -> &[u8] {
        self.0.as_raw()
    }

    /// The grey level at integer coordinates, 0 outside.
    pub fn at(&self, x: i64, y: i64) -> u8 {
        if x < 0 || y < 0 || x >= self.width() as i64 || y >= self.height() as i64 {
            return 0;
        }
        self.0.get_pixel(x as u32, y as u32).0[0]
    }

    /// The picture as a PNG file's bytes (for the caller's writer, which decides about links and
    /// existing files).
    pub fn to_png(&self) -> Result<Vec<u8>, PictureFileError> {
        let mut bytes = std::io::Cursor::new(Vec::new());
        self.0
            .write_to(&mut bytes, image::ImageFormat::Png)
            .map_err(|e| PictureFileError(e.to_string()))?;
        Ok(bytes.into_inner())
    }

    /// The picture shrunk by a whole `factor`, each pixel the mean of a `factor` × `factor` block
    /// (a last partial row or column of blocks dropped).
    pub(crate) fn shrunk(&self, factor: u32) -> Picture {
        let f = factor.max(1);
        let (w, h) = (self.width() / f, self.height() / f);
        let src = self.0.as_raw();
        let stride = self.width() as usize;
        let mut out = vec![0u8; (w * h) as usize];
        let area = f * f;
        for y in 0..h as usize {
            for x in 0..w as usize {
                let mut sum = 0u32;
                for dy in 0..f as usize {
                    let row = (y * f as usize + dy) * stride + x * f as usize;
                    sum += src[row..row + f as usize].iter().map(|&v| u32::from(v)).sum::<u32>();
                }
                out[y * w as usize + x] = ((sum + area / 2) / area) as u8;
            }
        }
        Picture(GrayImage::from_raw(w, h, out).unwrap_or_else(|| GrayImage::new(w, h)))
    }

    /// Bilinear grey level at sub-pixel coordinates (pixel centres at integers).
    pub(crate) fn sample(&self, p: &Vector2<f64>) -> f64 {
        bilinear(p.x, p.y, |x, y| self.at(x, y))
    }

    /// The same with the border replicated beyond the picture (OpenCV's `getRectSubPix`).
    pub(crate) fn sample_replicated(&self, x: f64, y: f64) -> f64 {
        let (w, h) = (self.width() as i64, self.height() as i64);
        bilinear(x, y, |xi, yi| self.at(xi.clamp(0, w - 1), yi.clamp(0, h - 1)))
    }
}

/// Bilinear interpolation at `(x, y)` of the grey levels `g` gives at integer coordinates.
fn bilinear(x: f64, y: f64, g: impl Fn(i64, i64) -> u8) -> f64 {
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let g = |x, y| f64::from(g(x, y));
    (1.0 - fy) * ((1.0 - fx) * g(x0, y0) + fx * g(x0 + 1, y0))
        + fy * ((1.0 - fx) * g(x0, y0 + 1) + fx * g(x0 + 1, y0 + 1))
}
