//! Generating the suite: every scene of every family and half, drawn until
//! the whole passes the sweep's check, its refusals counted.

use super::families::{draw_blocks, draw_bottleneck, draw_discs, draw_doorway, draw_lattice, draw_mapf};
use super::place::{map_file_name, scaled, stream, Draft};
use super::split::{Split, MAPS};
use super::{
    Family, Half, Options, Suite, SuiteScene, BOUND_FACTOR, BOUND_SLACK_S, BOUND_SPEED, DT, FAMILIES, MAPF_CELL,
    MAPF_ROBOTS, MAX_SCENE_DRAWS,
};
use crate::formats::movingai::{parse_map, write_map};
use crate::formats::scenario::{FileSource, RobotSpec, Scenario, ScenarioFile, SimSpec, MAX_SEED, VERSION};
use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::params::Params;
use crate::sim::world::World;
use crate::sweep::variants::invalid_reason;
use glam::DVec2;
use std::collections::BTreeMap;

/// Files held in memory (the maps of a suite being generated).
pub(super) struct MemFiles<'a>(&'a [(String, String)]);
impl FileSource for MemFiles<'_> {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.clone().into_bytes())
            .ok_or_else(|| format!("{name}: not a map of the suite"))
    }
}

/// The time limit of a world's robots: the largest of 3 x first plan at 0.15 m/s + 60 s, whole seconds.
pub fn time_bound(world: &World) -> f64 {
    let worst = world
        .robots
        .iter()
        .filter_map(|r| r.planned.as_ref())
        .map(|p| BOUND_FACTOR * p.length() / BOUND_SPEED + BOUND_SLACK_S)
        .fold(BOUND_SLACK_S, f64::max);
    libm::ceil(worst)
}

/// The benchmark map `name` as cells (0.5 m) and at the scene's resolution.
pub(super) fn mapf_grids(name: &str) -> Result<(Grid, Grid), String> {
    let text = MAPS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).ok_or_else(|| format!("no map {name:?}"))?;
    let cells = parse_map(text, MAPF_CELL, DVec2::ZERO).map_err(|e| format!("{name}: {e}"))?;
    let scene = scaled(&cells)?;
    Ok((cells, scene))
}

/// Generates the scenes `options` asks for from `split`.
pub fn generate(split: &Split, options: &Options) -> Result<Suite, String> {
    options.validate()?;
    let mut halves = options.halves.clone();
    halves.sort();
    halves.dedup();
    let mut map_files: Vec<(String, String)> = vec![];
    let mut grids: BTreeMap<String, (Grid, Grid)> = BTreeMap::new();
    for &half in &halves {
        for m in split.mapf.values(half) {
            let (cells, scene) = mapf_grids(m)?;
            map_files.push((map_file_name(m), write_map(&scene)));
            grids.insert(m.clone(), (cells, scene));
        }
    }
    let mut scenes = vec![];
    for &half in &halves {
        for family in FAMILIES {
            let n = split.scenes(family).min(options.count.unwrap_or(usize::MAX));
            for k in 0..n {
                scenes.push(scene(split, options, &grids, &map_files, family, half, k)?);
            }
        }
    }
    // Only the maps the scenes name.
    map_files.retain(|(name, _)| scenes.iter().any(|s| s.scenario.file.map.file.as_ref() == Some(name)));
    Ok(Suite { options: options.clone(), scenes, map_files })
}

/// Scene `k` of `family` in `half`: drawn until the whole passes the
/// sweep's own check of a scene ([`invalid_reason`]: the file's checks,
/// starts and goals apart, every robot planned by the world).
pub(super) fn scene(
    split: &Split,
    o: &Options,
    grids: &BTreeMap<String, (Grid, Grid)>,
    map_files: &[(String, String)],
    family: Family,
    half: Half,
    k: usize,
) -> Result<SuiteScene, String> {
    let (value, map, layout) = place_in_split(split, family, half, k);
    let slug = layout.split_once('=').map_or(layout.as_str(), |(_, v)| v);
    let name = format!("{}-{}-{k:03}-{slug}", half.name(), family.name());
    let mut refused: BTreeMap<String, u32> = BTreeMap::new();
    let mut last = String::new();
    for attempt in 0..MAX_SCENE_DRAWS {
        let r = &mut stream(o.seed, family, half, k, attempt);
        let drafted = match family {
            Family::Mapf => {
                let (cells, grid) = &grids[&map];
                draw_mapf(&map, grid, cells, mapf_robots(split, o, half, k), o, r)
            }
            Family::Blocks => draw_blocks(value, o, r),
            Family::Doorway => draw_doorway(value, o, r),
            Family::Bottleneck => draw_bottleneck(value, o, r),
            Family::Lattice => draw_lattice(value, o, r),
            Family::Discs => draw_discs(value, o, r),
        };
        let draft = match drafted {
            Ok(d) => d,
            Err(e) => {
                *refused.entry(format!("scene re-drawn: {}", generic(&e))).or_default() += 1;
                last = e;
                continue;
            }
        };
        for (why, c) in &draft.placer.refused {
            *refused.entry(why.clone()).or_default() += c;
        }
        let seed = r.next_u64() & MAX_SEED;
        let (file, known) = file_of(&name, draft, family, half, k, o.seed, seed);
        let mut sc = match Scenario::from_file(file, &MemFiles(map_files)) {
            Ok(sc) => sc,
            Err(e) => {
                *refused.entry("scene refused by the scenario's checks".into()).or_default() += 1;
                last = e.to_string();
                continue;
            }
        };
        debug_assert!(sc.known == known, "the map read back is the map drawn");
        sc.file.sim.duration_s = time_bound(&World::new(&sc.world_spec()));
        if let Some(e) = invalid_reason(&sc) {
            *refused.entry("scene refused by the sweep's check".into()).or_default() += 1;
            last = e.to_string();
            continue;
        }
        return Ok(SuiteScene { name, family, half, index: k, map, layout, scenario: sc, refused });
    }
    Err(format!("{name}: no valid draw in {MAX_SCENE_DRAWS}; the last was refused: {last}"))
}

/// The robots of `mapf` scene `k` in `half`: the counts of [`MAPF_ROBOTS`]
/// one after the other on each map, capped by the options.
fn mapf_robots(split: &Split, o: &Options, half: Half, k: usize) -> usize {
    let nmaps = split.mapf.values(half).len();
    o.cap(MAPF_ROBOTS[(k / nmaps) % MAPF_ROBOTS.len()])
}

/// Where scene `k` of `family` in `half` lies in the split: its value of
/// the family's parameter (0 for `mapf`), its map (the family's name but for
/// `mapf`) and its layout, `parameter=value`.
fn place_in_split(split: &Split, family: Family, half: Half, k: usize) -> (f64, String, String) {
    match family {
        Family::Mapf => {
            let maps = split.mapf.values(half);
            let m = &maps[k % maps.len()];
            (0.0, m.clone(), format!("map={m}"))
        }
        _ => {
            let vs = split.numbers(family, half);
            let v = vs[k % vs.len()];
            let p = match family {
                Family::Blocks => &split.blocks.parameter,
                Family::Doorway => &split.doorway.parameter,
                Family::Bottleneck => &split.bottleneck.parameter,
                Family::Lattice => &split.lattice.parameter,
                _ => &split.discs.parameter,
            };
            (v, family.name().to_string(), format!("{p}={v}"))
        }
    }
}

/// The scene file of `draft`, scene `k` of `family` in `half` of the suite
/// of seed `suite_seed`, its world's seed `seed` (its time limit is set once
/// its world is built); and the draft's map, to check the file's against.
fn file_of(
    name: &str,
    draft: Draft,
    family: Family,
    half: Half,
    k: usize,
    suite_seed: u64,
    seed: u64,
) -> (ScenarioFile, Grid) {
    let file = ScenarioFile {
        version: VERSION,
        defaults: crate::sim::defaults::CURRENT_DEFAULTS,
        name: name.to_string(),
        description: format!(
            "{} Suite family {}, {} half, scene {k}, seed {}: generated by `avi suite generate` (src/sweep/suite.rs).",
            draft.description,
            family.name(),
            half.name(),
            suite_seed
        ),
        map: draft.map_spec,
        unknown_obstacles: vec![],
        dynamic_obstacles: draft.dynamic,
        robots: draft
            .placer
            .robots
            .iter()
            .map(|p| RobotSpec {
                start: [p.start.x, p.start.y, p.heading],
                goal: [p.goal.x, p.goal.y],
                controller: ControllerKind::Adaptive,
            })
            .collect(),
        params: Params::default(),
        sim: SimSpec { dt: DT, duration_s: 1.0, seed },
        compare: None,
    };
    (file, draft.known)
}

/// A refusal's message without its numbers, so that like ones count together.
pub(super) fn generic(e: &str) -> String {
    e.split_whitespace().filter(|w| !w.chars().any(|c| c.is_ascii_digit())).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generic_drops_numbers() {
        assert_eq!(generic("robot 3 found no start and goal in 2000 draws"), "robot found no start and goal in draws");
    }
}
