//! What a robot's own scans say moves: clusters of hits off the known map,
//! matched step to step into tracks with an alpha-beta filter, and the
//! evidence (earlier scans that saw their places free) that they move.

use super::{
    Team, ANCHOR_EVERY, CLUSTER_GAP, COAST_MOVING, COAST_TIME, CROSS_SMOOTHING_TIME, EVIDENCE_AGE, EVIDENCE_LATERAL,
    EVIDENCE_MARGIN, EVIDENCE_TIME, GATE, JUMP, MAX_TRACKS, MAX_TRACK_SPEED, MOVING_SPEED, SMOOTHING_TIME, SNAPSHOTS,
    SNAPSHOT_EVERY, STANDING_EVIDENCE, TRUST_AGE, WENT, WENT_AT_LEAST, YOUNG_TIME,
};
use crate::sim::kinematics::Pose;
use crate::sim::lidar::{RayHit, Scan};
use glam::DVec2;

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
    /// no teammate (see [`super::yield_drive`]).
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
    /// The time of the newest copy (the latest kept: the clock only moves
    /// on), None while there is none.
    newest: Option<f64>,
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
        for t in &mut self.tracks {
            t.position += t.velocity * dt;
            t.age += dt;
            t.unseen += dt;
        }
        self.correct(scan, dt);
        self.forget(scan);
        self.start_tracks();
        self.snapshot(scan);
    }

    /// Matches this step's clusters to the tracks (nearest cluster first,
    /// each to the nearest free track inside the [`GATE`]) and corrects the
    /// matched tracks through the alpha-beta filter.
    fn correct(&mut self, scan: &Scan, dt: f64) {
        if self.clusters.is_empty() || self.tracks.is_empty() {
            // Nothing to match.
            return;
        }
        let gamma = 1.0 - libm::exp(-dt / EVIDENCE_TIME);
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
    }

    /// Drops the tracks gone or unseen too long, moves the anchors on, and
    /// notes whether each track seen this step moved.
    fn forget(&mut self, scan: &Scan) {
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
    }

    /// Starts a track at each cluster no track took, while there is room.
    fn start_tracks(&mut self) {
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
    }

    /// Keeps a copy of `scan` every [`SNAPSHOT_EVERY`] (the oldest of
    /// [`SNAPSHOTS`] makes room), while the scan's layout stays the same.
    fn snapshot(&mut self, scan: &Scan) {
        let n = scan.ranges.len();
        if !self.snapshots.is_empty() && self.snapshot_ranges.len() != self.snapshots.len() * n {
            self.snapshots.clear();
            self.snapshot_ranges.clear();
            self.newest = None;
        }
        if self.clock - self.newest.unwrap_or(f64::NEG_INFINITY) < SNAPSHOT_EVERY - 1e-9 {
            return;
        }
        self.newest = Some(self.clock);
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
                && scan.hit(j) != RayHit::Known
                // With sharing on, a hit on a teammate is known for one: it
                // lies on a broadcast disc. (The ray's own record of what it
                // hit says the same, and is cheaper than matching the point.)
                && !(team.is_some() && scan.hit(j) == RayHit::Robot)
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
        if n >= 3 && seen(0) && seen(n - 1) {
            self.join_ends(scan);
        }
        self.clusters.sort_unstable_by(|a, b| a.range.total_cmp(&b.range).then(a.first_ray.cmp(&b.first_ray)));
    }

    /// A full turn of rays, both end rays seeing something: the last cluster
    /// and the first are one when the last ray and the first are neighbours
    /// and their points are close.
    fn join_ends(&mut self, scan: &Scan) {
        let n = scan.ranges.len();
        if self.clusters.len() >= 2 {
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
