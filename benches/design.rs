//! Benchmarks of the design layer: one allowable search, and a
//! 10 000-case sweep on both cores.

use bridgebump::design::{Criteria, Grid, SearchOptions, Task, allowable, run_sweep};
use bridgebump::paper;

fn main() {
    divan::main();
}

/// The allowable step of the paper's Case I (compliant roadway k = 6e6 N/m)
/// at MTVV 1.0 m/s².
#[divan::bench]
fn allowable_case_one(bencher: divan::Bencher) {
    let case = paper::case_one_step().resolve().unwrap();
    let mut ev = case.evaluator(false).unwrap();
    bencher.bench_local(|| {
        allowable(
            &case,
            &Criteria::default(),
            &mut ev,
            SearchOptions::default(),
        )
        .unwrap()
        .allowable_step_m
    });
}

/// 10 000 simulations of Case II, 8 s at 1 ms each (100 speeds × 100 slab
/// slopes), on the global rayon pool (both cores): MTVV, vibration frequency
/// and tire forces per case. Divide the time by 10 000 for the time per case.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn sweep_10000_cases(bencher: divan::Bencher) {
    let base = paper::case_two_slab().resolve().unwrap();
    let grid = Grid {
        speeds_m_s: (0..100).map(|i| 10.0 + 0.25 * i as f64).collect(),
        slab_slopes: (0..100).map(|i| 0.001 + 0.0001 * i as f64).collect(),
        ..Default::default()
    };
    let plan = grid.plan(&base).unwrap();
    bencher.bench_local(|| {
        let mut sum = 0.0;
        run_sweep(
            &plan,
            &Task::Simulate,
            None,
            512,
            |_, o| {
                if let bridgebump::design::Outcome::Run(m) = o {
                    sum += m.mtvv_m_s2;
                }
                Ok(())
            },
            |_| {},
        )
        .unwrap();
        sum
    });
}
