//! From recorded records to the quantities of the test: strain, the stress-strain curves, bulk
//! density at a stress, the unconfined yield strength sigma_c, and curve differences.
//!
//! Definitions (also printed in every summary):
//! - confined strain eps = (H0 - h) / H0, with H0 the platen height where the stress first
//!   exceeds [`ONSET_STRESS_PA`] (linear interpolation between the two records around the
//!   crossing); h the platen height (= sample height, the base is z = 0);
//! - the confined curve is the loading part of consolidation.txt: it ends at the first record
//!   where the platen moves up;
//! - bulk density at a stress: linear interpolation of the recorded density between the two
//!   records around the *first* crossing of that stress;
//! - unconfined strain eps = (h_start - h) / h_start, h_start the platen height where the platen
//!   turns from lifting (unloading) to pressing (compression);
//! - sigma_c = the maximum of the compression part's stress smoothed by a centred moving average
//!   of `window` recorded points. The deck decides when the sample has failed and stops; the
//!   harness only checks that the run went on for at least `window` smoothed points past the
//!   maximum (a run that stopped at its maximum recorded no failure), and that the maximum is at
//!   least [`MIN_STRENGTH_FRACTION`] of the consolidation stress (else the platen never loaded
//!   the sample); otherwise sigma_c is left out;
//! - curve difference: the RMS over a common strain grid ([`GRID_POINTS`] points from 0 to the
//!   smaller of the two curves' largest strains) of the difference of the two smoothed curves.

use crate::records::{ConsolidationRecord, UnconfinedRecord};

/// Stress at which the confined sample height H0 is taken, Pa.
pub const ONSET_STRESS_PA: f64 = 500.0;
/// Stress at which the initial (as-filled) bulk density is read, Pa (the paper's test: 3 kPa).
pub const INITIAL_DENSITY_STRESS_PA: f64 = 3000.0;
/// The consolidation levels, kPa.
pub const LEVELS_KPA: [u32; 4] = [20, 40, 60, 80];
/// A compression whose smoothed maximum stays below this fraction of the consolidation stress
/// never loaded the sample (the paper's sigma_c is about 0.1 of it).
pub const MIN_STRENGTH_FRACTION: f64 = 0.01;
/// Points of the common strain grid for curve differences.
pub const GRID_POINTS: usize = 200;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CurveError {
    #[error("no records")]
    Empty,
    #[error("the stress never exceeds {0} Pa")]
    NoOnset(f64),
    #[error(
        "the platen never turns from lifting to pressing (no unloading followed by compression)"
    )]
    NoReversal,
    #[error(
        "fewer recorded points in compression ({points}) than the smoothing window ({window})"
    )]
    TooShort { points: usize, window: usize },
}

/// x and y of a curve, x ascending.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// y at the first upward crossing of `level` by `xs` (the first i with xs[i-1] < level <=
/// xs[i]), linearly interpolated between records i-1 and i. If the first record already is at
/// or above the level, its y. None if `xs` never reaches the level.
pub fn first_crossing(xs: &[f64], ys: &[f64], level: f64) -> Option<f64> {
    let first = xs.iter().position(|&x| x >= level)?;
    if first == 0 {
        return Some(ys[0]);
    }
    let (x0, x1, y0, y1) = (xs[first - 1], xs[first], ys[first - 1], ys[first]);
    Some(y0 + (y1 - y0) * (level - x0) / (x1 - x0))
}

/// Centred moving average over `window` points: element k is the mean of values[k..k+window]
/// (n - window + 1 elements; empty if n < window).
pub fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    assert!(window >= 1, "window must be at least 1");
    if values.len() < window {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(values.len() - window + 1);
    let mut sum: f64 = values[..window].iter().sum();
    out.push(sum / window as f64);
    for k in window..values.len() {
        sum += values[k] - values[k - window];
        out.push(sum / window as f64);
    }
    out
}

/// Linear interpolation of y(x) at `x` on an ascending `xs`; None outside [xs[0], xs[n-1]].
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len();
    if n == 0 || x < xs[0] || x > xs[n - 1] {
        return None;
    }
    let i = xs.partition_point(|&v| v < x);
    if i == 0 {
        return Some(ys[0]);
    }
    let (x0, x1) = (xs[i - 1], xs[i]);
    if x1 == x0 {
        return Some(ys[i]);
    }
    Some(ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0))
}

/// `points` values evenly spaced from `from` to `to`, both included.
pub fn grid(from: f64, to: f64, points: usize) -> Vec<f64> {
    assert!(points >= 2);
    // The last point is `to` itself: from + (to - from) can round past it.
    (0..points)
        .map(|k| {
            if k + 1 == points {
                to
            } else {
                from + (to - from) * k as f64 / (points - 1) as f64
            }
        })
        .collect()
}

/// Root mean square of a set of numbers (0 for none).
pub fn rms(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// RMS of b - a over the common strain grid: [`GRID_POINTS`] points from 0 to the smaller of the
/// two curves' last x. None when the curves share no strain range above 0.
pub fn rms_difference(a: &Series, b: &Series) -> Option<f64> {
    let (&a_end, &b_end) = (a.x.last()?, b.x.last()?);
    let start = a.x[0].max(b.x[0]).max(0.0);
    let end = a_end.min(b_end);
    if end <= start {
        return None;
    }
    let diffs: Option<Vec<f64>> = grid(start, end, GRID_POINTS)
        .into_iter()
        .map(|x| Some(interpolate(&b.x, &b.y, x)? - interpolate(&a.x, &a.y, x)?))
        .collect();
    Some(rms(&diffs?))
}

/// The confined consolidation curve of one run.
#[derive(Debug, Clone)]
pub struct ConfinedCurve {
    /// The loading records (up to, not including, the first record where the platen rose).
    pub records: Vec<ConsolidationRecord>,
    /// Number of records dropped after the loading part (0 for a clean file).
    pub dropped_records: usize,
    /// Platen height at the onset stress, m.
    pub h0_m: f64,
    /// Strain of each record of `records`.
    pub strain: Vec<f64>,
}

impl ConfinedCurve {
    pub fn new(all: &[ConsolidationRecord]) -> Result<ConfinedCurve, CurveError> {
        if all.is_empty() {
            return Err(CurveError::Empty);
        }
        let end = (1..all.len())
            .find(|&i| all[i].platen_z_m > all[i - 1].platen_z_m)
            .unwrap_or(all.len());
        let records = all[..end].to_vec();
        let stress: Vec<f64> = records.iter().map(|r| r.stress_pa).collect();
        let height: Vec<f64> = records.iter().map(|r| r.platen_z_m).collect();
        let h0_m = first_crossing(&stress, &height, ONSET_STRESS_PA)
            .ok_or(CurveError::NoOnset(ONSET_STRESS_PA))?;
        let strain = height.iter().map(|h| (h0_m - h) / h0_m).collect();
        Ok(ConfinedCurve {
            records,
            dropped_records: all.len() - end,
            h0_m,
            strain,
        })
    }

    pub fn stress_pa(&self) -> Vec<f64> {
        self.records.iter().map(|r| r.stress_pa).collect()
    }

    pub fn bulk_density_kgm3(&self) -> Vec<f64> {
        self.records.iter().map(|r| r.bulk_density_kgm3).collect()
    }

    /// Bulk density at the first crossing of `stress_pa`, kg/m^3.
    pub fn density_at_stress(&self, stress_pa: f64) -> Option<f64> {
        first_crossing(&self.stress_pa(), &self.bulk_density_kgm3(), stress_pa)
    }

    /// Strain at the first crossing of `stress_pa`.
    pub fn strain_at_stress(&self, stress_pa: f64) -> Option<f64> {
        first_crossing(&self.stress_pa(), &self.strain, stress_pa)
    }

    /// The curve from strain 0 on, smoothed over `window` recorded points (x: the window's mean
    /// strain, y: its mean stress).
    pub fn smoothed(&self, window: usize) -> Series {
        let from = self
            .strain
            .iter()
            .position(|&e| e >= 0.0)
            .unwrap_or(self.strain.len());
        let stress = self.stress_pa();
        Series {
            x: moving_average(&self.strain[from..], window),
            y: moving_average(&stress[from..], window),
        }
    }
}

/// Whether the recorded compression shows the sample failing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureState {
    /// The run went on past the smoothed maximum for at least a window.
    Failed,
    /// It did not: the run ended at the maximum (sigma_c is not a strength).
    StoppedAtPeak,
    /// The smoothed maximum is below MIN_STRENGTH_FRACTION of the consolidation stress: the
    /// platen never loaded the sample.
    NeverLoaded,
}

/// The unconfined compression curve of one run.
#[derive(Debug, Clone)]
pub struct UnconfinedCurve {
    pub level_kpa: u32,
    /// Every record (unloading, then compression).
    pub records: Vec<UnconfinedRecord>,
    /// Index in `records` where the compression starts (the highest platen position).
    pub start: usize,
    /// Platen height at the start of compression, m.
    pub h_start_m: f64,
    /// Strain of each record from `start` on.
    pub strain: Vec<f64>,
    /// Smoothing window, recorded points.
    pub window: usize,
    /// Compression curve smoothed over `window` points.
    pub smoothed: Series,
    /// sigma_c, Pa: the maximum of `smoothed`.
    pub sigma_c_pa: f64,
    /// Strain at sigma_c (centre of the window).
    pub strain_at_peak: f64,
    pub failure: FailureState,
}

impl UnconfinedCurve {
    pub fn new(
        level_kpa: u32,
        records: &[UnconfinedRecord],
        window: usize,
    ) -> Result<UnconfinedCurve, CurveError> {
        if records.is_empty() {
            return Err(CurveError::Empty);
        }
        // The platen lifts (z rising), then presses (z falling): the turning point is the
        // start of compression. Equal consecutive heights do not change the direction.
        let mut rising = false;
        let mut start = None;
        for i in 1..records.len() {
            let dz = records[i].platen_z_m - records[i - 1].platen_z_m;
            if dz > 0.0 {
                rising = true;
            } else if dz < 0.0 && rising {
                start = Some(i - 1);
                break;
            }
        }
        let start = start.ok_or(CurveError::NoReversal)?;
        let h_start_m = records[start].platen_z_m;
        let compression = &records[start..];
        if compression.len() < window {
            return Err(CurveError::TooShort {
                points: compression.len(),
                window,
            });
        }
        let strain: Vec<f64> = compression
            .iter()
            .map(|r| (h_start_m - r.platen_z_m) / h_start_m)
            .collect();
        let stress: Vec<f64> = compression.iter().map(|r| r.stress_pa).collect();
        let smoothed = Series {
            x: moving_average(&strain, window),
            y: moving_average(&stress, window),
        };
        let (peak, &sigma_c_pa) = smoothed
            .y
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one smoothed point");
        // The deck stops a compression once its chunk-mean stress has fallen to 80 % of its
        // maximum, 2 % strain past it (or at 15 % strain). A run that stopped while its smoothed
        // stress was still at its maximum recorded no failure (e.g. the deck's criterion armed
        // by a noise peak before the platen reached the sample).
        // A maximum below MIN_STRENGTH_FRACTION of the consolidation stress is a noise contact,
        // not the sample: the run stopped before the platen loaded it (the deck's criterion
        // armed by that noise peak).
        let failure = if sigma_c_pa < MIN_STRENGTH_FRACTION * level_kpa as f64 * 1000.0 {
            FailureState::NeverLoaded
        } else if peak + window < smoothed.y.len() {
            FailureState::Failed
        } else {
            FailureState::StoppedAtPeak
        };
        Ok(UnconfinedCurve {
            level_kpa,
            records: records.to_vec(),
            start,
            h_start_m,
            strain_at_peak: smoothed.x[peak],
            strain,
            window,
            smoothed,
            sigma_c_pa,
            failure,
        })
    }

    /// The raw compression curve (strain, stress).
    pub fn compression(&self) -> Series {
        Series {
            x: self.strain.clone(),
            y: self.records[self.start..]
                .iter()
                .map(|r| r.stress_pa)
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_crossing_interpolates_and_ignores_later_crossings() {
        let s = [0.0, 10.0, 30.0, 5.0, 40.0];
        let y = [0.0, 1.0, 3.0, 0.5, 4.0];
        assert_eq!(first_crossing(&s, &y, 20.0), Some(2.0));
        assert_eq!(first_crossing(&s, &y, 35.0), Some(0.5 + 3.5 * 30.0 / 35.0));
        assert_eq!(first_crossing(&s, &y, 50.0), None);
        assert_eq!(first_crossing(&s, &y, -1.0), Some(0.0));
    }

    #[test]
    fn moving_average_is_centred_windows() {
        assert_eq!(
            moving_average(&[1.0, 2.0, 3.0, 4.0], 2),
            vec![1.5, 2.5, 3.5]
        );
        assert_eq!(moving_average(&[1.0, 2.0], 3), Vec::<f64>::new());
        assert_eq!(moving_average(&[5.0], 1), vec![5.0]);
    }

    #[test]
    fn interpolation_inside_and_outside() {
        let x = [0.0, 1.0, 3.0];
        let y = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&x, &y, 2.0), Some(20.0));
        assert_eq!(interpolate(&x, &y, 0.0), Some(0.0));
        assert_eq!(interpolate(&x, &y, 3.0), Some(30.0));
        assert_eq!(interpolate(&x, &y, 3.1), None);
    }

    #[test]
    fn rms_difference_of_offset_lines_is_the_offset() {
        let a = Series {
            x: grid(0.0, 0.1, 11),
            y: vec![1.0; 11],
        };
        let b = Series {
            x: grid(0.0, 0.05, 6),
            y: vec![4.0; 6],
        };
        assert!((rms_difference(&a, &b).unwrap() - 3.0).abs() < 1e-12);
        // a linear difference 0..d has rms d/sqrt(3) in the continuum limit
        let c = Series {
            x: grid(0.0, 1.0, 101),
            y: grid(0.0, 1.0, 101),
        };
        let z = Series {
            x: grid(0.0, 1.0, 2),
            y: vec![0.0, 0.0],
        };
        let r = rms_difference(&z, &c).unwrap();
        assert!((r - 1.0 / 3f64.sqrt()).abs() < 0.01, "{r}");
        assert_eq!(rms(&[3.0, 4.0]), (12.5f64).sqrt());
    }

    fn unconfined(heights: &[f64], stress: &[f64]) -> Vec<UnconfinedRecord> {
        heights
            .iter()
            .zip(stress)
            .enumerate()
            .map(|(i, (&h, &s))| UnconfinedRecord {
                time_s: i as f64,
                platen_z_m: h,
                platen_force_z_n: s,
                stress_pa: s,
            })
            .collect()
    }

    #[test]
    fn unconfined_start_is_the_turning_point_and_the_peak_is_smoothed() {
        let h = [
            1.0, 1.1, 1.2, 1.2, 1.15, 1.1, 1.05, 1.0, 0.95, 0.9, 0.85, 0.8,
        ];
        let s = [
            50.0, 10.0, 0.0, 0.0, 0.0, 100.0, 300.0, 100.0, 20.0, 10.0, 5.0, 5.0,
        ];
        let c = UnconfinedCurve::new(1, &unconfined(&h, &s), 3).unwrap();
        assert_eq!(c.start, 3);
        assert_eq!(c.h_start_m, 1.2);
        assert!((c.strain[1] - 0.05 / 1.2).abs() < 1e-12);
        // windows of 3 over [0, 0, 100, 300, 100, 20, 10, 5, 5]: max (100+300+100)/3, with 4
        // smoothed points after it: failed
        assert!((c.sigma_c_pa - 500.0 / 3.0).abs() < 1e-9);
        assert!((c.strain_at_peak - 0.15 / 1.2).abs() < 1e-12);
        assert_eq!(c.failure, FailureState::Failed);
        // still rising when the run stopped
        let rising = [
            0.0, 0.0, 0.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0,
        ];
        let c = UnconfinedCurve::new(1, &unconfined(&h, &rising), 3).unwrap();
        assert_eq!(c.failure, FailureState::StoppedAtPeak);
        // a maximum below 1 % of the consolidation stress (here 1 kPa) is no loading at all
        let c = UnconfinedCurve::new(1, &unconfined(&h, &s.map(|x| x * 0.05)), 3).unwrap();
        assert_eq!(c.failure, FailureState::NeverLoaded);
        let never_lifts = [1.0, 0.9, 0.8];
        assert_eq!(
            UnconfinedCurve::new(20, &unconfined(&never_lifts, &[0.0; 3]), 1).unwrap_err(),
            CurveError::NoReversal
        );
    }
}
