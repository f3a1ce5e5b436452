//! Moving things that do not avoid (beyond the paper, `crossing_yield`):
//! what each robot's own scans say moves, and the yield to it (model.md
//! §5.5, "Crossing yield").
//!
//! **Tracking** ([`Tracker`]). A robot knows a moving disc only through its
//! LiDAR; nothing here reads a moving obstacle's route or the scan's
//! `hit_velocity`. Each step the hits that do not lie on the known map (and,
//! with `sharing` on, not on a teammate's broadcast disc) are cut into
//! clusters: runs of adjacent rays whose points lie close together. Each
//! cluster is matched to the nearest track of the step before, within a
//! gate, and the track's position and velocity follow the cluster's centroid
//! through an alpha-beta filter, faster along the line of sight than across
//! it. What the robot's own motion does to the hit points is taken out
//! first: a ray that turns or moves with the robot slides its hit point
//! along what it hits. A track is taken to move when its velocity is
//! trusted (old enough, fast enough), when earlier scans did not see its
//! places taken (free-space evidence from a few kept copies of the scan), and
//! when it went where its velocity says; a moving track unseen for a while
//! (hidden behind something) coasts on at its velocity until a ray sees its
//! place free.
//!
//! **The yield** ([`yield_drive`]). For the drive command the controller
//! chose, and for a fixed set of ways out (stand; turn by 0, ±45° or ±90°
//! and drive forwards or backwards at the top speed or half of it, as far as
//! the known map, the scan and the teammates leave room), it predicts
//! whether the robot's disc meets a moving track within the horizon, the
//! track at constant velocity, inside an ellipse of uncertainty that grows
//! with time. When the command meets one, the robot takes the way out that
//! meets nothing, standing still first and then the one nearest the
//! command; when every way meets something, the one that meets it latest.
//! This is a velocity obstacle (Fiorini and Shiller, "Motion planning in
//! dynamic environments using velocity obstacles", IJRR 17(7), 1998),
//! truncated at the horizon and searched over the motions a differential
//! drive can start at once; braking first is the approach mode of Nav2's
//! collision monitor, which slows the robot so that a contact stays at least
//! a given time away. The way taken is kept while it stays clear.

use crate::sim::controller::Sensed;
use crate::sim::discs::DiscSet;
use crate::sim::kinematics::{saturate, DriveCommand, Pose};
use crate::sim::lidar::{Hit, Scan};

use crate::sim::params::Params;
use glam::DVec2;

/// Most tracks a robot keeps; clusters beyond them (the farthest) are not tracked.
pub const MAX_TRACKS: usize = 16;
/// A track that moved when last seen is dropped after this long unseen, s:
/// it may be hidden behind something, and it goes on at its velocity.
pub const COAST_MOVING: f64 = 2.5;
/// Adjacent rays' hit points closer than this belong to one cluster, m.
pub const CLUSTER_GAP: f64 = 0.3;
/// A cluster farther than this from a track's predicted position starts a new track, m.
pub const GATE: f64 = 0.5;
/// A track not seen for this long is dropped, s.
pub const COAST_TIME: f64 = 1.0;
/// Time constant of the alpha-beta filter's position gain along the line of sight, s.
pub const SMOOTHING_TIME: f64 = 0.25;
/// The same across the line of sight with the paper's rays 30° apart, s:
/// longer, since a cluster's centroid jumps across as rays come on and off
/// what they hit, and only the mean of those jumps is motion. Between
/// [`SMOOTHING_TIME`] and this in proportion to the spacing of the rays (the
/// jumps are as wide as it).
pub const CROSS_SMOOTHING_TIME: f64 = 0.75;
/// A track younger than this is not trusted with a velocity, s.
pub const TRUST_AGE: f64 = 0.2;
/// The filter's time constants of a track younger than them are its age, but not below this, s.
pub const YOUNG_TIME: f64 = 0.1;
/// A track whose evidence of motion is this or lower stands (earlier scans
/// saw its places taken three times as often as free, or more).
pub const STANDING_EVIDENCE: f64 = -0.5;
/// A track slower than this is taken as standing still, m/s.
pub const MOVING_SPEED: f64 = 0.05;
/// Clearance the prediction keeps between the robot's disc and a tracked point, m.
pub const CLEARANCE: f64 = 0.1;
/// How fast the prediction's reach grows with time, for what the estimated velocity may be off, m/s.
pub const SPREAD: f64 = 0.1;
/// The same across the line of sight, where a cluster seen by one ray tells little of its motion, m/s.
pub const SPREAD_ACROSS: f64 = 0.15;
/// Time step of the prediction, s.
pub const PREDICTION_STEP: f64 = 0.1;
/// The tracker keeps a copy of the scan this often, s, for the evidence of motion.
pub const SNAPSHOT_EVERY: f64 = 0.25;
/// How many copies it keeps.
pub const SNAPSHOTS: usize = 4;
/// Only copies at least this old are asked, s: by then a disc at a quarter
/// metre a second has moved on by more than [`EVIDENCE_MARGIN`].
pub const EVIDENCE_AGE: f64 = 0.5;
/// A ray of a copy speaks of a hit point when it passed this close to it, m.
pub const EVIDENCE_LATERAL: f64 = 0.05;
/// It saw the point's place free when it reached this far beyond it, and
/// taken when it ended this near it, m.
pub const EVIDENCE_MARGIN: f64 = 0.1;
/// Time constant of a track's evidence of motion, s.
pub const EVIDENCE_TIME: f64 = 0.5;
/// Fastest velocity a track is given, m/s (a bound on a filter thrown by a jump).
const MAX_TRACK_SPEED: f64 = 3.0;
/// The most of a step's residual the velocity learns from, m.
pub const JUMP: f64 = 0.05;
/// How often a track sets an anchor, s.
pub const ANCHOR_EVERY: f64 = 0.5;
/// The share of its velocity's way a track must have gone (see [`Track::went_its_way`]).
pub const WENT: f64 = 0.5;
/// ... and at least this far, m.
pub const WENT_AT_LEAST: f64 = 0.1;

/// What a robot knows of its team when the robots share their poses and
/// velocities (`sharing`): the discs of the step, the robots first.
#[derive(Clone, Copy, Debug)]
pub struct Team<'a> {
    /// The robots' broadcast discs (centre, footprint, velocity), then the
    /// moving obstacles' discs, which are never read here.
    pub discs: &'a DiscSet,
    /// How many of the discs are robots.
    pub robots: usize,
    /// The robot's own index among them.
    pub me: usize,
}

impl Team<'_> {
    /// How far a ray from `o` along unit `d` runs before it meets a
    /// teammate's disc, within `max` (None when it meets none). Only the
    /// robots' discs are read.
    fn first_mate(&self, o: DVec2, d: DVec2, max: f64) -> Option<f64> {
        let (set, robots, me) = (self.discs, self.robots, self.me);
        let mut first = f64::INFINITY;
        // The index's ring search visits every disc whose edge lies within
        // `max` of `o` (the closure never lowers the bound).
        set.least(o, max, 0.0, |i| {
            if i < robots && i != me {
                let m = &set.discs[i];
                if let Some(t) = crate::sim::geometry::ray_disc(o, d, m.center, m.radius) {
                    first = first.min(t);
                }
            }
            f64::INFINITY
        });
        (first <= max).then_some(first)
    }
}

/// One tracked cluster of hits: where it is and how it moves, as the robot's scans tell it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Filtered centroid of its hit points, m.
    pub position: DVec2,
    /// Filtered velocity, m/s.
    pub velocity: DVec2,
    /// Since it was first seen, s.
    pub age: f64,
    /// Since it was last seen, s (0 when seen this step).
    pub unseen: f64,
    /// Evidence that it moves, from -1 to 1: the smoothed balance of the
    /// places of its hits that earlier scans saw free (it came there) and
    /// saw taken (it stands there).
    pub evidence: f64,
    /// Whether it moved when last seen (it then coasts for [`COAST_MOVING`]).
    pub was_moving: bool,
    /// Its position and age every [`ANCHOR_EVERY`]: the older, then the newer.
    pub anchors: [Option<(DVec2, f64)>; 2],
    /// Whether the yield reckoned with it in the last step: it moves and is
    /// no teammate (see [`yield_drive`]).
    pub threat: bool,
}

impl Track {
    /// True when its velocity is trusted, it moves, and earlier scans saw
    /// its place free more than taken.
    pub fn moving(&self) -> bool {
        self.age >= TRUST_AGE
            && self.velocity.length() >= MOVING_SPEED
            && self.evidence > STANDING_EVIDENCE
            && self.went_its_way()
    }

    /// True when the track went the way its velocity says since its older
    /// anchor: at least [`WENT`] of the way it should have gone along it.
    /// The centroid of a surface that stands, swept by turning rays, wanders
    /// about it and gets velocities it does not follow.
    pub fn went_its_way(&self) -> bool {
        let Some((at, since)) = self.anchors[0] else { return true };
        let (v, dt) = (self.velocity, self.age - since);
        let speed = v.length();
        let went = if speed > 0.0 { (self.position - at).dot(v) / speed } else { 0.0 };
        dt <= 0.0 || went >= (WENT * speed * dt).max(WENT_AT_LEAST)
    }
}

/// One step's cluster: the sum and count of its hit points, its nearest range, its first ray.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cluster {
    sum: DVec2,
    /// The sum over its rays of how far the ray's end moved across the ray since the last scan.
    slide: DVec2,
    count: f64,
    range: f64,
    first_ray: usize,
    taken: bool,
    /// Rays of earlier scans that saw its places free, and that saw them taken.
    free: u32,
    held: u32,
}

impl Cluster {
    fn centroid(&self) -> DVec2 {
        self.sum / self.count
    }
    /// How far the robot's own motion slid its centroid along what it hits
    /// since the last scan: a lone ray's hit point slides as the ray does; the
    /// centroid of k rays' hits on one thing, of which only the rays at its
    /// ends come and go, about 1/k as far.
    fn slide(&self) -> DVec2 {
        self.slide / (self.count * self.count)
    }
    /// The balance of its evidence, from -1 (its places were seen taken) to 1 (seen free); None without any.
    fn evidence(&self) -> Option<f64> {
        let all = self.free + self.held;
        (all > 0).then(|| (f64::from(self.free) - f64::from(self.held)) / f64::from(all))
    }
}

/// A robot's tracks of what its scans see, kept from step to step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracker {
    /// The live tracks.
    pub tracks: Vec<Track>,
    /// This step's clusters (scratch, kept for its memory).
    clusters: Vec<Cluster>,
    /// The pose of the last scan.
    last_pose: Option<Pose>,
    /// The direction (rad) and speed (m/s) of the last way out the yield took, while it lasts.
    pub last_way: Option<(f64, f64)>,
    /// The tracker's clock, s.
    clock: f64,
    /// The copies of earlier scans: pose and time of each.
    snapshots: Vec<(Pose, f64)>,
    /// Their ranges, one scan after another.
    snapshot_ranges: Vec<f64>,
}

impl Tracker {
    /// An empty tracker with room for `rays` clusters, so that it does not
    /// allocate once running.
    pub fn with_capacity(rays: usize) -> Tracker {
        Tracker {
            tracks: Vec::with_capacity(MAX_TRACKS),
            clusters: Vec::with_capacity(rays),
            snapshots: Vec::with_capacity(SNAPSHOTS),
            snapshot_ranges: Vec::with_capacity(SNAPSHOTS * rays),
            ..Tracker::default()
        }
    }

    /// One step of `dt` with the new `scan`: the tracks move on at their
    /// velocity, the scan's clusters are matched to them (nearest cluster
    /// first, each to the nearest free track inside the [`GATE`]), matched
    /// tracks are corrected, unmatched clusters start tracks, and tracks
    /// unseen for [`COAST_TIME`] are dropped. A ray that turns or moves with
    /// the robot slides its hit point along what it hits, even when that
    /// stands still: the slide across the ray is added to the track's
    /// predicted position before the correction, so that it is not taken
    /// for motion (exact on a surface square to the ray).
    pub fn update(&mut self, scan: &Scan, envelope: f64, dt: f64, team: Option<Team>) {
        self.clock += dt;
        self.cluster(scan, envelope, team);
        self.weigh_evidence(scan);
        let gamma = 1.0 - libm::exp(-dt / EVIDENCE_TIME);
        for t in &mut self.tracks {
            t.position += t.velocity * dt;
            t.age += dt;
            t.unseen += dt;
        }
        // Benedict-Bordner: the velocity gain of the least squared error for a given position gain.
        let gains = |tau: f64| {
            let alpha = 1.0 - libm::exp(-dt / tau);
            (alpha, alpha * alpha / (2.0 - alpha))
        };
        let eye = scan.pose.position;
        let spacing = match scan.angles.as_slice() {
            [a, b, ..] => crate::sim::geometry::wrap_angle(b - a).abs(),
            _ => std::f64::consts::FRAC_PI_6,
        };
        let cross_time =
            SMOOTHING_TIME + (CROSS_SMOOTHING_TIME - SMOOTHING_TIME) * (spacing / std::f64::consts::FRAC_PI_6).min(1.0);
        let mut matched = 0u32;
        for c in &mut self.clusters {
            let mut best: Option<(f64, usize)> = None;
            for (i, t) in self.tracks.iter().enumerate() {
                // A place seen free is not where a standing track stood: what
                // comes out of it (from behind or out of a wall) starts a track of its own.
                if matched & (1 << i) != 0 || (t.evidence < 0.0 && c.evidence().is_some_and(|e| e > 0.0)) {
                    continue;
                }
                let d = (t.position + c.slide()).distance(c.centroid());
                if d < GATE && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, i));
                }
            }
            if let Some((_, i)) = best {
                matched |= 1 << i;
                c.taken = true;
                let t = &mut self.tracks[i];
                // A young track's filter starts quick and settles to its time constants.
                let young = |tau: f64| gains(tau.min(t.age.max(YOUNG_TIME)));
                let ((alpha, beta), (alpha_x, beta_x)) = (young(SMOOTHING_TIME), young(cross_time));
                t.position += c.slide();
                let r = c.centroid() - t.position;
                let sight = (c.centroid() - eye).normalize_or_zero();
                let (along, across) = (sight * r.dot(sight), r - sight * r.dot(sight));
                t.position += along * alpha + across * alpha_x;
                // A jump as rays come on and off what they hit moves the
                // position at once but feeds the velocity at most JUMP of it.
                let clip = |v: DVec2| v.clamp_length_max(JUMP);
                t.velocity =
                    (t.velocity + (clip(along) * beta + clip(across) * beta_x) / dt).clamp_length_max(MAX_TRACK_SPEED);
                t.unseen = 0.0;
                if let Some(e) = c.evidence() {
                    t.evidence += (e - t.evidence) * gamma;
                }
            }
        }
        // A track unseen this step whose place a ray now sees free is gone;
        // one hidden behind something coasts on (a moving one longer).
        for t in self.tracks.iter_mut().filter(|t| t.unseen > 0.0) {
            if let Some((j, rho, off)) = nearest_ray(&scan.angles, scan.pose, t.position) {
                if off < EVIDENCE_LATERAL && scan.ranges[j] > rho + EVIDENCE_MARGIN {
                    t.unseen = f64::INFINITY;
                }
            }
        }
        self.tracks.retain(|t| t.unseen < if t.was_moving { COAST_MOVING } else { COAST_TIME });
        for t in &mut self.tracks {
            if t.anchors[1].is_none_or(|(_, since)| t.age - since >= ANCHOR_EVERY - 1e-9) {
                t.anchors = [t.anchors[1], Some((t.position, t.age))];
            }
        }
        for t in self.tracks.iter_mut().filter(|t| t.unseen == 0.0) {
            t.was_moving = t.moving();
        }
        for c in self.clusters.iter().filter(|c| !c.taken) {
            if self.tracks.len() >= MAX_TRACKS {
                break;
            }
            let evidence = c.evidence().unwrap_or(0.0);
            let position = c.centroid();
            self.tracks.push(Track {
                position,
                velocity: DVec2::ZERO,
                age: 0.0,
                unseen: 0.0,
                evidence,
                was_moving: false,
                anchors: [None; 2],
                threat: false,
            });
        }
        self.snapshot(scan);
    }

    /// Keeps a copy of `scan` every [`SNAPSHOT_EVERY`] (the oldest of
    /// [`SNAPSHOTS`] makes room), while the scan's layout stays the same.
    fn snapshot(&mut self, scan: &Scan) {
        let n = scan.ranges.len();
        if !self.snapshots.is_empty() && self.snapshot_ranges.len() != self.snapshots.len() * n {
            self.snapshots.clear();
            self.snapshot_ranges.clear();
        }
        let newest = self.snapshots.iter().map(|s| s.1).fold(f64::NEG_INFINITY, f64::max);
        if self.clock - newest < SNAPSHOT_EVERY - 1e-9 {
            return;
        }
        if self.snapshots.len() < SNAPSHOTS {
            self.snapshots.push((scan.pose, self.clock));
            self.snapshot_ranges.extend_from_slice(&scan.ranges);
        } else {
            let (k, _) =
                self.snapshots
                    .iter()
                    .enumerate()
                    .fold((0, f64::INFINITY), |b, (k, s)| if s.1 < b.1 { (k, s.1) } else { b });
            self.snapshots[k] = (scan.pose, self.clock);
            self.snapshot_ranges[k * n..(k + 1) * n].copy_from_slice(&scan.ranges);
        }
    }

    /// Counts, for each cluster, the rays of the copies at least
    /// [`EVIDENCE_AGE`] old that passed within [`EVIDENCE_LATERAL`] of one of
    /// its hit points (its first, middle and last ray's): those that went on
    /// beyond it by [`EVIDENCE_MARGIN`] saw its place free, those that ended
    /// within the margin of it saw it taken. The scan's rays are taken to be
    /// evenly spaced, as both layouts are.
    fn weigh_evidence(&mut self, scan: &Scan) {
        let n = scan.ranges.len();
        if n < 2 || self.snapshot_ranges.len() != self.snapshots.len() * n {
            return;
        }
        for c in &mut self.clusters {
            let count = c.count as usize;
            for j in [c.first_ray, c.first_ray + count / 2, c.first_ray + count.saturating_sub(1)] {
                let h = scan.hit_point(j % n);
                for (k, &(pose, at)) in self.snapshots.iter().enumerate() {
                    if self.clock - at < EVIDENCE_AGE - 1e-9 {
                        continue;
                    }
                    let Some((i, rho, off)) = nearest_ray(&scan.angles, pose, h) else { continue };
                    if off > EVIDENCE_LATERAL {
                        continue;
                    }
                    let range = self.snapshot_ranges[k * n + i];
                    if range > rho + EVIDENCE_MARGIN {
                        c.free += 1;
                    } else if (range - rho).abs() <= EVIDENCE_MARGIN {
                        c.held += 1;
                    }
                }
            }
        }
    }

    /// Cuts the scan's hits off the known map (within `envelope`) into
    /// clusters, nearest first; with sharing on, hits on teammates are left out.
    fn cluster(&mut self, scan: &Scan, envelope: f64, team: Option<Team>) {
        self.clusters.clear();
        let n = scan.ranges.len();
        let last = self.last_pose.replace(scan.pose).unwrap_or(scan.pose);
        // Where the end of ray j at range d moved since the last scan, across the ray.
        let slide = |j: usize, d: f64| {
            let u = DVec2::from_angle(scan.pose.theta + scan.angles[j]);
            let moved = scan.pose.position - last.position + (u - DVec2::from_angle(last.theta + scan.angles[j])) * d;
            moved - u * moved.dot(u)
        };
        let seen = |j: usize| {
            let d = scan.ranges[j];
            d.is_finite()
                && d < envelope
                && scan.hit(j) != Hit::Known
                // With sharing on, a hit on a teammate is known for one: it
                // lies on a broadcast disc. (The ray's own record of what it
                // hit says the same, and is cheaper than matching the point.)
                && !(team.is_some() && scan.hit(j) == Hit::Robot)
        };
        let mut previous: Option<DVec2> = None;
        for j in 0..n {
            if !seen(j) {
                previous = None;
                continue;
            }
            let (h, d) = (scan.hit_point(j), scan.ranges[j]);
            match (previous, self.clusters.last_mut()) {
                (Some(q), Some(c)) if q.distance(h) < CLUSTER_GAP => {
                    c.sum += h;
                    c.slide += slide(j, d);
                    c.count += 1.0;
                    c.range = c.range.min(d);
                }
                _ => self.clusters.push(Cluster {
                    sum: h,
                    slide: slide(j, d),
                    count: 1.0,
                    range: d,
                    first_ray: j,
                    taken: false,
                    free: 0,
                    held: 0,
                }),
            }
            previous = Some(h);
        }
        // A full turn of rays: the last cluster and the first are one when
        // the last ray and the first are neighbours and their points are close.
        if self.clusters.len() >= 2 && n >= 3 && seen(0) && seen(n - 1) {
            let spacing = (scan.angles[1] - scan.angles[0]).abs();
            let wrap = crate::sim::geometry::wrap_angle(scan.angles[0] - scan.angles[n - 1]).abs();
            if wrap <= 1.5 * spacing && scan.hit_point(0).distance(scan.hit_point(n - 1)) < CLUSTER_GAP {
                if let Some(end) = self.clusters.pop() {
                    let c = &mut self.clusters[0];
                    (c.sum, c.slide, c.count) = (c.sum + end.sum, c.slide + end.slide, c.count + end.count);
                    c.range = c.range.min(end.range);
                }
            }
        }
        self.clusters.sort_unstable_by(|a, b| a.range.total_cmp(&b.range).then(a.first_ray.cmp(&b.first_ray)));
    }
}

/// The ray of `angles` (evenly spaced, as both layouts are) cast from
/// `pose` that passes nearest to `point`: its index, the distance from the
/// pose to the point along it, and how far the point lies off it; None when
/// no ray points that way.
fn nearest_ray(angles: &[f64], pose: Pose, point: DVec2) -> Option<(usize, f64, f64)> {
    let n = angles.len();
    if n < 2 {
        return None;
    }
    let (a0, step) = (angles[0], crate::sim::geometry::wrap_angle(angles[1] - angles[0]));
    if step == 0.0 {
        return None;
    }
    let full = (step.abs() * n as f64 - std::f64::consts::TAU).abs() < 1e-6;
    let rel = point - pose.position;
    let rho = rel.length();
    let b = crate::sim::geometry::wrap_angle(rel.to_angle() - pose.theta);
    let i = libm::round(crate::sim::geometry::wrap_angle(b - a0) / step) as i64;
    let i = if full { i.rem_euclid(n as i64) } else { i };
    if !(0..n as i64).contains(&i) {
        return None;
    }
    let off = crate::sim::geometry::wrap_angle(angles[i as usize] - b);
    (libm::cos(off) > 0.0).then(|| (i as usize, rho * libm::cos(off), (rho * libm::sin(off)).abs()))
}

/// A way out the yield tries: turn by `turn` (rad, at the top turn rate,
/// with the wheels' saturation), then drive straight at `speed` (m/s,
/// negative backwards) for at most `free` metres, then stand.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Way {
    turn: f64,
    speed: f64,
    free: f64,
}

/// Where a robot at `pose` taking `way` is after `t` seconds.
fn follow(p: &Params, pose: Pose, way: Way, t: f64) -> DVec2 {
    let wmax = p.robot.max_angular_speed;
    let turning = saturate(p, way.speed, wmax * way.turn.signum());
    let (v1, w1) = (turning.v, turning.w);
    let t_turn = if way.turn == 0.0 || w1 == 0.0 { 0.0 } else { (way.turn / w1).abs() };
    let t1 = t.min(t_turn);
    let mut at = arc(pose, v1, w1, t1);
    if t > t_turn {
        let heading = pose.theta + way.turn;
        let run = (way.speed.abs() * (t - t_turn)).min(way.free.max(0.0));
        at += DVec2::from_angle(heading) * (run * way.speed.signum());
    }
    at
}

/// The position after `t` seconds of constant V = `v` and ω = `w` from `pose` (the exact arc).
fn arc(pose: Pose, v: f64, w: f64, t: f64) -> DVec2 {
    if w.abs() < 1e-9 {
        return pose.position + DVec2::from_angle(pose.theta) * (v * t);
    }
    let r = v / w;
    let (s0, c0) = (libm::sin(pose.theta), libm::cos(pose.theta));
    let (s1, c1) = (libm::sin(pose.theta + w * t), libm::cos(pose.theta + w * t));
    pose.position + DVec2::new(r * (s1 - s0), -r * (c1 - c0))
}

/// How far the robot that senses `s` can drive straight along the world
/// direction `heading`, m: to the known map's walls (three rays, from its
/// centre and from either side), to the scan's hits in its path and, with
/// sharing on, to its teammates' discs, less its footprint and a 2 cm
/// margin; at most `reach`.
pub fn free_along(p: &Params, s: &Sensed, heading: f64, reach: f64) -> f64 {
    let (fp, pose, scan) = (p.robot.footprint_radius, s.pose, s.scan);
    let ahead = DVec2::from_angle(heading);
    let side = DVec2::new(-ahead.y, ahead.x);
    let mut free = reach;
    if let Some(g) = s.map {
        for off in [-0.9 * fp, 0.0, 0.9 * fp] {
            let from = pose.position + side * off;
            if let Some(d) = crate::sim::lidar::cast_grid(g, from, ahead, reach + fp + 0.02) {
                free = free.min(d - fp - 0.02);
            }
        }
    }
    for j in 0..scan.ranges.len() {
        if !scan.ranges[j].is_finite() {
            continue;
        }
        let rel = scan.hit_point(j) - pose.position;
        let (along, lateral) = (rel.dot(ahead), rel.dot(side).abs());
        if along > 0.0 && lateral < fp + 0.02 {
            free = free.min(along - fp - 0.02);
        }
    }
    if let Some(team) = s.team {
        for off in [-0.9 * fp, 0.0, 0.9 * fp] {
            if let Some(d) = team.first_mate(pose.position + side * off, ahead, reach + fp + 0.02) {
                free = free.min(d - fp - 0.02);
            }
        }
    }
    free.max(0.0)
}

/// The turns the yield tries, rad.
const TURNS: [f64; 5] = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_2,
];
/// The speeds it tries after the turn, as shares of the top speed.
const SPEEDS: [f64; 4] = [1.0, 0.5, -0.5, -1.0];
/// How much later another way must meet a threat to replace the way kept from the last step, s.
pub const COMMIT: f64 = 0.5;
/// With the LiDAR only, a track must be this much faster than the robots'
/// top speed to be yielded to: anything slower may be a teammate, which
/// avoids by itself.
pub const LIDAR_ONLY_SPEED_FACTOR: f64 = 1.1;

/// (first contact within the horizon, least gap) of a robot moving as
/// `at(t)` against every track the yield reckons with ([`Track::threat`]):
/// each is a point moving at its velocity, met inside an ellipse round it
/// that grows with time, by `reach` + [`SPREAD`] t along the line of sight
/// and `reach` + [`SPREAD_ACROSS`] t across it (the velocity is an
/// estimate); sampled every [`PREDICTION_STEP`] from now.
fn judge(tracker: &Tracker, reach: f64, horizon: f64, at: impl Fn(f64) -> DVec2) -> (Option<f64>, f64) {
    let steps = libm::ceil(horizon / PREDICTION_STEP - 1e-9) as usize;
    let mut least = f64::INFINITY;
    let eye = at(0.0);
    for k in 0..=steps {
        let t = (k as f64 * PREDICTION_STEP).min(horizon);
        let robot = at(t);
        for tr in tracker.tracks.iter().filter(|t| t.threat) {
            let sight = (tr.position - eye).normalize_or_zero();
            let d = robot - (tr.position + tr.velocity * t);
            let (along, across) = (d.dot(sight), d.perp_dot(sight));
            let (a, c) = (reach + SPREAD * t, reach + SPREAD_ACROSS * t);
            let gap = (libm::sqrt((along / a) * (along / a) + (across / c) * (across / c)) - 1.0) * a;
            least = least.min(gap);
            if gap < 0.0 {
                return (Some(t), least);
            }
        }
    }
    (None, least)
}

/// Whether the robot that senses `s` may yield at all. Without the team's
/// broadcast, a robot whose scan does not see behind it (the paper's seven
/// rays) cannot back out, knowing nothing of what is there, teammates
/// included; and braking alone does not keep it out of the way of what does
/// not avoid. It then neither tracks nor yields.
pub fn can_yield(s: &Sensed) -> bool {
    s.team.is_some() || s.scan.angles.iter().any(|a| a.abs() > 2.0 * std::f64::consts::FRAC_PI_3)
}

/// Marks the tracks the yield reckons with ([`Track::threat`]): those that
/// move ([`Track::moving`]) and are no teammate. With sharing on, the hits
/// on teammates made no track; with the LiDAR only, any track not faster
/// than [`LIDAR_ONLY_SPEED_FACTOR`] times the robots' top speed may be one.
/// True when there is any.
fn mark_threats(p: &Params, tracker: &mut Tracker, s: &Sensed) -> bool {
    let slowest = if s.team.is_some() { 0.0 } else { LIDAR_ONLY_SPEED_FACTOR * p.robot.max_linear_speed };
    let mut any = false;
    for t in &mut tracker.tracks {
        t.threat = t.moving() && t.velocity.length() > slowest;
        any |= t.threat;
    }
    any
}

/// The yield (see the module's text) for the robot that senses `s`, whose
/// controller chose `drive` (with Eq. (6) holding it when `held`): None
/// when `drive`, held at its V and ω, meets no threat within the horizon
/// `crossing_yield`, else the command of the way out it takes instead: of
/// standing still and of turning by 0, ±45° or ±90° and then driving
/// forwards or backwards at the top speed or half of it, as far as
/// [`free_along`] allows (forwards not while Eq. (6) holds the robot),
/// those that meet nothing within the horizon, the nearest to the command
/// (the difference of the velocities after the turn, plus 0.05 m/s a
/// radian of turn); when all meet something, the one that meets it latest,
/// then with the widest least gap. The way taken last step is kept while it
/// meets nothing.
pub fn yield_drive(
    p: &Params,
    tracker: &mut Tracker,
    s: &Sensed,
    drive: DriveCommand,
    held: bool,
    dt: f64,
) -> Option<DriveCommand> {
    let horizon = p.beyond_paper.crossing_yield;
    let reach = p.robot.footprint_radius + CLEARANCE;
    let pose = s.pose;
    if horizon <= 0.0
        || !can_yield(s)
        || !mark_threats(p, tracker, s)
        || judge(tracker, reach, horizon, |t| arc(pose, drive.v, drive.w, t)).0.is_none()
    {
        tracker.last_way = None;
        return None;
    }
    let way = choose(p, tracker, s, drive, held, reach, horizon);
    // Remembered as a direction of travel, so that the next step tries it first.
    let heading = pose.theta + way.turn + if way.speed < 0.0 { std::f64::consts::PI } else { 0.0 };
    tracker.last_way = (way.speed != 0.0).then_some((heading, way.speed.abs()));
    // Now: the turn at the top rate while it lasts longer than the step,
    // the rest of it in this step, and the straight drive.
    let wmax = p.robot.max_angular_speed;
    let speed = if way.free > 0.0 { way.speed } else { 0.0 };
    Some(saturate(p, speed, (way.turn / dt).clamp(-wmax, wmax)))
}

/// The way out [`yield_drive`] takes (see there).
fn choose(p: &Params, tracker: &Tracker, s: &Sensed, drive: DriveCommand, held: bool, reach: f64, horizon: f64) -> Way {
    let pose = s.pose;
    let vmax = p.robot.max_linear_speed;
    let wanted = DVec2::from_angle(pose.theta) * drive.v;
    let longest = vmax * horizon;
    let meets = |way: Way| judge(tracker, reach, horizon, |t| follow(p, pose, way, t));
    // The way taken last step, while it still meets nothing, is kept; when
    // it meets something, another must meet nothing, or meet it at least
    // COMMIT later, to replace it (two ways that meet at about the same time
    // would otherwise take turns, a step each, and the robot go nowhere).
    let mut kept: Option<(f64, Way)> = None;
    if let Some((heading, speed)) = tracker.last_way {
        let ahead = crate::sim::geometry::wrap_angle(heading - pose.theta);
        let (turn, speed) = if ahead.abs() <= std::f64::consts::FRAC_PI_2 {
            (ahead, speed)
        } else {
            (crate::sim::geometry::wrap_angle(ahead - std::f64::consts::PI), -speed)
        };
        let way = Way { turn, speed, free: free_along(p, s, heading, longest) };
        if !(speed > 0.0 && held && turn == 0.0) {
            match meets(way).0 {
                None => return way,
                Some(t) => kept = Some((t, way)),
            }
        }
    }
    // (meets nothing, first contact or horizon, least gap, cost, way) of the best so far.
    let mut best: Option<(bool, f64, f64, f64, Way)> = None;
    let mut consider = |way: Way| {
        let (hit, least) = meets(way);
        let velocity = DVec2::from_angle(pose.theta + way.turn) * way.speed;
        // Standing still first (braking, as the approach mode of Nav2's
        // collision monitor), then the way nearest the command.
        let cost = if way.speed == 0.0 { 0.0 } else { (velocity - wanted).length() + 0.05 * way.turn.abs() };
        let cand = (hit.is_none(), hit.unwrap_or(horizon), least, cost, way);
        let better = best.is_none_or(|b| match (cand.0, b.0) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => cand.3 < b.3,
            (false, false) => cand.1 > b.1 || (cand.1 == b.1 && cand.2 > b.2),
        });
        if better {
            best = Some(cand);
        }
    };
    let stand = Way { turn: 0.0, speed: 0.0, free: 0.0 };
    consider(stand);
    for turn in TURNS {
        let fwd = free_along(p, s, pose.theta + turn, longest);
        let back = free_along(p, s, pose.theta + turn + std::f64::consts::PI, longest);
        for share in SPEEDS {
            if share > 0.0 && held && turn == 0.0 {
                continue;
            }
            let free = if share > 0.0 { fwd } else { back };
            consider(Way { turn, speed: share * vmax, free });
        }
    }
    match (best, kept) {
        (Some((false, t, ..)), Some((k, way))) if t < k + COMMIT => way,
        (Some(b), _) => b.4,
        (None, _) => stand,
    }
}
