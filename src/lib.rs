//! avi-playground: the system of "Adaptive Virtual Impedance Control of a
//! Mobile Multi-Robot System" (Engelbrecht, Steyn, Djouani, Robotics 2021):
//! A* on a known grid map, virtual impedance path following (conventional and
//! adaptive), TurtleBot3 Burger kinematics, LiDAR, dynamic obstacles and
//! robots, as a pure-Rust core with a headless runner and a wasm page.
//!
//! The equations are those of `docs/model.md` (the paper's numbering, with its
//! errors corrected); each module says which it implements.

#![warn(missing_docs)]

pub mod edit;
pub mod error;
pub mod formats;
pub mod lesson;
pub mod sim;
pub mod sweep;
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;
