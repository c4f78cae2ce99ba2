//! The command line of `eepa-validate study` (the work is in `eepa_validate::study`).
//!
//! Exit status: 0 when the report was written, 2 when the study could not be run.

use std::path::PathBuf;
use std::process::ExitCode;

use eepa_validate::engines::{EngineKind, Model};
use eepa_validate::find_repo;
use eepa_validate::study::{self, Knob, StudyConfig};

/// A comma-separated list of time steps (one clap value).
#[derive(Debug, Clone)]
pub struct Steps(Vec<f64>);

fn parse_steps(text: &str) -> Result<Steps, String> {
    study::parse_dts_us(text).map(Steps)
}

#[derive(clap::Args)]
pub struct StudyArgs {
    /// Deck scale: scale-<SCALE>.in (ci or paper).
    #[arg(long, default_value = "ci")]
    scale: String,
    /// Engines, run in this order (each against its own reference).
    #[arg(long, value_delimiter = ',', value_enum, default_value = "dem,liggghts")]
    engines: Vec<EngineKind>,
    /// Contact model of the decks (materials-<MODEL>.in).
    #[arg(long, value_enum, default_value = "eepa")]
    model: Model,
    /// Time steps of the paper set-up's sweep, in 1e-6 s.
    #[arg(long, default_value = "0.25,0.5,1,2,4,8", value_parser = parse_steps)]
    dt: Steps,
    /// Settings to vary besides the step (each over --vary-dt).
    #[arg(long, value_delimiter = ',', value_enum)]
    vary: Vec<Knob>,
    /// Time steps of the varied settings, in 1e-6 s.
    #[arg(long, default_value = "2,4,8,16", value_parser = parse_steps)]
    vary_dt: Steps,
    /// Time steps at which the fill alone is also run (its stability limit), in 1e-6 s; "" for
    /// none.
    #[arg(long, default_value = "2,4,8,16", value_parser = parse_steps)]
    fill_dt: Steps,
    /// Neighbour skins of --vary skin, m (the decks' default: 2e-4).
    #[arg(long, value_delimiter = ',', default_value = "1e-4,4e-4")]
    skins: Vec<String>,
    /// Young's moduli of --vary wall-stiffness, Pa (the decks' default: 2.6e10).
    #[arg(long, value_delimiter = ',', default_value = "2.6e9,2.6e8,2.6e7")]
    wall_e: Vec<String>,
    /// Rolling-friction models of --vary rolling (the decks' default: edem).
    #[arg(long, value_delimiter = ',', default_value = "cdt,epsd2,off")]
    rolling: Vec<String>,
    /// Skip the noise-floor twin (the paper set-up at the scale's step from a packing moved by
    /// 1e-12 m).
    #[arg(long)]
    no_twin: bool,
    /// Report folder [default: validation/results/study-<SCALE>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Sweeps run at once (each a single-core run).
    #[arg(long, default_value_t = 1)]
    cores: usize,
    /// Smoothing window for sigma_c and curve differences, recorded points.
    #[arg(long, default_value_t = 10)]
    window: usize,
    /// Time limit of one stage at the scale's own step, s (scaled with 1/dt) [default: 600 at
    /// ci scale, 10800 at paper scale].
    #[arg(long)]
    timeout: Option<f64>,
    /// sigma_c tolerance of the recommendation, relative.
    #[arg(long, default_value_t = 0.01)]
    tolerance: f64,
    /// Keep the points (and the fill) already recorded in OUT instead of running them again.
    #[arg(long)]
    resume: bool,
    /// Do not run anything: report the points already in OUT.
    #[arg(long)]
    analyse_only: bool,
    /// A deck variable for every point's stages (consolidation and unconfined; not the shared
    /// fill), NAME=VALUE, repeatable: e.g. `--set rolling=edem/implicit` runs the whole sweep
    /// with the implicit rolling friction.
    #[arg(long = "set", value_parser = eepa_validate::parse_deck_var)]
    set: Vec<(String, String)>,
    /// Project root [default: found from the current folder].
    #[arg(long)]
    repo: Option<PathBuf>,
    /// Folder of the decks [default: <REPO>/inputs/consolidation].
    #[arg(long)]
    decks: Option<PathBuf>,
}

pub fn main(args: StudyArgs) -> ExitCode {
    let repo = args
        .repo
        .unwrap_or_else(|| find_repo(&std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."))));
    let repo = repo.canonicalize().unwrap_or(repo);
    let out = args.out.unwrap_or_else(|| {
        repo.join("validation")
            .join("results")
            .join(format!("study-{}", args.scale))
    });
    let out = if out.is_absolute() {
        out
    } else {
        std::env::current_dir().map(|d| d.join(&out)).unwrap_or(out)
    };
    if !(args.tolerance.is_finite() && args.tolerance > 0.0) {
        eprintln!("eepa-validate study: --tolerance {} must be positive", args.tolerance);
        return ExitCode::from(2);
    }
    let timeout_s = args
        .timeout
        .unwrap_or(if args.scale == "paper" { 10800.0 } else { 600.0 });
    if !(timeout_s.is_finite() && timeout_s > 0.0) {
        eprintln!("eepa-validate study: --timeout {timeout_s} must be positive");
        return ExitCode::from(2);
    }
    let invocation = std::iter::once("eepa-validate".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let config = StudyConfig {
        repo,
        decks: args.decks.map(|d| d.canonicalize().unwrap_or(d)),
        scale: args.scale,
        model: args.model,
        engines: args.engines,
        dts: args.dt.0,
        vary: args.vary,
        skins: args.skins,
        wall_moduli: args.wall_e,
        rolling: args.rolling,
        base_vars: args.set,
        vary_dts: args.vary_dt.0,
        fill_dts: args.fill_dt.0,
        twin: !args.no_twin,
        out,
        cores: args.cores.max(1),
        window: args.window.max(1),
        timeout_s,
        tolerance: args.tolerance,
        analyse_only: args.analyse_only,
        resume: args.resume,
        invocation,
    };
    let outcome = match study::execute(config) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("eepa-validate study: {e:#}");
            return ExitCode::from(2);
        }
    };
    match study::write_report(&outcome) {
        Ok(files) => {
            for f in files {
                eprintln!("[eepa-validate study] wrote {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("eepa-validate study: writing the report: {e:#}");
            ExitCode::from(2)
        }
    }
}
