//! The registry of live instances: the addresses fmi2Instantiate handed out and
//! fmi2FreeInstance has not freed yet, each with a busy flag (a call is running on it).
//!
//! [`super::exports`] looks every non-NULL `fmi2Component` up here before it dereferences it,
//! so a stale (freed) or foreign pointer is answered with fmi2Error instead of a read of freed
//! or unmapped memory, and a second call on an instance that a call is still running on (another
//! thread, or the importer's logger calling back into the FMU) is refused instead of aliasing
//! the instance.
//!
//! Cost: one uncontended mutex lock and a lookup in a map of a few entries on entry of a call
//! and one more on exit (tens of nanoseconds; a co-simulation round of the `fmu_round` bench is
//! about 3 µs). The lock is held only for the lookup, never while a call runs, so instances on
//! different threads do not wait on each other's calls.
//!
//! A poisoned mutex (a panic while it was held, which the code below cannot cause) makes every
//! lookup fail: the calls then return fmi2Error, they never panic.
//!
//! What stays the caller's duty: the allocator may give the address of a freed instance to a
//! new one; a stale pointer equal to it then reaches the new instance — indistinguishable from
//! a valid handle, though memory-safe.

use std::collections::BTreeMap;
use std::sync::Mutex;

/// Address of a live instance → busy (a call holds it).
static LIVE: Mutex<BTreeMap<usize, bool>> = Mutex::new(BTreeMap::new());

/// Why a pointer was refused (the text follows "fmi2Component 0x… ").
const NOT_LIVE: &str = "is not a live instance of this FMU (never returned by fmi2Instantiate, \
                        or already passed to fmi2FreeInstance)";
const BUSY: &str = "is in use by another call that has not returned (a second thread, or the \
                    logger callback calling back into the FMU); FMI allows one call per \
                    instance at a time";
const POISONED: &str = "cannot be checked: the registry of live instances is unusable";

/// Adds a new instance at `addr` (not busy). `Err` only for a poisoned registry.
pub fn register(addr: usize) -> Result<(), &'static str> {
    let mut live = LIVE.lock().map_err(|_| POISONED)?;
    live.insert(addr, false);
    Ok(())
}

/// Removes the instance at `addr` so that it can be freed: `Err` (nothing removed) when it is
/// not live, a call is running on it, or the registry is poisoned.
pub fn unregister(addr: usize) -> Result<(), &'static str> {
    let mut live = LIVE.lock().map_err(|_| POISONED)?;
    match live.get(&addr) {
        None => Err(NOT_LIVE),
        Some(true) => Err(BUSY),
        Some(false) => {
            live.remove(&addr);
            Ok(())
        }
    }
}

/// Sole access to one live instance for the duration of a call: acquired by [`Busy::acquire`],
/// released when dropped. While it exists, [`unregister`] refuses the instance, so it is not
/// freed, and no other [`Busy`] for it can be acquired.
pub struct Busy(usize);

impl Busy {
    /// Marks the instance at `addr` busy: `Err` when it is not live, already busy, or the
    /// registry is poisoned.
    pub fn acquire(addr: usize) -> Result<Busy, &'static str> {
        let mut live = LIVE.lock().map_err(|_| POISONED)?;
        match live.get_mut(&addr) {
            None => Err(NOT_LIVE),
            Some(true) => Err(BUSY),
            Some(busy) => {
                *busy = true;
                Ok(Busy(addr))
            }
        }
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        // A poisoned registry leaves the flag set: every later call on the instance is refused,
        // which is the error treatment a poisoned registry gets everywhere.
        if let Ok(mut live) = LIVE.lock() {
            if let Some(busy) = live.get_mut(&self.0) {
                *busy = false;
            }
        }
    }
}

/// Reports a refused instance pointer on stderr: its logger is behind the pointer, which must
/// not be dereferenced. Write errors are ignored (nothing may panic across the C boundary).
pub fn report(call: &str, addr: usize, why: &str) {
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "hydrofmu: {call}: fmi2Component {addr:#x} {why}; fmi2Error"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Register → busy → refused twice and not freeable → released → freeable once.
    #[test]
    fn test_live_registry_states() {
        // an address no Box<Instance> can have while `x` lives (a stack slot)
        let x = 0u64;
        let a = &x as *const u64 as usize;
        assert_eq!(Busy::acquire(a).err(), Some(NOT_LIVE));
        assert_eq!(unregister(a), Err(NOT_LIVE));
        register(a).unwrap();
        let b = Busy::acquire(a).unwrap();
        assert_eq!(Busy::acquire(a).err(), Some(BUSY));
        assert_eq!(unregister(a), Err(BUSY));
        drop(b);
        drop(Busy::acquire(a).unwrap());
        assert_eq!(unregister(a), Ok(()));
        assert_eq!(unregister(a), Err(NOT_LIVE));
        assert_eq!(Busy::acquire(a).err(), Some(NOT_LIVE));
    }
}
