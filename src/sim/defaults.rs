//! The versions of the defaults. A scene records the version of the defaults
//! it was made with (`defaults` in a scenario file and in a link; absent: 1),
//! and every parameter it leaves out takes that version's value, so a scene
//! made before the defaults changed replays as it did. The page offers to
//! move such a scene to this build's defaults ([`Params::rebased`]).
//!
//! Version 1 is `Params` as it was when versions began: the groups' own
//! `Default`s ([`RobotParams`] and the rest). Each later version is one entry
//! at the end of [`DEFAULTS_VERSIONS`] whose `apply` changes the version
//! before it; that entry is the only place to touch. A parameter added later
//! gets its off setting in its group's `Default` (before it existed it did
//! nothing: version 1 has it off), and the version that turns it on sets it.
//! Version 1 never changes: `tests/data/defaults-v1.json` holds it, and
//! `defaults_v1_never_changes` below compares.

use crate::error::FieldError;
use crate::sim::params::{
    AdaptiveParams, BeyondPaperParams, ConventionalParams, EvaluationParams, Params, PlannerKind, RobotParams,
    SensingParams, TrackingParams, PARAM_TABLE,
};

/// One version of the defaults: what it changes from the version before.
#[derive(Clone, Copy)]
pub struct DefaultsVersion {
    /// What changed, in a line (the page shows it when it offers the new defaults).
    pub what: &'static str,
    /// Turns the previous version's defaults into this one's (nothing for version 1).
    pub apply: fn(&mut Params),
}

/// Every version of the defaults, oldest first: entry k is version k + 1.
/// Add a version at the end (see the module's documentation).
pub const DEFAULTS_VERSIONS: &[DefaultsVersion] = &[
    DefaultsVersion {
        what: "docs/model.md's defaults, with the remedies beyond the paper as docs/remedies.md chose them",
        apply: |_| {},
    },
    DefaultsVersion {
        what: "the layer that keeps robots getting on (docs/arrival.md): goal fade of still robots, progress watch, right of way, clearance guard, spin limit, crossing yield",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            let b = &mut p.beyond_paper;
            b.goal_fade_still_robots = 0.02;
            (b.progress_time, b.off_path_replan) = (15.0, 0.6);
            (b.share_state, b.yield_time, b.yield_distance) = (1.0, 5.0, 0.8);
            (b.clearance_guard, b.spin_limit) = (0.03, 4.0);
            // Chosen on the person's choose variants (sweeps/person-choose.json; docs/arrival.md).
            b.crossing_yield = 4.0;
        },
    },
    DefaultsVersion {
        what: "one way at a time through doors and gaps narrower than 0.75 m; the spin limit counts a robot the clearance guard stops while it turns (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            let b = &mut p.beyond_paper;
            (b.passage_width, b.spin_counts_guard) = (0.75, 1.0);
        },
    },
    DefaultsVersion {
        what: "through doors and gaps narrower than 0.85 m, robots going the way of one that goes follow it through, and robots that wait hold 0.7 m aside of the passage's line (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            let b = &mut p.beyond_paper;
            (b.passage_width, b.passage_follow, b.passage_aside) = (0.85, 45.0, 0.7);
        },
    },
    DefaultsVersion {
        what: "near its goal, a robot's repulsion from robots slower than 0.1 m/s fades like a wall's (was: slower than 0.02 m/s), so a crowd converging on goals 0.5 m apart does not hold itself off them (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            p.beyond_paper.goal_fade_still_robots = 0.1;
        },
    },
    DefaultsVersion {
        what: "a robot turns after its command the shorter way, as the paper's tracking law does (was: beyond 108 degrees it kept the way it was turning, round the long way), and a robot gives way to one head-on after 12 s without progress (was: 5 s) (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            // 4 rad: the turn commitment's off setting (any angle of pi or more is off).
            let b = &mut p.beyond_paper;
            (b.turn_commit_angle, b.yield_time) = (4.0, 12.0);
        },
    },
    DefaultsVersion {
        what: "the crossing yield reads the LiDAR's 360 rays all round (was: the controller's seven rays over the front half), so a person coming from the side or behind is tracked (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half (docs/arrival.md).
            p.beyond_paper.tracking_rays = 360.0;
        },
    },
    DefaultsVersion {
        what: "with shared state the other robots push from all round, at 0.3 of the rays they cover (was: through the seven rays); known walls push without the keep-right term (was: with it); a robot parked at its goal still yields to a disc and comes back (was: it neither sensed nor moved); the crossing yield looks 8 s ahead (was: 4 s) (docs/arrival.md)",
        apply: |p| {
            // Chosen on the generalisation suite's choose half, judged on a fresh draw of its report half (docs/arrival.md).
            let b = &mut p.beyond_paper;
            (b.mates_all_round, b.keep_right_spares_walls, b.parked_yield, b.crossing_yield) = (0.3, 1.0, 1.0, 8.0);
        },
    },
];

/// A version the crate's own unit tests add after the real ones, so that an
/// old scene, its replay and its upgrade can be tested before a second real
/// version exists.
#[cfg(test)]
const TEST_VERSIONS: &[DefaultsVersion] =
    &[DefaultsVersion { what: "stall time 4 s (a test version)", apply: |p| p.beyond_paper.stall_time = 4.0 }];
#[cfg(not(test))]
const TEST_VERSIONS: &[DefaultsVersion] = &[];

/// The version of this build's defaults: what new scenes and exports record.
pub const CURRENT_DEFAULTS: u32 = (DEFAULTS_VERSIONS.len() + TEST_VERSIONS.len()) as u32;

/// The versions in order (the unit tests' extra one last).
fn versions() -> impl Iterator<Item = &'static DefaultsVersion> {
    DEFAULTS_VERSIONS.iter().chain(TEST_VERSIONS)
}

/// Checks that this build knows version `version` of the defaults.
pub fn check_version(version: u32) -> Result<(), FieldError> {
    if (1..=CURRENT_DEFAULTS).contains(&version) {
        Ok(())
    } else {
        let why = if version > CURRENT_DEFAULTS { "; a newer build made this scene" } else { "" };
        Err(FieldError::new(
            "defaults",
            format!("{version} is not a version of the defaults this build knows (1 to {CURRENT_DEFAULTS}){why}"),
        ))
    }
}

/// What changed after version `version`, a line per later version, oldest first.
pub fn changes_since(version: u32) -> Vec<&'static str> {
    versions().skip(version as usize).map(|v| v.what).collect()
}

/// Version 1: the groups' own defaults.
fn version_one() -> Params {
    Params {
        robot: RobotParams::default(),
        sensing: SensingParams::default(),
        conventional: ConventionalParams::default(),
        adaptive: AdaptiveParams::default(),
        tracking: TrackingParams::default(),
        beyond_paper: BeyondPaperParams::default(),
        evaluation: EvaluationParams::default(),
        planner: PlannerKind::default(),
    }
}

/// The defaults of the first `n` versions applied in turn.
fn first(n: usize) -> Params {
    let mut p = version_one();
    for v in versions().take(n).skip(1) {
        (v.apply)(&mut p);
    }
    p
}

impl Default for Params {
    /// This build's defaults: version [`CURRENT_DEFAULTS`].
    fn default() -> Params {
        first(CURRENT_DEFAULTS as usize)
    }
}

impl Params {
    /// The defaults of version `version` (1 to [`CURRENT_DEFAULTS`]).
    pub fn defaults(version: u32) -> Result<Params, FieldError> {
        check_version(version)?;
        Ok(first(version as usize))
    }

    /// A copy moved from the defaults of version `from` to those of `to`,
    /// keeping what the scene changed: a parameter at `from`'s default takes
    /// `to`'s, any other keeps its value.
    pub fn rebased(&self, from: u32, to: u32) -> Result<Params, FieldError> {
        let (old, new) = (Params::defaults(from)?, Params::defaults(to)?);
        let mut p = self.clone();
        for info in PARAM_TABLE {
            if (info.get)(self) == (info.get)(&old) {
                (info.set)(&mut p, (info.get)(&new));
            }
        }
        if self.sensing.scan == old.sensing.scan {
            p.sensing.scan = new.sensing.scan;
        }
        if self.planner == old.planner {
            p.planner = new.planner;
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    #[test]
    fn defaults_v1_never_changes() {
        // Every value of the golden file, to the bit; a parameter added since
        // (not in the file) is off in version 1.
        let golden: Value = serde_json::from_str(include_str!("../../tests/data/defaults-v1.json")).unwrap();
        let golden = golden.as_object().unwrap();
        let v1 = Params::defaults(1).unwrap();
        let now = serde_json::to_value(&v1).unwrap();
        let now = now.as_object().unwrap();
        for (name, value) in golden {
            assert_eq!(now.get(name), Some(value), "version 1's {name} changed: add a version instead");
        }
        for info in PARAM_TABLE.iter().filter(|i| !golden.contains_key(i.name)) {
            let off = Params::off_value(info);
            assert_eq!(off, Some((info.get)(&v1)), "{}: a parameter added after version 1 is off in it", info.name);
        }
    }

    #[test]
    fn versions_are_valid_and_the_newest_is_the_default() {
        for v in 1..=CURRENT_DEFAULTS {
            Params::defaults(v).unwrap().validate().unwrap();
        }
        assert_eq!(Params::defaults(CURRENT_DEFAULTS).unwrap(), Params::default());
        assert!(Params::defaults(0).unwrap_err().to_string().starts_with("defaults: 0 is not"));
        assert_eq!(Params::defaults(0).unwrap_err().path.as_deref(), Some("defaults"));
        assert!(Params::defaults(CURRENT_DEFAULTS + 1).is_err());
        assert_eq!(changes_since(CURRENT_DEFAULTS), Vec::<&str>::new());
        assert_eq!(changes_since(0).len(), CURRENT_DEFAULTS as usize);
    }

    #[test]
    fn rebasing_keeps_what_the_scene_changed() {
        // The unit tests' version 2 changes the stall time from 6 to 4 s.
        let mut old = Params::defaults(1).unwrap();
        assert_eq!(old.beyond_paper.stall_time, 6.0);
        old.conventional.stiffness = 4.5;
        let new = old.rebased(1, CURRENT_DEFAULTS).unwrap();
        assert_eq!((new.beyond_paper.stall_time, new.conventional.stiffness), (4.0, 4.5));
        // A stall time the scene set itself stays.
        old.beyond_paper.stall_time = 2.0;
        assert_eq!(old.rebased(1, CURRENT_DEFAULTS).unwrap().beyond_paper.stall_time, 2.0);
        assert_eq!(Params::defaults(1).unwrap().rebased(1, CURRENT_DEFAULTS).unwrap(), Params::default());
    }
}
