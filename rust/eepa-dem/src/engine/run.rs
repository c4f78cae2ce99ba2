//! `run`: a run's set-up, its steps with thermo output, dumps and the progress line, and the
//! loop summary, in LIGGGHTS' order (verlet.cpp, finish.cpp). The step itself is
//! `crate::step`; what needs the deck (thermo keywords, fixes that ask for values) is here.

use std::time::Instant;

use super::{arg, Engine, VariableReader};
use crate::output::compute::ComputeView;
use crate::scene::parse::{expect_keyword_value, integer, on_off};
use crate::step;
use crate::step::fix::{DeckAnswer, DeckRequest};

/// `run N [upto] [pre yes|no] [post yes|no]`.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions {
    pub steps: u64,
    pub upto: bool,
    pub pre: bool,
    pub post: bool,
}

impl Engine {
    pub(super) fn run(&mut self, args: &[String], vars: Option<VariableReader>) -> Result<(), String> {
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
        run_loop(self, opts, vars)
    }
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
            DeckRequest::Vector(reference) => Ok(DeckAnswer::Vector(engine.vector_values(reference)?)),
            DeckRequest::PerAtom(name) => {
                let deck = vars.ok_or_else(no_deck)?;
                match (deck.atom(engine, name)?, deck.variable_is_equal(name)) {
                    (Some(values), _) => Ok(DeckAnswer::PerAtom(values)),
                    (None, Some(true)) => Ok(DeckAnswer::Number(deck.equal(engine, name)?)),
                    (None, Some(false)) => Err(format!("variable '{name}' is neither equal- nor atom-style")),
                    (None, None) => Err(format!("variable '{name}' does not exist")),
                }
            }
        })
        .collect()
}

/// Fix by fix in deck order: answer what the fix asks of the deck (`requests`), then run its
/// hook (`initial_integrate`, `final_integrate`), as LIGGGHTS' fixes evaluate their variables
/// inside those hooks.
fn each_fix_answered(
    engine: &mut Engine,
    vars: Option<VariableReader>,
    requests: impl Fn(&dyn crate::step::fix::Fix, u64) -> Vec<DeckRequest>,
    hook: fn(&mut step::World, usize),
) -> Result<(), String> {
    for k in 0..engine.fixes.len() {
        let asked = requests(engine.fixes[k].as_ref(), engine.step);
        answer_fix(engine, vars, k, &asked, true)?;
        hook(&mut engine.world(), k);
    }
    Ok(())
}

/// Give fix `k` the deck's answers to `requests` (nothing when it asked nothing); `update` as
/// in the fix's hooks (false during a run's set-up).
fn answer_fix(engine: &mut Engine, vars: Option<VariableReader>, k: usize, requests: &[DeckRequest], update: bool) -> Result<(), String> {
    if requests.is_empty() {
        return Ok(());
    }
    let step = engine.step;
    let answers = answer(engine, requests, vars).map_err(|e| format!("fix {}: {e}", engine.fixes[k].id()))?;
    engine.world().fix_hook(k, update, |f, ctx| f.deck_answers(step, answers, ctx))
}

/// What fixes ask of the deck before their `pre_force` (fix adapt's variable), answered
/// after the step's neighbour rebuild, in deck order.
fn pre_force_answers(engine: &mut Engine, vars: Option<VariableReader>, setup: bool) -> Result<(), String> {
    for k in 0..engine.fixes.len() {
        let requests = engine.fixes[k].pre_force_requests(engine.step, setup);
        answer_fix(engine, vars, k, &requests, !setup)?;
    }
    Ok(())
}

/// LIGGGHTS' `modify->end_of_step` (or, with `setup`, the part of `modify->setup` that
/// samples: fix ave/time): each fix in deck order runs its own hook, then gets what it asked
/// the deck for, before the next fix runs.
fn end_of_step(engine: &mut Engine, vars: Option<VariableReader>, setup: bool) -> Result<(), String> {
    let step = engine.step;
    for k in 0..engine.fixes.len() {
        if !setup {
            engine.world().fix_hook(k, true, |f, ctx| f.end_of_step(ctx))?;
        }
        let requests = engine.fixes[k].deck_requests(step, setup);
        answer_fix(engine, vars, k, &requests, !setup)?;
    }
    Ok(())
}

/// Set-up of a run: the step's set-up, then the fixes that sample at set-up.
fn setup(engine: &mut Engine, vars: Option<VariableReader>) -> Result<(), String> {
    engine.scene.domain()?;
    // Restart states not claimed by a re-created fix by now are dropped (restart_deallocate).
    engine.restart_states.clear();
    step::setup_lists(&mut engine.world())?;
    pre_force_answers(engine, vars, true)?;
    step::setup_forces(&mut engine.world())?;
    engine.has_run = true;
    engine.fixes_changed = false;
    end_of_step(engine, vars, true)
}

/// One time step: the step proper, the fixes' end of step with the deck's answers, the checks.
fn one_step(engine: &mut Engine, vars: Option<VariableReader>) -> Result<(), String> {
    engine.step += 1;
    each_fix_answered(engine, vars, |f, step| f.initial_integrate_requests(step), step::initial_integrate)?;
    step::advance_lists(&mut engine.world())?;
    pre_force_answers(engine, vars, false)?;
    step::advance_forces(&mut engine.world())?;
    each_fix_answered(engine, vars, |f, step| f.final_integrate_requests(step), step::final_integrate)?;
    step::end_step(&mut engine.world());
    end_of_step(engine, vars, false)?;
    step::check(&mut engine.world())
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
        if engine.dumps[k].style == crate::output::dump::DumpStyle::LocalGranVtk {
            let dump = &engine.dumps[k];
            let (cid, id) = (dump.names[0].clone(), dump.id.clone());
            let c = engine.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("dump {id}: compute '{cid}' does not exist"))?;
            let pgl = c.as_pair_local().ok_or_else(|| format!("dump {id}: compute {cid} is not a pair/gran/local compute"))?;
            let (columns, history) = local_columns(engine, pgl, &id, &cid)?;
            let layout = pgl.vtk_layout(history).ok_or_else(|| format!("dump {id}: compute {cid} writes no positions"))?;
            engine.dumps[k].write_local_gran_vtk(step, &layout, &columns)?;
            continue;
        }
        let mut computed = Vec::new();
        // Each local compute's columns, evaluated once per snapshot.
        let mut local: Vec<(String, Vec<Vec<f64>>)> = Vec::new();
        for (cid, col) in engine.dumps[k].compute_columns() {
            let dump = &engine.dumps[k];
            let c = engine.computes.iter().find(|c| c.id() == cid).ok_or_else(|| format!("dump {}: compute '{cid}' does not exist", dump.id))?;
            let is_local = dump.style == crate::output::dump::DumpStyle::Local;
            match (is_local, c.as_pair_local()) {
                (true, Some(pgl)) => {
                    let at = match local.iter().position(|(id, _)| *id == cid) {
                        Some(at) => at,
                        None => {
                            local.push((cid.clone(), local_columns(engine, pgl, &dump.id, &cid)?.0));
                            local.len() - 1
                        }
                    };
                    let columns = &local[at].1;
                    let k = col.ok_or_else(|| format!("dump {}: compute {cid} has {} local columns: name one as c_{cid}[k]", dump.id, columns.len()))?;
                    let column = columns.get(k - 1).ok_or_else(|| format!("dump {}: compute {cid} has no local column {k}", dump.id))?;
                    computed.push(column.clone());
                }
                (true, None) => return Err(format!("dump {}: compute {cid} ({}) does not calculate local data (pair/gran/local and wall/gran/local do)", dump.id, c.style())),
                (false, Some(_)) => return Err(format!("dump {}: compute {cid} calculates local data, which 'dump local' writes, not per-atom values", dump.id)),
                (false, None) => computed.push(c.peratom(&ComputeView { scene: &engine.scene, computes: &engine.computes }, col)?),
            }
        }
        let Engine { dumps, scene, .. } = &mut *engine;
        dumps[k].write(scene, step, &computed)?;
    }
    Ok(())
}

/// The columns of the local compute `pgl` (ID `cid`, for dump `dump`'s errors) evaluated
/// now: its pairs' or its mesh contacts' rows, and how many history values each holds.
fn local_columns(engine: &Engine, pgl: &crate::output::compute::PairGranLocal, dump: &str, cid: &str) -> Result<(Vec<Vec<f64>>, usize), String> {
    if pgl.wall {
        let wall = engine.mesh_wall_for_local().ok_or_else(|| format!("dump {dump}: compute {cid}: no mesh wall/gran fix is left"))?;
        let (records, history) = step::local::wall_contacts(&engine.scene, wall, engine.settings.dt);
        Ok((pgl.wall_columns(&engine.scene, &records, history)?, history))
    } else {
        let records = step::local::pair_contacts(&engine.scene, &engine.state, &engine.settings);
        let history = engine.state.law.as_ref().map_or(0, |l| l.history_len);
        Ok((pgl.columns(&engine.scene, &records, history), history))
    }
}

/// The energy ledger's row for the thermo line just written.
fn write_energy_row(engine: &mut Engine) -> Result<(), String> {
    let (step, time) = (engine.step, engine.time());
    match engine.state.energy.as_deref_mut() {
        Some(ledger) => ledger.write_row(&engine.scene.particles, step, time),
        None => Ok(()),
    }
}

/// `run`. With `pre no` after a first run, nothing is set up (LIGGGHTS only sets up its
/// output then): the forces, lists and fix states of the last step carry on. If atoms or
/// fixes changed since the last set-up, a `pre no` run sets up anyway, with a warning.
fn run_loop(engine: &mut Engine, opts: RunOptions, vars: Option<VariableReader>) -> Result<(), String> {
    let stale = engine.fixes_changed || engine.state.force_rebuild;
    let full = opts.pre || !engine.has_run || stale;
    if !opts.pre && engine.has_run && stale {
        engine.out.warning("run pre no after fixes or atoms changed: setting up the run anyway");
    }
    engine.run_range = Some((engine.step, engine.step + opts.steps));
    engine.run_first = engine.step;
    if full {
        engine.out.line("Setting up run ...");
        let set_up = setup(engine, vars);
        if set_up.is_err() {
            engine.run_range = None;
        }
        set_up?;
    }
    engine.state.run_started = Some(Instant::now());
    engine.state.builds = 0;
    let start_step = engine.step;
    let last = start_step + opts.steps;
    engine.out.line(&engine.thermo.header());
    let line = thermo_line(engine, vars)?;
    engine.out.line(&line);
    write_energy_row(engine)?;
    write_dumps(engine, true)?;

    let started = Instant::now();
    if let Some(p) = engine.out.progress.as_mut() {
        p.begin_run(start_step, last);
    }
    let result = (|| -> Result<(), String> {
        while engine.step < last {
            one_step(engine, vars)?;
            if engine.thermo.every > 0 && engine.step % engine.thermo.every == 0 || engine.step == last {
                let line = thermo_line(engine, vars)?;
                engine.out.line(&line);
                write_energy_row(engine)?;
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
    engine.run_range = None;
    result?;
    // Verlet::cleanup → Update::update_time: the next run's time counts from this run's end,
    // atime + (step − atimestep) dt, which is not step · dt in the last bits.
    engine.time_origin = engine.time();
    engine.time_origin_step = engine.step;
    // Finish::end: the loop summary always, the statistics only with `post yes`.
    let elapsed = started.elapsed().as_secs_f64();
    engine.out.line(&format!(
        "Loop time of {} on 1 procs for {} steps with {} atoms, finish time {}",
        eepa_deck::format_g(elapsed, 6),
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

