//! Test support shared by the workspace: a counting allocator that proves a hot path allocates
//! nothing.
//!
//! Install it in a test binary and wrap the code under test:
//!
//! ```
//! use linkwork_geometry::testing::{CountingAllocator, allocations_during};
//!
//! #[global_allocator]
//! static ALLOCATOR: CountingAllocator = CountingAllocator;
//!
//! fn main() {
//!     let x = linkwork_geometry::Pose::translation_xyz(1.0, 2.0, 3.0);
//!     assert_eq!(allocations_during(|| { std::hint::black_box(x * x); }), 0);
//!     assert!(allocations_during(|| { std::hint::black_box(vec![1u8; 8]); }) > 0);
//! }
//! ```
//!
//! Counts are kept per thread, so tests running in parallel do not disturb each other.
//! Without the allocator installed, [`allocations_during`] panics rather than report 0.

// The allocator must implement the `unsafe` trait `GlobalAlloc`; it only forwards to `System`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// A global allocator that forwards to [`System`] and counts allocations of the current thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

fn bump() {
    // `try_with`: during thread teardown the counter may be gone; such allocations are not ours.
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards to `System` with the caller's arguments unchanged; the counter is
// a thread-local `Cell` whose access neither allocates nor unwinds.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The number of allocations (including reallocations) the current thread made while running
/// `f`.
///
/// # Panics
/// If [`CountingAllocator`] is not the global allocator: every call first makes one allocation
/// of its own and checks that it was counted, so a test can never pass on a counter that does
/// not count.
pub fn allocations_during<F: FnOnce()>(f: F) -> usize {
    let probe = COUNT.with(Cell::get);
    drop(std::hint::black_box(Box::new(0_u64)));
    assert!(
        COUNT.with(Cell::get) > probe,
        "allocations_during: the CountingAllocator is not installed; add \
         `#[global_allocator] static ALLOCATOR: CountingAllocator = CountingAllocator;` to the test"
    );
    let before = COUNT.with(Cell::get);
    f();
    COUNT.with(Cell::get) - before
}

#[cfg(test)]
mod tests {
    use super::allocations_during;

    /// The library's own test binary does not install the counting allocator: the probe must
    /// notice (the positive control of every no-allocation test).
    #[test]
    #[should_panic(expected = "the CountingAllocator is not installed")]
    fn without_the_allocator_installed_counting_refuses() {
        allocations_during(|| {});
    }
}
