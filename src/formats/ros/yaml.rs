//! The YAML half of a ROS map: a flat `key: value` file (image, resolution,
//! origin, negate, thresholds, mode), read without a YAML library since
//! map_server's files use only this flat subset.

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

/// Range checks shared by the YAML parser and hand-built metadata.
pub(super) fn check_meta(m: &RosMapMeta, n: &str) -> Result<(), String> {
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
pub(super) fn yaml_string(s: &str) -> String {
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
}
