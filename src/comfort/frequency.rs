//! The vibration frequency of a record (docs/model.md §4): the largest peak
//! of its amplitude spectrum, located on an FFT and refined on the exact DTFT.

use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// Reusable FFT plan and buffers for [`vibration_frequency_hz`].
#[derive(Default)]
pub struct SpectrumWorkspace {
    planner: RealFftPlanner<f64>,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

/// |DTFT| of `x − mean` at `N` frequencies in one pass (interleaved
/// Goertzel recurrences, so that their latency chains overlap).
fn dtft_mag<const N: usize>(x: &[f64], mean: f64, f_hz: [f64; N], dt_s: f64) -> [f64; N] {
    let c: [f64; N] = f_hz.map(|f| 2.0 * (2.0 * std::f64::consts::PI * f * dt_s).cos());
    #[cfg(target_arch = "x86_64")]
    let (s1, s2) = if crate::solver::discrete::has_avx2_fma() {
        // SAFETY: the features were detected.
        unsafe { goertzel_avx(x, mean, &c) }
    } else {
        goertzel(x, mean, &c)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let (s1, s2) = goertzel(x, mean, &c);
    std::array::from_fn(|i| {
        (s1[i] * s1[i] + s2[i] * s2[i] - c[i] * s1[i] * s2[i])
            .max(0.0)
            .sqrt()
    })
}

/// The Goertzel recurrences `s_n = u_n + c·s_{n−1} − s_{n−2}` for N
/// coefficients at once; returns the last two states.
#[inline(always)]
fn goertzel<const N: usize>(x: &[f64], mean: f64, c: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (mut s1, mut s2) = ([0.0_f64; N], [0.0_f64; N]);
    for &v in x {
        let u = v - mean;
        for i in 0..N {
            let s0 = u + c[i] * s1[i] - s2[i];
            s2[i] = s1[i];
            s1[i] = s0;
        }
    }
    (s1, s2)
}

/// [`goertzel`] compiled for AVX2/FMA (the N chains vectorize).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn goertzel_avx<const N: usize>(x: &[f64], mean: f64, c: &[f64; N]) -> ([f64; N], [f64; N]) {
    goertzel(x, mean, c)
}

/// The vertex of the parabola through (−h, ym), (0, y0), (h, yp), as a
/// shift in units of h, clamped to ±1 (0 when not a maximum).
fn vertex(ym: f64, y0: f64, yp: f64) -> f64 {
    let d = ym - 2.0 * y0 + yp;
    if d < 0.0 {
        (0.5 * (ym - yp) / d).clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The vibration frequency (docs/model.md §4): the frequency of the largest peak of
/// the amplitude spectrum of `x` (mean removed), Hz. The peak is located on a
/// zero-padded FFT (to a power of two) and refined on the exact DTFT by successive parabolic
/// fits to better than 1e-4 Hz. Returns 0 for a constant record.
pub fn vibration_frequency_hz(x: &[f64], dt_s: f64, ws: &mut SpectrumWorkspace) -> f64 {
    let n = x.len();
    if n < 4 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let nfft = n.next_power_of_two();
    let fft = ws.planner.plan_fft_forward(nfft);
    ws.input.clear();
    ws.input.extend(x.iter().map(|v| v - mean));
    ws.input.resize(nfft, 0.0);
    ws.output.resize(nfft / 2 + 1, Complex::new(0.0, 0.0));
    ws.scratch
        .resize(fft.get_scratch_len(), Complex::new(0.0, 0.0));
    if fft
        .process_with_scratch(&mut ws.input, &mut ws.output, &mut ws.scratch)
        .is_err()
    {
        return 0.0;
    }
    let (kmax, mag) = ws
        .output
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| (k, c.norm_sqr()))
        .fold(
            (0, 0.0),
            |best, cur| if cur.1 > best.1 { cur } else { best },
        );
    if mag <= 0.0 {
        return 0.0;
    }
    let df = 1.0 / (nfft as f64 * dt_s);
    // Parabolic interpolation on the FFT bins; then one pass of the exact
    // DTFT on 12 points df/8 apart around it (the largest and a parabola
    // through its neighbours), then one pass at ±df/64: the location error
    // falls far below 1e-3 Hz.
    let mag = |k: usize| ws.output.get(k).map_or(0.0, |c| c.norm());
    let mut f0 = if kmax >= 1 && kmax + 1 < ws.output.len() {
        (kmax as f64 + vertex(mag(kmax - 1), mag(kmax), mag(kmax + 1))) * df
    } else {
        kmax as f64 * df
    };
    let h = df / 8.0;
    let grid: [f64; 12] = std::array::from_fn(|i| (f0 + (i as f64 - 5.5) * h).max(0.0));
    let y = dtft_mag(x, mean, grid, dt_s);
    let best = (1..11).max_by(|&a, &b| y[a].total_cmp(&y[b])).unwrap_or(5);
    f0 = (grid[best] + vertex(y[best - 1], y[best], y[best + 1]) * h).max(0.0);
    let h = df / 64.0;
    let [ym, y0, yp] = dtft_mag(x, mean, [(f0 - h).max(0.0), f0, f0 + h], dt_s);
    f0 = (f0 + vertex(ym, y0, yp) * h).max(0.0);
    f0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn frequency_of_a_decaying_sine() {
        // x = e^{−σt} sin(2πf t): the amplitude spectrum peaks at
        // √(f² − (σ/2π)²)·… — for light damping close to f; use σ small and
        // a long record so that the peak is at f within 1e-3 Hz.
        let dt = 1e-3;
        for f in [1.3712, 2.05, 5.551] {
            let x: Vec<f64> = (0..20_000)
                .map(|k| {
                    let t = k as f64 * dt;
                    (-0.02 * t).exp() * (2.0 * PI * f * t).sin()
                })
                .collect();
            let mut ws = SpectrumWorkspace::default();
            let got = vibration_frequency_hz(&x, dt, &mut ws);
            assert!((got - f).abs() < 2e-3, "{got} vs {f}");
        }
        // A pure sine over whole periods: exact.
        let x: Vec<f64> = (0..8000)
            .map(|k| (2.0 * PI * 2.5 * k as f64 * 1e-3).sin())
            .collect();
        let got = vibration_frequency_hz(&x, 1e-3, &mut SpectrumWorkspace::default());
        assert!((got - 2.5).abs() < 1e-3, "{got}");
    }
}
