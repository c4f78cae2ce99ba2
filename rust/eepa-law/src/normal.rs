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
//!
//! [`EepaNormal`] is the law as a [`NormalModel`]: what it hands LIGGGHTS' tangential and
//! rolling models (kn, kt = kT/k1 of it, γt, and the normal force that bounds friction), its
//! history, time-step stiffness and energies.

use crate::contact::{self, Bodies, ContactForces, Kinematics, SubModels};
use crate::energy::HystereticEnergy;
use crate::model::{Branch, HistoryValue, Layout, NormalContact, NormalEnergy, NormalModel, PairConstants};
use crate::params::{FrictionLimit, Law, NormalLaw};
use crate::rolling::effective_radius;
use crate::timestep::stiffest_tangent;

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

/// The law's history: δmax, the largest overlap of the contact's life. A length, the same
/// seen from either body (the LIGGGHTS shim registers it with newton flag "0").
pub const EEPA_HISTORY: &[HistoryValue] = &[HistoryValue { label: c"max_overlap [m]", flips_on_swap: false }];

/// kadh δ^χ as the friction limit reads it, N: [`NormalForce::adhesion`], except on the
/// virgin branch with the EEPA limit, where the force did not need it and it is computed.
#[inline(always)]
pub fn friction_adhesion<E: Exponents>(exponents: E, law: &NormalLaw, limit: FrictionLimit, normal: &NormalForce, overlap: f64) -> f64 {
    if limit == FrictionLimit::Eepa && normal.branch == Branch::Virgin {
        adhesion_limit(exponents, law, overlap)
    } else {
        normal.adhesion
    }
}

/// The normal force that bounds the tangential force (and the rolling torque), N: Fn itself
/// (Coulomb, as LIGGGHTS' `tangential history` applies it), Fn + kadh δ^χ − f0 (the EEPA
/// limit of Thakur et al. 2014: friction measured from the adhesive limit, so that a contact
/// pulled to −kadh δ^χ carries none), or max(Fn, 0) (the repulsive part alone: a pulling
/// contact carries none). `adhesion` is [`friction_adhesion`].
#[inline(always)]
pub fn friction_normal_force(law: &NormalLaw, limit: FrictionLimit, normal: &NormalForce, adhesion: f64) -> f64 {
    match limit {
        FrictionLimit::Coulomb => normal.force,
        FrictionLimit::Eepa => normal.force + adhesion - law.f0,
        FrictionLimit::Repulsive => repulsive_part(normal.force),
    }
}

/// max(Fn, 0), with +0.0 for every Fn ≤ 0 (the batched kernel's `select` gives the same bits).
#[inline(always)]
pub fn repulsive_part(force: f64) -> f64 {
    if force > 0.0 {
        force
    } else {
        0.0
    }
}

/// The project's law of one type pair as a [`NormalModel`], with the exponent type of the
/// run ([`crate::with_shape`]).
#[derive(Clone, Copy, Debug)]
pub struct EepaNormal<'a, E> {
    pub law: &'a Law,
    pub exponents: E,
}

/// One evaluation of [`EepaNormal`], with the parts the C ABI reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EepaEvaluation {
    /// Eq. 1 with f0 and damping.
    pub normal: NormalForce,
    /// kadh δ^χ as the friction limit read it ([`friction_adhesion`]), N.
    pub adhesion: f64,
    /// What the tangential and rolling models read.
    pub contact: NormalContact,
}

impl<E: Exponents> EepaNormal<'_, E> {
    /// The normal force at overlap δ and normal velocity vn, with the pair's `constants`
    /// ([`NormalModel::pair_constants`]); `max_overlap` is the history δmax, m.
    #[inline(always)]
    pub fn evaluate(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, max_overlap: &mut f64) -> EepaEvaluation {
        let (law, p) = (&self.law.normal, &self.law.params);
        if E::LINEAR {
            // n = χ = 1: kn = k1 and kt = kT/k1 · k1 are constants, so γn and γt are the
            // pair's (slots 1 and 3): the expressions of `normal_force`, evaluated once per pair.
            let hys = hysteresis(self.exponents, law, overlap, max_overlap);
            if hys.branch != Branch::Separated {
                let normal = NormalForce {
                    force: -c[1] * normal_velocity + hys.force + law.f0,
                    elastic_force: hys.force + law.f0,
                    adhesion: hys.adhesion,
                    stiffness: law.k1,
                    damping: c[1],
                    branch: hys.branch,
                };
                return self.finish(overlap, normal, if p.tangential_damping { c[3] } else { 0.0 });
            }
        }
        let normal = normal_force(self.exponents, law, overlap, normal_velocity, c[0], max_overlap);
        let kt = p.tangential_stiffness_ratio * normal.stiffness;
        let gammat = if p.tangential_damping { damping_coefficient(law, c[0], kt) } else { 0.0 };
        self.finish(overlap, normal, gammat)
    }

    /// What LIGGGHTS' sub-models read: kn = the secant stiffness, kt = kT/k1 of it, γt, and
    /// the friction normal force.
    #[inline(always)]
    fn finish(&self, overlap: f64, normal: NormalForce, gammat: f64) -> EepaEvaluation {
        let (law, p) = (&self.law.normal, &self.law.params);
        let adhesion = friction_adhesion(self.exponents, law, p.friction_limit, &normal, overlap);
        let contact = NormalContact {
            force: normal.force,
            friction_normal_force: friction_normal_force(law, p.friction_limit, &normal, adhesion),
            stiffness: normal.stiffness,
            tangential_stiffness: p.tangential_stiffness_ratio * normal.stiffness,
            damping: normal.damping,
            tangential_damping: gammat,
            branch: normal.branch,
        };
        EepaEvaluation { normal, adhesion, contact }
    }
}

impl<E: Exponents> NormalModel for EepaNormal<'_, E> {
    const HISTORY: &'static [HistoryValue] = EEPA_HISTORY;

    /// Slots 1 and 3: γn and γt of the virgin stiffness k1 (n = 1 uses them).
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        let law = &self.law.normal;
        let kt = self.law.params.tangential_stiffness_ratio * law.k1;
        [effective_mass, damping_coefficient(law, effective_mass, law.k1), effective_radius, damping_coefficient(law, effective_mass, kt)]
    }

    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, history: &mut [f64], _: bool) -> NormalContact {
        self.evaluate(overlap, normal_velocity, c, &mut history[0]).contact
    }

    /// The unloading branch's tangent n k2 δ^(n−1) ([`stiffest_tangent`]).
    fn timestep_stiffness(&self, overlap: f64) -> Option<f64> {
        Some(stiffest_tangent(&self.law.normal, overlap))
    }

    fn energy(&self, overlap: f64, before: &[f64], after: &[f64], normal: &NormalContact) -> NormalEnergy {
        HystereticEnergy::of_law(&self.law.normal).normal_energy(overlap, before[0], after[0], normal.branch)
    }
}

impl Law {
    /// The tangential and rolling sub-models of this type pair, as the contact assembly takes them.
    pub fn sub_models(&self) -> SubModels {
        let p = &self.params;
        SubModels {
            tangential: p.tangential,
            rolling: p.rolling,
            cohesion: crate::contact::Cohesion::Off,
            friction: p.friction,
            rolling_friction: p.rolling_friction,
            rolling_viscous_damping: p.rolling_viscous_damping,
        }
    }

    /// Where the contact history of this configuration keeps what: the normal law's maximum
    /// overlap, then the tangential and rolling models' springs (see [`Layout`]).
    pub fn layout(&self) -> Layout {
        Layout::new(EEPA_HISTORY, self.params.tangential, self.params.rolling)
    }

    /// One particle-pair contact of this law and its sub-models, the exponents dispatched at
    /// run time: for single calls (the C ABI). Loops over many contacts call
    /// [`contact::pair`] with an [`EepaNormal`] of a fixed exponent type. `history` holds
    /// [`Law::layout`]`.len()` doubles (zeros for a new contact).
    pub fn pair_contact(&self, kin: &Kinematics, bodies: &Bodies, dt: f64, history: &mut [f64], update: bool) -> ContactForces {
        let (mass_i, mass_j) = (bodies.mass_i, bodies.mass_j);
        let effective_mass = mass_i * mass_j / (mass_i + mass_j);
        let effective_radius = effective_radius(bodies.radius_i, Some(bodies.radius_j));
        let sub = self.sub_models();
        crate::with_shape!(self.normal.shape, e => {
            let model = EepaNormal { law: self, exponents: e };
            let constants = model.pair_constants(effective_mass, effective_radius);
            contact::pair(&model, &sub, kin, bodies, &constants, dt, history, update)
        })
    }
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

    #[test]
    fn cached_damping_gives_the_bits_of_the_per_contact_form() {
        use crate::params::PairParams;
        let mut params = PairParams::default();
        params.normal.restitution = 0.5;
        params.friction_limit = FrictionLimit::Eepa;
        let law = params.validate().unwrap();
        let model = EepaNormal { law: &law, exponents: Linear };
        let c = model.pair_constants(2e-6, 2.5e-4);
        for (overlap, start) in [(1e-5, 0.0), (0.99e-5, 1e-5), (5e-6, 1e-5)] {
            let (mut cached, mut plain) = (start, start);
            let a = model.evaluate(overlap, -0.01, &c, &mut cached);
            // The general path: γ from the secant stiffness per contact.
            let n = normal_force(Linear, &law.normal, overlap, -0.01, 2e-6, &mut plain);
            assert_eq!(a.normal, n);
            assert_eq!(cached, plain);
            let kt = law.params.tangential_stiffness_ratio * n.stiffness;
            assert_eq!(a.contact.tangential_damping, damping_coefficient(&law.normal, 2e-6, kt));
        }
    }

    #[test]
    fn eepa_friction_limit_measures_from_the_adhesive_limit() {
        use crate::params::PairParams;
        let mut params = PairParams::default();
        params.friction_limit = FrictionLimit::Eepa;
        let law = params.validate().unwrap();
        let model = EepaNormal { law: &law, exponents: Linear };
        let c = model.pair_constants(1e-6, 2.5e-4);
        // Virgin branch: Fn + kadh δ.
        let e = model.evaluate(1e-5, 0.0, &c, &mut 0.0);
        assert_eq!(e.contact.friction_normal_force, 1e3 * 1e-5 + 600.0 * 1e-5);
        // On the adhesive limit the friction normal force is zero.
        let e = model.evaluate(5e-6, 0.0, &c, &mut 1e-5);
        assert_eq!(e.normal.branch, Branch::Adhesive);
        assert_eq!(e.contact.friction_normal_force, 0.0);
        params.friction_limit = FrictionLimit::Coulomb;
        let law = params.validate().unwrap();
        let e = EepaNormal { law: &law, exponents: Linear }.evaluate(5e-6, 0.0, &c, &mut 1e-5);
        assert_eq!(e.contact.friction_normal_force, e.contact.force);
    }

    #[test]
    fn repulsive_limit_reads_the_push_and_no_pull() {
        use crate::params::PairParams;
        let mut params = PairParams::default();
        params.friction_limit = FrictionLimit::Repulsive;
        params.normal.pull_off_force = -2e-3;
        params.normal.restitution = 0.5;
        let law = params.validate().unwrap();
        let model = EepaNormal { law: &law, exponents: Linear };
        let c = model.pair_constants(1e-6, 2.5e-4);
        // Pushing (virgin branch, f0 smaller than k1 δ): the limit reads Fn itself.
        let e = model.evaluate(1e-5, -0.01, &c, &mut 0.0);
        assert!(e.contact.force > 0.0);
        assert_eq!(e.contact.friction_normal_force, e.contact.force);
        // Pulling: on the adhesive branch, by f0 alone at a fresh contact, and by damping while
        // separating: +0.0 every time, where Coulomb's limit reads |Fn| > 0.
        for (overlap, start, vn) in [(5e-6, 1e-5, 0.0), (1e-6, 0.0, 0.0), (1e-5, 1e-5, 1.0)] {
            let e = model.evaluate(overlap, vn, &c, &mut start.clone());
            assert!(e.contact.force < 0.0, "{overlap} {vn}: Fn = {}", e.contact.force);
            assert_eq!(e.contact.friction_normal_force.to_bits(), 0.0f64.to_bits());
        }
        assert_eq!(repulsive_part(-0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(repulsive_part(f64::NAN).to_bits(), 0.0f64.to_bits());
    }
}
