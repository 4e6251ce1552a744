//! The `beerpong` command-line program.

fn main() -> std::process::ExitCode {
    // Where it is refused the allocator keeps its own policy: not an error.
    let _ = beerpong::process::keep_large_blocks_mapped();
    beerpong::cli::main()
}
