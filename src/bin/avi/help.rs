//! The accepted values that the help lists, taken from the core (never a
//! second copy of the names), and the parsers of values that several
//! commands share.

use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::params::{PlannerKind, PARAM_NAMES, PARAM_TABLE};
use avi_playground::sweep::variants::VARY_TABLE;

/// Every controller. The match below stops the build when the core gains
/// one, so that this list and the help stay whole.
pub const CONTROLLERS: [ControllerKind; 3] =
    [ControllerKind::Adaptive, ControllerKind::Conventional, ControllerKind::GoalAttracted];

const _: fn(ControllerKind) = |k| match k {
    ControllerKind::Adaptive | ControllerKind::Conventional | ControllerKind::GoalAttracted => (),
};

/// The controllers' names, as the scenario files spell them (`adaptive`, ...).
pub fn controller_names() -> Vec<&'static str> {
    CONTROLLERS.iter().map(|k| k.name()).collect()
}

/// `--controller`'s parser: a controller name, checked by the core.
pub fn parse_controller(s: &str) -> Result<ControllerKind, String> {
    ControllerKind::parse(s)
}

/// `--planner`'s parser: `jps` or `astar`, the names of the scenario files' `planner`.
pub fn parse_planner(s: &str) -> Result<PlannerKind, String> {
    serde_json::from_value(serde_json::Value::String(s.into()))
        .map_err(|_| format!("{s:?} is not one of {}", planner_names().join(", ")))
}

/// Every planner, the default first; the match below stops the build when the core gains one.
const PLANNERS: [PlannerKind; 2] = [PlannerKind::Jps, PlannerKind::Astar];

const _: fn(PlannerKind) = |k| match k {
    PlannerKind::Jps | PlannerKind::Astar => (),
};

/// The planners' names, the default first.
pub fn planner_names() -> Vec<String> {
    PLANNERS.iter().map(|k| planner_name(*k)).collect()
}

/// A planner's name as the scenario files spell it.
pub fn planner_name(k: PlannerKind) -> String {
    serde_json::to_value(k).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
}

/// The help line of `--controller`.
pub fn controller_help() -> String {
    format!("The controller of every robot: {}", controller_names().join(", "))
}

/// The help line of `--planner`.
pub fn planner_help() -> String {
    format!("The path planner: {} (the default, as in the world)", planner_names().join(" or "))
}

/// The short help of `--set`: the names it takes.
pub fn set_help(values: &str) -> String {
    format!(
        "Sets a parameter, NAME={values} (given again: another parameter); NAME is one of {}, or beyond_paper (on|off). `--help` gives their ranges",
        PARAM_NAMES.join(", ")
    )
}

/// The long help of `--set`: every numeric parameter with its range and label.
pub fn set_long_help(values: &str) -> String {
    let mut s = format!(
        "Sets a parameter, NAME={values}; give --set again for another parameter.\n\
         `scan` takes paper7 or full360, `planner` {}, `beyond_paper` on (every remedy at the scene's defaults) or off (the paper's law).\n\
         The numeric parameters and their accepted ranges:",
        planner_names().join(" or ")
    );
    for p in PARAM_TABLE {
        let open = if p.min_exclusive { "(" } else { "[" };
        s.push_str(&format!("\n  {:<28} {open}{}, {}]  {}", p.name, p.min, p.max, p.label));
    }
    s
}

/// The short help of `--vary`: the randomisations it takes.
pub fn vary_help() -> String {
    let names: Vec<&str> = VARY_TABLE.iter().map(|v| v.name).collect();
    format!(
        "Randomises each variant, NAME=A[,NAME=A...] (half-widths); NAME is one of {}. `--help` says what each does",
        names.join(", ")
    )
}

/// The long help of `--vary`: what each randomisation does and its largest half-width.
pub fn vary_long_help() -> String {
    let mut s = String::from(
        "Randomises each variant, NAME=A[,NAME=A...]; A is the half-width, from 0 to the largest given here. Needs --variants N.",
    );
    for v in VARY_TABLE {
        s.push_str(&format!("\n  {:<15} at most {:<8} {}", v.name, v.max, v.what));
    }
    s
}
