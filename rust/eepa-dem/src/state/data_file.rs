//! LIGGGHTS 3.8 data files for `atom_style granular` (read_data.cpp, write_data.cpp,
//! atom_vec_sphere.cpp), so that both engines start from one packing:
//!
//! ```text
//! LAMMPS data file via write_data, version ..., timestep = 200000
//!
//! 400 atoms
//! 3 atom types
//!
//! -1.0000000000000000e-02 1.0000000000000000e-02 xlo xhi
//! ...
//!
//! Atoms
//!
//! ID TYPE DIAMETER DENSITY X Y Z [IX IY IZ]
//!
//! Velocities
//!
//! ID VX VY VZ OMEGAX OMEGAY OMEGAZ
//! ```
//!
//! Numbers are written `%-1.16e` (17 significant digits: they read back bit for bit). As in
//! LIGGGHTS the density written is mass / (4π/3 R³), the mass read is 4π/3 R³ ρ; image flags
//! are written and read (0 0 0 when absent).

use std::fmt::Write as _;

use eepa_law::Vec3;

use eepa_deck::format_e;
use crate::scene::particles::sphere_mass;
use crate::scene::Scene;

/// One line of the Atoms section, with its velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct AtomRecord {
    pub id: u32,
    pub kind: u32,
    /// m.
    pub radius: f64,
    /// kg/m³.
    pub density: f64,
    /// kg.
    pub mass: f64,
    pub x: Vec3,
    /// Image flags (periodic boundaries).
    pub image: [i32; 3],
    pub v: Vec3,
    pub omega: Vec3,
}

/// What a data file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct DataFile {
    pub lo: Vec3,
    pub hi: Vec3,
    pub ntypes: usize,
    pub atoms: Vec<AtomRecord>,
}

/// Header keywords LIGGGHTS knows but the granular solver does not use.
const UNSUPPORTED_HEADER: &[&str] = &[
    "bonds", "angles", "dihedrals", "impropers", "bond types", "angle types", "dihedral types", "improper types",
    "extra bond per atom", "ellipsoids", "lines", "xy xz yz",
];

/// Read `path`.
pub fn read(path: &str) -> Result<DataFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("Cannot open file {path}: {e}"))?;
    let lines: Vec<&str> = text.lines().collect();
    let at = |k: usize, msg: &str| format!("{path}:{}: {msg}", k + 1);
    // Header: after the title line, until the first section keyword.
    let mut natoms: Option<usize> = None;
    let mut ntypes: Option<usize> = None;
    let mut lo = [f64::NAN; 3];
    let mut hi = [f64::NAN; 3];
    let mut k = 1;
    let strip = |l: &str| -> String { l.split('#').next().unwrap_or("").trim().to_string() };
    while k < lines.len() {
        let line = strip(lines[k]);
        if line.is_empty() {
            k += 1;
            continue;
        }
        if line.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            break;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        let rest = if words.len() == 4 && ["xlo xhi", "ylo yhi", "zlo zhi"].contains(&words[2..].join(" ").as_str()) {
            words[2..].join(" ")
        } else {
            words[1..].join(" ")
        };
        let num = |w: &str| -> Result<f64, String> { w.parse::<f64>().map_err(|_| at(k, &format!("expected a number, got '{w}'"))) };
        let count = |w: &str| -> Result<usize, String> { w.parse::<usize>().map_err(|_| at(k, &format!("expected a count, got '{w}'"))) };
        match rest.as_str() {
            "atoms" => natoms = Some(count(words[0])?),
            "atom types" => ntypes = Some(count(words[0])?),
            "xlo xhi" | "ylo yhi" | "zlo zhi" if words.len() == 4 => {
                let d = (words[2].as_bytes()[0] - b'x') as usize;
                lo[d] = num(words[0])?;
                hi[d] = num(words[1])?;
            }
            r if UNSUPPORTED_HEADER.iter().any(|u| r.ends_with(u)) => {
                return Err(at(k, &format!("'{r}' is not supported by atom_style granular (no bonds, no triclinic boxes)")));
            }
            _ => return Err(at(k, &format!("unknown identifier in data file: {line}"))),
        }
        k += 1;
    }
    let natoms = natoms.unwrap_or(0);
    let ntypes = ntypes.ok_or_else(|| format!("{path}: the header does not give the number of atom types ('N atom types')"))?;
    if ntypes == 0 {
        return Err(format!("{path}: the number of atom types must be > 0"));
    }
    if lo.iter().chain(hi.iter()).any(|v| v.is_nan()) {
        return Err(format!("{path}: the header must give xlo xhi, ylo yhi and zlo zhi"));
    }
    for d in 0..3 {
        if !(lo[d] < hi[d]) {
            return Err(format!("{path}: box bounds {} {} are not increasing", lo[d], hi[d]));
        }
    }
    // Sections.
    let mut atoms: Vec<AtomRecord> = Vec::new();
    let mut index: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    let mut seen_velocities = false;
    while k < lines.len() {
        let keyword = strip(lines[k]);
        if keyword.is_empty() {
            k += 1;
            continue;
        }
        let section_line = k;
        k += 1;
        let mut entries = Vec::new();
        while entries.len() < natoms && k < lines.len() {
            let l = strip(lines[k]);
            if !l.is_empty() {
                entries.push((k, l));
            }
            k += 1;
        }
        match keyword.as_str() {
            "Atoms" => {
                if entries.len() < natoms {
                    return Err(at(section_line, &format!("the Atoms section has {} lines for {natoms} atoms", entries.len())));
                }
                for (line, e) in &entries {
                    let w: Vec<&str> = e.split_whitespace().collect();
                    if w.len() != 7 && w.len() != 10 {
                        return Err(at(*line, "Incorrect atom format in data file: expected ID TYPE DIAMETER DENSITY X Y Z [IX IY IZ]"));
                    }
                    let num = |s: &str| -> Result<f64, String> { s.parse::<f64>().map_err(|_| at(*line, &format!("expected a number, got '{s}'"))) };
                    let id: u32 = w[0].parse().ok().filter(|&i| i > 0).ok_or_else(|| at(*line, "Invalid atom ID in Atoms section of data file"))?;
                    let kind: u32 = w[1]
                        .parse()
                        .ok()
                        .filter(|&t| t >= 1 && t as usize <= ntypes)
                        .ok_or_else(|| at(*line, "Invalid atom type in Atoms section of data file"))?;
                    let radius = 0.5 * num(w[2])?;
                    if radius < 0.0 {
                        return Err(at(*line, "Invalid radius in Atoms section of data file"));
                    }
                    let density = num(w[3])?;
                    if !(density > 0.0) {
                        return Err(at(*line, "Invalid density in Atoms section of data file"));
                    }
                    let mass = if radius == 0.0 { density } else { sphere_mass(radius, density) };
                    let x = [num(w[4])?, num(w[5])?, num(w[6])?];
                    let mut image = [0i32; 3];
                    if w.len() == 10 {
                        for d in 0..3 {
                            image[d] = w[7 + d].parse().map_err(|_| at(*line, &format!("expected an integer image flag, got '{}'", w[7 + d])))?;
                        }
                    }
                    if index.insert(id, atoms.len()).is_some() {
                        return Err(at(*line, &format!("duplicate atom ID {id}")));
                    }
                    atoms.push(AtomRecord { id, kind, radius, density, mass, x, image, v: [0.0; 3], omega: [0.0; 3] });
                }
            }
            "Velocities" => {
                if atoms.is_empty() && natoms > 0 {
                    return Err(at(section_line, "Must read Atoms before Velocities"));
                }
                if entries.len() < natoms {
                    return Err(at(section_line, &format!("the Velocities section has {} lines for {natoms} atoms", entries.len())));
                }
                for (line, e) in &entries {
                    let w: Vec<&str> = e.split_whitespace().collect();
                    if w.len() != 7 {
                        return Err(at(*line, "Incorrect velocity format in data file: expected ID VX VY VZ OMEGAX OMEGAY OMEGAZ"));
                    }
                    let num = |s: &str| -> Result<f64, String> { s.parse::<f64>().map_err(|_| at(*line, &format!("expected a number, got '{s}'"))) };
                    let id: u32 = w[0].parse().map_err(|_| at(*line, "Invalid atom ID in Velocities section of data file"))?;
                    let &a = index.get(&id).ok_or_else(|| at(*line, "Invalid atom ID in Velocities section of data file"))?;
                    atoms[a].v = [num(w[1])?, num(w[2])?, num(w[3])?];
                    atoms[a].omega = [num(w[4])?, num(w[5])?, num(w[6])?];
                }
                seen_velocities = true;
            }
            other => {
                return Err(at(section_line, &format!("data file section '{other}' is not supported by atom_style granular (Atoms, Velocities)")));
            }
        }
    }
    let _ = seen_velocities;
    if atoms.len() != natoms {
        return Err(format!("{path}: the header says {natoms} atoms, the Atoms section has {}", atoms.len()));
    }
    Ok(DataFile { lo, hi, ntypes, atoms })
}

/// Write the scene to `path` at step `step` (write_data's layout).
pub fn write(path: &str, scene: &Scene, step: u64) -> Result<(), String> {
    let domain = scene.domain()?;
    let p = &scene.particles;
    let mut s = String::new();
    let e = |v: f64| format_e(v, 16);
    let _ = writeln!(s, "LAMMPS data file via write_data, version eepa-dem {}, timestep = {step}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(s);
    let _ = writeln!(s, "{} atoms", p.len());
    let _ = writeln!(s, "{} atom types", domain.ntypes);
    let _ = writeln!(s);
    for (d, name) in ["xlo xhi", "ylo yhi", "zlo zhi"].iter().enumerate() {
        let _ = writeln!(s, "{} {} {name}", e(domain.lo[d]), e(domain.hi[d]));
    }
    if !p.is_empty() {
        let _ = write!(s, "\nAtoms\n\n");
        for i in 0..p.len() {
            let r = p.radius[i];
            let density = if r == 0.0 { p.mass[i] } else { p.mass[i] / (4.0 * std::f64::consts::PI / 3.0 * r * r * r) };
            let x = p.x[i];
            let k = p.image[i];
            let _ = writeln!(s, "{} {} {} {} {} {} {} {} {} {}", p.id[i], p.kind[i], e(2.0 * r), e(density), e(x[0]), e(x[1]), e(x[2]), k[0], k[1], k[2]);
        }
        let _ = write!(s, "\nVelocities\n\n");
        for i in 0..p.len() {
            let (v, w) = (p.v[i], p.omega[i]);
            let _ = writeln!(s, "{} {} {} {} {} {} {}", p.id[i], e(v[0]), e(v[1]), e(v[2]), e(w[0]), e(w[1]), e(w[2]));
        }
    }
    std::fs::write(path, s).map_err(|e| format!("Cannot open data file {path}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_liggghts_data_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.data");
        std::fs::write(
            &path,
            "LAMMPS data file via write_data, version Version LIGGGHTS-PUBLIC 3.8.0, timestep = 5\n\n2 atoms\n3 atom types\n\n\
             -1.0000000000000000e-02 1.0000000000000000e-02 xlo xhi\n-1e-2 1e-2 ylo yhi\n-1.0e-03 7.0e-02 zlo zhi\n\n\
             Atoms\n\n7 1 1.0000000000000000e-03 4.3500000000000000e+03 1e-4 2e-4 5e-4 0 0 0\n3 2 2e-3 1000 0 0 0.002\n\n\
             Velocities\n\n3 1 2 3 4 5 6\n7 0 0 -0.5 0 0 0\n",
        )
        .unwrap();
        let d = read(path.to_str().unwrap()).unwrap();
        assert_eq!(d.ntypes, 3);
        assert_eq!(d.lo, [-0.01, -0.01, -0.001]);
        assert_eq!(d.atoms.len(), 2);
        assert_eq!(d.atoms[0].id, 7);
        assert_eq!(d.atoms[0].radius, 0.0005);
        assert_eq!(d.atoms[0].mass, sphere_mass(0.0005, 4350.0));
        assert_eq!(d.atoms[0].v, [0.0, 0.0, -0.5]);
        assert_eq!(d.atoms[1].omega, [4.0, 5.0, 6.0]);
    }

    #[test]
    fn errors_name_the_data_file_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.data");
        std::fs::write(&path, "title\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 2 1 1 0 0 0\n").unwrap();
        let e = read(path.to_str().unwrap()).unwrap_err();
        assert!(e.ends_with("p.data:11: Invalid atom type in Atoms section of data file"), "{e}");
    }
}
