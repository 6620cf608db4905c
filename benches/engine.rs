//! Benchmarks of the engine on the paper's cases (issue 2: one `run` of
//! Case II, 8 s at 1 ms).

use bridgebump::paper;
use bridgebump::solver::{Observer, Sample, simulate};

fn main() {
    divan::main();
}

struct Sink(f64);
impl Observer for Sink {
    fn sample(&mut self, s: &Sample<'_>) {
        self.0 += s.rider_acc_m_s2() + s.tire_force_dynamic_n(0) + s.tire_force_dynamic_n(1);
    }
}

/// The solver alone: Case II, 8 s at dt = 1 ms, rider acceleration and tire
/// forces read at every sample.
#[divan::bench]
fn simulate_case_two(bencher: divan::Bencher) {
    let case = paper::case_two_slab().resolve().unwrap();
    let model = case.model().unwrap();
    let drive = case.drive();
    bencher.bench_local(|| {
        let mut sink = Sink(0.0);
        simulate(&model, &drive, &mut sink).unwrap();
        divan::black_box(sink.0)
    });
}

/// A whole `run` of Case II: simulation, Wk weighting, running RMS/MTVV,
/// vibration frequency (no MSDV).
#[divan::bench]
fn run_case_two_metrics(bencher: divan::Bencher) {
    let case = paper::case_two_slab().resolve().unwrap();
    let drive = case.drive();
    let mut ev = case.evaluator(false).unwrap();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// Preparing a model (state spaces and dt exponentials of every configuration).
#[divan::bench]
fn prepare_model(bencher: divan::Bencher) {
    let case = paper::case_one_step().resolve().unwrap();
    bencher.bench_local(|| divan::black_box(case.model().unwrap()));
}
