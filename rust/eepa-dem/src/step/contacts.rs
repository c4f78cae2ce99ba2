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
    /// Listed pairs (indices, i < j), sorted by i (see [`rebuild`](Self::rebuild)).
    pub pairs: Vec<[u32; 2]>,
    /// Indices from here on are periodic images (`scene::periodic`), not particles.
    pub nlocal: usize,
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
    /// Scratch of the force loop's parallel blocks: each overlapping pair's output (and
    /// rolling-bound shares), added to the particles in list order afterwards.
    pub outputs: Vec<PairOutput>,
    pub output_bounds: Vec<[f64; 2]>,
    /// For particle p, `incidence[incidence_start[p]..incidence_start[p+1]]` lists its pairs in
    /// ascending order, as `2·k` (p is i of pair k) or `2·k + 1` (p is j).
    pub incidence_start: Vec<u32>,
    pub incidence: Vec<u32>,
}

/// A run of consecutive listed pairs that the force loop evaluates on its own.
#[derive(Clone, Debug, Default)]
pub struct Block {
    /// Its pairs, `pairs[range]` of the list.
    pub pairs: std::ops::Range<usize>,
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
        out.push(Block { pairs: range, hits: Vec::new() });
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

    /// Replace the pair list by `pairs` (i < j, sorted by i, each i's partners in the order
    /// their forces are summed: `neighbour::Stencil::order_partners`; the first `nlocal`
    /// indices are particles, the rest periodic images), carrying the history of pairs that
    /// were touched and touch now, as LIGGGHTS' contact history fix does:
    ///
    /// - the old list leaves each particle a partner list (FixContactHistory::pre_exchange):
    ///   a touched pair (a, b) gives a the entry (ID of b, history) and, when b is a particle
    ///   and not an image, b the entry (ID of a, history with the doubles marked in `flip`
    ///   negated);
    /// - a new pair (i, j) that touches (`touching(i, j)`) takes the entry of i's list that
    ///   names the ID of j.
    ///
    /// `ids` are the IDs by index now, `old_ids` those at the old build. A list entry names
    /// its partner by the ID the partner had then; it belongs to the particle that holds it,
    /// which `holders` names by its ID now where IDs have changed since (`delete_atoms`
    /// compressing them; 0: the holder is gone), so that entries with stale IDs match as
    /// LIGGGHTS matches them.
    #[allow(clippy::too_many_arguments)]
    pub fn rebuild(
        &mut self,
        pairs: Vec<[u32; 2]>,
        ids: &[u32],
        nlocal: usize,
        old_ids: &[u32],
        holders: Option<&[u32]>,
        nparticles: usize,
        flip: &[bool],
        touching: impl Fn(usize, usize) -> bool,
    ) {
        let stride = self.stride;
        // The partner lists: (holder ID, partner ID) → old pair, and whether the holder was
        // its j. An entry a pair leaves its own i comes before a mirrored one of the same key
        // (a restart lists a pair across a periodic side from both particles).
        let mut old: Vec<(u64, bool, usize)> = Vec::new();
        if stride > 0 {
            let holder = |q: usize| holders.map_or(old_ids.get(q).copied(), |h| h.get(q).copied()).filter(|&t| t != 0);
            for (k, pair) in self.pairs.iter().enumerate() {
                if !self.touched[k] {
                    continue;
                }
                let (a, b) = (pair[0] as usize, pair[1] as usize);
                let (Some(&ta), Some(&tb)) = (old_ids.get(a), old_ids.get(b)) else { continue };
                if let Some(h) = holder(a) {
                    old.push((key(h, tb), false, k));
                }
                if b < self.nlocal {
                    if let Some(h) = holder(b) {
                        old.push((key(h, ta), true, k));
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
                let want = key(ids[i], ids[j]);
                let first = old.partition_point(|&(kk, _, _)| kk < want);
                if let Some(&(kk, mirrored, from)) = old.get(first) {
                    if kk != want {
                        continue;
                    }
                    let h = &mut history[k * stride..(k + 1) * stride];
                    h.copy_from_slice(&self.history[from * stride..(from + 1) * stride]);
                    if mirrored {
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
        self.nlocal = nlocal;
        self.history = history;
        self.touched = touched;
        self.incidence_start = start;
        self.incidence = incidence;
    }

    /// Restore a list written by a restart: `pairs` (particle indices, each pair in the
    /// orientation it had; a pair across a periodic side appears once from each particle),
    /// their history (`stride` doubles each) and contact flags. The list serves the next
    /// build, which carries the histories over by particle ID.
    pub fn restore(&mut self, stride: usize, pairs: Vec<[u32; 2]>, history: Vec<f64>, touched: Vec<bool>, nparticles: usize) -> Result<(), String> {
        if history.len() != pairs.len() * stride || touched.len() != pairs.len() {
            return Err("the restart file's contact history does not match its pair list".into());
        }
        if pairs.iter().any(|p| p[0] == p[1] || p[0] as usize >= nparticles || p[1] as usize >= nparticles) {
            return Err("the restart file's pair list is not a list of particle pairs".into());
        }
        *self = PairContacts::new(stride);
        self.stride = stride;
        self.rebuild(pairs, &[], nparticles, &[], None, nparticles, &[], |_, _| false);
        self.history = history;
        self.touched = touched;
        Ok(())
    }

    /// Number of pairs that overlapped in the last force evaluation.
    pub fn active_count(&self) -> usize {
        self.active.iter().filter(|&&a| a).count()
    }
}

/// A partner-list entry's key: the holder's ID, then the partner's.
fn key(holder: u32, partner: u32) -> u64 {
    ((holder as u64) << 32) | partner as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_follows_particle_ids_across_a_rebuild() {
        let mut c = PairContacts::new(2);
        c.rebuild(vec![[0, 1], [1, 2]], &[10, 11, 12], 3, &[], None, 3, &[], |_, _| true);
        c.history = vec![1.0, 2.0, 3.0, 4.0];
        c.touched = vec![true, true];
        // The particles were renumbered: 12 is now index 0, 11 index 1, 10 index 2.
        c.rebuild(vec![[0, 1], [1, 2]], &[12, 11, 10], 3, &[10, 11, 12], None, 3, &[false, true], |i, j| !(i == 0 && j == 1));
        // (12, 11) does not touch now: dropped. (11, 10) keeps pair 0's history; its
        // orientation flipped (i was 10, is 11 now): the second double changes sign.
        assert_eq!(c.history, vec![0.0, 0.0, 1.0, -2.0]);
        assert_eq!(c.touched, vec![false, true]);
        assert_eq!(c.incidence_start, vec![0, 1, 3, 4]);
        assert_eq!(c.incidence, vec![0, 1, 2, 3]);
    }

    #[test]
    fn a_pair_across_a_periodic_side_keeps_the_history_of_the_side_of_its_new_i() {
        // Particles 0 (ID 1) and 1 (ID 2); images 2 (of 0) and 3 (of 1). The pair was listed
        // at each particle, against the other's image, each with its own history.
        let old = |c: &mut PairContacts| {
            c.rebuild(vec![[0, 3], [1, 2]], &[1, 2, 1, 2], 2, &[], None, 4, &[], |_, _| true);
            c.history = vec![1.0, 2.0, 3.0, 4.0];
            c.touched = vec![true, true];
        };
        let mut c = PairContacts::new(2);
        old(&mut c);
        // Now inside the box as (ID 1, ID 2): ID 1's own history, nothing mirrored.
        c.rebuild(vec![[0, 1]], &[1, 2], 2, &[1, 2, 1, 2], None, 2, &[false, true], |_, _| true);
        assert_eq!(c.history, vec![1.0, 2.0]);
        let mut c = PairContacts::new(2);
        old(&mut c);
        // As (ID 2, ID 1): ID 2's own.
        c.rebuild(vec![[0, 1]], &[2, 1], 2, &[1, 2, 1, 2], None, 2, &[false, true], |_, _| true);
        assert_eq!(c.history, vec![3.0, 4.0]);
    }

    #[test]
    fn renumbered_ids_match_stale_partner_entries_as_liggghts_does() {
        // IDs 1, 2, 3; (2, 3) touch. delete_atoms removes ID 1 and compresses: 2 → 1, 3 → 2.
        let mut c = PairContacts::new(2);
        c.rebuild(vec![[1, 2]], &[1, 2, 3], 3, &[], None, 3, &[], |_, _| true);
        c.history = vec![1.0, 2.0];
        c.touched = vec![true];
        // Holder ID 1 (was 2) names partner 3; holder 2 (was 3) names partner 2. The same
        // pair, now (1, 2), finds nothing; a new ID 3 touching ID 1 finds ID 1's entry.
        c.rebuild(vec![[0, 1], [0, 2]], &[1, 2, 3], 3, &[1, 2, 3], Some(&[0, 1, 2]), 3, &[false, true], |_, _| true);
        assert_eq!(c.history, vec![0.0, 0.0, 1.0, 2.0]);
        assert_eq!(c.touched, vec![false, true]);
    }
}
