//! Process-wide tuning of glibc's allocator for the `hydrofmu` command (never for the FMU: a
//! library must not change its host's allocator).
//!
//! Why: HDF5 allocates its 1 MiB type-conversion buffer with `calloc` + its own `memset` on every
//! dataset read or write that converts (all text datasets and attributes), and a 512 KiB cache
//! per open file. glibc serves blocks ≥ 128 KiB (its default `M_MMAP_THRESHOLD`) by a fresh
//! `mmap` and returns them by `munmap` at `free`, so each such buffer faults in all of its pages
//! again: ≈ 2000 of the 3450 page faults of the 40 s sphere decay, a few µs each on this VM.
//! With the thresholds below, those blocks come from the heap and are reused after `free`, with
//! their pages already mapped.
//!
//! Settings (defaults stated here):
//! - `M_MMAP_THRESHOLD` = [`MMAP_THRESHOLD`] = 64 MiB: only blocks larger than that get their own
//!   mapping (a 3-hour run's largest block, the excitation table, is below it);
//! - `M_TRIM_THRESHOLD` = [`TRIM_THRESHOLD`] = 128 MiB: free heap at the top is returned to the
//!   system only beyond that, so a freed buffer stays mapped for the next one.
//!
//! The peak memory is unchanged in kind: what is freed is reused, not leaked; at most
//! `TRIM_THRESHOLD` of free heap stays mapped (and counts in RSS only where it was touched).

/// Blocks up to this size come from the heap (glibc default: 128 KiB, adapting up to 32 MiB).
pub const MMAP_THRESHOLD: usize = 64 << 20;
/// Free memory at the top of the heap kept mapped (glibc default: 128 KiB, adapting).
pub const TRIM_THRESHOLD: usize = 128 << 20;

/// Applies the settings above; call first in `main`. A no-op other than on glibc.
pub fn apply() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt takes two integers and only sets allocator parameters (no pointers, no
    // memory touched); `apply` is called first in `main`, before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD as libc::c_int);
        libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD as libc::c_int);
    }
}
