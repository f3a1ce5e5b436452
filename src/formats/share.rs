//! Sharing a scene as a link fragment: the scenario as compact JSON (the map
//! run-length encoded, only the parameters that differ from the defaults of
//! the version the link records in `defaults`; absent in older links: 1),
//! deflated and written in base64url without padding, after a version prefix.
//!
//! `v1.` + base64url(deflate(json)), where json is the scenario file with its
//! `map` replaced by `grid: {w, h, res, org, rle}`; `rle` lists the lengths of
//! alternating free/blocked runs over the rows, top row first, starting free.

use crate::error::FieldError;
use crate::formats::scenario::{MapSpec, NoFiles, Scenario, ScenarioFile};
use crate::sim::grid::Grid;
use crate::sim::params::Params;
use glam::DVec2;
use serde_json::{json, Value};

/// The prefix of every link this build writes.
pub const PREFIX: &str = "v1.";
/// Longest decoded payload accepted, bytes (guards against deflate bombs).
pub const MAX_PAYLOAD: usize = 64 * 1024 * 1024;
/// Links up to this many characters are comfortable to share.
pub const COMFORTABLE_LINK_CHARS: usize = 8000;

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Base64url without padding.
pub fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let chars = chunk.len() + 1;
        for i in 0..chars {
            out.push(ALPHABET[((n >> (18 - 6 * i)) & 63) as usize] as char);
        }
    }
    out
}

/// Decodes base64url (padding and standard `+/` tolerated).
pub fn base64url_decode(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'-' | b'+' => 62,
            b'_' | b'/' => 63,
            // Padding may only end the text.
            b'=' if text.bytes().skip(i).all(|b| b == b'=') => break,
            b'=' => return Err(format!("character {i} ('=') is padding in the middle of the link")),
            _ => return Err(format!("character {} ({:?}) is not base64url", i, c as char)),
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err("it is cut short (a dangling base64 character)".into());
    }
    Ok(out)
}

/// Run lengths of alternating free/blocked cells, top row first, starting with free.
fn rle(grid: &Grid) -> String {
    let (w, h) = (grid.width(), grid.height());
    let cells = grid.cells();
    let mut runs: Vec<usize> = Vec::new();
    let (mut current, mut len) = (false, 0usize);
    for gy in (0..h).rev() {
        for &c in &cells[gy * w..(gy + 1) * w] {
            if c == current {
                len += 1;
            } else {
                runs.push(len);
                current = c;
                len = 1;
            }
        }
    }
    runs.push(len);
    runs.iter().map(|r| r.to_string()).collect::<Vec<_>>().join(",")
}

/// Rows ('.' / '#', top first) from run lengths.
fn unrle(text: &str, w: usize, h: usize) -> Result<Vec<String>, FieldError> {
    let total = w.checked_mul(h).ok_or_else(|| FieldError::new("grid", "size overflows"))?;
    let mut flat = String::with_capacity(total);
    let mut blocked = false;
    let rle = |problem: String| FieldError::new("grid.rle", problem);
    for part in text.split(',') {
        let n: usize = part.trim().parse().map_err(|_| rle(format!("{part:?} is not a run length")))?;
        // `n > total - len` rather than `len + n > total`: a crafted run
        // length must not overflow.
        if n > total - flat.len() {
            return Err(rle(format!("runs cover more than the {w}x{h} cells")));
        }
        flat.extend(std::iter::repeat_n(if blocked { '#' } else { '.' }, n));
        blocked = !blocked;
    }
    if flat.len() != total {
        return Err(rle(format!("runs cover {} cells, the {w}x{h} grid has {total}", flat.len())));
    }
    Ok((0..h).map(|r| flat[r * w..(r + 1) * w].to_string()).collect())
}

/// The compact JSON a link carries (before deflate).
pub fn link_json(sc: &Scenario) -> String {
    let mut v = serde_json::to_value(&sc.file).unwrap_or(Value::Null);
    if let Value::Object(obj) = &mut v {
        obj.remove("map");
        let g = &sc.known;
        obj.insert(
            "grid".into(),
            json!({"w": g.width(), "h": g.height(), "res": g.resolution(), "org": [g.origin().x, g.origin().y], "rle": rle(g)}),
        );
        // Only the parameters that differ from the defaults of the scene's version (which the link records).
        let defaults =
            serde_json::to_value(Params::defaults(sc.file.defaults).unwrap_or_default()).unwrap_or(Value::Null);
        if let Some(Value::Object(params)) = obj.get_mut("params") {
            params.retain(|k, val| defaults.get(k) != Some(val));
        }
        if obj.get("description").and_then(Value::as_str) == Some("") {
            obj.remove("description");
        }
    }
    v.to_string()
}

/// Encodes a scenario as a link fragment (`v1.…`, no leading `#`).
pub fn encode(sc: &Scenario) -> String {
    let json = link_json(sc);
    let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
    format!("{PREFIX}{}", base64url_encode(&packed))
}

/// Decodes a link fragment (with or without `#`, or a whole URL) into a
/// validated scenario; every failure says what is wrong with the link.
pub fn decode(link: &str) -> Result<Scenario, String> {
    let mut s = link.trim();
    if let Some(i) = s.find('#') {
        s = &s[i + 1..];
    }
    let body = s.strip_prefix(PREFIX).ok_or_else(|| {
        if s.is_empty() {
            "the link has no scene in it (nothing after '#')".to_string()
        } else {
            format!("the link does not start with {PREFIX:?}: not a scene link of this version")
        }
    })?;
    let bytes = base64url_decode(body).map_err(|e| format!("the link is damaged: {e}"))?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, MAX_PAYLOAD)
        .map_err(|_| "the link is damaged: its compressed scene does not unpack (was it cut short?)".to_string())?;
    let text = String::from_utf8(json).map_err(|_| "the link is damaged: the scene is not UTF-8 text".to_string())?;
    from_link_json(&text).map_err(|e| format!("the link's scene is invalid: {e}"))
}

/// Parses the compact link JSON back into a scenario. The error names the
/// field (`grid.rle: ...`, `robots[0].goal: ...`).
pub fn from_link_json(text: &str) -> Result<Scenario, FieldError> {
    let mut v: Value = serde_json::from_str(text).map_err(|e| FieldError::whole(format!("not JSON ({e})")))?;
    let obj = v.as_object_mut().ok_or_else(|| FieldError::whole("not a JSON object"))?;
    let grid = obj.remove("grid").ok_or_else(|| FieldError::new("grid", "missing"))?;
    let known = link_grid(&grid)?;
    let (res, org) = (known.resolution(), known.origin());
    let map =
        MapSpec { resolution: Some(res), origin: Some([org.x, org.y]), rows: None, file: None, unknown_as_free: false };
    obj.insert("map".into(), serde_json::to_value(&map).map_err(|e| FieldError::whole(e.to_string()))?);
    let file: ScenarioFile = crate::formats::scenario::parse_json(&v.to_string())?;
    if file.version != crate::formats::scenario::VERSION {
        return Err(FieldError::new("version", format!("{} is not supported", file.version)));
    }
    let sc = Scenario { file, known };
    sc.validate()?;
    Ok(sc)
}

/// The known map of a link's `grid` object: size, resolution, origin and run lengths.
fn link_grid(grid: &Value) -> Result<Grid, FieldError> {
    let num = |k: &str| {
        grid.get(k)
            .and_then(Value::as_u64)
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| FieldError::new(format!("grid.{k}"), "missing or not a whole number"))
    };
    let (w, h) = (num("w")?, num("h")?);
    if w == 0 || h == 0 || w > crate::sim::grid::MAX_SIDE || h > crate::sim::grid::MAX_SIDE {
        return Err(FieldError::new("grid", format!("size {w}x{h} is out of range")));
    }
    let res = grid.get("res").and_then(Value::as_f64).ok_or_else(|| FieldError::new("grid.res", "missing"))?;
    let org = grid.get("org").and_then(Value::as_array).ok_or_else(|| FieldError::new("grid.org", "missing"))?;
    let coord =
        |i: usize| org.get(i).and_then(Value::as_f64).ok_or_else(|| FieldError::new("grid.org", "needs [x, y]"));
    let (ox, oy) = (coord(0)?, coord(1)?);
    let rle = grid.get("rle").and_then(Value::as_str).ok_or_else(|| FieldError::new("grid.rle", "missing"))?;
    let rows = unrle(rle, w, h)?;
    // The grid's message names its own value (`resolution 0: ...`).
    Grid::from_rows(&rows, res, DVec2::new(ox, oy)).map_err(|e| FieldError::whole(e.to_string()))
}

/// Normalises a scenario as the editor keeps it: the map spec holds only the
/// resolution and origin (the grid is the truth), so a link round trip gives
/// back an equal value.
pub fn normalized(mut sc: Scenario) -> Scenario {
    sc.file.map = MapSpec {
        resolution: Some(sc.known.resolution()),
        origin: Some([sc.known.origin().x, sc.known.origin().y]),
        rows: None,
        file: None,
        unknown_as_free: false,
    };
    sc
}

/// Parses scenario JSON as exported (inline rows) and normalises it.
pub fn from_json(text: &str) -> Result<Scenario, FieldError> {
    Scenario::from_json(text, &NoFiles).map(normalized)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_every_length() {
        for n in 0..40 {
            let bytes: Vec<u8> = (0..n).map(|i| (i * 37 + 11) as u8).collect();
            assert_eq!(base64url_decode(&base64url_encode(&bytes)).unwrap(), bytes);
        }
    }

    #[test]
    fn rle_round_trips() {
        let rows = vec!["#..#", "....", "####"];
        let g = Grid::from_rows(&rows, 0.1, DVec2::ZERO).unwrap();
        assert_eq!(unrle(&rle(&g), 4, 3).unwrap(), rows);
    }

    /// A scene made before links recorded the version of the defaults (by
    /// this code before `defaults` existed): its parameters are the ones that
    /// differed from version 1, stiffness 4.5 and stall time 3 s.
    const OLD_LINK: &str = include_str!("../../tests/data/link-before-defaults.txt");

    #[test]
    fn an_old_link_replays_with_its_defaults_and_upgrades_to_the_new() {
        use crate::sim::defaults::CURRENT_DEFAULTS;
        // In the crate's unit tests this build's defaults are a test version
        // after the real ones, whose stall time is 4 s (version 1: 6 s).
        let (v1, now) = (Params::defaults(1).unwrap(), Params::default());
        const { assert!(CURRENT_DEFAULTS > 1) };
        assert_eq!((v1.beyond_paper.stall_time, now.beyond_paper.stall_time), (6.0, 4.0));
        let old = decode(OLD_LINK.trim()).unwrap();
        assert_eq!(old.file.defaults, 1);
        let mut want = v1.clone();
        (want.conventional.stiffness, want.beyond_paper.stall_time) = (4.5, 3.0);
        assert_eq!(old.file.params, want, "the old link's parameters over version 1");
        // Its link and its export record version 1 and give it back.
        assert!(link_json(&old).contains("\"defaults\":1"));
        assert_eq!(decode(&encode(&old)), Ok(old.clone()));
        assert!(old.to_json().contains("\"defaults\": 1"));
        assert_eq!(from_json(&old.to_json()), Ok(old.clone()));
        // A parameter a version-1 file leaves out takes version 1's value, not this build's.
        let mut v = serde_json::to_value(&old.file).unwrap();
        v["params"] = json!({ "stiffness": 4.5 });
        v["map"] = serde_json::to_value(MapSpec { rows: Some(old.known.to_rows()), ..old.file.map.clone() }).unwrap();
        v.as_object_mut().unwrap().remove("defaults");
        let file = from_json(&v.to_string()).unwrap();
        assert_eq!((file.file.defaults, file.file.params.beyond_paper.stall_time), (1, 6.0));
        // Upgrading: this build's defaults, the scene's own stiffness kept; one undoable edit.
        let mut ed = crate::edit::editor::Editor::new(file.clone());
        assert_eq!(ed.defaults_versions(), (1, CURRENT_DEFAULTS));
        assert_eq!(ed.upgrade_defaults(), Ok(true));
        let up = ed.scenario().clone();
        assert_eq!(up.file.defaults, CURRENT_DEFAULTS);
        assert_eq!((up.file.params.beyond_paper.stall_time, up.file.params.conventional.stiffness), (4.0, 4.5));
        assert_eq!(up.file.robots, file.file.robots);
        assert_eq!(up.known, file.known);
        assert_eq!(ed.upgrade_defaults(), Ok(false), "nothing left to upgrade");
        // The upgraded scene's link leaves out this build's defaults and gives them back.
        assert!(!link_json(&up).contains("stall_time"));
        assert_eq!(decode(&encode(&up)).map(|s| s.file.params), Ok(up.file.params.clone()));
        assert!(ed.undo());
        assert_eq!(ed.scenario().file, normalized(file).file);
        // Reset and the switch beyond the paper follow the scene's version.
        ed.reset_params().unwrap();
        assert_eq!(ed.scenario().file.params, v1);
        ed.set_beyond_paper(false).unwrap();
        ed.set_beyond_paper(true).unwrap();
        assert_eq!(ed.scenario().file.params, v1);
        // A version this build does not know is refused, in a file and in a link.
        let mut v = serde_json::to_value(&up.file).unwrap();
        v["defaults"] = json!(CURRENT_DEFAULTS + 1);
        v["map"] = serde_json::to_value(MapSpec { rows: Some(up.known.to_rows()), ..up.file.map.clone() }).unwrap();
        let e = from_json(&v.to_string()).unwrap_err().to_string();
        assert!(e.starts_with(&format!("defaults: {} is not a version", CURRENT_DEFAULTS + 1)), "{e}");
        let mut bad = up.clone();
        bad.file.defaults = 0;
        assert!(decode(&encode(&bad)).unwrap_err().contains("defaults: 0 is not a version"));
    }

    #[test]
    fn unrle_rejects_short_runs() {
        assert!(unrle("1,2", 4, 3).is_err());
        assert!(unrle("x", 4, 3).is_err());
    }
}
