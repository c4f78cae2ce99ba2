//! Running engines. [`run_engine`] is the one place that starts an engine: in its run's folder
//! (its screen output in `screen.txt`, its stderr in `stderr.txt`), timed (wall time and the
//! process's own CPU time), within optional [`Limits`]. The consolidation's deck jobs run
//! through it, each leaving its completion record (`run.json`) when it succeeds, at most
//! `cores` cores busy at once (a LIGGGHTS run under `mpirun -np N` takes N of them); so do
//! the study's stages (`study::run`).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::engines::{shell_line, Engine};
use crate::{process, records};

/// The completion record a successful job leaves in its folder.
pub const RECORD_FILE: &str = "run.json";
/// How often a running engine is looked at.
const POLL: Duration = Duration::from_millis(100);
/// How often a log is read for lost spheres (it can be long: only its end is read).
const LOOK_EVERY: Duration = Duration::from_secs(5);
/// The end of a log read for lost spheres, bytes.
const LOOK_BYTES: u64 = 16384;
/// After SIGTERM, how long an engine has to stop before SIGKILL.
const KILL_AFTER: Duration = Duration::from_secs(20);

/// When to stop a run before it ends by itself (none: let it run to its end).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Limits {
    /// Wall time after which the run is stopped.
    pub timeout: Option<Duration>,
    /// Stop the run once its log's thermo output shows fewer spheres than this: a blown-up
    /// packing leaves the box (the decks ignore lost spheres) and never reaches its next level.
    pub min_spheres: Option<usize>,
}

/// How a run of an engine ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// The command, as one shell line.
    pub command: String,
    pub wall_s: f64,
    /// User + system CPU time of the engine's process, s.
    pub cpu_s: f64,
    /// `0`, an exit code, `signal N`, `timeout after T s`, `stopped by the study: ...`,
    /// `could not start: ...`.
    pub exit: String,
}

impl Finished {
    pub fn ok(&self) -> bool {
        self.exit == "0"
    }
}

/// One deck run.
#[derive(Debug, Clone)]
pub struct Job {
    /// Pipeline label (`liggghts`, `dem`, `liggghts-twin1`, `fill`).
    pub pipeline: String,
    /// Stage (`fill`, `consolidate`, `unconfined 40 kPa`).
    pub stage: String,
    pub engine: Engine,
    /// MPI ranks (LIGGGHTS) or threads (mini-solver).
    pub np: usize,
    pub deck: String,
    pub vars: Vec<(String, String)>,
    /// The run's folder: its `-var out`, its log, its screen output.
    pub dir: PathBuf,
    pub log_name: String,
}

impl Job {
    pub fn cores(&self) -> usize {
        self.np.max(1)
    }
}

/// What a run did, as recorded in runs.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub pipeline: String,
    pub stage: String,
    pub engine: String,
    pub np: usize,
    pub wall_s: f64,
    pub exit: String,
    pub command: String,
    /// Reused from an earlier harness run (`--resume`) rather than run by this one.
    #[serde(default)]
    pub reused: bool,
}

impl RunRecord {
    pub fn ok(&self) -> bool {
        self.exit == "0"
    }
}

/// Prints one line per stage on stderr.
pub fn progress(line: &str) {
    eprintln!("[eepa-validate] {line}");
}

fn tail(path: &Path, lines: usize) -> String {
    let text = records::read_log(path);
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// Runs one job to its end; a successful run leaves its record in its folder (`run.json`), by
/// which `--resume` knows it finished.
pub fn run_job(job: &Job, decks: &Path) -> RunRecord {
    let cmd = engine_command(job, decks);
    let prepared = std::fs::create_dir_all(&job.dir).map_err(anyhow::Error::from).and_then(|_| clear_record(&job.dir));
    let finished = match prepared {
        Ok(()) => run_engine(cmd, &job.dir, &job.dir.join(&job.log_name), Limits::default()),
        Err(e) => Finished {
            command: shell_line(&cmd),
            wall_s: 0.0,
            cpu_s: 0.0,
            exit: format!("could not start: {e:#}"),
        },
    };
    let record = RunRecord {
        pipeline: job.pipeline.clone(),
        stage: job.stage.clone(),
        engine: job.engine.description.clone(),
        np: job.np,
        wall_s: finished.wall_s,
        exit: finished.exit,
        command: finished.command,
        reused: false,
    };
    if record.ok() {
        if let Err(e) = write_record(&job.dir, &record) {
            progress(&format!("{}: {e:#}", job.dir.display()));
        }
    }
    record
}

fn engine_command(job: &Job, decks: &Path) -> Command {
    let log = job.dir.join(&job.log_name);
    let threads = job.np;
    job.engine
        .command(decks, &job.deck, &job.vars, &log, job.np, threads)
}

/// The record of a job that finished in an earlier harness run and left no record of its own
/// (no wall time known).
pub fn unrecorded(job: &Job, decks: &Path) -> RunRecord {
    RunRecord {
        pipeline: job.pipeline.clone(),
        stage: job.stage.clone(),
        engine: job.engine.description.clone(),
        np: job.np,
        wall_s: f64::NAN,
        exit: "0".into(),
        command: shell_line(&engine_command(job, decks)),
        reused: true,
    }
}

/// Writes `record` as `dir/run.json`.
pub fn write_record(dir: &Path, record: &RunRecord) -> Result<()> {
    let path = dir.join(RECORD_FILE);
    let text = serde_json::to_string_pretty(record)?;
    std::fs::write(&path, text + "\n").with_context(|| format!("writing {}", path.display()))
}

/// The completion record in `dir`, if there is one of a successful run.
pub fn read_record(dir: &Path) -> Option<RunRecord> {
    let text = std::fs::read_to_string(dir.join(RECORD_FILE)).ok()?;
    serde_json::from_str::<RunRecord>(&text)
        .ok()
        .filter(|r| r.ok())
}

/// Removes a completion record (before a stage is run again in its folder).
pub fn clear_record(dir: &Path) -> Result<()> {
    let path = dir.join(RECORD_FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("removing {}", path.display()))
        }
        _ => Ok(()),
    }
}

/// Runs `cmd` (an engine's command, writing `log`) to its end or until `limits` stop it, with
/// its screen output in `dir/screen.txt` and its stderr in `dir/stderr.txt`.
pub fn run_engine(mut cmd: Command, dir: &Path, log: &Path, limits: Limits) -> Finished {
    let command = shell_line(&cmd);
    let started = Instant::now();
    let finished = |exit: String, cpu_s: f64| Finished {
        command: command.clone(),
        wall_s: started.elapsed().as_secs_f64(),
        cpu_s,
        exit,
    };
    let child = std::fs::File::create(dir.join("screen.txt"))
        .and_then(|screen| Ok((screen, std::fs::File::create(dir.join("stderr.txt"))?)))
        .and_then(|(screen, stderr)| {
            cmd.stdin(Stdio::null())
                .stdout(screen)
                .stderr(stderr)
                .spawn()
        });
    let mut child = match child {
        Ok(c) => c,
        Err(e) => return finished(format!("could not start: {e}"), 0.0),
    };
    let mut watch = Watch::new(limits, log, started);
    loop {
        match process::try_reap(&child) {
            Ok(Some(reaped)) => return finished(watch.exit_text(reaped.status), reaped.cpu_s),
            Ok(None) => watch.look(&mut child),
            Err(e) => return finished(format!("lost the child: {e}"), 0.0),
        }
        std::thread::sleep(POLL);
    }
}

/// Why a run was stopped.
#[derive(Debug, Clone, Copy)]
enum Stop {
    Timeout(Duration),
    LostSpheres { fewest: f64, limit: usize },
}

/// A running engine under its limits: stopped with SIGTERM at the first limit it passes (so
/// that eepa-dem ends its step with complete outputs), with SIGKILL if it is still there
/// KILL_AFTER later.
struct Watch<'a> {
    limits: Limits,
    log: &'a Path,
    started: Instant,
    last_look: Instant,
    stop: Option<Stop>,
    terminated_at: Option<Instant>,
}

impl<'a> Watch<'a> {
    fn new(limits: Limits, log: &'a Path, started: Instant) -> Watch<'a> {
        Watch {
            limits,
            log,
            started,
            last_look: started,
            stop: None,
            terminated_at: None,
        }
    }

    /// Stops `child` (not yet reaped) when a limit is passed, or kills it once it ignored that.
    fn look(&mut self, child: &mut Child) {
        if self.stop.is_none() {
            self.stop = self.limit_passed();
            if self.stop.is_some() {
                process::terminate(child);
                self.terminated_at = Some(Instant::now());
            }
        } else if self.terminated_at.is_some_and(|t| t.elapsed() > KILL_AFTER) {
            // The child is not reaped yet, so std's kill (SIGKILL) still reaches it.
            let _ = child.kill();
            self.terminated_at = None;
        }
    }

    fn limit_passed(&mut self) -> Option<Stop> {
        if let Some(limit) = self.limits.min_spheres {
            if self.last_look.elapsed() > LOOK_EVERY {
                self.last_look = Instant::now();
                let fewest = records::thermo_atoms(&log_tail(self.log, LOOK_BYTES))
                    .into_iter()
                    .map(|(_, atoms)| atoms)
                    .reduce(f64::min);
                if let Some(fewest) = fewest.filter(|&f| f < limit as f64) {
                    return Some(Stop::LostSpheres { fewest, limit });
                }
            }
        }
        match self.limits.timeout {
            Some(timeout) if self.started.elapsed() > timeout => Some(Stop::Timeout(timeout)),
            _ => None,
        }
    }

    /// The exit of a reaped run: why it was stopped, else its own exit.
    fn exit_text(&self, status: ExitStatus) -> String {
        match self.stop {
            Some(Stop::LostSpheres { fewest, limit }) => format!(
                "stopped by the study: the log shows {fewest} spheres (fewer than {limit})"
            ),
            Some(Stop::Timeout(timeout)) => format!("timeout after {:.0} s", timeout.as_secs_f64()),
            None => process::exit_text(status),
        }
    }
}

/// The last `bytes` of a file (from a line start), or nothing.
fn log_tail(path: &Path, bytes: u64) -> String {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(path) else { return String::new() };
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let _ = f.seek(SeekFrom::Start(len.saturating_sub(bytes)));
    let mut buf = Vec::new();
    let _ = f.read_to_end(&mut buf);
    let text = String::from_utf8_lossy(&buf).into_owned();
    match text.find('\n') {
        Some(i) if len > bytes => text[i + 1..].to_owned(),
        _ => text,
    }
}

/// What went wrong in a failed run, for an error message: the ends of its stderr and log.
pub fn failure_details(job: &Job) -> String {
    format!(
        "--- {}/stderr.txt (end)\n{}\n--- {} (end)\n{}",
        job.dir.display(),
        tail(&job.dir.join("stderr.txt"), 10),
        job.dir.join(&job.log_name).display(),
        tail(&job.dir.join(&job.log_name), 10)
    )
}

/// Runs `jobs`, keeping at most `cores` cores busy; returns the records in the jobs' order.
/// `done` counts the jobs finished before these, `total` all the jobs of the harness run, for
/// the progress lines.
pub fn run_all(
    jobs: &[Job],
    decks: &Path,
    cores: usize,
    done: usize,
    total: usize,
) -> Vec<RunRecord> {
    let free = Mutex::new(cores.max(1));
    let freed = Condvar::new();
    let finished = Mutex::new(done);
    let results: Vec<Mutex<Option<RunRecord>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for (job, slot) in jobs.iter().zip(&results) {
            // Take the job's cores (all of them if it wants more than there are).
            let need = job.cores().min(cores.max(1));
            {
                let mut f = free.lock().unwrap();
                while *f < need {
                    f = freed.wait(f).unwrap();
                }
                *f -= need;
            }
            progress(&format!(
                "start {} {} (np {}) in {}",
                job.pipeline,
                job.stage,
                job.np,
                job.dir.display()
            ));
            let (free, freed, finished) = (&free, &freed, &finished);
            scope.spawn(move || {
                let record = run_job(job, decks);
                let n = {
                    let mut n = finished.lock().unwrap();
                    *n += 1;
                    *n
                };
                if record.ok() {
                    progress(&format!(
                        "[{n}/{total}] {} {}: done in {:.1} s",
                        job.pipeline, job.stage, record.wall_s
                    ));
                } else {
                    progress(&format!(
                        "[{n}/{total}] {} {}: FAILED (exit {}) after {:.1} s\n{}",
                        job.pipeline,
                        job.stage,
                        record.exit,
                        record.wall_s,
                        failure_details(job)
                    ));
                }
                *slot.lock().unwrap() = Some(record);
                *free.lock().unwrap() += need;
                freed.notify_all();
            });
        }
    });
    results
        .into_iter()
        .map(|r| r.into_inner().unwrap().expect("every job ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sh(script: &str) -> Command {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", script]);
        cmd
    }

    fn run(script: &str, limits: Limits) -> (Finished, tempfile::TempDir) {
        let dir = tempfile::tempdir().unwrap();
        let log = dir.path().join("log.test");
        let cmd = sh(&script.replace("LOG", &log.display().to_string()));
        (run_engine(cmd, dir.path(), &log, limits), dir)
    }

    #[test]
    fn exit_codes_signals_and_output_files_are_recorded() {
        let (f, dir) = run("echo out; echo err >&2; exit 3", Limits::default());
        assert_eq!(f.exit, "3");
        assert!(!f.ok());
        assert_eq!(std::fs::read_to_string(dir.path().join("screen.txt")).unwrap(), "out\n");
        assert_eq!(std::fs::read_to_string(dir.path().join("stderr.txt")).unwrap(), "err\n");
        assert_eq!(run("kill -9 $$", Limits::default()).0.exit, "signal 9");
        assert!(run("true", Limits::default()).0.ok());
        let mut missing = Command::new("/nonexistent/engine");
        missing.arg("-in");
        let dir = tempfile::tempdir().unwrap();
        let f = run_engine(missing, dir.path(), &dir.path().join("log"), Limits::default());
        assert!(f.exit.starts_with("could not start: "), "{}", f.exit);
    }

    #[test]
    fn the_cpu_time_is_the_childs_own() {
        let (busy, _d) = run("i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done", Limits::default());
        let (idle, _e) = run("sleep 0.3", Limits::default());
        assert!(busy.ok() && idle.ok());
        assert!(busy.cpu_s > 0.05, "{busy:?}");
        assert!(idle.cpu_s < 0.05 && idle.wall_s >= 0.3, "{idle:?}");
    }

    #[test]
    fn a_run_past_its_time_limit_is_stopped_and_says_so() {
        let limits = Limits {
            timeout: Some(Duration::from_millis(300)),
            min_spheres: None,
        };
        let (f, _d) = run("exec sleep 30", limits);
        assert_eq!(f.exit, "timeout after 0 s");
        assert!(f.wall_s < 10.0, "{f:?}");
    }

    #[test]
    fn a_run_whose_log_shows_lost_spheres_is_stopped_and_says_so() {
        let limits = Limits {
            timeout: None,
            min_spheres: Some(400),
        };
        let script = "printf 'Step Atoms KinEng\\n0 400 0\\n100 399 0\\n' > LOG; exec sleep 60";
        let (f, _d) = run(script, limits);
        assert_eq!(f.exit, "stopped by the study: the log shows 399 spheres (fewer than 400)");
        assert!(f.wall_s < 30.0, "{f:?}");
    }
}
