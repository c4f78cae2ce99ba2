//! `eepa-dem`: the mini-solver's program; the command line is `eepa_dem::cli`.

fn main() -> std::process::ExitCode {
    eepa_dem::cli::main(std::env::args().skip(1).collect())
}
