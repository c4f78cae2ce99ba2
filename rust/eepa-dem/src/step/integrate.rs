//! `fix nve/sphere`: LIGGGHTS' velocity-Verlet splitting (fix_nve_sphere.cpp), for the
//! particles whose group mask matches.
//!
//! initial: v += dt/2 f/m; x += dt v; ω += dt/2 τ/(0.4 m R²)
//! final:   v += dt/2 f/m;            ω += dt/2 τ/(0.4 m R²)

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
}

impl Cache {
    /// Forget the factors (masses or radii may have changed).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    fn ensure(&mut self, p: &Particles, dt: f64) {
        if self.valid && self.dt == dt && self.dtfm.len() == p.len() {
            return;
        }
        let k = Factors::new(dt);
        self.dt = dt;
        self.dtfm = p.mass.iter().map(|&m| k.dtf / m).collect();
        self.dtirotate = p.mass.iter().zip(&p.radius).map(|(&m, &r)| k.dtfrotate / (r * r * m)).collect();
        self.valid = true;
    }
}

/// First half of the step: velocities and spins by half a step, positions by a whole one.
pub fn initial_integrate(p: &mut Particles, groupbit: u32, dt: f64, cache: &mut Cache) {
    cache.ensure(p, dt);
    let dtv = dt;
    let all = p.mask.iter().all(|&m| m & groupbit != 0);
    let Particles { mask, x, v, omega, f, torque, .. } = p;
    let n = x.len();
    let (x, v, omega, f, torque, mask) = (&mut x[..n], &mut v[..n], &mut omega[..n], &f[..n], &torque[..n], &mask[..n]);
    let (dtfm, dtirotate) = (&cache.dtfm[..n], &cache.dtirotate[..n]);
    #[inline(always)]
    fn one(x: &mut Vec3, v: &mut Vec3, omega: &mut Vec3, f: &Vec3, torque: &Vec3, dtfm: f64, dtirotate: f64, dtv: f64) {
        kick(v, f, dtfm);
        x[0] += dtv * v[0];
        x[1] += dtv * v[1];
        x[2] += dtv * v[2];
        kick(omega, torque, dtirotate);
    }
    if n < PARALLEL_MIN || rayon::current_num_threads() == 1 {
        for i in 0..n {
            if all || mask[i] & groupbit != 0 {
                one(&mut x[i], &mut v[i], &mut omega[i], &f[i], &torque[i], dtfm[i], dtirotate[i], dtv);
            }
        }
    } else {
        x.par_iter_mut().zip(v.par_iter_mut()).zip(omega.par_iter_mut()).enumerate().with_min_len(PARALLEL_MIN / 2).for_each(|(i, ((x, v), omega))| {
            if all || mask[i] & groupbit != 0 {
                one(x, v, omega, &f[i], &torque[i], dtfm[i], dtirotate[i], dtv);
            }
        });
    }
}

/// Second half: velocities and spins by half a step with the new forces.
pub fn final_integrate(p: &mut Particles, groupbit: u32, dt: f64, cache: &mut Cache) {
    cache.ensure(p, dt);
    let all = p.mask.iter().all(|&m| m & groupbit != 0);
    let Particles { mask, v, omega, f, torque, .. } = p;
    let n = v.len();
    let (v, omega, f, torque, mask) = (&mut v[..n], &mut omega[..n], &f[..n], &torque[..n], &mask[..n]);
    let (dtfm, dtirotate) = (&cache.dtfm[..n], &cache.dtirotate[..n]);
    if n < PARALLEL_MIN || rayon::current_num_threads() == 1 {
        for i in 0..n {
            if all || mask[i] & groupbit != 0 {
                kick(&mut v[i], &f[i], dtfm[i]);
                kick(&mut omega[i], &torque[i], dtirotate[i]);
            }
        }
    } else {
        v.par_iter_mut().zip(omega.par_iter_mut()).enumerate().with_min_len(PARALLEL_MIN / 2).for_each(|(i, (v, omega))| {
            if all || mask[i] & groupbit != 0 {
                kick(v, &f[i], dtfm[i]);
                kick(omega, &torque[i], dtirotate[i]);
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
            initial_integrate(&mut p, 1, 1e-3, &mut c);
            final_integrate(&mut p, 1, 1e-3, &mut c);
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
            initial_integrate(&mut p, 1, dt, &mut c);
            final_integrate(&mut p, 1, dt, &mut c);
        }
        let t: f64 = 0.1;
        assert!((p.x[0][2] + 0.5 * 9.81 * t * t).abs() < 1e-12);
    }
}
