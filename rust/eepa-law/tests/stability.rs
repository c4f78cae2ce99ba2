//! The law on the cases that break careless elasto-plastic adhesive contacts, beyond the
//! branch checks of cycles.rs and the random paths of properties.rs: each test states what is
//! expected and asserts it.
//!
//! - k2/k1 from 1 to 1000, kadh up to k2, n = 1, 1.5, 2, χ ≠ n: every closed cycle (load,
//!   unload, reload past the old maximum, unload through the adhesive branch to separation)
//!   stays between the branches and never gives back more energy than it took.
//! - A reload that arrives exactly at the previous maximum overlap gives the virgin force
//!   k1 δmax^n bit for bit, on the virgin branch, without moving δmax.
//! - A contact that separates and re-forms within one step is, to the law, a contact that
//!   went down to a tiny overlap: adhesive branch, plastic memory all but erased, so it
//!   reloads on the virgin branch.
//! - Zero and denormal overlaps through the whole contact (damping, tangential history,
//!   rolling): no NaN, no infinity.
//! - The stable step estimate (timestep.rs) is the true velocity-Verlet limit of a contact
//!   held closed by a constant load: below it (0.5, 0.9 ×) the oscillation's energy stays
//!   bounded, above it (1.1 ×) it grows without bound — for n = 1 and, at small amplitude,
//!   for n = 1.5 (tangent stiffness n k2 δ^(n−1)).

use eepa_law::contact::{Bodies, Kinematics};
use eepa_law::timestep::spring_timestep;
use eepa_law::{hysteresis, with_shape, Branch, NormalLaw, NormalParams, PairParams, RollingModel, TangentialModel};

fn law(k1: f64, k2_over_k1: f64, kadh_over_k2: f64, n: f64, chi: Option<f64>) -> NormalLaw {
    NormalParams {
        loading_stiffness: k1,
        unloading_stiffness: k1 * k2_over_k1,
        adhesion_stiffness: k1 * k2_over_k1 * kadh_over_k2,
        overlap_exponent: n,
        adhesion_exponent: chi,
        ..Default::default()
    }
    .validate()
    .unwrap()
}

fn exponents(law: &NormalLaw) -> (f64, f64) {
    law.shape.exponents()
}

fn line(from: f64, to: f64, steps: usize) -> impl Iterator<Item = f64> {
    (0..=steps).map(move |k| from + (to - from) * k as f64 / steps as f64)
}

#[test]
fn every_closed_cycle_stays_between_the_branches_and_dissipates() {
    let d = 1e-5;
    // Load to d, unload to d/2, reload past d to 1.5 d, unload to separation.
    let path: Vec<f64> = line(0.0, d, 2000)
        .chain(line(d, 0.5 * d, 2000))
        .chain(line(0.5 * d, 1.5 * d, 4000))
        .chain(line(1.5 * d, 0.0, 6000))
        .collect();
    let mut cases = 0;
    for ratio in [1.0, 1.001, 10.0, 25.0, 1000.0] {
        for kadh in [0.0, 0.5, 0.999_999] {
            for n in [1.0, 1.5, 2.0] {
                for chi in [None, Some(1.0), Some(2.5)] {
                    let law = law(1e3, ratio, kadh, n, chi);
                    let (n, chi) = exponents(&law);
                    let mut max = 0.0;
                    let (mut work, mut scale) = (0.0, 0.0);
                    let mut last: Option<(f64, f64)> = None;
                    let mut adhesive = false;
                    for &delta in &path {
                        let h = with_shape!(law.shape, e => hysteresis(e, &law, delta, &mut max));
                        let f = h.force;
                        assert!(f.is_finite() && max.is_finite(), "{law:?} at {delta:e}: F {f}, max {max}");
                        let virgin = law.k1 * delta.powf(n);
                        let limit = -law.kadh * delta.powf(chi);
                        let slack = 1e-12 * virgin.abs().max(limit.abs());
                        assert!(f <= virgin + slack && f >= limit - slack, "{law:?} at {delta:e}: F {f} outside [{limit}, {virgin}]");
                        adhesive |= h.branch == Branch::Adhesive;
                        if let Some((d0, f0)) = last {
                            work += 0.5 * (f + f0) * (delta - d0);
                            scale += 0.5 * (f.abs() + f0.abs()) * (delta - d0).abs();
                        }
                        last = Some((delta, f));
                    }
                    // ∮ F dδ is the energy the contact took from the bodies: never negative.
                    assert!(work >= -1e-6 * scale, "{law:?}: the cycle gives back {:e} J of {scale:e}", -work);
                    if ratio == 1.0 {
                        assert!(work.abs() <= 1e-6 * scale && !adhesive, "k2 = k1 is elastic: {work:e} of {scale:e}");
                    } else if kadh > 0.0 && ratio >= 10.0 && chi == n {
                        // (For k2/k1 = 1.001 the plastic overlap is so small, and for χ ≠ n
                        // kadh δ^χ so far from k2 δ^n at these overlaps, that the adhesive
                        // branch begins below the path's resolution.)
                        assert!(adhesive, "{law:?}: the unloading never reached the adhesive branch");
                    }
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 135);
}

#[test]
fn reload_exactly_at_the_previous_maximum_is_the_virgin_force_bit_for_bit() {
    for n in [1.0, 1.5, 2.0] {
        for ratio in [1.0, 25.0, 1000.0] {
            let law = law(1e3, ratio, 0.024, n, None);
            let f = |delta: f64, max: &mut f64| with_shape!(law.shape, e => hysteresis(e, &law, delta, max));
            let d_max = 1e-5;
            let mut max = 0.0;
            let peak = f(d_max, &mut max);
            f(0.9999 * d_max, &mut max);
            let again = f(d_max, &mut max);
            assert_eq!(again.force.to_bits(), peak.force.to_bits(), "n {n}, k2/k1 {ratio}");
            assert_eq!(again.branch, Branch::Virgin);
            assert_eq!(max, d_max);
            // From the adhesive branch: its update puts the new turning point where the
            // reloading line meets the virgin branch; arriving exactly there is virgin too.
            if ratio > 1.0 {
                f(0.2 * d_max, &mut max);
                let turning = max;
                let h = f(turning, &mut max);
                let virgin = law.k1 * with_shape!(law.shape, e => eepa_law::Exponents::pow_n(e, turning));
                assert_eq!(h.force.to_bits(), virgin.to_bits(), "n {n}, k2/k1 {ratio}: reload at the new turning point");
                assert_eq!((h.branch, max), (Branch::Virgin, turning));
            }
        }
    }
}

#[test]
fn a_contact_that_separates_and_reforms_within_one_step_reloads_on_the_virgin_branch() {
    for n in [1.0, 1.5] {
        let law = law(1e3, 25.0, 0.024, n, None);
        let mut max = 0.0;
        let mut f = |delta: f64| with_shape!(law.shape, e => hysteresis(e, &law, delta, &mut max));
        f(1e-5);
        // The step lands at a sliver of overlap between two samples where the bodies parted:
        // the law sees the contact go down to 1e-13 m, onto the adhesive branch.
        let sliver = f(1e-13);
        assert_eq!(sliver.branch, Branch::Adhesive);
        assert!(sliver.force <= 0.0 && sliver.force > -1e-9);
        // Its update leaves almost no plastic memory: the re-formed contact loads virgin.
        let reform = f(5e-6);
        assert_eq!(reform.branch, Branch::Virgin, "n {n}");
        let virgin = 1e3 * 5e-6f64.powf(n);
        assert!((reform.force - virgin).abs() <= 1e-12 * virgin);
    }
}

#[test]
fn zero_and_denormal_overlaps_through_the_whole_contact_are_finite() {
    for (n, chi) in [(1.0, None), (1.5, None), (2.0, Some(1.0)), (0.5, Some(2.0))] {
        for rolling in [RollingModel::Edem, RollingModel::Cdt, RollingModel::Epsd2, RollingModel::Epsd] {
            let params = PairParams {
                normal: NormalParams { overlap_exponent: n, adhesion_exponent: chi, restitution: 0.5, ..Default::default() },
                tangential: TangentialModel::History,
                rolling,
                ..Default::default()
            };
            let law = params.validate().unwrap();
            for overlap in [0.0, -0.0, 5e-324, f64::MIN_POSITIVE / 3.0, f64::MIN_POSITIVE, 1e-300] {
                let bodies = Bodies {
                    delta: [1e-3 - overlap, 0.0, 0.0],
                    radius_i: 5e-4,
                    radius_j: 5e-4,
                    velocity_i: [-0.1, 0.01, 0.0],
                    velocity_j: [0.1, 0.0, 0.0],
                    omega_i: [0.0, 0.0, 3.0],
                    omega_j: [0.0, 1.0, 0.0],
                    mass_i: 2e-6,
                    mass_j: 2e-6,
                };
                let kin = Kinematics {
                    en: [1.0, 0.0, 0.0],
                    overlap,
                    distance: 1e-3 - overlap,
                    normal_velocity: -0.2,
                    tangential_velocity: [0.0, 0.01, 0.0],
                    lever_i: 5e-4,
                    lever_j: 5e-4,
                    contact_spin: [0.0, 0.5, 1.5],
                };
                let mut history = [0.0; 7];
                for update in [false, true, true] {
                    let c = law.pair_contact(&kin, &bodies, 1e-6, &mut history[..law.layout().len()], update);
                    let all = c.force_i.iter().chain(&c.torque_i).chain(&c.torque_j);
                    assert!(all.copied().all(f64::is_finite), "n {n}, χ {chi:?}, {rolling:?}, δ {overlap:e}: {c:?}");
                    assert!(history.iter().all(|h| h.is_finite()));
                    if overlap <= 0.0 {
                        assert_eq!(c.normal.branch, Branch::Separated);
                    } else {
                        assert!(c.normal.force >= 0.0, "a vanishing approaching contact pushes: {}", c.normal.force);
                    }
                }
            }
        }
    }
}

/// Velocity Verlet on the relative overlap of two bodies of mass m held together by a constant
/// load P (m* = m/2): δ'' = (P − F(δ)) / m*. Returns the largest |δ − δ_eq| over `steps`.
fn verlet_amplitude(law: &NormalLaw, mass: f64, load: f64, start: f64, dt: f64, steps: usize) -> f64 {
    let m_eff = mass / 2.0;
    let mut max_overlap = 0.0;
    let force = |d: f64, max: &mut f64| with_shape!(law.shape, e => hysteresis(e, law, d, max).force);
    let (mut d, mut v) = (start, 0.0);
    let mut a = (load - force(d, &mut max_overlap)) / m_eff;
    let mut amplitude: f64 = 0.0;
    let (n, _) = exponents(law);
    let d_eq = (load / law.k1).powf(1.0 / n);
    for _ in 0..steps {
        d += v * dt + 0.5 * a * dt * dt;
        let a_new = (load - force(d, &mut max_overlap)) / m_eff;
        v += 0.5 * (a + a_new) * dt;
        a = a_new;
        amplitude = amplitude.max((d - d_eq).abs());
        if !amplitude.is_finite() || amplitude > 1e3 * d_eq {
            break;
        }
    }
    amplitude
}

#[test]
fn the_stable_step_estimate_is_the_verlet_limit_of_a_loaded_contact() {
    let mass = 4350.0 * 4.0 / 3.0 * std::f64::consts::PI * 5e-4f64.powi(3);
    for n in [1.0, 1.5] {
        // Elastic (k2 = k1), loaded to δ_eq = 1e-5 m, released 1 % off it.
        let law = law(2.5e4, 1.0, 0.0, n, None);
        let d_eq: f64 = 1e-5;
        let load = law.k1 * d_eq.powf(n);
        let start = 0.99 * d_eq;
        let estimate = spring_timestep(&law, mass, mass, d_eq).spring;
        for (f, stable) in [(0.5, true), (0.9, true), (1.1, false)] {
            let amplitude = verlet_amplitude(&law, mass, load, start, f * estimate, 2000);
            let initial = d_eq - start;
            if stable {
                // The Verlet bound for a linear spring: amplitude ≤ A / sqrt(1 − (f)²), plus
                // the curvature of δ^1.5 at 1 % amplitude.
                assert!(amplitude <= 1.05 * initial / (1.0 - f * f).sqrt(), "n {n}, {f} x: amplitude {amplitude:e}");
            } else {
                assert!(amplitude > 50.0 * initial, "n {n}, {f} x: amplitude only {amplitude:e}");
            }
        }
    }
}
