//! A whole study: check the decks and locate the engines, run the shared fill, the fill-alone
//! sweeps and the (engine, variant) sweeps on `cores` workers (unless `analyse_only`), then
//! read back every point.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use anyhow::{bail, Context, Result};

use crate::engines::{Engine, EngineKind, Model};
use crate::packing::Packing;
use crate::records::read_log;
use crate::runner::Limits;
use crate::scale::Scale;
use crate::study::points::{collect, collect_fills, FillPoint, PointResult};
use crate::study::stages::{read_stages, write_stages};
use crate::study::sweep::{deck_vars, progress, run_fill_sweep, run_stage, run_sweep, RunContext, StageRun, Sweep};
use crate::study::variants::{sort_dedup, StudyConfig, Variant};

/// The shared fill's time limit, in stage time limits (it runs at the scale's own step).
const FILL_TIMEOUTS: f64 = 4.0;

/// Everything a study found.
#[derive(Debug)]
pub struct StudyOutcome {
    pub config: StudyConfig,
    pub scale: Scale,
    pub variants: Vec<Variant>,
    pub engines: Vec<Engine>,
    pub fill_cpu_s: Option<f64>,
    pub spheres: usize,
    pub points: Vec<PointResult>,
    pub fills: Vec<FillPoint>,
    /// As-filled bulk density of the shared packing, kg/m^3.
    pub fill_density_kgm3: Option<f64>,
}

/// Checks that the decks take every variable the study sets (a knob without a hook would be
/// silently ignored by the engines).
fn check_hooks(decks: &Path, model: Model, variants: &[Variant]) -> Result<()> {
    let mut text = String::new();
    for f in ["setup.in", &format!("materials-{}.in", model.name()), "in.consolidate", "in.unconfined"] {
        text.push_str(&read_log(&decks.join(f)));
    }
    for v in variants {
        for (name, _) in &v.vars {
            if !text.contains(&format!("${{{name}}}")) {
                bail!(
                    "variant {}: the decks in {} (setup.in, materials-{}.in) never use ${{{name}}}: add a `variable {name} index DEFAULT` hook",
                    v.name,
                    decks.display(),
                    model.name()
                );
            }
        }
    }
    Ok(())
}

/// The engines of the study; with `analyse_only` a missing one is named in the report instead.
fn locate_engines(config: &StudyConfig) -> Result<Vec<Engine>> {
    if config.engines.is_empty() {
        bail!("no engine given");
    }
    let mut engines = Vec::new();
    let mut missing = Vec::new();
    for &kind in &config.engines {
        match Engine::locate(kind, config.model, &config.repo) {
            Ok(e) => engines.push(e),
            Err(_) if config.analyse_only => engines.push(Engine::not_located(
                kind,
                config.model,
                format!("{} (not located)", kind.name()),
            )),
            Err(m) => missing.push(m.to_string()),
        }
    }
    if !missing.is_empty() {
        bail!("missing engine(s):\n  - {}", missing.join("\n  - "));
    }
    Ok(engines)
}

/// Runs the shared fill (in LIGGGHTS when it is one of the engines) into `fill_dir`; returns
/// its CPU time.
fn run_shared_fill(config: &StudyConfig, engines: &[Engine], decks: &Path, fill_dir: &Path) -> Result<f64> {
    let fill_engine = engines
        .iter()
        .find(|e| e.kind == EngineKind::Liggghts)
        .unwrap_or(&engines[0]);
    progress(&format!("fill in {}", fill_engine.kind.name()));
    let run = StageRun {
        deck: "in.fill",
        dir: fill_dir,
        log_name: "log.fill".into(),
        stage: "fill".into(),
        vars: deck_vars(config, fill_dir),
        limits: Limits {
            timeout: Some(Duration::from_secs_f64(config.timeout_s * FILL_TIMEOUTS)),
            min_spheres: None,
        },
    };
    let r = run_stage(fill_engine, decks, &run);
    write_stages(&fill_dir.join("stages.csv"), std::slice::from_ref(&r))?;
    if !r.ok() || !fill_dir.join("packing.data").is_file() {
        bail!("the fill failed (exit {}): see {}", r.exit, fill_dir.display());
    }
    Ok(r.cpu_s)
}

/// Runs every (engine, variant) sweep, `cores` of them at once; every sweep runs even when
/// another fails, and the failures are reported together.
fn run_sweeps(ctx: &RunContext, engines: &[Engine], variants: &[Variant]) -> Result<()> {
    let sweeps: Vec<Sweep> = engines
        .iter()
        .flat_map(|engine| variants.iter().map(move |variant| Sweep { engine, variant }))
        .collect();
    let next = AtomicUsize::new(0);
    let errors: Mutex<Vec<String>> = Default::default();
    std::thread::scope(|scope| {
        for _ in 0..ctx.config.cores.max(1).min(sweeps.len().max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(sweep) = sweeps.get(i) else { break };
                if let Err(e) = run_sweep(ctx, sweep) {
                    errors.lock().unwrap().push(format!(
                        "{} {}: {e:#}",
                        sweep.engine.kind.name(),
                        sweep.variant.name
                    ));
                }
            });
        }
    });
    let errors = errors.into_inner().unwrap();
    if !errors.is_empty() {
        bail!("the study could not run:\n{}", errors.join("\n"));
    }
    Ok(())
}

/// Runs the study (unless `analyse_only`) and collects its points.
pub fn execute(config: StudyConfig) -> Result<StudyOutcome> {
    let decks = config.decks();
    if !decks.join("in.consolidate").is_file() {
        bail!("no decks in {} (is --repo the project root?)", decks.display());
    }
    let scale = Scale::read(&decks, &config.scale)?;
    let scale_dt_s = scale.number("dt")?;
    let variants = config.variants(scale_dt_s)?;
    check_hooks(&decks, config.model, &variants)?;
    let engines = locate_engines(&config)?;
    let runs = config.runs();
    let fill_dir = runs.join("fill");
    let packing_path = fill_dir.join("packing.data");
    let mut fill_cpu_s = read_stages(&fill_dir.join("stages.csv"))
        .ok()
        .and_then(|s| s.first().map(|r| r.cpu_s));
    if !config.analyse_only {
        std::fs::create_dir_all(&fill_dir)?;
        if !(config.resume && packing_path.is_file()) {
            fill_cpu_s = Some(run_shared_fill(&config, &engines, &decks, &fill_dir)?);
        }
        let packing_text = std::fs::read_to_string(&packing_path)?;
        let ctx = RunContext {
            config: &config,
            decks: decks.clone(),
            scale: &scale,
            packing_text: &packing_text,
            scale_dt_s,
        };
        let mut fill_dts = config.fill_dts.clone();
        sort_dedup(&mut fill_dts);
        if !fill_dts.is_empty() {
            for engine in &engines {
                run_fill_sweep(&ctx, engine, &fill_dts)?;
            }
        }
        run_sweeps(&ctx, &engines, &variants)?;
    }
    let spheres = Packing::read(&packing_path)
        .map(|p| p.spheres.len())
        .with_context(|| "the shared packing (run without --analyse-only first)")?;
    let points = collect(&runs, &config.engines, &variants, spheres, config.window);
    let area = scale.mould_area_m2()?;
    let fills = collect_fills(&runs, &config.engines, spheres, area);
    let fill_density_kgm3 = Packing::read(&packing_path).ok().map(|p| p.bulk_density_kgm3(area));
    Ok(StudyOutcome {
        fills,
        fill_density_kgm3,
        config,
        scale,
        variants,
        engines,
        fill_cpu_s,
        spheres,
        points,
    })
}
