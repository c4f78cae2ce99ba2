//! Builds the C++ shim of the eepa LIGGGHTS plugin against Debian's installed LIGGGHTS 3.8
//! (never rebuilt) and links it into this crate's cdylib; builds the launcher's C++ body for
//! the `liggghts-eepa` executable.
//!
//! 1. Finds the LIGGGHTS headers (`LIGGGHTS_INCLUDE_DIR`, default `/usr/include/liggghts`),
//!    `mpi.h` (`mpicxx --showme:compile`) and `libliggghts.so`; stops with the apt command if
//!    one is missing.
//! 2. Generates `style_{surface,normal,tangential,cohesion,rolling}_model.h`, which
//!    `libliggghts-dev` does not ship, from the installed `*_model_*.h` headers plus the
//!    shim's own, refusing a model identifier that two headers claim.
//! 3. Compiles `liggghts/src/*.cpp` with the flags of Debian's build (`-DLAMMPS_SMALLBIG
//!    -DOMPI_SKIP_MPICXX`, no superquadric/nonspherical/debug defines) and hidden visibility.
//! 4. Links the shim archive whole into the cdylib (`-Bsymbolic`; rustc's version script
//!    keeps every C++ symbol local), and the launcher archive into the bin.

use std::collections::BTreeMap;
use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

const INSTALL: &str = "apt-get install -y --no-install-recommends liggghts libliggghts-dev libopenmpi-dev openmpi-bin";

/// Sub-model kinds whose style headers LIGGGHTS' own build generates (Make.sh `models`).
const MODEL_KINDS: [&str; 5] = ["surface", "normal", "tangential", "cohesion", "rolling"];

/// The shim's translation units that go into the plugin (the launcher is built apart).
const LAUNCHER: &str = "eepa_launcher.cpp";

fn main() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let repo = manifest.join("../..").canonicalize().unwrap();
    let shim_dir = repo.join("liggghts/src");
    let abi_dir = repo.join("liggghts/include");
    let out = PathBuf::from(env::var("OUT_DIR").unwrap());

    for path in [shim_dir.as_path(), &abi_dir.join("eepa.h"), Path::new("build.rs")] {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    for var in ["LIGGGHTS_INCLUDE_DIR", "LIGGGHTS_LIB_DIR", "CXX", "MPICXX"] {
        println!("cargo:rerun-if-env-changed={var}");
    }

    let liggghts = find_liggghts();
    println!("cargo:rerun-if-changed={}", liggghts.include.display());
    let mpi = find_mpi();

    let generated = out.join("generated");
    fs::create_dir_all(&generated).unwrap();
    generate_style_headers(&liggghts.include, &shim_dir, &generated);

    let mut flags: Vec<String> = [
        "-std=c++11",
        "-O2",
        "-fPIC",
        "-fvisibility=hidden",
        "-fvisibility-inlines-hidden",
        "-DLAMMPS_SMALLBIG",
        "-DOMPI_SKIP_MPICXX",
        "-Wall",
        "-Wno-unused-variable",
        "-Wno-unused-but-set-variable",
        "-Wno-sign-compare",
        "-Wno-reorder",
        "-Wno-unused-function",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    // Generated headers first, then the shim's and the ABI header; LIGGGHTS' and MPI's as
    // system headers, so their own warnings do not drown the shim's.
    for dir in [&generated, &shim_dir, &abi_dir] {
        flags.push(format!("-I{}", dir.display()));
    }
    flags.push(format!("-isystem{}", liggghts.include.display()));
    flags.extend(mpi.compile_flags.iter().map(|f| match f.strip_prefix("-I") {
        Some(dir) => format!("-isystem{dir}"),
        None => f.clone(),
    }));

    let mut plugin_units = Vec::new();
    for entry in fs::read_dir(&shim_dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "cpp") && !path.ends_with(LAUNCHER) {
            plugin_units.push(path);
        }
    }
    plugin_units.sort();
    // Anything a unit may include, and the flags: rebuild an object when one is newer.
    let flags_record = out.join("cxx-flags.txt");
    write_if_changed(&flags_record, &flags.join("\n"));
    let mut headers: Vec<PathBuf> = vec![abi_dir.join("eepa.h"), flags_record];
    for dir in [&shim_dir, &generated] {
        for entry in fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "h") {
                headers.push(path);
            }
        }
    }

    let objects = compile_all(&plugin_units, &flags, &headers, &liggghts.include, &out);
    archive(&out.join("libeepa_shim.a"), &objects);
    let launcher = compile_all(&[shim_dir.join(LAUNCHER)], &flags, &headers, &liggghts.include, &out);
    archive(&out.join("libeepa_launcher.a"), &launcher);

    // The plugin (this crate's cdylib): the whole shim, so its static registrars are kept.
    println!("cargo:rustc-link-search=native={}", out.display());
    println!("cargo:rustc-link-lib=static:+whole-archive=eepa_shim");
    println!("cargo:rustc-link-search=native={}", liggghts.lib_dir.display());
    for dir in &mpi.lib_dirs {
        println!("cargo:rustc-link-search=native={dir}");
    }
    println!("cargo:rustc-link-lib=dylib=liggghts");
    println!("cargo:rustc-link-lib=dylib=mpi");
    println!("cargo:rustc-link-lib=dylib=stdc++");
    // Calls from the shim into its own copies of LIGGGHTS' inline templates bind inside the
    // plugin; together with hidden visibility nothing in it can replace the library's code.
    println!("cargo:rustc-cdylib-link-arg=-Wl,-Bsymbolic");
    println!("cargo:rustc-cdylib-link-arg=-Wl,--no-undefined");

    // The launcher executable: its C++ body, LIGGGHTS, MPI. It loads the plugin at run time.
    println!("cargo:rustc-link-arg-bins={}", out.join("libeepa_launcher.a").display());
    println!("cargo:rustc-link-arg-bins=-L{}", liggghts.lib_dir.display());
    for dir in &mpi.lib_dirs {
        println!("cargo:rustc-link-arg-bins=-L{dir}");
    }
    for lib in ["-lliggghts", "-lmpi", "-lstdc++", "-ldl"] {
        println!("cargo:rustc-link-arg-bins={lib}");
    }
}

struct Liggghts {
    include: PathBuf,
    lib_dir: PathBuf,
}

fn missing(what: &str, looked: &Path) -> ! {
    panic!(
        "\n\neepa-liggghts needs Debian's LIGGGHTS 3.8 and OpenMPI: {what} not found (looked in {}).\n\
         Install them with:\n    {INSTALL}\n\
         (or set LIGGGHTS_INCLUDE_DIR / LIGGGHTS_LIB_DIR to another installation of the same build).\n",
        looked.display()
    )
}

fn find_liggghts() -> Liggghts {
    let include = env::var_os("LIGGGHTS_INCLUDE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/include/liggghts"));
    if !include.join("pair_gran_base.h").is_file() {
        missing("the LIGGGHTS headers (package libliggghts-dev)", &include);
    }
    let lib_dir = match env::var_os("LIGGGHTS_LIB_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => {
            let multiarch = Command::new("gcc")
                .arg("-print-multiarch")
                .output()
                .ok()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| "x86_64-linux-gnu".to_string());
            PathBuf::from("/usr/lib").join(multiarch)
        }
    };
    if !lib_dir.join("libliggghts.so").exists() {
        missing("libliggghts.so (packages libliggghts3, libliggghts-dev)", &lib_dir);
    }
    Liggghts { include, lib_dir }
}

struct Mpi {
    compile_flags: Vec<String>,
    lib_dirs: Vec<String>,
}

fn showme(mpicxx: &str, what: &str) -> Option<Vec<String>> {
    let output = Command::new(mpicxx).arg(format!("--showme:{what}")).output().ok()?;
    if !output.status.success() {
        return None;
    }
    Some(
        String::from_utf8_lossy(&output.stdout)
            .split_whitespace()
            .map(str::to_string)
            .collect(),
    )
}

fn find_mpi() -> Mpi {
    let mpicxx = env::var("MPICXX").unwrap_or_else(|_| "mpicxx".to_string());
    let compile_flags =
        showme(&mpicxx, "compile").unwrap_or_else(|| missing("mpicxx (package libopenmpi-dev)", Path::new(&mpicxx)));
    let has_mpi_h = compile_flags
        .iter()
        .filter_map(|f| f.strip_prefix("-I"))
        .any(|dir| Path::new(dir).join("mpi.h").is_file());
    if !has_mpi_h {
        missing("mpi.h (package libopenmpi-dev)", Path::new(&compile_flags.join(" ")));
    }
    let lib_dirs = showme(&mpicxx, "link")
        .unwrap_or_default()
        .iter()
        .filter_map(|f| f.strip_prefix("-L").map(str::to_string))
        .collect();
    Mpi {
        compile_flags,
        lib_dirs,
    }
}

/// Writes style_<kind>_model.h for every kind: one `#include` per header that declares a
/// model of that kind (a line starting `<KIND>_MODEL(`), LIGGGHTS' first, then the shim's.
fn generate_style_headers(liggghts: &Path, shim: &Path, generated: &Path) {
    for kind in MODEL_KINDS {
        let marker = format!("{}_MODEL(", kind.to_uppercase());
        let prefix = format!("{kind}_model_");
        let mut text = String::from("// Generated by rust/eepa-liggghts/build.rs; do not edit.\n");
        // identifier -> (model, header): a clash would silently alias two models.
        let mut ids: BTreeMap<String, (String, String)> = BTreeMap::new();
        for dir in [liggghts, shim] {
            let mut files: Vec<PathBuf> = fs::read_dir(dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| {
                    let name = p.file_name().unwrap().to_string_lossy();
                    name.starts_with(&prefix) && name.ends_with(".h")
                })
                .collect();
            files.sort();
            for file in files {
                let source = fs::read_to_string(&file).unwrap_or_default();
                let Some(line) = source.lines().find(|l| l.starts_with(&marker)) else {
                    continue;
                };
                let name = file.file_name().unwrap().to_string_lossy().to_string();
                let args: Vec<&str> = line[marker.len()..]
                    .trim_end_matches([')', ' '])
                    .split(',')
                    .map(str::trim)
                    .collect();
                if let [model, _, id] = args[..] {
                    if let Some((other, other_file)) = ids.insert(id.to_string(), (model.to_string(), name.clone())) {
                        panic!(
                            "{kind} model identifier {id} is claimed by both {other} ({other_file}) and {model} ({name})"
                        );
                    }
                }
                text.push_str(&format!("#include \"{name}\"\n"));
            }
        }
        write_if_changed(&generated.join(format!("style_{kind}_model.h")), &text);
    }
}

/// Keeps the file's timestamp when its content is unchanged, so objects are not rebuilt.
fn write_if_changed(path: &Path, text: &str) {
    if fs::read_to_string(path).ok().as_deref() != Some(text) {
        fs::write(path, text).unwrap();
    }
}

fn modified(path: &Path) -> Option<SystemTime> {
    fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// Compiles each unit to OUT_DIR/<name>.o, two at a time (or NUM_JOBS), skipping objects
/// newer than their source and every shim header.
fn compile_all(units: &[PathBuf], flags: &[String], headers: &[PathBuf], liggghts: &Path, out: &Path) -> Vec<PathBuf> {
    let newest_header = headers.iter().filter_map(|h| modified(h)).max();
    let cxx = env::var("CXX").unwrap_or_else(|_| "g++".to_string());
    let jobs: usize = env::var("NUM_JOBS")
        .ok()
        .and_then(|j| j.parse().ok())
        .unwrap_or(2)
        .max(1);
    let objects: Vec<PathBuf> = units
        .iter()
        .map(|u| out.join(u.file_stem().unwrap()).with_extension("o"))
        .collect();
    let stale: Vec<usize> = (0..units.len())
        .filter(|&k| match modified(&objects[k]) {
            Some(built) => [modified(&units[k]), newest_header]
                .into_iter()
                .flatten()
                .any(|t| t > built),
            None => true,
        })
        .collect();
    for chunk in stale.chunks(jobs) {
        std::thread::scope(|scope| {
            let running: Vec<_> = chunk
                .iter()
                .map(|&k| {
                    let (unit, object, cxx) = (&units[k], &objects[k], &cxx);
                    scope.spawn(move || {
                        let output = Command::new(cxx)
                            .args(flags)
                            .arg("-c")
                            .arg(unit)
                            .arg("-o")
                            .arg(object)
                            .output()
                            .unwrap_or_else(|e| panic!("cannot run {cxx}: {e} (install g++)"));
                        (unit, output)
                    })
                })
                .collect();
            for handle in running {
                let (unit, output) = handle.join().unwrap();
                let stderr = String::from_utf8_lossy(&output.stderr);
                // The shim's own warnings; LIGGGHTS' headers have many of their own (some are
                // reported at the header even under -isystem, after inlining).
                let theirs = liggghts.to_string_lossy();
                let own = |l: &&str| l.contains("warning:") && !l.starts_with(theirs.as_ref());
                for line in stderr.lines().filter(own) {
                    println!("cargo:warning={line}");
                }
                if !output.status.success() {
                    panic!("compiling {} failed:\n{stderr}", unit.display());
                }
            }
        });
    }
    objects
}

fn archive(library: &Path, objects: &[PathBuf]) {
    let _ = fs::remove_file(library);
    let status = Command::new("ar")
        .arg("crs")
        .arg(library)
        .args(objects)
        .status()
        .expect("cannot run ar");
    assert!(status.success(), "ar failed for {}", library.display());
}
