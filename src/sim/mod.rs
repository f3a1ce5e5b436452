//! The simulation core: geometry, maps, the A* planner, the path and its
//! reference point, LiDAR, kinematics, the impedance controllers, obstacles,
//! parameters, metrics, and the world that owns and steps them. Pure Rust:
//! no wasm-bindgen, web-sys or js-sys.

pub mod astar;
pub mod controller;
pub mod crossing;
pub mod defaults;
pub mod discs;
pub mod geometry;
pub mod grid;
pub mod jps;
pub mod kinematics;
pub mod lidar;
pub mod metrics;
pub mod obstacles;
pub mod params;
pub mod path;
pub mod rng;
pub mod timeline;
pub mod world;
