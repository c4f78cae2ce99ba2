//! Running a study's points: each (engine, variant) sweep from its smallest step, one point
//! (consolidation, then the four unconfined compressions) at a time, every stage a single-core
//! run through the harness's runner; and the sweeps of the fill alone.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

use crate::curves::LEVELS_KPA;
use crate::engines::Engine;
use crate::packing::{self, Packing};
use crate::pipeline::PERTURBATION_M;
use crate::runner::{self, Limits};
use crate::scale::Scale;
use crate::study::assess::{assess, assess_fill, unconfined_loss_allowed, Status};
use crate::study::points::{fill_point_dir, point_dir};
use crate::study::stages::{read_stages, write_stages, StageRecord};
use crate::study::variants::{dt_us, time_vars, StudyConfig, Variant};

/// A point's stage records while it runs (renamed to stages.csv when it is complete).
const PARTIAL_STAGES: &str = "stages.partial.csv";

/// What every point of a study starts from.
pub struct RunContext<'a> {
    pub config: &'a StudyConfig,
    pub decks: PathBuf,
    pub scale: &'a Scale,
    /// The shared packing (`runs/fill/packing.data`).
    pub packing_text: &'a str,
    /// The scale's own step, s: the stage time limit is given at it.
    pub scale_dt_s: f64,
}

impl RunContext<'_> {
    /// A stage's time limit at step `dt_s`: the limit at the scale's step, scaled with 1/dt.
    fn timeout(&self, dt_s: f64) -> Duration {
        Duration::from_secs_f64(self.config.timeout_s * self.scale_dt_s / dt_s)
    }
}

/// One planned (engine, variant) sweep, run serially from its smallest step.
pub struct Sweep<'a> {
    pub engine: &'a Engine,
    pub variant: &'a Variant,
}

pub fn progress(line: &str) {
    eprintln!("[eepa-validate study] {line}");
}

/// One deck run of the study.
pub struct StageRun<'a> {
    pub deck: &'a str,
    /// Its folder: the deck's `-var out`, its log, screen and stderr.
    pub dir: &'a Path,
    pub log_name: String,
    /// Its name in stages.csv (`consolidate`, `unconfined 20 kPa`, `fill`).
    pub stage: String,
    pub vars: Vec<(String, String)>,
    pub limits: Limits,
}

/// Runs one stage in `engine` (one core), measured and limited by the harness's runner.
pub fn run_stage(engine: &Engine, decks: &Path, run: &StageRun) -> StageRecord {
    let log = run.dir.join(&run.log_name);
    let cmd = engine.command(decks, run.deck, &run.vars, &log, 1, 1);
    StageRecord::new(&run.stage, runner::run_engine(cmd, run.dir, &log, run.limits))
}

/// The deck variables of every run: scale, model and output folder.
pub fn deck_vars(config: &StudyConfig, out: &Path) -> Vec<(String, String)> {
    vec![
        ("scale".to_string(), config.scale.clone()),
        ("model".to_string(), config.model.name().to_string()),
        ("out".to_string(), out.display().to_string()),
    ]
}

/// The deck variables of a point's stage: the schedule at `dt_s` and the variant's settings.
fn point_vars(ctx: &RunContext, out: &Path, variant: &Variant, dt_s: f64) -> Result<Vec<(String, String)>> {
    let mut v = deck_vars(ctx.config, out);
    v.extend(time_vars(ctx.scale, dt_s)?);
    v.extend(ctx.config.base_vars.iter().cloned());
    v.extend(variant.vars.iter().cloned());
    Ok(v)
}

/// ` — how it failed`, or nothing for a stable run (progress lines).
fn status_suffix(status: &Status) -> String {
    match status {
        Status::Stable => String::new(),
        s => format!(" — {}", s.detail()),
    }
}

/// Runs one point: consolidation, then the unconfined compressions; stops at the first failed
/// or unstable stage. Returns its status.
fn run_point(ctx: &RunContext, sweep: &Sweep, dt_s: f64) -> Result<Status> {
    let dir = point_dir(&ctx.config.runs(), sweep.engine.kind, &sweep.variant.name, dt_s);
    let spheres = Packing::parse(ctx.packing_text)?.spheres.len();
    if ctx.config.resume {
        if let Ok(stages) = read_stages(&dir.join("stages.csv")) {
            if !stages.is_empty() {
                progress(&format!("{}: recorded, kept (--resume)", dir.display()));
                return Ok(assess(&dir, &stages, spheres, dt_s));
            }
        }
    }
    if dir.exists() {
        std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
    }
    let started = Instant::now();
    let mut stages = vec![run_consolidation(ctx, sweep, &dir, dt_s, spheres)?];
    write_stages(&dir.join(PARTIAL_STAGES), &stages)?;
    let status = assess(&dir, &stages, spheres, dt_s);
    let consolidation_ok = stages[0].ok()
        && !matches!(status, Status::Unstable { ref how, .. } if how.contains("left the box"));
    if consolidation_ok {
        run_unconfined(ctx, sweep, &dir, dt_s, spheres, &mut stages)?;
    }
    let consolidate = dir.join("consolidate");
    for level in LEVELS_KPA {
        let _ = std::fs::remove_file(consolidate.join(format!("level_{level}.restart")));
    }
    let _ = std::fs::remove_file(consolidate.join("packing.data"));
    // Complete: only now does the point count as recorded (an interrupted study leaves
    // stages.partial.csv, which --resume runs again).
    std::fs::rename(dir.join(PARTIAL_STAGES), dir.join("stages.csv"))?;
    let status = assess(&dir, &stages, spheres, dt_s);
    progress(&format!(
        "{} {} dt {} us: {} in {:.0} s (CPU {:.0} s){}",
        sweep.engine.kind.name(),
        sweep.variant.name,
        dt_us(dt_s),
        status.label(),
        started.elapsed().as_secs_f64(),
        stages.iter().map(|s| s.cpu_s).sum::<f64>(),
        status_suffix(&status)
    ));
    Ok(status)
}

/// The point's consolidation, from the shared packing or the variant's perturbed copy of it;
/// stopped as soon as a sphere leaves the box.
fn run_consolidation(ctx: &RunContext, sweep: &Sweep, dir: &Path, dt_s: f64, spheres: usize) -> Result<StageRecord> {
    let consolidate = dir.join("consolidate");
    std::fs::create_dir_all(&consolidate)?;
    let data = match sweep.variant.packing_seed {
        None => ctx.packing_text.to_owned(),
        Some(seed) => packing::perturb(ctx.packing_text, PERTURBATION_M, seed)?,
    };
    std::fs::write(consolidate.join("packing.data"), data)?;
    let run = StageRun {
        deck: "in.consolidate",
        dir: &consolidate,
        log_name: "log.consolidate".into(),
        stage: "consolidate".into(),
        vars: point_vars(ctx, &consolidate, sweep.variant, dt_s)?,
        limits: Limits {
            timeout: Some(ctx.timeout(dt_s)),
            min_spheres: Some(spheres),
        },
    };
    Ok(run_stage(sweep.engine, &ctx.decks, &run))
}

/// The unconfined compressions from each level the consolidation saved, in order, until one
/// is unstable; each stage's record is added to `stages` (and to stages.partial.csv).
fn run_unconfined(
    ctx: &RunContext,
    sweep: &Sweep,
    dir: &Path,
    dt_s: f64,
    spheres: usize,
    stages: &mut Vec<StageRecord>,
) -> Result<()> {
    let consolidate = dir.join("consolidate");
    for level in LEVELS_KPA {
        let restart = consolidate.join(format!("level_{level}.restart"));
        let platen = consolidate.join(format!("level_{level}.platen"));
        if !restart.is_file() || !platen.is_file() {
            break;
        }
        let udir = dir.join(format!("unconfined_{level}"));
        std::fs::create_dir_all(&udir)?;
        std::fs::copy(&restart, udir.join(format!("level_{level}.restart")))?;
        std::fs::copy(&platen, udir.join(format!("level_{level}.platen")))?;
        let mut vars = point_vars(ctx, &udir, sweep.variant, dt_s)?;
        vars.push(("level".into(), level.to_string()));
        let run = StageRun {
            deck: "in.unconfined",
            dir: &udir,
            log_name: format!("log.unconfined_{level}"),
            stage: format!("unconfined {level} kPa"),
            vars,
            limits: Limits {
                timeout: Some(ctx.timeout(dt_s)),
                min_spheres: Some(spheres - unconfined_loss_allowed(spheres)),
            },
        };
        stages.push(run_stage(sweep.engine, &ctx.decks, &run));
        write_stages(&dir.join(PARTIAL_STAGES), stages)?;
        let status = assess(dir, stages, spheres, dt_s);
        let _ = std::fs::remove_file(udir.join(format!("level_{level}.restart")));
        if matches!(&status, Status::Unstable { stage, .. } if *stage == run.stage) {
            break;
        }
    }
    Ok(())
}

/// Runs a sweep's points in order of step; the steps above its first unstable one are
/// skipped (each leaves skipped.txt saying why).
pub fn run_sweep(ctx: &RunContext, sweep: &Sweep) -> Result<()> {
    let mut failed_at: Option<f64> = None;
    for &dt in &sweep.variant.dts {
        let dir = point_dir(&ctx.config.runs(), sweep.engine.kind, &sweep.variant.name, dt);
        if let Some(at) = failed_at {
            if !(ctx.config.resume && dir.join("stages.csv").is_file()) {
                if dir.exists() {
                    std::fs::remove_dir_all(&dir)?;
                }
                std::fs::create_dir_all(&dir)?;
                std::fs::write(
                    dir.join("skipped.txt"),
                    format!("not run: the step {} us of this sweep was unstable\n", dt_us(at)),
                )?;
                continue;
            }
        }
        if let Status::Unstable { .. } = run_point(ctx, sweep, dt)? {
            failed_at.get_or_insert(dt);
        }
    }
    Ok(())
}

/// Runs in.fill at every step of `dts` (ascending; larger steps skipped after an unstable one).
pub fn run_fill_sweep(ctx: &RunContext, engine: &Engine, dts: &[f64]) -> Result<()> {
    let spheres = Packing::parse(ctx.packing_text)?.spheres.len();
    let mut failed = false;
    for &dt in dts {
        let dir = fill_point_dir(&ctx.config.runs(), engine.kind, dt);
        if ctx.config.resume && dir.join("stages.csv").is_file() {
            if let Some(r) = read_stages(&dir.join("stages.csv"))?.first() {
                failed |= assess_fill(&dir, r, dt, spheres) != Status::Stable;
            }
            continue;
        }
        if dir.exists() {
            std::fs::remove_dir_all(&dir)?;
        }
        std::fs::create_dir_all(&dir)?;
        if failed {
            std::fs::write(dir.join("skipped.txt"), "not run: a smaller step of this sweep was unstable\n")?;
            continue;
        }
        let mut vars = deck_vars(ctx.config, &dir);
        vars.extend(time_vars(ctx.scale, dt)?);
        let run = StageRun {
            deck: "in.fill",
            dir: &dir,
            log_name: "log.fill".into(),
            stage: "fill".into(),
            vars,
            limits: Limits {
                timeout: Some(ctx.timeout(dt)),
                min_spheres: None,
            },
        };
        let r = run_stage(engine, &ctx.decks, &run);
        write_stages(&dir.join("stages.csv"), std::slice::from_ref(&r))?;
        let status = assess_fill(&dir, &r, dt, spheres);
        progress(&format!(
            "{} fill alone dt {} us: {} (CPU {:.0} s){}",
            engine.kind.name(),
            dt_us(dt),
            status.label(),
            r.cpu_s,
            status_suffix(&status)
        ));
        failed |= status != Status::Stable;
    }
    Ok(())
}
