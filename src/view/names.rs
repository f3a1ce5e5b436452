//! What the page's controls and legend say, in one place: the controllers'
//! names, the parameter panel's group titles, the obstacle modes, the
//! legend's lines (with the scene's own numbers) and the colours of the
//! legend's swatches, taken from [`super::palette`]. The page's JavaScript
//! builds its menus and legend from these and spells none of them.

use super::palette;
use crate::sim::controller::ControllerKind;
use crate::sim::metrics::{STUCK_NO_PROGRESS_S, STUCK_TURNING_S};
use crate::sim::obstacles::MotionMode;
use crate::sim::params::Params;
use serde::Serialize;

/// A controller as the page names it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerName {
    /// The scenario-file name ("goal_attracted").
    pub name: &'static str,
    /// The menu's label ("goal-attracted").
    pub label: &'static str,
    /// The label of a narrow column ("goal-attr.").
    pub short: &'static str,
}

/// A named choice of a menu: its value and its label.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Choice {
    /// The value the handle takes.
    pub name: &'static str,
    /// What the menu shows.
    pub label: &'static str,
}

/// Every name the page shows that the core defines.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Vocabulary {
    /// The controllers, in menu order.
    pub controllers: Vec<ControllerName>,
    /// The parameter panel's groups (fields of [`Params`]) and their titles, in panel order.
    pub param_groups: Vec<Choice>,
    /// The group of the remedies beyond the paper (its own section with one switch).
    pub beyond_group: &'static str,
    /// A dynamic obstacle's route modes.
    pub motion_modes: Vec<Choice>,
    /// The LiDAR layouts (the `scan` parameter).
    pub scans: Vec<Choice>,
    /// The path planners (the `planner` parameter).
    pub planners: Vec<Choice>,
    /// Compare mode's pair before the user picks one: the paper's comparison.
    pub compare_default: [&'static str; 2],
    /// The legend's swatch colours as CSS custom properties: [name without `--`, colour].
    pub css_colors: Vec<(&'static str, String)>,
}

/// The controllers in menu order.
pub const CONTROLLERS: [ControllerKind; 3] =
    [ControllerKind::Adaptive, ControllerKind::Conventional, ControllerKind::GoalAttracted];

/// The page's name of controller `k`.
pub fn controller_name(k: ControllerKind) -> ControllerName {
    let (label, short) = match k {
        ControllerKind::Adaptive => ("adaptive", "adaptive"),
        ControllerKind::Conventional => ("conventional", "conv."),
        ControllerKind::GoalAttracted => ("goal-attracted", "goal-attr."),
    };
    ControllerName { name: k.name(), label, short }
}

/// The parameter groups and their panel titles, in panel order.
pub const PARAM_GROUPS: [(&str, &str); 7] = [
    ("robot", "Robot (Table 1)"),
    ("conventional", "Impedance (Eq. (1)-(6))"),
    ("sensing", "Sensing (§3)"),
    ("tracking", "Path following (§5)"),
    ("adaptive", "Adaptation (Eq. (10)-(42))"),
    (crate::sim::params::BEYOND_GROUP, "Beyond the paper"),
    ("evaluation", "Metrics (§7)"),
];

/// A dynamic obstacle's route modes, in menu order.
pub const MOTION_MODES: [MotionMode; 3] = [MotionMode::PingPong, MotionMode::Loop, MotionMode::Once];

/// The menu's label of route mode `m`.
pub fn motion_mode(m: MotionMode) -> Choice {
    match m {
        MotionMode::PingPong => Choice { name: "ping_pong", label: "ping-pong" },
        MotionMode::Loop => Choice { name: "loop", label: "loop" },
        MotionMode::Once => Choice { name: "once", label: "once" },
    }
}

/// The colours the legend's swatches need, as CSS custom properties.
pub fn css_colors() -> Vec<(&'static str, String)> {
    let rgb = |[r, g, b]: [u8; 3]| format!("rgb({r}, {g}, {b})");
    let named = [
        ("c-robot", palette::PALETTE[0]),
        ("c-hit", palette::HIT),
        ("c-miss", palette::MISS),
        ("c-envelope", palette::ENVELOPE),
        ("c-zone", palette::ZONE),
        ("c-zone-fill", palette::ZONE_FILL),
        ("c-dyn", palette::DYN),
        ("c-stall", palette::STALL),
        ("c-stall-edge", palette::STALL_EDGE),
        ("c-stuck", palette::STUCK),
        ("c-stuck-edge", palette::STUCK_EDGE),
        ("c-ink", palette::INK),
    ];
    let cells =
        [("c-wall", rgb(palette::WALL)), ("c-unknown", rgb(palette::UNKNOWN)), ("c-inflate", rgb(palette::INFLATE))];
    cells.into_iter().chain(named.into_iter().map(|(k, c)| (k, c.to_string()))).collect()
}

/// Everything of [`Vocabulary`].
pub fn vocabulary() -> Vocabulary {
    Vocabulary {
        controllers: CONTROLLERS.into_iter().map(controller_name).collect(),
        param_groups: PARAM_GROUPS.iter().map(|&(name, label)| Choice { name, label }).collect(),
        beyond_group: crate::sim::params::BEYOND_GROUP,
        motion_modes: MOTION_MODES.into_iter().map(motion_mode).collect(),
        scans: vec![Choice { name: "paper7", label: "paper (7 rays)" }, Choice { name: "full360", label: "360 rays" }],
        planners: vec![
            Choice { name: "jps", label: "Jump Point Search" },
            Choice { name: "astar", label: "A* (paper)" },
        ],
        compare_default: [ControllerKind::Conventional.name(), ControllerKind::Adaptive.name()],
        css_colors: css_colors(),
    }
}

/// One line of the page's legend: its swatch's class and its text.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LegendLine {
    /// The swatch's CSS class (`sw <swatch>`), also the line's key.
    pub swatch: &'static str,
    /// What it says, with the scene's numbers.
    pub label: String,
}

/// The page's legend for a scene run with `p`: what each mark of the canvas means.
pub fn legend(p: &Params) -> Vec<LegendLine> {
    let m = |x: f64| format!("{}", (x * 1000.0).round() / 1000.0);
    let s = &p.sensing;
    let lines: [(&str, String); 14] = [
        ("wall", "known wall".into()),
        ("unknown", "unknown obstacle".into()),
        ("inflate", "inflation band".into()),
        ("path", "planned path".into()),
        ("ref", "reference point".into()),
        ("trail", "trail".into()),
        ("hit", "ray hit".into()),
        ("miss", "ray miss".into()),
        ("env", format!("{} m envelope", m(s.sensing_envelope))),
        ("sz", format!("{} m security zone", m(s.security_zone))),
        ("dyn", "dynamic obstacle".into()),
        ("goal", "goal".into()),
        ("stall", "stalled: replanning".into()),
        ("stuck", format!("stuck: no progress {STUCK_NO_PROGRESS_S} s or spinning {STUCK_TURNING_S} s")),
    ];
    lines.into_iter().map(|(swatch, label)| LegendLine { swatch, label }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::params::table::PARAM_TABLE;

    #[test]
    fn every_controller_and_mode_round_trips_through_its_name() {
        for k in CONTROLLERS {
            assert_eq!(ControllerKind::parse(controller_name(k).name), Ok(k));
        }
        for m in MOTION_MODES {
            let name = motion_mode(m).name;
            assert_eq!(serde_json::from_str::<MotionMode>(&format!("\"{name}\"")).unwrap(), m);
        }
    }

    #[test]
    fn every_scan_and_planner_name_parses() {
        use crate::sim::params::{PlannerKind, ScanKind};
        let v = vocabulary();
        for c in &v.scans {
            serde_json::from_str::<ScanKind>(&format!("\"{}\"", c.name)).unwrap();
        }
        for c in &v.planners {
            serde_json::from_str::<PlannerKind>(&format!("\"{}\"", c.name)).unwrap();
        }
        assert_eq!((v.scans.len(), v.planners.len()), (2, 2), "every layout and planner is offered");
    }

    #[test]
    fn every_parameter_group_has_a_title() {
        for row in PARAM_TABLE {
            assert!(PARAM_GROUPS.iter().any(|(g, _)| *g == row.group), "group {} has no title", row.group);
        }
    }

    #[test]
    fn the_beyond_group_is_a_group_of_the_table() {
        assert!(PARAM_TABLE.iter().any(|row| row.group == crate::sim::params::BEYOND_GROUP));
    }

    #[test]
    fn the_legend_carries_the_scene_s_numbers() {
        let mut p = Params::default();
        p.sensing.security_zone = 0.75;
        let zone = legend(&p).into_iter().find(|l| l.swatch == "sz").unwrap();
        assert_eq!(zone.label, "0.75 m security zone");
    }
}
