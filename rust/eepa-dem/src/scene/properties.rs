//! `fix ID all property/global NAME STYLE values...`: the global property store the contact
//! models read their coefficients from, by LIGGGHTS' property name (youngsModulus, kn, ...).

use std::collections::BTreeMap;

use super::parse::{integer, number};

/// How a property's values are laid out.
#[derive(Clone, Debug, PartialEq)]
pub enum PropertyValue {
    /// `scalar v`.
    Scalar(f64),
    /// `vector v1 v2 ...`.
    Vector(Vec<f64>),
    /// `peratomtype v1 ... vN` (one per atom type; LIGGGHTS' `atomtype` is the same).
    PerType(Vec<f64>),
    /// `peratomtypepair N v11 v12 ... vNN` (row-major, N = number of types).
    PerTypePair { n: usize, values: Vec<f64> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// ID of the fix that defined it.
    pub fix_id: String,
    pub value: PropertyValue,
}

/// Properties by name, in a fixed (sorted) order.
#[derive(Clone, Debug, Default)]
pub struct Properties {
    pub by_name: BTreeMap<String, Property>,
}

impl Properties {
    /// Parse `NAME STYLE values...` (the arguments after `property/global`) for fix `fix_id`.
    pub fn define(&mut self, fix_id: &str, args: &[String]) -> Result<String, String> {
        if args.len() < 3 {
            return Err("expected 'property/global NAME scalar|vector|peratomtype|peratomtypepair values...'".into());
        }
        let name = args[0].clone();
        let values = |rest: &[String]| -> Result<Vec<f64>, String> {
            rest.iter().map(|a| number(a, &format!("property {name}"))).collect()
        };
        let value = match args[1].as_str() {
            "scalar" => {
                if args.len() != 3 {
                    return Err(format!("property {name}: 'scalar' takes exactly one value, got {}", args.len() - 2));
                }
                PropertyValue::Scalar(number(&args[2], &format!("property {name}"))?)
            }
            "vector" => PropertyValue::Vector(values(&args[2..])?),
            "peratomtype" | "atomtype" => PropertyValue::PerType(values(&args[2..])?),
            "peratomtypepair" | "atomtypepair" => {
                let n = integer(&args[2], &format!("property {name}: number of types"))?;
                if n < 1 {
                    return Err(format!("property {name}: number of types must be >= 1"));
                }
                let n = n as usize;
                let values = values(&args[3..])?;
                if values.len() != n * n {
                    return Err(format!(
                        "property {name}: peratomtypepair {n} needs {} values, got {}",
                        n * n,
                        values.len()
                    ));
                }
                PropertyValue::PerTypePair { n, values }
            }
            other => {
                return Err(format!(
                    "property/global style '{other}' is not supported (scalar, vector, peratomtype, peratomtypepair)"
                ))
            }
        };
        if let Some(old) = self.by_name.get(&name) {
            if old.fix_id != fix_id {
                return Err(format!("property {name} is already defined by fix {}", old.fix_id));
            }
        }
        self.by_name.insert(name.clone(), Property { fix_id: fix_id.to_string(), value });
        Ok(name)
    }

    /// Remove the properties fix `fix_id` defined (`unfix`).
    pub fn remove_fix(&mut self, fix_id: &str) {
        self.by_name.retain(|_, p| p.fix_id != fix_id);
    }

    fn get(&self, name: &str, caller: &str) -> Result<&Property, String> {
        self.by_name
            .get(name)
            .ok_or_else(|| format!("{caller} needs property '{name}': define it with 'fix ID all property/global {name} ...'"))
    }

    /// A `scalar` property.
    pub fn scalar(&self, name: &str, caller: &str) -> Result<f64, String> {
        match &self.get(name, caller)?.value {
            PropertyValue::Scalar(v) => Ok(*v),
            _ => Err(format!("{caller}: property '{name}' must be of style 'scalar'")),
        }
    }

    /// A `peratomtype` property with at least `ntypes` values; index 0 is type 1.
    pub fn per_type(&self, name: &str, ntypes: usize, caller: &str) -> Result<Vec<f64>, String> {
        match &self.get(name, caller)?.value {
            PropertyValue::PerType(v) if v.len() >= ntypes => Ok(v[..ntypes].to_vec()),
            PropertyValue::PerType(v) => Err(format!(
                "{caller}: property '{name}' has {} values but there are {ntypes} atom types",
                v.len()
            )),
            _ => Err(format!("{caller}: property '{name}' must be of style 'peratomtype'")),
        }
    }

    /// A `peratomtypepair` property as an `ntypes`×`ntypes` row-major table (index (i−1)·n + j−1).
    pub fn per_type_pair(&self, name: &str, ntypes: usize, caller: &str) -> Result<Vec<f64>, String> {
        match &self.get(name, caller)?.value {
            PropertyValue::PerTypePair { n, values } if *n >= ntypes => {
                let mut table = Vec::with_capacity(ntypes * ntypes);
                for i in 0..ntypes {
                    for j in 0..ntypes {
                        table.push(values[i * n + j]);
                    }
                }
                Ok(table)
            }
            PropertyValue::PerTypePair { n, .. } => {
                Err(format!("{caller}: property '{name}' is given for {n} types but there are {ntypes} atom types"))
            }
            _ => Err(format!("{caller}: property '{name}' must be of style 'peratomtypepair'")),
        }
    }

    pub fn contains(&self, name: &str) -> bool {
        self.by_name.contains_key(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn per_type_pair_needs_n_squared_values() {
        let mut p = Properties::default();
        let e = p.define("m1", &words("coefficientFriction peratomtypepair 2 0.5 0.5 0.5")).unwrap_err();
        assert!(e.contains("needs 4 values"), "{e}");
        p.define("m1", &words("coefficientFriction peratomtypepair 2 0.1 0.2 0.3 0.4")).unwrap();
        assert_eq!(p.per_type_pair("coefficientFriction", 2, "t").unwrap(), vec![0.1, 0.2, 0.3, 0.4]);
        assert_eq!(p.per_type_pair("coefficientFriction", 1, "t").unwrap(), vec![0.1]);
        assert!(p.per_type_pair("coefficientFriction", 3, "t").is_err());
    }

    #[test]
    fn missing_property_says_how_to_define_it() {
        let p = Properties::default();
        let e = p.scalar("overlapExponent", "model edinburgh/stiffness").unwrap_err();
        assert!(e.contains("property/global overlapExponent"), "{e}");
    }
}
