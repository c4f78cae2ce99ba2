//! # eepa-law
//!
//! The elasto-plastic adhesive DEM contact law of Thakur, Morrissey, Sun, Chen and Ooi
//! (the paper's Eq. 1, and Eq. 2 for n = 1), LIGGGHTS 3.8's own normal models, and
//! LIGGGHTS-compatible tangential and rolling sub-models.
//!
//! The law is data in, data out: [`PairParams`] are validated once per type pair into a
//! [`Law`]; a contact's state is a few doubles of history that live in the host engine's
//! storage; the kernels are pure functions with no allocation, I/O or globals. The same
//! functions serve the LIGGGHTS shim (through the C ABI crate) and the mini-solver.
//!
//! Modules, in the order a contact flows through them:
//!
//! - [`params`]: what a user gives per type pair, its rules, and the validated [`Law`].
//! - [`model`]: the sub-model interface: what every normal, tangential and rolling model
//!   declares (history and its sign under a pair swap, time-step stiffness, energies).
//! - [`normal`]: Eq. 1, and the law as a normal model ([`normal::EepaNormal`]).
//! - [`native`]: LIGGGHTS' `hooke/stiffness`, `edinburgh/stiffness` and `hertz` as normal models.
//! - [`tangential`], [`rolling`]: the tangential and rolling sub-models.
//! - [`contact`]: kinematics and the one assembly of a contact ([`contact::pair`],
//!   [`contact::wall`]) over any normal model.
//! - [`energy`], [`timestep`]: closed-form energies and stable time-step estimates.
//! - [`vector`]: three-vectors as arrays.
//!
//! Sub-models are chosen once per run: [`with_shape!`] turns the exponents into a concrete
//! type, so the per-contact code is monomorphised and `n = 1` never calls `pow`.
//!
//! Sign conventions (LIGGGHTS'): the normal `en` points from body j to body i; normal force
//! positive is repulsive; the normal relative velocity (vi − vj)·en is negative while the
//! bodies approach.

pub mod contact;
pub mod energy;
pub mod model;
pub mod native;
pub mod normal;
pub mod params;
pub mod rolling;
pub mod tangential;
pub mod timestep;
pub mod vector;

pub use contact::{pair_kinematics, wall_kinematics, Bodies, Cohesion, ContactForces, Kinematics, SubModels};
pub use model::{Branch, HistoryValue, Layout, NormalContact, NormalEnergy, NormalModel, PairConstants};
pub use normal::{hysteresis, normal_force, EepaNormal, Exponents, Hysteresis, Linear, NormalForce, Power, PowerChi};
pub use params::{
    FrictionLimit, Law, NormalLaw, NormalParams, PairParams, Param, ParamError, RollingModel, Shape, TangentialModel,
};
pub use vector::Vec3;

/// Run `$body` with `$e` bound to the concrete [`Exponents`] type of `$shape` (a [`Shape`]):
/// the one place where the exponents are dispatched, outside any per-contact loop.
///
/// ```
/// use eepa_law::{with_shape, NormalParams, hysteresis};
/// let law = NormalParams::default().validate().unwrap();
/// let mut max_overlap = 0.0;
/// let f = with_shape!(law.shape, e => hysteresis(e, &law, 1e-5, &mut max_overlap).force);
/// assert_eq!(f, 1e-2);
/// ```
#[macro_export]
macro_rules! with_shape {
    ($shape:expr, $e:ident => $body:expr) => {
        match $shape {
            $crate::Shape::Linear => {
                let $e = $crate::Linear;
                $body
            }
            $crate::Shape::Power { n } => {
                let $e = $crate::Power::new(n);
                $body
            }
            $crate::Shape::PowerChi { n, chi } => {
                let $e = $crate::PowerChi::new(n, chi);
                $body
            }
        }
    };
}
