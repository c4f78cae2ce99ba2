//! Two particle-pair contacts at a time: `edinburgh/stiffness` with n = 1 (the benchmark deck
//! of the speed issue and LIGGGHTS' own form of the paper's law), `tangential history`,
//! `rolling_friction cdt` or off, while the step advances shear histories.
//!
//! Why: the scalar kernel is bound by arithmetic (about 400 instructions a contact, no single
//! hot spot). Two contacts side by side let the compiler use packed SSE2 instructions (the
//! x86-64 baseline: no run-time dispatch) for all of it.
//!
//! Exactness: every lane does the scalar kernel's operations in the scalar kernel's order, and
//! packed IEEE arithmetic rounds lane by lane exactly as scalar arithmetic does; branches
//! become selects between values each computed as the scalar branch would. So a batched
//! evaluation is bit-identical to two scalar ones (`tests::batch_equals_scalar` checks it
//! on random contacts, every branch included).

use eepa_law::native::EdinburghStiffness;
use eepa_law::Vec3;

pub use lanes::{select, L, M};

/// Two f64 lanes and their masks: SSE2 registers on x86-64 (the baseline there: always
/// present), plain pairs elsewhere. Comparisons keep Rust's NaN semantics (`<`, `>`, `>=`
/// false on NaN, `!=` true).
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod lanes {
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};
        #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct L(__m128d);

    /// All bits set where true.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct M(__m128d);

    macro_rules! lane_op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for L {
                type Output = L;
                #[inline(always)]
                fn $f(self, o: L) -> L {
                    // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
                    L(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    lane_op!(Add, add, _mm_add_pd);
    lane_op!(Sub, sub, _mm_sub_pd);
    lane_op!(Mul, mul, _mm_mul_pd);
    lane_op!(Div, div, _mm_div_pd);

    impl Neg for L {
        type Output = L;
        #[inline(always)]
        fn neg(self) -> L {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            L(unsafe { _mm_xor_pd(self.0, _mm_set1_pd(-0.0)) })
        }
    }

    impl L {
        #[inline(always)]
        pub fn splat(x: f64) -> L {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            L(unsafe { _mm_set1_pd(x) })
        }
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> L {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            L(unsafe { _mm_set_pd(b, a) })
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            let mut out = [0.0; 2];
            // SAFETY: `out` has room for the two doubles stored.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        pub fn sqrt(self) -> L {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            L(unsafe { _mm_sqrt_pd(self.0) })
        }
        #[inline(always)]
        pub fn abs(self) -> L {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            L(unsafe { _mm_andnot_pd(_mm_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        pub fn lt(self, o: L) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_cmplt_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn gt(self, o: L) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_cmpgt_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn ge(self, o: L) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_cmpge_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn ne(self, o: L) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_cmpneq_pd(self.0, o.0) })
        }
    }

    impl M {
        #[inline(always)]
        pub fn new(a: bool, b: bool) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_castsi128_pd(_mm_set_epi64x(-(b as i64), -(a as i64))) })
        }
        #[inline(always)]
        pub fn and(self, o: M) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_and_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn not(self) -> M {
            // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
            M(unsafe { _mm_xor_pd(self.0, _mm_castsi128_pd(_mm_set1_epi64x(-1))) })
        }
    }

    /// `m ? a : b`, lane by lane, on the bits (no branch).
    #[inline(always)]
    pub fn select(m: M, a: L, b: L) -> L {
        // SAFETY: SSE2 is part of the x86-64 baseline (cfg above).
        L(unsafe { _mm_or_pd(_mm_and_pd(m.0, a.0), _mm_andnot_pd(m.0, b.0)) })
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod lanes {
        #[derive(Clone, Copy, Debug)]
    pub struct L([f64; 2]);

    /// All bits set where true.
    #[derive(Clone, Copy, Debug)]
    pub struct M([u64; 2]);

    macro_rules! lane_op {
        ($tr:ident, $f:ident, $op:tt) => {
            impl $tr for L {
                type Output = L;
                #[inline(always)]
                fn $f(self, o: L) -> L {
                    L([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
                }
            }
        };
    }
    lane_op!(Add, add, +);
    lane_op!(Sub, sub, -);
    lane_op!(Mul, mul, *);
    lane_op!(Div, div, /);

    impl Neg for L {
        type Output = L;
        #[inline(always)]
        fn neg(self) -> L {
            L([-self.0[0], -self.0[1]])
        }
    }

    impl L {
        pub fn splat(x: f64) -> L {
            L([x, x])
        }
        pub fn new(a: f64, b: f64) -> L {
            L([a, b])
        }
        pub fn lanes(self) -> [f64; 2] {
            self.0
        }
        pub fn sqrt(self) -> L {
            L([self.0[0].sqrt(), self.0[1].sqrt()])
        }
        pub fn abs(self) -> L {
            L([self.0[0].abs(), self.0[1].abs()])
        }
        pub fn lt(self, o: L) -> M {
            M::new(self.0[0] < o.0[0], self.0[1] < o.0[1])
        }
        pub fn gt(self, o: L) -> M {
            M::new(self.0[0] > o.0[0], self.0[1] > o.0[1])
        }
        pub fn ge(self, o: L) -> M {
            M::new(self.0[0] >= o.0[0], self.0[1] >= o.0[1])
        }
        pub fn ne(self, o: L) -> M {
            M::new(self.0[0] != o.0[0], self.0[1] != o.0[1])
        }
    }

    impl M {
        pub fn new(a: bool, b: bool) -> M {
            M([(a as u64).wrapping_neg(), (b as u64).wrapping_neg()])
        }
        pub fn and(self, o: M) -> M {
            M([self.0[0] & o.0[0], self.0[1] & o.0[1]])
        }
        pub fn not(self) -> M {
            M([!self.0[0], !self.0[1]])
        }
    }

    /// `m ? a : b`, lane by lane, on the bits (no branch).
    pub fn select(m: M, a: L, b: L) -> L {
        let pick = |k: usize| f64::from_bits((a.0[k].to_bits() & m.0[k]) | (b.0[k].to_bits() & !m.0[k]));
        L([pick(0), pick(1)])
    }
}

type V = [L; 3];

#[inline(always)]
fn v(a: Vec3, b: Vec3) -> V {
    [L::new(a[0], b[0]), L::new(a[1], b[1]), L::new(a[2], b[2])]
}

#[inline(always)]
fn dot(a: V, b: V) -> L {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The inputs of two contacts, lane k = contact k.
pub struct Input {
    /// x_i − x_j.
    pub delta: V,
    pub radius_i: L,
    pub radius_j: L,
    pub velocity_i: V,
    pub velocity_j: V,
    pub omega_i: V,
    pub omega_j: V,
    /// Cached pair constants: γn and R*.
    pub gamman: L,
    pub reff: L,
    /// History: max overlap, then the shear spring.
    pub max_overlap: L,
    pub shear: V,
}

/// What the two contacts produce.
pub struct Output {
    pub force_i: [Vec3; 2],
    pub torque_i: [Vec3; 2],
    pub torque_j: [Vec3; 2],
    pub max_overlap: [f64; 2],
    pub shear: [Vec3; 2],
}

/// Per-type-pair constants of the two lanes.
pub struct Params {
    pub k1: L,
    pub unloading_ratio: L,
    pub adhesion_ratio: L,
    pub pull_off_force: L,
    /// γt = γn where `tangential_damping`, else 0: as a mask.
    pub tangential_damping: M,
    pub limit_force: M,
    pub friction: L,
    pub rolling_friction: L,
}

impl Params {
    #[inline(always)]
    pub fn new(p: [&EdinburghStiffness; 2], friction: [f64; 2], rolling_friction: [f64; 2]) -> Params {
        Params {
            k1: L::new(p[0].k1, p[1].k1),
            unloading_ratio: L::new(p[0].unloading_ratio, p[1].unloading_ratio),
            adhesion_ratio: L::new(p[0].adhesion_ratio, p[1].adhesion_ratio),
            pull_off_force: L::new(p[0].pull_off_force, p[1].pull_off_force),
            tangential_damping: M::new(p[0].tangential_damping, p[1].tangential_damping),
            limit_force: M::new(p[0].limit_force, p[1].limit_force),
            friction: L::new(friction[0], friction[1]),
            rolling_friction: L::new(rolling_friction[0], rolling_friction[1]),
        }
    }
}

impl Input {
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn gather(
        x: [(Vec3, Vec3); 2],
        radius: [(f64, f64); 2],
        velocity: [(Vec3, Vec3); 2],
        omega: [(Vec3, Vec3); 2],
        constants: [[f64; 4]; 2],
        history: [&[f64]; 2],
    ) -> Input {
        let d = |k: usize| {
            let (a, b) = x[k];
            [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
        };
        Input {
            delta: v(d(0), d(1)),
            radius_i: L::new(radius[0].0, radius[1].0),
            radius_j: L::new(radius[0].1, radius[1].1),
            velocity_i: v(velocity[0].0, velocity[1].0),
            velocity_j: v(velocity[0].1, velocity[1].1),
            omega_i: v(omega[0].0, omega[1].0),
            omega_j: v(omega[0].1, omega[1].1),
            gamman: L::new(constants[0][1], constants[1][1]),
            reff: L::new(constants[0][2], constants[1][2]),
            max_overlap: L::new(history[0][0], history[1][0]),
            shear: v([history[0][1], history[0][2], history[0][3]], [history[1][1], history[1][2], history[1][3]]),
        }
    }

    /// Both lanes are touching pairs with distinct centres (the scalar kernel handles r = 0).
    #[inline(always)]
    pub fn valid(&self) -> bool {
        let [a, b] = dot(self.delta, self.delta).lanes();
        a != 0.0 && b != 0.0
    }
}

/// `edinburgh/stiffness` (fixKc on, n = 1) + `tangential history` + `rolling_friction cdt`
/// (`cdt = true`) or none, as eepa-law computes them for one contact (native.rs, contact.rs), for two.
#[inline(always)]
pub fn edinburgh_history(p: &Params, b: &Input, dt: f64, cdt: bool) -> Output {
    // Kinematics (contact.rs: pair_kinematics, finish_kinematics).
    let [dx, dy, dz] = b.delta;
    let rsq = dx * dx + dy * dy + dz * dz;
    let radsum = b.radius_i + b.radius_j;
    let r = rsq.sqrt();
    let rinv = L::splat(1.0) / r;
    let en = [dx * rinv, dy * rinv, dz * rinv];
    let overlap = radsum - r;
    let half = L::splat(0.5);
    let lever_i = b.radius_i - half * overlap;
    let lever_j = b.radius_j - half * overlap;
    let wr: V = std::array::from_fn(|c| (lever_i * b.omega_i[c] + lever_j * b.omega_j[c]) * rinv);
    let vr: V = std::array::from_fn(|c| b.velocity_i[c] - b.velocity_j[c]);
    let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
    let vt: V = std::array::from_fn(|c| vr[c] - vn * en[c]);
    let vtr = [vt[0] - (dz * wr[1] - dy * wr[2]), vt[1] - (dx * wr[2] - dz * wr[0]), vt[2] - (dy * wr[0] - dx * wr[1])];

    // Normal force (native.rs: edinburgh_stiffness with Linear exponents).
    let kn = p.k1;
    let k1 = kn;
    let k2 = kn * p.unloading_ratio;
    let zero = L::splat(0.0);
    let gammat = select(p.tangential_damping, b.gamman, zero);
    let kadh = p.adhesion_ratio * kn;
    let max_overlap = select(overlap.gt(b.max_overlap), overlap, b.max_overlap);
    let elastic = k2 * (overlap - max_overlap) + k1 * max_overlap;
    let virgin = elastic.ge(k1 * overlap);
    let adhesion_limit = -kadh * overlap;
    let elastic_branch = virgin.not().and(elastic.gt(adhesion_limit));
    let adhesive = virgin.not().and(elastic_branch.not());
    let contact = select(virgin, k1 * overlap, select(elastic_branch, elastic, adhesion_limit));
    let max_overlap = select(adhesive, ((k2 + kadh) / (k2 - k1)) * overlap, max_overlap);
    let damping = -b.gamman * vn;
    let force = damping + contact + p.pull_off_force;
    let limited = p.limit_force.and(force.lt(zero)).and(p.pull_off_force.ne(zero).not());
    let fnormal = select(limited, zero, force);

    // Tangential spring (tangential.rs: history_spring, update = true).
    let kt = kn;
    let friction_limit = p.friction * fnormal.abs();
    let dtl = L::splat(dt);
    let mut shear: V = std::array::from_fn(|c| b.shear[c] + vtr[c] * dtl);
    let along = dot(shear, en);
    shear = std::array::from_fn(|c| shear[c] - along * en[c]);
    let shear_sq = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
    let shear_length = shear_sq.sqrt();
    let spring: V = std::array::from_fn(|c| -(kt * shear[c]));
    let sticking_force: V = std::array::from_fn(|c| spring[c] - gammat * vtr[c]);
    let spring_force = kt * shear_length;
    let sliding = spring_force.gt(friction_limit);
    let nonzero = shear_length.ne(zero);
    let ratio = friction_limit / spring_force;
    let sliding_force: V = std::array::from_fn(|c| select(nonzero, spring[c] * ratio, zero));
    let ft: V = std::array::from_fn(|c| select(sliding, sliding_force[c], sticking_force[c]));
    // The scalar kernel rewrites the spring only while sliding with |s| ≠ 0.
    let rewrite = sliding.and(nonzero);
    let shear: V = std::array::from_fn(|c| select(rewrite, -sliding_force[c] / kt, shear[c]));

    // Rolling friction (rolling.rs: cdt).
    // Not spinning (or no rolling model): +0 on both bodies, as the scalar kernel's default
    // torque (−r would give −0 where the scalar sum gives +0).
    let (rolling_i, rolling_j): (V, V) = if cdt {
        let rs: V = std::array::from_fn(|c| b.omega_i[c] - b.omega_j[c]);
        let spin = dot(rs, rs).sqrt();
        let magnitude_over_spin = p.rolling_friction * kn * overlap * b.reff / spin;
        let a: V = std::array::from_fn(|c| rs[c] * magnitude_over_spin);
        let along = dot(a, en);
        let spinning = spin.gt(zero);
        let r: V = std::array::from_fn(|c| a[c] - en[c] * along);
        (std::array::from_fn(|c| select(spinning, -r[c], zero)), std::array::from_fn(|c| select(spinning, r[c], zero)))
    } else {
        ([zero; 3], [zero; 3])
    };

    // Assembly (contact.rs: assemble), rolling torque −r on i and r on j.
    let tor = [en[1] * ft[2] - en[2] * ft[1], en[2] * ft[0] - en[0] * ft[2], en[0] * ft[1] - en[1] * ft[0]];
    let force_i: V = std::array::from_fn(|c| fnormal * en[c] + ft[c]);
    let torque_i: V = std::array::from_fn(|c| -lever_i * tor[c] + rolling_i[c]);
    let torque_j: V = std::array::from_fn(|c| -lever_j * tor[c] + rolling_j[c]);
    let split = |a: V| {
        let [x, y, z] = a.map(L::lanes);
        [[x[0], y[0], z[0]], [x[1], y[1], z[1]]]
    };
    Output { force_i: split(force_i), torque_i: split(torque_i), torque_j: split(torque_j), max_overlap: max_overlap.lanes(), shear: split(shear) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use eepa_law::contact::{self, SubModels};
    use eepa_law::native::EdinburghNormal;
    use eepa_law::{pair_kinematics, Bodies, Linear, RollingModel, TangentialModel};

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
    }

    struct Case {
        bodies: Bodies,
        params: EdinburghStiffness,
        sub: SubModels,
        constants: [f64; 4],
        history: [f64; 4],
    }

    fn case(rng: &mut Rng, cdt: bool) -> Case {
        let (ri, rj) = (rng.range(4e-4, 6e-4), rng.range(4e-4, 6e-4));
        // Overlaps from grazing to 10 % of the radii.
        let r = (ri + rj) * rng.range(0.9, 0.99999);
        let dir = rng.vec(1.0);
        let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let delta = dir.map(|c| c / len * r);
        let overlap = ri + rj - r;
        // Histories on every branch: virgin (max below δ), elastic, adhesive (max far above).
        let max_overlap = overlap * [0.5, 1.0, 1.02, 1.5, 30.0][(rng.next() * 5.0) as usize];
        // Shear springs from clearly sticking to far beyond Coulomb's limit; some zero.
        let shear_scale = overlap * rng.range(0.0, 3.0);
        let shear = if rng.next() < 0.1 { [0.0; 3] } else { rng.vec(shear_scale) };
        // Some bodies do not spin (no rolling torque).
        let omega_j = if rng.next() < 0.2 { [0.0; 3] } else { rng.vec(50.0) };
        let omega_i = if rng.next() < 0.2 { omega_j } else { rng.vec(50.0) };
        let params = EdinburghStiffness {
            k1: rng.range(1e2, 1e4),
            unloading_ratio: rng.range(1.0, 50.0),
            adhesion_ratio: rng.range(0.0, 1.0),
            log_restitution: rng.range(0.05, 0.99).ln(),
            pull_off_force: if rng.next() < 0.3 { 0.0 } else { rng.range(-1e-3, 0.0) },
            tangential_damping: rng.next() < 0.5,
            limit_force: rng.next() < 0.5,
        };
        let meff = rng.range(1e-7, 1e-6);
        Case {
            bodies: Bodies {
                delta,
                radius_i: ri,
                radius_j: rj,
                velocity_i: rng.vec(0.5),
                velocity_j: rng.vec(0.5),
                omega_i,
                omega_j,
            },
            sub: SubModels {
                tangential: TangentialModel::History,
                rolling: if cdt { RollingModel::Cdt } else { RollingModel::Off },
                friction: rng.range(0.0, 1.0),
                rolling_friction: rng.range(0.0, 1.0),
            },
            constants: [meff, params.damping(meff), ri * rj / (ri + rj), 0.0],
            history: [max_overlap, shear[0], shear[1], shear[2]],
            params,
        }
    }

    /// The scalar kernel of force.rs's `Edinburgh` for one contact: (force_i, torque_i,
    /// torque_j, history after).
    fn scalar(c: &Case, dt: f64) -> ([Vec3; 3], [f64; 4], (eepa_law::Branch, bool)) {
        let kin = pair_kinematics(&c.bodies).expect("touching");
        let mut h = c.history;
        let model = EdinburghNormal { params: &c.params, exponents: Linear };
        let f = contact::pair(&model, &c.sub, &kin, &c.bodies, &c.constants, dt, &mut h, true);
        ([f.force_i, f.torque_i, f.torque_j], h, (f.normal.branch, f.sliding))
    }

    #[test]
    fn batch_equals_scalar_bit_for_bit() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let dt = 1e-6;
        let mut branches = std::collections::BTreeSet::new();
        for round in 0..20_000 {
            let cdt = round % 3 != 0;
            let cases = [case(&mut rng, cdt), case(&mut rng, cdt)];
            let params = Params::new(
                [&cases[0].params, &cases[1].params],
                [cases[0].sub.friction, cases[1].sub.friction],
                [cases[0].sub.rolling_friction, cases[1].sub.rolling_friction],
            );
            let b = |k: usize| &cases[k].bodies;
            let input = Input::gather(
                [(b(0).delta, [0.0; 3]), (b(1).delta, [0.0; 3])],
                [(b(0).radius_i, b(0).radius_j), (b(1).radius_i, b(1).radius_j)],
                [(b(0).velocity_i, b(0).velocity_j), (b(1).velocity_i, b(1).velocity_j)],
                [(b(0).omega_i, b(0).omega_j), (b(1).omega_i, b(1).omega_j)],
                [cases[0].constants, cases[1].constants],
                [&cases[0].history, &cases[1].history],
            );
            assert!(input.valid());
            let out = edinburgh_history(&params, &input, dt, cdt);
            for (k, c) in cases.iter().enumerate() {
                let ([force, ti, tj], h, (branch, sliding)) = scalar(c, dt);
                let bits = |v: Vec3| v.map(f64::to_bits);
                assert_eq!(bits(out.force_i[k]), bits(force), "force, round {round} lane {k}");
                assert_eq!(bits(out.torque_i[k]), bits(ti), "torque i, round {round} lane {k}");
                assert_eq!(bits(out.torque_j[k]), bits(tj), "torque j, round {round} lane {k}");
                assert_eq!(out.max_overlap[k].to_bits(), h[0].to_bits(), "max overlap, round {round} lane {k}");
                assert_eq!(bits(out.shear[k]), bits([h[1], h[2], h[3]]), "shear, round {round} lane {k}");
                // Which branches the cases reached (normal law, sliding).
                branches.insert((format!("{branch:?}"), sliding));
            }
        }
        // Every normal branch was exercised, sticking and sliding.
        for want in ["Virgin", "Elastic", "Adhesive"] {
            assert!(branches.iter().any(|(b, _)| b == want), "no {want} case: {branches:?}");
        }
        assert!(branches.iter().any(|(_, s)| *s) && branches.iter().any(|(_, s)| !*s), "{branches:?}");
    }
}
