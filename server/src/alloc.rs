//! Allocator settings of the long-running service.
//!
//! glibc's `malloc` maps a large block (128 KiB and more) on its own and returns it to the
//! system when it is freed, but by default it then raises that threshold to the size of the
//! block just freed (up to 32 MiB). After the first run, a run's channels, Parquet pages and
//! CSV batches are therefore carved from the per-thread arenas, and what the arenas once held
//! stays resident. Fixing the threshold keeps the resident memory close to what is in use:
//! docs/performance.md's load test (a largest run computing while 40 clients download
//! another one's files) peaked at 303 MB of VmRSS with the default and 277 MB with the
//! threshold fixed at 128 KiB (`MALLOC_MMAP_THRESHOLD_=131072` had the same effect).

/// The threshold above which blocks are mapped on their own, bytes (glibc's initial value).
pub const MMAP_THRESHOLD: usize = 128 * 1024;

/// Fixes glibc's mmap threshold at [`MMAP_THRESHOLD`] (no-op on other C libraries). Call it
/// once at start-up; returns whether the setting took effect.
#[allow(unsafe_code)]
pub fn return_large_blocks_to_the_system() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallopt only changes a parameter of the allocator; glibc serialises it
        // against concurrent allocations, and the value is within its documented range
        // (0 to HEAP_MAX_SIZE / 2, i.e. 32 MiB on 64-bit).
        unsafe { libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD as libc::c_int) == 1 }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    #[test]
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn glibc_accepts_the_threshold() {
        assert!(super::return_large_blocks_to_the_system());
    }
}
