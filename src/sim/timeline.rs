//! Time that scrubs: one run, or the two runs of compare mode, stepped in
//! lockstep, with snapshots of the worlds kept every few simulated seconds so
//! that any earlier moment can be shown again exactly. Seeking restores the
//! nearest snapshot at or before the moment and simulates forward from it;
//! the core is deterministic, so the state reached equals the first pass's
//! bit for bit.
//!
//! Snapshots hold the worlds without their telemetry: the one copy of the
//! telemetry lives in the running worlds, is cut back to the moment sought
//! and grows again as the run goes forward. Memory stays bounded: when the
//! snapshots would pass [`SNAPSHOT_BUDGET_BYTES`] (or [`MAX_SNAPSHOTS`]), the
//! interval between them doubles and every other one is dropped.

use crate::sim::world::World;

/// The first interval between snapshots, simulated seconds.
pub const SNAPSHOT_EVERY_S: f64 = 2.0;
/// Most snapshots kept at once.
pub const MAX_SNAPSHOTS: usize = 64;
/// The snapshots' estimated memory is kept under this many bytes (all worlds together).
pub const SNAPSHOT_BUDGET_BYTES: usize = 48 << 20;

/// The worlds at one moment, their telemetry left out.
#[derive(Clone, Debug)]
struct Snapshot {
    /// Lockstep steps taken at this moment.
    at: u64,
    /// The worlds, telemetry emptied.
    worlds: Vec<World>,
    /// Per world, per robot: telemetry rows recorded up to this moment.
    rows: Vec<Vec<usize>>,
}

/// The run's history: lockstep steps so far, the furthest reached, the snapshots.
#[derive(Clone, Debug)]
pub struct Timeline {
    dt: f64,
    duration: f64,
    at: u64,
    furthest: u64,
    every: u64,
    cap: usize,
    snaps: Vec<Snapshot>,
}

/// A rough count of the bytes a copy of `w` without its telemetry holds:
/// the robots (paths, scans, stall memory) and the dynamic obstacles.
pub fn approx_bytes(w: &World) -> usize {
    use std::mem::size_of;
    let path = |p: &Option<crate::sim::path::Path>| p.as_ref().map_or(0, |p| p.points().len() * 24);
    let robots: usize = w
        .robots
        .iter()
        .map(|r| {
            size_of::<crate::sim::world::Robot>()
                + path(&r.planned)
                + path(&r.path)
                + r.scan.ranges.len() * 48
                + r.stall.seen.capacity() * 16
        })
        .sum();
    let dynamic: usize =
        w.dynamic.iter().map(|d| size_of::<crate::sim::obstacles::DynamicObstacle>() + d.waypoints.len() * 24).sum();
    size_of::<World>() + robots + dynamic
}

/// True when every world's run is over (see [`World::finished`]).
pub fn all_finished<'a>(worlds: impl IntoIterator<Item = &'a World>, dt: f64, duration: f64) -> bool {
    worlds.into_iter().all(|w| w.finished(dt, duration))
}

impl Timeline {
    /// The history of `worlds` at their start, stepped at `dt` up to `duration` s.
    pub fn new(worlds: &mut [&mut World], dt: f64, duration: f64) -> Timeline {
        let every = (SNAPSHOT_EVERY_S / dt).round().max(1.0) as u64;
        let bytes: usize = worlds.iter().map(|w| approx_bytes(w)).sum();
        let cap = (SNAPSHOT_BUDGET_BYTES / bytes.max(1)).clamp(2, MAX_SNAPSHOTS);
        let mut t = Timeline { dt, duration, at: 0, furthest: 0, every, cap, snaps: Vec::new() };
        t.snaps.push(Self::take(0, worlds));
        t
    }

    /// The same history keeping at most `cap` snapshots (at least 2): a
    /// tighter bound than the memory budget's, to thin out sooner.
    pub fn with_cap(mut self, cap: usize) -> Timeline {
        self.cap = cap.max(2);
        self.thin();
        self
    }

    /// Copies the worlds without their telemetry (taken out and put back, never copied).
    fn take(at: u64, worlds: &mut [&mut World]) -> Snapshot {
        let mut copies = Vec::with_capacity(worlds.len());
        let mut rows = Vec::with_capacity(worlds.len());
        for w in worlds.iter_mut() {
            let kept: Vec<_> = w.robots.iter_mut().map(|r| std::mem::take(&mut r.telemetry)).collect();
            copies.push((**w).clone());
            rows.push(kept.iter().map(Vec::len).collect());
            for (r, t) in w.robots.iter_mut().zip(kept) {
                r.telemetry = t;
            }
        }
        Snapshot { at, worlds: copies, rows }
    }

    /// Lockstep steps taken to the moment shown.
    pub fn at(&self) -> u64 {
        self.at
    }
    /// The most lockstep steps reached so far (the timeline's end).
    pub fn furthest(&self) -> u64 {
        self.furthest
    }
    /// Snapshots kept now.
    pub fn snapshots(&self) -> usize {
        self.snaps.len()
    }
    /// Steps between snapshots now (it doubles as the run grows).
    pub fn every(&self) -> u64 {
        self.every
    }
    /// The most snapshots this run keeps (from the memory budget).
    pub fn cap(&self) -> usize {
        self.cap
    }
    /// The snapshots' estimated memory, bytes.
    pub fn snapshot_bytes(&self) -> usize {
        self.snaps.iter().flat_map(|s| &s.worlds).map(approx_bytes).sum()
    }

    /// Takes up to `n` lockstep steps: each world not yet finished steps once
    /// (a finished world waits, as a single run stops); none once all are
    /// finished. Returns the steps taken.
    pub fn step(&mut self, worlds: &mut [&mut World], n: u64) -> u64 {
        let (dt, duration) = (self.dt, self.duration);
        let mut taken = 0;
        while taken < n && !all_finished(worlds.iter().map(|w| &**w), dt, duration) {
            for w in worlds.iter_mut() {
                if !w.finished(dt, duration) {
                    w.step(dt);
                }
            }
            taken += 1;
            self.at += 1;
            self.furthest = self.furthest.max(self.at);
            if self.at.is_multiple_of(self.every) && self.snaps.last().is_none_or(|s| s.at < self.at) {
                self.snaps.push(Self::take(self.at, worlds));
                self.thin();
            }
        }
        taken
    }

    /// Over the cap: double the interval and keep only the snapshots on it.
    fn thin(&mut self) {
        while self.snaps.len() > self.cap {
            self.every *= 2;
            let every = self.every;
            self.snaps.retain(|s| s.at.is_multiple_of(every));
        }
    }

    /// Shows the moment `target` lockstep steps in (at most [`Timeline::furthest`]):
    /// going forward, steps on from the moment shown; going back, restores the
    /// latest snapshot at or before `target`, cuts the telemetry back to it and
    /// steps forward to `target`. Returns the steps now shown.
    pub fn seek(&mut self, worlds: &mut [&mut World], target: u64) -> u64 {
        let target = target.min(self.furthest);
        if target < self.at {
            // Snapshots after the moment shown would need telemetry that is cut away.
            self.snaps.retain(|s| s.at <= target);
            let Some(s) = self.snaps.last() else { return self.at };
            for ((w, copy), rows) in worlds.iter_mut().zip(&s.worlds).zip(&s.rows) {
                let mut kept: Vec<_> = w.robots.iter_mut().map(|r| std::mem::take(&mut r.telemetry)).collect();
                **w = copy.clone();
                for ((r, t), &n) in w.robots.iter_mut().zip(kept.iter_mut()).zip(rows) {
                    t.truncate(n);
                    r.telemetry = std::mem::take(t);
                }
            }
            self.at = s.at;
        }
        self.step(worlds, target - self.at);
        self.at
    }
}
