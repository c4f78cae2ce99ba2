//! What a run writes: the screen and log streams (LIGGGHTS' `-screen`, `-log`, `-echo`), thermo
//! lines, computes, dumps.

pub mod ave_time;
/// C printf conversions: eepa-deck's, which also formats the deck's substituted values, so
/// that numbers print one way everywhere (kept under this path for the callers).
pub mod cformat {
    pub use eepa_deck::{format_e, format_g, format_spec};
}
pub mod compute;
pub mod dump;
pub mod print;
pub mod progress;
pub mod thermo;

use std::fs::File;
use std::io::{BufWriter, Write};

/// The screen and the log file. Lines are written whole and flushed at the end of each run
/// and on errors, so an interrupted run leaves complete lines.
pub struct Output {
    pub screen: Option<Box<dyn Write>>,
    pub log: Option<BufWriter<File>>,
    /// `-echo screen|both`: commands are echoed to the screen.
    pub echo_screen: bool,
    /// `-echo log|both` (LIGGGHTS' default: log).
    pub echo_log: bool,
    /// The progress line on stderr (only when stderr is a terminal).
    pub progress: Option<progress::Progress>,
}

impl Default for Output {
    fn default() -> Self {
        Output { screen: Some(Box::new(std::io::stdout())), log: None, echo_screen: false, echo_log: true, progress: None }
    }
}

impl Output {
    /// No screen, no log (tests).
    pub fn silent() -> Self {
        Output { screen: None, log: None, echo_screen: false, echo_log: false, progress: None }
    }

    /// Write `line` and a newline to the screen and the log.
    pub fn line(&mut self, line: &str) {
        self.clear_progress();
        if let Some(s) = self.screen.as_mut() {
            let _ = writeln!(s, "{line}");
        }
        if let Some(l) = self.log.as_mut() {
            let _ = writeln!(l, "{line}");
        }
    }

    /// Echo a deck command as LIGGGHTS does.
    pub fn echo(&mut self, line: &str) {
        if self.echo_screen {
            if let Some(s) = self.screen.as_mut() {
                let _ = writeln!(s, "{line}");
            }
        }
        if self.echo_log {
            if let Some(l) = self.log.as_mut() {
                let _ = writeln!(l, "{line}");
            }
        }
    }

    /// A warning: screen, log and stderr when there is no screen.
    pub fn warning(&mut self, message: &str) {
        self.clear_progress();
        let line = format!("WARNING: {message}");
        if self.screen.is_none() {
            eprintln!("{line}");
        }
        self.line(&line);
    }

    /// Erase the progress line if it is drawn.
    pub fn clear_progress(&mut self) {
        if let Some(p) = self.progress.as_mut() {
            p.clear();
        }
    }

    pub fn flush(&mut self) {
        if let Some(s) = self.screen.as_mut() {
            let _ = s.flush();
        }
        if let Some(l) = self.log.as_mut() {
            let _ = l.flush();
        }
    }

    /// Open (truncate) the log file; `none` closes it.
    pub fn open_log(&mut self, path: &str, append: bool) -> Result<(), String> {
        self.flush();
        if path == "none" {
            self.log = None;
            return Ok(());
        }
        let file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)
            .map_err(|e| format!("cannot open log file '{path}': {e}"))?;
        self.log = Some(BufWriter::new(file));
        Ok(())
    }
}
