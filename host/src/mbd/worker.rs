//! A second core for the element loops of one Newton iterate.
//!
//! A mooring line's residual (internal forces, buoyancy, seabed, Morison, inertia) is ≈ 60 % of
//! a moored run's time and is evaluated once per Newton iterate, tens of thousands of times a
//! run, a few µs of work each time. A scoped thread costs ≈ 55 µs to spawn and join on this
//! machine, so [`join`] hands the second half of a loop to one persistent worker instead: the
//! hand-over is an atomic epoch (≈ 0.13 µs round trip while the worker spins), the worker spins
//! for [`SPIN`] after each job and then sleeps until the next one (`park`/`unpark`).
//!
//! Results do not depend on the split: callers compute each element's contribution into its
//! own slot and sum the slots into the global vector afterwards, in element order, on the
//! calling thread. Where a loop is split adapts to the cores' progress ([`Balance`]). [`join`]
//! runs both halves on the caller when the worker is busy (another thread's loop, e.g. `cargo
//! test`'s threads or a Python sweep's thread pool — and then for the next [`CONTENDED_SKIP`]
//! joins of any thread), when the machine has one core, when `HYDROFMU_THREADS=1` is set,
//! after [`set_enabled`]`(false)` (`hydrofmu sweep` running several cases at once), or in a
//! process forked from one that had started the worker (the child has no worker thread) — the
//! same bits either way.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::Thread;
use std::time::{Duration, Instant};

/// How long the worker spins for the next job before it sleeps (default 200 µs: longer than the
/// linear solve and the bookkeeping between two element loops of a Newton iterate).
pub const SPIN: Duration = Duration::from_micros(200);

/// A posted job: the closure's data pointer and the function that runs it.
type Job = (*mut (), unsafe fn(*mut ()));

/// The job slot shared with the worker: a type-erased `FnOnce` on the caller's stack.
struct Shared {
    /// Incremented by the caller for each job.
    posted: AtomicU64,
    /// Set to `posted` by the worker when the job has run.
    done: AtomicU64,
    /// True while the worker is (about to be) parked.
    sleeping: AtomicBool,
    /// Set when the job panicked.
    panicked: AtomicBool,
    /// Held by the one caller that owns the worker for a job.
    busy: AtomicBool,
    /// The job: its data pointer and the function that runs it.
    job: UnsafeCell<Option<Job>>,
}

// SAFETY: `job` is written only by the caller that holds `busy`, before it publishes the job
// with a release store on `posted`, and read only by the worker after its acquire load of
// `posted`; the caller does not touch it again before the worker's release store on `done`.
unsafe impl Sync for Shared {}
// SAFETY: as for `Sync`: the job's pointer is only dereferenced under that protocol.
unsafe impl Send for Shared {}

struct Worker {
    shared: Arc<Shared>,
    thread: Thread,
}

static WORKER: OnceLock<Option<Worker>> = OnceLock::new();

/// False after [`set_enabled`]`(false)`: every [`join`] then runs on its caller.
static ENABLED: AtomicBool = AtomicBool::new(true);

/// Joins that run on their caller after one found the worker busy (default 4096: ≈ 0.3 s of a
/// moored run's element loops; any contention meanwhile starts the count again).
pub const CONTENDED_SKIP: u32 = 4096;

/// Joins still to run on their caller ([`CONTENDED_SKIP`]).
static SKIP: AtomicU32 = AtomicU32::new(0);

/// Turns the worker on or off for the whole process (default on). `hydrofmu sweep` turns it
/// off when it runs several cases at once: they keep the cores busy themselves.
pub fn set_enabled(on: bool) {
    ENABLED.store(on, Ordering::Relaxed);
}

/// The worker, started on first use; `None` on one core or with `HYDROFMU_THREADS=1`.
fn worker() -> Option<&'static Worker> {
    WORKER
        .get_or_init(|| {
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            let wanted = std::env::var("HYDROFMU_THREADS")
                .ok()
                .and_then(|s| s.trim().parse::<usize>().ok())
                .unwrap_or(2);
            if cores < 2 || wanted < 2 {
                return None;
            }
            let shared = Arc::new(Shared {
                posted: AtomicU64::new(0),
                done: AtomicU64::new(0),
                sleeping: AtomicBool::new(false),
                panicked: AtomicBool::new(false),
                busy: AtomicBool::new(false),
                job: UnsafeCell::new(None),
            });
            // a child forked after this has no worker thread: it must not post jobs to one
            #[cfg(unix)]
            // SAFETY: registers a plain `extern "C"` function that only stores an atomic.
            unsafe {
                libc::pthread_atfork(None, None, Some(off_in_child));
            }
            let s = shared.clone();
            let handle = std::thread::Builder::new()
                .name("hydrofmu-elements".into())
                .spawn(move || serve(&s))
                .ok()?;
            Some(Worker {
                shared,
                thread: handle.thread().clone(),
            })
        })
        .as_ref()
}

/// The worker off in a process forked from one that has it (`pthread_atfork` child handler).
#[cfg(unix)]
extern "C" fn off_in_child() {
    ENABLED.store(false, Ordering::Relaxed);
}

/// The worker's loop: wait for a job (spin, then sleep), run it, report it done.
fn serve(s: &Shared) {
    let mut seen = 0;
    loop {
        let start = Instant::now();
        let mut spins = 0u32;
        let posted = loop {
            let p = s.posted.load(Ordering::Acquire);
            if p != seen {
                break p;
            }
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(256) && start.elapsed() > SPIN {
                s.sleeping.store(true, Ordering::SeqCst);
                if s.posted.load(Ordering::SeqCst) == seen {
                    std::thread::park();
                }
                s.sleeping.store(false, Ordering::SeqCst);
            } else {
                std::hint::spin_loop();
            }
        };
        seen = posted;
        // SAFETY: see `Shared`: the caller wrote the job before publishing `posted`.
        if let Some((data, run)) = unsafe { (*s.job.get()).take() } {
            // SAFETY: `run` is the trampoline of the closure behind `data`, which lives until
            // the caller sees `done`.
            if catch_unwind(AssertUnwindSafe(|| unsafe { run(data) })).is_err() {
                s.panicked.store(true, Ordering::Relaxed);
            }
        }
        s.done.store(posted, Ordering::Release);
    }
}

/// Runs `a` on the calling thread and `b` on the worker, and returns when both have run (both on
/// the caller when the worker is unavailable or busy). A panic in either is resumed here after
/// both have finished. Returns true when `b` was done before `a` (false when both ran here).
pub fn join<A: FnOnce(), B: FnOnce() + Send>(a: A, b: B) -> bool {
    let w = if ENABLED.load(Ordering::Relaxed) {
        worker()
    } else {
        None
    };
    let Some(w) = w else {
        a();
        b();
        return false;
    };
    let s = &*w.shared;
    // after another thread found the worker busy, several solvers run at once (a Python
    // sweep's thread pool, `cargo test`): they keep the cores busy themselves, and a spinning
    // worker would only take time from them, so [`CONTENDED_SKIP`] joins run here
    let skip = SKIP.load(Ordering::Relaxed);
    if skip > 0 {
        SKIP.store(skip - 1, Ordering::Relaxed);
        a();
        b();
        return false;
    }
    if s.busy
        .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
        .is_err()
    {
        SKIP.store(CONTENDED_SKIP, Ordering::Relaxed);
        a();
        b();
        return false;
    }
    let mut b = Some(b);
    unsafe fn trampoline<B: FnOnce()>(data: *mut ()) {
        // SAFETY: `data` is the `Option<B>` of `join`'s frame, alive until `done`.
        let b = unsafe { &mut *(data as *mut Option<B>) };
        if let Some(f) = b.take() {
            f();
        }
    }
    // SAFETY: we hold `busy`; the worker has finished the previous job (`done == posted`).
    unsafe {
        *s.job.get() = Some((
            (&mut b as *mut Option<B>).cast::<()>(),
            trampoline::<B> as unsafe fn(*mut ()),
        ));
    }
    let ticket = s.posted.load(Ordering::Relaxed) + 1;
    s.posted.store(ticket, Ordering::SeqCst);
    if s.sleeping.load(Ordering::SeqCst) {
        w.thread.unpark();
    }
    /// Waits for the worker's job even when `a` unwinds: `b` borrows this frame.
    struct Wait<'a>(&'a Shared, u64);
    impl Drop for Wait<'_> {
        fn drop(&mut self) {
            let mut spins = 0u32;
            while self.0.done.load(Ordering::Acquire) != self.1 {
                spins = spins.wrapping_add(1);
                if spins.is_multiple_of(1024) {
                    std::thread::yield_now();
                } else {
                    std::hint::spin_loop();
                }
            }
            self.0.busy.store(false, Ordering::Release);
        }
    }
    let wait = Wait(s, ticket);
    a();
    let worker_first = s.done.load(Ordering::Acquire) == ticket;
    drop(wait);
    if s.panicked.swap(false, Ordering::Relaxed) {
        panic!("a job on the element worker thread panicked");
    }
    worker_first
}

/// Where a loop is split between the two cores ([`split_mut`]): the number of items the caller
/// takes, adapted after each call by one item toward the side that finished first, so that
/// both finish together however the work or the cores' speeds differ along the loop. Each core
/// keeps nearly the same items from call to call, and with them their data in its cache.
#[derive(Debug, Default)]
pub struct Balance(AtomicUsize);

impl Balance {
    /// A loop not split yet (its first call splits it in halves).
    pub const fn new() -> Balance {
        Balance(AtomicUsize::new(0))
    }
}

impl Clone for Balance {
    fn clone(&self) -> Self {
        Balance(AtomicUsize::new(self.0.load(Ordering::Relaxed)))
    }
}

/// A buffer a mesh keeps for its shared element loops, so that a Newton iterate allocates
/// nothing: filled with `init` at each use ([`Scratch::with`]). Behind a mutex so that the mesh
/// stays `Sync`; the caller locks it once per loop and nothing else contends for it. A clone
/// starts empty.
#[derive(Debug)]
pub struct Scratch<T>(Mutex<Vec<T>>);

impl<T> Scratch<T> {
    /// An empty buffer.
    pub const fn new() -> Scratch<T> {
        Scratch(Mutex::new(Vec::new()))
    }
}

impl<T> Default for Scratch<T> {
    fn default() -> Self {
        Scratch::new()
    }
}

impl<T> Clone for Scratch<T> {
    fn clone(&self) -> Self {
        Scratch::new()
    }
}

impl<T: Clone> Scratch<T> {
    /// Runs `f` on the buffer holding `n` copies of `init` (its allocation kept across calls).
    pub fn with<R>(&self, n: usize, init: T, f: impl FnOnce(&mut [T]) -> R) -> R {
        let mut v = self.0.lock().unwrap_or_else(|e| e.into_inner());
        v.clear();
        v.resize(n, init);
        f(&mut v)
    }
}

/// Runs `f(first, part)` on two consecutive parts of `items`: the first on the caller, the
/// second on the worker ([`join`]), split where `balance` says (half of them at first);
/// `first` is the index of the part's first item. Each part has at least `min_part` items;
/// fewer than `2 · min_part` items run on the caller alone. Each item is visited exactly once.
pub fn split_mut<T: Send, F: Fn(usize, &mut [T]) + Sync>(
    items: &mut [T],
    min_part: usize,
    balance: &Balance,
    f: F,
) {
    let n = items.len();
    let min_part = min_part.max(1);
    if n < 2 * min_part {
        f(0, items);
        return;
    }
    let kept = balance.0.load(Ordering::Relaxed);
    let mid = if kept == 0 { n / 2 } else { kept }.clamp(min_part, n - min_part);
    let (lo, hi) = items.split_at_mut(mid);
    let f = &f;
    let worker_first = join(|| f(0, lo), move || f(mid, hi));
    let next = if worker_first { mid - 1 } else { mid + 1 };
    balance
        .0
        .store(next.clamp(min_part, n - min_part), Ordering::Relaxed);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both halves run, each once, on disjoint parts; the result equals the serial loop's, for
    /// many consecutive jobs (the epoch hand-over) and from several threads at once (the busy
    /// fallback).
    #[test]
    fn test_worker_split_matches_serial_loop() {
        let serial: Vec<f64> = (0..1000).map(|i| (i as f64).sqrt() * 3.0).collect();
        std::thread::scope(|sc| {
            for _ in 0..3 {
                sc.spawn(|| {
                    let balance = Balance::default();
                    for _ in 0..2000 {
                        let mut v = vec![0.0; 1000];
                        split_mut(&mut v, 8, &balance, |first, part| {
                            for (k, x) in part.iter_mut().enumerate() {
                                *x += ((first + k) as f64).sqrt() * 3.0;
                            }
                        });
                        assert_eq!(v, serial);
                    }
                });
            }
        });
    }

    /// A panic on the worker reaches the caller, and the worker takes jobs afterwards.
    #[test]
    fn test_worker_panic_is_resumed_on_the_caller() {
        let r = catch_unwind(|| {
            join(|| {}, || panic!("boom"));
        });
        // without a worker (one core) the panic comes from the caller's own call of `b`
        assert!(r.is_err());
        let mut v = [0u8; 64];
        split_mut(&mut v, 1, &Balance::default(), |first, part| {
            for (k, x) in part.iter_mut().enumerate() {
                *x = (first + k) as u8;
            }
        });
        assert!(v.iter().enumerate().all(|(k, &x)| x as usize == k));
    }
}
