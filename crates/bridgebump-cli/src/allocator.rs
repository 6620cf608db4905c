//! The allocator's settings for one command's lifetime (docs/benchmarks.md
//! "Measured roads"). A command allocates and frees buffers of 0.1–10 MB
//! one after another (a profile's points, its envelope, the simplified
//! road, the time-line, the run's record); glibc serves each from a fresh
//! `mmap` and returns it at `free`, so every one is faulted in page by page
//! again — a third of the page faults of `run --profile` on a 1 km road,
//! 8 ms of its 55. Raising the mmap and trim thresholds to 32 MiB (glibc's
//! ceiling) keeps freed memory in the heap for the next buffer. Buffers
//! above 32 MiB (a 10 M-sample file's text) are mapped as before.

/// Applies the settings (glibc on Linux; elsewhere nothing).
pub fn tune() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // glibc's <malloc.h>.
        const M_TRIM_THRESHOLD: i32 = -1;
        const M_MMAP_THRESHOLD: i32 = -3;
        const THRESHOLD_BYTES: i32 = 32 << 20;
        unsafe extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        // SAFETY: mallopt only changes two of glibc's malloc parameters,
        // before any thread is started; a refused value (0) leaves glibc's
        // default, which is as correct.
        unsafe {
            mallopt(M_MMAP_THRESHOLD, THRESHOLD_BYTES);
            mallopt(M_TRIM_THRESHOLD, THRESHOLD_BYTES);
        }
    }
}
