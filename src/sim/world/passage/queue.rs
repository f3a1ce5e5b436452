//! Settling the claims on passages beyond version 3's rule: admission in
//! order (`passage_follow`) and waiting aside (`passage_aside`).

use super::{goes_first, near, Claim};
use glam::DVec2;

/// Settles the claims (sorted by [`super::sort_into_cells`]) in the order of
/// [`Claim::before`], first to last (`passage_follow`): a claim is admitted
/// unless a claim before it on the same passage the other way
/// ([`goes_first`]; only the nine cells round it are visited) is admitted,
/// or has been near it for `patience` s. So robots going the same way as an
/// admitted one follow it through, until a robot the other way that came
/// near before them has waited `patience`; with `patience` 0 a claim waits
/// for every claim before it the other way, as in version 3. `order` is
/// scratch space.
pub(super) fn admit_in_order(claims: &mut [Claim], order: &mut Vec<usize>, patience: f64) {
    order.clear();
    order.extend(0..claims.len());
    order.sort_unstable_by(|&a, &b| claims[a].order(&claims[b]));
    claims.iter_mut().for_each(|c| c.admitted = false);
    for &k in order.iter() {
        let c = claims[k];
        let blocked = near(claims, &c).any(|o| (o.admitted || o.near >= patience) && goes_first(o, &c));
        claims[k].admitted = !blocked;
    }
}

/// True when `p` lies to the left of claim `c`'s passage line (through its
/// box's centre along its direction); on the line counts as left.
pub(super) fn on_the_left(c: &Claim, p: DVec2) -> bool {
    (p - c.centre()).dot(c.dir.perp()) >= 0.0
}

/// Where a robot waiting on claim `c` holds its reference point, as an
/// offset from `held`, the point of its path it would hold (`passage_aside`):
/// moved across the passage's line (through its box's centre along its
/// direction) until it is `far` from it, on the robot's side of it (`left`:
/// to the left of its direction, see [`on_the_left`]), or on the other when
/// the first is walled in on its map (the point and the way to it, in steps
/// of `step`, at least the footprint and 5 cm from every known wall by
/// `room`, a lower bound on the distance to them); zero when it is far
/// enough already, or both sides are walled.
pub(super) fn aside(
    room: impl Fn(DVec2) -> f64,
    step: f64,
    c: &Claim,
    held: DVec2,
    left: bool,
    far: f64,
    fp: f64,
) -> DVec2 {
    let across = c.dir.perp();
    let off = (held - c.centre()).dot(across);
    if off.abs() >= far {
        return DVec2::ZERO;
    }
    let side = if left { 1.0 } else { -1.0 };
    let needed = fp + 0.05;
    [side, -side]
        .into_iter()
        .map(|s| across * (s * far - off))
        .find(|&o| {
            let n = (o.length() / step).ceil().max(1.0) as usize;
            (0..=n).all(|k| room(held + o * (k as f64 / n as f64)) >= needed)
        })
        .unwrap_or(DVec2::ZERO)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A claim on a passage whose box is centred on (3, 1.5), going along +x.
    fn claim() -> Claim {
        let bounds = (DVec2::new(2.8, 1.2), DVec2::new(3.2, 1.8));
        Claim {
            robot: 0,
            inside: false,
            went: false,
            passage: 0,
            near: 0.0,
            to_entry: 1.0,
            entry: 2.0,
            bounds,
            dir: DVec2::X,
            cell: (0, 0),
            admitted: false,
        }
    }

    #[test]
    fn a_waiting_robot_is_held_off_the_passages_line_on_its_side_or_the_other() {
        let c = claim();
        let open = |_: DVec2| 10.0;
        let held = DVec2::new(2.0, 1.6);
        // On the side it stands (above the line): 0.5 m off it.
        let o = aside(open, 0.05, &c, held, on_the_left(&c, DVec2::new(1.9, 1.7)), 0.5, 0.1);
        assert!((held + o - DVec2::new(2.0, 2.0)).length() < 1e-12, "{o:?}");
        // Below the line, it goes below.
        let o = aside(open, 0.05, &c, held, on_the_left(&c, DVec2::new(1.9, 1.4)), 0.5, 0.1);
        assert!((held + o - DVec2::new(2.0, 1.0)).length() < 1e-12, "{o:?}");
        // A wall above y = 1.9 (closer than the footprint and 5 cm to the point or the way there): below.
        let walled_above = |q: DVec2| 2.05 - q.y;
        let o = aside(walled_above, 0.05, &c, held, true, 0.5, 0.1);
        assert!((held + o - DVec2::new(2.0, 1.0)).length() < 1e-12, "{o:?}");
        // Walls on both sides: held on its path.
        let walled = |q: DVec2| 0.4 - (q.y - 1.5).abs();
        assert_eq!(aside(walled, 0.05, &c, held, true, 0.5, 0.1), DVec2::ZERO);
        // Far enough off the line already: held where it is.
        let far = DVec2::new(2.0, 2.2);
        assert_eq!(aside(open, 0.05, &c, far, true, 0.5, 0.1), DVec2::ZERO);
    }

    /// Claims on one passage: robot k goes +x when `east[k]`, else -x; `near[k]` is how long it has been near.
    fn claims(east: &[bool], near: &[f64]) -> Vec<Claim> {
        (0..east.len())
            .map(|k| Claim { robot: k, near: near[k], dir: if east[k] { DVec2::X } else { -DVec2::X }, ..claim() })
            .collect()
    }

    #[test]
    fn robots_going_the_way_of_one_that_goes_follow_it_and_the_others_wait() {
        // Came near in the order east 0, west 1, east 2, west 3: both going east are
        // admitted (2 follows 0 though 1 came near before it), both going west wait.
        let mut cs = claims(&[true, false, true, false], &[9.0, 8.0, 7.0, 6.0]);
        super::super::sort_into_cells(&mut cs);
        admit_in_order(&mut cs, &mut Vec::new(), f64::INFINITY);
        let admitted: Vec<usize> = cs.iter().filter(|c| c.admitted).map(|c| c.robot).collect();
        assert_eq!(admitted, vec![0, 2]);
        // Version 3's rule: 2 waits for 1, which waits for 0.
        let waiting: Vec<usize> = cs.iter().filter(|c| super::super::waits(&cs, c)).map(|c| c.robot).collect();
        assert_eq!(waiting, vec![1, 2, 3]);
    }

    #[test]
    fn a_waiter_out_of_patience_stops_new_followers_but_not_admitted_ones() {
        // West 1 came near first and has waited 50 s; east 0 is in the passage, east 2
        // was admitted in the last step, east 3 is new. With a patience of 45 s, east 3
        // waits behind west 1, east 2 keeps its turn, and west 1 waits for east 0 and 2.
        let mut cs = claims(&[true, false, true, true], &[40.0, 50.0, 30.0, 10.0]);
        cs[0].inside = true;
        cs[2].went = true;
        super::super::sort_into_cells(&mut cs);
        admit_in_order(&mut cs, &mut Vec::new(), 45.0);
        let admitted: Vec<usize> = cs.iter().filter(|c| c.admitted).map(|c| c.robot).collect();
        assert_eq!(admitted, vec![0, 2]);
        // With patience to spare, east 3 follows too.
        admit_in_order(&mut cs, &mut Vec::new(), 60.0);
        let admitted: Vec<usize> = cs.iter().filter(|c| c.admitted).map(|c| c.robot).collect();
        assert_eq!(admitted, vec![0, 2, 3]);
    }

    #[test]
    fn admission_by_cells_is_admission_against_every_claim() {
        // Random boxes, directions and waits: the cells' verdict is that of going
        // through the claims in order against every claim before, admitted or out
        // of patience; with no patience, it is version 3's verdict (`waits`).
        let mut rng = crate::sim::rng::Rng::new(3);
        let mut next = move || rng.uniform();
        let (mut admitted, mut waiting) = (0, 0);
        for round in 0..40 {
            let mut cs: Vec<Claim> = (0..50)
                .map(|robot| {
                    let lo = DVec2::new(next() * 8.0, next() * 8.0);
                    let size = DVec2::new(0.2 + next() * 1.5, 0.2 + next() * 1.5);
                    let dir = DVec2::from_angle(next() * std::f64::consts::TAU);
                    let (inside, near) = (next() < 0.2, (next() * 5.0).floor());
                    Claim {
                        robot,
                        inside,
                        went: next() < 0.3,
                        near,
                        to_entry: next(),
                        bounds: (lo, lo + size),
                        dir,
                        ..claim()
                    }
                })
                .collect();
            super::super::sort_into_cells(&mut cs);
            let patience = [2.0, f64::INFINITY][round % 2];
            admit_in_order(&mut cs, &mut Vec::new(), patience);
            let mut order: Vec<Claim> = cs.clone();
            order.sort_by(Claim::order);
            let mut settled: Vec<(Claim, bool)> = Vec::new();
            for c in &order {
                let goes = !settled.iter().any(|(o, went)| (*went || o.near >= patience) && goes_first(o, c));
                let by_cells = cs.iter().find(|o| o.robot == c.robot).map(|o| o.admitted);
                assert_eq!(by_cells, Some(goes), "{c:?}");
                settled.push((*c, goes));
                (admitted, waiting) = (admitted + usize::from(goes), waiting + usize::from(!goes));
            }
            let mut v3 = cs.clone();
            admit_in_order(&mut v3, &mut Vec::new(), 0.0);
            for c in &v3 {
                assert_eq!(c.admitted, !super::super::waits(&v3, c), "{c:?}");
            }
        }
        assert!(admitted > 200 && waiting > 200, "{admitted} admitted, {waiting} waiting");
    }
}
