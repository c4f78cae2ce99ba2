//! One whole contact: kinematics (as LIGGGHTS' default surface model computes them), then the
//! normal law, the tangential force and the rolling torque, assembled into forces and torques
//! on both bodies in LIGGGHTS' order of summation.

use crate::normal::{adhesion_limit, damping_coefficient, normal_force, Branch, Exponents, NormalForce};
use crate::params::{FrictionLimit, Law, RollingModel, TangentialModel};
use crate::rolling::{self, RollingTorque};
use crate::tangential::{self, Tangential};
use crate::vector::{cross, Vec3};

/// Relative motion at a contact (surface_model_default.h).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Unit normal from body j (or the wall) to body i.
    pub en: Vec3,
    /// δ = Ri + Rj − r (particle pair) or Ri − r (wall), m.
    pub overlap: f64,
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
    Some(finish_kinematics(b, en, overlap, wr, lever_i, lever_j))
}

/// Kinematics of a sphere against a wall. `delta` is the vector from the wall's contact
/// point to the sphere's centre (length r < Ri), `velocity_j` the wall's velocity there.
#[inline(always)]
pub fn wall_kinematics(b: &Bodies) -> Option<Kinematics> {
    let [dx, dy, dz] = b.delta;
    let rsq = dx * dx + dy * dy + dz * dz;
    if !(rsq < b.radius_i * b.radius_i) || rsq == 0.0 {
        return None;
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let en = [dx * rinv, dy * rinv, dz * rinv];
    let overlap = b.radius_i - r;
    let lever_i = b.radius_i - 0.5 * overlap;
    let wr = [lever_i * b.omega_i[0] * rinv, lever_i * b.omega_i[1] * rinv, lever_i * b.omega_i[2] * rinv];
    Some(finish_kinematics(b, en, overlap, wr, lever_i, 0.0))
}

#[inline(always)]
fn finish_kinematics(b: &Bodies, en: Vec3, overlap: f64, wr: Vec3, lever_i: f64, lever_j: f64) -> Kinematics {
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
    Kinematics { en, overlap, normal_velocity: vn, tangential_velocity: vtr, lever_i, lever_j, contact_spin: wr }
}

/// Forces and torques of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForces {
    /// Force on body i, N; body j receives −force_i.
    pub force_i: Vec3,
    /// Torque on body i, N m.
    pub torque_i: Vec3,
    /// Torque on body j, N m.
    pub torque_j: Vec3,
    pub normal: NormalForce,
    pub sliding: bool,
}

/// Assemble LIGGGHTS-style: F_i = Fn en + Ft; τ_i = −lever_i (en × Ft) + rolling_i;
/// τ_j = −lever_j (en × Ft) + rolling_j.
#[inline(always)]
pub fn assemble(kin: &Kinematics, normal: NormalForce, tangential: Tangential, rolling: RollingTorque) -> ContactForces {
    let en = kin.en;
    let ft = tangential.force;
    let tor = cross(en, ft);
    let force_i = [normal.force * en[0] + ft[0], normal.force * en[1] + ft[1], normal.force * en[2] + ft[2]];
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
    ContactForces { force_i, torque_i, torque_j, normal, sliding: tangential.sliding }
}

/// A tangential sub-model as a type, so that [`pair_contact_with`] is compiled once per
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
kinds!(RollingKind, RollingModel, RollingOff => Off, RollingCdt => Cdt, RollingEdem => Edem, RollingEpsd2 => Epsd2);

/// Run `$body` with `$e` bound to the exponents of `$law` and the type names `$t`, `$r` to its
/// tangential and rolling sub-models: the one dispatch of a run, outside the pair loop.
///
/// ```
/// use eepa_law::*;
/// let law = PairParams::default().validate().unwrap();
/// let name = with_contact_models!(law, e, T, R => std::any::type_name::<(T, R)>());
/// assert!(name.contains("TangentialHistory") && name.contains("RollingEdem"));
/// ```
#[macro_export]
macro_rules! with_contact_models {
    ($law:expr, $e:ident, $t:ident, $r:ident => $body:expr) => {
        $crate::with_shape!($law.normal.shape, $e => {
            $crate::with_contact_models!(@tangential $law, $t, $r => $body)
        })
    };
    (@tangential $law:expr, $t:ident, $r:ident => $body:expr) => {
        match $law.params.tangential {
            $crate::TangentialModel::Off => { type $t = $crate::contact::TangentialOff; $crate::with_contact_models!(@rolling $law, $r => $body) }
            $crate::TangentialModel::History => { type $t = $crate::contact::TangentialHistory; $crate::with_contact_models!(@rolling $law, $r => $body) }
            $crate::TangentialModel::NoHistory => { type $t = $crate::contact::TangentialNoHistory; $crate::with_contact_models!(@rolling $law, $r => $body) }
        }
    };
    (@rolling $law:expr, $r:ident => $body:expr) => {
        match $law.params.rolling {
            $crate::RollingModel::Off => { type $r = $crate::contact::RollingOff; $body }
            $crate::RollingModel::Cdt => { type $r = $crate::contact::RollingCdt; $body }
            $crate::RollingModel::Edem => { type $r = $crate::contact::RollingEdem; $body }
            $crate::RollingModel::Epsd2 => { type $r = $crate::contact::RollingEpsd2; $body }
        }
    };
}

/// The particle–particle contact of `law`, dispatching its exponents and sub-models at run
/// time: for a single call (the C ABI). Loops over many contacts use [`pair_contact_with`]
/// inside [`with_contact_models!`].
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn pair_contact(
    law: &Law,
    kin: &Kinematics,
    bodies: &Bodies,
    mass_i: f64,
    mass_j: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    crate::with_contact_models!(law, e, T, R => pair_contact_with::<_, T, R>(e, law, kin, bodies, mass_i, mass_j, dt, history, update))
}

/// The particle–particle contact of `law` between bodies with kinematics `kin`, for the
/// sub-models `T` and `R` (which must be `law`'s: [`with_contact_models!`] picks them).
/// `history` holds `law.history_layout().len()` doubles (zeros for a new contact);
/// `update` false evaluates without advancing the shear and rolling springs.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn pair_contact_with<E: Exponents, T: TangentialKind, R: RollingKind>(
    exponents: E,
    law: &Law,
    kin: &Kinematics,
    bodies: &Bodies,
    mass_i: f64,
    mass_j: f64,
    dt: f64,
    history: &mut [f64],
    update: bool,
) -> ContactForces {
    debug_assert!(T::MODEL == law.params.tangential && R::MODEL == law.params.rolling);
    let p = &law.params;
    let effective_mass = mass_i * mass_j / (mass_i + mass_j);
    let normal = normal_force(exponents, &law.normal, kin.overlap, kin.normal_velocity, effective_mass, &mut history[0]);

    let kt = p.tangential_stiffness_ratio * normal.stiffness;
    // T::MODEL and R::MODEL are constants: each match folds to one arm at compile time.
    let tangential = match T::MODEL {
        TangentialModel::Off => Tangential { force: [0.0; 3], sliding: false },
        model => {
            let limit_force = match p.friction_limit {
                FrictionLimit::Coulomb => normal.force,
                FrictionLimit::Eepa => {
                    let adhesion = if normal.branch == Branch::Virgin {
                        adhesion_limit(exponents, &law.normal, kin.overlap)
                    } else {
                        normal.adhesion
                    };
                    normal.force + adhesion - law.normal.f0
                }
            };
            let friction_limit = p.friction * limit_force.abs();
            let gammat = if p.tangential_damping {
                damping_coefficient(&law.normal, effective_mass, kt)
            } else {
                0.0
            };
            if model == TangentialModel::History {
                let shear: &mut Vec3 = (&mut history[1..4]).try_into().expect("history holds the shear");
                tangential::history_spring(shear, kin.en, kin.tangential_velocity, dt, kt, gammat, friction_limit, update)
            } else {
                tangential::viscous(kin.tangential_velocity, gammat, friction_limit)
            }
        }
    };

    let relative_spin =
        [bodies.omega_i[0] - bodies.omega_j[0], bodies.omega_i[1] - bodies.omega_j[1], bodies.omega_i[2] - bodies.omega_j[2]];
    let reff = || rolling::effective_radius(bodies.radius_i, Some(bodies.radius_j));
    let rolling = match R::MODEL {
        RollingModel::Off => RollingTorque::default(),
        RollingModel::Cdt => rolling::cdt(kin.en, relative_spin, normal.stiffness, kin.overlap, reff(), p.rolling_friction),
        RollingModel::Edem => rolling::edem(
            normal.force,
            p.rolling_friction,
            bodies.radius_i,
            bodies.omega_i,
            Some((bodies.radius_j, bodies.omega_j)),
        ),
        RollingModel::Epsd2 => {
            let offset = if T::MODEL == TangentialModel::History { 4 } else { 1 };
            let spring: &mut Vec3 = (&mut history[offset..offset + 3]).try_into().expect("history holds the spring");
            rolling::epsd2(spring, kin.en, relative_spin, kt, reff(), normal.force, p.rolling_friction, dt, update)
        }
    };
    assemble(kin, normal, tangential, rolling)
}
