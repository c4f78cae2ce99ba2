//! Dumps: `dump ID group custom N FILE columns...` (LAMMPS' text dump: ITEM: headers, then one
//! line per atom, `%d` / `%g` per column, each followed by a space) and `dump ID group
//! custom/vtk N FILE columns...` (one VTK file per dump step, `*` in the name replaced by the
//! step: legacy `.vtk` or XML `.vtp` poly data, the spheres as points with one array per
//! column — vx vy vz become the vector `v`, fx fy fz `f`, omegax.. `omega`, tqx.. `tq`, as
//! LIGGGHTS' dump_particle names them — and a `boundingBox` file of the box beside it).
//! Written every N steps and at a run's set-up when the step is a multiple of N;
//! `dump_modify ID format "..."`, `first yes`, `sort id`; `undump ID`.

use std::fs::File;
use std::io::{BufWriter, Write};

use eepa_deck::format_spec;
use super::compute::{Attribute, LocalVtkLayout};
use crate::scene::{Boundary, Scene};

/// A column of a dump.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Attr(Attribute),
    /// ix, iy, iz: image flags (0 without periodic boundaries).
    Image(usize),
    /// A per-atom compute `c_ID` or `c_ID[k]` (a local one in `dump local`).
    Compute(String, Option<usize>),
    /// `index` of `dump local`: the row number, from 1.
    Index,
}

impl Column {
    pub fn parse(name: &str) -> Result<Column, String> {
        if let Some(a) = Attribute::parse(name) {
            return Ok(Column::Attr(a));
        }
        if let Some(d) = ["ix", "iy", "iz"].iter().position(|&c| c == name) {
            return Ok(Column::Image(d));
        }
        if let Some(body) = name.strip_prefix("c_") {
            return Ok(match body.split_once('[') {
                Some((id, rest)) => {
                    let k = rest
                        .strip_suffix(']')
                        .and_then(|k| k.parse::<usize>().ok())
                        .filter(|&k| k > 0)
                        .ok_or_else(|| format!("malformed dump column '{name}'"))?;
                    Column::Compute(id.to_string(), Some(k))
                }
                None => Column::Compute(body.to_string(), None),
            });
        }
        Err(format!("dump custom column '{name}' is not supported"))
    }

    fn is_int(&self) -> bool {
        matches!(self, Column::Attr(Attribute::Id) | Column::Attr(Attribute::Type) | Column::Image(_) | Column::Index)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpStyle {
    Custom,
    /// custom/vtk, legacy `.vtk` (false) or XML `.vtp` (true).
    Vtk { xml: bool },
    /// `mesh/stl`: the meshes (mesh fix IDs in `names`) as one ASCII STL file per snapshot.
    MeshStl,
    /// `mesh/gran/VTK` (also `mesh/vtk`): the meshes (IDs in `names`) as one legacy VTK poly
    /// data file per snapshot, with per-triangle `stress` (normal and shear stress) and/or
    /// `wear`.
    MeshVtk { stress: bool, wear: bool },
    /// `local`: one line per row of local computes (`c_ID[k]`, `index`), LAMMPS' dump local.
    Local,
    /// `local/gran/vtk`: the rows of a pair/gran/local or wall/gran/local compute (its ID in
    /// `names`) as legacy VTK poly data, a line per contact, in the bytes of LIGGGHTS' VTK
    /// writer.
    LocalGranVtk,
}

pub struct DumpCustom {
    pub id: String,
    pub groupbit: u32,
    pub style: DumpStyle,
    pub every: u64,
    pub path: String,
    pub names: Vec<String>,
    pub columns: Vec<Column>,
    /// `dump_modify ID format "..."`: one conversion per column.
    pub formats: Option<Vec<String>>,
    /// `dump_modify ID sort id`.
    pub sort_id: bool,
    /// `dump_modify ID first yes`: write at the first run's set-up whatever the step.
    pub first: bool,
    file: Option<BufWriter<File>>,
    last_step: Option<u64>,
}

impl DumpCustom {
    /// `dump ID group custom|custom/vtk N file columns...` (arguments after `dump`).
    pub fn parse(args: &[String], groupbit: u32) -> Result<DumpCustom, String> {
        if args.len() < 6 && args.get(2).is_some_and(|s| s == "local/gran/vtk") {
            return Err("dump local/gran/vtk requires 6 arguments".into());
        }
        if args.len() < 6 && !(args.len() == 5 && args[2] == "mesh/stl") {
            return Err("expected 'dump ID group custom|custom/vtk N file column...' or 'dump ID group mesh/stl N file [mesh IDs]'".into());
        }
        let path = args[4].clone();
        let style = match args[2].as_str() {
            "custom" => DumpStyle::Custom,
            "custom/vtk" => {
                let xml = if path.ends_with(".vtp") {
                    true
                } else if path.ends_with(".vtk") {
                    false
                } else {
                    return Err(format!("dump custom/vtk file '{path}' must end in .vtk (legacy VTK) or .vtp (XML poly data)"));
                };
                DumpStyle::Vtk { xml }
            }
            "mesh/stl" => DumpStyle::MeshStl,
            "mesh/gran/VTK" | "mesh/vtk" => DumpStyle::MeshVtk { stress: false, wear: false },
            "local" => DumpStyle::Local,
            "local/gran/vtk" => DumpStyle::LocalGranVtk,
            other => return Err(format!("dump style '{other}' is not supported (custom, custom/vtk, local, local/gran/vtk, mesh/stl, mesh/gran/VTK)")),
        };
        let every = crate::scene::parse::positive(&args[3], "dump interval")? as u64;
        if let DumpStyle::MeshVtk { .. } = style {
            if !path.ends_with(".vtk") {
                return Err(format!("dump {}: file '{path}' must end in .vtk (legacy VTK; eepa-dem writes no .vtp/.pvtp meshes)", args[2]));
            }
            let (mut stress, mut wear) = (false, false);
            let mut meshes = Vec::new();
            let mut k = 5;
            while k < args.len() {
                match args[k].as_str() {
                    "stress" => stress = true,
                    "wear" => wear = true,
                    "output" => {
                        if args.get(k + 1).map(|s| s.as_str()) != Some("face") {
                            return Err("dump mesh/gran/VTK: only 'output face' is supported".into());
                        }
                        k += 1;
                    }
                    w @ ("stresscomponents" | "id" | "vel" | "temp" | "owner" | "area" | "aedges" | "acorners" | "index" | "nneighs" | "liquid" | "distaa") => {
                        return Err(format!("dump mesh/gran/VTK quantity '{w}' is not supported (stress, wear)"));
                    }
                    id => meshes.push(id.to_string()),
                }
                k += 1;
            }
            if !(stress || wear) {
                return Err("Dump mesh/vtk: No dump quantity selected".into());
            }
            return Ok(DumpCustom::named(&args[0], groupbit, DumpStyle::MeshVtk { stress, wear }, every, path, meshes));
        }
        if style == DumpStyle::LocalGranVtk {
            // dump_local_gran.cpp: an optional `local_gran`, the compute's ID, nothing after it.
            let rest = if args[5] == "local_gran" { &args[6..] } else { &args[5..] };
            let compute = rest.first().ok_or("dump local/gran is missing arguments")?;
            if rest.len() > 1 {
                return Err(format!("Could not find follow-up keyword in local/gran ('{}')", rest[1]));
            }
            if [".vtp", ".vtu", ".pvtp", ".pvtu"].iter().any(|x| path.ends_with(x)) {
                return Err(format!("dump local/gran/vtk file '{path}': eepa-dem writes legacy .vtk files only (no XML .vtp/.vtu)"));
            }
            return Ok(DumpCustom::named(&args[0], groupbit, style, every, path, vec![compute.clone()]));
        }
        if style == DumpStyle::MeshStl {
            if !path.contains('*') {
                return Err("You should use a filename like 'dump*.stl' for the 'mesh/stl' command to produce one file per time-step".into());
            }
            let mut meshes = Vec::new();
            for w in &args[5..] {
                match w.as_str() {
                    // One process: local, ghost-free.
                    "all" | "local" => {}
                    "binary" | "region" | "ghost" => return Err(format!("dump mesh/stl keyword '{w}' is not supported")),
                    id => meshes.push(id.to_string()),
                }
            }
            return Ok(DumpCustom::named(&args[0], groupbit, style, every, path, meshes));
        }
        let columns = match style {
            DumpStyle::Local => args[5..]
                .iter()
                .map(|c| match Column::parse(c) {
                    Ok(col @ Column::Compute(..)) => Ok(col),
                    _ if c == "index" => Ok(Column::Index),
                    _ => Err(format!("dump local column '{c}' is not supported (c_ID[k] of a local compute, index)")),
                })
                .collect::<Result<Vec<_>, _>>()?,
            _ => args[5..].iter().map(|c| Column::parse(c)).collect::<Result<Vec<_>, _>>()?,
        };
        let file = match style {
            DumpStyle::Custom | DumpStyle::Local => {
                if path.contains('*') {
                    return Err("dump custom with '*' in the file name (one file per step) is not supported; use custom/vtk for that".into());
                }
                Some(BufWriter::new(File::create(&path).map_err(|e| format!("cannot open dump file '{path}': {e}"))?))
            }
            DumpStyle::MeshStl | DumpStyle::MeshVtk { .. } | DumpStyle::LocalGranVtk => None,
            DumpStyle::Vtk { .. } => {
                if columns.is_empty() {
                    return Err("No dump custom/vtk arguments specified".into());
                }
                None
            }
        };
        Ok(DumpCustom {
            id: args[0].clone(),
            groupbit,
            style,
            every,
            path,
            names: args[5..].to_vec(),
            columns,
            formats: None,
            sort_id: false,
            first: false,
            file,
            last_step: None,
        })
    }

    /// A dump without atom columns: `names` holds mesh fix IDs, or the compute's ID of a
    /// local/gran/vtk dump.
    fn named(id: &str, groupbit: u32, style: DumpStyle, every: u64, path: String, meshes: Vec<String>) -> DumpCustom {
        DumpCustom {
            id: id.to_string(),
            groupbit,
            style,
            every,
            path,
            names: meshes,
            columns: Vec::new(),
            formats: None,
            sort_id: false,
            first: false,
            file: None,
            last_step: None,
        }
    }

    /// `dump_modify ID keyword value ...`.
    pub fn modify(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        if args.is_empty() {
            return Err("dump_modify needs a keyword".into());
        }
        while i < args.len() {
            let value = args.get(i + 1).ok_or_else(|| format!("dump_modify {} needs a value", args[i]))?;
            match args[i].as_str() {
                "format" => {
                    let formats: Vec<String> = value.split_whitespace().map(String::from).collect();
                    if formats.len() != self.columns.len() {
                        return Err(format!("dump_modify format has {} conversions for {} columns", formats.len(), self.columns.len()));
                    }
                    self.formats = Some(formats);
                }
                "sort" => {
                    self.sort_id = match value.as_str() {
                        "id" => true,
                        "off" => false,
                        other => return Err(format!("dump_modify sort '{other}' is not supported (id, off)")),
                    }
                }
                "first" => self.first = crate::scene::parse::on_off(value, "dump_modify first")?,
                "flush" => {
                    crate::scene::parse::on_off(value, "dump_modify flush")?;
                }
                other => return Err(format!("dump_modify keyword '{other}' is not supported (format, sort, first, flush)")),
            }
            i += 2;
        }
        Ok(())
    }

    /// Whether a snapshot is due at `step` (`setup`: the start of a run, LIGGGHTS'
    /// Output::setup, which also honours `first yes` once).
    pub fn due(&self, step: u64, setup: bool) -> bool {
        if self.last_step == Some(step) {
            return false;
        }
        step % self.every == 0 || (setup && self.first && self.last_step.is_none())
    }

    /// The per-atom computes the columns need, in column order.
    pub fn compute_columns(&self) -> Vec<(String, Option<usize>)> {
        self.columns
            .iter()
            .filter_map(|c| match c {
                Column::Compute(id, k) => Some((id.clone(), *k)),
                _ => None,
            })
            .collect()
    }

    /// Write the snapshot of `step`; `computed` holds the per-atom compute columns, in the
    /// order of [`DumpCustom::compute_columns`].
    pub fn write(&mut self, scene: &Scene, step: u64, computed: &[Vec<f64>]) -> Result<(), String> {
        self.last_step = Some(step);
        if self.style == DumpStyle::MeshStl {
            return self.write_stl(scene, step);
        }
        if self.style == DumpStyle::Local {
            let n = computed.first().map_or(0, |c| c.len());
            let mut next_compute = 0;
            let mut table = Vec::with_capacity(self.columns.len());
            for c in &self.columns {
                table.push(match c {
                    Column::Index => (1..=n).map(|k| k as f64).collect(),
                    _ => {
                        let values = computed.get(next_compute).ok_or("dump: internal error: missing compute column")?.clone();
                        next_compute += 1;
                        values
                    }
                });
            }
            return self.write_text(scene, step, &table, "ENTRIES");
        }
        if let DumpStyle::MeshVtk { stress, wear } = self.style {
            return self.write_mesh_vtk(scene, step, stress, wear);
        }
        let p = &scene.particles;
        let mut members: Vec<usize> = (0..p.len()).filter(|&i| p.mask[i] & self.groupbit != 0).collect();
        if self.sort_id {
            members.sort_by_key(|&i| p.id[i]);
        }
        // Every column as numbers, by atom.
        let mut next_compute = 0;
        let mut table: Vec<Vec<f64>> = Vec::with_capacity(self.columns.len());
        for c in &self.columns {
            table.push(match c {
                Column::Attr(a) => members.iter().map(|&i| a.value(scene, i)).collect(),
                Column::Image(d) => members.iter().map(|&i| p.image[i][*d] as f64).collect(),
                Column::Index => (1..=members.len()).map(|k| k as f64).collect(),
                Column::Compute(..) => {
                    let values = computed.get(next_compute).ok_or("dump: internal error: missing compute column")?;
                    next_compute += 1;
                    members.iter().map(|&i| values[i]).collect()
                }
            });
        }
        match self.style {
            DumpStyle::Custom => self.write_text(scene, step, &table, "ATOMS"),
            DumpStyle::Vtk { xml } => self.write_vtk(scene, step, &table, xml),
            DumpStyle::MeshStl | DumpStyle::MeshVtk { .. } | DumpStyle::Local | DumpStyle::LocalGranVtk => Ok(()),
        }
    }

    /// The snapshot of a `local/gran/vtk` dump: `columns` are the compute's (by column, a
    /// value per contact), `layout` says where the positions and arrays are.
    pub fn write_local_gran_vtk(&mut self, step: u64, layout: &LocalVtkLayout, columns: &[Vec<f64>]) -> Result<(), String> {
        self.last_step = Some(step);
        let (path, _) = vtk_paths(&self.path, step);
        let text = local_gran_vtk(layout, columns);
        std::fs::write(&path, text).map_err(|e| format!("dump {}: cannot write '{path}': {e}", self.id))
    }

    /// The meshes as legacy VTK poly data: three points per triangle, one polygon each, and
    /// the cell data asked for (`normal_stress_average`, `shear_stress_average`, `wear`, as
    /// LIGGGHTS names them; 0 where a mesh does not track the quantity).
    fn write_mesh_vtk(&mut self, scene: &Scene, step: u64, stress: bool, wear: bool) -> Result<(), String> {
        let num = |v: f64| eepa_deck::format_g(v, 17);
        let mut meshes = Vec::new();
        for id in &self.names {
            meshes.push(&scene.meshes[scene.mesh_index(id).ok_or_else(|| format!("dump {}: mesh fix '{id}' is gone", self.id))?]);
        }
        let ntri: usize = meshes.iter().map(|m| m.tris.len()).sum();
        let mut s = format!("# vtk DataFile Version 3.0\neepa-dem dump {} step {step}\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", self.id, 3 * ntri);
        for m in &meshes {
            for t in &m.tris {
                for n in &t.node {
                    s.push_str(&format!("{} {} {}\n", num(n[0]), num(n[1]), num(n[2])));
                }
            }
        }
        s.push_str(&format!("POLYGONS {ntri} {}\n", 4 * ntri));
        for k in 0..ntri {
            s.push_str(&format!("3 {} {} {}\n", 3 * k, 3 * k + 1, 3 * k + 2));
        }
        s.push_str(&format!("CELL_DATA {ntri}\n"));
        let mut array = |name: &str, value: &dyn Fn(&crate::scene::mesh::Mesh, usize) -> f64| {
            s.push_str(&format!("SCALARS {name} double 1\nLOOKUP_TABLE default\n"));
            for m in &meshes {
                for k in 0..m.tris.len() {
                    s.push_str(&num(value(m, k)));
                    s.push('\n');
                }
            }
        };
        if stress {
            array("normal_stress_average", &|m, k| m.sigma_n.get(k).copied().unwrap_or(0.0));
            array("shear_stress_average", &|m, k| m.sigma_t.get(k).copied().unwrap_or(0.0));
        }
        if wear {
            array("wear", &|m, k| m.wear.as_ref().and_then(|w| w.total.get(k)).copied().unwrap_or(0.0));
        }
        let (path, _) = vtk_paths(&self.path, step);
        write_whole(&path, &s)
    }

    /// DumpMeshSTL: every triangle's normal and nodes with `%g`, mesh by mesh.
    fn write_stl(&mut self, scene: &Scene, step: u64) -> Result<(), String> {
        let g = |v: f64| eepa_deck::format_g(v, 6);
        let mut text = String::from("solid LIGGGHTS_STL_EXPORT\n");
        for id in &self.names {
            let k = scene.mesh_index(id).ok_or_else(|| format!("dump {}: mesh fix '{id}' is gone", self.id))?;
            for t in &scene.meshes[k].tris {
                let n = t.normal;
                text.push_str(&format!("  facet normal {} {} {}\n    outer loop\n", g(n[0]), g(n[1]), g(n[2])));
                for v in &t.node {
                    text.push_str(&format!("      vertex {} {} {}\n", g(v[0]), g(v[1]), g(v[2])));
                }
                text.push_str("    endloop\n  endfacet\n");
            }
        }
        text.push_str("endsolid LIGGGHTS_STL_EXPORT\n");
        write_whole(&self.path.replacen('*', &step.to_string(), 1), &text)
    }

    /// LAMMPS' text dump of `table` (by column), `label` ATOMS or ENTRIES.
    fn write_text(&mut self, scene: &Scene, step: u64, table: &[Vec<f64>], label: &str) -> Result<(), String> {
        let n = table.first().map_or(0, |c| c.len());
        let mut text = String::new();
        text.push_str(&format!("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {label}\n{n}\n"));
        let (lo, hi, b) = match &scene.domain {
            Some(d) => (d.lo, d.hi, d.boundary),
            None => ([0.0; 3], [0.0; 3], [[Boundary::Fixed; 2]; 3]),
        };
        let letter = |b: Boundary| match b {
            Boundary::Fixed => 'f',
            Boundary::Shrink => 's',
            Boundary::ShrinkMin => 'm',
            Boundary::Periodic => 'p',
        };
        text.push_str("ITEM: BOX BOUNDS");
        for side in b {
            text.push_str(&format!(" {}{}", letter(side[0]), letter(side[1])));
        }
        text.push('\n');
        for d in 0..3 {
            text.push_str(&format!("{} {}\n", eepa_deck::format_g(lo[d], 6), eepa_deck::format_g(hi[d], 6)));
        }
        text.push_str(&format!("ITEM: {label} "));
        for name in &self.names {
            text.push_str(name);
            text.push(' ');
        }
        text.push('\n');
        for row in 0..n {
            for (k, c) in self.columns.iter().enumerate() {
                let fmt = match &self.formats {
                    Some(f) => f[k].as_str(),
                    None if c.is_int() => "%d",
                    None => "%g",
                };
                text.push_str(&format_spec(fmt, table[k][row])?);
                text.push(' ');
            }
            text.push('\n');
        }
        let err = |e: std::io::Error| format!("dump {}: cannot write '{}': {e}", self.id, self.path);
        let file = self.file.as_mut().ok_or("dump: internal error: no file")?;
        file.write_all(text.as_bytes()).map_err(err)?;
        file.flush().map_err(err)
    }

    /// The arrays of a VTK file: (name, components, values by atom × component, integer?).
    fn vtk_arrays(&self, table: &[Vec<f64>]) -> Vec<(String, usize, Vec<f64>, bool)> {
        let mut out = Vec::new();
        let mut k = 0;
        while k < self.columns.len() {
            let name = &self.names[k];
            // A vector when the three components follow each other in x, y, z order.
            let triple = ["vx", "fx", "omegax", "tqx"].contains(&name.as_str())
                && k + 2 < self.names.len()
                && self.names[k + 1] == format!("{}y", &name[..name.len() - 1])
                && self.names[k + 2] == format!("{}z", &name[..name.len() - 1]);
            if matches!(name.as_str(), "x" | "y" | "z") {
                k += 1;
                continue;
            }
            if triple {
                let n = table[k].len();
                let mut v = Vec::with_capacity(3 * n);
                for i in 0..n {
                    v.extend([table[k][i], table[k + 1][i], table[k + 2][i]]);
                }
                out.push((name[..name.len() - 1].to_string(), 3, v, false));
                k += 3;
            } else {
                out.push((name.clone(), 1, table[k].clone(), self.columns[k].is_int()));
                k += 1;
            }
        }
        out
    }

    fn write_vtk(&mut self, scene: &Scene, step: u64, table: &[Vec<f64>], xml: bool) -> Result<(), String> {
        let p = &scene.particles;
        let mut members: Vec<usize> = (0..p.len()).filter(|&i| p.mask[i] & self.groupbit != 0).collect();
        if self.sort_id {
            members.sort_by_key(|&i| p.id[i]);
        }
        let n = members.len();
        let num = |v: f64| eepa_deck::format_g(v, 17);
        let arrays = self.vtk_arrays(table);
        let mut s = String::new();
        if !xml {
            s.push_str("# vtk DataFile Version 3.0\n");
            s.push_str(&format!("eepa-dem dump {} step {step}\nASCII\nDATASET POLYDATA\n", self.id));
            s.push_str(&format!("POINTS {n} double\n"));
            for &i in &members {
                s.push_str(&format!("{} {} {}\n", num(p.x[i][0]), num(p.x[i][1]), num(p.x[i][2])));
            }
            s.push_str(&format!("VERTICES {n} {}\n", 2 * n));
            for j in 0..n {
                s.push_str(&format!("1 {j}\n"));
            }
            s.push_str(&format!("POINT_DATA {n}\n"));
            for (name, ncomp, values, int) in &arrays {
                let ty = if *int { "int" } else { "double" };
                if *ncomp == 3 {
                    s.push_str(&format!("VECTORS {name} {ty}\n"));
                } else {
                    s.push_str(&format!("SCALARS {name} {ty} 1\nLOOKUP_TABLE default\n"));
                }
                for row in values.chunks(*ncomp) {
                    let words: Vec<String> = row.iter().map(|&v| if *int { format!("{}", v as i64) } else { num(v) }).collect();
                    s.push_str(&words.join(" "));
                    s.push('\n');
                }
            }
        } else {
            s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
            s.push_str(&format!("<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"));
            s.push_str("<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
            for &i in &members {
                s.push_str(&format!("{} {} {}\n", num(p.x[i][0]), num(p.x[i][1]), num(p.x[i][2])));
            }
            s.push_str("</DataArray>\n</Points>\n<PointData>\n");
            for (name, ncomp, values, int) in &arrays {
                let ty = if *int { "Int32" } else { "Float64" };
                s.push_str(&format!("<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{ncomp}\" format=\"ascii\">\n"));
                for row in values.chunks(*ncomp) {
                    let words: Vec<String> = row.iter().map(|&v| if *int { format!("{}", v as i64) } else { num(v) }).collect();
                    s.push_str(&words.join(" "));
                    s.push('\n');
                }
                s.push_str("</DataArray>\n");
            }
            s.push_str("</PointData>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
            for j in 0..n {
                s.push_str(&format!("{j}\n"));
            }
            s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
            for j in 0..n {
                s.push_str(&format!("{}\n", j + 1));
            }
            s.push_str("</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
        }
        let (path, box_path) = vtk_paths(&self.path, step);
        write_whole(&path, &s)?;
        if let Some(d) = &scene.domain {
            let mut b = String::new();
            b.push_str("# vtk DataFile Version 3.0\neepa-dem simulation box\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n");
            for (d_i, axis) in ["X", "Y", "Z"].iter().enumerate() {
                b.push_str(&format!("{axis}_COORDINATES 2 double\n{} {}\n", num(d.lo[d_i]), num(d.hi[d_i])));
            }
            let box_path = if xml { box_path.replace(".vtp", ".vtk") } else { box_path };
            write_whole(&box_path, &b)?;
        }
        Ok(())
    }
}

/// LIGGGHTS' contacts file (DumpLocalGran::buf2arrays, written by VTK's legacy poly data
/// writer, file version 5.1): per contact the points x1, x2 (and the contact point) as
/// floats, a line x1–x2 (and x1–cp, x2–cp, each repeating the contact's cell values), then the
/// cell arrays as doubles. VTK prints floats `%g`, doubles `%.11g`, ids as integers, each
/// followed by a space, nine to a line, and ends every list with a newline; an empty
/// snapshot has its points header only, and without arrays there is no CELL_DATA.
fn local_gran_vtk(layout: &LocalVtkLayout, columns: &[Vec<f64>]) -> String {
    use eepa_deck::format_g;
    let rows = columns.first().map_or(0, |c| c.len());
    let cells_per_row = if layout.contact_point.is_some() { 3 } else { 1 };
    let mut s = String::from("# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\nDATASET POLYDATA\n");
    let point = |r: usize, at: usize| (0..3).map(move |d| columns[at + d][r]);
    let mut points = Vec::with_capacity(rows * 9);
    for r in 0..rows {
        points.extend(point(r, layout.points).chain(point(r, layout.points + 3)));
        if let Some(cp) = layout.contact_point {
            points.extend(point(r, cp));
        }
    }
    s.push_str(&format!("POINTS {} float\n", points.len() / 3));
    vtk_list(&mut s, points.iter().map(|&v| format_g(v as f32 as f64, 6)));
    let cells = rows * cells_per_row;
    if cells == 0 {
        return s;
    }
    s.push_str(&format!("LINES {} {}\nOFFSETS vtktypeint64\n", cells + 1, 2 * cells));
    vtk_list(&mut s, (0..=cells).map(|k| (2 * k).to_string()));
    s.push_str("CONNECTIVITY vtktypeint64\n");
    let ends = |r: usize| -> Vec<usize> {
        if cells_per_row == 3 {
            let b = 3 * r;
            vec![b, b + 1, b, b + 2, b + 1, b + 2]
        } else {
            vec![2 * r, 2 * r + 1]
        }
    };
    vtk_list(&mut s, (0..rows).flat_map(ends).map(|k| k.to_string()));
    if layout.arrays.is_empty() {
        return s;
    }
    s.push_str(&format!("CELL_DATA {cells}\nFIELD FieldData {}\n", layout.arrays.len()));
    for &(name, n, at) in &layout.arrays {
        s.push_str(&format!("{name} {n} {cells} double\n"));
        let tuple = |r: usize| (0..n).map(move |c| columns[at + c][r]);
        vtk_list(&mut s, (0..rows).flat_map(|r| (0..cells_per_row).flat_map(move |_| tuple(r))).map(|v| format_g(v, 11)));
    }
    s
}

/// One of VTK's ASCII value lists: each value and a space, a newline after every ninth and
/// one at the end.
fn vtk_list(s: &mut String, values: impl Iterator<Item = String>) {
    for (j, v) in values.enumerate() {
        s.push_str(&v);
        s.push(' ');
        if (j + 1) % 9 == 0 {
            s.push('\n');
        }
    }
    s.push('\n');
}

/// The file of one VTK snapshot, and its box file (LIGGGHTS' DumpCustomVTK::setFileCurrent:
/// `dump*.vtk` → `dump100.vtk`, `dumpboundingBox_100.vtk`; without `*`, `d.vtk`,
/// `d_boundingBox.vtk`).
fn vtk_paths(pattern: &str, step: u64) -> (String, String) {
    match pattern.split_once('*') {
        Some((head, tail)) => (format!("{head}{step}{tail}"), format!("{head}boundingBox_{step}{tail}")),
        None => {
            let dot = pattern.rfind('.').unwrap_or(pattern.len());
            (pattern.to_string(), format!("{}_boundingBox{}", &pattern[..dot], &pattern[dot..]))
        }
    }
}

/// Write a file whole: to a temporary name, then renamed, so a stopped run never leaves half
/// a snapshot.
fn write_whole(path: &str, text: &str) -> Result<(), String> {
    let tmp = format!("{path}.part");
    std::fs::write(&tmp, text).map_err(|e| format!("cannot write dump file '{path}': {e}"))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot write dump file '{path}': {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vtk_file_names_follow_liggghts() {
        assert_eq!(vtk_paths("post/d*.vtk", 100), ("post/d100.vtk".into(), "post/dboundingBox_100.vtk".into()));
        assert_eq!(vtk_paths("d.vtk", 7), ("d.vtk".into(), "d_boundingBox.vtk".into()));
    }
}
