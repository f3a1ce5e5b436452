//! The Moving AI benchmark formats (Sturtevant, "Benchmarks for Grid-Based
//! Pathfinding", 2012): octile `.map` files, and `.scen` files (version 1)
//! whose lines are queries with their published optimal octile length.

use crate::sim::grid::Grid;
use glam::DVec2;

/// Parses a Moving AI `.map` file (`type octile`, `height`, `width`, `map`).
pub fn parse_map(text: &str, resolution: f64, origin: DVec2) -> Result<Grid, String> {
    let mut lines = text.lines();
    let (mut h, mut w) = (None, None);
    loop {
        let line = lines.next().ok_or("Moving AI map: no `map` line before the end of the file")?;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut parts = line.split_whitespace();
        let key = parts.next().unwrap_or("");
        let val = parts.next();
        match key {
            "type" => {
                if val != Some("octile") {
                    return Err(format!("Moving AI map: type {:?} is not supported (only octile)", val.unwrap_or("")));
                }
            }
            "height" | "width" => {
                let n: usize = val.and_then(|v| v.parse().ok()).ok_or_else(|| {
                    format!("Moving AI map: `{key}` needs a whole number, got {:?}", val.unwrap_or(""))
                })?;
                if key == "height" {
                    h = Some(n)
                } else {
                    w = Some(n)
                }
            }
            "map" => break,
            other => return Err(format!("Moving AI map: unexpected header line {other:?}")),
        }
    }
    let h = h.ok_or("Moving AI map: missing `height`")?;
    let w = w.ok_or("Moving AI map: missing `width`")?;
    let rows: Vec<&str> = lines.map(|l| l.trim_end_matches('\r')).filter(|l| !l.is_empty()).collect();
    if rows.len() != h {
        return Err(format!("Moving AI map: header says height {h} but {} map rows follow", rows.len()));
    }
    let g = Grid::from_rows(&rows, resolution, origin).map_err(|e| format!("Moving AI map: {e}"))?;
    if g.width() != w {
        return Err(format!("Moving AI map: header says width {w} but rows have {} cells", g.width()));
    }
    Ok(g)
}

/// A grid as a Moving AI `.map` file (`type octile`, `height`, `width`,
/// `map`, then the rows top first, `.` free and `@` blocked); [`parse_map`]
/// reads it back to the same cells at any resolution and origin it is given.
pub fn write_map(grid: &Grid) -> String {
    let mut s = format!("type octile\nheight {}\nwidth {}\nmap\n", grid.height(), grid.width());
    for row in grid.to_rows() {
        s.push_str(&row.replace('#', "@"));
        s.push('\n');
    }
    s
}

/// One benchmark query.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenQuery {
    /// Bucket number.
    pub bucket: u32,
    /// Map file named by the query.
    pub map: String,
    /// Map width the query expects.
    pub width: usize,
    /// Map height the query expects.
    pub height: usize,
    /// Start cell (x = column, y = row from the top).
    pub start: (i64, i64),
    /// Goal cell (x = column, y = row from the top).
    pub goal: (i64, i64),
    /// Published optimal length.
    pub optimal: f64,
    /// Decimals the file prints it with (the files print 2 to 8).
    pub decimals: u32,
}

impl ScenQuery {
    /// How far a length may lie from the published one and still match it:
    /// half a unit in the last printed decimal (the rounding of the print),
    /// plus a hair for the binary representation.
    pub fn tolerance(&self) -> f64 {
        0.5 * libm::pow(10.0, -(self.decimals as f64)) + 1e-9
    }
}

/// Parses a `.scen` file; the message names the line on error.
pub fn parse_scen(text: &str) -> Result<Vec<ScenQuery>, String> {
    let mut out = vec![];
    for (n, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if n == 0 && line.trim_start().starts_with("version") {
            let v = line.split_whitespace().nth(1).unwrap_or("");
            if v != "1" && v != "1.0" {
                return Err(format!("line 1: scenario version {v:?} is not supported (only 1)"));
            }
            continue;
        }
        let f: Vec<&str> = line.split('\t').flat_map(|s| s.split(' ')).filter(|s| !s.is_empty()).collect();
        if f.len() != 9 {
            return Err(format!(
                "line {}: expected 9 fields (bucket map width height sx sy gx gy optimal), got {}",
                n + 1,
                f.len()
            ));
        }
        let int = |i: usize, what: &str| -> Result<i64, String> {
            f[i].parse::<i64>().map_err(|_| format!("line {}: {what} {:?} is not a whole number", n + 1, f[i]))
        };
        let optimal: f64 =
            f[8].parse().map_err(|_| format!("line {}: optimal length {:?} is not a number", n + 1, f[8]))?;
        let decimals =
            f[8].split_once('.').map_or(0, |(_, frac)| frac.chars().take_while(char::is_ascii_digit).count());
        let (w, h) = (int(2, "width")?, int(3, "height")?);
        if w <= 0 || h <= 0 {
            return Err(format!("line {}: width and height must be positive", n + 1));
        }
        out.push(ScenQuery {
            bucket: int(0, "bucket")?.max(0) as u32,
            map: f[1].to_string(),
            width: w as usize,
            height: h as usize,
            start: (int(4, "start x")?, int(5, "start y")?),
            goal: (int(6, "goal x")?, int(7, "goal y")?),
            optimal,
            decimals: decimals as u32,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_map_reads_back() {
        let g = Grid::from_rows(&["..@", "T..", "..."], 0.1, DVec2::new(1.0, 2.0)).unwrap();
        let text = write_map(&g);
        assert!(text.starts_with("type octile\nheight 3\nwidth 3\nmap\n..@\n@..\n"), "{text}");
        assert_eq!(parse_map(&text, 0.1, DVec2::new(1.0, 2.0)).unwrap(), g);
    }

    #[test]
    fn lengths_match_at_the_printed_precision() {
        // The Baldur's Gate files print 2 decimals, the Dragon Age ones 3, arena 5 or more.
        let text = "version 1\n0\tm.map\t4\t4\t0\t0\t1\t2\t3.41\n0\tm.map\t4\t4\t0\t0\t1\t2\t3.42\n0\tm.map\t4\t4\t0\t0\t1\t2\t3.41421356\n0\tm.map\t4\t4\t0\t0\t1\t2\t3\n0\tm.map\t4\t4\t0\t0\t1\t2\t4\n";
        let q = parse_scen(text).unwrap();
        assert_eq!(q.iter().map(|q| q.decimals).collect::<Vec<_>>(), [2, 2, 8, 0, 0]);
        let len = 2.0 + std::f64::consts::SQRT_2;
        let ok = |q: &ScenQuery| (len - q.optimal).abs() <= q.tolerance();
        assert!(ok(&q[0]), "3.41 is 2 + sqrt 2 printed with 2 decimals");
        assert!(!ok(&q[1]), "3.42 is not");
        assert!(ok(&q[2]));
        assert!(ok(&q[3]), "3 is 3.414 rounded to the unit");
        assert!(!ok(&q[4]), "4 is not");
    }
}
