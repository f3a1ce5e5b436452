//! LiDAR (model.md §3): exact grid traversal, ray-disc hits, envelope, layouts.

use avi_playground::sim::grid::Grid;
use avi_playground::sim::kinematics::Pose;
use avi_playground::sim::lidar::{cast_grid, cast_scan, range_limits, scan_angles, Disc, DiscSet, Scan};
use avi_playground::sim::params::{Params, ScanKind};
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
    let discs = DiscSet::new(
        vec![
            Disc { center: DVec2::new(5.0, 5.0), radius: 0.105, velocity: DVec2::ZERO },
            Disc { center: DVec2::new(6.0, 5.0), radius: 0.2, velocity: DVec2::new(0.1, 0.0) },
        ],
        2.5,
    );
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
    let set = DiscSet::new(
        vec![
            Disc { center: DVec2::new(0.0, 0.0), radius: 0.1, velocity: DVec2::ZERO },
            Disc { center: DVec2::new(1e20, -1e20), radius: 0.1, velocity: DVec2::ZERO },
        ],
        2.0,
    );
    let mut seen = vec![];
    set.near(DVec2::new(0.5, 0.0), |i| seen.push(i));
    assert!(seen.contains(&0));
}

#[test]
fn regression_wide_discs_are_seen_from_afar() {
    // A 3 m disc whose centre lies beyond the bucket reach was invisible.
    let p = Params::default();
    let g = open(400, 400);
    let discs = DiscSet::new(
        vec![
            Disc { center: DVec2::new(5.0, 5.0), radius: 0.105, velocity: DVec2::ZERO },
            Disc { center: DVec2::new(9.5, 5.0), radius: 3.0, velocity: DVec2::ZERO },
        ],
        2.0 + 3.0,
    );
    let mut scan = Scan::default();
    let pose = Pose { position: DVec2::new(5.0, 5.0), theta: 0.0 };
    cast_scan(&g, &discs, Some(0), pose, (&scan_angles(p.sensing.scan), range_limits(&p)), &mut scan);
    assert!((scan.ranges[3] - 1.5).abs() < 1e-9, "{}", scan.ranges[3]);
}
