//! Commands that create, change or remove particles: `create_atoms`, `set`, `velocity`,
//! `delete_atoms`, and the data files (`read_data`, `write_data`).

use std::io::Write;

use super::{arg, g, Engine};
use crate::scene::parse::{expect_keyword_value, number, positive, vec3};
use crate::scene::particles::sphere_mass;
use crate::scene::{Boundary, Domain};

impl Engine {
    pub(super) fn create_atoms(&mut self, args: &[String]) -> Result<(), String> {
        let domain = self.scene.domain()?.clone();
        if args.len() < 2 {
            return Err("expected 'create_atoms TYPE single X Y Z units box'".into());
        }
        let kind = positive(&args[0], "atom type")?;
        if kind > domain.ntypes {
            return Err(format!("atom type {kind} is larger than the number of types ({})", domain.ntypes));
        }
        match args[1].as_str() {
            "single" => {}
            other => return Err(format!("create_atoms style '{other}' is not supported (single)")),
        }
        let x = vec3(args, 2, "create_atoms single position")?;
        let mut units_box = false;
        let mut i = 5;
        while i < args.len() {
            match (args[i].as_str(), expect_keyword_value(args, i)?) {
                ("units", "box") => units_box = true,
                ("units", "lattice") => return Err("'units lattice' is not supported (no lattice); use 'units box'".into()),
                (k, v) => return Err(format!("create_atoms keyword '{k} {v}' is not supported")),
            }
            i += 2;
        }
        if !units_box {
            return Err("create_atoms needs 'units box' (the default 'units lattice' needs a lattice, which is not supported)".into());
        }
        if !domain.contains(x) {
            return Err(format!("create_atoms single: point ({}, {}, {}) is outside the box", g(x[0]), g(x[1]), g(x[2])));
        }
        let id = self.scene.next_id();
        self.scene.particles.push_default(id, kind as u32, x);
        // LAMMPS drops its ghost atoms with the atom map (nghost = 0): no periodic images
        // until the next build.
        self.scene.images = None;
        self.state.force_rebuild = true;
        self.out.line("Created 1 atoms");
        Ok(())
    }

    /// `delete_atoms region ID | group ID [compress yes|no]` (delete_atoms.cpp): the deleted
    /// particles' places are filled by the last particle, one at a time, and with `compress
    /// yes` (the default) the IDs are renumbered 1..N in index order. Contact histories stay
    /// with the particles that hold them and keep naming their partners by the IDs they had,
    /// so that after renumbering the next build matches them as LIGGGHTS does (see
    /// `PairContacts::rebuild`).
    pub(super) fn delete_atoms(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_none() {
            return Err("Delete_atoms command before simulation box is defined".into());
        }
        if !self.restart_states.is_empty() && !self.has_run {
            return Err("If restart file is read, delete_atoms command must come after first 'run' command".into());
        }
        let (style, name) = match args {
            [s, n, ..] => (s.as_str(), n.as_str()),
            _ => return Err("expected 'delete_atoms region ID | group ID [compress yes|no]'".into()),
        };
        let p = &self.scene.particles;
        let dlist: Vec<bool> = match style {
            "region" => {
                let r = self.scene.region(name).map_err(|_| format!("Could not find delete_atoms region ID '{name}'"))?;
                p.x.iter().map(|&x| r.contains(x)).collect()
            }
            "group" => {
                let bit = self.groupbit(name).map_err(|_| format!("Could not find delete_atoms group ID '{name}'"))?;
                p.mask.iter().map(|&m| m & bit != 0).collect()
            }
            "overlap" | "porosity" => return Err(format!("delete_atoms style '{style}' is not supported (region, group)")),
            other => return Err(format!("Illegal delete_atoms command: style '{other}' (region, group)")),
        };
        let mut compress = true;
        let mut k = 2;
        while k < args.len() {
            match (args[k].as_str(), expect_keyword_value(args, k)?) {
                ("compress", _) => compress = crate::scene::parse::yes_no(args, k)?,
                ("mol", _) => return Err("delete_atoms 'mol' is not supported (granular atoms have no molecule IDs)".into()),
                (other, _) => return Err(format!("Illegal delete_atoms command: keyword '{other}'")),
            }
            k += 2;
        }
        let before = p.len();
        // The particle at each index of the last build, by the ID it has now (before this
        // deletion): the holder of that index's contact-history entries.
        let held: Vec<u32> = match self.state.holders.take() {
            Some(h) => h,
            None => self.state.ids_at_build.iter().take(self.state.contacts.nlocal).copied().collect(),
        };
        let mut order: Vec<usize> = (0..before).collect();
        crate::scene::particles::remove_filling_from_end(&mut order, |k| dlist[k]);
        let n = order.len();
        let old_ids = self.scene.particles.id.clone();
        self.scene.particles.reorder(&order);
        for f in self.fixes.iter_mut() {
            f.particles_removed(&order);
        }
        if compress {
            for (k, id) in self.scene.particles.id.iter_mut().enumerate() {
                *id = k as u32 + 1;
            }
        }
        // Old ID → ID now (0: deleted), for the holders of the history entries.
        let mut now = std::collections::HashMap::with_capacity(before);
        for (k, &old) in order.iter().enumerate() {
            now.insert(old_ids[old], self.scene.particles.id[k]);
        }
        self.state.holders = Some(held.iter().map(|t| now.get(t).copied().unwrap_or(0)).collect());
        // As LIGGGHTS: no ghost atoms (periodic images) until the next build.
        self.scene.images = None;
        self.state.force_rebuild = true;
        self.out.line(&format!("Deleted {} atoms, new total = {n}", before - n));
        Ok(())
    }

    pub(super) fn set(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() < 4 {
            return Err("expected 'set atom|type|group ID keyword value ...'".into());
        }
        let p = &self.scene.particles;
        let selected: Vec<usize> = match args[0].as_str() {
            "atom" => {
                let id = positive(&args[1], "atom ID")? as u32;
                vec![p.index_of(id).ok_or_else(|| format!("atom {id} does not exist"))?]
            }
            "type" => {
                let t = positive(&args[1], "atom type")? as u32;
                (0..p.len()).filter(|&i| p.kind[i] == t).collect()
            }
            "group" => {
                let bit = self.groupbit(&args[1])?;
                (0..p.len()).filter(|&i| p.mask[i] & bit != 0).collect()
            }
            other => return Err(format!("set style '{other}' is not supported (atom, type, group)")),
        };
        let ntypes = self.scene.domain()?.ntypes;
        let mut i = 2;
        while i < args.len() {
            let key = args[i].as_str();
            let value = expect_keyword_value(args, i)?;
            if value.starts_with("v_") {
                return Err(format!("set {key} with an atom-style variable is not supported"));
            }
            let p = &mut self.scene.particles;
            for &k in &selected {
                match key {
                    "x" | "y" | "z" => p.x[k][axis(key)] = number(value, key)?,
                    "vx" | "vy" | "vz" => p.v[k][axis(&key[1..])] = number(value, key)?,
                    "omegax" | "omegay" | "omegaz" => p.omega[k][axis(&key[5..])] = number(value, key)?,
                    "type" => {
                        let t = positive(value, "type")?;
                        if t > ntypes {
                            return Err(format!("type {t} is larger than the number of types ({ntypes})"));
                        }
                        p.kind[k] = t as u32;
                    }
                    "diameter" => {
                        let d = number(value, "diameter")?;
                        if d < 0.0 {
                            return Err("invalid diameter (< 0)".into());
                        }
                        p.radius[k] = 0.5 * d * 1.0;
                        if p.density[k] > 0.0 {
                            p.mass[k] = sphere_mass(p.radius[k], p.density[k]);
                        }
                    }
                    "density" => {
                        let rho = number(value, "density")?;
                        if !(rho > 0.0) {
                            return Err("invalid density (<= 0)".into());
                        }
                        p.density[k] = rho;
                        if p.radius[k] > 0.0 {
                            p.mass[k] = sphere_mass(p.radius[k], rho);
                        } else {
                            p.mass[k] = rho;
                        }
                    }
                    "mass" => {
                        let m = number(value, "mass")?;
                        if !(m > 0.0) {
                            return Err("invalid mass (<= 0)".into());
                        }
                        p.mass[k] = m;
                    }
                    other => return Err(format!("set keyword '{other}' is not supported")),
                }
            }
            i += 2;
        }
        self.state.force_rebuild = true;
        self.out.line(&format!("  {} settings made for {}", (args.len() - 2) / 2, args[2]));
        Ok(())
    }

    pub(super) fn velocity(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() < 5 || args[1] != "set" {
            return Err("only 'velocity GROUP set VX VY VZ [units box] [sum no]' is supported".into());
        }
        let bit = self.groupbit(&args[0])?;
        let mut v = [None; 3];
        for d in 0..3 {
            if args[2 + d] != "NULL" {
                v[d] = Some(number(&args[2 + d], "velocity component")?);
            }
        }
        let mut units_box = false;
        let mut i = 5;
        while i < args.len() {
            match (args[i].as_str(), expect_keyword_value(args, i)?) {
                ("units", "box") => units_box = true,
                ("sum", "no") => {}
                (k, val) => return Err(format!("velocity keyword '{k} {val}' is not supported")),
            }
            i += 2;
        }
        if !units_box {
            return Err("velocity set needs 'units box' (the default 'units lattice' needs a lattice)".into());
        }
        let p = &mut self.scene.particles;
        for k in 0..p.len() {
            if p.mask[k] & bit != 0 {
                for (d, val) in v.iter().enumerate() {
                    if let Some(val) = val {
                        p.v[k][d] = *val;
                    }
                }
            }
        }
        Ok(())
    }

    pub(super) fn read_data(&mut self, args: &[String]) -> Result<(), String> {
        let path = arg(args, 0, "read_data FILE")?;
        if args.len() > 1 {
            return Err(format!("read_data keyword '{}' is not supported", args[1]));
        }
        if self.scene.domain.is_some() {
            return Err("Cannot read_data after simulation box is defined".into());
        }
        if !self.settings.atom_style {
            return Err("read_data needs 'atom_style granular' first".into());
        }
        let data = crate::state::data_file::read(path)?;
        let boundary = self.scene.boundary.unwrap_or([[Boundary::Fixed; 2]; 3]);
        let domain = Domain { lo: data.lo, hi: data.hi, lo_initial: data.lo, hi_initial: data.hi, boundary, ntypes: data.ntypes };
        let mut atoms = data.atoms.clone();
        for a in atoms.iter_mut() {
            domain.remap(&mut a.x, &mut a.image);
        }
        for a in &atoms {
            let outside = (0..3).any(|d| !(a.x[d] >= data.lo[d] && a.x[d] <= data.hi[d]));
            if outside && boundary.iter().flatten().all(|&b| matches!(b, Boundary::Fixed | Boundary::Periodic)) {
                return Err(format!("{path}: atom {} at ({}, {}, {}) is outside the box (Did not assign all atoms correctly)", a.id, a.x[0], a.x[1], a.x[2]));
            }
        }
        let (lo, hi) = (data.lo, data.hi);
        self.out.line(&format!("  orthogonal box = ({} {} {}) to ({} {} {})", g(lo[0]), g(lo[1]), g(lo[2]), g(hi[0]), g(hi[1]), g(hi[2])));
        self.scene.domain = Some(domain);
        // read_data starts the clock anew (update->ntimestep = 0).
        self.step = 0;
        self.time_origin = 0.0;
        self.time_origin_step = 0;
        let p = &mut self.scene.particles;
        for a in &atoms {
            let k = p.push(a.id, a.kind, a.x, a.radius, a.density, a.mass);
            p.image[k] = a.image;
            p.v[k] = a.v;
            p.omega[k] = a.omega;
        }
        self.state.force_rebuild = true;
        self.out.line(&format!("  {} atoms", data.atoms.len()));
        Ok(())
    }

    pub(super) fn write_data(&mut self, args: &[String]) -> Result<(), String> {
        let path = arg(args, 0, "write_data FILE")?;
        if self.scene.domain.is_none() {
            return Err("Write_data command before simulation box is defined".into());
        }
        if args.len() > 1 {
            return Err(format!("write_data keyword '{}' is not supported", args[1]));
        }
        let path = path.replace('*', &self.step.to_string());
        if let Some(sp) = self.out.screen.as_mut() {
            let _ = writeln!(sp, "System init for write_data ...");
        }
        crate::state::data_file::write(&path, &self.scene, self.step)
    }
}

fn axis(name: &str) -> usize {
    match name {
        "x" => 0,
        "y" => 1,
        _ => 2,
    }
}
