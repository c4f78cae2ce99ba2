//! The engine: the deck's host. It owns the scene, the fixes, computes and dumps, the step's
//! state and the outputs, and maps each deck command to what it does: one row per command in
//! [`Engine::execute_with`], the parsers grouped by what they build (`setup`, `atoms`, `fix_commands`,
//! `outputs`, `restart`), runs in `run`, and what formulas and thermo output read in `eval`.
//! The deck front end (variables, loops, `${...}` substitution, eepa-deck) calls
//! `execute_with(name, args)` with the words of a command after substitution; errors are one
//! line, the front end adds file and line.

mod atoms;
mod eval;
mod fix_commands;
mod groups;
mod outputs;
mod restart;
mod run;
mod setup;

use std::io::Write;

use crate::console::Output;
use crate::output::compute::Compute;
use crate::output::dump::DumpCustom;
use crate::output::thermo::Thermo;
use crate::scene::parse::{integer, on_off};
use crate::scene::Scene;
use crate::state::restart::SavedFix;
use crate::step::fix::Fix;
use crate::step::{Settings, StepState, World};

/// What a run reads from the deck front end: equal-style variables (`v_NAME` in thermo
/// output and fix ave/time) and `$` substitution (fix print's text).
pub trait DeckAccess {
    fn equal(&self, engine: &Engine, name: &str) -> Result<f64, String>;
    fn substitute(&self, engine: &Engine, text: &str) -> Result<String, String>;
    /// Whether variable `name` exists, and if so whether it is equal-style.
    fn variable_is_equal(&self, name: &str) -> Option<bool>;
    /// The per-particle values of atom-style variable `name`; `Ok(None)` if it is not
    /// atom-style.
    fn atom(&self, engine: &Engine, name: &str) -> Result<Option<Vec<f64>>, String>;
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
    fn atom(&self, engine: &Engine, name: &str) -> Result<Option<Vec<f64>>, String> {
        if self.0.style(name) != Some(eepa_deck::VariableStyle::Atom) {
            return Ok(None);
        }
        self.0.atom(name, engine).map(Some).map_err(|e| e.to_string())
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
    /// Group names by bit (bit 0 = `all`; an empty name is a slot `group ID delete` freed).
    pub groups: Vec<String>,
    /// What refers to a group by name (`group ID delete` refuses while one does).
    pub group_users: groups::GroupUsers,
    /// Show a progress bar on stderr for long runs when stderr is a terminal.
    pub progress: bool,
    /// Whether any run has set up (for `run N pre no`).
    pub has_run: bool,
    /// The first and last step of the run under way (LIGGGHTS' update->firststep and
    /// laststep, which `run` without start/stop also makes beginstep and endstep); `None`
    /// between runs. `ramp()`, `vdisplace()`, `swiggle()` and `cwiggle()` read it.
    pub run_range: Option<(u64, u64)>,
    /// The first step of the latest run (thermo `elapsed` counts from it, between runs too).
    pub run_first: u64,
    /// A fix was added or removed since the last set-up.
    pub fixes_changed: bool,
    /// Fix states read by `read_restart`, waiting for the deck to re-create a fix of the same
    /// ID and style (LIGGGHTS' restart_global / restart_peratom lists).
    pub restart_states: Vec<SavedFix>,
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
            group_users: Vec::new(),
            progress: true,
            has_run: false,
            run_range: None,
            run_first: 0,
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
            "group" => self.group(args),
            "create_box" => self.create_box(args),
            "neighbor" => self.neighbor(args),
            "neigh_modify" => self.neigh_modify(args),
            "timestep" => self.timestep(args),
            "reset_timestep" => self.reset_timestep(args),
            "fix" => self.fix(args, vars),
            "unfix" => self.unfix(args),
            "pair_style" => self.pair_style(args),
            "pair_coeff" => self.pair_coeff(args),
            "create_atoms" => self.create_atoms(args),
            "set" => self.set(args),
            "velocity" => self.velocity(args),
            "delete_atoms" => self.delete_atoms(args),
            "compute" => self.compute(args),
            "uncompute" => self.uncompute(args),
            "thermo" => {
                self.thermo.every = integer(arg(args, 0, "thermo N")?, "thermo interval")?.max(0) as u64;
                Ok(())
            }
            "thermo_style" => {
                if self.thermo.set_style(args)? {
                    self.out.warning("New thermo_style command, previous thermo_modify settings will be lost");
                }
                Ok(())
            }
            "thermo_modify" => self.thermo.modify(args),
            "dump" => self.dump(args),
            "dump_modify" => self.dump_modify(args),
            "undump" => self.undump(args),
            "run" => self.run(args, vars),
            "read_data" => self.read_data(args),
            "write_data" => self.write_data(args),
            "write_restart" => self.write_restart(args),
            "read_restart" => self.read_restart(args),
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
        let energy = self.state.energy.take().map(|mut ledger| {
            ledger.start_over();
            ledger
        });
        *self = Engine::new(out);
        self.progress = progress;
        self.state.energy = energy;
    }

    /// Run one command without variable access.
    pub fn execute(&mut self, name: &str, args: &[String]) -> Result<(), String> {
        self.execute_with(name, args, None)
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
            .ok_or_else(|| format!("group '{name}' does not exist"))
    }

    /// The parts a time step works on.
    pub fn world(&mut self) -> World<'_> {
        World {
            scene: &mut self.scene,
            fixes: &mut self.fixes,
            state: &mut self.state,
            settings: &self.settings,
            out: &mut self.out,
            step: self.step,
            lost_ignore: self.thermo.lost_ignore,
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

fn g(v: f64) -> String {
    eepa_deck::format_g(v, 6)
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
