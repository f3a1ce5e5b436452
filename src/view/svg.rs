//! A [`Frame`] as an SVG document, for every target: the page's plots
//! exported for a slide or a paper are the frames its painter replays on
//! the canvas, written command by command. The canvas's state commands
//! (transform, translate, scale, save, restore, clip) are followed: every
//! element carries the transform in force, divided by the frame's device
//! pixel ratio, so the document's units are CSS px. Text is escaped; CSS
//! `rgba()` colours become `rgb()` and an opacity. The images a painter
//! keeps ([`Shape::Image`]) are left out (the plots have none).

use super::frame::{Align, Baseline, Fill, Frame, Shape, Stroke, Sub};
use glam::DVec2;
use std::f64::consts::{PI, TAU};
use std::fmt::Write;

/// An affine transform as the canvas's (a, b, c, d, e, f).
type Affine = [f64; 6];

const IDENTITY: Affine = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0];

/// `m` then `n` (n applied first, as the canvas's `translate` and `scale` do).
fn then(m: Affine, n: Affine) -> Affine {
    [
        m[0] * n[0] + m[2] * n[1],
        m[1] * n[0] + m[3] * n[1],
        m[0] * n[2] + m[2] * n[3],
        m[1] * n[2] + m[3] * n[3],
        m[0] * n[4] + m[2] * n[5] + m[4],
        m[1] * n[4] + m[3] * n[5] + m[5],
    ]
}

/// A number in few characters: three decimals at most, no trailing zeros.
fn num(v: f64) -> String {
    let s = format!("{:.3}", if v.is_finite() { v } else { 0.0 });
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// `s` with the characters XML reserves escaped (for text and attribute values).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A CSS colour as an SVG 1.1 one and its opacity: `rgba(r, g, b, a)` becomes `rgb(r,g,b)` and `a`.
fn paint(color: &str) -> (String, f64) {
    let inner = color.strip_prefix("rgba(").and_then(|c| c.strip_suffix(')'));
    let parts: Vec<&str> = inner.map(|c| c.split(',').map(str::trim).collect()).unwrap_or_default();
    match parts.as_slice() {
        [r, g, b, a] => (format!("rgb({r},{g},{b})"), a.parse().unwrap_or(1.0)),
        _ => (escape(color), 1.0),
    }
}

/// The fill and stroke attributes of a path or rectangle.
fn style(fill: &Option<Fill>, stroke: &Option<Stroke>) -> String {
    let mut out = String::new();
    match fill {
        Some(f) => {
            let (c, a) = paint(f.color);
            let _ = write!(out, " fill=\"{c}\"");
            if a * f.alpha < 1.0 {
                let _ = write!(out, " fill-opacity=\"{}\"", num(a * f.alpha));
            }
        }
        None => out.push_str(" fill=\"none\""),
    }
    if let Some(s) = stroke {
        let (c, a) = paint(s.color);
        let _ = write!(out, " stroke=\"{c}\" stroke-width=\"{}\"", num(s.width));
        if a * s.alpha < 1.0 {
            let _ = write!(out, " stroke-opacity=\"{}\"", num(a * s.alpha));
        }
        if !s.dash.is_empty() {
            let d: Vec<String> = s.dash.iter().map(|&x| num(x)).collect();
            let _ = write!(out, " stroke-dasharray=\"{}\"", d.join(" "));
        }
    }
    out
}

/// The arc of a wedge from angle `a0` to `a1` as the canvas draws it, into path data `d`.
fn arc(d: &mut String, c: DVec2, r: f64, (a0, a1): (f64, f64), anticlockwise: bool) {
    let at = |a: f64| c + r * DVec2::new(a.cos(), a.sin());
    let span = if anticlockwise { a0 - a1 } else { a1 - a0 };
    let span = if span >= TAU { TAU } else { span.rem_euclid(TAU) };
    let p = at(a0);
    let _ = write!(d, " L{} {}", num(p.x), num(p.y));
    let sweep = u8::from(!anticlockwise);
    let dir = if anticlockwise { -1.0 } else { 1.0 };
    // A full turn in two halves (one arc cannot end where it starts).
    let pieces = if span >= TAU { 2 } else { 1 };
    let piece = span / f64::from(pieces);
    for k in 1..=pieces {
        let q = at(a0 + dir * piece * f64::from(k));
        let large = u8::from(piece > PI);
        let _ = write!(d, " A{0} {0} 0 {large} {sweep} {1} {2}", num(r), num(q.x), num(q.y));
    }
}

/// The path data of sub-path `s` of frame `f`.
fn trace(d: &mut String, f: &Frame, s: &Sub) {
    let n = num;
    match *s {
        Sub::Circle { c, r } => {
            let r = r.max(0.0);
            let _ = write!(d, "M{} {}", n(c.x + r), n(c.y));
            let _ = write!(d, " A{0} {0} 0 1 1 {1} {2} A{0} {0} 0 1 1 {3} {2}Z", n(r), n(c.x - r), n(c.y), n(c.x + r));
        }
        Sub::Rect { min, size } => {
            let _ = write!(d, "M{} {}h{}v{}h{}Z", n(min.x), n(min.y), n(size.x), n(size.y), n(-size.x));
        }
        Sub::Poly { points, closed } => {
            for (i, p) in f.poly_points(points).iter().enumerate() {
                let _ = write!(d, "{}{} {}", if i == 0 { "M" } else { " L" }, n(p.x), n(p.y));
            }
            if closed {
                d.push('Z');
            }
        }
        Sub::Wedge { c, r, a0, a1, anticlockwise } => {
            let _ = write!(d, "M{} {}", n(c.x), n(c.y));
            arc(d, c, r, (a0, a1), anticlockwise);
            d.push('Z');
        }
    }
}

/// The writer's state: the document so far, the transform in force, the clips open.
struct Writer {
    out: String,
    /// The transform in force, and the clip groups open at this save level.
    now: (Affine, usize),
    saved: Vec<(Affine, usize)>,
    clips: usize,
    dpr: f64,
}

impl Writer {
    /// The ` transform` attribute of the transform in force (none when it is the identity in CSS px).
    fn transform(&self) -> String {
        let m = self.now.0.map(|v| v / self.dpr);
        if m.iter().zip(IDENTITY).all(|(a, b)| (a - b).abs() < 1e-9) {
            return String::new();
        }
        let m: Vec<String> = m.iter().map(|&v| num(v)).collect();
        format!(" transform=\"matrix({})\"", m.join(" "))
    }

    fn close_clips(&mut self) {
        for _ in 0..self.now.1 {
            self.out.push_str("</g>\n");
        }
    }

    fn shape(&mut self, f: &Frame, s: &Shape) {
        let tf = self.transform();
        match s {
            Shape::Path { subs, fill, stroke, .. } => {
                let mut d = String::new();
                for sub in &f.subs[subs.start as usize..subs.end as usize] {
                    trace(&mut d, f, sub);
                }
                let _ = writeln!(self.out, "<path d=\"{d}\"{}{tf}/>", style(fill, stroke));
            }
            Shape::Rect { min, size, fill, stroke, .. } => {
                let (x, y, w, h) = (num(min.x), num(min.y), num(size.x), num(size.y));
                let _ = writeln!(
                    self.out,
                    "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\"{}{tf}/>",
                    style(fill, stroke)
                );
            }
            Shape::Text { at, text, font, align, baseline, color, .. } => {
                self.text(*at, text, font, *align, *baseline, color)
            }
            Shape::Image { .. } => {}
            Shape::Transform(m) => self.now.0 = *m,
            Shape::Translate(p) => self.now.0 = then(self.now.0, [1.0, 0.0, 0.0, 1.0, p.x, p.y]),
            Shape::Scale(k) => self.now.0 = then(self.now.0, [*k, 0.0, 0.0, *k, 0.0, 0.0]),
            Shape::Save => {
                self.saved.push(self.now);
                self.now.1 = 0;
            }
            Shape::Restore => {
                self.close_clips();
                self.now = self.saved.pop().unwrap_or((IDENTITY, 0));
            }
            Shape::Clip { min, size } => {
                self.clips += 1;
                let (id, x, y, w, h) = (self.clips, num(min.x), num(min.y), num(size.x), num(size.y));
                let rect = format!("<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\"{tf}/>");
                let _ =
                    writeln!(self.out, "<clipPath id=\"clip{id}\">{rect}</clipPath>\n<g clip-path=\"url(#clip{id})\">");
                self.now.1 += 1;
            }
        }
    }

    fn text(&mut self, at: DVec2, text: &str, font: &str, align: Align, baseline: Baseline, color: &str) {
        let tf = self.transform();
        // The CSS font: what comes before the size (weight, style), the size, the family.
        let words: Vec<&str> = font.split_whitespace().collect();
        let k = words.iter().position(|w| w.ends_with("px")).unwrap_or(words.len());
        let size = words.get(k).map_or("10", |w| w.trim_end_matches("px"));
        let family =
            words.get(k + 1..).map_or(String::new(), |w| w.join(" ")).replace("system-ui", "system-ui, sans-serif");
        let weight = words[..k].iter().find(|w| w.parse::<u32>().is_ok() || **w == "bold");
        let weight = weight.map_or(String::new(), |w| format!(" font-weight=\"{}\"", escape(w)));
        let anchor = match align {
            Align::Left => "start",
            Align::Center => "middle",
            Align::Right => "end",
        };
        let base = match baseline {
            Baseline::Top => "text-before-edge",
            Baseline::Middle => "central",
            Baseline::Bottom => "text-after-edge",
        };
        let (c, a) = paint(color);
        let opacity = if a < 1.0 { format!(" fill-opacity=\"{}\"", num(a)) } else { String::new() };
        let _ = writeln!(
            self.out,
            "<text x=\"{}\" y=\"{}\" font-family=\"{}\" font-size=\"{}\"{weight} text-anchor=\"{anchor}\" dominant-baseline=\"{base}\" fill=\"{c}\"{opacity}{tf}>{}</text>",
            num(at.x),
            num(at.y),
            escape(&family),
            escape(size),
            escape(text)
        );
    }
}

/// Frame `f` as an SVG document `size` CSS px big; `dpr` is the device pixels per CSS px its transforms assume.
pub fn write(f: &Frame, size: DVec2, dpr: f64) -> String {
    let dpr = if dpr.is_finite() && dpr > 0.0 { dpr } else { 1.0 };
    let (w, h) = (num(size.x), num(size.y));
    let mut wr = Writer { out: String::new(), now: (IDENTITY, 0), saved: Vec::new(), clips: 0, dpr };
    wr.out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        wr.out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" stroke-miterlimit=\"10\">"
    );
    for s in &f.shapes {
        wr.shape(f, s);
    }
    while !wr.saved.is_empty() || wr.now.1 > 0 {
        wr.close_clips();
        wr.now = wr.saved.pop().unwrap_or((IDENTITY, 0));
    }
    wr.out.push_str("</svg>\n");
    wr.out
}
