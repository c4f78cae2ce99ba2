//! The hysteretic normal law (the paper's Eq. 1; Eq. 2 for n = 1) and its viscous damping.
//!
//! Written in x = δ^n. With δmax the largest overlap of the contact's life (history) and
//! x_max = δmax^n, the unloading/reloading line of Eq. 1 is
//!
//! ```text
//! k2 (x − x_p),  x_p = (1 − k1/k2) x_max   ⇔   k2 (x − x_max) + k1 x_max,
//! ```
//!
//! the line of slope k2 through the turning point (x_max, k1 x_max). The second form is the
//! one LIGGGHTS' `edinburgh/stiffness` evaluates with `fixKc on`, so both round alike. The force
//! is that line clamped between the adhesive limit −kadh δ^χ and the virgin branch k1 x.
//! Reloading along it rejoins the virgin branch exactly at the previous maximum force.
//!
//! On the adhesive branch the contact's plastic overlap moves: the unloading line through the
//! current point (x, −kadh δ^χ) becomes the new reloading line, i.e. x_max is re-solved from
//! k2 (x − x_max) + k1 x_max = −kadh δ^χ:
//!
//! ```text
//! x_max = (k2 x + kadh δ^χ) / (k2 − k1)        (= (k2 + kadh)/(k2 − k1) · x for χ = n),
//! ```
//!
//! which for n = 1 is LIGGGHTS' `fixKc` update δmax ← (k2 + kadh)/(k2 − k1) δ. With k2 = k1 the
//! line is the virgin branch itself, the adhesive branch cannot be reached and nothing divides.

use crate::params::NormalLaw;

/// Branch of Eq. 1 a contact is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(i32)]
pub enum Branch {
    /// Overlap ≤ 0: no force, history reset.
    Separated = 0,
    /// k1 δ^n.
    Virgin = 1,
    /// k2 (δ^n − δp^n), unloading or reloading.
    Elastic = 2,
    /// −kadh δ^χ.
    Adhesive = 3,
}

/// The powers of the overlap a law needs, chosen once per run (see [`crate::with_shape`]).
pub trait Exponents: Copy {
    /// n = χ = 1: every power is the overlap itself (lets engines pick n = 1 kernels).
    const LINEAR: bool = false;
    /// δ^n.
    fn pow_n(self, overlap: f64) -> f64;
    /// δ^χ, given δ and δ^n.
    fn pow_chi(self, overlap: f64, pow_n: f64) -> f64;
    /// δ from x = δ^n.
    fn root_n(self, pow_n: f64) -> f64;
    /// The new δmax after a step on the adhesive branch (module docs), given δ, δ^n and
    /// kadh δ^χ.
    fn adhesive_max_overlap(self, law: &NormalLaw, overlap: f64, pow_n: f64, adhesion: f64) -> f64;
    /// Secant stiffness of the virgin branch, k1 δ^(n−1), N/m: what LIGGGHTS' rolling and
    /// tangential models call `kn` (k1 itself for n = 1).
    fn secant_stiffness(self, k1: f64, overlap: f64, pow_n: f64) -> f64;
    /// (n, χ) as numbers, for what is not on the hot path (energy bookkeeping).
    fn values(self) -> (f64, f64);
}

/// n = χ = 1 (the paper's Eq. 2): no `pow`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Linear;

/// χ = n ≠ 1.
#[derive(Clone, Copy, Debug)]
pub struct Power {
    n: f64,
    inverse_n: f64,
}

/// χ ≠ n.
#[derive(Clone, Copy, Debug)]
pub struct PowerChi {
    n: f64,
    inverse_n: f64,
    chi: f64,
}

impl Power {
    pub fn new(n: f64) -> Self {
        Power { n, inverse_n: 1.0 / n }
    }
}

impl PowerChi {
    pub fn new(n: f64, chi: f64) -> Self {
        PowerChi { n, inverse_n: 1.0 / n, chi }
    }
}

impl Exponents for Linear {
    const LINEAR: bool = true;
    #[inline(always)]
    fn pow_n(self, overlap: f64) -> f64 {
        overlap
    }
    #[inline(always)]
    fn pow_chi(self, overlap: f64, _: f64) -> f64 {
        overlap
    }
    #[inline(always)]
    fn root_n(self, pow_n: f64) -> f64 {
        pow_n
    }
    #[inline(always)]
    fn adhesive_max_overlap(self, law: &NormalLaw, overlap: f64, _: f64, _: f64) -> f64 {
        // Same expression and rounding as LIGGGHTS' fixKc update.
        law.adhesive_update * overlap
    }
    #[inline(always)]
    fn secant_stiffness(self, k1: f64, _: f64, _: f64) -> f64 {
        k1
    }
    fn values(self) -> (f64, f64) {
        (1.0, 1.0)
    }
}

impl Exponents for Power {
    #[inline(always)]
    fn pow_n(self, overlap: f64) -> f64 {
        overlap.powf(self.n)
    }
    #[inline(always)]
    fn pow_chi(self, _: f64, pow_n: f64) -> f64 {
        pow_n
    }
    #[inline(always)]
    fn root_n(self, pow_n: f64) -> f64 {
        pow_n.powf(self.inverse_n)
    }
    #[inline(always)]
    fn adhesive_max_overlap(self, law: &NormalLaw, _: f64, pow_n: f64, _: f64) -> f64 {
        self.root_n(law.adhesive_update * pow_n)
    }
    #[inline(always)]
    fn secant_stiffness(self, k1: f64, overlap: f64, pow_n: f64) -> f64 {
        k1 * (pow_n / overlap)
    }
    fn values(self) -> (f64, f64) {
        (self.n, self.n)
    }
}

impl Exponents for PowerChi {
    #[inline(always)]
    fn pow_n(self, overlap: f64) -> f64 {
        overlap.powf(self.n)
    }
    #[inline(always)]
    fn pow_chi(self, overlap: f64, _: f64) -> f64 {
        overlap.powf(self.chi)
    }
    #[inline(always)]
    fn root_n(self, pow_n: f64) -> f64 {
        pow_n.powf(self.inverse_n)
    }
    #[inline(always)]
    fn adhesive_max_overlap(self, law: &NormalLaw, _: f64, pow_n: f64, adhesion: f64) -> f64 {
        self.root_n((law.k2 * pow_n + adhesion) / (law.k2 - law.k1))
    }
    #[inline(always)]
    fn secant_stiffness(self, k1: f64, overlap: f64, pow_n: f64) -> f64 {
        k1 * (pow_n / overlap)
    }
    fn values(self) -> (f64, f64) {
        (self.n, self.chi)
    }
}

/// Hysteretic force of Eq. 1 before damping and pull-off force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hysteresis {
    /// f_hys, N (positive repulsive).
    pub force: f64,
    /// kadh δ^χ, N: the magnitude of the adhesive limit at this overlap (0 off the adhesive
    /// and elastic branches, where it was not needed).
    pub adhesion: f64,
    /// δ^n.
    pub pow_n: f64,
    pub branch: Branch,
}

/// Eq. 1 for one contact at overlap δ, updating the maximum overlap `max_overlap` (history,
/// m) where the law says it moves: on the virgin branch, on the adhesive branch, and back to
/// zero at separation.
#[inline(always)]
pub fn hysteresis<E: Exponents>(exponents: E, law: &NormalLaw, overlap: f64, max_overlap: &mut f64) -> Hysteresis {
    // `!(δ > 0)` also catches NaN: a contact that is not there carries no force.
    if !(overlap > 0.0) {
        *max_overlap = 0.0;
        return Hysteresis { force: 0.0, adhesion: 0.0, pow_n: 0.0, branch: Branch::Separated };
    }
    if overlap > *max_overlap {
        *max_overlap = overlap;
    }
    let pow_n = exponents.pow_n(overlap);
    let pow_max = exponents.pow_n(*max_overlap);
    let virgin = law.k1 * pow_n;
    // Unloading/reloading line through the turning point (δmax, k1 δmax^n).
    let elastic = law.k2 * (pow_n - pow_max) + law.k1 * pow_max;
    if elastic >= virgin {
        return Hysteresis { force: virgin, adhesion: 0.0, pow_n, branch: Branch::Virgin };
    }
    let adhesion = law.kadh * exponents.pow_chi(overlap, pow_n);
    // k2 = k1 (adhesive_update = 0) is elastic: rounding may put the line a hair below the
    // virgin branch, but there is no adhesive branch to fall onto.
    if elastic > -adhesion || law.adhesive_update == 0.0 {
        return Hysteresis { force: elastic, adhesion, pow_n, branch: Branch::Elastic };
    }
    // Adhesive branch: the unloading line through this point becomes the reloading line.
    *max_overlap = exponents.adhesive_max_overlap(law, overlap, pow_n, adhesion);
    Hysteresis { force: -adhesion, adhesion, pow_n, branch: Branch::Adhesive }
}

/// Viscous damping coefficient γ = sqrt(4 m* k / (1 + (π / ln e)²)), kg/s: LIGGGHTS'
/// `edinburgh` and `hooke` form, which gives a linear spring of stiffness k the restitution e.
#[inline(always)]
pub fn damping_coefficient(law: &NormalLaw, effective_mass: f64, stiffness: f64) -> f64 {
    if law.damping_factor == 0.0 {
        return 0.0;
    }
    (law.damping_factor * effective_mass * stiffness).sqrt()
}

/// The normal part of a contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForce {
    /// Fn = f_hys + f0 − γn vn, N (positive repulsive).
    pub force: f64,
    /// f_hys + f0, N.
    pub elastic_force: f64,
    /// kadh δ^χ, N (see [`Hysteresis::adhesion`]); recomputed here when the friction limit
    /// needs it off the adhesive and elastic branches.
    pub adhesion: f64,
    /// kn = k1 δ^(n−1), N/m: the stiffness LIGGGHTS' rolling models multiply by δ.
    pub stiffness: f64,
    /// γn, kg/s.
    pub damping: f64,
    pub branch: Branch,
}

/// Eq. 1 plus pull-off force and damping. `normal_velocity` is (v_i − v_j)·en (negative while
/// approaching), so −γn vn pushes the bodies apart while they approach.
#[inline(always)]
pub fn normal_force<E: Exponents>(
    exponents: E,
    law: &NormalLaw,
    overlap: f64,
    normal_velocity: f64,
    effective_mass: f64,
    max_overlap: &mut f64,
) -> NormalForce {
    let hys = hysteresis(exponents, law, overlap, max_overlap);
    if hys.branch == Branch::Separated {
        return NormalForce {
            force: 0.0,
            elastic_force: 0.0,
            adhesion: 0.0,
            stiffness: law.k1,
            damping: 0.0,
            branch: Branch::Separated,
        };
    }
    let stiffness = exponents.secant_stiffness(law.k1, overlap, hys.pow_n);
    let damping = damping_coefficient(law, effective_mass, stiffness);
    let damping_force = -damping * normal_velocity;
    NormalForce {
        // LIGGGHTS' order of summation: damping + contact + f0.
        force: damping_force + hys.force + law.f0,
        elastic_force: hys.force + law.f0,
        adhesion: hys.adhesion,
        stiffness,
        damping,
        branch: hys.branch,
    }
}

/// kadh δ^χ at any overlap (for the EEPA friction limit on the virgin branch).
#[inline(always)]
pub fn adhesion_limit<E: Exponents>(exponents: E, law: &NormalLaw, overlap: f64) -> f64 {
    if !(overlap > 0.0) {
        return 0.0;
    }
    law.kadh * exponents.pow_chi(overlap, exponents.pow_n(overlap))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::NormalParams;

    fn paper() -> NormalLaw {
        NormalParams::default().validate().unwrap()
    }

    #[test]
    fn virgin_loading_is_k1_delta() {
        let law = paper();
        let mut max = 0.0;
        let h = hysteresis(Linear, &law, 1e-5, &mut max);
        assert_eq!(h.force, 1e3 * 1e-5);
        assert_eq!(h.branch, Branch::Virgin);
        assert_eq!(max, 1e-5);
    }

    #[test]
    fn unloading_follows_k2_from_the_turning_point() {
        let law = paper();
        let mut max = 1e-5;
        let h = hysteresis(Linear, &law, 0.99e-5, &mut max);
        // k2 (δ − δmax) + k1 δmax = 2.5e4 (−1e-7) + 1e-2
        assert!((h.force - (1e-2 - 2.5e-3)).abs() < 1e-15);
        assert_eq!(h.branch, Branch::Elastic);
        assert_eq!(max, 1e-5);
    }

    #[test]
    fn separation_resets_history() {
        let law = paper();
        let mut max = 1e-5;
        let h = hysteresis(Linear, &law, -1e-9, &mut max);
        assert_eq!((h.force, max, h.branch), (0.0, 0.0, Branch::Separated));
        let mut max = 1e-5;
        hysteresis(Linear, &law, f64::NAN, &mut max);
        assert_eq!(max, 0.0);
    }
}
