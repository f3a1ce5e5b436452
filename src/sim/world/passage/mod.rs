//! One way at a time through narrow passages (beyond the paper,
//! `passage_width`; needs `share_state`). A door or a gap narrower than
//! `passage_width` on a robot's path is a passage. Robots coming at it from
//! opposite sides settle who goes first before they meet in it, by a total
//! order that every robot computes alike from the broadcast state: a robot
//! already in the passage goes first, then (with `passage_follow`) one
//! admitted in the last step, then the one that came near it first (first
//! come, first served: the order does not change while robots wait),
//! then the one nearer its entry, then the lower index. The others wait
//! `passage_hold` (or `yield_distance`) before their entry (their reference
//! point held there, as the right of way holds it), so that the one going
//! first can come out.
//! Robots going the same way follow each other through: with
//! `passage_follow`, the claims are settled in order and a claim waits only
//! for one that goes (or has run out of patience), and with `passage_aside`
//! the robots that wait hold off the passage's line (`queue.rs`).

mod find;
mod queue;

use super::{Robot, World};
use find::find_passages_far;
pub use find::{find_passages, Passage};
use glam::DVec2;
use queue::{admit_in_order, aside, on_the_left};

/// A robot counts as in a passage from this far before its entry, m (past it, it is committed).
const COMMITTED_M: f64 = 0.15;
/// A robot looks this many hold distances ([`hold_distance`]) ahead along its path for its next passage.
const LOOK_AHEAD: f64 = 2.5;
/// A wait is settled again every step: the hold lasts a moment past the step's end, s.
const HELD_S: f64 = 1e-6;
/// A robot claims one passage at most this long, s; then it goes on regardless
/// (the progress watch and the right of way take over).
pub const MAX_WAIT_S: f64 = 60.0;

/// A robot's passages and its wait for the next one.
#[derive(Clone, Debug, PartialEq)]
pub struct Passages {
    /// The narrow stretches of its path, in order along it.
    pub list: Vec<Passage>,
    /// The time of the plan they were found on (`StallWatch::replanned_at`); NaN before any.
    pub of_plan: f64,
    /// Since when it has been near its next passage, s (NaN while it is not).
    pub near_since: f64,
    /// The passage (its index in the list) whose claim was admitted in the
    /// last step (`passage_follow`): on it the robot keeps its place before
    /// the claims that wait, as long as its claim lasts.
    pub went: Option<usize>,
    /// The last hold aside worked out (`passage_aside`): for the passage, the
    /// hold point's arc length (its bits) and the side, the offset; none on a new plan.
    aside: Option<((usize, u64, bool), DVec2)>,
    /// The last answer of [`Passages::next_at`], so that most steps need not
    /// read the list: the next passage's index, the stretch of arc length
    /// where it is the next (from the end of the one before to its own end),
    /// and where it begins; none before the first look-up on a list.
    next: Option<(usize, f64, f64, f64)>,
}

impl Default for Passages {
    fn default() -> Self {
        Passages { list: Vec::new(), of_plan: f64::NAN, near_since: f64::NAN, went: None, aside: None, next: None }
    }
}

impl Passages {
    /// The index of the first passage that ends past arc length `s` (the
    /// robot's next one) and where it begins; none past the last. The ends
    /// grow along the list (passages that meet are merged).
    fn next_at(&mut self, s: f64) -> Option<(usize, f64)> {
        let (k, _, _, start) = match self.next {
            Some(next @ (_, from, to, _)) if from <= s && s < to => next,
            _ => {
                let k = self.list.iter().position(|q| q.s.1 > s).unwrap_or(self.list.len());
                let from = if k == 0 { f64::NEG_INFINITY } else { self.list[k - 1].s.1 };
                let (to, start) = self.list.get(k).map_or((f64::INFINITY, f64::INFINITY), |q| (q.s.1, q.s.0));
                *self.next.insert((k, from, to, start))
            }
        };
        (k < self.list.len()).then_some((k, start))
    }

    /// A new list (of a new plan), found at time `of_plan`.
    fn renew(&mut self, list: Vec<Passage>, of_plan: f64) {
        (self.list, self.of_plan, self.near_since, self.went, self.aside, self.next) =
            (list, of_plan, f64::NAN, None, None, None);
    }
}

/// One robot's claim on its next passage this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Claim {
    /// The robot's index.
    robot: usize,
    /// In the passage (or committed to it).
    inside: bool,
    /// Admitted in the last step on this passage (`passage_follow`; always false without it).
    went: bool,
    /// Its passage's index in the robot's list.
    passage: usize,
    /// How long it has been near it, s.
    near: f64,
    /// How far its entry is ahead, m (0 inside).
    to_entry: f64,
    /// Where its entry is along its path, m.
    entry: f64,
    /// Its passage's box and direction (as in [`Passage`]).
    bounds: (DVec2, DVec2),
    /// Which way it goes through.
    dir: DVec2,
    /// The cell of a grid as wide as the widest box that holds its box's lower
    /// corner (row, column): claims are sorted by it, and two boxes meet only
    /// when their cells are neighbours.
    cell: (i64, i64),
    /// Admitted to go (`passage_follow`, [`admit_in_order`]).
    admitted: bool,
}
impl Claim {
    /// True when `self` goes before `other` (a total order: in the passage first,
    /// then, with `passage_follow`, the one admitted in the last step, then the
    /// one that came near it first, then the nearer entry, then the lower index).
    fn before(&self, other: &Claim) -> bool {
        let key = |c: &Claim| (c.inside, c.went, c.near, -c.to_entry);
        match key(self).partial_cmp(&key(other)) {
            Some(std::cmp::Ordering::Greater) => true,
            Some(std::cmp::Ordering::Less) => false,
            _ => self.robot < other.robot,
        }
    }

    /// [`Claim::before`] as an ordering for sorting: `Less` goes first.
    fn order(&self, other: &Claim) -> std::cmp::Ordering {
        match (self.robot == other.robot, self.before(other)) {
            (true, _) => std::cmp::Ordering::Equal,
            (false, true) => std::cmp::Ordering::Less,
            (false, false) => std::cmp::Ordering::Greater,
        }
    }

    /// The centre of its passage's box, on the passage's line.
    fn centre(&self) -> DVec2 {
        (self.bounds.0 + self.bounds.1) * 0.5
    }
}

/// The claim of robot `i` on its next passage at time `t`, if it is near one.
fn claim(r: &mut Robot, i: usize, look: f64, t: f64) -> Option<Claim> {
    let s = r.reference.s_robot;
    let (k, entry) = r.passages.next_at(s)?;
    let to_entry = (entry - s).max(0.0);
    if to_entry > look {
        return None;
    }
    let since = r.passages.near_since;
    let near = if since.is_nan() { 0.0 } else { t - since };
    let (q, inside) = (&r.passages.list[k], to_entry <= COMMITTED_M);
    Some(Claim {
        robot: i,
        inside,
        went: r.passages.went == Some(k),
        passage: k,
        near,
        to_entry,
        entry,
        bounds: q.bounds,
        dir: q.dir,
        cell: (0, 0),
        admitted: false,
    })
}

/// Sorts `claims` by the cell that holds their box's lower corner, on a grid
/// of cells as wide as the widest box: two boxes meet only when their cells
/// are the same or neighbours, so [`waits`] visits those nine cells, not every claim.
fn sort_into_cells(claims: &mut [Claim]) {
    let widest = claims.iter().map(|c| (c.bounds.1 - c.bounds.0).max_element()).fold(0.0, f64::max);
    // A hair wider, so that rounding cannot put two boxes that meet two cells apart.
    let cell = widest * (1.0 + 1e-9) + 1e-12;
    for c in claims.iter_mut() {
        let at = (c.bounds.0 / cell).floor();
        c.cell = (at.y as i64, at.x as i64);
    }
    claims.sort_unstable_by_key(|c| (c.cell, c.robot));
}

/// True when claim `o`, another robot's, is on the same passage as `c` the
/// other way and goes first: their boxes meet, their directions are opposed,
/// and it comes first in the order of [`Claim::before`].
fn goes_first(o: &Claim, c: &Claim) -> bool {
    o.robot != c.robot
        && c.dir.dot(o.dir) < 0.0
        && c.bounds.0.cmple(o.bounds.1).all()
        && o.bounds.0.cmple(c.bounds.1).all()
        && o.before(c)
}

/// The claims of `claims` (sorted by [`sort_into_cells`]) in the nine cells
/// round `c`'s: only those can be on the same passage.
fn near<'a>(claims: &'a [Claim], c: &Claim) -> impl Iterator<Item = &'a Claim> + 'a {
    let (row, col) = c.cell;
    (row - 1..=row + 1).flat_map(move |y| {
        let from = claims.partition_point(|o| o.cell < (y, col - 1));
        claims[from..].iter().take_while(move |o| o.cell <= (y, col + 1))
    })
}

/// True when a claim of `claims` (sorted by [`sort_into_cells`]) goes first
/// before `c` ([`goes_first`]); only the nine cells round `c`'s are visited ([`near`]).
fn waits(claims: &[Claim], c: &Claim) -> bool {
    near(claims, c).any(|o| goes_first(o, c))
}

/// Beyond version 3 (`passage_aside`): the offset of robot `r`'s hold at arc
/// length `at` for claim `c`, off the passage's line by `far` ([`aside`],
/// with footprint `fp`), worked out once for a passage, hold point and side
/// of its plan (`Passages::aside`).
fn held_aside(maps: &super::maps::StaticMaps, c: &Claim, r: &mut Robot, at: f64, (far, fp): (f64, f64)) -> DVec2 {
    let Some(path) = r.path.as_ref() else { return DVec2::ZERO };
    let key = (c.passage, at.to_bits(), on_the_left(c, r.pose.position));
    match r.passages.aside {
        Some((k, o)) if k == key => o,
        _ => {
            let (room, step) = (|q: DVec2| maps.known_room(q), maps.known.resolution());
            let o = aside(room, step, c, path.point_at(at), key.2, far, fp);
            r.passages.aside = Some((key, o));
            o
        }
    }
}

/// How far before its entry a robot waiting for a passage holds its reference
/// point: `passage_hold`, or `yield_distance` when that is off (as in every
/// version of the defaults).
fn hold_distance(b: &crate::sim::params::BeyondPaperParams) -> f64 {
    if b.passage_hold > 0.0 {
        b.passage_hold
    } else {
        b.yield_distance
    }
}

impl World {
    /// One way at a time (beyond the paper, `passage_width`): finds the
    /// passages of every new plan, then, for every robot near its next
    /// passage, whether a robot coming the other way through it goes first;
    /// a robot that must wait has its reference point held [`hold_distance`]
    /// before its entry for this step, and its progress watch paused.
    pub(super) fn keep_passages(&mut self) {
        let World { params: p, maps, robots, scratch, time, .. } = self;
        let (t, b) = (*time, &p.beyond_paper);
        let (fp, hold) = (p.robot.footprint_radius, hold_distance(b));
        scratch.claims.clear();
        for (i, r) in robots.iter_mut().enumerate() {
            let Some(path) = r.path.as_ref().filter(|_| scratch.active[i]) else { continue };
            if r.passages.of_plan.to_bits() != r.stall.replanned_at.to_bits() {
                let room = |q: DVec2| maps.known_room(q);
                let list = find_passages_far(&maps.known, path, b.passage_width, fp, room);
                r.passages.renew(list, r.stall.replanned_at);
            }
            match claim(r, i, LOOK_AHEAD * hold, t) {
                Some(c) if c.near < MAX_WAIT_S => {
                    if r.passages.near_since.is_nan() {
                        r.passages.near_since = t;
                    }
                    scratch.claims.push(c);
                }
                Some(_) => {}
                None => (r.passages.near_since, r.passages.went) = (f64::NAN, None),
            }
        }
        sort_into_cells(&mut scratch.claims);
        if b.passage_follow > 0.0 {
            admit_in_order(&mut scratch.claims, &mut scratch.claim_order, b.passage_follow);
            // An admitted robot comes before every claim that waits, on this passage.
            scratch.claims.iter().for_each(|c| robots[c.robot].passages.went = c.admitted.then_some(c.passage));
        }
        let claims = &scratch.claims;
        for c in claims {
            let r = &mut robots[c.robot];
            // Beyond version 3 (`passage_follow`): only a claim that goes holds the others up.
            let waiting = if b.passage_follow > 0.0 { !c.admitted } else { waits(claims, c) };
            if !waiting {
                continue;
            }
            let at = (c.entry - hold).max(0.0);
            let aside =
                if b.passage_aside > 0.0 { held_aside(maps, c, r, at, (b.passage_aside, fp)) } else { DVec2::ZERO };
            let w = &mut r.stall;
            // Held for the next step only: the claims are settled again at its end.
            (w.yield_until, w.yield_at, w.yield_aside) = (t + HELD_S, at, aside);
            w.progress_since = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(robot: usize, inside: bool, near: f64, to_entry: f64) -> Claim {
        let bounds = (DVec2::ZERO, DVec2::ONE);
        Claim {
            robot,
            inside,
            went: false,
            passage: 0,
            near,
            to_entry,
            entry: 0.0,
            bounds,
            dir: DVec2::X,
            cell: (0, 0),
            admitted: false,
        }
    }

    #[test]
    fn claims_are_ordered_in_the_passage_first_then_first_come_then_nearer_then_lower_index() {
        let cases = [
            (c(5, true, 0.0, 0.1), c(1, false, 30.0, 0.2)),
            (c(5, false, 3.0, 1.0), c(1, false, 2.0, 0.2)),
            (c(5, false, 3.0, 0.5), c(1, false, 3.0, 0.9)),
            (c(1, false, 3.0, 0.5), c(5, false, 3.0, 0.5)),
        ];
        for (first, second) in cases {
            assert!(first.before(&second) && !second.before(&first), "{first:?} before {second:?}");
        }
    }

    #[test]
    fn the_cells_find_every_claim_that_goes_first() {
        // Random boxes of random sizes and directions: visiting the nine cells round a
        // claim gives the verdict of comparing it with every other claim.
        let mut rng = crate::sim::rng::Rng::new(11);
        let mut next = move || rng.uniform();
        let mut waiting = 0;
        for round in 0..50 {
            let side = 2.0 + next() * 20.0;
            let mut claims: Vec<Claim> = (0..60)
                .map(|robot| {
                    let lo = DVec2::new(next() * side - 5.0, next() * side - 5.0);
                    let size = DVec2::new(0.2 + next() * 2.0, 0.2 + next() * if round % 2 == 0 { 2.0 } else { 0.3 });
                    let angle = next() * std::f64::consts::TAU;
                    let mut c = c(robot, next() < 0.2, (next() * 4.0).floor(), next() * 1.5);
                    (c.bounds, c.dir) = ((lo, lo + size), DVec2::from_angle(angle));
                    c
                })
                .collect();
            sort_into_cells(&mut claims);
            for a in &claims {
                let all = claims.iter().any(|o| goes_first(o, a));
                assert_eq!(waits(&claims, a), all, "claim {a:?} in round {round}");
                waiting += usize::from(all);
            }
        }
        assert!(waiting > 200, "the rounds have claims that wait ({waiting})");
    }

    #[test]
    fn the_next_passage_looked_up_again_is_the_first_that_ends_ahead() {
        // Random lists and arc lengths that go back and forth: the kept answer is the one
        // of searching the list every time.
        let mut rng = crate::sim::rng::Rng::new(5);
        let mut next = move || rng.uniform();
        let none = (DVec2::ZERO, DVec2::ZERO);
        let (mut kept, mut found) = (Passages::default(), 0);
        for round in 0..40 {
            let mut at = next() * 2.0;
            let list: Vec<Passage> = (0..round % 4)
                .map(|_| {
                    let a = at + next() * 3.0;
                    at = a + 0.2 + next();
                    Passage { s: (a, at), bounds: none, dir: DVec2::X }
                })
                .collect();
            kept.renew(list.clone(), round as f64);
            let mut s = 0.0;
            for _ in 0..200 {
                s = (s + (next() - 0.3) * 0.4).max(0.0);
                let first = list.iter().position(|q| q.s.1 > s).map(|k| (k, list[k].s.0));
                assert_eq!(kept.next_at(s), first, "at {s} on {list:?}");
                found += usize::from(first.is_some());
            }
        }
        assert!(found > 1000, "most look-ups find a passage ({found})");
    }
}
