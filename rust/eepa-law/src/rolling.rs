//! Rolling friction: LIGGGHTS' `cdt`, `epsd` and `epsd2`, and the constant directional torque of
//! EDEM that the paper used, explicit (`edem`) or implicit (`edem/implicit`). Each returns the
//! torques on body i and body j, N m; the implicit form returns each body's share of its
//! rolling bound instead, which [`implicit_spin_kick`] applies in the spin update.
//! [`RollingModel::torque`] is the one dispatch from a model to its kernel, for pairs and
//! walls alike; each model also declares its history and stored energy.

use crate::energy::spring_energy;
use crate::model::HistoryValue;
use crate::params::RollingModel;
use crate::vector::{norm, remove_normal, scale, Vec3};

/// `epsd`'s and `epsd2`'s spring torque: a vector about the contact, so it changes sign seen from the
/// other body.
const SPRING: [HistoryValue; 3] = [
    HistoryValue { label: c"rolling_torque_x [N m]", flips_on_swap: true },
    HistoryValue { label: c"rolling_torque_y [N m]", flips_on_swap: true },
    HistoryValue { label: c"rolling_torque_z [N m]", flips_on_swap: true },
];

/// What a rolling model reads at one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingInput {
    /// Unit normal from body j (or the wall) to body i.
    pub en: Vec3,
    /// The spin `cdt` and `epsd2` resist, rad/s: ωi − ωj for a pair, LIGGGHTS' contact spin
    /// `wr` at a wall.
    pub spin: Vec3,
    /// δ, m.
    pub overlap: f64,
    /// The normal force the model bounds its torque by (sidata.Fn), N.
    pub normal_force: f64,
    /// kn, N/m (`cdt`; `epsd`: kr = 2.25 kn μr² R*²).
    pub normal_stiffness: f64,
    /// kt, N/m (`epsd2`: kr = kt R*²).
    pub tangential_stiffness: f64,
    /// R* = RiRj/(Ri+Rj) for a pair, Ri at a wall, m.
    pub effective_radius: f64,
    /// Ri, m, and ωi, rad/s (`edem`: each body's own).
    pub radius_i: f64,
    pub omega_i: Vec3,
    /// Rj and ωj; `None` at a wall.
    pub body_j: Option<(f64, Vec3)>,
    /// mi and mj, kg (`epsd`'s dashpot; mj is not read at a wall).
    pub mass_i: f64,
    pub mass_j: f64,
    /// Time step, s (`epsd`, `epsd2`).
    pub dt: f64,
}

impl RollingModel {
    /// The model's history doubles: the spring torque for `epsd` and `epsd2`, none otherwise.
    pub const fn history(self) -> &'static [HistoryValue] {
        match self {
            RollingModel::Epsd | RollingModel::Epsd2 => &SPRING,
            RollingModel::Off | RollingModel::Cdt | RollingModel::Edem | RollingModel::EdemImplicit => &[],
        }
    }

    /// The rolling spring's stiffness kr, N m/rad: kt R*² for `epsd2`, 2.25 kn μr² R*² for
    /// `epsd` (in LIGGGHTS' order of operations); `None` for the models without a spring.
    #[inline(always)]
    pub fn spring_stiffness(self, normal_stiffness: f64, tangential_stiffness: f64, effective_radius: f64, rolling_friction: f64) -> Option<f64> {
        match self {
            RollingModel::Epsd2 => Some(tangential_stiffness * effective_radius * effective_radius),
            RollingModel::Epsd => Some(epsd_stiffness(normal_stiffness, effective_radius, rolling_friction)),
            RollingModel::Off | RollingModel::Cdt | RollingModel::Edem | RollingModel::EdemImplicit => None,
        }
    }

    /// Energy the rolling spring stores, J: |M|² / (2 kr) with kr from [`Self::spring_stiffness`]
    /// (`history` is the model's share), nothing for the purely dissipative models.
    pub fn stored_energy(self, normal_stiffness: f64, tangential_stiffness: f64, effective_radius: f64, rolling_friction: f64, history: &[f64]) -> f64 {
        match self.spring_stiffness(normal_stiffness, tangential_stiffness, effective_radius, rolling_friction) {
            Some(kr) if kr > 0.0 => spring_energy(1.0 / kr, [history[0], history[1], history[2]]),
            _ => 0.0,
        }
    }

    /// The torques of this model with coefficient μr = `rolling_friction` (and, for `epsd`,
    /// damping ratio ηr = `viscous_damping`) at one contact. `spring` is the model's share of
    /// the history (3 doubles for `epsd` and `epsd2`); `update` false
    /// evaluates without advancing it. At a wall (`input.body_j` is `None`) `cdt` computes in
    /// the order of LIGGGHTS' wall code, so that both engines round alike.
    #[inline(always)]
    pub fn torque(self, input: &RollingInput, rolling_friction: f64, viscous_damping: f64, spring: &mut [f64], update: bool) -> RollingTorque {
        let i = input;
        match self {
            RollingModel::Off => RollingTorque::default(),
            RollingModel::Cdt => match i.body_j {
                Some(_) => cdt(i.en, i.spin, i.normal_stiffness, i.overlap, i.effective_radius, rolling_friction),
                None => cdt_wall(i.en, i.spin, i.normal_stiffness, i.overlap, i.effective_radius, rolling_friction),
            },
            RollingModel::Edem => edem(i.normal_force, rolling_friction, i.radius_i, i.omega_i, i.body_j),
            RollingModel::EdemImplicit => edem_bound(i.normal_force, rolling_friction, i.radius_i, i.body_j),
            RollingModel::Epsd2 => {
                let spring: &mut Vec3 = (&mut spring[..3]).try_into().expect("history holds the spring");
                epsd2(
                    spring,
                    i.en,
                    i.spin,
                    i.tangential_stiffness,
                    i.effective_radius,
                    i.normal_force,
                    rolling_friction,
                    i.dt,
                    update,
                )
            }
            RollingModel::Epsd => {
                let spring: &mut Vec3 = (&mut spring[..3]).try_into().expect("history holds the spring");
                let inertia = match i.body_j {
                    Some((radius_j, _)) => pair_rolling_inertia(i.mass_i, i.radius_i, i.mass_j, radius_j),
                    None => 1.4 * i.mass_i * i.effective_radius * i.effective_radius,
                };
                let kr = epsd_stiffness(i.normal_stiffness, i.effective_radius, rolling_friction);
                let limit = i.normal_force.abs() * i.effective_radius * rolling_friction;
                epsd(spring, i.en, i.spin, kr, limit, viscous_damping, inertia, i.dt, update)
            }
        }
    }
}

/// `epsd`'s spring stiffness kr = 2.25 kn μr² R*², N m/rad, in LIGGGHTS' order.
#[inline(always)]
fn epsd_stiffness(normal_stiffness: f64, effective_radius: f64, rolling_friction: f64) -> f64 {
    2.25 * normal_stiffness * rolling_friction * rolling_friction * effective_radius * effective_radius
}

/// `epsd`'s rolling inertia of a pair (rolling_model_epsd.h, spheres, 3D):
/// 1.4 Ii Ij / (Ii + Ij) with Ii = mi Ri², in LIGGGHTS' order of operations.
#[inline(always)]
pub fn pair_rolling_inertia(mass_i: f64, radius_i: f64, mass_j: f64, radius_j: f64) -> f64 {
    let (inertia_i, inertia_j) = (mass_i * radius_i * radius_i, mass_j * radius_j * radius_j);
    1.4 * inertia_i * inertia_j / (inertia_i + inertia_j)
}

/// Torques on the two bodies, and (implicit models only) each body's share of its rolling
/// bound C, N m: the largest torque the contact can exert against that body's spin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RollingTorque {
    pub torque_i: Vec3,
    pub torque_j: Vec3,
    pub bound_i: f64,
    pub bound_j: f64,
}

impl RollingTorque {
    /// LIGGGHTS applies a rolling torque `r` as −r on i and +r on j.
    #[inline(always)]
    fn opposed(r: Vec3) -> Self {
        RollingTorque { torque_i: [-r[0], -r[1], -r[2]], torque_j: r, ..Default::default() }
    }
}

/// Effective lever arm R* = Ri Rj / (Ri + Rj) of LIGGGHTS' rolling models (Ri at a wall).
#[inline(always)]
pub fn effective_radius(radius_i: f64, radius_j: Option<f64>) -> f64 {
    match radius_j {
        Some(radius_j) => radius_i * radius_j / (radius_i + radius_j),
        None => radius_i,
    }
}

/// `rolling_friction cdt` (rolling_model_cdt.h): |r| = μr · kn·δ · R* along the relative spin
/// ω_rel = ωi − ωj, torsion (normal) part removed. It takes the normal force as kn·δ, not the
/// actual force: on unloading and on the adhesive branch it resists more than |Fn| would.
#[inline(always)]
pub fn cdt(
    en: Vec3,
    relative_spin: Vec3,
    normal_stiffness: f64,
    overlap: f64,
    effective_radius: f64,
    rolling_friction: f64,
) -> RollingTorque {
    let spin = norm(relative_spin);
    if !(spin > 0.0) {
        return RollingTorque::default();
    }
    // Same grouping as LIGGGHTS: rmu*kn*deltan*reff/|w|.
    let magnitude_over_spin = rolling_friction * normal_stiffness * overlap * effective_radius / spin;
    let r = remove_normal(scale(relative_spin, magnitude_over_spin), en);
    RollingTorque::opposed(r)
}

/// `rolling_friction cdt` at a wall, in rolling_model_cdt.h's wall order:
/// r = μr (kn δ) ŵ R, with w = LIGGGHTS' contact spin `wr`, torsion removed.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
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
    RollingTorque::opposed(remove_normal(r, en))
}

/// EDEM's default rolling friction, the paper's choice: each body gets −μr |Fn| R_k ω̂_k,
/// with its own radius as lever arm and its own spin direction (no torque while not spinning).
/// `radius_j` / `omega_j` are ignored at a wall (`None`).
#[inline(always)]
pub fn edem(
    normal_force: f64,
    rolling_friction: f64,
    radius_i: f64,
    omega_i: Vec3,
    body_j: Option<(f64, Vec3)>,
) -> RollingTorque {
    let resistance = rolling_friction * normal_force.abs();
    let own = |radius: f64, omega: Vec3| -> Vec3 {
        let spin = norm(omega);
        if spin > 0.0 {
            scale(omega, -resistance * radius / spin)
        } else {
            [0.0; 3]
        }
    };
    RollingTorque {
        torque_i: own(radius_i, omega_i),
        torque_j: match body_j {
            Some((radius_j, omega_j)) => own(radius_j, omega_j),
            None => [0.0; 3],
        },
        ..Default::default()
    }
}

/// `edem/implicit` at one contact: no torque, and each body's bound share μr |Fn| R_k, the
/// magnitude [`edem`] would apply against that body's spin. `radius_j` is ignored at a wall
/// (`None`).
#[inline(always)]
pub fn edem_bound(normal_force: f64, rolling_friction: f64, radius_i: f64, body_j: Option<(f64, Vec3)>) -> RollingTorque {
    let resistance = rolling_friction * normal_force.abs();
    RollingTorque {
        bound_i: resistance * radius_i,
        bound_j: body_j.map_or(0.0, |(radius_j, _)| resistance * radius_j),
        ..Default::default()
    }
}

/// One half-step spin update of velocity Verlet (LIGGGHTS' `fix nve/sphere`) with an
/// implicit rolling bound: `torque` is the torque of everything else, `dtirotate` the
/// half-step factor dt/2 / (0.4 m R²) in nve/sphere's arithmetic, `bound` the sphere's
/// rolling bound C = Σ_c μr |Fn,c| R (N m). Returns (ω, ω*): ω* = ω + dtirotate·τ, the spin
/// the other torques leave (nve/sphere's update, bit for bit), and the new spin: zero if
/// |ω*| ≤ dtirotate·C (the rolling torque can hold the sphere), else ω* shortened by
/// dtirotate·C along itself. This is the exact minimiser of the half step's implicit
/// (backward Euler) problem I(ω − ω*)/(dt/2) ∈ −C ∂|ω|, so it cannot reverse a spin: it is the
/// constant-torque law's limit dt → 0 without the explicit form's chatter.
///
/// A bound of 0 leaves ω*. Zeros come out as +0.0 (ω + 0.0), so that a host that applies the
/// update first and then runs nve/sphere with a zeroed torque (LIGGGHTS) rounds alike.
#[inline(always)]
pub fn implicit_spin_kick(omega: Vec3, torque: Vec3, dtirotate: f64, bound: f64) -> (Vec3, Vec3) {
    let free = [omega[0] + dtirotate * torque[0], omega[1] + dtirotate * torque[1], omega[2] + dtirotate * torque[2]];
    let mut kicked = free;
    if bound > 0.0 {
        let spin = norm(free);
        let stop = dtirotate * bound;
        kicked = if spin > stop { scale(free, (spin - stop) / spin) } else { [0.0; 3] };
    }
    ([kicked[0] + 0.0, kicked[1] + 0.0, kicked[2] + 0.0], free)
}

/// `rolling_friction epsd2` (rolling_model_epsd2.h, torsion torque off): a rotational spring
/// kr = kt R*² driven by the tangential part of the relative spin, capped at μr |Fn| R*.
/// `spring` (history, N m) holds the spring torque.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn epsd2(
    spring: &mut Vec3,
    en: Vec3,
    relative_spin: Vec3,
    tangential_stiffness: f64,
    effective_radius: f64,
    normal_force: f64,
    rolling_friction: f64,
    dt: f64,
    update: bool,
) -> RollingTorque {
    let spin = remove_normal(relative_spin, en);
    let kr = tangential_stiffness * effective_radius * effective_radius;
    let increment = scale(spin, dt * kr);
    let mut r = [spring[0] + increment[0], spring[1] + increment[1], spring[2] + increment[2]];
    let magnitude = norm(r);
    let limit = normal_force.abs() * effective_radius * rolling_friction;
    if magnitude > limit {
        r = scale(r, limit / magnitude);
    }
    if update {
        *spring = r;
    }
    RollingTorque::opposed(r)
}

/// `rolling_friction epsd` (rolling_model_epsd.h, torsion torque off): a rotational spring
/// `kr` driven by the tangential part of the relative spin, capped at `limit` = μr |Fn| R*;
/// while the spring holds, a dashpot ηr · 2 sqrt(I kr) on the same spin adds to it (not
/// stored). `spring` (history, N m) holds the spring torque.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn epsd(
    spring: &mut Vec3,
    en: Vec3,
    relative_spin: Vec3,
    kr: f64,
    limit: f64,
    viscous_damping: f64,
    inertia: f64,
    dt: f64,
    update: bool,
) -> RollingTorque {
    let spin = remove_normal(relative_spin, en);
    let increment = scale(spin, dt * kr);
    let mut r = [spring[0] + increment[0], spring[1] + increment[1], spring[2] + increment[2]];
    let magnitude = norm(r);
    if magnitude > limit {
        r = scale(r, limit / magnitude);
        if update {
            *spring = r;
        }
    } else {
        if update {
            *spring = r;
        }
        let coefficient = viscous_damping * 2.0 * (inertia * kr).sqrt();
        r = [r[0] + coefficient * spin[0], r[1] + coefficient * spin[1], r[2] + coefficient * spin[2]];
    }
    RollingTorque::opposed(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdt_with_twice_the_coefficient_matches_edem_while_loading_equal_spheres() {
        // Equal spheres, ω_j = 0, virgin branch Fn = k1 δ: cdt(2 μr) on R/2 = EDEM(μr) on R.
        let (k1, delta, radius) = (1e3, 1e-5, 5e-4);
        let omega = [0.0, 3.0, 0.0];
        let en = [0.0, 0.0, 1.0];
        let c = cdt(en, omega, k1, delta, effective_radius(radius, Some(radius)), 1.7);
        let e = edem(k1 * delta, 0.85, radius, omega, Some((radius, [0.0; 3])));
        assert!((c.torque_i[1] - e.torque_i[1]).abs() < 1e-18);
        assert_eq!(e.torque_j, [0.0; 3]);
        assert_eq!(c.torque_j[1], -c.torque_i[1]);
    }

    #[test]
    fn cdt_removes_torsion() {
        let c = cdt([0.0, 0.0, 1.0], [0.0, 0.0, 5.0], 1e3, 1e-5, 2.5e-4, 1.0);
        assert_eq!(c.torque_i, [-0.0, -0.0, -0.0]);
    }

    #[test]
    fn epsd2_spring_is_capped() {
        let mut spring = [0.0; 3];
        let r = epsd2(&mut spring, [0.0, 0.0, 1.0], [1e6, 0.0, 0.0], 1e3, 2.5e-4, 1e-2, 0.5, 1e-6, true);
        let limit = 1e-2 * 2.5e-4 * 0.5;
        assert!((norm(spring) - limit).abs() < 1e-18);
        assert_eq!(r.torque_i[0], -spring[0]);
    }

    #[test]
    fn the_wall_dispatch_takes_liggghts_wall_form_of_cdt() {
        let input = RollingInput {
            en: [0.0, 0.0, 1.0],
            spin: [3.0, -1.0, 0.5],
            overlap: 1e-5,
            normal_force: 1e-2,
            normal_stiffness: 1e3,
            tangential_stiffness: 1e3,
            effective_radius: 5e-4,
            radius_i: 5e-4,
            omega_i: [3.0, -1.0, 0.5],
            body_j: None,
            mass_i: 2.3e-6,
            mass_j: 0.0,
            dt: 1e-6,
        };
        let wall = RollingModel::Cdt.torque(&input, 0.4, 0.0, &mut [], true);
        assert_eq!(wall, cdt_wall(input.en, input.spin, 1e3, 1e-5, 5e-4, 0.4));
        let pair = RollingModel::Cdt.torque(&RollingInput { body_j: Some((5e-4, [0.0; 3])), ..input }, 0.4, 0.0, &mut [], true);
        assert_eq!(pair, cdt(input.en, input.spin, 1e3, 1e-5, 5e-4, 0.4));
        // Both are μr kn δ R along the spin's tangential part, rounded in their own order.
        for k in 0..3 {
            assert!((wall.torque_i[k] - pair.torque_i[k]).abs() <= 1e-15 * wall.torque_i[0].abs());
        }
    }

    #[test]
    fn the_implicit_kick_stops_a_spin_it_can_hold_and_never_reverses_one() {
        let d = 0.5e-6 / (0.4 * 5e-4 * 5e-4 * 2.3e-6);
        // Held: |ω*| below d C, the spin stops exactly.
        let (w, free) = implicit_spin_kick([3.0, -4.0, 0.0], [0.0; 3], d, 5.0 / d);
        assert_eq!(w, [0.0; 3]);
        assert!(w.iter().all(|x| x.is_sign_positive()));
        assert_eq!(free, [3.0, -4.0, 0.0]);
        // Not held: |ω| falls by d C along ω*.
        let (w, _) = implicit_spin_kick([3.0, -4.0, 0.0], [0.0; 3], d, 1.0 / d);
        assert!((norm(w) - 4.0).abs() < 1e-12 && (w[0] / w[1] + 0.75).abs() < 1e-12);
        // Under a driving torque the bound acts on ω*, not on ω.
        let tau = [0.0, 0.0, 2.0 / d];
        let (w, free) = implicit_spin_kick([0.0; 3], tau, d, 0.5 / d);
        assert_eq!(free, [0.0, 0.0, 2.0]);
        assert!((w[2] - 1.5).abs() < 1e-12);
        // No bound: nve/sphere's update, bit for bit.
        let (omega, torque) = ([1.25e2, -3.5, 7.0e-3], [1e-9, 2.5e-10, -3e-11]);
        let (w, _) = implicit_spin_kick(omega, torque, d, 0.0);
        for k in 0..3 {
            assert_eq!(w[k].to_bits(), (omega[k] + d * torque[k]).to_bits());
        }
    }

    #[test]
    fn the_implicit_bound_is_the_explicit_torque_magnitude() {
        let omega = [0.0, 3.0, -1.0];
        let e = edem(-2e-3, 0.85, 5e-4, omega, Some((4e-4, [1.0, 0.0, 0.0])));
        let b = edem_bound(-2e-3, 0.85, 5e-4, Some((4e-4, [1.0, 0.0, 0.0])));
        assert_eq!(b.torque_i, [0.0; 3]);
        assert!((b.bound_i - norm(e.torque_i)).abs() < 1e-18);
        assert!((b.bound_j - norm(e.torque_j)).abs() < 1e-18);
        assert_eq!(edem_bound(1e-3, 0.85, 5e-4, None).bound_j, 0.0);
        assert!(RollingModel::EdemImplicit.is_implicit() && !RollingModel::Edem.is_implicit());
    }

    #[test]
    fn epsd2_declares_its_spring_energy() {
        let (kt, reff) = (1e3, 2.5e-4);
        let spring = [1e-6, -2e-6, 0.0];
        let kr = kt * reff * reff;
        let stored = RollingModel::Epsd2.stored_energy(5e3, kt, reff, 0.4, &spring);
        assert!((stored - (1e-12 + 4e-12) / (2.0 * kr)).abs() < 1e-12 * stored);
        assert_eq!(RollingModel::Cdt.stored_energy(5e3, kt, reff, 0.4, &[]), 0.0);
        assert_eq!(RollingModel::Epsd2.history().len(), 3);
        // epsd's spring: kr = 2.25 kn μr² R*².
        let kr = 2.25 * 5e3 * 0.16 * reff * reff;
        let stored = RollingModel::Epsd.stored_energy(5e3, kt, reff, 0.4, &spring);
        assert!((stored - (1e-12 + 4e-12) / (2.0 * kr)).abs() < 1e-12 * stored);
        assert_eq!(RollingModel::Epsd.history().len(), 3);
    }

    /// A contact under a steady relative spin ω, as a spring kr loaded by ω dt per step: the
    /// spring torque grows by kr ω dt per step (plus the dashpot ηr 2 sqrt(I kr) ω on top,
    /// not stored) until it reaches μr |Fn| R*, where it stays and the dashpot drops out.
    #[test]
    fn epsd_loads_its_spring_with_a_dashpot_on_top_until_it_caps() {
        let (m, r, kn, fnorm, mu_r, eta, dt) = (2.3e-6, 5e-4, 1e3, 1e-2, 0.3, 0.5, 1e-6);
        let reff = effective_radius(r, Some(r));
        let input = RollingInput {
            en: [0.0, 0.0, 1.0],
            spin: [2.0, 0.0, 7.0],
            overlap: 1e-5,
            normal_force: fnorm,
            normal_stiffness: kn,
            tangential_stiffness: 1e3,
            effective_radius: reff,
            radius_i: r,
            omega_i: [2.0, 0.0, 7.0],
            body_j: Some((r, [0.0; 3])),
            mass_i: m,
            mass_j: m,
            dt,
        };
        let kr = 2.25 * kn * mu_r * mu_r * reff * reff;
        let inertia = 1.4 * (m * r * r) / 2.0;
        assert!((pair_rolling_inertia(m, r, m, r) - inertia).abs() < 1e-15 * inertia);
        let dashpot = eta * 2.0 * (inertia * kr).sqrt() * 2.0;
        let limit = fnorm * reff * mu_r;
        let mut spring = [0.0; 3];
        let first = RollingModel::Epsd.torque(&input, mu_r, eta, &mut spring, true);
        // The torsion (z) is removed; i is turned back, j forward.
        assert!((spring[0] - kr * 2.0 * dt).abs() < 1e-12 * spring[0] && spring[2] == 0.0);
        assert!((first.torque_i[0] + spring[0] + dashpot).abs() < 1e-12 * dashpot);
        assert_eq!(first.torque_j[0], -first.torque_i[0]);
        // Evaluating without update leaves the spring alone.
        let held = spring;
        RollingModel::Epsd.torque(&input, mu_r, eta, &mut spring, false);
        assert_eq!(spring, held);
        let steps_to_cap = (limit / (kr * 2.0 * dt)).ceil() as usize;
        for _ in 1..steps_to_cap + 2 {
            RollingModel::Epsd.torque(&input, mu_r, eta, &mut spring, true);
        }
        assert!((spring[0] - limit).abs() < 1e-12 * limit, "{spring:?} vs {limit}");
        let capped = RollingModel::Epsd.torque(&input, mu_r, eta, &mut spring, true);
        assert!((capped.torque_i[0] + limit).abs() < 1e-12 * limit, "no dashpot once capped");
        // At a wall the inertia is 1.4 m R².
        let wall = RollingInput { body_j: None, effective_radius: r, ..input };
        let mut s = [0.0; 3];
        let w = RollingModel::Epsd.torque(&wall, mu_r, eta, &mut s, true);
        let kr_wall = 2.25 * kn * mu_r * mu_r * r * r;
        let expected = kr_wall * 2.0 * dt + eta * 2.0 * (1.4 * m * r * r * kr_wall).sqrt() * 2.0;
        assert!((w.torque_i[0] + expected).abs() < 1e-12 * expected);
    }
}
