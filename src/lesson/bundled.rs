//! The lessons that come with the page (`lessons/`), written for it.

/// Name and JSON text of every bundled lesson, in menu order.
pub const LESSONS: &[(&str, &str)] =
    &[("paper", include_str!("../../lessons/paper.json")), ("grid", include_str!("../../lessons/grid.json"))];

/// The names of the bundled lessons.
pub fn names() -> Vec<&'static str> {
    LESSONS.iter().map(|(n, _)| *n).collect()
}

/// Loads bundled lesson `name`.
pub fn load(name: &str) -> Result<super::Lesson, String> {
    let text = LESSONS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| format!("no lesson named {name:?} (have: {})", names().join(", ")))?;
    super::Lesson::from_json(text).map_err(|e| format!("lesson {name}: {e}"))
}
