//! The image half of a ROS map: PGM (Netpbm greymap) decoding, P5 binary and
//! P2 plain, 8- or 16-bit, and encoding either.

use crate::sim::grid::{Grid, MAX_SIDE};

/// A decoded greyscale image.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pgm {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Largest pixel value (white).
    pub maxval: u16,
    /// Pixel values, row-major, top row first.
    pub pixels: Vec<u16>,
}

/// Decodes a PGM (P5 binary or P2 ASCII, maxval <= 255 8-bit or <= 65535 16-bit big-endian), with `#` comments in the header.
pub fn decode_pgm(bytes: &[u8], image_name: &str) -> Result<Pgm, String> {
    let n = image_name;
    let ascii = match bytes.get(..2) {
        Some(b"P5") => false,
        Some(b"P2") => true,
        _ => return Err(format!("{n}: not a PGM file (magic must be P5 or P2)")),
    };
    let mut pos = 2;
    let mut field = |what: &str| {
        skip_blank(bytes, &mut pos);
        read_uint(bytes, &mut pos).ok_or_else(|| {
            let found = bytes.get(pos).map_or("the end of the file".into(), |&b| format!("{:?}", b as char));
            format!("{n}: bad PGM header: expected the {what}, found {found}")
        })
    };
    let (w, h, maxval) = (field("width")?, field("height")?, field("maxval")?);
    if w == 0 || h == 0 {
        return Err(format!("{n}: image size {w}x{h}: both sides must be at least 1 pixel"));
    }
    if w > MAX_SIDE as u64 || h > MAX_SIDE as u64 {
        return Err(format!("{n}: image size {w}x{h}: at most {MAX_SIDE} pixels a side"));
    }
    if maxval == 0 || maxval > 65535 {
        return Err(format!("{n}: maxval {maxval} must be from 1 to 65535"));
    }
    let (width, height, maxval) = (w as usize, h as usize, maxval as u16);
    let pixels = if ascii {
        plain_raster(bytes, pos, n, (width, height), maxval)?
    } else {
        binary_raster(bytes, pos, n, (width, height), maxval)?
    };
    if let Some(i) = pixels.iter().position(|&v| v > maxval) {
        return Err(exceeds(n, u64::from(pixels[i]), i, width, maxval));
    }
    Ok(Pgm { width, height, maxval, pixels })
}

/// A grid as an 8-bit P5 image, top row first: 0 (black) for blocked cells,
/// 254 for free ones, with `comment` in the header.
pub fn encode_pgm(grid: &Grid, comment: &str) -> Vec<u8> {
    let w = grid.width();
    let pixels = grid.cells().chunks(w.max(1)).rev().flatten().map(|&b| if b { 0 } else { 254 }).collect();
    Pgm { width: w, height: grid.height(), maxval: 255, pixels }.encode(false, comment)
}

impl Pgm {
    /// The image as a file: plain P2 text or binary P5 (16-bit big-endian
    /// when maxval is above 255), with `comment` as a `#` header line.
    pub fn encode(&self, plain: bool, comment: &str) -> Vec<u8> {
        let (w, h, maxval) = (self.width, self.height, self.maxval);
        let magic = if plain { "P2" } else { "P5" };
        let mut out = format!("{magic}\n# {comment}\n{w} {h}\n{maxval}\n").into_bytes();
        if plain {
            for row in self.pixels.chunks(w.max(1)) {
                let text: Vec<String> = row.iter().map(u16::to_string).collect();
                out.extend(text.join(" ").bytes());
                out.push(b'\n');
            }
        } else if maxval > 255 {
            out.extend(self.pixels.iter().flat_map(|p| p.to_be_bytes()));
        } else {
            out.extend(self.pixels.iter().map(|&p| p as u8));
        }
        out
    }
}

/// The error for pixel `i` (row-major) holding `v` > `maxval`.
fn exceeds(n: &str, v: u64, i: usize, w: usize, maxval: u16) -> String {
    let (r, c) = (i / w.max(1), i % w.max(1));
    format!("{n}: pixel value {v} at row {r}, column {c} exceeds maxval {maxval}")
}

/// The P2 raster: `w * h` decimal values, each at most `maxval`.
fn plain_raster(b: &[u8], mut pos: usize, n: &str, (w, h): (usize, usize), maxval: u16) -> Result<Vec<u16>, String> {
    let count = w * h;
    let mut px = Vec::with_capacity(count.min(b.len()));
    while px.len() < count {
        skip_blank(b, &mut pos);
        if pos >= b.len() {
            let got = px.len();
            return Err(format!("{n}: size mismatch: header says {w}x{h} ({count} values) but {got} follow"));
        }
        let start = pos;
        let v = read_uint(b, &mut pos).filter(|_| b.get(pos).is_none_or(|c| c.is_ascii_whitespace() || *c == b'#'));
        let Some(v) = v else {
            let tok: String =
                b[start..].iter().take_while(|c| !c.is_ascii_whitespace()).take(20).map(|&c| c as char).collect();
            return Err(format!("{n}: bad pixel value {tok:?} (plain PGM needs whole numbers)"));
        };
        if v > u64::from(maxval) {
            return Err(exceeds(n, v, px.len(), w, maxval));
        }
        px.push(v as u16);
    }
    Ok(px)
}

/// The P5 raster after the single whitespace that ends the header.
fn binary_raster(b: &[u8], mut pos: usize, n: &str, (w, h): (usize, usize), maxval: u16) -> Result<Vec<u16>, String> {
    match b.get(pos) {
        Some(c) if c.is_ascii_whitespace() => pos += 1,
        None => {}
        Some(&c) => {
            return Err(format!("{n}: bad PGM header: expected one whitespace after maxval, found {:?}", c as char))
        }
    }
    let wide = maxval > 255;
    let need = w * h * if wide { 2 } else { 1 };
    let data = b.get(pos..).unwrap_or(&[]);
    if data.len() < need {
        let got = data.len();
        return Err(format!("{n}: truncated image: header says {w}x{h} ({need} bytes) but {got} bytes follow"));
    }
    Ok(if wide {
        data[..need].chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect()
    } else {
        data[..need].iter().map(|&c| u16::from(c)).collect()
    })
}

/// Skips whitespace and `#` comments (to the end of the line).
fn skip_blank(b: &[u8], pos: &mut usize) {
    while let Some(&c) = b.get(*pos) {
        if c == b'#' {
            while b.get(*pos).is_some_and(|&c| c != b'\n' && c != b'\r') {
                *pos += 1;
            }
        } else if c.is_ascii_whitespace() {
            *pos += 1;
        } else {
            break;
        }
    }
}

/// Reads decimal digits at `pos` (saturating); None when there are none.
fn read_uint(b: &[u8], pos: &mut usize) -> Option<u64> {
    let start = *pos;
    let mut v: u64 = 0;
    while let Some(&c) = b.get(*pos).filter(|c| c.is_ascii_digit()) {
        v = v.saturating_mul(10).saturating_add(u64::from(c - b'0'));
        *pos += 1;
    }
    (*pos > start).then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_numbers_skip_comments_and_saturate() {
        let b = b"  # c\r\n\t42 99999999999999999999999x";
        let mut pos = 0;
        skip_blank(b, &mut pos);
        assert_eq!(read_uint(b, &mut pos), Some(42));
        skip_blank(b, &mut pos);
        assert_eq!(read_uint(b, &mut pos), Some(u64::MAX));
        assert_eq!(read_uint(b, &mut pos), None);
    }
}
