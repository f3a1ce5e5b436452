//! The built-in scenes: every `maps/*.json`, compiled in with its name.

use crate::formats::scenario::{Scenario, ScenarioFile};

/// (name, scenario JSON) of every preset, in menu order.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper-sim1", include_str!("../../maps/paper-sim1.json")),
    ("paper-sim2", include_str!("../../maps/paper-sim2.json")),
    ("paper-multi", include_str!("../../maps/paper-multi.json")),
    ("corridor", include_str!("../../maps/corridor.json")),
    ("u-trap", include_str!("../../maps/u-trap.json")),
    ("circle-swap", include_str!("../../maps/circle-swap.json")),
    ("circle-swap-16", include_str!("../../maps/circle-swap-16.json")),
    ("arena", include_str!("../../maps/arena.json")),
];

/// (name, what to look for) of every preset: one line the page shows next to
/// the preset menu and in the presenter view.
pub const LOOK_FOR: &[(&str, &str)] = &[
    ("paper-sim1", "The robot sees the red box 2 m out; once rays inside the 1 m security zone light up, V pushes it round the box and U pulls it back onto the path. Switch to conventional and compare the cross-track error."),
    ("paper-sim2", "A person crosses in front of the robot: watch V swing round as the disc passes, the robot give way, and the cross-track error fall back once the person has walked away."),
    ("paper-multi", "No supervisor: where the four paths cross round the pillar, each robot is pushed only by what its own rays see; watch the V arrows of two robots point apart as they meet."),
    ("corridor", "Head-on in a 1.2 m corridor: with the remedies on, the robots keep right and pass; switch Beyond the paper off and both walls push them back to the middle until they stall nose to nose."),
    ("u-trap", "The goal-attracted robot drives into the U and stops where U and V cancel, a local minimum; switch to adaptive or conventional and it follows its planned path round the wall."),
    ("circle-swap", "All eight paths meet in the centre: watch the robots keep right and circle like a roundabout; with Beyond the paper off, the conventional robots deadlock."),
    ("circle-swap-16", "Sixteen robots crowd the centre: the amber rings mark the stalled ones, and for the conventional controller only the stall replans untangle them."),
    ("arena", "Goals 0.5 m from the wall put both sides of a passage inside the security zone: watch rays light up on both sides as the robots thread between the pillars."),
];

/// The line "what to look for" of preset `name`.
pub fn look_for(name: &str) -> Option<&'static str> {
    LOOK_FOR.iter().find(|(n, _)| *n == name).map(|(_, l)| *l)
}

/// The preset the page opens with.
pub const DEFAULT_PRESET: &str = "paper-sim1";

/// Names of the presets, in menu order.
pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

/// The JSON text of a preset.
pub fn json(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, j)| *j)
}

/// Loads a preset as the editor keeps scenarios (see [`crate::formats::share::normalized`]).
pub fn load(name: &str) -> Result<Scenario, String> {
    let text = json(name).ok_or_else(|| format!("no preset named {name:?} (have: {})", names().join(", ")))?;
    crate::formats::share::from_json(text).map_err(|e| format!("preset {name}: {e}"))
}

/// Every preset's file as loaded, parsed once: the page asks
/// [`unedited`] on each edit, a drag's every frame among them.
fn loaded() -> &'static [(&'static str, Option<ScenarioFile>)] {
    static LOADED: std::sync::OnceLock<Vec<(&'static str, Option<ScenarioFile>)>> = std::sync::OnceLock::new();
    LOADED.get_or_init(|| names().into_iter().map(|n| (n, load(n).ok().map(|sc| sc.file))).collect())
}

/// True when `a` and `b` are the same scene apart from compare mode (every
/// field named, so a new field has to say whether it counts).
fn same_but_compare(a: &ScenarioFile, b: &ScenarioFile) -> bool {
    let ScenarioFile {
        version,
        defaults,
        name,
        description,
        map,
        unknown_obstacles,
        dynamic_obstacles,
        robots,
        params,
        sim,
        compare: _,
    } = a;
    (version, defaults, name, description) == (&b.version, &b.defaults, &b.name, &b.description)
        && (map, unknown_obstacles, dynamic_obstacles) == (&b.map, &b.unknown_obstacles, &b.dynamic_obstacles)
        && (robots, params, sim) == (&b.robots, &b.params, &b.sim)
}

/// The preset that `file` is, unedited apart from compare mode (None once
/// anything else was edited, or for a scene of another name).
pub fn unedited(file: &ScenarioFile) -> Option<&'static str> {
    let (name, preset) = loaded().iter().find(|(n, _)| *n == file.name)?;
    same_but_compare(file, preset.as_ref()?).then_some(*name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_preset_stays_itself_in_compare_mode_and_not_once_edited() {
        let mut sc = load("paper-sim1").unwrap();
        assert_eq!(unedited(&sc.file), Some("paper-sim1"));
        sc.file.compare = Some(Default::default());
        assert_eq!(unedited(&sc.file), Some("paper-sim1"), "compare mode is not an edit of the scene");
        sc.file.robots[0].goal[0] += 0.1;
        assert_eq!(unedited(&sc.file), None);
        let mut other = load("corridor").unwrap();
        other.file.name = "mine".into();
        assert_eq!(unedited(&other.file), None);
    }

    #[test]
    fn every_map_file_is_a_preset_and_loads() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".json"))
            .map(|n| n.trim_end_matches(".json").to_string())
            .collect();
        files.sort();
        let mut listed: Vec<String> = names().iter().map(|s| s.to_string()).collect();
        listed.sort();
        assert_eq!(files, listed, "maps/*.json and PRESETS differ");
        for name in names() {
            let on_disk = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
            assert_eq!(json(name).unwrap(), on_disk, "{name} is stale");
            load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn every_preset_has_one_line_to_look_for() {
        let mut named: Vec<&str> = LOOK_FOR.iter().map(|(n, _)| *n).collect();
        named.sort_unstable();
        let mut all = names();
        all.sort_unstable();
        assert_eq!(named, all);
        for (n, line) in LOOK_FOR {
            assert!(line.len() > 40 && !line.contains('\n'), "{n}: {line:?}");
        }
        assert_eq!(look_for("nope"), None);
    }

    #[test]
    fn unknown_preset_names_the_choices() {
        let e = load("nope").unwrap_err();
        assert!(e.contains("paper-sim1"), "{e}");
    }
}
