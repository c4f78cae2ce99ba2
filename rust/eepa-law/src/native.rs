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
//!
//! and the glue that LIGGGHTS' `tangential history|no_history|off` and `rolling_friction
//! cdt|epsd2|off` (plus the paper's EDEM form) apply on top of any normal model, for a pair and
//! for a wall ([`finish_pair`], [`finish_wall`]). [`wall_kinematics`] reproduces how
//! `fix wall/gran` feeds the default surface model (distance r = R − δ, not |delta|).

use crate::contact::{assemble, Bodies, ContactForces, Kinematics};
use crate::normal::{Branch, Exponents, NormalForce};
use crate::params::RollingModel;
use crate::rolling::{self, RollingTorque};
use crate::tangential::{self, Tangential};
use crate::vector::{remove_normal, Vec3};

/// What a LIGGGHTS normal model leaves in `sidata` for the tangential and rolling models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NativeNormal {
    /// Total normal force applied, N (positive repulsive), after `limitForce`.
    pub force: f64,
    /// sidata.Fn as the tangential and rolling models read it, N: `force`, except for the
    /// EEPA friction limit (Fn + kadh δ^χ − f0).
    pub friction_normal_force: f64,
    /// sidata.kn, N/m.
    pub kn: f64,
    /// sidata.kt, N/m.
    pub kt: f64,
    /// sidata.gamman, kg/s.
    pub gamman: f64,
    /// sidata.gammat, kg/s (0 with `tangential_damping off`).
    pub gammat: f64,
    pub branch: Branch,
}

impl NativeNormal {
    /// The normal part of a contact of the project's EEPA law (eepa-law's `normal_force`), as
    /// the LIGGGHTS shim hands it to LIGGGHTS' sub-models: kn = the secant stiffness, kt = kT/k1
    /// of it, γt from kt, and (with the EEPA friction limit) sidata.Fn = Fn + kadh δ^χ − f0.
    pub fn from_eepa<E: Exponents>(
        exponents: E,
        law: &crate::params::Law,
        normal: &NormalForce,
        overlap: f64,
        effective_mass: f64,
        tangential_damping: bool,
        eepa_friction_limit: bool,
    ) -> NativeNormal {
        let kt = law.params.tangential_stiffness_ratio * normal.stiffness;
        let gammat =
            if tangential_damping { crate::normal::damping_coefficient(&law.normal, effective_mass, kt) } else { 0.0 };
        Self::from_eepa_damped(exponents, law, normal, overlap, eepa_friction_limit, gammat)
    }

    /// [`NativeNormal::from_eepa`] with γt given (engines that cache it per pair).
    #[inline(always)]
    pub fn from_eepa_damped<E: Exponents>(
        exponents: E,
        law: &crate::params::Law,
        normal: &NormalForce,
        overlap: f64,
        eepa_friction_limit: bool,
        gammat: f64,
    ) -> NativeNormal {
        let kt = law.params.tangential_stiffness_ratio * normal.stiffness;
        let friction_normal_force = if eepa_friction_limit {
            let adhesion = if normal.branch == Branch::Virgin {
                crate::normal::adhesion_limit(exponents, &law.normal, overlap)
            } else {
                normal.adhesion
            };
            normal.force + adhesion - law.normal.f0
        } else {
            normal.force
        };
        NativeNormal {
            force: normal.force,
            friction_normal_force,
            kn: normal.stiffness,
            kt,
            gamman: normal.damping,
            gammat,
            branch: normal.branch,
        }
    }

    fn as_normal_force(&self, elastic_force: f64) -> NormalForce {
        NormalForce {
            force: self.force,
            elastic_force,
            adhesion: 0.0,
            stiffness: self.kn,
            damping: self.gamman,
            branch: self.branch,
        }
    }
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
pub fn hooke_stiffness(p: &HookeStiffness, overlap: f64, normal_velocity: f64, effective_mass: f64) -> NativeNormal {
    let (gamman, mut gammat) = if p.absolute_damping {
        (p.gamman, p.gammat)
    } else {
        (effective_mass * p.gamman, effective_mass * p.gammat)
    };
    if !p.tangential_damping {
        gammat = 0.0;
    }
    let damping = -gamman * normal_velocity;
    let contact = p.kn * overlap;
    let mut force = damping + contact;
    if p.limit_force && force < 0.0 {
        force = 0.0;
    }
    NativeNormal { force, friction_normal_force: force, kn: p.kn, kt: p.kt, gamman, gammat, branch: Branch::Elastic }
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

/// The `fixKc on` branch of normal_model_edinburgh_stiffness.h. `max_overlap` is the history
/// value `deltaMax`, m. The exponents n (`overlapExponent`) and χ (`adhesionExponent`) come in
/// as `E` (see [`crate::with_shape`]); `Linear` is LIGGGHTS' pow(δ, 1) = δ exactly.
#[inline(always)]
pub fn edinburgh_stiffness<E: Exponents>(
    exponents: E,
    p: &EdinburghStiffness,
    overlap: f64,
    normal_velocity: f64,
    effective_mass: f64,
    max_overlap: &mut f64,
) -> NativeNormal {
    edinburgh_stiffness_damped(exponents, p, overlap, normal_velocity, p.damping(effective_mass), max_overlap)
}

/// [`edinburgh_stiffness`] with γn (`p.damping(m*)`) given.
#[inline(always)]
pub fn edinburgh_stiffness_damped<E: Exponents>(
    exponents: E,
    p: &EdinburghStiffness,
    overlap: f64,
    normal_velocity: f64,
    gamman: f64,
    max_overlap: &mut f64,
) -> NativeNormal {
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
    NativeNormal { force, friction_normal_force: force, kn, kt: kn, gamman, gammat, branch }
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
            effective_youngs_modulus: 1.0 / ((1.0 - vi * vi) / yi + (1.0 - vj * vj) / yj),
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
pub fn hertz(p: &Hertz, effective_radius: f64, overlap: f64, normal_velocity: f64, effective_mass: f64) -> NativeNormal {
    let sqrtval = (effective_radius * overlap).sqrt();
    let sn = 2.0 * p.effective_youngs_modulus * sqrtval;
    let st = 8.0 * p.effective_shear_modulus * sqrtval;
    let kn = 4.0 / 3.0 * p.effective_youngs_modulus * sqrtval;
    let kt = st;
    let gamman = -2.0 * SQRT_FIVE_OVER_SIX * p.damping_ratio * (sn * effective_mass).sqrt();
    let gammat =
        if p.tangential_damping { -2.0 * SQRT_FIVE_OVER_SIX * p.damping_ratio * (st * effective_mass).sqrt() } else { 0.0 };
    let damping = -gamman * normal_velocity;
    let contact = kn * overlap;
    let mut force = damping + contact;
    if p.limit_force && force < 0.0 {
        force = 0.0;
    }
    NativeNormal { force, friction_normal_force: force, kn, kt, gamman, gammat, branch: Branch::Elastic }
}

/// LIGGGHTS' tangential sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tangent {
    Off,
    History,
    NoHistory,
}

/// Tangential and rolling models on top of a normal model, as configured for one type pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubModels {
    pub tangential: Tangent,
    pub rolling: RollingModel,
    /// `coefficientFriction` μ.
    pub friction: f64,
    /// `coefficientRollingFriction` μr.
    pub rolling_friction: f64,
}

impl SubModels {
    /// Doubles of history the sub-models need after the normal model's: shear (3) for
    /// `tangential history`, then the epsd2 spring torque (3).
    pub fn history_len(&self) -> usize {
        (if self.tangential == Tangent::History { 3 } else { 0 })
            + (if self.rolling == RollingModel::Epsd2 { 3 } else { 0 })
    }

    fn rolling_offset(&self) -> usize {
        if self.tangential == Tangent::History {
            3
        } else {
            0
        }
    }
}

#[inline(always)]
fn tangential_force(models: &SubModels, normal: &NativeNormal, kin: &Kinematics, dt: f64, history: &mut [f64], update: bool) -> Tangential {
    let friction_limit = models.friction * normal.friction_normal_force.abs();
    match models.tangential {
        Tangent::Off => Tangential { force: [0.0; 3], sliding: false },
        Tangent::History => {
            let shear: &mut Vec3 = (&mut history[0..3]).try_into().expect("history holds the shear");
            tangential::history_spring(shear, kin.en, kin.tangential_velocity, dt, normal.kt, normal.gammat, friction_limit, update)
        }
        Tangent::NoHistory => tangential::viscous(kin.tangential_velocity, normal.gammat, friction_limit),
    }
}

/// Tangential force and rolling torque of a particle pair on top of `normal`, assembled as
/// LIGGGHTS sums them. `history` is the part after the normal model's
/// ([`SubModels::history_len`] doubles).
#[inline(always)]
pub fn finish_pair(
    models: &SubModels,
    normal: &NativeNormal,
    kin: &Kinematics,
    bodies: &Bodies,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let reff = rolling::effective_radius(bodies.radius_i, Some(bodies.radius_j));
    finish_pair_with_radius(models, normal, kin, bodies, reff, dt, history, update)
}

/// [`finish_pair`] with the rolling lever arm R* = RiRj/(Ri+Rj) given (engines cache it).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn finish_pair_with_radius(
    models: &SubModels,
    normal: &NativeNormal,
    kin: &Kinematics,
    bodies: &Bodies,
    effective_radius: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let tangential = tangential_force(models, normal, kin, dt, history, update);
    let relative_spin =
        [bodies.omega_i[0] - bodies.omega_j[0], bodies.omega_i[1] - bodies.omega_j[1], bodies.omega_i[2] - bodies.omega_j[2]];
    let reff = || effective_radius;
    let rolling = match models.rolling {
        RollingModel::Off => RollingTorque::default(),
        RollingModel::Cdt => rolling::cdt(kin.en, relative_spin, normal.kn, kin.overlap, reff(), models.rolling_friction),
        RollingModel::Edem => rolling::edem(
            normal.friction_normal_force,
            models.rolling_friction,
            bodies.radius_i,
            bodies.omega_i,
            Some((bodies.radius_j, bodies.omega_j)),
        ),
        RollingModel::Epsd2 => {
            let offset = models.rolling_offset();
            let spring: &mut Vec3 = (&mut history[offset..offset + 3]).try_into().expect("history holds the spring");
            rolling::epsd2(spring, kin.en, relative_spin, normal.kt, reff(), normal.friction_normal_force, models.rolling_friction, dt, update)
        }
    };
    assemble(kin, normal.as_normal_force(normal.force), tangential, rolling)
}

#[allow(clippy::neg_cmp_op_on_partial_ord)]
/// `rolling_friction cdt` at a wall, in rolling_model_cdt.h's wall order:
/// r = μr (kn δ) ŵ R, with w = LIGGGHTS' contact spin `wr`, torsion removed.
#[inline(always)]
pub fn cdt_wall(en: Vec3, contact_spin: Vec3, kn: f64, overlap: f64, radius: f64, rolling_friction: f64) -> RollingTorque {
    let [w1, w2, w3] = contact_spin;
    let spin = (w1 * w1 + w2 * w2 + w3 * w3).sqrt();
    if !(spin > 0.0) {
        return RollingTorque::default();
    }
    let fn_rolling = overlap * kn;
    let r = [
        rolling_friction * fn_rolling * w1 / spin * radius,
        rolling_friction * fn_rolling * w2 / spin * radius,
        rolling_friction * fn_rolling * w3 / spin * radius,
    ];
    let r = remove_normal(r, en);
    RollingTorque { torque_i: [-r[0], -r[1], -r[2]], torque_j: r }
}

/// Tangential force and rolling torque of a sphere at a wall (area ratio 1, as for primitive
/// and mesh walls in LIGGGHTS 3.8). `torque_j` of the result is zero.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn finish_wall(
    models: &SubModels,
    normal: &NativeNormal,
    kin: &Kinematics,
    radius: f64,
    omega: Vec3,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let tangential = tangential_force(models, normal, kin, dt, history, update);
    let rolling = match models.rolling {
        RollingModel::Off => RollingTorque::default(),
        RollingModel::Cdt => cdt_wall(kin.en, kin.contact_spin, normal.kn, kin.overlap, radius, models.rolling_friction),
        RollingModel::Edem => rolling::edem(normal.friction_normal_force, models.rolling_friction, radius, omega, None),
        RollingModel::Epsd2 => {
            let offset = models.rolling_offset();
            let spring: &mut Vec3 = (&mut history[offset..offset + 3]).try_into().expect("history holds the spring");
            rolling::epsd2(spring, kin.en, kin.contact_spin, normal.kt, radius, normal.friction_normal_force, models.rolling_friction, dt, update)
        }
    };
    let mut forces = assemble(kin, normal.as_normal_force(normal.force), tangential, rolling);
    forces.torque_j = [0.0; 3];
    forces
}

/// Kinematics of a sphere touching a wall, as `fix wall/gran` sets them up: `delta` is the
/// vector from the wall's contact point to the centre, `wall_overlap` the overlap the wall
/// geometry found (R − distance, > 0), `wall_velocity` the wall's velocity at the contact.
/// LIGGGHTS takes r = R − overlap (not |delta|) for the normal en = delta / r, recomputes the
/// overlap as R − r, and uses the lever R − overlap/2 of the geometric overlap.
#[inline(always)]
pub fn wall_kinematics(delta: Vec3, wall_overlap: f64, radius: f64, velocity: Vec3, wall_velocity: Vec3, omega: Vec3) -> Kinematics {
    let r = radius - wall_overlap;
    let rinv = 1.0 / r;
    let en = [delta[0] * rinv, delta[1] * rinv, delta[2] * rinv];
    let vr = [velocity[0] - wall_velocity[0], velocity[1] - wall_velocity[1], velocity[2] - wall_velocity[2]];
    let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
    let vt = [vr[0] - vn * en[0], vr[1] - vn * en[1], vr[2] - vn * en[2]];
    let overlap = radius - r;
    let lever = radius - 0.5 * wall_overlap;
    let wr = [lever * omega[0] * rinv, lever * omega[1] * rinv, lever * omega[2] * rinv];
    let [dx, dy, dz] = delta;
    let vtr = [vt[0] - (dz * wr[1] - dy * wr[2]), vt[1] - (dx * wr[2] - dz * wr[0]), vt[2] - (dy * wr[0] - dx * wr[1])];
    Kinematics { en, overlap, normal_velocity: vn, tangential_velocity: vtr, lever_i: lever, lever_j: 0.0, contact_spin: wr }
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
        let n = edinburgh_stiffness(Linear, &p, 1e-5, 0.0, 1e-6, &mut max);
        assert_eq!(n.force, 1e3 * 1e-5);
        assert_eq!(max, 1e-5);
        assert_eq!((n.kn, n.kt), (1e3, 1e3));
        assert_eq!(n.gamman, n.gammat);
    }

    #[test]
    fn edinburgh_adhesive_branch_moves_delta_max_with_delta() {
        let p = edinburgh();
        let mut max = 1e-5;
        // k2 (δ − δmax) + k1 δmax < −kadh δ for δ well below the plastic overlap.
        let n = edinburgh_stiffness(Linear, &p, 5e-6, 0.0, 1e-6, &mut max);
        assert_eq!(n.branch, Branch::Adhesive);
        assert_eq!(n.force, -600.0 * 5e-6);
        assert_eq!(max, ((25e3 + 600.0) / (25e3 - 1e3)) * 5e-6);
    }

    #[test]
    fn edinburgh_limit_force_removes_tension() {
        let p = EdinburghStiffness { limit_force: true, ..edinburgh() };
        let mut max = 1e-5;
        let n = edinburgh_stiffness(Linear, &p, 5e-6, 0.0, 1e-6, &mut max);
        assert_eq!(n.force, 0.0);
    }

    #[test]
    fn edinburgh_elastic_restitution_has_no_damping() {
        let p = EdinburghStiffness { log_restitution: 0.0, ..edinburgh() };
        let mut max = 0.0;
        let n = edinburgh_stiffness(Linear, &p, 1e-5, -1.0, 1e-6, &mut max);
        assert_eq!(n.gamman, 0.0);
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
        assert_eq!(n.gamman, gamman);
        assert_eq!(n.force, -gamman * -0.1 + 1e3 * 1e-5);
    }

    #[test]
    fn wall_kinematics_of_a_resting_sphere() {
        let k = wall_kinematics([0.0, 0.0, 4.9e-4], 1e-5, 5e-4, [0.0; 3], [0.0; 3], [0.0; 3]);
        assert!((k.en[2] - 1.0).abs() < 1e-15);
        assert!((k.overlap - 1e-5).abs() < 1e-18);
        assert_eq!(k.lever_i, 5e-4 - 0.5e-5);
    }
}
