//! Whole `dt` steps in modal form (docs/model.md §3): O(n) a step, in
//! blocks computed in registers and handed to the observer at once; with
//! unilateral contact each block is scanned for a contact event (and
//! skipped sample by sample only when its bounds cannot hold one).

use super::Crossing;
use super::inputs::set_inputs;
use crate::lti::modal;
use crate::solver::{Block, Observer};

/// Steps a block computes in registers before handing them over: the
/// kernel's set-up is paid once a block.
pub(super) const BLOCK: usize = 1024;

/// A block's steps under unilateral contact, where the steps of a block
/// after a contact event are computed again from the event: shorter blocks
/// waste fewer.
const EVENT_BLOCK: usize = 256;

impl Crossing<'_> {
    /// The interval's remaining whole samples in modal form, when the
    /// configuration has a modal basis and the observer does not need the
    /// state; the event if one is located (then `k` is the first sample
    /// after it not yet delivered).
    pub(super) fn modal_samples<O: Observer + ?Sized>(
        &mut self,
        obs: &mut O,
    ) -> Option<(f64, usize)> {
        let cfg = self.cfg;
        let md = cfg.modal.as_ref()?;
        if !(self.use_modal && self.inside(self.k) && self.k > 0) {
            return None;
        }
        let n_block = self.block_inputs(md);
        let (k, dt, nt, n_out) = (self.k, self.dt, self.nt, self.out.len());
        let np = md.basis.np;
        let quiet_possible = self.unilateral;
        let block = if quiet_possible { EVENT_BLOCK } else { BLOCK };
        let mut done = 0;
        while done < n_block {
            let m = (n_block - done).min(block);
            let s = &mut self.modal;
            crate::lti::modal_run::run(crate::lti::modal_run::ModalRun {
                st: &md.step,
                outs: &md.out_z,
                zeta: &mut s.zeta,
                s: &mut s.sj[..np],
                ds: &s.ds,
                affine: modal::AffineOutputs {
                    a: &s.o_a,
                    d: &s.d_o,
                    j0: (done + 1) as f64,
                },
                octets: md.octets.as_ref(),
                n_out,
                n_steps: m,
                y: &mut s.ybuf,
            });
            let jj = (done + 1) as f64;
            for i in 0..nt {
                s.xi_k[i] = s.road_a[i] + jj * dt * self.rate[i];
                s.dxi[i] = dt * self.rate[i];
            }
            // Unilateral: scan the block for contact events, deliver
            // all but its last sample, which waits for the next point.
            let (deliver, event) = if quiet_possible {
                self.scan_block(k + done, m, obs)
            } else {
                (m, None)
            };
            let s = &self.modal;
            let held = quiet_possible && event.is_none();
            let n_now = if held { m - 1 } else { deliver };
            if event.is_some() && deliver > 0 {
                self.pending.flush(obs, cfg, dt);
            }
            if n_now > 0 {
                obs.block(&Block {
                    k0: k + done,
                    dt_s: dt,
                    n_out,
                    outs: &s.ybuf[..n_now * n_out],
                    xi0: &s.xi_k,
                    dxi: &s.dxi,
                    config: cfg,
                });
            }
            if held {
                let kl = k + done + m - 1;
                for i in 0..nt {
                    self.road[i] = s.xi_k[i] + (m - 1) as f64 * s.dxi[i];
                }
                self.pending
                    .hold(kl, &s.ybuf[(m - 1) * n_out..m * n_out], None, &self.road);
            }
            if event.is_some() {
                self.k += done + deliver;
                return event;
            }
            done += m;
        }
        self.k += n_block;
        self.t = (self.k - 1) as f64 * dt;
        let nz = cfg.ss.nz();
        let (cur, _) = self.w.split(nz + 2 * nt);
        modal::from_modal(&md.basis, &self.modal.zeta, &mut cur[..nz]);
        set_inputs(cfg, cur, &self.xi, &self.rate, self.t0, self.t);
        None
    }

    /// The block's start in modal coordinates and its affine input and
    /// output terms, from the last sample (time `t`); the number of samples
    /// left in the interval.
    fn block_inputs(&mut self, md: &crate::solver::ModalData) -> usize {
        let cfg = self.cfg;
        let (nz, nt, dt, t) = (cfg.ss.nz(), self.nt, self.dt, self.t);
        let np = md.basis.np;
        let n_out = self.out.len();
        let cur = self.w.cur(nz + 2 * nt);
        let s = &mut self.modal;
        s.zeta.clear();
        s.zeta.resize(np, 0.0);
        modal::to_modal(&md.basis, &cur[..nz], &mut s.zeta);
        // Inputs at the block start (the last sample, time t).
        let (u_a, u_rate) = (&cur[nz..nz + nt], &cur[nz + nt..nz + 2 * nt]);
        // Input term of step j (from sample a + j − 1): s_a + (j − 1)·ds.
        s.s_a.clear();
        s.s_a.resize(np, 0.0);
        s.ds.clear();
        s.ds.resize(np, 0.0);
        for i in 0..nt {
            for p in 0..np {
                s.s_a[p] += md.step.g0[(p, i)] * u_a[i] + md.step.g1[(p, i)] * u_rate[i];
                s.ds[p] += md.step.g0[(p, i)] * u_rate[i] * dt;
            }
        }
        s.o_a.iter_mut().for_each(|v| *v = 0.0);
        s.d_o.iter_mut().for_each(|v| *v = 0.0);
        for r in 0..n_out {
            for i in 0..nt {
                let (cu, cv) = (
                    cfg.out_matrix[(r, nz + i)],
                    cfg.out_matrix[(r, nz + nt + i)],
                );
                s.o_a[r] += cu * u_a[i] + cv * u_rate[i];
                s.d_o[r] += cu * u_rate[i] * dt;
            }
        }
        // An airborne wheel's element force adds the road it would land on.
        for i in 0..nt {
            if let Some((kk, _)) = cfg.landing_kc(i) {
                s.o_a[1 + i] +=
                    cfg.landing_road_n(i, self.xi[i] + self.rate[i] * (t - self.t0), self.rate[i]);
                s.d_o[1 + i] += kk * self.rate[i] * dt;
            }
        }
        for i in 0..nt {
            s.road_a[i] = self.xi[i] + self.rate[i] * (t - self.t0);
        }
        // A configuration whose modal basis was built after the
        // buffers were sized (an extreme model) widens them here.
        if s.sj.len() < np {
            s.sj.resize(np, 0.0);
        }
        s.sj[..np].copy_from_slice(&s.s_a);
        // The samples left in the interval, in closed form (then the
        // boundary checked exactly against `inside`).
        let bound = if self.last {
            self.t1 + self.tol
        } else {
            self.t1 - self.tol
        };
        let k = self.k;
        let k_end = ((bound / dt).floor().max(0.0) as usize).min(self.n_steps);
        let mut n_block = (k_end + 1).saturating_sub(k);
        while n_block > 0 && !self.inside(k + n_block - 1) {
            n_block -= 1;
        }
        while self.inside(k + n_block) {
            n_block += 1;
        }
        n_block
    }

    /// Scans the block's `m` samples from sample `k0` for a contact event:
    /// the samples to deliver and the event, if one. An airborne tire's
    /// outputs become `−P_i`.
    fn scan_block<O: Observer + ?Sized>(
        &mut self,
        k0: usize,
        m: usize,
        obs: &mut O,
    ) -> (usize, Option<(f64, usize)>) {
        let (cfg, dt, nt, n_out) = (self.cfg, self.dt, self.nt, self.out.len());
        let air = cfg.airborne();
        let ybuf = &mut self.modal.ybuf;
        let p_n = &self.p_n;
        if self.watch.quiet(ybuf, n_out, m, p_n, &mut self.f_lin_min) {
            // No event can lie in this block: the per-sample watch is skipped.
            self.watch
                .skip(ybuf, n_out, m, p_n, (k0 + m - 1) as f64 * dt, dt);
            if air != 0 {
                for y in ybuf.chunks_exact_mut(n_out).take(m) {
                    for i in 0..nt {
                        if air & (1 << i) != 0 {
                            y[1 + i] = -p_n[i];
                        }
                    }
                }
            }
            self.pending.flush(obs, cfg, dt);
            return (m, None);
        }
        for (j, y) in ybuf.chunks_exact_mut(n_out).take(m).enumerate() {
            let tj = (k0 + j) as f64 * dt;
            for i in 0..nt {
                self.g[i] = p_n[i] + y[1 + i];
                self.f_lin_min[i] = self.f_lin_min[i].min(self.g[i]);
                if air & (1 << i) != 0 {
                    y[1 + i] = -p_n[i];
                }
            }
            self.windows.clear();
            self.watch.push(tj, &self.g, &mut self.windows);
            if !self.windows.is_empty() {
                let event =
                    self.piece
                        .locate(&self.windows, &self.watch.eps_n, &mut self.f_lin_min);
                if let Some((t_e, _)) = event {
                    // Samples before the event stand.
                    let deliver = (0..j)
                        .take_while(|&jj| ((k0 + jj) as f64) * dt < t_e)
                        .count();
                    return (deliver, event);
                }
            }
            if j == 0 {
                self.pending.flush(obs, cfg, dt);
            }
        }
        (m, None)
    }
}
