//! The checks of a parameter set: every number against its range, the rules
//! between parameters; reading and setting one parameter by name.

use super::{Params, PARAM_TABLE};
use crate::error::FieldError;

/// An error in the parameter `name`: at the path `params.NAME`.
fn param(name: &str, problem: impl Into<String>) -> FieldError {
    FieldError::new(format!("params.{name}"), problem)
}

impl Params {
    /// Checks every value against its range and the cross-field rules; the
    /// message names the field as `params.NAME`.
    pub fn validate(&self) -> Result<(), FieldError> {
        for p in PARAM_TABLE {
            let x = (p.get)(self);
            let low_ok = if p.min_exclusive { x > p.min } else { x >= p.min };
            if !(x.is_finite() && low_ok && x <= p.max) {
                let op = if p.min_exclusive { "above" } else { "at least" };
                return Err(param(p.name, format!("{x} is out of range ({op} {} and at most {})", p.min, p.max)));
            }
        }
        if self.adaptive.stiffness_min > self.adaptive.stiffness_max {
            return Err(param("stiffness_min", "must not exceed stiffness_max"));
        }
        if self.adaptive.damping_min > self.adaptive.damping_max {
            return Err(param("damping_min", "must not exceed damping_max"));
        }
        if self.sensing.security_zone > self.sensing.sensing_envelope {
            return Err(param("security_zone", "must not exceed sensing_envelope"));
        }
        if self.beyond_paper.share_state != 0.0 && self.beyond_paper.share_state != 1.0 {
            let v = self.beyond_paper.share_state;
            return Err(param("share_state", format!("{v} must be 0 (LiDAR only) or 1 (shared)")));
        }
        if self.evaluation.excursion_threshold < self.evaluation.recovery_tolerance {
            return Err(param("excursion_threshold", "must not be below recovery_tolerance"));
        }
        Ok(())
    }

    /// Returns a copy with one parameter set from a typed value (validated).
    pub fn with(&self, name: &str, value: f64) -> Result<Params, FieldError> {
        let info = PARAM_TABLE.iter().find(|p| p.name == name).ok_or_else(|| param(name, "no such parameter"))?;
        if !value.is_finite() {
            return Err(param(name, format!("{value} is not a finite number")));
        }
        let mut p = self.clone();
        (info.set)(&mut p, value);
        p.validate()?;
        Ok(p)
    }

    /// Reads one numeric parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        PARAM_TABLE.iter().find(|p| p.name == name).map(|p| (p.get)(self))
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;

    #[test]
    fn defaults_are_valid_and_every_table_entry_is_a_field() {
        let p = Params::default();
        p.validate().unwrap();
        for i in PARAM_TABLE {
            assert!(p.get(i.name).is_some(), "{}", i.name);
        }
    }

    #[test]
    fn with_rejects_out_of_range_and_unknown() {
        let p = Params::default();
        let e = p.with("stiffness", -1.0).unwrap_err();
        assert_eq!(e.path.as_deref(), Some("params.stiffness"));
        assert_eq!(e.to_string(), "params.stiffness: -1 is out of range (above 0 and at most 100)");
        assert_eq!(p.with("nope", 1.0).unwrap_err().to_string(), "params.nope: no such parameter");
        let e = p.with("damping_min", 50.0).unwrap_err();
        assert_eq!(e.to_string(), "params.damping_min: must not exceed damping_max");
        assert_eq!(p.with("stiffness", 5.0).unwrap().conventional.stiffness, 5.0);
    }
}
