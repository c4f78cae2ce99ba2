//! The scene: everything a deck sets up and a run advances — the box, regions, particles,
//! properties, the pair style, meshes — as plain data. It imports nothing of the layers that
//! act on it: the fixes and the stages of a step are `crate::step`.

pub mod materials;
pub mod mesh;
pub mod parse;
pub mod particles;
pub mod periodic;
pub mod properties;
pub mod random;
pub mod region;
pub mod walls;

use eepa_law::Vec3;

use materials::GranSpec;
use mesh::Mesh;
use particles::Particles;
use properties::Properties;
use region::Region;

/// One side of one dimension of the box (`boundary`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// `f`: fixed; particles beyond it are lost.
    Fixed,
    /// `s`: shrink-wrapped to the particles.
    Shrink,
    /// `m`: shrink-wrapped, but never inside the initial bound.
    ShrinkMin,
    /// `p`: periodic; a particle leaving one side enters at the other (`scene::periodic`).
    Periodic,
}

impl Boundary {
    fn parse(c: char) -> Result<Boundary, String> {
        match c {
            'f' => Ok(Boundary::Fixed),
            's' => Ok(Boundary::Shrink),
            'm' => Ok(Boundary::ShrinkMin),
            'p' => Ok(Boundary::Periodic),
            other => Err(format!("boundary style '{other}' is not one of f, s, m")),
        }
    }

    /// Parse the three words of `boundary x y z` (each one letter, or two for lo/hi).
    pub fn parse_all(args: &[String]) -> Result<[[Boundary; 2]; 3], String> {
        if args.len() != 3 {
            return Err(format!("expected 3 boundary styles (x y z), got {}", args.len()));
        }
        let mut out = [[Boundary::Fixed; 2]; 3];
        for (d, word) in args.iter().enumerate() {
            let chars: Vec<char> = word.chars().collect();
            out[d] = match chars.as_slice() {
                [c] => [Boundary::parse(*c)?, Boundary::parse(*c)?],
                [lo, hi] => [Boundary::parse(*lo)?, Boundary::parse(*hi)?],
                _ => return Err(format!("boundary style '{word}' must be one or two letters")),
            };
            if (out[d][0] == Boundary::Periodic) != (out[d][1] == Boundary::Periodic) {
                return Err(format!("boundary style '{word}': both sides of a periodic boundary must be periodic"));
            }
        }
        Ok(out)
    }
}

/// Domain.cpp's SMALL: shrink-wrapped sides stand this fraction of the box beyond the atoms.
const SMALL: f64 = 1e-4;

/// The simulation box.
#[derive(Clone, Debug)]
pub struct Domain {
    /// Current bounds, m.
    pub lo: Vec3,
    pub hi: Vec3,
    /// Bounds as created (the minimum of `m` boundaries), m.
    pub lo_initial: Vec3,
    pub hi_initial: Vec3,
    pub boundary: [[Boundary; 2]; 3],
    /// Number of atom types (`create_box N`).
    pub ntypes: usize,
}

impl Domain {
    /// Which dimensions are periodic.
    pub fn periodic(&self) -> [bool; 3] {
        [0, 1, 2].map(|d| self.boundary[d][0] == Boundary::Periodic)
    }

    /// Whether any dimension is periodic.
    pub fn any_periodic(&self) -> bool {
        self.periodic().iter().any(|&p| p)
    }

    /// Domain::pbc: put every particle outside a periodic dimension's [lo, hi) back in by one
    /// box length, counting the crossing in its image flag (LAMMPS wraps only at neighbour
    /// builds; in between a particle may stand a little outside).
    pub fn pbc(&self, x: &mut [Vec3], image: &mut [[i32; 3]]) {
        for d in (0..3).filter(|&d| self.periodic()[d]) {
            let period = self.hi[d] - self.lo[d];
            for (p, img) in x.iter_mut().zip(image.iter_mut()) {
                if p[d] < self.lo[d] {
                    p[d] += period;
                    img[d] -= 1;
                }
                if p[d] >= self.hi[d] {
                    p[d] -= period;
                    p[d] = p[d].max(self.lo[d]);
                    img[d] += 1;
                }
            }
        }
    }

    /// Domain::remap: a position put into the box along periodic dimensions by as many box
    /// lengths as it takes, counted in its image flags (read_data).
    pub fn remap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        for d in (0..3).filter(|&d| self.periodic()[d]) {
            let period = self.hi[d] - self.lo[d];
            while x[d] < self.lo[d] {
                x[d] += period;
                image[d] -= 1;
            }
            while x[d] >= self.hi[d] {
                x[d] -= period;
                image[d] += 1;
            }
            x[d] = x[d].max(self.lo[d]);
        }
    }

    /// Whether `p` lies inside the box: lo ≤ p < hi, LAMMPS' test of who owns an atom.
    pub fn contains(&self, p: Vec3) -> bool {
        (0..3).all(|d| p[d] >= self.lo[d] && p[d] < self.hi[d])
    }

    /// Comm::exchange on one process: dimension by dimension, each atom outside [lo, hi) is
    /// dropped and the last atom moves into its place. Returns the new → old index map, or
    /// `None` when no atom left the box.
    pub fn exchange_order(&self, x: &[Vec3]) -> Option<Vec<usize>> {
        if x.iter().all(|&p| self.contains(p)) {
            return None;
        }
        let mut order: Vec<usize> = (0..x.len()).collect();
        for d in 0..3 {
            particles::remove_filling_from_end(&mut order, |k| x[k][d] < self.lo[d] || x[k][d] >= self.hi[d]);
        }
        Some(order)
    }

    /// Shrink-wrap the `s`/`m` sides to the particles and the mesh nodes (Domain::reset_box
    /// with FixMesh::box_extent), one ten-thousandth of the box as created beyond them
    /// (Domain::small); an `m` side stays at least where it was created.
    pub fn reset(&mut self, x: &[Vec3], meshes: &[mesh::Mesh]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in x.iter().chain(meshes.iter().flat_map(|m| m.tris.iter().flat_map(|t| t.node.iter()))) {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        for d in 0..3 {
            if self.boundary[d].iter().all(|&b| matches!(b, Boundary::Fixed | Boundary::Periodic)) || lo[d] > hi[d] {
                continue;
            }
            let small = SMALL * (self.hi_initial[d] - self.lo_initial[d]);
            match self.boundary[d][0] {
                Boundary::Fixed | Boundary::Periodic => {}
                Boundary::Shrink => self.lo[d] = lo[d] - small,
                Boundary::ShrinkMin => self.lo[d] = (lo[d] - small).min(self.lo_initial[d]),
            }
            match self.boundary[d][1] {
                Boundary::Fixed | Boundary::Periodic => {}
                Boundary::Shrink => self.hi[d] = hi[d] + small,
                Boundary::ShrinkMin => self.hi[d] = (hi[d] + small).max(self.hi_initial[d]),
            }
        }
    }

    /// Whether any side shrink-wraps (the box changes: LIGGGHTS' box_change).
    pub fn shrink_wrapped(&self) -> bool {
        self.boundary.iter().flatten().any(|&b| matches!(b, Boundary::Shrink | Boundary::ShrinkMin))
    }
}

/// Everything the deck has built.
#[derive(Debug, Default)]
pub struct Scene {
    pub domain: Option<Domain>,
    /// `boundary`, kept until `create_box`.
    pub boundary: Option<[[Boundary; 2]; 3]>,
    pub regions: Vec<Region>,
    pub particles: Particles,
    pub properties: Properties,
    /// `pair_style gran ...` as parsed.
    pub pair_style: Option<GranSpec>,
    /// `pair_coeff * *` given.
    pub pair_coeff: bool,
    /// Triangle meshes of `fix mesh/surface[/stress]`, by fix ID.
    pub meshes: Vec<Mesh>,
    /// `hard_particles yes`.
    pub hard_particles: bool,
    /// The particles with their periodic images, from the last neighbour build (None
    /// without periodic sides).
    pub images: Option<periodic::Images>,
}

impl Scene {
    pub fn region(&self, id: &str) -> Result<&Region, String> {
        self.regions.iter().find(|r| r.id == id).ok_or_else(|| format!("region '{id}' does not exist"))
    }

    pub fn domain(&self) -> Result<&Domain, String> {
        self.domain.as_ref().ok_or_else(|| "the simulation box is not defined yet (create_box)".to_string())
    }

    pub fn mesh_index(&self, fix_id: &str) -> Option<usize> {
        self.meshes.iter().position(|m| m.fix_id == fix_id)
    }

    /// The next free atom ID.
    pub fn next_id(&self) -> u32 {
        self.particles.max_id() + 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exchange_drops_atoms_outside_and_fills_the_hole_with_the_last() {
        let d = Domain { lo: [0.0; 3], hi: [1.0; 3], lo_initial: [0.0; 3], hi_initial: [1.0; 3], boundary: [[Boundary::Fixed; 2]; 3], ntypes: 1 };
        let x = [[0.5; 3], [1.5, 0.5, 0.5], [0.2; 3], [0.5, 0.5, 1.0], [0.7; 3]];
        // Dimension x: atom 1 leaves, atom 4 takes its place; dimension z: atom 3 (z = hi
        // exactly: outside, as in LAMMPS) leaves, the last one (2) takes its place.
        assert_eq!(d.exchange_order(&x), Some(vec![0, 4, 2]));
        assert_eq!(d.exchange_order(&x[..1]), None);
    }
}
