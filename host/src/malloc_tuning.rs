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
//!
//! `hydrofmu run` also puts its heap on transparent huge pages ([`huge_heap_one_arena`]): a
//! fresh 4 KiB page costs 2.5–5 µs to fault in on this VM (measured: 4096 pages touched in
//! 10–16 ms), a 2 MiB page 0.13–0.15 ms (0.3 µs per 4 KiB), and the 40 s sphere decay faulted
//! in ≈ 1500 heap pages (HDF5's buffers and caches, the coefficients, the plot's bitmap, the CSV
//! buffers). Its writer thread allocates from the same heap (one arena), which is then the only
//! one.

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

/// The heap reserved on transparent huge pages by [`huge_heap_one_arena`] (address space only:
/// a 2 MiB page counts in RSS once something in it is touched).
pub const HUGE_HEAP: usize = 32 << 20;

/// `hydrofmu run`'s allocator (module docs): one arena for all threads (glibc's
/// `M_ARENA_MAX` = 1; a run has two, the integrator and the writer, and neither allocates per
/// value), and [`HUGE_HEAP`] of heap marked for transparent huge pages (`madvise(MADV_HUGEPAGE)`:
/// the kernel's default `madvise` mode uses them only where asked). Call before any thread is
/// started, after [`apply`]. A no-op other than on glibc; where the kernel has no transparent
/// huge pages the advice is ignored and the pages are the usual ones.
///
/// How: one block of [`HUGE_HEAP`] is allocated (below [`MMAP_THRESHOLD`], so it extends the
/// heap), its 2 MiB-aligned interior advised, and the block freed: it stays the heap's top
/// ([`TRIM_THRESHOLD`]), from which the next allocations are cut. The block starts anywhere in
/// a 2 MiB page (the heap's start is randomized), and the next allocations would first fill
/// that unadvised part with 4 KiB pages (up to 512 faults, ≈ 1.5 ms here: the sphere decay
/// faulted 260–815 pages from run to run); so the block's head up to the first advised byte is
/// allocated again and kept, never touched beyond its header (≤ 2 MiB of address space, one
/// resident page), and the heap's top starts on the huge pages. Nothing else is touched, so
/// nothing becomes resident here.
pub fn huge_heap_one_arena() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt sets an allocator parameter; malloc/free of blocks, madvise on whole pages
    // inside the first block, which only changes how the kernel backs them (no block is read or
    // written here). No other thread exists yet.
    unsafe {
        const HUGE_PAGE: usize = 2 << 20;
        libc::mallopt(libc::M_ARENA_MAX, 1);
        let p = std::hint::black_box(libc::malloc(HUGE_HEAP)) as usize;
        if p == 0 {
            return;
        }
        let start = (p + HUGE_PAGE - 1) & !(HUGE_PAGE - 1);
        let end = (p + HUGE_HEAP) & !(HUGE_PAGE - 1);
        if end > start {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
        libc::free(p as *mut libc::c_void);
        // the head [p, start): a block of start − p bytes of chunk (glibc: the request plus its
        // 8-byte size field, in 16-byte units; p and start are 16-byte aligned) cut from the
        // top, which begins at p again, leaves the top's next block at `start`
        let head = start - p;
        if head >= 32 {
            // black_box: the block is never used, and the compiler may otherwise drop the
            // allocation altogether (it did: the page faults stayed those without it)
            let q = std::hint::black_box(libc::malloc(head - 8)) as usize;
            if q != p {
                // served from elsewhere (a free block of that size): nothing gained, given back
                libc::free(q as *mut libc::c_void);
            }
        }
    }
}
