//! SIGINT and SIGTERM stop a deck cleanly: the handler only records the signal; the run loop
//! looks after every step (and the command loop before every command), stops at the end of
//! the current step, and every output file is flushed, so each is complete up to its last
//! line. The process then exits with 128 + the signal number.

use std::sync::atomic::{AtomicI32, Ordering};

/// The signal received, or 0.
static RECEIVED: AtomicI32 = AtomicI32::new(0);

extern "C" fn record(signal: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    RECEIVED.store(signal, Ordering::SeqCst);
}

/// Install the handlers for SIGINT and SIGTERM.
pub fn install() {
    let handler = record as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: `record` is an `extern "C"` function that only performs an atomic store, which is
    // async-signal-safe; `signal` is called with valid signal numbers.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

/// The signal received so far (0 if none).
pub fn received() -> i32 {
    RECEIVED.load(Ordering::SeqCst)
}

/// Name of a signal number.
pub fn name(signal: i32) -> &'static str {
    match signal {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// `Err` with the stop message once a signal arrived.
pub fn check(step: u64) -> Result<(), String> {
    match received() {
        0 => Ok(()),
        s => Err(format!(
            "interrupted by {} at step {step}: stopped at the end of the step, output files are complete up to their last line",
            name(s)
        )),
    }
}
