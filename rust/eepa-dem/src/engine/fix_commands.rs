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
use crate::step::fixes::mesh::{MeshSurface, Motion, MoveMesh, SurfaceMotion};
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
            "mesh/surface" | "mesh/surface/stress" | "mesh/surface/stress/servo" => self.mesh_surface(id, style, rest, vars)?,
            "move/mesh" => Box::new(self.move_mesh(id, rest, vars)?),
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
            "adapt" => Box::new(crate::step::fixes::adapt::FixAdapt::parse(id, groupbit, rest)?),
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
                let length = |v: &str| self.vector_length(v);
                Box::new(FixAveTime::parse(id, rest, self.step, &check, &length)?)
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

    pub(super) fn mesh_surface(&mut self, id: &str, style: &str, args: &[String], vars: Option<VariableReader>) -> Result<Box<dyn Fix>, String> {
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
        let mut surface_motion: Option<SurfaceMotion> = None;
        let mut surface_keywords = 0;
        let (mut curvature, mut curvature_tolerant) = (None, false);
        let equal_variable = |name: &str, what: &str| -> Result<String, String> {
            match vars.and_then(|d| d.variable_is_equal(name)) {
                Some(true) => Ok(name.to_string()),
                Some(false) => Err(format!("Variable for fix {style} {what} has invalid style (not equal-style): '{name}'")),
                None => Err(format!("Variable name for fix {style} {what} does not exist: '{name}'")),
            }
        };
        let mut wear = false;
        let stress = style != "mesh/surface";
        let mut servo = None;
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
                "verbose" | "heal" => {
                    arg(args, i + 1, "a value")?;
                    i += 2;
                }
                "curvature_tolerant" => {
                    curvature_tolerant = crate::scene::parse::yes_no(args, i)?;
                    i += 2;
                }
                "curvature" => {
                    let degrees = number(arg(args, i + 1, "curvature DEGREES")?, "curvature")?;
                    if degrees <= 0. || degrees > 60. {
                        return Err("0° < curvature < 60° required".into());
                    }
                    curvature = Some((degrees * std::f64::consts::PI / 180.).cos());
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
                    if args.len() < i + 4 {
                        return Err("not enough arguments for 'surface_vel': VX VY VZ".into());
                    }
                    // A v_NAME part is 0 until the first step's pre_force evaluates it.
                    let mut value = [0.0; 3];
                    let mut vars: [Option<String>; 3] = Default::default();
                    for d in 0..3 {
                        match args[i + 1 + d].strip_prefix("v_") {
                            Some(name) => vars[d] = Some(equal_variable(name, "surface_vel")?),
                            None => value[d] = number(&args[i + 1 + d], "surface_vel")?,
                        }
                    }
                    surface_motion = Some(SurfaceMotion::Vel { value, vars });
                    surface_keywords += 1;
                    i += 4;
                }
                "surface_ang_vel" => {
                    if args.len() < i + 11 {
                        return Err("not enough arguments for 'surface_ang_vel': origin X Y Z axis X Y Z omega W".into());
                    }
                    if args[i + 1] != "origin" {
                        return Err("expecting keyword 'origin' after 'rotation'".into());
                    }
                    if args[i + 5] != "axis" {
                        return Err("expecting keyword 'axis' after definition of 'origin'".into());
                    }
                    if args[i + 9] != "omega" {
                        return Err("expecting keyword 'omega' after definition of 'axis'".into());
                    }
                    let origin = vec3(args, i + 2, "surface_ang_vel origin")?;
                    let axis = vec3(args, i + 6, "surface_ang_vel axis")?;
                    if (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt() < 0.00001 {
                        return Err("'axis' vector must me non-zero".into());
                    }
                    let (omega, var) = match args[i + 10].strip_prefix("v_") {
                        Some(name) => (0.0, Some(equal_variable(name, "surface_ang_vel omega")?)),
                        None => (number(&args[i + 10], "surface_ang_vel omega")?, None),
                    };
                    surface_motion = Some(SurfaceMotion::Spin { origin, axis, omega, var });
                    surface_keywords += 1;
                    i += 11;
                }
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
                k if style == "mesh/surface/stress/servo" && servo.is_none() && crate::step::fixes::servo::KEYWORDS.contains(&k) => {
                    let equal = |n: &str| vars.and_then(|d| d.variable_is_equal(n));
                    servo = Some(crate::step::fixes::servo::Servo::parse(args, &mut i, &equal)?);
                }
                other => return Err(format!("fix {style} keyword '{other}' is not supported")),
            }
        }
        if surface_keywords > 1 {
            return Err("cannot use 'surface_vel' and 'surface_ang_vel' together".into());
        }
        if servo.is_some() && surface_motion.is_some() {
            return Err("a servo wall cannot have a 'surface_vel' or 'surface_ang_vel' as well (LIGGGHTS: the mesh property 'v' exists already)".into());
        }
        if style == "mesh/surface/stress/servo" && servo.is_none() {
            return Err("please define 'ctrlPV' for the mesh (mesh/surface/stress/servo needs com, ctrlPV, axis, target_val and vel_max)".into());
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
        if let Some(c) = curvature {
            mesh.curvature = c;
        }
        mesh.curvature_tolerant = curvature_tolerant;
        mesh.refresh_surface();
        mesh.build_topology();
        if let Some(m) = &surface_motion {
            m.apply(&mut mesh);
        }
        if wear {
            mesh.wear = Some(crate::scene::mesh::Wear::default());
        }
        mesh.stress = stress;
        if let Some(p) = reference_point {
            mesh.reference_point = p;
        }
        if let Some(s) = &servo {
            // The servo's com is the stress module's reference point (set_p_ref).
            mesh.reference_point = s.xcm;
        }
        let ntri = mesh.tris.len();
        if let Some(k) = self.scene.mesh_index(id) {
            self.scene.meshes[k] = mesh;
        } else {
            self.scene.meshes.push(mesh);
        }
        self.out.line(&format!("Import and parallelization of mesh {id} containing {ntri} triangle(s) successful"));
        // Only a variable surface motion needs the fix at run time.
        let surface = surface_motion.filter(|m| m.has_variables());
        Ok(Box::new(MeshSurface { id: id.into(), stress, rebuild_pending: false, servo, servo_target: None, surface }))
    }

    pub(super) fn move_mesh(&mut self, id: &str, args: &[String], vars: Option<VariableReader>) -> Result<MoveMesh, String> {
        if args.len() < 2 || args[0] != "mesh" {
            return Err("expected 'move/mesh mesh MESH_ID STYLE ARGS' (linear, linear/variable, wiggle, rotate, riggle)".into());
        }
        let mesh_id = args[1].clone();
        if self.scene.mesh_index(&mesh_id).is_none() {
            return Err(format!("mesh fix '{mesh_id}' does not exist"));
        }
        let surface = |m: &Mesh| m.surface_velocity.is_some() || (m.node_velocity.is_some() && !m.moving);
        if self.scene.mesh_index(&mesh_id).is_some_and(|k| surface(&self.scene.meshes[k])) {
            return Err(format!("mesh '{mesh_id}' has a 'surface_vel' or 'surface_ang_vel': it cannot move as well (LIGGGHTS: the mesh property 'v' exists already)"));
        }
        if self.fixes.iter().any(|f| f.as_any().downcast_ref::<MoveMesh>().is_some_and(|m| m.mesh_id == mesh_id && m.id != id)) {
            return Err(format!("mesh '{mesh_id}' is moved by another move/mesh fix already (only one is supported)"));
        }
        use std::f64::consts::PI;
        let style = args.get(2).map(|s| s.as_str()).unwrap_or("");
        // LIGGGHTS' movers: a fixed word list (keywords at fixed places); extra words are
        // ignored with a warning.
        let layout: &[&str] = match style {
            "linear" | "linear/variable" => &["", "", ""],
            "wiggle" => &["amplitude", "", "", "", "period", ""],
            "rotate" => &["origin", "", "", "", "axis", "", "", "", "period", ""],
            "riggle" => &["origin", "", "", "", "axis", "", "", "", "period", "", "amplitude", ""],
            "" => return Err("move/mesh needs a movement style (linear, linear/variable, wiggle, rotate, riggle)".into()),
            other => return Err(format!("move/mesh style '{other}' is not supported (linear, linear/variable, wiggle, rotate, riggle)")),
        };
        let words = &args[3..];
        if words.len() < layout.len() {
            return Err(format!("Not enough arguments for movement type {style}: expected {} after '{style}'", layout.len()));
        }
        for (k, keyword) in layout.iter().enumerate().filter(|(_, w)| !w.is_empty()) {
            if words[k] != *keyword {
                return Err(format!("Expected keyword '{keyword}' in movement type {style}, got '{}'", words[k]));
            }
        }
        if words.len() > layout.len() {
            self.out.warning(&format!("Movement type {style} requires only {} arguments, excess arguments will be ignored", layout.len() + 1));
        }
        let axis = |at: usize| -> Result<eepa_law::Vec3, String> {
            let a = vec3(args, at, &format!("{style} axis"))?;
            let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if !(norm > 0.0) {
                return Err("the rotation axis must not be zero".into());
            }
            // vectorNormalize3D: a multiplication by 1/|a|.
            let inv = 1.0 / norm;
            Ok([a[0] * inv, a[1] * inv, a[2] * inv])
        };
        let omega = |at: usize| -> Result<f64, String> {
            let period = number(&args[at], &format!("{style} period"))?;
            if !(period != 0.0) {
                return Err(format!("the {style} period must not be zero"));
            }
            Ok(2.0 * PI / period)
        };
        let motion = match style {
            "linear" => Motion::Linear(vec3(args, 3, "linear velocity")?),
            "linear/variable" => {
                let mut names: [String; 3] = Default::default();
                for (k, name) in names.iter_mut().enumerate() {
                    let word = &args[3 + k];
                    let n = word.strip_prefix("v_").filter(|n| !n.is_empty()).ok_or_else(|| format!("linear/variable needs three variables 'v_NAME', got '{word}'"))?;
                    match vars.map(|d| d.variable_is_equal(n)) {
                        Some(None) => return Err(format!("Variable name {} for fix move/mesh linear/variable does not exist", k + 1)),
                        Some(Some(false)) => return Err(format!("variable '{n}' for fix move/mesh linear/variable is not equal-style")),
                        _ => {}
                    }
                    *name = n.to_string();
                }
                Motion::LinearVariable(names)
            }
            "wiggle" => Motion::Wiggle { amplitude: vec3(args, 4, "wiggle amplitude")?, omega: omega(8)? },
            "rotate" => Motion::Rotate { origin: vec3(args, 4, "rotate origin")?, axis: axis(8)?, omega: omega(12)? },
            _ => Motion::Riggle {
                origin: vec3(args, 4, "riggle origin")?,
                axis: axis(8)?,
                omega: omega(12)?,
                amplitude: PI * number(&args[14], "riggle amplitude")? / 180.,
            },
        };
        Ok(MoveMesh::new(id, mesh_id, motion))
    }

    pub(super) fn unfix(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "unfix ID")?;
        let k = self.fixes.iter().position(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
        if self.fixes[k].as_any().is::<MeshSurface>() {
            let wall = self.fixes.iter().filter_map(|f| f.as_any().downcast_ref::<WallGran>()).find(|w| match &w.target {
                WallTarget::Mesh { mesh_ids, .. } => mesh_ids.iter().any(|m| m == id),
                _ => false,
            });
            if let Some(w) = wall {
                return Err(format!(
                    "Fix {} (id {id}): can not unfix while fix wall/gran command is active on mesh; need to unfix fix wall/gran ({}) first, then mesh",
                    self.fixes[k].style(),
                    w.id
                ));
            }
        }
        let mut fix = self.fixes.remove(k);
        fix.remove(&mut self.scene);
        self.releases_group(&format!("fix {id}"));
        self.fixes_changed = true;
        Ok(())
    }
}
