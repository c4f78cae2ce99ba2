//! LIGGGHTS' own tutorial decks (LIGGGHTS-PUBLIC 3.8's `examples/LIGGGHTS/Tutorials_public`,
//! shipped by Debian's `liggghts-doc`), unedited, in eepa-dem: those it supports run to their
//! end (every `run` finishes, the last thermo row is the deck's last step); those it does not
//! support yet stop at their first unsupported line, naming file, line and what is missing.
//! validation/liggghts-decks.md compares the runs with LIGGGHTS'. Fails with the install
//! command when the tutorials are missing.

use std::path::Path;

const TUTORIALS: &str = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public";

/// A copy of tutorial `folder` (its deck, meshes and an empty `post/`) in a temporary directory.
fn tutorial(folder: &str) -> tempfile::TempDir {
    let source = Path::new(TUTORIALS).join(folder);
    assert!(
        source.is_dir(),
        "LIGGGHTS' tutorials are not at {TUTORIALS}: install them with scripts/install-deps (Debian's liggghts-doc)"
    );
    fn copy(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for entry in std::fs::read_dir(from).unwrap() {
            let entry = entry.unwrap();
            let target = to.join(entry.file_name());
            if entry.file_type().unwrap().is_dir() {
                copy(&entry.path(), &target);
            } else {
                std::fs::copy(entry.path(), target).unwrap();
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    copy(&source, dir.path());
    std::fs::create_dir_all(dir.path().join("post")).unwrap();
    dir
}

fn eepa_dem(dir: &Path, deck: &str) -> std::process::Output {
    assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .current_dir(dir)
        .args(["-in", deck, "-log", "log.dem", "-screen", "none"])
        .output()
        .unwrap()
}

/// Runs `folder/deck` and checks it ended: every `run` line gave a loop time, and the last
/// thermo row is at `last_step`.
fn runs_to_its_end(folder: &str, deck: &str, last_step: u64) {
    let dir = tutorial(folder);
    let out = eepa_dem(dir.path(), deck);
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap_or_default();
    assert!(out.status.success(), "{folder}/{deck} failed: {}\n{}", String::from_utf8_lossy(&out.stderr), &log[log.len().saturating_sub(2000)..]);
    let text = std::fs::read_to_string(dir.path().join(deck)).unwrap();
    let runs = text.lines().filter(|l| l.split_whitespace().next() == Some("run")).count();
    assert_eq!(log.matches("Loop time of").count(), runs, "{folder}/{deck}: not every run finished");
    let last = log
        .lines()
        .filter_map(|l| l.split_whitespace().next().and_then(|w| w.parse::<u64>().ok()).filter(|_| l.split_whitespace().count() >= 4))
        .last();
    assert_eq!(last, Some(last_step), "{folder}/{deck}: the last thermo row");
    let dumps = std::fs::read_dir(dir.path().join("post")).unwrap().count();
    assert!(dumps > 10, "{folder}/{deck}: {dumps} dump files in post/");
}

#[test]
fn cohesion_runs_to_its_end() {
    runs_to_its_end("cohesion", "in.cohesion", 50000);
}

#[test]
fn no_cohesion_runs_to_its_end() {
    runs_to_its_end("cohesion", "in.noCohesion", 50000);
}

#[test]
fn hysteresis_runs_to_its_end() {
    runs_to_its_end("hysteresis", "in.hysteresis", 50000);
}

#[test]
fn no_hysteresis_runs_to_its_end() {
    runs_to_its_end("hysteresis", "in.noHysteresis", 50000);
}

#[test]
fn new_models_runs_to_its_end() {
    runs_to_its_end("contactModels", "in.newModels", 50000);
}

/// The decks eepa-dem does not run yet, each with the line it stops at and what it says.
#[test]
fn decks_not_supported_yet_stop_at_their_first_unsupported_line() {
    for (folder, deck, at, what) in [
        ("packing", "in.packing", "in.packing:82: variable:", "variable style 'atom' is not supported"),
        ("insert_stream", "in.insert_stream", "in.insert_stream:43: fix:", "fix style 'insert/stream' is not supported"),
        // It reads the LIGGGHTS restart file in.insert_stream writes.
        ("insert_stream", "in.insert_stream_reset_timestep", "in.insert_stream_reset_timestep:13: read_restart:", "Cannot open restart file post/liggghts.restart"),
        ("meshGran", "in.meshGran", "in.meshGran:34: fix:", "fix mesh/surface keyword 'rotate' is not supported"),
        ("movingMeshGran", "in.movingMeshGran", "in.movingMeshGran:42: fix:", "fix mesh/surface keyword 'rotate' is not supported"),
        ("chute_wear", "in.chute_wear", "in.chute_wear:36: fix:", "fix mesh/surface/stress keyword 'wear' is not supported"),
        ("conveyor", "in.conveyor", "in.conveyor:33: fix:", "fix mesh/surface keyword 'surface_vel' is not supported"),
    ] {
        let dir = tutorial(folder);
        let out = eepa_dem(dir.path(), deck);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{folder}/{deck}: {err}");
        let line = err.lines().find(|l| l.starts_with("ERROR:")).unwrap_or_else(|| panic!("{folder}/{deck}: no error line in {err}"));
        assert!(line.contains(at) && line.contains(what), "{folder}/{deck}: '{line}' lacks '{at}' ... '{what}'");
    }
}
