//! Process-wide settings of the C runtime that MuJoCo, Mesa and this
//! program all allocate through (glibc's `malloc`); the FFI layer for them.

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
