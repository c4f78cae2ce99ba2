//! The mini-solver's command line: `eepa-dem -in DECK [-var NAME VALUE ...] [-log FILE|none]
//! [-screen FILE|none] [-echo STYLE] [-energy FILE]` runs a LIGGGHTS deck (`-energy`: the
//! energy ledger, `step::energy`). Exit status 0 on success, 1 on a deck error (one line on
//! stderr naming file, line, command and reason), 2 on a bad command line, 128 + N when signal
//! N (SIGINT, SIGTERM) stopped it at the end of a step.
//!
//! A library function rather than the body of `main`, so that another program can be the
//! mini-solver without a second binary: `eepa-validate eepa-dem ARGS` runs exactly this.

use std::fs::File;
use std::io::{BufWriter, IsTerminal};
use std::process::ExitCode;

use eepa_deck::{CommandLine, Interpreter, OutputTarget};

use crate::console::Output;
use crate::Engine;

/// Take eepa-dem's own `-energy FILE` out of the arguments (the rest are LIGGGHTS').
fn energy_option(args: Vec<String>) -> Result<(Vec<String>, Option<String>), String> {
    let mut rest = Vec::with_capacity(args.len());
    let mut energy = None;
    let mut words = args.into_iter();
    while let Some(word) = words.next() {
        if word == "-energy" {
            let path = words.next().ok_or("ERROR: command line: '-energy' needs a file name")?;
            energy = Some(path);
        } else {
            rest.push(word);
        }
    }
    Ok((rest, energy))
}

/// Runs the command line `args` (without the program's name) and returns the exit status.
pub fn main(args: Vec<String>) -> ExitCode {
    // The whole run happens on a worker of rayon's pool: a parallel pair loop then starts its
    // first block on this thread at once and wakes only the other workers. Called from outside
    // the pool, every step's pair loop would hand all its work over and wait for it.
    match rayon::ThreadPoolBuilder::new().build() {
        Ok(pool) => pool.install(|| run_command_line(args)),
        Err(_) => run_command_line(args),
    }
}

fn run_command_line(args: Vec<String>) -> ExitCode {
    let (args, energy) = match energy_option(args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let cli = match CommandLine::parse(args) {
        Ok(cli) => cli,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if cli.help {
        println!("usage: eepa-dem -in DECK [-var NAME VALUE ...] [-log FILE|none] [-screen FILE|none] [-echo none|screen|log|both] [-energy FILE]");
        println!("  -energy FILE  energy bookkeeping: a CSV row every thermo step (kinetic, stored, dissipated, work in, residual)");
        return ExitCode::SUCCESS;
    }
    let mut out = Output::default();
    match &cli.screen {
        Some(OutputTarget::Disabled) => out.screen = None,
        Some(OutputTarget::File(path)) => match File::create(path) {
            Ok(f) => out.screen = Some(Box::new(BufWriter::new(f))),
            Err(e) => {
                eprintln!("ERROR: command line: cannot open screen file {}: {e}", path.display());
                return ExitCode::from(2);
            }
        },
        None => {}
    }
    let log_path = match &cli.log {
        Some(OutputTarget::Disabled) => None,
        Some(OutputTarget::File(path)) => Some(path.display().to_string()),
        None => Some("log.liggghts".to_string()),
    };
    if let Some(path) = log_path {
        if let Err(e) = out.open_log(&path, false) {
            eprintln!("ERROR: command line: {e}");
            return ExitCode::from(2);
        }
    }
    if std::io::stderr().is_terminal() {
        out.progress = Some(crate::console::progress::Progress::default());
    }
    crate::signal::install();
    let mut engine = Engine::new(out);
    if let Some(path) = energy {
        match crate::step::energy::Ledger::create(&path) {
            Ok(ledger) => engine.state.energy = Some(Box::new(ledger)),
            Err(e) => {
                eprintln!("ERROR: command line: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let mut interpreter = Interpreter::new();
    if let Err(e) = cli.configure(&mut interpreter) {
        eprintln!("{e}");
        return ExitCode::from(2);
    }
    let Some(input) = cli.input.clone() else {
        eprintln!("ERROR: command line: no deck given (use -in FILE)");
        return ExitCode::from(2);
    };
    let result = interpreter.run_file(&input, &mut engine);
    engine.out.clear_progress();
    engine.out.flush();
    match result {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            let line = e.to_string();
            engine.out.line(&line);
            engine.out.flush();
            eprintln!("{line}");
            // A stop by signal exits as a shell reports it: 128 + the signal number.
            match crate::signal::received() {
                0 => ExitCode::from(1),
                s => ExitCode::from((128 + s) as u8),
            }
        }
    }
}
