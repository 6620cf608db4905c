//! ISO 2631-1 / ISO 8041 frequency weightings Wk, Wd, Wf, Wc, We, Wj and
//! BS 6841 Wb (docs/model.md §4), from their analog definitions, and their exact
//! discrete-time application to a sampled signal.
//!
//! Each weighting is a cascade of second-order sections (band-limiting high
//! and low pass, acceleration–velocity transition, upward step), realised as
//! one state space. On a sampled signal it is discretized exactly for a
//! linearly interpolated input (first-order hold). Linear interpolation alone
//! attenuates a sampled sine by `sinc²(f/fs)` (2 % at 80 Hz, 1 kHz); the input
//! is therefore pre-compensated with the symmetric FIR `(−1, 14, −1)/12`
//! (response `1 + (ωT)²/12 + …`, the inverse of `sinc²` to second order), which
//! leaves a magnitude error below 0.1 % up to 80 Hz at 1 kHz (tested). The
//! FIR looks one sample ahead, so the streaming filter answers one sample late.

use crate::error::{Error, Result};
use crate::lti::discrete::{Rows, Step};
use crate::lti::modal::{Modal, ModalStep};
use crate::lti::modal_run::{ModalFilter, filter_run, filter_step};
use nalgebra::{Complex, DMatrix};
use std::f64::consts::{PI, SQRT_2};

/// A frequency weighting of docs/model.md §4 (`None` = unweighted is handled by callers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical, seated/standing/recumbent (ISO 2631-1).
    Wk,
    /// Horizontal (ISO 2631-1).
    Wd,
    /// Motion sickness (ISO 2631-1).
    Wf,
    /// Seat-back fore-and-aft (ISO 2631-1).
    Wc,
    /// Rotational (ISO 2631-1).
    We,
    /// Head, recumbent (ISO 2631-1).
    Wj,
    /// Vertical (BS 6841).
    Wb,
}

/// The parameters of one weighting (docs/model.md §4 table); frequencies in Hz,
/// `None` for ∞.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParams {
    /// High-pass corner f1, Hz.
    pub f1: f64,
    /// Low-pass corner f2, Hz.
    pub f2: f64,
    /// Transition numerator corner f3, Hz.
    pub f3: Option<f64>,
    /// Transition denominator corner f4, Hz, and Q4.
    pub f4_q4: Option<(f64, f64)>,
    /// Upward step numerator f5, Q5 and denominator f6, Q6.
    pub step: Option<(f64, f64, f64, f64)>,
    /// Gain K.
    pub k: f64,
}

impl Weighting {
    /// All weightings.
    pub const ALL: [Weighting; 7] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wf,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
        Weighting::Wb,
    ];

    /// `Wk`, `Wd`, …
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wf => "Wf",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wj => "Wj",
            Weighting::Wb => "Wb",
        }
    }

    /// Parses a weighting name (case-insensitive); `none` gives `Ok(None)`.
    pub fn parse(what: &str, s: &str) -> Result<Option<Weighting>> {
        if s.eq_ignore_ascii_case("none") {
            return Ok(None);
        }
        Self::ALL
            .iter()
            .copied()
            .find(|w| w.name().eq_ignore_ascii_case(s))
            .map(Some)
            .ok_or_else(|| {
                Error::invalid(
                    what,
                    format!("unknown weighting '{s}'; expected one of Wk, Wd, Wf, Wc, We, Wj, Wb or none"),
                )
            })
    }

    /// The docs/model.md §4 table row.
    pub fn params(self) -> WeightingParams {
        let p = |f1, f2, f3, f4q4, step, k| WeightingParams {
            f1,
            f2,
            f3,
            f4_q4: f4q4,
            step,
            k,
        };
        match self {
            Weighting::Wk => p(
                0.4,
                100.0,
                Some(12.5),
                Some((12.5, 0.63)),
                Some((2.37, 0.91, 3.35, 0.91)),
                1.0,
            ),
            Weighting::Wd => p(0.4, 100.0, Some(2.0), Some((2.0, 0.63)), None, 1.0),
            Weighting::Wf => p(
                0.08,
                0.63,
                None,
                Some((0.25, 0.86)),
                Some((0.0625, 0.80, 0.10, 0.80)),
                1.0,
            ),
            Weighting::Wc => p(0.4, 100.0, Some(8.0), Some((8.0, 0.63)), None, 1.0),
            Weighting::We => p(0.4, 100.0, Some(1.0), Some((1.0, 0.63)), None, 1.0),
            Weighting::Wj => p(0.4, 100.0, None, None, Some((3.75, 0.91, 5.32, 0.91)), 1.0),
            Weighting::Wb => p(
                0.4,
                100.0,
                Some(16.0),
                Some((16.0, 0.55)),
                Some((2.5, 0.9, 4.0, 0.95)),
                1.024,
            ),
        }
    }

    /// The second-order sections `(b2, b1, b0) / (s² + a1 s + a0)`.
    fn sections(self) -> Vec<([f64; 3], [f64; 2])> {
        let w = |f: f64| 2.0 * PI * f;
        let p = self.params();
        let mut s = Vec::new();
        let (w1, w2) = (w(p.f1), w(p.f2));
        s.push(([1.0, 0.0, 0.0], [SQRT_2 * w1, w1 * w1]));
        s.push(([0.0, 0.0, w2 * w2], [SQRT_2 * w2, w2 * w2]));
        if let Some((f4, q4)) = p.f4_q4 {
            let w4 = w(f4);
            let b1 = p.f3.map_or(0.0, |f3| w4 * w4 / w(f3));
            s.push(([0.0, b1, w4 * w4], [w4 / q4, w4 * w4]));
        }
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (w(f5), w(f6));
            s.push(([1.0, w5 / q5, w5 * w5], [w6 / q6, w6 * w6]));
        }
        s
    }

    /// The analog response W(j·2πf) (complex).
    pub fn response(self, frequency_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * frequency_hz);
        let mut h = Complex::new(self.params().k, 0.0);
        for (b, a) in self.sections() {
            h *= (s * s * b[0] + s * b[1] + b[2]) / (s * s + s * a[0] + a[1]);
        }
        h
    }

    /// |W(f)|, the weighting factor at `frequency_hz`.
    pub fn factor(self, frequency_hz: f64) -> f64 {
        self.response(frequency_hz).norm()
    }

    /// The cascade as one continuous state space `(A, B, C, D)`.
    pub fn state_space(self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
        let mut a = DMatrix::<f64>::zeros(0, 0);
        let mut b = DMatrix::<f64>::zeros(0, 1);
        let mut c = DMatrix::<f64>::zeros(1, 0);
        let mut d = self.params().k;
        for (num, den) in self.sections() {
            // Scaled controllable form of d_s + (β1 s + β0)/(s² + a1 s + ω0²).
            let w0 = den[1].sqrt();
            let ds = num[0];
            let (beta1, beta0) = (num[1] - ds * den[0], num[2] - ds * den[1]);
            let a_s = DMatrix::from_row_slice(2, 2, &[0.0, w0, -w0, -den[0]]);
            let b_s = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
            let c_s = DMatrix::from_row_slice(1, 2, &[beta0 / w0, beta1]);
            let n = a.nrows();
            let mut a2 = DMatrix::zeros(n + 2, n + 2);
            a2.view_mut((0, 0), (n, n)).copy_from(&a);
            a2.view_mut((n, 0), (2, n)).copy_from(&(&b_s * &c));
            a2.view_mut((n, n), (2, 2)).copy_from(&a_s);
            let mut b2 = DMatrix::zeros(n + 2, 1);
            b2.view_mut((0, 0), (n, 1)).copy_from(&b);
            b2.view_mut((n, 0), (2, 1)).copy_from(&(&b_s * d));
            let mut c2 = DMatrix::zeros(1, n + 2);
            c2.view_mut((0, 0), (1, n)).copy_from(&(&c * ds));
            c2.view_mut((0, n), (1, 2)).copy_from(&c_s);
            a = a2;
            b = b2;
            c = c2;
            d *= ds;
        }
        (a, b, c, d)
    }
}

impl Weighting {
    /// The weighting as a continuous filter of the rider acceleration, to be
    /// appended to a vehicle's state space (exact weighting of simulated runs).
    pub fn rider_filter(self) -> crate::lti::RiderFilter {
        let (af, bf, cf, df) = self.state_space();
        crate::lti::RiderFilter {
            name: self.name().to_string(),
            af,
            bf,
            cf,
            df,
        }
    }
}

/// A weighting discretized for sampling interval `dt_s` (see the module
/// notes); cheap to clone, shared by every filter of the same `dt`.
#[derive(Debug, Clone)]
pub struct DiscreteWeighting {
    /// The weighting.
    pub weighting: Weighting,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// `[Φ | Γ0 | Γ1]` on `[x; v_k; (v_{k+1} − v_k)/dt]`.
    step: DMatrix<f64>,
    /// The step with the output row `C·[Φ | Γ0 | Γ1]` appended.
    rows: Rows,
    /// The same step in real modal form (O(n) a sample), when well conditioned.
    modal: Option<ModalFilter>,
    c: Vec<f64>,
    d: f64,
}

impl DiscreteWeighting {
    /// Discretizes `weighting` for `dt_s`.
    pub fn new(weighting: Weighting, dt_s: f64) -> DiscreteWeighting {
        let (a, b, c, d) = weighting.state_space();
        let step = Step::from_matrices(&a, &b, dt_s).g;
        let n = a.nrows();
        let mut aug = DMatrix::zeros(n + 1, n + 2);
        aug.rows_mut(0, n).copy_from(&step);
        aug.row_mut(n).copy_from(&(&c * &step));
        let modal = Modal::new(&a).map(|m| {
            let st = ModalStep::new(&m, &b, dt_s);
            ModalFilter {
                g0: st.g0.column(0).iter().copied().collect(),
                g1: st.g1.column(0).iter().copied().collect(),
                c: (&c * &m.v).iter().copied().collect(),
                d,
                step: st,
            }
        });
        DiscreteWeighting {
            weighting,
            dt_s,
            modal,
            rows: Rows::new(&aug),
            step,
            c: c.iter().copied().collect(),
            d,
        }
    }

    /// The discrete response at `frequency_hz`, including the compensation
    /// FIR (its zero-phase form), for comparing with [`Weighting::response`].
    pub fn response(&self, frequency_hz: f64) -> Complex<f64> {
        let n = self.c.len();
        let wt = 2.0 * PI * frequency_hz * self.dt_s;
        let z = Complex::new(wt.cos(), wt.sin());
        let phi = self.step.columns(0, n).map(|v| Complex::new(v, 0.0));
        let g0 = self.step.column(n).map(|v| Complex::new(v, 0.0));
        let g1 = self.step.column(n + 1).map(|v| Complex::new(v, 0.0));
        let m = DMatrix::<Complex<f64>>::identity(n, n) * z - phi;
        let rhs = g0 + g1 * ((z - 1.0) / self.dt_s);
        let x = m
            .lu()
            .solve(&rhs)
            .expect("zI − Φ is regular on the unit circle");
        let c = nalgebra::DVector::from_iterator(n, self.c.iter().map(|v| Complex::new(*v, 0.0)));
        let h = c.dot(&x) + self.d;
        let comp = (14.0 - 2.0 * wt.cos()) / 12.0;
        h * comp
    }

    /// A streaming filter at rest, input zero before the record.
    pub fn filter(&self) -> WeightingFilter<'_> {
        let n = self.c.len();
        let np = self.modal.as_ref().map_or(0, |m| m.c.len());
        WeightingFilter {
            w: self,
            cur: vec![0.0; n + 2],
            nxt: vec![0.0; n + 2],
            zeta: vec![0.0; np],
            u_prev: 0.0,
            u_cur: None,
            v_prev: None,
        }
    }

    /// Filters a whole record (same length out as in).
    pub fn apply(&self, input: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(input.len());
        self.apply_into(input, &mut out);
        out
    }

    /// Filters a whole record into `out` (cleared first): the same numbers
    /// as the streaming [`WeightingFilter`], in one tight loop.
    pub fn apply_into(&self, input: &[f64], out: &mut Vec<f64>) {
        out.clear();
        let Some(m) = &self.modal else {
            let mut f = self.filter();
            for &u in input {
                if let Some(y) = f.push(u) {
                    out.push(y);
                }
            }
            out.extend(f.finish());
            return;
        };
        let n = input.len();
        if n == 0 {
            return;
        }
        // Compensated input v_k = (14 u_k − u_{k−1} − u_{k+1})/12, u_{−1} = 0,
        // u_n = 2u_{n−1} − u_{n−2} (linear extrapolation), as in the streaming filter.
        let u = |k: isize| -> f64 {
            if k < 0 {
                0.0
            } else if (k as usize) < n {
                input[k as usize]
            } else if n >= 2 {
                2.0 * input[n - 1] - input[n - 2]
            } else {
                input[0]
            }
        };
        let v = |k: usize| (14.0 * u(k as isize) - u(k as isize - 1) - u(k as isize + 1)) / 12.0;
        let mut vs = Vec::with_capacity(n);
        vs.push(v(0));
        // Interior samples without the edge cases: (14 u_k − u_{k−1} − u_{k+1})/12.
        vs.extend(input.windows(3).map(|w| (14.0 * w[1] - w[0] - w[2]) / 12.0));
        if n >= 2 {
            vs.push(v(n - 1));
        }
        filter_run(m, &vs, 1.0 / self.dt_s, out);
    }
}

/// Streaming weighting filter: one sample in, one out (one sample late),
/// O(1) memory.
#[derive(Debug, Clone)]
pub struct WeightingFilter<'a> {
    w: &'a DiscreteWeighting,
    /// `[x_k; v_k; (v_{k+1} − v_k)/dt]`, and the buffer the next state goes to.
    cur: Vec<f64>,
    nxt: Vec<f64>,
    /// Modal state (when the weighting has a modal form).
    zeta: Vec<f64>,
    u_prev: f64,
    u_cur: Option<f64>,
    v_prev: Option<f64>,
}

impl WeightingFilter<'_> {
    /// Advances with the compensated input `v` for the current sample; returns its output.
    #[inline]
    fn advance(&mut self, v: f64) -> f64 {
        let n = self.cur.len() - 2;
        let y = match self.v_prev {
            // First sample: the state is at rest at t = 0, C·x = 0.
            None => self.w.d * v,
            Some(vp) if self.w.modal.is_some() => {
                let m = self.w.modal.as_ref().expect("checked");
                let dv = (v - vp) / self.w.dt_s;
                filter_step(m, &mut self.zeta, vp, dv) + self.w.d * v
            }
            Some(vp) => {
                self.cur[n + 1] = (v - vp) / self.w.dt_s;
                // Rows [Φ | Γ0 | Γ1] and C·[Φ | Γ0 | Γ1]: x_{k+1} and C·x_{k+1} at once.
                self.w.rows.apply(&self.cur, &mut self.nxt[..n + 1]);
                std::mem::swap(&mut self.cur, &mut self.nxt);
                self.cur[n] + self.w.d * v
            }
        };
        self.cur[n] = v;
        self.v_prev = Some(v);
        y
    }

    /// Feeds sample k; returns the weighted sample k − 1 (None for k = 0).
    #[inline]
    pub fn push(&mut self, u: f64) -> Option<f64> {
        let out = self.u_cur.map(|uc| {
            let v = (14.0 * uc - self.u_prev - u) / 12.0;
            self.u_prev = uc;
            self.advance(v)
        });
        self.u_cur = Some(u);
        out
    }

    /// Returns the last weighted sample (the input extrapolated linearly one
    /// sample past the end).
    pub fn finish(&mut self) -> Option<f64> {
        let uc = self.u_cur.take()?;
        let u_next = 2.0 * uc - self.u_prev;
        let v = (14.0 * uc - self.u_prev - u_next) / 12.0;
        Some(self.advance(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn testdata() -> Vec<(String, f64, String)> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/iso8041-weighting-factors.csv"
        );
        let text = std::fs::read_to_string(path).expect("tests/data is in the repository");
        text.lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                (c[0].to_string(), c[1].parse().unwrap(), c[2].to_string())
            })
            .collect()
    }

    /// Every row of the ISO 8041 / ISO 2631-1 table within 0.5 % or the
    /// table's rounding (half a unit of its last printed decimal), whichever
    /// is larger. Table 3 rows are labelled with nominal band centres; a row
    /// passes at the nominal frequency or at the exact centre 10^(n/10) Hz
    /// (the standard rounds both the frequencies and the factors).
    #[test]
    fn iso_table_factors() {
        for (name, f, printed) in testdata() {
            let expected: f64 = printed.parse().unwrap();
            let w = Weighting::parse("t", &name).unwrap().unwrap();
            let decimals = printed.split('.').nth(1).map_or(0, |d| d.len()) as i32;
            let tol = (0.005 * expected).max(0.5 * 10f64.powi(-decimals) * 1.0001);
            let exact_f = 10f64.powf((10.0 * f.log10()).round() / 10.0);
            let err = (w.factor(f) - expected)
                .abs()
                .min((w.factor(exact_f) - expected).abs());
            assert!(
                err <= tol,
                "{name} at {f} Hz: {} vs {expected}",
                w.factor(f)
            );
        }
    }

    /// The discrete filter's magnitude is within 0.1 % of the analog one up
    /// to 80 Hz at 1 kHz, for every weighting.
    #[test]
    fn discretization_error_below_a_thousandth() {
        for w in Weighting::ALL {
            let d = DiscreteWeighting::new(w, 1e-3);
            let mut f = 0.05;
            while f <= 80.0 {
                let (a, b) = (w.factor(f), d.response(f).norm());
                assert!((b / a - 1.0).abs() < 1e-3, "{w:?} at {f} Hz: {b} vs {a}");
                f *= 1.05;
            }
        }
    }

    /// The bulk filter gives the streaming filter's numbers.
    #[test]
    fn bulk_equals_streaming() {
        for w in Weighting::ALL {
            let d = DiscreteWeighting::new(w, 1e-3);
            let x: Vec<f64> = (0..3000)
                .map(|k| ((k as f64) * 0.013).sin() + if k > 1000 { 0.5 } else { 0.0 })
                .collect();
            let bulk = d.apply(&x);
            let mut f = d.filter();
            let mut stream: Vec<f64> = x.iter().filter_map(|&u| f.push(u)).collect();
            stream.extend(f.finish());
            assert_eq!(bulk.len(), stream.len());
            for (a, b) in bulk.iter().zip(&stream) {
                assert!(
                    (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                    "{w:?}: {a} vs {b}"
                );
            }
        }
    }

    /// A sine through the streaming filter: steady-state RMS = |W(f)|·A/√2.
    #[test]
    fn sine_steady_state_rms() {
        let dt = 1e-3;
        for w in [Weighting::Wk, Weighting::Wd, Weighting::Wb, Weighting::Wj] {
            let d = DiscreteWeighting::new(w, dt);
            for f in [1.0, 4.0, 8.0, 31.5, 63.0] {
                let amp = 2.0;
                let n = 40_000;
                let x: Vec<f64> = (0..n)
                    .map(|k| amp * (2.0 * PI * f * k as f64 * dt).sin())
                    .collect();
                let y = d.apply(&x);
                // RMS over the last 10 s (an integer number of periods).
                let tail = &y[n - 10_000..];
                let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
                let expect = w.factor(f) * amp / 2f64.sqrt();
                assert!(
                    (rms / expect - 1.0).abs() < 2e-3,
                    "{w:?} {f} Hz: {rms} vs {expect}"
                );
            }
        }
    }
}
