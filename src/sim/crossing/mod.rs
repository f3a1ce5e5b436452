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

use crate::sim::discs::DiscSet;
use glam::DVec2;

mod tracker;
mod way_out;

pub use tracker::{Track, Tracker};
pub use way_out::{can_yield, free_along, yield_drive, COMMIT, LIDAR_ONLY_SPEED_FACTOR};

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

/// The angles of the crossing yield's own scan (`tracking_rays`): `rays`
/// rays evenly round the robot, the first straight ahead (empty for 0).
///
/// ```
/// let a = avi_playground::sim::crossing::tracking_angles(4.0);
/// assert_eq!(a.len(), 4);
/// assert!(a[0] == 0.0 && (a[2].abs() - std::f64::consts::PI).abs() < 1e-12, "ahead, ..., behind");
/// assert!(avi_playground::sim::crossing::tracking_angles(0.0).is_empty());
/// ```
pub fn tracking_angles(rays: f64) -> Vec<f64> {
    let n = tracking_angles_count(rays);
    (0..n).map(|i| crate::sim::geometry::wrap_angle(std::f64::consts::TAU * i as f64 / n as f64)).collect()
}

/// How many angles [`tracking_angles`] gives for `rays`.
pub fn tracking_angles_count(rays: f64) -> usize {
    rays.max(0.0).round() as usize
}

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

/// Beyond the paper (`parked_yield`): the command of a robot parked at its
/// goal, which senses `s`. It stands, or drives back at the reference speed
/// once farther than the goal tolerance from its goal; and, with the
/// crossing yield on, it keeps its tracker and yields ([`yield_drive`]) to a
/// disc that would meet that command within the horizon. True when it yields.
pub fn parked_drive(
    p: &crate::sim::params::Params,
    s: &crate::sim::controller::Sensed,
    tracker: &mut Tracker,
    dt: f64,
) -> (crate::sim::kinematics::DriveCommand, bool) {
    use crate::sim::kinematics::{saturate, track};
    let to = s.goal - s.pose.position;
    let drive = if to.length() > p.evaluation.goal_tolerance {
        let v_c = to.normalize() * p.tracking.nominal_speed.min(to.length());
        track(p, v_c, s.pose.theta, true, s.last_w)
    } else {
        saturate(p, 0.0, 0.0)
    };
    if p.beyond_paper.crossing_yield > 0.0 && can_yield(s) {
        tracker.update(s.track, p.sensing.sensing_envelope, dt, s.team);
        if let Some(d) = yield_drive(p, tracker, s, drive, false, dt) {
            return (d, true);
        }
    }
    (drive, false)
}
