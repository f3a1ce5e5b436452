//! Blobs of unknown obstacles: the 8-connected cells that are blocked in the
//! true map but not in the known map (drawn red), picked under the pointer and
//! dragged by whole cells as one piece.

use super::brush::{add_unknown_cells, remove_unknown_cells};
use crate::formats::scenario::{Scenario, UnknownObstacle};
use crate::sim::grid::Grid;
use glam::DVec2;

/// The cells of the map that only the unknown obstacles block (the red
/// cells): covered by a box as the true map rasterises it
/// ([`Grid::fill_box`]) and free in the known map.
pub fn unknown_cells(sc: &Scenario) -> Grid {
    let g = &sc.known;
    let all = || (0..g.height() as i64).flat_map(|gy| (0..g.width() as i64).map(move |gx| (gx, gy)));
    let mut truth = g.clone();
    all().for_each(|(gx, gy)| {
        truth.set(gx, gy, false);
    });
    for o in &sc.file.unknown_obstacles {
        let b = o.bbox;
        truth.fill_box(b[0], b[1], b[2], b[3]);
    }
    all().filter(|&(gx, gy)| g.blocked(gx, gy)).for_each(|(gx, gy)| {
        truth.set(gx, gy, false);
    });
    truth
}

/// The blob of unknown cells 8-connected to cell (gx, gy), in scan order;
/// empty when that cell is not an unknown cell (free, a known wall or off the map).
pub fn blob_cells(unknown: &Grid, gx: i64, gy: i64) -> Vec<(i64, i64)> {
    if !unknown.contains_cell(gx, gy) || !unknown.blocked(gx, gy) {
        return Vec::new();
    }
    let w = unknown.width();
    let mut seen = vec![false; w * unknown.height()];
    let at = |x: i64, y: i64| y as usize * w + x as usize;
    seen[at(gx, gy)] = true;
    let mut out = vec![(gx, gy)];
    let mut k = 0;
    while k < out.len() {
        let (x, y) = out[k];
        k += 1;
        for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
            let (nx, ny) = (x + dx, y + dy);
            if unknown.contains_cell(nx, ny) && unknown.blocked(nx, ny) && !seen[at(nx, ny)] {
                seen[at(nx, ny)] = true;
                out.push((nx, ny));
            }
        }
    }
    out.sort_by_key(|&(x, y)| (y, x));
    out
}

/// The lowest and highest column and row of `cells`; `None` when there are none.
pub fn bounds(cells: &[(i64, i64)]) -> Option<((i64, i64), (i64, i64))> {
    let (&first, rest) = cells.split_first()?;
    Some(rest.iter().fold((first, first), |(lo, hi), &(x, y)| ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)))))
}

/// The unknown cells of `unknown` (see [`unknown_cells`]), in scan order.
pub fn cell_list(unknown: &Grid) -> Vec<(i64, i64)> {
    let (w, h) = (unknown.width() as i64, unknown.height() as i64);
    (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| unknown.blocked(x, y)).collect()
}

/// A blob picked for a drag: its cells where it was picked, the unknown
/// obstacles without it, and how far it has been moved (cells).
#[derive(Clone, Debug, PartialEq)]
pub struct BlobDrag {
    cells: Vec<(i64, i64)>,
    rest: Vec<UnknownObstacle>,
    lo: (i64, i64),
    hi: (i64, i64),
    offset: (i64, i64),
}

impl BlobDrag {
    /// Picks the blob under world point (x, y) of `sc`: `None` on a free cell
    /// or a known wall; an error off the map.
    pub fn pick(sc: &Scenario, x: f64, y: f64) -> Result<Option<BlobDrag>, String> {
        let p = DVec2::new(x, y);
        if !sc.known.contains(p) {
            return Err(format!("blob: ({x:.2}, {y:.2}) is off the map"));
        }
        let (gx, gy) = sc.known.cell_of(p);
        let cells = blob_cells(&unknown_cells(sc), gx, gy);
        if cells.is_empty() {
            return Ok(None);
        }
        let mut rest = sc.clone();
        remove_unknown_cells(&mut rest, &cells);
        let Some((lo, hi)) = bounds(&cells) else { return Ok(None) };
        Ok(Some(BlobDrag { cells, rest: rest.file.unknown_obstacles, lo, hi, offset: (0, 0) }))
    }

    /// The blob's cells where it was picked, in scan order.
    pub fn cells(&self) -> &[(i64, i64)] {
        &self.cells
    }

    /// How far the blob has been moved from where it was picked, cells.
    pub fn offset(&self) -> (i64, i64) {
        self.offset
    }

    /// The offset (dx, dy) cut so that the blob's bounding box stays on a
    /// `width` x `height` map: a blob stops at the map's edge.
    /// A blob wider than the map (after an undo shrank it) does not move.
    pub fn clamp(&self, dx: i64, dy: i64, width: usize, height: usize) -> (i64, i64) {
        let (w, h) = (width as i64, height as i64);
        let cut = |d: i64, lo: i64, hi: i64| if lo > hi { 0 } else { d.clamp(lo, hi) };
        (cut(dx, -self.lo.0, w - 1 - self.hi.0), cut(dy, -self.lo.1, h - 1 - self.hi.1))
    }

    /// Sets `s`'s unknown obstacles to the others plus the blob moved by
    /// `offset`; a moved cell that lands on a known wall is absorbed by it.
    pub(crate) fn place(&self, s: &mut Scenario, offset: (i64, i64)) {
        let moved: Vec<(i64, i64)> = self
            .cells
            .iter()
            .map(|&(x, y)| (x + offset.0, y + offset.1))
            .filter(|&(x, y)| s.known.contains_cell(x, y) && !s.known.blocked(x, y))
            .collect();
        s.file.unknown_obstacles = self.rest.clone();
        add_unknown_cells(s, &moved);
    }

    /// Records that the blob now sits at `offset`.
    pub(crate) fn moved_to(&mut self, offset: (i64, i64)) {
        self.offset = offset;
    }
}
