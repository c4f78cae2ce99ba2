//! The noise floor and the cross-engine difference in its units.
//!
//! Two DEM runs of a dense packing diverge chaotically, so "the engines agree" can only mean
//! "they differ no more than one engine differs from itself". The reference pipeline (the first
//! engine) is run again from a packing perturbed by 1e-12 m (or under another domain
//! decomposition); those *twins* give the noise floor.
//!
//! (`-np 1` against `-np 2` is no floor for these decks: Debian's LIGGGHTS 3.8 gives
//! bit-identical consolidation records under a 1x1x2 decomposition with `newton off`, so the
//! default floor is the perturbed packing.)
//!
//! For every quantity q (sigma_c and bulk density at each level, the initial density, each
//! stress-strain curve) the harness takes a relative difference to the reference:
//! - scalars: d = (x - x_ref) / x_ref;
//! - curves: d = RMS(curve - curve_ref) / max(curve_ref) (both smoothed, see `curves`).
//!
//! One twin gives one sample of d per quantity: too few to estimate a floor per quantity, so the
//! floor is pooled over the quantities of a family (sigma_c: the four levels; bulk density: the
//! four levels and the initial density; the confined curve; the four unconfined curves), all of
//! which are relative and of like size:
//!     floor_F = RMS of d_twin over every quantity of F and every twin.
//! Each quantity's cross-engine difference is reported as |d_cross| / floor_F, and the pass
//! criterion is per family:   RMS of d_cross over F  <=  K * floor_F.
//! (For engines that are statistically the same, that ratio is an F-like statistic with a few
//! degrees of freedom on each side; K = 3 keeps false failures at a few per cent per family,
//! where a per-quantity test against a one-sample floor would fail a third of identical pairs.)

use std::fmt;

use crate::analysis::Analysis;
use crate::curves::{rms, rms_difference, Series, LEVELS_KPA};

/// The default pass factor K.
pub const DEFAULT_K: f64 = 3.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Family {
    SigmaC,
    BulkDensity,
    ConfinedCurve,
    UnconfinedCurves,
}

impl Family {
    pub const ALL: [Family; 4] = [
        Family::SigmaC,
        Family::BulkDensity,
        Family::ConfinedCurve,
        Family::UnconfinedCurves,
    ];
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Family::SigmaC => "sigma_c",
            Family::BulkDensity => "bulk density",
            Family::ConfinedCurve => "confined curve",
            Family::UnconfinedCurves => "unconfined curves",
        })
    }
}

/// One quantity's relative differences to the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct QuantityDiff {
    pub family: Family,
    pub name: String,
    /// d for each twin whose value is valid.
    pub twins: Vec<f64>,
    /// d for each other engine (None: a value is missing or invalid, see `notes`).
    pub cross: Vec<Option<f64>>,
    /// Why values are missing.
    pub notes: Vec<String>,
}

/// |d| / floor, with 0/0 = 0 (identical runs) and d/0 = infinity.
pub fn ratio(difference: f64, floor: f64) -> f64 {
    let d = difference.abs();
    if floor > 0.0 {
        d / floor
    } else if d == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The verdict on one family for one other engine.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyVerdict {
    pub family: Family,
    /// Pooled relative noise floor (None: no twin gave a value).
    pub floor: Option<f64>,
    /// Number of twin samples pooled.
    pub samples: usize,
    /// RMS of the cross-engine d over the family, per other engine (None: a value is missing).
    pub cross_rms: Vec<Option<f64>>,
    /// cross_rms / floor per other engine.
    pub ratio: Vec<Option<f64>>,
    /// Every other engine within K floors, with every value present.
    pub pass: bool,
}

pub fn family_verdicts(diffs: &[QuantityDiff], others: usize, k: f64) -> Vec<FamilyVerdict> {
    Family::ALL
        .iter()
        .filter_map(|&family| {
            let members: Vec<&QuantityDiff> = diffs.iter().filter(|d| d.family == family).collect();
            if members.is_empty() {
                return None;
            }
            let samples: Vec<f64> = members
                .iter()
                .flat_map(|d| d.twins.iter().copied())
                .collect();
            let floor = (!samples.is_empty()).then(|| rms(&samples));
            let cross_rms: Vec<Option<f64>> = (0..others)
                .map(|o| {
                    let values: Option<Vec<f64>> = members
                        .iter()
                        .map(|d| d.cross.get(o).copied().flatten())
                        .collect();
                    values.map(|v| rms(&v))
                })
                .collect();
            let ratios: Vec<Option<f64>> = cross_rms
                .iter()
                .map(|c| Some(ratio((*c)?, floor?)))
                .collect();
            let pass = others > 0 && ratios.iter().all(|r| matches!(r, Some(r) if *r <= k));
            Some(FamilyVerdict {
                family,
                floor,
                samples: samples.len(),
                cross_rms,
                ratio: ratios,
                pass,
            })
        })
        .collect()
}

fn relative(value: Option<f64>, reference: Option<f64>) -> Option<f64> {
    let (v, r) = (value?, reference?);
    (r != 0.0).then(|| (v - r) / r)
}

fn curve_relative(curve: Option<&Series>, reference: Option<&Series>) -> Option<f64> {
    let (c, r) = (curve?, reference?);
    let scale = r.y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (scale > 0.0).then_some(())?;
    Some(rms_difference(r, c)? / scale)
}

/// A scalar or curve getter over an analysed pipeline, with the reason when it has no value.
type Getter<'a, T> = Box<dyn Fn(&Analysis) -> Result<T, String> + 'a>;

fn quantity<T>(
    family: Family,
    name: String,
    reference: &Analysis,
    twins: &[TwinPair<'_>],
    others: &[&Analysis],
    get: Getter<'_, T>,
    diff: impl Fn(&T, &T) -> Option<f64>,
) -> QuantityDiff {
    let mut notes = Vec::new();
    let mut value = |a: &Analysis| -> Option<T> {
        get(a)
            .map_err(|e| notes.push(format!("{}: {e}", a.label)))
            .ok()
    };
    let r = value(reference);
    let mut twin_diffs = Vec::new();
    for pair in twins {
        // The base of a twin is the reference itself when the twin is of the reference's engine.
        let base_value;
        let base = if std::ptr::eq(pair.base, reference) {
            r.as_ref()
        } else {
            base_value = value(pair.base);
            base_value.as_ref()
        };
        if let (Some(t), Some(b)) = (value(pair.twin), base) {
            if let Some(d) = diff(&t, b) {
                twin_diffs.push(d);
            }
        }
    }
    let cross = others
        .iter()
        .map(|o| {
            let v = value(o)?;
            diff(&v, r.as_ref()?)
        })
        .collect();
    QuantityDiff {
        family,
        name,
        twins: twin_diffs,
        cross,
        notes,
    }
}

/// A noise-floor twin and the unperturbed run of the same engine it is compared with.
#[derive(Debug, Clone, Copy)]
pub struct TwinPair<'a> {
    pub base: &'a Analysis,
    pub twin: &'a Analysis,
}

/// Every quantity's differences: each twin against its base (the floor) and each of `others`
/// against `reference` (the cross-engine difference).
pub fn quantity_diffs(
    reference: &Analysis,
    twins: &[TwinPair<'_>],
    others: &[&Analysis],
) -> Vec<QuantityDiff> {
    let scalar = |a: &f64, b: &f64| relative(Some(*a), Some(*b));
    let mut diffs = Vec::new();
    for &level in &LEVELS_KPA {
        diffs.push(quantity(
            Family::SigmaC,
            format!("sigma_c at {level} kPa"),
            reference,
            twins,
            others,
            Box::new(move |a: &Analysis| {
                let l = a.level(level).ok_or("no such level")?;
                l.sigma_c_pa()
                    .ok_or_else(|| l.sigma_c_problem().unwrap_or_default())
            }),
            scalar,
        ));
    }
    diffs.push(quantity(
        Family::BulkDensity,
        "initial bulk density (3 kPa)".into(),
        reference,
        twins,
        others,
        Box::new(|a: &Analysis| {
            a.initial_density_kgm3
                .ok_or_else(|| "stress never reached 3 kPa".into())
        }),
        scalar,
    ));
    for &level in &LEVELS_KPA {
        diffs.push(quantity(
            Family::BulkDensity,
            format!("bulk density at {level} kPa"),
            reference,
            twins,
            others,
            Box::new(move |a: &Analysis| {
                a.level(level)
                    .and_then(|l| l.bulk_density_kgm3)
                    .ok_or_else(|| format!("stress never reached {level} kPa"))
            }),
            scalar,
        ));
    }
    let curve = |a: &Series, b: &Series| curve_relative(Some(a), Some(b));
    diffs.push(quantity(
        Family::ConfinedCurve,
        "confined stress-strain curve".into(),
        reference,
        twins,
        others,
        Box::new(|a: &Analysis| Ok(a.confined.smoothed(a.window))),
        curve,
    ));
    for &level in &LEVELS_KPA {
        diffs.push(quantity(
            Family::UnconfinedCurves,
            format!("unconfined curve at {level} kPa"),
            reference,
            twins,
            others,
            Box::new(
                move |a: &Analysis| match a.level(level).map(|l| &l.unconfined) {
                    Some(Ok(c)) => Ok(c.smoothed.clone()),
                    Some(Err(e)) => Err(e.clone()),
                    None => Err("no such level".into()),
                },
            ),
            curve,
        ));
    }
    diffs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(family: Family, twins: &[f64], cross: &[Option<f64>]) -> QuantityDiff {
        QuantityDiff {
            family,
            name: "q".into(),
            twins: twins.to_vec(),
            cross: cross.to_vec(),
            notes: vec![],
        }
    }

    #[test]
    fn ratio_handles_a_zero_floor() {
        assert_eq!(ratio(-0.02, 0.01), 2.0);
        assert_eq!(ratio(0.0, 0.0), 0.0);
        assert_eq!(ratio(1e-9, 0.0), f64::INFINITY);
    }

    #[test]
    fn floor_is_pooled_over_the_family_and_the_criterion_is_its_rms_ratio() {
        let diffs = vec![
            q(Family::SigmaC, &[0.03], &[Some(0.06)]),
            q(Family::SigmaC, &[-0.04], &[Some(-0.08)]),
            q(Family::BulkDensity, &[0.001, 0.001], &[Some(0.01)]),
        ];
        let v = family_verdicts(&diffs, 1, 3.0);
        assert_eq!(v.len(), 2);
        let s = &v[0];
        assert_eq!(s.family, Family::SigmaC);
        // floor = rms(0.03, 0.04) = 0.035355; cross rms = rms(0.06, 0.08) = 0.070711; ratio 2
        assert!((s.floor.unwrap() - (0.00125f64).sqrt()).abs() < 1e-12);
        assert!((s.ratio[0].unwrap() - 2.0).abs() < 1e-12);
        assert!(s.pass);
        assert_eq!(s.samples, 2);
        let d = &v[1];
        assert!((d.ratio[0].unwrap() - 10.0).abs() < 1e-9);
        assert!(!d.pass);
    }

    #[test]
    fn a_missing_value_fails_its_family() {
        let diffs = vec![
            q(Family::SigmaC, &[0.03], &[Some(0.0)]),
            q(Family::SigmaC, &[0.03], &[None]),
        ];
        let v = family_verdicts(&diffs, 1, 3.0);
        assert_eq!(v[0].cross_rms, vec![None]);
        assert!(!v[0].pass);
        // and no twin sample: no floor, no pass
        let v = family_verdicts(&[q(Family::SigmaC, &[], &[Some(0.0)])], 1, 3.0);
        assert_eq!(v[0].floor, None);
        assert!(!v[0].pass);
    }
}
