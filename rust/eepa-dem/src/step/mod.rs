//! One time step, in LIGGGHTS' order (verlet.cpp), over the parts of the engine it needs
//! ([`World`]: the scene, the fixes, the step's own state, the settings, the screen and log):
//!
//! set-up ([`setup_lists`], [`setup_forces`]): resolve the contact laws, check the time step,
//! build the neighbour lists, compute the forces without advancing any shear history;
//! each step ([`initial_integrate`] per fix, [`advance_lists`], [`advance_forces`],
//! [`final_integrate`] per fix, [`end_step`], then [`check`]): `initial_integrate` →
//! neighbour rebuild if any
//! particle moved more than half the skin (or a fix asks) → clear forces → `pre_force` → pair
//! forces → `post_force` (gravity, walls, in deck order) → `final_integrate`; the engine then
//! runs `end_of_step` (fixes that ask the deck for values) and the checks (finiteness,
//! stability).
//!
//! The step knows nothing of the deck or of what is written: the engine
//! drives runs, thermo output and dumps.

pub mod batch;
pub mod contacts;
pub mod energy;
pub mod fix;
pub mod fixes;
pub mod force;
pub mod integrate;
pub mod local;
pub mod neighbour;
pub mod stability;
pub mod timestep;
pub mod walls;

use std::time::Instant;

use eepa_law::Vec3;

use crate::console::Output;
use crate::scene::materials::{MaterialContext, ResolvedGran};
use crate::scene::periodic::Images;
use crate::scene::Scene;
use contacts::PairContacts;
use energy::Ledger;
use fix::{Fix, FixContext};
use fixes::gravity_of;
use force::ParticleView;
use neighbour::RebuildTrigger;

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

/// Run-time state carried between steps and runs.
#[derive(Debug, Default)]
pub struct StepState {
    /// The pair style resolved at the last set-up.
    pub law: Option<ResolvedGran>,
    pub contacts: PairContacts,
    pub trigger: RebuildTrigger,
    /// Particle IDs by index at the last build (to carry history by ID).
    pub ids_at_build: Vec<u32>,
    /// After `delete_atoms` renumbered IDs: the ID now of the particle at each index of the
    /// last build (0: deleted), which the next rebuild's partner lists are held by.
    pub holders: Option<Vec<u32>>,
    /// Rebuild at the next opportunity (particles added, moved by a command, skin changed).
    pub force_rebuild: bool,
    /// Steps since the last build (LIGGGHTS' `ago`).
    pub ago: u64,
    /// Neighbour builds in the current run.
    pub builds: u64,
    /// Step from which the next rebuild sorts the particles (Atom::nextsort).
    pub next_sort: u64,
    /// Bins of the current run's sorting.
    pub sort_bins: Option<SortBins>,
    /// The instability detector's margin (stability.rs).
    pub stability: stability::Monitor,
    /// Wall-clock start of the current run (thermo `cpu`; the detector's run identity).
    pub run_started: Option<Instant>,
    /// The energy ledger (`eepa-dem -energy FILE`), fed by the pair and wall loops.
    pub energy: Option<Box<Ledger>>,
    /// Some contact of the run uses an implicit rolling model: the force loops sum each
    /// sphere's rolling bound (set at set-up, [`implicit_rolling`]).
    pub implicit_rolling: bool,
    /// The neighbour cutoff fixed at the run's set-up (Neighbor::cutneighmax), m: sort bins
    /// and the neighbour stencil follow it even when a fix grows the spheres.
    pub cut_neigh_max: f64,
    /// Some fix changes radii during the run (LIGGGHTS' `radvary_flag`).
    pub radii_vary: bool,
    /// This run has warned that grown spheres have pairs the neighbour search misses.
    pub warned_unsearched: bool,
    /// `Particles::resized` when the pair constants were last cleared for it.
    pub constants_resized: u64,
    /// `-unstable warn`: the stability detector warns (once per run) instead of stopping.
    pub unstable_warn: bool,
    /// This run has warned that it is unstable.
    pub warned_unstable: bool,
}

/// The parts of the engine a step works on, lent for one call.
pub struct World<'a> {
    pub scene: &'a mut Scene,
    pub fixes: &'a mut [Box<dyn Fix>],
    pub state: &'a mut StepState,
    pub settings: &'a Settings,
    pub out: &'a mut Output,
    /// Current step number.
    pub step: u64,
    /// `thermo_modify lost ignore`: particles that leave the box are dropped, not an error.
    pub lost_ignore: bool,
}

impl World<'_> {
    /// Call `hook` on every fix in deck order.
    fn each_fix(&mut self, update: bool, mut hook: impl FnMut(&mut dyn Fix, &mut FixContext)) {
        let _ = self.each_fix_result(update, |f, ctx| {
            hook(f, ctx);
            Ok(())
        });
    }

    fn each_fix_result(&mut self, update: bool, mut hook: impl FnMut(&mut dyn Fix, &mut FixContext) -> Result<(), String>) -> Result<(), String> {
        let World { scene, fixes, state, settings, out, step, .. } = self;
        let mut ctx = FixContext { scene, out, energy: state.energy.as_deref_mut(), dt: settings.dt, step: *step, skin: settings.skin, update };
        for f in fixes.iter_mut() {
            hook(f.as_mut(), &mut ctx)?;
        }
        Ok(())
    }

    /// Call `hook` on fix `k` alone (the engine's `end_of_step`, fix by fix).
    pub fn fix_hook<T>(&mut self, k: usize, update: bool, hook: impl FnOnce(&mut dyn Fix, &mut FixContext) -> T) -> T {
        let World { scene, fixes, state, settings, out, step, .. } = self;
        let mut ctx = FixContext { scene, out, energy: state.energy.as_deref_mut(), dt: settings.dt, step: *step, skin: settings.skin, update };
        hook(fixes[k].as_mut(), &mut ctx)
    }
}

/// Resolve the pair style against the properties.
fn resolve_pair(w: &mut World) -> Result<(), String> {
    let Some(spec) = w.scene.pair_style.clone() else {
        w.state.law = None;
        return Ok(());
    };
    if !w.scene.pair_coeff {
        return Err("all pair coeffs are not set: add 'pair_coeff * *'".into());
    }
    let domain = w.scene.domain()?;
    let ctx = MaterialContext { properties: &w.scene.properties, ntypes: domain.ntypes, hard_particles: w.scene.hard_particles };
    let law = ResolvedGran::resolve(&spec, &ctx, None, "pair_style gran")?;
    let stride = law.history_len.max(1);
    if w.state.contacts.stride != stride {
        w.state.contacts.clear(stride);
        w.state.force_rebuild = true;
    }
    w.state.law = Some(law);
    // The cached per-pair constants belong to the previous law.
    w.state.contacts.constants.clear();
    Ok(())
}

/// Atom sorting bins (Atom::setup_sort_bins): cells of half the neighbour cutoff over the box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SortBins {
    pub lo: Vec3,
    /// Bins per length, 1/m, per dimension.
    pub inv: Vec3,
    pub n: [usize; 3],
}

impl SortBins {
    fn new(domain: &crate::scene::Domain, binsize: f64) -> SortBins {
        let bininv = 1.0 / binsize;
        let n = [0, 1, 2].map(|d| (((domain.hi[d] - domain.lo[d]) * bininv) as usize).max(1));
        let inv = [0, 1, 2].map(|d| n[d] as f64 / (domain.hi[d] - domain.lo[d]));
        SortBins { lo: domain.lo, inv, n }
    }
}

/// The granular neighbour cutoff (Neighbor::cutneighmax): twice the largest radius, of the
/// particles and of those fixes will insert (PairGran::init_one), plus the skin.
fn neighbour_cutoff(w: &World) -> f64 {
    let future = w.fixes.iter().map(|f| f.insertion_radius()).fold(0.0, f64::max);
    2.0 * w.scene.particles.max_radius().max(future) + w.settings.skin
}

/// LIGGGHTS' Atom::sort: order the particles by spatial bin (z, then y, then x), keeping the
/// order within a bin, every `atom_modify sort` steps and at each run's set-up. The order
/// matters beyond memory locality: it decides each pair's orientation, and LIGGGHTS flips
/// the sign of some history values when the orientation changes (see `PairContacts::rebuild`).
fn sort_particles(w: &mut World) {
    let every = w.settings.sort_every;
    w.state.next_sort = (w.step / every) * every + every;
    let Some(domain) = w.scene.domain.as_ref() else { return };
    if domain.shrink_wrapped() || w.state.sort_bins.is_none() {
        let binsize = if w.settings.sort_binsize > 0.0 { w.settings.sort_binsize } else { 0.5 * w.state.cut_neigh_max };
        w.state.sort_bins = Some(SortBins::new(domain, binsize));
    }
    let Some(bins) = w.state.sort_bins else { return };
    if bins.n[0] * bins.n[1] * bins.n[2] == 1 {
        return;
    }
    let x = &w.scene.particles.x;
    let bin_of = |p: &Vec3| -> usize {
        let c = [0, 1, 2].map(|d| {
            let k = ((p[d] - bins.lo[d]) * bins.inv[d]) as i64;
            k.clamp(0, bins.n[d] as i64 - 1) as usize
        });
        (c[2] * bins.n[1] + c[1]) * bins.n[0] + c[0]
    };
    let mut keyed: Vec<(usize, usize)> = x.iter().enumerate().map(|(i, p)| (bin_of(p), i)).collect();
    // A stable order by bin = LIGGGHTS' linked lists filled in reverse.
    keyed.sort_unstable();
    if keyed.iter().enumerate().all(|(k, &(_, i))| k == i) {
        return;
    }
    let order: Vec<usize> = keyed.into_iter().map(|(_, i)| i).collect();
    w.scene.particles.reorder(&order);
    for f in w.fixes.iter_mut() {
        f.particles_removed(&order);
    }
}

/// When a rebuild sorts the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sort {
    /// A run's set-up (Verlet::setup sorts whenever sorting is on).
    Setup,
    /// A step's rebuild (sorts once `next_sort` is reached).
    Step,
}

/// Rebuild the neighbour lists, in LIGGGHTS' order: during a run fixes first get
/// `pre_exchange` (particle insertion); the box is shrink-wrapped; particles beyond fixed
/// boundaries are lost (Comm::exchange); the particles are sorted when due; then the lists
/// are built and history carried over.
fn rebuild(w: &mut World, when: Sort) -> Result<(), String> {
    if when == Sort::Step {
        let mut added = false;
        w.each_fix_result(true, |f, ctx| {
            added |= f.pre_exchange(ctx)?;
            Ok(())
        })?;
        if added {
            // The new particles have no partners yet: the list below finds them.
            w.state.contacts.constants.clear();
        }
    }
    if let (Some(d), p) = (w.scene.domain.as_ref(), &mut w.scene.particles) {
        d.pbc(&mut p.x, &mut p.image);
    }
    let order = match w.scene.domain.as_mut() {
        Some(d) => {
            d.reset(&w.scene.particles.x, &w.scene.meshes);
            d.exchange_order(&w.scene.particles.x)
        }
        None => None,
    };
    if let Some(kept) = order {
        let before = w.scene.particles.len();
        if !w.lost_ignore {
            let p = &w.scene.particles;
            let mut in_order = vec![false; before];
            kept.iter().for_each(|&i| in_order[i] = true);
            let i = (0..before).find(|&i| !in_order[i]).unwrap_or(0);
            return Err(format!(
                "Lost atoms: original {before} current {} (atom {} at ({}, {}, {}) left the box at step {}; use 'thermo_modify lost ignore' to drop them)",
                kept.len(),
                p.id[i],
                p.x[i][0],
                p.x[i][1],
                p.x[i][2],
                w.step
            ));
        }
        w.scene.particles.reorder(&kept);
        for f in w.fixes.iter_mut() {
            f.particles_removed(&kept);
        }
    }
    let sort_due = w.settings.sort_every > 0 && (when == Sort::Setup || w.step >= w.state.next_sort);
    if sort_due {
        sort_particles(w);
    }
    let skin = w.settings.skin;
    // Comm::borders: images of the spheres near periodic sides.
    w.scene.images = match w.scene.domain.as_ref() {
        Some(d) if d.any_periodic() => Some(Images::build(d, &w.scene.particles, w.state.cut_neigh_max, skin)?),
        _ => None,
    };
    let flip = w.state.law.as_ref().map(|l| l.flip_on_swap()).unwrap_or_default();
    let p = &w.scene.particles;
    // The search runs over the particles and their images (particles first).
    let (x, r, ids) = match &w.scene.images {
        Some(im) => (&im.x[..], &im.radius[..], &im.id[..]),
        None => (&p.x[..], &p.radius[..], &p.id[..]),
    };
    let mut pairs = neighbour::build_pairs(x, r, skin);
    if let Some(im) = &w.scene.images {
        pairs.retain(|&[i, j]| im.keeps(i as usize, j as usize));
    }
    // LIGGGHTS' bins and stencil, fixed by this run's cutoff.
    let stencil = w.scene.domain.as_ref().map(|d| neighbour::Stencil::new(d.lo, d.hi, w.state.cut_neigh_max));
    if let Some(stencil) = &stencil {
        stencil.order_partners(&mut pairs, x);
    }
    if 2.0 * p.max_radius() + skin > w.state.cut_neigh_max {
        if let Some(stencil) = &stencil {
            let mut touching = 0;
            pairs.retain(|&[i, j]| {
                let (i, j) = (i as usize, j as usize);
                let reached = stencil.reaches(&x[i], &x[j]);
                if !reached && eepa_law::vector::norm(eepa_law::vector::sub(x[i], x[j])) < r[i] + r[j] {
                    touching += 1;
                }
                reached
            });
            if touching > 0 && !w.state.warned_unsearched {
                w.state.warned_unsearched = true;
                w.out.warning(&format!(
                    "step {}: spheres have grown past this run's neighbour cutoff of {:.6} m (fixed at its set-up): {touching} touching pairs lie in bins the neighbour search does not reach and get no contact force, as in LIGGGHTS. A skin larger than the growth of the largest diameter, or several shorter runs (each sets the cutoff anew), avoids this",
                    w.step, w.state.cut_neigh_max
                ));
            }
        }
    }
    let touching = |i: usize, j: usize| {
        let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
        let radsum = r[i] + r[j];
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < radsum * radsum
    };
    let old_ids = std::mem::take(&mut w.state.ids_at_build);
    let holders = w.state.holders.take();
    w.state.contacts.rebuild(pairs, ids, p.len(), &old_ids, holders.as_deref(), x.len(), &flip, touching);
    w.state.ids_at_build = ids.to_vec();
    w.state.trigger.store(&p.x, w.state.radii_vary.then_some(&p.radius[..]), skin);
    w.state.ago = 0;
    w.state.builds += 1;
    w.state.force_rebuild = false;
    w.each_fix(true, |f, ctx| f.post_rebuild(ctx));
    Ok(())
}

/// Whether the run's contacts use an implicit rolling model, and an error where a deck has
/// them only at walls without naming the pass: LIGGGHTS + eepa creates its fix from the pair
/// style only (a wall is created inside LIGGGHTS' own fix creation, where adding another fix
/// is unsafe), so the same deck is refused here too.
fn implicit_rolling(w: &World) -> Result<bool, String> {
    use fix::RollingPart;
    let pair = w.state.law.as_ref().is_some_and(|l| l.spec.rolling.is_implicit());
    let named = w.fixes.iter().any(|f| f.rolling_implicit() == RollingPart::Pass);
    let wall = w.fixes.iter().find(|f| f.rolling_implicit() == RollingPart::Contacts);
    if let (Some(f), false, false) = (wall, pair, named) {
        return Err(format!(
            "fix {} wall/gran: rolling_friction edem/implicit needs the per-sphere pass: add 'fix eepa_rolling all eepa/rolling/implicit' to the deck (or use rolling_friction edem/implicit in pair_style gran, which adds it)",
            f.id()
        ));
    }
    Ok(pair || wall.is_some())
}

/// Clear forces, then pre_force, pair forces, post_force.
fn compute_forces(w: &mut World, update: bool) {
    {
        let implicit = w.state.implicit_rolling;
        let p = &mut w.scene.particles;
        p.f.iter_mut().for_each(|f| *f = [0.0; 3]);
        p.torque.iter_mut().for_each(|t| *t = [0.0; 3]);
        p.rolling_bound.clear();
        if implicit {
            p.rolling_bound.resize(p.len(), 0.0);
        }
    }
    w.each_fix(update, |f, ctx| f.pre_force(ctx));
    if w.scene.particles.resized != w.state.constants_resized {
        // The cached m* and R* follow the radii and masses a fix has just changed.
        w.state.constants_resized = w.scene.particles.resized;
        w.state.contacts.constants.clear();
    }
    let n = w.scene.particles.len();
    if let Some(ledger) = w.state.energy.as_deref_mut() {
        ledger.begin_forces(n);
    }
    if let Some(law) = w.state.law.as_ref() {
        let Scene { particles, images, .. } = &mut *w.scene;
        // With periodic sides the loop runs over the particles and their images, whose sums
        // then go to their particles.
        let (view, f, torque, rolling_bound) = match images.as_mut() {
            Some(im) => {
                im.refresh(particles, w.state.radii_vary);
                im.begin_forces(&particles.f, &particles.torque, &particles.rolling_bound);
                let Images { kind, x, v, omega, radius, mass, f, torque, bound, .. } = im;
                (ParticleView { kind, x, v, omega, radius, mass }, f, torque, bound)
            }
            None => {
                let crate::scene::particles::Particles { kind, x, v, omega, radius, mass, f, torque, rolling_bound, .. } = particles;
                (ParticleView { kind, x, v, omega, radius, mass }, f, torque, rolling_bound)
            }
        };
        let contacts = &mut w.state.contacts;
        let dt = w.settings.dt;
        match w.state.energy.as_deref_mut() {
            // Energy bookkeeping: the same loop with the ledger as its tally (serial, over the
            // kernels as the table gives them; the same forces in the same order).
            Some(ledger) => crate::with_kernel!(law, k => {
                if contacts.constants.len() != contacts.pairs.len() {
                    force::pair_constants(&k, view, contacts);
                }
                let mut tally = energy::LedgerTally { ledger, layout: energy::Layout::of(law) };
                force::pair_forces(&k, view, contacts, f, torque, rolling_bound, dt, update, &mut tally)
            }),
            None => crate::with_kernel!(typed law, k => {
                if contacts.constants.len() != contacts.pairs.len() {
                    force::pair_constants(&k, view, contacts);
                }
                force::pair_forces(&k, view, contacts, f, torque, rolling_bound, dt, update, &mut ())
            }),
        }
        if let Some(im) = images.as_ref() {
            im.end_forces(&mut particles.f, &mut particles.torque, &mut particles.rolling_bound);
        }
    }
    w.each_fix(update, |f, ctx| f.post_force(ctx));
}

/// Set-up of a run (LIGGGHTS' `lmp->init()` + `Verlet::setup`, up to the sampling fixes,
/// which the engine runs): resolve the contact laws, initialise the fixes, check the time
/// step, build the lists ([`setup_lists`]); then, once the engine has answered what fixes ask
/// of the deck before their `pre_force`, compute the forces without advancing shear
/// histories ([`setup_forces`]).
pub fn setup_lists(w: &mut World) -> Result<(), String> {
    w.scene.domain()?;
    resolve_pair(w)?;
    w.each_fix_result(false, |f, ctx| f.init(ctx))?;
    w.state.implicit_rolling = implicit_rolling(w)?;
    for warning in timestep::check(w.scene, w.state.law.as_ref(), w.fixes, w.settings.dt) {
        w.out.warning(&warning);
    }
    // Pair::init_one and Neighbor::init: the cutoff of this run, before any fix's set-up.
    w.state.cut_neigh_max = neighbour_cutoff(w);
    w.state.radii_vary = w.fixes.iter().any(|f| f.varies_radii());
    if let (true, Some(f)) = (w.state.energy.is_some(), w.fixes.iter().find(|f| f.varies_radii())) {
        return Err(format!(
            "fix {} ({}) changes sphere sizes, which the energy ledger (-energy) has no account for: run this deck without -energy",
            f.id(),
            f.style()
        ));
    }
    if w.state.energy.is_some() && w.scene.domain()?.any_periodic() {
        return Err("the energy ledger (-energy) does not follow contacts across periodic boundaries: run this deck without -energy".into());
    }
    w.state.warned_unsearched = false;
    w.state.warned_unstable = false;
    // Atom::setup: the sort bins follow the box and the cutoff of this run.
    w.state.sort_bins = None;
    rebuild(w, Sort::Setup)
}

/// The second half of a run's set-up (see [`setup_lists`]).
pub fn setup_forces(w: &mut World) -> Result<(), String> {
    compute_forces(w, false);
    if let Some(ledger) = w.state.energy.as_deref_mut() {
        ledger.setup(&w.scene.particles, &gravity_of(w.fixes));
    }
    check_finite(w)
}

/// The first non-finite position or force, as an error naming step, particles and quantity.
fn check_finite(w: &World) -> Result<(), String> {
    let p = &w.scene.particles;
    // One cheap pass in the common case: x · 0 is 0 for a finite x and NaN otherwise, so the
    // sum below is non-zero (NaN) if anything is not finite. Four independent partial sums
    // let the compiler use vector instructions (one running sum could not be reordered).
    let finite = |a: &[[f64; 3]]| {
        let flat = a.as_flattened();
        let mut acc = [0.0f64; 4];
        let chunks = flat.chunks_exact(4);
        let rest = chunks.remainder();
        for c in chunks {
            for k in 0..4 {
                acc[k] += c[k] * 0.0;
            }
        }
        (acc[0] + acc[1] + acc[2] + acc[3] + rest.iter().map(|x| x * 0.0).sum::<f64>()) == 0.0
    };
    if finite(&p.x) && finite(&p.f) && finite(&p.v) && finite(&p.torque) {
        return Ok(());
    }
    let bad = |v: &[f64; 3]| !(v[0].is_finite() && v[1].is_finite() && v[2].is_finite());
    // Forces first: a non-finite force is the cause, positions and velocities its effect.
    for (what, values) in [("force", &p.f), ("torque", &p.torque), ("position", &p.x), ("velocity", &p.v)] {
        if let Some(i) = values.iter().position(bad) {
            let v = values[i];
            let mut partners = Vec::new();
            let c = &w.state.contacts;
            if i + 1 < c.incidence_start.len() {
                // A non-finite contact force reaches both of its spheres: the partners are the
                // spheres i touches whose force or torque is not finite either.
                for &e in &c.incidence[c.incidence_start[i] as usize..c.incidence_start[i + 1] as usize] {
                    let k = (e >> 1) as usize;
                    let other = c.pairs[k][1 - (e & 1) as usize] as usize;
                    let other = w.scene.images.as_ref().map_or(other, |im| im.particle(other));
                    if c.active[k] && (bad(&p.f[other]) || bad(&p.torque[other])) {
                        partners.push(p.id[other].to_string());
                    }
                }
            }
            let from = if partners.is_empty() {
                String::new()
            } else {
                format!(" (from its contact with atom {})", partners.join(", "))
            };
            return Err(format!(
                "non-finite {what} at step {}: atom {} has {what} ({}, {}, {}){from}; the run stops here",
                w.step, p.id[i], v[0], v[1], v[2]
            ));
        }
    }
    Ok(())
}

/// `initial_integrate` of fix `k` at step `w.step` (already advanced by the engine), which
/// runs them in deck order, answering before each what it asks of the deck
/// ([`Fix::initial_integrate_requests`]); then [`advance_lists`].
pub fn initial_integrate(w: &mut World, k: usize) {
    w.fix_hook(k, true, |f, ctx| f.initial_integrate(ctx));
}

/// The step after `initial_integrate` up to `pre_force`: the neighbour rebuild when due. The
/// engine then answers what fixes ask of the deck before their `pre_force`, and calls
/// [`advance_forces`].
pub fn advance_lists(w: &mut World) -> Result<(), String> {
    w.state.ago += 1;
    let ago = w.state.ago;
    let mut rebuild_now = w.state.force_rebuild;
    if !rebuild_now {
        let World { scene, fixes, state, settings, out, step, .. } = &mut *w;
        let ctx = FixContext { scene, out, energy: state.energy.as_deref_mut(), dt: settings.dt, step: *step, skin: settings.skin, update: true };
        rebuild_now = fixes.iter().any(|f| f.wants_rebuild(&ctx));
    }
    let s = w.settings;
    if !rebuild_now && ago >= s.neigh_delay && ago % s.neigh_every == 0 {
        rebuild_now = !s.neigh_check || w.state.trigger.moved_too_far(&w.scene.particles.x, &w.scene.particles.radius);
    }
    if rebuild_now {
        let kinetic = w.state.energy.as_ref().map(|_| {
            let (t, r) = energy::kinetic_energy(&w.scene.particles);
            t + r
        });
        rebuild(w, Sort::Step)?;
        if let (Some(ledger), Some(before)) = (w.state.energy.as_deref_mut(), kinetic) {
            ledger.rebuilt(&w.scene.particles, before);
        }
    }
    Ok(())
}

/// The forces of a step: clearing them, `pre_force`, pair forces, `post_force`. The engine
/// then runs [`final_integrate`] per fix (answering before each what it asks of the deck) and
/// [`end_step`].
pub fn advance_forces(w: &mut World) -> Result<(), String> {
    compute_forces(w, true);
    Ok(())
}

/// `final_integrate` of fix `k`.
pub fn final_integrate(w: &mut World, k: usize) {
    w.fix_hook(k, true, |f, ctx| f.final_integrate(ctx));
}

/// After every fix's `final_integrate`: the energy ledger's step; the engine then runs
/// `end_of_step` and [`check`].
pub fn end_step(w: &mut World) {
    // Only with the ledger on: the gravity list is built for it alone.
    if let Some(ledger) = w.state.energy.as_deref_mut() {
        ledger.end_of_step(&w.scene.particles, &gravity_of(w.fixes), w.settings.dt);
    }
}

/// The end-of-step checks: every force, torque, position and velocity finite, and no contact
/// or particle past the stability limits (`stability`).
pub fn check(w: &mut World) -> Result<(), String> {
    check_finite(w)?;
    let view = stability::View {
        scene: w.scene,
        fixes: w.fixes,
        law: w.state.law.as_ref(),
        contacts: &w.state.contacts,
        dt: w.settings.dt,
        step: w.step,
    };
    match stability::check(&view, &mut w.state.stability, w.state.run_started) {
        Err(e) if w.state.unstable_warn => {
            if !w.state.warned_unstable {
                w.state.warned_unstable = true;
                w.out.warning(&format!("{e}; the run carries on (-unstable warn), as LIGGGHTS would, and warns no more this run"));
            }
            Ok(())
        }
        other => other,
    }
}
