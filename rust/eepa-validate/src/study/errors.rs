//! A point's errors against its engine's reference, with compare.rs' definitions.

use std::collections::BTreeMap;

use crate::analysis::Analysis;
use crate::compare::{quantity_diffs, Family};
use crate::curves::rms as rms_of;

/// A point's relative errors against its engine's reference (compare.rs' definitions).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Errors {
    /// sigma_c at 20, 40, 60, 80 kPa (None: missing in this run or in the reference).
    pub sigma_c: Vec<Option<f64>>,
    /// Largest |error| of sigma_c over the levels both have.
    pub sigma_c_max: Option<f64>,
    /// RMS over the initial density and the four levels' densities.
    pub bulk_density: Option<f64>,
    pub confined_curve: Option<f64>,
    /// RMS over the four unconfined curves.
    pub unconfined_curves: Option<f64>,
    /// Quantities the reference has and this run does not.
    pub missing: Vec<String>,
}

impl Errors {
    /// Errors of `run` relative to `reference`.
    pub fn between(reference: &Analysis, run: &Analysis) -> Errors {
        let diffs = quantity_diffs(reference, &[], &[run]);
        let mut e = Errors::default();
        let mut family: BTreeMap<Family, Vec<f64>> = BTreeMap::new();
        for d in &diffs {
            let value = d.cross.first().copied().flatten();
            if d.family == Family::SigmaC {
                e.sigma_c.push(value);
            }
            match value {
                Some(v) => family.entry(d.family).or_default().push(v),
                // Missing in the run only: the reference's own gaps are no error of the run.
                None if !d.notes.iter().any(|n| n.starts_with(&format!("{}:", reference.label))) => {
                    e.missing.push(d.name.clone())
                }
                None => {}
            }
        }
        let get = |f: Family| family.get(&f).filter(|v| !v.is_empty());
        e.sigma_c_max = get(Family::SigmaC).map(|v| v.iter().fold(0.0f64, |m, x| m.max(x.abs())));
        e.bulk_density = get(Family::BulkDensity).map(|v| rms_of(v));
        e.confined_curve = get(Family::ConfinedCurve).map(|v| v[0].abs());
        e.unconfined_curves = get(Family::UnconfinedCurves).map(|v| rms_of(v));
        e
    }

    /// Within `tolerance` on sigma_c at every level the reference has.
    pub fn sigma_c_within(&self, tolerance: f64) -> bool {
        self.missing.iter().all(|m| !m.starts_with("sigma_c"))
            && matches!(self.sigma_c_max, Some(m) if m <= tolerance)
    }
}
