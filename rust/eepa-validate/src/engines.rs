//! The two engines: where their programs are, and the command line that runs a deck in them.
//!
//! - `liggghts`: with `--model edinburgh`, Debian's `liggghts` (LIGGGHTS' native models); with
//!   `--model eepa`, the shim's launcher `target/release/liggghts-eepa` (what
//!   `scripts/liggghts-eepa` execs; called directly so that no run starts a cargo build).
//! - `dem`: the mini-solver, built into eepa-validate: `eepa-validate eepa-dem ARGS` runs
//!   `eepa_dem::cli::main(ARGS)`, the same code as the `eepa-dem` binary, so the main job needs
//!   no second program and always runs the solver eepa-validate was built with.
//!
//! Overrides: `EEPA_LIGGGHTS` (a `liggghts` binary), `EEPA_LIGGGHTS_EEPA` (the launcher),
//! `EEPA_DEM` (a separate mini-solver binary, which then must exist). Otherwise LIGGGHTS'
//! programs are looked for under `$CARGO_TARGET_DIR/release`, then `<repo>/target/release`,
//! then on PATH; so is `eepa-dem` when this process is not eepa-validate (a test or another
//! program using the library, which cannot serve the subcommand).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum)]
pub enum EngineKind {
    Liggghts,
    Dem,
}

impl EngineKind {
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Liggghts => "liggghts",
            EngineKind::Dem => "dem",
        }
    }

    pub fn parse(name: &str) -> Option<EngineKind> {
        match name {
            "liggghts" => Some(EngineKind::Liggghts),
            "dem" | "eepa-dem" => Some(EngineKind::Dem),
            _ => None,
        }
    }
}

/// The contact model the decks select (`-var model ...`: materials-<model>.in).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    Eepa,
    Edinburgh,
}

impl Model {
    pub fn name(self) -> &'static str {
        match self {
            Model::Eepa => "eepa",
            Model::Edinburgh => "edinburgh",
        }
    }
}

/// An engine that is not there, and how to get it.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
#[error("{what} not found (looked for {looked}); {fix}")]
pub struct MissingEngine {
    pub what: String,
    pub looked: String,
    pub fix: String,
}

/// A located engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub kind: EngineKind,
    pub model: Model,
    pub program: PathBuf,
    /// Arguments before the deck's (the built-in mini-solver's subcommand), else none.
    pub program_args: Vec<String>,
    /// What it is, for the report.
    pub description: String,
}

/// eepa-validate's hidden subcommand that is the mini-solver: `eepa-validate eepa-dem -in DECK`.
pub const BUILT_IN_DEM: &str = "eepa-dem";

/// The name of eepa-validate's executable (what cargo builds).
const VALIDATE_EXE: &str = "eepa-validate";

/// This process's executable, when it is eepa-validate (whose `main` serves [`BUILT_IN_DEM`]).
fn own_validate_executable() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    (exe.file_name()? == VALIDATE_EXE).then_some(exe)
}

fn path_lookup(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| is_executable(p))
}

fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    path.metadata()
        .map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        .unwrap_or(false)
}

/// `$CARGO_TARGET_DIR/release/NAME`, `<repo>/target/release/NAME`.
fn target_candidates(repo: &Path, name: &str) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Some(t) = std::env::var_os("CARGO_TARGET_DIR") {
        let t = PathBuf::from(t);
        dirs.push(if t.is_absolute() { t } else { repo.join(t) });
    }
    dirs.push(repo.join("target"));
    dirs.dedup();
    dirs.into_iter()
        .map(|d| d.join("release").join(name))
        .collect()
}

fn find(env: &str, candidates: &[PathBuf], path_name: Option<&str>) -> Result<PathBuf, String> {
    let mut looked = Vec::new();
    if let Some(p) = std::env::var_os(env) {
        let p = PathBuf::from(p);
        if is_executable(&p) {
            return Ok(p);
        }
        looked.push(format!("${env} = {}", p.display()));
    }
    for c in candidates {
        if is_executable(c) {
            return Ok(c.clone());
        }
        looked.push(c.display().to_string());
    }
    if let Some(name) = path_name {
        if let Some(p) = path_lookup(name) {
            return Ok(p);
        }
        looked.push(format!("{name} on PATH"));
    }
    Err(looked.join(", "))
}

/// The mini-solver: the `EEPA_DEM` binary when that is set (it must then be there: a silent
/// substitute would report another solver's numbers), else the one built into eepa-validate,
/// else (outside eepa-validate) an `eepa-dem` binary.
fn locate_dem(model: Model, repo: &Path) -> Result<Engine, MissingEngine> {
    let separate = |program: PathBuf| Engine {
        kind: EngineKind::Dem,
        model,
        program,
        program_args: Vec::new(),
        description: "eepa-dem, the Rust mini-solver".into(),
    };
    if let Some(program) = std::env::var_os("EEPA_DEM").map(PathBuf::from) {
        return if is_executable(&program) {
            Ok(separate(program))
        } else {
            Err(MissingEngine {
                what: "the mini-solver named by $EEPA_DEM".into(),
                looked: format!("$EEPA_DEM = {}", program.display()),
                fix: "point EEPA_DEM at an eepa-dem binary (cargo build --release -p eepa-dem), or unset it to run the mini-solver built into eepa-validate".into(),
            })
        };
    }
    if let Some(program) = own_validate_executable() {
        // The same description as the separate binary's: it is the same solver; the program
        // line and every command name the subcommand.
        return Ok(Engine {
            program_args: vec![BUILT_IN_DEM.into()],
            ..separate(program)
        });
    }
    find("EEPA_DEM", &target_candidates(repo, "eepa-dem"), Some("eepa-dem"))
        .map(separate)
        .map_err(|looked| MissingEngine {
            what: "the mini-solver eepa-dem".into(),
            looked,
            fix: "run it through eepa-validate (cargo run --release -p eepa-validate -- ...), or build it: cargo build --release -p eepa-dem".into(),
        })
}

impl Engine {
    /// What stands for an engine that is not there while nothing is run (`--analyse-only`):
    /// it has no program, and `description` says so in the report.
    pub fn not_located(kind: EngineKind, model: Model, description: String) -> Engine {
        Engine {
            kind,
            model,
            program: PathBuf::new(),
            program_args: Vec::new(),
            description,
        }
    }

    /// Finds the program that runs `model` decks in `kind`.
    pub fn locate(kind: EngineKind, model: Model, repo: &Path) -> Result<Engine, MissingEngine> {
        match (kind, model) {
            (EngineKind::Liggghts, Model::Edinburgh) => find("EEPA_LIGGGHTS", &[], Some("liggghts"))
                .map(|program| Engine {
                    kind,
                    model,
                    program,
                    program_args: Vec::new(),
                    description: "Debian's LIGGGHTS 3.8 (native model)".into(),
                })
                .map_err(|looked| MissingEngine {
                    what: "LIGGGHTS (the `liggghts` binary)".into(),
                    looked,
                    fix: "install it: scripts/install-deps (apt-get install -y --no-install-recommends liggghts openmpi-bin)".into(),
                }),
            (EngineKind::Liggghts, Model::Eepa) => {
                find("EEPA_LIGGGHTS_EEPA", &target_candidates(repo, "liggghts-eepa"), Some("liggghts-eepa"))
                    .map(|program| Engine {
                        kind,
                        model,
                        program,
                        program_args: Vec::new(),
                        description: "Debian's LIGGGHTS 3.8 with the eepa shim (scripts/liggghts-eepa launcher)".into(),
                    })
                    .map_err(|looked| MissingEngine {
                        what: "LIGGGHTS with the eepa shim (the liggghts-eepa launcher)".into(),
                        looked,
                        fix: "build it: scripts/install-deps && cargo build --release -p eepa-liggghts".into(),
                    })
            }
            (EngineKind::Dem, _) => locate_dem(model, repo),
        }
    }

    /// The program and its leading arguments, as the report names them.
    pub fn program_line(&self) -> String {
        std::iter::once(self.program.display().to_string())
            .chain(self.program_args.iter().cloned())
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The command that runs `deck` (a file of the decks' folder, which is the working
    /// directory) with `vars`, logging to `log`. LIGGGHTS runs under `mpirun` when `np` > 1;
    /// the mini-solver gets `threads` rayon threads.
    pub fn command(
        &self,
        decks: &Path,
        deck: &str,
        vars: &[(String, String)],
        log: &Path,
        np: usize,
        threads: usize,
    ) -> Command {
        let mut args: Vec<OsString> = Vec::new();
        let program: OsString = if self.kind == EngineKind::Liggghts && np > 1 {
            args.extend(["--allow-run-as-root", "-np"].map(OsString::from));
            args.push(np.to_string().into());
            args.push(self.program.clone().into());
            "mpirun".into()
        } else {
            self.program.clone().into()
        };
        args.extend(self.program_args.iter().map(OsString::from));
        args.push("-in".into());
        args.push(deck.into());
        for (name, value) in vars {
            args.push("-var".into());
            args.push(name.into());
            args.push(value.into());
        }
        args.push("-log".into());
        args.push(log.into());
        if self.kind == EngineKind::Liggghts {
            // `-screen none` crashes LIGGGHTS' STL reader; /dev/null does not.
            args.extend(["-screen", "/dev/null"].map(OsString::from));
        }
        let mut cmd = Command::new(program);
        cmd.args(args).current_dir(decks);
        if self.kind == EngineKind::Dem {
            cmd.env("RAYON_NUM_THREADS", threads.max(1).to_string());
        }
        cmd
    }
}

/// A command as one shell line, for the report (`cd DIR && PROGRAM ARGS`).
pub fn shell_line(cmd: &Command) -> String {
    let quote = |s: &str| -> String {
        if !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "/._-=:@%+,".contains(c))
        {
            s.to_owned()
        } else {
            format!("'{}'", s.replace('\'', r"'\''"))
        }
    };
    let mut parts = Vec::new();
    if let Some(dir) = cmd.get_current_dir() {
        parts.push(format!("cd {} &&", quote(&dir.display().to_string())));
    }
    for (k, v) in cmd.get_envs() {
        if let Some(v) = v {
            parts.push(format!(
                "{}={}",
                k.to_string_lossy(),
                quote(&v.to_string_lossy())
            ));
        }
    }
    parts.push(quote(&cmd.get_program().to_string_lossy()));
    parts.extend(cmd.get_args().map(|a| quote(&a.to_string_lossy())));
    parts.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn liggghts_command_line_under_mpirun() {
        let e = Engine {
            kind: EngineKind::Liggghts,
            model: Model::Edinburgh,
            program: "/usr/bin/liggghts".into(),
            program_args: Vec::new(),
            description: String::new(),
        };
        let vars = vec![
            ("scale".to_string(), "ci".to_string()),
            ("out".to_string(), "/tmp/a b".to_string()),
        ];
        let cmd = e.command(
            Path::new("/decks"),
            "in.fill",
            &vars,
            Path::new("/tmp/log.fill"),
            2,
            1,
        );
        assert_eq!(
            shell_line(&cmd),
            "cd /decks && mpirun --allow-run-as-root -np 2 /usr/bin/liggghts -in in.fill -var scale ci -var out '/tmp/a b' -log /tmp/log.fill -screen /dev/null"
        );
        let d = Engine {
            kind: EngineKind::Dem,
            program: "/t/eepa-dem".into(),
            ..e
        };
        let cmd = d.command(
            Path::new("/decks"),
            "in.fill",
            &vars[..1],
            Path::new("/l"),
            1,
            1,
        );
        assert_eq!(
            shell_line(&cmd),
            "cd /decks && RAYON_NUM_THREADS=1 /t/eepa-dem -in in.fill -var scale ci -log /l"
        );
    }

    #[test]
    fn built_in_mini_solver_runs_as_a_subcommand_of_eepa_validate() {
        let e = Engine {
            kind: EngineKind::Dem,
            model: Model::Eepa,
            program: "/t/eepa-validate".into(),
            program_args: vec![BUILT_IN_DEM.into()],
            description: String::new(),
        };
        let vars = [("scale".to_string(), "ci".to_string())];
        let cmd = e.command(Path::new("/decks"), "in.fill", &vars, Path::new("/l"), 1, 1);
        assert_eq!(
            shell_line(&cmd),
            "cd /decks && RAYON_NUM_THREADS=1 /t/eepa-validate eepa-dem -in in.fill -var scale ci -log /l"
        );
        assert_eq!(e.program_line(), "/t/eepa-validate eepa-dem");
    }

    #[test]
    fn a_missing_eepa_dem_override_is_an_error_not_a_substitute() {
        let repo = tempfile::tempdir().unwrap();
        std::env::set_var("EEPA_DEM", repo.path().join("nothing"));
        let located = Engine::locate(EngineKind::Dem, Model::Eepa, repo.path());
        std::env::remove_var("EEPA_DEM");
        match located {
            Err(e) => {
                assert!(e.looked.contains("$EEPA_DEM"), "{e}");
                assert!(e.to_string().contains("cargo build --release -p eepa-dem"), "{e}");
                assert!(e.to_string().contains("unset it"), "{e}");
            }
            Ok(found) => panic!("a missing $EEPA_DEM was replaced by {found:?}"),
        }
    }
}
