//! The element worker (`hydrofmu_host::mbd::worker`) in a process of its own, so that no other
//! test's loops compete for it: the second part of a join runs on another thread when the
//! machine has two cores, loops give the serial loop's values over many hand-overs (spinning and
//! after the worker has gone to sleep), a forked child's joins run on it, a panic there reaches
//! the caller, and after two threads contend for it the joins run on their callers until the
//! contention has passed.

use hydrofmu_host::mbd::worker::{join, split_mut, Balance, CONTENDED_SKIP};
use std::thread::ThreadId;
use std::time::Duration;

/// The thread that ran `b` of a join, and whether it finished first.
fn who_runs_b() -> (ThreadId, bool) {
    let mut id = None;
    let first = join(|| {}, || id = Some(std::thread::current().id()));
    (id.expect("b ran"), first)
}

fn two_cores() -> bool {
    std::thread::available_parallelism().map_or(1, |n| n.get()) >= 2
        && std::env::var("HYDROFMU_THREADS").map_or(true, |v| v.trim() != "1")
}

#[test]
fn test_worker_hand_over_results_panic_and_contention() {
    let me = std::thread::current().id();
    // 1. the second part runs on the worker (with two cores)
    let (b, _) = who_runs_b();
    if two_cores() {
        assert_ne!(b, me, "with two cores the worker runs the second part");
    } else {
        assert_eq!(b, me);
        eprintln!("one core (or HYDROFMU_THREADS=1): the worker is off, every join runs here");
    }

    // 2. the values of the serial loop, whatever the split, over many hand-overs; a pause longer
    // than the worker's spin makes it sleep, and the next job wakes it
    let serial: Vec<f64> = (0..997).map(|i| (i as f64 * 0.1).sin()).collect();
    let balance = Balance::new();
    for round in 0..3000 {
        if round % 1000 == 999 {
            std::thread::sleep(Duration::from_millis(5));
        }
        let mut v = vec![0.0; 997];
        split_mut(&mut v, 5, &balance, |first, part| {
            for (k, x) in part.iter_mut().enumerate() {
                *x = ((first + k) as f64 * 0.1).sin();
            }
        });
        assert_eq!(v, serial, "round {round}");
    }

    // 2b. a child forked now has no worker thread: its joins run on it
    #[cfg(unix)]
    forked_child_joins_complete();

    // 3. a panic on the worker is resumed on the caller, and the worker takes jobs afterwards
    let r = std::panic::catch_unwind(|| join(|| {}, || panic!("boom")));
    assert!(r.is_err());
    let (b, _) = who_runs_b();
    assert_eq!(b != me, two_cores());

    // 4. two threads at once: the joins step aside while they contend
    if two_cores() {
        contention_steps_aside(me);
    }
}

/// A child forked from a process whose worker runs has no worker thread: 1000 joins complete
/// on the child (an alarm ends it with SIGALRM if a join waits for a worker that is not there).
#[cfg(unix)]
fn forked_child_joins_complete() {
    // SAFETY: the child only runs joins of plain closures and `_exit`s.
    let pid = unsafe { libc::fork() };
    assert!(pid >= 0, "fork");
    if pid == 0 {
        // SAFETY: sets an alarm for this process.
        unsafe { libc::alarm(5) };
        let mut sum = 0u64;
        let mut other = 0u64;
        for i in 0..1000 {
            join(|| sum += i, || other += 1);
        }
        let code = if sum == 499_500 && other == 1000 {
            0
        } else {
            1
        };
        // SAFETY: ends the forked child without running the parent's exit handlers.
        unsafe { libc::_exit(code) };
    }
    let mut status = 0;
    // SAFETY: waits for the child just forked.
    unsafe { libc::waitpid(pid, &mut status, 0) };
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "the forked child's joins did not complete (status {status})"
    );
}

/// Two threads at once: the one that finds the worker busy runs both parts itself, and the
/// next CONTENDED_SKIP joins of any thread run on their callers; then the worker is back.
fn contention_steps_aside(me: ThreadId) {
    let mut contended = false;
    for _ in 0..200 {
        let other = std::thread::spawn(|| {
            let t = std::thread::current().id();
            (0..200).any(|_| {
                let (b, _) = who_runs_b();
                b == t
            })
        });
        for _ in 0..200 {
            join(
                || std::thread::sleep(Duration::from_micros(50)),
                || std::thread::sleep(Duration::from_micros(50)),
            );
        }
        if other.join().expect("other thread") {
            contended = true;
            break;
        }
    }
    assert!(contended, "two threads never met at the worker");
    let (b, _) = who_runs_b();
    assert_eq!(
        b, me,
        "right after contention the joins run on their callers"
    );
    for _ in 0..CONTENDED_SKIP {
        join(|| {}, || {});
    }
    let (b, _) = who_runs_b();
    assert_ne!(
        b, me,
        "after CONTENDED_SKIP joins the worker takes jobs again"
    );
}
