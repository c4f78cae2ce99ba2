//! `fix nve/sphere`: LIGGGHTS' velocity-Verlet splitting (fix_nve_sphere.cpp), for the
//! particles whose group mask matches.
//!
//! initial: v += dt/2 f/m; x += dt v; ω += dt/2 τ/(0.4 m R²)
//! final:   v += dt/2 f/m;            ω += dt/2 τ/(0.4 m R²)
//!
//! With an implicit rolling model (`rolling_friction edem/implicit`) each spin update of both
//! half steps is `eepa_law::rolling::implicit_spin_kick` against the sphere's rolling bound,
//! which the contacts of the last force evaluation summed (`Particles::rolling_bound`): the
//! same place as LIGGGHTS + eepa, where the plugin's fix runs that update just before
//! nve/sphere's (see DESIGN.md, "Implicit rolling friction").

use eepa_law::rolling::implicit_spin_kick;
use eepa_law::Vec3;
use rayon::prelude::*;

use crate::scene::particles::{Particles, INERTIA};

const PARALLEL_MIN: usize = 1024;

/// The half-step factors, in LIGGGHTS' arithmetic.
#[derive(Clone, Copy, Debug)]
struct Factors {
    dtf: f64,
    dtfrotate: f64,
}

impl Factors {
    fn new(dt: f64) -> Self {
        // dtf = 0.5 dt ftm2v, ftm2v = 1 in SI units.
        let dtf = 0.5 * dt * 1.0;
        Factors { dtf, dtfrotate: dtf / INERTIA }
    }
}

#[inline(always)]
fn kick(v: &mut Vec3, f: &Vec3, dtfm: f64) {
    v[0] += dtfm * f[0];
    v[1] += dtfm * f[1];
    v[2] += dtfm * f[2];
}

/// Per-particle half-step factors dt/2·1/m and dt/2·1/(0.4 m R²), computed with LIGGGHTS'
/// divisions once per run (and after every neighbour build, where particles may have changed)
/// instead of twice per particle and step.
#[derive(Clone, Debug, Default)]
pub struct Cache {
    dt: f64,
    dtfm: Vec<f64>,
    dtirotate: Vec<f64>,
    valid: bool,
    /// `Particles::resized` when the factors were computed.
    resized: u64,
}

impl Cache {
    /// Forget the factors (masses or radii may have changed).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    fn ensure(&mut self, p: &Particles, dt: f64) {
        if self.valid && self.dt == dt && self.dtfm.len() == p.len() && self.resized == p.resized {
            return;
        }
        self.resized = p.resized;
        let k = Factors::new(dt);
        self.dt = dt;
        self.dtfm = p.mass.iter().map(|&m| k.dtf / m).collect();
        self.dtirotate = p.mass.iter().zip(&p.radius).map(|(&m, &r)| k.dtfrotate / (r * r * m)).collect();
        self.valid = true;
    }
}

/// What the implicit spin updates took out of the rotational kinetic energy, J, for the
/// energy ledger: `dissipated` (½ I (|ω*|² − |ω|²) ≥ 0 per update) and `torque_work`, the
/// part of the other torques' work that the ledger's trapezoid at full-step spins misses when
/// the final update moves ω off ω* (dt/2 (ω* − ω)·τ).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpinEnergy {
    pub dissipated: f64,
    pub torque_work: f64,
}

/// The spin update of one half step: nve/sphere's, or against the rolling bound.
#[inline(always)]
fn spin_kick(omega: &mut Vec3, torque: &Vec3, dtirotate: f64, bound: Option<f64>) {
    match bound {
        None => kick(omega, torque, dtirotate),
        Some(b) => *omega = implicit_spin_kick(*omega, *torque, dtirotate, b).0,
    }
}

/// The implicit updates of the particles in `groupbit`, serially, with their energy (the
/// ledger runs serially anyway); `final_half` adds the torque-work term.
#[allow(clippy::too_many_arguments)]
fn spin_kicks_with_energy(p: &mut Particles, groupbit: u32, all: bool, dt: f64, dtirotate: &[f64], energy: &mut SpinEnergy, final_half: bool) {
    let n = p.len();
    for i in 0..n {
        if !(all || p.mask[i] & groupbit != 0) {
            continue;
        }
        let (omega, free) = implicit_spin_kick(p.omega[i], p.torque[i], dtirotate[i], p.rolling_bound[i]);
        let inertia = INERTIA * p.mass[i] * p.radius[i] * p.radius[i];
        let sq = |w: Vec3| w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        energy.dissipated += 0.5 * inertia * (sq(free) - sq(omega));
        if final_half {
            let t = p.torque[i];
            energy.torque_work += 0.5 * dt * ((free[0] - omega[0]) * t[0] + (free[1] - omega[1]) * t[1] + (free[2] - omega[2]) * t[2]);
        }
        p.omega[i] = omega;
    }
}

/// First half of the step: velocities and spins by half a step, positions by a whole one.
/// `energy`: with an implicit rolling bound, what its updates dissipate (energy ledger only).
pub fn initial_integrate(p: &mut Particles, groupbit: u32, dt: f64, cache: &mut Cache, energy: Option<&mut SpinEnergy>) {
    cache.ensure(p, dt);
    let implicit = p.rolling_bound.len() == p.len() && !p.is_empty();
    let dtv = dt;
    let all = p.mask.iter().all(|&m| m & groupbit != 0);
    if let (true, Some(energy)) = (implicit, energy) {
        spin_kicks_with_energy(p, groupbit, all, dt, &cache.dtirotate, energy, false);
        translate(p, groupbit, all, dtv, &cache.dtfm);
        return;
    }
    let Particles { mask, x, v, omega, f, torque, rolling_bound, .. } = p;
    let n = x.len();
    let (x, v, omega, f, torque, mask) = (&mut x[..n], &mut v[..n], &mut omega[..n], &f[..n], &torque[..n], &mask[..n]);
    let (dtfm, dtirotate) = (&cache.dtfm[..n], &cache.dtirotate[..n]);
    let bound = |i: usize| implicit.then(|| rolling_bound[i]);
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn one(x: &mut Vec3, v: &mut Vec3, omega: &mut Vec3, f: &Vec3, torque: &Vec3, dtfm: f64, dtirotate: f64, dtv: f64, bound: Option<f64>) {
        kick(v, f, dtfm);
        x[0] += dtv * v[0];
        x[1] += dtv * v[1];
        x[2] += dtv * v[2];
        spin_kick(omega, torque, dtirotate, bound);
    }
    if n < PARALLEL_MIN || rayon::current_num_threads() == 1 {
        for i in 0..n {
            if all || mask[i] & groupbit != 0 {
                one(&mut x[i], &mut v[i], &mut omega[i], &f[i], &torque[i], dtfm[i], dtirotate[i], dtv, bound(i));
            }
        }
    } else {
        x.par_iter_mut().zip(v.par_iter_mut()).zip(omega.par_iter_mut()).enumerate().with_min_len(PARALLEL_MIN / 2).for_each(|(i, ((x, v), omega))| {
            if all || mask[i] & groupbit != 0 {
                one(x, v, omega, &f[i], &torque[i], dtfm[i], dtirotate[i], dtv, bound(i));
            }
        });
    }
}

/// The velocity and position part of the first half step alone (the ledger's serial path).
fn translate(p: &mut Particles, groupbit: u32, all: bool, dtv: f64, dtfm: &[f64]) {
    for i in 0..p.len() {
        if all || p.mask[i] & groupbit != 0 {
            kick(&mut p.v[i], &p.f[i], dtfm[i]);
            for d in 0..3 {
                p.x[i][d] += dtv * p.v[i][d];
            }
        }
    }
}

/// Second half: velocities and spins by half a step with the new forces (`energy` as for
/// [`initial_integrate`]).
pub fn final_integrate(p: &mut Particles, groupbit: u32, dt: f64, cache: &mut Cache, energy: Option<&mut SpinEnergy>) {
    cache.ensure(p, dt);
    let implicit = p.rolling_bound.len() == p.len() && !p.is_empty();
    let all = p.mask.iter().all(|&m| m & groupbit != 0);
    if let (true, Some(energy)) = (implicit, energy) {
        spin_kicks_with_energy(p, groupbit, all, dt, &cache.dtirotate, energy, true);
        for i in 0..p.len() {
            if all || p.mask[i] & groupbit != 0 {
                kick(&mut p.v[i], &p.f[i], cache.dtfm[i]);
            }
        }
        return;
    }
    let Particles { mask, v, omega, f, torque, rolling_bound, .. } = p;
    let n = v.len();
    let (v, omega, f, torque, mask) = (&mut v[..n], &mut omega[..n], &f[..n], &torque[..n], &mask[..n]);
    let (dtfm, dtirotate) = (&cache.dtfm[..n], &cache.dtirotate[..n]);
    let bound = |i: usize| implicit.then(|| rolling_bound[i]);
    if n < PARALLEL_MIN || rayon::current_num_threads() == 1 {
        for i in 0..n {
            if all || mask[i] & groupbit != 0 {
                kick(&mut v[i], &f[i], dtfm[i]);
                spin_kick(&mut omega[i], &torque[i], dtirotate[i], bound(i));
            }
        }
    } else {
        v.par_iter_mut().zip(omega.par_iter_mut()).enumerate().with_min_len(PARALLEL_MIN / 2).for_each(|(i, (v, omega))| {
            if all || mask[i] & groupbit != 0 {
                kick(v, &f[i], dtfm[i]);
                spin_kick(omega, &torque[i], dtirotate[i], bound(i));
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_flight_is_exact() {
        let mut p = Particles::default();
        p.push(1, 1, [0.0; 3], 5e-4, 4350.0, 1e-6);
        p.v[0] = [0.1, 0.0, 0.0];
        let mut c = Cache::default();
        for _ in 0..10 {
            initial_integrate(&mut p, 1, 1e-3, &mut c, None);
            final_integrate(&mut p, 1, 1e-3, &mut c, None);
        }
        assert!((p.x[0][0] - 1e-3).abs() < 1e-18);
    }

    #[test]
    fn constant_force_gives_the_verlet_parabola() {
        let mut p = Particles::default();
        p.push(1, 1, [0.0; 3], 5e-4, 4350.0, 2.0);
        p.f[0] = [0.0, 0.0, -2.0 * 9.81];
        let dt = 1e-3;
        let mut c = Cache::default();
        for _ in 0..100 {
            initial_integrate(&mut p, 1, dt, &mut c, None);
            final_integrate(&mut p, 1, dt, &mut c, None);
        }
        let t: f64 = 0.1;
        assert!((p.x[0][2] + 0.5 * 9.81 * t * t).abs() < 1e-12);
    }

    /// A sphere held by an implicit rolling bound C under a constant torque τ: below C it
    /// never turns; above it, it spins up at (τ − C)/I, from the first step.
    #[test]
    fn an_applied_torque_turns_a_sphere_only_beyond_its_rolling_bound() {
        let (radius, mass, dt) = (5e-4, 2.3e-6, 1e-6);
        let inertia = INERTIA * mass * radius * radius;
        let bound = 2e-8;
        for (torque, steps) in [(0.999 * bound, 5000), (1.5 * bound, 5000), (3.0 * bound, 5000)] {
            let mut p = Particles::default();
            p.push(1, 1, [0.0; 3], radius, 4350.0, mass);
            p.torque[0] = [0.0, torque, 0.0];
            p.rolling_bound = vec![bound];
            let mut c = Cache::default();
            let mut energy = SpinEnergy::default();
            for _ in 0..steps {
                initial_integrate(&mut p, 1, dt, &mut c, Some(&mut energy));
                final_integrate(&mut p, 1, dt, &mut c, Some(&mut energy));
            }
            let omega = p.omega[0][1];
            if torque < bound {
                assert_eq!(p.omega[0], [0.0; 3], "τ below the bound turned the sphere");
                // The discrete books still close: what each update takes out of ω* is the
                // torque's work that the ledger's trapezoid at ω = 0 does not see.
                assert!((energy.dissipated - energy.torque_work).abs() <= 1e-12 * energy.torque_work);
            } else {
                let expected = (torque - bound) / inertia * steps as f64 * dt;
                assert!((omega - expected).abs() <= 1e-9 * expected, "ω {omega} against (τ − C) t / I = {expected}");
                // The bound's work: C times the angle turned, within the integration's O(dt).
                let angle = 0.5 * expected * steps as f64 * dt;
                assert!((energy.dissipated / (bound * angle) - 1.0).abs() < 1e-3, "{} vs {}", energy.dissipated, bound * angle);
            }
        }
    }

    /// Without a ledger (and in parallel) the implicit update is the same arithmetic.
    #[test]
    fn the_implicit_update_does_not_depend_on_the_ledger() {
        let mut a = Particles::default();
        for k in 0..3000 {
            a.push(k + 1, 1, [k as f64 * 1e-3, 0.0, 0.0], 5e-4, 4350.0, 2.3e-6);
            a.omega[k as usize] = [(k % 7) as f64 - 3.0, 1.0, -((k % 5) as f64)];
            a.torque[k as usize] = [1e-8, -2e-8 * (k % 3) as f64, 5e-9];
        }
        a.rolling_bound = (0..3000).map(|k| (k % 4) as f64 * 1e-8).collect();
        let mut b = a.clone();
        let (mut ca, mut cb) = (Cache::default(), Cache::default());
        let mut energy = SpinEnergy::default();
        for _ in 0..20 {
            initial_integrate(&mut a, 1, 1e-6, &mut ca, None);
            final_integrate(&mut a, 1, 1e-6, &mut ca, None);
            initial_integrate(&mut b, 1, 1e-6, &mut cb, Some(&mut energy));
            final_integrate(&mut b, 1, 1e-6, &mut cb, Some(&mut energy));
        }
        assert_eq!(a.omega, b.omega);
        assert_eq!(a.v, b.v);
        assert_eq!(a.x, b.x);
        assert!(energy.dissipated > 0.0);
    }

    /// Under a constant torque τ below the bound C, explicit EDEM rolling friction does not
    /// hold the sphere: its torque, evaluated at the half-step spin, reverses with the spin and
    /// the sphere creeps round at a mean rate that shrinks only in proportion to dt; the
    /// implicit form holds it at every step. This is why the explicit consolidation is still
    /// moving at 0.125 µs (validation/speed-vs-error.md): C/I of a loaded millimetre sphere
    /// is ~1e8 rad/s².
    #[test]
    fn explicit_rolling_friction_creeps_under_a_held_torque_at_a_rate_proportional_to_dt() {
        let (radius, mass) = (5e-4, 1.3e-6);
        let inertia = INERTIA * mass * radius * radius;
        let bound = 2e-5;
        let torque = 0.6 * bound;
        let mut rates = Vec::new();
        for dt in [1e-6, 5e-7, 2.5e-7, 1.25e-7] {
            let steps = (2e-3 / dt) as usize;
            let mut p = Particles::default();
            p.push(1, 1, [0.0; 3], radius, 4350.0, mass);
            let mut c = Cache::default();
            let mut turned = 0.0;
            // Velocity Verlet as the step runs it: the torque is evaluated after the first half.
            let explicit = |omega: Vec3| {
                let r = eepa_law::rolling::edem(bound / radius, 1.0, radius, omega, None).torque_i;
                [r[0], torque + r[1], r[2]]
            };
            p.torque[0] = explicit(p.omega[0]);
            for _ in 0..steps {
                initial_integrate(&mut p, 1, dt, &mut c, None);
                p.torque[0] = explicit(p.omega[0]);
                final_integrate(&mut p, 1, dt, &mut c, None);
                turned += p.omega[0][1] * dt;
            }
            let rate = turned / (steps as f64 * dt);
            eprintln!("dt {dt:e} s: explicit creep {rate:.4e} rad/s (C dt / I = {:.4e})", bound * dt / inertia);
            rates.push(rate);
        }
        for w in rates.windows(2) {
            assert!(w[0] > 0.0 && (w[0] / w[1] - 2.0).abs() < 0.2, "creep does not halve with dt: {rates:?}");
        }
        // The implicit form at the coarsest step: not a turn.
        let mut p = Particles::default();
        p.push(1, 1, [0.0; 3], radius, 4350.0, mass);
        p.torque[0] = [0.0, torque, 0.0];
        p.rolling_bound = vec![bound];
        let mut c = Cache::default();
        for _ in 0..2000 {
            initial_integrate(&mut p, 1, 1e-6, &mut c, None);
            final_integrate(&mut p, 1, 1e-6, &mut c, None);
        }
        assert_eq!(p.omega[0], [0.0; 3]);
    }
}
