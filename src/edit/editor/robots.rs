//! The editor's robots and dynamic obstacles: placing, moving, turning and
//! removing them, their controllers, and the obstacles' routes.

use super::Editor;
use crate::edit::brush::snap;
use crate::formats::scenario::{DynamicSpec, RobotSpec, MAX_HEADING_RAD};
use crate::sim::controller::ControllerKind;
use crate::sim::obstacles::MotionMode;

impl Editor {
    fn robot_index(&self, i: usize) -> Result<usize, String> {
        let n = self.scenario.file.robots.len();
        if i < n {
            Ok(i)
        } else {
            Err(format!("robot {i}: no such robot (there are {n})"))
        }
    }

    fn dynamic_index(&self, i: usize) -> Result<usize, String> {
        let n = self.scenario.file.dynamic_obstacles.len();
        if i < n {
            Ok(i)
        } else {
            Err(format!("dynamic obstacle {i}: no such obstacle (there are {n})"))
        }
    }

    /// Moves robot `i`'s start position.
    pub fn set_robot_start(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        self.edit(|s| {
            let r = &mut s.file.robots[i];
            r.start[0] = snap(x);
            r.start[1] = snap(y);
            Ok(())
        })
    }

    /// Sets robot `i`'s start heading, rad.
    pub fn set_robot_heading(&mut self, i: usize, theta: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        // The scenario file's limit: a huge angle has lost its fraction of a turn.
        if !(theta.is_finite() && theta.abs() <= MAX_HEADING_RAD) {
            return Err(format!(
                "robots[{i}].start: heading {theta} must be a finite angle of at most {MAX_HEADING_RAD} rad"
            ));
        }
        self.edit(|s| {
            s.file.robots[i].start[2] = snap(crate::sim::geometry::wrap_angle(theta));
            Ok(())
        })
    }

    /// Moves robot `i`'s goal.
    pub fn set_robot_goal(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        self.edit(|s| {
            s.file.robots[i].goal = [snap(x), snap(y)];
            Ok(())
        })
    }

    /// Adds a robot; returns its index.
    pub fn add_robot(&mut self, start: [f64; 3], goal: [f64; 2], controller: ControllerKind) -> Result<usize, String> {
        self.edit(|s| {
            let start = [snap(start[0]), snap(start[1]), snap(crate::sim::geometry::wrap_angle(start[2]))];
            s.file.robots.push(RobotSpec { start, goal: [snap(goal[0]), snap(goal[1])], controller });
            Ok(s.file.robots.len() - 1)
        })
    }

    /// Removes robot `i` (the last robot cannot be removed).
    pub fn remove_robot(&mut self, i: usize) -> Result<(), String> {
        let i = self.robot_index(i)?;
        if self.scenario.file.robots.len() == 1 {
            return Err("robots: the scene needs at least one robot; add another before removing this one".into());
        }
        self.edit(|s| {
            s.file.robots.remove(i);
            Ok(())
        })
    }

    /// Sets the controller of robot `which`, or of every robot when `None`.
    pub fn set_controller(&mut self, which: Option<usize>, kind: ControllerKind) -> Result<(), String> {
        if let Some(i) = which {
            self.robot_index(i)?;
        }
        self.edit(|s| {
            for (j, r) in s.file.robots.iter_mut().enumerate() {
                if which.is_none_or(|i| i == j) {
                    r.controller = kind;
                }
            }
            Ok(())
        })
    }

    /// Adds a dynamic obstacle starting at (x, y); returns its index.
    pub fn add_dynamic(&mut self, x: f64, y: f64, radius: f64, speed: f64, mode: MotionMode) -> Result<usize, String> {
        self.edit(|s| {
            s.file.dynamic_obstacles.push(DynamicSpec {
                radius: snap(radius),
                speed: snap(speed),
                mode,
                start_delay_s: 0.0,
                waypoints: vec![[snap(x), snap(y)]],
            });
            Ok(s.file.dynamic_obstacles.len() - 1)
        })
    }

    /// Appends a waypoint to obstacle `i`'s route.
    pub fn add_waypoint(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints.push([snap(x), snap(y)]);
            Ok(())
        })
    }

    /// Moves waypoint `j` of obstacle `i`.
    pub fn move_waypoint(&mut self, i: usize, j: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        let n = self.scenario.file.dynamic_obstacles[i].waypoints.len();
        if j >= n {
            return Err(format!("dynamic obstacle {i}: no waypoint {j} (it has {n})"));
        }
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints[j] = [snap(x), snap(y)];
            Ok(())
        })
    }

    /// Replaces obstacle `i`'s route.
    pub fn set_route(&mut self, i: usize, waypoints: &[[f64; 2]]) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints = waypoints.iter().map(|w| [snap(w[0]), snap(w[1])]).collect();
            Ok(())
        })
    }

    /// Sets obstacle `i`'s radius (m), speed (m/s), mode and start delay (s).
    pub fn set_dynamic(
        &mut self,
        i: usize,
        radius: f64,
        speed: f64,
        mode: MotionMode,
        start_delay_s: f64,
    ) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            let d = &mut s.file.dynamic_obstacles[i];
            d.radius = snap(radius);
            d.speed = snap(speed);
            d.mode = mode;
            d.start_delay_s = snap(start_delay_s);
            Ok(())
        })
    }

    /// Removes dynamic obstacle `i`.
    pub fn remove_dynamic(&mut self, i: usize) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles.remove(i);
            Ok(())
        })
    }
}
