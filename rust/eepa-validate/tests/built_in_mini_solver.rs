//! `eepa-validate eepa-dem ARGS` is the mini-solver's own command line: its exit statuses
//! (0 done, 1 deck error, 2 bad command line), its one error line, its log, and SIGTERM ending
//! the run at the end of a step with 128 + 15.

use std::path::Path;
use std::process::{Command, Output};

const HEAD: &str = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
communicate single vel yes\nunits si\nregion domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\n\
create_box 1 domain\nneighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n";

fn mini_solver(dir: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_eepa-validate"));
    cmd.arg("eepa-dem").args(args).current_dir(dir);
    cmd
}

fn run(dir: &Path, args: &[&str]) -> Output {
    mini_solver(dir, args).output().unwrap()
}

#[test]
fn deck_errors_exit_1_with_one_line_and_bad_command_lines_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.bad"), format!("{HEAD}fix_modify x y\n")).unwrap();
    let bad = run(dir.path(), &["-in", "in.bad", "-log", "none"]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("ERROR: in.bad:12: fix_modify:"), "{stderr}");

    let no_file = run(dir.path(), &["-in", "in.bad", "-energy"]);
    assert_eq!(no_file.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&no_file.stderr).contains("'-energy' needs a file name"));
    let no_deck = run(dir.path(), &["-log", "none"]);
    assert_eq!(no_deck.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&no_deck.stderr).contains("no deck given"));
}

#[test]
fn a_deck_runs_and_writes_its_log() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.ok"), format!("{HEAD}print \"built in\"\n")).unwrap();
    let ok = run(dir.path(), &["-in", "in.ok", "-log", "log.ok"]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let log = std::fs::read_to_string(dir.path().join("log.ok")).unwrap();
    assert!(log.contains("built in"), "{log}");
}

/// A child that is killed when the test ends early (a failed assertion must not leave a run
/// of two billion steps behind).
struct Running(std::process::Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn sigterm_stops_at_the_end_of_a_step_with_128_plus_15() {
    use std::io::{BufRead, Read};
    let dir = tempfile::tempdir().unwrap();
    // An empty box stepped two billion times: far longer than the test waits.
    let deck = format!("{HEAD}fix integr all nve/sphere\nrun 2000000000\n");
    std::fs::write(dir.path().join("in.long"), deck).unwrap();
    let mut run = Running(
        mini_solver(dir.path(), &["-in", "in.long", "-log", "none"])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap(),
    );
    // The run's thermo header on the screen: the handlers are installed and it steps.
    let mut screen = std::io::BufReader::new(run.0.stdout.take().unwrap());
    let mut line = String::new();
    while !line.contains("Step") {
        line.clear();
        assert!(screen.read_line(&mut line).unwrap() > 0, "the run ended before it stepped");
    }
    // SIGTERM as the harness's runner sends it at a time limit.
    let kill = Command::new("kill").args(["-TERM", &run.0.id().to_string()]).status().unwrap();
    assert!(kill.success());
    std::io::copy(&mut screen, &mut std::io::sink()).unwrap();
    let status = run.0.wait().unwrap();
    let mut stderr = String::new();
    run.0.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    assert_eq!(status.code(), Some(128 + 15), "{stderr}");
    assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
}
