//! README's main command, run as a newcomer runs it: in a fresh copy of the working tree (the
//! files `git ls-files` lists, so a source file that was never added to git fails this test)
//! with an empty target folder, so the child cargo builds everything it runs from scratch.
//! Only `--scale paper` becomes `--scale ci`. Several minutes: the build dominates.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The README section whose first shell block is the main job.
const NEWCOMER_SECTION: &str = "## Two commands for a newcomer";

/// README's main command: the first line of the first ```sh block of the newcomer section.
fn readme_main_command(readme: &str) -> String {
    let section = readme
        .split_once(NEWCOMER_SECTION)
        .unwrap_or_else(|| panic!("README.md has no section {NEWCOMER_SECTION:?}"))
        .1;
    let block = section
        .split_once("```sh\n")
        .unwrap_or_else(|| panic!("README.md's {NEWCOMER_SECTION:?} has no ```sh block"))
        .1;
    block.lines().next().unwrap_or_default().trim().to_owned()
}

/// The files of the working tree that git tracks, relative to `repo`.
fn tracked_files(repo: &Path) -> Vec<PathBuf> {
    let listed = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(repo)
        .output()
        .unwrap_or_else(|e| panic!("git ls-files in {}: {e}", repo.display()));
    assert!(
        listed.status.success(),
        "git ls-files in {}: {}",
        repo.display(),
        String::from_utf8_lossy(&listed.stderr)
    );
    listed
        .stdout
        .split(|&b| b == 0)
        .filter(|name| !name.is_empty())
        .map(|name| PathBuf::from(String::from_utf8_lossy(name).into_owned()))
        .collect()
}

/// Copies the tracked files of `repo` into `to`, as a clone of the working tree would hold
/// them: symbolic links stay links, files deleted from the working tree are left out.
fn copy_tracked(repo: &Path, to: &Path) -> usize {
    let mut copied = 0;
    for relative in tracked_files(repo) {
        let from = repo.join(&relative);
        let dest = to.join(&relative);
        let Ok(meta) = std::fs::symlink_metadata(&from) else { continue };
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        if meta.file_type().is_symlink() {
            std::os::unix::fs::symlink(std::fs::read_link(&from).unwrap(), &dest).unwrap();
        } else if meta.is_file() {
            std::fs::copy(&from, &dest)
                .unwrap_or_else(|e| panic!("copying {}: {e}", from.display()));
        } else {
            continue;
        }
        copied += 1;
    }
    copied
}

/// What this test's own cargo set that would steer the child's build: where the target folder
/// is, and the variables of the test process itself (`CARGO_PKG_*`, `CARGO_BIN_EXE_*`, ...).
/// `CARGO_HOME` stays: it is the user's registry cache, which a newcomer's cargo also uses.
/// `EEPA_*` overrides go too: a newcomer has none, and `EEPA_DEM` would run another solver.
fn steers_the_child(name: &str) -> bool {
    (name.starts_with("CARGO") && name != "CARGO_HOME")
        || name.starts_with("EEPA_")
        || name == "OUT_DIR"
}

/// The rows `| L kPa | value | ...` of the first table after `heading`: (L, value).
fn first_column(summary: &str, heading: &str) -> Vec<(String, Option<f64>)> {
    let section = summary.split_once(heading).map(|s| s.1).unwrap_or_default();
    section
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            // The consolidation levels only (the bulk density table also has the initial state).
            let level = cells.get(1)?.strip_suffix(" kPa")?;
            level.parse::<u32>().ok()?;
            Some((level.to_owned(), cells.get(2).and_then(|c| c.parse().ok())))
        })
        .collect()
}

#[test]
fn readme_main_command_builds_and_writes_the_report_from_a_fresh_clone() {
    let repo = eepa_validate::compiled_repo();
    let readme = std::fs::read_to_string(repo.join("README.md")).unwrap();
    let paper = readme_main_command(&readme);
    assert_eq!(paper.matches("--scale paper").count(), 1, "README's main command: {paper}");
    let command = paper.replace("--scale paper", "--scale ci");

    let clone = tempfile::tempdir().unwrap();
    let copied = copy_tracked(&repo, clone.path());
    assert!(copied > 0, "git ls-files listed nothing in {}", repo.display());
    assert!(!clone.path().join("target").exists(), "a tracked target folder");
    // The report's default folder: anything there now was not written by this run.
    let report = clone.path().join("validation").join("results").join("ci");
    let _ = std::fs::remove_dir_all(&report);

    let mut shell = Command::new("sh");
    shell.arg("-c").arg(&command).current_dir(clone.path());
    for (name, _) in std::env::vars_os() {
        if steers_the_child(&name.to_string_lossy()) {
            shell.env_remove(&name);
        }
    }
    let run = shell.output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    let tail: Vec<&str> = stderr.lines().rev().take(40).collect();
    let tail = tail.into_iter().rev().collect::<Vec<_>>().join("\n");
    assert!(run.status.success(), "`{command}` exited {:?}:\n{tail}", run.status.code());
    assert!(
        clone.path().join("target").join("release").join("eepa-validate").is_file(),
        "the child did not build into the copy's own target folder:\n{tail}"
    );

    let summary_path = report.join("summary.md");
    let summary = std::fs::read_to_string(&summary_path)
        .unwrap_or_else(|e| panic!("{}: {e}\n{tail}", summary_path.display()));
    assert!(summary.starts_with("# Uniaxial consolidation test: ci scale"), "{summary}");
    let sigma_c = first_column(&summary, "## Unconfined yield strength");
    let density = first_column(&summary, "## Bulk density");
    for (what, rows) in [("sigma_c", &sigma_c), ("bulk density", &density)] {
        let levels: Vec<&str> = rows.iter().map(|(l, _)| l.as_str()).collect();
        assert_eq!(levels, ["20", "40", "60", "80"], "{what} rows:\n{summary}");
        assert!(
            rows.iter().all(|(_, v)| v.is_some_and(|v| v > 0.0)),
            "{what} of the mini-solver missing:\n{summary}"
        );
    }
    // What ran: the mini-solver built into eepa-validate, every stage through it.
    assert_eq!(summary.matches("eepa-validate eepa-dem -in ").count(), 6, "{summary}");
    assert!(report.join("quantities.csv").is_file());
}
