//! How often the instability detector's exact check ran on a deck (step/stability.rs): it
//! runs only when the margin of the last check is used up, so a stable run should need it
//! every few hundred steps or fewer.
//!
//! ```text
//! cargo run --release -p eepa-dem --example detector_schedule -- DECK [NAME VALUE ...]
//! ```
//!
//! Runs DECK in-process from its own folder (screen off, log `log.schedule`), with the
//! `NAME VALUE` pairs as `-var`s, and prints the steps, the exact checks and the steps per
//! check.

use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(deck) = args.first() else {
        eprintln!("usage: detector_schedule DECK [NAME VALUE ...]");
        std::process::exit(2);
    };
    let deck = Path::new(deck).canonicalize().expect("deck not found");
    let mut interpreter = eepa_deck::Interpreter::new();
    for pair in args[1..].chunks(2) {
        let [name, value] = pair else {
            eprintln!("variables come as NAME VALUE pairs");
            std::process::exit(2);
        };
        interpreter.variables_mut().define_from_command_line(name, &[value.clone()]).expect("variable");
    }
    std::env::set_current_dir(deck.parent().unwrap()).unwrap();
    let mut out = eepa_dem::console::Output::default();
    out.screen = None;
    out.open_log("log.schedule", false).expect("log file");
    let mut engine = eepa_dem::Engine::new(out);
    let started = engine.step;
    let result = interpreter.run_file(deck.file_name().unwrap(), &mut engine);
    let steps = engine.step - started;
    let checks = engine.state.stability.checks();
    println!(
        "{}: {steps} steps, {checks} exact checks, {:.0} steps per check{}",
        deck.display(),
        steps as f64 / checks.max(1) as f64,
        match result {
            Ok(_) => String::new(),
            Err(e) => format!(" (the deck stopped: {e})"),
        }
    );
}
