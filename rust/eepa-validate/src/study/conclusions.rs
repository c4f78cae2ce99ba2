//! What a study concludes from its points: each sweep's largest stable step, the cheapest
//! configuration within a tolerance, the noise floor; and the stable-step estimates to set the
//! measured limits against.

use crate::curves::LEVELS_KPA;
use crate::engines::EngineKind;
use crate::scale::Scale;
use crate::study::assess::Status;
use crate::study::errors::Errors;
use crate::study::points::PointResult;
use crate::study::variants::{PAPER, TWIN};

/// The paper's time step, s: the cost of "the paper's set-up" is the `paper` variant at it.
pub const PAPER_DT_S: f64 = 1e-6;

/// The largest stable step of one (engine, variant) sweep and how the next one failed.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityLimit {
    pub engine: EngineKind,
    pub variant: String,
    pub largest_stable_dt_s: Option<f64>,
    /// The smallest unstable step, its failing stage and how it failed.
    pub first_unstable: Option<(f64, String, String)>,
    /// The engine's warning on the step at the largest stable step, if any.
    pub warning: Option<String>,
}

pub fn stability_limits(points: &[PointResult]) -> Vec<StabilityLimit> {
    let mut keys: Vec<(EngineKind, String)> = Vec::new();
    for p in points {
        let k = (p.engine, p.variant.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .filter(|(_, v)| v != TWIN)
        .map(|(engine, variant)| {
            let of: Vec<&PointResult> = points
                .iter()
                .filter(|p| p.engine == engine && p.variant == variant)
                .collect();
            let largest_stable_dt_s = of
                .iter()
                .filter(|p| p.stable())
                .map(|p| p.dt_s)
                .reduce(f64::max);
            let first_unstable = of
                .iter()
                .filter_map(|p| match &p.status {
                    Status::Unstable { stage, how } => Some((p.dt_s, stage.clone(), how.clone())),
                    _ => None,
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let warning = of
                .iter()
                .filter(|p| p.stable())
                .max_by(|a, b| a.dt_s.total_cmp(&b.dt_s))
                .and_then(|p| p.timestep_warning.clone());
            StabilityLimit {
                engine,
                variant,
                largest_stable_dt_s,
                first_unstable,
                warning,
            }
        })
        .collect()
}

/// The recommendation for one engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    pub engine: EngineKind,
    pub tolerance: f64,
    /// The largest step of the paper variant within the tolerance.
    pub largest_paper_dt_s: Option<f64>,
    /// The cheapest stable configuration within the tolerance (index into the points).
    pub cheapest: Option<usize>,
    /// CPU time of the paper's set-up (paper variant at PAPER_DT_S), s.
    pub paper_cpu_s: Option<f64>,
    /// paper_cpu_s / cost of the cheapest.
    pub speedup: Option<f64>,
}

/// The cheapest stable point of `engine` whose sigma_c is within `tolerance` of the reference at
/// every level, and the largest such step of the paper variant.
pub fn recommend(points: &[PointResult], engine: EngineKind, tolerance: f64) -> Recommendation {
    let within = |p: &PointResult| {
        p.engine == engine
            && p.variant != TWIN
            && p.stable()
            && p.errors.as_ref().is_some_and(|e| e.sigma_c_within(tolerance))
    };
    let largest_paper_dt_s = points
        .iter()
        .filter(|p| within(p) && p.variant == PAPER)
        .map(|p| p.dt_s)
        .reduce(f64::max);
    let cheapest = points
        .iter()
        .enumerate()
        .filter(|(_, p)| within(p))
        .min_by(|a, b| a.1.cpu_s().total_cmp(&b.1.cpu_s()))
        .map(|(i, _)| i);
    let paper_cpu_s = points
        .iter()
        .find(|p| {
            p.engine == engine
                && p.variant == PAPER
                && p.stable()
                && (p.dt_s - PAPER_DT_S).abs() < 1e-12
        })
        .map(PointResult::cpu_s);
    let speedup = match (paper_cpu_s, cheapest) {
        (Some(c), Some(i)) if points[i].cpu_s() > 0.0 => Some(c / points[i].cpu_s()),
        _ => None,
    };
    Recommendation {
        engine,
        tolerance,
        largest_paper_dt_s,
        cheapest,
        paper_cpu_s,
        speedup,
    }
}

/// The noise floor of an engine: its twin's errors against the paper variant at the same step.
pub fn noise_floor(points: &[PointResult], engine: EngineKind) -> Option<(f64, Errors)> {
    let twin = points
        .iter()
        .find(|p| p.engine == engine && p.variant == TWIN && p.stable())?;
    let base = points.iter().find(|p| {
        p.engine == engine && p.variant == PAPER && p.stable() && (p.dt_s - twin.dt_s).abs() < 1e-15
    })?;
    Some((
        twin.dt_s,
        Errors::between(base.analysis.as_ref()?, twin.analysis.as_ref()?),
    ))
}

// ---------------------------------------------------------------------------------------------
// Stable-step estimates (eepa-law's timestep.rs, and the Hertz wall at the platen's force).

/// The estimates of the paper's contacts, s, each with what it is.
pub fn estimates(scale: &Scale, wall_moduli: &[f64]) -> Vec<(String, f64)> {
    use eepa_law::params::NormalParams;
    use eepa_law::timestep::{rayleigh_time, spring_timestep};
    let radius: f64 = 5e-4;
    let density: f64 = 4350.0;
    let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    let nu: f64 = 0.3;
    let mut out = Vec::new();
    let law = NormalParams {
        restitution: 0.5,
        ..NormalParams::default()
    }
    .validate();
    if let Ok(law) = law {
        let e = spring_timestep(&law, mass, mass, 1e-5);
        out.push((
            "particle-particle eepa, unloading branch k2 = 2.5e4 N/m, e = 0.5 (eepa_law::timestep::spring_timestep)".into(),
            e.spring_damped,
        ));
    }
    // Stress on the platen shared by one sphere per d^2 of its area at the last level.
    let top_stress = *LEVELS_KPA.last().unwrap() as f64 * 1000.0;
    let force = top_stress * (2.0 * radius).powi(2);
    let _ = scale;
    for &e in wall_moduli {
        let shear = e / (2.0 * (1.0 + nu));
        out.push((
            format!("Rayleigh time at E = {e:e} Pa (eepa_law::timestep::rayleigh_time)"),
            rayleigh_time(radius, density, shear, nu),
        ));
        // Hertz sphere-wall: both bodies of modulus E, E* = E / (2 (1 - nu^2)); the tangent
        // stiffness at force F is 2 E* sqrt(R delta), delta = (3 F / (4 E* sqrt(R)))^(2/3).
        let e_star = e / (2.0 * (1.0 - nu * nu));
        let overlap = (3.0 * force / (4.0 * e_star * radius.sqrt())).powf(2.0 / 3.0);
        let k = 2.0 * e_star * (radius * overlap).sqrt();
        out.push((
            format!(
                "Hertz sphere-wall at E = {e:e} Pa under {:.2} N (80 kPa on one sphere per d^2 of platen): 2 sqrt(m/k), k = {k:.3e} N/m",
                force
            ),
            2.0 * (mass / k).sqrt(),
        ));
    }
    out
}
