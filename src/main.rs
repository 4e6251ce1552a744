//! The `beerpong` command-line program.

fn main() -> std::process::ExitCode {
    beerpong::cli::main()
}
