//! Jumps found by scanning the bit lines of a [`BitGrid`] (Harabor and
//! Grastien, ICAPS 2014, block-based): a straight jump reads 64 cells a
//! word; a diagonal jump steps cell by cell and runs the two straight scans
//! at each step. The search's events go to a [`Tally`].

use super::{JpsCounts, Jumper};
use crate::sim::grid::BitGrid;

/// Scans a line from position `p` (exclusive), forward (to larger
/// positions) or back: `lines` holds the line before it, the line and the
/// line after it, `n` words each. The first stop ends the scan: a blocked
/// cell gives None; a cell with a forced neighbour (a side cell free, the
/// one beside the previous cell blocked), or the position `target`, gives
/// its position.
#[inline(always)]
fn scan<T: Tally>(lines: &[u64], n: usize, p: i64, forward: bool, target: Option<i64>, tally: &T) -> Option<i64> {
    let (b, c, a) = (&lines[..n], &lines[n..2 * n], &lines[2 * n..3 * n]);
    // The target's word and bit (none: a word index never reached).
    let (tk, tm) = target.map_or((usize::MAX, 0), |t| ((t + 1) as usize / 64, 1u64 << ((t + 1) % 64)));
    let stop_at = |k: usize, i: usize| (c[k] >> i & 1 == 1).then_some((k * 64 + i) as i64 - 1);
    if forward {
        let bit = (p + 2) as usize; // the bit of the cell after p
        let (mut k, mut mask) = (bit / 64, !0u64 << (bit % 64));
        loop {
            // The bit below each bit: the cell before it on the side line.
            let (ca, cb) = if k > 0 { (a[k - 1] >> 63, b[k - 1] >> 63) } else { (0, 0) };
            let forced = (a[k] & !(a[k] << 1 | ca)) | (b[k] & !(b[k] << 1 | cb));
            let stop = (!c[k] | forced | if k == tk { tm } else { 0 }) & mask;
            tally.add(|c| c.words += 1);
            if stop != 0 {
                return stop_at(k, stop.trailing_zeros() as usize);
            }
            (k, mask) = (k + 1, !0);
        }
    } else {
        let bit = p as usize; // the bit of the cell before p
        let (mut k, mut mask) = (bit / 64, !0u64 >> (63 - bit % 64));
        loop {
            let (ca, cb) = if k + 1 < n { (a[k + 1] << 63, b[k + 1] << 63) } else { (0, 0) };
            let forced = (a[k] & !(a[k] >> 1 | ca)) | (b[k] & !(b[k] >> 1 | cb));
            let stop = (!c[k] | forced | if k == tk { tm } else { 0 }) & mask;
            tally.add(|c| c.words += 1);
            if stop != 0 {
                return stop_at(k, 63 - stop.leading_zeros() as usize);
            }
            // Bit 0 of every line is blocked, so k never goes below 0.
            (k, mask) = (k - 1, !0);
        }
    }
}

/// Where the search's events go: nowhere in [`super::Jps::plan`] (compiled
/// away), into a [`JpsCounts`] in [`super::Jps::profile`].
pub(super) trait Tally {
    fn add(&self, f: impl Fn(&mut JpsCounts));
}

/// Counts nothing.
pub(super) struct NoTally;

impl Tally for NoTally {
    #[inline(always)]
    fn add(&self, _: impl Fn(&mut JpsCounts)) {}
}

impl Tally for std::cell::Cell<JpsCounts> {
    #[inline(always)]
    fn add(&self, f: impl Fn(&mut JpsCounts)) {
        let mut c = self.get();
        f(&mut c);
        self.set(c);
    }
}

/// The grid as the scans read it, the goal, and the tally of events.
pub(super) struct Scans<'a, T: Tally> {
    pub(super) bits: &'a BitGrid,
    pub(super) goal: (i64, i64),
    pub(super) tally: &'a T,
}

impl<T: Tally> Scans<'_, T> {
    /// Whether a cell on the map or next to it is free.
    #[inline]
    fn free(&self, x: i64, y: i64) -> bool {
        self.bits.free_near(x, y)
    }

    /// The straight jump from (x, y) in direction (dx, dy), one of them 0:
    /// the first jump point met, if any.
    #[inline(always)]
    fn straight(&self, x: i64, y: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        let (b, g) = (self.bits, self.goal);
        self.tally.add(|c| c.scans += 1);
        if dy == 0 {
            let (lines, n) = b.rows_around(y);
            scan(lines, n, x, dx > 0, (g.1 == y).then_some(g.0), self.tally).map(|jx| (jx, y))
        } else {
            let (lines, n) = b.cols_around(x);
            scan(lines, n, y, dy > 0, (g.0 == x).then_some(g.1), self.tally).map(|jy| (x, jy))
        }
    }
}

impl<T: Tally> Jumper for Scans<'_, T> {
    fn bits(&self) -> &BitGrid {
        self.bits
    }

    fn jump(&self, x: i64, y: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        if dx == 0 || dy == 0 {
            return self.straight(x, y, dx, dy);
        }
        let (mut x, mut y) = (x, y);
        loop {
            // No corner cutting: both side cells must be free too.
            if !self.free(x + dx, y + dy) || !self.free(x + dx, y) || !self.free(x, y + dy) {
                return None;
            }
            (x, y) = (x + dx, y + dy);
            self.tally.add(|c| c.diagonal_steps += 1);
            if (x, y) == self.goal || self.straight(x, y, dx, 0).is_some() || self.straight(x, y, 0, dy).is_some() {
                return Some((x, y));
            }
        }
    }
}
