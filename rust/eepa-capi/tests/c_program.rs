//! Builds tests/c/abi_check.c — a C program that calls every function of eepa.h — against
//! the cdylib cargo built next to this test, runs it, and requires every check to pass.

use std::path::PathBuf;
use std::process::Command;

/// target/<profile>/ — the folder holding libeepa_capi.so (this test runs from .../deps/).
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().and_then(|deps| deps.parent()).unwrap().to_path_buf()
}

#[test]
fn c_program_calls_every_function() {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let lib_dir = library_dir();
    assert!(
        lib_dir.join("libeepa_capi.so").exists(),
        "libeepa_capi.so not found in {} (cargo builds it with this crate)",
        lib_dir.display()
    );
    let out_dir = tempfile_dir();
    let exe = out_dir.join("abi_check");
    let compiler = cc::Build::new()
        .target(&target_triple())
        .host(&target_triple())
        .opt_level(0)
        .cargo_metadata(false)
        .get_compiler();
    let status = compiler
        .to_command()
        .arg("-std=c99")
        .arg("-Wall")
        .arg("-Werror")
        .arg("-I")
        .arg(manifest.join("../../liggghts/include"))
        .arg(manifest.join("tests/c/abi_check.c"))
        .arg("-o")
        .arg(&exe)
        .arg(format!("-L{}", lib_dir.display()))
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .arg("-leepa_capi")
        .arg("-lm")
        .status()
        .expect("run the C compiler");
    assert!(status.success(), "compiling abi_check.c failed");
    let output = Command::new(&exe).output().expect("run abi_check");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "abi_check failed:\n{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("all checks passed"), "{stdout}");
}

fn target_triple() -> String {
    // The tests run on the machine they were built for.
    format!("{}-unknown-linux-gnu", std::env::consts::ARCH)
}

fn tempfile_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eepa-abi-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
