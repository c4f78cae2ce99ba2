//! eepa-dem's restart files (`write_restart FILE`, `read_restart FILE`): a versioned binary
//! format, every number stored as its bits, so a deck resumed from a restart runs bit for bit
//! like one that did not stop.
//!
//! Layout (little-endian): the magic line `EEPA-DEM RESTART\n`, a format version (u32), the
//! payload's length (u64) and its CRC-32 (u32, IEEE, as zlib computes it), then the payload: the
//! step and time (step, time origin, its step, dt), the atom sort settings and schedule,
//! the box (bounds, initial bounds,
//! boundary styles, number of atom types), the groups, every particle quantity (IDs, types,
//! masks, positions, velocities, spins, forces, torques, radii, densities, masses), the
//! particle–particle contact list with every contact's history and contact flag (pairs by
//! particle ID), and the state of each fix that keeps one, by fix ID and style: meshes
//! (current node positions, reference point, force totals), wall contact histories (primitive
//! walls per particle, mesh walls per particle and triangle), insertion fixes (random streams,
//! counts, schedule).
//!
//! What a restart does not keep, as in LIGGGHTS: the deck's settings (`neighbor`,
//! `neigh_modify`, `timestep` — dt is kept for the time, the deck sets it again —,
//! `hard_particles`, `communicate`), regions, materials, the pair style, computes, dumps,
//! thermo settings and variables. The deck re-creates its fixes after `read_restart`; a fix
//! created with the same ID and style as one in the file takes that fix's state (LIGGGHTS'
//! `Modify::add_fix` calling `Fix::restart`), which is how a mesh comes back where the run
//! left it and a wall keeps its contacts' shear history. States not claimed before the next
//! run's set-up are dropped (LIGGGHTS' `restart_deallocate`). The contact history of particle
//! pairs is kept with the particles and used by the next `pair_style gran` whose history has
//! the same layout.

use crate::scene::particles::Particles;
use crate::scene::{Boundary, Domain};
use crate::codec::{Reader, Writer};

const MAGIC: &[u8] = b"EEPA-DEM RESTART\n";
/// Bumped whenever the layout changes; files of another version are refused with a clear
/// message. Version 2 added the payload's length and checksum (version 1 had neither),
/// version 3 the particles' image flags (periodic boundaries).
pub const VERSION: u32 = 3;
/// Magic, version, payload length, CRC-32.
const HEADER_LEN: usize = MAGIC.len() + 4 + 8 + 4;

/// The file's bytes for `payload`: the header, whose length and CRC-32 let a reader refuse a
/// truncated or damaged file before it decodes anything, then the payload.
pub fn seal(payload: &[u8]) -> Vec<u8> {
    let mut w = Writer::default();
    w.bytes.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.u64(payload.len() as u64);
    w.u32(crc32fast::hash(payload));
    w.bytes.extend_from_slice(payload);
    w.bytes
}

/// The payload of the restart file `path` whose bytes are `bytes`, once its magic, version,
/// length and checksum agree. Each refusal names the file and says which of them failed.
pub fn unseal<'a>(bytes: &'a [u8], path: &str) -> Result<&'a [u8], String> {
    if !bytes.starts_with(MAGIC) {
        return Err(format!("{path} is not an eepa-dem restart file (LIGGGHTS' binary restart files are not readable; use write_data/read_data to exchange packings)"));
    }
    let mut r = Reader::new(&bytes[MAGIC.len()..], &format!("restart file {path}"));
    let version = r.u32()?;
    if version == 1 {
        return Err(format!("{path} has restart format version 1, written before restart files carried a checksum; this eepa-dem reads only version {VERSION}: write the restart again"));
    }
    if version != VERSION {
        return Err(format!("{path} has restart format version {version}, this eepa-dem reads version {VERSION}"));
    }
    let (length, stored) = (r.u64()?, r.u32()?);
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != length {
        let how = if (payload.len() as u64) < length { "truncated" } else { "corrupt" };
        return Err(format!("restart file {path} is {how}: its header says {} bytes, the file has {}", (HEADER_LEN as u64).saturating_add(length), bytes.len()));
    }
    let computed = crc32fast::hash(payload);
    if computed != stored {
        return Err(format!("restart file {path} is corrupt: its checksum fails (CRC-32 {computed:08x}, the header says {stored:08x})"));
    }
    Ok(payload)
}

/// What `write_restart` saves, borrowed from the engine.
pub struct Snapshot<'a> {
    pub step: u64,
    /// Simulated time at step `time_origin_step`, s.
    pub time_origin: f64,
    pub time_origin_step: u64,
    /// Time step, s.
    pub dt: f64,
    pub sort_every: u64,
    pub sort_binsize: f64,
    pub next_sort: u64,
    pub domain: &'a Domain,
    pub groups: &'a [String],
    pub particles: &'a Particles,
    /// History doubles per listed pair.
    pub stride: usize,
    /// The pair list by particle index at the list's last build, with `ids_at_build`.
    pub pairs: &'a [[u32; 2]],
    pub ids_at_build: &'a [u32],
    pub history: &'a [f64],
    pub touched: &'a [bool],
    /// The states of the fixes that keep one.
    pub fixes: Vec<SavedFix>,
}

/// What `read_restart` restores.
pub struct Restored {
    pub step: u64,
    pub time_origin: f64,
    pub time_origin_step: u64,
    pub dt: f64,
    pub sort_every: u64,
    pub sort_binsize: f64,
    pub next_sort: u64,
    pub domain: Domain,
    pub groups: Vec<String>,
    pub particles: Particles,
    pub stride: usize,
    /// The pair list by index into `particles`.
    pub pairs: Vec<[u32; 2]>,
    pub history: Vec<f64>,
    pub touched: Vec<bool>,
    pub fixes: Vec<SavedFix>,
}

/// A fix's state read from a restart file, waiting for the deck to re-create the fix.
#[derive(Clone, Debug)]
pub struct SavedFix {
    pub id: String,
    pub style: String,
    pub data: Vec<u8>,
}

fn boundary_code(b: Boundary) -> u8 {
    match b {
        Boundary::Fixed => 0,
        Boundary::Shrink => 1,
        Boundary::ShrinkMin => 2,
        Boundary::Periodic => 3,
    }
}

fn boundary_of(code: u8) -> Result<Boundary, String> {
    match code {
        0 => Ok(Boundary::Fixed),
        1 => Ok(Boundary::Shrink),
        2 => Ok(Boundary::ShrinkMin),
        3 => Ok(Boundary::Periodic),
        other => Err(format!("restart file is corrupt (boundary code {other})")),
    }
}

/// Write `snapshot` to `path`.
pub fn write(snapshot: &Snapshot, path: &str) -> Result<(), String> {
    let s = snapshot;
    let domain = s.domain;
    let mut w = Writer::default();
    w.u64(s.step);
    w.f64(s.time_origin);
    w.u64(s.time_origin_step);
    w.f64(s.dt);
    // LIGGGHTS keeps the sort settings in its restart header; the schedule makes a resumed
    // run sort when the uninterrupted one would.
    w.u64(s.sort_every);
    w.f64(s.sort_binsize);
    w.u64(s.next_sort);
    for v in [domain.lo, domain.hi, domain.lo_initial, domain.hi_initial] {
        w.vec3(v);
    }
    for side in domain.boundary.iter().flatten() {
        w.u8(boundary_code(*side));
    }
    w.u64(domain.ntypes as u64);
    w.u64(s.groups.len() as u64);
    for g in s.groups {
        w.str(g);
    }
    let p = s.particles;
    w.u32s(&p.id);
    w.u32s(&p.kind);
    w.u32s(&p.mask);
    for v in [&p.x, &p.v, &p.omega, &p.f, &p.torque] {
        w.vec3s(v);
    }
    for v in [&p.radius, &p.density, &p.mass] {
        w.f64s(v);
    }
    let image: Vec<u32> = p.image.iter().flatten().map(|&k| k as u32).collect();
    w.u32s(&image);
    // Contacts, by particle ID: indices may belong to the list's last build.
    let ids = s.ids_at_build;
    w.u64(s.stride as u64);
    let mut pairs = Vec::with_capacity(2 * s.pairs.len());
    for pair in s.pairs {
        match (ids.get(pair[0] as usize), ids.get(pair[1] as usize)) {
            (Some(&a), Some(&b)) => pairs.extend([a, b]),
            _ => return Err("write_restart: the contact list does not match the particles (internal error)".into()),
        }
    }
    w.u32s(&pairs);
    w.f64s(s.history);
    w.u64(s.touched.len() as u64);
    for &t in s.touched {
        w.bool(t);
    }
    w.u64(s.fixes.len() as u64);
    for fix in &s.fixes {
        w.str(&fix.id);
        w.str(&fix.style);
        w.blob(&fix.data);
    }
    // Write whole or not at all: a stopped run must not leave half a restart file.
    let tmp = format!("{path}.part");
    std::fs::write(&tmp, seal(&w.bytes)).map_err(|e| format!("Cannot open restart file {path}: {e}"))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("Cannot write restart file {path}: {e}"))
}

/// Read `path`.
pub fn read(path: &str) -> Result<Restored, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("Cannot open restart file {path}: {e}"))?;
    let mut r = Reader::new(unseal(&bytes, path)?, &format!("restart file {path}"));
    let step = r.u64()?;
    let time_origin = r.f64()?;
    let time_origin_step = r.u64()?;
    let dt = r.f64()?;
    let (sort_every, sort_binsize, next_sort) = (r.u64()?, r.f64()?, r.u64()?);
    // The box as created is kept in the file, but LIGGGHTS' read_restart takes the box it
    // reads as the new one as created (Domain::set_initial_box): it bounds the `m` sides and
    // sets the shrink-wrap margin.
    let (lo, hi, _lo_initial, _hi_initial) = (r.vec3()?, r.vec3()?, r.vec3()?, r.vec3()?);
    let mut boundary = [[Boundary::Fixed; 2]; 3];
    for side in boundary.iter_mut().flatten() {
        *side = boundary_of(r.u8()?)?;
    }
    let ntypes = r.u64()? as usize;
    let ngroups = r.u64()? as usize;
    let groups = (0..ngroups).map(|_| r.str()).collect::<Result<Vec<_>, _>>()?;
    let mut p = Particles {
        id: r.u32s()?,
        kind: r.u32s()?,
        mask: r.u32s()?,
        x: r.vec3s()?,
        v: r.vec3s()?,
        omega: r.vec3s()?,
        f: r.vec3s()?,
        torque: r.vec3s()?,
        radius: r.f64s()?,
        density: r.f64s()?,
        mass: r.f64s()?,
        image: Vec::new(),
        rolling_bound: Vec::new(),
        resized: 0,
    };
    let image = r.u32s()?;
    if image.len() % 3 == 0 {
        p.image = image.chunks_exact(3).map(|c| [c[0] as i32, c[1] as i32, c[2] as i32]).collect();
    }
    let n = p.id.len();
    if [p.kind.len(), p.mask.len(), p.x.len(), p.v.len(), p.omega.len(), p.f.len(), p.torque.len(), p.radius.len(), p.density.len(), p.mass.len(), p.image.len()]
        .iter()
        .any(|&l| l != n)
    {
        return Err(format!("restart file {path} is corrupt (particle arrays of different lengths)"));
    }
    let stride = r.u64()? as usize;
    let id_pairs = r.u32s()?;
    let history = r.f64s()?;
    let ntouched = r.u64()? as usize;
    let touched = (0..ntouched).map(|_| r.bool()).collect::<Result<Vec<_>, _>>()?;
    let index: std::collections::HashMap<u32, u32> = p.id.iter().enumerate().map(|(i, &id)| (id, i as u32)).collect();
    let mut pairs = Vec::with_capacity(id_pairs.len() / 2);
    for ab in id_pairs.chunks(2) {
        match (ab.first().and_then(|a| index.get(a)), ab.get(1).and_then(|b| index.get(b))) {
            (Some(&i), Some(&j)) => pairs.push([i, j]),
            _ => return Err(format!("restart file {path} is corrupt (a contact names a missing particle)")),
        }
    }
    let nstates = r.u64()? as usize;
    let mut states = Vec::with_capacity(nstates);
    for _ in 0..nstates {
        let id = r.str()?;
        let style = r.str()?;
        let data = r.blob()?.to_vec();
        states.push(SavedFix { id, style, data });
    }
    if !r.at_end() {
        return Err(format!("restart file {path} is corrupt (data after the end)"));
    }
    Ok(Restored {
        step,
        time_origin,
        time_origin_step,
        dt,
        sort_every,
        sort_binsize,
        next_sort,
        domain: Domain { lo, hi, lo_initial: lo, hi_initial: hi, boundary, ntypes },
        groups,
        particles: p,
        stride,
        pairs,
        history,
        touched,
        fixes: states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sealed_payload_comes_back_unchanged() {
        let payload = b"step, box, particles".to_vec();
        let file = seal(&payload);
        assert_eq!(file.len(), HEADER_LEN + payload.len());
        assert_eq!(unseal(&file, "x.restart").unwrap(), &payload[..]);
        assert_eq!(unseal(&seal(&[]), "empty.restart").unwrap(), b"");
    }

    #[test]
    fn any_flipped_byte_and_any_truncation_is_refused() {
        let payload: Vec<u8> = (0..200u32).map(|i| (i * 37 % 251) as u8).collect();
        let file = seal(&payload);
        for at in 0..file.len() {
            for bit in [0x01u8, 0x80] {
                let mut damaged = file.clone();
                damaged[at] ^= bit;
                let err = unseal(&damaged, "x.restart").expect_err(&format!("byte {at} ^ {bit:#x} went unnoticed"));
                assert!(err.contains("x.restart"), "{err}");
            }
        }
        for len in 0..file.len() {
            let err = unseal(&file[..len], "x.restart").expect_err(&format!("cut to {len} bytes went unnoticed"));
            assert!(err.contains("x.restart"), "{err}");
        }
        let n = file.len();
        let err = unseal(&file[..n - 1], "x.restart").unwrap_err();
        assert!(err.contains(&format!("is truncated: its header says {n} bytes, the file has {}", n - 1)), "{err}");
        let mut longer = file.clone();
        longer.push(0);
        let err = unseal(&longer, "x.restart").unwrap_err();
        assert!(err.contains(&format!("is corrupt: its header says {n} bytes, the file has {}", n + 1)), "{err}");
        // A damaged length field says nothing sensible; it is reported, not added up.
        let mut huge = file.clone();
        huge[MAGIC.len() + 4..MAGIC.len() + 12].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(unseal(&huge, "x.restart").unwrap_err().contains("is truncated"));
        let mut flipped = file.clone();
        flipped[HEADER_LEN + 100] ^= 0x04;
        assert!(unseal(&flipped, "x.restart").unwrap_err().contains("restart file x.restart is corrupt: its checksum fails"));
    }

    #[test]
    fn a_version_1_file_is_refused_as_written_before_checksums() {
        let mut file = MAGIC.to_vec();
        file.extend_from_slice(&1u32.to_le_bytes());
        file.extend_from_slice(&[0; 64]);
        let err = unseal(&file, "old.restart").unwrap_err();
        assert!(err.contains("old.restart has restart format version 1, written before restart files carried a checksum"), "{err}");
    }
}
