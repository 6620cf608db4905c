//! Benchmark of the comfort pipeline on a 10-minute 1 kHz record.

use bridgebump::comfort::{Averaging, DiscreteWeighting, MetricsAccumulator, Weighting};

fn main() {
    divan::main();
}

/// Wk weighting + linear running RMS (τ = 1 s) + MTVV over 600 000 samples.
#[divan::bench]
fn wk_running_rms_10_min(bencher: divan::Bencher) {
    let dt = 1e-3;
    let x: Vec<f64> = (0..600_000)
        .map(|k| {
            let t = k as f64 * dt;
            (2.0 * std::f64::consts::PI * 1.7 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 11.0 * t).sin()
        })
        .collect();
    let w = DiscreteWeighting::new(Weighting::Wk, dt);
    bencher.bench_local(|| {
        let mut f = w.filter();
        let mut m = MetricsAccumulator::new(Averaging::Linear, 1.0, dt);
        for &a in &x {
            if let Some(y) = f.push(a) {
                m.push(y);
            }
        }
        if let Some(y) = f.finish() {
            m.push(y);
        }
        divan::black_box(m.metrics().mtvv_m_s2)
    });
}

/// The frequency search (FFT, fine grid and refinement on the exact DTFT)
/// on an 8 001-sample record (Case II's 8 s at 1 ms): a body mode at
/// 1.9 Hz and a wheel hop at 11.3 Hz, both decaying, as a rider
/// acceleration after a bump.
#[divan::bench]
fn vibration_frequency_8001(bencher: divan::Bencher) {
    let dt = 1e-3;
    let x: Vec<f64> = (0..8001)
        .map(|k| {
            let t = k as f64 * dt;
            let tau = std::f64::consts::TAU;
            (-0.6 * t).exp() * (tau * 1.9 * t).sin()
                + 0.4 * (-3.0 * t).exp() * (tau * 11.3 * t).sin()
        })
        .collect();
    let mut ws = bridgebump::comfort::SpectrumWorkspace::default();
    bencher.bench_local(|| {
        divan::black_box(bridgebump::comfort::vibration_frequency_hz(&x, dt, &mut ws))
    });
}
