//! `fix` and `unfix`: the fix table (style → parser), and the parsers of the fixes whose
//! arguments reach into the scene (wall/gran, mesh/surface, move/mesh).

use super::{arg, Engine, VariableReader};
use crate::scene::materials::GranSpec;
use crate::scene::mesh::Mesh;
use crate::scene::parse::{number, on_off, positive, vec3};
use crate::scene::walls::Primitive;
use crate::step::fix::Fix;
use crate::step::fixes::ave_time::FixAveTime;
use crate::step::fixes::insert::{Insert, ParticleDistribution, ParticleTemplate};
use crate::step::fixes::mesh::{MeshSurface, Motion, MoveMesh};
use crate::step::fixes::print::FixPrint;
use crate::step::fixes::wall_gran::{WallGran, WallTarget};
use crate::step::fixes::{Gravity, NveSphere, PropertyGlobal, RollingPass};

impl Engine {
    pub(super) fn fix(&mut self, args: &[String], vars: Option<VariableReader>) -> Result<(), String> {
        if args.len() < 3 {
            return Err("expected 'fix ID group style args...'".into());
        }
        let (id, group, style, rest) = (args[0].as_str(), args[1].as_str(), args[2].as_str(), &args[3..]);
        let groupbit = self.groupbit(group)?;
        let existing = self.fixes.iter().position(|f| f.id() == id);
        if let Some(k) = existing {
            if self.fixes[k].style() != style {
                return Err(format!("fix {id} exists already with style {}; unfix it first", self.fixes[k].style()));
            }
        }
        let fix: Box<dyn Fix> = match style {
            "property/global" => {
                let name = self.scene.properties.define(id, rest)?;
                Box::new(PropertyGlobal { id: id.into(), name })
            }
            "nve/sphere" => {
                if !rest.is_empty() {
                    return Err(format!("fix nve/sphere keyword '{}' is not supported", rest[0]));
                }
                Box::new(NveSphere { id: id.into(), groupbit, cache: Default::default() })
            }
            "gravity" => Box::new(Gravity::parse(id, groupbit, rest)?),
            "eepa/rolling/implicit" => {
                if group != "all" || !rest.is_empty() {
                    return Err("fix eepa/rolling/implicit takes no arguments and group 'all' (it acts on every sphere nve/sphere integrates): 'fix ID all eepa/rolling/implicit'".into());
                }
                Box::new(RollingPass { id: id.into() })
            }
            "wall/gran" => Box::new(self.wall_gran(id, groupbit, rest)?),
            "mesh/surface" | "mesh/surface/stress" => self.mesh_surface(id, style, rest)?,
            "move/mesh" => Box::new(self.move_mesh(id, rest)?),
            "particletemplate/sphere" => Box::new(ParticleTemplate::parse(id, rest, self.scene.domain()?.ntypes)?),
            "particledistribution/discrete" => {
                let fixes = &self.fixes;
                let template = |tid: &str| fixes.iter().find(|f| f.id() == tid).and_then(|f| f.as_any().downcast_ref::<ParticleTemplate>()).cloned();
                let mut warnings = Vec::new();
                let d = ParticleDistribution::parse(id, rest, template, &mut |w: &str| warnings.push(w.to_string()))?;
                for w in warnings {
                    self.out.warning(&w);
                }
                Box::new(d)
            }
            "insert/rate/region" | "insert/pack" | "insert/stream" => {
                self.scene.domain()?;
                let fixes = &self.fixes;
                let dist = |did: &str| fixes.iter().find(|f| f.id() == did).and_then(|f| f.as_any().downcast_ref::<ParticleDistribution>()).cloned();
                let scene = &self.scene;
                let (region, mesh) = (|r: &str| scene.region(r).is_ok(), |m: &str| scene.mesh_index(m).is_some());
                Box::new(Insert::parse(id, style, groupbit, rest, self.step, self.settings.dt, dist, region, mesh)?)
            }
            "print" => Box::new(FixPrint::parse(id, rest)?),
            "check/timestep/gran" => Box::new(crate::step::fixes::check_timestep::CheckTimestep::parse(id, groupbit, rest)?),
            "ave/time" => {
                let check = |v: &str| -> Result<(), String> {
                    let body = &v[2..];
                    let name = body.split('[').next().unwrap_or(body);
                    match &v[..2] {
                        "c_" => self.computes.iter().find(|c| c.id() == name).map(|_| ()).ok_or_else(|| format!("Compute ID '{name}' for fix ave/time does not exist")),
                        "f_" => self.fixes.iter().find(|f| f.id() == name).map(|_| ()).ok_or_else(|| format!("Fix ID '{name}' for fix ave/time does not exist")),
                        _ => match vars.map(|d| d.variable_is_equal(name)) {
                            Some(None) => Err(format!("Variable name '{name}' for fix ave/time does not exist")),
                            Some(Some(false)) => Err(format!("Fix ave/time variable '{name}' is not equal-style variable")),
                            _ => Ok(()),
                        },
                    }
                };
                Box::new(FixAveTime::parse(id, rest, self.step, &check)?)
            }
            other => return Err(format!("fix style '{other}' is not supported")),
        };
        let mut fix = fix;
        if let Some(k) = self.restart_states.iter().position(|s| s.id == id && s.style == style) {
            let saved = self.restart_states.remove(k);
            fix.load_state(&saved.data, &mut self.scene).map_err(|e| format!("fix {id}: restart data: {e}"))?;
            fix.after_restart(&self.scene, self.step, self.settings.dt);
            self.out.line(&format!("Resetting global state of Fix {id} Style {style} from restart file info"));
        }
        match existing {
            Some(k) => self.fixes[k] = fix,
            None => self.fixes.push(fix),
        }
        self.uses_group(format!("fix {id}"), group);
        self.fixes_changed = true;
        Ok(())
    }

    pub(super) fn wall_gran(&mut self, id: &str, groupbit: u32, args: &[String]) -> Result<WallGran, String> {
        let (mut spec, mut i) = GranSpec::parse_models(args)?;
        let mut target = None;
        let mut wall_type = 1;
        let mut n_meshes = 0usize;
        while i < args.len() {
            match args[i].as_str() {
                "primitive" => {
                    if args.get(i + 1).map(|s| s.as_str()) != Some("type") {
                        return Err("expecting keyword 'type' after 'primitive'".into());
                    }
                    wall_type = positive(arg(args, i + 2, "primitive type N")?, "wall type")? as u32;
                    let (shape, used) = Primitive::parse(&args[i + 3..])?;
                    target = Some(WallTarget::Primitive { shape, candidates: Vec::new(), history: Vec::new() });
                    i += 3 + used;
                }
                "mesh" => {
                    i += 1;
                }
                "n_meshes" => {
                    n_meshes = positive(arg(args, i + 1, "n_meshes K")?, "n_meshes")?;
                    i += 2;
                }
                "meshes" => {
                    if n_meshes == 0 {
                        return Err("have to define 'n_meshes' before 'meshes'".into());
                    }
                    if args.len() < i + 1 + n_meshes {
                        return Err(format!("'meshes' needs {n_meshes} mesh fix IDs"));
                    }
                    let ids: Vec<String> = args[i + 1..i + 1 + n_meshes].to_vec();
                    for m in &ids {
                        if self.scene.mesh_index(m).is_none() {
                            return Err(format!("could not find fix mesh id '{m}'"));
                        }
                    }
                    target = Some(WallTarget::Mesh { mesh_ids: ids, contacts: Vec::new(), candidates: Vec::new() });
                    i += 1 + n_meshes;
                }
                "store_force" | "store_force_contact" | "track_energy" | "shear" | "temperature" => {
                    return Err(format!("wall/gran keyword '{}' is not supported", args[i]));
                }
                _ => break,
            }
        }
        spec.parse_settings(&args[i..])?;
        let target = target.ok_or("need to define style 'mesh' (n_meshes K meshes IDs) or 'primitive'")?;
        Ok(WallGran { id: id.into(), spec, wall_type, target, laws: Vec::new(), groupbit })
    }

    pub(super) fn mesh_surface(&mut self, id: &str, style: &str, args: &[String]) -> Result<Box<dyn Fix>, String> {
        if args.len() < 2 || args[0] != "file" {
            return Err(format!("fix {style} needs 'file FILE.stl'"));
        }
        let path = args[1].clone();
        let mut i = 2;
        let mut wall_type = None;
        let mut precision = None;
        // The load-time operations, in deck order: move (dx, dy, dz), scale (s), rotate (axis,
        // angle in degrees).
        let mut ops: Vec<(&str, [f64; 4])> = Vec::new();
        let mut reference_point = None;
        let mut surface_vel = None;
        let mut wear = false;
        let stress = style == "mesh/surface/stress";
        while i < args.len() {
            match args[i].as_str() {
                "type" => {
                    wall_type = Some(positive(arg(args, i + 1, "type N")?, "mesh type")? as u32);
                    i += 2;
                }
                "precision" => {
                    let p = number(arg(args, i + 1, "precision P")?, "precision")?;
                    if !(0.0..=0.001).contains(&p) {
                        return Err("0 < precision < 0.001 required".into());
                    }
                    precision = Some(p);
                    i += 2;
                }
                "verbose" | "curvature_tolerant" | "heal" => {
                    arg(args, i + 1, "a value")?;
                    i += 2;
                }
                "move" => {
                    let d = vec3(args, i + 1, "move")?;
                    ops.push(("move", [d[0], d[1], d[2], 0.0]));
                    i += 4;
                }
                "scale" => {
                    let s = number(arg(args, i + 1, "scale S")?, "scale")?;
                    ops.push(("scale", [s, 0.0, 0.0, 0.0]));
                    i += 2;
                }
                "rotate" => {
                    if args.len() < i + 7 {
                        return Err("'rotate' needs 'axis X Y Z angle DEGREES'".into());
                    }
                    if args[i + 1] != "axis" {
                        return Err("expecting keyword 'axis' after keyword 'rotate'".into());
                    }
                    if args[i + 5] != "angle" {
                        return Err("expecting keyword 'angle' after axis definition".into());
                    }
                    let axis = vec3(args, i + 2, "rotate axis")?;
                    if (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt() < 1e-5 {
                        return Err("illegal magnitude of rotation axis".into());
                    }
                    let angle = number(&args[i + 6], "rotate angle")?;
                    ops.push(("rotate", [axis[0], axis[1], axis[2], angle]));
                    i += 7;
                }
                "surface_vel" => {
                    if args[i + 1..].iter().take(3).any(|w| w.starts_with("v_")) {
                        return Err("'surface_vel' with variables (v_NAME) is not supported; give constant velocities".into());
                    }
                    surface_vel = Some(vec3(args, i + 1, "surface_vel")?);
                    i += 4;
                }
                "surface_ang_vel" => return Err("fix mesh/surface keyword 'surface_ang_vel' is not supported".into()),
                "reference_point" if stress => {
                    reference_point = Some(vec3(args, i + 1, "reference_point")?);
                    i += 4;
                }
                "wear" if stress => {
                    wear = match arg(args, i + 1, "wear finnie|off")? {
                        "finnie" => true,
                        "off" => false,
                        other => return Err(format!("expecting 'finnie' or 'off' as wear argument, got '{other}'")),
                    };
                    i += 2;
                }
                "stress" if stress => {
                    if !on_off(arg(args, i + 1, "stress on|off")?, "stress")? {
                        return Err("'stress off' is not supported; use fix mesh/surface".into());
                    }
                    i += 2;
                }
                other => return Err(format!("fix {style} keyword '{other}' is not supported")),
            }
        }
        let wall_type = wall_type.ok_or_else(|| format!("fix {style} needs 'type N'"))?;
        if let Ok(d) = self.scene.domain() {
            if wall_type as usize > d.ntypes {
                return Err(format!("mesh type {wall_type} is larger than the number of atom types ({})", d.ntypes));
            }
        }
        let mut mesh = Mesh::read_stl(&path, id, wall_type)?;
        if let Some(p) = precision {
            mesh.precision = p;
        }
        for (op, v) in ops {
            match op {
                "move" => mesh.translate_at_load([v[0], v[1], v[2]]),
                "rotate" => mesh.rotate_at_load([v[0], v[1], v[2]], v[3]),
                _ => mesh.scale(v[0]),
            }
        }
        mesh.refresh_surface();
        mesh.build_topology();
        if let Some(v) = surface_vel {
            mesh.set_surface_velocity(v);
        }
        if wear {
            mesh.wear = Some(crate::scene::mesh::Wear::default());
        }
        mesh.stress = stress;
        if let Some(p) = reference_point {
            mesh.reference_point = p;
        }
        let ntri = mesh.tris.len();
        if let Some(k) = self.scene.mesh_index(id) {
            self.scene.meshes[k] = mesh;
        } else {
            self.scene.meshes.push(mesh);
        }
        self.out.line(&format!("Import and parallelization of mesh {id} containing {ntri} triangle(s) successful"));
        Ok(Box::new(MeshSurface { id: id.into(), stress, rebuild_pending: false }))
    }

    pub(super) fn move_mesh(&mut self, id: &str, args: &[String]) -> Result<MoveMesh, String> {
        if args.len() < 2 || args[0] != "mesh" {
            return Err("expected 'move/mesh mesh MESH_ID linear VX VY VZ'".into());
        }
        let mesh_id = args[1].clone();
        if self.scene.mesh_index(&mesh_id).is_none() {
            return Err(format!("mesh fix '{mesh_id}' does not exist"));
        }
        if self.scene.mesh_index(&mesh_id).is_some_and(|k| self.scene.meshes[k].surface_velocity.is_some()) {
            return Err(format!("mesh '{mesh_id}' has a 'surface_vel': it cannot move as well (LIGGGHTS: the mesh property 'v' exists already)"));
        }
        if self.fixes.iter().any(|f| f.as_any().downcast_ref::<MoveMesh>().is_some_and(|m| m.mesh_id == mesh_id && m.id != id)) {
            return Err(format!("mesh '{mesh_id}' is moved by another move/mesh fix already (only one is supported)"));
        }
        match args.get(2).map(|s| s.as_str()) {
            Some("linear") => {
                if args.len() != 6 {
                    return Err("'linear' takes exactly 3 velocity components".into());
                }
                Ok(MoveMesh { id: id.into(), mesh_id, motion: Motion::Linear(vec3(args, 3, "linear velocity")?) })
            }
            Some("rotate") => {
                if args.len() < 13 {
                    return Err("Not enough arguments for movement type rotate: 'rotate origin X Y Z axis X Y Z period T'".into());
                }
                if args[3] != "origin" {
                    return Err("Expected keyword 'origin'".into());
                }
                if args[7] != "axis" {
                    return Err("Expected keyword 'axis'".into());
                }
                if args[11] != "period" {
                    return Err("Expected keyword 'period'".into());
                }
                if args.len() > 13 {
                    self.out.warning("Movement type rotate requires only 11 arguments, excess arguments will be ignored");
                }
                let origin = vec3(args, 4, "rotate origin")?;
                let a = vec3(args, 8, "rotate axis")?;
                let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                if !(norm > 0.0) {
                    return Err("the rotation axis must not be zero".into());
                }
                // vectorNormalize3D: a multiplication by 1/|a|.
                let inv = 1.0 / norm;
                let axis = [a[0] * inv, a[1] * inv, a[2] * inv];
                let period = number(&args[12], "period")?;
                if !(period != 0.0) {
                    return Err("the rotation period must not be zero".into());
                }
                Ok(MoveMesh { id: id.into(), mesh_id, motion: Motion::Rotate { origin, axis, omega: 2.0 * std::f64::consts::PI / period } })
            }
            Some(other) => Err(format!("move/mesh style '{other}' is not supported (linear, rotate)")),
            None => Err("move/mesh needs a movement style (linear, rotate)".into()),
        }
    }

    pub(super) fn unfix(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "unfix ID")?;
        let k = self.fixes.iter().position(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
        let mut fix = self.fixes.remove(k);
        fix.remove(&mut self.scene);
        self.releases_group(&format!("fix {id}"));
        self.fixes_changed = true;
        Ok(())
    }
}
