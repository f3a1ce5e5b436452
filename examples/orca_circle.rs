//! ORCA baseline for the "circle swap" benchmark.
//!
//! Reproduces, adapted to TurtleBot3-sized robots, the Circle example of the RVO2 library
//! (J. van den Berg, S. J. Guy, M. Lin, D. Manocha, "Reciprocal n-body collision avoidance",
//! ISRR 2011; RVO2 `examples/Circle.cpp`), using the `dodgy_2d` crate, a Rust port of RVO2's ORCA.
//!
//! Setup: N holonomic discs (N = 8 and N = 16) of radius 0.105 m and max speed 0.22 m/s start evenly
//! spaced on a circle of radius 4 m around the origin (robot i at angle 2πi/N) and each heads for the
//! antipodal point. ORCA uses a 10 s time horizon for other agents, sees every agent within 15 m (so
//! everyone, with no cap on the neighbour count) and steps at dt = 0.02 s. There are no obstacles.
//! The preferred velocity points at the goal at max speed, or is (goal - pos)/dt once the goal is
//! closer than one step's travel. As in RVO2's Circle example, a tiny perturbation breaks the
//! symmetry: each step every preferred velocity gets a vector of random angle and magnitude uniform in
//! [0, 1e-4) m/s, drawn from the project's seeded SplitMix64 generator so runs are reproducible.
//!
//! The loop is written here rather than using `dodgy_2d::Simulator`: each step every agent's new
//! velocity comes from `Agent::compute_avoiding_velocity` (equal avoidance responsibility, so each
//! takes half, as in RVO2), then all agents move by v·dt at once. State is kept in f64; `dodgy_2d`
//! computes in f32, so clearances of order -1e-6 m mean the discs touch to within that precision.
//!
//! A robot counts as arrived the first time it is within 0.1 m of its goal (the project's goal
//! tolerance); arrived robots stay in the simulation and keep holding their goal. A run ends when all
//! robots have arrived or after 600 s of simulated time. For each N the example prints the number
//! arrived, the time the last one arrived and the minimum pairwise clearance over the run (centre
//! distance minus 2 × 0.105 m).
//!
//! Run with `cargo run --release --example orca_circle`; add `-- --json` for one JSON line per N:
//! `{"robots": N, "arrived": k, "last_arrival_s": t, "min_clearance_m": c}`.

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    orca::main()
}

/// ORCA needs the native target (dodgy_2d's dependencies do not build for wasm32).
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
mod orca {
    use std::borrow::Cow;
    use std::f64::consts::PI;

    use avi_playground::sim::rng::Rng;
    use dodgy_2d::{Agent, AvoidanceOptions, Vec2};
    use serde::Serialize;

    /// Robot (disc) radius, m.
    const RADIUS: f64 = 0.105;
    /// Maximum speed, m/s.
    const MAX_SPEED: f64 = 0.22;
    /// Radius of the start circle, m.
    const CIRCLE_RADIUS: f64 = 4.0;
    /// ORCA time horizon for other agents, s.
    const TIME_HORIZON: f64 = 10.0;
    /// ORCA time horizon for obstacles, s (no obstacles here, so unused in effect).
    const OBSTACLE_TIME_HORIZON: f64 = 10.0;
    /// Neighbour query distance, m (larger than the circle's diameter, so everyone is seen).
    const NEIGHBOUR_DIST: f64 = 15.0;
    /// Simulation time step, s.
    const DT: f64 = 0.02;
    /// Distance to the goal at which a robot counts as arrived, m.
    const GOAL_TOLERANCE: f64 = 0.1;
    /// Time limit, s.
    const MAX_TIME: f64 = 600.0;
    /// Largest magnitude of the symmetry-breaking perturbation of the preferred velocity, m/s.
    const PERTURBATION: f64 = 1e-4;
    /// Seed of the perturbation generator.
    const SEED: u64 = 1;

    /// The outcome of one circle-swap run (also the `--json` line, fields in this order).
    #[derive(Serialize)]
    struct Outcome {
        robots: usize,
        arrived: usize,
        /// Time the last robot arrived, s (`None`, printed as `null`, if none arrived).
        last_arrival_s: Option<f64>,
        min_clearance_m: f64,
    }

    fn to_vec2(p: [f64; 2]) -> Vec2 {
        Vec2::new(p[0] as f32, p[1] as f32)
    }

    /// Smallest centre distance minus 2 × radius over all pairs.
    fn min_clearance(pos: &[[f64; 2]]) -> f64 {
        let mut best = f64::INFINITY;
        for (i, a) in pos.iter().enumerate() {
            for b in &pos[i + 1..] {
                let d = (a[0] - b[0]).hypot(a[1] - b[1]);
                best = best.min(d - 2.0 * RADIUS);
            }
        }
        best
    }

    /// Runs the circle swap with `n` robots.
    fn run(n: usize) -> Outcome {
        let mut pos: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / n as f64;
                [CIRCLE_RADIUS * a.cos(), CIRCLE_RADIUS * a.sin()]
            })
            .collect();
        let goals: Vec<[f64; 2]> = pos.iter().map(|p| [-p[0], -p[1]]).collect();
        let mut vel = vec![[0.0f64; 2]; n];
        let mut arrival: Vec<Option<f64>> = vec![None; n];
        let mut rng = Rng::new(SEED);
        let mut min_clear = min_clearance(&pos);
        let options = AvoidanceOptions {
            obstacle_margin: RADIUS as f32,
            time_horizon: TIME_HORIZON as f32,
            obstacle_time_horizon: OBSTACLE_TIME_HORIZON as f32,
        };
        let max_steps = (MAX_TIME / DT).round() as u64;

        for step in 1..=max_steps {
            let agents: Vec<Agent> = (0..n)
                .map(|i| Agent {
                    position: to_vec2(pos[i]),
                    velocity: to_vec2(vel[i]),
                    radius: RADIUS as f32,
                    avoidance_responsibility: 1.0,
                })
                .collect();

            let mut new_vel = Vec::with_capacity(n);
            for i in 0..n {
                // Preferred velocity: toward the goal at max speed, or exactly onto it if within a step.
                let to_goal = [goals[i][0] - pos[i][0], goals[i][1] - pos[i][1]];
                let dist = to_goal[0].hypot(to_goal[1]);
                let mut pref = if dist > MAX_SPEED * DT {
                    [to_goal[0] / dist * MAX_SPEED, to_goal[1] / dist * MAX_SPEED]
                } else {
                    [to_goal[0] / DT, to_goal[1] / DT]
                };
                // Symmetry-breaking perturbation, as in RVO2's Circle example.
                let angle = rng.uniform() * 2.0 * PI;
                let mag = rng.uniform() * PERTURBATION;
                pref[0] += mag * angle.cos();
                pref[1] += mag * angle.sin();

                let neighbours: Vec<Cow<'_, Agent>> = (0..n)
                    .filter(|&j| j != i && (pos[i][0] - pos[j][0]).hypot(pos[i][1] - pos[j][1]) < NEIGHBOUR_DIST)
                    .map(|j| Cow::Borrowed(&agents[j]))
                    .collect();

                let v = agents[i].compute_avoiding_velocity(
                    &neighbours,
                    &[],
                    to_vec2(pref),
                    MAX_SPEED as f32,
                    DT as f32,
                    &options,
                );
                new_vel.push([v.x as f64, v.y as f64]);
            }

            let t = step as f64 * DT;
            for i in 0..n {
                vel[i] = new_vel[i];
                pos[i][0] += vel[i][0] * DT;
                pos[i][1] += vel[i][1] * DT;
                let d = (goals[i][0] - pos[i][0]).hypot(goals[i][1] - pos[i][1]);
                if arrival[i].is_none() && d <= GOAL_TOLERANCE {
                    arrival[i] = Some(t);
                }
            }
            min_clear = min_clear.min(min_clearance(&pos));

            if arrival.iter().all(Option::is_some) {
                break;
            }
        }

        let arrived = arrival.iter().filter(|a| a.is_some()).count();
        let last_arrival_s = arrival.iter().flatten().copied().reduce(f64::max);
        Outcome { robots: n, arrived, last_arrival_s, min_clearance_m: min_clear }
    }

    pub fn main() {
        let json = std::env::args().skip(1).any(|a| a == "--json");
        for n in [8, 16] {
            let o = run(n);
            if json {
                let line = serde_json::to_string(&o).expect("outcome serialises");
                println!("{line}");
            } else {
                let last = match o.last_arrival_s {
                    Some(t) => format!("{t:.2} s"),
                    None => "-".to_string(),
                };
                println!(
                    "ORCA circle swap, N = {:2}: arrived {}/{}, last arrival at {}, min clearance {:.3e} m",
                    o.robots, o.arrived, o.robots, last, o.min_clearance_m
                );
            }
        }
    }
}
