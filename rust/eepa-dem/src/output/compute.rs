//! Computes: named measurements of the scene, read by thermo output, formulas and dumps as
//! `c_ID` (global) or per atom. A compute implements [`Compute`]:
//!
//! - `erotate/sphere`: Σ ½ I ω², I = 0.4 m R² (compute_erotate_sphere.cpp);
//! - `contact/atom [skin S]`: per atom, the number of spheres within Ri + Rj + S of it
//!   (compute_contact_atom.cpp: a fresh list, distance ≤ sum of radii);
//! - `property/atom f1 f2 ...`: per-atom quantities (radius, mass, x, vz, ...), one column
//!   per field (`c_ID[k]` with several);
//! - `pair/gran/local ...`: per touching pair (local rows), see [`PairGranLocal`];
//! - `reduce sum|min|max|ave in1 in2 ...` (compute_reduce.cpp): over the group, of x y z vx vy
//!   vz fx fy fz or a per-atom compute `c_ID` / `c_ID[k]`; a global scalar with one input, a
//!   vector with several. `ave` divides the sum by the group's atom count; min and max of an
//!   empty group are ±1e20.

use eepa_law::Vec3;

use crate::scene::particles::INERTIA;
use crate::scene::Scene;

/// What a compute reads: the scene, and the other computes (`reduce` of `c_ID`).
pub struct ComputeView<'a> {
    pub scene: &'a Scene,
    pub computes: &'a [Box<dyn Compute>],
}

pub trait Compute {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// `c_ID`.
    fn scalar(&self, _engine: &ComputeView) -> Result<f64, String> {
        Err(format!("compute {} ({}) has no global scalar", self.id(), self.style()))
    }
    /// `c_ID[i]`, 1-based.
    fn vector(&self, _index: usize, _engine: &ComputeView) -> Result<f64, String> {
        Err(format!("compute {} ({}) has no global vector", self.id(), self.style()))
    }
    /// Length of the global vector (LIGGGHTS' size_vector); 0 without one.
    fn vector_len(&self) -> usize {
        0
    }
    /// Number of per-atom columns: None without per-atom values, Some(0) for one value per
    /// atom (LIGGGHTS' size_peratom_cols), Some(n) for n columns.
    fn peratom_columns(&self) -> Option<usize> {
        None
    }
    /// Per-atom values by particle index: the column `column` (1-based; None for a
    /// one-column compute).
    fn peratom(&self, _engine: &ComputeView, _column: Option<usize>) -> Result<Vec<f64>, String> {
        Err(format!("compute {} ({}) does not calculate per-atom values", self.id(), self.style()))
    }
    /// The pair contacts' compute, whose local rows `dump local` writes.
    fn as_pair_local(&self) -> Option<&PairGranLocal> {
        None
    }
}

/// `compute ID all erotate/sphere`.
pub struct ErotateSphere {
    pub id: String,
    pub groupbit: u32,
}

impl Compute for ErotateSphere {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "erotate/sphere"
    }
    fn scalar(&self, engine: &ComputeView) -> Result<f64, String> {
        Ok(rotational_energy(engine.scene, self.groupbit))
    }
}

/// Rotational kinetic energy Σ ½ I ω², I = 0.4 m R², of group `groupbit`, in
/// compute_erotate_sphere.cpp's operations (thermo `erotate` too).
pub fn rotational_energy(scene: &Scene, groupbit: u32) -> f64 {
    let p = &scene.particles;
    let mut sum = 0.0;
    for i in 0..p.len() {
        if p.mask[i] & groupbit != 0 {
            let w = p.omega[i];
            sum += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * p.radius[i] * p.radius[i] * p.mass[i];
        }
    }
    sum * (0.5 * 1.0 * INERTIA)
}

/// Translational kinetic energy Σ ½ m v² of group `groupbit` (compute_ke.cpp; thermo `ke`).
pub fn kinetic_energy(scene: &Scene, groupbit: u32) -> f64 {
    let p = &scene.particles;
    let mut sum = 0.0;
    for i in 0..p.len() {
        if p.mask[i] & groupbit != 0 {
            let v = p.v[i];
            sum += p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
    }
    sum * (0.5 * 1.0)
}

/// `compute ID group contact/atom [skin S]`.
pub struct ContactAtom {
    pub id: String,
    pub groupbit: u32,
    /// m.
    pub skin: f64,
}

impl ContactAtom {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<ContactAtom, String> {
        let skin = match args {
            [] => 0.0,
            [k, v] if k == "skin" => crate::scene::parse::number(v, "contact/atom skin")?,
            [k, ..] if k != "skin" => return Err(format!("compute contact/atom: expecting keyword 'skin', got '{k}'")),
            _ => return Err("expected 'compute ID group contact/atom [skin S]'".into()),
        };
        Ok(ContactAtom { id: id.to_string(), groupbit, skin })
    }
}

impl Compute for ContactAtom {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "contact/atom"
    }
    fn peratom_columns(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&self, engine: &ComputeView, _column: Option<usize>) -> Result<Vec<f64>, String> {
        if engine.scene.pair_style.is_none() {
            return Err("Compute contact/atom requires a pair style be defined".into());
        }
        let p = &engine.scene.particles;
        let mut count = vec![0.0; p.len()];
        // The half list of a fresh build, tallied for both when i is in the group. With
        // periodic sides it runs over the particles and their images: a pair across a side is
        // listed at each of its particles, which counts it (its image's count is dropped).
        let joint = engine.scene.images.as_ref().map(|im| im.with_particles(p));
        let (x, radius, nlocal) = match &joint {
            Some(im) => (&im.x[..], &im.radius[..], im.nlocal),
            None => (&p.x[..], &p.radius[..], p.len()),
        };
        for [i, j] in crate::step::neighbour::build_pairs(x, radius, self.skin) {
            let (i, j) = (i as usize, j as usize);
            if i < nlocal && p.mask[i] & self.groupbit != 0 {
                count[i] += 1.0;
                if j < nlocal {
                    count[j] += 1.0;
                }
            }
        }
        Ok(count)
    }
}

/// A per-atom quantity of the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attribute {
    Id,
    Type,
    X(usize),
    /// xu, yu, zu: the position unwrapped across periodic sides, x + image · L.
    Unwrapped(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
    Radius,
    Diameter,
    Mass,
    Density,
}

impl Attribute {
    pub fn parse(name: &str) -> Option<Attribute> {
        Some(match name {
            "id" => Attribute::Id,
            "type" => Attribute::Type,
            "x" => Attribute::X(0),
            "y" => Attribute::X(1),
            "z" => Attribute::X(2),
            "xu" => Attribute::Unwrapped(0),
            "yu" => Attribute::Unwrapped(1),
            "zu" => Attribute::Unwrapped(2),
            "vx" => Attribute::V(0),
            "vy" => Attribute::V(1),
            "vz" => Attribute::V(2),
            "fx" => Attribute::F(0),
            "fy" => Attribute::F(1),
            "fz" => Attribute::F(2),
            "omegax" => Attribute::Omega(0),
            "omegay" => Attribute::Omega(1),
            "omegaz" => Attribute::Omega(2),
            "tqx" => Attribute::Torque(0),
            "tqy" => Attribute::Torque(1),
            "tqz" => Attribute::Torque(2),
            "radius" => Attribute::Radius,
            "diameter" => Attribute::Diameter,
            "mass" => Attribute::Mass,
            "density" => Attribute::Density,
            _ => return None,
        })
    }

    pub fn value(self, scene: &Scene, i: usize) -> f64 {
        let p = &scene.particles;
        match self {
            Attribute::Id => p.id[i] as f64,
            Attribute::Type => p.kind[i] as f64,
            Attribute::X(d) => p.x[i][d],
            Attribute::Unwrapped(d) => {
                let period = scene.domain.as_ref().map_or(0.0, |b| b.hi[d] - b.lo[d]);
                p.x[i][d] + p.image[i][d] as f64 * period
            }
            Attribute::V(d) => p.v[i][d],
            Attribute::F(d) => p.f[i][d],
            Attribute::Omega(d) => p.omega[i][d],
            Attribute::Torque(d) => p.torque[i][d],
            Attribute::Radius => p.radius[i],
            Attribute::Diameter => 2.0 * p.radius[i],
            Attribute::Mass => p.mass[i],
            Attribute::Density => p.density[i],
        }
    }
}

/// `compute ID group property/atom f1 f2 ...`.
pub struct PropertyAtom {
    pub id: String,
    pub groupbit: u32,
    pub fields: Vec<Attribute>,
}

impl PropertyAtom {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<PropertyAtom, String> {
        if args.is_empty() {
            return Err("compute property/atom needs at least one attribute".into());
        }
        let fields = args
            .iter()
            .map(|a| Attribute::parse(a).ok_or_else(|| format!("compute property/atom attribute '{a}' is not supported")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PropertyAtom { id: id.to_string(), groupbit, fields })
    }
}

impl Compute for PropertyAtom {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "property/atom"
    }
    fn peratom_columns(&self) -> Option<usize> {
        Some(if self.fields.len() == 1 { 0 } else { self.fields.len() })
    }
    fn peratom(&self, engine: &ComputeView, column: Option<usize>) -> Result<Vec<f64>, String> {
        let field = match (column, self.fields.len()) {
            (None, 1) => self.fields[0],
            (Some(k), n) if n > 1 && (1..=n).contains(&k) => self.fields[k - 1],
            _ => return Err(format!("compute {}: column {column:?} does not exist", self.id)),
        };
        let p = &engine.scene.particles;
        // Atoms outside the group read 0, as in LIGGGHTS.
        Ok((0..p.len()).map(|i| if p.mask[i] & self.groupbit != 0 { field.value(&engine.scene, i) } else { 0.0 }).collect())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceMode {
    Sum,
    Min,
    Max,
    Ave,
}

/// One input of compute reduce.
#[derive(Clone, Debug, PartialEq)]
pub enum ReduceInput {
    Attribute(Attribute),
    /// A per-atom compute and its column.
    Compute(String, Option<usize>),
}

/// `compute ID group reduce MODE input ...`.
pub struct Reduce {
    pub id: String,
    pub groupbit: u32,
    pub mode: ReduceMode,
    pub inputs: Vec<ReduceInput>,
}

impl Reduce {
    /// `computes` finds an existing compute's per-atom column count.
    pub fn parse(id: &str, groupbit: u32, args: &[String], computes: &dyn Fn(&str) -> Option<Option<usize>>) -> Result<Reduce, String> {
        if args.len() < 2 {
            return Err("expected 'compute ID group reduce sum|min|max|ave input ...'".into());
        }
        let mode = match args[0].as_str() {
            "sum" => ReduceMode::Sum,
            "min" => ReduceMode::Min,
            "max" => ReduceMode::Max,
            "ave" => ReduceMode::Ave,
            other => return Err(format!("compute reduce mode '{other}' is not one of sum, min, max, ave")),
        };
        let mut inputs = Vec::new();
        for a in &args[1..] {
            // LIGGGHTS' reduce takes positions, velocities and forces directly; other
            // per-atom quantities come through compute property/atom.
            let direct = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];
            if direct.contains(&a.as_str()) {
                inputs.push(ReduceInput::Attribute(Attribute::parse(a).expect("listed attribute")));
                continue;
            }
            if let Some(body) = a.strip_prefix("c_") {
                let (cid, col) = match body.split_once('[') {
                    Some((cid, rest)) => {
                        let k = rest
                            .strip_suffix(']')
                            .and_then(|k| k.parse::<usize>().ok())
                            .filter(|&k| k > 0)
                            .ok_or_else(|| format!("compute reduce: malformed input '{a}'"))?;
                        (cid, Some(k))
                    }
                    None => (body, None),
                };
                let cols = computes(cid).ok_or_else(|| format!("Compute ID '{cid}' for compute reduce does not exist"))?;
                match (cols, col) {
                    (None, _) => return Err(format!("Compute reduce compute '{cid}' does not calculate per-atom values")),
                    (Some(0), Some(_)) => return Err(format!("Compute reduce compute '{cid}' does not calculate a per-atom array")),
                    (Some(n), None) if n > 0 => return Err(format!("Compute reduce compute '{cid}' does not calculate a per-atom vector (use c_{cid}[k])")),
                    (Some(n), Some(k)) if k > n => return Err(format!("Compute reduce compute '{cid}' array is accessed out-of-range")),
                    _ => {}
                }
                inputs.push(ReduceInput::Compute(cid.to_string(), col));
                continue;
            }
            if a == "radius" || a == "mass" || a == "diameter" {
                return Err(format!("compute reduce input '{a}' is not supported by LIGGGHTS 3.8: use 'compute P all property/atom {a}' and reduce c_P"));
            }
            return Err(format!("compute reduce input '{a}' is not supported (x y z vx vy vz fx fy fz c_ID c_ID[k])"));
        }
        Ok(Reduce { id: id.to_string(), groupbit, mode, inputs })
    }

    fn one(&self, engine: &ComputeView, k: usize) -> Result<f64, String> {
        let p = &engine.scene.particles;
        let values: Vec<f64> = match &self.inputs[k] {
            ReduceInput::Attribute(a) => (0..p.len()).map(|i| a.value(&engine.scene, i)).collect(),
            ReduceInput::Compute(cid, col) => {
                let c = engine.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("compute '{cid}' does not exist"))?;
                c.peratom(engine, *col)?
            }
        };
        let mut one = match self.mode {
            ReduceMode::Sum | ReduceMode::Ave => 0.0,
            ReduceMode::Min => 1.0e20,
            ReduceMode::Max => -1.0e20,
        };
        let mut n = 0usize;
        for (i, &v) in values.iter().enumerate() {
            if p.mask[i] & self.groupbit == 0 {
                continue;
            }
            n += 1;
            match self.mode {
                ReduceMode::Sum | ReduceMode::Ave => one += v,
                ReduceMode::Min => {
                    if v < one {
                        one = v
                    }
                }
                ReduceMode::Max => {
                    if v > one {
                        one = v
                    }
                }
            }
        }
        if self.mode == ReduceMode::Ave && n > 0 {
            one /= n as f64;
        }
        Ok(one)
    }
}

impl Compute for Reduce {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "reduce"
    }
    fn scalar(&self, engine: &ComputeView) -> Result<f64, String> {
        if self.inputs.len() != 1 {
            return Err(format!("compute {} reduces {} inputs: it has a global vector (c_{}[i]), no scalar", self.id, self.inputs.len(), self.id));
        }
        self.one(engine, 0)
    }
    fn vector_len(&self) -> usize {
        if self.inputs.len() > 1 { self.inputs.len() } else { 0 }
    }
    fn vector(&self, index: usize, engine: &ComputeView) -> Result<f64, String> {
        if self.inputs.len() == 1 {
            return Err(format!("compute {} reduces one input: it has a global scalar (c_{}), no vector", self.id, self.id));
        }
        if index == 0 || index > self.inputs.len() {
            return Err(format!("compute {} has a global vector of {} values, index {index} is out of range", self.id, self.inputs.len()));
        }
        self.one(engine, index - 1)
    }
}

/// What `dump local/gran/vtk` writes of a pair/gran/local compute (column offsets).
#[derive(Clone, Debug, PartialEq)]
pub struct LocalVtkLayout {
    /// The first of the six position columns (x1, then x2).
    pub points: usize,
    /// The contact point's three columns (`contactPoint`).
    pub contact_point: Option<usize>,
    /// Cell arrays: VTK name, components, first column.
    pub arrays: Vec<(&'static str, usize, usize)>,
}

/// `compute ID group pair/gran/local [pos] [vel] [id] [force] [force_normal]
/// [force_tangential] [torque] [torque_normal] [torque_tangential] [history] [contactArea]
/// [delta] [contactPoint]` (compute_pair_gran_local.cpp): one row per touching pair of the
/// group, its columns in LIGGGHTS' fixed order whatever the order of the keywords; without
/// keywords pos, vel, id, force, torque, history and contactArea. The force and torque are
/// the contact's on the first sphere, evaluated anew at output time (`step::local`).
pub struct PairGranLocal {
    pub id: String,
    pub groupbit: u32,
    fields: Vec<LocalField>,
    /// `compute wall/gran/local`: the same class in LIGGGHTS, over the mesh contacts of the
    /// last mesh wall/gran fix (`wall_columns`).
    pub wall: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum LocalField {
    Pos,
    Vel,
    Id,
    Force,
    ForceNormal,
    ForceTangential,
    Torque,
    TorqueNormal,
    TorqueTangential,
    History,
    ContactArea,
    Delta,
    ContactPoint,
}

impl PairGranLocal {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<PairGranLocal, String> {
        use LocalField::*;
        let mut fields = Vec::new();
        for a in args {
            fields.push(match a.as_str() {
                "pos" => Pos,
                "vel" => Vel,
                "id" => Id,
                "force" => Force,
                "force_normal" => ForceNormal,
                "force_tangential" => ForceTangential,
                "torque" => Torque,
                "torque_normal" => TorqueNormal,
                "torque_tangential" => TorqueTangential,
                "history" => History,
                "contactArea" => ContactArea,
                "delta" => Delta,
                "contactPoint" => ContactPoint,
                "verbose" => continue,
                w @ ("heatFlux" | "ms_id") => return Err(format!("compute pair/gran/local '{w}' is not supported (no heat conduction or multisphere in the mini-solver)")),
                "extraSurfDistance" => return Err("compute pair/gran/local: this keyword is deprecated; neighbor->contactDistanceFactor is now used directly".into()),
                other => return Err(format!("compute pair/gran/local: illegal/unrecognized keyword '{other}'")),
            });
        }
        if args.iter().all(|a| a == "verbose") {
            fields = vec![Pos, Vel, Id, Force, Torque, History, ContactArea];
        }
        fields.sort();
        fields.dedup();
        Ok(PairGranLocal { id: id.to_string(), groupbit, fields, wall: false })
    }

    /// Where `dump local/gran/vtk` finds its data in this compute's columns (`history` values
    /// per row), as dump_local_gran.cpp reads them: the two positions as points, the contact
    /// point as a third one, and the cell arrays vel1, vel2, id1, id2, force..., contact_area,
    /// delta (history and the periodic flag are not written). `None` without `pos`.
    pub fn vtk_layout(&self, history: usize) -> Option<LocalVtkLayout> {
        use LocalField::*;
        let mut layout = LocalVtkLayout { points: 0, contact_point: None, arrays: Vec::new() };
        let mut offset = 0;
        let mut has_pos = false;
        for field in &self.fields {
            let (width, arrays): (usize, &[(&'static str, usize, usize)]) = match field {
                Pos => (6, &[]),
                Vel => (6, &[("vel1", 3, 0), ("vel2", 3, 3)]),
                Id => (3, &[("id1", 1, 0), ("id2", 1, 1)]),
                Force => (3, &[("force", 3, 0)]),
                ForceNormal => (3, &[("force_normal", 3, 0)]),
                ForceTangential => (3, &[("force_tangential", 3, 0)]),
                Torque => (3, &[("torque", 3, 0)]),
                TorqueNormal => (3, &[("torque_normal", 3, 0)]),
                TorqueTangential => (3, &[("torque_tangential", 3, 0)]),
                History => (history, &[]),
                ContactArea => (1, &[("contact_area", 1, 0)]),
                Delta => (1, &[("delta", 1, 0)]),
                ContactPoint => (3, &[]),
            };
            match field {
                Pos => (has_pos, layout.points) = (true, offset),
                ContactPoint => layout.contact_point = Some(offset),
                _ => layout.arrays.extend(arrays.iter().map(|&(name, n, at)| (name, n, offset + at))),
            }
            offset += width;
        }
        has_pos.then_some(layout)
    }

    /// The columns of the pairs `pairs` (by column, each one value per row), `history` values
    /// per pair.
    pub fn columns(&self, scene: &Scene, pairs: &[crate::step::local::PairRecord], history: usize) -> Vec<Vec<f64>> {
        use eepa_law::vector::{dot, norm, sub};
        use LocalField::*;
        let p = &scene.particles;
        // With periodic sides j may be an image: its position is the image's, the rest its
        // particle's.
        let joint = scene.images.as_ref().map(|im| im.with_particles(p));
        let (x, v, radius): (&[Vec3], &[Vec3], &[f64]) = match &joint {
            Some(im) => (&im.x, &im.v, &im.radius),
            None => (&p.x, &p.v, &p.radius),
        };
        let home = |k: usize| scene.images.as_ref().map_or(k, |im| im.particle(k));
        let image = |k: usize| k >= p.len();
        // A pair across a side is listed at both particles; LIGGGHTS reports it once, from
        // the particle of higher ID.
        let rows: Vec<&crate::step::local::PairRecord> = pairs
            .iter()
            .filter(|r| p.mask[r.i] & self.groupbit != 0 && p.mask[home(r.j)] & self.groupbit != 0)
            .filter(|r| !image(r.j) || p.id[r.i] > p.id[home(r.j)])
            .collect();
        // Positions are reported wrapped into the box (Domain::remap).
        let wrapped = |k: usize| {
            let mut x = x[k];
            if let Some(d) = scene.domain.as_ref() {
                d.remap(&mut x, &mut [0; 3]);
            }
            x
        };
        let mut cols: Vec<Vec<f64>> = Vec::new();
        let mut push = |values: &mut dyn FnMut(&crate::step::local::PairRecord) -> Vec<f64>, width: usize| push_columns(&mut cols, &rows, width, values);
        // The unit normal from i to j and a vector's parts along it and across it.
        let unit = |r: &crate::step::local::PairRecord| {
            let d = sub(x[r.j], x[r.i]);
            let inv = 1. / norm(d);
            [d[0] * inv, d[1] * inv, d[2] * inv]
        };
        for field in &self.fields {
            match field {
                Pos => push(&mut |r| [wrapped(r.i), wrapped(r.j)].concat(), 6),
                Vel => push(&mut |r| [v[r.i], v[r.j]].concat(), 6),
                Id => push(&mut |r| vec![p.id[r.i] as f64, p.id[home(r.j)] as f64, if image(r.j) { 1.0 } else { 0.0 }], 3),
                Force => push(&mut |r| r.force.to_vec(), 3),
                ForceNormal => push(&mut |r| along(r.force, unit(r)).to_vec(), 3),
                ForceTangential => push(&mut |r| sub(r.force, along(r.force, unit(r))).to_vec(), 3),
                Torque => push(&mut |r| r.torque.to_vec(), 3),
                TorqueNormal => push(&mut |r| along(r.torque, unit(r)).to_vec(), 3),
                TorqueTangential => push(&mut |r| sub(r.torque, along(r.torque, unit(r))).to_vec(), 3),
                History => push(&mut |r| r.history.clone(), history),
                ContactArea => push(
                    &mut |r| {
                        let (ri, rj) = (radius[r.i], radius[r.j]);
                        let d = sub(x[r.i], x[r.j]);
                        let rsq = dot(d, d);
                        let dist = rsq.sqrt();
                        vec![-std::f64::consts::PI / 4. * ((dist - ri - rj) * (dist + ri - rj) * (dist - ri + rj) * (dist + ri + rj)) / rsq]
                    },
                    1,
                ),
                Delta => push(&mut |r| vec![radius[r.i] + radius[r.j] - norm(sub(x[r.i], x[r.j]))], 1),
                ContactPoint => push(
                    &mut |r| {
                        let (ri, rj) = (radius[r.i], radius[r.j]);
                        (0..3).map(|d| (x[r.i][d] * rj + x[r.j][d] * ri) / (ri + rj)).collect()
                    },
                    3,
                ),
            }
        }
        cols
    }
}

impl PairGranLocal {
    /// The columns of the mesh contacts `walls` (ComputePairGranLocal::add_wall_1/2): the
    /// contact point and the centre, the wall's and the sphere's velocity, the mesh's place in
    /// the wall fix, the triangle and the sphere's ID, force and torque on the sphere (and
    /// their parts along the normal from the wall to the sphere and across it), `history`
    /// history values, contact area (R² − r²)π and overlap R − r, r being the distance from
    /// the centre to the contact point.
    pub fn wall_columns(&self, scene: &Scene, walls: &[crate::step::local::WallRecord], history: usize) -> Result<Vec<Vec<f64>>, String> {
        use eepa_law::vector::sub;
        use LocalField::*;
        let p = &scene.particles;
        let rows: Vec<&crate::step::local::WallRecord> = walls.iter().filter(|r| p.mask[r.i] & self.groupbit != 0).collect();
        let mut cols: Vec<Vec<f64>> = Vec::new();
        let mut push = |values: &mut dyn FnMut(&crate::step::local::WallRecord) -> Vec<f64>, width: usize| push_columns(&mut cols, &rows, width, values);
        // r = R − (−gap); the normal from the wall to the centre, en negated: delta / r.
        let dist = |r: &crate::step::local::WallRecord| p.radius[r.i] - -r.gap;
        let normal = |r: &crate::step::local::WallRecord| {
            let rinv = 1.0 / dist(r);
            [r.delta[0] * rinv, r.delta[1] * rinv, r.delta[2] * rinv]
        };
        for field in &self.fields {
            match field {
                Pos => push(&mut |r| { let x = p.x[r.i]; vec![x[0] + r.delta[0], x[1] + r.delta[1], x[2] + r.delta[2], x[0], x[1], x[2]] }, 6),
                Vel => push(&mut |r| [r.wall_velocity, p.v[r.i]].concat(), 6),
                Id => push(&mut |r| vec![r.mesh as f64, r.tri as f64, p.id[r.i] as f64], 3),
                Force => push(&mut |r| r.force.to_vec(), 3),
                ForceNormal => push(&mut |r| along(r.force, normal(r)).to_vec(), 3),
                ForceTangential => push(&mut |r| sub(r.force, along(r.force, normal(r))).to_vec(), 3),
                Torque => push(&mut |r| r.torque.to_vec(), 3),
                TorqueNormal => push(&mut |r| along(r.torque, normal(r)).to_vec(), 3),
                TorqueTangential => push(&mut |r| sub(r.torque, along(r.torque, normal(r))).to_vec(), 3),
                History => push(&mut |r| r.history.clone(), history),
                ContactArea => push(&mut |r| { let (rad, d) = (p.radius[r.i], dist(r)); vec![(rad * rad - d * d) * std::f64::consts::PI] }, 1),
                Delta => push(&mut |r| vec![p.radius[r.i] - (dist(r) * dist(r)).sqrt()], 1),
                ContactPoint => return Err("compute wall/gran/local: 'contactPoint' is not supported (LIGGGHTS writes it for pairs only; 'pos' holds the wall contact point)".into()),
            }
        }
        Ok(cols)
    }
}

/// Append `width` columns to `cols`, filled row by row from `values`.
fn push_columns<R>(cols: &mut Vec<Vec<f64>>, rows: &[&R], width: usize, values: &mut dyn FnMut(&R) -> Vec<f64>) {
    let start = cols.len();
    cols.extend((0..width).map(|_| Vec::with_capacity(rows.len())));
    for r in rows {
        for (k, v) in values(r).into_iter().enumerate() {
            cols[start + k].push(v);
        }
    }
}

/// The part of `v` along the unit vector `n`.
fn along(v: Vec3, n: Vec3) -> Vec3 {
    let m = eepa_law::vector::dot(v, n);
    [n[0] * m, n[1] * m, n[2] * m]
}

impl Compute for PairGranLocal {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        if self.wall { "wall/gran/local" } else { "pair/gran/local" }
    }
    fn as_pair_local(&self) -> Option<&PairGranLocal> {
        Some(self)
    }
}
