//! A global allocator that counts the bytes live and their peak, over the
//! system allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

pub struct Counting;

fn grew(bytes: usize) {
    let live = LIVE.fetch_add(bytes, Ordering::SeqCst) + bytes;
    PEAK.fetch_max(live, Ordering::SeqCst);
}

fn shrank(bytes: usize) {
    LIVE.fetch_sub(bytes, Ordering::SeqCst);
}

// SAFETY: every call is forwarded to `System` unchanged; the counters only
// observe the sizes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        shrank(layout.size());
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // Counted as the allocators do it: a block grows into a new one,
        // live before the old one is freed; a block shrinks in place (glibc
        // splits the chunk or remaps it, jemalloc splits the extent).
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            if new_size > layout.size() {
                grew(new_size);
                shrank(layout.size());
            } else {
                shrank(layout.size() - new_size);
            }
        }
        p
    }
}

/// The live bytes when a measurement starts.
pub struct PeakScope {
    baseline: usize,
}

impl PeakScope {
    /// Start measuring: the peak is reset to what is live now.
    pub fn start() -> Self {
        let baseline = LIVE.load(Ordering::SeqCst);
        PEAK.store(baseline, Ordering::SeqCst);
        PeakScope { baseline }
    }
}

/// The most bytes live above the scope's baseline since it started.
pub fn peak_since(scope: &PeakScope) -> usize {
    PEAK.load(Ordering::SeqCst).saturating_sub(scope.baseline)
}
