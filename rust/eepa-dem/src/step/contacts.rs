//! Persistent particle–particle contact history, stored contiguously beside the neighbour pair
//! list (`stride` doubles per listed pair), and carried over neighbour rebuilds by particle ID.
//!
//! LIGGGHTS 3.8 semantics, kept on purpose: a listed pair's history lives from its first touch
//! until the next rebuild, even if the spheres separate in between (LIGGGHTS calls no
//! `surfacesClose` with the default contact distance), and a rebuild keeps it only for pairs
//! that touch at that moment (neigh_gran.cpp). Everything else starts from zeros.

use eepa_law::Vec3;

/// Target size of a block of the pair list (see `step::force::pair_forces`): large enough that
/// a block pays for its buffers, small enough for two cores to share a 2,500-sphere packing.
pub const BLOCK_PAIRS: usize = 1024;

/// Per-pair constants cached at a neighbour build (`ContactKernel::pair_constants`).
pub use eepa_law::PairConstants;

/// What one overlapping pair produces: the force on i and both torques.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairOutput {
    /// Force on i, N (j receives −force).
    pub force: Vec3,
    /// Torque on i, N m.
    pub torque_i: Vec3,
    /// Torque on j, N m.
    pub torque_j: Vec3,
}

#[derive(Clone, Debug, Default)]
pub struct PairContacts {
    /// History doubles per pair.
    pub stride: usize,
    /// Listed pairs (particle indices, i < j), sorted.
    pub pairs: Vec<[u32; 2]>,
    /// Per-pair constants cached at the build (m*, a law-specific value, R*).
    pub constants: Vec<PairConstants>,
    /// History of pair k at k·stride .. (k+1)·stride.
    pub history: Vec<f64>,
    /// LIGGGHTS' contact flag: the pair touched since the last rebuild, its history is live.
    pub touched: Vec<bool>,
    /// The pair overlapped in the last force evaluation.
    pub active: Vec<bool>,
    /// The pair list cut into blocks for the force loop (see `force::pair_forces`).
    pub blocks: Vec<Block>,
    /// For particle p, `incidence[incidence_start[p]..incidence_start[p+1]]` lists its pairs in
    /// ascending order, as `2·k` (p is i of pair k) or `2·k + 1` (p is j).
    pub incidence_start: Vec<u32>,
    pub incidence: Vec<u32>,
}

/// A run of consecutive listed pairs that the force loop sums on its own.
#[derive(Clone, Debug, Default)]
pub struct Block {
    /// Its pairs, `pairs[range]` of the list.
    pub pairs: std::ops::Range<usize>,
    /// The particle indices its pairs touch lie in this range.
    pub touches: std::ops::Range<usize>,
    /// Force and torque sums by particle index, valid over `touches` (unused by block 0,
    /// which sums straight into the particles' arrays).
    pub force: Vec<Vec3>,
    pub torque: Vec<Vec3>,
    /// Rolling-bound sums by particle index (implicit rolling models only), as `force`.
    pub bound: Vec<f64>,
    /// Scratch: the block's overlapping pairs in the current evaluation.
    pub hits: Vec<u32>,
}

/// The blocks of a sorted pair list: ⌈len / target⌉ blocks of (nearly) equal length, a
/// function of the list alone, never of the thread count.
pub fn blocks(pairs: &[[u32; 2]], target: usize) -> Vec<Block> {
    let count = pairs.len().div_ceil(target.max(1)).max(1);
    let mut out = Vec::with_capacity(count);
    let mut start = 0;
    for b in 0..count {
        let end = pairs.len() * (b + 1) / count;
        let range = start..end;
        let slice = &pairs[range.clone()];
        let first = slice.first().map_or(0, |p| p[0] as usize);
        let last = slice.iter().map(|p| p[1] as usize).max().map_or(first, |m| m + 1);
        out.push(Block { pairs: range, touches: first..last, force: Vec::new(), torque: Vec::new(), bound: Vec::new(), hits: Vec::new() });
        start = end;
    }
    out
}

impl PairContacts {
    /// A store of `stride` history doubles per pair (at least 1, so chunking never sees 0).
    pub fn new(stride: usize) -> Self {
        PairContacts { stride: stride.max(1), ..Default::default() }
    }

    /// Drop every history (a new pair style).
    pub fn clear(&mut self, stride: usize) {
        *self = PairContacts::new(stride);
    }

    /// Replace the pair list by `pairs` (sorted, i < j), carrying the history of pairs that
    /// were touched and touch now, matched by particle IDs. `touching(i, j)` tells whether the
    /// spheres overlap now; `ids` are the particle IDs by index; `old_ids` the IDs at the
    /// time the old list was built. When a pair's orientation flipped (its i is the old j,
    /// after particles were reordered), the history doubles marked in `flip` change sign, as
    /// LIGGGHTS' contact history does (FixContactHistory stores j's copy negated).
    pub fn rebuild(
        &mut self,
        pairs: Vec<[u32; 2]>,
        ids: &[u32],
        old_ids: &[u32],
        nparticles: usize,
        flip: &[bool],
        touching: impl Fn(usize, usize) -> bool,
    ) {
        let stride = self.stride;
        // Live histories of the old list, keyed by the ID pair (low, high), with the old i's ID.
        let mut old: Vec<(u64, usize, u32)> = Vec::new();
        if stride > 0 {
            for (k, pair) in self.pairs.iter().enumerate() {
                if self.touched[k] {
                    if let (Some(&a), Some(&b)) = (old_ids.get(pair[0] as usize), old_ids.get(pair[1] as usize)) {
                        old.push((key(a, b), k, a));
                    }
                }
            }
            old.sort_unstable();
        }
        let mut history = vec![0.0; pairs.len() * stride];
        let mut touched = vec![false; pairs.len()];
        if !old.is_empty() {
            for (k, pair) in pairs.iter().enumerate() {
                let (i, j) = (pair[0] as usize, pair[1] as usize);
                if !touching(i, j) {
                    continue;
                }
                if let Ok(pos) = old.binary_search_by_key(&key(ids[i], ids[j]), |&(kk, _, _)| kk) {
                    let (_, from, old_i) = old[pos];
                    let h = &mut history[k * stride..(k + 1) * stride];
                    h.copy_from_slice(&self.history[from * stride..(from + 1) * stride]);
                    if old_i != ids[i] {
                        for (v, &f) in h.iter_mut().zip(flip) {
                            if f {
                                *v = -*v;
                            }
                        }
                    }
                    touched[k] = true;
                }
            }
        }
        // Incidence lists, counting sort by particle, pair order preserved.
        let mut start = vec![0u32; nparticles + 1];
        for pair in &pairs {
            start[pair[0] as usize + 1] += 1;
            start[pair[1] as usize + 1] += 1;
        }
        for p in 0..nparticles {
            start[p + 1] += start[p];
        }
        let mut fill = start.clone();
        let mut incidence = vec![0u32; 2 * pairs.len()];
        for (k, pair) in pairs.iter().enumerate() {
            for (role, &p) in pair.iter().enumerate() {
                incidence[fill[p as usize] as usize] = (2 * k + role) as u32;
                fill[p as usize] += 1;
            }
        }
        self.active = vec![false; pairs.len()];
        self.blocks = blocks(&pairs, BLOCK_PAIRS);
        self.constants.clear();
        self.pairs = pairs;
        self.history = history;
        self.touched = touched;
        self.incidence_start = start;
        self.incidence = incidence;
    }

    /// Restore a list written by a restart: `pairs` (indices, sorted, i < j), their history
    /// (`stride` doubles each) and contact flags; the incidence lists are rebuilt.
    pub fn restore(&mut self, stride: usize, pairs: Vec<[u32; 2]>, history: Vec<f64>, touched: Vec<bool>, nparticles: usize) -> Result<(), String> {
        if history.len() != pairs.len() * stride || touched.len() != pairs.len() {
            return Err("the restart file's contact history does not match its pair list".into());
        }
        if pairs.iter().any(|p| p[0] >= p[1] || p[1] as usize >= nparticles) || pairs.windows(2).any(|w| w[0] >= w[1]) {
            return Err("the restart file's pair list is not a sorted list of particle pairs".into());
        }
        *self = PairContacts::new(stride);
        self.stride = stride;
        self.rebuild(pairs, &[], &[], nparticles, &[], |_, _| false);
        self.history = history;
        self.touched = touched;
        Ok(())
    }

    /// Number of pairs that overlapped in the last force evaluation.
    pub fn active_count(&self) -> usize {
        self.active.iter().filter(|&&a| a).count()
    }
}

fn key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_follows_particle_ids_across_a_rebuild() {
        let mut c = PairContacts::new(2);
        c.rebuild(vec![[0, 1], [1, 2]], &[10, 11, 12], &[], 3, &[], |_, _| true);
        c.history = vec![1.0, 2.0, 3.0, 4.0];
        c.touched = vec![true, true];
        // The particles were renumbered: 12 is now index 0, 11 index 1, 10 index 2.
        c.rebuild(vec![[0, 1], [1, 2]], &[12, 11, 10], &[10, 11, 12], 3, &[false, true], |i, j| !(i == 0 && j == 1));
        // (12, 11) does not touch now: dropped. (11, 10) keeps pair 0's history; its
        // orientation flipped (i was 10, is 11 now): the second double changes sign.
        assert_eq!(c.history, vec![0.0, 0.0, 1.0, -2.0]);
        assert_eq!(c.touched, vec![false, true]);
        assert_eq!(c.incidence_start, vec![0, 1, 3, 4]);
        assert_eq!(c.incidence, vec![0, 1, 2, 3]);
    }
}
