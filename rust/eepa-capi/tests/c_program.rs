//! Builds tests/c/abi_check.c — a C program that calls every function of eepa.h — against
//! the crate's cdylib, runs it, and requires every check to pass. `cargo test` builds only the
//! rlib, so the test first asks cargo for the cdylib, in the same profile and target folder.

use std::path::PathBuf;
use std::process::Command;

/// target/<profile>/ — the folder holding libeepa_capi.so (this test runs from .../deps/).
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().and_then(|deps| deps.parent()).unwrap().to_path_buf()
}

/// Build libeepa_capi.so with the profile and target folder of this test binary.
fn build_cdylib(lib_dir: &std::path::Path) {
    let profile = lib_dir.file_name().and_then(|n| n.to_str()).unwrap_or("debug").to_string();
    let target_dir = lib_dir.parent().expect("target folder");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let mut command = Command::new(cargo);
    command.args(["build", "-p", "eepa-capi", "--lib", "--target-dir"]).arg(target_dir);
    if profile == "release" {
        command.arg("--release");
    } else if profile != "debug" {
        command.args(["--profile", &profile]);
    }
    let status = command.status().expect("run cargo build for the cdylib");
    assert!(status.success(), "cargo build -p eepa-capi --lib failed");
}

#[test]
fn c_program_calls_every_function() {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let lib_dir = library_dir();
    build_cdylib(&lib_dir);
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
