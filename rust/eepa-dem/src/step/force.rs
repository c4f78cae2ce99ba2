//! Force evaluation: the particle-pair loop and the contact kernels it is monomorphised over.
//!
//! The pair loop is two passes, both parallel and both independent of the thread count:
//! 1. every listed pair computes its contact (reading positions, writing only its own history
//!    and its own [`PairOutput`]);
//! 2. every particle sums its pairs' outputs in ascending pair order (its incidence list).
//!
//! The kernel is chosen once per evaluation by [`with_kernel`]; inside the loops nothing is
//! dispatched per contact except the constant sub-model branches of the law.

use eepa_law::native::{self, NativeNormal};
use eepa_law::{pair_kinematics, with_shape, Bodies, ContactForces, Exponents, Kinematics, Vec3};
use rayon::prelude::*;

use crate::scene::materials::{NormalLaws, ResolvedGran, Table};
use crate::step::contacts::{PairContacts, PairOutput};

/// Pairs per parallel task.
const CHUNK: usize = 512;
/// Below this many pairs / particles the loops run on the calling thread.
const PARALLEL_MIN: usize = 4096;

/// One contact model, for particle pairs and for a sphere against a wall.
pub trait ContactKernel: Sync {
    /// Constants of pair (i, j) that stay fixed while the pair is listed, cached at each
    /// neighbour build: `[m*, law-specific, R* = RiRj/(Ri+Rj)]`.
    fn pair_constants(&self, itype: u32, jtype: u32, mass_i: f64, mass_j: f64, radius_i: f64, radius_j: f64) -> [f64; 3] {
        let _ = (itype, jtype);
        [mass_i * mass_j / (mass_i + mass_j), 0.0, radius_i * radius_j / (radius_i + radius_j)]
    }

    /// Forces of pair (i, j); `constants` from [`ContactKernel::pair_constants`], `history`
    /// the pair's slice (zeros for a new contact).
    #[allow(clippy::too_many_arguments)]
    fn pair(&self, itype: u32, jtype: u32, kin: &Kinematics, bodies: &Bodies, constants: [f64; 3], dt: f64, history: &mut [f64], update: bool) -> ContactForces;

    /// Forces of a sphere of type `itype`, radius `radius`, spin `omega`, mass `mass` on a wall.
    #[allow(clippy::too_many_arguments)]
    fn wall(&self, itype: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, history: &mut [f64], update: bool) -> ContactForces;
}

/// `edinburgh/stiffness` (fixKc on) with LIGGGHTS' sub-models.
pub struct Edinburgh<'a, E> {
    pub params: &'a Table<native::EdinburghStiffness>,
    pub sub: &'a Table<native::SubModels>,
    pub exponents: E,
    pub wall: bool,
}

impl<E: Exponents + Sync> ContactKernel for Edinburgh<'_, E> {
    fn pair_constants(&self, it: u32, jt: u32, mi: f64, mj: f64, ri: f64, rj: f64) -> [f64; 3] {
        let meff = mi * mj / (mi + mj);
        [meff, self.params.get(it, jt).damping(meff), ri * rj / (ri + rj)]
    }
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: [f64; 3], dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let (normal_history, rest) = h.split_at_mut(1);
        let n = native::edinburgh_stiffness_damped(self.exponents, self.params.get(it, jt), kin.overlap, kin.normal_velocity, c[1], &mut normal_history[0]);
        native::finish_pair_with_radius(self.sub.get(it, jt), &n, kin, b, c[2], dt, rest, update)
    }
    #[inline(always)]
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let (normal_history, rest) = h.split_at_mut(1);
        let n = native::edinburgh_stiffness(self.exponents, self.params.get_wall(it), kin.overlap, kin.normal_velocity, mass, &mut normal_history[0]);
        native::finish_wall(self.sub.get_wall(it), &n, kin, radius, omega, dt, rest, update)
    }
}

/// `hooke/stiffness`.
pub struct Hooke<'a> {
    pub params: &'a Table<native::HookeStiffness>,
    pub sub: &'a Table<native::SubModels>,
}

impl ContactKernel for Hooke<'_> {
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: [f64; 3], dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let n = native::hooke_stiffness(self.params.get(it, jt), kin.overlap, kin.normal_velocity, c[0]);
        native::finish_pair_with_radius(self.sub.get(it, jt), &n, kin, b, c[2], dt, h, update)
    }
    #[inline(always)]
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let n = native::hooke_stiffness(self.params.get_wall(it), kin.overlap, kin.normal_velocity, mass);
        native::finish_wall(self.sub.get_wall(it), &n, kin, radius, omega, dt, h, update)
    }
}

/// `hertz`.
pub struct HertzKernel<'a> {
    pub params: &'a Table<native::Hertz>,
    pub sub: &'a Table<native::SubModels>,
}

impl ContactKernel for HertzKernel<'_> {
    #[inline(always)]
    fn pair_constants(&self, _it: u32, _jt: u32, mi: f64, mj: f64, ri: f64, rj: f64) -> [f64; 3] {
        let reff = ri * rj / (ri + rj);
        [mi * mj / (mi + mj), reff, reff]
    }
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: [f64; 3], dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let n = native::hertz(self.params.get(it, jt), c[1], kin.overlap, kin.normal_velocity, c[0]);
        native::finish_pair_with_radius(self.sub.get(it, jt), &n, kin, b, c[2], dt, h, update)
    }
    #[inline(always)]
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let n = native::hertz(self.params.get_wall(it), radius, kin.overlap, kin.normal_velocity, mass);
        native::finish_wall(self.sub.get_wall(it), &n, kin, radius, omega, dt, h, update)
    }
}

/// `eepa`: the project's law, with LIGGGHTS' sub-models on top as the shim runs it.
pub struct Eepa<'a, E> {
    pub laws: &'a Table<eepa_law::Law>,
    pub sub: &'a Table<native::SubModels>,
    pub exponents: E,
    pub tangential_damping: bool,
    pub eepa_friction_limit: bool,
}

impl<E: Exponents + Sync> Eepa<'_, E> {
    #[inline(always)]
    fn normal(&self, law: &eepa_law::Law, kin: &Kinematics, meff: f64, max_overlap: &mut f64) -> NativeNormal {
        let n = eepa_law::normal_force(self.exponents, &law.normal, kin.overlap, kin.normal_velocity, meff, max_overlap);
        NativeNormal::from_eepa(self.exponents, law, &n, kin.overlap, meff, self.tangential_damping, self.eepa_friction_limit)
    }
}

impl<E: Exponents + Sync> ContactKernel for Eepa<'_, E> {
    #[inline(always)]
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: [f64; 3], dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let (normal_history, rest) = h.split_at_mut(1);
        let n = self.normal(self.laws.get(it, jt), kin, c[0], &mut normal_history[0]);
        native::finish_pair_with_radius(self.sub.get(it, jt), &n, kin, b, c[2], dt, rest, update)
    }
    #[inline(always)]
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let (normal_history, rest) = h.split_at_mut(1);
        let n = self.normal(self.laws.get_wall(it), kin, mass, &mut normal_history[0]);
        native::finish_wall(self.sub.get_wall(it), &n, kin, radius, omega, dt, rest, update)
    }
}

/// `eepa` with exponents that differ between type pairs: the exponent type is chosen per
/// contact from its law (correct, slower; uniform tables use [`Eepa`]).
pub struct EepaMixed<'a> {
    pub laws: &'a Table<eepa_law::Law>,
    pub sub: &'a Table<native::SubModels>,
    pub tangential_damping: bool,
    pub eepa_friction_limit: bool,
}

impl ContactKernel for EepaMixed<'_> {
    fn pair(&self, it: u32, jt: u32, kin: &Kinematics, b: &Bodies, c: [f64; 3], dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let law = self.laws.get(it, jt);
        with_shape!(law.normal.shape, e => Eepa {
            laws: self.laws,
            sub: self.sub,
            exponents: e,
            tangential_damping: self.tangential_damping,
            eepa_friction_limit: self.eepa_friction_limit,
        }
        .pair(it, jt, kin, b, c, dt, h, update))
    }
    fn wall(&self, it: u32, kin: &Kinematics, radius: f64, omega: Vec3, mass: f64, dt: f64, h: &mut [f64], update: bool) -> ContactForces {
        let law = self.laws.get_wall(it);
        with_shape!(law.normal.shape, e => Eepa {
            laws: self.laws,
            sub: self.sub,
            exponents: e,
            tangential_damping: self.tangential_damping,
            eepa_friction_limit: self.eepa_friction_limit,
        }
        .wall(it, kin, radius, omega, mass, dt, h, update))
    }
}

/// Run `$body` with `$k` bound to the concrete kernel of `$resolved` (a [`ResolvedGran`]):
/// the one dispatch per force evaluation.
#[macro_export]
macro_rules! with_kernel {
    ($resolved:expr, $k:ident => $body:expr) => {{
        let resolved: &$crate::scene::materials::ResolvedGran = $resolved;
        let sub = &resolved.sub;
        match &resolved.normal {
            $crate::scene::materials::NormalLaws::Edinburgh { params, shape } => {
                eepa_law::with_shape!(*shape, e => {
                    let $k = $crate::step::force::Edinburgh { params, sub, exponents: e, wall: false };
                    $body
                })
            }
            $crate::scene::materials::NormalLaws::Hooke(params) => {
                let $k = $crate::step::force::Hooke { params, sub };
                $body
            }
            $crate::scene::materials::NormalLaws::Hertz(params) => {
                let $k = $crate::step::force::HertzKernel { params, sub };
                $body
            }
            $crate::scene::materials::NormalLaws::Eepa { laws, shape, tangential_damping, eepa_friction_limit } => {
                if $crate::scene::materials::is_mixed_shape(*shape) {
                    let $k = $crate::step::force::EepaMixed {
                        laws,
                        sub,
                        tangential_damping: *tangential_damping,
                        eepa_friction_limit: *eepa_friction_limit,
                    };
                    $body
                } else {
                    eepa_law::with_shape!(*shape, e => {
                        let $k = $crate::step::force::Eepa {
                            laws,
                            sub,
                            exponents: e,
                            tangential_damping: *tangential_damping,
                            eepa_friction_limit: *eepa_friction_limit,
                        };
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

/// Whether listed pair `pair` overlaps (rsq < (Ri + Rj)²), without branching.
#[inline(always)]
fn overlaps(p: &ParticleView, pair: [u32; 2]) -> bool {
    let (i, j) = (pair[0] as usize, pair[1] as usize);
    let xi = p.x[i];
    let xj = p.x[j];
    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let radsum = p.radius[i] + p.radius[j];
    rsq < radsum * radsum
}

/// The indices (offset by `base`) of the overlapping pairs of `pairs`, ascending, and every
/// pair's `active` flag. A branch-free pass: most listed pairs are not touching, and a
/// mispredicted branch per pair costs more than the test.
fn touching_pairs(p: &ParticleView, pairs: &[[u32; 2]], output: &mut [PairOutput], base: usize, out: &mut Vec<u32>) {
    out.clear();
    out.resize(pairs.len(), 0);
    let mut n = 0;
    for (k, (pair, o)) in pairs.iter().zip(output.iter_mut()).enumerate() {
        let hit = overlaps(p, *pair);
        o.active = hit;
        out[n] = (base + k) as u32;
        n += hit as usize;
    }
    out.truncate(n);
}

/// The contact of overlapping pair `pair`.
#[inline(always)]
fn contact<K: ContactKernel>(kernel: &K, p: &ParticleView, pair: [u32; 2], constants: [f64; 3], history: &mut [f64], dt: f64, update: bool) -> ContactForces {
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
    };
    match pair_kinematics(&bodies) {
        Some(kin) => kernel.pair(p.kind[i], p.kind[j], &kin, &bodies, constants, dt, history, update),
        // Coincident centres: LIGGGHTS divides by r = 0. Report it as the NaN it is; the
        // step's finiteness check names the particles.
        None => ContactForces {
            force_i: [f64::NAN; 3],
            torque_i: [f64::NAN; 3],
            torque_j: [f64::NAN; 3],
            normal: eepa_law::NormalForce {
                force: f64::NAN,
                elastic_force: f64::NAN,
                adhesion: 0.0,
                stiffness: f64::NAN,
                damping: f64::NAN,
                branch: eepa_law::Branch::Separated,
            },
            sliding: false,
        },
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

/// Pass 1 of the parallel pair loop: every listed pair's contact into its [`PairOutput`].
pub fn pair_contacts<K: ContactKernel>(kernel: &K, p: ParticleView, contacts: &mut PairContacts, dt: f64, update: bool) {
    let stride = contacts.stride;
    let PairContacts { pairs, constants, history, touched, output, .. } = contacts;
    pairs
        .par_chunks(CHUNK)
        .zip(constants.par_chunks(CHUNK))
        .zip(history.par_chunks_mut(CHUNK * stride))
        .zip(touched.par_chunks_mut(CHUNK))
        .zip(output.par_chunks_mut(CHUNK))
        .for_each_init(Vec::new, |hits, ((((pairs, cs), hist), touched), out)| {
            touching_pairs(&p, pairs, out, 0, hits);
            for &k in hits.iter() {
                let k = k as usize;
                touched[k] = true;
                let f = contact(kernel, &p, pairs[k], cs[k], &mut hist[k * stride..(k + 1) * stride], dt, update);
                let o = &mut out[k];
                o.force = f.force_i;
                o.torque_i = f.torque_i;
                o.torque_j = f.torque_j;
            }
        });
}

/// Pass 2: each particle's force and torque = the sum of its active pairs, in ascending pair
/// order, added to what `f` and `torque` hold.
pub fn reduce_pairs(contacts: &PairContacts, f: &mut [Vec3], torque: &mut [Vec3]) {
    let sum = |p: usize, fp: &mut Vec3, tp: &mut Vec3| {
        let start = contacts.incidence_start[p] as usize;
        let end = contacts.incidence_start[p + 1] as usize;
        for &entry in &contacts.incidence[start..end] {
            let k = (entry >> 1) as usize;
            let o = &contacts.output[k];
            if !o.active {
                continue;
            }
            if entry & 1 == 0 {
                for d in 0..3 {
                    fp[d] += o.force[d];
                    tp[d] += o.torque_i[d];
                }
            } else {
                for d in 0..3 {
                    fp[d] += -o.force[d];
                    tp[d] += o.torque_j[d];
                }
            }
        }
    };
    let n = f.len().min(contacts.incidence_start.len().saturating_sub(1));
    f[..n].par_iter_mut().zip(torque[..n].par_iter_mut()).enumerate().for_each(|(p, (fp, tp))| sum(p, fp, tp));
}

/// Both loops on one thread, fused: overlapping pairs in ascending order add straight into
/// `f` and `torque`. Each particle receives its pairs' contributions in ascending pair order,
/// exactly as [`reduce_pairs`] sums them, so both paths give bit-identical forces.
pub fn pair_forces_serial<K: ContactKernel>(kernel: &K, p: ParticleView, contacts: &mut PairContacts, f: &mut [Vec3], torque: &mut [Vec3], dt: f64, update: bool) {
    let stride = contacts.stride;
    let PairContacts { pairs, constants, history, touched, output, hits, .. } = contacts;
    touching_pairs(&p, pairs, output, 0, hits);
    for &k in hits.iter() {
        let k = k as usize;
        touched[k] = true;
        let pair = pairs[k];
        let fc = contact(kernel, &p, pair, constants[k], &mut history[k * stride..(k + 1) * stride], dt, update);
        // Kept for diagnostics (the finiteness check, contact counts).
        let o = &mut output[k];
        o.force = fc.force_i;
        o.torque_i = fc.torque_i;
        o.torque_j = fc.torque_j;
        let (i, j) = (pair[0] as usize, pair[1] as usize);
        for d in 0..3 {
            f[i][d] += fc.force_i[d];
            torque[i][d] += fc.torque_i[d];
        }
        for d in 0..3 {
            f[j][d] += -fc.force_i[d];
            torque[j][d] += fc.torque_j[d];
        }
    }
}

/// The pair style's forces, added to `f` and `torque`: serial below [`PARALLEL_MIN`] pairs
/// or on one thread, two parallel passes otherwise (same result).
pub fn pair_forces<K: ContactKernel>(kernel: &K, p: ParticleView, contacts: &mut PairContacts, f: &mut [Vec3], torque: &mut [Vec3], dt: f64, update: bool) {
    if contacts.pairs.len() < PARALLEL_MIN || rayon::current_num_threads() == 1 {
        pair_forces_serial(kernel, p, contacts, f, torque, dt, update);
    } else {
        pair_contacts(kernel, p, contacts, dt, update);
        reduce_pairs(contacts, f, torque);
    }
}

/// The normal-law table of a resolved style, for time-step estimates.
pub fn normal_laws(law: &ResolvedGran) -> &NormalLaws {
    &law.normal
}
