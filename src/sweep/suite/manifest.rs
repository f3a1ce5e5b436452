//! The manifest written next to the scenes: how they were made, and per
//! scene its family, half, map, robots and refused draws.

use super::{Family, Half, Options, Suite};
use crate::formats::scenario::parse_json;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The manifest's entry for one scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestScene {
    /// File name in the scenes' folder.
    pub file: String,
    /// Family name.
    pub family: Family,
    /// Half.
    pub half: Half,
    /// Benchmark map, or the family's name.
    pub map: String,
    /// The split parameter's value.
    pub layout: String,
    /// Robots.
    pub robots: usize,
    /// Dynamic obstacles.
    pub dynamic_obstacles: usize,
    /// Time limit, s.
    pub duration_s: f64,
    /// Draws refused or re-drawn.
    pub draws_refused: u32,
    /// Those draws by reason.
    pub refused: BTreeMap<String, u32>,
}

/// A family's totals in one half.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyTotal {
    /// Family.
    pub family: Family,
    /// Half.
    pub half: Half,
    /// Scenes.
    pub scenes: usize,
    /// Robots in all.
    pub robots: usize,
    /// Draws refused or re-drawn in all.
    pub draws_refused: u32,
    /// Those draws by reason.
    pub refused: BTreeMap<String, u32>,
}

/// What `avi suite generate` writes next to the scenes: how they were
/// made, and per scene its family, half, map, robots and refused draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Format version (1).
    pub version: u32,
    /// The options of the generation.
    pub options: Options,
    /// Per family and half.
    pub totals: Vec<FamilyTotal>,
    /// Per scene.
    pub scenes: Vec<ManifestScene>,
}

impl Suite {
    /// The manifest of the suite.
    pub fn manifest(&self) -> Manifest {
        let scenes: Vec<ManifestScene> = self
            .scenes
            .iter()
            .map(|s| ManifestScene {
                file: s.file_name(),
                family: s.family,
                half: s.half,
                map: s.map.clone(),
                layout: s.layout.clone(),
                robots: s.scenario.file.robots.len(),
                dynamic_obstacles: s.scenario.file.dynamic_obstacles.len(),
                duration_s: s.scenario.file.sim.duration_s,
                draws_refused: s.draws_refused(),
                refused: s.refused.clone(),
            })
            .collect();
        let mut totals: Vec<FamilyTotal> = vec![];
        for s in &scenes {
            let t = match totals.iter_mut().find(|t| t.family == s.family && t.half == s.half) {
                Some(t) => t,
                None => {
                    totals.push(FamilyTotal {
                        family: s.family,
                        half: s.half,
                        scenes: 0,
                        robots: 0,
                        draws_refused: 0,
                        refused: BTreeMap::new(),
                    });
                    totals.last_mut().expect("just pushed")
                }
            };
            t.scenes += 1;
            t.robots += s.robots;
            t.draws_refused += s.draws_refused;
            for (k, v) in &s.refused {
                *t.refused.entry(k.clone()).or_default() += v;
            }
        }
        Manifest { version: 1, options: self.options.clone(), totals, scenes }
    }
}

impl Manifest {
    /// Parses a manifest's text.
    pub fn parse(text: &str) -> Result<Manifest, String> {
        let m: Manifest = parse_json(text)?;
        if m.version != 1 {
            return Err(format!("version: {} is not supported (only 1)", m.version));
        }
        Ok(m)
    }

    /// The totals as a table: per family and half, scenes, robots and the draws refused by reason.
    pub fn totals_table(&self) -> String {
        let mut s =
            format!("{:<11} {:<7} {:>6} {:>7} {:>8}  by reason\n", "family", "half", "scenes", "robots", "refused");
        for t in &self.totals {
            let why: Vec<String> = t.refused.iter().map(|(k, v)| format!("{k}: {v}")).collect();
            s.push_str(&format!(
                "{:<11} {:<7} {:>6} {:>7} {:>8}  {}\n",
                t.family.name(),
                t.half.name(),
                t.scenes,
                t.robots,
                t.draws_refused,
                if why.is_empty() { "-".into() } else { why.join("; ") }
            ));
        }
        s
    }
}
