//! The progress line on stderr: step, simulated time, particles and particle-steps per second,
//! and how far the current `run` is (percent, and the time left at the run's pace so far),
//! redrawn in place at most four times a second once a deck has been stepping for a second.
//! Only when stderr is a terminal; screen and log lines clear it before they are written, so
//! it never ends up inside other output. `EEPA_DEM_PROGRESS_AFTER=SECONDS` changes the quiet
//! start (0: from the first steps).

use std::io::Write;
use std::time::{Duration, Instant};

/// Redraw interval.
const REDRAW: Duration = Duration::from_millis(250);
/// Nothing is drawn before the deck has stepped this long.
const QUIET_START: Duration = Duration::from_secs(1);

pub struct Progress {
    started: Instant,
    quiet: Duration,
    /// Steps taken since the deck started.
    steps: u64,
    /// Σ particles × steps since the deck started.
    particle_steps: f64,
    /// When the line was last drawn and the particle-steps then (for the rate).
    last: Option<(Instant, f64)>,
    /// The current run: its first and last step, and when it started stepping.
    run: Option<(u64, u64, Instant)>,
    drawn: bool,
}

/// How far a run is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunShare {
    /// Of the run's steps, the share done (0 to 1).
    pub done: f64,
    /// Time left at the run's pace so far, s.
    pub left: f64,
}

/// The progress line's text.
pub fn render(step: u64, time: f64, particles: usize, rate: f64, run: Option<RunShare>) -> String {
    let mut line = format!("step {step}  t = {} s  {particles} particles  {} particle-steps/s", eepa_deck::format_g(time, 6), eepa_deck::format_e(rate, 3));
    if let Some(r) = run {
        line.push_str(&format!("  run {:.0} %, {} left", 100.0 * r.done.clamp(0.0, 1.0), duration(r.left)));
    }
    line
}

/// A duration as people read one: "42 s", "3 min 05 s", "2 h 07 min".
pub fn duration(seconds: f64) -> String {
    let s = if seconds.is_finite() { seconds.max(0.0).round() as u64 } else { return "?".into() };
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

impl Default for Progress {
    fn default() -> Self {
        let quiet = std::env::var("EEPA_DEM_PROGRESS_AFTER")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map_or(QUIET_START, Duration::from_secs_f64);
        Progress { started: Instant::now(), quiet, steps: 0, particle_steps: 0.0, last: None, run: None, drawn: false }
    }
}

impl Progress {
    /// A run from step `first` to step `last` starts stepping.
    pub fn begin_run(&mut self, first: u64, last: u64) {
        self.run = Some((first, last, Instant::now()));
    }

    /// After each step: count it, and redraw the line when it is due.
    pub fn step(&mut self, step: u64, time: f64, particles: usize) {
        self.steps += 1;
        self.particle_steps += particles as f64;
        // Reading the clock costs little, but not nothing: look every 32 steps.
        if self.steps % 32 != 0 {
            return;
        }
        let now = Instant::now();
        if now.duration_since(self.started) < self.quiet {
            return;
        }
        let (then, ps_then) = self.last.unwrap_or((self.started, 0.0));
        let since = now.duration_since(then);
        if self.last.is_some() && since < REDRAW {
            return;
        }
        let rate = (self.particle_steps - ps_then) / since.as_secs_f64().max(1e-9);
        self.last = Some((now, self.particle_steps));
        let run = self.run.filter(|&(first, last, _)| last > first && step > first).map(|(first, last, began)| {
            let (done, total) = ((step - first) as f64, (last - first) as f64);
            RunShare { done: done / total, left: now.duration_since(began).as_secs_f64() / done * (total - done) }
        });
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r\x1b[2K{}", render(step, time, particles, rate, run));
        let _ = err.flush();
        self.drawn = true;
    }

    /// Erase the line (before other output, and at the end).
    pub fn clear(&mut self) {
        if self.drawn {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r\x1b[2K");
            let _ = err.flush();
            self.drawn = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_shows_the_run_share_and_the_time_left() {
        let line = render(1500, 1.5e-3, 2500, 1.2e7, Some(RunShare { done: 0.375, left: 125.4 }));
        assert_eq!(line, "step 1500  t = 0.0015 s  2500 particles  1.200e+07 particle-steps/s  run 38 %, 2 min 05 s left");
        assert!(!render(7, 0.0, 1, 1.0, None).contains("run"));
    }

    #[test]
    fn durations_read_as_people_read_them() {
        assert_eq!(duration(0.4), "0 s");
        assert_eq!(duration(59.4), "59 s");
        assert_eq!(duration(60.0), "1 min 00 s");
        assert_eq!(duration(3599.0), "59 min 59 s");
        assert_eq!(duration(7620.0), "2 h 07 min");
        assert_eq!(duration(f64::NAN), "?");
        assert_eq!(duration(-3.0), "0 s");
    }
}
