//! `eepa-validate study`: speed against error. The consolidation test (one shared fill, then
//! consolidation and the four unconfined compressions) is run per engine over a sweep of time
//! steps and over the settings that trade accuracy for speed (neighbour skin, particle-wall
//! stiffness, rolling-friction model); each run's cost is set against the error of sigma_c,
//! bulk density and the stress-strain curves relative to the finest step of the paper's set-up
//! in the same engine.
//!
//! Layout of the output folder OUT:
//!   OUT/runs/fill/                                  the shared packing (in.fill at the defaults)
//!   OUT/runs/<engine>/<variant>/dt_<D>us/           consolidate/, unconfined_L/, stages.csv
//!                                                   (or skipped.txt)
//!   OUT/study.csv, OUT/study.md, OUT/plots/*.png    the report
//!
//! Definitions:
//! - the *reference* of an engine is its `paper` variant (the decks' defaults) at the smallest
//!   stable step of the sweep; every error is relative to it, with compare.rs' definitions
//!   (scalars (x - x_ref)/x_ref, curves RMS difference / max of the reference curve);
//! - a run is *unstable* when a stage exits non-zero (eepa-dem stops on the first non-finite
//!   force; LIGGGHTS on its own errors), loses spheres (the decks say `thermo_modify lost
//!   ignore`, so a blown-up packing shows as spheres leaving the box: any in consolidation,
//!   more than a tenth in an unconfined compression, where a failing sample may shed a few; the
//!   study stops such a run as soon as its log shows it), or runs past its time limit;
//! - larger steps of a (engine, variant) sweep than its first unstable one are skipped;
//! - the cost of a run is the CPU time of its consolidation and unconfined stages (the fill is
//!   shared), measured per child process (wait4), so other load on the machine does not enter;
//!   wall times are recorded beside it;
//! - the steps and chunks of the decks are kept constant in *time*: `chunk` and `recevery`
//!   (steps between checks and between recorded points) scale with 1/dt, `chunk` rounded to a
//!   multiple of 10 (in.unconfined averages over chunk/10 samples).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::analysis::{analyse, Analysis, PipelineDirs};
use crate::compare::{quantity_diffs, Family};
use crate::curves::{rms as rms_of, LEVELS_KPA};
use crate::engines::{shell_line, Engine, EngineKind, Model};
use crate::packing::{self, Packing};
use crate::pipeline::PERTURBATION_M;
use crate::plot::{self, Chart, Mark, PlotSeries};
use crate::scale::Scale;

/// The paper's time step, s: the cost of "the paper's set-up" is the `paper` variant at it.
pub const PAPER_DT_S: f64 = 1e-6;
/// Seed of the perturbed packing of the noise-floor twin.
pub const TWIN_SEED: u64 = 1001;
/// The `paper` variant: the decks' defaults.
pub const PAPER: &str = "paper";
/// A point's stage records while it runs (renamed to stages.csv when it is complete).
const PARTIAL_STAGES: &str = "stages.partial.csv";
/// The fill-only points' folder name.
pub const FILL_ONLY: &str = "fill-alone";
/// The noise-floor twin: the paper variant from the packing moved by 1e-12 m.
pub const TWIN: &str = "twin";

/// A setting that trades accuracy for speed, and the deck variable that sets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, clap::ValueEnum)]
pub enum Knob {
    /// Neighbour skin, m (setup.in: `-var skin`).
    Skin,
    /// Young's modulus of every type, Pa: the Hertz particle-wall stiffness (`-var ewall`).
    WallStiffness,
    /// Particle-particle rolling-friction model (`-var rolling`, coefficient `-var murpp`).
    Rolling,
}

impl Knob {
    pub fn name(self) -> &'static str {
        match self {
            Knob::Skin => "skin",
            Knob::WallStiffness => "wall-stiffness",
            Knob::Rolling => "rolling",
        }
    }

    /// The deck variable the knob sets.
    pub fn variable(self) -> &'static str {
        match self {
            Knob::Skin => "skin",
            Knob::WallStiffness => "ewall",
            Knob::Rolling => "rolling",
        }
    }

    /// The deck variables of one setting. Rolling friction: `cdt` and `epsd2` take twice the
    /// paper's EDEM coefficient (their lever arm is R* = R/2 for equal spheres, EDEM's is R),
    /// so that the limiting torque while loading is the same.
    pub fn vars(self, setting: &str) -> Result<Vec<(String, String)>> {
        let mut v = vec![(self.variable().to_string(), setting.to_string())];
        match self {
            Knob::Skin | Knob::WallStiffness => {
                let x: f64 = setting
                    .parse()
                    .map_err(|e| anyhow!("{} setting {setting:?} is not a number: {e}", self.name()))?;
                if !(x.is_finite() && x > 0.0) {
                    bail!("{} setting {setting} must be positive", self.name());
                }
            }
            Knob::Rolling => match setting {
                "edem" => v.push(("murpp".into(), "0.85".into())),
                "cdt" | "epsd2" => v.push(("murpp".into(), "1.7".into())),
                "off" => {}
                other => bail!("rolling setting {other:?}: expected edem, cdt, epsd2 or off"),
            },
        }
        Ok(v)
    }
}

/// One configuration of the decks.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Folder name and label: `paper`, `twin`, `skin-1e-4`, `wall-stiffness-2.6e8`, `rolling-cdt`.
    pub name: String,
    pub knob: Option<Knob>,
    /// The knob's setting as given (empty for paper and twin).
    pub setting: String,
    pub vars: Vec<(String, String)>,
    /// Seed of the perturbed packing it starts from (None: the shared packing).
    pub packing_seed: Option<u64>,
    /// Steps swept, s, ascending.
    pub dts: Vec<f64>,
}

/// Everything a study is told.
#[derive(Debug, Clone)]
pub struct StudyConfig {
    pub repo: PathBuf,
    pub decks: Option<PathBuf>,
    pub scale: String,
    pub model: Model,
    pub engines: Vec<EngineKind>,
    /// Steps of the paper variant, s.
    pub dts: Vec<f64>,
    pub vary: Vec<Knob>,
    pub skins: Vec<String>,
    pub wall_moduli: Vec<String>,
    pub rolling: Vec<String>,
    /// Steps of the knob variants, s.
    pub vary_dts: Vec<f64>,
    /// Steps at which the fill alone is run (its own stability limit), s.
    pub fill_dts: Vec<f64>,
    /// Noise-floor twins (0 or 1) at the scale's own step.
    pub twin: bool,
    pub out: PathBuf,
    pub cores: usize,
    pub window: usize,
    /// Time limit of a stage at the scale's own step, s; scaled with 1/dt.
    pub timeout_s: f64,
    /// sigma_c tolerance of the recommendation (relative).
    pub tolerance: f64,
    pub analyse_only: bool,
    /// Keep the points already recorded in OUT (else they are run again).
    pub resume: bool,
    pub invocation: String,
}

impl StudyConfig {
    pub fn decks(&self) -> PathBuf {
        self.decks
            .clone()
            .unwrap_or_else(|| self.repo.join("inputs").join("consolidation"))
    }

    pub fn runs(&self) -> PathBuf {
        self.out.join("runs")
    }

    /// The variants in the order they run: paper, twin, then the knobs in the order given.
    pub fn variants(&self, scale_dt_s: f64) -> Result<Vec<Variant>> {
        let mut dts = self.dts.clone();
        sort_dedup(&mut dts);
        let mut vary_dts = self.vary_dts.clone();
        sort_dedup(&mut vary_dts);
        if dts.is_empty() {
            bail!("no time step given (--dt)");
        }
        let mut out = vec![Variant {
            name: PAPER.into(),
            knob: None,
            setting: String::new(),
            vars: Vec::new(),
            packing_seed: None,
            dts: dts.clone(),
        }];
        if self.twin {
            out.push(Variant {
                name: TWIN.into(),
                knob: None,
                setting: String::new(),
                vars: Vec::new(),
                packing_seed: Some(TWIN_SEED),
                dts: vec![scale_dt_s],
            });
        }
        let mut seen = std::collections::BTreeSet::new();
        for &knob in &self.vary {
            if !seen.insert(knob) {
                continue;
            }
            let settings = match knob {
                Knob::Skin => &self.skins,
                Knob::WallStiffness => &self.wall_moduli,
                Knob::Rolling => &self.rolling,
            };
            if settings.is_empty() {
                bail!("--vary {} with no settings", knob.name());
            }
            if vary_dts.is_empty() {
                bail!("--vary {} with no time step (--vary-dt)", knob.name());
            }
            for s in settings {
                out.push(Variant {
                    name: format!("{}-{s}", knob.name()),
                    knob: Some(knob),
                    setting: s.clone(),
                    vars: knob.vars(s)?,
                    packing_seed: None,
                    dts: vary_dts.clone(),
                });
            }
        }
        Ok(out)
    }
}

fn sort_dedup(v: &mut Vec<f64>) {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
}

/// A list of steps in units of 1e-6 s (`0.25,0.5,1`), as seconds.
pub fn parse_dts_us(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            let x: f64 = s
                .trim()
                .parse()
                .map_err(|e| format!("time step {s:?} (in 1e-6 s): {e}"))?;
            if x.is_finite() && x > 0.0 {
                Ok(x * 1e-6)
            } else {
                Err(format!("time step {s:?} must be positive"))
            }
        })
        .collect()
}

/// A step in microseconds for folder names and tables (`0.25`, `2`).
pub fn dt_us(dt_s: f64) -> String {
    let us = dt_s * 1e6;
    let r = (us * 1e6).round() / 1e6;
    format!("{r}")
}

/// The deck variables that keep a run's schedule constant in time at step `dt_s`.
pub fn time_vars(scale: &Scale, dt_s: f64) -> Result<Vec<(String, String)>> {
    let factor = scale.number("dt")? / dt_s;
    let chunk = ((scale.chunk_steps()? * factor / 10.0).round().max(1.0) * 10.0) as u64;
    let record = (scale.record_steps()? * factor).round().max(1.0) as u64;
    Ok(vec![
        ("dt".into(), format!("{dt_s:e}")),
        ("chunk".into(), chunk.to_string()),
        ("recevery".into(), record.to_string()),
    ])
}

/// One stage of one point, as recorded in its stages.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageRecord {
    /// `consolidate`, `unconfined 20 kPa`, ...
    pub stage: String,
    pub wall_s: f64,
    /// User + system CPU time of the process, s.
    pub cpu_s: f64,
    /// `0`, an exit code, `signal N`, `timeout after T s`, `could not start: ...`.
    pub exit: String,
    pub command: String,
}

impl StageRecord {
    pub fn ok(&self) -> bool {
        self.exit == "0"
    }
}

/// How a point ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    Stable,
    /// A stage failed: which one and how.
    Unstable { stage: String, how: String },
    /// Not run (a smaller step of its sweep was unstable).
    Skipped { why: String },
    /// Not run (yet): no record in OUT.
    Missing,
}

impl Status {
    pub fn label(&self) -> &'static str {
        match self {
            Status::Stable => "stable",
            Status::Unstable { .. } => "unstable",
            Status::Skipped { .. } => "skipped",
            Status::Missing => "not run",
        }
    }

    pub fn detail(&self) -> String {
        match self {
            Status::Stable => String::new(),
            Status::Unstable { stage, how } => format!("{stage}: {how}"),
            Status::Skipped { why } => why.clone(),
            Status::Missing => "no record in the output folder".into(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Reading a point's outputs.

/// (step, atoms) of every thermo line of a LIGGGHTS-style log (`Step Atoms ...` headers, then
/// rows of numbers).
pub fn thermo_atoms(log: &str) -> Vec<(f64, f64)> {
    let mut rows = Vec::new();
    let mut columns: Option<(usize, usize, usize)> = None;
    for line in log.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            columns = words
                .iter()
                .position(|w| *w == "Atoms")
                .map(|c| (0, c, words.len()));
            continue;
        }
        let Some((step, atoms, n)) = columns else { continue };
        let values: Option<Vec<f64>> = words.iter().map(|w| w.parse::<f64>().ok()).collect();
        match values {
            Some(v) if v.len() == n => rows.push((v[step], v[atoms])),
            // Any other line ends the thermo block.
            _ => columns = None,
        }
    }
    rows
}

/// The first thermo row with fewer than `keep` spheres.
pub fn first_loss(log: &str, keep: usize) -> Option<(f64, f64)> {
    thermo_atoms(log)
        .into_iter()
        .find(|&(_, atoms)| !atoms.is_finite() || atoms < keep as f64)
}

/// The platen stress recorded at or just before `time_s` in a consolidation.txt.
fn stress_at(point: &Path, time_s: f64) -> Option<f64> {
    let records = crate::records::read_consolidation(&point.join("consolidate").join("consolidation.txt")).ok()?;
    records
        .iter()
        .take_while(|r| r.time_s <= time_s)
        .last()
        .map(|r| r.stress_pa)
}

/// The first warning of a log about the time step.
pub fn timestep_warning(log: &str) -> Option<String> {
    log.lines()
        .map(str::trim)
        .find(|l| l.starts_with("WARNING") && l.to_ascii_lowercase().contains("timestep"))
        .map(str::to_owned)
}

/// The first line of `text` that reports an error (LIGGGHTS' `ERROR: ...`, eepa-dem's messages).
pub fn first_error_line(text: &str) -> Option<String> {
    text.lines()
        .map(str::trim)
        .find(|l| {
            let lower = l.to_ascii_lowercase();
            lower.starts_with("error") || lower.contains("error:") || lower.contains("non-finite")
        })
        .map(|l| l.chars().take(300).collect())
}

fn read_or_empty(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

/// The folder and log of a stage.
fn stage_files(point: &Path, stage: &str) -> (PathBuf, String) {
    match stage.strip_prefix("unconfined ").and_then(|s| s.strip_suffix(" kPa")) {
        Some(level) => (
            point.join(format!("unconfined_{level}")),
            format!("log.unconfined_{level}"),
        ),
        None => (point.join("consolidate"), "log.consolidate".into()),
    }
}

/// Where a failed consolidation got to: the last record's time and stress.
fn consolidation_reach(point: &Path) -> Option<String> {
    let text = read_or_empty(&point.join("consolidate").join("consolidation.txt"));
    let last = text
        .lines()
        .rev()
        .find(|l| !l.starts_with('#') && l.split_whitespace().count() == 5)?;
    let v: Vec<f64> = last
        .split_whitespace()
        .map(|w| w.parse().unwrap_or(f64::NAN))
        .collect();
    Some(format!(
        "last record at t = {:.4} s, platen stress {:.1} kPa",
        v[0],
        v[3] / 1000.0
    ))
}

/// Spheres an unconfined compression may lose without counting as unstable: without the mould
/// a failing sample sheds spheres that can roll off the base to the box's edge; a blown-up one
/// loses most of them.
pub fn unconfined_loss_allowed(spheres: usize) -> usize {
    spheres / 10
}

/// Judges a point from its stage records and logs. `spheres`: the packing's sphere count.
pub fn assess(point: &Path, stages: &[StageRecord], spheres: usize, dt_s: f64) -> Status {
    if stages.is_empty() {
        return Status::Missing;
    }
    for s in stages {
        let (dir, log_name) = stage_files(point, &s.stage);
        let log = read_or_empty(&dir.join(&log_name));
        let where_ = if s.stage == "consolidate" {
            consolidation_reach(point)
                .map(|r| format!(" ({r})"))
                .unwrap_or_default()
        } else {
            String::new()
        };
        let allowed = if s.stage == "consolidate" { 0 } else { unconfined_loss_allowed(spheres) };
        if let Some((step, atoms)) = first_loss(&log, spheres - allowed) {
            let t = step * dt_s;
            let at = match stress_at(point, t).filter(|_| s.stage == "consolidate") {
                Some(p) => format!(" (platen stress {:.1} kPa)", p / 1000.0),
                None => String::new(),
            };
            let fewest = thermo_atoms(&log).into_iter().map(|r| r.1).fold(atoms, f64::min);
            return Status::Unstable {
                stage: s.stage.clone(),
                how: format!(
                    "spheres left the box from step {step:.0} (t = {t:.4} s){at}, {} of {spheres} lost by the end",
                    spheres.saturating_sub(fewest.max(0.0) as usize)
                ),
            };
        }
        if !s.ok() {
            let stderr = read_or_empty(&dir.join("stderr.txt"));
            let message = first_error_line(&log)
                .or_else(|| first_error_line(&stderr))
                .or_else(|| stderr.lines().rev().find(|l| !l.trim().is_empty()).map(str::to_owned))
                .unwrap_or_default();
            return Status::Unstable {
                stage: s.stage.clone(),
                how: format!("exit {}{where_}{}", s.exit, if message.is_empty() { String::new() } else { format!(": {message}") }),
            };
        }
    }
    let expected = 1 + LEVELS_KPA.len();
    if stages.len() < expected {
        return Status::Unstable {
            stage: "consolidate".into(),
            how: format!(
                "{} of the {} stages ran (a consolidation level was not saved)",
                stages.len(),
                expected
            ),
        };
    }
    Status::Stable
}

fn read_stages(path: &Path) -> Result<Vec<StageRecord>> {
    let mut r = csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(r.deserialize().collect::<Result<Vec<StageRecord>, _>>()?)
}

fn write_stages(path: &Path, stages: &[StageRecord]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for s in stages {
        w.serialize(s)?;
    }
    w.flush()?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Errors against the reference.

/// A point's relative errors against its engine's reference (compare.rs' definitions).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Errors {
    /// sigma_c at 20, 40, 60, 80 kPa (None: missing in this run or in the reference).
    pub sigma_c: Vec<Option<f64>>,
    /// Largest |error| of sigma_c over the levels both have.
    pub sigma_c_max: Option<f64>,
    /// RMS over the initial density and the four levels' densities.
    pub bulk_density: Option<f64>,
    pub confined_curve: Option<f64>,
    /// RMS over the four unconfined curves.
    pub unconfined_curves: Option<f64>,
    /// Quantities the reference has and this run does not.
    pub missing: Vec<String>,
}

impl Errors {
    /// Errors of `run` relative to `reference`.
    pub fn between(reference: &Analysis, run: &Analysis) -> Errors {
        let diffs = quantity_diffs(reference, &[], &[run]);
        let mut e = Errors::default();
        let mut family: BTreeMap<Family, Vec<f64>> = BTreeMap::new();
        for d in &diffs {
            let value = d.cross.first().copied().flatten();
            if d.family == Family::SigmaC {
                e.sigma_c.push(value);
            }
            match value {
                Some(v) => family.entry(d.family).or_default().push(v),
                // Missing in the run only: the reference's own gaps are no error of the run.
                None if !d.notes.iter().any(|n| n.starts_with(&format!("{}:", reference.label))) => {
                    e.missing.push(d.name.clone())
                }
                None => {}
            }
        }
        let get = |f: Family| family.get(&f).filter(|v| !v.is_empty());
        e.sigma_c_max = get(Family::SigmaC).map(|v| v.iter().fold(0.0f64, |m, x| m.max(x.abs())));
        e.bulk_density = get(Family::BulkDensity).map(|v| rms_of(v));
        e.confined_curve = get(Family::ConfinedCurve).map(|v| v[0].abs());
        e.unconfined_curves = get(Family::UnconfinedCurves).map(|v| rms_of(v));
        e
    }

    /// Within `tolerance` on sigma_c at every level the reference has.
    pub fn sigma_c_within(&self, tolerance: f64) -> bool {
        self.missing.iter().all(|m| !m.starts_with("sigma_c"))
            && matches!(self.sigma_c_max, Some(m) if m <= tolerance)
    }
}

/// One point of the study, analysed.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub engine: EngineKind,
    pub variant: String,
    pub knob: Option<Knob>,
    pub setting: String,
    pub dt_s: f64,
    pub status: Status,
    pub stages: Vec<StageRecord>,
    pub analysis: Option<Analysis>,
    /// Against the engine's reference (None for the reference's own failures).
    pub errors: Option<Errors>,
    /// The engine's own warning on the step, if it gave one (eepa-dem names the contact whose
    /// estimate the step exceeds).
    pub timestep_warning: Option<String>,
}

impl PointResult {
    /// CPU time of the stages, s.
    pub fn cpu_s(&self) -> f64 {
        self.stages.iter().map(|s| s.cpu_s).sum()
    }

    pub fn wall_s(&self) -> f64 {
        self.stages.iter().map(|s| s.wall_s).sum()
    }

    pub fn stable(&self) -> bool {
        self.status == Status::Stable
    }

    pub fn sigma_c_pa(&self, level: u32) -> Option<f64> {
        self.analysis.as_ref()?.level(level)?.sigma_c_pa()
    }

    pub fn density_kgm3(&self, level: u32) -> Option<f64> {
        self.analysis.as_ref()?.level(level)?.bulk_density_kgm3
    }
}

/// The folder of a point.
pub fn point_dir(runs: &Path, engine: EngineKind, variant: &str, dt_s: f64) -> PathBuf {
    runs.join(engine.name())
        .join(variant)
        .join(format!("dt_{}us", dt_us(dt_s)))
}

/// The steps of the `dt_<D>us` folders in `dir`, s.
pub fn recorded_dts(dir: &Path) -> Vec<f64> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let us: f64 = name.strip_prefix("dt_")?.strip_suffix("us")?.parse().ok()?;
            (us.is_finite() && us > 0.0).then_some(us * 1e-6)
        })
        .collect()
}

/// Reads and judges every planned or recorded point of `variants` in `engines`, then computes
/// each one's errors against its engine's reference.
pub fn collect(
    runs: &Path,
    engines: &[EngineKind],
    variants: &[Variant],
    spheres: usize,
    window: usize,
) -> Vec<PointResult> {
    let mut points = Vec::new();
    for &engine in engines {
        for v in variants {
            // The planned steps and any recorded by an earlier study into the same folder.
            let mut dts = v.dts.clone();
            dts.extend(recorded_dts(&runs.join(engine.name()).join(&v.name)));
            sort_dedup(&mut dts);
            for &dt in &dts {
                let dir = point_dir(runs, engine, &v.name, dt);
                let stages = read_stages(&dir.join("stages.csv")).unwrap_or_default();
                let status = if stages.is_empty() {
                    match std::fs::read_to_string(dir.join("skipped.txt")) {
                        Ok(why) => Status::Skipped { why: why.trim().to_owned() },
                        Err(_) => Status::Missing,
                    }
                } else {
                    assess(&dir, &stages, spheres, dt)
                };
                let label = format!("{}/{}/dt {} us", engine.name(), v.name, dt_us(dt));
                let analysis = if stages.is_empty() {
                    None
                } else {
                    analyse(&label, &PipelineDirs::nested(&dir), window).ok()
                };
                points.push(PointResult {
                    engine,
                    variant: v.name.clone(),
                    knob: v.knob,
                    setting: v.setting.clone(),
                    dt_s: dt,
                    status,
                    stages,
                    analysis,
                    errors: None,
                    timestep_warning: timestep_warning(&read_or_empty(&dir.join("consolidate").join("log.consolidate"))),
                });
            }
        }
    }
    attach_errors(&mut points);
    points
}

/// The reference of each engine: its paper variant at the smallest stable step.
pub fn reference_index(points: &[PointResult], engine: EngineKind) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.engine == engine && p.variant == PAPER && p.stable() && p.analysis.is_some())
        .min_by(|a, b| a.1.dt_s.total_cmp(&b.1.dt_s))
        .map(|(i, _)| i)
}

/// Fills in every point's errors against its engine's reference.
pub fn attach_errors(points: &mut [PointResult]) {
    let engines: Vec<EngineKind> = {
        let mut e: Vec<EngineKind> = points.iter().map(|p| p.engine).collect();
        e.sort();
        e.dedup();
        e
    };
    for engine in engines {
        let Some(r) = reference_index(points, engine) else { continue };
        let reference = points[r].analysis.clone().expect("the reference has an analysis");
        // An unstable run's numbers are not results: no errors for it.
        for p in points.iter_mut().filter(|p| p.engine == engine && p.stable()) {
            p.errors = p.analysis.as_ref().map(|a| Errors::between(&reference, a));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// What the study concludes.

/// The largest stable step of one (engine, variant) sweep and how the next one failed.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityLimit {
    pub engine: EngineKind,
    pub variant: String,
    pub largest_stable_dt_s: Option<f64>,
    /// The smallest unstable step, its failing stage and how it failed.
    pub first_unstable: Option<(f64, String, String)>,
    /// The engine's warning on the step at the largest stable step, if any.
    pub warning: Option<String>,
}

pub fn stability_limits(points: &[PointResult]) -> Vec<StabilityLimit> {
    let mut keys: Vec<(EngineKind, String)> = Vec::new();
    for p in points {
        let k = (p.engine, p.variant.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .filter(|(_, v)| v != TWIN)
        .map(|(engine, variant)| {
            let of: Vec<&PointResult> = points
                .iter()
                .filter(|p| p.engine == engine && p.variant == variant)
                .collect();
            let largest_stable_dt_s = of
                .iter()
                .filter(|p| p.stable())
                .map(|p| p.dt_s)
                .reduce(f64::max);
            let first_unstable = of
                .iter()
                .filter_map(|p| match &p.status {
                    Status::Unstable { stage, how } => Some((p.dt_s, stage.clone(), how.clone())),
                    _ => None,
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let warning = of
                .iter()
                .filter(|p| p.stable())
                .max_by(|a, b| a.dt_s.total_cmp(&b.dt_s))
                .and_then(|p| p.timestep_warning.clone());
            StabilityLimit {
                engine,
                variant,
                largest_stable_dt_s,
                first_unstable,
                warning,
            }
        })
        .collect()
}

/// The recommendation for one engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    pub engine: EngineKind,
    pub tolerance: f64,
    /// The largest step of the paper variant within the tolerance.
    pub largest_paper_dt_s: Option<f64>,
    /// The cheapest stable configuration within the tolerance (index into the points).
    pub cheapest: Option<usize>,
    /// CPU time of the paper's set-up (paper variant at PAPER_DT_S), s.
    pub paper_cpu_s: Option<f64>,
    /// paper_cpu_s / cost of the cheapest.
    pub speedup: Option<f64>,
}

/// The cheapest stable point of `engine` whose sigma_c is within `tolerance` of the reference at
/// every level, and the largest such step of the paper variant.
pub fn recommend(points: &[PointResult], engine: EngineKind, tolerance: f64) -> Recommendation {
    let within = |p: &PointResult| {
        p.engine == engine
            && p.variant != TWIN
            && p.stable()
            && p.errors.as_ref().is_some_and(|e| e.sigma_c_within(tolerance))
    };
    let largest_paper_dt_s = points
        .iter()
        .filter(|p| within(p) && p.variant == PAPER)
        .map(|p| p.dt_s)
        .reduce(f64::max);
    let cheapest = points
        .iter()
        .enumerate()
        .filter(|(_, p)| within(p))
        .min_by(|a, b| a.1.cpu_s().total_cmp(&b.1.cpu_s()))
        .map(|(i, _)| i);
    let paper_cpu_s = points
        .iter()
        .find(|p| {
            p.engine == engine
                && p.variant == PAPER
                && p.stable()
                && (p.dt_s - PAPER_DT_S).abs() < 1e-12
        })
        .map(PointResult::cpu_s);
    let speedup = match (paper_cpu_s, cheapest) {
        (Some(c), Some(i)) if points[i].cpu_s() > 0.0 => Some(c / points[i].cpu_s()),
        _ => None,
    };
    Recommendation {
        engine,
        tolerance,
        largest_paper_dt_s,
        cheapest,
        paper_cpu_s,
        speedup,
    }
}

/// The noise floor of an engine: its twin's errors against the paper variant at the same step.
pub fn noise_floor(points: &[PointResult], engine: EngineKind) -> Option<(f64, Errors)> {
    let twin = points
        .iter()
        .find(|p| p.engine == engine && p.variant == TWIN && p.stable())?;
    let base = points.iter().find(|p| {
        p.engine == engine && p.variant == PAPER && p.stable() && (p.dt_s - twin.dt_s).abs() < 1e-15
    })?;
    Some((
        twin.dt_s,
        Errors::between(base.analysis.as_ref()?, twin.analysis.as_ref()?),
    ))
}

// ---------------------------------------------------------------------------------------------
// Stable-step estimates (eepa-law's timestep.rs, and the Hertz wall at the platen's force).

/// The estimates of the paper's contacts, s, each with what it is.
pub fn estimates(scale: &Scale, wall_moduli: &[f64]) -> Vec<(String, f64)> {
    use eepa_law::params::NormalParams;
    use eepa_law::timestep::{rayleigh_time, spring_timestep};
    let radius: f64 = 5e-4;
    let density: f64 = 4350.0;
    let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    let nu: f64 = 0.3;
    let mut out = Vec::new();
    let law = NormalParams {
        restitution: 0.5,
        ..NormalParams::default()
    }
    .validate();
    if let Ok(law) = law {
        let e = spring_timestep(&law, mass, mass, 1e-5);
        out.push((
            "particle-particle eepa, unloading branch k2 = 2.5e4 N/m, e = 0.5 (eepa_law::timestep::spring_timestep)".into(),
            e.spring_damped,
        ));
    }
    // Stress on the platen shared by one sphere per d^2 of its area at the last level.
    let top_stress = *LEVELS_KPA.last().unwrap() as f64 * 1000.0;
    let force = top_stress * (2.0 * radius).powi(2);
    let _ = scale;
    for &e in wall_moduli {
        let shear = e / (2.0 * (1.0 + nu));
        out.push((
            format!("Rayleigh time at E = {e:e} Pa (eepa_law::timestep::rayleigh_time)"),
            rayleigh_time(radius, density, shear, nu),
        ));
        // Hertz sphere-wall: both bodies of modulus E, E* = E / (2 (1 - nu^2)); the tangent
        // stiffness at force F is 2 E* sqrt(R delta), delta = (3 F / (4 E* sqrt(R)))^(2/3).
        let e_star = e / (2.0 * (1.0 - nu * nu));
        let overlap = (3.0 * force / (4.0 * e_star * radius.sqrt())).powf(2.0 / 3.0);
        let k = 2.0 * e_star * (radius * overlap).sqrt();
        out.push((
            format!(
                "Hertz sphere-wall at E = {e:e} Pa under {:.2} N (80 kPa on one sphere per d^2 of platen): 2 sqrt(m/k), k = {k:.3e} N/m",
                force
            ),
            2.0 * (mass / k).sqrt(),
        ));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Running.

/// The last `bytes` of a file (from a line start), or nothing.
fn log_tail(path: &Path, bytes: u64) -> String {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(path) else { return String::new() };
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let _ = f.seek(SeekFrom::Start(len.saturating_sub(bytes)));
    let mut buf = Vec::new();
    let _ = f.read_to_end(&mut buf);
    let text = String::from_utf8_lossy(&buf).into_owned();
    match text.find('\n') {
        Some(i) if len > bytes => text[i + 1..].to_owned(),
        _ => text,
    }
}

/// Runs one deck with a time limit, measuring the child's CPU time. With `lost_limit`, the run
/// is stopped once its log's thermo output shows fewer spheres than that.
pub fn run_stage(
    engine: &Engine,
    decks: &Path,
    deck: &str,
    vars: &[(String, String)],
    dir: &Path,
    log_name: &str,
    stage: &str,
    timeout: Duration,
    lost_limit: Option<usize>,
) -> StageRecord {
    let log = dir.join(log_name);
    let mut cmd = engine.command(decks, deck, vars, &log, 1, 1);
    let command = shell_line(&cmd);
    let started = Instant::now();
    let files = std::fs::File::create(dir.join("screen.txt"))
        .and_then(|s| Ok((s, std::fs::File::create(dir.join("stderr.txt"))?)));
    let child = files.and_then(|(screen, stderr)| {
        cmd.stdin(std::process::Stdio::null())
            .stdout(screen)
            .stderr(stderr)
            .spawn()
    });
    let record = |exit: String, cpu_s: f64| StageRecord {
        stage: stage.to_owned(),
        wall_s: started.elapsed().as_secs_f64(),
        cpu_s,
        exit,
        command: command.clone(),
    };
    let child = match child {
        Ok(c) => c,
        Err(e) => return record(format!("could not start: {e}"), 0.0),
    };
    let pid = child.id() as libc::pid_t;
    let mut timed_out = false;
    let mut signalled_at: Option<Instant> = None;
    let mut last_look = Instant::now();
    let mut lost: Option<f64> = None;
    loop {
        let mut status: libc::c_int = 0;
        // SAFETY: an all-zero rusage is a valid value of the plain C struct.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: pid is our own unreaped child; status and usage are valid out-pointers.
        let got = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if got == pid {
            let cpu_s = usage.ru_utime.tv_sec as f64
                + usage.ru_utime.tv_usec as f64 * 1e-6
                + usage.ru_stime.tv_sec as f64
                + usage.ru_stime.tv_usec as f64 * 1e-6;
            let exit = if let Some(fewest) = lost {
                format!("stopped by the study: the log shows {fewest} spheres (fewer than {})", lost_limit.unwrap_or(0))
            } else if timed_out {
                format!("timeout after {:.0} s", timeout.as_secs_f64())
            } else if libc::WIFEXITED(status) {
                libc::WEXITSTATUS(status).to_string()
            } else if libc::WIFSIGNALED(status) {
                format!("signal {}", libc::WTERMSIG(status))
            } else {
                format!("status {status}")
            };
            // The child is reaped: `child` must not wait for it again (dropping it does not).
            drop(child);
            return record(exit, cpu_s);
        }
        if got < 0 {
            return record(format!("lost the child: {}", std::io::Error::last_os_error()), 0.0);
        }
        // A blown-up packing leaves the box (the decks ignore lost spheres) and the deck then
        // never reaches its next level: stop it as soon as the log shows it.
        if let (Some(limit), false) = (lost_limit, timed_out || signalled_at.is_some()) {
            if last_look.elapsed() > Duration::from_secs(5) {
                last_look = Instant::now();
                if let Some(fewest) = thermo_atoms(&log_tail(&log, 16384)).into_iter().map(|r| r.1).reduce(f64::min) {
                    if fewest < limit as f64 {
                        lost = Some(fewest);
                        signalled_at = Some(Instant::now());
                        // SAFETY: plain kill(2) of our own unreaped child.
                        unsafe { libc::kill(pid, libc::SIGTERM) };
                    }
                }
            }
        }
        if !timed_out && started.elapsed() > timeout {
            timed_out = true;
            signalled_at = Some(Instant::now());
            // SAFETY: plain kill(2) of our own unreaped child.
            unsafe { libc::kill(pid, libc::SIGTERM) };
        }
        if let Some(t) = signalled_at {
            if t.elapsed() > Duration::from_secs(20) {
                // SAFETY: as above.
                unsafe { libc::kill(pid, libc::SIGKILL) };
                signalled_at = None;
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The planned (engine, variant) sweeps, each run serially from its smallest step.
struct Sweep<'a> {
    engine: &'a Engine,
    variant: &'a Variant,
}

struct RunContext<'a> {
    config: &'a StudyConfig,
    decks: PathBuf,
    scale: &'a Scale,
    packing_text: &'a str,
    scale_dt_s: f64,
}

fn progress(line: &str) {
    eprintln!("[eepa-validate study] {line}");
}

fn base_vars(ctx: &RunContext, out: &Path, variant: &Variant, dt_s: f64) -> Result<Vec<(String, String)>> {
    let mut v = vec![
        ("scale".to_string(), ctx.config.scale.clone()),
        ("model".to_string(), ctx.config.model.name().to_string()),
        ("out".to_string(), out.display().to_string()),
    ];
    v.extend(time_vars(ctx.scale, dt_s)?);
    v.extend(variant.vars.iter().cloned());
    Ok(v)
}

/// Runs one point: consolidation, then the unconfined compressions; stops at the first failed
/// or unstable stage. Returns its status.
fn run_point(ctx: &RunContext, sweep: &Sweep, dt_s: f64) -> Result<Status> {
    let runs = ctx.config.runs();
    let dir = point_dir(&runs, sweep.engine.kind, &sweep.variant.name, dt_s);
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
    let consolidate = dir.join("consolidate");
    std::fs::create_dir_all(&consolidate)?;
    let data = match sweep.variant.packing_seed {
        None => ctx.packing_text.to_owned(),
        Some(seed) => packing::perturb(ctx.packing_text, PERTURBATION_M, seed)?,
    };
    std::fs::write(consolidate.join("packing.data"), data)?;
    let timeout = Duration::from_secs_f64(ctx.config.timeout_s * ctx.scale_dt_s / dt_s);
    let label = format!("{} {} dt {} us", sweep.engine.kind.name(), sweep.variant.name, dt_us(dt_s));
    let mut stages = Vec::new();
    let started = Instant::now();
    let record = run_stage(
        sweep.engine,
        &ctx.decks,
        "in.consolidate",
        &base_vars(ctx, &consolidate, sweep.variant, dt_s)?,
        &consolidate,
        "log.consolidate",
        "consolidate",
        timeout,
        Some(spheres),
    );
    stages.push(record);
    write_stages(&dir.join(PARTIAL_STAGES), &stages)?;
    let mut status = assess(&dir, &stages, spheres, dt_s);
    if matches!(status, Status::Unstable { .. }) && !stages.last().is_some_and(|s| s.ok()) {
        // stays unstable
    }
    let consolidation_ok = stages[0].ok() && !matches!(status, Status::Unstable { ref how, .. } if how.contains("left the box"));
    if consolidation_ok {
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
            let mut vars = base_vars(ctx, &udir, sweep.variant, dt_s)?;
            vars.push(("level".into(), level.to_string()));
            let stage = format!("unconfined {level} kPa");
            let r = run_stage(
                sweep.engine,
                &ctx.decks,
                "in.unconfined",
                &vars,
                &udir,
                &format!("log.unconfined_{level}"),
                &stage,
                timeout,
                Some(spheres - unconfined_loss_allowed(spheres)),
            );
            stages.push(r);
            write_stages(&dir.join(PARTIAL_STAGES), &stages)?;
            status = assess(&dir, &stages, spheres, dt_s);
            let _ = std::fs::remove_file(udir.join(format!("level_{level}.restart")));
            if let Status::Unstable { stage: s, .. } = &status {
                if *s == stage {
                    break;
                }
            }
        }
    }
    for level in LEVELS_KPA {
        let _ = std::fs::remove_file(consolidate.join(format!("level_{level}.restart")));
    }
    let _ = std::fs::remove_file(consolidate.join("packing.data"));
    // Complete: only now does the point count as recorded (an interrupted study leaves
    // stages.partial.csv, which --resume runs again).
    std::fs::rename(dir.join(PARTIAL_STAGES), dir.join("stages.csv"))?;
    status = assess(&dir, &stages, spheres, dt_s);
    progress(&format!(
        "{label}: {} in {:.0} s (CPU {:.0} s){}",
        status.label(),
        started.elapsed().as_secs_f64(),
        stages.iter().map(|s| s.cpu_s).sum::<f64>(),
        match &status {
            Status::Stable => String::new(),
            s => format!(" — {}", s.detail()),
        }
    ));
    Ok(status)
}

fn run_sweep(ctx: &RunContext, sweep: &Sweep) -> Result<()> {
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

/// The folder of a fill-only point.
pub fn fill_point_dir(runs: &Path, engine: EngineKind, dt_s: f64) -> PathBuf {
    runs.join(engine.name()).join(FILL_ONLY).join(format!("dt_{}us", dt_us(dt_s)))
}

/// The first thermo row of a fill whose sphere count is below the largest before it (spheres
/// only enter during the rain; any that leave the box were thrown out).
pub fn fill_loss(log: &str) -> Option<(f64, f64, f64)> {
    let mut most: f64 = 0.0;
    for (step, atoms) in thermo_atoms(log) {
        if !atoms.is_finite() || atoms < most {
            return Some((step, atoms, most));
        }
        most = most.max(atoms);
    }
    None
}

/// One fill-only point: in.fill at `dt_s`.
#[derive(Debug, Clone)]
pub struct FillPoint {
    pub engine: EngineKind,
    pub dt_s: f64,
    pub status: Status,
    pub cpu_s: f64,
    /// As-filled bulk density of its packing, kg/m^3.
    pub density_kgm3: Option<f64>,
}

/// Judges a fill-only point from its record and log.
pub fn assess_fill(dir: &Path, record: &StageRecord, dt_s: f64, spheres: usize) -> Status {
    let log = read_or_empty(&dir.join("log.fill"));
    if let Some((step, atoms, most)) = fill_loss(&log) {
        return Status::Unstable {
            stage: "fill".into(),
            how: format!("spheres left the box from step {step:.0} (t = {:.4} s): {atoms} after {most}", step * dt_s),
        };
    }
    if !record.ok() {
        let message = first_error_line(&log)
            .or_else(|| first_error_line(&read_or_empty(&dir.join("stderr.txt"))))
            .unwrap_or_default();
        return Status::Unstable { stage: "fill".into(), how: format!("exit {}: {message}", record.exit) };
    }
    match Packing::read(&dir.join("packing.data")) {
        Ok(p) if p.spheres.len() == spheres => Status::Stable,
        Ok(p) => Status::Unstable { stage: "fill".into(), how: format!("{} of {spheres} spheres in the packing", p.spheres.len()) },
        Err(e) => Status::Unstable { stage: "fill".into(), how: format!("no packing: {e:#}") },
    }
}

/// Runs in.fill at every step of `dts` (ascending; larger steps skipped after an unstable one).
fn run_fill_sweep(ctx: &RunContext, engine: &Engine, dts: &[f64]) -> Result<()> {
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
        let mut vars = vec![
            ("scale".to_string(), ctx.config.scale.clone()),
            ("model".to_string(), ctx.config.model.name().to_string()),
            ("out".to_string(), dir.display().to_string()),
        ];
        vars.extend(time_vars(ctx.scale, dt)?);
        let timeout = Duration::from_secs_f64(ctx.config.timeout_s * ctx.scale_dt_s / dt);
        let r = run_stage(engine, &ctx.decks, "in.fill", &vars, &dir, "log.fill", "fill", timeout, None);
        write_stages(&dir.join("stages.csv"), std::slice::from_ref(&r))?;
        let status = assess_fill(&dir, &r, dt, spheres);
        progress(&format!("{} fill alone dt {} us: {} (CPU {:.0} s){}", engine.kind.name(), dt_us(dt), status.label(), r.cpu_s, match &status { Status::Stable => String::new(), s => format!(" — {}", s.detail()) }));
        failed |= status != Status::Stable;
    }
    Ok(())
}

/// Reads the fill-only points of `engines`.
pub fn collect_fills(runs: &Path, engines: &[EngineKind], spheres: usize, mould_area_m2: f64) -> Vec<FillPoint> {
    let mut out = Vec::new();
    for &engine in engines {
        let mut dts = recorded_dts(&runs.join(engine.name()).join(FILL_ONLY));
        sort_dedup(&mut dts);
        for dt in dts {
            let dir = fill_point_dir(runs, engine, dt);
            let record = read_stages(&dir.join("stages.csv")).ok().and_then(|r| r.into_iter().next());
            let (status, cpu_s) = match &record {
                Some(r) => (assess_fill(&dir, r, dt, spheres), r.cpu_s),
                None => match std::fs::read_to_string(dir.join("skipped.txt")) {
                    Ok(why) => (Status::Skipped { why: why.trim().to_owned() }, 0.0),
                    Err(_) => (Status::Missing, 0.0),
                },
            };
            let density_kgm3 = Packing::read(&dir.join("packing.data")).ok().map(|p| p.bulk_density_kgm3(mould_area_m2));
            out.push(FillPoint { engine, dt_s: dt, status, cpu_s, density_kgm3 });
        }
    }
    out
}

/// Checks that the decks take every variable the study sets (a knob without a hook would be
/// silently ignored by the engines).
fn check_hooks(decks: &Path, model: Model, variants: &[Variant]) -> Result<()> {
    let mut text = String::new();
    for f in ["setup.in", &format!("materials-{}.in", model.name()), "in.consolidate", "in.unconfined"] {
        text.push_str(&read_or_empty(&decks.join(f)));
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
    let runs = config.runs();
    let fill_dir = runs.join("fill");
    let packing_path = fill_dir.join("packing.data");
    let mut fill_cpu_s = read_stages(&fill_dir.join("stages.csv"))
        .ok()
        .and_then(|s| s.first().map(|r| r.cpu_s));
    if !config.analyse_only {
        std::fs::create_dir_all(&fill_dir)?;
        let reuse = config.resume && packing_path.is_file();
        if !reuse {
            let fill_engine = engines
                .iter()
                .find(|e| e.kind == EngineKind::Liggghts)
                .unwrap_or(&engines[0]);
            let vars = vec![
                ("scale".to_string(), config.scale.clone()),
                ("model".to_string(), config.model.name().to_string()),
                ("out".to_string(), fill_dir.display().to_string()),
            ];
            progress(&format!("fill in {}", fill_engine.kind.name()));
            let r = run_stage(
                fill_engine,
                &decks,
                "in.fill",
                &vars,
                &fill_dir,
                "log.fill",
                "fill",
                Duration::from_secs_f64(config.timeout_s * 4.0),
                None,
            );
            write_stages(&fill_dir.join("stages.csv"), std::slice::from_ref(&r))?;
            fill_cpu_s = Some(r.cpu_s);
            if !r.ok() || !packing_path.is_file() {
                bail!("the fill failed (exit {}): see {}", r.exit, fill_dir.display());
            }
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
        let sweeps: Vec<Sweep> = engines
            .iter()
            .flat_map(|engine| variants.iter().map(move |variant| Sweep { engine, variant }))
            .collect();
        let next = AtomicUsize::new(0);
        let errors: std::sync::Mutex<Vec<String>> = Default::default();
        std::thread::scope(|scope| {
            for _ in 0..config.cores.max(1).min(sweeps.len().max(1)) {
                scope.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(sweep) = sweeps.get(i) else { break };
                    if let Err(e) = run_sweep(&ctx, sweep) {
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

// ---------------------------------------------------------------------------------------------
// The report.

/// One row of study.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    pub engine: String,
    pub variant: String,
    pub knob: String,
    pub setting: String,
    pub dt_us: f64,
    pub status: String,
    pub failure: String,
    pub cpu_s: f64,
    pub wall_s: f64,
    pub sigma_c_20_pa: Option<f64>,
    pub sigma_c_40_pa: Option<f64>,
    pub sigma_c_60_pa: Option<f64>,
    pub sigma_c_80_pa: Option<f64>,
    pub density_80_kgm3: Option<f64>,
    pub err_sigma_c_20: Option<f64>,
    pub err_sigma_c_40: Option<f64>,
    pub err_sigma_c_60: Option<f64>,
    pub err_sigma_c_80: Option<f64>,
    pub err_sigma_c_max: Option<f64>,
    pub err_bulk_density_rms: Option<f64>,
    pub err_confined_curve: Option<f64>,
    pub err_unconfined_curves_rms: Option<f64>,
    pub missing: String,
}

pub fn rows(points: &[PointResult]) -> Vec<StudyRow> {
    points
        .iter()
        .map(|p| {
            let e = p.errors.clone().unwrap_or_default();
            let sc = |k: usize| e.sigma_c.get(k).copied().flatten();
            StudyRow {
                engine: p.engine.name().into(),
                variant: p.variant.clone(),
                knob: p.knob.map(|k| k.name().to_string()).unwrap_or_default(),
                setting: p.setting.clone(),
                dt_us: p.dt_s * 1e6,
                status: p.status.label().into(),
                failure: p.status.detail(),
                cpu_s: p.cpu_s(),
                wall_s: p.wall_s(),
                sigma_c_20_pa: p.sigma_c_pa(20),
                sigma_c_40_pa: p.sigma_c_pa(40),
                sigma_c_60_pa: p.sigma_c_pa(60),
                sigma_c_80_pa: p.sigma_c_pa(80),
                density_80_kgm3: p.density_kgm3(80),
                err_sigma_c_20: sc(0),
                err_sigma_c_40: sc(1),
                err_sigma_c_60: sc(2),
                err_sigma_c_80: sc(3),
                err_sigma_c_max: e.sigma_c_max,
                err_bulk_density_rms: e.bulk_density,
                err_confined_curve: e.confined_curve,
                err_unconfined_curves_rms: e.unconfined_curves,
                missing: e.missing.join("; "),
            }
        })
        .collect()
}

fn pct(x: Option<f64>) -> String {
    x.map(|v| format!("{:.2} %", 100.0 * v)).unwrap_or_else(|| "–".into())
}

fn signed_pct(x: Option<f64>) -> String {
    x.map(|v| format!("{:+.2} %", 100.0 * v)).unwrap_or_else(|| "–".into())
}

fn secs(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn point_name(p: &PointResult) -> String {
    format!("{} at dt {} us", p.variant, dt_us(p.dt_s))
}

/// The study's markdown report.
pub fn markdown(o: &StudyOutcome) -> String {
    let c = &o.config;
    let mut s = String::new();
    let _ = writeln!(s, "# Speed against error: the consolidation test at {} scale\n", c.scale);
    let _ = writeln!(
        s,
        "`{}` ({} spheres; model {}; engines {}).\n",
        c.invocation,
        o.spheres,
        c.model.name(),
        o.engines.iter().map(|e| e.description.as_str()).collect::<Vec<_>>().join("; ")
    );
    let _ = writeln!(s, "One fill at the decks' defaults (CPU {} s), shared by every run; each point is the consolidation and the four unconfined compressions at its step and setting. Errors are relative to the engine's **reference**, the `paper` variant (the decks' defaults: wall E = 2.6e10 Pa, skin 2e-4 m, EDEM rolling friction) at its smallest stable step: sigma_c per level, bulk density (RMS over the initial density and the four levels), the confined curve and the unconfined curves (RMS difference over the common strain range / the reference's maximum, RMS over the levels). Cost is the CPU time of the five stages of a point (measured per process; the machine was shared, wall times are in study.csv). The decks' `chunk` and `recevery` are scaled with 1/dt so that checks and records stay at the same simulated times.\n",
        o.fill_cpu_s.map(secs).unwrap_or_else(|| "–".into()));

    for engine in &o.engines {
        let kind = engine.kind;
        let _ = writeln!(s, "## {}\n", kind.name());
        match reference_index(&o.points, kind) {
            Some(r) => {
                let p = &o.points[r];
                let _ = writeln!(
                    s,
                    "Reference: {} — sigma_c {} kPa at 20/40/60/80 kPa; bulk density at 80 kPa {} kg/m³.\n",
                    point_name(p),
                    LEVELS_KPA
                        .iter()
                        .map(|&l| p.sigma_c_pa(l).map(|x| format!("{:.2}", x / 1000.0)).unwrap_or("–".into()))
                        .collect::<Vec<_>>()
                        .join(" / "),
                    p.density_kgm3(80).map(|d| format!("{d:.0}")).unwrap_or("–".into())
                );
            }
            None => {
                let _ = writeln!(s, "No stable run of the paper variant: no reference, no errors.\n");
            }
        }
        if let Some((dt, f)) = noise_floor(&o.points, kind) {
            let _ = writeln!(
                s,
                "Noise floor (the paper variant at dt {} us from the packing moved by 1e-12 m, against the unmoved one): sigma_c max {} ({}), bulk density {}, confined curve {}, unconfined curves {}. Differences of this size are chaos, not step error.\n",
                dt_us(dt),
                pct(f.sigma_c_max),
                f.sigma_c.iter().map(|x| signed_pct(*x)).collect::<Vec<_>>().join(", "),
                pct(f.bulk_density),
                pct(f.confined_curve),
                pct(f.unconfined_curves)
            );
        }
        let _ = writeln!(s, "| variant | dt (us) | status | CPU (s) | wall (s) | sigma_c 20/40/60/80 kPa (kPa) | bulk density at 80 kPa (kg/m³) | sigma_c error 20/40/60/80 kPa | max | bulk density | confined curve | unconfined curves |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
        for p in o.points.iter().filter(|p| p.engine == kind) {
            let e = p.errors.clone().unwrap_or_default();
            let status = match &p.status {
                Status::Stable => "stable".to_string(),
                other => format!("{}: {}", other.label(), other.detail().replace('|', "/")),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                p.variant,
                dt_us(p.dt_s),
                status,
                if p.stages.is_empty() { "–".into() } else { secs(p.cpu_s()) },
                if p.stages.is_empty() { "–".into() } else { secs(p.wall_s()) },
                if p.stable() {
                    LEVELS_KPA
                        .iter()
                        .map(|&l| p.sigma_c_pa(l).map(|x| format!("{:.2}", x / 1000.0)).unwrap_or("–".into()))
                        .collect::<Vec<_>>()
                        .join(" / ")
                } else {
                    "–".into()
                },
                match (p.stable(), p.density_kgm3(80)) {
                    (true, Some(d)) => format!("{d:.0}"),
                    _ => "–".into(),
                },
                if e.sigma_c.is_empty() { "–".into() } else { e.sigma_c.iter().map(|x| signed_pct(*x)).collect::<Vec<_>>().join(", ") },
                pct(e.sigma_c_max),
                pct(e.bulk_density),
                pct(e.confined_curve),
                pct(e.unconfined_curves),
            );
        }
        let _ = writeln!(s);
    }

    let _ = writeln!(s, "## Largest stable step, measured\n");
    let _ = writeln!(s, "The largest step of each sweep that ran every stage without failing, and how the next one failed (stage, and the engine's message or the spheres lost).\n");
    let _ = writeln!(s, "| engine | variant | largest stable dt (us) | first unstable dt (us) | failed stage | how | the engine's own warning at the largest stable step |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let limits = stability_limits(&o.points);
    for l in &limits {
        let (dt, stage, how) = match &l.first_unstable {
            Some((dt, stage, how)) => (dt_us(*dt), stage.clone(), how.replace('|', "/")),
            None => ("none in the sweep".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            l.engine.name(),
            l.variant,
            l.largest_stable_dt_s.map(dt_us).unwrap_or("none".into()),
            dt,
            stage,
            how,
            l.warning.as_deref().unwrap_or("none").replace('|', "/")
        );
    }
    let _ = writeln!(s);
    if !o.fills.is_empty() {
        let _ = writeln!(s, "The fill alone (in.fill at the step, the decks' other defaults; the shared packing was filled at the scale's own step, as-filled bulk density {} kg/m³):\n", o.fill_density_kgm3.map(|d| format!("{d:.0}")).unwrap_or("–".into()));
        let _ = writeln!(s, "| engine | dt (us) | status | CPU (s) | as-filled bulk density (kg/m³) |");
        let _ = writeln!(s, "|---|---|---|---|---|");
        for f in &o.fills {
            let status = match &f.status {
                Status::Stable => "stable".to_string(),
                other => format!("{}: {}", other.label(), other.detail().replace('|', "/")),
            };
            let _ = writeln!(s, "| {} | {} | {} | {} | {} |", f.engine.name(), dt_us(f.dt_s), status, secs(f.cpu_s), f.density_kgm3.map(|d| format!("{d:.0}")).unwrap_or("–".into()));
        }
        let _ = writeln!(s);
    }
    let moduli: Vec<f64> = std::iter::once(2.6e10)
        .chain(c.wall_moduli.iter().filter_map(|m| m.parse().ok()))
        .collect();
    let _ = writeln!(s, "Estimates (for comparison with the measured limits):\n");
    for (what, t) in estimates(&o.scale, &moduli) {
        let _ = writeln!(s, "- {what}: {:.3} us", t * 1e6);
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "{}", limiting_contact(&limits));
    let _ = writeln!(s, "*Stable* means only that nothing blew up (no failed stage, no sphere lost): a stable run at a step near its limit can still be far from the converged result (see its errors above).\n");

    let _ = writeln!(s, "## Recommendation (sigma_c within {:.0} % of the reference at every level)\n", 100.0 * c.tolerance);
    for engine in &o.engines {
        let kind = engine.kind;
        let floor = noise_floor(&o.points, kind).and_then(|(_, f)| f.sigma_c_max);
        for (label, tol) in [("", c.tolerance), (" (tolerance raised to the noise floor)", floor.unwrap_or(0.0).max(c.tolerance))] {
            if !label.is_empty() && tol <= c.tolerance {
                continue;
            }
            let r = recommend(&o.points, kind, tol);
            let cheapest = r.cheapest.map(|i| &o.points[i]);
            let _ = writeln!(
                s,
                "- **{}**{label}, tolerance {:.2} %: largest step of the paper variant {}; cheapest configuration {}{}{}.",
                kind.name(),
                100.0 * tol,
                r.largest_paper_dt_s.map(|d| format!("{} us", dt_us(d))).unwrap_or("none".into()),
                cheapest.map(|p| format!("{} (CPU {} s, sigma_c max error {})", point_name(p), secs(p.cpu_s()), pct(p.errors.as_ref().and_then(|e| e.sigma_c_max)))).unwrap_or("none".into()),
                r.paper_cpu_s.map(|c| format!("; the paper's set-up (dt 1 us) takes {} s", secs(c))).unwrap_or_default(),
                r.speedup
                    .map(|x| if x >= 1.0 { format!(": {x:.2}× faster") } else { format!(": {:.2}× slower (the reference is finer than the paper's step)", 1.0 / x) })
                    .unwrap_or_default(),
            );
        }
    }
    for engine in &o.engines {
        let kind = engine.kind;
        let floor = noise_floor(&o.points, kind).and_then(|(_, f)| f.bulk_density);
        let tol = floor.unwrap_or(0.0).max(c.tolerance);
        let best = o
            .points
            .iter()
            .filter(|p| p.engine == kind && p.variant != TWIN && p.stable())
            .filter(|p| p.errors.as_ref().and_then(|e| e.bulk_density).is_some_and(|d| d <= tol))
            .min_by(|a, b| a.cpu_s().total_cmp(&b.cpu_s()));
        let _ = writeln!(
            s,
            "- **{}**, bulk density instead (RMS error within {:.2} %, the larger of the tolerance and its noise floor {}): cheapest {}.",
            kind.name(),
            100.0 * tol,
            pct(floor),
            best.map(|p| format!("{} (CPU {} s, error {})", point_name(p), secs(p.cpu_s()), pct(p.errors.as_ref().and_then(|e| e.bulk_density)))).unwrap_or("none".into())
        );
    }
    let _ = writeln!(s);
    if let Some(f) = o.engines.iter().find_map(|e| noise_floor(&o.points, e.kind).and_then(|(_, f)| f.sigma_c_max)) {
        if f > c.tolerance {
            let _ = writeln!(s, "At this scale the noise floor of sigma_c ({}) exceeds the tolerance: a point within the tolerance is within it by chance as much as by accuracy; the raised-tolerance line is the one the data support.\n", pct(Some(f)));
        }
    }
    let _ = writeln!(s, "Plots: `plots/error_vs_cost.png` (log10 of each error against log10 of the CPU time, the paper variant's step sweep, one line per engine; the knob variants as markers), `plots/sigma_c_vs_dt.png`. Every number: `study.csv`. Commands and logs: `runs/<engine>/<variant>/dt_<D>us/stages.csv` and the stage folders.");
    s
}

/// The sentence on which contact limits the step, from the measured limits: if softer walls
/// raise the largest stable step of the paper set-up, the particle-wall Hertz contacts limit it.
pub fn limiting_contact(limits: &[StabilityLimit]) -> String {
    let mut s = String::new();
    let mut engines: Vec<EngineKind> = limits.iter().map(|l| l.engine).collect();
    engines.dedup();
    for engine in engines {
        let of = |v: &str| limits.iter().find(|l| l.engine == engine && l.variant == v);
        let Some(paper) = of(PAPER) else { continue };
        let walls: Vec<&StabilityLimit> = limits
            .iter()
            .filter(|l| l.engine == engine && l.variant.starts_with("wall-stiffness-"))
            .collect();
        let p = paper.largest_stable_dt_s;
        let fmt = |d: Option<f64>| d.map(|d| format!("{} us", dt_us(d))).unwrap_or("none".into());
        if walls.is_empty() {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {} (no wall-stiffness variant ran, so which contact limits it is not measured).", engine.name(), fmt(p));
            continue;
        }
        let raised: Vec<&&StabilityLimit> = walls
            .iter()
            .filter(|w| match (w.largest_stable_dt_s, p) {
                (Some(w), Some(p)) => w > p * (1.0 + 1e-9),
                (Some(_), None) => true,
                _ => false,
            })
            .collect();
        let list = walls
            .iter()
            .map(|w| format!("{} → {}", w.variant.trim_start_matches("wall-stiffness-"), fmt(w.largest_stable_dt_s)))
            .collect::<Vec<_>>()
            .join(", ");
        if raised.is_empty() {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {}; softer walls (E in Pa → largest stable step: {list}) do not raise it, so the particle-wall Hertz contacts are not what limits it.", engine.name(), fmt(p));
        } else {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {}; softer walls raise the limit (E in Pa → largest stable step: {list}): the stiff particle-wall Hertz contacts limit the paper's step. Where softening stops helping, the particle-particle contacts (k2) take over.", engine.name(), fmt(p));
        }
    }
    s
}

fn log10_points(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect()
}

/// Writes study.csv, study.md and the plots.
pub fn write_report(o: &StudyOutcome) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(o.config.out.join("plots"))?;
    let csv_path = o.config.out.join("study.csv");
    let mut w = csv::Writer::from_path(&csv_path).with_context(|| format!("writing {}", csv_path.display()))?;
    for r in rows(&o.points) {
        w.serialize(r)?;
    }
    w.flush()?;
    let md = o.config.out.join("study.md");
    std::fs::write(&md, markdown(o))?;

    let colors = [plot::REFERENCE_COLOR, plot::OTHER_COLORS[0], plot::OTHER_COLORS[1]];
    let marks = [Mark::Circles, Mark::Triangles, Mark::Squares];
    type Getter = fn(&Errors) -> Option<f64>;
    let families: [(&str, Getter); 4] = [
        ("sigma_c (max over levels)", |e| e.sigma_c_max),
        ("bulk density (RMS)", |e| e.bulk_density),
        ("confined curve", |e| e.confined_curve),
        ("unconfined curves (RMS)", |e| e.unconfined_curves),
    ];
    let mut charts = Vec::new();
    for (title, get) in families {
        let mut series = Vec::new();
        for (k, engine) in o.engines.iter().enumerate() {
            let color = colors[k % colors.len()];
            let of_engine = |variant_is_paper: bool| -> Vec<&PointResult> {
                o.points
                    .iter()
                    .filter(|p| p.engine == engine.kind && p.stable() && (p.variant == PAPER) == variant_is_paper && p.variant != TWIN)
                    .collect()
            };
            let mut sweep: Vec<(f64, f64)> = of_engine(true)
                .iter()
                .filter_map(|p| Some((p.cpu_s(), get(p.errors.as_ref()?)?)))
                .collect();
            sweep.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push(PlotSeries::line(format!("{} paper set-up, dt sweep", engine.kind.name()), color, 2, log10_points(&sweep)));
            series.push(PlotSeries { label: String::new(), color, mark: Mark::Circles, points: log10_points(&sweep), errors: Vec::new() });
            for (m, knob) in [Knob::Skin, Knob::WallStiffness, Knob::Rolling].iter().enumerate() {
                let pts: Vec<(f64, f64)> = of_engine(false)
                    .iter()
                    .filter(|p| p.knob == Some(*knob))
                    .filter_map(|p| Some((p.cpu_s(), get(p.errors.as_ref()?)?)))
                    .collect();
                if !pts.is_empty() {
                    series.push(PlotSeries {
                        label: format!("{} {}", engine.kind.name(), knob.name()),
                        color,
                        mark: marks[(m + 1) % marks.len()],
                        points: log10_points(&pts),
                        errors: Vec::new(),
                    });
                }
            }
            if let Some((_, f)) = noise_floor(&o.points, engine.kind) {
                if let Some(y) = get(&f).filter(|y| *y > 0.0) {
                    let xs: Vec<f64> = sweep.iter().map(|p| p.0).filter(|x| *x > 0.0).collect();
                    if let (Some(lo), Some(hi)) = (xs.iter().copied().reduce(f64::min), xs.iter().copied().reduce(f64::max)) {
                        series.push(PlotSeries {
                            label: format!("{} noise floor", engine.kind.name()),
                            color,
                            mark: Mark::Dashed { width: 1 },
                            points: vec![(lo.log10(), y.log10()), (hi.log10(), y.log10())],
                            errors: Vec::new(),
                        });
                    }
                }
            }
        }
        charts.push(Chart {
            title: format!("error of {title}"),
            x_label: "log10 CPU time of a point, s".into(),
            y_label: "log10 relative error".into(),
            series,
            from_zero: false,
            min_span: 1.0,
        });
    }
    let plot_a = o.config.out.join("plots").join("error_vs_cost.png");
    plot::write_panels(&plot_a, (1600, 1200), 2, &charts)?;

    let mut series = Vec::new();
    for (k, engine) in o.engines.iter().enumerate() {
        for (j, &level) in LEVELS_KPA.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> = o
                .points
                .iter()
                .filter(|p| p.engine == engine.kind && p.variant == PAPER && p.stable())
                .filter_map(|p| Some((p.dt_s * 1e6, p.sigma_c_pa(level)? / 1000.0)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let color = colors[k % colors.len()];
            series.push(PlotSeries {
                label: if j == 0 { format!("{} (20, 40, 60, 80 kPa)", engine.kind.name()) } else { String::new() },
                color,
                mark: if k == 0 { Mark::Line { width: 2 } } else { Mark::Dashed { width: 2 } },
                points: pts.clone(),
                errors: Vec::new(),
            });
            series.push(PlotSeries { label: String::new(), color, mark: marks[k % marks.len()], points: pts, errors: Vec::new() });
        }
    }
    let plot_b = o.config.out.join("plots").join("sigma_c_vs_dt.png");
    plot::write_chart(
        &plot_b,
        (1000, 700),
        &Chart {
            title: "sigma_c against the time step (paper set-up)".into(),
            x_label: "dt, us".into(),
            y_label: "sigma_c, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )?;
    Ok(vec![csv_path, md, plot_a, plot_b])
}
