//! LIGGGHTS 3.8's own normal models as pure kernels, in LIGGGHTS' order of operations, so an
//! engine built on them agrees with LIGGGHTS bit for bit where the inputs agree:
//!
//! - `hooke/stiffness` (normal_model_hooke_stiffness.h): Fn = −γn vn + kn δ, with kn, kt from
//!   the properties `kn`, `kt` and γn = m* `gamman`, γt = m* `gammat` (or the absolute values
//!   `gamman_abs`, `gammat_abs` with `absolute_damping on`).
//! - `edinburgh/stiffness` with `fixKc on` (normal_model_edinburgh_stiffness.h): the paper's
//!   Eq. 1 written as k2 (δ^n − δmax^n) + k1 δmax^n, clamped by k1 δ^n and −kadh δ^χ, with
//!   kt = kn = k1 and γt = γn = sqrt(4 m* k1 / (1 + (π / ln e)²)). Its quirks are kept: the
//!   adhesive-branch update is δmax ← (k2 + kadh)/(k2 − k1) · δ (δ, not δ^n, for any n), and
//!   `limitForce` (default on) zeroes every negative total force when f0 = 0 (with `fixKc on`
//!   LIGGGHTS tests a k_adh that is always 0 there), i.e. it removes adhesion altogether.
//! - `hertz` (normal_model_hertz.h), particle–particle and particle–wall, with `limitForce`.
//! - `hooke` (normal_model_hooke.h): a linear spring kn fitted to Hertz at the
//!   `characteristicVelocity`, and `hooke/hysteresis` (normal_model_hooke_hysteresis.h), its
//!   elasto-plastic adhesive variant.
//!
//! Each is a [`NormalModel`] ([`HookeStiffness`], [`EdinburghNormal`], [`Hertz`], [`Hooke`],
//! [`HookeHysteresis`]), which
//! [`crate::contact::pair`] and [`crate::contact::wall`] combine with LIGGGHTS' tangential and
//! rolling models.

use crate::energy::{hertz_energy, linear_energy, HystereticEnergy};
use crate::model::{HistoryValue, NormalContact, NormalEnergy, NormalModel, PairConstants};
use crate::model::Branch;
use crate::normal::Exponents;

/// What LIGGGHTS' spring models (hooke/stiffness, hertz, hooke) leave in sidata: Fn = −γn vn
/// + kn δ, set to 0 where negative with `limitForce`, and their stiffnesses and damping.
#[inline(always)]
fn spring_contact(kn: f64, kt: f64, gamman: f64, gammat: f64, overlap: f64, normal_velocity: f64, limit_force: bool) -> NormalContact {
    let damping = -gamman * normal_velocity;
    let contact = kn * overlap;
    let mut force = damping + contact;
    if limit_force && force < 0.0 {
        force = 0.0;
    }
    NormalContact {
        force,
        friction_normal_force: force,
        stiffness: kn,
        tangential_stiffness: kt,
        damping: gamman,
        tangential_damping: gammat,
        branch: Branch::Elastic,
    }
}

/// Y* = 1 / ((1 − νi²)/Ei + (1 − νj²)/Ej), Pa, as global_properties.cpp forms LIGGGHTS' Yeff.
pub fn effective_youngs_modulus(youngs_i: f64, poisson_i: f64, youngs_j: f64, poisson_j: f64) -> f64 {
    1.0 / ((1.0 - poisson_i * poisson_i) / youngs_i + (1.0 - poisson_j * poisson_j) / youngs_j)
}

/// `hooke/stiffness` constants of one type pair (property values as given in the deck).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HookeStiffness {
    /// `kn`, N/m.
    pub kn: f64,
    /// `kt`, N/m.
    pub kt: f64,
    /// `gamman` (1/s, multiplied by m*) or `gamman_abs` (kg/s) with `absolute_damping`.
    pub gamman: f64,
    /// `gammat` or `gammat_abs`.
    pub gammat: f64,
    pub absolute_damping: bool,
    pub tangential_damping: bool,
    pub limit_force: bool,
}

/// Fn = −γn vn + kn δ (normal_model_hooke_stiffness.h).
#[inline(always)]
pub fn hooke_stiffness(p: &HookeStiffness, overlap: f64, normal_velocity: f64, effective_mass: f64) -> NormalContact {
    let (gamman, mut gammat) = if p.absolute_damping {
        (p.gamman, p.gammat)
    } else {
        (effective_mass * p.gamman, effective_mass * p.gammat)
    };
    if !p.tangential_damping {
        gammat = 0.0;
    }
    spring_contact(p.kn, p.kt, gamman, gammat, overlap, normal_velocity, p.limit_force)
}

impl NormalModel for HookeStiffness {
    const HISTORY: &'static [HistoryValue] = &[];

    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, _: &mut [f64], _: bool) -> NormalContact {
        hooke_stiffness(self, overlap, normal_velocity, c[0])
    }

    fn timestep_stiffness(&self, _: f64) -> Option<f64> {
        Some(self.kn)
    }

    fn energy(&self, overlap: f64, _: &[f64], _: &[f64], normal: &NormalContact) -> NormalEnergy {
        NormalEnergy { stored: linear_energy(normal.stiffness, overlap), plastic: 0.0 }
    }
}

/// `edinburgh/stiffness` constants of one type pair with `fixKc on`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdinburghStiffness {
    /// k1 = `LoadingStiffness`, N/m^n.
    pub k1: f64,
    /// `UnloadingStiffness`: the ratio k2 / k1.
    pub unloading_ratio: f64,
    /// `coefficientAdhesionStiffness`: the ratio kadh / k1.
    pub adhesion_ratio: f64,
    /// ln e of `coefficientRestitution` (LIGGGHTS' CoeffRestLog; 0 for e = 1).
    pub log_restitution: f64,
    /// f0 = `pullOffForce`, N.
    pub pull_off_force: f64,
    pub tangential_damping: bool,
    /// `limitForce` (LIGGGHTS' default: on).
    pub limit_force: bool,
}

impl EdinburghStiffness {
    /// γn = sqrt(4 m* kn / (1 + (π / ln e)²)), kg/s, as LIGGGHTS computes it per contact
    /// (π/0 = ∞ gives 0 for e = 1). It depends only on the pair, so engines may cache it.
    #[inline(always)]
    pub fn damping(&self, effective_mass: f64) -> f64 {
        let ratio = std::f64::consts::PI / self.log_restitution;
        (4.0 * effective_mass * self.k1 / (1.0 + ratio * ratio)).sqrt()
    }
}

/// The `fixKc on` branch of normal_model_edinburgh_stiffness.h, with γn = `gamman`
/// ([`EdinburghStiffness::damping`] of the pair's m*). `max_overlap` is the history value
/// `deltaMax`, m. The exponents n (`overlapExponent`) and χ (`adhesionExponent`) come in as
/// `E` (see [`crate::with_shape`]); `Linear` is LIGGGHTS' pow(δ, 1) = δ exactly.
#[inline(always)]
pub fn edinburgh_stiffness<E: Exponents>(
    exponents: E,
    p: &EdinburghStiffness,
    overlap: f64,
    normal_velocity: f64,
    gamman: f64,
    max_overlap: &mut f64,
) -> NormalContact {
    let kn = p.k1;
    let k1 = kn;
    let k2 = kn * p.unloading_ratio;
    let gammat = if p.tangential_damping { gamman } else { 0.0 };
    let kadh = p.adhesion_ratio * kn;

    if overlap > *max_overlap {
        *max_overlap = overlap;
    }
    let delta_max = *max_overlap;
    let overlap_n = exponents.pow_n(overlap);
    let overlap_chi = exponents.pow_chi(overlap, overlap_n);
    let max_n = exponents.pow_n(delta_max);
    // Unloading/reloading line through the turning point (δmax, k1 δmax^n).
    let elastic = k2 * (overlap_n - max_n) + k1 * max_n;
    let (contact, branch) = if elastic >= k1 * overlap_n {
        (k1 * overlap_n, Branch::Virgin)
    } else if elastic > -kadh * overlap_chi {
        (elastic, Branch::Elastic)
    } else {
        // Adhesive branch: LIGGGHTS moves δmax with δ itself (not δ^n).
        *max_overlap = ((k2 + kadh) / (k2 - k1)) * overlap;
        (-kadh * overlap_chi, Branch::Adhesive)
    };
    let damping = -gamman * normal_velocity;
    let mut force = damping + contact + p.pull_off_force;
    // LIGGGHTS tests `k_adh == 0`, but with fixKc on that k_adh is an outer variable that stays 0.
    if p.limit_force && force < 0.0 && p.pull_off_force == 0.0 {
        force = 0.0;
    }
    NormalContact {
        force,
        friction_normal_force: force,
        stiffness: kn,
        tangential_stiffness: kn,
        damping: gamman,
        tangential_damping: gammat,
        branch,
    }
}

/// `edinburgh/stiffness` (`fixKc on`) of one type pair as a [`NormalModel`]: its constants and
/// the exponent type of the run.
#[derive(Clone, Copy, Debug)]
pub struct EdinburghNormal<'a, E> {
    pub params: &'a EdinburghStiffness,
    pub exponents: E,
}

/// LIGGGHTS registers `deltaMax` with newton flag "1" (normal_model_edinburgh_stiffness.h), so
/// it changes sign when the pair is stored from the other side: eepa-dem does the same.
const EDINBURGH_HISTORY: [HistoryValue; 1] = [HistoryValue { label: c"max_overlap [m]", flips_on_swap: true }];

impl<E: Exponents> NormalModel for EdinburghNormal<'_, E> {
    const HISTORY: &'static [HistoryValue] = &EDINBURGH_HISTORY;

    /// Slot 1: γn, which depends only on the pair.
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        [effective_mass, self.params.damping(effective_mass), effective_radius, 0.0]
    }

    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, history: &mut [f64], _: bool) -> NormalContact {
        edinburgh_stiffness(self.exponents, self.params, overlap, normal_velocity, c[1], &mut history[0])
    }

    /// k2 = k1 · `UnloadingStiffness`: the unloading branch (n = 1 gives the spring constant).
    fn timestep_stiffness(&self, _: f64) -> Option<f64> {
        Some(self.params.k1 * self.params.unloading_ratio)
    }

    fn energy(&self, overlap: f64, before: &[f64], after: &[f64], normal: &NormalContact) -> NormalEnergy {
        self.energy_constants().normal_energy(overlap, before[0], after[0], normal.branch)
    }
}

impl<E: Exponents> EdinburghNormal<'_, E> {
    /// The hysteretic law's constants as the energy closed forms take them.
    pub fn energy_constants(&self) -> HystereticEnergy {
        let p = self.params;
        let (n, chi) = self.exponents.values();
        HystereticEnergy { k1: p.k1, k2: p.k1 * p.unloading_ratio, kadh: p.adhesion_ratio * p.k1, f0: p.pull_off_force, n, chi }
    }
}

/// `hertz` constants of one type pair (LIGGGHTS' Yeff, Geff, betaeff).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hertz {
    /// Y*, Pa.
    pub effective_youngs_modulus: f64,
    /// G*, Pa.
    pub effective_shear_modulus: f64,
    /// β = ln e / sqrt(ln² e + π²).
    pub damping_ratio: f64,
    pub tangential_damping: bool,
    pub limit_force: bool,
}

impl Hertz {
    /// Y*, G* and β from both sides' E, ν and the pair's e, as global_properties.cpp forms them.
    pub fn from_materials(
        youngs_i: f64,
        poisson_i: f64,
        youngs_j: f64,
        poisson_j: f64,
        restitution: f64,
        tangential_damping: bool,
        limit_force: bool,
    ) -> Self {
        let (yi, vi, yj, vj) = (youngs_i, poisson_i, youngs_j, poisson_j);
        let log_e = restitution.ln();
        Hertz {
            effective_youngs_modulus: effective_youngs_modulus(yi, vi, yj, vj),
            effective_shear_modulus: 1.0 / (2.0 * (2.0 - vi) * (1.0 + vi) / yi + 2.0 * (2.0 - vj) * (1.0 + vj) / yj),
            damping_ratio: log_e / (log_e * log_e + std::f64::consts::PI * std::f64::consts::PI).sqrt(),
            tangential_damping,
            limit_force,
        }
    }
}

const SQRT_FIVE_OVER_SIX: f64 = 0.912_870_929_175_276_9;

/// normal_model_hertz.h. `effective_radius` is R1R2/(R1+R2) for a pair, R for a wall.
#[inline(always)]
pub fn hertz(p: &Hertz, effective_radius: f64, overlap: f64, normal_velocity: f64, effective_mass: f64) -> NormalContact {
    let sqrtval = (effective_radius * overlap).sqrt();
    let sn = 2.0 * p.effective_youngs_modulus * sqrtval;
    let st = 8.0 * p.effective_shear_modulus * sqrtval;
    let kn = 4.0 / 3.0 * p.effective_youngs_modulus * sqrtval;
    let kt = st;
    let gamman = -2.0 * SQRT_FIVE_OVER_SIX * p.damping_ratio * (sn * effective_mass).sqrt();
    let gammat =
        if p.tangential_damping { -2.0 * SQRT_FIVE_OVER_SIX * p.damping_ratio * (st * effective_mass).sqrt() } else { 0.0 };
    spring_contact(kn, kt, gamman, gammat, overlap, normal_velocity, p.limit_force)
}

impl NormalModel for Hertz {
    const HISTORY: &'static [HistoryValue] = &[];

    /// Slot 1: R*, the radius the Hertz stiffness takes (the sphere's radius at a wall).
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        [effective_mass, effective_radius, effective_radius, 0.0]
    }

    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, _: &mut [f64], _: bool) -> NormalContact {
        hertz(self, c[1], overlap, normal_velocity, c[0])
    }

    /// None: kn grows as sqrt(δ); the Rayleigh time bounds the step
    /// ([`crate::timestep::rayleigh_time`]).
    fn timestep_stiffness(&self, _: f64) -> Option<f64> {
        None
    }

    fn energy(&self, overlap: f64, _: &[f64], _: &[f64], normal: &NormalContact) -> NormalEnergy {
        NormalEnergy { stored: hertz_energy(normal.stiffness, overlap), plastic: 0.0 }
    }
}

/// `hooke` constants of one type pair (normal_model_hooke.h): the spring is fitted to Hertz at
/// the impact speed `characteristicVelocity`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hooke {
    /// Y*, Pa (as for [`Hertz`]).
    pub effective_youngs_modulus: f64,
    /// ln e of `coefficientRestitution`.
    pub log_restitution: f64,
    /// `characteristicVelocity`, m/s.
    pub characteristic_velocity: f64,
    /// `ktToKnUser`: kt = 2/7 kn (LIGGGHTS multiplies by 0.285714286), else kt = kn.
    pub kt_to_kn: bool,
    pub tangential_damping: bool,
    pub limit_force: bool,
}

impl Hooke {
    /// kn = 16/15 sqrt(R*) Y* (15 m* v² / (16 sqrt(R*) Y*))^(1/5), N/m: the linear spring that
    /// reaches Hertz's peak overlap at impact speed v (the same for hooke/hysteresis).
    #[inline(always)]
    pub fn stiffness(&self, effective_mass: f64, effective_radius: f64) -> f64 {
        let sqrtval = effective_radius.sqrt();
        let (y, v) = (self.effective_youngs_modulus, self.characteristic_velocity);
        16.0 / 15.0 * sqrtval * y * (15.0 * effective_mass * v * v / (16.0 * sqrtval * y)).powf(0.2)
    }

    /// γn = sqrt(4 m* kn ln²e / (ln²e + π²)), kg/s (hooke's form of the formula).
    #[inline(always)]
    fn damping(&self, effective_mass: f64, kn: f64) -> f64 {
        let log_sq = self.log_restitution * self.log_restitution;
        (4.0 * effective_mass * kn * log_sq / (log_sq + std::f64::consts::PI * std::f64::consts::PI)).sqrt()
    }
}

/// normal_model_hooke.h: Fn = −γn vn + kn δ, with kn and γn of the pair ([`Hooke::stiffness`]).
#[inline(always)]
pub fn hooke(p: &Hooke, kn: f64, gamman: f64, overlap: f64, normal_velocity: f64) -> NormalContact {
    let kt = if p.kt_to_kn { kn * 0.285714286 } else { kn };
    let gammat = if p.tangential_damping { gamman } else { 0.0 };
    spring_contact(kn, kt, gamman, gammat, overlap, normal_velocity, p.limit_force)
}

impl NormalModel for Hooke {
    const HISTORY: &'static [HistoryValue] = &[];

    /// Slot 1: kn, slot 3: γn; both depend only on the pair.
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        let kn = self.stiffness(effective_mass, effective_radius);
        [effective_mass, kn, effective_radius, self.damping(effective_mass, kn)]
    }

    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, _: &mut [f64], _: bool) -> NormalContact {
        hooke(self, c[1], c[3], overlap, normal_velocity)
    }

    /// None: kn depends on the pair's mass; the Rayleigh time bounds the step.
    fn timestep_stiffness(&self, _: f64) -> Option<f64> {
        None
    }

    fn energy(&self, overlap: f64, _: &[f64], _: &[f64], normal: &NormalContact) -> NormalEnergy {
        NormalEnergy { stored: linear_energy(normal.stiffness, overlap), plastic: 0.0 }
    }
}

/// `hooke/hysteresis` constants of one type pair (normal_model_hooke_hysteresis.h): hooke's
/// kn for virgin loading, an unloading stiffness k2 that grows from kn to k2max with the
/// maximum overlap, and an adhesive branch −kc δ (Walton and Braun, with Luding's stiffening).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HookeHysteresis {
    /// Y*, ln e and v as for hooke (its `ktToKnUser` and `limitForce` are not read).
    pub hooke: Hooke,
    /// `coefficientMaxElasticStiffness`: k2max / kn.
    pub max_stiffness_ratio: f64,
    /// `coefficientAdhesionStiffness`: kc / kn.
    pub adhesion_ratio: f64,
    /// `coefficientPlasticityDepth` φf: the plastic overlap where k2 reaches k2max, in units of
    /// the diameter 2 R*.
    pub plasticity_depth: f64,
}

const HOOKE_HYSTERESIS_HISTORY: [HistoryValue; 1] = [HistoryValue { label: c"max_overlap [m]", flips_on_swap: false }];

impl NormalModel for HookeHysteresis {
    /// LIGGGHTS registers deltaMax with newton flag 0.
    const HISTORY: &'static [HistoryValue] = &HOOKE_HYSTERESIS_HISTORY;

    /// Slot 1: kn, slot 3: γn = sqrt(4 m* kn / (1 + (π / ln e)²)) (this model's form).
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        let kn = self.hooke.stiffness(effective_mass, effective_radius);
        let ratio = std::f64::consts::PI / self.hooke.log_restitution;
        [effective_mass, kn, effective_radius, (4.0 * effective_mass * kn / (1.0 + ratio * ratio)).sqrt()]
    }

    /// The maximum overlap follows the overlap on loading in every evaluation; the adhesive
    /// branch moves it only when `update` (as LIGGGHTS does).
    #[inline(always)]
    fn normal(&self, overlap: f64, normal_velocity: f64, c: &PairConstants, history: &mut [f64], update: bool) -> NormalContact {
        let (kn, reff, gamman) = (c[1], c[2], c[3]);
        let k2max = kn * self.max_stiffness_ratio;
        let kc = kn * self.adhesion_ratio;
        if overlap > history[0] {
            history[0] = overlap;
        }
        let max = history[0];
        let max_lim = (k2max / (k2max - kn)) * self.plasticity_depth * 2.0 * reff;
        let adhesive = |history: &mut [f64]| {
            if update {
                history[0] = 0.5 * (overlap + (overlap * overlap + 4.0 * ((kn + kc) * overlap * max_lim / (k2max - kn))).sqrt());
            }
            (-kc * overlap, Branch::Adhesive)
        };
        let (hysteretic, branch) = if max >= max_lim {
            let trial = k2max * (overlap - max_lim) + kn * max_lim;
            if trial >= -kc * overlap {
                (trial, Branch::Elastic)
            } else {
                adhesive(history)
            }
        } else {
            let k2 = kn + (k2max - kn) * max / max_lim;
            let trial = k2 * (overlap - max) + kn * max;
            if trial >= kn * overlap {
                (kn * overlap, Branch::Virgin)
            } else if trial > -kc * overlap {
                (trial, Branch::Elastic)
            } else {
                adhesive(history)
            }
        };
        let force = hysteretic + -gamman * normal_velocity;
        NormalContact {
            force,
            friction_normal_force: force,
            stiffness: kn,
            tangential_stiffness: kn,
            damping: gamman,
            tangential_damping: if self.hooke.tangential_damping { gamman } else { 0.0 },
            branch,
        }
    }

    /// None: kn depends on the pair's mass; the Rayleigh time bounds the step.
    fn timestep_stiffness(&self, _: f64) -> Option<f64> {
        None
    }

    /// Stored: the elastic energy kn δ²/2 on virgin loading. The unloading branches' energy
    /// and the plastic work are not split out: the ledger's residual carries them.
    fn energy(&self, overlap: f64, _: &[f64], _: &[f64], normal: &NormalContact) -> NormalEnergy {
        let stored = if normal.branch == Branch::Virgin { linear_energy(normal.stiffness, overlap) } else { 0.0 };
        NormalEnergy { stored, plastic: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normal::Linear;

    fn edinburgh() -> EdinburghStiffness {
        EdinburghStiffness {
            k1: 1e3,
            unloading_ratio: 25.0,
            adhesion_ratio: 0.6,
            log_restitution: 0.5f64.ln(),
            pull_off_force: 0.0,
            tangential_damping: true,
            limit_force: false,
        }
    }

    #[test]
    fn edinburgh_virgin_loading_is_k1_delta_plus_damping() {
        let p = edinburgh();
        let mut max = 0.0;
        let n = edinburgh_stiffness(Linear, &p, 1e-5, 0.0, p.damping(1e-6), &mut max);
        assert_eq!(n.force, 1e3 * 1e-5);
        assert_eq!(max, 1e-5);
        assert_eq!((n.stiffness, n.tangential_stiffness), (1e3, 1e3));
        assert_eq!(n.damping, n.tangential_damping);
    }

    #[test]
    fn edinburgh_adhesive_branch_moves_delta_max_with_delta() {
        let p = edinburgh();
        let mut max = 1e-5;
        // k2 (δ − δmax) + k1 δmax < −kadh δ for δ well below the plastic overlap.
        let n = edinburgh_stiffness(Linear, &p, 5e-6, 0.0, p.damping(1e-6), &mut max);
        assert_eq!(n.branch, Branch::Adhesive);
        assert_eq!(n.force, -600.0 * 5e-6);
        assert_eq!(max, ((25e3 + 600.0) / (25e3 - 1e3)) * 5e-6);
    }

    #[test]
    fn edinburgh_limit_force_removes_tension() {
        let p = EdinburghStiffness { limit_force: true, ..edinburgh() };
        let mut max = 1e-5;
        let n = edinburgh_stiffness(Linear, &p, 5e-6, 0.0, p.damping(1e-6), &mut max);
        assert_eq!(n.force, 0.0);
    }

    #[test]
    fn edinburgh_elastic_restitution_has_no_damping() {
        let p = EdinburghStiffness { log_restitution: 0.0, ..edinburgh() };
        let mut max = 0.0;
        let n = edinburgh_stiffness(Linear, &p, 1e-5, -1.0, p.damping(1e-6), &mut max);
        assert_eq!(n.damping, 0.0);
    }

    #[test]
    fn hooke_damping_scales_with_effective_mass() {
        let p = HookeStiffness {
            kn: 1e3,
            kt: 500.0,
            gamman: 10.0,
            gammat: 5.0,
            absolute_damping: false,
            tangential_damping: true,
            limit_force: false,
        };
        let n = hooke_stiffness(&p, 1e-5, -0.1, 2e-6);
        let gamman = 2e-6 * 10.0;
        assert_eq!(n.damping, gamman);
        assert_eq!(n.force, -gamman * -0.1 + 1e3 * 1e-5);
    }

    fn paper_wall() -> Hertz {
        Hertz::from_materials(2.6e10, 0.3, 2.6e10, 0.3, 0.5, true, false)
    }

    #[test]
    fn hertz_force_is_four_thirds_y_sqrt_r_delta_cubed() {
        let p = paper_wall();
        let (r, d) = (5e-4, 1e-6);
        let n = hertz(&p, r, d, 0.0, 1e-6);
        let expected = 4.0 / 3.0 * p.effective_youngs_modulus * (r * d * d * d).sqrt();
        assert!((n.force - expected).abs() < 1e-12 * expected);
        // Y* of two equal materials: E / (2 (1 − ν²)).
        assert!((p.effective_youngs_modulus - 2.6e10 / (2.0 * 0.91)).abs() < 1.0);
    }

    #[test]
    fn hertz_approach_is_damped_repulsively() {
        let p = paper_wall();
        let n = hertz(&p, 5e-4, 1e-6, -0.1, 1e-6);
        assert!(n.damping > 0.0);
        assert!(n.force > hertz(&p, 5e-4, 1e-6, 0.0, 1e-6).force);
    }

    #[test]
    fn pair_constants_cache_what_the_kernels_take() {
        let p = edinburgh();
        let model = EdinburghNormal { params: &p, exponents: Linear };
        let c = model.pair_constants(1e-6, 2.5e-4);
        assert_eq!(c, [1e-6, p.damping(1e-6), 2.5e-4, 0.0]);
        let (mut a, mut b) = ([0.0], 0.0);
        let via_model = model.normal(1e-5, -0.1, &c, &mut a, true);
        assert_eq!(via_model, edinburgh_stiffness(Linear, &p, 1e-5, -0.1, p.damping(1e-6), &mut b));
        assert_eq!(a[0], b);
        assert_eq!(paper_wall().pair_constants(1e-6, 5e-4)[1], 5e-4);
    }

    fn fitted_hooke() -> Hooke {
        Hooke {
            effective_youngs_modulus: 5e6 / (2.0 * (1.0 - 0.45 * 0.45)),
            log_restitution: 0.5f64.ln(),
            characteristic_velocity: 2.0,
            kt_to_kn: false,
            tangential_damping: true,
            limit_force: false,
        }
    }

    #[test]
    fn hooke_spring_reaches_hertz_peak_overlap_at_the_characteristic_velocity() {
        // An undamped linear spring kn hit at v peaks at v sqrt(m*/kn); Hertz peaks at
        // (15 m* v² / (16 Y* sqrt(R*)))^(2/5).
        let p = fitted_hooke();
        let (m, r, v) = (3e-6, 2.5e-4, p.characteristic_velocity);
        let kn = p.stiffness(m, r);
        let hertz_peak = (15.0 * m * v * v / (16.0 * p.effective_youngs_modulus * r.sqrt())).powf(0.4);
        assert!((v * (m / kn).sqrt() / hertz_peak - 1.0).abs() < 1e-12);
        let c = p.pair_constants(m, r);
        assert_eq!((c[1], c[2]), (kn, r));
        // γn gives the restitution e of a linear damped spring: ln e = −π β / sqrt(1 − β²).
        let beta = c[3] / (2.0 * (m * kn).sqrt());
        assert!((-std::f64::consts::PI * beta / (1.0 - beta * beta).sqrt() - p.log_restitution).abs() < 1e-12);
        let n = p.normal(1e-5, 0.0, &c, &mut [], true);
        assert_eq!((n.force, n.tangential_stiffness, n.tangential_damping), (kn * 1e-5, kn, c[3]));
        let q = Hooke { kt_to_kn: true, tangential_damping: false, ..p };
        let n = q.normal(1e-5, 0.0, &c, &mut [], true);
        assert_eq!((n.tangential_stiffness, n.tangential_damping), (kn * 0.285714286, 0.0));
    }

    #[test]
    fn hooke_hysteresis_loads_on_kn_unloads_on_k2_and_holds_on_the_adhesive_branch() {
        let p = HookeHysteresis { hooke: fitted_hooke(), max_stiffness_ratio: 2.0, adhesion_ratio: 0.2, plasticity_depth: 0.05 };
        let c = p.pair_constants(3e-6, 2.5e-4);
        let (kn, reff) = (c[1], c[2]);
        let (k2max, kc) = (2.0 * kn, 0.2 * kn);
        let max_lim = 2.0 * 0.05 * 2.0 * reff;
        let mut h = [0.0];
        // Virgin loading to 1e-5, below the plastic limit: kn δ, δmax follows.
        let n = p.normal(1e-5, 0.0, &c, &mut h, true);
        assert_eq!((n.force, n.branch, h[0]), (kn * 1e-5, Branch::Virgin, 1e-5));
        // Unloading: k2 (δ − δmax) + kn δmax with k2 = kn + (k2max − kn) δmax / δlim.
        let k2 = kn + (k2max - kn) * 1e-5 / max_lim;
        let n = p.normal(8e-6, 0.0, &c, &mut h, true);
        assert_eq!(n.branch, Branch::Elastic);
        assert!((n.force - (k2 * (8e-6 - 1e-5) + kn * 1e-5)).abs() < 1e-15 * kn);
        // Far below: −kc δ, and δmax moves so that the unloading line meets −kc δ at δ.
        let mut set_up = h;
        let n = p.normal(1e-6, 0.0, &c, &mut set_up, false);
        assert_eq!((n.force, n.branch, set_up), (-kc * 1e-6, Branch::Adhesive, h), "a set-up evaluation leaves δmax");
        let n = p.normal(1e-6, 0.0, &c, &mut h, true);
        assert_eq!(n.branch, Branch::Adhesive);
        let k2_new = kn + (k2max - kn) * h[0] / max_lim;
        assert!((k2_new * (1e-6 - h[0]) + kn * h[0] + kc * 1e-6).abs() < 1e-12 * kn * 1e-6, "δmax {:e}", h[0]);
        assert!(h[0] < 1e-5);
    }

    #[test]
    fn history_declarations() {
        assert_eq!(HookeStiffness::HISTORY.len() + Hertz::HISTORY.len(), 0);
        let edinburgh = <EdinburghNormal<Linear> as NormalModel>::HISTORY;
        assert_eq!(edinburgh.len(), 1);
        assert!(edinburgh[0].flips_on_swap, "LIGGGHTS' deltaMax is registered with newton flag 1");
    }

    #[test]
    fn edinburgh_declares_the_energies_and_stiffness_of_the_equivalent_eepa_law() {
        // fixKc on with n = 1 is the paper's Eq. 2: k2 = ratio k1, kadh = ratio k1.
        use crate::normal::EepaNormal;
        use crate::params::{NormalParams, PairParams};
        let p = EdinburghStiffness { log_restitution: 0.0, ..edinburgh() };
        let edinburgh = EdinburghNormal { params: &p, exponents: Linear };
        let normal = NormalParams { unloading_stiffness: 25e3, adhesion_stiffness: 600.0, ..Default::default() };
        let law = PairParams { normal, ..Default::default() }.validate().unwrap();
        let eepa = EepaNormal { law: &law, exponents: Linear };
        assert_eq!(edinburgh.timestep_stiffness(1e-5), Some(25e3));
        assert_eq!(eepa.timestep_stiffness(1e-5), Some(25e3));
        // Virgin loading past the maximum, then unloading onto the adhesive branch.
        for (overlap, before) in [(1.2e-5, 1e-5), (4e-6, 1e-5)] {
            let (mut a, mut b) = ([before], [before]);
            let na = edinburgh.normal(overlap, 0.0, &edinburgh.pair_constants(1e-6, 2.5e-4), &mut a, true);
            let nb = eepa.normal(overlap, 0.0, &eepa.pair_constants(1e-6, 2.5e-4), &mut b, true);
            assert_eq!((na.force, na.branch, a), (nb.force, nb.branch, b));
            let (ea, eb) = (edinburgh.energy(overlap, &[before], &a, &na), eepa.energy(overlap, &[before], &b, &nb));
            assert_eq!(ea, eb);
            assert!(ea.plastic > 0.0 && ea.stored > 0.0, "{ea:?}");
        }
    }

    #[test]
    fn spring_models_declare_their_closed_form_energies() {
        let hooke = HookeStiffness {
            kn: 1e3,
            kt: 500.0,
            gamman: 0.0,
            gammat: 0.0,
            absolute_damping: true,
            tangential_damping: true,
            limit_force: false,
        };
        let n = hooke.normal(1e-5, 0.0, &hooke.pair_constants(1e-6, 2.5e-4), &mut [], true);
        assert_eq!(hooke.energy(1e-5, &[], &[], &n), NormalEnergy { stored: 0.5 * 1e3 * 1e-10, plastic: 0.0 });
        assert_eq!(hooke.timestep_stiffness(1e-5), Some(1e3));
        let wall = paper_wall();
        let n = wall.normal(1e-6, 0.0, &wall.pair_constants(1e-6, 5e-4), &mut [], true);
        // ∫ F dδ of F = c δ^1.5 (c = 4/3 Y* sqrt(R)) is 0.4 c δ^2.5 = 0.4 F δ.
        let stored = wall.energy(1e-6, &[], &[], &n).stored;
        assert!((stored - 0.4 * n.force * 1e-6).abs() < 1e-12 * stored);
        assert_eq!(wall.timestep_stiffness(1e-6), None);
    }
}
