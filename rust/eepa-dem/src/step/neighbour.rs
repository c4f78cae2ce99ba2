//! Binned cell list with the deck's skin, as LIGGGHTS' `neighbor SKIN bin`: a pair (i, j) is
//! listed when |xi − xj| ≤ Ri + Rj + skin, and the list is rebuilt when any particle has moved
//! more than half the skin since the last build (`neigh_modify delay 0 every 1 check yes`).
//!
//! The list is sorted by (i, j) with i < j (particle indices), whatever the thread count.

use eepa_law::Vec3;
use rayon::prelude::*;

/// Particles per parallel task in the pair search.
const CHUNK: usize = 256;
/// Below this many particles the search runs on one thread (same result, less overhead).
const PARALLEL_MIN: usize = 2048;

/// Positions (and, while a fix changes radii, radii) at the last build, to decide the next one.
#[derive(Clone, Debug, Default)]
pub struct RebuildTrigger {
    /// Positions when the list was built, m.
    pub x_hold: Vec<Vec3>,
    /// Radii when the list was built, m; empty unless radii vary during the run.
    pub r_hold: Vec<f64>,
    /// (skin / 2)², m².
    pub trigger_sq: f64,
}

impl RebuildTrigger {
    /// Keep positions, and with `radii` the radii too (LIGGGHTS' `radvary_flag`: some fix,
    /// such as fix adapt, changes radii during the run).
    pub fn store(&mut self, x: &[Vec3], radii: Option<&[f64]>, skin: f64) {
        self.x_hold.clear();
        self.x_hold.extend_from_slice(x);
        self.r_hold.clear();
        if let Some(r) = radii {
            self.r_hold.extend_from_slice(r);
        }
        self.trigger_sq = 0.25 * skin * skin;
    }

    /// Whether any particle moved more than half the skin (LIGGGHTS' `check_distance`). With
    /// radii kept, a sphere that grew by δr may move only half the skin less δr: the test is
    /// δr² > Δ² or |δx|² > Δ² − 2 δr Δ + δr², Δ = skin / 2, in LIGGGHTS' operations.
    pub fn moved_too_far(&self, x: &[Vec3], radius: &[f64]) -> bool {
        if x.len() != self.x_hold.len() {
            return true;
        }
        if !self.r_hold.is_empty() {
            if radius.len() != self.r_hold.len() {
                return true;
            }
            let deltasq = self.trigger_sq;
            let delta = deltasq.sqrt();
            return (0..x.len()).any(|i| {
                let (a, b) = (x[i], self.x_hold[i]);
                let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                let delr = radius[i] - self.r_hold[i];
                let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let delrsq = delr * delr;
                delrsq > deltasq || rsq > deltasq - 2. * delr * delta + delrsq
            });
        }
        let far = |(a, b): (&Vec3, &Vec3)| {
            let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > self.trigger_sq
        };
        if x.len() >= 8 * PARALLEL_MIN && rayon::current_num_threads() > 1 {
            x.par_iter().zip(self.x_hold.par_iter()).any(far)
        } else {
            x.iter().zip(self.x_hold.iter()).any(far)
        }
    }
}

/// Particles sorted into cubic cells.
pub struct CellGrid {
    pub lo: Vec3,
    pub size: f64,
    pub dims: [usize; 3],
    /// start[c]..start[c+1] indexes `members` for cell c.
    pub start: Vec<u32>,
    /// Particle indices, ascending within each cell.
    pub members: Vec<u32>,
}

impl CellGrid {
    /// Cells of edge ≥ `cell` covering all of `x` (and the box `bounds` if given).
    pub fn build(x: &[Vec3], cell: f64) -> CellGrid {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in x {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        if x.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        // Enough cells to keep the search local, not so many that an outlier blows memory up.
        let mut size = if cell > 0.0 && cell.is_finite() { cell } else { 1.0 };
        let max_cells = (8 * x.len()).max(64) as f64;
        loop {
            let n: f64 = (0..3).map(|d| ((hi[d] - lo[d]) / size).floor() + 1.0).product();
            if n <= max_cells {
                break;
            }
            size *= 2.0;
        }
        let dims = [0, 1, 2].map(|d| (((hi[d] - lo[d]) / size).floor() as usize) + 1);
        let ncells = dims[0] * dims[1] * dims[2];
        let cell_of = |p: &Vec3| -> usize {
            let c = [0, 1, 2].map(|d| (((p[d] - lo[d]) / size) as usize).min(dims[d] - 1));
            (c[2] * dims[1] + c[1]) * dims[0] + c[0]
        };
        let cells: Vec<u32> = x.iter().map(|p| cell_of(p) as u32).collect();
        let mut start = vec![0u32; ncells + 1];
        for &c in &cells {
            start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; x.len()];
        for (i, &c) in cells.iter().enumerate() {
            members[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        CellGrid { lo, size, dims, start, members }
    }

    fn coords(&self, p: &Vec3) -> [usize; 3] {
        [0, 1, 2].map(|d| (((p[d] - self.lo[d]) / self.size).max(0.0) as usize).min(self.dims[d] - 1))
    }

    /// Call `visit(j)` for every particle in the cells overlapping the box [lo, hi].
    pub fn for_each_in_box(&self, lo: &Vec3, hi: &Vec3, mut visit: impl FnMut(u32)) {
        let a = self.coords(lo);
        let b = self.coords(hi);
        for cz in a[2]..=b[2] {
            for cy in a[1]..=b[1] {
                for cx in a[0]..=b[0] {
                    let cell = (cz * self.dims[1] + cy) * self.dims[0] + cx;
                    for &j in &self.members[self.start[cell] as usize..self.start[cell + 1] as usize] {
                        visit(j);
                    }
                }
            }
        }
    }

    /// Call `visit(j)` for every particle in the 27 cells around `p`.
    #[inline]
    pub fn for_each_near(&self, p: &Vec3, mut visit: impl FnMut(u32)) {
        let c = self.coords(p);
        let range = |d: usize| c[d].saturating_sub(1)..=(c[d] + 1).min(self.dims[d] - 1);
        for cz in range(2) {
            for cy in range(1) {
                for cx in range(0) {
                    let cell = (cz * self.dims[1] + cy) * self.dims[0] + cx;
                    for &j in &self.members[self.start[cell] as usize..self.start[cell + 1] as usize] {
                        visit(j);
                    }
                }
            }
        }
    }
}

/// LIGGGHTS' neighbour bins and their stencil (Neighbor::setup_bins, coord2bin,
/// bin_distance): the bin offsets a build searches. Both follow the cutoff fixed at the run's
/// set-up (cutneighmax), so once a fix has grown spheres past it, a pair within Ri + Rj +
/// skin may lie in bins the stencil does not reach. LIGGGHTS then does not list it (the
/// spheres pass through each other until the next run's set-up), and neither does the
/// mini-solver: such a deck gives LIGGGHTS' answer.
#[derive(Clone, Copy, Debug)]
pub struct Stencil {
    lo: Vec3,
    hi: Vec3,
    nbin: [i64; 3],
    size: [f64; 3],
    inv: [f64; 3],
    reach: [i64; 3],
    cutsq: f64,
}

impl Stencil {
    /// The bins of box [lo, hi] for neighbour cutoff `cutneighmax` (cutoff + skin).
    pub fn new(lo: Vec3, hi: Vec3, cutneighmax: f64) -> Stencil {
        let binsizeinv = 1.0 / (0.5 * cutneighmax);
        let mut nbin = [1i64; 3];
        let (mut size, mut inv, mut reach) = ([0.0; 3], [0.0; 3], [0i64; 3]);
        for d in 0..3 {
            let extent = hi[d] - lo[d];
            nbin[d] = ((extent * binsizeinv) as i64).max(1);
            size[d] = extent / nbin[d] as f64;
            inv[d] = 1.0 / size[d];
            reach[d] = (cutneighmax * inv[d]) as i64;
            if (reach[d] as f64) * size[d] < cutneighmax {
                reach[d] += 1;
            }
        }
        Stencil { lo, hi, nbin, size, inv, reach, cutsq: cutneighmax * cutneighmax }
    }

    fn bin(&self, x: &Vec3) -> [i64; 3] {
        [0, 1, 2].map(|d| {
            if x[d] >= self.hi[d] {
                ((x[d] - self.hi[d]) * self.inv[d]) as i64 + self.nbin[d]
            } else if x[d] >= self.lo[d] {
                (((x[d] - self.lo[d]) * self.inv[d]) as i64).min(self.nbin[d] - 1)
            } else {
                ((x[d] - self.lo[d]) * self.inv[d]) as i64 - 1
            }
        })
    }

    /// Order each particle's partners as LIGGGHTS' half list (newton off) holds them: by
    /// the bin of the partner, bins in the stencil's order (z, then y, then x), and within a
    /// bin by index (NBin::bin_atoms links each bin's atoms in ascending index, images after
    /// particles). `pairs` is sorted by (i, j); it stays sorted by i. The order is the order
    /// in which a sphere's contact forces are summed.
    pub fn order_partners(&self, pairs: &mut [[u32; 2]], x: &[Vec3]) {
        let bins: Vec<[i64; 3]> = x.iter().map(|p| self.bin(p)).collect();
        let key = |j: u32| {
            let b = bins[j as usize];
            (b[2], b[1], b[0], j)
        };
        for run in pairs.chunk_by_mut(|a, b| a[0] == b[0]) {
            if run.len() > 1 {
                run.sort_unstable_by_key(|p| key(p[1]));
            }
        }
    }

    /// Whether a build from a sphere at `a` searches the bin of `b`.
    pub fn reaches(&self, a: &Vec3, b: &Vec3) -> bool {
        let (ba, bb) = (self.bin(a), self.bin(b));
        let mut distsq = 0.0;
        for d in 0..3 {
            let k = bb[d] - ba[d];
            if k.abs() > self.reach[d] {
                return false;
            }
            let del = match k {
                0 => 0.0,
                k if k > 0 => (k - 1) as f64 * self.size[d],
                k => (k + 1) as f64 * self.size[d],
            };
            distsq += del * del;
        }
        distsq < self.cutsq
    }
}

/// All pairs i < j with |xi − xj|² ≤ (Ri + Rj + skin)², sorted by (i, j).
pub fn build_pairs(x: &[Vec3], radius: &[f64], skin: f64) -> Vec<[u32; 2]> {
    let rmax = radius.iter().copied().fold(0.0, f64::max);
    let grid = CellGrid::build(x, 2.0 * rmax + skin);
    let search = |i: usize, out: &mut Vec<[u32; 2]>, scratch: &mut Vec<u32>| {
        scratch.clear();
        let xi = x[i];
        let ri = radius[i];
        grid.for_each_near(&xi, |j| {
            let j_us = j as usize;
            if j_us <= i {
                return;
            }
            let d = [xi[0] - x[j_us][0], xi[1] - x[j_us][1], xi[2] - x[j_us][2]];
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let cut = ri + radius[j_us] + skin;
            if rsq <= cut * cut {
                scratch.push(j);
            }
        });
        scratch.sort_unstable();
        out.extend(scratch.iter().map(|&j| [i as u32, j]));
    };
    if x.len() < PARALLEL_MIN {
        let mut out = Vec::new();
        let mut scratch = Vec::new();
        for i in 0..x.len() {
            search(i, &mut out, &mut scratch);
        }
        return out;
    }
    let chunks: Vec<Vec<[u32; 2]>> = (0..x.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vec::new();
            let mut scratch = Vec::new();
            for i in c * CHUNK..((c + 1) * CHUNK).min(x.len()) {
                search(i, &mut out, &mut scratch);
            }
            out
        })
        .collect();
    chunks.concat()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(x: &[Vec3], r: &[f64], skin: f64) -> Vec<[u32; 2]> {
        let mut out = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d: f64 = (0..3).map(|k| (x[i][k] - x[j][k]).powi(2)).sum();
                let cut = r[i] + r[j] + skin;
                if d <= cut * cut {
                    out.push([i as u32, j as u32]);
                }
            }
        }
        out
    }

    #[test]
    fn cell_list_finds_the_same_pairs_as_brute_force() {
        // A small pseudo-random cloud, plus one far outlier.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut x: Vec<Vec3> = (0..3000).map(|_| [rnd() * 0.02, rnd() * 0.02, rnd() * 0.03]).collect();
        x.push([5.0, 5.0, 5.0]);
        let r: Vec<f64> = x.iter().map(|_| 5e-4 + 1e-4 * rnd()).collect();
        assert_eq!(build_pairs(&x, &r, 2e-4), brute(&x, &r, 2e-4));
    }

    #[test]
    fn trigger_is_half_the_skin() {
        let mut t = RebuildTrigger::default();
        t.store(&[[0.0; 3]], None, 1e-3);
        assert!(!t.moved_too_far(&[[0.5e-3, 0.0, 0.0]], &[1.0]));
        assert!(t.moved_too_far(&[[0.5e-3 + 1e-9, 0.0, 0.0]], &[1.0]));
    }

    #[test]
    fn a_growing_sphere_may_move_half_the_skin_less_its_growth() {
        let mut t = RebuildTrigger::default();
        t.store(&[[0.0; 3]], Some(&[1e-3]), 1e-3);
        // Grown by 0.2 mm: 0.3 mm of travel is the limit.
        assert!(!t.moved_too_far(&[[0.29e-3, 0.0, 0.0]], &[1.2e-3]));
        assert!(t.moved_too_far(&[[0.31e-3, 0.0, 0.0]], &[1.2e-3]));
        // Grown by more than half the skin: rebuild even at rest.
        assert!(t.moved_too_far(&[[0.0; 3]], &[1.6e-3]));
        // Shrinking allows more travel, as in LIGGGHTS (the test is on δr, not |δr|).
        assert!(!t.moved_too_far(&[[0.55e-3, 0.0, 0.0]], &[0.9e-3]));
    }

    #[test]
    fn the_stencil_reaches_every_bin_within_the_cutoff_and_no_further() {
        // Box 0.1 m, cutoff 0.018 m: 11 bins of 0.00909 m; offsets up to 2 bins are searched.
        let s = Stencil::new([-0.05; 3], [0.05; 3], 0.018);
        let at = |x: f64| [x, 0.0, 0.0];
        let bin = 0.1 / 11.0;
        // Two and three bins apart along x.
        assert!(s.reaches(&at(-0.05 + 0.1 * bin), &at(-0.05 + 2.9 * bin)));
        assert!(!s.reaches(&at(-0.05 + 0.9 * bin), &at(-0.05 + 3.1 * bin)));
        // Diagonal offsets (2, 2, 0) and (2, 2, 2) are at least 1.41 and 1.73 bins apart,
        // within the cutoff of 1.98 bins.
        let d = |k: f64| [-0.05 + (k + 0.5) * bin; 3];
        assert!(s.reaches(&d(0.0), &[-0.05 + 2.5 * bin, -0.05 + 2.5 * bin, -0.05 + 0.5 * bin]));
        assert!(s.reaches(&d(0.0), &d(2.0)));
        // Pairs within the cutoff are always reached, wherever they sit in their bins.
        for k in 0..200 {
            let a = [-0.05 + 0.0005 * k as f64, 0.01, -0.02];
            let b = [a[0] + 0.0179, a[1], a[2]];
            assert!(s.reaches(&a, &b) && s.reaches(&b, &a));
        }
    }
}
