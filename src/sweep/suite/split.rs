//! The committed split between the half the defaults are chosen on and the
//! half that is reported, and the benchmark maps it may name.

use super::{Family, Half};
use crate::formats::scenario::parse_json;
use serde::{Deserialize, Serialize};

/// The committed split (`tests/data/suite/split.json`).
pub const SPLIT_JSON: &str = include_str!("../../../tests/data/suite/split.json");

/// The benchmark maps the split may name: name and the `.map` file's text.
pub const MAPS: &[(&str, &str)] = &[
    ("empty-32-32", include_str!("../../../tests/data/mapf/empty-32-32.map")),
    ("empty-48-48", include_str!("../../../tests/data/mapf/empty-48-48.map")),
    ("random-32-32-10", include_str!("../../../tests/data/mapf/random-32-32-10.map")),
    ("random-32-32-20", include_str!("../../../tests/data/mapf/random-32-32-20.map")),
    ("random-64-64-10", include_str!("../../../tests/data/mapf/random-64-64-10.map")),
    ("random-64-64-20", include_str!("../../../tests/data/mapf/random-64-64-20.map")),
    ("room-32-32-4", include_str!("../../../tests/data/mapf/room-32-32-4.map")),
    ("room-64-64-8", include_str!("../../../tests/data/mapf/room-64-64-8.map")),
    ("room-64-64-16", include_str!("../../../tests/data/mapf/room-64-64-16.map")),
    ("maze-32-32-2", include_str!("../../../tests/data/mapf/maze-32-32-2.map")),
    ("maze-32-32-4", include_str!("../../../tests/data/mapf/maze-32-32-4.map")),
    ("warehouse-10-20-10-2-1", include_str!("../../../tests/data/mapf/warehouse-10-20-10-2-1.map")),
    ("warehouse-10-20-10-2-2", include_str!("../../../tests/data/mapf/warehouse-10-20-10-2-2.map")),
    ("den312d", include_str!("../../../tests/data/movingai/den312d.map")),
];

/// One family's part of the split: the parameter it is split on, the
/// scenes of each half, and the values of each half.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Part<T> {
    /// What the values are (a map name, or a parameter with its unit).
    pub parameter: String,
    /// Scenes of the family in each half.
    pub scenes: usize,
    /// The values of the half the defaults are chosen on.
    pub choose: Vec<T>,
    /// The values of the held-out half.
    pub report: Vec<T>,
}

impl<T> Part<T> {
    /// The values of `half`.
    pub fn values(&self, half: Half) -> &[T] {
        match half {
            Half::Choose => &self.choose,
            Half::Report => &self.report,
        }
    }
}

/// The split file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Split {
    /// Format version (1).
    pub version: u32,
    /// What the file is.
    pub about: String,
    /// Benchmark maps by half.
    pub mapf: Part<String>,
    /// RVO2 units to metres (RVO2's agents have radius 2 and stand 10 apart).
    pub blocks: Part<f64>,
    /// Door widths, m.
    pub doorway: Part<f64>,
    /// Gap widths, m.
    pub bottleneck: Part<f64>,
    /// Room sides, m.
    pub lattice: Part<f64>,
    /// Disc radii, m.
    pub discs: Part<f64>,
}

/// Most scenes a family may have in a half.
pub const MAX_FAMILY_SCENES: usize = 10_000;

pub(super) fn check_part<T: PartialEq + std::fmt::Debug>(
    name: &str,
    p: &Part<T>,
    ok: impl Fn(&T) -> bool,
    range: &str,
) -> Result<(), String> {
    if !(1..=MAX_FAMILY_SCENES).contains(&p.scenes) {
        return Err(format!("{name}.scenes: {} must be from 1 to {MAX_FAMILY_SCENES}", p.scenes));
    }
    for (half, vs) in [("choose", &p.choose), ("report", &p.report)] {
        if vs.is_empty() {
            return Err(format!("{name}.{half}: needs at least one value"));
        }
        if let Some(v) = vs.iter().find(|v| !ok(v)) {
            return Err(format!("{name}.{half}: {v:?} is not {range}"));
        }
        for (i, v) in vs.iter().enumerate() {
            if vs[..i].contains(v) {
                return Err(format!("{name}.{half}: {v:?} is given twice"));
            }
        }
    }
    if let Some(v) = p.choose.iter().find(|v| p.report.contains(v)) {
        return Err(format!("{name}: {v:?} is in both halves"));
    }
    Ok(())
}

impl Split {
    /// The committed split.
    pub fn committed() -> Result<Split, String> {
        Split::parse(SPLIT_JSON).map_err(|e| format!("tests/data/suite/split.json: {e}"))
    }

    /// Parses and checks a split file's text.
    pub fn parse(text: &str) -> Result<Split, String> {
        let s: Split = parse_json(text)?;
        if s.version != 1 {
            return Err(format!("version: {} is not supported (only 1)", s.version));
        }
        let known = |m: &String| MAPS.iter().any(|(n, _)| n == m);
        check_part("mapf", &s.mapf, known, "a map of the suite (see suite::MAPS)")?;
        let within = |lo: f64, hi: f64| move |x: &f64| x.is_finite() && (lo..=hi).contains(x);
        check_part("blocks", &s.blocks, within(0.04, 0.08), "a scale from 0.04 to 0.08 m per unit")?;
        check_part("doorway", &s.doorway, within(0.45, 1.5), "a door from 0.45 to 1.5 m")?;
        check_part("bottleneck", &s.bottleneck, within(0.35, 1.5), "a gap from 0.35 to 1.5 m")?;
        check_part("lattice", &s.lattice, within(4.0, 30.0), "a room side from 4 to 30 m")?;
        check_part("discs", &s.discs, within(0.05, 0.5), "a disc radius from 0.05 to 0.5 m")?;
        Ok(s)
    }

    pub(super) fn scenes(&self, family: Family) -> usize {
        match family {
            Family::Mapf => self.mapf.scenes,
            Family::Blocks => self.blocks.scenes,
            Family::Doorway => self.doorway.scenes,
            Family::Bottleneck => self.bottleneck.scenes,
            Family::Lattice => self.lattice.scenes,
            Family::Discs => self.discs.scenes,
        }
    }

    pub(super) fn numbers(&self, family: Family, half: Half) -> &[f64] {
        match family {
            Family::Mapf => &[],
            Family::Blocks => self.blocks.values(half),
            Family::Doorway => self.doorway.values(half),
            Family::Bottleneck => self.bottleneck.values(half),
            Family::Lattice => self.lattice.values(half),
            Family::Discs => self.discs.values(half),
        }
    }
}
