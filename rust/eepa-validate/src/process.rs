//! What std's `Child` does not give: a child's own CPU time, and a polite stop.
//!
//! The cost of a run is the CPU time of its process alone (`wait4`'s rusage), so that other
//! load on a shared machine and the other runs of the harness, which run at the same time, do
//! not enter it (`getrusage(RUSAGE_CHILDREN)` would sum all of them).

use std::os::unix::process::ExitStatusExt;
use std::process::{Child, ExitStatus};

/// A child that has exited: how, and the CPU time it used.
#[derive(Debug, Clone, Copy)]
pub struct Reaped {
    pub status: ExitStatus,
    /// User + system CPU time of the process, s.
    pub cpu_s: f64,
}

fn seconds(t: libc::timeval) -> f64 {
    t.tv_sec as f64 + t.tv_usec as f64 * 1e-6
}

/// Reaps `child` if it has exited, without waiting. Once this returned `Some`, the child is
/// gone: neither `child.wait()` nor `child.kill()` may be called on it again.
pub fn try_reap(child: &Child) -> std::io::Result<Option<Reaped>> {
    let pid = child.id() as libc::pid_t;
    let mut status: libc::c_int = 0;
    // SAFETY: an all-zero rusage is a valid value of that plain C struct; `pid` is our own
    // child, not yet reaped (std's Child has not waited for it, and neither have we once this
    // returned Some); `status` and `usage` are valid, writable out-pointers for the call.
    let (got, usage) = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        let got = libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage);
        (got, usage)
    };
    match got {
        0 => Ok(None),
        g if g == pid => Ok(Some(Reaped {
            status: ExitStatus::from_raw(status),
            cpu_s: seconds(usage.ru_utime) + seconds(usage.ru_stime),
        })),
        _ => Err(std::io::Error::last_os_error()),
    }
}

/// Asks `child` to stop with SIGTERM: eepa-dem then ends at the end of its step with every
/// output file complete. Only for a child not yet reaped (see [`try_reap`]).
pub fn terminate(child: &Child) {
    // SAFETY: kill(2) takes plain integers; `child` is not reaped, so its pid is still ours
    // and cannot name another process.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) };
}

/// A wait status as the records write it: `0`, an exit code, `signal N`, else `status N`.
pub fn exit_text(status: ExitStatus) -> String {
    match (status.code(), status.signal()) {
        (Some(code), _) => code.to_string(),
        (None, Some(signal)) => format!("signal {signal}"),
        (None, None) => format!("status {}", status.into_raw()),
    }
}
