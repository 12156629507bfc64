//! Memory an FMU library builds once and frees when the host unloads it.
//!
//! The variable tables and the generated model descriptions are built on first use and shared
//! by every instance of the process, as a `OnceLock` would. A `OnceLock` in a shared library is
//! never dropped, though: a host that loads the FMU, instantiates it, frees it and unloads it in
//! a loop (fmpy's `simulate_fmu` over a design of experiments) lost them at every unload, about
//! 80 KB a call. An [`UntilUnload`] cell is the same `&'static` once-cell, and
//! [`at_unload`] frees every cell that was filled, when no instance is alive. Each FMU library
//! calls [`at_unload`] from its ELF destructor (`.fini_array`, which the dynamic loader runs at
//! `dlclose` of the last handle and at process exit), written by
//! [`crate::export_fmi2!`]/[`crate::export_fmi3!`].
//!
//! Sound because a reference a cell handed out can only be used by the library's own code, and
//! that code runs no more once the loader has begun to unload it; with an instance still alive
//! (a host that exits without freeing it, or a thread still inside a call while another thread
//! exits) nothing is freed.

use std::sync::Mutex;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// Instances alive in this library (made by `Instance::new`, ended by its `Drop`).
static LIVE: AtomicUsize = AtomicUsize::new(0);

/// The cells filled so far, to be emptied at unload.
static FILLED: Mutex<Vec<&'static (dyn Empty + Sync)>> = Mutex::new(Vec::new());

/// A cell that can be emptied.
trait Empty {
    /// Drop the value; the cell is empty again (and would be filled again on the next use).
    fn empty(&self);
}

/// A once-cell whose value lives until the library is unloaded (see the module doc).
pub struct UntilUnload<T: Send + Sync + 'static> {
    value: AtomicPtr<T>,
    filling: Mutex<()>,
}

impl<T: Send + Sync + 'static> UntilUnload<T> {
    pub const fn new() -> Self {
        UntilUnload {
            value: AtomicPtr::new(std::ptr::null_mut()),
            filling: Mutex::new(()),
        }
    }

    /// The value, built by `make` on the first call (one thread builds it; the others wait).
    pub fn get_or_init(&'static self, make: impl FnOnce() -> T) -> &'static T {
        let p = self.value.load(Ordering::Acquire);
        if !p.is_null() {
            // SAFETY: a pointer from Box::into_raw below, freed only by `empty` at unload.
            return unsafe { &*p };
        }
        let _filling = self.filling.lock().unwrap_or_else(|e| e.into_inner());
        let p = self.value.load(Ordering::Acquire);
        if !p.is_null() {
            // SAFETY: as above.
            return unsafe { &*p };
        }
        let p = Box::into_raw(Box::new(make()));
        self.value.store(p, Ordering::Release);
        FILLED.lock().unwrap_or_else(|e| e.into_inner()).push(self);
        // SAFETY: just made.
        unsafe { &*p }
    }

    /// Whether the value has been built (and not yet freed).
    pub fn is_filled(&self) -> bool {
        !self.value.load(Ordering::Acquire).is_null()
    }
}

impl<T: Send + Sync + 'static> Default for UntilUnload<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Send + Sync + 'static> Empty for UntilUnload<T> {
    fn empty(&self) {
        let p = self.value.swap(std::ptr::null_mut(), Ordering::AcqRel);
        if !p.is_null() {
            // SAFETY: made by Box::into_raw in get_or_init; swapped out, so freed once.
            drop(unsafe { Box::from_raw(p) });
        }
    }
}

/// An instance was made (`Instance::new`).
pub(crate) fn instance_made() {
    LIVE.fetch_add(1, Ordering::AcqRel);
}

/// An instance was dropped.
pub(crate) fn instance_ended() {
    LIVE.fetch_sub(1, Ordering::AcqRel);
}

/// Instances alive now.
pub fn live_instances() -> usize {
    LIVE.load(Ordering::Acquire)
}

/// Free every filled [`UntilUnload`] cell, if no instance is alive; returns how many were
/// freed. Called by the library's destructor at unload (and by tests); never panics.
pub fn at_unload() -> usize {
    std::panic::catch_unwind(|| free_if_none_alive(live_instances())).unwrap_or(0)
}

/// Free every filled cell if `live` (the instances alive) is 0.
fn free_if_none_alive(live: usize) -> usize {
    if live != 0 {
        return 0;
    }
    let cells = std::mem::take(&mut *FILLED.lock().unwrap_or_else(|e| e.into_inner()));
    for c in &cells {
        c.empty();
    }
    cells.len()
}

/// The ELF destructor an FMU library runs at unload: [`at_unload`]. Written by the export
/// macros into the cdylib itself (a `#[used]` static of the library's own crate, so the linker
/// keeps it).
#[doc(hidden)]
#[macro_export]
macro_rules! free_at_unload {
    () => {
        #[cfg(target_os = "linux")]
        #[used]
        #[unsafe(link_section = ".fini_array")]
        static QSLS_FMI_FREE_AT_UNLOAD: extern "C" fn() = {
            extern "C" fn free_at_unload() {
                $crate::unload::at_unload();
            }
            free_at_unload
        };
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    static CELL: UntilUnload<Vec<u8>> = UntilUnload::new();

    #[test]
    fn a_cell_is_built_once_freed_at_unload_and_built_again_after() {
        let calls = AtomicUsize::new(0);
        let make = || {
            calls.fetch_add(1, Ordering::SeqCst);
            vec![7u8; 1000]
        };
        let a = CELL.get_or_init(make) as *const Vec<u8>;
        let b = CELL.get_or_init(make) as *const Vec<u8>;
        assert_eq!(a, b);
        assert_eq!(calls.load(Ordering::SeqCst), 1);
        // an instance alive keeps everything (the count given, not the process's: other
        // tests make instances in parallel)
        assert_eq!(free_if_none_alive(1), 0);
        assert!(CELL.is_filled());
        assert!(free_if_none_alive(0) >= 1);
        assert!(!CELL.is_filled());
        assert_eq!(CELL.get_or_init(make).len(), 1000);
        assert_eq!(calls.load(Ordering::SeqCst), 2);
    }
}
