//! The parameters beyond the paper as one switch: their off settings (which
//! give the paper's law exactly), and turning them all on or off together.

use super::{ParamInfo, Params, BEYOND_GROUP, PARAM_TABLE};

impl Params {
    /// The off setting of a parameter beyond the paper (the value that gives
    /// the paper's law), None for the paper's own parameters.
    pub fn off_value(info: &ParamInfo) -> Option<f64> {
        match (info.group, info.name) {
            (BEYOND_GROUP, "turn_commit_angle") => Some(info.max), // >= pi: the plain §5.3 law
            (BEYOND_GROUP, _) => Some(0.0),
            _ => None,
        }
    }

    /// A copy with every parameter beyond the paper at this build's default
    /// (`on`) or at its off setting: with `on` false, the paper's controller
    /// exactly. See [`Params::with_beyond_paper_for`] for a scene's own version.
    pub fn with_beyond_paper(&self, on: bool) -> Params {
        self.with_beyond_paper_for(on, crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// As [`Params::with_beyond_paper`], with the defaults of version
    /// `defaults` (this build's for a version it does not know).
    pub fn with_beyond_paper_for(&self, on: bool, defaults: u32) -> Params {
        let mut p = self.clone();
        let defaults = Params::defaults(defaults).unwrap_or_default();
        for info in PARAM_TABLE {
            if let Some(off) = Params::off_value(info) {
                (info.set)(&mut p, if on { (info.get)(&defaults) } else { off });
            }
        }
        p
    }

    /// Whether the parameters beyond the paper are all at this build's
    /// defaults (Some(true)), all off (Some(false)), or mixed (None).
    pub fn beyond_paper(&self) -> Option<bool> {
        self.beyond_paper_for(crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// As [`Params::beyond_paper`], against the defaults of version `defaults`.
    pub fn beyond_paper_for(&self, defaults: u32) -> Option<bool> {
        [true, false].into_iter().find(|&on| self.with_beyond_paper_for(on, defaults) == *self)
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;

    #[test]
    fn beyond_the_paper_switches_together() {
        let p = Params::default();
        assert_eq!(p.beyond_paper(), Some(true));
        let off = p.with_beyond_paper(false);
        assert_eq!(off.beyond_paper(), Some(false));
        off.validate().unwrap();
        assert_eq!((off.beyond_paper.keep_right_gain, off.beyond_paper.stall_time), (0.0, 0.0));
        assert!(off.beyond_paper.turn_commit_angle >= std::f64::consts::PI);
        assert_eq!(off.conventional, p.conventional, "the paper's own parameters stay");
        assert_eq!(off.with_beyond_paper(true), p);
        assert_eq!(p.with("stall_time", 2.0).unwrap().beyond_paper(), None);
    }
}
