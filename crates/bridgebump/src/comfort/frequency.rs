//! The vibration frequency of a record (docs/model.md §4): the largest peak
//! of its amplitude spectrum, located on an FFT and refined on the exact DTFT.

use crate::lti::simd::{Kernel, MulAdd};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// Reusable FFT plan and buffers for [`vibration_frequency_hz`].
#[derive(Default)]
pub struct SpectrumWorkspace {
    planner: RealFftPlanner<f64>,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    /// The bins searched on the fine grid (power, bin) and the grid's
    /// points (frequency, amplitude): kept so that an evaluation allocates
    /// nothing here.
    bins: Vec<(f64, usize)>,
    fine: Vec<(f64, f64)>,
}

/// A record and its mean, whose DTFT [`dtft_mag`] takes of `x − mean`.
#[derive(Debug, Clone, Copy)]
struct Centred<'a> {
    x: &'a [f64],
    mean: f64,
}

/// |DTFT| `|Σ_k u_k e^{−iωk}|` of `u = x − mean` at `N` frequencies (Hz;
/// ω = 2πf·dt), in `S` polyphase lanes (sixteen, two registers of eight,
/// where the processor has AVX-512 — eight chains of a coefficient fill
/// its FMA units where four wait on their latency —, else four): with
/// k = mS + s, `Σ_k u_k e^{−iωk} = Σ_s e^{−iωs} Y_s(Sω)`,
/// `Y_s(θ) = Σ_m u_{mS+s} e^{−iθm}`, each `Y_s` a Goertzel recurrence over
/// the rows of S consecutive samples (`e^{−iθ(M−1)}(s_{M−1} − e^{−iθ}s_{M−2})`,
/// the factor common to the lanes dropped), four frequencies a pass.
fn dtft_mag<const N: usize>(rec: Centred<'_>, f_hz: [f64; N], dt_s: f64) -> [f64; N] {
    if crate::lti::simd::has_avx512() {
        let chains = |c: &[f64; 4]| {
            crate::lti::simd::goertzel16(rec.x, rec.mean, c)
                .unwrap_or_else(|| goertzel::<16>(rec, c))
        };
        dtft_mag_by::<N, 16>(f_hz, dt_s, chains)
    } else {
        dtft_mag_by::<N, 4>(f_hz, dt_s, |c| goertzel::<4>(rec, c))
    }
}

/// [`dtft_mag`] in `S` lanes, the chains of four coefficients by `chains`.
fn dtft_mag_by<const N: usize, const S: usize>(
    f_hz: [f64; N],
    dt_s: f64,
    chains: impl Fn(&[f64; 4]) -> Chains<S>,
) -> [f64; N] {
    let w: [f64; N] = f_hz.map(|f| 2.0 * std::f64::consts::PI * f * dt_s);
    let mut out = [0.0; N];
    for start in (0..N).step_by(4) {
        // Four at a time (a partial last pass repeats its last frequency).
        let wq: [f64; 4] = std::array::from_fn(|j| w[(start + j).min(N - 1)]);
        let c = wq.map(|w| 2.0 * (S as f64 * w).cos());
        let (s1, s2) = chains(&c);
        for j in 0..4.min(N - start) {
            let back = Complex::from_polar(1.0, -(S as f64) * wq[j]);
            // The lanes' phases e^{−iωs} by products (S of them: their
            // rounding stays near S·1e-16, far below the sums').
            let step = Complex::from_polar(1.0, -wq[j]);
            let mut phase = Complex::new(1.0, 0.0);
            let mut sum = Complex::new(0.0, 0.0);
            for s in 0..S {
                sum += (Complex::new(s1[j][s], 0.0) - back * s2[j][s]) * phase;
                phase *= step;
            }
            out[start + j] = sum.norm();
        }
    }
    out
}

/// The last two states of each chain of [`goertzel_by`].
type Chains<const S: usize> = ([[f64; S]; 4], [[f64; S]; 4]);

/// The Goertzel recurrences `s_m = u_m + c·s_{m−1} − s_{m−2}` of four
/// coefficients over the rows of `S` samples of `x − mean` (zeros past the
/// end; a chain per coefficient and lane), each step
/// `step(c, s_{m−1}, u_m − s_{m−2})` (u − s_{m−2} is off the recurrence's
/// critical path); returns the last two states of each.
#[inline(always)]
fn goertzel_by<const S: usize>(
    rec: Centred<'_>,
    c: &[f64; 4],
    step: impl Fn(f64, f64, f64) -> f64,
) -> Chains<S> {
    let (mut s1, mut s2) = ([[0.0_f64; S]; 4], [[0.0_f64; S]; 4]);
    let (rows, rest) = rec.x.as_chunks::<S>();
    let last: [f64; S] = std::array::from_fn(|s| rest.get(s).map_or(rec.mean, |v| *v));
    let tail = if rest.is_empty() {
        &[][..]
    } else {
        std::slice::from_ref(&last)
    };
    for r in rows.iter().chain(tail) {
        for j in 0..4 {
            for s in 0..S {
                // Past the end, x = mean: u = 0.
                let s0 = step(c[j], s1[j][s], (r[s] - rec.mean) - s2[j][s]);
                s2[j][s] = s1[j][s];
                s1[j][s] = s0;
            }
        }
    }
    (s1, s2)
}

/// [`goertzel_by`] as a [`Kernel`]: with fused multiply-adds where the
/// processor has them (a chain's step is then one FMA latency; the lanes
/// fill a register of eight with AVX-512, of four with AVX2), else a
/// multiply and an add.
#[derive(Clone, Copy)]
struct Goertzel<'a, const S: usize> {
    rec: Centred<'a>,
    c: &'a [f64; 4],
}

impl<const S: usize> Kernel for Goertzel<'_, S> {
    type Out = Chains<S>;
    #[inline(always)]
    fn run<M: MulAdd>(self) -> Chains<S> {
        goertzel_by::<S>(self.rec, self.c, M::mad)
    }
}

/// The chains of [`goertzel_by`] in `S` lanes, compiled for AVX2/FMA
/// where the processor has them (four lanes in production; the AVX-512
/// form of sixteen is `simd::goertzel16`).
fn goertzel<const S: usize>(rec: Centred<'_>, c: &[f64; 4]) -> Chains<S> {
    crate::lti::simd::wide(Goertzel::<S> { rec, c })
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
/// fits to better than 1e-4 Hz. Returns 0 for a constant record. The spectrum
/// stays in `ws` ([`SpectrumWorkspace::spectrum`]).
pub fn vibration_frequency_hz(x: &[f64], dt_s: f64, ws: &mut SpectrumWorkspace) -> f64 {
    match spectrum_into(x, ws) {
        Some(mean) => peak_hz(x, mean, dt_s, ws),
        None => 0.0,
    }
}

/// The vibration frequency of `x` when it is the sum `x_a + w·(x_b − x_a)`
/// of two records whose spectra `a`, `b` ([`SpectrumWorkspace::spectrum`])
/// are known: the FFT is linear, so the sum's spectrum is `a + w·(b − a)`
/// (no FFT; the refinement reads `x` as [`vibration_frequency_hz`] does).
/// Spectra of another length give [`vibration_frequency_hz`] itself.
pub fn vibration_frequency_of_sum_hz(
    x: &[f64],
    a: &[Complex<f64>],
    b: &[Complex<f64>],
    w: f64,
    dt_s: f64,
    ws: &mut SpectrumWorkspace,
) -> f64 {
    let n = x.len();
    if n < 4 || a.len() != n.next_power_of_two() / 2 + 1 || b.len() != a.len() {
        return vibration_frequency_hz(x, dt_s, ws);
    }
    ws.output.resize(a.len(), Complex::new(0.0, 0.0));
    for ((o, p), q) in ws.output.iter_mut().zip(a).zip(b) {
        *o = Complex::new(p.re + w * (q.re - p.re), p.im + w * (q.im - p.im));
    }
    let mean = crate::reduce::sum(x) / n as f64;
    peak_hz(x, mean, dt_s, ws)
}

impl SpectrumWorkspace {
    /// The spectrum of the last record [`vibration_frequency_hz`] read (its
    /// mean removed, zero-padded to a power of two N: N/2 + 1 bins; empty
    /// for fewer than 4 samples).
    pub fn spectrum(&self) -> &[Complex<f64>] {
        &self.output
    }
}

/// The FFT of `x − mean` (zero-padded to a power of two) into `ws.output`;
/// the mean, or `None` (fewer than 4 samples; `ws.output` emptied).
fn spectrum_into(x: &[f64], ws: &mut SpectrumWorkspace) -> Option<f64> {
    let n = x.len();
    if n < 4 {
        ws.output.clear();
        return None;
    }
    let mean = crate::reduce::sum(x) / n as f64;
    let nfft = n.next_power_of_two();
    let fft = ws.planner.plan_fft_forward(nfft);
    ws.input.clear();
    ws.input.extend(x.iter().map(|v| v - mean));
    ws.input.resize(nfft, 0.0);
    // Every bin is written by the FFT: only a longer buffer is filled first.
    ws.output.resize(nfft / 2 + 1, Complex::new(0.0, 0.0));
    ws.scratch
        .resize(fft.get_scratch_len(), Complex::new(0.0, 0.0));
    if fft
        .process_with_scratch(&mut ws.input, &mut ws.output, &mut ws.scratch)
        .is_err()
    {
        ws.output.clear();
        return None;
    }
    Some(mean)
}

/// Bins whose amplitude is within this fraction of the largest bin's are
/// searched on a grid four times finer: the zero-padded FFT samples the
/// DTFT about once per 1/T, and a peak half-way between two bins shows at
/// no less than 0.64 of its height (the rectangular window's scalloping).
pub const SEARCH_FRACTION: f64 = 0.6;

/// Local maxima of the fine grid within this fraction of its largest are
/// each refined on the exact DTFT, and the largest refined one is the peak
/// (two modes a few per cent apart in height can swap places between the
/// grid and the exact spectrum).
pub const CANDIDATE_FRACTION: f64 = 0.8;

/// At most this many bins are searched on the fine grid (the largest).
const MAX_SEARCH_BINS: usize = 48;

/// The frequency of the largest peak of the spectrum in `ws.output` (of
/// `x − mean`, zero-padded to `x.len().next_power_of_two()`), refined on
/// the exact DTFT of `x − mean`: the bins within [`SEARCH_FRACTION`] of the
/// largest are searched at quarter-bin spacing, every local maximum there
/// within [`CANDIDATE_FRACTION`] of the largest is refined, and the one of
/// largest exact amplitude taken (docs/model.md §4).
fn peak_hz(x: &[f64], mean: f64, dt_s: f64, ws: &mut SpectrumWorkspace) -> f64 {
    let nfft = x.len().next_power_of_two();
    // The largest bin above 0 Hz (the FFT's input is free scratch now).
    ws.input.clear();
    ws.input
        .extend(ws.output.iter().skip(1).map(|c| c.norm_sqr()));
    // Powers are ≥ 0: the largest |p| is the largest p (NaNs passed over).
    let top = crate::reduce::max_abs(&ws.input);
    if top <= 0.0 {
        return 0.0;
    }
    let df = 1.0 / (nfft as f64 * dt_s);
    let rec = Centred { x, mean };
    let fine = fine_grid(ws, rec, top, df, dt_s);
    let best_amp = fine.iter().map(|p| p.1).fold(0.0, f64::max);
    let candidate = |i: usize| {
        let a = fine[i].1;
        let left = i == 0 || fine[i - 1].1 <= a;
        let right = fine.get(i + 1).is_none_or(|q| q.1 <= a);
        left && right && a >= CANDIDATE_FRACTION * best_amp
    };
    let candidates = (0..fine.len()).filter(|&i| candidate(i)).count();
    let mut best = (f64::NEG_INFINITY, 0.0);
    for i in (0..fine.len()).filter(|&i| candidate(i)) {
        let f = refine(rec, fine[i].0, df, dt_s);
        if candidates == 1 {
            // The only candidate: its amplitude decides nothing.
            best = (0.0, f);
            break;
        }
        let [amp] = dtft_mag(rec, [f], dt_s);
        if amp > best.0 {
            best = (amp, f);
        }
    }
    ws.fine = fine;
    best.1
}

/// The exact amplitude at quarter-bin spacing about every bin within
/// [`SEARCH_FRACTION`] of the largest (`max_power`, of `ws.input`, which
/// holds the bins' powers from bin 1): `(frequency, amplitude)` sorted by
/// frequency (the bins themselves are DTFT samples: the FFT of the
/// zero-padded record), in `ws.fine`'s buffer (the caller puts it back).
fn fine_grid(
    ws: &mut SpectrumWorkspace,
    rec: Centred<'_>,
    max_power: f64,
    df: f64,
    dt_s: f64,
) -> Vec<(f64, f64)> {
    let floor = SEARCH_FRACTION * SEARCH_FRACTION * max_power;
    let mut bins = std::mem::take(&mut ws.bins);
    bins.clear();
    // Blocks of 32 bins tested at once (one vectorisable reduction), the
    // few that hold a bin above the floor then bin by bin.
    const BLOCK: usize = 32;
    for (b, block) in ws.input.chunks(BLOCK).enumerate() {
        if block.iter().fold(false, |any, &p| any | (p >= floor)) {
            let above = block.iter().enumerate().filter(|(_, p)| **p >= floor);
            bins.extend(above.map(|(i, &p)| (p, b * BLOCK + i + 1)));
        }
    }
    if bins.len() > MAX_SEARCH_BINS {
        bins.sort_by(|a, b| b.0.total_cmp(&a.0));
        bins.truncate(MAX_SEARCH_BINS);
    }
    let mut pts = std::mem::take(&mut ws.fine);
    pts.clear();
    for &(p, k) in &bins {
        pts.push((k as f64 * df, p.sqrt()));
        let f: [f64; 3] = std::array::from_fn(|j| (k as f64 + [-0.25, 0.25, 0.5][j]) * df);
        let a = dtft_mag(rec, f, dt_s);
        pts.extend(f.into_iter().zip(a));
    }
    ws.bins = bins;
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 * df);
    pts
}

/// The peak near `start_hz` (a point of the fine grid) located on the
/// exact DTFT: four points df/8 apart around it, moved by two points
/// towards the larger end until the largest is inside (at most 4 moves: ±1
/// bin), and a parabola through it and its neighbours; then one pass at
/// ±df/64: the location error falls far below 1e-3 Hz.
fn refine(rec: Centred<'_>, start_hz: f64, df: f64, dt_s: f64) -> f64 {
    let mut f0 = start_hz;
    let h = df / 8.0;
    let mut centre = f0;
    for moves in 0..=4 {
        let grid: [f64; 4] = std::array::from_fn(|i| (centre + (i as f64 - 1.5) * h).max(0.0));
        let y = dtft_mag(rec, grid, dt_s);
        let best = (0..4).max_by(|&a, &b| y[a].total_cmp(&y[b])).unwrap_or(1);
        let inner = best.clamp(1, 2);
        if best == inner || moves == 4 || grid[0] == 0.0 && best == 0 {
            f0 = (grid[inner] + vertex(y[inner - 1], y[inner], y[inner + 1]) * h).max(0.0);
            break;
        }
        centre += if best == 0 { -2.0 } else { 2.0 } * h;
    }
    let h = df / 64.0;
    let [ym, y0, yp] = dtft_mag(rec, [(f0 - h).max(0.0), f0, f0 + h], dt_s);
    (f0 + vertex(ym, y0, yp) * h).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn polyphase_goertzel_is_the_dtft() {
        // Against the direct sum Σ u_k e^{−iωk} on a pseudo-random record of
        // lengths that leave the last row short, in four, eight and
        // sixteen lanes.
        let mut seed = 3u64;
        let x: Vec<f64> = (0..8003)
            .map(|k| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 + (k as f64 * 0.01).sin()
            })
            .collect();
        for len in [4, 5, 6, 7, 9, 13, 17, 25, 8003] {
            check(&x[..len]);
        }
    }

    fn check(x: &[f64]) {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let dt = 1e-3;
        // With the lanes' own frequencies 16f·dt, 8f·dt and 4f·dt at
        // multiples of 1/2 (31.25, 62.5, 93.75, 125, 250, 500 Hz), where a
        // lane's recurrence has a double root.
        let f = [
            0.0, 0.37, 1.59, 7.3, 31.25, 49.9, 62.5, 93.75, 125.0, 250.0, 312.5, 500.0,
        ];
        let rec = Centred { x, mean };
        for (lanes, got) in [
            (4, dtft_mag_by::<12, 4>(f, dt, |c| goertzel::<4>(rec, c))),
            (8, dtft_mag_by::<12, 8>(f, dt, |c| goertzel::<8>(rec, c))),
            (16, dtft_mag_by::<12, 16>(f, dt, |c| goertzel::<16>(rec, c))),
            (0, dtft_mag(rec, f, dt)),
        ] {
            for (j, fj) in f.iter().enumerate() {
                let w = 2.0 * PI * fj * dt;
                let direct: Complex<f64> = x
                    .iter()
                    .enumerate()
                    .map(|(k, v)| (v - mean) * Complex::from_polar(1.0, -w * k as f64))
                    .sum();
                // The direct sum's own rounding is ~√n·1e-16 of Σ|u|.
                let scale: f64 = x.iter().map(|v| (v - mean).abs()).sum();
                assert!(
                    (got[j] - direct.norm()).abs() < 1e-12 * scale,
                    "{lanes} lanes, {fj} Hz: {} vs {}",
                    got[j],
                    direct.norm()
                );
            }
        }
    }

    /// |Σ (x_k − mean) e^{−2πif·k·dt}| summed directly.
    fn direct_mag(x: &[f64], f: f64, dt: f64) -> f64 {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let w = 2.0 * PI * f * dt;
        x.iter()
            .enumerate()
            .map(|(k, v)| (v - mean) * Complex::from_polar(1.0, -w * k as f64))
            .sum::<Complex<f64>>()
            .norm()
    }

    #[test]
    fn frequency_is_the_largest_peak_of_the_exact_spectrum() {
        // Two damped modes (body and wheel hop) and a step transient, each
        // mode dominating in turn: against a brute-force search of the
        // directly summed DTFT (0.01 Hz grid to 25 Hz, then golden section).
        let dt = 1e-3;
        for (a1, a2) in [(1.0, 0.3), (0.2, 1.0), (1.0, 0.93)] {
            let x: Vec<f64> = (0..8001)
                .map(|k| {
                    let t = k as f64 * dt;
                    a1 * (-0.9 * t).exp() * (2.0 * PI * 1.43 * t).sin()
                        + a2 * (-4.0 * t).exp() * (2.0 * PI * 9.71 * t + 0.4).sin()
                        + if t > 2.0 { 0.05 } else { 0.0 }
                })
                .collect();
            let (mut best, mut fb) = (0.0, 0.0);
            for i in 1..2500 {
                let f = i as f64 * 0.01;
                let m = direct_mag(&x, f, dt);
                if m > best {
                    (best, fb) = (m, f);
                }
            }
            let (mut lo, mut hi) = (fb - 0.01, fb + 0.01);
            let g = (5f64.sqrt() - 1.0) / 2.0;
            for _ in 0..40 {
                let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if direct_mag(&x, c, dt) > direct_mag(&x, d, dt) {
                    hi = d;
                } else {
                    lo = c;
                }
            }
            let want = 0.5 * (lo + hi);
            let got = vibration_frequency_hz(&x, dt, &mut SpectrumWorkspace::default());
            assert!((got - want).abs() < 1e-4, "{a1}, {a2}: {got} vs {want} Hz");
        }
    }

    /// Two sines whose peaks are 1–15 % apart in height and 2–10 % apart in
    /// frequency, the larger below or above: the frequency is that of the
    /// largest peak of the exact spectrum (a brute-force search of the
    /// directly summed DTFT), not of the largest FFT bin's neighbourhood.
    #[test]
    fn the_largest_of_two_close_peaks_is_found() {
        let dt = 1e-3;
        let n = 8001;
        let mut ws = SpectrumWorkspace::default();
        let mut cases = 0;
        for f1 in [1.37, 4.1, 9.7] {
            for d in [0.02, 0.05, 0.1] {
                for r in [0.01, 0.05, 0.15] {
                    for larger_above in [false, true] {
                        let f2 = f1 * (1.0 + d);
                        let (a1, a2) = if larger_above {
                            (1.0 - r, 1.0)
                        } else {
                            (1.0, 1.0 - r)
                        };
                        let x: Vec<f64> = (0..n)
                            .map(|k| {
                                let t = k as f64 * dt;
                                a1 * (2.0 * PI * f1 * t).sin()
                                    + a2 * (2.0 * PI * f2 * t + 0.7).sin()
                            })
                            .collect();
                        let want = brute_force_peak(&x, dt, 0.8 * f1, 1.2 * f2);
                        let got = vibration_frequency_hz(&x, dt, &mut ws);
                        assert!(
                            (got - want).abs() < 1e-4,
                            "f1 {f1}, +{d}, heights {a1}/{a2}: {got} vs {want} Hz"
                        );
                        cases += 1;
                    }
                }
            }
        }
        assert_eq!(cases, 54);
    }

    /// The largest |DTFT| over [lo, hi] Hz: a grid of 1/64 of the record's
    /// resolution, then golden section about the best point.
    fn brute_force_peak(x: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
        let step = 1.0 / (x.len() as f64 * dt) / 64.0;
        let (mut best, mut fb) = (0.0, lo);
        let mut f = lo;
        while f <= hi {
            let m = direct_mag(x, f, dt);
            if m > best {
                (best, fb) = (m, f);
            }
            f += step;
        }
        let (mut a, mut b) = (fb - step, fb + step);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..40 {
            let (c, d) = (b - g * (b - a), a + g * (b - a));
            if direct_mag(x, c, dt) > direct_mag(x, d, dt) {
                b = d;
            } else {
                a = c;
            }
        }
        0.5 * (a + b)
    }

    /// The frequency of a sum from the records' spectra equals the
    /// frequency of the summed record (its own FFT) to 1e-9 Hz: a body-mode
    /// record with an offset and a wheel-hop one, mixed so that either
    /// mode dominates (w = 0.3 … 4, and past the second record, w = −1.5).
    #[test]
    fn the_spectrum_of_a_sum_is_the_sum_of_spectra() {
        let dt = 1e-3;
        let rec = |f: f64, s: f64, c: f64| -> Vec<f64> {
            (0..8001)
                .map(|k| {
                    let t = k as f64 * dt;
                    c + (-s * t).exp() * (2.0 * PI * f * t).sin()
                })
                .collect()
        };
        let (xa, xb) = (rec(1.43, 0.9, 0.2), rec(9.71, 4.0, -0.1));
        let mut ws = SpectrumWorkspace::default();
        vibration_frequency_hz(&xa, dt, &mut ws);
        let sa = ws.spectrum().to_vec();
        vibration_frequency_hz(&xb, dt, &mut ws);
        let sb = ws.spectrum().to_vec();
        assert_eq!((sa.len(), sb.len()), (4097, 4097));
        let mut seen = Vec::new();
        for w in [0.3, 0.8, 1.0, 4.0, -1.5] {
            let x: Vec<f64> = xa.iter().zip(&xb).map(|(p, q)| p + w * (q - p)).collect();
            let want = vibration_frequency_hz(&x, dt, &mut SpectrumWorkspace::default());
            let got = vibration_frequency_of_sum_hz(&x, &sa, &sb, w, dt, &mut ws);
            assert!((got - want).abs() < 1e-9, "w {w}: {got} vs {want} Hz");
            seen.push(want.round());
        }
        // Both modes were the largest peak somewhere.
        assert!(seen.contains(&1.0) && seen.contains(&10.0), "{seen:?}");
    }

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
