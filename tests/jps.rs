//! Jump Point Search: the same path costs as A* (itself checked against
//! Dijkstra in tests/planner.rs) on random grids of every density and of
//! widths either side of the bit grid's 64-cell words, on mazes, and on every
//! query of the Moving AI maps arena, den312d and den520d (where both also
//! match the published optima), with paths that are valid moves, and on the
//! first 50 of the bench's drawn queries of maze512-2-0; JPS+ (the
//! jumps read from a precomputed table) plans the very same cells as the
//! scans everywhere; and the world plans paths of the same lengths with
//! either planner.
mod common;

use avi_playground::formats::movingai::{parse_map, parse_scen, Steps, Verdict};
use avi_playground::sim::astar::{octile, AStar};
use avi_playground::sim::grid::{BitGrid, Grid};
use avi_playground::sim::jps::Jps;
use avi_playground::sim::params::PlannerKind;
use avi_playground::sim::rng::Rng;
use avi_playground::sim::world::{plan_path, Planner, World};
use glam::DVec2;

/// Checks that `cells` is a path of legal moves on `g` whose length is `cost`.
fn assert_valid(g: &Grid, cells: &[(i64, i64)], cost: f64) {
    let mut len = 0.0;
    for w in cells.windows(2) {
        let ((x, y), (nx, ny)) = (w[0], w[1]);
        let (dx, dy) = (nx - x, ny - y);
        assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0), "not a single step: {w:?}");
        assert!(!g.blocked(nx, ny), "through a wall at {:?}", (nx, ny));
        if dx != 0 && dy != 0 {
            assert!(!g.blocked(x + dx, y) && !g.blocked(x, y + dy), "corner cut at {w:?}");
            len += std::f64::consts::SQRT_2;
        } else {
            len += 1.0;
        }
    }
    assert!((len - cost).abs() < 1e-9, "the cells add up to {len}, the plan says {cost}");
}

fn random_grid(rng: &mut Rng, w: usize, h: usize, density: f64) -> Grid {
    let mut g = Grid::new(w, h, 1.0, DVec2::ZERO).unwrap();
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            g.set(x, y, rng.uniform() < density);
        }
    }
    g
}

fn compare(g: &Grid, queries: usize, rng: &mut Rng, a: &mut AStar, j: &mut Jps) {
    let (w, h) = (g.width() as f64, g.height() as f64);
    let bits = BitGrid::new(g);
    let plus = BitGrid::new(g).with_jumps();
    for _ in 0..queries {
        let s = ((rng.uniform() * w) as i64, (rng.uniform() * h) as i64);
        let t = ((rng.uniform() * w) as i64, (rng.uniform() * h) as i64);
        let scanned = j.plan(&bits, s, t);
        assert_eq!(j.plan(&plus, s, t), scanned, "{s:?} -> {t:?}: JPS+ plans other cells than the scans");
        match (a.plan(g, s, t), scanned) {
            (Ok(pa), Ok(pj)) => {
                assert!((pa.cost - pj.cost).abs() < 1e-9, "{s:?} -> {t:?}: A* {} JPS {}", pa.cost, pj.cost);
                assert_eq!((pj.cells.first(), pj.cells.last()), (Some(&s), Some(&t)));
                assert_valid(g, &pj.cells, pj.cost);
            }
            (ea, ej) => assert_eq!(ea.map(|p| p.cost).err(), ej.map(|p| p.cost).err(), "{s:?} -> {t:?}"),
        }
    }
}

#[test]
fn the_same_costs_as_a_star_on_random_grids() {
    let mut rng = Rng::new(11);
    let (mut a, mut j) = (AStar::new(), Jps::new());
    for &density in &[0.0, 0.05, 0.15, 0.25, 0.35, 0.45] {
        for &(w, h) in &[(1, 1), (1, 9), (9, 1), (17, 13), (40, 31)] {
            let g = random_grid(&mut rng, w, h, density);
            compare(&g, 40, &mut rng, &mut a, &mut j);
        }
    }
}

#[test]
fn the_same_costs_as_a_star_across_word_boundaries() {
    // Lines of w + 2 bits: 62 and 63 cells fill one word exactly or spill
    // into a second, 126 to 128 two; tall grids do the same to the columns.
    let mut rng = Rng::new(23);
    let (mut a, mut j) = (AStar::new(), Jps::new());
    for &density in &[0.0, 0.1, 0.3] {
        for &(w, h) in &[(62, 20), (63, 21), (64, 9), (126, 30), (127, 5), (128, 33), (20, 127), (9, 190), (200, 150)] {
            let g = random_grid(&mut rng, w, h, density);
            compare(&g, 60, &mut rng, &mut a, &mut j);
        }
    }
}

#[test]
fn the_same_costs_as_a_star_in_rooms_and_mazes() {
    let mut rng = Rng::new(5);
    let (mut a, mut j) = (AStar::new(), Jps::new());
    // Rooms: walls every 8 cells with doors.
    let mut rooms = Grid::new(64, 48, 1.0, DVec2::ZERO).unwrap();
    for y in 0..48 {
        for x in 0..64 {
            let wall = (x % 8 == 0 && y % 8 != 4) || (y % 8 == 0 && x % 8 != 4);
            rooms.set(x, y, wall);
        }
    }
    compare(&rooms, 200, &mut rng, &mut a, &mut j);
    // A maze of one-cell corridors, carved by a seeded depth-first walk.
    let (cw, ch) = (20i64, 15i64);
    let mut maze = Grid::new((2 * cw + 1) as usize, (2 * ch + 1) as usize, 1.0, DVec2::ZERO).unwrap();
    for y in 0..2 * ch + 1 {
        for x in 0..2 * cw + 1 {
            maze.set(x, y, true);
        }
    }
    let mut seen = vec![false; (cw * ch) as usize];
    let mut stack = vec![(0i64, 0i64)];
    seen[0] = true;
    maze.set(1, 1, false);
    while let Some(&(x, y)) = stack.last() {
        let next: Vec<(i64, i64)> = [(1, 0), (-1, 0), (0, 1), (0, -1)]
            .iter()
            .map(|&(dx, dy)| (x + dx, y + dy))
            .filter(|&(nx, ny)| nx >= 0 && ny >= 0 && nx < cw && ny < ch && !seen[(ny * cw + nx) as usize])
            .collect();
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[(rng.uniform() * next.len() as f64) as usize];
        seen[(ny * cw + nx) as usize] = true;
        maze.set(2 * nx + 1, 2 * ny + 1, false);
        maze.set(x + nx + 1, y + ny + 1, false);
        stack.push((nx, ny));
    }
    compare(&maze, 200, &mut rng, &mut a, &mut j);
}

#[test]
fn every_moving_ai_query_has_a_stars_cost_and_the_published_optimum() {
    let dir = common::repo("tests/data/movingai");
    for name in ["arena", "den312d", "den520d", "Paris_1_256", "random512-20-0", "maze512-2-5"] {
        let text = |f: String| std::fs::read_to_string(dir.join(f)).unwrap();
        let grid = parse_map(&text(format!("{name}.map")), 1.0, DVec2::ZERO).unwrap();
        let queries = parse_scen(&text(format!("{name}.map.scen"))).unwrap();
        assert!(queries.len() >= 160, "{name}: {} queries", queries.len());
        let h = grid.height() as i64;
        let (mut a, mut j, bits) = (AStar::new(), Jps::new(), BitGrid::new(&grid));
        let plus = BitGrid::new(&grid).with_jumps();
        // The 512 x 512 maps' A* is slow in a debug build: every 10th query there
        // (`avi scen` and tests/scen.rs run JPS on all of Paris's).
        let every = if grid.width() >= 512 { 10 } else { 1 };
        for q in queries.iter().step_by(every) {
            let (s, t) = ((q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1));
            let (pa, pj) = (a.plan(&grid, s, t).unwrap(), j.plan(&bits, s, t).unwrap());
            assert_eq!(j.plan(&plus, s, t).as_ref(), Ok(&pj), "{name} {q:?}: JPS+ plans other cells than the scans");
            assert!((pa.cost - pj.cost).abs() < 1e-9, "{name} {q:?}: A* {} JPS {}", pa.cost, pj.cost);
            // Judged on its exact step counts, with the tolerance of the
            // print and the generator's shortened sqrt 2 (formats::movingai).
            let steps = Steps::of_cells(&pj.cells);
            assert!((steps.length() - pj.cost).abs() < 1e-9, "{name} {q:?}: the cells' steps give the cost");
            assert_eq!(q.judge(steps), Verdict::Optimal, "{name} {q:?}: got {steps:?}, {}", pj.cost);
            assert_eq!(q.lengths_within(), [steps], "{name} {q:?}: the printed length allows one octile length");
            assert_eq!((pj.cells.first(), pj.cells.last()), (Some(&s), Some(&t)));
            assert_valid(&grid, &pj.cells, pj.cost);
        }
    }
}

#[test]
fn the_drawn_maze512_2_0_queries_have_a_stars_cost() {
    let path = common::repo("tests/data/movingai/maze512-2-0.map");
    let grid = parse_map(&std::fs::read_to_string(&path).unwrap(), 1.0, DVec2::ZERO).unwrap();
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let (mut a, mut j, bits) = (AStar::new(), Jps::new(), BitGrid::new(&grid));
    let plus = BitGrid::new(&grid).with_jumps();
    // The bench's draw (seed 2020, free cells more than 300 apart); the map is
    // one component, so every query has a path.
    let mut rng = Rng::new(2020);
    let mut done = 0;
    while done < 50 {
        let mut cell = || ((rng.uniform() * w) as i64, (rng.uniform() * h) as i64);
        let (s, t) = (cell(), cell());
        if grid.blocked(s.0, s.1) || grid.blocked(t.0, t.1) || octile(t.0 - s.0, t.1 - s.1) <= 300.0 {
            continue;
        }
        let (pa, pj) = (a.plan(&grid, s, t).unwrap(), j.plan(&bits, s, t).unwrap());
        assert_eq!(j.plan(&plus, s, t).as_ref(), Ok(&pj), "{s:?} -> {t:?}: JPS+ plans other cells than the scans");
        assert!((pa.cost - pj.cost).abs() < 1e-9, "{s:?} -> {t:?}: A* {} JPS {}", pa.cost, pj.cost);
        assert_eq!((pj.cells.first(), pj.cells.last()), (Some(&s), Some(&t)));
        assert_valid(&grid, &pj.cells, pj.cost);
        done += 1;
    }
}

#[test]
fn the_world_plans_with_the_planner_its_parameters_name() {
    for name in ["paper-sim1", "paper-multi", "u-trap", "corridor", "circle-swap-16", "arena"] {
        let mut sc = common::preset(name);
        for kind in [PlannerKind::Astar, PlannerKind::Jps] {
            sc.file.params.planner = kind;
            let w = World::new(&sc.world_spec());
            assert!(w.plan_errors().is_empty(), "{name} {kind:?}: {:?}", w.plan_errors());
            let map = w.inflated();
            let bits = BitGrid::new(map);
            let (mut a, mut j, mut planner) = (AStar::new(), Jps::new(), Planner::new());
            for r in &w.robots {
                let (start, goal) = (r.start.position, r.goal);
                let own = plan_path(&mut planner, kind, (map, &bits), start, goal).unwrap();
                assert_eq!(r.planned.as_ref(), Some(&own), "{name} {kind:?}: not this planner's path");
                let (s, t) = (map.cell_of(start), map.cell_of(goal));
                let (ca, cj) = (a.plan(map, s, t).unwrap().cost, j.plan(&bits, s, t).unwrap().cost);
                assert!((ca - cj).abs() < 1e-9, "{name}: A* {ca} JPS {cj}");
            }
        }
    }
}

#[test]
fn an_edit_of_the_known_map_replans_on_a_fresh_jump_table() {
    // A block painted on the middle of the first robot's path: the world
    // rebuilt after the edit must plan round it, as the scans do on the new
    // map (a stale JPS+ table would jump through it).
    let mut spec = common::preset("corridor").world_spec();
    spec.params.planner = PlannerKind::Jps;
    let first = World::new(&spec);
    let path = first.robots[0].planned.as_ref().unwrap();
    let mid = path.point_at(path.length() / 2.0);
    let mut edited = spec.clone();
    edited.known.fill_box(mid.x - 0.1, mid.y - 0.1, mid.x + 0.1, mid.y + 0.1);
    let again = World::rebuilt(&edited, &first);
    let map = again.inflated();
    let (bits, mut planner) = (BitGrid::new(map), Planner::new());
    for r in &again.robots {
        let own = plan_path(&mut planner, PlannerKind::Jps, (map, &bits), r.start.position, r.goal).ok();
        assert_eq!(r.planned, own, "not the scans' path on the edited map");
    }
    let moved = again.robots[0].planned.as_ref().expect("a way round the block");
    assert_ne!(Some(moved), first.robots[0].planned.as_ref(), "the edit moved no path: the test shows nothing");
}
