//! Blobs of unknown obstacles: picking (8-connected, unknown cells only),
//! dragging by whole cells (conserved on the map, absorbed by known walls,
//! stopped at the edge), one undo step per drag, bad input.

use avi_playground::edit::blob::{blob_cells, bounds, cell_list, unknown_cells, BlobDrag};
use avi_playground::edit::editor::{Editor, Layer};
use avi_playground::formats::presets;
use glam::DVec2;

fn editor() -> Editor {
    Editor::new(presets::load("paper-sim1").unwrap())
}

/// The unknown (red) cells of the editor's scene, in scan order.
fn red(ed: &Editor) -> Vec<(i64, i64)> {
    cell_list(&unknown_cells(ed.scenario()))
}

fn centre(ed: &Editor, gx: i64, gy: i64) -> DVec2 {
    ed.scenario().known.cell_center(gx, gy)
}

fn pick(ed: &Editor, gx: i64, gy: i64) -> Option<BlobDrag> {
    let c = centre(ed, gx, gy);
    ed.pick_blob(c.x, c.y).unwrap()
}

/// The paper box [3.8, 3.0, 4.2, 3.45] at 5 cm: cells x 76..=83, y 60..=68.
fn paper_box() -> Vec<(i64, i64)> {
    (60..=68).flat_map(|y| (76..=83).map(move |x| (x, y))).collect()
}

fn shifted(cells: &[(i64, i64)], dx: i64, dy: i64) -> Vec<(i64, i64)> {
    cells.iter().map(|&(x, y)| (x + dx, y + dy)).collect()
}

#[test]
fn the_paper_box_is_one_blob_of_72_cells() {
    let ed = editor();
    assert_eq!(red(&ed), paper_box());
    let b = pick(&ed, 80, 64).expect("a blob under the box");
    assert_eq!(b.cells(), paper_box().as_slice());
    assert_eq!(b.offset(), (0, 0));
}

#[test]
fn blobs_are_8_connected_and_stop_at_free_and_known_cells() {
    let mut ed = editor();
    for (x, y) in [(20, 20), (21, 21), (22, 22), (24, 22), (30, 30), (31, 30), (33, 30)] {
        let c = centre(&ed, x, y);
        ed.paint(Layer::Unknown, c.x, c.y, 0.0, true).unwrap();
    }
    // A known wall on (32, 30) between two unknown cells.
    let c = centre(&ed, 32, 30);
    ed.paint(Layer::Known, c.x, c.y, 0.0, true).unwrap();
    let u = unknown_cells(ed.scenario());
    // Diagonal neighbours join; a free cell between (22, 22) and (24, 22) parts them.
    assert_eq!(blob_cells(&u, 21, 21), vec![(20, 20), (21, 21), (22, 22)]);
    assert_eq!(blob_cells(&u, 24, 22), vec![(24, 22)]);
    // A known wall parts blobs too, and is never part of one.
    assert_eq!(blob_cells(&u, 30, 30), vec![(30, 30), (31, 30)]);
    assert_eq!(blob_cells(&u, 33, 30), vec![(33, 30)]);
    assert!(blob_cells(&u, 32, 30).is_empty());
}

#[test]
fn an_unknown_box_over_a_known_wall_leaves_the_wall_out() {
    // The known wall column x = 108..=111 (rows 74..) cut by a box across it.
    let mut sc = presets::load("paper-sim1").unwrap();
    sc.file.unknown_obstacles.push(avi_playground::formats::scenario::UnknownObstacle { bbox: [5.3, 4.0, 5.7, 4.1] });
    let ed = Editor::new(sc);
    let k = &ed.scenario().known;
    assert!(k.blocked(108, 80) && k.blocked(111, 80) && !k.blocked(107, 80) && !k.blocked(112, 80));
    let b = pick(&ed, 106, 80).expect("the left half");
    assert_eq!(b.cells(), &[(106, 80), (107, 80), (106, 81), (107, 81)]);
    let b = pick(&ed, 112, 80).expect("the right half");
    assert_eq!(b.cells(), &[(112, 80), (113, 80), (112, 81), (113, 81)]);
}

#[test]
fn moving_conserves_the_cells_and_undo_redo_restore_exactly() {
    let mut ed = editor();
    let before = ed.scenario().clone();
    let (known, map_version) = (before.known.clone(), ed.map_version());
    let mut b = pick(&ed, 76, 60).unwrap();
    assert!(ed.move_blob(&mut b, 10, -5).unwrap());
    assert_eq!(b.offset(), (10, -5));
    assert_eq!(red(&ed), shifted(&paper_box(), 10, -5));
    assert_eq!(ed.scenario().known, known, "known walls untouched");
    assert!(ed.map_version() > map_version, "the map image rebuilds");
    assert!(!ed.move_blob(&mut b, 10, -5).unwrap(), "already there: no edit");
    assert_eq!(ed.undo_len(), 1);
    let after = ed.scenario().clone();
    assert!(ed.undo());
    assert_eq!(ed.scenario(), &before);
    assert!(ed.redo());
    assert_eq!(ed.scenario(), &after);
}

#[test]
fn a_drag_is_one_undo_step_and_passes_over_other_blobs() {
    let mut ed = editor();
    // A second blob at (90..=91, 64) for the box to pass over.
    for x in [90, 91] {
        let c = centre(&ed, x, 64);
        ed.paint(Layer::Unknown, c.x, c.y, 0.0, true).unwrap();
    }
    let before = ed.scenario().clone();
    let undo = ed.undo_len();
    let mut b = pick(&ed, 80, 64).unwrap();
    assert_eq!(b.cells().len(), 72, "the two cells are apart from the box");
    ed.begin_stroke();
    for dx in 1..=12 {
        ed.move_blob(&mut b, dx, 0).unwrap();
    }
    // Over the other blob (the box covers x 86..=93 at dx 10) the cells merge...
    ed.move_blob(&mut b, 10, 0).unwrap();
    assert_eq!(red(&ed).len(), 72);
    // ... and when the box moves on, the other blob is back whole.
    ed.move_blob(&mut b, 20, 0).unwrap();
    ed.end_stroke();
    let mut want = shifted(&paper_box(), 20, 0);
    want.extend([(90, 64), (91, 64)]);
    want.sort_by_key(|&(x, y)| (y, x));
    assert_eq!(red(&ed), want);
    assert_eq!(ed.undo_len(), undo + 1, "the whole drag is one undo step");
    assert!(ed.undo());
    assert_eq!(ed.scenario(), &before);
}

#[test]
fn cells_landing_on_known_walls_are_absorbed() {
    let mut ed = editor();
    let known = ed.scenario().known.clone();
    let mut b = pick(&ed, 80, 64).unwrap();
    // dx = 30: the box covers x 106..=113, over the wall column x 108..=111 in rows 74.. (dy = 14: rows 74..=82).
    ed.move_blob(&mut b, 30, 14).unwrap();
    let on_wall = shifted(&paper_box(), 30, 14).into_iter().filter(|&(x, y)| known.blocked(x, y)).count();
    assert_eq!(on_wall, 36, "4 wall columns x 9 rows");
    assert_eq!(red(&ed).len(), 72 - on_wall);
    assert_eq!(ed.scenario().known, known, "the known wall stays");
}

#[test]
fn a_blob_stops_at_the_map_edge() {
    let mut ed = editor();
    let w = ed.scenario().known.width() as i64;
    let mut b = pick(&ed, 80, 64).unwrap();
    ed.move_blob(&mut b, 1000, -1000).unwrap();
    assert_eq!(b.offset(), (w - 1 - 83, -60), "the bounding box stays on the map");
    // The border wall (column w - 1, row 0) absorbs what lands on it; nothing goes off the map.
    let kept = shifted(&paper_box(), w - 1 - 83, -60);
    let k = &ed.scenario().known;
    let want: Vec<_> = kept.into_iter().filter(|&(x, y)| !k.blocked(x, y)).collect();
    assert_eq!(want.len(), 7 * 8, "8 x 9 less the border column and row");
    assert_eq!(red(&ed), want);
}

#[test]
fn picking_a_free_cell_or_a_wall_picks_nothing_and_off_the_map_is_an_error() {
    let ed = editor();
    assert!(pick(&ed, 20, 20).is_none(), "free cell");
    assert!(pick(&ed, 0, 0).is_none(), "border wall");
    assert!(pick(&ed, 109, 80).is_none(), "inner wall");
    for (x, y) in [(-0.5, 1.0), (1.0, 100.0), (f64::NAN, 1.0), (1.0, f64::INFINITY)] {
        let e = ed.pick_blob(x, y).unwrap_err();
        assert!(e.contains("off the map"), "{e}");
    }
    let u = unknown_cells(ed.scenario());
    assert!(blob_cells(&u, -1, 5).is_empty() && blob_cells(&u, 5, 10_000).is_empty());
}

#[test]
fn bounds_of_cells() {
    assert_eq!(bounds(&[]), None);
    assert_eq!(bounds(&[(3, 4)]), Some(((3, 4), (3, 4))));
    assert_eq!(bounds(&[(3, 4), (-1, 9), (5, 2)]), Some(((-1, 2), (5, 9))));
}

#[test]
fn a_blob_wider_than_the_map_does_not_move_and_does_not_panic() {
    let b = pick(&editor(), 80, 64).unwrap();
    // The paper box spans cells 76..=83 x 60..=68 (8 x 9): on a 5 x 5 map (after an undo
    // shrank it) it cannot fit; on a 50 x 50 map it is moved onto the map; on a big one, as asked.
    assert_eq!(b.clamp(5, -3, 5, 5), (0, 0));
    assert_eq!(b.clamp(5, -3, 50, 50), (49 - 83, 49 - 68));
    assert_eq!(b.clamp(5, -3, 200, 200), (5, -3));
}
