//! ROS `map_server` / `map_saver` occupancy maps: a flat YAML file next to a PGM
//! image, loaded into a binary [`Grid`] (unknown cells blocked unless asked).
//!
//! Pixel rule, as in ROS `map_server` (`image_loader.cpp`) and nav2 (`map_io.cpp`):
//! with maxval m, occ = (m - p) / m, or p / m with `negate`; occ > occupied_thresh
//! is occupied, occ < free_thresh free, anything else unknown. ROS gives scale
//! mode's in-between cells graded costs 1..=99; a binary grid counts them unknown.
//! Raw mode follows nav2: the pixel, read on a 0..=255 scale, is the occupancy in
//! percent; above 100 (205, 255) it is unknown, and `negate` does not apply (ROS 1
//! negated raw pixels into meaningless int8 values). ROS hands raw percentages on
//! unthresholded; for a binary grid we cut v / 100 with the same thresholds.
//! The origin's yaw is reported in [`RosMap::yaw`] but not applied: the grid
//! stays axis-aligned, as most ROS consumers treat it.

use crate::geometry::Vec2;
use crate::grid::{Grid, MAX_SIDE};
use std::path::Path;

/// How unknown cells (between the thresholds) are treated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RosMapOptions {
    /// Treat unknown cells as free (default false: unknown is blocked for planning).
    pub unknown_as_free: bool,
}

/// A loaded map: the binary grid plus how each cell was classified.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMap {
    /// The grid (true = blocked); the image's bottom-left pixel sits at the origin.
    pub grid: Grid,
    /// The origin's yaw in radians, reported but not applied to the grid.
    pub yaw: f64,
    /// Number of cells between the thresholds.
    pub unknown_cells: usize,
    /// Number of cells above the occupied threshold.
    pub occupied_cells: usize,
    /// Number of cells below the free threshold.
    pub free_cells: usize,
    /// The YAML's `image` value, as written.
    pub image: String,
}

/// How pixels become occupancy (the YAML's `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RosMapMode {
    /// Occupied, free or unknown by the thresholds (the default).
    #[default]
    Trinary,
    /// As trinary here; ROS gives in-between cells graded costs.
    Scale,
    /// The pixel value is the occupancy in percent; above 100 is unknown.
    Raw,
}

/// The metadata of a ROS map YAML file.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMapMeta {
    /// Image file name, relative to the YAML's folder or absolute.
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// World pose [x, y, yaw] of the image's bottom-left pixel corner.
    pub origin: [f64; 3],
    /// True when white means occupied.
    pub negate: bool,
    /// Occupancy above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below which a cell is free.
    pub free_thresh: f64,
    /// How pixels become occupancy.
    pub mode: RosMapMode,
}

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

/// Parses the YAML text; `yaml_name` is used in error messages.
pub fn parse_ros_yaml(yaml_text: &str, yaml_name: &str) -> Result<RosMapMeta, String> {
    let n = yaml_name;
    let entries = yaml_entries(yaml_text, n)?;
    let get = |key: &str| entries.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
    let need = |key: &str| get(key).ok_or_else(|| format!("{n}: missing key `{key}`"));
    let bad = |key: &str, what: &str, raw: &str| format!("{n}: `{key}` must be {what}, got {raw:?}");
    let number = |key: &str, raw: &str, ok: fn(f64) -> bool, what: &str| {
        unquote(raw)
            .ok()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .filter(|v| v.is_finite() && ok(*v))
            .ok_or_else(|| bad(key, what, raw))
    };
    let raw = need("image")?;
    let image = unquote(raw).map_err(|e| format!("{n}: `image`: {e} in {raw:?}"))?;
    let raw = need("resolution")?;
    let resolution = number("resolution", raw, |v| v > 0.0, "a positive number")?;
    let raw = need("origin")?;
    let what = "a list [x, y, yaw] of three numbers";
    let items = flow_list(raw).ok_or_else(|| bad("origin", what, raw))?;
    let mut origin = [0.0; 3];
    if items.len() != 3 {
        return Err(bad("origin", what, raw));
    }
    for (o, item) in origin.iter_mut().zip(&items) {
        *o = number("origin", item, |_| true, what).map_err(|_| bad("origin", what, raw))?;
    }
    let negate = match get("negate") {
        None => false,
        Some(raw) => match unquote(raw).map(|s| s.to_ascii_lowercase()).as_deref() {
            Ok("0" | "false") => false,
            Ok("1" | "true") => true,
            _ => return Err(bad("negate", "0 or 1 (or true/false)", raw)),
        },
    };
    let unit = |v: f64| (0.0..=1.0).contains(&v);
    let thresh =
        |key: &str, default: f64| get(key).map_or(Ok(default), |raw| number(key, raw, unit, "a number from 0 to 1"));
    let occupied_thresh = thresh("occupied_thresh", 0.65)?;
    let free_thresh = thresh("free_thresh", 0.196)?;
    let mode = match get("mode").map(unquote) {
        None => RosMapMode::Trinary,
        Some(Ok(m)) if m == "trinary" => RosMapMode::Trinary,
        Some(Ok(m)) if m == "scale" => RosMapMode::Scale,
        Some(Ok(m)) if m == "raw" => RosMapMode::Raw,
        Some(_) => return Err(bad("mode", "trinary, scale or raw", get("mode").unwrap_or(""))),
    };
    let meta = RosMapMeta { image, resolution, origin, negate, occupied_thresh, free_thresh, mode };
    check_meta(&meta, n)?;
    Ok(meta)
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

/// Builds the grid from metadata and image.
pub fn ros_map_from_parts(
    meta: &RosMapMeta,
    pgm: &Pgm,
    opts: RosMapOptions,
    yaml_name: &str,
) -> Result<RosMap, String> {
    check_meta(meta, yaml_name)?;
    let img = &meta.image;
    if pgm.maxval == 0 {
        return Err(format!("{img}: maxval 0 must be from 1 to 65535"));
    }
    let (w, h) = (pgm.width, pgm.height);
    if w.checked_mul(h) != Some(pgm.pixels.len()) {
        return Err(format!("{img}: {} pixels do not fill a {w}x{h} image", pgm.pixels.len()));
    }
    let origin = Vec2::new(meta.origin[0], meta.origin[1]);
    let mut grid = Grid::new(w, h, meta.resolution, origin).map_err(|e| format!("{yaml_name}: {e}"))?;
    let mut counts = [0usize; 3]; // free, occupied, unknown: indexed by class
    for (i, &p) in pgm.pixels.iter().enumerate() {
        let class = classify(p, pgm.maxval, meta);
        counts[class.map_or(2, usize::from)] += 1;
        // Image row i / w counts from the top; grid rows count from the bottom.
        grid.set((i % w) as i64, (h - 1 - i / w) as i64, class.unwrap_or(!opts.unknown_as_free));
    }
    let [free_cells, occupied_cells, unknown_cells] = counts;
    let (yaw, image) = (meta.origin[2], meta.image.clone());
    Ok(RosMap { grid, yaw, unknown_cells, occupied_cells, free_cells, image })
}

/// Convenience: YAML text + image bytes.
pub fn load_ros_map(
    yaml_text: &str,
    yaml_name: &str,
    image_bytes: &[u8],
    opts: RosMapOptions,
) -> Result<RosMap, String> {
    let meta = parse_ros_yaml(yaml_text, yaml_name)?;
    let pgm = decode_pgm(image_bytes, &meta.image)?;
    ros_map_from_parts(&meta, &pgm, opts, yaml_name)
}

/// Reads the YAML from disk and the image relative to the YAML's folder (absolute image paths allowed).
pub fn load_ros_map_file(path: &Path, opts: RosMapOptions) -> Result<RosMap, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: cannot read: {e}"))?;
    let meta = parse_ros_yaml(&text, &name)?;
    let image = Path::new(&meta.image);
    let image_path = match path.parent() {
        Some(dir) if image.is_relative() => dir.join(image),
        _ => image.to_path_buf(),
    };
    let image_name = image_path.display().to_string();
    let bytes = std::fs::read(&image_path)
        .map_err(|e| format!("{name}: cannot read image {:?} at {image_name}: {e}", meta.image))?;
    let pgm = decode_pgm(&bytes, &image_name)?;
    ros_map_from_parts(&meta, &pgm, opts, &name)
}

/// Writes a grid back as (yaml_text, P5 pgm bytes) in trinary convention (0 occupied=black, 254 free, 205 unknown never written) with the given image file name — used by tests and for export.
pub fn encode_ros_map(grid: &Grid, image_name: &str) -> (String, Vec<u8>) {
    let (o, res) = (grid.origin(), grid.resolution());
    let yaml = format!(
        "image: {}\nmode: trinary\nresolution: {res}\norigin: [{}, {}, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        yaml_string(image_name),
        o.x,
        o.y
    );
    let (w, h) = (grid.width(), grid.height());
    let mut pgm = format!("P5\n# CREATOR: avi-playground {res} m/pix\n{w} {h}\n255\n").into_bytes();
    for row in grid.cells().chunks(w.max(1)).rev() {
        pgm.extend(row.iter().map(|&b| if b { 0u8 } else { 254 }));
    }
    (yaml, pgm)
}

/// Some(true) occupied, Some(false) free, None unknown (the rule in the module doc).
fn classify(p: u16, maxval: u16, meta: &RosMapMeta) -> Option<bool> {
    let (p, m) = (f64::from(p), f64::from(maxval));
    let occ = match meta.mode {
        RosMapMode::Raw => {
            let percent = libm::round(p * 255.0 / m);
            if percent > 100.0 {
                return None;
            }
            percent / 100.0
        }
        _ if meta.negate => p / m,
        _ => (m - p) / m,
    };
    if occ > meta.occupied_thresh {
        Some(true)
    } else if occ < meta.free_thresh {
        Some(false)
    } else {
        None
    }
}

/// Range checks shared by the YAML parser and hand-built metadata.
fn check_meta(m: &RosMapMeta, n: &str) -> Result<(), String> {
    if m.image.trim().is_empty() {
        return Err(format!("{n}: `image` must name the image file, got an empty value"));
    }
    if !(m.resolution.is_finite() && m.resolution > 0.0) {
        return Err(format!("{n}: `resolution` must be a positive number, got {}", m.resolution));
    }
    if !m.origin.iter().all(|v| v.is_finite()) {
        return Err(format!("{n}: `origin` must be three finite numbers, got {:?}", m.origin));
    }
    for (key, v) in [("occupied_thresh", m.occupied_thresh), ("free_thresh", m.free_thresh)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(format!("{n}: `{key}` must be a number from 0 to 1, got {v}"));
        }
    }
    if m.free_thresh >= m.occupied_thresh {
        return Err(format!("{n}: free_thresh {} must be below occupied_thresh {}", m.free_thresh, m.occupied_thresh));
    }
    Ok(())
}

/// The (key, value text) pairs of a flat YAML mapping, comments stripped and
/// quotes kept; indented and `- ` lines (nested blocks) are skipped.
fn yaml_entries(text: &str, n: &str) -> Result<Vec<(String, String)>, String> {
    let mut out: Vec<(String, String)> = Vec::new();
    for (i, line) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') || t.starts_with('%') || t == "---" || t == "..." {
            continue;
        }
        if line.starts_with([' ', '\t']) || t.starts_with('-') {
            continue; // nested block under some other tool's key: not ours
        }
        let colon =
            t.char_indices().find(|&(j, c)| c == ':' && t[j + 1..].chars().next().is_none_or(char::is_whitespace));
        let Some((j, _)) = colon else {
            return Err(format!("{n}: line {}: expected `key: value` (a space after the colon), got {t:?}", i + 1));
        };
        let key = unquote(t[..j].trim()).unwrap_or_else(|_| t[..j].trim().to_string());
        if out.iter().any(|(k, _)| *k == key) {
            return Err(format!("{n}: line {}: duplicate key `{key}`", i + 1));
        }
        out.push((key, strip_comment(&t[j + 1..]).to_string()));
    }
    Ok(out)
}

/// The value text without a trailing `# comment` (quotes kept).
fn strip_comment(rest: &str) -> &str {
    let s = rest.trim();
    let b = s.as_bytes();
    let start = match b.first() {
        Some(&q @ (b'"' | b'\'')) => closing_quote(s, q).map_or(b.len(), |e| e + 1),
        _ => 0,
    };
    let cut = (start..b.len()).find(|&i| b[i] == b'#' && (i == 0 || b[i - 1] == b' ' || b[i - 1] == b'\t'));
    s[..cut.unwrap_or(b.len())].trim_end()
}

/// Byte index of the quote closing the string that opens `s`.
fn closing_quote(s: &str, q: u8) -> Option<usize> {
    let b = s.as_bytes();
    let mut i = 1;
    while i < b.len() {
        match b[i] {
            b'\\' if q == b'"' => i += 1,
            b'\'' if q == b'\'' && b.get(i + 1) == Some(&b'\'') => i += 1,
            c if c == q => return Some(i),
            _ => {}
        }
        i += 1;
    }
    None
}

/// A scalar's text: quotes removed and escapes decoded; plain text as is.
fn unquote(raw: &str) -> Result<String, String> {
    let Some(&q @ (b'"' | b'\'')) = raw.as_bytes().first() else {
        return Ok(raw.to_string());
    };
    let end = closing_quote(raw, q).ok_or("unterminated quoted string")?;
    if end + 1 != raw.len() {
        return Err("text after the closing quote".into());
    }
    let body = &raw[1..end];
    if q == b'\'' {
        return Ok(body.replace("''", "'"));
    }
    let (mut out, mut chars) = (String::new(), body.chars());
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let e = chars.next().unwrap_or('\\');
        let hex = |len: usize, chars: &mut std::str::Chars| {
            let h: String = chars.by_ref().take(len).collect();
            u32::from_str_radix(&h, 16).ok().filter(|_| h.len() == len).and_then(char::from_u32)
        };
        out.push(match e {
            'n' => '\n',
            't' => '\t',
            'r' => '\r',
            '0' => '\0',
            '"' | '\\' | '/' | ' ' => e,
            'x' => hex(2, &mut chars).ok_or("bad \\x escape")?,
            'u' => hex(4, &mut chars).ok_or("bad \\u escape")?,
            _ => return Err(format!("unknown escape \\{e}")),
        });
    }
    Ok(out)
}

/// The items of a one-line flow list `[a, b, c]`, unquoted; None if not a list.
fn flow_list(raw: &str) -> Option<Vec<String>> {
    let inner = raw.strip_prefix('[')?.strip_suffix(']')?.trim();
    let mut items: Vec<&str> = inner.split(',').map(str::trim).collect();
    if items.last() == Some(&"") {
        items.pop(); // `[]` or a trailing comma
    }
    items.into_iter().map(|s| unquote(s).ok()).collect()
}

/// `s` as a YAML scalar: plain when safe, else double-quoted with escapes.
fn yaml_string(s: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "._/-+".contains(c);
    if !s.is_empty() && s.chars().all(plain) && !s.starts_with('-') {
        return s.to_string();
    }
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' | '\\' => out.extend(['\\', c]),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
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
    fn comments_are_cut_outside_quotes_only() {
        assert_eq!(strip_comment(" map.pgm # saved by hand"), "map.pgm");
        assert_eq!(strip_comment(" \"a #1.pgm\" # c"), "\"a #1.pgm\"");
        assert_eq!(strip_comment(" 'it''s #2' # c"), "'it''s #2'");
        assert_eq!(strip_comment(" a#1.pgm"), "a#1.pgm");
        assert_eq!(strip_comment(" # only a comment"), "");
    }

    #[test]
    fn quoted_scalars_decode_escapes() {
        assert_eq!(unquote(r#""a\"b\\c\u00e9\x41\n""#).unwrap(), "a\"b\\c\u{e9}A\n");
        assert_eq!(unquote("'it''s'").unwrap(), "it's");
        assert_eq!(unquote("plain text").unwrap(), "plain text");
        assert!(unquote("\"open").unwrap_err().contains("unterminated"));
        assert!(unquote("\"a\" b").unwrap_err().contains("after the closing quote"));
        assert!(unquote(r#""\q""#).unwrap_err().contains("unknown escape"));
        assert!(unquote(r#""\u12""#).is_err());
        assert!(unquote(r#""\""#).is_err());
    }

    #[test]
    fn yaml_string_round_trips_through_the_parser() {
        for s in ["map.pgm", "my map.pgm", "a\"b\\c", "tab\there\n", "-x", "a: b # c", "\u{e9}.pgm", "'q'"] {
            let q = yaml_string(s);
            assert_eq!(unquote(strip_comment(&q)).unwrap(), s, "{q}");
        }
        assert_eq!(yaml_string("maps/office-2.pgm"), "maps/office-2.pgm");
    }

    #[test]
    fn flow_lists_split_and_reject_non_lists() {
        assert_eq!(flow_list("[1, -2.5,0]").unwrap(), ["1", "-2.5", "0"]);
        assert_eq!(flow_list("[1, 2, 3,]").unwrap().len(), 3);
        assert_eq!(flow_list("[]").unwrap().len(), 0);
        assert!(flow_list("1, 2, 3").is_none());
        assert!(flow_list("[1, \"2]").is_none());
    }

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

    #[test]
    fn classify_follows_map_server_rules() {
        let mut m = RosMapMeta {
            image: "m.pgm".into(),
            resolution: 1.0,
            origin: [0.0; 3],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: RosMapMode::Trinary,
        };
        assert_eq!([0, 254, 205].map(|p| classify(p, 255, &m)), [Some(true), Some(false), None]);
        m.negate = true;
        assert_eq!([0, 254, 128].map(|p| classify(p, 255, &m)), [Some(false), Some(true), None]);
        m.mode = RosMapMode::Raw; // negate is ignored in raw mode
        let raw = [0, 19, 20, 65, 66, 100, 101, 205, 255].map(|p| classify(p, 255, &m));
        assert_eq!(raw, [Some(false), Some(false), None, None, Some(true), Some(true), None, None, None]);
    }
}
