//! The editor's settings: the parameters (checked against the whole
//! scene), the version of the defaults, the step, duration and seed,
//! compare mode and the name.

use super::Editor;
use crate::sim::params::{Params, PlannerKind, ScanKind};

impl Editor {
    /// Checks what [`Editor::set_param`] would do, against the whole scene
    /// (including the step's stability limits), without changing anything.
    pub fn check_param(&self, name: &str, value: f64) -> Result<(), String> {
        let mut next = self.scenario.clone();
        next.file.params = next.file.params.with(name, value)?;
        Ok(next.validate()?)
    }

    /// Checks what [`Editor::set_sim`] would do, without changing anything.
    pub fn check_sim(&self, seed: u64, duration_s: f64, dt: f64) -> Result<(), String> {
        let mut next = self.scenario.clone();
        next.file.sim.seed = seed;
        next.file.sim.duration_s = duration_s;
        next.file.sim.dt = dt;
        Ok(next.validate()?)
    }

    /// Sets a parameter by name (validated).
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), String> {
        let p = self.scenario.file.params.with(name, value)?;
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// Sets the LiDAR layout.
    pub fn set_scan(&mut self, kind: ScanKind) -> Result<(), String> {
        self.edit(|s| {
            s.file.params.sensing.scan = kind;
            Ok(())
        })
    }

    /// Sets the path planner.
    pub fn set_planner(&mut self, kind: PlannerKind) -> Result<(), String> {
        self.edit(|s| {
            s.file.params.planner = kind;
            Ok(())
        })
    }

    /// Restores the default parameters of the scene's version of the defaults
    /// ([`Editor::upgrade_defaults`] moves to this build's).
    pub fn reset_params(&mut self) -> Result<(), String> {
        let p = Params::defaults(self.scenario.file.defaults)?;
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// Switches every parameter beyond the paper to its default (`on`, in the
    /// scene's version of the defaults) or off (the paper's controller), as
    /// one undoable edit.
    pub fn set_beyond_paper(&mut self, on: bool) -> Result<(), String> {
        let p = self.scenario.file.params.with_beyond_paper_for(on, self.scenario.file.defaults);
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// The scene's version of the defaults and this build's.
    pub fn defaults_versions(&self) -> (u32, u32) {
        (self.scenario.file.defaults, crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// Moves the scene to this build's defaults, as one undoable edit: every
    /// parameter at its old default takes the new one, the parameters the
    /// scene changed and everything else stay ([`Params::rebased`]). Returns
    /// false (and records nothing) when the scene has this build's defaults already.
    pub fn upgrade_defaults(&mut self) -> Result<bool, String> {
        let (from, to) = self.defaults_versions();
        if from == to {
            return Ok(false);
        }
        let p = self.scenario.file.params.rebased(from, to)?;
        self.edit(|s| {
            s.file.params = p;
            s.file.defaults = to;
            Ok(true)
        })
    }

    /// Sets the seed, duration (s) and time step (s).
    pub fn set_sim(&mut self, seed: u64, duration_s: f64, dt: f64) -> Result<(), String> {
        self.edit(|s| {
            s.file.sim.seed = seed;
            s.file.sim.duration_s = duration_s;
            s.file.sim.dt = dt;
            Ok(())
        })
    }

    /// Turns compare mode on with `spec` (the pair of controllers and the layout), or off with `None`.
    pub fn set_compare(&mut self, spec: Option<crate::formats::scenario::CompareSpec>) -> Result<(), String> {
        self.edit(|s| {
            s.file.compare = spec;
            Ok(())
        })
    }

    /// Renames the scene.
    pub fn set_name(&mut self, name: &str) -> Result<(), String> {
        self.edit(|s| {
            s.file.name = name.to_string();
            Ok(())
        })
    }
}
