//! The engine: the scene, the fixes and outputs, and the command table that maps each deck
//! command to what it does (one row per command in [`Engine::execute`]). The deck front end
//! (variables, loops, `${...}` substitution) calls `execute(name, args)` with the words of a
//! command after substitution; errors are one line, the front end adds file and line.

use std::io::Write;
use std::time::Instant;

use crate::output::ave_time::FixAveTime;
use crate::output::compute::{kinetic_energy, Compute, ContactAtom, ErotateSphere, PropertyAtom, Reduce};
use crate::output::print::FixPrint;
use crate::output::dump::DumpCustom;
use crate::output::thermo::{Thermo, ThermoValue};
use crate::output::Output;
use crate::scene::insert::{Insert, ParticleDistribution, ParticleTemplate};
use crate::scene::fixes::{Fix, Gravity, MeshSurface, MoveMesh, NveSphere, PropertyGlobal, WallGran, WallTarget};
use crate::scene::materials::GranSpec;
use crate::scene::mesh::Mesh;
use crate::scene::parse::{expect_keyword_value, integer, number, on_off, positive, vec3};
use crate::scene::particles::sphere_mass;
use crate::scene::region::Region;
use crate::scene::walls::Primitive;
use crate::scene::{Boundary, Domain, Scene};
use crate::step::{self, RunOptions, StepState};

/// Global settings from set-up commands.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Time step, s.
    pub dt: f64,
    /// Neighbour skin, m (LAMMPS' SI default 0.001).
    pub skin: f64,
    /// `neigh_modify delay N`.
    pub neigh_delay: u64,
    /// `neigh_modify every N`.
    pub neigh_every: u64,
    /// `neigh_modify check yes|no`.
    pub neigh_check: bool,
    pub atom_style: bool,
    pub units: bool,
    /// `atom_modify sort N BINSIZE`: sort the particles every N steps (0: never), in bins of
    /// BINSIZE m (0: half the neighbour cutoff). LIGGGHTS' default: 1000, 0.
    pub sort_every: u64,
    pub sort_binsize: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            dt: 1e-5,
            skin: 0.001,
            neigh_delay: 10,
            neigh_every: 1,
            neigh_check: true,
            atom_style: false,
            units: false,
            sort_every: 1000,
            sort_binsize: 0.0,
        }
    }
}

/// What a run reads from the deck front end: equal-style variables (`v_NAME` in thermo
/// output and fix ave/time) and `$` substitution (fix print's text).
pub trait DeckAccess {
    fn equal(&self, engine: &Engine, name: &str) -> Result<f64, String>;
    fn substitute(&self, engine: &Engine, text: &str) -> Result<String, String>;
    /// Whether variable `name` exists, and if so whether it is equal-style.
    fn variable_is_equal(&self, name: &str) -> Option<bool>;
}

pub type VariableReader<'a> = &'a dyn DeckAccess;

/// The deck front end's variables as a [`DeckAccess`].
pub struct DeckVariables<'v>(pub &'v eepa_deck::Variables);

impl DeckAccess for DeckVariables<'_> {
    fn equal(&self, engine: &Engine, name: &str) -> Result<f64, String> {
        self.0.equal(name, engine).map_err(|e| e.to_string())
    }
    fn substitute(&self, engine: &Engine, text: &str) -> Result<String, String> {
        eepa_deck::substitute(text, self.0, engine)
    }
    fn variable_is_equal(&self, name: &str) -> Option<bool> {
        self.0.style(name).map(|s| s == eepa_deck::VariableStyle::Equal)
    }
}

pub struct Engine {
    pub scene: Scene,
    pub fixes: Vec<Box<dyn Fix>>,
    pub computes: Vec<Box<dyn Compute>>,
    pub dumps: Vec<DumpCustom>,
    pub thermo: Thermo,
    pub out: Output,
    pub settings: Settings,
    pub state: StepState,
    /// Current step number.
    pub step: u64,
    /// Simulated time at step `time_origin_step`, s (LIGGGHTS' atime, atimestep: the time is
    /// atime + (step − atimestep)·dt, re-based whenever dt changes).
    pub time_origin: f64,
    pub time_origin_step: u64,
    /// Group names by bit (bit 0 = `all`).
    pub groups: Vec<String>,
    /// Show a progress bar on stderr for long runs when stderr is a terminal.
    pub progress: bool,
    /// Wall-clock start of the current run (thermo `cpu`).
    pub run_started: Option<Instant>,
    /// Whether any run has set up (for `run N pre no`).
    pub has_run: bool,
    /// A fix was added or removed since the last set-up.
    pub fixes_changed: bool,
    /// Fix states read by `read_restart`, waiting for the deck to re-create a fix of the same
    /// ID and style (LIGGGHTS' restart_global / restart_peratom lists).
    pub restart_states: Vec<crate::state::restart::SavedFix>,
}

impl Default for Engine {
    fn default() -> Self {
        Engine::new(Output::default())
    }
}

impl Engine {
    pub fn new(out: Output) -> Engine {
        Engine {
            scene: Scene::default(),
            fixes: Vec::new(),
            computes: Vec::new(),
            dumps: Vec::new(),
            thermo: Thermo::default(),
            out,
            settings: Settings::default(),
            state: StepState::default(),
            step: 0,
            time_origin: 0.0,
            time_origin_step: 0,
            groups: vec!["all".into()],
            progress: true,
            run_started: None,
            has_run: false,
            fixes_changed: false,
            restart_states: Vec::new(),
        }
    }

    /// Run one command. `vars` reads equal-style variables for thermo output during `run`.
    pub fn execute_with(&mut self, name: &str, args: &[String], vars: Option<VariableReader>) -> Result<(), String> {
        match name {
            "atom_style" => self.atom_style(args),
            "atom_modify" => self.atom_modify(args),
            "boundary" => self.boundary(args),
            "newton" => one_of(args, &[&["off"], &["on"], &["off", "off"], &["on", "on"]], "newton"),
            "communicate" => one_of(args, &[&["single", "vel", "yes"], &["single"]], "communicate"),
            "comm_modify" => one_of(args, &[&["vel", "yes"], &["mode", "single", "vel", "yes"]], "comm_modify"),
            "units" => self.units(args),
            "hard_particles" => {
                self.scene.hard_particles = on_off(arg(args, 0, "hard_particles yes|no")?, "hard_particles")?;
                Ok(())
            }
            "soft_particles" => {
                on_off(arg(args, 0, "soft_particles yes|no")?, "soft_particles").map(|_| ())
            }
            "dimension" => one_of(args, &[&["3"]], "dimension"),
            "processors" => Ok(()),
            "region" => self.region(args),
            "create_box" => self.create_box(args),
            "neighbor" => self.neighbor(args),
            "neigh_modify" => self.neigh_modify(args),
            "timestep" => self.timestep(args),
            "fix" => self.fix(args, vars),
            "unfix" => self.unfix(args),
            "pair_style" => self.pair_style(args),
            "pair_coeff" => self.pair_coeff(args),
            "create_atoms" => self.create_atoms(args),
            "set" => self.set(args),
            "velocity" => self.velocity(args),
            "compute" => self.compute(args),
            "uncompute" => self.uncompute(args),
            "thermo" => {
                self.thermo.every = integer(arg(args, 0, "thermo N")?, "thermo interval")?.max(0) as u64;
                Ok(())
            }
            "thermo_style" => self.thermo.set_style(args),
            "thermo_modify" => self.thermo.modify(args),
            "dump" => self.dump(args),
            "dump_modify" => self.dump_modify(args),
            "undump" => self.undump(args),
            "run" => self.run(args, vars),
            "read_data" => self.read_data(args),
            "write_data" => self.write_data(args),
            "write_restart" => {
                let path = arg(args, 0, "write_restart FILE")?;
                if args.len() > 1 {
                    return Err(format!("write_restart keyword '{}' is not supported", args[1]));
                }
                crate::state::restart::write(self, &path.replace('*', &self.step.to_string()))
            }
            "read_restart" => {
                let path = arg(args, 0, "read_restart FILE")?;
                if args.len() > 1 {
                    return Err(format!("read_restart keyword '{}' is not supported", args[1]));
                }
                crate::state::restart::read(self, path)?;
                let (n, step) = (self.scene.particles.len(), self.step);
                self.out.line(&format!("  {n} atoms, step {step}, from restart file {path}"));
                Ok(())
            }
            "clear" => {
                if !args.is_empty() {
                    return Err("clear takes no arguments".into());
                }
                self.clear();
                Ok(())
            }
            "log" => {
                let path = arg(args, 0, "log FILE [append]")?;
                let append = args.get(1).map(|s| s.as_str()) == Some("append");
                self.out.open_log(path, append)
            }
            other => Err(format!("command '{other}' is not supported")),
        }
    }

    /// `clear`: forget everything but the screen and log (the deck's variables survive it).
    pub fn clear(&mut self) {
        self.out.flush();
        let out = std::mem::take(&mut self.out);
        let progress = self.progress;
        // The energy ledger is the command line's: it survives `clear` and starts over.
        let energy = self.scene.energy.take().map(|mut ledger| {
            ledger.start_over();
            ledger
        });
        *self = Engine::new(out);
        self.progress = progress;
        self.scene.energy = energy;
    }

    fn read_data(&mut self, args: &[String]) -> Result<(), String> {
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
        for a in &data.atoms {
            let outside = (0..3).any(|d| !(a.x[d] >= data.lo[d] && a.x[d] <= data.hi[d]));
            if outside && boundary.iter().flatten().all(|&b| b == Boundary::Fixed) {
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
        for a in &data.atoms {
            let k = p.push(a.id, a.kind, a.x, a.radius, a.density, a.mass);
            p.v[k] = a.v;
            p.omega[k] = a.omega;
        }
        self.state.force_rebuild = true;
        self.out.line(&format!("  {} atoms", data.atoms.len()));
        Ok(())
    }

    fn write_data(&mut self, args: &[String]) -> Result<(), String> {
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

    /// Run one command without variable access.
    pub fn execute(&mut self, name: &str, args: &[String]) -> Result<(), String> {
        self.execute_with(name, args, None)
    }

    fn atom_style(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("granular") | Some("sphere") if args.len() == 1 => {
                self.settings.atom_style = true;
                Ok(())
            }
            Some(_) => Err(format!("atom_style '{}' is not supported (granular)", args.join(" "))),
            None => Err("atom_style needs a style".into()),
        }
    }

    fn atom_modify(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        while i < args.len() {
            match args[i].as_str() {
                "map" => {
                    match expect_keyword_value(args, i)? {
                        "array" | "hash" => {}
                        other => return Err(format!("atom_modify map '{other}' is not one of array, hash")),
                    }
                    i += 2;
                }
                "sort" => {
                    if args.len() < i + 3 {
                        return Err("atom_modify sort needs a frequency and a bin size".into());
                    }
                    let every = integer(&args[i + 1], "sort frequency")?;
                    let binsize = number(&args[i + 2], "sort bin size")?;
                    if every < 0 || binsize < 0.0 {
                        return Err("Illegal atom_modify command: sort frequency and bin size must be >= 0".into());
                    }
                    self.settings.sort_every = every as u64;
                    self.settings.sort_binsize = binsize;
                    i += 3;
                }
                other => return Err(format!("atom_modify keyword '{other}' is not supported (map, sort)")),
            }
        }
        Ok(())
    }

    fn boundary(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_some() {
            return Err("boundary must come before create_box".into());
        }
        self.scene.boundary = Some(Boundary::parse_all(args)?);
        Ok(())
    }

    fn units(&mut self, args: &[String]) -> Result<(), String> {
        match args {
            [u] if u == "si" => {
                self.settings.units = true;
                Ok(())
            }
            [u] => Err(format!("units '{u}' are not supported (only si)")),
            _ => Err("expected 'units si'".into()),
        }
    }

    fn region(&mut self, args: &[String]) -> Result<(), String> {
        let r = Region::parse(args)?;
        if self.scene.regions.iter().any(|o| o.id == r.id) {
            return Err(format!("region '{}' already exists", r.id));
        }
        self.scene.regions.push(r);
        Ok(())
    }

    fn create_box(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_some() {
            return Err("the box exists already".into());
        }
        if !self.settings.atom_style {
            return Err("create_box needs 'atom_style granular' first".into());
        }
        if args.len() != 2 {
            return Err("expected 'create_box N REGION'".into());
        }
        let ntypes = positive(&args[0], "number of atom types")?;
        let region = self.scene.region(&args[1])?;
        let (lo, hi) = region.bounds().ok_or("create_box needs a region with 'side in'")?;
        let boundary = self.scene.boundary.unwrap_or([[Boundary::Fixed; 2]; 3]);
        self.scene.domain = Some(Domain { lo, hi, lo_initial: lo, hi_initial: hi, boundary, ntypes });
        self.out.line(&format!("Created orthogonal box = ({} {} {}) to ({} {} {})", g(lo[0]), g(lo[1]), g(lo[2]), g(hi[0]), g(hi[1]), g(hi[2])));
        Ok(())
    }

    fn neighbor(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() != 2 {
            return Err("expected 'neighbor SKIN bin'".into());
        }
        let skin = number(&args[0], "neighbor skin")?;
        if skin < 0.0 {
            return Err("neighbor skin must be >= 0".into());
        }
        match args[1].as_str() {
            "bin" => {}
            other => return Err(format!("neighbor style '{other}' is not supported (bin)")),
        }
        self.settings.skin = skin;
        self.state.force_rebuild = true;
        Ok(())
    }

    fn neigh_modify(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        while i < args.len() {
            let value = expect_keyword_value(args, i)?;
            match args[i].as_str() {
                "delay" => self.settings.neigh_delay = integer(value, "neigh_modify delay")?.max(0) as u64,
                "every" => self.settings.neigh_every = positive(value, "neigh_modify every")? as u64,
                "check" => self.settings.neigh_check = on_off(value, "neigh_modify check")?,
                "one" | "page" => {
                    positive(value, "neigh_modify one/page")?;
                }
                "contact_distance_factor" => {
                    if number(value, "contact_distance_factor")? != 1.0 {
                        return Err("neigh_modify contact_distance_factor other than 1 is not supported".into());
                    }
                }
                other => return Err(format!("neigh_modify keyword '{other}' is not supported (delay, every, check, one, page)")),
            }
            i += 2;
        }
        Ok(())
    }

    fn timestep(&mut self, args: &[String]) -> Result<(), String> {
        let dt = number(arg(args, 0, "timestep DT")?, "timestep")?;
        if !(dt > 0.0) {
            return Err("timestep must be > 0".into());
        }
        if args.len() > 1 {
            return Err("expected 'timestep DT'".into());
        }
        self.time_origin = self.time();
        self.time_origin_step = self.step;
        self.settings.dt = dt;
        Ok(())
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time_origin + (self.step - self.time_origin_step) as f64 * self.settings.dt
    }

    /// The group bit of `name`.
    pub fn groupbit(&self, name: &str) -> Result<u32, String> {
        self.groups
            .iter()
            .position(|g| g == name)
            .map(|k| 1u32 << k)
            .ok_or_else(|| format!("group '{name}' does not exist (only 'all' is supported)"))
    }

    fn fix(&mut self, args: &[String], vars: Option<VariableReader>) -> Result<(), String> {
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
            "insert/rate/region" | "insert/pack" => {
                self.scene.domain()?;
                let fixes = &self.fixes;
                let dist = |did: &str| fixes.iter().find(|f| f.id() == did).and_then(|f| f.as_any().downcast_ref::<ParticleDistribution>()).cloned();
                let scene = &self.scene;
                Box::new(Insert::parse(id, style, groupbit, rest, self.step, dist, |r| scene.region(r).is_ok())?)
            }
            "print" => Box::new(FixPrint::parse(id, rest)?),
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
            self.out.line(&format!("Resetting global state of Fix {id} Style {style} from restart file info"));
        }
        match existing {
            Some(k) => self.fixes[k] = fix,
            None => self.fixes.push(fix),
        }
        self.fixes_changed = true;
        Ok(())
    }

    fn wall_gran(&mut self, id: &str, groupbit: u32, args: &[String]) -> Result<WallGran, String> {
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

    fn mesh_surface(&mut self, id: &str, style: &str, args: &[String]) -> Result<Box<dyn Fix>, String> {
        if args.len() < 2 || args[0] != "file" {
            return Err(format!("fix {style} needs 'file FILE.stl'"));
        }
        let path = args[1].clone();
        let mut i = 2;
        let mut wall_type = None;
        let mut precision = None;
        let mut ops: Vec<(&str, [f64; 3])> = Vec::new();
        let mut reference_point = None;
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
                    ops.push(("move", vec3(args, i + 1, "move")?));
                    i += 4;
                }
                "scale" => {
                    let s = number(arg(args, i + 1, "scale S")?, "scale")?;
                    ops.push(("scale", [s, 0.0, 0.0]));
                    i += 2;
                }
                "reference_point" if stress => {
                    reference_point = Some(vec3(args, i + 1, "reference_point")?);
                    i += 4;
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
                "move" => mesh.translate_at_load(v),
                _ => mesh.scale(v[0]),
            }
        }
        mesh.build_topology();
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

    fn move_mesh(&mut self, id: &str, args: &[String]) -> Result<MoveMesh, String> {
        if args.len() < 2 || args[0] != "mesh" {
            return Err("expected 'move/mesh mesh MESH_ID linear VX VY VZ'".into());
        }
        let mesh_id = args[1].clone();
        if self.scene.mesh_index(&mesh_id).is_none() {
            return Err(format!("mesh fix '{mesh_id}' does not exist"));
        }
        if self.fixes.iter().any(|f| f.as_any().downcast_ref::<MoveMesh>().is_some_and(|m| m.mesh_id == mesh_id && m.id != id)) {
            return Err(format!("mesh '{mesh_id}' is moved by another move/mesh fix already (only one is supported)"));
        }
        match args.get(2).map(|s| s.as_str()) {
            Some("linear") => {
                if args.len() != 6 {
                    return Err("'linear' takes exactly 3 velocity components".into());
                }
                Ok(MoveMesh { id: id.into(), mesh_id, velocity: vec3(args, 3, "linear velocity")? })
            }
            Some(other) => Err(format!("move/mesh style '{other}' is not supported (linear)")),
            None => Err("move/mesh needs a movement style (linear)".into()),
        }
    }

    fn unfix(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "unfix ID")?;
        let k = self.fixes.iter().position(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
        let mut fix = self.fixes.remove(k);
        fix.remove(&mut self.scene);
        self.fixes_changed = true;
        Ok(())
    }

    fn pair_style(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("gran") => {}
            Some(other) => return Err(format!("pair_style '{other}' is not supported (gran)")),
            None => return Err("pair_style needs a style".into()),
        }
        let (mut spec, used) = GranSpec::parse_models(&args[1..])?;
        spec.parse_settings(&args[1 + used..])?;
        self.scene.pair_style = Some(spec);
        self.scene.pair_coeff = false;
        self.state.law = None;
        Ok(())
    }

    fn pair_coeff(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.pair_style.is_none() {
            return Err("pair_coeff before pair_style".into());
        }
        match args {
            [a, b] if a == "*" && b == "*" => {
                self.scene.pair_coeff = true;
                Ok(())
            }
            _ => Err("only 'pair_coeff * *' is supported (coefficients come from fix property/global)".into()),
        }
    }

    fn create_atoms(&mut self, args: &[String]) -> Result<(), String> {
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
        self.state.force_rebuild = true;
        self.out.line("Created 1 atoms");
        Ok(())
    }

    fn set(&mut self, args: &[String]) -> Result<(), String> {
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

    fn velocity(&mut self, args: &[String]) -> Result<(), String> {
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

    fn compute(&mut self, args: &[String]) -> Result<(), String> {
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
            "reduce" => {
                let computes = &self.computes;
                let cols = |cid: &str| computes.iter().find(|c| c.id() == cid).map(|c| c.peratom_columns());
                Box::new(Reduce::parse(&args[0], groupbit, &args[3..], &cols)?)
            }
            other => return Err(format!("compute style '{other}' is not supported (erotate/sphere, contact/atom, property/atom, reduce)")),
        };
        self.computes.push(c);
        Ok(())
    }

    fn uncompute(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "uncompute ID")?;
        let k = self.computes.iter().position(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
        self.computes.remove(k);
        Ok(())
    }

    fn dump(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() >= 2 {
            self.groupbit(&args[1])?;
        }
        if args.first().is_some_and(|id| self.dumps.iter().any(|d| &d.id == id)) {
            return Err(format!("dump '{}' exists already", args[0]));
        }
        let groupbit = self.groupbit(arg(args, 1, "dump ID group style N file columns")?)?;
        let d = DumpCustom::parse(args, groupbit)?;
        for (cid, col) in d.compute_columns() {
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
        Ok(())
    }

    fn dump_modify(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "dump_modify ID ...")?;
        let d = self.dumps.iter_mut().find(|d| d.id == id).ok_or_else(|| format!("dump '{id}' does not exist"))?;
        d.modify(&args[1..])
    }

    fn undump(&mut self, args: &[String]) -> Result<(), String> {
        let id = arg(args, 0, "undump ID")?;
        let k = self.dumps.iter().position(|d| d.id == id).ok_or_else(|| format!("dump '{id}' does not exist"))?;
        self.dumps.remove(k);
        Ok(())
    }

    fn run(&mut self, args: &[String], vars: Option<VariableReader>) -> Result<(), String> {
        let n = integer(arg(args, 0, "run N")?, "run length")?;
        if n < 0 {
            return Err("run length must be >= 0".into());
        }
        let mut opts = RunOptions { steps: n as u64, upto: false, pre: true, post: true };
        let mut i = 1;
        while i < args.len() {
            match args[i].as_str() {
                "upto" => {
                    opts.upto = true;
                    i += 1;
                }
                "pre" => {
                    opts.pre = on_off(expect_keyword_value(args, i)?, "run pre")?;
                    i += 2;
                }
                "post" => {
                    opts.post = on_off(expect_keyword_value(args, i)?, "run post")?;
                    i += 2;
                }
                other => return Err(format!("run keyword '{other}' is not supported (upto, pre, post)")),
            }
        }
        if opts.upto {
            if opts.steps < self.step {
                return Err(format!("run upto {} is before the current step {}", opts.steps, self.step));
            }
            opts.steps -= self.step;
        }
        step::run(self, opts, vars)
    }

    /// The value of a thermo keyword now.
    pub fn thermo_value(&self, keyword: &str, vars: Option<VariableReader>) -> Result<ThermoValue, String> {
        let natoms = self.scene.particles.len();
        let norm = |v: f64| if self.thermo.norm && natoms > 0 { v / natoms as f64 } else { v };
        Ok(match keyword {
            "step" => ThermoValue::Int(self.step as i64),
            "atoms" => ThermoValue::Int(natoms as i64),
            "ke" => ThermoValue::Float(norm(kinetic_energy(&self.scene, 1))),
            "time" => ThermoValue::Float(self.time()),
            "dt" => ThermoValue::Float(self.settings.dt),
            "cpu" => ThermoValue::Float(self.run_started.map_or(0.0, |t| t.elapsed().as_secs_f64())),
            k if k.starts_with("c_") => ThermoValue::Float(self.reference_value(k, 'c')?),
            k if k.starts_with("f_") => ThermoValue::Float(self.reference_value(k, 'f')?),
            k if k.starts_with("v_") => match vars {
                Some(read) => ThermoValue::Float(read.equal(self, &k[2..])?),
                None => return Err(format!("thermo keyword '{k}': equal-style variables are not available")),
            },
            other => return Err(format!("thermo keyword '{other}' is not supported")),
        })
    }

    /// `c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`.
    pub fn reference_value(&self, reference: &str, kind: char) -> Result<f64, String> {
        let body = &reference[2..];
        let (id, index) = match body.split_once('[') {
            Some((id, rest)) => {
                let idx = rest.strip_suffix(']').ok_or_else(|| format!("malformed reference '{reference}'"))?;
                (id, Some(positive(idx, "index")?))
            }
            None => (body, None),
        };
        match kind {
            'c' => {
                let c = self.computes.iter().find(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
                match index {
                    None => c.scalar(self),
                    Some(i) => c.vector(i, self),
                }
            }
            _ => {
                let f = self.fixes.iter().find(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
                match index {
                    None => f.scalar(&self.scene),
                    Some(i) => f.vector(i, &self.scene),
                }
            }
        }
    }
}

fn arg<'a>(args: &'a [String], i: usize, usage: &str) -> Result<&'a str, String> {
    args.get(i).map(|s| s.as_str()).ok_or_else(|| format!("expected '{usage}'"))
}

fn one_of(args: &[String], allowed: &[&[&str]], command: &str) -> Result<(), String> {
    if allowed.iter().any(|a| a.len() == args.len() && a.iter().zip(args).all(|(x, y)| *x == y)) {
        Ok(())
    } else {
        Err(format!("'{command} {}' is not supported (supported: {})", args.join(" "), allowed.iter().map(|a| a.join(" ")).collect::<Vec<_>>().join(" | ")))
    }
}

fn axis(name: &str) -> usize {
    match name {
        "x" => 0,
        "y" => 1,
        _ => 2,
    }
}

fn g(v: f64) -> String {
    crate::output::cformat::format_g(v, 6)
}

/// What equal-style formulas see of the engine (eepa-deck's [`eepa_deck::EvalContext`]).
impl eepa_deck::EvalContext for Engine {
    fn thermo_keyword(&self, name: &str) -> Result<f64, String> {
        if self.scene.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        match self.thermo_value(name, None)? {
            ThermoValue::Int(n) => Ok(n as f64),
            ThermoValue::Float(x) => Ok(x),
        }
    }

    fn compute_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
        let c = self.computes.iter().find(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
        match indices {
            [] => c.scalar(self),
            [i] => c.vector(*i, self),
            _ => Err(format!("compute '{id}': array references are not supported")),
        }
    }

    fn fix_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
        let f = self.fixes.iter().find(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
        match indices {
            [] => f.scalar(&self.scene),
            [i] => f.vector(*i, &self.scene),
            _ => Err(format!("fix '{id}': array references are not supported")),
        }
    }

    fn group_function(&self, name: &str, args: &[String]) -> Result<f64, String> {
        let group = args.first().ok_or_else(|| format!("group function {name}() needs a group"))?;
        let bit = self.groupbit(group)?;
        let p = &self.scene.particles;
        let members: Vec<usize> = (0..p.len()).filter(|&i| p.mask[i] & bit != 0).collect();
        let dim = |k: usize| -> Result<usize, String> {
            match args.get(k).map(|s| s.as_str()) {
                Some("x") => Ok(0),
                Some("y") => Ok(1),
                Some("z") => Ok(2),
                other => Err(format!("{name}(): expected x, y or z, got {other:?}")),
            }
        };
        let mass: f64 = members.iter().map(|&i| p.mass[i]).sum();
        match name {
            "count" => Ok(members.len() as f64),
            "mass" => Ok(mass),
            "xcm" | "vcm" => {
                let d = dim(1)?;
                if mass == 0.0 {
                    return Ok(0.0);
                }
                let q = if name == "xcm" { &p.x } else { &p.v };
                Ok(members.iter().map(|&i| p.mass[i] * q[i][d]).sum::<f64>() / mass)
            }
            "bound" => {
                let which = args.get(1).map(|s| s.as_str()).unwrap_or("");
                let (d, max) = match which {
                    "xmin" => (0, false),
                    "xmax" => (0, true),
                    "ymin" => (1, false),
                    "ymax" => (1, true),
                    "zmin" => (2, false),
                    "zmax" => (2, true),
                    other => return Err(format!("bound(): '{other}' is not one of xmin ... zmax")),
                };
                let values = members.iter().map(|&i| p.x[i][d]);
                Ok(if max { values.fold(f64::NEG_INFINITY, f64::max) } else { values.fold(f64::INFINITY, f64::min) })
            }
            "ke" => {
                let ke: f64 = members
                    .iter()
                    .map(|&i| p.mass[i] * (p.v[i][0] * p.v[i][0] + p.v[i][1] * p.v[i][1] + p.v[i][2] * p.v[i][2]))
                    .sum();
                Ok(0.5 * ke)
            }
            other => Err(format!("group function '{other}()' is not supported (count, mass, xcm, vcm, bound, ke)")),
        }
    }

    fn atom_value(&self, name: &str, atom_id: usize) -> Result<f64, String> {
        let p = &self.scene.particles;
        let i = p.index_of(atom_id as u32).ok_or_else(|| format!("atom {atom_id} does not exist"))?;
        Ok(match name {
            "x" => p.x[i][0],
            "y" => p.x[i][1],
            "z" => p.x[i][2],
            "vx" => p.v[i][0],
            "vy" => p.v[i][1],
            "vz" => p.v[i][2],
            "fx" => p.f[i][0],
            "fy" => p.f[i][1],
            "fz" => p.f[i][2],
            "mass" => p.mass[i],
            "radius" => p.radius[i],
            other => return Err(format!("atom value '{other}[...]' is not supported")),
        })
    }

    fn has_global_property(&self, name: &str) -> Result<bool, String> {
        Ok(self.scene.properties.contains(name))
    }
}

/// The engine as eepa-deck's host.
impl eepa_deck::Host for Engine {
    fn command(&mut self, command: &eepa_deck::Command, variables: &mut eepa_deck::Variables) -> Result<(), String> {
        crate::signal::check(self.step)?;
        let vars = DeckVariables(variables);
        self.execute_with(&command.name, &command.args, Some(&vars))
    }

    fn print(&mut self, text: &str) {
        let text = text.strip_suffix('\n').unwrap_or(text);
        self.out.line(text);
    }

    fn echo(&mut self, line: &str, to: eepa_deck::Echo) {
        self.out.clear_progress();
        if to.screen {
            if let Some(s) = self.out.screen.as_mut() {
                let _ = writeln!(s, "{line}");
            }
        }
        if to.log {
            if let Some(l) = self.out.log.as_mut() {
                let _ = writeln!(l, "{line}");
            }
        }
    }

    fn log(&mut self, file: Option<&str>, append: bool) -> Result<(), String> {
        self.out.open_log(file.unwrap_or("none"), append)
    }

    fn eval_context(&self) -> &dyn eepa_deck::EvalContext {
        self
    }
}
