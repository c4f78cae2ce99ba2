//! The particles, as a structure of arrays: one `Vec` per quantity, all the same length, index
//! `i` is one sphere. Indices are stable between neighbour rebuilds; anything that must survive
//! a change of indices (contact history) is keyed by the particle's `id` (LIGGGHTS' tag).

use eepa_law::Vec3;

/// LIGGGHTS' moment-of-inertia prefactor of a solid sphere, I = 0.4 m R².
pub const INERTIA: f64 = 0.4;

#[derive(Clone, Debug, Default)]
pub struct Particles {
    /// Atom ID (LIGGGHTS' tag), 1-based, unique.
    pub id: Vec<u32>,
    /// Atom type, 1-based.
    pub kind: Vec<u32>,
    /// Group membership bits (bit 0 = group `all`).
    pub mask: Vec<u32>,
    /// Position, m.
    pub x: Vec<Vec3>,
    /// Velocity, m/s.
    pub v: Vec<Vec3>,
    /// Angular velocity, rad/s.
    pub omega: Vec<Vec3>,
    /// Force of the current step, N.
    pub f: Vec<Vec3>,
    /// Torque of the current step, N m.
    pub torque: Vec<Vec3>,
    /// Radius, m.
    pub radius: Vec<f64>,
    /// Density, kg/m³.
    pub density: Vec<f64>,
    /// Mass, kg (LIGGGHTS' rmass).
    pub mass: Vec<f64>,
    /// Image flags: how many times the sphere has crossed each periodic dimension upwards
    /// (less downwards); its unwrapped position is x + image · L.
    pub image: Vec<[i32; 3]>,
    /// Rolling bound C of the current step, N m: Σ μr |Fn| R over the sphere's contacts, summed
    /// by the force loops when an implicit rolling model is on (else empty), read by the spin
    /// updates of nve/sphere. Transient: every force evaluation rebuilds it.
    pub rolling_bound: Vec<f64>,
    /// Counts changes of radii and masses made in place during a run (fix adapt), so that
    /// caches of per-particle factors (nve/sphere's dt/m) know when to recompute.
    pub resized: u64,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// The largest ID in use (0 when empty).
    pub fn max_id(&self) -> u32 {
        self.id.iter().copied().max().unwrap_or(0)
    }

    /// Add a sphere as LIGGGHTS' `create_atoms` does for atom style granular: diameter 1,
    /// density 1, at rest. Returns its index.
    pub fn push_default(&mut self, id: u32, kind: u32, x: Vec3) -> usize {
        let radius = 0.5;
        let density = 1.0;
        self.push(id, kind, x, radius, density, sphere_mass(radius, density))
    }

    /// Add a sphere of the given radius (m), density (kg/m³) and mass (kg), at rest.
    pub fn push(&mut self, id: u32, kind: u32, x: Vec3, radius: f64, density: f64, mass: f64) -> usize {
        self.id.push(id);
        self.kind.push(kind);
        self.mask.push(1);
        self.x.push(x);
        self.v.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.f.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.radius.push(radius);
        self.density.push(density);
        self.mass.push(mass);
        self.image.push([0; 3]);
        self.len() - 1
    }

    /// Index of the particle with ID `id`.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.id.iter().position(|&t| t == id)
    }

    /// Keep the particles for which `keep(i)` is true, in order. Returns the old index of each
    /// kept particle (new index → old index), for per-particle data held elsewhere.
    pub fn retain(&mut self, keep: impl Fn(usize) -> bool) -> Vec<usize> {
        let kept: Vec<usize> = (0..self.len()).filter(|&i| keep(i)).collect();
        self.reorder(&kept);
        kept
    }

    /// Rearrange the particles: new index i holds old particle `map[i]` (a permutation, or a
    /// selection when particles are dropped).
    pub fn reorder(&mut self, kept: &[usize]) {
        fn pick<T: Copy>(v: &mut Vec<T>, kept: &[usize]) {
            let new: Vec<T> = kept.iter().map(|&i| v[i]).collect();
            *v = new;
        }
        pick(&mut self.id, kept);
        pick(&mut self.kind, kept);
        pick(&mut self.mask, kept);
        pick(&mut self.x, kept);
        pick(&mut self.v, kept);
        pick(&mut self.omega, kept);
        pick(&mut self.f, kept);
        pick(&mut self.torque, kept);
        pick(&mut self.radius, kept);
        pick(&mut self.density, kept);
        pick(&mut self.mass, kept);
        pick(&mut self.image, kept);
        // Rebuilt by the next force evaluation, which follows every reordering.
        self.rolling_bound.clear();
    }

    /// Largest radius, m (0 when empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }
}

/// LIGGGHTS' way of removing atoms (Comm::exchange, delete_atoms): each atom that goes is
/// replaced by the last one, which is then looked at in its place. `order` maps new index →
/// old index; `gone` is asked about old indices.
pub fn remove_filling_from_end(order: &mut Vec<usize>, gone: impl Fn(usize) -> bool) {
    let (mut i, mut n) = (0, order.len());
    while i < n {
        if gone(order[i]) {
            order[i] = order[n - 1];
            n -= 1;
        } else {
            i += 1;
        }
    }
    order.truncate(n);
}

/// m = 4π/3 R³ ρ, in LIGGGHTS' order of operations (set.cpp, atom_vec_sphere.cpp).
pub fn sphere_mass(radius: f64, density: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * radius * radius * radius * density
}
