//! Periodic images (`boundary p`), as LAMMPS keeps them on one process.
//!
//! At each neighbour build the particles are first wrapped into the box (`Domain::pbc`,
//! image flags counting the crossings); then every sphere near a periodic side gets a ghost
//! image one box length away on the other side (Comm::borders, dimension by dimension, so
//! that images of images fill the corners). Between builds the images follow their particles
//! (Comm::forward_comm): an image's position is its particle's plus a fixed shift, its
//! velocity and spin are its particle's.
//!
//! The contact search and the force loop see the particles and their images as one array,
//! particles first ([`Images::x`] etc.). As in LIGGGHTS with `newton off`, a contact across
//! a side is evaluated from each of its two particles, each against an image of the other
//! ([`Images::keeps`]) and with its own history, and each evaluation acts on its particle
//! only: what the loop sums on an image is dropped ([`Images::end_forces`]). The two evaluations
//! see positions rounded differently (x_i − (x_j + L) against x_j − (x_i − L)) and so can
//! differ in their last bits, exactly as LIGGGHTS' do.

use eepa_law::Vec3;

use super::particles::Particles;
use super::Domain;

/// The particles followed by their periodic images, in the arrays the contact kernels read.
#[derive(Clone, Debug, Default)]
pub struct Images {
    /// Number of particles; images are entries `nlocal..`.
    pub nlocal: usize,
    /// Particle index of each image.
    pub owner: Vec<u32>,
    /// What each image adds to its particle's position, m (per component ±box length, or
    /// +0.0 as LAMMPS' `x + pbc·prd` adds).
    pub shift: Vec<Vec3>,
    /// Particles then images: IDs (an image has its particle's), types, state.
    pub id: Vec<u32>,
    pub kind: Vec<u32>,
    pub x: Vec<Vec3>,
    pub v: Vec<Vec3>,
    pub omega: Vec<Vec3>,
    pub radius: Vec<f64>,
    pub mass: Vec<f64>,
    /// Force, torque and rolling-bound sums of the force loop over particles then images.
    pub f: Vec<Vec3>,
    pub torque: Vec<Vec3>,
    pub bound: Vec<f64>,
}

impl Images {
    /// Comm::borders with LIGGGHTS' granular slabs (Comm::decide): along each periodic
    /// dimension, a sphere (particle or image so far) with x ≤ lo + w + R gets an image
    /// shifted by +L, one with x ≥ hi − w − R an image shifted by −L, w = cutghost/2 + skin/2.
    /// `cutghost` is the neighbour cutoff (Neighbor::cutneighmax). Refused when a periodic
    /// length is not larger than the cutoff (LAMMPS would need images of several periods).
    pub fn build(domain: &Domain, p: &Particles, cutghost: f64, skin: f64) -> Result<Images, String> {
        let n = p.len();
        let mut owner: Vec<u32> = Vec::new();
        let mut shift: Vec<Vec3> = Vec::new();
        let mut pos: Vec<Vec3> = Vec::new();
        let width = cutghost / 2. + skin / 2.;
        for d in (0..3).filter(|&d| domain.periodic()[d]) {
            let prd = domain.hi[d] - domain.lo[d];
            if cutghost >= prd {
                return Err(format!(
                    "the periodic box length along {} ({prd} m) must exceed the neighbour cutoff ({cutghost} m: the largest diameter plus the skin)",
                    ["x", "y", "z"][d]
                ));
            }
            let last = n + owner.len();
            for side in [0usize, 1] {
                let (lo, hi) = if side == 0 { (-f64::MAX, domain.lo[d] + width) } else { (domain.hi[d] - width, f64::MAX) };
                for i in 0..last {
                    let (xi, ri, o, s) = if i < n {
                        (p.x[i], p.radius[i], i as u32, [0.0; 3])
                    } else {
                        let g = i - n;
                        (pos[g], p.radius[owner[g] as usize], owner[g], shift[g])
                    };
                    let inside = if side == 0 { xi[d] >= lo && xi[d] <= hi + ri } else { xi[d] >= lo - ri && xi[d] <= hi };
                    if inside {
                        let mut s = s;
                        s[d] = if side == 0 { prd } else { -prd };
                        owner.push(o);
                        shift.push(s);
                        pos.push(add(p.x[o as usize], s));
                    }
                }
            }
        }
        let mut images = Images { nlocal: n, owner, shift, ..Default::default() };
        images.id = p.id.iter().copied().chain(images.owner.iter().map(|&o| p.id[o as usize])).collect();
        images.kind = p.kind.iter().copied().chain(images.owner.iter().map(|&o| p.kind[o as usize])).collect();
        images.refresh(p, true);
        Ok(images)
    }

    /// Number of particles and images.
    pub fn len(&self) -> usize {
        self.nlocal + self.owner.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Comm::forward_comm: positions, velocities and spins of the particles and of their
    /// images; with `sizes` also radii and masses (after a build, or while a fix changes them).
    pub fn refresh(&mut self, p: &Particles, sizes: bool) {
        fn fill<T: Copy>(out: &mut Vec<T>, local: &[T], owner: &[u32], image: impl Fn(usize, T) -> T) {
            out.clear();
            out.extend_from_slice(local);
            out.extend(owner.iter().enumerate().map(|(g, &o)| image(g, local[o as usize])));
        }
        fill(&mut self.x, &p.x, &self.owner, |g, x| add(x, self.shift[g]));
        fill(&mut self.v, &p.v, &self.owner, |_, v| v);
        fill(&mut self.omega, &p.omega, &self.owner, |_, w| w);
        if sizes || self.radius.len() != self.len() {
            fill(&mut self.radius, &p.radius, &self.owner, |_, r| r);
            fill(&mut self.mass, &p.mass, &self.owner, |_, m| m);
        }
    }

    /// A copy with the particles' entries taken from `p` as they are now, the images' kept
    /// from the last [`refresh`](Self::refresh).
    pub fn with_particles(&self, p: &Particles) -> Images {
        let mut out = self.clone();
        let n = self.nlocal.min(p.len());
        out.x[..n].copy_from_slice(&p.x[..n]);
        out.v[..n].copy_from_slice(&p.v[..n]);
        out.omega[..n].copy_from_slice(&p.omega[..n]);
        out.radius[..n].copy_from_slice(&p.radius[..n]);
        out.mass[..n].copy_from_slice(&p.mass[..n]);
        out
    }

    /// Whether the search's pair (i, j), i < j, of particles and images is a contact to list:
    /// the pairs of a particle (LIGGGHTS' half list with `newton off` keeps a pair of two
    /// particles once and a particle–image pair at the particle; two images are no pair).
    pub fn keeps(&self, i: usize, _j: usize) -> bool {
        i < self.nlocal
    }

    /// The particle an index of the joint arrays stands for.
    pub fn particle(&self, k: usize) -> usize {
        if k < self.nlocal { k } else { self.owner[k - self.nlocal] as usize }
    }

    /// Start the force loop's sums from the particles' current ones (pre_force may have
    /// added to them), images at zero.
    pub fn begin_forces(&mut self, f: &[Vec3], torque: &[Vec3], bound: &[f64]) {
        let m = self.owner.len();
        for (out, local) in [(&mut self.f, f), (&mut self.torque, torque)] {
            out.clear();
            out.extend_from_slice(local);
            out.extend(std::iter::repeat_n([0.0; 3], m));
        }
        self.bound.clear();
        if !bound.is_empty() {
            self.bound.extend_from_slice(bound);
            self.bound.extend(std::iter::repeat_n(0.0, m));
        }
    }

    /// The particles' sums back into their arrays; the images' are dropped (`newton off`:
    /// no reverse communication, an image's partner gets its force from its own evaluation).
    pub fn end_forces(&self, f: &mut [Vec3], torque: &mut [Vec3], bound: &mut [f64]) {
        let n = self.nlocal;
        f.copy_from_slice(&self.f[..n]);
        torque.copy_from_slice(&self.torque[..n]);
        if !bound.is_empty() {
            bound.copy_from_slice(&self.bound[..n]);
        }
    }
}

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Boundary;

    fn domain(periodic: [bool; 3]) -> Domain {
        let b = |p: bool| if p { [Boundary::Periodic; 2] } else { [Boundary::Fixed; 2] };
        Domain { lo: [0.0; 3], hi: [1.0; 3], lo_initial: [0.0; 3], hi_initial: [1.0; 3], boundary: periodic.map(b), ntypes: 1 }
    }

    fn particles(x: &[Vec3]) -> Particles {
        let mut p = Particles::default();
        for (k, &x) in x.iter().enumerate() {
            p.push(k as u32 + 1, 1, x, 0.05, 1.0, 1.0);
        }
        p
    }

    #[test]
    fn images_fill_sides_and_corners() {
        // Cutoff 0.2 (R 0.05, skin 0.1): slabs of 0.15 + R from each side.
        let d = domain([true, true, false]);
        let p = particles(&[[0.1, 0.5, 0.5], [0.95, 0.05, 0.5], [0.5, 0.5, 0.5]]);
        let im = Images::build(&d, &p, 0.2, 0.1).unwrap();
        // x: 0 → +1, 1 → −1; y: 1 and its x-image → +1.
        assert_eq!(im.owner, vec![0, 1, 1, 1]);
        assert_eq!(im.shift, vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 1.0, 0.0]]);
        assert_eq!(im.x[3 + 3], [0.95 - 1.0, 0.05 + 1.0, 0.5]);
        assert_eq!(im.id, vec![1, 2, 3, 1, 2, 2, 2]);
    }

    #[test]
    fn a_contact_across_a_side_is_listed_at_both_particles_and_images_forces_are_dropped() {
        let d = domain([true, false, false]);
        let p = particles(&[[0.02, 0.5, 0.5], [0.97, 0.5, 0.5]]);
        let mut im = Images::build(&d, &p, 0.2, 0.1).unwrap();
        // Images: 0 at 1.02 (index 2), 1 at −0.03 (index 3).
        assert_eq!(im.owner, vec![0, 1]);
        assert!(im.keeps(0, 3) && im.keeps(1, 2) && !im.keeps(2, 3));
        assert_eq!((im.particle(2), im.particle(3), im.particle(1)), (0, 1, 1));
        im.begin_forces(&[[1.0; 3], [0.0; 3]], &[[0.0; 3]; 2], &[]);
        im.f[1] = [3.0, 0.0, 0.0];
        im.f[3] = [-2.0, 0.0, 0.0];
        let (mut f, mut t) = (vec![[0.0; 3]; 2], vec![[0.0; 3]; 2]);
        im.end_forces(&mut f, &mut t, &mut []);
        assert_eq!(f, vec![[1.0; 3], [3.0, 0.0, 0.0]]);
    }

    #[test]
    fn a_box_shorter_than_the_cutoff_is_refused() {
        let d = domain([false, false, true]);
        let err = Images::build(&d, &particles(&[[0.5; 3]]), 1.5, 0.1).unwrap_err();
        assert!(err.contains("along z") && err.contains("neighbour cutoff"), "{err}");
    }

    #[test]
    fn wrapping_counts_image_flags() {
        let d = domain([true, false, true]);
        let mut x = vec![[-0.25, 0.5, 1.0], [0.5, 1.5, 0.5]];
        let mut img = vec![[0; 3]; 2];
        d.pbc(&mut x, &mut img);
        assert_eq!(x, vec![[0.75, 0.5, 0.0], [0.5, 1.5, 0.5]]);
        assert_eq!(img, vec![[-1, 0, 1], [0, 0, 0]]);
    }
}
