//! What a study sweeps: the variants of the decks (the paper's set-up, its noise-floor twin,
//! the settings that trade accuracy for speed), their time steps, and the deck variables that
//! keep a run's schedule constant in time.

use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};

use crate::engines::{EngineKind, Model};
use crate::scale::Scale;

/// Seed of the perturbed packing of the noise-floor twin.
pub const TWIN_SEED: u64 = 1001;
/// The `paper` variant: the decks' defaults.
pub const PAPER: &str = "paper";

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
    /// Deck variables of every point's stages (`--set`), before the variant's own.
    pub base_vars: Vec<(String, String)>,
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

/// Sorts steps ascending and drops repeats (equal to 1e-12).
pub fn sort_dedup(v: &mut Vec<f64>) {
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
