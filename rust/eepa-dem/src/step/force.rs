//! Force evaluation: the particle-pair loop and the contact kernels it is monomorphised over.
//!
//! The pair loop runs over blocks of the pair list, each summing its contacts in ascending
//! pair order into its own accumulators, which are then added in block order: the same bits
//! for any thread count (see [`pair_forces`]).
//!
//! The kernel is chosen once per evaluation by [`with_kernel`]; inside the loops nothing is
//! dispatched per contact except the constant sub-model branches of the law.

use eepa_law::contact::{self, RollingKind, SubModels, TangentialKind};
use eepa_law::native::{EdinburghNormal, EdinburghStiffness};
use eepa_law::{pair_kinematics, with_shape, Bodies, ContactForces, EepaNormal, Exponents, Kinematics, NormalModel, TangentialModel, Vec3};
use rayon::prelude::*;

use crate::scene::materials::Table;
use crate::step::batch;
use crate::step::contacts::{PairConstants, PairContacts, PairOutput};

/// What a contact loop does with each evaluated contact besides adding its forces: `()`
/// nothing (the calls compile away and the pair loop may run in parallel and batched), or
/// the energy ledger's tally (`step::energy::LedgerTally`), which sees every contact in order.
pub trait Tally<K> {
    /// Whether the tally records anything (constant per type): the pair loop then runs
    /// serially, one contact at a time.
    const RECORDS: bool;
    /// Pair (i, j) of types (itype, jtype) was evaluated; `before` is its first history double
    /// before the evaluation, `history` the whole slice after it, `radius` R*.
    #[allow(clippy::too_many_arguments)]
    fn pair(&mut self, kernel: &K, i: usize, j: usize, itype: u32, jtype: u32, kin: &Kinematics, c: &ContactForces, before: f64, history: &[f64], radius: f64, update: bool);
    /// Particle i's contact with a wall moving at `wall_velocity` was evaluated.
    #[allow(clippy::too_many_arguments)]
    fn wall(&mut self, kernel: &K, i: usize, itype: u32, kin: &Kinematics, c: &ContactForces, before: f64, history: &[f64], radius: f64, wall_velocity: Vec3, update: bool);
    /// Particle i's contact with triangle `tri` of a mesh was evaluated: `delta` runs from the
    /// centre to the nearest point, `gap` is that distance less the radius (`TriContact`).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn mesh_contact(&mut self, _i: usize, _tri: usize, _delta: Vec3, _gap: f64, _wall_velocity: Vec3, _c: &ContactForces, _history: &[f64]) {}
}

impl<K> Tally<K> for () {
    const RECORDS: bool = false;
    #[inline(always)]
    fn pair(&mut self, _: &K, _: usize, _: usize, _: u32, _: u32, _: &Kinematics, _: &ContactForces, _: f64, _: &[f64], _: f64, _: bool) {}
    #[inline(always)]
    fn wall(&mut self, _: &K, _: usize, _: u32, _: &Kinematics, _: &ContactForces, _: f64, _: &[f64], _: f64, _: Vec3, _: bool) {}
}

/// One contact model, for particle pairs and for a sphere against a wall.
pub trait ContactKernel: Sync {
    /// Constants of pair (i, j) that stay fixed while the pair is listed, cached at each
    /// neighbour build: `[m*, law-specific, R* = RiRj/(Ri+Rj), law-specific]`.
    fn pair_constants(&self, itype: u32, jtype: u32, mass_i: f64, mass_j: f64, radius_i: f64, radius_j: f64) -> PairConstants {
        let _ = (itype, jtype);
        [mass_i * mass_j / (mass_i + mass_j), 0.0, radius_i * radius_j / (radius_i + radius_j), 0.0]
    }

    /// Forces of pair (i, j); `constants` from [`ContactKernel::pair_constants`], `history`
    /// the pair's slice (zeros for a new contact).
    #[allow(clippy::too_many_arguments)]
    fn pair(&self, itype: u32, jtype: u32, kin: &Kinematics, bodies: &Bodies, constants: PairConstants, dt: f64, history: &mut [f64], update: bool) -> ContactForces;

    /// The normal law of the batched form of this kernel ([`batch`]), if it has one.
    type Lane: batch::LaneLaw;

    /// Whether the pair loop may evaluate contacts in batches: the normal law has a batched
    /// form and [`batch::covers`] the sub-models (constant per kernel type).
    fn batched(&self) -> bool;

    /// The rolling model of the batched form (constant per kernel type; only asked when
    /// [`ContactKernel::batched`]).
    fn batch_rolling(&self) -> eepa_law::RollingModel;

    /// The batched law, μ and μr of type pair (itype, jtype) (only asked when
    /// [`ContactKernel::batched`]).
    fn batch_law(&self, itype: u32, jtype: u32) -> (Self::Lane, f64, f64);

    /// Forces of a sphere of type `itype`, radius `radius`, spin `omega`, mass `mass` on a wall.
    #[allow(clippy::too_many_arguments)]
    fn wall(&self, itype: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, history: &mut [f64], update: bool) -> ContactForces;
}

/// How a kernel reads its tangential and rolling sub-models: from the table ([`AnySub`]) or
/// fixed as types ([`FixedSub`]), so that the compiler drops the other models' code.
pub trait SubKinds: Copy + Sync {
    /// The (tangential, rolling) models fixed by the type, if any.
    const FIXED: Option<(TangentialModel, eepa_law::RollingModel)> = None;
    fn fix(s: SubModels) -> SubModels;
}

/// The sub-models as the table says.
#[derive(Clone, Copy, Debug, Default)]
pub struct AnySub;

impl SubKinds for AnySub {
    #[inline(always)]
    fn fix(s: SubModels) -> SubModels {
        s
    }
}

/// Tangential model `T` and rolling model `R` for every pair (the table's coefficients).
#[derive(Clone, Copy, Debug, Default)]
pub struct FixedSub<T, R>(std::marker::PhantomData<(T, R)>);

impl<T: TangentialKind + Sync, R: RollingKind + Sync> SubKinds for FixedSub<T, R> {
    const FIXED: Option<(TangentialModel, eepa_law::RollingModel)> = Some((T::MODEL, R::MODEL));
    #[inline(always)]
    fn fix(s: SubModels) -> SubModels {
        match Self::FIXED {
            // uniform_subs gives a fixed pair only without cohesion.
            Some((tangential, rolling)) => SubModels { tangential, rolling, cohesion: eepa_law::Cohesion::Off, ..s },
            None => s,
        }
    }
}

/// The sub-model table of a style, read through `S`.
#[derive(Clone, Copy, Debug)]
pub struct SubTable<'a, S> {
    table: &'a Table<SubModels>,
    kinds: std::marker::PhantomData<S>,
}

impl<'a, S: SubKinds> SubTable<'a, S> {
    pub fn new(table: &'a Table<SubModels>) -> Self {
        SubTable { table, kinds: std::marker::PhantomData }
    }
    #[inline(always)]
    pub fn get(&self, itype: u32, jtype: u32) -> SubModels {
        S::fix(*self.table.get(itype, jtype))
    }
    #[inline(always)]
    pub fn get_wall(&self, itype: u32) -> SubModels {
        S::fix(*self.table.get_wall(itype))
    }
}

/// The (tangential, rolling) models shared by every entry of a sub-model table, if they are
/// shared (a pair style's always are: LIGGGHTS has one per style) and no cohesion model adds
/// to them (a cohesive style reads its sub-models from the table).
pub fn uniform_subs(table: &Table<SubModels>) -> Option<(TangentialModel, eepa_law::RollingModel)> {
    let first = table.values.first()?;
    table
        .values
        .iter()
        .all(|s| s.tangential == first.tangential && s.rolling == first.rolling && s.cohesion == eepa_law::Cohesion::Off)
        .then_some((first.tangential, first.rolling))
}

/// The normal models of a pair style, one per type pair (one per particle type at a wall):
/// what the one kernel, [`Kernel`], reads per contact. A normal model of the law is registered
/// in eepa-dem by one implementation of this over its parameter table and one arm of
/// [`with_kernel`].
pub trait Models: Sync {
    type Model<'m>: NormalModel
    where
        Self: 'm;
    /// The normal law of the batched form ([`batch::NoLanes`] if there is none).
    type Lane: batch::LaneLaw;
    /// Whether [`Models::lane`] gives `Some` (constant per type).
    const BATCHED: bool = false;
    /// The model of particle types (itype, jtype).
    fn pair(&self, itype: u32, jtype: u32) -> Self::Model<'_>;
    /// The model of particle type `itype` against the wall.
    fn wall(&self, itype: u32) -> Self::Model<'_>;
    /// The batched law of types (itype, jtype), if there is one.
    #[inline(always)]
    fn lane(&self, itype: u32, jtype: u32) -> Option<Self::Lane> {
        let _ = (itype, jtype);
        None
    }
}

/// A table of models that are their own parameters (`hooke/stiffness`, `hertz`, `hooke`,
/// `hooke/hysteresis`).
#[derive(Clone, Copy)]
pub struct Plain<'a, M>(pub &'a Table<M>);

impl<M: NormalModel + Copy + Sync> Models for Plain<'_, M> {
    type Model<'m>
        = M
    where
        Self: 'm;
    type Lane = batch::NoLanes;
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32) -> M {
        *self.0.get(it, jt)
    }
    #[inline(always)]
    fn wall(&self, it: u32) -> M {
        *self.0.get_wall(it)
    }
}

/// `edinburgh/stiffness` (fixKc on) with the exponents of the run.
#[derive(Clone, Copy)]
pub struct EdinburghModels<'a, E> {
    pub params: &'a Table<EdinburghStiffness>,
    pub exponents: E,
}

impl<'a, E: Exponents + Sync> Models for EdinburghModels<'a, E> {
    type Model<'m>
        = EdinburghNormal<'m, E>
    where
        Self: 'm;
    type Lane = &'a EdinburghStiffness;
    const BATCHED: bool = E::LINEAR;
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32) -> EdinburghNormal<'_, E> {
        EdinburghNormal { params: self.params.get(it, jt), exponents: self.exponents }
    }
    #[inline(always)]
    fn wall(&self, it: u32) -> EdinburghNormal<'_, E> {
        EdinburghNormal { params: self.params.get_wall(it), exponents: self.exponents }
    }
    #[inline(always)]
    fn lane(&self, it: u32, jt: u32) -> Option<&'a EdinburghStiffness> {
        Self::BATCHED.then(|| self.params.get(it, jt))
    }
}

/// `eepa`, the project's law, with the exponents of the run (the same for every type pair).
#[derive(Clone, Copy)]
pub struct EepaModels<'a, E> {
    pub laws: &'a Table<eepa_law::Law>,
    pub exponents: E,
}

impl<'a, E: Exponents + Sync> Models for EepaModels<'a, E> {
    type Model<'m>
        = EepaNormal<'m, E>
    where
        Self: 'm;
    type Lane = &'a eepa_law::Law;
    const BATCHED: bool = E::LINEAR;
    #[inline(always)]
    fn lane(&self, it: u32, jt: u32) -> Option<&'a eepa_law::Law> {
        Self::BATCHED.then(|| self.laws.get(it, jt))
    }
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32) -> EepaNormal<'_, E> {
        EepaNormal { law: self.laws.get(it, jt), exponents: self.exponents }
    }
    #[inline(always)]
    fn wall(&self, it: u32) -> EepaNormal<'_, E> {
        EepaNormal { law: self.laws.get_wall(it), exponents: self.exponents }
    }
}

/// `eepa` with exponents that differ between type pairs: each contact's exponent type is
/// chosen from its law (correct, slower; uniform tables use [`EepaModels`]).
#[derive(Clone, Copy)]
pub struct EepaMixedModels<'a>(pub &'a Table<eepa_law::Law>);

/// One type pair's law of an [`EepaMixedModels`] table, its exponents dispatched per call.
#[derive(Clone, Copy)]
pub struct EepaAnyShape<'a>(pub &'a eepa_law::Law);

impl NormalModel for EepaAnyShape<'_> {
    const HISTORY: &'static [eepa_law::HistoryValue] = <EepaNormal<'static, eepa_law::Linear> as NormalModel>::HISTORY;
    // Each pair's own constants: a linear pair (n = χ = 1) reads its cached γn and γt.
    fn pair_constants(&self, effective_mass: f64, effective_radius: f64) -> PairConstants {
        let law = self.0;
        with_shape!(law.normal.shape, e => EepaNormal { law, exponents: e }.pair_constants(effective_mass, effective_radius))
    }
    fn normal(&self, overlap: f64, normal_velocity: f64, constants: &PairConstants, history: &mut [f64], update: bool) -> eepa_law::NormalContact {
        let law = self.0;
        with_shape!(law.normal.shape, e => EepaNormal { law, exponents: e }.normal(overlap, normal_velocity, constants, history, update))
    }
    fn timestep_stiffness(&self, overlap: f64) -> Option<f64> {
        let law = self.0;
        with_shape!(law.normal.shape, e => EepaNormal { law, exponents: e }.timestep_stiffness(overlap))
    }
    fn energy(&self, overlap: f64, before: &[f64], after: &[f64], normal: &eepa_law::NormalContact) -> eepa_law::NormalEnergy {
        let law = self.0;
        with_shape!(law.normal.shape, e => EepaNormal { law, exponents: e }.energy(overlap, before, after, normal))
    }
}

impl Models for EepaMixedModels<'_> {
    type Model<'m>
        = EepaAnyShape<'m>
    where
        Self: 'm;
    type Lane = batch::NoLanes;
    fn pair(&self, it: u32, jt: u32) -> EepaAnyShape<'_> {
        EepaAnyShape(self.0.get(it, jt))
    }
    fn wall(&self, it: u32) -> EepaAnyShape<'_> {
        EepaAnyShape(self.0.get_wall(it))
    }
}

/// The one contact kernel: a style's normal models with LIGGGHTS' tangential and rolling
/// sub-models on top, assembled by `eepa_law::contact` (as the shim runs it in LIGGGHTS).
pub struct Kernel<'a, T, S> {
    pub models: T,
    pub sub: SubTable<'a, S>,
}

impl<T: Models, S: SubKinds> ContactKernel for Kernel<'_, T, S> {
    type Lane = T::Lane;
    #[inline(always)]
    fn batched(&self) -> bool {
        T::BATCHED && matches!(S::FIXED, Some((t, r)) if batch::covers(t, r))
    }
    #[inline(always)]
    fn batch_rolling(&self) -> eepa_law::RollingModel {
        S::FIXED.map_or(eepa_law::RollingModel::Off, |(_, r)| r)
    }
    #[inline(always)]
    fn batch_law(&self, it: u32, jt: u32) -> (T::Lane, f64, f64) {
        let s = self.sub.get(it, jt);
        let law = self.models.lane(it, jt).expect("batch_law is asked only when batched");
        (law, s.friction, s.rolling_friction)
    }
    #[inline(always)]
    fn pair_constants(&self, it: u32, jt: u32, mi: f64, mj: f64, ri: f64, rj: f64) -> PairConstants {
        self.models.pair(it, jt).pair_constants(mi * mj / (mi + mj), ri * rj / (ri + rj))
    }
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: PairConstants, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        contact::pair(&self.models.pair(it, jt), &self.sub.get(it, jt), kin, b, &c, dt, h, update)
    }
    #[inline(always)]
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        contact::wall(&self.models.wall(it), &self.sub.get_wall(it), kin, radius, omega, mass, dt, h, update)
    }
}

/// Run `$body` with `$k` bound to the concrete kernel of `$resolved` (a [`ResolvedGran`]):
/// the one dispatch per force evaluation. `with_kernel!(typed law, k => ...)` also fixes the
/// tangential and rolling sub-models at compile time for the common `tangential history`
/// styles (the particle-pair loop, where the time goes); other styles, and walls, read them
/// from the table.
#[macro_export]
macro_rules! with_kernel {
    ($resolved:expr, $k:ident => $body:expr) => {
        $crate::with_kernel!(@subs $crate::step::force::AnySub, $resolved, $k => $body)
    };
    (typed $resolved:expr, $k:ident => $body:expr) => {{
        use $crate::step::force::FixedSub;
        use eepa_law::contact::{RollingCdt, RollingEdem, RollingEdemImplicit, RollingEpsd, RollingEpsd2, RollingOff, TangentialHistory};
        use eepa_law::RollingModel;
        let resolved: &$crate::scene::materials::ResolvedGran = $resolved;
        match $crate::step::force::uniform_subs(&resolved.sub) {
            Some((eepa_law::TangentialModel::History, RollingModel::Cdt)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingCdt>, resolved, $k => $body),
            Some((eepa_law::TangentialModel::History, RollingModel::Edem)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingEdem>, resolved, $k => $body),
            Some((eepa_law::TangentialModel::History, RollingModel::Off)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingOff>, resolved, $k => $body),
            Some((eepa_law::TangentialModel::History, RollingModel::Epsd2)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingEpsd2>, resolved, $k => $body),
            Some((eepa_law::TangentialModel::History, RollingModel::Epsd)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingEpsd>, resolved, $k => $body),
            Some((eepa_law::TangentialModel::History, RollingModel::EdemImplicit)) => $crate::with_kernel!(@subs FixedSub<TangentialHistory, RollingEdemImplicit>, resolved, $k => $body),
            _ => $crate::with_kernel!(@subs $crate::step::force::AnySub, resolved, $k => $body),
        }
    }};
    (@subs $S:ty, $resolved:expr, $k:ident => $body:expr) => {{
        let resolved: &$crate::scene::materials::ResolvedGran = $resolved;
        let sub = $crate::step::force::SubTable::<$S>::new(&resolved.sub);
        match &resolved.normal {
            $crate::scene::materials::NormalLaws::Edinburgh { params, shape } => {
                eepa_law::with_shape!(*shape, e => {
                    let $k = $crate::step::force::Kernel { models: $crate::step::force::EdinburghModels { params, exponents: e }, sub };
                    $body
                })
            }
            $crate::scene::materials::NormalLaws::Hooke(params) => {
                let $k = $crate::step::force::Kernel { models: $crate::step::force::Plain(params), sub };
                $body
            }
            $crate::scene::materials::NormalLaws::Hertz(params) => {
                let $k = $crate::step::force::Kernel { models: $crate::step::force::Plain(params), sub };
                $body
            }
            $crate::scene::materials::NormalLaws::HookeFitted(params) => {
                let $k = $crate::step::force::Kernel { models: $crate::step::force::Plain(params), sub };
                $body
            }
            $crate::scene::materials::NormalLaws::HookeHysteresis(params) => {
                let $k = $crate::step::force::Kernel { models: $crate::step::force::Plain(params), sub };
                $body
            }
            $crate::scene::materials::NormalLaws::Eepa { laws, shape, .. } => {
                if $crate::scene::materials::is_mixed_shape(*shape) {
                    let $k = $crate::step::force::Kernel { models: $crate::step::force::EepaMixedModels(laws), sub };
                    $body
                } else {
                    eepa_law::with_shape!(*shape, e => {
                        let $k = $crate::step::force::Kernel { models: $crate::step::force::EepaModels { laws, exponents: e }, sub };
                        $body
                    })
                }
            }
        }
    }};
}

/// Read-only view of the particle state the kernels need.
#[derive(Clone, Copy)]
pub struct ParticleView<'a> {
    pub kind: &'a [u32],
    pub x: &'a [Vec3],
    pub v: &'a [Vec3],
    pub omega: &'a [Vec3],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
}

impl<'a> ParticleView<'a> {
    /// The view with every array cut to the same length `n`, so that one `i < n` test lets
    /// the compiler drop the bounds checks of all of them.
    #[inline(always)]
    fn trimmed(self) -> (ParticleView<'a>, usize) {
        let n = self.x.len();
        let view = ParticleView {
            kind: &self.kind[..n],
            x: &self.x[..n],
            v: &self.v[..n],
            omega: &self.omega[..n],
            radius: &self.radius[..n],
            mass: &self.mass[..n],
        };
        (view, n)
    }
}

/// `a[i]` without a bounds check: the pair loop checks every index of a block once
/// ([`touching_pairs`]) instead of at each of the dozen arrays a contact reads.
///
/// # Safety
/// `i < a.len()`.
#[inline(always)]
unsafe fn at<T: Copy>(a: &[T], i: usize) -> T {
    debug_assert!(i < a.len());
    // SAFETY: the caller's contract.
    unsafe { *a.get_unchecked(i) }
}

/// Whether listed pair `pair` overlaps (rsq < (Ri + Rj)²), without branching.
///
/// # Safety
/// Both indices of `pair` are below the view's length (and the view is `trimmed`: every array
/// has that length).
#[inline(always)]
unsafe fn overlaps(p: &ParticleView, pair: [u32; 2]) -> bool {
    let (i, j) = (pair[0] as usize, pair[1] as usize);
    // SAFETY: the caller's contract.
    let (xi, xj, ri, rj) = unsafe { (at(p.x, i), at(p.x, j), at(p.radius, i), at(p.radius, j)) };
    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let radsum = ri + rj;
    rsq < radsum * radsum
}

/// The indices of the overlapping pairs of `pairs`, ascending (`out`'s first elements; the
/// count is returned), and every pair's `active` flag. A branch-free pass: most listed pairs
/// are not touching, and a mispredicted branch per pair costs more than the test. `out` only
/// grows: what lies past the count is left over from earlier evaluations.
///
/// Panics unless every index of `pairs` is below the (trimmed) view's length: the check the
/// block's unchecked reads rely on.
fn touching_pairs<'o>(p: &ParticleView, pairs: &[[u32; 2]], active: &mut [bool], out: &'o mut Vec<u32>) -> &'o [u32] {
    let largest = pairs.iter().fold(0, |m, q| m.max(q[0]).max(q[1]));
    assert!(pairs.is_empty() || (largest as usize) < p.x.len(), "pair list of particle {largest}, but {} particles", p.x.len());
    if out.len() < pairs.len() {
        out.resize(pairs.len(), 0);
    }
    let slots = &mut out[..pairs.len()];
    let mut n = 0;
    for (k, (pair, a)) in pairs.iter().zip(active.iter_mut()).enumerate() {
        // SAFETY: both indices are at most `largest` < the view's length (asserted above).
        let hit = unsafe { overlaps(p, *pair) };
        *a = hit;
        slots[n] = k as u32;
        n += hit as usize;
    }
    &out[..n]
}

/// The contact of overlapping pair `pair` (both indices < the view's length), shown to `tally`.
#[inline(always)]
fn contact<K: ContactKernel, T: Tally<K>>(kernel: &K, p: &ParticleView, pair: [u32; 2], constants: PairConstants, history: &mut [f64], dt: f64, update: bool, tally: &mut T) -> ContactForces {
    let (i, j) = (pair[0] as usize, pair[1] as usize);
    let xi = p.x[i];
    let xj = p.x[j];
    let bodies = Bodies {
        delta: [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]],
        radius_i: p.radius[i],
        radius_j: p.radius[j],
        velocity_i: p.v[i],
        velocity_j: p.v[j],
        omega_i: p.omega[i],
        omega_j: p.omega[j],
        mass_i: p.mass[i],
        mass_j: p.mass[j],
    };
    match pair_kinematics(&bodies) {
        Some(kin) => {
            let before = history.first().copied().unwrap_or(0.0);
            let c = kernel.pair(p.kind[i], p.kind[j], &kin, &bodies, constants, dt, history, update);
            tally.pair(kernel, i, j, p.kind[i], p.kind[j], &kin, &c, before, history, constants[2], update);
            c
        }
        // Coincident centres: LIGGGHTS divides by r = 0. Report it as the NaN it is; the
        // step's finiteness check names the particles.
        None => ContactForces::NAN,
    }
}

/// Cache [`ContactKernel::pair_constants`] of every listed pair (after a neighbour build, or
/// when the law changed).
pub fn pair_constants<K: ContactKernel>(kernel: &K, p: ParticleView, contacts: &mut PairContacts) {
    contacts.constants.clear();
    contacts.constants.extend(contacts.pairs.iter().map(|&[i, j]| {
        let (i, j) = (i as usize, j as usize);
        kernel.pair_constants(p.kind[i], p.kind[j], p.mass[i], p.mass[j], p.radius[i], p.radius[j])
    }));
}

/// One block's share of the pair arrays.
struct BlockWork<'a> {
    pairs: &'a [[u32; 2]],
    constants: &'a [PairConstants],
    history: &'a mut [f64],
    touched: &'a mut [bool],
    active: &'a mut [bool],
    hits: &'a mut Vec<u32>,
}

/// Where a block puts each overlapping pair's output.
enum Sink<'a> {
    /// Added to the particles' arrays (by particle index) in the block's pair order, the blocks
    /// one after the other. `bound` has length n with an implicit rolling model, else 0.
    Sum { force: &'a mut [Vec3], torque: &'a mut [Vec3], bound: &'a mut [f64] },
    /// Kept by pair (the block's share of `PairContacts::outputs`), to be added in list order
    /// after the parallel blocks; `bounds` is empty without an implicit rolling model.
    Keep { outputs: &'a mut [PairOutput], bounds: &'a mut [[f64; 2]] },
}

impl Sink<'_> {
    /// Pair `k` of the block (particles i and j, both below the arrays' length n) gives `o`
    /// and the rolling-bound shares `(bi, bj)`.
    #[inline(always)]
    fn put(&mut self, k: usize, i: usize, j: usize, o: &PairOutput, (bi, bj): (f64, f64)) {
        match self {
            Sink::Sum { force, torque, bound } => {
                add_pair(force, torque, i, j, o);
                if !bound.is_empty() {
                    bound[i] += bi;
                    bound[j] += bj;
                }
            }
            Sink::Keep { outputs, bounds } => {
                outputs[k] = *o;
                if !bounds.is_empty() {
                    bounds[k] = [bi, bj];
                }
            }
        }
    }
}

/// Whether an evaluation of `kernel` runs batched: the kernel has a batched form, the shear
/// histories advance, nothing records each contact, and the history holds at least the
/// batch's four doubles.
#[inline(always)]
fn runs_batched<K: ContactKernel, T: Tally<K>>(kernel: &K, update: bool, stride: usize) -> bool {
    update && kernel.batched() && !T::RECORDS && stride >= 4
}

/// The contacts of one block, in ascending pair order, with batches of `X::N` contacts where
/// the kernel has a batched form; returns how many overlapped (the first entries of the
/// block's `hits`).
#[inline(always)]
fn block_forces<X: batch::Lanes, K: ContactKernel, T: Tally<K>>(kernel: &K, p: &ParticleView, stride: usize, w: BlockWork, mut sink: Sink, dt: f64, update: bool, tally: &mut T) -> usize {
    let BlockWork { pairs, constants, history, touched, active, hits } = w;
    // The view is trimmed: every array has this length.
    let n = p.x.len();
    let hits = touching_pairs(p, pairs, active, hits);
    let mut scalar_from = 0;
    // The batched form has no per-contact kinematics to show a tally: it runs untallied only.
    if runs_batched::<K, T>(kernel, update, stride) {
        let rolling = kernel.batch_rolling();
        let batches = hits.chunks_exact(X::N);
        scalar_from = hits.len() - batches.remainder().len();
        // The last batch's type pair and constants: most batches share them.
        let mut last: batch::Cached<X, K::Lane> = None;
        for ks in batches {
            let ks: [usize; 4] = std::array::from_fn(|l| ks[l.min(X::N - 1)] as usize);
            let ij: [(usize, usize); 4] = ks.map(|k| (pairs[k][0] as usize, pairs[k][1] as usize));
            // SAFETY (this and the gathers below): i and j index a pair of the block, which
            // `touching_pairs` checked to be below n, the length of every array of the view.
            let types = ij.map(|(i, j)| unsafe { (at(p.kind, i), at(p.kind, j)) });
            let uniform = types[..X::N].iter().all(|t| *t == types[0]);
            let mixed;
            let params = match &last {
                Some((t, params)) if uniform && *t == types[0] => params,
                _ if uniform => &last.insert((types[0], batch::Params::new(|_| kernel.batch_law(types[0].0, types[0].1)))).1,
                _ => {
                    mixed = batch::Params::new(|l| kernel.batch_law(types[l].0, types[l].1));
                    &mixed
                }
            };
            let h = |l: usize| &history[ks[l] * stride..ks[l] * stride + 4];
            let input = batch::Input {
                delta: batch::gather3(|l| {
                    let (xi, xj) = unsafe { (at(p.x, ij[l].0), at(p.x, ij[l].1)) };
                    [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]]
                }),
                radius_i: X::gather(|l| unsafe { at(p.radius, ij[l].0) }),
                radius_j: X::gather(|l| unsafe { at(p.radius, ij[l].1) }),
                velocity_i: batch::gather3(|l| unsafe { at(p.v, ij[l].0) }),
                velocity_j: batch::gather3(|l| unsafe { at(p.v, ij[l].1) }),
                omega_i: batch::gather3(|l| unsafe { at(p.omega, ij[l].0) }),
                omega_j: batch::gather3(|l| unsafe { at(p.omega, ij[l].1) }),
                constants: batch::each3!(c => X::gather(|l| constants[ks[l]][c + 1])),
                max_overlap: X::gather(|l| h(l)[0]),
                shear: batch::gather3(|l| [h(l)[1], h(l)[2], h(l)[3]]),
            };
            let o = batch::contacts(params, &input, dt, rolling);
            if o.valid {
                let (f, ti, tj, s) = (batch::lane3(o.force_i), batch::lane3(o.torque_i), batch::lane3(o.torque_j), batch::lane3(o.shear));
                let max_overlap = o.max_overlap.to_array();
                let (bound_i, bound_j) = (o.bound_i.to_array(), o.bound_j.to_array());
                for l in 0..X::N {
                    let (k, (i, j)) = (ks[l], ij[l]);
                    touched[k] = true;
                    let h = &mut history[k * stride..k * stride + 4];
                    h[0] = max_overlap[l];
                    h[1..4].copy_from_slice(&[s[0][l], s[1][l], s[2][l]]);
                    let out = PairOutput { force: [f[0][l], f[1][l], f[2][l]], torque_i: [ti[0][l], ti[1][l], ti[2][l]], torque_j: [tj[0][l], tj[1][l], tj[2][l]] };
                    sink.put(k, i, j, &out, (bound_i[l], bound_j[l]));
                }
            } else {
                // An edge case in some lane (coincident centres, zero overlap): one by one.
                for l in 0..X::N {
                    let (k, (i, j)) = (ks[l], ij[l]);
                    touched[k] = true;
                    let fc = contact(kernel, p, pairs[k], constants[k], &mut history[k * stride..(k + 1) * stride], dt, update, tally);
                    sink.put(k, i, j, &PairOutput { force: fc.force_i, torque_i: fc.torque_i, torque_j: fc.torque_j }, (fc.rolling_bound_i, fc.rolling_bound_j));
                }
            }
        }
    }
    for &k in hits[scalar_from..].iter() {
        let k = k as usize;
        let pair = pairs[k];
        let (i, j) = (pair[0] as usize, pair[1] as usize);
        // One test for every array of the view (the pair list only holds valid indices).
        assert!(i < n && j < n);
        touched[k] = true;
        let fc = contact(kernel, p, pair, constants[k], &mut history[k * stride..(k + 1) * stride], dt, update, tally);
        sink.put(k, i, j, &PairOutput { force: fc.force_i, torque_i: fc.torque_i, torque_j: fc.torque_j }, (fc.rolling_bound_i, fc.rolling_bound_j));
    }
    hits.len()
}

/// [`block_forces`] with the widest lanes this CPU runs: four (AVX) where the kernel has a
/// batched form and the CPU has AVX, else two (SSE2).
#[inline(always)]
fn block_forces_widest<K: ContactKernel, T: Tally<K>>(wide: bool, kernel: &K, p: &ParticleView, stride: usize, w: BlockWork, sink: Sink, dt: f64, update: bool, tally: &mut T) -> usize {
    #[cfg(target_arch = "x86_64")]
    if wide {
        // SAFETY: `wide` is `batch::wide_lanes()`: this CPU has AVX.
        return unsafe { block_forces_avx(kernel, p, stride, w, sink, dt, update, tally) };
    }
    let _ = wide;
    block_forces::<batch::L2, K, T>(kernel, p, stride, w, sink, dt, update, tally)
}

/// [`block_forces`] with four lanes, compiled for AVX (no FMA: the same bits as scalar code).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[allow(clippy::too_many_arguments)]
fn block_forces_avx<K: ContactKernel, T: Tally<K>>(kernel: &K, p: &ParticleView, stride: usize, w: BlockWork, sink: Sink, dt: f64, update: bool, tally: &mut T) -> usize {
    block_forces::<batch::L4, K, T>(kernel, p, stride, w, sink, dt, update, tally)
}

/// [`add_pair`] without bounds checks.
///
/// # Safety
/// `i` and `j` are below the length of both `force` and `torque`.
#[inline(always)]
unsafe fn add_pair_unchecked(force: &mut [Vec3], torque: &mut [Vec3], i: usize, j: usize, o: &PairOutput) {
    debug_assert!(i < force.len() && j < force.len() && i < torque.len() && j < torque.len());
    // SAFETY: the caller's contract.
    let (fi, ti) = unsafe { (force.get_unchecked_mut(i), torque.get_unchecked_mut(i)) };
    for d in 0..3 {
        fi[d] += o.force[d];
        ti[d] += o.torque_i[d];
    }
    // SAFETY: the caller's contract.
    let (fj, tj) = unsafe { (force.get_unchecked_mut(j), torque.get_unchecked_mut(j)) };
    for d in 0..3 {
        fj[d] += -o.force[d];
        tj[d] += o.torque_j[d];
    }
}

/// A contact's force and torques added to particles i and j.
#[inline(always)]
fn add_pair(force: &mut [Vec3], torque: &mut [Vec3], i: usize, j: usize, o: &PairOutput) {
    assert!(i < force.len() && j < force.len() && i < torque.len() && j < torque.len());
    // SAFETY: the indices were just checked.
    unsafe { add_pair_unchecked(force, torque, i, j, o) }
}

/// The pair style's forces, added to `f` and `torque` (which hold zeros: pair forces come
/// first in a step), and with an implicit rolling model each particle's rolling-bound share
/// to `bound` (zeros; empty otherwise).
///
/// Every contact is added to its two spheres in the pair list's order, as LIGGGHTS' pair
/// loop adds them, whatever the list's length and the thread count. The list is cut into
/// blocks of about [`BLOCK_PAIRS`](crate::step::contacts::BLOCK_PAIRS) pairs
/// ([`PairContacts::blocks`], a function of the list alone). On one thread (or with a
/// recording `tally`, the energy ledger, which sees every contact in order) the blocks run
/// one after the other, each adding its contacts as it goes. On more, they are evaluated in
/// parallel and keep each overlapping pair's output; the outputs are then added in list
/// order.
#[allow(clippy::too_many_arguments)]
pub fn pair_forces<K: ContactKernel, T: Tally<K>>(kernel: &K, p: ParticleView, contacts: &mut PairContacts, f: &mut [Vec3], torque: &mut [Vec3], bound: &mut [f64], dt: f64, update: bool, tally: &mut T) {
    let (p, n) = p.trimmed();
    let implicit = !bound.is_empty();
    assert!(!implicit || bound.len() == n, "rolling bounds of {} particles, but {n} particles", bound.len());
    let stride = contacts.stride;
    let PairContacts { pairs, constants, history, touched, active, blocks, outputs, output_bounds, .. } = contacts;
    let f = &mut f[..n];
    let torque = &mut torque[..n];
    let wide = runs_batched::<K, T>(kernel, update, stride) && batch::wide_lanes();
    let parallel = !T::RECORDS && blocks.len() > 1 && rayon::current_num_threads() > 1;
    if parallel {
        // Scratch for every pair's output: only the overlapping pairs' are written and read.
        outputs.resize(pairs.len(), PairOutput::default());
        output_bounds.resize(if implicit { pairs.len() } else { 0 }, [0.0; 2]);
    }
    // Cut every per-pair array at the block boundaries.
    let mut work = Vec::with_capacity(blocks.len());
    let mut sinks = Vec::with_capacity(if parallel { blocks.len() } else { 0 });
    {
        let (mut pairs, mut constants) = (&pairs[..], &constants[..]);
        let (mut history, mut touched, mut active) = (&mut history[..], &mut touched[..], &mut active[..]);
        let (mut outputs, mut bounds) = (&mut outputs[..], &mut output_bounds[..]);
        for block in blocks.iter_mut() {
            let len = block.pairs.len();
            let (bp, rp) = pairs.split_at(len);
            let (bc, rc) = constants.split_at(len);
            let (bh, rh) = std::mem::take(&mut history).split_at_mut(len * stride);
            let (bt, rt) = std::mem::take(&mut touched).split_at_mut(len);
            let (ba, ra) = std::mem::take(&mut active).split_at_mut(len);
            (pairs, constants, history, touched, active) = (rp, rc, rh, rt, ra);
            if parallel {
                let (bo, ro) = std::mem::take(&mut outputs).split_at_mut(len);
                let (bb, rb) = std::mem::take(&mut bounds).split_at_mut(if implicit { len } else { 0 });
                (outputs, bounds) = (ro, rb);
                sinks.push(Sink::Keep { outputs: bo, bounds: bb });
            }
            work.push(BlockWork { pairs: bp, constants: bc, history: bh, touched: bt, active: ba, hits: &mut block.hits });
        }
    }
    if !parallel {
        for w in work {
            let sink = Sink::Sum { force: &mut *f, torque: &mut *torque, bound: &mut *bound };
            block_forces_widest(wide, kernel, &p, stride, w, sink, dt, update, tally);
        }
        return;
    }
    let counts: Vec<usize> = work.into_par_iter().zip(sinks).map(|(w, sink)| block_forces_widest(wide, kernel, &p, stride, w, sink, dt, update, &mut ())).collect();
    // The outputs added in list order, the particles split in two halves that two threads
    // fill at once (each reads every output, and adds those of its own particles).
    let kept = Kept { pairs, outputs, bounds: output_bounds, blocks, counts: &counts };
    let mid = n / 2;
    let (f_lo, f_hi) = f.split_at_mut(mid);
    let (t_lo, t_hi) = torque.split_at_mut(mid);
    let (b_lo, b_hi) = bound.split_at_mut(if implicit { mid } else { 0 });
    rayon::join(|| kept.add_to(0, f_lo, t_lo, b_lo), || kept.add_to(mid, f_hi, t_hi, b_hi));
}

/// What the parallel blocks kept: the pairs' outputs and, per block, how many of its pairs
/// overlapped (the first of its `hits`).
struct Kept<'a> {
    pairs: &'a [[u32; 2]],
    outputs: &'a [PairOutput],
    bounds: &'a [[f64; 2]],
    blocks: &'a [crate::step::contacts::Block],
    counts: &'a [usize],
}

impl Kept<'_> {
    /// Every overlapping pair's output added, in list order, to those of its two spheres whose
    /// index lies in `first..first + f.len()` (`f`, `torque`, `bound` hold their sums; `bound`
    /// is empty without an implicit rolling model).
    fn add_to(&self, first: usize, f: &mut [Vec3], torque: &mut [Vec3], bound: &mut [f64]) {
        let range = first..first + f.len();
        for (block, &count) in self.blocks.iter().zip(self.counts) {
            for &k in &block.hits[..count] {
                let k = block.pairs.start + k as usize;
                let o = &self.outputs[k];
                let [i, j] = self.pairs[k].map(|q| q as usize);
                if range.contains(&i) {
                    let q = i - first;
                    for d in 0..3 {
                        f[q][d] += o.force[d];
                        torque[q][d] += o.torque_i[d];
                    }
                    if !bound.is_empty() {
                        bound[q] += self.bounds[k][0];
                    }
                }
                if range.contains(&j) {
                    let q = j - first;
                    for d in 0..3 {
                        f[q][d] += -o.force[d];
                        torque[q][d] += o.torque_j[d];
                    }
                    if !bound.is_empty() {
                        bound[q] += self.bounds[k][1];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use eepa_law::{Linear, NormalParams, PairParams};

    /// A table whose type pairs have different exponents runs through [`EepaMixedModels`]: its
    /// linear pairs must keep the damping of their restitution, as in a uniform table.
    #[test]
    fn mixed_exponent_tables_keep_the_damping_of_their_linear_pairs() {
        let damped = |n: f64| {
            let normal = NormalParams { restitution: 0.5, overlap_exponent: n, ..Default::default() };
            PairParams { normal, ..Default::default() }.validate().unwrap()
        };
        let (linear, power) = (damped(1.0), damped(1.5));
        let laws = Table { n: 2, values: vec![linear, power, power, power] };
        let sub = Table { n: 2, values: vec![linear.sub_models(); 4] };
        let mixed = Kernel { models: EepaMixedModels(&laws), sub: SubTable::<AnySub>::new(&sub) };
        let uniform = Kernel { models: EepaModels { laws: &laws, exponents: Linear }, sub: SubTable::<AnySub>::new(&sub) };
        let (m, r) = (2.3e-6, 5e-4);
        let constants = mixed.pair_constants(1, 1, m, m, r, r);
        assert_eq!(constants, uniform.pair_constants(1, 1, m, m, r, r));
        let bodies = Bodies {
            delta: [0.0, 0.0, 2.0 * r - 1e-5],
            radius_i: r,
            radius_j: r,
            velocity_i: [0.0, 0.0, -0.1],
            velocity_j: [0.0; 3],
            omega_i: [0.0; 3],
            omega_j: [0.0; 3],
            mass_i: m,
            mass_j: m,
        };
        let kin = pair_kinematics(&bodies).unwrap();
        let (mut h_mixed, mut h_uniform) = ([0.0; 4], [0.0; 4]);
        let a = mixed.pair(1, 1, &kin, &bodies, constants, 1e-6, &mut h_mixed, true);
        let b = uniform.pair(1, 1, &kin, &bodies, constants, 1e-6, &mut h_uniform, true);
        assert_eq!(a, b);
        assert!(a.normal.damping > 0.0, "e = 0.5 damps: {:?}", a.normal);
    }
}
