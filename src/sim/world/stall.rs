//! Stalls resolved (beyond the paper, `stall_time`): a robot that has hardly
//! moved for a while, with something the planner did not know inside its
//! security zone, replans around what its LiDAR sees, on a copy of the
//! inflated known map, as Nav2's recoveries clear and re-plan a blocked path.
//! Every controller gets the same rule; with `stall_time` = 0 nothing here runs.

use super::maps::StaticMaps;
use super::replan::{replan, Replanner};
use super::{Robot, World};
use crate::sim::lidar::RayHit;
use crate::sim::params::Params;
use glam::DVec2;

/// Net displacement below which a robot is not making progress, m.
pub const STALL_DISTANCE: f64 = 0.1;
/// How many sensed points of unknown static obstacles a robot remembers for its replans.
pub const REMEMBERED_POINTS: usize = 256;

/// A robot's watch for stalls: where it stood when the watch last restarted,
/// and the points of unknown static obstacles its scans have met (a ring of
/// the latest [`REMEMBERED_POINTS`]), which its replans keep clear of.
#[derive(Clone, Debug, PartialEq)]
pub struct StallWatch {
    /// Time the watch restarted, s.
    pub since: f64,
    /// Position then.
    pub anchor: DVec2,
    /// True while the robot waits stalled: from half the stall time without
    /// progress, blocked by something unforeseen, until it has moved again.
    pub stalled: bool,
    /// Stalls detected so far (each tries a replan).
    pub stalls: u32,
    /// Replans that found a path.
    pub replans: u32,
    /// Remembered points of unknown static obstacles.
    pub seen: Vec<DVec2>,
    /// The least path length left to the goal so far, m (the progress watch of `progress_time`).
    pub best_left: f64,
    /// When the path length left last fell by [`STALL_DISTANCE`], s.
    pub progress_since: f64,
    /// When the progress watch last replanned, s.
    pub progress_replanned: f64,
    /// Replans of the progress watch: no progress along the path, or far off it.
    pub progress_replans: u32,
    /// The robot gives way until this time, s (`yield_time`).
    pub yield_until: f64,
    /// The arc length its reference point is held at while it gives way, m.
    pub yield_at: f64,
    /// Added to the held reference point while it waits for a passage
    /// (`passage_aside`): off the passage's line, so that the one going
    /// first can come out; zero otherwise, m.
    pub yield_aside: DVec2,
    /// Times it gave way.
    pub yields: u32,
    /// When it last replanned (either watch), s.
    pub replanned_at: f64,
    /// Where the next remembered point goes once the ring is full.
    next: usize,
}

impl StallWatch {
    /// A watch started at `anchor` at time 0; `remember` reserves the ring
    /// (so that a running world does not allocate for it).
    ///
    /// ```
    /// use avi_playground::sim::world::{StallWatch, REMEMBERED_POINTS};
    /// use glam::DVec2;
    ///
    /// let w = StallWatch::new(DVec2::new(1.0, 2.0), true);
    /// assert_eq!((w.anchor, w.since, w.stalled, w.stalls), (DVec2::new(1.0, 2.0), 0.0, false, 0));
    /// assert!(w.seen.is_empty() && w.seen.capacity() >= REMEMBERED_POINTS);
    /// ```
    pub fn new(anchor: DVec2, remember: bool) -> Self {
        let seen = Vec::with_capacity(if remember { REMEMBERED_POINTS } else { 0 });
        StallWatch {
            since: 0.0,
            anchor,
            stalled: false,
            stalls: 0,
            replans: 0,
            seen,
            best_left: f64::INFINITY,
            progress_since: 0.0,
            progress_replanned: f64::NEG_INFINITY,
            progress_replans: 0,
            yield_until: f64::NEG_INFINITY,
            yield_at: 0.0,
            yield_aside: DVec2::ZERO,
            yields: 0,
            replanned_at: f64::NEG_INFINITY,
            next: 0,
        }
    }

    fn remember(&mut self, p: DVec2, cell: f64) {
        if self.seen.iter().any(|q| q.distance_squared(p) < cell * cell) {
            return;
        }
        if self.seen.len() < REMEMBERED_POINTS {
            self.seen.push(p);
        } else {
            self.seen[self.next] = p;
            self.next = (self.next + 1) % REMEMBERED_POINTS;
        }
    }
}

/// What the layer beyond the paper is doing with a robot now (for the page's
/// markers and legend; it changes nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerState {
    /// Nothing: the robot follows its path, or is at its goal.
    Following,
    /// No progress for half the progress watch's time, or stalled: it waits.
    Waiting,
    /// It replanned within the last two seconds.
    Replanning,
    /// It gives way: to a robot (the right of way: its reference point is held back),
    /// or to a moving thing (the crossing yield).
    Yielding,
}

impl LayerState {
    /// The name the page shows.
    ///
    /// ```
    /// use avi_playground::sim::world::LayerState;
    ///
    /// assert_eq!(LayerState::Yielding.name(), "yielding");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            LayerState::Following => "following",
            LayerState::Waiting => "waiting",
            LayerState::Replanning => "replanning",
            LayerState::Yielding => "yielding",
        }
    }
}

impl Robot {
    /// What the layer beyond the paper is doing with this robot at time `t`.
    ///
    /// ```
    /// use avi_playground::formats::presets;
    /// use avi_playground::sim::world::{LayerState, World};
    ///
    /// let world = World::new(&presets::load("corridor").unwrap().world_spec());
    /// let r = &world.robots[0];
    /// assert_eq!(r.layer_state(&world.params, world.time()), LayerState::Following, "at the start");
    /// ```
    pub fn layer_state(&self, p: &Params, t: f64) -> LayerState {
        let w = &self.stall;
        if self.reached || self.path.is_none() {
            LayerState::Following
        } else if w.yield_until > t || self.yielding {
            LayerState::Yielding
        } else if t - w.replanned_at < 2.0 {
            LayerState::Replanning
        } else if w.stalled
            || (p.beyond_paper.progress_time > 0.0 && t - w.progress_since >= 0.5 * p.beyond_paper.progress_time)
        {
            LayerState::Waiting
        } else {
            LayerState::Following
        }
    }
}

impl World {
    /// Resolves stalls at the end of a step (after [`World::evaluate`]):
    /// the stall replans of `stall_time`, then the progress watch of `progress_time`.
    pub(super) fn resolve_stalls(&mut self) {
        if self.params.beyond_paper.passage_width > 0.0 && self.params.beyond_paper.share_state > 0.0 {
            self.keep_passages();
        }
        if self.params.beyond_paper.yield_time > 0.0 && self.params.beyond_paper.share_state > 0.0 {
            self.give_way();
        }
        let stall_time = self.params.beyond_paper.stall_time;
        let progress_time = self.params.beyond_paper.progress_time;
        if stall_time <= 0.0 && progress_time <= 0.0 {
            return;
        }
        let World { params: p, maps, robots, scratch, time, .. } = self;
        let t = *time;
        let envelope = p.sensing.sensing_envelope;
        for (r, _) in robots.iter_mut().zip(&scratch.active).filter(|(r, &a)| a && !r.reached) {
            if progress_time > 0.0 {
                if t - r.stall.progress_since >= 0.5 * progress_time {
                    // Without progress, the robot remembers the unknown obstacles it sees
                    // (as the stall watch does), so that its replans keep clear of them.
                    remember_unknown(r, maps.inflated.resolution(), envelope);
                }
                if let Some(why) = watch_progress(p, r, t) {
                    replan(p, maps, &mut scratch.replanner, r, why == Why::NoProgress, t);
                }
            }
            if stall_time > 0.0 {
                watch_stall(p, maps, &mut scratch.replanner, r, t, stall_time);
            }
        }
    }
}

/// The stall watch of `stall_time` for robot `r` at time `t`: a robot that
/// has moved less than [`STALL_DISTANCE`] for half of it remembers the
/// unknown obstacles it sees and, with something unforeseen in its security
/// zone, shows as stalled; after all of it, it replans round what it has seen.
fn watch_stall(p: &Params, maps: &StaticMaps, rp: &mut Replanner, r: &mut Robot, t: f64, stall_time: f64) {
    let pos = r.pose.position;
    let w = &mut r.stall;
    // Ground the crossing yield made (beyond the paper) is not progress:
    // while it yields, the watch moves its anchor along without restarting.
    if r.yielding {
        w.anchor = pos;
        return;
    }
    if pos.distance(w.anchor) > STALL_DISTANCE {
        (w.since, w.anchor, w.stalled) = (t, pos, false);
        return;
    }
    let waited = t - w.since;
    if waited < 0.5 * stall_time {
        return;
    }
    remember_unknown(r, maps.inflated.resolution(), p.sensing.sensing_envelope);
    let w = &mut r.stall;
    let blocked = r.scan.unforeseen_within(p.sensing.security_zone);
    // Half-way through, a blocked robot shows as stalled (it waits;
    // the page rings it), until it has moved again.
    w.stalled |= blocked;
    if waited < stall_time {
        return;
    }
    (w.since, w.anchor) = (t, pos);
    if !blocked {
        return;
    }
    w.stalls += 1;
    if replan(p, maps, rp, r, true, t) {
        r.stall.replans += 1;
    }
}

/// While it waits, a robot remembers where its rays meet unknown obstacles
/// (once a `cell`, within the sensing `envelope`), placed from the pose it sensed from.
fn remember_unknown(r: &mut Robot, cell: f64, envelope: f64) {
    for j in 0..r.scan.ranges.len() {
        if r.scan.ranges[j] < envelope && r.scan.hit(j) == RayHit::Unknown {
            r.stall.remember(r.scan.hit_point(j), cell);
        }
    }
}

/// Why the progress watch replans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Why {
    /// No progress along the path for `progress_time`.
    NoProgress,
    /// Farther than `off_path_replan` from the path.
    OffPath,
}

/// The progress watch (beyond the paper, `progress_time`): why robot `r`
/// should replan now, at time `t`, if it should: the path length left to its goal has
/// not fallen by [`STALL_DISTANCE`] for `progress_time`, whatever holds it
/// (robots, moving things, walls known or not, its own turning or
/// dithering), or it is farther than `off_path_replan` from its path with no
/// progress for a third of `progress_time`, at most once every half `progress_time`.
fn watch_progress(p: &Params, r: &mut Robot, t: f64) -> Option<Why> {
    let path = r.path.as_ref()?;
    let b = &p.beyond_paper;
    let w = &mut r.stall;
    let left = path.length() - r.reference.s_robot;
    if left < w.best_left - STALL_DISTANCE {
        (w.best_left, w.progress_since) = (left, t);
    }
    let stuck = t - w.progress_since >= b.progress_time;
    // Far off the path and not getting closer to the goal for a third of the
    // watch's time (a robot pushed aside in a crowd that still makes way does not replan).
    let off = b.off_path_replan > 0.0
        && r.ref_state.cross_track.abs() > b.off_path_replan
        && t - w.progress_since >= b.progress_time / 3.0
        && t - w.progress_replanned >= 0.5 * b.progress_time;
    if !(stuck || off) {
        return None;
    }
    (w.progress_since, w.progress_replanned, w.best_left) = (t, t, f64::INFINITY);
    w.progress_replans += 1;
    Some(if stuck { Why::NoProgress } else { Why::OffPath })
}
