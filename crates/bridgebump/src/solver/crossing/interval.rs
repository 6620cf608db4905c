//! Entering and leaving an interval between breakpoints: the road of the
//! interval, and the state carried across the breakpoint at its start
//! (docs/model.md §2: the damper's impulse at a jump; §2.3: a wheel in the
//! air landing at a jump).

use super::Crossing;
use super::inputs::{road_at, road_inputs, set_inputs};
use super::transfer::transfer_state;
use crate::error::Result;
use crate::solver::Observer;
use nalgebra::DVector;

impl Crossing<'_> {
    /// The road of interval `iv`, and the state re-expressed across the
    /// breakpoint at its start where the road jumps or the configuration
    /// changes.
    pub(super) fn enter_interval(&mut self, iv: usize) -> Result<()> {
        let tl = &self.tl;
        let n_iv = tl.starts_s.len();
        self.t0 = tl.starts_s[iv];
        self.t1 = if iv + 1 < n_iv {
            tl.starts_s[iv + 1]
        } else {
            tl.duration_s
        };
        self.last = iv + 1 == n_iv;
        self.pav = road_inputs(
            self.model,
            self.drive,
            tl,
            tl.segments(iv),
            self.t0,
            &mut self.xi,
            &mut self.rate,
        );
        // A breakpoint without a jump in the same configuration (a measured
        // profile's every sample): the state carries over as it is.
        // (Heights within 1e-9 m are the same road: the two segments' formulas
        // round differently at their common breakpoint.)
        let same = (self.pav | self.air << self.nt) == self.cfg.mask
            && self
                .xi
                .iter()
                .zip(self.xi_prev.iter())
                .all(|(a, b)| (a - b).abs() <= 1e-9);
        if !same {
            self.across_breakpoint()?;
        }
        Ok(())
    }

    /// Transition at t0 (docs/model.md §2): include → states (integrated
    /// forces) held while ξ jumps, so the axle takes the damper's impulse;
    /// neglect → velocities held. Unilateral: only the part of an upward
    /// jump that compresses the tire gives an impulse, and a wheel in the
    /// air lands at the jump when the new road reaches it.
    fn across_breakpoint(&mut self) -> Result<()> {
        let (nt, include, t0) = (self.nt, self.include, self.t0);
        let xi_new = DVector::from_column_slice(&self.xi);
        let xi_prev = &self.xi_prev;
        let mut xi_enc = if include {
            xi_prev.clone()
        } else {
            xi_new.clone()
        };
        let mut node_start: Vec<f64> = xi_prev.iter().copied().collect();
        let mut landed = 0usize;
        if self.unilateral {
            let cfg = self.cfg;
            let nz = cfg.ss.nz();
            let mut w = self.z.as_slice().to_vec();
            w.resize(nz + 2 * nt, 0.0);
            set_inputs(cfg, &mut w, xi_prev.as_slice(), &self.rate, t0, t0);
            let cand = self.model.config_for(self.pav | self.air << nt)?;
            for i in 0..nt {
                let jump = xi_new[i] - xi_prev[i];
                if self.air & (1 << i) == 0 {
                    xi_enc[i] = xi_new[i] - if include { jump.max(0.0) } else { 0.0 };
                    continue;
                }
                let (kk, _) = cfg.landing_kc(i).expect("an airborne wheel");
                let y: f64 = cfg
                    .ss
                    .axle_pos
                    .row(i)
                    .iter()
                    .zip(&w)
                    .map(|(a, b)| a * b)
                    .sum();
                let before = xi_prev[i] + cfg.landing_shift_m[i];
                let after = xi_new[i] + cand.landing_shift_m[i];
                let gap = (y - before - self.p_n[i] / kk).max(0.0);
                if after - before > gap {
                    landed |= 1 << i;
                    let e = if include { after - before - gap } else { 0.0 };
                    xi_enc[i] = xi_new[i] - e;
                    node_start[i] = after;
                } else {
                    xi_enc[i] = xi_new[i];
                }
            }
        }
        if landed != 0 {
            self.air &= !landed;
        }
        let new_cfg = self.model.config_for(self.pav | self.air << nt)?;
        // The same configuration with the road encoded as before: the state
        // carries over unchanged (a breakpoint without a jump, or a jump whose
        // impulse is the held integrated force) — no re-encoding.
        if !(std::ptr::eq(self.cfg, new_cfg) && xi_enc == *xi_prev) {
            self.z = transfer_state(self.cfg, new_cfg, &self.z, xi_prev, &xi_enc, &node_start);
        }
        self.cfg = new_cfg;
        for i in 0..nt {
            if landed & (1 << i) != 0 {
                self.deferred.push((i, false));
            }
        }
        Ok(())
    }

    /// At the interval's end with no event left in it: the held sample
    /// delivered, the left-hand limit at the next breakpoint, the state and
    /// the road there kept for the next interval.
    pub(super) fn close_interval<O: Observer + ?Sized>(&mut self, obs: &mut O) {
        let cfg = self.cfg;
        let (nz, nt) = (cfg.ss.nz(), self.nt);
        self.pending.flush(obs, cfg, self.dt);
        let cur = self.w.cur(nz + 2 * nt);
        if !self.last {
            // The left-hand limit at the next breakpoint instant.
            cfg.outputs.apply(cur, &mut self.out);
            road_at(&self.xi, &self.rate, self.t0, self.t1, &mut self.road);
            if self.unilateral {
                super::piece::contact_outputs(
                    cfg,
                    &self.p_n,
                    &self.road,
                    &self.rate,
                    &mut self.out,
                    &mut self.g,
                );
            }
            obs.event(self.t1, &self.out);
        }
        if self.z.len() == nz {
            self.z.as_mut_slice().copy_from_slice(&cur[..nz]);
        } else {
            self.z = DVector::from_column_slice(&cur[..nz]);
        }
        road_at(
            &self.xi,
            &self.rate,
            self.t0,
            self.t1.min(self.tl.duration_s),
            self.xi_prev.as_mut_slice(),
        );
    }
}
