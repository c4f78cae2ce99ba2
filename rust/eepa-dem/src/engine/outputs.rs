//! Output commands: computes and dumps.

use super::{arg, Engine};
use crate::output::compute::{Compute, ContactAtom, ErotateSphere, PairGranLocal, PropertyAtom, Reduce};
use crate::output::dump::DumpCustom;

impl Engine {
    /// The wall fix `compute wall/gran/local` reports: LIGGGHTS' last mesh wall/gran fix.
    pub(super) fn mesh_wall_for_local(&self) -> Option<&crate::step::fixes::wall_gran::WallGran> {
        self.fixes.iter().rev().filter_map(|f| f.as_any().downcast_ref::<crate::step::fixes::wall_gran::WallGran>()).find(|w| w.is_mesh())
    }

    pub(super) fn compute(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() < 3 {
            return Err("expected 'compute ID group style args...'".into());
        }
        let groupbit = self.groupbit(&args[1])?;
        if self.computes.iter().any(|c| c.id() == args[0]) {
            return Err(format!("compute '{}' exists already", args[0]));
        }
        let c: Box<dyn Compute> = match args[2].as_str() {
            "erotate/sphere" => {
                if args.len() > 3 {
                    return Err(format!("compute erotate/sphere option '{}' is not supported", args[3]));
                }
                Box::new(ErotateSphere { id: args[0].clone(), groupbit })
            }
            "contact/atom" => Box::new(ContactAtom::parse(&args[0], groupbit, &args[3..])?),
            "property/atom" => Box::new(PropertyAtom::parse(&args[0], groupbit, &args[3..])?),
            "pair/gran/local" => {
                if self.step > 0 {
                    return Err("Compute pair/gran/local: Need to define this compute before first run (LIGGGHTS 3.8 refuses it later)".into());
                }
                if self.computes.iter().any(|c| c.as_pair_local().is_some_and(|l| !l.wall)) {
                    return Err("Pair gran allows only one compute of type pair/local".into());
                }
                Box::new(PairGranLocal::parse(&args[0], groupbit, &args[3..])?)
            }
            "wall/gran/local" => {
                // The keywords first, as LIGGGHTS' constructor reads them before it looks
                // for the wall.
                let mut c = PairGranLocal::parse(&args[0], groupbit, &args[3..])?;
                c.wall = true;
                if self.step > 0 {
                    return Err("Compute wall/gran/local: Need to define this compute before first run (LIGGGHTS 3.8 refuses it later)".into());
                }
                if self.computes.iter().any(|c| c.as_pair_local().is_some_and(|l| l.wall)) {
                    return Err("Fix wall/gran allows only one compute of type wall/gran/local".into());
                }
                if self.mesh_wall_for_local().is_none() {
                    return Err("Compute wall/gran/local requires a fix of type wall/gran using one or more mesh walls. This fix has to come before the compute in the script".into());
                }
                if self.fixes.iter().any(|f| f.as_any().downcast_ref::<crate::step::fixes::wall_gran::WallGran>().is_some_and(|w| !w.is_mesh())) {
                    self.out.warning("Compute wall/gran/local detected primitive wall, output will only happen for mesh wall - particle pairs");
                }
                Box::new(c)
            }
            "reduce" => {
                let computes = &self.computes;
                let cols = |cid: &str| computes.iter().find(|c| c.id() == cid).map(|c| c.peratom_columns());
                Box::new(Reduce::parse(&args[0], groupbit, &args[3..], &cols)?)
            }
            other => return Err(format!("compute style '{other}' is not supported (erotate/sphere, contact/atom, property/atom, pair/gran/local, wall/gran/local, reduce)")),
        };
        self.computes.push(c);
        self.uses_group(format!("compute {}", args[0]), &args[1]);
        Ok(())
    }

    pub(super) fn uncompute(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "uncompute ID")?;
        let k = self.computes.iter().position(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
        self.computes.remove(k);
        self.releases_group(&format!("compute {id}"));
        Ok(())
    }

    pub(super) fn dump(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() >= 2 {
            self.groupbit(&args[1])?;
        }
        if args.first().is_some_and(|id| self.dumps.iter().any(|d| &d.id == id)) {
            return Err(format!("dump '{}' exists already", args[0]));
        }
        let groupbit = self.groupbit(arg(args, 1, "dump ID group style N file columns")?)?;
        let mut d = DumpCustom::parse(args, groupbit)?;
        if matches!(d.style, crate::output::dump::DumpStyle::MeshStl | crate::output::dump::DumpStyle::MeshVtk { .. }) {
            if d.names.is_empty() {
                // Every mesh fix defined so far (LIGGGHTS: the fixes of style mesh/surface*).
                d.names = self.scene.meshes.iter().map(|m| m.fix_id.clone()).collect();
                if d.names.is_empty() {
                    self.out.warning(&format!("Dump {} cannot find any fix of type 'mesh/surface' to dump", args[2]));
                }
            }
            if let Some(m) = d.names.iter().find(|m| self.scene.mesh_index(m).is_none()) {
                return Err(format!("Illegal dump {} command, unknown keyword or mesh '{m}'", args[2]));
            }
        }
        if d.style == crate::output::dump::DumpStyle::LocalGranVtk {
            let cid = &d.names[0];
            let valid = "dump local/gran requires a valid ID of a compute pair/gran/local to be provided";
            let c = self.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("{valid} (no compute '{cid}')"))?;
            let pgl = c.as_pair_local().ok_or_else(|| format!("{valid} (compute '{cid}' is {})", c.style()))?;
            if pgl.vtk_layout(0).is_none() {
                return Err(format!("dump local/gran requires a valid ID of a compute pair/gran/local that writes the positions (compute '{cid}' has no 'pos')"));
            }
            if !d.path.ends_with(".vtk") {
                self.out.warning("Unknown suffix in dump local/gran/vtk, expected .vt{u,p,k}. Writing legacy VTK file.");
            }
        }
        for (cid, col) in d.compute_columns() {
            if d.style == crate::output::dump::DumpStyle::Local {
                let c = self.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("Could not find dump local compute ID '{cid}'"))?;
                match (c.as_pair_local(), col) {
                    (None, _) => return Err(format!("Dump local compute '{cid}' does not compute local info")),
                    (Some(_), None) => return Err(format!("Dump local compute '{cid}' does not calculate local vector: name a column, c_{cid}[k]")),
                    _ => continue,
                }
            }
            let c = self.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("Could not find dump custom compute ID '{cid}'"))?;
            match (c.peratom_columns(), col) {
                (None, _) => return Err(format!("Dump custom compute '{cid}' does not compute per-atom info")),
                (Some(0), Some(_)) => return Err(format!("Dump custom compute '{cid}' does not calculate per-atom array")),
                (Some(n), None) if n > 0 => return Err(format!("Dump custom compute '{cid}' does not compute per-atom vector")),
                (Some(n), Some(k)) if k > n => return Err(format!("Dump custom compute '{cid}' vector is accessed out-of-range")),
                _ => {}
            }
        }
        self.dumps.push(d);
        self.uses_group(format!("dump {}", args[0]), &args[1]);
        Ok(())
    }

    pub(super) fn dump_modify(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "dump_modify ID ...")?;
        let d = self.dumps.iter_mut().find(|d| d.id == id).ok_or_else(|| format!("dump '{id}' does not exist"))?;
        d.modify(&args[1..])
    }

    pub(super) fn undump(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "undump ID")?;
        let k = self.dumps.iter().position(|d| d.id == id).ok_or_else(|| format!("dump '{id}' does not exist"))?;
        self.dumps.remove(k);
        self.releases_group(&format!("dump {id}"));
        Ok(())
    }
}
