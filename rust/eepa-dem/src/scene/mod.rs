//! The scene: everything a deck sets up and a run advances — the box, regions, particles,
//! properties, the pair style, meshes — as plain data. Fixes that act on it each step live in
//! [`fixes`]; the stages of a step live in `crate::step`.

pub mod fixes;
pub mod materials;
pub mod mesh;
pub mod parse;
pub mod particles;
pub mod properties;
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
}

impl Boundary {
    fn parse(c: char) -> Result<Boundary, String> {
        match c {
            'f' => Ok(Boundary::Fixed),
            's' => Ok(Boundary::Shrink),
            'm' => Ok(Boundary::ShrinkMin),
            'p' => Err("periodic boundaries ('p') are not supported".into()),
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
        }
        Ok(out)
    }
}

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
    /// Whether `p` lies inside the box (boundary included).
    pub fn contains(&self, p: Vec3) -> bool {
        (0..3).all(|d| p[d] >= self.lo[d] && p[d] <= self.hi[d])
    }

    /// Shrink-wrap the `s`/`m` sides to the particles; returns the indices beyond a fixed side.
    pub fn reset(&mut self, x: &[Vec3]) -> Vec<usize> {
        for d in 0..3 {
            if self.boundary[d].iter().all(|&b| b == Boundary::Fixed) || x.is_empty() {
                continue;
            }
            let lo = x.iter().map(|p| p[d]).fold(f64::INFINITY, f64::min);
            let hi = x.iter().map(|p| p[d]).fold(f64::NEG_INFINITY, f64::max);
            match self.boundary[d][0] {
                Boundary::Fixed => {}
                Boundary::Shrink => self.lo[d] = lo,
                Boundary::ShrinkMin => self.lo[d] = lo.min(self.lo_initial[d]),
            }
            match self.boundary[d][1] {
                Boundary::Fixed => {}
                Boundary::Shrink => self.hi[d] = hi,
                Boundary::ShrinkMin => self.hi[d] = hi.max(self.hi_initial[d]),
            }
        }
        (0..x.len()).filter(|&i| !self.contains(x[i])).collect()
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
