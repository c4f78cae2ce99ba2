//! eepa-validate: the paper's uniaxial consolidation test (`inputs/consolidation/`) run in both
//! engines from one packing, the noise floor of an engine against itself, the cross-engine
//! difference in units of that floor, and a report (curves as CSV, PNG plots, summary.md).
//!
//! The modules follow the data flow: `engines` and `runner` run the decks (`process`: the
//! child's CPU time and a polite stop), `records` and `packing` read what they wrote, `curves`
//! and `analysis` turn records into the test's quantities, `compare` measures the floor and the
//! differences, `paper` holds the paper's numbers, `report` and `plot` write the report;
//! `pipeline` strings it all together; `study` sweeps it over time steps and settings (speed
//! against error).

pub mod analysis;
pub mod compare;
pub mod curves;
pub mod engines;
pub mod packing;
pub mod paper;
pub mod pipeline;
pub mod plot;
pub mod process;
pub mod records;
pub mod report;
pub mod resume;
pub mod runner;
pub mod scale;
pub mod study;

use std::path::{Path, PathBuf};

/// The project root: the first folder at or above `start` that holds `inputs/consolidation`
/// and a `Cargo.toml`; else the root this crate was compiled in.
pub fn find_repo(start: &Path) -> PathBuf {
    let mut dir = Some(start);
    while let Some(d) = dir {
        if d.join("inputs").join("consolidation").is_dir() && d.join("Cargo.toml").is_file() {
            return d.to_path_buf();
        }
        dir = d.parent();
    }
    compiled_repo()
}

/// The project root this crate was compiled in (`rust/eepa-validate/../..`).
pub fn compiled_repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("..")
        .canonicalize()
        .unwrap_or_else(|_| Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(".."))
}

/// A deck variable given on the command line as NAME=VALUE (`--set`): LIGGGHTS' `-var NAME
/// VALUE` for every stage a command runs.
pub fn parse_deck_var(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') => {
            Ok((name.to_string(), value.to_string()))
        }
        _ => Err(format!("{text:?}: expected NAME=VALUE with a deck variable name (letters, digits, _)")),
    }
}

