//! The page's colours, in one place: the robots' palette, the map's cells,
//! every layer's marks, the forces, the layer badges and the plots.

use crate::sim::world::LayerState;

/// Robot colours, by index modulo their number.
pub const PALETTE: [&str; 8] = ["#2f6fdf", "#1e9e6a", "#e07b16", "#9b59b6", "#d6336c", "#0f9fb5", "#7d6b12", "#546de5"];

/// The colour of robot `i`.
pub fn robot_color(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// Behind the map.
pub const BG: &str = "#dfe4ea";
/// A free cell, RGB.
pub const FREE: [u8; 3] = [251, 252, 253];
/// A known wall cell, RGB.
pub const WALL: [u8; 3] = [43, 52, 64];
/// An unknown obstacle's cell, RGB.
pub const UNKNOWN: [u8; 3] = [217, 83, 79];
/// A cell of the inflation band, RGB.
pub const INFLATE: [u8; 3] = [246, 221, 170];
/// The map's edge.
pub const MAP_EDGE: &str = "#9aa6b5";
/// A ray's hit.
pub const HIT: &str = "#e0452b";
/// A ray that sees nothing.
pub const MISS: &str = "rgba(80, 170, 90, 0.55)";
/// The sensing envelope R.
pub const ENVELOPE: &str = "rgba(70, 120, 200, 0.55)";
/// The security zone S.
pub const ZONE: &str = "rgba(240, 160, 48, 0.9)";
/// The security zone's fill.
pub const ZONE_FILL: &str = "rgba(240, 160, 48, 0.08)";
/// A dynamic obstacle.
pub const DYN: &str = "#8e44ad";
/// A dynamic obstacle's disc.
pub const DYN_FILL: &str = "rgba(142, 68, 173, 0.55)";
/// A route.
pub const ROUTE: &str = "rgba(142, 68, 173, 0.5)";
/// The selected obstacle's route.
pub const ROUTE_SELECTED: &str = "rgba(142, 68, 173, 0.95)";
/// The outline of a robot held by Eq. (6).
pub const HELD: &str = "#e0452b";
/// The stall ring: amber, on a dark-amber outline that keeps it visible on light floor and the inflation band.
pub const STALL: &str = "#ffb000";
/// See [`STALL`].
pub const STALL_EDGE: &str = "rgba(122, 74, 0, 0.85)";
/// The square round a stuck robot (see [`crate::sim::world::Robot::stuck`]).
pub const STUCK: &str = "#e4007c";
/// See [`STUCK`].
pub const STUCK_EDGE: &str = "rgba(80, 0, 44, 0.85)";
/// The badge of what the layer beyond the paper is doing with a robot
/// ([`LayerState`]): waiting, replanning, yielding.
pub const LAYER_BADGES: [(LayerState, &str); 3] =
    [(LayerState::Waiting, "#8a8f98"), (LayerState::Replanning, "#1f77ff"), (LayerState::Yielding, "#00a6a6")];
/// Headings and the selected robot's outline.
pub const INK: &str = "#111";
/// Text.
pub const TEXT: &str = "#1d2733";
/// White.
pub const WHITE: &str = "#fff";
/// Compare's divider and label edge.
pub const DIVIDER: &str = "#5b6777";
/// The wall brush.
pub const BRUSH_WALL: &str = "#2b3440";
/// The unknown-obstacle brush.
pub const BRUSH_UNKNOWN: &str = "#d9534f";
/// The eraser.
pub const BRUSH_ERASE: &str = "#555";

/// The attraction U (green: the pull towards the reference point).
pub const U_COLOR: &str = "#0a8f3c";
/// The repulsion V (magenta: the push away from what the rays see).
pub const V_COLOR: &str = "#c2185b";
/// A ray's share of V.
pub const SHARE_COLOR: &str = "rgba(194, 24, 91, 0.6)";
/// The command velocity v_c.
pub const VC_COLOR: &str = "#5e35b1";
/// The heading error e.
pub const E_COLOR: &str = "#ef6c00";
/// The heading error's wedge.
pub const E_FILL: &str = "rgba(239, 108, 0, 0.18)";
/// A ray that pushes (inside its zone).
pub const RAY_ACTIVE: &str = "#ff1744";
/// The security zone while a ray inside it pushes.
pub const ZONE_ACTIVE: &str = "rgba(240, 140, 0, 0.95)";
/// See [`ZONE_ACTIVE`].
pub const ZONE_ACTIVE_FILL: &str = "rgba(240, 160, 48, 0.2)";
/// The block sector of Eq. (6).
pub const HOLD_FILL: &str = "rgba(224, 69, 43, 0.35)";
/// See [`HOLD_FILL`].
pub const HOLD_EDGE: &str = "#e0452b";
/// The force legend's box.
pub const LEGEND_BG: &str = "rgba(255, 255, 255, 0.9)";
/// See [`LEGEND_BG`].
pub const LEGEND_EDGE: &str = "#d8dee6";

/// The plots' grid lines.
pub const PLOT_GRID: &str = "#e3e7ec";
/// The plots' zero line.
pub const PLOT_ZERO: &str = "#b8c1cc";
/// The plots' values and time axis.
pub const PLOT_TICK: &str = "#677485";
/// The plotted linear speed V.
pub const PLOT_V: &str = "#2f6fdf";
/// The plotted angular speed ω.
pub const PLOT_W: &str = "#e07b16";
/// The plotted stiffness K.
pub const PLOT_K: &str = "#1e9e6a";
/// The plotted damping D.
pub const PLOT_D: &str = "#9b59b6";
/// The plotted cross-track error e.
pub const PLOT_E: &str = "#d6336c";
