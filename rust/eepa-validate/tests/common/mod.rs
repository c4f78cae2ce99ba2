//! What several test files need: the recorded harness run and a folder copy.

use std::path::{Path, PathBuf};

use eepa_validate::engines::Model;
use eepa_validate::pipeline::{Config, NoiseMethod};

/// The recorded CI-scale harness run (`validation/fixtures/ci-edinburgh-harness`).
pub fn fixture() -> PathBuf {
    eepa_validate::compiled_repo().join("validation/fixtures/ci-edinburgh-harness")
}

/// Copies the folder `from` into `to`, recursively.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// The harness configuration the fixture was recorded with (two LIGGGHTS pipelines, two
/// twins), analysing the fixture copied into `out` without running anything.
#[allow(dead_code)] // not every test file that shares this module needs it
pub fn fixture_config(out: &Path) -> Config {
    Config {
        vars: Vec::new(),
        repo: eepa_validate::compiled_repo(),
        decks: None,
        scale: "ci".into(),
        model: Model::Edinburgh,
        engines: vec!["liggghts".parse().unwrap(), "liggghts@7".parse().unwrap()],
        out: out.to_path_buf(),
        np: 1,
        noise: NoiseMethod::Perturb,
        noise_engine: None,
        twins: 2,
        k: 3.0,
        cores: 2,
        window: 10,
        analyse_only: true,
        resume: false,
        keep_restarts: false,
        invocation: "eepa-validate consolidation --analyse-only".into(),
    }
}
