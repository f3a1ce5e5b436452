//! Brush geometry: the cells a round brush covers, and how unknown-obstacle
//! boxes gain and lose cells (merged runs in, boxes split out), plus the
//! 1 mm snapping every edited position goes through.

use crate::formats::scenario::{Scenario, UnknownObstacle};
use crate::sim::grid::Grid;
use glam::DVec2;

/// Rounds metres to 1 mm (and radians to 1 mrad).
pub fn snap(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The cells of a brush disc of radius `r` cells centred on the cell under (x, y), clipped to the map.
pub fn brush_cells(g: &Grid, x: f64, y: f64, r: f64) -> Vec<(i64, i64)> {
    let p = DVec2::new(x, y);
    if !p.is_finite() || !g.contains(p) {
        return Vec::new();
    }
    let (cx, cy) = g.cell_of(p);
    let r = r.max(0.0);
    let ri = r.floor() as i64;
    let mut out = Vec::new();
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            if ((dx * dx + dy * dy) as f64) <= r * r + 1e-9 && g.contains_cell(cx + dx, cy + dy) {
                out.push((cx + dx, cy + dy));
            }
        }
    }
    out
}

pub(crate) fn covered(obs: &[UnknownObstacle], p: DVec2) -> bool {
    obs.iter().any(|o| p.x > o.bbox[0] && p.x < o.bbox[2] && p.y > o.bbox[1] && p.y < o.bbox[3])
}

/// The box of one cell, exactly on its edges (not snapped: on an origin that
/// is not a whole millimetre a snapped edge would reach into the next cell).
fn cell_box(g: &Grid, gx: i64, gy: i64) -> [f64; 4] {
    let (o, r) = (g.origin(), g.resolution());
    [o.x + gx as f64 * r, o.y + gy as f64 * r, o.x + (gx + 1) as f64 * r, o.y + (gy + 1) as f64 * r]
}

/// Adds the uncovered cells as boxes, merging horizontal runs of a row.
pub(crate) fn add_unknown_cells(s: &mut Scenario, cells: &[(i64, i64)]) {
    let g = &s.known;
    let mut todo: Vec<(i64, i64)> =
        cells.iter().copied().filter(|&(gx, gy)| !covered(&s.file.unknown_obstacles, g.cell_center(gx, gy))).collect();
    todo.sort_by_key(|&(gx, gy)| (gy, gx));
    let mut i = 0;
    while i < todo.len() {
        let (x0, y) = todo[i];
        let mut x1 = x0;
        while i + 1 < todo.len() && todo[i + 1] == (x1 + 1, y) {
            x1 += 1;
            i += 1;
        }
        let a = cell_box(g, x0, y);
        let b = cell_box(g, x1, y);
        s.file.unknown_obstacles.push(UnknownObstacle { bbox: [a[0], a[1], b[2], b[3]] });
        i += 1;
    }
}

/// Cuts each cell out of the boxes that cover it (a box splits into up to four).
pub(crate) fn remove_unknown_cells(s: &mut Scenario, cells: &[(i64, i64)]) {
    for &(gx, gy) in cells {
        let c = cell_box(&s.known, gx, gy);
        let mut next = Vec::with_capacity(s.file.unknown_obstacles.len() + 3);
        for o in &s.file.unknown_obstacles {
            let b = o.bbox;
            let overlaps = b[0] < c[2] && c[0] < b[2] && b[1] < c[3] && c[1] < b[3];
            if !overlaps {
                next.push(o.clone());
                continue;
            }
            let mut push = |bb: [f64; 4]| {
                if bb[0] < bb[2] && bb[1] < bb[3] {
                    next.push(UnknownObstacle { bbox: bb });
                }
            };
            push([b[0], b[1], b[2], c[1]]); // below the cell
            push([b[0], c[3], b[2], b[3]]); // above
            push([b[0], c[1].max(b[1]), c[0], c[3].min(b[3])]); // left
            push([c[2], c[1].max(b[1]), b[2], c[3].min(b[3])]); // right
        }
        s.file.unknown_obstacles = next;
    }
}
