//! LiDAR (model.md §3): exact grid traversal, ray-disc hits, envelope, layouts.

use avi_playground::sim::discs::{Disc, DiscSet};
use avi_playground::sim::geometry::ray_disc;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::kinematics::Pose;
use avi_playground::sim::lidar::{cast_grid, cast_scan, range_limits, scan_angles, Scan};
use avi_playground::sim::params::{Params, ScanKind};
use avi_playground::sim::rng::Rng;
use glam::DVec2;

fn open(w: usize, h: usize) -> Grid {
    Grid::new(w, h, 0.05, DVec2::ZERO).unwrap()
}

#[test]
fn grid_ray_distance_is_exact_at_any_angle() {
    let mut g = open(100, 100);
    g.fill_box(3.0, 0.0, 3.05, 5.0); // a wall face at x = 3.0
    let o = DVec2::new(1.01, 2.52);
    for deg in [-45.0f64, -33.3, 0.0, 12.5, 30.0, 44.0] {
        let a = deg.to_radians();
        let d = cast_grid(&g, o, DVec2::from_angle(a), 10.0).unwrap();
        let want = (3.0 - o.x) / a.cos();
        assert!((d - want).abs() < 1e-9, "{deg} deg: {d} vs {want}");
    }
}

#[test]
fn map_border_stops_rays() {
    let g = open(20, 20); // 1 m square, no walls
    let d = cast_grid(&g, DVec2::new(0.5, 0.5), DVec2::new(0.0, 1.0), 5.0).unwrap();
    assert!((d - 0.5).abs() < 1e-9);
}

#[test]
fn envelope_ignores_far_hits() {
    let p = Params::default();
    let mut g = open(100, 20);
    g.fill_box(4.0, 0.0, 4.05, 1.0);
    let mut scan = Scan::default();
    let pose = Pose { position: DVec2::new(0.5, 0.5), theta: 0.0 };
    cast_scan(&g, &DiscSet::default(), None, pose, (&scan_angles(p.sensing.scan), range_limits(&p)), &mut scan);
    assert!(scan.ranges[3].is_infinite(), "3.5 m ahead is beyond R = 2 m");
}

#[test]
fn discs_are_hit_and_the_own_disc_skipped() {
    let p = Params::default();
    let g = open(200, 200);
    let discs = DiscSet::new(vec![
        Disc { center: DVec2::new(5.0, 5.0), radius: 0.105, velocity: DVec2::ZERO },
        Disc { center: DVec2::new(6.0, 5.0), radius: 0.2, velocity: DVec2::new(0.1, 0.0) },
    ]);
    let mut scan = Scan::default();
    let pose = Pose { position: DVec2::new(5.0, 5.0), theta: 0.0 };
    cast_scan(&g, &discs, Some(0), pose, (&scan_angles(p.sensing.scan), range_limits(&p)), &mut scan);
    assert!((scan.ranges[3] - 0.8).abs() < 1e-9, "straight ahead hits the disc's surface: {}", scan.ranges[3]);
    assert_eq!(scan.hit_velocity[3], DVec2::new(0.1, 0.0));
}

#[test]
fn full_scan_has_360_rays_and_lds01_limits() {
    let mut p = Params::default();
    p.sensing.scan = ScanKind::Full360;
    assert_eq!(scan_angles(p.sensing.scan).len(), 360);
    assert_eq!(range_limits(&p), (0.12, 2.0));
    let mut far = p.clone();
    (far.sensing.sensing_envelope, far.sensing.security_zone) = (5.0, 1.0);
    assert_eq!(range_limits(&far).1, 3.5);
}

#[test]
fn regression_far_discs_do_not_overflow_the_buckets() {
    // A waypoint 1e20 m away made the bucket count overflow.
    let set = DiscSet::new(vec![
        Disc { center: DVec2::new(0.0, 0.0), radius: 0.1, velocity: DVec2::ZERO },
        Disc { center: DVec2::new(1e20, -1e20), radius: 0.1, velocity: DVec2::ZERO },
    ]);
    let p = DVec2::new(0.5, 0.0);
    assert_eq!(set.least(p, f64::INFINITY, 0.0, |i| set.discs[i].center.distance(p)), 0.5);
    let (t, i) = set.first_hit(p, DVec2::new(-1.0, 0.0), 2.0, None).unwrap();
    assert!((t - 0.4).abs() < 1e-12 && i == 0, "{t} {i}");
}

#[test]
fn regression_wide_discs_are_seen_from_afar() {
    // A 3 m disc whose centre lies beyond the bucket reach was invisible.
    let p = Params::default();
    let g = open(400, 400);
    let discs = DiscSet::new(vec![
        Disc { center: DVec2::new(5.0, 5.0), radius: 0.105, velocity: DVec2::ZERO },
        Disc { center: DVec2::new(9.5, 5.0), radius: 3.0, velocity: DVec2::ZERO },
    ]);
    let mut scan = Scan::default();
    let pose = Pose { position: DVec2::new(5.0, 5.0), theta: 0.0 };
    cast_scan(&g, &discs, Some(0), pose, (&scan_angles(p.sensing.scan), range_limits(&p)), &mut scan);
    assert!((scan.ranges[3] - 1.5).abs() < 1e-9, "{}", scan.ranges[3]);
}

/// Random discs for the index tests, in one of three layouts: a crowd of
/// robots (about one a square metre), a mix of sizes over a wide area with
/// some wide discs, and a dense cluster in a sparse spread; a few are exact
/// copies of others (for ties).
fn random_discs(rng: &mut Rng, n: usize, layout: usize) -> Vec<Disc> {
    let side = (n as f64).sqrt();
    let mut discs: Vec<Disc> = (0..n)
        .map(|k| {
            let (spread, radius) = match (layout, k % 2) {
                (0, _) => (side, 0.105),
                (1, _) => {
                    (3.0 * side, if rng.uniform() < 0.05 { 3.0 * rng.uniform() } else { 0.05 + 0.3 * rng.uniform() })
                }
                (_, 0) => (0.5 * side, 0.105),
                _ => (10.0 * side, 0.2),
            };
            let center = DVec2::new(spread * (rng.uniform() - 0.5), spread * (rng.uniform() - 0.5));
            Disc { center, radius, velocity: DVec2::new(k as f64, 0.0) }
        })
        .collect();
    for k in (0..n).step_by(7) {
        let copy = discs[(k * 13) % n];
        discs[k] = copy;
    }
    discs
}

#[test]
fn the_index_finds_the_nearest_hit_of_a_ray_as_testing_every_disc_does() {
    let mut rng = Rng::new(3);
    let (mut rays, mut hits) = (0, 0);
    for (n, layout) in [1usize, 2, 5, 30, 200, 1000].into_iter().flat_map(|n| (0..3).map(move |l| (n, l))) {
        let set = DiscSet::new(random_discs(&mut rng, n, layout));
        let side = (n as f64).sqrt() + 4.0;
        for _ in 0..1000 {
            let o = DVec2::new(side * (rng.uniform() - 0.5), side * (rng.uniform() - 0.5));
            // Some rays start at a disc's centre, as a robot's do.
            let (o, skip) = if rng.uniform() < 0.5 {
                let i = (rng.next_u64() % n as u64) as usize;
                (set.discs[i].center, Some(i))
            } else {
                (o, None)
            };
            let d = DVec2::from_angle(std::f64::consts::TAU * rng.uniform());
            let max = [0.0, 0.5, 2.0, 3.5, 40.0][(rng.next_u64() % 5) as usize];
            let mut want: Option<(f64, usize)> = None;
            for (i, disc) in set.discs.iter().enumerate().filter(|(i, _)| Some(*i) != skip) {
                if let Some(t) = ray_disc(o, d, disc.center, disc.radius).filter(|&t| t <= max) {
                    if want.is_none_or(|(w, _)| t < w) {
                        want = Some((t, i));
                    }
                }
            }
            assert_eq!(set.first_hit(o, d, max, skip), want, "{n} discs, ray from {o} along {d} up to {max}");
            (rays, hits) = (rays + 1, hits + usize::from(want.is_some()));
        }
    }
    eprintln!("{hits} of {rays} rays hit");
    assert!(hits > rays / 10, "{hits} of {rays} rays hit: too few to test anything");
}

#[test]
fn the_index_finds_the_least_clearance_as_testing_every_disc_does() {
    let mut rng = Rng::new(4);
    for (n, layout) in [1usize, 2, 5, 30, 200, 1000].into_iter().flat_map(|n| (0..3).map(move |l| (n, l))) {
        let set = DiscSet::new(random_discs(&mut rng, n, layout));
        let side = (n as f64).sqrt() + 4.0;
        for _ in 0..1000 {
            let p = DVec2::new(side * (rng.uniform() - 0.5), side * (rng.uniform() - 0.5));
            let bound = [0.3, 2.0, 50.0, f64::INFINITY][(rng.next_u64() % 4) as usize];
            let slack = 0.105;
            let f = |i: usize| p.distance(set.discs[i].center) - set.discs[i].radius - slack;
            let want = (0..n).map(f).fold(bound, f64::min);
            assert_eq!(set.least(p, bound, slack, f), want, "{n} discs, from {p}, bound {bound}");
        }
    }
}

#[test]
fn ties_go_to_the_wall_and_then_to_the_first_disc() {
    let p = Params::default();
    let g = open(200, 200);
    let ahead = |discs: Vec<Disc>, g: &Grid| {
        let set = DiscSet::new(discs);
        let mut scan = Scan::default();
        let pose = Pose { position: DVec2::new(5.0, 5.0), theta: 0.0 };
        cast_scan(g, &set, None, pose, (&scan_angles(p.sensing.scan), range_limits(&p)), &mut scan);
        (scan.ranges[3], scan.hit_velocity[3])
    };
    // Two discs met at exactly the same distance (at the same place, or
    // mirrored about the ray): the first of them is what the ray hit.
    let disc = |x: f64, y: f64, v: f64| Disc { center: DVec2::new(x, y), radius: 0.2, velocity: DVec2::new(v, 0.0) };
    for (a, b) in [((6.0, 5.0), (6.0, 5.0)), ((6.0, 5.1), (6.0, 4.9))] {
        let (first, second) = (disc(a.0, a.1, 1.0), disc(b.0, b.1, 2.0));
        let (d, v) = ahead(vec![disc(30.0, 5.0, 9.0), first, second], &g);
        assert!((d - 0.8).abs() < 0.03 && v == DVec2::new(1.0, 0.0), "{d} {v}");
        let (_, v) = ahead(vec![second, disc(8.0, 5.0, 9.0), first], &g);
        assert_eq!(v, DVec2::new(2.0, 0.0));
    }
    // A wall face exactly where a disc's surface is (both 1 m ahead, to the
    // bit): the wall. A hair nearer, the disc.
    let mut walled = g.clone();
    walled.fill_box(6.0, 0.0, 7.0, 10.0);
    let round = |x: f64| Disc { center: DVec2::new(x, 5.0), radius: 0.25, velocity: DVec2::new(1.0, 0.0) };
    assert_eq!(ahead(vec![round(6.25)], &walled), (1.0, DVec2::ZERO));
    assert_eq!(ahead(vec![round(6.25 - 1e-9)], &walled).1, DVec2::new(1.0, 0.0));
}
