//! What several test files need: the recorded harness run and a folder copy.

use std::path::{Path, PathBuf};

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
