//! `liggghts-eepa`: Debian's LIGGGHTS 3.8 with the eepa plugin loaded.
//!
//! Takes LIGGGHTS' own command line (`-in deck`, `-var name value`, `-log file`, `-echo
//! screen`, `-screen file`, ...) and runs serially or under `mpirun`. The plugin is
//! `libeepa_liggghts.so` next to this executable, or the file named by `EEPA_LIGGGHTS_PLUGIN`.

use std::ffi::{CString, OsString};
use std::os::raw::{c_char, c_int};
use std::os::unix::ffi::OsStringExt;
use std::path::PathBuf;

extern "C" {
    /// Loads the plugin, then runs LIGGGHTS like its own `main` (`liggghts/src/eepa_launcher.cpp`).
    fn eepa_liggghts_launch(argc: c_int, argv: *mut *mut c_char, plugin_path: *const c_char) -> c_int;
}

/// `EEPA_LIGGGHTS_PLUGIN`, else the newer of `libeepa_liggghts.so` beside the executable and
/// in its `deps/` (cargo leaves the plugin only there when it builds it for `cargo test`).
fn plugin_path() -> PathBuf {
    if let Some(path) = std::env::var_os("EEPA_LIGGGHTS_PLUGIN") {
        return PathBuf::from(path);
    }
    let exe = std::env::current_exe().expect("liggghts-eepa: cannot find its own executable");
    let beside = exe.with_file_name("libeepa_liggghts.so");
    let in_deps = exe.with_file_name("deps").join("libeepa_liggghts.so");
    let modified = |p: &PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    match (modified(&beside), modified(&in_deps)) {
        (Some(b), Some(d)) if d > b => in_deps,
        (None, Some(_)) => in_deps,
        _ => beside,
    }
}

fn c_string(text: OsString) -> CString {
    CString::new(text.into_vec()).expect("liggghts-eepa: an argument contains a NUL byte")
}

fn main() {
    let plugin = c_string(plugin_path().into_os_string());
    let args: Vec<CString> = std::env::args_os().map(c_string).collect();
    // argv as C wants it: mutable pointers, NULL-terminated. MPI_Init may rearrange the array
    // but never writes into the strings.
    let mut argv: Vec<*mut c_char> = args.iter().map(|a| a.as_ptr() as *mut c_char).collect();
    argv.push(std::ptr::null_mut());
    let argc = c_int::try_from(args.len()).expect("liggghts-eepa: too many arguments");
    // SAFETY: argv holds argc valid NUL-terminated strings and a final NULL, all alive until
    // the call returns; plugin is a valid C string.
    let code = unsafe { eepa_liggghts_launch(argc, argv.as_mut_ptr(), plugin.as_ptr()) };
    std::process::exit(code);
}
