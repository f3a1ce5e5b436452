//! A* (model.md §4): hand cases, optimality against Dijkstra, and the Moving AI benchmark.
mod common;

use avi_playground::formats::movingai::parse_scen;
use avi_playground::sim::astar::{astar, octile, AStar, PlanError};
use avi_playground::sim::grid::Grid;
use avi_playground::sim::rng::Rng;
use glam::DVec2;

fn g(rows: &[&str]) -> Grid {
    Grid::from_rows(rows, 1.0, DVec2::ZERO).unwrap()
}

#[test]
fn one_cell_grid_plans_to_itself() {
    let p = astar(&g(&["."]), (0, 0), (0, 0)).unwrap();
    assert_eq!(p.cells, vec![(0, 0)]);
    assert_eq!(p.cost, 0.0);
}

#[test]
fn open_grid_cost_is_octile_distance() {
    let grid = Grid::new(30, 20, 1.0, DVec2::ZERO).unwrap();
    for (s, t) in [((0, 0), (29, 19)), ((5, 3), (5, 17)), ((29, 0), (0, 7))] {
        let p = astar(&grid, s, t).unwrap();
        assert!((p.cost - octile(t.0 - s.0, t.1 - s.1)).abs() < 1e-9);
        assert_eq!(p.cells.first(), Some(&s));
        assert_eq!(p.cells.last(), Some(&t));
    }
}

#[test]
fn no_corner_cutting() {
    // Bottom row "#." and top row ".#": the diagonal between the free cells cuts two corners.
    let grid = g(&[".#", "#."]);
    assert_eq!(astar(&grid, (0, 1), (1, 0)), Err(PlanError::NoPath));
    let grid = g(&["..", "#."]);
    let p = astar(&grid, (0, 1), (1, 0)).unwrap();
    assert!((p.cost - 2.0).abs() < 1e-12, "must go round the corner: {}", p.cost);
}

#[test]
fn clear_errors_for_blocked_off_map_and_no_path() {
    let grid = g(&["..#..", "..#..", "..#.."]);
    assert_eq!(astar(&grid, (2, 0), (4, 0)), Err(PlanError::StartBlocked));
    assert_eq!(astar(&grid, (0, 0), (2, 1)), Err(PlanError::GoalBlocked));
    assert_eq!(astar(&grid, (-1, 0), (4, 0)), Err(PlanError::StartOffMap));
    assert_eq!(astar(&grid, (0, 0), (5, 0)), Err(PlanError::GoalOffMap));
    assert_eq!(astar(&grid, (0, 0), (4, 0)), Err(PlanError::NoPath));
}

#[test]
fn paths_are_connected_and_avoid_walls() {
    let mut rng = Rng::new(11);
    let mut grid = Grid::new(40, 40, 1.0, DVec2::ZERO).unwrap();
    for y in 0..40 {
        for x in 0..40 {
            grid.set(x, y, rng.uniform() < 0.25);
        }
    }
    grid.set(0, 0, false);
    grid.set(39, 39, false);
    if let Ok(p) = astar(&grid, (0, 0), (39, 39)) {
        for w in p.cells.windows(2) {
            let (a, b) = (w[0], w[1]);
            assert!((a.0 - b.0).abs() <= 1 && (a.1 - b.1).abs() <= 1 && a != b);
            assert!(!grid.blocked(b.0, b.1));
            if a.0 != b.0 && a.1 != b.1 {
                assert!(!grid.blocked(b.0, a.1) && !grid.blocked(a.0, b.1), "corner cut at {a:?}->{b:?}");
            }
        }
    }
}

#[test]
fn optimal_on_random_grids() {
    let mut rng = Rng::new(3);
    let mut a = AStar::new();
    for case in 0..30 {
        let mut grid = Grid::new(17, 13, 1.0, DVec2::ZERO).unwrap();
        for y in 0..13 {
            for x in 0..17 {
                grid.set(x, y, rng.uniform() < 0.3);
            }
        }
        let s = ((rng.uniform() * 17.0) as i64, (rng.uniform() * 13.0) as i64);
        let t = ((rng.uniform() * 17.0) as i64, (rng.uniform() * 13.0) as i64);
        grid.set(s.0, s.1, false);
        grid.set(t.0, t.1, false);
        let got = a.plan(&grid, s, t).ok().map(|p| p.cost);
        let want = common::dijkstra(&grid, s, t);
        match (got, want) {
            (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "case {case}: {x} vs {y}"),
            (None, None) => {}
            other => panic!("case {case}: {other:?}"),
        }
    }
}

#[test]
fn moving_ai_arena_matches_published_optima() {
    let dir = common::repo("tests/data/movingai");
    let map = std::fs::read_to_string(dir.join("arena.map")).unwrap();
    let scen = std::fs::read_to_string(dir.join("arena.map.scen")).unwrap();
    let grid = avi_playground::formats::movingai::parse_map(&map, 1.0, DVec2::ZERO).unwrap();
    let queries = parse_scen(&scen).unwrap();
    assert!(queries.len() > 100);
    let h = grid.height() as i64;
    let mut a = AStar::new();
    for q in &queries {
        let p = a.plan(&grid, (q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1)).unwrap();
        assert!((p.cost - q.optimal).abs() <= 1e-4, "{q:?}: got {}", p.cost);
    }
}

#[test]
fn inflation_keeps_the_footprint_off_walls() {
    let rows = common::room(40, 20);
    let grid = Grid::from_rows(&rows, 0.05, DVec2::ZERO).unwrap();
    let inf = grid.inflate(0.155);
    // Border cells and the cells whose centres lie within 0.155 m + half a cell of it are blocked.
    for gy in 0..20 {
        assert!(inf.blocked(3, gy), "x = 0.175 m is within 0.155 m of the wall face at 0.05 m");
        if (4..16).contains(&gy) {
            assert!(!inf.blocked(4, gy), "x = 0.225 m clears it");
        }
    }
}

#[test]
fn regression_the_map_edge_is_inflated_like_a_wall() {
    // Without a '#' border the plan ran along the edge row, where the LiDAR
    // (which sees off-map as blocked) then held the robot.
    let grid = Grid::new(40, 20, 0.05, DVec2::ZERO).unwrap();
    let inf = grid.inflate(0.155);
    for gx in 0..40 {
        assert!(inf.blocked(gx, 0) && inf.blocked(gx, 2), "cell centres within 0.18 m of the edge");
    }
    assert!(!inf.blocked(10, 4), "0.225 m from the edge is free");
}
