//! The one assembly of a contact: kinematics (as LIGGGHTS' default surface model and `fix
//! wall/gran` compute them), then any normal model ([`NormalModel`]), the tangential force
//! and the rolling torque of the [`SubModels`], summed into forces and torques on both
//! bodies in LIGGGHTS' order. [`pair`] and [`wall`] are what the C ABI and eepa-dem run.

use crate::model::{NormalContact, NormalModel, PairConstants};
use crate::params::{RollingModel, TangentialModel};
use crate::rolling::{RollingInput, RollingTorque};
use crate::tangential::{self, Tangential};
use crate::vector::{cross, Vec3};

/// Relative motion at a contact (surface_model_default.h).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Unit normal from body j (or the wall) to body i.
    pub en: Vec3,
    /// δ = Ri + Rj − r (particle pair) or Ri − r (wall), m.
    pub overlap: f64,
    /// r, m: the centres' distance (pair) or the centre's from the wall's contact point.
    pub distance: f64,
    /// (vi − vj)·en, m/s, negative while approaching.
    pub normal_velocity: f64,
    /// Relative tangential velocity at the contact point, m/s.
    pub tangential_velocity: Vec3,
    /// Lever arms from the centres to the contact point, Ri − δ/2 and Rj − δ/2 (0 at a wall).
    pub lever_i: f64,
    pub lever_j: f64,
    /// (lever_i ωi + lever_j ωj) / r, rad/s: LIGGGHTS' `wr`, the spin its wall rolling
    /// models use.
    pub contact_spin: Vec3,
}

/// Bodies i and j as the contact sees them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bodies {
    /// x_i − x_j, m.
    pub delta: Vec3,
    pub radius_i: f64,
    pub radius_j: f64,
    pub velocity_i: Vec3,
    pub velocity_j: Vec3,
    pub omega_i: Vec3,
    pub omega_j: Vec3,
    /// kg (the `epsd` rolling dashpot's inertia; the normal models take m* from the pair's
    /// constants).
    pub mass_i: f64,
    pub mass_j: f64,
}

/// Kinematics of two spheres whose centres are `bodies.delta` apart, or `None` when they do
/// not overlap (r ≥ Ri + Rj, or r = 0 where no normal exists).
#[inline(always)]
pub fn pair_kinematics(b: &Bodies) -> Option<Kinematics> {
    let [dx, dy, dz] = b.delta;
    let rsq = dx * dx + dy * dy + dz * dz;
    let radsum = b.radius_i + b.radius_j;
    if !(rsq < radsum * radsum) || rsq == 0.0 {
        return None;
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let en = [dx * rinv, dy * rinv, dz * rinv];
    let overlap = radsum - r;
    let lever_i = b.radius_i - 0.5 * overlap;
    let lever_j = b.radius_j - 0.5 * overlap;
    let wr = [
        (lever_i * b.omega_i[0] + lever_j * b.omega_j[0]) * rinv,
        (lever_i * b.omega_i[1] + lever_j * b.omega_j[1]) * rinv,
        (lever_i * b.omega_i[2] + lever_j * b.omega_j[2]) * rinv,
    ];
    Some(finish_kinematics(b, en, overlap, r, wr, lever_i, lever_j))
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
    Kinematics { en, overlap, distance: r, normal_velocity: vn, tangential_velocity: vtr, lever_i: lever, lever_j: 0.0, contact_spin: wr }
}

#[inline(always)]
fn finish_kinematics(b: &Bodies, en: Vec3, overlap: f64, distance: f64, wr: Vec3, lever_i: f64, lever_j: f64) -> Kinematics {
    let vr = [
        b.velocity_i[0] - b.velocity_j[0],
        b.velocity_i[1] - b.velocity_j[1],
        b.velocity_i[2] - b.velocity_j[2],
    ];
    let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
    let vt = [vr[0] - vn * en[0], vr[1] - vn * en[1], vr[2] - vn * en[2]];
    let [dx, dy, dz] = b.delta;
    // Velocity of the contact point of i relative to j's, minus the normal part.
    let vtr = [
        vt[0] - (dz * wr[1] - dy * wr[2]),
        vt[1] - (dx * wr[2] - dz * wr[0]),
        vt[2] - (dy * wr[0] - dx * wr[1]),
    ];
    Kinematics { en, overlap, distance, normal_velocity: vn, tangential_velocity: vtr, lever_i, lever_j, contact_spin: wr }
}

/// Forces and torques of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForces {
    /// Force on body i, N; body j receives −force_i.
    pub force_i: Vec3,
    /// Torque on body i, N m.
    pub torque_i: Vec3,
    /// Torque on body j, N m (zero at a wall).
    pub torque_j: Vec3,
    pub normal: NormalContact,
    /// Whether the friction limit was active.
    pub sliding: bool,
    /// Each body's share of its rolling bound, N m (implicit rolling models only; else 0):
    /// the host sums them per sphere for [`crate::rolling::implicit_spin_kick`].
    pub rolling_bound_i: f64,
    pub rolling_bound_j: f64,
}

impl ContactForces {
    /// Every number NaN: the contact of coincident centres, which has no normal (LIGGGHTS
    /// divides by r = 0), reported as the NaN it is so that the engine's check names it.
    pub const NAN: ContactForces = ContactForces {
        force_i: [f64::NAN; 3],
        torque_i: [f64::NAN; 3],
        torque_j: [f64::NAN; 3],
        normal: NormalContact::NAN,
        sliding: false,
        rolling_bound_i: f64::NAN,
        rolling_bound_j: f64::NAN,
    };
}

/// Assemble LIGGGHTS-style: F_i = Fn en [+ Fcoh en] + Ft, each term added in turn as
/// LIGGGHTS' sub-models add theirs; τ_i = −lever_i (en × Ft) + rolling_i;
/// τ_j = −lever_j (en × Ft) + rolling_j.
#[inline(always)]
fn assemble(kin: &Kinematics, normal: &NormalContact, cohesion: Option<f64>, tangential: Tangential, rolling: RollingTorque) -> ContactForces {
    let en = kin.en;
    let ft = tangential.force;
    let tor = cross(en, ft);
    let fn_en = [normal.force * en[0], normal.force * en[1], normal.force * en[2]];
    let fn_en = match cohesion {
        Some(c) => [fn_en[0] + c * en[0], fn_en[1] + c * en[1], fn_en[2] + c * en[2]],
        None => fn_en,
    };
    let force_i = [fn_en[0] + ft[0], fn_en[1] + ft[1], fn_en[2] + ft[2]];
    let torque_i = [
        -kin.lever_i * tor[0] + rolling.torque_i[0],
        -kin.lever_i * tor[1] + rolling.torque_i[1],
        -kin.lever_i * tor[2] + rolling.torque_i[2],
    ];
    let torque_j = [
        -kin.lever_j * tor[0] + rolling.torque_j[0],
        -kin.lever_j * tor[1] + rolling.torque_j[1],
        -kin.lever_j * tor[2] + rolling.torque_j[2],
    ];
    ContactForces {
        force_i,
        torque_i,
        torque_j,
        normal: *normal,
        sliding: tangential.sliding,
        rolling_bound_i: rolling.bound_i,
        rolling_bound_j: rolling.bound_j,
    }
}

/// LIGGGHTS' cohesion models (cohesion_model_sjkr.h, cohesion_model_sjkr2.h): a normal
/// attraction −k A added after the normal force, with k = `cohesionEnergyDensity` (J/m³)
/// and A the contact's area. It does not enter the friction limit (LIGGGHTS'
/// `tangential_reduce off`, its default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cohesion {
    Off,
    /// `sjkr`: A = the area of the lens two spheres cut (pair), π (R² − r²) at a wall.
    Sjkr { energy_density: f64 },
    /// `sjkr2`: A = 2π R* δ with R* = 2 Ri Rj / (Ri + Rj) (pair), 2π R δ at a wall.
    Sjkr2 { energy_density: f64 },
}

impl Cohesion {
    /// The cohesive normal force (N, negative: attraction) of spheres of radii `ri`, `rj`
    /// whose centres are `r` apart, in LIGGGHTS' order of operations.
    #[inline(always)]
    pub fn pair_force(self, r: f64, ri: f64, rj: f64) -> Option<f64> {
        use std::f64::consts::PI;
        match self {
            Cohesion::Off => None,
            Cohesion::Sjkr { energy_density } => {
                let area = -PI / 4.0 * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r);
                Some(-energy_density * area)
            }
            Cohesion::Sjkr2 { energy_density } => {
                let area = PI * 2.0 * (2.0 * ri * rj / (ri + rj)) * (ri + rj - r);
                Some(-energy_density * area)
            }
        }
    }

    /// The cohesive normal force of a sphere of radius `ri` whose centre is `r` from a wall
    /// (area ratio 1, as the walls here have).
    #[inline(always)]
    pub fn wall_force(self, r: f64, ri: f64) -> Option<f64> {
        use std::f64::consts::PI;
        match self {
            Cohesion::Off => None,
            Cohesion::Sjkr { energy_density } => Some(-energy_density * ((ri * ri - r * r) * PI)),
            Cohesion::Sjkr2 { energy_density } => Some(-energy_density * (PI * 2.0 * ri * (ri - r))),
        }
    }
}

/// The tangential and rolling models on top of a normal model, as configured for one type
/// pair. Engines that fix the models for a whole run hand in a `SubModels` whose model
/// fields are constants, so that the matches below fold to one arm at compile time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubModels {
    pub tangential: TangentialModel,
    pub rolling: RollingModel,
    pub cohesion: Cohesion,
    /// μ, the sliding friction coefficient (`coefficientFriction`).
    pub friction: f64,
    /// μr, the rolling friction coefficient (`coefficientRollingFriction`).
    pub rolling_friction: f64,
    /// ηr, the rolling viscous damping ratio (`coefficientRollingViscousDamping`, `epsd`).
    pub rolling_viscous_damping: f64,
}

/// The tangential force, bounded by μ |sidata.Fn|. `history` is the sub-models' share.
#[inline(always)]
fn tangential_force(sub: &SubModels, normal: &NormalContact, kin: &Kinematics, dt: f64, history: &mut [f64], update: bool) -> Tangential {
    let friction_limit = sub.friction * normal.friction_normal_force.abs();
    match sub.tangential {
        TangentialModel::Off => Tangential { force: [0.0; 3], sliding: false },
        TangentialModel::History => {
            let shear: &mut Vec3 = (&mut history[0..3]).try_into().expect("history holds the shear");
            let (kt, gammat) = (normal.tangential_stiffness, normal.tangential_damping);
            tangential::history_spring(shear, kin.en, kin.tangential_velocity, dt, kt, gammat, friction_limit, update)
        }
        TangentialModel::NoHistory => tangential::viscous(kin.tangential_velocity, normal.tangential_damping, friction_limit),
    }
}

/// The tangential force and rolling torque of a particle pair on top of `normal`, assembled
/// as LIGGGHTS sums them. `effective_radius` is R* = RiRj/(Ri+Rj) (engines cache it);
/// `history` is the sub-models' share ([`SubModels::history_len`] doubles).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn finish_pair(
    sub: &SubModels,
    normal: &NormalContact,
    kin: &Kinematics,
    bodies: &Bodies,
    effective_radius: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let tangential = tangential_force(sub, normal, kin, dt, history, update);
    let (b, w) = (bodies, [bodies.omega_i[0] - bodies.omega_j[0], bodies.omega_i[1] - bodies.omega_j[1], bodies.omega_i[2] - bodies.omega_j[2]]);
    let input = RollingInput {
        en: kin.en,
        spin: w,
        overlap: kin.overlap,
        normal_force: normal.friction_normal_force,
        normal_stiffness: normal.stiffness,
        tangential_stiffness: normal.tangential_stiffness,
        effective_radius,
        radius_i: b.radius_i,
        omega_i: b.omega_i,
        body_j: Some((b.radius_j, b.omega_j)),
        mass_i: b.mass_i,
        mass_j: b.mass_j,
        dt,
    };
    let spring = &mut history[sub.tangential.history().len()..];
    let rolling = sub.rolling.torque(&input, sub.rolling_friction, sub.rolling_viscous_damping, spring, update);
    let cohesion = sub.cohesion.pair_force(kin.distance, b.radius_i, b.radius_j);
    assemble(kin, normal, cohesion, tangential, rolling)
}

/// The tangential force and rolling torque of a sphere (radius `radius`, spin `omega`, mass
/// `mass`) at a wall, on top of `normal` (area ratio 1, as for primitive and mesh walls in
/// LIGGGHTS 3.8). `torque_j` of the result is zero.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn finish_wall(
    sub: &SubModels,
    normal: &NormalContact,
    kin: &Kinematics,
    radius: f64,
    omega: Vec3,
    mass: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let tangential = tangential_force(sub, normal, kin, dt, history, update);
    // A wall's rolling models resist LIGGGHTS' contact spin wr, with lever arm R.
    let input = RollingInput {
        en: kin.en,
        spin: kin.contact_spin,
        overlap: kin.overlap,
        normal_force: normal.friction_normal_force,
        normal_stiffness: normal.stiffness,
        tangential_stiffness: normal.tangential_stiffness,
        effective_radius: radius,
        radius_i: radius,
        omega_i: omega,
        body_j: None,
        mass_i: mass,
        mass_j: 0.0,
        dt,
    };
    let spring = &mut history[sub.tangential.history().len()..];
    let rolling = sub.rolling.torque(&input, sub.rolling_friction, sub.rolling_viscous_damping, spring, update);
    let cohesion = sub.cohesion.wall_force(kin.distance, radius);
    let mut forces = assemble(kin, normal, cohesion, tangential, rolling);
    // LIGGGHTS' wall sub-models add their parts into a zeroed ForceData (`+=` onto +0), so a
    // component that comes out −0 is +0 there; adding +0 changes nothing else.
    for k in 0..3 {
        forces.force_i[k] += 0.0;
        forces.torque_i[k] += 0.0;
    }
    forces.torque_j = [0.0; 3];
    forces
}

/// One particle-pair contact: the normal model `model`, then the sub-models `sub`.
/// `constants` are the pair's ([`NormalModel::pair_constants`]), `history` the contact's
/// whole history (the normal model's doubles first; zeros for a new contact), `update` false
/// evaluates without advancing the shear and rolling springs (LIGGGHTS' `shearupdate` off).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn pair<N: NormalModel>(
    model: &N,
    sub: &SubModels,
    kin: &Kinematics,
    bodies: &Bodies,
    constants: &PairConstants,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let (normal_history, rest) = history.split_at_mut(N::HISTORY.len());
    let normal = model.normal(kin.overlap, kin.normal_velocity, constants, normal_history, update);
    finish_pair(sub, &normal, kin, bodies, constants[2], dt, rest, update)
}

/// One contact of a sphere (radius `radius`, spin `omega`, mass `mass`) with a wall: the
/// normal model `model` with m* = `mass` and R* = `radius`, then the sub-models `sub`.
/// `history` as for [`pair`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn wall<N: NormalModel>(
    model: &N,
    sub: &SubModels,
    kin: &Kinematics,
    radius: f64,
    omega: Vec3,
    mass: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    let constants = model.pair_constants(mass, radius);
    let (normal_history, rest) = history.split_at_mut(N::HISTORY.len());
    let normal = model.normal(kin.overlap, kin.normal_velocity, &constants, normal_history, update);
    finish_wall(sub, &normal, kin, radius, omega, mass, dt, rest, update)
}

/// A tangential sub-model as a type: an engine that fixes it for a run builds
/// [`SubModels`] from `MODEL`, a constant, so that the assembly is compiled once per
/// sub-model and never tests it per contact.
pub trait TangentialKind: Copy {
    const MODEL: TangentialModel;
}
/// A rolling sub-model as a type (see [`TangentialKind`]).
pub trait RollingKind: Copy {
    const MODEL: RollingModel;
}

macro_rules! kinds {
    ($trait:ident, $enum:ident, $($name:ident => $variant:ident),*) => {$(
        #[doc = concat!("`", stringify!($enum), "::", stringify!($variant), "` as a type.")]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct $name;
        impl $trait for $name {
            const MODEL: $enum = $enum::$variant;
        }
    )*};
}
kinds!(TangentialKind, TangentialModel, TangentialOff => Off, TangentialHistory => History, TangentialNoHistory => NoHistory);
kinds!(RollingKind, RollingModel, RollingOff => Off, RollingCdt => Cdt, RollingEdem => Edem, RollingEpsd2 => Epsd2, RollingEpsd => Epsd, RollingEdemImplicit => EdemImplicit);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sjkr_pulls_with_the_lens_area_and_sjkr2_with_two_pi_r_delta() {
        use std::f64::consts::PI;
        let (ri, rj, r) = (5e-4, 6e-4, 1.05e-3);
        // The circle where the spheres' surfaces cut: a² = ((Ri+Rj)² − r²)(r² − (Ri−Rj)²) / 4r².
        let a2 = ((ri + rj) * (ri + rj) - r * r) * (r * r - (ri - rj) * (ri - rj)) / (4.0 * r * r);
        let k = 3e5;
        let f = Cohesion::Sjkr { energy_density: k }.pair_force(r, ri, rj).unwrap();
        assert!((f + k * PI * a2).abs() < 1e-12 * k * PI * a2);
        let f2 = Cohesion::Sjkr2 { energy_density: k }.pair_force(r, ri, rj).unwrap();
        let expected = k * 2.0 * PI * (2.0 * ri * rj / (ri + rj)) * (ri + rj - r);
        assert!((f2 + expected).abs() < 1e-12 * expected);
        // At a wall: the cut circle π (R² − r²), and 2π R δ.
        let w = Cohesion::Sjkr { energy_density: k }.wall_force(4.9e-4, ri).unwrap();
        let expected = k * PI * (ri * ri - 4.9e-4 * 4.9e-4);
        assert!((w + expected).abs() < 1e-12 * expected);
        assert_eq!(Cohesion::Off.pair_force(r, ri, rj), None);
    }

    #[test]
    fn wall_kinematics_of_a_resting_sphere() {
        let k = wall_kinematics([0.0, 0.0, 4.9e-4], 1e-5, 5e-4, [0.0; 3], [0.0; 3], [0.0; 3]);
        assert!((k.en[2] - 1.0).abs() < 1e-15);
        assert!((k.overlap - 1e-5).abs() < 1e-18);
        assert_eq!(k.lever_i, 5e-4 - 0.5e-5);
    }

    #[test]
    fn pair_kinematics_of_spheres_apart_or_coincident_is_none() {
        let b = Bodies {
            delta: [1.1e-3, 0.0, 0.0],
            radius_i: 5e-4,
            radius_j: 5e-4,
            velocity_i: [0.0; 3],
            velocity_j: [0.0; 3],
            omega_i: [0.0; 3],
            omega_j: [0.0; 3],
            mass_i: 1e-6,
            mass_j: 1e-6,
        };
        assert!(pair_kinematics(&b).is_none());
        assert!(pair_kinematics(&Bodies { delta: [0.0; 3], ..b }).is_none());
        let k = pair_kinematics(&Bodies { delta: [0.0, 0.0, 9.9e-4], ..b }).unwrap();
        assert_eq!(k.en, [0.0, 0.0, 1.0]);
        assert!((k.overlap - 1e-5).abs() < 1e-18);
    }
}
