//! The `beerpong` command-line program.

fn main() -> std::process::ExitCode {
    // Where it is refused the allocator keeps its own policy: not an error.
    let _ = beerpong::process::keep_large_blocks_mapped();
    // Refused once another thread runs, or where the user chose: not an error.
    let _ = beerpong::process::rasterise_on_the_rendering_thread();
    beerpong::cli::main()
}
