//! `avi plan`: one path on a map, in metres on the inflated map or in cells
//! on the map as it is, with the planner of `--planner`.

use crate::cli::{bad, dir_of, load_scenario, Fail};
use crate::help;
use avi_playground::formats::scenario::{load_map, DirSource, MapSpec};
use avi_playground::sim::astar::{AStar, Plan, PlanError};
use avi_playground::sim::grid::{BitGrid, Grid};
use avi_playground::sim::jps::Jps;
use avi_playground::sim::params::{Params, PlannerKind};
use clap::Args;
use glam::DVec2;
use std::path::{Path, PathBuf};

/// `avi plan`'s options.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct PlanArgs {
    /// The map: a scenario (.json), a Moving AI map (.map) or a ROS map (.yaml).
    #[arg(long, value_name = "FILE")]
    map: PathBuf,
    /// The start, X,Y: metres, or with --cells a cell (column, row from the top).
    #[arg(long, value_name = "X,Y", value_parser = parse_xy)]
    from: DVec2,
    /// The goal, X,Y, as --from.
    #[arg(long, value_name = "X,Y", value_parser = parse_xy)]
    to: DVec2,
    /// Plans between cells on the map as it is (the Moving AI convention), not metres on the inflated map.
    #[arg(long)]
    cells: bool,
    #[arg(long, value_name = "NAME", default_value = "jps", value_parser = help::parse_planner, help = help::planner_help())]
    planner: PlannerKind,
    /// Prints the path as one JSON object.
    #[arg(long)]
    json: bool,
}

fn parse_xy(s: &str) -> Result<DVec2, String> {
    let parts: Vec<&str> = s.split(',').collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.trim().parse::<f64>().ok()).filter(|x| x.is_finite()).collect();
    if parts.len() != 2 || nums.len() != 2 {
        return Err(format!("{s:?} must be two numbers X,Y"));
    }
    Ok(DVec2::new(nums[0], nums[1]))
}

/// One planner with its buffers, reused across queries on one grid.
pub enum Planner {
    /// Jump Point Search, on the grid's bit lines and their jump table (JPS+).
    Jps(Jps, BitGrid),
    /// A*.
    Astar(AStar),
}

impl Planner {
    /// The planner `kind` for `grid` (for JPS, with the grid's jump table computed).
    pub fn new(kind: PlannerKind, grid: &Grid) -> Planner {
        match kind {
            PlannerKind::Jps => Planner::Jps(Jps::new(), BitGrid::new(grid).with_jumps()),
            PlannerKind::Astar => Planner::Astar(AStar::new()),
        }
    }

    /// A shortest path from `s` to `t` (cells, y up) on `grid`, the grid this planner was made for.
    pub fn plan(&mut self, grid: &Grid, s: (i64, i64), t: (i64, i64)) -> Result<Plan, PlanError> {
        match self {
            Planner::Jps(j, bits) => j.plan(bits, s, t),
            Planner::Astar(a) => a.plan(grid, s, t),
        }
    }
}

/// Loads any map the runner knows: a scenario (.json), Moving AI (.map) or ROS (.yaml).
fn load_any_map(path: &Path) -> Result<(Grid, f64), Fail> {
    let name = path.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".json") {
        let sc = load_scenario(path)?;
        let p = &sc.file.params;
        return Ok((sc.known, p.inflation_radius()));
    }
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let spec = MapSpec { file: Some(file), ..Default::default() };
    let grid = load_map(&spec, &DirSource(dir_of(path))).map_err(bad)?;
    Ok((grid, Params::default().inflation_radius()))
}

/// A cell (x, y up).
type Cell = (i64, i64);

/// The grid to plan on and the start and goal cells.
fn cells_of(a: &PlanArgs, grid: &Grid, inflation: f64) -> Result<(Grid, Cell, Cell), Fail> {
    let h = grid.height() as i64;
    // Moving AI cell convention: x = column, y = row from the top.
    let to_cell = |p: DVec2| -> Result<(i64, i64), Fail> {
        if p.x.fract() != 0.0 || p.y.fract() != 0.0 {
            return Err(bad(format!("--cells: ({}, {}) must be whole cell coordinates", p.x, p.y)));
        }
        if p.x < 0.0 || p.y < 0.0 || p.x >= grid.width() as f64 || p.y >= h as f64 {
            return Err(bad(format!("--cells: cell ({}, {}) is off the {}x{} map", p.x, p.y, grid.width(), h)));
        }
        Ok((p.x as i64, h - 1 - p.y as i64))
    };
    let (g, s, t) = if a.cells {
        (grid.clone(), to_cell(a.from)?, to_cell(a.to)?)
    } else {
        for (p, what) in [(a.from, "--from"), (a.to, "--to")] {
            if !grid.contains(p) {
                return Err(bad(format!("{what}: ({}, {}) is off the map", p.x, p.y)));
            }
        }
        (grid.inflate(inflation), grid.cell_of(a.from), grid.cell_of(a.to))
    };
    for (c, what) in [(s, "--from"), (t, "--to")] {
        if !g.contains_cell(c.0, c.1) {
            let (w, h) = (g.width(), g.height());
            return Err(bad(format!("{what}: cell ({}, {}) is off the {w}x{h} map", c.0, h as i64 - 1 - c.1)));
        }
    }
    Ok((g, s, t))
}

/// Runs `avi plan`.
pub fn plan(a: &PlanArgs) -> Result<(), Fail> {
    let (grid, inflation) = load_any_map(&a.map)?;
    let (g, s, t) = cells_of(a, &grid, inflation)?;
    let h = g.height() as i64;
    let result = Planner::new(a.planner, &g).plan(&g, s, t);
    let scale = if a.cells { 1.0 } else { g.resolution() };
    let planner = help::planner_name(a.planner);
    let p = match result {
        Ok(p) => p,
        Err(e) => {
            if a.json {
                let v = serde_json::json!({ "found": false, "cost": null, "cells": [], "reason": e.to_string(), "planner": planner });
                println!("{v}");
            } else {
                println!("no path ({planner}): {e}");
            }
            return Err(Fail(1, "no path found".into()));
        }
    };
    let cells: Vec<[i64; 2]> = p.cells.iter().map(|&(x, y)| [x, h - 1 - y]).collect();
    if a.json {
        let mut v = serde_json::json!({ "found": true, "cost": p.cost * scale, "cells": cells, "planner": planner });
        if !a.cells {
            let pts: Vec<[f64; 2]> = p.cells.iter().map(|&(x, y)| g.cell_center(x, y).to_array()).collect();
            v["points"] = serde_json::json!(pts);
        }
        println!("{v}");
    } else {
        let unit = if a.cells { "cells" } else { "m" };
        println!("path found ({planner}): cost {:.5} {unit}, {} cells", p.cost * scale, cells.len());
    }
    Ok(())
}
