//! Generations of the GPU resources that bind groups hold: a number unique
//! in the process, taken whenever such a resource is created or replaced
//! (the render targets, the frame's buffers, the environment's buffers). A
//! pass set compares the generations it bound with the current ones before
//! it encodes (`renderer/pass_set.rs`), so no caller rebinds by hand and a
//! replaced resource is never confused with the one before it.

use std::sync::atomic::{AtomicU64, Ordering};

static NEXT: AtomicU64 = AtomicU64::new(1);

/// A generation no resource has had before.
pub fn next_generation() -> u64 {
    NEXT.fetch_add(1, Ordering::Relaxed)
}
