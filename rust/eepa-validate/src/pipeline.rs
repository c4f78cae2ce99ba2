//! The whole consolidation test: one fill, then for every pipeline (each engine, and the
//! noise-floor twins) the consolidation and the four unconfined compressions, then the analysis
//! and the comparison.
//!
//! Layout of the output folder OUT:
//!   OUT/runs/fill/                      in.fill: packing.data, fill.txt, log.fill
//!   OUT/runs/<pipeline>/consolidate/    packing.data (shared or perturbed), consolidation.txt, ...
//!   OUT/runs/<pipeline>/unconfined_L/   level_L.restart/.platen (copied), unconfined_L.txt, ...
//!   OUT/runs.csv                        every run: command, wall time, exit status

use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{anyhow, bail, Context, Result};

use crate::analysis::{analyse, Analysis, PipelineDirs};
use crate::compare::{family_verdicts, quantity_diffs, FamilyVerdict, QuantityDiff, TwinPair};
use crate::curves::LEVELS_KPA;
use crate::engines::{Engine, EngineKind, MissingEngine, Model};
use crate::packing::{self, Packing};
use crate::paper::PaperResults;
use crate::records::{self, FillEnd};
use crate::resume;
use crate::runner::{self, progress, run_all, Job, RunRecord};
use crate::scale::Scale;

/// Distance each sphere is moved for a perturbed packing, m.
pub const PERTURBATION_M: f64 = 1e-12;

/// How the noise floor is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum NoiseMethod {
    /// The noise engine from a packing with every sphere moved by 1e-12 m.
    Perturb,
    /// LIGGGHTS under another domain decomposition (-np 2 against -np 1).
    Np2,
}

/// An engine of `--engines`: `liggghts`, `dem`, or `NAME@SEED` for that engine started from the
/// packing perturbed with SEED (a stand-in second engine while only one exists).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EngineSpec {
    pub kind: EngineKind,
    pub seed: Option<u64>,
}

impl FromStr for EngineSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<EngineSpec, String> {
        let (name, seed) = match s.split_once('@') {
            Some((n, seed)) => (
                n,
                Some(
                    seed.parse()
                        .map_err(|e| format!("seed {seed:?} in {s:?}: {e}"))?,
                ),
            ),
            None => (s, None),
        };
        let kind = EngineKind::parse(name)
            .ok_or_else(|| format!("unknown engine {name:?} (known: liggghts, dem)"))?;
        Ok(EngineSpec { kind, seed })
    }
}

impl EngineSpec {
    pub fn label(&self) -> String {
        match self.seed {
            Some(s) => format!("{}@{s}", self.kind.name()),
            None => self.kind.name().to_owned(),
        }
    }
}

/// Everything a harness run is told.
#[derive(Debug, Clone)]
pub struct Config {
    pub repo: PathBuf,
    /// The decks' folder (default: <repo>/inputs/consolidation).
    pub decks: Option<PathBuf>,
    pub scale: String,
    pub model: Model,
    /// The first is the reference; the others are compared with it.
    pub engines: Vec<EngineSpec>,
    pub out: PathBuf,
    /// MPI ranks of the LIGGGHTS runs.
    pub np: usize,
    pub noise: NoiseMethod,
    /// Engine of the noise floor (default: the reference's).
    pub noise_engine: Option<EngineKind>,
    pub twins: usize,
    pub k: f64,
    /// Cores to keep busy.
    pub cores: usize,
    /// Smoothing window, recorded points.
    pub window: usize,
    pub analyse_only: bool,
    /// Reuse every stage already done in OUT/runs; run only what is missing.
    pub resume: bool,
    pub keep_restarts: bool,
    /// Deck variables of every stage (`--set`), after the harness's own.
    pub vars: Vec<(String, String)>,
    /// The command line the harness was started with, for the report.
    pub invocation: String,
}

impl Config {
    pub fn decks(&self) -> PathBuf {
        self.decks
            .clone()
            .unwrap_or_else(|| self.repo.join("inputs").join("consolidation"))
    }

    pub fn runs(&self) -> PathBuf {
        self.out.join("runs")
    }
}

/// What a pipeline is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Reference,
    Other,
    /// A noise-floor twin of the pipeline at this index.
    Twin {
        of: usize,
    },
}

#[derive(Debug, Clone)]
pub struct Pipeline {
    pub label: String,
    pub role: Role,
    pub engine: Engine,
    pub np: usize,
    /// Seed of the perturbed packing it starts from (None: the shared packing itself).
    pub packing_seed: Option<u64>,
}

impl Pipeline {
    pub fn dir(&self, config: &Config) -> PathBuf {
        config.runs().join(&self.label)
    }
}

/// The pipelines of a configuration, with their engines located. Every missing engine is
/// reported, each with the command that installs or builds it.
pub fn plan(config: &Config) -> Result<Vec<Pipeline>> {
    if config.engines.is_empty() {
        bail!("no engine given");
    }
    let mut missing: Vec<MissingEngine> = Vec::new();
    let mut locate = |kind: EngineKind| match Engine::locate(kind, config.model, &config.repo) {
        Ok(e) => Some(e),
        // Analysing runs made earlier needs no engine.
        Err(m) if config.analyse_only => Some(Engine::not_located(
            kind,
            config.model,
            format!("{} (not located here: {})", kind.name(), m.what),
        )),
        Err(m) => {
            if !missing.contains(&m) {
                missing.push(m);
            }
            None
        }
    };
    let mut pipelines = Vec::new();
    let mut labels = std::collections::BTreeSet::new();
    for (i, spec) in config.engines.iter().enumerate() {
        let label = spec.label();
        if !labels.insert(label.clone()) {
            bail!("engine {label} given twice");
        }
        if let Some(engine) = locate(spec.kind) {
            pipelines.push(Pipeline {
                label,
                role: if i == 0 { Role::Reference } else { Role::Other },
                np: if spec.kind == EngineKind::Liggghts {
                    config.np
                } else {
                    1
                },
                engine,
                packing_seed: spec.seed,
            });
        }
    }
    let noise_kind = config.noise_engine.unwrap_or(config.engines[0].kind);
    if let Some(engine) = locate(noise_kind) {
        let of = pipelines
            .iter()
            .position(|p| p.engine.kind == noise_kind && p.packing_seed.is_none())
            .ok_or_else(|| {
                anyhow!(
                    "the noise engine {} must also be one of --engines, unperturbed",
                    noise_kind.name()
                )
            })?;
        match config.noise {
            NoiseMethod::Perturb => {
                for k in 1..=config.twins {
                    pipelines.push(Pipeline {
                        label: format!("{}-twin{k}", noise_kind.name()),
                        role: Role::Twin { of },
                        np: pipelines[of].np,
                        engine: engine.clone(),
                        packing_seed: Some(1000 + k as u64),
                    });
                }
            }
            NoiseMethod::Np2 => {
                if noise_kind != EngineKind::Liggghts {
                    bail!("--noise np2 needs LIGGGHTS as the noise engine");
                }
                let np = if pipelines[of].np == 1 { 2 } else { 1 };
                pipelines.push(Pipeline {
                    label: format!("liggghts-np{np}"),
                    role: Role::Twin { of },
                    np,
                    engine,
                    packing_seed: None,
                });
            }
        }
    }
    if !missing.is_empty() {
        bail!(
            "missing engine{}:\n{}",
            if missing.len() > 1 { "s" } else { "" },
            missing
                .iter()
                .map(|m| format!("  - {m}"))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
    Ok(pipelines)
}

/// The as-filled state.
#[derive(Debug, Clone, Default)]
pub struct FillInfo {
    /// Total particle mass / (pi R^2 * top of the highest sphere), kg/m^3.
    pub packing_density_kgm3: Option<f64>,
    pub spheres: usize,
    pub top_m: Option<f64>,
    pub end: Option<FillEnd>,
    pub banners: Vec<String>,
}

/// Everything a harness run found.
#[derive(Debug)]
pub struct Outcome {
    pub config: Config,
    pub pipelines: Vec<Pipeline>,
    pub runs: Vec<RunRecord>,
    pub fill: FillInfo,
    /// Analyses in the order of `pipelines`.
    pub analyses: Vec<Analysis>,
    pub diffs: Vec<QuantityDiff>,
    pub verdicts: Vec<FamilyVerdict>,
    pub paper: Option<PaperResults>,
    pub paper_error: Option<String>,
    /// Everything the harness noticed that a reader should know (failed runs, invalid values).
    pub problems: Vec<String>,
    pub pass: bool,
}

impl Outcome {
    pub fn reference(&self) -> &Analysis {
        &self.analyses[0]
    }

    pub fn analysis(&self, role: Role) -> impl Iterator<Item = (&Pipeline, &Analysis)> {
        self.pipelines
            .iter()
            .zip(&self.analyses)
            .filter(move |(p, _)| p.role == role)
    }

    pub fn others(&self) -> Vec<&Analysis> {
        self.analysis(Role::Other).map(|(_, a)| a).collect()
    }

    pub fn twins(&self) -> Vec<(&Pipeline, &Analysis)> {
        self.pipelines
            .iter()
            .zip(&self.analyses)
            .filter(|(p, _)| matches!(p.role, Role::Twin { .. }))
            .collect()
    }
}

fn vars(config: &Config, out: &Path, extra: &[(&str, String)]) -> Vec<(String, String)> {
    let mut v = vec![
        ("scale".to_string(), config.scale.clone()),
        ("model".to_string(), config.model.name().to_string()),
        ("out".to_string(), out.display().to_string()),
    ];
    v.extend(config.vars.iter().cloned());
    v.extend(extra.iter().map(|(k, x)| (k.to_string(), x.clone())));
    v
}

fn copy(from: &Path, to: &Path) -> Result<()> {
    std::fs::copy(from, to)
        .with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
    Ok(())
}

/// Runs every stage (unless `analyse_only`; with `resume` only those not done), then analyses
/// and compares.
pub fn execute(config: Config) -> Result<Outcome> {
    let decks = config.decks();
    if !decks.join("in.consolidate").is_file() {
        bail!(
            "no decks in {} (is --repo the project root?)",
            decks.display()
        );
    }
    let scale = Scale::read(&decks, &config.scale)?;
    let pipelines = plan(&config)?;
    let fill_dir = config.runs().join("fill");
    let mut problems: Vec<String> = Vec::new();
    let runs = if config.analyse_only {
        read_runs(&config).unwrap_or_default()
    } else {
        run_stages(&config, &decks, &pipelines, &mut problems)?
    };
    for r in runs.iter().filter(|r| !r.ok()) {
        problems.push(format!(
            "{} {}: exit {} ({})",
            r.pipeline, r.stage, r.exit, r.command
        ));
    }

    // The as-filled state.
    let mut fill = FillInfo::default();
    if let Ok(p) = Packing::read(&fill_dir.join("packing.data")) {
        fill.packing_density_kgm3 = Some(p.bulk_density_kgm3(scale.mould_area_m2()?));
        fill.spheres = p.spheres.len();
        fill.top_m = Some(p.top_m());
    }
    let fill_log = records::read_log(&fill_dir.join("log.fill"));
    fill.end = records::parse_fill_end(&fill_log);
    fill.banners = records::engine_banners(&fill_log);

    // Analysis.
    let mut analyses = Vec::new();
    for p in &pipelines {
        let a = analyse(
            &p.label,
            &PipelineDirs::nested(&p.dir(&config)),
            config.window,
        )
        .with_context(|| format!("analysing pipeline {}", p.label))?;
        for l in &a.levels {
            if l.density_from_log {
                problems.push(format!(
                    "{}: consolidation.txt ends before the first crossing of {} kPa: its bulk density there is the deck's printed value at the level",
                    p.label, l.level_kpa
                ));
            }
            if let Some(problem) = l.sigma_c_problem() {
                problems.push(format!("{}: {problem}", p.label));
            }
        }
        if a.confined.dropped_records > 0 {
            problems.push(format!(
                "{}: consolidation.txt has {} records after the platen turned up (ignored)",
                p.label, a.confined.dropped_records
            ));
        }
        analyses.push(a);
    }

    let reference = &analyses[0];
    let twin_pairs: Vec<TwinPair> = pipelines
        .iter()
        .zip(&analyses)
        .filter_map(|(p, a)| match p.role {
            Role::Twin { of } => Some(TwinPair {
                base: &analyses[of],
                twin: a,
            }),
            _ => None,
        })
        .collect();
    let others: Vec<&Analysis> = pipelines
        .iter()
        .zip(&analyses)
        .filter(|(p, _)| p.role == Role::Other)
        .map(|(_, a)| a)
        .collect();
    let diffs = quantity_diffs(reference, &twin_pairs, &others);
    let verdicts = family_verdicts(&diffs, others.len(), config.k);
    let pass = !others.is_empty() && verdicts.iter().all(|v| v.pass);
    let (paper, paper_error) = match PaperResults::load(&PaperResults::search_folders(&config.repo))
    {
        Ok(p) => (Some(p), None),
        Err(e) => (None, Some(format!("{e:#}"))),
    };
    Ok(Outcome {
        config,
        pipelines,
        runs,
        fill,
        analyses,
        diffs,
        verdicts,
        paper,
        paper_error,
        problems,
        pass,
    })
}

/// Runs the fill, the consolidations and the compressions (with `resume`, only those not done
/// in OUT/runs), writing runs.csv after each stage; returns every stage's record, reused or new.
fn run_stages(
    config: &Config,
    decks: &Path,
    pipelines: &[Pipeline],
    problems: &mut Vec<String>,
) -> Result<Vec<RunRecord>> {
    let runs_dir = config.runs();
    let fill_dir = runs_dir.join("fill");
    std::fs::create_dir_all(&runs_dir)
        .with_context(|| format!("creating {}", runs_dir.display()))?;
    let previous = if config.resume {
        read_runs(config).unwrap_or_default()
    } else {
        Vec::new()
    };
    let reuse = |job: &Job| {
        progress(&format!(
            "reuse {} {} (done in {})",
            job.pipeline,
            job.stage,
            job.dir.display()
        ));
        resume::reused_record(&job.dir, &job.pipeline, &job.stage, &previous, || {
            runner::unrecorded(job, decks)
        })
    };
    let mut runs: Vec<RunRecord> = Vec::new();
    let fill_engine = Engine::locate(EngineKind::Liggghts, config.model, &config.repo)
        .or_else(|_| Engine::locate(EngineKind::Dem, config.model, &config.repo))
        .map_err(|e| anyhow!("no engine for the fill: {e}"))?;
    let total = 1 + pipelines.len() * (1 + LEVELS_KPA.len());
    let fill_np = if fill_engine.kind == EngineKind::Liggghts {
        config.np
    } else {
        1
    };
    let fill = Job {
        pipeline: "fill".into(),
        stage: "fill".into(),
        engine: fill_engine,
        np: fill_np,
        deck: "in.fill".into(),
        vars: vars(config, &fill_dir, &[]),
        dir: fill_dir.clone(),
        log_name: "log.fill".into(),
    };
    let record = if config.resume && resume::fill_complete(&fill_dir) {
        reuse(&fill)
    } else {
        run_all(std::slice::from_ref(&fill), decks, config.cores, 0, total).remove(0)
    };
    let fill_ok = record.ok();
    runs.push(record);
    let packing_path = fill_dir.join("packing.data");
    if !fill_ok || !packing_path.is_file() {
        write_runs(config, &runs)?;
        bail!("the fill failed: see {}", fill_dir.display());
    }
    write_runs(config, &runs)?;
    let packing_text = std::fs::read_to_string(&packing_path)?;

    // What each pipeline still needs: everything, unless resuming.
    let mut work = Vec::new();
    for p in pipelines {
        let dir = p.dir(config).join("consolidate");
        let data = match p.packing_seed {
            None => packing_text.clone(),
            Some(seed) => packing::perturb(&packing_text, PERTURBATION_M, seed)?,
        };
        let w = if config.resume {
            let started_from_it = std::fs::read_to_string(dir.join("packing.data"))
                .is_ok_and(|on_disk| on_disk == data);
            resume::work(resume::PipelineState {
                consolidation: started_from_it && resume::consolidation_complete(&dir),
                unconfined: LEVELS_KPA.map(|level| {
                    resume::unconfined_complete(
                        &p.dir(config).join(format!("unconfined_{level}")),
                        level,
                    )
                }),
                restarts: LEVELS_KPA
                    .map(|level| dir.join(format!("level_{level}.restart")).is_file()),
            })
        } else {
            resume::PipelineWork::ALL
        };
        work.push((w, data));
    }

    // Consolidation, every pipeline from the same packing (or its perturbed copy).
    let mut jobs = Vec::new();
    let mut reused: Vec<Option<RunRecord>> = Vec::new();
    for (p, (w, data)) in pipelines.iter().zip(&work) {
        let dir = p.dir(config).join("consolidate");
        let job = Job {
            pipeline: p.label.clone(),
            stage: "consolidate".into(),
            engine: p.engine.clone(),
            np: p.np,
            deck: "in.consolidate".into(),
            vars: vars(config, &dir, &[]),
            dir: dir.clone(),
            log_name: "log.consolidate".into(),
        };
        if !w.consolidation {
            reused.push(Some(reuse(&job)));
            continue;
        }
        reused.push(None);
        if dir.exists() {
            std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
        }
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join("packing.data"), data)?;
        jobs.push(job);
    }
    run_stage(config, decks, &mut runs, reused, &jobs, total)?;

    // Unconfined compressions, each from its saved state, in its own folder (a second run
    // in the consolidation's folder would share its files).
    let mut jobs = Vec::new();
    let mut reused: Vec<Option<RunRecord>> = Vec::new();
    for (p, (w, _)) in pipelines.iter().zip(&work) {
        let consolidate = p.dir(config).join("consolidate");
        for (i, level) in LEVELS_KPA.into_iter().enumerate() {
            let dir = p.dir(config).join(format!("unconfined_{level}"));
            let job = Job {
                pipeline: p.label.clone(),
                stage: format!("unconfined {level} kPa"),
                engine: p.engine.clone(),
                np: p.np,
                deck: "in.unconfined".into(),
                vars: vars(config, &dir, &[("level", level.to_string())]),
                dir: dir.clone(),
                log_name: format!("log.unconfined_{level}"),
            };
            if !w.unconfined[i] {
                reused.push(Some(reuse(&job)));
                continue;
            }
            if dir.exists() {
                std::fs::remove_dir_all(&dir)?;
            }
            let restart = consolidate.join(format!("level_{level}.restart"));
            let platen = consolidate.join(format!("level_{level}.platen"));
            if !restart.is_file() || !platen.is_file() {
                problems.push(format!(
                    "{}: no saved state at {level} kPa ({} missing)",
                    p.label,
                    restart.display()
                ));
                continue;
            }
            std::fs::create_dir_all(&dir)?;
            copy(&restart, &dir.join(format!("level_{level}.restart")))?;
            copy(&platen, &dir.join(format!("level_{level}.platen")))?;
            reused.push(None);
            jobs.push(job);
        }
    }
    run_stage(config, decks, &mut runs, reused, &jobs, total)?;
    if !config.keep_restarts {
        remove_restarts(&runs_dir)?;
    }
    Ok(runs)
}

/// Runs one stage's jobs and appends the stage's records to `runs` in the pipelines' order
/// (each slot's reused record, or the next of the records of the jobs that ran), then rewrites
/// runs.csv, so that an interrupted harness run leaves every finished stage on record.
fn run_stage(
    config: &Config,
    decks: &Path,
    runs: &mut Vec<RunRecord>,
    reused: Vec<Option<RunRecord>>,
    jobs: &[Job],
    total: usize,
) -> Result<()> {
    let done = runs.len() + reused.iter().flatten().count();
    let mut ran = run_all(jobs, decks, config.cores, done, total).into_iter();
    runs.extend(reused.into_iter().filter_map(|slot| slot.or_else(|| ran.next())));
    write_runs(config, runs)
}

fn write_runs(config: &Config, runs: &[RunRecord]) -> Result<()> {
    std::fs::create_dir_all(&config.out)?;
    let path = config.out.join("runs.csv");
    let mut w =
        csv::Writer::from_path(&path).with_context(|| format!("writing {}", path.display()))?;
    for r in runs {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

fn read_runs(config: &Config) -> Result<Vec<RunRecord>> {
    let mut r = csv::Reader::from_path(config.out.join("runs.csv"))?;
    Ok(r.deserialize().collect::<Result<Vec<RunRecord>, _>>()?)
}

/// Deletes the saved states (`*.restart`): engine-specific and large; the curves keep
/// everything the report needs.
fn remove_restarts(dir: &Path) -> Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            remove_restarts(&path)?;
        } else if path.extension().is_some_and(|e| e == "restart") {
            std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_specs_parse() {
        assert_eq!(
            "dem".parse::<EngineSpec>().unwrap(),
            EngineSpec {
                kind: EngineKind::Dem,
                seed: None
            }
        );
        let s: EngineSpec = "liggghts@7".parse().unwrap();
        assert_eq!(
            (s.kind, s.seed, s.label().as_str()),
            (EngineKind::Liggghts, Some(7), "liggghts@7")
        );
        assert!("lammps"
            .parse::<EngineSpec>()
            .unwrap_err()
            .contains("unknown engine"));
        assert!("dem@x".parse::<EngineSpec>().is_err());
    }

    fn config(engines: &str, noise: NoiseMethod, twins: usize) -> Config {
        Config {
            vars: Vec::new(),
            repo: crate::compiled_repo(),
            decks: None,
            scale: "ci".into(),
            model: Model::Edinburgh,
            engines: engines.split(',').map(|e| e.parse().unwrap()).collect(),
            out: PathBuf::from("/nonexistent"),
            np: 1,
            noise,
            noise_engine: None,
            twins,
            k: 3.0,
            cores: 2,
            window: 10,
            analyse_only: true,
            resume: false,
            keep_restarts: false,
            invocation: String::new(),
        }
    }

    #[test]
    fn plan_adds_the_noise_twins_of_the_reference() {
        let p = plan(&config("liggghts,dem", NoiseMethod::Perturb, 2)).unwrap();
        let got: Vec<(&str, Role, Option<u64>, usize)> = p
            .iter()
            .map(|p| (p.label.as_str(), p.role, p.packing_seed, p.np))
            .collect();
        assert_eq!(
            got,
            [
                ("liggghts", Role::Reference, None, 1),
                ("dem", Role::Other, None, 1),
                ("liggghts-twin1", Role::Twin { of: 0 }, Some(1001), 1),
                ("liggghts-twin2", Role::Twin { of: 0 }, Some(1002), 1),
            ]
        );
        let p = plan(&config("liggghts,liggghts@7", NoiseMethod::Np2, 1)).unwrap();
        assert_eq!(p[1].packing_seed, Some(7));
        assert_eq!(
            (p[2].label.as_str(), p[2].np, p[2].packing_seed),
            ("liggghts-np2", 2, None)
        );
        assert!(plan(&config("dem,liggghts", NoiseMethod::Np2, 1))
            .unwrap_err()
            .to_string()
            .contains("np2 needs LIGGGHTS"));
        assert!(plan(&config("dem,dem", NoiseMethod::Perturb, 1))
            .unwrap_err()
            .to_string()
            .contains("given twice"));
    }
}
