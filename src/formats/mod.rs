//! What comes in and goes out as files and links: the scenario format, share
//! links, ROS map_server maps, Moving AI maps and scenario files, and the
//! bundled presets.

pub mod movingai;
pub mod presets;
pub mod ros;
pub mod scenario;
pub mod share;
