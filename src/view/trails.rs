//! The robots' trails: their recorded positions, thinned, kept between frames.

use super::lod::FINE_TRAILS_UP_TO;
use crate::sim::world::World;
use glam::DVec2;

/// Trails drawn behind the robots: their recorded positions, thinned.
#[derive(Clone, Debug, Default)]
pub struct Trails {
    /// Per robot, the points so far.
    pub points: Vec<Vec<DVec2>>,
    rows: Vec<usize>,
    epoch: u64,
    steps: u64,
}

/// Points of a trail closer than this to the last one are skipped, m.
const TRAIL_STEP_M: f64 = 0.02;
/// The trail spacing of a crowd of more than [`FINE_TRAILS_UP_TO`] robots, m.
pub const CROWD_TRAIL_STEP_M: f64 = 0.1;
/// A trail longer than this many points is thinned to every other point.
const TRAIL_MAX_POINTS: usize = 2000;

impl Trails {
    /// Brings the trails up to the world's telemetry; `epoch` changes with every new world.
    pub fn update(&mut self, world: &World, epoch: u64) {
        let n = world.robots.len();
        if self.points.len() != n || self.epoch != epoch || world.steps() < self.steps {
            self.points = vec![Vec::new(); n];
            self.rows = vec![0; n];
            self.epoch = epoch;
        }
        self.steps = world.steps();
        let spacing = if n > FINE_TRAILS_UP_TO { CROWD_TRAIL_STEP_M } else { TRAIL_STEP_M };
        for (i, r) in world.robots.iter().enumerate() {
            let total = r.telemetry.len();
            if total < self.rows[i] {
                self.points[i].clear();
                self.rows[i] = 0;
            }
            let t = &mut self.points[i];
            for row in &r.telemetry[self.rows[i]..] {
                let p = DVec2::new(row.x, row.y);
                if t.last().is_none_or(|q| q.distance(p) > spacing) {
                    t.push(p);
                }
            }
            self.rows[i] = total;
            if t.len() > TRAIL_MAX_POINTS {
                let last = t.len() - 1;
                let mut k = 0;
                t.retain(|_| {
                    let keep = k % 2 == 0 || k == last;
                    k += 1;
                    keep
                });
            }
        }
    }
}
