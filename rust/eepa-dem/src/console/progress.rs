//! The progress line on stderr: step, simulated time, particles and particle-steps per second,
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
    drawn: bool,
}

impl Default for Progress {
    fn default() -> Self {
        let quiet = std::env::var("EEPA_DEM_PROGRESS_AFTER")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map_or(QUIET_START, Duration::from_secs_f64);
        Progress { started: Instant::now(), quiet, steps: 0, particle_steps: 0.0, last: None, drawn: false }
    }
}

impl Progress {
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
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r\x1b[2Kstep {step}  t = {} s  {particles} particles  {} particle-steps/s",
            eepa_deck::format_g(time, 6),
            eepa_deck::format_e(rate, 3)
        );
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
