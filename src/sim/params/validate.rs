//! The checks of a parameter set: every number against its range, the rules
//! between parameters; reading and setting one parameter by name.

use super::{Params, PARAM_TABLE};

impl Params {
    /// Checks every value against its range and the cross-field rules; the
    /// message names the field as `params.NAME`.
    pub fn validate(&self) -> Result<(), String> {
        for p in PARAM_TABLE {
            let x = (p.get)(self);
            let low_ok = if p.min_exclusive { x > p.min } else { x >= p.min };
            if !(x.is_finite() && low_ok && x <= p.max) {
                let op = if p.min_exclusive { "above" } else { "at least" };
                return Err(format!("params.{}: {x} is out of range ({op} {} and at most {})", p.name, p.min, p.max));
            }
        }
        if self.adaptive.stiffness_min > self.adaptive.stiffness_max {
            return Err("params.stiffness_min: must not exceed stiffness_max".into());
        }
        if self.adaptive.damping_min > self.adaptive.damping_max {
            return Err("params.damping_min: must not exceed damping_max".into());
        }
        if self.sensing.security_zone > self.sensing.sensing_envelope {
            return Err("params.security_zone: must not exceed sensing_envelope".into());
        }
        if self.beyond_paper.share_state != 0.0 && self.beyond_paper.share_state != 1.0 {
            return Err(format!(
                "params.share_state: {} must be 0 (LiDAR only) or 1 (shared)",
                self.beyond_paper.share_state
            ));
        }
        if self.evaluation.excursion_threshold < self.evaluation.recovery_tolerance {
            return Err("params.excursion_threshold: must not be below recovery_tolerance".into());
        }
        Ok(())
    }

    /// Returns a copy with one parameter set from a typed value (validated).
    pub fn with(&self, name: &str, value: f64) -> Result<Params, String> {
        let info = PARAM_TABLE.iter().find(|p| p.name == name).ok_or(format!("params.{name}: no such parameter"))?;
        if !value.is_finite() {
            return Err(format!("params.{name}: {value} is not a finite number"));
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
        assert!(p.with("stiffness", -1.0).unwrap_err().contains("params.stiffness"));
        assert!(p.with("nope", 1.0).unwrap_err().contains("no such parameter"));
        assert_eq!(p.with("stiffness", 5.0).unwrap().conventional.stiffness, 5.0);
    }
}
