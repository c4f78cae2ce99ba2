//! The fix interface: the objects a deck attaches to a run that act at fixed points of every
//! step.
//!
//! A fix implements [`Fix`]; every hook has a no-op default, so a fix implements only the
//! stages it acts in. The step runs the hooks of all fixes in deck order, as LIGGGHTS'
//! `Modify` does: `initial_integrate` → (neighbour rebuild → `post_rebuild`) → force clear →
//! `pre_force` → pair forces → `post_force` → `final_integrate` → `end_of_step`.
//! Per-step state that other parts of the run must see (a mesh's force) lives in the
//! [`Scene`]; a fix holds only its own state (a wall's contact history).

use std::any::Any;

use crate::scene::Scene;
use crate::step::energy::Ledger;

/// What a hook may read and change.
pub struct FixContext<'a> {
    pub scene: &'a mut Scene,
    /// Screen and log, for the messages LIGGGHTS' fixes print (insertion statistics).
    pub out: &'a mut crate::console::Output,
    /// The energy ledger (`eepa-dem -energy FILE`), which wall contacts report to.
    pub energy: Option<&'a mut Ledger>,
    /// Time step, s.
    pub dt: f64,
    /// Current step number.
    pub step: u64,
    /// Neighbour skin, m.
    pub skin: f64,
    /// False during a run's set-up force evaluation (LIGGGHTS' `shearupdate = 0`).
    pub update: bool,
}

/// Something a fix needs the deck to evaluate at the end of a step: LIGGGHTS' fixes that call
/// `input->substitute` (fix print) or `variable->compute_equal` and read computes and fixes
/// (fix ave/time). The engine answers between this fix's `end_of_step` and the next fix's.
#[derive(Clone, Debug, PartialEq)]
pub enum DeckRequest {
    /// `$` substitution of a text.
    Substitute(String),
    /// The value of `v_NAME`, `c_ID`, `c_ID[i]`, `f_ID` or `f_ID[i]`.
    Value(String),
    /// Variable `NAME`: per atom if it is atom-style, one number if it is equal-style.
    PerAtom(String),
    /// The whole global vector of `c_ID` or `f_ID`.
    Vector(String),
}

/// The engine's answer to a [`DeckRequest`], in the same order.
#[derive(Clone, Debug, PartialEq)]
pub enum DeckAnswer {
    Text(String),
    Number(f64),
    /// One value per particle, by particle index.
    PerAtom(Vec<f64>),
    /// A global vector's elements, in order.
    Vector(Vec<f64>),
}

/// A fix's part in the implicit rolling friction ([`Fix::rolling_implicit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingPart {
    None,
    /// Its contacts add to the rolling bounds.
    Contacts,
    /// It is the per-sphere pass (`fix eepa/rolling/implicit`).
    Pass,
}

/// A fix. IDs are unique; `style` is the LIGGGHTS style name.
pub trait Fix: Any {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// Set-up at the start of a `run` (LIGGGHTS' init + setup): resolve materials, check.
    fn init(&mut self, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    fn initial_integrate(&mut self, _ctx: &mut FixContext) {}
    /// LIGGGHTS' `pre_exchange`: at a neighbour rebuild during a run, before the box is reset
    /// and the lists are built (particle insertion). Returns whether particles were added.
    fn pre_exchange(&mut self, _ctx: &mut FixContext) -> Result<bool, String> {
        Ok(false)
    }
    /// Whether this fix needs a neighbour rebuild now (checked after `initial_integrate`).
    fn wants_rebuild(&self, _ctx: &FixContext) -> bool {
        false
    }
    /// The neighbour lists were rebuilt (positions are those of the build).
    fn post_rebuild(&mut self, _ctx: &mut FixContext) {}
    fn pre_force(&mut self, _ctx: &mut FixContext) {}
    fn post_force(&mut self, _ctx: &mut FixContext) {}
    fn final_integrate(&mut self, _ctx: &mut FixContext) {}
    fn end_of_step(&mut self, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    /// What this fix needs evaluated now: at the end of step `step`, or during a run's set-up
    /// (`setup`, LIGGGHTS' `Fix::setup`). Empty for most fixes.
    fn deck_requests(&self, _step: u64, _setup: bool) -> Vec<DeckRequest> {
        Vec::new()
    }
    /// What this fix needs evaluated before its `initial_integrate` of step `step` (move/mesh
    /// linear/variable's velocity); the engine answers just before, through
    /// [`Fix::deck_answers`].
    fn initial_integrate_requests(&self, _step: u64) -> Vec<DeckRequest> {
        Vec::new()
    }
    /// What this fix needs evaluated before its `final_integrate` of step `step` (the servo
    /// wall's target variable), answered as [`Fix::initial_integrate_requests`] are.
    fn final_integrate_requests(&self, _step: u64) -> Vec<DeckRequest> {
        Vec::new()
    }
    /// What this fix needs evaluated before its `pre_force` of step `step` (or of the run's
    /// set-up force evaluation, `setup`): LIGGGHTS' fix adapt evaluates its variable there.
    /// The engine answers after the neighbour rebuild, through [`Fix::deck_answers`].
    fn pre_force_requests(&self, _step: u64, _setup: bool) -> Vec<DeckRequest> {
        Vec::new()
    }
    /// Whether this fix changes particle radii during a run (LIGGGHTS' `rad_mass_vary_flag`):
    /// the rebuild trigger then watches radii too, and pair constants follow them.
    fn varies_radii(&self) -> bool {
        false
    }
    /// The answers to [`Fix::deck_requests`], [`Fix::initial_integrate_requests`],
    /// [`Fix::pre_force_requests`] or [`Fix::final_integrate_requests`], in order.
    fn deck_answers(&mut self, _step: u64, _answers: Vec<DeckAnswer>, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    /// The state `write_restart` keeps for this fix (LIGGGHTS' `write_restart` and per-atom
    /// restart data); `None` when the fix keeps nothing.
    fn save_state(&self, _scene: &Scene) -> Option<Vec<u8>> {
        None
    }
    /// Take the state a restart file kept for a fix of this ID and style (LIGGGHTS'
    /// `Fix::restart`, called when the deck re-creates the fix after `read_restart`).
    fn load_state(&mut self, _data: &[u8], _scene: &mut Scene) -> Result<(), String> {
        Ok(())
    }
    /// Right after [`Fix::load_state`], at the fix's definition: the step and time step
    /// now (LIGGGHTS' post_create while a restart is in progress).
    fn after_restart(&mut self, _scene: &Scene, _step: u64, _dt: f64) {}
    /// Largest radius of the particles this fix will insert, m (LIGGGHTS' `Fix::max_rad`:
    /// the pair style's neighbour cutoff counts future particles).
    fn insertion_radius(&self) -> f64 {
        0.0
    }
    /// `reset_timestep`: the step number changed from `old` to `new` (LIGGGHTS'
    /// `Fix::reset_timestep`); an error stops the command.
    fn reset_timestep(&mut self, _new: u64, _old: u64, _scene: &Scene) -> Result<(), String> {
        Ok(())
    }
    /// Particles were removed or reordered: `kept[new] = old` index.
    fn particles_removed(&mut self, _kept: &[usize]) {}
    /// `f_ID` (no index).
    fn scalar(&self, _scene: &Scene) -> Result<f64, String> {
        Err(format!("fix {} ({}) has no global scalar", self.id(), self.style()))
    }
    /// `f_ID[i]`, 1-based.
    /// Length of the global vector (LIGGGHTS' size_vector); 0 without one.
    fn vector_len(&self, _scene: &Scene) -> usize {
        0
    }
    /// `f_ID[i][j]`, 1-based: the global array.
    fn array(&self, _row: usize, _column: usize, _scene: &Scene) -> Result<f64, String> {
        Err(format!("fix {} ({}) has no global array", self.id(), self.style()))
    }
    fn vector(&self, _index: usize, _scene: &Scene) -> Result<f64, String> {
        Err(format!("fix {} ({}) has no global vector", self.id(), self.style()))
    }
    /// `unfix`: undo what the fix put into the scene.
    fn remove(&mut self, _scene: &mut Scene) {}
    /// Whether the fix integrates particle motion (`fix nve/sphere`).
    fn integrates(&self) -> bool {
        false
    }
    /// Whether the fix's contacts use an implicit rolling model (`fix wall/gran ...
    /// rolling_friction edem/implicit`), or the fix is the implicit rolling pass itself
    /// (`fix ID all eepa/rolling/implicit`): the run then sums rolling bounds.
    fn rolling_implicit(&self) -> RollingPart {
        RollingPart::None
    }
    fn as_any(&self) -> &dyn Any;
}

