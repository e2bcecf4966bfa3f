//! The `surfbreak` command line: parse, call the library, print, map errors to exit codes
//! (0 ok, 1 the run failed, 2 bad input or usage). See CONTRACT.md.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("surfbreak: error: {e}");
            std::process::ExitCode::from(e.code)
        }
    }
}
