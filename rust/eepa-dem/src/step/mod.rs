//! A run, step by step, in LIGGGHTS' order (verlet.cpp):
//!
//! set-up: resolve the contact laws, check the time step, build the neighbour lists, compute
//! the forces without advancing any shear history, write thermo and dumps;
//! then each step: `initial_integrate` → neighbour rebuild if any particle moved more than
//! half the skin (or a fix asks) → clear forces → `pre_force` → pair forces → `post_force`
//! (gravity, walls, in deck order) → `final_integrate` → `end_of_step` → finiteness check →
//! output.

pub mod contacts;
pub mod force;
pub mod integrate;
pub mod neighbour;
pub mod timestep;

use std::io::IsTerminal;
use std::time::Instant;

use crate::engine::{Engine, VariableReader};
use crate::scene::fixes::FixContext;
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
    let Engine { fixes, scene, settings, step, .. } = engine;
    let mut ctx = FixContext { scene, dt: settings.dt, step: *step, skin: settings.skin, update };
    for f in fixes.iter_mut() {
        hook(f.as_mut(), &mut ctx);
    }
}

fn each_fix_result(
    engine: &mut Engine,
    update: bool,
    mut hook: impl FnMut(&mut dyn crate::scene::fixes::Fix, &mut FixContext) -> Result<(), String>,
) -> Result<(), String> {
    let Engine { fixes, scene, settings, step, .. } = engine;
    let mut ctx = FixContext { scene, dt: settings.dt, step: *step, skin: settings.skin, update };
    for f in fixes.iter_mut() {
        hook(f.as_mut(), &mut ctx)?;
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

/// Rebuild the neighbour lists (and lose particles beyond fixed boundaries).
fn rebuild(engine: &mut Engine) -> Result<(), String> {
    let lost = match engine.scene.domain.as_mut() {
        Some(d) => d.reset(&engine.scene.particles.x),
        None => Vec::new(),
    };
    if !lost.is_empty() {
        let before = engine.scene.particles.len();
        if !engine.thermo.lost_ignore {
            let i = lost[0];
            let p = &engine.scene.particles;
            return Err(format!(
                "Lost atoms: original {before} current {} (atom {} at ({}, {}, {}) left the box at step {}; use 'thermo_modify lost ignore' to drop them)",
                before - lost.len(),
                p.id[i],
                p.x[i][0],
                p.x[i][1],
                p.x[i][2],
                engine.step
            ));
        }
        let mut gone = vec![false; before];
        for &i in &lost {
            gone[i] = true;
        }
        let kept = engine.scene.particles.retain(|i| !gone[i]);
        for f in engine.fixes.iter_mut() {
            f.particles_removed(&kept);
        }
    }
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
    engine.state.contacts.rebuild(pairs, &p.id, &old_ids, p.len(), touching);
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
    if let Some(law) = engine.state.law.as_ref() {
        let crate::scene::particles::Particles { kind, x, v, omega, radius, mass, f, torque, .. } = &mut engine.scene.particles;
        let view = ParticleView { kind, x, v, omega, radius, mass };
        let contacts = &mut engine.state.contacts;
        crate::with_kernel!(law, k => {
            if contacts.constants.len() != contacts.pairs.len() {
                force::pair_constants(&k, view, contacts);
            }
            force::pair_forces(&k, view, contacts, f, torque, engine.settings.dt, update)
        });
    }
    each_fix(engine, update, |f, ctx| f.post_force(ctx));
}

/// Set-up of a run.
fn setup(engine: &mut Engine, full: bool) -> Result<(), String> {
    engine.scene.domain()?;
    if full {
        resolve_pair(engine)?;
        each_fix_result(engine, false, |f, ctx| f.init(ctx))?;
        for w in timestep::check(engine) {
            engine.out.warning(&w);
        }
        rebuild(engine)?;
    } else if engine.state.force_rebuild {
        rebuild(engine)?;
    }
    compute_forces(engine, false);
    engine.has_run = true;
    check_finite(engine)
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

fn write_dumps(engine: &mut Engine, force: bool) -> Result<(), String> {
    let Engine { dumps, scene, step, .. } = engine;
    for d in dumps.iter_mut() {
        d.write(scene, *step, force)?;
    }
    Ok(())
}

/// The first non-finite position or force, as an error naming step, particles and quantity.
fn check_finite(engine: &Engine) -> Result<(), String> {
    let p = &engine.scene.particles;
    // A NaN or an infinity anywhere makes the sum non-finite: one cheap pass in the common case.
    let sum = |a: &[[f64; 3]]| a.iter().fold(0.0, |s, v| s + (v[0] * 0.0 + v[1] * 0.0 + v[2] * 0.0));
    if (sum(&p.x) + sum(&p.f) + sum(&p.v) + sum(&p.torque)) == 0.0 {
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
                for &e in &c.incidence[c.incidence_start[i] as usize..c.incidence_start[i + 1] as usize] {
                    let k = (e >> 1) as usize;
                    let o = &c.output[k];
                    if o.active && (bad(&o.force) || bad(&o.torque_i) || bad(&o.torque_j)) {
                        let other = c.pairs[k][1 - (e & 1) as usize] as usize;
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

/// `run`.
pub fn run(engine: &mut Engine, opts: RunOptions, vars: Option<VariableReader>) -> Result<(), String> {
    let full = opts.pre || !engine.has_run;
    if full {
        engine.out.line("Setting up run ...");
    }
    setup(engine, full)?;
    engine.run_started = Some(Instant::now());
    engine.state.builds = 0;
    let start_step = engine.step;
    let last = start_step + opts.steps;
    engine.out.line(&engine.thermo.header());
    let line = thermo_line(engine, vars)?;
    engine.out.line(&line);
    write_dumps(engine, false)?;

    let bar = (engine.progress && opts.steps >= 2000 && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(opts.steps);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {msg}  eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let started = Instant::now();
    let result = (|| -> Result<(), String> {
        while engine.step < last {
            one_step(engine)?;
            if engine.thermo.every > 0 && engine.step % engine.thermo.every == 0 || engine.step == last {
                let line = thermo_line(engine, vars)?;
                engine.out.line(&line);
            }
            write_dumps(engine, false)?;
            if let Some(bar) = &bar {
                let done = engine.step - start_step;
                if done % 200 == 0 || engine.step == last {
                    let rate = (done as f64) * engine.scene.particles.len() as f64 / started.elapsed().as_secs_f64().max(1e-9);
                    bar.set_position(done);
                    bar.set_message(format!("t = {:.4e} s  {:.3e} particle-steps/s", engine.time(), rate));
                }
            }
        }
        Ok(())
    })();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    engine.out.flush();
    result?;
    if opts.post {
        let elapsed = started.elapsed().as_secs_f64();
        engine.out.line(&format!(
            "Loop time of {} on 1 procs for {} steps with {} atoms",
            crate::output::cformat::format_g(elapsed, 6),
            opts.steps,
            engine.scene.particles.len()
        ));
        engine.out.line(&format!("Total # of neighbors = {}", engine.state.contacts.pairs.len()));
        engine.out.line(&format!("Particle-particle contacts = {}", engine.state.contacts.active_count()));
        engine.out.line(&format!("Neighbor list builds = {}", engine.state.builds));
        engine.out.line("");
    }
    engine.out.flush();
    Ok(())
}

/// One time step.
pub fn one_step(engine: &mut Engine) -> Result<(), String> {
    engine.step += 1;
    each_fix(engine, true, |f, ctx| f.initial_integrate(ctx));
    engine.state.ago += 1;
    let ago = engine.state.ago;
    let mut rebuild_now = engine.state.force_rebuild;
    if !rebuild_now {
        let Engine { fixes, scene, settings, step, .. } = &mut *engine;
        let ctx = FixContext { scene, dt: settings.dt, step: *step, skin: settings.skin, update: true };
        rebuild_now = fixes.iter().any(|f| f.wants_rebuild(&ctx));
    }
    let s = &engine.settings;
    if !rebuild_now && ago >= s.neigh_delay && ago % s.neigh_every == 0 {
        rebuild_now = !s.neigh_check || engine.state.trigger.moved_too_far(&engine.scene.particles.x);
    }
    if rebuild_now {
        rebuild(engine)?;
    }
    compute_forces(engine, true);
    each_fix(engine, true, |f, ctx| f.final_integrate(ctx));
    each_fix_result(engine, true, |f, ctx| f.end_of_step(ctx))?;
    check_finite(engine)
}
