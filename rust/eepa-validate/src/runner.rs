//! Running deck jobs: each in its own folder with its log, screen output and wall time, at most
//! `cores` cores busy at once (a LIGGGHTS run under `mpirun -np N` takes N of them).

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::{Condvar, Mutex};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::engines::{shell_line, Engine};
use crate::resume;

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
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// Runs one job to its end; a successful run leaves its record in its folder (`run.json`), by
/// which `--resume` knows it finished.
pub fn run_job(job: &Job, decks: &Path) -> RunRecord {
    let record = run_engine(job, decks);
    if record.ok() {
        if let Err(e) = resume::write_record(&job.dir, &record) {
            progress(&format!("{}: {e:#}", job.dir.display()));
        }
    }
    record
}

fn engine_command(job: &Job, decks: &Path) -> std::process::Command {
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

fn run_engine(job: &Job, decks: &Path) -> RunRecord {
    let mut cmd = engine_command(job, decks);
    let command = shell_line(&cmd);
    let started = Instant::now();
    let status = std::fs::create_dir_all(&job.dir)
        .and_then(|_| resume::clear_record(&job.dir).map_err(std::io::Error::other))
        .and_then(|_| std::fs::File::create(job.dir.join("screen.txt")))
        .and_then(|screen| Ok((screen, std::fs::File::create(job.dir.join("stderr.txt"))?)))
        .and_then(|(screen, stderr)| {
            cmd.stdin(Stdio::null())
                .stdout(Stdio::from(screen))
                .stderr(Stdio::from(stderr))
                .status()
        });
    let wall_s = started.elapsed().as_secs_f64();
    let exit = match status {
        Ok(s) if s.success() => "0".to_string(),
        Ok(s) => s
            .code()
            .map(|c| c.to_string())
            .unwrap_or_else(|| format!("{s}")),
        Err(e) => format!("could not start: {e}"),
    };
    RunRecord {
        pipeline: job.pipeline.clone(),
        stage: job.stage.clone(),
        engine: job.engine.description.clone(),
        np: job.np,
        wall_s,
        exit,
        command,
        reused: false,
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
