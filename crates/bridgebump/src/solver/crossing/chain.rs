//! Chains of kinks (docs/model.md §3.3): on a measured road a wheel
//! crosses a breakpoint every few centimetres, and nearly all of them are
//! kinks — the slope changes, the height does not — in one configuration.
//! The per-interval path converts to the original coordinates and back at
//! each and takes its partial steps with transcendental calls; a chain
//! stays in modal blocks ([`PartialSteps`]) from point to point — each
//! breakpoint, each sample — and hands the observer exactly what the
//! per-interval path would: every sample, both one-sided limits at every
//! breakpoint, and (unilateral contact) the least contact function,
//! including the refined minimum the contact watch takes just after a
//! piece starts.
//!
//! With unilateral contact a chain computes a block of intervals ahead and
//! keeps an interval only when the watch's quiet test holds on all its
//! points (no tire can leave the road or touch zero there, [`Watch::quiet`]'s
//! bound); the block ends before the first interval that fails it, and the
//! per-interval path, which locates events, drives that one.
//!
//! [`Watch::quiet`]: crate::solver::contact::Watch::quiet

use super::Crossing;
use super::inputs::road_inputs;
use crate::error::Result;
use crate::lti::modal;
use crate::lti::partial::{Blocks, PartialSteps};
use crate::lti::simd::{Kernel, MulAdd};
use crate::solver::{Observer, Sample};

/// Samples a chain computes ahead before delivering them.
const BLOCK_SAMPLES: usize = 256;

/// Intervals with more samples than this are left to the per-interval path
/// (its whole steps in registers are faster there).
const MAX_INTERVAL_SAMPLES: usize = 16;

/// A chain's buffers, kept from chain to chain.
#[derive(Default)]
pub(super) struct ChainScratch {
    /// The state at the last delivered point, and the block's.
    z: Blocks,
    z_work: Blocks,
    zeta: Vec<f64>,
    /// The feedthrough of the road and its rate: `n_out × nt` each.
    d_u: Vec<f64>,
    d_r: Vec<f64>,
    /// The interval's modal inputs: of the road at its start, of its rate,
    /// and of the road at the current point.
    b_xi: Blocks,
    b_rate: Blocks,
    b_u: Blocks,
    /// `C·ζ` of the current state, and whether it is up to date.
    cz: Vec<f64>,
    cz_valid: bool,
    /// The feedthrough of the interval's road: `D_u·ξ0 + D_r·ξ̇` at its
    /// start and `D_u·ξ̇` per second after it (`n_out` each).
    ft0: Vec<f64>,
    ft1: Vec<f64>,
    /// One point's outputs and inputs.
    y: Vec<f64>,
    u: Vec<f64>,
    xi: Vec<f64>,
    rate: Vec<f64>,
    /// The road at the end of the last interval of the block, and before it.
    ends: Vec<f64>,
    ends_work: Vec<f64>,
    /// The block's samples (outputs, roads) and events (instants, outputs).
    sample_out: Vec<f64>,
    sample_road: Vec<f64>,
    event_t: Vec<f64>,
    event_out: Vec<f64>,
    /// Per tire: the least contact function over the block's accepted
    /// intervals; over the interval in hand, the least value, the largest
    /// change between consecutive points and the last point's value.
    g_min: Vec<f64>,
    iv_min: Vec<f64>,
    iv_step: Vec<f64>,
    g_last: Vec<f64>,
    /// The state and the road end before the interval in hand.
    z_save: Blocks,
    ends_save: Vec<f64>,
}

impl Crossing<'_> {
    /// From the start of interval `iv`, drives the intervals a chain can
    /// take and returns how many (0: the per-interval path takes `iv`).
    pub(super) fn chain<O: Observer + ?Sized>(&mut self, iv: usize, obs: &mut O) -> Result<usize> {
        if iv < self.fallback_until || !self.chain_may_start(iv) {
            return Ok(0);
        }
        let cfg = self.cfg;
        let md = cfg.modal.as_ref().expect("checked by chain_may_start");
        let ps = md.partial.as_ref().expect("checked by chain_may_start");
        self.chain_buffers(ps);
        self.chain
            .ends_work
            .copy_from_slice(self.xi_prev.as_slice());
        if self.chain_interval(iv, self.k).is_none() {
            return Ok(0);
        }
        self.chain_load();
        let mut taken = 0;
        loop {
            let (n, not_quiet) = self.chain_block(ps, iv + taken);
            if n > 0 {
                self.chain_deliver(obs);
                taken += n;
            }
            if not_quiet {
                // The per-interval path drives the interval that was not.
                self.fallback_until = iv + taken + 1;
            }
            if n == 0 || not_quiet {
                break;
            }
        }
        if taken > 0 {
            let s = &mut self.chain;
            ps.store(&s.z, &mut s.zeta);
            let nz = cfg.ss.nz();
            modal::from_modal(&md.basis, &s.zeta, &mut self.z.as_mut_slice()[..nz]);
            self.xi_prev.as_mut_slice().copy_from_slice(&s.ends);
        }
        Ok(taken)
    }

    /// Whether a chain may start at interval `iv`: the whole steps in modal
    /// form, a configuration with modal partial steps and every wheel on
    /// the road, nothing held back, not the first or the last interval.
    fn chain_may_start(&self, iv: usize) -> bool {
        self.use_modal
            && self.model.kink_chains
            && iv > 0
            && iv + 1 < self.tl.starts_s.len()
            && self.air == 0
            && self.deferred.is_empty()
            && !self.pending.full
            && self
                .cfg
                .modal
                .as_ref()
                .is_some_and(|md| md.partial.is_some())
    }

    /// The chain's buffers sized for `ps` and this crossing.
    fn chain_buffers(&mut self, ps: &PartialSteps) {
        let (nt, n_out) = (self.nt, self.out.len());
        let s = &mut self.chain;
        if s.z.len() != ps.n_groups() {
            s.z = ps.zeros();
            s.z_work = ps.zeros();
            s.b_xi = ps.zeros();
            s.b_rate = ps.zeros();
            s.b_u = ps.zeros();
            s.z_save = ps.zeros();
        }
        for v in [&mut s.d_u, &mut s.d_r] {
            v.resize(n_out * nt, 0.0);
        }
        for v in [&mut s.y, &mut s.cz, &mut s.ft0, &mut s.ft1] {
            v.resize(n_out, 0.0);
        }
        for v in [
            &mut s.u,
            &mut s.xi,
            &mut s.rate,
            &mut s.ends,
            &mut s.ends_work,
            &mut s.g_min,
            &mut s.iv_min,
            &mut s.iv_step,
            &mut s.g_last,
            &mut s.ends_save,
        ] {
            v.resize(nt, 0.0);
        }
    }

    /// The chain's state from the crossing's, and its feedthrough rows.
    fn chain_load(&mut self) {
        let cfg = self.cfg;
        let (nz, nt) = (cfg.ss.nz(), self.nt);
        let md = cfg.modal.as_ref().expect("a modal configuration");
        let ps = md
            .partial
            .as_ref()
            .expect("a configuration with partial steps");
        let s = &mut self.chain;
        s.zeta.resize(md.basis.np, 0.0);
        modal::to_modal(&md.basis, self.z.as_slice(), &mut s.zeta);
        ps.load(&s.zeta, &mut s.z);
        for r in 0..self.out.len() {
            for i in 0..nt {
                s.d_u[r * nt + i] = cfg.out_matrix[(r, nz + i)];
                s.d_r[r * nt + i] = cfg.out_matrix[(r, nz + nt + i)];
            }
        }
        s.ends.copy_from_slice(self.xi_prev.as_slice());
    }

    /// Interval `j`'s ends when a chain can take it from sample `k` on —
    /// not the last, the same configuration and no jump after the road
    /// end `ends_work` (as `enter_interval` decides), at most
    /// [`MAX_INTERVAL_SAMPLES`] samples — with its road in `xi` and `rate`.
    fn chain_interval(&mut self, j: usize, k: usize) -> Option<(f64, f64)> {
        if j + 1 >= self.tl.starts_s.len() {
            return None;
        }
        let (t0, t1) = (self.tl.starts_s[j], self.tl.starts_s[j + 1]);
        let s = &mut self.chain;
        let mask = road_inputs(
            self.model,
            self.drive,
            &self.tl,
            self.tl.segments(j),
            t0,
            &mut s.xi,
            &mut s.rate,
        );
        let kink = mask == self.cfg.mask
            && s.xi
                .iter()
                .zip(&s.ends_work)
                .all(|(a, b)| (a - b).abs() <= 1e-9);
        let samples = ((t1 - self.tol) / self.dt).ceil().max(0.0) as usize;
        (kink && samples.saturating_sub(k) <= MAX_INTERVAL_SAMPLES).then_some((t0, t1))
    }

    /// Computes the next block of the chain from interval `iv` on, from the
    /// last delivered state, without delivering anything: the number of
    /// intervals it holds (0: the chain cannot take interval `iv`), and
    /// whether it ended at an interval the contact watch's quiet test
    /// refused (with unilateral contact; that interval is not in the block).
    fn chain_block(&mut self, ps: &PartialSteps, iv: usize) -> (usize, bool) {
        let (dt, tol) = (self.dt, self.tol);
        let s = &mut self.chain;
        s.z_work.clone_from(&s.z);
        s.cz_valid = false;
        s.ends_work.copy_from_slice(&s.ends);
        s.sample_out.clear();
        s.sample_road.clear();
        s.event_t.clear();
        s.event_out.clear();
        s.g_min.iter_mut().for_each(|v| *v = f64::INFINITY);
        let mut k = self.k;
        let mut n = 0;
        while self.chain.sample_out.len() < BLOCK_SAMPLES * self.out.len() {
            let Some((t0, t1)) = self.chain_interval(iv + n, k) else {
                break;
            };
            let s = &mut self.chain;
            let kept = (
                s.sample_out.len(),
                s.sample_road.len(),
                s.event_t.len(),
                s.event_out.len(),
                k,
            );
            s.z_save.clone_from(&s.z_work);
            s.ends_save.copy_from_slice(&s.ends_work);
            s.iv_min.iter_mut().for_each(|v| *v = f64::INFINITY);
            s.iv_step.iter_mut().for_each(|v| *v = 0.0);
            let mut points = ChainPoints {
                s: &mut *s,
                ps,
                p_n: &self.p_n,
            };
            crate::lti::simd::wide(IntervalKernel {
                points: &mut points,
                times: (t0, t1),
                grid: (dt, tol, self.n_steps),
                k: &mut k,
            });
            if self.unilateral && !interval_quiet(s, &self.watch.eps_n) {
                // Left to the per-interval path, from the state before it.
                s.sample_out.truncate(kept.0);
                s.sample_road.truncate(kept.1);
                s.event_t.truncate(kept.2);
                s.event_out.truncate(kept.3);
                std::mem::swap(&mut s.z_work, &mut s.z_save);
                s.ends_work.copy_from_slice(&s.ends_save);
                s.cz_valid = false;
                return (n, true);
            }
            for (m, v) in s.g_min.iter_mut().zip(&s.iv_min) {
                *m = m.min(*v);
            }
            n += 1;
        }
        (n, false)
    }

    /// Hands the computed block to the observer and makes it the chain's
    /// state.
    fn chain_deliver<O: Observer + ?Sized>(&mut self, obs: &mut O) {
        let (n_out, nt, dt, cfg) = (self.out.len(), self.nt, self.dt, self.cfg);
        let s = &mut self.chain;
        for (t, out) in s.event_t.iter().zip(s.event_out.chunks_exact(n_out)) {
            obs.event(*t, out);
        }
        for (j, (out, road)) in s
            .sample_out
            .chunks_exact(n_out)
            .zip(s.sample_road.chunks_exact(nt))
            .enumerate()
        {
            let k = self.k + j;
            obs.sample(&Sample {
                k,
                t_s: k as f64 * dt,
                w: None,
                xi: road,
                out,
                config: cfg,
            });
        }
        self.k += s.sample_out.len() / n_out;
        if self.unilateral {
            for (m, g) in self.f_lin_min.iter_mut().zip(&s.g_min) {
                *m = m.min(*g);
            }
        }
        std::mem::swap(&mut s.z, &mut s.z_work);
        std::mem::swap(&mut s.ends, &mut s.ends_work);
    }
}

/// Whether every tire's contact function stays, over the interval's points,
/// at least twice its largest change between consecutive points (plus the
/// touch tolerance `eps_n`) away from zero: [`Watch::quiet`]'s bound, under
/// which the per-interval path's watch finds no window in the interval.
///
/// [`Watch::quiet`]: crate::solver::contact::Watch::quiet
fn interval_quiet(s: &ChainScratch, eps_n: &[f64]) -> bool {
    (0..eps_n.len()).all(|i| s.iv_min[i] >= 2.0 * s.iv_step[i] + eps_n[i])
}

/// [`ChainPoints::interval`] as a [`Kernel`] (compiled for AVX2 and FMA
/// where the processor has them).
struct IntervalKernel<'a, 'b> {
    points: &'a mut ChainPoints<'b>,
    times: (f64, f64),
    grid: (f64, f64, usize),
    k: &'a mut usize,
}

impl Kernel for IntervalKernel<'_, '_> {
    type Out = ();
    #[inline(always)]
    fn run<M: MulAdd>(self) {
        self.points.interval::<M>(self.times, self.grid, self.k);
    }
}

/// The points of one block: the state stepped from point to point, each
/// point's outputs recorded as a sample or an event, the contact functions
/// tracked.
struct ChainPoints<'a> {
    s: &'a mut ChainScratch,
    ps: &'a PartialSteps,
    /// Static wheel loads, N (one a tire).
    p_n: &'a [f64],
}

impl ChainPoints<'_> {
    /// Interval `[t0, t1)` with the road `s.xi` at `t0` and `s.rate`: the
    /// right-hand limit at `t0`, the samples from `k` on inside it, the
    /// left-hand limit at `t1` (the per-interval path's points).
    #[inline(always)]
    fn interval<M: MulAdd>(
        &mut self,
        (t0, t1): (f64, f64),
        (dt, tol, n_steps): (f64, f64, usize),
        k: &mut usize,
    ) {
        let mut first_point = true;
        let nt = self.p_n.len();
        {
            let s = &mut *self.s;
            self.ps.input_sum::<M>(&s.xi, &mut s.b_xi);
            self.ps.input_sum::<M>(&s.rate, &mut s.b_rate);
            for r in 0..s.ft0.len() {
                let (du, dr) = (&s.d_u[r * nt..(r + 1) * nt], &s.d_r[r * nt..(r + 1) * nt]);
                let (mut a, mut b) = (0.0, 0.0);
                for i in 0..nt {
                    a += du[i] * s.xi[i] + dr[i] * s.rate[i];
                    b += du[i] * s.rate[i];
                }
                (s.ft0[r], s.ft1[r]) = (a, b);
            }
        }
        // The right-hand limit at t0 (a piece starts there).
        self.point::<M>(t0, t0);
        self.record_event(t0);
        let (g_start, dg_start) = self.start_slope::<M>();
        self.track(&mut first_point);
        let mut t = t0;
        let mut pushed_after_start = false;
        while *k <= n_steps && (*k as f64) * dt < t1 - tol {
            let tk = *k as f64 * dt;
            let h = tk - t;
            if h > tol {
                self.advance::<M>(t0, t, if (h - dt).abs() <= tol { dt } else { h });
            }
            t = tk;
            self.point::<M>(t0, tk);
            if h > tol && !pushed_after_start {
                pushed_after_start = true;
                self.refine_after_start::<M>((t0, tk), &g_start, &dg_start);
            }
            self.track(&mut first_point);
            let s = &mut *self.s;
            s.sample_out.extend_from_slice(&s.y);
            s.sample_road.extend_from_slice(&s.u);
            *k += 1;
        }
        let h = t1 - t;
        if h > tol {
            self.advance::<M>(t0, t, h);
        }
        self.point::<M>(t0, t1);
        if h > tol && !pushed_after_start {
            self.refine_after_start::<M>((t0, t1), &g_start, &dg_start);
        }
        self.track(&mut first_point);
        self.record_event(t1);
        let s = &mut *self.s;
        for i in 0..nt {
            s.ends_work[i] = s.xi[i] + s.rate[i] * (t1 - t0);
        }
    }

    /// Steps the block's state from `t` to `t + h` on the interval's road.
    #[inline(always)]
    fn advance<M: MulAdd>(&mut self, t0: f64, t: f64, h: f64) {
        let s = &mut *self.s;
        let tau = t - t0;
        for ((u, x), r) in s.b_u.iter_mut().zip(&s.b_xi).zip(&s.b_rate) {
            for l in 0..4 {
                u.re[l] = x.re[l] + tau * r.re[l];
                u.im[l] = x.im[l] + tau * r.im[l];
            }
        }
        self.ps
            .advance_sums::<M>(h, &mut s.z_work, &s.b_u, &s.b_rate);
        s.cz_valid = false;
    }

    /// The outputs at `t` (the road there in `s.u`).
    #[inline(always)]
    fn point<M: MulAdd>(&mut self, t0: f64, t: f64) {
        let s = &mut *self.s;
        let nt = self.p_n.len();
        for i in 0..nt {
            s.u[i] = s.xi[i] + s.rate[i] * (t - t0);
        }
        if !s.cz_valid {
            self.ps.outputs::<M>(&s.z_work, &mut s.cz);
            s.cz_valid = true;
        }
        let tau = t - t0;
        for (y, (cz, (a, b))) in
            s.y.iter_mut()
                .zip(s.cz.iter().zip(s.ft0.iter().zip(&s.ft1)))
        {
            *y = cz + (a + tau * b);
        }
    }

    #[inline(always)]
    fn record_event(&mut self, t: f64) {
        let s = &mut *self.s;
        s.event_t.push(t);
        s.event_out.extend_from_slice(&s.y);
    }

    /// The point's contact functions into the interval's least value and
    /// largest change between consecutive points.
    #[inline(always)]
    fn track(&mut self, first_point: &mut bool) {
        let s = &mut *self.s;
        for i in 0..self.p_n.len() {
            let g = self.p_n[i] + s.y[1 + i];
            if !*first_point {
                s.iv_step[i] = s.iv_step[i].max((g - s.g_last[i]).abs());
            }
            s.iv_min[i] = s.iv_min[i].min(g);
            s.g_last[i] = g;
        }
        *first_point = false;
    }

    /// Each tire's contact function and its time derivative at the current
    /// point (a piece's start), on the stack for up to 8 tires.
    #[inline(always)]
    fn start_slope<M: MulAdd>(&self) -> ([f64; 8], [f64; 8]) {
        let (mut g, mut dg) = ([0.0; 8], [0.0; 8]);
        for i in 0..self.p_n.len().min(8) {
            g[i] = self.p_n[i] + self.s.y[1 + i];
            dg[i] = self.rate_of::<M>(i);
        }
        (g, dg)
    }

    /// `dG_i/dt` at the current point, N/s.
    #[inline(always)]
    fn rate_of<M: MulAdd>(&self, i: usize) -> f64 {
        let s = &*self.s;
        let nt = self.p_n.len();
        let r = 1 + i;
        let mut v = self.ps.output_rate::<M>(r, &s.z_work, &s.u);
        for j in 0..nt {
            v += s.d_u[r * nt + j] * s.rate[j];
        }
        v
    }

    /// The per-interval path's watch, at the first point after a piece's
    /// start: where a contact function falls at the start but the point is
    /// no lower, it takes the minimum between them. Here that minimum is
    /// the cubic through both points' values and slopes (its error,
    /// `h⁴/384·|G⁗|`, is below 1e-4 N at dt = 1 ms for tire and wheel
    /// frequencies up to 20 Hz).
    #[inline(always)]
    fn refine_after_start<M: MulAdd>(
        &mut self,
        (ta, tb): (f64, f64),
        g_a: &[f64; 8],
        dg_a: &[f64; 8],
    ) {
        for i in 0..self.p_n.len().min(8) {
            let g_b = self.p_n[i] + self.s.y[1 + i];
            if !(dg_a[i] < 0.0 && g_a[i] <= g_b) {
                continue;
            }
            let dg_b = self.rate_of::<M>(i);
            let m = cubic_minimum((ta, g_a[i], dg_a[i]), (tb, g_b, dg_b));
            self.s.iv_min[i] = self.s.iv_min[i].min(m);
        }
    }
}

/// The least value on `[a, b]` of the cubic with values and slopes
/// `(t, g, dg/dt)` at both ends.
fn cubic_minimum((ta, ga, da): (f64, f64, f64), (tb, gb, db): (f64, f64, f64)) -> f64 {
    let h = tb - ta;
    // p(s) = ga + a1 s + a2 s² + a3 s³ on s ∈ [0, 1].
    let (m0, m1) = (da * h, db * h);
    let a1 = m0;
    let a2 = 3.0 * (gb - ga) - 2.0 * m0 - m1;
    let a3 = 2.0 * (ga - gb) + m0 + m1;
    let p = |s: f64| ga + s * (a1 + s * (a2 + s * a3));
    let mut best = ga.min(gb);
    // p'(s) = a1 + 2 a2 s + 3 a3 s².
    let (qa, qb, qc) = (3.0 * a3, 2.0 * a2, a1);
    let roots: [Option<f64>; 2] = if qa.abs() < 1e-14 * (qb.abs() + qc.abs()) {
        [(qb != 0.0).then(|| -qc / qb), None]
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            [None, None]
        } else {
            let sq = disc.sqrt();
            let q = -0.5 * (qb + qb.signum() * sq);
            [Some(q / qa), (q != 0.0).then(|| qc / q)]
        }
    };
    for s in roots.into_iter().flatten() {
        if s > 0.0 && s < 1.0 {
            best = best.min(p(s));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::cubic_minimum;

    #[test]
    fn cubic_minimum_of_a_parabola_and_a_cubic() {
        // g = (t − 0.3)² on [0, 1]: values 0.09, 0.49, slopes −0.6, 1.4.
        let m = cubic_minimum((0.0, 0.09, -0.6), (1.0, 0.49, 1.4));
        assert!(m.abs() < 1e-15, "{m}");
        // g = t³ − t on [0, 1]: min at 1/√3, −2/(3√3).
        let m = cubic_minimum((0.0, 0.0, -1.0), (1.0, 0.0, 2.0));
        assert!((m + 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-15, "{m}");
        // Monotone: the lower end.
        assert_eq!(cubic_minimum((0.0, 1.0, 1.0), (2.0, 3.0, 1.0)), 1.0);
    }
}
