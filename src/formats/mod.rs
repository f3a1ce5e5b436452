//! What comes in and goes out as files and links: the scenario format, share
//! links, ROS map_server maps, Moving AI maps and scenario files, the
//! bundled presets, and the checks of a scene's setup.

pub mod movingai;
pub mod presets;
pub mod ros;
pub mod scenario;
pub mod setup;
pub mod share;
