//! The sub-model interface: what every normal, tangential and rolling model of a contact
//! declares, so that an engine (the C ABI for LIGGGHTS, or eepa-dem) can store its history,
//! swap a pair, estimate a stable time step and book its energy without knowing which
//! model it runs (the idea of LAMMPS' granular sub-models, `gran_sub_mod*.h`).
//!
//! - A normal model is a type implementing [`NormalModel`]: the validated constants of one
//!   type pair (plus, for the hysteretic laws, the exponent type chosen once per run). The
//!   models are [`crate::normal::EepaNormal`] (the project's law) and LIGGGHTS' own
//!   [`crate::native::HookeStiffness`], [`crate::native::EdinburghNormal`] and
//!   [`crate::native::Hertz`].
//! - The tangential and rolling models are the enums [`crate::TangentialModel`] and
//!   [`crate::RollingModel`]; each declares its history ([`crate::TangentialModel::history`],
//!   [`crate::RollingModel::history`]) and its stored energy.
//! - [`crate::contact::pair`] and [`crate::contact::wall`] assemble one contact from a normal
//!   model and the [`crate::contact::SubModels`]: the only contact assembly there is.
//!
//! A contact's history is the normal model's doubles, then the tangential model's, then the
//! rolling model's ([`Layout`]).

use std::ffi::CStr;

use crate::params::{RollingModel, TangentialModel};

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

/// One double of a contact's history.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HistoryValue {
    /// Name and unit, as the C ABI reports it (`max_overlap [m]`).
    pub label: &'static CStr,
    /// Whether the value changes sign when the pair is seen from the other body (i and j
    /// swapped, as LIGGGHTS does after a neighbour rebuild or an exchange): LIGGGHTS' newton
    /// flag "1" of `add_history_value`. A vector along the contact (shear, spring torque)
    /// does; a length does not, except where LIGGGHTS registers it so (edinburgh's deltaMax).
    pub flips_on_swap: bool,
}

impl HistoryValue {
    /// [`HistoryValue::label`] as text.
    pub fn name(&self) -> &'static str {
        self.label.to_str().unwrap_or("?")
    }
}

/// Constants of one listed pair that stay fixed while it is listed (masses and radii do not
/// change), cached by engines at each neighbour build: `[m*, the model's own, R*, the model's
/// own]`, with m* = mi mj / (mi + mj) in kg (the sphere's mass at a wall) and R* = Ri Rj /
/// (Ri + Rj) in m (the sphere's radius at a wall). See [`NormalModel::pair_constants`].
pub type PairConstants = [f64; 4];

/// What a normal model leaves for the tangential and rolling models: LIGGGHTS' `sidata`
/// after the normal model ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalContact {
    /// Fn, N (positive repulsive): the normal force applied to the bodies.
    pub force: f64,
    /// The normal force the tangential and rolling models bound their forces by (LIGGGHTS'
    /// sidata.Fn), N: `force`, except with the EEPA friction limit (Fn + kadh δ^χ − f0).
    pub friction_normal_force: f64,
    /// kn, N/m: what LIGGGHTS' `cdt` rolling model multiplies by δ.
    pub stiffness: f64,
    /// kt, N/m: the tangential spring's stiffness.
    pub tangential_stiffness: f64,
    /// γn, kg/s.
    pub damping: f64,
    /// γt, kg/s (0 with `tangential_damping off`).
    pub tangential_damping: f64,
    pub branch: Branch,
}

impl NormalContact {
    /// Every number NaN: what a contact without a normal (coincident centres) reports, so
    /// that the engine's finiteness check names it.
    pub const NAN: NormalContact = NormalContact {
        force: f64::NAN,
        friction_normal_force: f64::NAN,
        stiffness: f64::NAN,
        tangential_stiffness: f64::NAN,
        damping: f64::NAN,
        tangential_damping: f64::NAN,
        branch: Branch::Separated,
    };
}

/// Energy of a normal model at one evaluation, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalEnergy {
    /// Energy the normal spring stores after the evaluation (with f0·δ where f0 ≠ 0).
    pub stored: f64,
    /// Energy the evaluation dissipated plastically (closed form, from the change of history).
    pub plastic: f64,
}

/// A normal contact model of one type pair. Implementors are small `Copy` views of validated
/// constants; the per-contact functions are inlined into the engine's loop.
pub trait NormalModel {
    /// The model's history doubles, in storage order; they come first in a contact's history.
    const HISTORY: &'static [HistoryValue];

    /// The pair's [`PairConstants`] from its effective mass m* (kg) and radius R* (m); the
    /// model may keep what depends only on them in slots 1 and 3 (a damping coefficient).
    #[inline(always)]
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        [effective_mass, 0.0, effective_radius, 0.0]
    }

    /// The normal force at overlap δ (m) and normal relative velocity vn = (vi − vj)·en (m/s,
    /// negative while approaching), and what it leaves for the other sub-models. `history`
    /// is the model's share of the contact's history (zeros for a new contact), updated;
    /// `update` is LIGGGHTS' `shearupdate` (false in a run's set-up evaluation), which some
    /// models read for some of their history (hooke/hysteresis), as LIGGGHTS' do.
    fn normal(&self, overlap: f64, normal_velocity: f64, constants: &PairConstants, history: &mut [f64], update: bool) -> NormalContact;

    /// The stiffness that bounds the stable time step 2 sqrt(m*/k), N/m, evaluated at
    /// `overlap` where it depends on it (the stiffest branch); `None` where the model's
    /// stiffness is no spring constant and another bound applies (Hertz: the Rayleigh time).
    fn timestep_stiffness(&self, overlap: f64) -> Option<f64>;

    /// The energy of the evaluation that gave `normal` at `overlap`: `before` holds the
    /// model's history before it (at least [`NormalModel::HISTORY`]`.len()` doubles), `after`
    /// after it.
    fn energy(&self, overlap: f64, before: &[f64], after: &[f64], normal: &NormalContact) -> NormalEnergy;
}

/// Where a contact's history keeps what: the normal model's doubles, then the tangential
/// model's, then the rolling model's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    normal: &'static [HistoryValue],
    tangential: TangentialModel,
    rolling: RollingModel,
}

impl Layout {
    pub fn new(normal: &'static [HistoryValue], tangential: TangentialModel, rolling: RollingModel) -> Layout {
        Layout { normal, tangential, rolling }
    }

    /// Doubles of history per contact.
    pub fn len(&self) -> usize {
        self.normal.len() + self.tangential.history().len() + self.rolling.history().len()
    }

    /// Whether a contact keeps no history at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Doubles of that history the normal model owns (they come first).
    pub fn normal_len(&self) -> usize {
        self.normal.len()
    }

    /// Offset of the shear displacement (3 doubles, m), with `tangential history`.
    pub fn shear(&self) -> Option<usize> {
        (!self.tangential.history().is_empty()).then_some(self.normal.len())
    }

    /// Offset of the rolling spring torque (3 doubles, N m), with `rolling_friction epsd2`.
    pub fn rolling_spring(&self) -> Option<usize> {
        (!self.rolling.history().is_empty()).then_some(self.normal.len() + self.tangential.history().len())
    }

    /// History double `index`, or `None` past the end.
    pub fn get(&self, index: usize) -> Option<HistoryValue> {
        self.iter().nth(index)
    }

    /// Every history double, in storage order.
    pub fn iter(&self) -> impl Iterator<Item = HistoryValue> {
        self.normal.iter().chain(self.tangential.history()).chain(self.rolling.history()).copied()
    }
}
