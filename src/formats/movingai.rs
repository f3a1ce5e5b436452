//! The Moving AI benchmark formats (Sturtevant, "Benchmarks for Grid-Based
//! Pathfinding", 2012): octile `.map` files, and `.scen` files (version 1)
//! whose lines are queries with their published optimal octile length.
//!
//! # Checking a length against a `.scen` file
//!
//! A path of `s` straight and `d` diagonal steps has the octile length
//! `s + d sqrt 2`. The files print that length with a few decimals (2 or 3
//! for the game maps, 5 or 6 significant digits for some, 8 for the street,
//! maze and random maps), and their generators add a rounding of their own:
//! they sum a shortened sqrt 2, 1.414213562 (3.7e-10 short) for the 8-decimal
//! files and single precision (2.4e-8 short) for some of the others. That
//! error grows with the number of diagonal steps: on Paris_1_256 it reaches
//! 8.9e-8 at 227 diagonal steps, where the 8 printed decimals alone explain
//! 5e-9, and on the larger street maps about 3e-7.
//!
//! So a query is judged on exact step counts, not on a float sum: our path's
//! counts give its length, and it matches the file when
//!
//! `|s + d sqrt 2 - printed| <= 0.5 * 10^-decimals + d * 2.5e-8` ([`ScenQuery::tolerance`]),
//!
//! the print's half unit plus [`SQRT2_SHORTFALL`] per diagonal step, which
//! covers both generators. The tolerance stays below the gap between
//! distinct octile lengths wherever the file prints enough decimals: two
//! lengths `a + b sqrt 2` and `a' + b' sqrt 2` both below `L` differ by at
//! least the distance from `n sqrt 2` to the nearest whole number for some
//! `n <= L / sqrt 2`, 8.7e-4 near 577 and 3.6e-4 near 1,400, while the
//! tolerance of an 8-decimal file there is below 3e-5. Then the only octile
//! length within the tolerance of the printed one is the optimum, and a
//! wrong path cannot pass. Where the file prints too few decimals for that
//! (2 decimals on long paths), [`ScenQuery::lengths_within`] lists every
//! octile length the printed value allows, and a match only shows the path
//! to be optimal at the printed precision; the runner says which.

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
    /// Line number in the file (1 is the first line).
    pub line: usize,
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
    /// Decimals the length is exact to: those printed, 2 to 8 in the
    /// benchmark's files. A file whose lines print different numbers of
    /// decimals prints a fixed number of significant digits with trailing
    /// zeros dropped (C's `%g`: 27 for 27.0000, 6.65685 for 6 + 2 sqrt 2
    /// minus a hair); there each length is exact to the decimals that the
    /// file's most significant digits give it (27 to 4 decimals in a file of 6
    /// significant digits).
    pub decimals: u32,
}

/// How much shorter than sqrt 2 a generator's diagonal step may be: it
/// covers 1.414213562 (3.7e-10 short) and single precision (2.4e-8 short).
pub const SQRT2_SHORTFALL: f64 = 2.5e-8;

/// The counts of a path's steps: its octile length is `straight + diagonal sqrt 2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Steps {
    /// Straight steps (cost 1).
    pub straight: u64,
    /// Diagonal steps (cost sqrt 2).
    pub diagonal: u64,
}

impl Steps {
    /// The steps of a path of cells, each next to the one before or on a
    /// straight or diagonal line from it (a planner's jump points).
    ///
    /// ```
    /// use avi_playground::formats::movingai::Steps;
    /// let s = Steps::of_cells(&[(0, 0), (3, 1), (3, 4)]);
    /// assert_eq!(s, Steps { straight: 5, diagonal: 1 });
    /// ```
    pub fn of_cells(cells: &[(i64, i64)]) -> Steps {
        let mut out = Steps::default();
        for w in cells.windows(2) {
            let (dx, dy) = ((w[1].0 - w[0].0).unsigned_abs(), (w[1].1 - w[0].1).unsigned_abs());
            out.diagonal += dx.min(dy);
            out.straight += dx.max(dy) - dx.min(dy);
        }
        out
    }

    /// The octile length.
    pub fn length(self) -> f64 {
        self.straight as f64 + self.diagonal as f64 * std::f64::consts::SQRT_2
    }
}

/// How a path's length compares with the file's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Within the tolerance: optimal as far as the file says.
    Optimal,
    /// Shorter than the file's length beyond the tolerance.
    Shorter,
    /// Longer than the file's length beyond the tolerance.
    Longer,
}

impl ScenQuery {
    /// Half a unit in the last decimal the file prints (the rounding of the print).
    pub fn print_rounding(&self) -> f64 {
        0.5 * libm::pow(10.0, -(self.decimals as f64))
    }

    /// How far a path of `diagonal` diagonal steps may lie from the printed
    /// length and still match it: the print's half unit, the generator's
    /// shortened sqrt 2 on each diagonal step ([`SQRT2_SHORTFALL`]), and a
    /// hair for the binary representation of the printed number.
    pub fn tolerance(&self, diagonal: u64) -> f64 {
        self.print_rounding() + diagonal as f64 * SQRT2_SHORTFALL + 4.0 * f64::EPSILON * self.optimal.abs().max(1.0)
    }

    /// How a path of these steps compares with the file.
    ///
    /// ```
    /// use avi_playground::formats::movingai::{parse_scen, Steps, Verdict};
    /// let q = &parse_scen("version 1\n0\tm.map\t9\t9\t0\t0\t3\t2\t3.82842712\n").unwrap()[0];
    /// assert_eq!(q.judge(Steps { straight: 1, diagonal: 2 }), Verdict::Optimal);
    /// assert_eq!(q.judge(Steps { straight: 3, diagonal: 1 }), Verdict::Longer);
    /// ```
    pub fn judge(&self, steps: Steps) -> Verdict {
        let diff = steps.length() - self.optimal;
        if diff.abs() <= self.tolerance(steps.diagonal) {
            Verdict::Optimal
        } else if diff < 0.0 {
            Verdict::Shorter
        } else {
            Verdict::Longer
        }
    }

    /// Every step count that a path from the query's start to its goal can
    /// have (enough steps to cover the offset, straight steps of the
    /// offset's parity) whose length matches the printed one. When the file
    /// prints enough decimals this is one length, and a match pins the path's
    /// length down; more mean the printed value cannot tell them apart.
    pub fn lengths_within(&self) -> Vec<Steps> {
        let (dx, dy) = ((self.goal.0 - self.start.0).unsigned_abs(), (self.goal.1 - self.start.1).unsigned_abs());
        let mut out = vec![];
        if !(self.optimal.is_finite() && self.optimal >= 0.0) {
            return out;
        }
        let most = (self.optimal / std::f64::consts::SQRT_2) as u64 + 1;
        for diagonal in 0..=most {
            let rest = self.optimal - diagonal as f64 * std::f64::consts::SQRT_2;
            let Some(straight) = (rest > -0.5).then(|| libm::round(rest.max(0.0)) as u64) else { break };
            let steps = Steps { straight, diagonal };
            let reaches = straight + diagonal >= dx.max(dy) && straight + 2 * diagonal >= dx + dy;
            if reaches && straight % 2 == (dx + dy) % 2 && self.judge(steps) == Verdict::Optimal {
                out.push(steps);
            }
        }
        out
    }
}

/// Parses a `.scen` file; the message names the line on error.
pub fn parse_scen(text: &str) -> Result<Vec<ScenQuery>, String> {
    let mut out = vec![];
    // Each length's digits before the point and significant digits.
    let mut digits = vec![];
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
        let (whole, frac) = f[8].trim_start_matches(['-', '+']).split_once('.').unwrap_or((f[8], ""));
        let decimals = frac.chars().take_while(char::is_ascii_digit).count();
        let whole_digits = whole.trim_start_matches('0').len();
        let significant = if whole_digits > 0 { whole_digits + decimals } else { frac.trim_start_matches('0').len() };
        digits.push((whole_digits, significant));
        let (w, h) = (int(2, "width")?, int(3, "height")?);
        if w <= 0 || h <= 0 {
            return Err(format!("line {}: width and height must be positive", n + 1));
        }
        out.push(ScenQuery {
            line: n + 1,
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
    if out.iter().any(|q| q.decimals != out[0].decimals) {
        let most = digits.iter().map(|d| d.1).max().unwrap_or(0);
        for (q, (whole, _)) in out.iter_mut().zip(digits) {
            q.decimals = q.decimals.max(most.saturating_sub(whole) as u32);
        }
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
        let line = |len: &str| format!("0\tm.map\t4\t4\t0\t0\t1\t2\t{len}\n");
        let file = |lens: &[&str]| parse_scen(&lens.iter().map(|l| line(l)).collect::<String>()).unwrap();
        let steps = Steps { straight: 2, diagonal: 1 };
        let judge = |lens: &[&str]| file(lens).iter().map(|q| q.judge(steps)).collect::<Vec<_>>();
        use Verdict::*;
        // The verdict is our path's: shorter or longer than the file's length.
        assert_eq!(judge(&["3.41", "3.42", "3.40"]), [Optimal, Shorter, Longer], "2 decimals");
        assert_eq!(judge(&["3.414", "3.415"]), [Optimal, Shorter], "3 decimals");
        // 8 decimals: the half unit and one diagonal step's 2.5e-8, 3e-8 in all.
        let eight = ["3.41421356", "3.41421358", "3.41421360", "3.41421350"];
        assert_eq!(judge(&eight), [Optimal, Optimal, Shorter, Longer], "8 decimals");
        assert_eq!(judge(&["3", "4"]), [Optimal, Shorter], "3 is 3.414 rounded to the unit");
    }

    #[test]
    fn a_file_of_significant_digits_keeps_them_on_whole_lengths() {
        // As den520d prints its lengths (%g, 6 significant digits): 27 means 27.0000.
        let text = "version 1\n0\tm.map\t40\t40\t0\t0\t27\t0\t27\n0\tm.map\t40\t40\t0\t0\t2\t2\t2.82843\n";
        let q = parse_scen(text).unwrap();
        assert_eq!((q[0].decimals, q[1].decimals), (4, 5));
        assert_eq!(q[0].lengths_within(), [Steps { straight: 27, diagonal: 0 }], "23 + 3 sqrt 2 = 27.2426 is not 27");
        assert_eq!(q[0].line, 2);
    }

    #[test]
    fn the_tolerance_stays_below_the_gap_between_octile_lengths() {
        // Two octile lengths a + b sqrt 2 below L differ by at least
        // min over 1 <= n <= L / sqrt 2 of |n sqrt 2 - round(n sqrt 2)| (n = b - b';
        // n = 0 leaves a whole number, at least 1). For an 8-decimal file the
        // two tolerances together stay below that gap up to the longest
        // paths of 1024 x 1024 maps, for a 5-decimal file up to 1,400; the
        // gap is 8.7e-4 near 577 and 3.6e-4 near 1,400.
        let q = |optimal: f64, decimals: u32| ScenQuery {
            line: 1,
            bucket: 0,
            map: String::new(),
            width: 1,
            height: 1,
            start: (0, 0),
            goal: (0, 0),
            optimal,
            decimals,
        };
        let mut gap = 1.0f64;
        for n in 1..=2100u64 {
            let x = n as f64 * std::f64::consts::SQRT_2;
            gap = gap.min((x - x.round()).abs());
            let length = x; // the longest length whose pairs reach this n
                            // 8 decimals up to the 1024 maps' longest paths, 5 decimals up to 1,400.
            for (decimals, up_to) in [(8, 2100), (5, 990)] {
                let most = q(length, decimals).tolerance(n);
                if n <= up_to {
                    assert!(2.0 * most < gap, "{decimals} decimals, length {length:.1}: 2 x {most:e}, gap {gap:e}");
                }
            }
            if n == 408 {
                assert!((gap - 8.7e-4).abs() < 1e-5, "near 577: {gap:e}");
            }
            if n == 990 {
                assert!((gap - 3.6e-4).abs() < 1e-5, "near 1,400: {gap:e}");
            }
        }
    }

    #[test]
    fn two_decimals_cannot_pin_a_long_path_down() {
        // A winding path of 300 + 200 sqrt 2 = 582.842712... to a goal 10 cells
        // away; 2 decimals leave a 0.005 window, wider than the gap there.
        // (A goal 500 by 200 cells away would pin it: no other length of that
        // size covers the offset.)
        let len = 300.0 + 200.0 * std::f64::consts::SQRT_2;
        let file = |len: String| parse_scen(&format!("0\tm.map\t900\t900\t0\t0\t10\t0\t{len}\n")).unwrap();
        let (two, eight) = (file(format!("{len:.2}")), file(format!("{len:.8}")));
        let ours = Steps { straight: 300, diagonal: 200 };
        let within = two[0].lengths_within();
        assert!(within.len() > 1 && within.contains(&ours), "{within:?}");
        assert_eq!(eight[0].lengths_within(), [ours]);
    }
}
