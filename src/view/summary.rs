//! A frame in a few lines of text, for golden summaries: per layer, kind and
//! style, how many commands and sub-paths there are and the box they cover
//! (to 0.1 px). A change of what is drawn, where or how changes a line.

use super::frame::{Fill, Frame, Shape, Stroke, Sub};
use glam::DVec2;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The commands of one group: count, sub-paths, bounding box.
#[derive(Default)]
struct Group {
    commands: usize,
    subs: usize,
    lo: Option<DVec2>,
    hi: Option<DVec2>,
}

impl Group {
    fn cover(&mut self, lo: DVec2, hi: DVec2) {
        self.lo = Some(self.lo.map_or(lo, |l| l.min(lo)));
        self.hi = Some(self.hi.map_or(hi, |h| h.max(hi)));
    }
}

fn style(fill: &Option<Fill>, stroke: &Option<Stroke>) -> String {
    let f = fill.map_or("-".to_string(), |f| format!("{}@{}", f.color, f.alpha));
    let s = stroke.map_or("-".to_string(), |s| format!("{}@{} w{} d{:?}", s.color, s.alpha, s.width, s.dash));
    format!("fill {f} stroke {s}")
}

/// The box a sub-path covers.
fn sub_box(f: &Frame, s: &Sub) -> (DVec2, DVec2) {
    match *s {
        Sub::Circle { c, r } | Sub::Wedge { c, r, .. } => (c - DVec2::splat(r.max(0.0)), c + DVec2::splat(r.max(0.0))),
        Sub::Rect { min, size } => (min.min(min + size), min.max(min + size)),
        Sub::Poly { points, .. } => {
            let p = f.poly_points(points);
            let lo = p.iter().copied().fold(DVec2::splat(f64::INFINITY), DVec2::min);
            (lo, p.iter().copied().fold(DVec2::splat(f64::NEG_INFINITY), DVec2::max))
        }
    }
}

/// The summary of `f`: one line per group, sorted, then the frame's counts.
pub fn summary(f: &Frame) -> String {
    let mut groups: BTreeMap<String, Group> = BTreeMap::new();
    for s in &f.shapes {
        let (key, boxes): (String, Vec<(DVec2, DVec2)>) = match s {
            Shape::Path { layer, subs, fill, stroke } => {
                let subs = &f.subs[subs.start as usize..subs.end as usize];
                (format!("{layer:?} path {}", style(fill, stroke)), subs.iter().map(|s| sub_box(f, s)).collect())
            }
            Shape::Rect { layer, min, size, fill, stroke } => {
                (format!("{layer:?} rect {}", style(fill, stroke)), vec![(*min, *min + *size)])
            }
            Shape::Text { layer, at, text, font, align, baseline, color } => {
                (format!("{layer:?} text {font} {align:?} {baseline:?} {color} {text:?}"), vec![(*at, *at)])
            }
            Shape::Image { layer, id, min, size } => (format!("{layer:?} image {id:?}"), vec![(*min, *min + *size)]),
            other => (format!("state {other:?}"), Vec::new()),
        };
        let g = groups.entry(key).or_default();
        g.commands += 1;
        if matches!(s, Shape::Path { .. }) {
            g.subs += boxes.len();
        }
        for (lo, hi) in boxes {
            g.cover(lo, hi);
        }
    }
    let mut out = String::new();
    let r = |v: f64| (v * 10.0).round() / 10.0;
    for (k, g) in &groups {
        let _ = write!(out, "{k}: {} commands, {} subs", g.commands, g.subs);
        if let (Some(lo), Some(hi)) = (g.lo, g.hi) {
            let _ = write!(out, ", box ({}, {})-({}, {})", r(lo.x), r(lo.y), r(hi.x), r(hi.y));
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "counts: {} stall rings, {} stuck marks, {} layer badges, {} robots' forces",
        f.stall_rings, f.stuck_marks, f.layer_badges, f.forces_drawn
    );
    out
}
