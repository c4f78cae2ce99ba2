//! `eepa-validate consolidation [--scale ci|paper] [--engines liggghts,dem] ...`
//!
//! Exit status: 0 when the engines agree within K noise floors, 1 when they do not (or nothing
//! could be compared), 2 when the test could not be run.
//!
//! `eepa-validate eepa-dem ARGS` (not in the help) is the mini-solver itself, `eepa-dem ARGS`
//! with its own exit status: the harness runs the `dem` engine through it (engines.rs).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod study_cli;

use eepa_validate::engines::{EngineKind, Model, BUILT_IN_DEM};
use eepa_validate::pipeline::{execute, Config, EngineSpec, NoiseMethod};
use eepa_validate::{compare, find_repo, report};

#[derive(Parser)]
#[command(
    name = "eepa-validate",
    version,
    about = "Cross-engine validation of the eepa contact law on the paper's uniaxial test"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fill once, then consolidation and four unconfined compressions in each engine and in the
    /// noise-floor twins; compare, plot and summarise.
    Consolidation(Args),
    /// Speed against error: the consolidation test over a sweep of time steps and of the
    /// settings that trade accuracy for speed, in each engine.
    Study(study_cli::StudyArgs),
}

#[derive(clap::Args)]
struct Args {
    /// Deck scale: scale-<SCALE>.in (ci or paper).
    #[arg(long, default_value = "ci")]
    scale: String,
    /// Engines, the first the reference: liggghts, dem, or NAME@SEED (that engine from the
    /// packing perturbed with SEED: a stand-in second engine).
    #[arg(long, value_delimiter = ',', default_value = "liggghts,dem")]
    engines: Vec<EngineSpec>,
    /// Contact model of the decks (materials-<MODEL>.in).
    #[arg(long, value_enum, default_value = "eepa")]
    model: Model,
    /// Report folder [default: validation/results/<SCALE>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// MPI ranks of the LIGGGHTS runs.
    #[arg(long, default_value_t = 1)]
    np: usize,
    /// Noise floor: perturb (a packing moved by 1e-12 m) or np2 (LIGGGHTS -np 1 against -np 2).
    #[arg(long, value_enum, default_value = "perturb")]
    noise: NoiseMethod,
    /// Engine whose noise floor is measured [default: the reference].
    #[arg(long, value_enum)]
    noise_engine: Option<EngineKind>,
    /// Perturbed twins for the noise floor.
    #[arg(long, default_value_t = 2)]
    twins: usize,
    /// Pass factor: cross-engine difference at most K noise floors.
    #[arg(long, default_value_t = compare::DEFAULT_K)]
    k: f64,
    /// Cores to keep busy (runs at once, counting MPI ranks).
    #[arg(long, default_value_t = 2)]
    cores: usize,
    /// Smoothing window for sigma_c and curve differences, recorded points.
    #[arg(long, default_value_t = 10)]
    window: usize,
    /// Do not run anything: analyse the runs already in <OUT>/runs.
    #[arg(long)]
    analyse_only: bool,
    /// Reuse every stage already done in <OUT>/runs (its run.json, or for runs made before
    /// that record its complete log and outputs) and run only what is missing: resumes an
    /// interrupted run, or adds engines or twins to runs made earlier.
    #[arg(long, conflicts_with = "analyse_only")]
    resume: bool,
    /// Keep the saved states (*.restart) of the runs.
    #[arg(long)]
    keep_restarts: bool,
    /// A deck variable for every stage of every run (the fill included), NAME=VALUE,
    /// repeatable: e.g. `--set rolling=edem/implicit` runs the test with the implicit rolling
    /// friction.
    #[arg(long = "set", value_parser = eepa_validate::parse_deck_var)]
    set: Vec<(String, String)>,
    /// Project root [default: found from the current folder].
    #[arg(long)]
    repo: Option<PathBuf>,
    /// Folder of the decks [default: <REPO>/inputs/consolidation].
    #[arg(long)]
    decks: Option<PathBuf>,
}

fn main() -> ExitCode {
    // The mini-solver reads LIGGGHTS' command line (`-in`, `-var`), which clap must not see.
    if std::env::args_os().nth(1).is_some_and(|a| a == BUILT_IN_DEM) {
        return eepa_dem::cli::main(std::env::args().skip(2).collect());
    }
    let cli = Cli::parse();
    let args = match cli.command {
        Command::Consolidation(args) => args,
        Command::Study(args) => return study_cli::main(args),
    };
    let repo = match args.repo {
        Some(r) => r,
        None => find_repo(&std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."))),
    };
    let repo = repo.canonicalize().unwrap_or(repo);
    let out = args
        .out
        .unwrap_or_else(|| repo.join("validation").join("results").join(&args.scale));
    let out = if out.is_absolute() {
        out
    } else {
        std::env::current_dir().map(|d| d.join(&out)).unwrap_or(out)
    };
    let invocation = std::iter::once("eepa-validate".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let decks = args.decks.map(|d| d.canonicalize().unwrap_or(d));
    let config = Config {
        repo,
        decks,
        scale: args.scale,
        model: args.model,
        engines: args.engines,
        out,
        np: args.np.max(1),
        noise: args.noise,
        noise_engine: args.noise_engine,
        twins: args.twins,
        k: args.k,
        cores: args.cores.max(1),
        window: args.window.max(1),
        analyse_only: args.analyse_only,
        resume: args.resume,
        keep_restarts: args.keep_restarts,
        vars: args.set,
        invocation,
    };
    let outcome = match execute(config) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("eepa-validate: {e:#}");
            return ExitCode::from(2);
        }
    };
    match report::write_report(&outcome) {
        Ok(files) => eprintln!("[eepa-validate] report: {}", files.summary.display()),
        Err(e) => {
            eprintln!("eepa-validate: writing the report: {e:#}");
            return ExitCode::from(2);
        }
    }
    // One engine alone (the main job: the test in the mini-solver) has nothing to compare:
    // report its numbers against the paper and succeed.
    let compared = outcome.verdicts.iter().any(|v| !v.ratio.is_empty());
    if !compared {
        for p in &outcome.problems {
            eprintln!("[eepa-validate] note: {p}");
        }
        eprintln!("[eepa-validate] one engine: no cross-engine comparison (see summary.md for the results against the paper)");
        return ExitCode::SUCCESS;
    }
    for v in &outcome.verdicts {
        let ratios: Vec<String> = v
            .ratio
            .iter()
            .map(|r| r.map(|r| format!("{r:.2}")).unwrap_or("–".into()))
            .collect();
        eprintln!(
            "[eepa-validate] {}: floor {}, cross/floor {} → {}",
            v.family,
            v.floor
                .map(|f| format!("{:.2} %", 100.0 * f))
                .unwrap_or("–".into()),
            ratios.join(", "),
            if v.pass { "pass" } else { "FAIL" }
        );
    }
    for p in &outcome.problems {
        eprintln!("[eepa-validate] note: {p}");
    }
    if outcome.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
