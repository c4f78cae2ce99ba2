//! A run, step by step, in LIGGGHTS' order (verlet.cpp):
//!
//! set-up: resolve the contact laws, check the time step, build the neighbour lists, compute
//! the forces without advancing any shear history, write thermo and dumps;
//! then each step: `initial_integrate` → neighbour rebuild if any particle moved more than
//! half the skin (or a fix asks) → clear forces → `pre_force` → pair forces → `post_force`
//! (gravity, walls, in deck order) → `final_integrate` → `end_of_step` → finiteness check →
//! output.

pub mod batch;
pub mod contacts;
pub mod energy;
pub mod force;
pub mod integrate;
pub mod neighbour;
pub mod stability;
pub mod timestep;

use std::time::Instant;

use eepa_law::Vec3;

use crate::engine::{Engine, VariableReader};
use crate::scene::fixes::{DeckAnswer, DeckRequest, FixContext};
use crate::scene::materials::{MaterialContext, ResolvedGran};
use contacts::PairContacts;
use force::ParticleView;
use neighbour::RebuildTrigger;

/// Run-time state carried between steps and runs.
#[derive(Debug, Default)]
pub struct StepState {
    /// The pair style resolved at the last set-up.
    pub law: Option<ResolvedGran>,
    pub contacts: PairContacts,
    pub trigger: RebuildTrigger,
    /// Particle IDs by index at the last build (to carry history by ID).
    pub ids_at_build: Vec<u32>,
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
}

/// `run N [upto] [pre yes|no] [post yes|no]`.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions {
    pub steps: u64,
    pub upto: bool,
    pub pre: bool,
    pub post: bool,
}

/// Call `hook` on every fix in deck order.
fn each_fix(engine: &mut Engine, update: bool, mut hook: impl FnMut(&mut dyn crate::scene::fixes::Fix, &mut FixContext)) {
    let Engine { fixes, scene, settings, step, out, .. } = engine;
    let mut ctx = FixContext { scene, out, dt: settings.dt, step: *step, skin: settings.skin, update };
    for f in fixes.iter_mut() {
        hook(f.as_mut(), &mut ctx);
    }
}

fn each_fix_result(
    engine: &mut Engine,
    update: bool,
    mut hook: impl FnMut(&mut dyn crate::scene::fixes::Fix, &mut FixContext) -> Result<(), String>,
) -> Result<(), String> {
    let Engine { fixes, scene, settings, step, out, .. } = engine;
    let mut ctx = FixContext { scene, out, dt: settings.dt, step: *step, skin: settings.skin, update };
    for f in fixes.iter_mut() {
        hook(f.as_mut(), &mut ctx)?;
    }
    Ok(())
}

/// Answer what fix `k` asks of the deck (see [`DeckRequest`]).
fn answer(engine: &Engine, requests: &[DeckRequest], vars: Option<VariableReader>) -> Result<Vec<DeckAnswer>, String> {
    let no_deck = || "this needs the deck's variables, which are not available here".to_string();
    requests
        .iter()
        .map(|r| match r {
            DeckRequest::Substitute(text) => Ok(DeckAnswer::Text(vars.ok_or_else(no_deck)?.substitute(engine, text)?)),
            DeckRequest::Value(reference) => {
                let value = match reference.get(..2) {
                    Some("v_") => vars.ok_or_else(no_deck)?.equal(engine, &reference[2..])?,
                    Some("c_") => engine.reference_value(reference, 'c')?,
                    Some("f_") => engine.reference_value(reference, 'f')?,
                    _ => return Err(format!("'{reference}' is not a c_, f_ or v_ reference")),
                };
                Ok(DeckAnswer::Number(value))
            }
        })
        .collect()
}

/// LIGGGHTS' `modify->end_of_step` (or, with `setup`, the part of `modify->setup` that
/// samples: fix ave/time): each fix in deck order runs its own hook, then gets what it asked
/// the deck for, before the next fix runs.
fn end_of_step(engine: &mut Engine, vars: Option<VariableReader>, setup: bool) -> Result<(), String> {
    let step = engine.step;
    for k in 0..engine.fixes.len() {
        if !setup {
            let Engine { fixes, scene, settings, out, .. } = &mut *engine;
            let mut ctx = FixContext { scene, out, dt: settings.dt, step, skin: settings.skin, update: true };
            fixes[k].end_of_step(&mut ctx)?;
        }
        let requests = engine.fixes[k].deck_requests(step, setup);
        if requests.is_empty() {
            continue;
        }
        let answers = answer(engine, &requests, vars).map_err(|e| format!("fix {}: {e}", engine.fixes[k].id()))?;
        let Engine { fixes, scene, settings, out, .. } = &mut *engine;
        let mut ctx = FixContext { scene, out, dt: settings.dt, step, skin: settings.skin, update: !setup };
        fixes[k].deck_answers(step, answers, &mut ctx)?;
    }
    Ok(())
}

/// Resolve the pair style against the properties.
fn resolve_pair(engine: &mut Engine) -> Result<(), String> {
    let Some(spec) = engine.scene.pair_style.clone() else {
        engine.state.law = None;
        return Ok(());
    };
    if !engine.scene.pair_coeff {
        return Err("all pair coeffs are not set: add 'pair_coeff * *'".into());
    }
    let domain = engine.scene.domain()?;
    let ctx = MaterialContext { properties: &engine.scene.properties, ntypes: domain.ntypes, hard_particles: engine.scene.hard_particles };
    let law = ResolvedGran::resolve(&spec, &ctx, None, "pair_style gran")?;
    let stride = law.history_len.max(1);
    if engine.state.contacts.stride != stride {
        engine.state.contacts.clear(stride);
        engine.state.force_rebuild = true;
    }
    engine.state.law = Some(law);
    // The cached per-pair constants belong to the previous law.
    engine.state.contacts.constants.clear();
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
fn neighbour_cutoff(engine: &Engine) -> f64 {
    let future = engine.fixes.iter().map(|f| f.insertion_radius()).fold(0.0, f64::max);
    2.0 * engine.scene.particles.max_radius().max(future) + engine.settings.skin
}

/// LIGGGHTS' Atom::sort: order the particles by spatial bin (z, then y, then x), keeping the
/// order within a bin, every `atom_modify sort` steps and at each run's set-up. The order
/// matters beyond memory locality: it decides each pair's orientation, and LIGGGHTS flips
/// the sign of some history values when the orientation changes (see `PairContacts::rebuild`).
fn sort_particles(engine: &mut Engine) {
    let every = engine.settings.sort_every;
    engine.state.next_sort = (engine.step / every) * every + every;
    let Some(domain) = engine.scene.domain.as_ref() else { return };
    if domain.shrink_wrapped() || engine.state.sort_bins.is_none() {
        let binsize = if engine.settings.sort_binsize > 0.0 { engine.settings.sort_binsize } else { 0.5 * neighbour_cutoff(engine) };
        engine.state.sort_bins = Some(SortBins::new(domain, binsize));
    }
    let Some(bins) = engine.state.sort_bins else { return };
    if bins.n[0] * bins.n[1] * bins.n[2] == 1 {
        return;
    }
    let x = &engine.scene.particles.x;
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
    engine.scene.particles.reorder(&order);
    for f in engine.fixes.iter_mut() {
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
fn rebuild(engine: &mut Engine, when: Sort) -> Result<(), String> {
    if when == Sort::Step {
        let mut added = false;
        each_fix_result(engine, true, |f, ctx| {
            added |= f.pre_exchange(ctx)?;
            Ok(())
        })?;
        if added {
            // The new particles have no partners yet: the list below finds them.
            engine.state.contacts.constants.clear();
        }
    }
    let order = match engine.scene.domain.as_mut() {
        Some(d) => {
            d.reset(&engine.scene.particles.x);
            d.exchange_order(&engine.scene.particles.x)
        }
        None => None,
    };
    if let Some(kept) = order {
        let before = engine.scene.particles.len();
        if !engine.thermo.lost_ignore {
            let p = &engine.scene.particles;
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
                engine.step
            ));
        }
        engine.scene.particles.reorder(&kept);
        for f in engine.fixes.iter_mut() {
            f.particles_removed(&kept);
        }
    }
    let sort_due = engine.settings.sort_every > 0 && (when == Sort::Setup || engine.step >= engine.state.next_sort);
    if sort_due {
        sort_particles(engine);
    }
    let flip = engine.state.law.as_ref().map(|l| l.flip_on_swap()).unwrap_or_default();
    let p = &engine.scene.particles;
    let skin = engine.settings.skin;
    let pairs = neighbour::build_pairs(&p.x, &p.radius, skin);
    let x = &p.x;
    let r = &p.radius;
    let touching = |i: usize, j: usize| {
        let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
        let radsum = r[i] + r[j];
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < radsum * radsum
    };
    let old_ids = std::mem::take(&mut engine.state.ids_at_build);
    engine.state.contacts.rebuild(pairs, &p.id, &old_ids, p.len(), &flip, touching);
    engine.state.ids_at_build = p.id.clone();
    engine.state.trigger.store(&p.x, skin);
    engine.state.ago = 0;
    engine.state.builds += 1;
    engine.state.force_rebuild = false;
    each_fix(engine, true, |f, ctx| f.post_rebuild(ctx));
    Ok(())
}

/// Clear forces, then pre_force, pair forces, post_force.
fn compute_forces(engine: &mut Engine, update: bool) {
    {
        let p = &mut engine.scene.particles;
        p.f.iter_mut().for_each(|f| *f = [0.0; 3]);
        p.torque.iter_mut().for_each(|t| *t = [0.0; 3]);
    }
    each_fix(engine, update, |f, ctx| f.pre_force(ctx));
    energy::begin_forces(engine);
    if let Some(law) = engine.state.law.as_ref() {
        let crate::scene::particles::Particles { kind, x, v, omega, radius, mass, f, torque, .. } = &mut engine.scene.particles;
        let view = ParticleView { kind, x, v, omega, radius, mass };
        let contacts = &mut engine.state.contacts;
        let ledger = engine.scene.energy.as_deref_mut();
        let dt = engine.settings.dt;
        match ledger {
            // Energy bookkeeping: its own serial copy of the pair loop (same forces, same
            // order), over the kernels as the table gives them.
            Some(ledger) => crate::with_kernel!(law, k => {
                if contacts.constants.len() != contacts.pairs.len() {
                    force::pair_constants(&k, view, contacts);
                }
                energy::pair_forces(&k, energy::Layout::of(law), view, contacts, f, torque, dt, update, ledger)
            }),
            None => crate::with_kernel!(typed law, k => {
                if contacts.constants.len() != contacts.pairs.len() {
                    force::pair_constants(&k, view, contacts);
                }
                force::pair_forces(&k, view, contacts, f, torque, dt, update)
            }),
        }
    }
    each_fix(engine, update, |f, ctx| f.post_force(ctx));
}

/// Set-up of a run (LIGGGHTS' `lmp->init()` + `Verlet::setup`): resolve the contact laws,
/// initialise the fixes, check the time step, build the lists, compute the forces without
/// advancing shear histories, and let the fixes that sample at set-up sample.
fn setup(engine: &mut Engine, vars: Option<VariableReader>) -> Result<(), String> {
    engine.scene.domain()?;
    // Restart states not claimed by a re-created fix by now are dropped (restart_deallocate).
    engine.restart_states.clear();
    resolve_pair(engine)?;
    each_fix_result(engine, false, |f, ctx| f.init(ctx))?;
    for w in timestep::check(engine) {
        engine.out.warning(&w);
    }
    // Atom::setup: the sort bins follow the box and the cutoff of this run.
    engine.state.sort_bins = None;
    rebuild(engine, Sort::Setup)?;
    compute_forces(engine, false);
    energy::setup(engine);
    engine.has_run = true;
    engine.fixes_changed = false;
    check_finite(engine)?;
    end_of_step(engine, vars, true)
}

fn thermo_line(engine: &Engine, vars: Option<VariableReader>) -> Result<String, String> {
    let values = engine
        .thermo
        .keywords
        .iter()
        .map(|k| engine.thermo_value(k, vars))
        .collect::<Result<Vec<_>, _>>()?;
    engine.thermo.line(&values)
}

fn write_dumps(engine: &mut Engine, setup: bool) -> Result<(), String> {
    let step = engine.step;
    for k in 0..engine.dumps.len() {
        if !engine.dumps[k].due(step, setup) {
            continue;
        }
        let mut computed = Vec::new();
        for (cid, col) in engine.dumps[k].compute_columns() {
            let c = engine.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("dump {}: compute '{cid}' does not exist", engine.dumps[k].id))?;
            computed.push(c.peratom(engine, col)?);
        }
        let Engine { dumps, scene, .. } = &mut *engine;
        dumps[k].write(scene, step, &computed)?;
    }
    Ok(())
}

/// The first non-finite position or force, as an error naming step, particles and quantity.
fn check_finite(engine: &Engine) -> Result<(), String> {
    let p = &engine.scene.particles;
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
            let c = &engine.state.contacts;
            if i + 1 < c.incidence_start.len() {
                // A non-finite contact force reaches both of its spheres: the partners are the
                // spheres i touches whose force or torque is not finite either.
                for &e in &c.incidence[c.incidence_start[i] as usize..c.incidence_start[i + 1] as usize] {
                    let k = (e >> 1) as usize;
                    let other = c.pairs[k][1 - (e & 1) as usize] as usize;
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
                engine.step, p.id[i], v[0], v[1], v[2]
            ));
        }
    }
    Ok(())
}

/// `run`. With `pre no` after a first run, nothing is set up (LIGGGHTS only sets up its
/// output then): the forces, lists and fix states of the last step carry on. If atoms or
/// fixes changed since the last set-up, a `pre no` run sets up anyway, with a warning.
pub fn run(engine: &mut Engine, opts: RunOptions, vars: Option<VariableReader>) -> Result<(), String> {
    let stale = engine.fixes_changed || engine.state.force_rebuild;
    let full = opts.pre || !engine.has_run || stale;
    if !opts.pre && engine.has_run && stale {
        engine.out.warning("run pre no after fixes or atoms changed: setting up the run anyway");
    }
    if full {
        engine.out.line("Setting up run ...");
        setup(engine, vars)?;
    }
    engine.run_started = Some(Instant::now());
    engine.state.builds = 0;
    let start_step = engine.step;
    let last = start_step + opts.steps;
    engine.out.line(&engine.thermo.header());
    let line = thermo_line(engine, vars)?;
    engine.out.line(&line);
    energy::write_row(engine)?;
    write_dumps(engine, true)?;

    let started = Instant::now();
    let result = (|| -> Result<(), String> {
        while engine.step < last {
            one_step(engine, vars)?;
            if engine.thermo.every > 0 && engine.step % engine.thermo.every == 0 || engine.step == last {
                let line = thermo_line(engine, vars)?;
                engine.out.line(&line);
                energy::write_row(engine)?;
            }
            write_dumps(engine, false)?;
            let (step, time, n) = (engine.step, engine.time(), engine.scene.particles.len());
            if let Some(p) = engine.out.progress.as_mut() {
                p.step(step, time, n);
            }
            crate::signal::check(engine.step)?;
        }
        Ok(())
    })();
    engine.out.flush();
    result?;
    // Finish::end: the loop summary always, the statistics only with `post yes`.
    let elapsed = started.elapsed().as_secs_f64();
    engine.out.line(&format!(
        "Loop time of {} on 1 procs for {} steps with {} atoms, finish time {}",
        crate::output::cformat::format_g(elapsed, 6),
        opts.steps,
        engine.scene.particles.len(),
        ctime_now()
    ));
    if opts.post {
        engine.out.line(&format!("Total # of neighbors = {}", engine.state.contacts.pairs.len()));
        engine.out.line(&format!("Particle-particle contacts = {}", engine.state.contacts.active_count()));
        engine.out.line(&format!("Neighbor list builds = {}", engine.state.builds));
        engine.out.line("");
    }
    engine.out.flush();
    Ok(())
}

/// The local time as C's `ctime` prints it (without the newline), for the loop summary.
fn ctime_now() -> String {
    let mut buf = [0 as libc::c_char; 64];
    // SAFETY: `time` accepts a null pointer; `localtime_r` writes into the `tm` we own;
    // `strftime` writes at most `buf.len()` bytes, NUL-terminated, into `buf`.
    unsafe {
        let now = libc::time(std::ptr::null_mut());
        let mut tm: libc::tm = std::mem::zeroed();
        if libc::localtime_r(&now, &mut tm).is_null() {
            return String::new();
        }
        let n = libc::strftime(buf.as_mut_ptr(), buf.len(), c"%a %b %e %H:%M:%S %Y".as_ptr(), &tm);
        String::from_utf8_lossy(std::slice::from_raw_parts(buf.as_ptr() as *const u8, n)).into_owned()
    }
}

/// One time step.
pub fn one_step(engine: &mut Engine, vars: Option<VariableReader>) -> Result<(), String> {
    engine.step += 1;
    each_fix(engine, true, |f, ctx| f.initial_integrate(ctx));
    engine.state.ago += 1;
    let ago = engine.state.ago;
    let mut rebuild_now = engine.state.force_rebuild;
    if !rebuild_now {
        let Engine { fixes, scene, settings, step, out, .. } = &mut *engine;
        let ctx = FixContext { scene, out, dt: settings.dt, step: *step, skin: settings.skin, update: true };
        rebuild_now = fixes.iter().any(|f| f.wants_rebuild(&ctx));
    }
    let s = &engine.settings;
    if !rebuild_now && ago >= s.neigh_delay && ago % s.neigh_every == 0 {
        rebuild_now = !s.neigh_check || engine.state.trigger.moved_too_far(&engine.scene.particles.x);
    }
    if rebuild_now {
        let kinetic = energy::before_rebuild(engine);
        rebuild(engine, Sort::Step)?;
        energy::after_rebuild(engine, kinetic);
    }
    compute_forces(engine, true);
    each_fix(engine, true, |f, ctx| f.final_integrate(ctx));
    energy::end_of_step(engine);
    end_of_step(engine, vars, false)?;
    check_finite(engine)?;
    stability::check(engine)
}
