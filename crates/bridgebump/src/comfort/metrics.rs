//! Vibration metrics of a weighted acceleration (docs/model.md §4): overall RMS,
//! running RMS (linear and exponential), MTVV, VDV, crest factor, MSDV, the
//! ISO 2631-1 comfort reaction band (the vibration frequency is in
//! [`super::frequency`]).

/// Running-RMS averaging (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Averaging {
    /// `[1/τ ∫_{t0−τ}^{t0} a_w² dt]^½` — ISO 2631-1 eq. (1), the paper's eq. (33).
    Linear,
    /// `[1/τ ∫_{−∞}^{t0} a_w² e^{(t−t0)/τ} dt]^½`.
    Exponential,
}

crate::names::named!(Averaging { Linear => "linear", Exponential => "exponential" });

/// Streaming running RMS with integration time `tau_s`, `a_w = 0` before the
/// record. Linear averaging keeps the last τ/dt squares (a ring buffer);
/// exponential averaging keeps one number.
#[derive(Debug, Clone)]
pub struct RunningRms {
    averaging: Averaging,
    dt_over_tau: f64,
    decay: f64,
    ring: Vec<f64>,
    pos: usize,
    sum: f64,
    exp_state: f64,
}

impl RunningRms {
    /// A running RMS for sampling interval `dt_s` and integration time `tau_s`.
    pub fn new(averaging: Averaging, tau_s: f64, dt_s: f64) -> RunningRms {
        let n = ((tau_s / dt_s).round() as usize).max(1);
        RunningRms {
            averaging,
            dt_over_tau: dt_s / tau_s,
            decay: (-dt_s / tau_s).exp(),
            ring: if averaging == Averaging::Linear {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            pos: 0,
            sum: 0.0,
            exp_state: 0.0,
        }
    }

    /// Clears the history (a new record).
    pub fn reset(&mut self) {
        self.ring.fill(0.0);
        self.pos = 0;
        self.sum = 0.0;
        self.exp_state = 0.0;
    }

    /// Feeds a weighted sample; returns the running RMS at this sample.
    #[inline]
    pub fn push(&mut self, aw: f64) -> f64 {
        self.push_mean_square(aw).sqrt()
    }

    /// Feeds a weighted sample; returns the running mean square (the RMS
    /// squared, m²/s⁴) at this sample.
    #[inline]
    pub fn push_mean_square(&mut self, aw: f64) -> f64 {
        let sq = aw * aw;
        let ms = match self.averaging {
            Averaging::Linear => {
                let old = std::mem::replace(&mut self.ring[self.pos], sq);
                self.pos += 1;
                if self.pos == self.ring.len() {
                    self.pos = 0;
                    // Re-sum once a window to keep rounding from drifting.
                    self.sum = self.ring.iter().sum();
                } else {
                    self.sum += sq - old;
                }
                self.sum * self.dt_over_tau
            }
            Averaging::Exponential => {
                self.exp_state = self.exp_state * self.decay + sq * self.dt_over_tau;
                self.exp_state
            }
        };
        ms.max(0.0)
    }
}

/// The running mean square of `x0 + w·d` for every w at once: at each
/// sample it is `A + 2w·B + w²·C`, with A, B, C the running means of `x0²`,
/// `x0·d` and `d²` (the same window as [`RunningRms`]), so the MTVV of any
/// weighted sum of two records is the largest of these quadratics
/// (docs/model.md §5.1).
#[derive(Debug, Clone)]
pub struct QuadraticRms {
    /// The running means of `x0²`, `x0·d` and `d²` at every sample.
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    /// The largest of `C` for a record scaled from one of known MTVV
    /// ([`QuadraticRms::scaling`]: every quadratic is `w²·C`).
    c_only: Option<f64>,
}

impl QuadraticRms {
    /// The running means of the products of `x0` and `d` (equal lengths).
    pub fn new(x0: &[f64], d: &[f64], averaging: Averaging, tau_s: f64, dt_s: f64) -> QuadraticRms {
        QuadraticRms::in_buffers(x0, d, averaging, tau_s, dt_s, Default::default())
    }

    /// [`QuadraticRms::new`] in three given buffers (their contents are
    /// replaced; [`QuadraticRms::into_buffers`] gives them back).
    pub fn in_buffers(
        x0: &[f64],
        d: &[f64],
        averaging: Averaging,
        tau_s: f64,
        dt_s: f64,
        [mut a, mut b, mut c]: [Vec<f64>; 3],
    ) -> QuadraticRms {
        let n = ((tau_s / dt_s).round() as usize).max(1);
        let f = dt_s / tau_s;
        let decay = (-dt_s / tau_s).exp();
        let len = x0.len().min(d.len());
        let (x0, d) = (&x0[..len], &d[..len]);
        for v in [&mut a, &mut b, &mut c] {
            v.clear();
            v.resize(len, 0.0);
        }
        let products = |x: f64, y: f64| [x * x, x * y, y * y];
        let mut sum = [0.0f64; 3];
        // The same operations in the same order at every sample as one
        // running mean each (the window's first n samples add only).
        match averaging {
            Averaging::Linear => {
                let head = n.min(len);
                let (ah, at) = a.split_at_mut(head);
                let (bh, bt) = b.split_at_mut(head);
                let (ch, ct) = c.split_at_mut(head);
                let (new_h, new_t) = (x0.iter().zip(d), x0[head..].iter().zip(&d[head..]));
                for (((ak, bk), ck), (&x, &y)) in ah.iter_mut().zip(bh).zip(ch).zip(new_h) {
                    let p = products(x, y);
                    for i in 0..3 {
                        sum[i] += p[i];
                    }
                    (*ak, *bk, *ck) = (sum[0] * f, sum[1] * f, sum[2] * f);
                }
                let tail = at.iter_mut().zip(bt).zip(ct).zip(new_t);
                for ((((ak, bk), ck), (&x, &y)), (&xo, &yo)) in tail.zip(x0.iter().zip(d)) {
                    let (p, q) = (products(x, y), products(xo, yo));
                    for i in 0..3 {
                        sum[i] += p[i];
                        sum[i] -= q[i];
                    }
                    (*ak, *bk, *ck) = (sum[0] * f, sum[1] * f, sum[2] * f);
                }
            }
            Averaging::Exponential => {
                let outs = a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut());
                for (((ak, bk), ck), (&x, &y)) in outs.zip(x0.iter().zip(d)) {
                    let p = products(x, y);
                    for i in 0..3 {
                        sum[i] = sum[i] * decay + p[i] * f;
                    }
                    (*ak, *bk, *ck) = (sum[0], sum[1], sum[2]);
                }
            }
        }
        QuadraticRms {
            a,
            b,
            c,
            c_only: None,
        }
    }

    /// The three running-mean buffers, for reuse.
    pub fn into_buffers(self) -> [Vec<f64>; 3] {
        [self.a, self.b, self.c]
    }

    /// The MTVV of `w·d` for a record `d` of MTVV `mtvv_m_s2` (x0 = 0):
    /// `|w|·mtvv`.
    pub fn scaling(mtvv_m_s2: f64) -> QuadraticRms {
        QuadraticRms {
            a: Vec::new(),
            b: Vec::new(),
            c: Vec::new(),
            c_only: Some(mtvv_m_s2 * mtvv_m_s2),
        }
    }

    /// The MTVV of `x0 + w·d`, m/s²: the largest quadratic in eight lanes
    /// (the same operations, in the same order, at every sample).
    pub fn mtvv(&self, w: f64) -> f64 {
        let (tw, ww) = (2.0 * w, w * w);
        if let Some(c_max) = self.c_only {
            return (ww * c_max).max(0.0).sqrt();
        }
        const L: usize = 8;
        let (ra, ta) = self.a.as_chunks::<L>();
        let (rb, tb) = self.b.as_chunks::<L>();
        let (rc, tc) = self.c.as_chunks::<L>();
        let mut m = [0.0f64; L];
        for ((a, b), c) in ra.iter().zip(rb).zip(rc) {
            for l in 0..L {
                let v = a[l] + tw * b[l] + ww * c[l];
                m[l] = if v > m[l] { v } else { m[l] };
            }
        }
        let mut top = m.iter().copied().fold(0.0, f64::max);
        for ((a, b), c) in ta.iter().zip(tb).zip(tc) {
            let v = a + tw * b + ww * c;
            top = if v > top { v } else { top };
        }
        top.sqrt()
    }
}

/// Accumulates the metrics of one weighted record, sample by sample.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    running: RunningRms,
    dt_s: f64,
    n: usize,
    sum_sq: f64,
    sum_4: f64,
    peak: f64,
    mtvv_ms: f64,
    mtvv_time_s: f64,
    /// Scratch of [`MetricsAccumulator::record`] (squares of the record).
    scratch: Vec<f64>,
    /// The window sums' marks of [`largest_window_sum`] (scratch).
    marks: Vec<Mark>,
}

impl MetricsAccumulator {
    /// An accumulator for `dt_s` with the given running-RMS settings.
    pub fn new(averaging: Averaging, tau_s: f64, dt_s: f64) -> Self {
        MetricsAccumulator {
            running: RunningRms::new(averaging, tau_s, dt_s),
            dt_s,
            n: 0,
            sum_sq: 0.0,
            sum_4: 0.0,
            peak: 0.0,
            mtvv_ms: 0.0,
            mtvv_time_s: 0.0,
            scratch: Vec::new(),
            marks: Vec::new(),
        }
    }

    /// Starts a new record.
    pub fn reset(&mut self) {
        self.running.reset();
        self.n = 0;
        self.sum_sq = 0.0;
        self.sum_4 = 0.0;
        self.peak = 0.0;
        self.mtvv_ms = 0.0;
        self.mtvv_time_s = 0.0;
    }

    /// Feeds one weighted sample; returns its running mean square (m²/s⁴).
    #[inline]
    pub fn push(&mut self, aw: f64) -> f64 {
        let sq = aw * aw;
        self.sum_sq += sq;
        self.sum_4 += sq * sq;
        self.peak = self.peak.max(aw.abs());
        let ms = self.running.push_mean_square(aw);
        if ms > self.mtvv_ms {
            self.mtvv_ms = ms;
            self.mtvv_time_s = self.n as f64 * self.dt_s;
        }
        self.n += 1;
        ms
    }

    /// The metrics of a whole record `x` at once (the accumulator is reset
    /// first and holds the record afterwards): the same numbers as pushing
    /// every sample, to rounding, computed in independent chains — sums of
    /// squares and fourth powers and the peak in four lanes; the linear
    /// running mean square as window sums sliding over segments of at most
    /// 8τ/dt samples, four at a time, each started by a direct sum (so the
    /// rounding of the sliding sum never spans more than eight windows).
    pub fn record(&mut self, x: &[f64]) -> WeightedMetrics {
        self.reset();
        let lead = match self.running.averaging {
            Averaging::Linear => self.running.ring.len(),
            Averaging::Exponential => 0,
        };
        (self.sum_sq, self.sum_4, self.peak) = power_sums(x, lead, &mut self.scratch);
        self.n = x.len();
        let (ms, at) = match self.running.averaging {
            Averaging::Linear => {
                let (sum, at) = largest_window_sum(x.len(), lead, &self.scratch, &mut self.marks);
                (sum * self.running.dt_over_tau, at)
            }
            Averaging::Exponential => {
                let (f, decay) = (self.running.dt_over_tau, self.running.decay);
                let (mut e, mut best, mut at) = (0.0f64, 0.0f64, 0usize);
                for (k, &v) in x.iter().enumerate() {
                    e = e * decay + v * v * f;
                    if e > best {
                        best = e;
                        at = k;
                    }
                }
                (best, at)
            }
        };
        if ms > 0.0 {
            self.mtvv_ms = ms;
            self.mtvv_time_s = at as f64 * self.dt_s;
        }
        self.metrics()
    }

    /// The metrics so far.
    pub fn metrics(&self) -> WeightedMetrics {
        let dur = self.n as f64 * self.dt_s;
        let rms = if self.n > 0 {
            (self.sum_sq * self.dt_s / dur).sqrt()
        } else {
            0.0
        };
        WeightedMetrics {
            mtvv_m_s2: self.mtvv_ms.sqrt(),
            mtvv_time_s: self.mtvv_time_s,
            rms_m_s2: rms,
            vdv_m_s1_75: (self.sum_4 * self.dt_s).powf(0.25),
            peak_m_s2: self.peak,
            crest_factor: if rms > 0.0 { self.peak / rms } else { 0.0 },
        }
    }
}

/// `(Σ x², Σ x⁴, max |x|)` of `x`, each a pass in lanes
/// ([`crate::reduce`]), with `sq` set to `lead` zeros then the squares.
fn power_sums(x: &[f64], lead: usize, sq: &mut Vec<f64>) -> (f64, f64, f64) {
    sq.clear();
    sq.resize(lead, 0.0);
    sq.extend(x.iter().map(|v| v * v));
    let squares = &sq[lead..];
    (
        crate::reduce::sum(squares),
        crate::reduce::sum_of_squares(squares),
        crate::reduce::max_abs(x),
    )
}

/// Steps of a segment between two marks of [`largest_window_sum`].
const MARK_STEPS: usize = 64;

/// A mark of [`largest_window_sum`]: the four lanes' running sums and
/// largest sums after a run of [`MARK_STEPS`] steps.
type Mark = ([f64; 4], [f64; 4]);

/// The largest sum of `n` consecutive squares of a record of `len` samples
/// (zeros before the record: the window at sample k holds `x[k+1−n ..= k]`)
/// and the first k where it occurs; `sq` holds n zeros then the squares.
/// `marks` is scratch: the lanes' sums every [`MARK_STEPS`] steps, from
/// which the search for where the largest occurs replays one run only.
fn largest_window_sum(len: usize, n: usize, sq: &[f64], marks: &mut Vec<Mark>) -> (f64, usize) {
    if len == 0 {
        return (0.0, 0);
    }
    // Segments of at most 8n samples, a multiple of four of them.
    let segments = len.div_ceil(8 * n).next_multiple_of(4);
    let seg = len.div_ceil(segments);
    let bounds = |s: usize| ((s * seg).min(len), ((s + 1) * seg).min(len));
    // The window ending just before sample c0: sq[c0 .. c0 + n].
    let before = |c0: usize| crate::reduce::sum(&sq[c0..c0 + n]);
    // First the largest sum, four segments at a time, without branches,
    // marking the lanes' sums every MARK_STEPS steps; the winning
    // segment, its group's marks and the steps all its group's lanes take.
    marks.clear();
    let (mut best, mut best_seg) = (f64::NEG_INFINITY, 0usize);
    let (mut best_marks, mut best_common) = (0..0, 0usize);
    for group in (0..segments).step_by(4) {
        let se: [(usize, usize); 4] = std::array::from_fn(|l| bounds(group + l));
        let mut sum: [f64; 4] = std::array::from_fn(|l| before(se[l].0));
        let mut top = [f64::NEG_INFINITY; 4];
        let common = se.iter().map(|(s, e)| e - s).min().unwrap_or(0);
        let first = marks.len();
        // Exact-length slices: the added and the removed square of each lane.
        let add: [&[f64]; 4] = std::array::from_fn(|l| &sq[se[l].0 + n..se[l].0 + n + common]);
        let sub: [&[f64]; 4] = std::array::from_fn(|l| &sq[se[l].0..se[l].0 + common]);
        for run in (0..common).step_by(MARK_STEPS) {
            for i in run..(run + MARK_STEPS).min(common) {
                for l in 0..4 {
                    sum[l] += add[l][i] - sub[l][i];
                    top[l] = if sum[l] > top[l] { sum[l] } else { top[l] };
                }
            }
            marks.push((sum, top));
        }
        for l in 0..4 {
            for k in se[l].0 + common..se[l].1 {
                sum[l] += sq[k + n] - sq[k];
                top[l] = if sum[l] > top[l] { sum[l] } else { top[l] };
            }
            // Segments in order: a tie keeps the earlier one.
            if top[l] > best {
                (best, best_seg) = (top[l], group + l);
                (best_marks, best_common) = (first..marks.len(), common);
            }
        }
    }
    // Then where it first occurs: from the mark before the first run whose
    // largest is the best (or the segment's start), the winning segment's
    // sums again in the same order of operations (so equal to the bit).
    let lane = best_seg % 4;
    let group_marks = &marks[best_marks];
    let (c0, c1) = bounds(best_seg);
    // The runs before the one where the best is reached (all of them when
    // it is reached after the last mark, in the segment's own tail).
    let done = group_marks
        .iter()
        .position(|m| m.1[lane] == best)
        .unwrap_or(group_marks.len());
    let (mut sum, from) = match done.checked_sub(1) {
        None => (before(c0), c0),
        Some(r) => (
            group_marks[r].0[lane],
            c0 + (done * MARK_STEPS).min(best_common),
        ),
    };
    for k in from..c1 {
        sum += sq[k + n] - sq[k];
        if sum == best {
            return (best.max(0.0), k);
        }
    }
    (best.max(0.0), 0)
}

/// Metrics of a weighted acceleration record.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WeightedMetrics {
    /// Maximum transient vibration value: the largest running RMS, m/s².
    pub mtvv_m_s2: f64,
    /// When the MTVV occurs, s from the start of the record.
    pub mtvv_time_s: f64,
    /// Overall RMS over the record, m/s².
    pub rms_m_s2: f64,
    /// Vibration dose value `[∫ a_w⁴ dt]^¼`, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// Peak |a_w|, m/s².
    pub peak_m_s2: f64,
    /// Crest factor: peak / RMS.
    pub crest_factor: f64,
}

/// Motion sickness dose value `[∫ a_wf² dt]^½` (m/s^1.5) of a Wf-weighted record.
pub fn msdv_m_s1_5(wf_weighted: &[f64], dt_s: f64) -> f64 {
    (wf_weighted.iter().map(|v| v * v).sum::<f64>() * dt_s).sqrt()
}

/// ISO 2631-1:1997 Annex C.2.3 comfort reactions, as half-open ranges of the
/// overall vibration total value (m/s²); the ranges overlap as in the standard.
pub const COMFORT_BANDS: [(f64, f64, &str); 6] = [
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, f64::INFINITY, "extremely uncomfortable"),
];

/// The comfort reaction(s) whose range contains `magnitude_m_s2`, joined by
/// " / " where ranges overlap (e.g. 0.55 m/s²: "a little uncomfortable /
/// fairly uncomfortable").
pub fn comfort_band(magnitude_m_s2: f64) -> String {
    COMFORT_BANDS
        .iter()
        .filter(|(lo, hi, _)| magnitude_m_s2 >= *lo && magnitude_m_s2 < *hi)
        .map(|(_, _, s)| *s)
        .collect::<Vec<_>>()
        .join(" / ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quadratic form is the running RMS of the summed record.
    #[test]
    fn quadratic_rms_is_the_running_rms_of_the_sum() {
        // A non-zero x0, and x0 identically zero (also through the
        // shortcut `scaling`, from d's own MTVV); lengths off the lanes' width.
        let d: Vec<f64> = (0..3003)
            .map(|k| 0.3 * (k as f64 * 0.041).cos() + 0.1)
            .collect();
        for x0 in [
            (0..3003)
                .map(|k| (k as f64 * 0.013).sin())
                .collect::<Vec<f64>>(),
            vec![0.0; 3003],
        ] {
            check_quadratic(&x0, &d);
        }
    }

    fn check_quadratic(x0: &[f64], d: &[f64]) {
        for av in [Averaging::Linear, Averaging::Exponential] {
            let q = QuadraticRms::new(x0, d, av, 1.0, 1e-3);
            for w in [0.0, 0.7, -2.5, 11.0] {
                let mut r = RunningRms::new(av, 1.0, 1e-3);
                let direct = x0
                    .iter()
                    .zip(d)
                    .map(|(a, b)| r.push_mean_square(a + w * b))
                    .fold(0.0, f64::max)
                    .sqrt();
                let mut got = vec![q.mtvv(w)];
                if x0.iter().all(|&v| v == 0.0) {
                    let mut r = RunningRms::new(av, 1.0, 1e-3);
                    let of_d = d.iter().map(|&v| r.push_mean_square(v)).fold(0.0, f64::max);
                    got.push(QuadraticRms::scaling(of_d.sqrt()).mtvv(w));
                }
                for got in got {
                    assert!(
                        (got - direct).abs() <= 1e-10 * direct,
                        "{av:?} {w}: {got} vs {direct}"
                    );
                }
            }
        }
    }
    use std::f64::consts::PI;

    #[test]
    fn running_rms_of_a_sine() {
        // Linear running RMS of a constant-amplitude sine settles at A/√2
        // once τ spans whole periods.
        let dt = 1e-3;
        let mut r = RunningRms::new(Averaging::Linear, 1.0, dt);
        let mut last = 0.0;
        for k in 0..3000 {
            last = r.push(3.0 * (2.0 * PI * 5.0 * k as f64 * dt).sin());
        }
        assert!((last - 3.0 / 2f64.sqrt()).abs() < 1e-9, "{last}");
        let mut e = RunningRms::new(Averaging::Exponential, 1.0, dt);
        for k in 0..20_000 {
            last = e.push(3.0 * (2.0 * PI * 5.0 * k as f64 * dt).sin());
        }
        // Exponential averaging ripples at 2f by about 1/(4πfτ) of the mean square.
        assert!((last - 3.0 / 2f64.sqrt()).abs() < 0.04, "{last}");
    }

    #[test]
    fn whole_record_equals_sample_by_sample() {
        // A pseudo-random record with a burst (so the window sum rises and
        // falls by orders of magnitude), lengths around the window and the
        // segment sizes, both averagings: the chains in lanes give the
        // streaming accumulator's numbers to rounding, and the same sample.
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (len, tau) in [
            (1, 1.0),
            (7, 1.0),
            (999, 1.0),
            (8000, 1.0),
            (8003, 0.3),
            (60_001, 0.05),
        ] {
            let x: Vec<f64> = (0..len)
                .map(|k| {
                    let burst = if k % 5000 > 4000 { 1e3 } else { 1e-3 };
                    burst * rnd()
                })
                .collect();
            for avg in [Averaging::Linear, Averaging::Exponential] {
                let dt = 1e-3;
                let mut a = MetricsAccumulator::new(avg, tau, dt);
                for &v in &x {
                    a.push(v);
                }
                let want = a.metrics();
                let got = MetricsAccumulator::new(avg, tau, dt).record(&x);
                let close = |g: f64, w: f64| (g - w).abs() <= 1e-12 * w.abs();
                assert!(
                    close(got.mtvv_m_s2, want.mtvv_m_s2),
                    "{len} {avg:?}: {got:?} vs {want:?}"
                );
                assert!(close(got.rms_m_s2, want.rms_m_s2), "{len} {avg:?}");
                assert!(close(got.vdv_m_s1_75, want.vdv_m_s1_75), "{len} {avg:?}");
                assert_eq!(got.peak_m_s2, want.peak_m_s2);
                assert_eq!(got.mtvv_time_s, want.mtvv_time_s, "{len} {avg:?}");
            }
        }
    }

    /// Where the largest window sum first occurs, wherever it falls: a
    /// rising ramp of one window's length ending at sample p and nothing
    /// after it, so that the one largest window ends at p, with p at the
    /// start, at and beside the marks every 64 steps, at segment
    /// boundaries and in a segment's own last step (8003 samples:
    /// segments of 2001 and one of 2000): the sample-by-sample
    /// accumulator's time and value.
    #[test]
    fn the_largest_window_is_found_wherever_it_falls() {
        let (dt, n) = (1e-3, 1000);
        for p in [
            0, 1, 63, 64, 65, 127, 1999, 2000, 2001, 4001, 4002, 6002, 6003, 8002,
        ] {
            let x: Vec<f64> = (0..8003_usize)
                .map(|k| {
                    if k <= p && k + n > p {
                        1.0 + 1e-3 * (k + n - p) as f64
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut a = MetricsAccumulator::new(Averaging::Linear, 1.0, dt);
            for &v in &x {
                a.push(v);
            }
            let want = a.metrics();
            assert!(
                (want.mtvv_time_s - p as f64 * dt).abs() < 1e-12,
                "spike at {p}"
            );
            let got = MetricsAccumulator::new(Averaging::Linear, 1.0, dt).record(&x);
            assert_eq!(got.mtvv_time_s, want.mtvv_time_s, "ramp to {p}");
            assert!((got.mtvv_m_s2 - want.mtvv_m_s2).abs() <= 1e-12 * want.mtvv_m_s2);
        }
    }

    #[test]
    fn vdv_of_a_sine() {
        // ∫ (A sin ωt)⁴ dt over T = 3A⁴T/8 for whole periods.
        let dt = 1e-4;
        let mut m = MetricsAccumulator::new(Averaging::Linear, 1.0, dt);
        let n = 20_000; // 2 s, 8 Hz: 16 whole periods
        for k in 0..n {
            m.push(1.5 * (2.0 * PI * 8.0 * k as f64 * dt).sin());
        }
        let got = m.metrics();
        let expect = (3.0 * 1.5f64.powi(4) * 2.0 / 8.0).powf(0.25);
        assert!(
            (got.vdv_m_s1_75 - expect).abs() < 1e-9,
            "{} vs {expect}",
            got.vdv_m_s1_75
        );
        assert!((got.rms_m_s2 - 1.5 / 2f64.sqrt()).abs() < 1e-9);
        assert!((got.crest_factor - 2f64.sqrt()).abs() < 1e-3);
    }

    #[test]
    fn linear_and_exponential_mtvv_on_a_burst() {
        // A 0.5 s burst of amplitude A at 10 Hz, τ = 1 s.
        // Linear: the window holds the whole burst: MTVV² = A²/2·0.5/1.
        // Exponential: ∫₀^T (A²/2) e^{(t−T)/τ} dt / τ = A²/2·(1 − e^{−0.5}).
        let dt = 1e-4;
        let amp = 2.0;
        let sig = |k: usize| {
            let t = k as f64 * dt;
            if t < 0.5 {
                amp * (2.0 * PI * 10.0 * t).sin()
            } else {
                0.0
            }
        };
        let run = |avg| {
            let mut m = MetricsAccumulator::new(avg, 1.0, dt);
            for k in 0..30_000 {
                m.push(sig(k));
            }
            m.metrics().mtvv_m_s2
        };
        let lin = run(Averaging::Linear);
        let exp = run(Averaging::Exponential);
        assert!(
            (lin - (amp * amp / 2.0 * 0.5).sqrt()).abs() < 1e-3 * lin,
            "{lin}"
        );
        let e_exact = (amp * amp / 2.0 * (1.0 - (-0.5f64).exp())).sqrt();
        assert!((exp - e_exact).abs() < 5e-3 * e_exact, "{exp} vs {e_exact}");
        assert!(exp < lin);
    }

    #[test]
    fn comfort_band_edges() {
        assert_eq!(comfort_band(0.0), "not uncomfortable");
        assert_eq!(comfort_band(0.3149), "not uncomfortable");
        assert_eq!(comfort_band(0.315), "a little uncomfortable");
        assert_eq!(
            comfort_band(0.5),
            "a little uncomfortable / fairly uncomfortable"
        );
        assert_eq!(comfort_band(0.63), "fairly uncomfortable");
        assert_eq!(comfort_band(0.8), "fairly uncomfortable / uncomfortable");
        assert_eq!(comfort_band(1.0), "uncomfortable");
        assert_eq!(comfort_band(1.6), "very uncomfortable");
        assert_eq!(
            comfort_band(2.0),
            "very uncomfortable / extremely uncomfortable"
        );
        assert_eq!(comfort_band(2.5), "extremely uncomfortable");
    }
}
