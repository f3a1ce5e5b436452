//! The built-in scenes: every `maps/*.json`, compiled in with its name.

use crate::formats::scenario::Scenario;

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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn unknown_preset_names_the_choices() {
        let e = load("nope").unwrap_err();
        assert!(e.contains("paper-sim1"), "{e}");
    }
}
