//! avi-playground: the system of "Adaptive Virtual Impedance Control of a
//! Mobile Multi-Robot System" (Engelbrecht, Steyn, Djouani, Robotics 2021):
//! A* on a known grid map, virtual impedance path following (conventional and
//! adaptive), TurtleBot3 Burger kinematics, LiDAR, dynamic obstacles and
//! robots, as a pure-Rust core with a headless runner and a wasm page.
//!
//! The equations are those of `shared/docs/model.md` (the paper's numbering, with its
//! errors corrected); each module says which it implements.

#![warn(missing_docs)]

pub mod astar;
pub mod controller;
pub mod editor;
pub mod geometry;
pub mod grid;
pub mod kinematics;
pub mod lidar;
pub mod metrics;
pub mod movingai;
pub mod obstacles;
pub mod params;
pub mod path;
pub mod presets;
pub mod rng;
pub mod rosmap;
pub mod scenario;
pub mod share;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
pub mod world;
