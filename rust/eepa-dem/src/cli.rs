//! The mini-solver's command line: `eepa-dem -in DECK [-var NAME VALUE ...] [-log FILE|none]
//! [-screen FILE|none] [-echo STYLE] [-energy FILE] [-threads N] [-unstable error|warn]` runs
//! a LIGGGHTS deck (`-energy`: the energy ledger, `step::energy`; `-threads`: the number of
//! threads, by default rayon's: `RAYON_NUM_THREADS`, else one per core; `-unstable warn`: the
//! stability detector warns once per run and the run carries on, as LIGGGHTS would). Exit status 0 on success, 1 on a deck error (one line on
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

/// eepa-dem's own options; the rest of the command line is LIGGGHTS'.
#[derive(Debug, Default, PartialEq)]
struct OwnOptions {
    /// `-energy FILE`.
    energy: Option<String>,
    /// `-threads N`.
    threads: Option<usize>,
    /// `-unstable warn`: an unstable run is a warning, not an error.
    unstable_warn: bool,
}

/// Take eepa-dem's own options out of the arguments.
fn own_options(args: Vec<String>) -> Result<(Vec<String>, OwnOptions), String> {
    let mut rest = Vec::with_capacity(args.len());
    let mut own = OwnOptions::default();
    let mut words = args.into_iter();
    while let Some(word) = words.next() {
        match word.as_str() {
            "-energy" => own.energy = Some(words.next().ok_or("ERROR: command line: '-energy' needs a file name")?),
            "-threads" => {
                let n = words.next().ok_or("ERROR: command line: '-threads' needs a number of threads")?;
                match n.parse::<usize>() {
                    Ok(n) if n >= 1 => own.threads = Some(n),
                    _ => return Err(format!("ERROR: command line: '-threads {n}': the number of threads is a whole number, at least 1")),
                }
            }
            "-unstable" => {
                own.unstable_warn = match words.next().as_deref() {
                    Some("error") => false,
                    Some("warn") => true,
                    other => return Err(format!("ERROR: command line: '-unstable' needs 'error' or 'warn', got {other:?}")),
                }
            }
            _ => rest.push(word),
        }
    }
    Ok((rest, own))
}

/// Runs the command line `args` (without the program's name) and returns the exit status.
pub fn main(args: Vec<String>) -> ExitCode {
    let (args, own) = match own_options(args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    // The whole run happens on a worker of rayon's pool: a parallel pair loop then starts its
    // first block on this thread at once and wakes only the other workers. Called from outside
    // the pool, every step's pair loop would hand all its work over and wait for it.
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = own.threads {
        pool = pool.num_threads(n);
    }
    match pool.build() {
        Ok(pool) => pool.install(|| run_command_line(args, own.energy, own.unstable_warn)),
        Err(e) => {
            eprintln!("ERROR: command line: cannot start the threads: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_command_line(args: Vec<String>, energy: Option<String>, unstable_warn: bool) -> ExitCode {
    let cli = match CommandLine::parse(args) {
        Ok(cli) => cli,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if cli.help {
        println!("usage: eepa-dem -in DECK [-var NAME VALUE ...] [-log FILE|none] [-screen FILE|none] [-echo none|screen|log|both] [-energy FILE] [-threads N] [-unstable error|warn]");
        println!("  -energy FILE  energy bookkeeping: a CSV row every thermo step (kinetic, stored, dissipated, work in, residual)");
        println!("  -threads N    run on N threads (default: RAYON_NUM_THREADS if set, else one per core); results are the same bits for any N");
        println!("  -unstable warn  a run the stability detector finds unstable (an overlap or a step's travel beyond its limits) carries on after one warning, as LIGGGHTS would; default: error");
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
    let threads = rayon::current_num_threads();
    out.line(&format!("eepa-dem {} (LIGGGHTS 3.8 decks), {threads} thread{}", env!("CARGO_PKG_VERSION"), if threads == 1 { "" } else { "s" }));
    let mut engine = Engine::new(out);
    engine.state.unstable_warn = unstable_warn;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn own_options_are_taken_out_and_checked() {
        let (rest, own) = own_options(words("-in deck -threads 3 -energy e.csv -var a 1")).unwrap();
        assert!(!own.unstable_warn);
        assert!(own_options(words("-unstable warn")).unwrap().1.unstable_warn);
        assert!(own_options(words("-unstable maybe")).unwrap_err().contains("'error' or 'warn'"));
        assert_eq!(rest, words("-in deck -var a 1"));
        assert_eq!(own, OwnOptions { energy: Some("e.csv".into()), threads: Some(3), unstable_warn: false });
        for bad in ["-threads 0", "-threads two", "-threads -1", "-threads 1.5"] {
            let e = own_options(words(bad)).unwrap_err();
            assert!(e.contains("'-threads") && e.contains("at least 1"), "{e}");
        }
        assert!(own_options(words("-in deck -threads")).unwrap_err().contains("needs a number"));
    }
}
