//! `hymas`: the command-line program. Everything is in the library (`src/lib.rs`).

use std::process::ExitCode;

fn main() -> ExitCode {
    hymas_cli::main_with(std::env::args_os())
}
