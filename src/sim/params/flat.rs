//! The flat `params` object of scenario files: every number by its
//! [`PARAM_TABLE`] name, `scan` and `planner`, read as overrides over a
//! version of the defaults.

use super::{Params, PlannerKind, ScanKind, PARAM_NAMES, PARAM_TABLE};
use serde::{Deserialize, Serialize};

impl Serialize for Params {
    /// One flat object: every [`PARAM_TABLE`] entry by name, `scan` and `planner`.
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(PARAM_NAMES.len()))?;
        for p in PARAM_TABLE {
            m.serialize_entry(p.name, &(p.get)(self))?;
        }
        m.serialize_entry("scan", &self.sensing.scan)?;
        m.serialize_entry("planner", &self.planner)?;
        m.end()
    }
}

/// The parameters a `params` object sets, by name, before they are laid over
/// a version of the defaults ([`ParamOverrides::over`]): a scenario file
/// leaves out what it does not change, and what it leaves out takes the
/// defaults of the version it records.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamOverrides {
    /// Numeric parameters set: index in [`PARAM_TABLE`] and value, in the order written.
    numbers: Vec<(usize, f64)>,
    /// The LiDAR layout, if set.
    scan: Option<ScanKind>,
    /// The planner, if set.
    planner: Option<PlannerKind>,
}

impl ParamOverrides {
    /// `base` with these parameters set (unchecked: [`Params::validate`] checks).
    pub fn over(&self, base: &Params) -> Params {
        let mut p = base.clone();
        for &(i, v) in &self.numbers {
            (PARAM_TABLE[i].set)(&mut p, v);
        }
        if let Some(scan) = self.scan {
            p.sensing.scan = scan;
        }
        if let Some(planner) = self.planner {
            p.planner = planner;
        }
        p
    }
}

impl<'de> Deserialize<'de> for Params {
    /// One flat object (see [`ParamOverrides`]) over this build's defaults.
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Params, D::Error> {
        ParamOverrides::deserialize(de).map(|o| o.over(&Params::default()))
    }
}

impl<'de> Deserialize<'de> for ParamOverrides {
    /// One flat object; any field may be left out, an unknown or repeated one
    /// is an error naming it.
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<ParamOverrides, D::Error> {
        /// A key of the object: its index in [`PARAM_NAMES`]. An unknown
        /// name fails while the key is read, so the error's path names it.
        struct Name;
        impl<'de> serde::de::DeserializeSeed<'de> for Name {
            type Value = usize;
            fn deserialize<D: serde::Deserializer<'de>>(self, de: D) -> Result<usize, D::Error> {
                de.deserialize_str(self)
            }
        }
        impl serde::de::Visitor<'_> for Name {
            type Value = usize;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a parameter name")
            }
            fn visit_str<E: serde::de::Error>(self, key: &str) -> Result<usize, E> {
                PARAM_NAMES.iter().position(|n| *n == key).ok_or_else(|| E::unknown_field(key, PARAM_NAMES))
            }
        }
        struct Flat;
        impl<'de> serde::de::Visitor<'de> for Flat {
            type Value = ParamOverrides;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of parameters")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<ParamOverrides, A::Error> {
                use serde::de::Error;
                let mut o = ParamOverrides::default();
                let mut seen = [false; PARAM_NAMES.len()];
                while let Some(i) = map.next_key_seed(Name)? {
                    if std::mem::replace(&mut seen[i], true) {
                        return Err(A::Error::duplicate_field(PARAM_NAMES[i]));
                    }
                    match PARAM_TABLE.get(i) {
                        Some(_) => o.numbers.push((i, map.next_value()?)),
                        None if PARAM_NAMES[i] == "scan" => o.scan = Some(map.next_value()?),
                        None => o.planner = Some(map.next_value()?),
                    }
                }
                Ok(o)
            }
        }
        de.deserialize_map(Flat)
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;

    #[test]
    fn the_flat_object_round_trips_and_names_are_unique() {
        let mut p = Params::default();
        (p.conventional.stiffness, p.sensing.scan, p.beyond_paper.stall_time) = (4.5, ScanKind::Full360, 3.0);
        p.planner = PlannerKind::Astar;
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Params>(&text).unwrap(), p);
        assert_eq!(serde_json::from_str::<Params>("{}").unwrap(), Params::default());
        for (i, n) in PARAM_NAMES.iter().enumerate() {
            assert!(!PARAM_NAMES[..i].contains(n), "{n} twice");
        }
        assert!(serde_json::from_str::<Params>(r#"{"stiffness": 1, "stiffness": 2}"#).is_err());
        assert!(serde_json::from_str::<Params>(r#"{"stiffnes": 1}"#).unwrap_err().to_string().contains("stiffnes"));
    }
}
