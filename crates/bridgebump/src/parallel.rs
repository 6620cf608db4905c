//! Worker pools: every parallel part (sweeps, manifests, fleets) runs on a
//! pool of the threads asked for, all cores without.

use crate::error::{Error, Result};

/// The most worker threads a pool may have (a thread costs a stack and a
/// scheduler slot: 100 000 of them exhaust the machine).
pub const MAX_THREADS: usize = 1024;

/// A pool of `threads` workers (all cores without); `threads` must be 1 to
/// [`MAX_THREADS`] (the error names `threads`).
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    if let Some(n) = threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(Error::invalid(
            "threads",
            format!("give 1 to {MAX_THREADS} worker threads, got {n}"),
        ));
    }
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        b = b.num_threads(n);
    }
    b.build()
        .map_err(|e| Error::invalid("threads", e.to_string()))
}
