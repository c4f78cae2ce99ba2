//! Several particle-pair contacts at a time ([`Lanes::N`] of them: two with SSE2, four with
//! AVX), for the normal laws with n = 1 that the dense decks run: `eepa` (the paper's law) and
//! `edinburgh/stiffness` (LIGGGHTS' own form of it), with `tangential history` and
//! `rolling_friction` `edem`, `cdt` or off, while the step advances shear histories.
//!
//! Why: the scalar kernel is bound by arithmetic (about 400 instructions a contact, no single
//! hot spot). Contacts side by side let one instruction do the work of two or four.
//!
//! Exactness: every lane does the scalar kernel's operations in the scalar kernel's order, and
//! packed IEEE arithmetic rounds lane by lane exactly as scalar arithmetic does (no fused
//! multiply-add); branches become selects between values each computed as the scalar branch
//! would. So a batched evaluation is bit-identical to scalar ones (`tests` check it on random
//! contacts, every branch included, for both lane widths).
//!
//! Which normal laws have a batched form is declared by [`LaneLaw`]: one implementation per law.

mod lanes;

use eepa_law::native::EdinburghStiffness;
use eepa_law::{FrictionLimit, Law, RollingModel, Vec3};

pub use lanes::{select, wide_lanes, Lanes, Mask, L2, L4};

type V<X> = [X; 3];

/// `[e(0), e(1), e(2)]` written out: no closure, so that the lanes' operations are inlined into
/// the AVX-compiled loop (a closure is compiled without the loop's target features, and
/// LLVM does not inline AVX intrinsics into it).
#[macro_export]
macro_rules! each3 {
    ($c:ident => $e:expr) => {
        [
            {
                let $c = 0;
                $e
            },
            {
                let $c = 1;
                $e
            },
            {
                let $c = 2;
                $e
            },
        ]
    };
}
pub use each3;

#[inline(always)]
fn dot<X: Lanes>(a: V<X>, b: V<X>) -> X {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The three components of a vector, lane k = `f(k)`.
#[inline(always)]
pub fn gather3<X: Lanes>(f: impl Fn(usize) -> Vec3) -> V<X> {
    [X::gather(|k| f(k)[0]), X::gather(|k| f(k)[1]), X::gather(|k| f(k)[2])]
}

/// The inputs of [`Lanes::N`] contacts, lane k = contact k.
pub struct Input<X> {
    /// x_i − x_j.
    pub delta: V<X>,
    pub radius_i: X,
    pub radius_j: X,
    pub velocity_i: V<X>,
    pub velocity_j: V<X>,
    pub omega_i: V<X>,
    pub omega_j: V<X>,
    /// The pair's cached constants 1 to 3 (`NormalModel::pair_constants`: slot 1 γn, slot 2
    /// R*, slot 3 the law's second damping).
    pub constants: [X; 3],
    /// History: max overlap, then the shear spring.
    pub max_overlap: X,
    pub shear: V<X>,
}

/// What the contacts produce, lane k = contact k.
pub struct Output<X> {
    pub force_i: V<X>,
    pub torque_i: V<X>,
    pub torque_j: V<X>,
    /// Each body's rolling-bound share (`edem/implicit`; zero otherwise), N m.
    pub bound_i: X,
    pub bound_j: X,
    pub max_overlap: X,
    pub shear: V<X>,
    /// Every lane had distinct centres and a positive overlap. Otherwise the lanes are
    /// meaningless and the caller evaluates them one by one (the scalar kernel's edge cases).
    pub valid: bool,
}

/// The normal part of a batch of contacts: what the tangential and rolling models read.
pub struct NormalLanes<X> {
    /// Fn, N.
    pub force: X,
    /// The normal force the friction limit and the rolling torque are bounded by, N.
    pub friction_normal: X,
    /// kn, N/m (`cdt`).
    pub stiffness: X,
    pub tangential_stiffness: X,
    pub tangential_damping: X,
    /// The history δmax after the evaluation.
    pub max_overlap: X,
}

/// A normal law with a batched form: the same function of (δ, vn, history, constants) as the
/// law's scalar `NormalModel::normal` for δ > 0, for n = 1.
pub trait LaneLaw: Copy + Sync {
    /// The law's constants of a batch of type pairs.
    type Params<X: Lanes>;
    /// Lane k's constants are `law(k)`'s.
    fn params<X: Lanes>(law: impl Fn(usize) -> Self) -> Self::Params<X>;
    fn normal<X: Lanes>(p: &Self::Params<X>, overlap: X, normal_velocity: X, b: &Input<X>) -> NormalLanes<X>;
}

/// No batched form (the laws with exponents other than 1, Hooke, Hertz).
#[derive(Clone, Copy)]
pub enum NoLanes {}

impl LaneLaw for NoLanes {
    type Params<X: Lanes> = NoLanes;
    fn params<X: Lanes>(law: impl Fn(usize) -> Self) -> NoLanes {
        match law(0) {}
    }
    fn normal<X: Lanes>(p: &NoLanes, _: X, _: X, _: &Input<X>) -> NormalLanes<X> {
        match *p {}
    }
}

/// `edinburgh/stiffness` (fixKc on, n = 1) as native.rs computes it.
pub struct EdinburghLanes<X> {
    k1: X,
    unloading_ratio: X,
    adhesion_ratio: X,
    pull_off_force: X,
    /// γt = γn where `tangential_damping`, else 0.
    tangential_damping: Mask<X>,
    limit_force: Mask<X>,
}

impl LaneLaw for &EdinburghStiffness {
    type Params<X: Lanes> = EdinburghLanes<X>;
    #[inline(always)]
    fn params<X: Lanes>(law: impl Fn(usize) -> Self) -> EdinburghLanes<X> {
        EdinburghLanes {
            k1: X::gather(|k| law(k).k1),
            unloading_ratio: X::gather(|k| law(k).unloading_ratio),
            adhesion_ratio: X::gather(|k| law(k).adhesion_ratio),
            pull_off_force: X::gather(|k| law(k).pull_off_force),
            tangential_damping: Mask::gather(|k| law(k).tangential_damping),
            limit_force: Mask::gather(|k| law(k).limit_force),
        }
    }
    #[inline(always)]
    fn normal<X: Lanes>(p: &EdinburghLanes<X>, overlap: X, vn: X, b: &Input<X>) -> NormalLanes<X> {
        let gamman = b.constants[0];
        let kn = p.k1;
        let k1 = kn;
        let k2 = kn * p.unloading_ratio;
        let zero = X::splat(0.0);
        let kadh = p.adhesion_ratio * kn;
        let max_overlap = select(overlap.gt(b.max_overlap), overlap, b.max_overlap);
        let elastic = k2 * (overlap - max_overlap) + k1 * max_overlap;
        let virgin = elastic.ge(k1 * overlap);
        let adhesion_limit = -kadh * overlap;
        let elastic_branch = (!virgin).and(elastic.gt(adhesion_limit));
        let adhesive = (!virgin).and(!elastic_branch);
        let contact = select(virgin, k1 * overlap, select(elastic_branch, elastic, adhesion_limit));
        let max_overlap = select(adhesive, ((k2 + kadh) / (k2 - k1)) * overlap, max_overlap);
        let damping = -gamman * vn;
        let force = damping + contact + p.pull_off_force;
        let limited = p.limit_force.and(force.lt(zero)).and(!p.pull_off_force.ne(zero));
        let force = select(limited, zero, force);
        NormalLanes {
            force,
            friction_normal: force,
            stiffness: kn,
            tangential_stiffness: kn,
            tangential_damping: select(p.tangential_damping, gamman, zero),
            max_overlap,
        }
    }
}

/// `eepa` with n = χ = 1 as eepa-law's `EepaNormal::evaluate` computes it (its linear path:
/// γn and γt are the pair's cached constants).
pub struct EepaLanes<X> {
    k1: X,
    k2: X,
    kadh: X,
    f0: X,
    adhesive_update: X,
    tangential_stiffness_ratio: X,
    tangential_damping: Mask<X>,
    /// The EEPA friction limit (Fn + kadh δ − f0) rather than Coulomb's (Fn).
    eepa_limit: Mask<X>,
    /// The repulsive limit, max(Fn, 0).
    repulsive_limit: Mask<X>,
    /// k2 = k1: no adhesive branch.
    elastic_only: Mask<X>,
}

impl LaneLaw for &Law {
    type Params<X: Lanes> = EepaLanes<X>;
    #[inline(always)]
    fn params<X: Lanes>(law: impl Fn(usize) -> Self) -> EepaLanes<X> {
        EepaLanes {
            k1: X::gather(|k| law(k).normal.k1),
            k2: X::gather(|k| law(k).normal.k2),
            kadh: X::gather(|k| law(k).normal.kadh),
            f0: X::gather(|k| law(k).normal.f0),
            adhesive_update: X::gather(|k| law(k).normal.adhesive_update),
            tangential_stiffness_ratio: X::gather(|k| law(k).params.tangential_stiffness_ratio),
            tangential_damping: Mask::gather(|k| law(k).params.tangential_damping),
            eepa_limit: Mask::gather(|k| law(k).params.friction_limit == FrictionLimit::Eepa),
            repulsive_limit: Mask::gather(|k| law(k).params.friction_limit == FrictionLimit::Repulsive),
            elastic_only: Mask::gather(|k| law(k).normal.adhesive_update == 0.0),
        }
    }
    #[inline(always)]
    fn normal<X: Lanes>(p: &EepaLanes<X>, overlap: X, vn: X, b: &Input<X>) -> NormalLanes<X> {
        let zero = X::splat(0.0);
        // normal.rs: hysteresis with Linear exponents.
        let max_overlap = select(overlap.gt(b.max_overlap), overlap, b.max_overlap);
        let virgin = p.k1 * overlap;
        let elastic = p.k2 * (overlap - max_overlap) + p.k1 * max_overlap;
        let on_virgin = elastic.ge(virgin);
        let adhesion = p.kadh * overlap;
        let on_elastic = (!on_virgin).and(elastic.gt(-adhesion).or(p.elastic_only));
        let on_adhesive = (!on_virgin).and(!on_elastic);
        let hysteresis = select(on_virgin, virgin, select(on_elastic, elastic, -adhesion));
        let max_overlap = select(on_adhesive, p.adhesive_update * overlap, max_overlap);
        let force = -b.constants[0] * vn + hysteresis + p.f0;
        // friction_normal_force: the EEPA limit reads kadh δ on every branch when n = χ = 1.
        // normal::repulsive_part: +0.0 unless Fn > 0.
        let friction_normal = select(p.eepa_limit, force + adhesion - p.f0, force);
        let friction_normal = select(p.repulsive_limit.and(!force.gt(zero)), zero, friction_normal);
        NormalLanes {
            force,
            friction_normal,
            stiffness: p.k1,
            tangential_stiffness: p.tangential_stiffness_ratio * p.k1,
            tangential_damping: select(p.tangential_damping, b.constants[2], zero),
            max_overlap,
        }
    }
}

/// A batch's type pair (itype, jtype) and its constants.
pub type Cached<X, N> = Option<((u32, u32), Params<X, N>)>;

/// A batch's per-type-pair constants: the normal law's and the sub-models' coefficients.
pub struct Params<X: Lanes, N: LaneLaw> {
    pub law: N::Params<X>,
    pub friction: X,
    pub rolling_friction: X,
}

impl<X: Lanes, N: LaneLaw> Params<X, N> {
    /// Lane k: law, μ and μr of `pick(k)` (asked once per lane).
    #[inline(always)]
    pub fn new(pick: impl Fn(usize) -> (N, f64, f64)) -> Self {
        let lanes: [(N, f64, f64); 4] = std::array::from_fn(|k| pick(k.min(X::N - 1)));
        Params { law: N::params(|k| lanes[k].0), friction: X::gather(|k| lanes[k].1), rolling_friction: X::gather(|k| lanes[k].2) }
    }
}

/// [`Lanes::N`] contacts of law `N` with `tangential history` and the rolling model
/// `rolling` (`Off`, `Cdt` or `Edem`: a constant of the caller), as eepa-law's
/// `contact::pair` computes each of them with `update` on.
#[inline(always)]
pub fn contacts<X: Lanes, N: LaneLaw>(p: &Params<X, N>, b: &Input<X>, dt: f64, rolling: RollingModel) -> Output<X> {
    // Kinematics (contact.rs: pair_kinematics, finish_kinematics).
    let [dx, dy, dz] = b.delta;
    let rsq = dx * dx + dy * dy + dz * dz;
    let radsum = b.radius_i + b.radius_j;
    let r = rsq.sqrt();
    let rinv = X::splat(1.0) / r;
    let en = [dx * rinv, dy * rinv, dz * rinv];
    let overlap = radsum - r;
    let zero = X::splat(0.0);
    let valid = rsq.ne(zero).and(overlap.gt(zero)).all();
    let half = X::splat(0.5);
    let lever_i = b.radius_i - half * overlap;
    let lever_j = b.radius_j - half * overlap;
    let wr: V<X> = each3!(c => (lever_i * b.omega_i[c] + lever_j * b.omega_j[c]) * rinv);
    let vr: V<X> = each3!(c => b.velocity_i[c] - b.velocity_j[c]);
    let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
    let vt: V<X> = each3!(c => vr[c] - vn * en[c]);
    let vtr = [vt[0] - (dz * wr[1] - dy * wr[2]), vt[1] - (dx * wr[2] - dz * wr[0]), vt[2] - (dy * wr[0] - dx * wr[1])];

    let normal = N::normal(&p.law, overlap, vn, b);

    // Tangential spring (tangential.rs: history_spring, update = true).
    let kt = normal.tangential_stiffness;
    let gammat = normal.tangential_damping;
    let friction_limit = p.friction * normal.friction_normal.abs();
    let dtl = X::splat(dt);
    let mut shear: V<X> = each3!(c => b.shear[c] + vtr[c] * dtl);
    let along = dot(shear, en);
    shear = each3!(c => shear[c] - along * en[c]);
    let shear_sq = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
    let shear_length = shear_sq.sqrt();
    let spring: V<X> = each3!(c => -(kt * shear[c]));
    let sticking_force: V<X> = each3!(c => spring[c] - gammat * vtr[c]);
    let spring_force = kt * shear_length;
    let sliding = spring_force.gt(friction_limit);
    let nonzero = shear_length.ne(zero);
    let ratio = friction_limit / spring_force;
    let sliding_force: V<X> = each3!(c => select(nonzero, spring[c] * ratio, zero));
    let ft: V<X> = each3!(c => select(sliding, sliding_force[c], sticking_force[c]));
    // The scalar kernel rewrites the spring only while sliding with |s| ≠ 0.
    let rewrite = sliding.and(nonzero);
    let shear: V<X> = each3!(c => select(rewrite, -sliding_force[c] / kt, shear[c]));

    // Rolling friction (rolling.rs). Not spinning (or no rolling model): +0 on the body, as
    // the scalar kernel's default torque.
    let (rolling_i, rolling_j): (V<X>, V<X>) = match rolling {
        RollingModel::Cdt => {
            let rs: V<X> = each3!(c => b.omega_i[c] - b.omega_j[c]);
            let spin = dot(rs, rs).sqrt();
            let magnitude_over_spin = p.rolling_friction * normal.stiffness * overlap * b.constants[1] / spin;
            let a: V<X> = each3!(c => rs[c] * magnitude_over_spin);
            let along = dot(a, en);
            let spinning = spin.gt(zero);
            let r: V<X> = each3!(c => a[c] - en[c] * along);
            (each3!(c => select(spinning, -r[c], zero)), each3!(c => select(spinning, r[c], zero)))
        }
        RollingModel::Edem => {
            let resistance = p.rolling_friction * normal.friction_normal.abs();
            (edem_torque(resistance, b.radius_i, b.omega_i), edem_torque(resistance, b.radius_j, b.omega_j))
        }
        _ => ([zero; 3], [zero; 3]),
    };
    // rolling.rs: `edem_bound`.
    let (bound_i, bound_j) = if rolling.is_implicit() {
        let resistance = p.rolling_friction * normal.friction_normal.abs();
        (resistance * b.radius_i, resistance * b.radius_j)
    } else {
        (zero, zero)
    };

    // Assembly (contact.rs: assemble), rolling torques added last.
    let tor = [en[1] * ft[2] - en[2] * ft[1], en[2] * ft[0] - en[0] * ft[2], en[0] * ft[1] - en[1] * ft[0]];
    let force_i: V<X> = each3!(c => normal.force * en[c] + ft[c]);
    let torque_i: V<X> = each3!(c => -lever_i * tor[c] + rolling_i[c]);
    let torque_j: V<X> = each3!(c => -lever_j * tor[c] + rolling_j[c]);
    Output { force_i, torque_i, torque_j, bound_i, bound_j, max_overlap: normal.max_overlap, shear, valid }
}

/// EDEM's rolling torque on one body: −μr |Fn| R ω̂ (rolling.rs: `edem`), +0 while not spinning.
#[inline(always)]
fn edem_torque<X: Lanes>(resistance: X, radius: X, omega: V<X>) -> V<X> {
    let spin = dot(omega, omega).sqrt();
    let s = -resistance * radius / spin;
    let spinning = spin.gt(X::splat(0.0));
    each3!(c => select(spinning, omega[c] * s, X::splat(0.0)))
}

/// Whether [`contacts`] covers the sub-models (tangential, rolling) of a run.
pub const fn covers(tangential: eepa_law::TangentialModel, rolling: RollingModel) -> bool {
    matches!(tangential, eepa_law::TangentialModel::History) && matches!(rolling, RollingModel::Off | RollingModel::Cdt | RollingModel::Edem | RollingModel::EdemImplicit)
}

/// Lane `k` of each component.
#[inline(always)]
pub fn lane3<X: Lanes>(v: V<X>) -> [[f64; 4]; 3] {
    [v[0].to_array(), v[1].to_array(), v[2].to_array()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use eepa_law::contact::{self, SubModels};
    use eepa_law::native::EdinburghNormal;
    use eepa_law::{pair_kinematics, Bodies, EepaNormal, Linear, NormalModel, NormalParams, PairParams, TangentialModel};

    /// A small deterministic generator (xorshift), so the test needs no dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
        fn vec(&mut self, scale: f64) -> Vec3 {
            [self.range(-scale, scale), self.range(-scale, scale), self.range(-scale, scale)]
        }
        fn pick<T: Copy>(&mut self, from: &[T]) -> T {
            from[((self.next() * from.len() as f64) as usize).min(from.len() - 1)]
        }
    }

    /// One contact's bodies, coefficients and history (the law is the test's).
    struct Case {
        bodies: Bodies,
        sub: SubModels,
        history: [f64; 4],
        meff: f64,
    }

    fn case(rng: &mut Rng, rolling: RollingModel) -> Case {
        let (ri, rj) = (rng.range(4e-4, 6e-4), rng.range(4e-4, 6e-4));
        // Overlaps from grazing to 10 % of the radii.
        let r = (ri + rj) * rng.range(0.9, 0.99999);
        let dir = rng.vec(1.0);
        let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let delta = dir.map(|c| c / len * r);
        let overlap = ri + rj - r;
        // Histories on every branch: virgin (max below δ), elastic, adhesive (max far above).
        let max_overlap = overlap * rng.pick(&[0.5, 1.0, 1.02, 1.5, 30.0]);
        // Shear springs from clearly sticking to far beyond Coulomb's limit; some zero.
        let shear_scale = overlap * rng.range(0.0, 3.0);
        let shear = if rng.next() < 0.1 { [0.0; 3] } else { rng.vec(shear_scale) };
        // Some bodies do not spin (no rolling torque).
        let omega_j = if rng.next() < 0.2 { [0.0; 3] } else { rng.vec(50.0) };
        let omega_i = match rng.next() {
            x if x < 0.15 => omega_j,
            x if x < 0.3 => [0.0; 3],
            _ => rng.vec(50.0),
        };
        Case {
            bodies: Bodies { delta, radius_i: ri, radius_j: rj, velocity_i: rng.vec(0.5), velocity_j: rng.vec(0.5), omega_i, omega_j, mass_i: 2e-6, mass_j: 2e-6 },
            sub: SubModels { tangential: TangentialModel::History, rolling, cohesion: eepa_law::contact::Cohesion::Off, friction: rng.range(0.0, 1.0), rolling_friction: rng.range(0.0, 1.0), rolling_viscous_damping: 0.0 },
            history: [max_overlap, shear[0], shear[1], shear[2]],
            meff: rng.range(1e-7, 1e-6),
        }
    }

    fn edinburgh(rng: &mut Rng) -> EdinburghStiffness {
        EdinburghStiffness {
            k1: rng.range(1e2, 1e4),
            unloading_ratio: rng.range(1.0, 50.0),
            adhesion_ratio: rng.range(0.0, 1.0),
            log_restitution: rng.range(0.05, 0.99).ln(),
            pull_off_force: if rng.next() < 0.3 { 0.0 } else { rng.range(-1e-3, 0.0) },
            tangential_damping: rng.next() < 0.5,
            limit_force: rng.next() < 0.5,
        }
    }

    fn eepa(rng: &mut Rng) -> Law {
        let k1 = rng.range(1e2, 1e4);
        let normal = NormalParams {
            loading_stiffness: k1,
            // k2 = k1 sometimes: the law without an adhesive branch.
            unloading_stiffness: if rng.next() < 0.15 { k1 } else { k1 * rng.range(1.0, 50.0) },
            adhesion_stiffness: rng.range(0.0, 1.0) * k1,
            pull_off_force: if rng.next() < 0.3 { 0.0 } else { rng.range(-1e-3, 0.0) },
            restitution: rng.pick(&[1.0, 0.5, 0.05]),
            ..NormalParams::default()
        };
        PairParams {
            normal,
            tangential_stiffness_ratio: rng.range(0.1, 1.0),
            friction_limit: rng.pick(&[FrictionLimit::Coulomb, FrictionLimit::Eepa, FrictionLimit::Repulsive]),
            tangential_damping: rng.next() < 0.5,
            ..PairParams::default()
        }
        .validate()
        .expect("valid random law")
    }

    /// Forces, torques and history of one contact, bit patterns.
    type Bits = [u64; 13];

    fn bits(force: Vec3, ti: Vec3, tj: Vec3, h: [f64; 4]) -> Bits {
        let mut out = [0; 13];
        for (o, x) in out.iter_mut().zip(force.iter().chain(&ti).chain(&tj).chain(&h)) {
            *o = x.to_bits();
        }
        out
    }

    /// Lanes of `X` against eepa-law's scalar `contact::pair` for every lane, `rounds` times,
    /// with the model `model(law)` and the batched law `lane(law)`. Returns the normal
    /// branches and sliding states reached.
    fn compare<X: Lanes, L: Copy, N: LaneLaw, M: NormalModel>(
        seed: u64,
        rounds: usize,
        law: impl Fn(&mut Rng) -> L,
        model: impl Fn(&L) -> M,
        lane: impl for<'a> Fn(&'a L) -> N,
    ) -> std::collections::BTreeSet<(String, bool)>
    where
        N: 'static,
    {
        let mut rng = Rng(seed);
        let dt = 1e-6;
        let mut reached = std::collections::BTreeSet::new();
        for round in 0..rounds {
            let rolling = [RollingModel::Off, RollingModel::Cdt, RollingModel::Edem, RollingModel::EdemImplicit][round % 4];
            let laws: Vec<L> = (0..X::N).map(|_| law(&mut rng)).collect();
            let cases: Vec<Case> = (0..X::N).map(|_| case(&mut rng, rolling)).collect();
            let constants: Vec<[f64; 4]> = (0..X::N)
                .map(|k| {
                    let b = &cases[k].bodies;
                    model(&laws[k]).pair_constants(cases[k].meff, b.radius_i * b.radius_j / (b.radius_i + b.radius_j))
                })
                .collect();
            let params: Params<X, N> = Params::new(|k| (lane(&laws[k]), cases[k].sub.friction, cases[k].sub.rolling_friction));
            let b = |k: usize| &cases[k].bodies;
            let input = Input {
                delta: gather3(|k| b(k).delta),
                radius_i: X::gather(|k| b(k).radius_i),
                radius_j: X::gather(|k| b(k).radius_j),
                velocity_i: gather3(|k| b(k).velocity_i),
                velocity_j: gather3(|k| b(k).velocity_j),
                omega_i: gather3(|k| b(k).omega_i),
                omega_j: gather3(|k| b(k).omega_j),
                constants: std::array::from_fn(|c| X::gather(|k| constants[k][c + 1])),
                max_overlap: X::gather(|k| cases[k].history[0]),
                shear: gather3(|k| [cases[k].history[1], cases[k].history[2], cases[k].history[3]]),
            };
            let out = contacts(&params, &input, dt, rolling);
            assert!(out.valid);
            let (f, ti, tj, s) = (lane3(out.force_i), lane3(out.torque_i), lane3(out.torque_j), lane3(out.shear));
            let max = out.max_overlap.to_array();
            let (bi, bj) = (out.bound_i.to_array(), out.bound_j.to_array());
            for (k, c) in cases.iter().enumerate() {
                let kin = pair_kinematics(&c.bodies).expect("touching");
                let mut h = c.history;
                let scalar = contact::pair(&model(&laws[k]), &c.sub, &kin, &c.bodies, &constants[k], dt, &mut h, true);
                let batched = bits([f[0][k], f[1][k], f[2][k]], [ti[0][k], ti[1][k], ti[2][k]], [tj[0][k], tj[1][k], tj[2][k]], [max[k], s[0][k], s[1][k], s[2][k]]);
                assert_eq!(batched, bits(scalar.force_i, scalar.torque_i, scalar.torque_j, h), "round {round}, lane {k} of {}, {rolling:?}", X::N);
                assert_eq!((bi[k].to_bits(), bj[k].to_bits()), (scalar.rolling_bound_i.to_bits(), scalar.rolling_bound_j.to_bits()), "bounds, round {round}, lane {k}");
                if rolling.is_implicit() {
                    assert_eq!(scalar.rolling_bound_i, c.sub.rolling_friction * scalar.normal.friction_normal_force.abs() * c.bodies.radius_i);
                }
                reached.insert((format!("{:?}", scalar.normal.branch), scalar.sliding));
            }
        }
        reached
    }

    fn every_branch(reached: &std::collections::BTreeSet<(String, bool)>) {
        for want in ["Virgin", "Elastic", "Adhesive"] {
            assert!(reached.iter().any(|(b, _)| b == want), "no {want} case: {reached:?}");
        }
        assert!(reached.iter().any(|(_, s)| *s) && reached.iter().any(|(_, s)| !*s), "{reached:?}");
    }

    fn edinburgh_lanes<X: Lanes>() {
        let reached = compare::<X, _, &'static EdinburghStiffness, _>(
            0x9e37_79b9_7f4a_7c15,
            20_000 / X::N,
            |rng| &*Box::leak(Box::new(edinburgh(rng))),
            |p: &&'static EdinburghStiffness| EdinburghNormal { params: p, exponents: Linear },
            |p: &&'static EdinburghStiffness| *p,
        );
        every_branch(&reached);
    }

    fn eepa_lanes<X: Lanes>() {
        let reached = compare::<X, _, &'static Law, _>(
            0x2545_f491_4f6c_dd1d,
            20_000 / X::N,
            |rng| &*Box::leak(Box::new(eepa(rng))),
            |law: &&'static Law| EepaNormal { law, exponents: Linear },
            |law: &&'static Law| *law,
        );
        every_branch(&reached);
    }

    #[test]
    fn edinburgh_batches_equal_scalar_bit_for_bit() {
        edinburgh_lanes::<L2>();
        if wide_lanes() {
            edinburgh_lanes::<L4>();
        } else {
            eprintln!("this CPU has no AVX: four-lane batches not tested (eepa-dem runs two-lane ones here)");
        }
    }

    #[test]
    fn eepa_batches_equal_scalar_bit_for_bit() {
        eepa_lanes::<L2>();
        if wide_lanes() {
            eepa_lanes::<L4>();
        } else {
            eprintln!("this CPU has no AVX: four-lane batches not tested (eepa-dem runs two-lane ones here)");
        }
    }

    #[test]
    fn a_lane_without_overlap_makes_the_batch_invalid() {
        let law = PairParams::default().validate().unwrap();
        let params: Params<L2, &Law> = Params::new(|_| (&law, 0.7, 0.85));
        let r = 5e-4;
        // Lane 1's spheres just touch: δ = 0, which the scalar kernel treats as separated.
        let input = Input {
            delta: gather3(|k| [0.0, 0.0, if k == 0 { 2.0 * r - 1e-6 } else { 2.0 * r }]),
            radius_i: L2::splat(r),
            radius_j: L2::splat(r),
            velocity_i: [L2::splat(0.0); 3],
            velocity_j: [L2::splat(0.0); 3],
            omega_i: [L2::splat(0.0); 3],
            omega_j: [L2::splat(0.0); 3],
            constants: [L2::splat(0.0), L2::splat(r / 2.0), L2::splat(0.0)],
            max_overlap: L2::splat(0.0),
            shear: [L2::splat(0.0); 3],
        };
        assert!(!contacts(&params, &input, 1e-6, RollingModel::Edem).valid);
    }
}
