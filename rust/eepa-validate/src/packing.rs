//! The shared initial packing: a LIGGGHTS `write_data` file of `atom_style granular`
//! (`id type diameter density x y z ix iy iz` in the Atoms section). Read for the as-filled bulk
//! density, and rewritten with every sphere moved by a tiny distance for the noise floor.

use std::path::Path;

use anyhow::{bail, Context, Result};

/// One sphere of the Atoms section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub id: u64,
    pub atom_type: u32,
    pub diameter_m: f64,
    pub density_kgm3: f64,
    pub position_m: [f64; 3],
}

impl Sphere {
    pub fn mass_kg(&self) -> f64 {
        self.density_kgm3 * std::f64::consts::PI * self.diameter_m.powi(3) / 6.0
    }
}

/// Where the Atoms section's lines are in the file, and the spheres they hold.
#[derive(Debug, Clone)]
pub struct Packing {
    pub spheres: Vec<Sphere>,
}

/// The section header a line starts, if any (`Atoms`, `Atoms # granular`, `Velocities`, ...).
fn section_name(line: &str) -> Option<&str> {
    let head = line.split('#').next().unwrap_or("").trim();
    let known = [
        "Atoms",
        "Velocities",
        "Masses",
        "Ellipsoids",
        "Lines",
        "Triangles",
        "Bonds",
    ];
    known.contains(&head).then_some(head)
}

/// Calls `on_atom(line index, fields)` for each line of the Atoms section.
fn for_each_atom_line(
    text: &str,
    mut on_atom: impl FnMut(usize, &[&str]) -> Result<()>,
) -> Result<usize> {
    let mut in_atoms = false;
    let mut count = 0;
    for (i, line) in text.lines().enumerate() {
        if let Some(name) = section_name(line) {
            in_atoms = name == "Atoms";
            continue;
        }
        if !in_atoms || line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() < 7 {
            bail!(
                "line {}: an Atoms line of atom_style granular has at least 7 fields: {line:?}",
                i + 1
            );
        }
        on_atom(i, &fields)?;
        count += 1;
    }
    Ok(count)
}

impl Packing {
    pub fn parse(text: &str) -> Result<Packing> {
        let mut spheres = Vec::new();
        let count = for_each_atom_line(text, |i, f| {
            let num = |k: usize| -> Result<f64> {
                f[k].parse::<f64>()
                    .with_context(|| format!("line {}: field {} {:?}", i + 1, k + 1, f[k]))
            };
            spheres.push(Sphere {
                id: f[0]
                    .parse()
                    .with_context(|| format!("line {}: atom id {:?}", i + 1, f[0]))?,
                atom_type: f[1]
                    .parse()
                    .with_context(|| format!("line {}: atom type {:?}", i + 1, f[1]))?,
                diameter_m: num(2)?,
                density_kgm3: num(3)?,
                position_m: [num(4)?, num(5)?, num(6)?],
            });
            Ok(())
        })?;
        if count == 0 {
            bail!("no Atoms section (or an empty one)");
        }
        Ok(Packing { spheres })
    }

    pub fn read(path: &Path) -> Result<Packing> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Packing::parse(&text).with_context(|| format!("{}", path.display()))
    }

    pub fn total_mass_kg(&self) -> f64 {
        self.spheres.iter().map(Sphere::mass_kg).sum()
    }

    /// Height of the top of the highest sphere, m (the base is z = 0).
    pub fn top_m(&self) -> f64 {
        self.spheres
            .iter()
            .map(|s| s.position_m[2] + s.diameter_m / 2.0)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// As-filled bulk density, kg/m^3: total mass / (mould area * top of the highest sphere).
    pub fn bulk_density_kgm3(&self, mould_area_m2: f64) -> f64 {
        self.total_mass_kg() / (mould_area_m2 * self.top_m())
    }
}

/// SplitMix64: a small, fixed pseudo-random sequence, so that a perturbed packing is the same
/// file on every machine.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in [-1, 1).
fn unit(state: &mut u64) -> f64 {
    (splitmix64(state) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// The same data file with every sphere moved by `distance_m` in a direction drawn from `seed`
/// and the sphere's id (uniform on the sphere). Everything but the Atoms section's x y z is kept
/// byte for byte; the coordinates are written with 17 significant digits, which round-trips.
pub fn perturb(text: &str, distance_m: f64, seed: u64) -> Result<String> {
    let mut replaced: Vec<Option<String>> = vec![None; text.lines().count()];
    for_each_atom_line(text, |i, f| {
        let id: u64 = f[0]
            .parse()
            .with_context(|| format!("line {}: atom id {:?}", i + 1, f[0]))?;
        let mut state = seed ^ id.wrapping_mul(0xD1B5_4A32_D192_ED03);
        let direction = loop {
            let v = [unit(&mut state), unit(&mut state), unit(&mut state)];
            let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if norm > 1e-3 && norm <= 1.0 {
                break v.map(|c| c / norm);
            }
        };
        let mut fields: Vec<String> = f.iter().map(|s| (*s).to_owned()).collect();
        for axis in 0..3 {
            let x: f64 = f[4 + axis]
                .parse()
                .with_context(|| format!("line {}: coordinate {:?}", i + 1, f[4 + axis]))?;
            fields[4 + axis] = format!("{:.16e}", x + distance_m * direction[axis]);
        }
        replaced[i] = Some(fields.join(" "));
        Ok(())
    })?;
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    for (line, new) in text.lines().zip(replaced) {
        out.push_str(new.as_deref().unwrap_or(line));
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DATA: &str = "LAMMPS data file via write_data\n\n2 atoms\n3 atom types\n\n\
        -1e-2 1e-2 xlo xhi\n\nAtoms\n\n\
        1 1 1.0e-03 4.35e+03 1.0e-03 0.0 5.0e-04 0 0 0\n\
        2 1 1.0e-03 4.35e+03 -1.0e-03 0.0 1.5e-03 0 0 0\n\n\
        Velocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n";

    #[test]
    fn packing_mass_and_top() {
        let p = Packing::parse(DATA).unwrap();
        assert_eq!(p.spheres.len(), 2);
        let m = 4350.0 * std::f64::consts::PI * 1e-9 / 6.0;
        assert!((p.total_mass_kg() - 2.0 * m).abs() < 1e-18);
        assert!((p.top_m() - 2.0e-3).abs() < 1e-15);
        let area = 1e-5;
        assert!((p.bulk_density_kgm3(area) - 2.0 * m / (area * 2.0e-3)).abs() < 1e-9);
    }

    #[test]
    fn perturbation_moves_each_sphere_by_the_distance_and_keeps_the_rest() {
        let moved = perturb(DATA, 1e-12, 7).unwrap();
        let a = Packing::parse(DATA).unwrap();
        let b = Packing::parse(&moved).unwrap();
        for (s, t) in a.spheres.iter().zip(&b.spheres) {
            let d: f64 = (0..3)
                .map(|k| (t.position_m[k] - s.position_m[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!((d - 1e-12).abs() < 1e-15, "moved by {d}");
            assert_eq!(s.diameter_m, t.diameter_m);
        }
        // velocities and header untouched, deterministic
        assert!(moved.ends_with("Velocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n"));
        assert!(moved.starts_with("LAMMPS data file via write_data\n\n2 atoms\n"));
        assert_eq!(moved, perturb(DATA, 1e-12, 7).unwrap());
        assert_ne!(moved, perturb(DATA, 1e-12, 8).unwrap());
    }
}
