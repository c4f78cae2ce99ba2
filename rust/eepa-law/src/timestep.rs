//! Stable time-step estimates, so engines can warn before a run blows up.

use std::f64::consts::PI;

use crate::params::{NormalLaw, Shape};

/// The largest overlap a run accepts, as a fraction of the smaller radius of the two bodies
/// (the sphere's radius at a wall): the geometric limit, where the smaller sphere's centre
/// reaches the other's surface (a sphere's centre reaches the wall). An explicit integration
/// above its stable step grows the overlaps geometrically, so they cross it within a few
/// steps, long before anything overflows; a stable run does not come near it (the paper's
/// consolidation at 80 kPa, with its soft k1 = 1e3 N/m contacts, peaks at 37 % at CI scale).
/// Both engines stop there: eepa-dem's instability detector and the LIGGGHTS shim's
/// `model eepa`.
pub const MAX_OVERLAP_FRACTION: f64 = 1.0;

/// The largest distance a body may travel in one step, as a fraction of its radius (in
/// LIGGGHTS, the largest approach or separation |vn| dt of a contact, as a fraction of the
/// smaller radius). A contact that bounces a particle off before its overlap grows (one wall,
/// nothing behind) pumps energy into the bounces instead of the overlap: the speed grows
/// bounce by bounce until no contact can be resolved in time (the overlap per step is then
/// as large as the overlap itself). Stable runs stay far below: a rain at 1 m/s with the
/// paper's 1e-6 s step travels 0.2 % of the radius per step.
pub const MAX_STEP_FRACTION: f64 = 0.5;

/// Critical steps of explicit (velocity-Verlet) integration for one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimestepEstimate {
    /// 2 sqrt(m* / k): the undamped limit of the stiffest branch, s.
    pub spring: f64,
    /// 2/ω0 (sqrt(1 + ζ²) − ζ): the same limit with the viscous damping of the law, s.
    pub spring_damped: f64,
}

/// Tangent stiffness of the stiffest branch (unloading, k2) at `overlap`: n k2 δ^(n−1), N/m.
/// For n < 1 it grows without bound as δ → 0; evaluate it at the smallest overlap of interest.
pub fn stiffest_tangent(law: &NormalLaw, overlap: f64) -> f64 {
    match law.shape {
        Shape::Linear => law.k2,
        Shape::Power { n } | Shape::PowerChi { n, .. } => n * law.k2 * overlap.powf(n - 1.0),
    }
}

/// Estimates for two bodies of masses m_i, m_j (m* = m_i m_j / (m_i + m_j)).
pub fn spring_timestep(law: &NormalLaw, mass_i: f64, mass_j: f64, overlap: f64) -> TimestepEstimate {
    let effective_mass = mass_i * mass_j / (mass_i + mass_j);
    let k = stiffest_tangent(law, overlap);
    let omega0 = (k / effective_mass).sqrt();
    // The damping coefficient is sized on the loading stiffness (normal.rs); relative to k:
    let gamma = (law.damping_factor * effective_mass * law.k1).sqrt();
    let zeta = gamma / (2.0 * (k * effective_mass).sqrt());
    TimestepEstimate { spring: 2.0 / omega0, spring_damped: 2.0 / omega0 * ((1.0 + zeta * zeta).sqrt() - zeta) }
}

/// Rayleigh time π R sqrt(ρ/G) / (0.1631 ν + 0.8766), s: the time a Rayleigh surface wave
/// takes across a sphere, the usual bound for Hertz contacts.
pub fn rayleigh_time(radius: f64, density: f64, shear_modulus: f64, poisson_ratio: f64) -> f64 {
    PI * radius * (density / shear_modulus).sqrt() / (0.1631 * poisson_ratio + 0.8766)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::NormalParams;

    #[test]
    fn paper_particle_pair_limit() {
        let law = NormalParams::default().validate().unwrap();
        let m = 4350.0 * 4.0 / 3.0 * PI * 5e-4f64.powi(3);
        let est = spring_timestep(&law, m, m, 1e-5);
        assert!((est.spring - 2.0 * (m / 2.0 / 2.5e4).sqrt()).abs() < 1e-18);
        assert_eq!(est.spring, est.spring_damped);
    }

    #[test]
    fn paper_rayleigh_time_is_about_a_microsecond() {
        let t = rayleigh_time(5e-4, 4350.0, 1e10, 0.3);
        assert!((1.0e-6..1.3e-6).contains(&t), "{t}");
    }
}
