//! Process-wide settings of the C runtime that MuJoCo, Mesa and this
//! program all run on (glibc's `malloc`, the environment Mesa reads); the
//! FFI layer for them.

/// The size from which glibc serves an allocation with its own `mmap`, and
/// gives it back to the kernel when freed: its default starting value.
const MMAP_THRESHOLD: i32 = 128 * 1024;

/// Fixes glibc's mmap threshold at its starting 128 KiB. Left alone, glibc
/// raises it to the size of each large block freed (up to 32 MiB), so
/// later blocks of that size (Mesa's render targets, an mjData, an image)
/// come from the heap, and the holes they leave there when freed stay
/// resident. Measured on a 3-throw game: 3 MB less peak RSS, results the
/// same bit for bit. Call once, first thing in `main`, before other
/// threads start. Returns whether the allocator took it (other C runtimes
/// have no such setting, and keep their own policy).
pub fn keep_large_blocks_mapped() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: `mallopt` only sets an allocator parameter; called before
        // any other thread exists, so nothing allocates concurrently.
        unsafe { libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1 }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    false
}

/// Has Mesa's software rasteriser (llvmpipe) draw each frame on the thread
/// that renders it (`LP_NUM_THREADS=0`) rather than on a pool of one
/// thread per core, unless the user has set `LP_NUM_THREADS`. The frames
/// here are small (a 640 x 480 image, windows of 110 px), and handing each
/// to the pool and waiting for it cost more than it saved: 10 realistic
/// episodes in `sweep --jobs 1` took 8.5-9.3 s against 9.9 s on this
/// 2-core machine, and two workers each with a pool of two fought over
/// the cores. The pixels are the same bit for bit (llvmpipe splits a frame
/// into tiles, each drawn alike). A GPU's driver ignores it. Call first
/// thing in `main`: it does nothing once the process has a second thread
/// (returns false), since another thread could be reading the environment.
pub fn rasterise_on_the_rendering_thread() -> bool {
    if std::env::var_os("LP_NUM_THREADS").is_some() || !single_threaded() {
        return false;
    }
    // SAFETY: the process has one thread (checked just above, and only this
    // thread could start another), so nothing reads the environment while
    // it changes.
    unsafe { std::env::set_var("LP_NUM_THREADS", "0") };
    true
}

/// Whether this process has a single thread (Linux's `/proc`; false where
/// that cannot be read).
fn single_threaded() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Threads:").map(|n| n.trim() == "1"))
        })
        .unwrap_or(false)
}

#[cfg(test)]
mod tests {
    #[test]
    fn with_a_second_thread_running_the_environment_is_left_alone() {
        let (done, wait) = std::sync::mpsc::channel::<()>();
        std::thread::scope(|s| {
            s.spawn(move || wait.recv());
            assert!(!super::single_threaded());
            let before = std::env::var_os("LP_NUM_THREADS");
            assert!(!super::rasterise_on_the_rendering_thread());
            assert_eq!(std::env::var_os("LP_NUM_THREADS"), before);
            drop(done);
        });
    }
}
