//! What a run keeps as the solver delivers it: rider acceleration, weighted
//! outputs, tire forces and contact events, and their refined extremes.

use crate::solver::{Block, Observer, Sample};

/// Collects the rider acceleration (unweighted and exactly weighted), the
/// tire forces and the outputs at breakpoint instants of a run.
pub(super) struct Collector {
    pub(super) static_n: Vec<f64>,
    pub(super) rider: Vec<f64>,
    /// The filtered rider accelerations, one vector per model filter.
    pub(super) filtered: Vec<Vec<f64>>,
    /// Dynamic force of each tire at every sample, N.
    pub(super) forces: Vec<Vec<f64>>,
    pub(super) dt_s: f64,
    /// Breakpoint and contact-event instants, s.
    pub(super) events_s: Vec<f64>,
    /// Contact events: time, tire, airborne after it.
    pub(super) contacts: Vec<(f64, usize, bool)>,
    /// Rider acceleration and tire forces at every event instant (1 + tires
    /// each; one-sided limits, two per breakpoint).
    pub(super) event_outs: Vec<f64>,
    /// The solver's smallest `F_lin` of each tire (unilateral runs), N.
    pub(super) f_lin_min: Option<Vec<f64>>,
}

/// What the contact events of a run say, per tire (see [`RunMetrics`]).
pub(super) struct ContactSummary {
    pub(super) airborne_time_s: Vec<f64>,
    pub(super) take_offs: Vec<usize>,
    pub(super) first_take_off_s: Vec<Option<f64>>,
    pub(super) last_landing_s: Vec<Option<f64>>,
    pub(super) max_landing_force_n: Vec<Option<f64>>,
}

impl Collector {
    #[inline]
    pub(super) fn take(&mut self, out: &[f64]) {
        let nt = self.forces.len();
        self.rider.push(out[0]);
        for (f, v) in self.filtered.iter_mut().zip(&out[1 + nt..]) {
            f.push(*v);
        }
        for (f, v) in self.forces.iter_mut().zip(&out[1..1 + nt]) {
            f.push(*v);
        }
    }

    /// The largest (`sign` = 1) or smallest (−1) dynamic force of tire `i`
    /// ([`force_extreme`] of its samples, event outputs and breakpoints).
    pub(super) fn extreme(
        &self,
        i: usize,
        sign: f64,
        sampled: Option<crate::reduce::Extremes>,
    ) -> f64 {
        let r = Record {
            forces: &self.forces,
            event_outs: &self.event_outs,
            events_s: &self.events_s,
            dt_s: self.dt_s,
        };
        force_extreme(&r, i, sign, sampled)
    }
}

/// A run's tire forces as [`force_extreme`] reads them (a collector's, or a
/// kept run's).
pub(super) struct Record<'a> {
    pub(super) forces: &'a [Vec<f64>],
    /// Rider acceleration and tire forces at every event instant.
    pub(super) event_outs: &'a [f64],
    pub(super) events_s: &'a [f64],
    pub(super) dt_s: f64,
}

/// The largest (`sign` = 1) or smallest (−1) dynamic force of tire `i`:
/// the sampled extreme refined by the parabola through it and its two
/// neighbours (error O(dt⁴) for a smooth force), and the breakpoint limits.
/// Where a breakpoint or contact event lies between the neighbours the
/// force is smooth only on each side of it, so the neighbour across it is
/// replaced by the event's one-sided limit on the sample's side (a
/// parabola through three unevenly spaced points). `sampled`: the extremes
/// of the tire's samples ([`crate::reduce::extremes`]).
pub(super) fn force_extreme(
    r: &Record<'_>,
    i: usize,
    sign: f64,
    sampled: Option<crate::reduce::Extremes>,
) -> f64 {
    let f = &r.forces[i];
    let nt = r.forces.len();
    let at_events = r
        .event_outs
        .chunks_exact(1 + nt)
        .fold(f64::NEG_INFINITY, |m, e| m.max(sign * e[1 + i]));
    // The extreme sample and its first index.
    let Some(e) = sampled else {
        return sign * at_events;
    };
    let k = if sign > 0.0 { e.at_max } else { e.at_min };
    let mut best = sign * f[k];
    if k > 0 && k + 1 < f.len() {
        let (t0, t1) = ((k - 1) as f64 * r.dt_s, (k + 1) as f64 * r.dt_s);
        let kink = !events_within(r.events_s, t0, t1).is_empty();
        let (y0, y1, y2) = (sign * f[k - 1], sign * f[k], sign * f[k + 1]);
        if !kink {
            let curv = y0 - 2.0 * y1 + y2;
            if curv < 0.0 {
                let delta = 0.5 * (y0 - y2) / curv;
                if delta.abs() <= 1.0 {
                    best = best.max(y1 - 0.25 * (y0 - y2) * delta);
                }
            }
        } else if let Some(v) = one_sided_vertex(r, i, sign, k) {
            best = best.max(v);
        }
    }
    sign * best.max(at_events)
}

/// The indices of the events strictly between `lo_s` and `hi_s` (the
/// solver reports them in time order, so two binary searches find them).
fn events_within(events_s: &[f64], lo_s: f64, hi_s: f64) -> std::ops::Range<usize> {
    let a = events_s.partition_point(|&t| t <= lo_s);
    let b = events_s.partition_point(|&t| t < hi_s);
    a..b.max(a)
}

/// The vertex of the parabola through sample `k` of tire `i` and its
/// nearest neighbours on the same smooth piece (a sample, or the limit at
/// an event instant on `k`'s side), in `sign` units; `None` when the
/// parabola is not concave there, its vertex lies outside the three points,
/// or the sample is itself at an event. The events at a breakpoint instant
/// are recorded left limit first, then the right one (the solver's
/// `obs.event` calls).
pub(super) fn one_sided_vertex(r: &Record<'_>, i: usize, sign: f64, k: usize) -> Option<f64> {
    let nt = r.forces.len();
    let f = &r.forces[i];
    let tk = k as f64 * r.dt_s;
    let value = |j: usize| sign * r.event_outs[j * (1 + nt) + 1 + i];
    // The events nearest tk on each side within a sample.
    let mut left: Option<(f64, f64)> = None;
    let mut right: Option<(f64, f64)> = None;
    let near = events_within(r.events_s, tk - r.dt_s, tk + r.dt_s);
    for (j, &t) in r
        .events_s
        .iter()
        .enumerate()
        .take(near.end)
        .skip(near.start)
    {
        if t == tk {
            return None;
        }
        if t > tk - r.dt_s && t < tk {
            // The right limit: the last entry at the latest instant.
            if left.is_none_or(|(tl, _)| t >= tl) {
                left = Some((t, value(j)));
            }
        } else if t > tk && t < tk + r.dt_s && right.is_none_or(|(tr, _)| t < tr) {
            // The left limit: the first entry at the earliest instant.
            right = Some((t, value(j)));
        }
    }
    let p0 = left.unwrap_or((tk - r.dt_s, sign * f[k - 1]));
    let p2 = right.unwrap_or((tk + r.dt_s, sign * f[k + 1]));
    let y1 = sign * f[k];
    // The parabola through three points (Newton's divided differences):
    // y = y1 + b·(t − tk) + a·(t − tk)², b the slope at tk.
    let (h0, h2) = (tk - p0.0, p2.0 - tk);
    let d01 = (y1 - p0.1) / h0;
    let d12 = (p2.1 - y1) / h2;
    let a = (d12 - d01) / (h0 + h2);
    if !a.is_finite() || a >= 0.0 {
        return None;
    }
    let b = d01 + a * h0;
    let tv = -b / (2.0 * a);
    (tv >= -h0 && tv <= h2).then_some(y1 + b * tv + a * tv * tv)
}

/// The smallest linear tire force of each tire under unilateral contact:
/// the solver's `f_lin_n` (sampled, and refined at contact windows), or the
/// tire force's minimum refined between samples (`refined_n`, static load
/// included) where that is lower and not negative — while a wheel is on
/// the road its linear force is its force, so the refined minimum is the
/// same quantity without the sampling error (docs/model.md §4); a negative
/// refined force is a parabola dipping below a force that the contact
/// watch saw stay at or above zero, not a lift-off.
pub(super) fn in_contact_minimum(f_lin_n: &[f64], refined_n: &[f64]) -> Vec<f64> {
    f_lin_n
        .iter()
        .zip(refined_n)
        .map(|(&f, &r)| if r >= 0.0 { f.min(r) } else { f })
        .collect()
}

impl Collector {
    /// Airborne times, take-offs and landing peaks from the contact events
    /// of a record of `duration_s`.
    pub(super) fn contact_summary(&self, duration_s: f64) -> ContactSummary {
        let nt = self.forces.len();
        let mut c = ContactSummary {
            airborne_time_s: vec![0.0; nt],
            take_offs: vec![0; nt],
            first_take_off_s: vec![None; nt],
            last_landing_s: vec![None; nt],
            max_landing_force_n: vec![None; nt],
        };
        let mut off_since: Vec<Option<f64>> = vec![None; nt];
        let mut skip_landing = vec![false; nt];
        for (j, &(t, i, airborne)) in self.contacts.iter().enumerate() {
            // A take-off and a landing at the same instant (a force that
            // touches zero and rises again) is no flight: neither counts.
            let touch = |other: &(f64, usize, bool)| other.0 == t && other.1 == i;
            if airborne {
                if self.contacts[j + 1..]
                    .iter()
                    .find(|o| o.1 == i)
                    .is_some_and(|o| touch(o) && !o.2)
                {
                    skip_landing[i] = true;
                    continue;
                }
                c.take_offs[i] += 1;
                c.first_take_off_s[i].get_or_insert(t);
                off_since[i] = Some(t);
            } else {
                if std::mem::take(&mut skip_landing[i]) {
                    // The landing of a skipped zero-length take-off.
                    continue;
                }
                if let Some(t0) = off_since[i].take() {
                    c.airborne_time_s[i] += t - t0;
                }
                c.last_landing_s[i] = Some(t);
                // The impact: the force's first peak after the landing.
                let f = &self.forces[i];
                let mut k = ((t / self.dt_s).ceil() as usize).min(f.len().saturating_sub(1));
                while k + 1 < f.len() && f[k + 1] >= f[k] {
                    k += 1;
                }
                let peak = self.static_n[i] + f.get(k).copied().unwrap_or(-self.static_n[i]);
                let best = c.max_landing_force_n[i].get_or_insert(peak);
                *best = best.max(peak);
            }
        }
        for (i, t0) in off_since.iter().enumerate() {
            if let Some(t0) = t0 {
                c.airborne_time_s[i] += duration_s - t0;
            }
        }
        c
    }
}

impl Observer for Collector {
    fn contact(&mut self, t_s: f64, tire: usize, airborne: bool) {
        self.contacts.push((t_s, tire, airborne));
    }

    fn contact_margin(&mut self, f_lin_min_n: &[f64]) {
        self.f_lin_min = Some(f_lin_min_n.to_vec());
    }

    fn block(&mut self, b: &Block<'_>) {
        let n = b.n_out;
        let nt = self.forces.len();
        // Rider, two tires and one filter (the five-dof and the half-car
        // with a weighting): four steps at a time as a 4×4 transpose.
        if let ([front, rear], [filtered]) = (&mut self.forces[..], &mut self.filtered[..])
            && n == 4
            && crate::lti::simd::extend_columns4(b.outs, [&mut self.rider, front, rear, filtered])
        {
            return;
        }
        // Column by column: exact-size extends.
        extend_column(&mut self.rider, b.outs, n, 0);
        for (j, f) in self.filtered.iter_mut().enumerate() {
            extend_column(f, b.outs, n, 1 + nt + j);
        }
        for (i, f) in self.forces.iter_mut().enumerate() {
            extend_column(f, b.outs, n, 1 + i);
        }
    }

    fn start(&mut self, n: usize, dt: f64) {
        self.dt_s = dt;
        self.rider.clear();
        self.rider.reserve(n);
        for f in self.filtered.iter_mut().chain(self.forces.iter_mut()) {
            f.clear();
            f.reserve(n);
        }
        self.events_s.clear();
        self.contacts.clear();
        self.event_outs.clear();
        self.f_lin_min = None;
    }

    fn breakpoints(&mut self, n_instants: usize) {
        let nt = self.forces.len();
        self.events_s.reserve(2 * n_instants);
        self.event_outs.reserve(2 * n_instants * (1 + nt));
    }
    #[inline]
    fn sample(&mut self, s: &Sample<'_>) {
        self.take(s.out);
    }

    fn event(&mut self, t_s: f64, out: &[f64]) {
        let nt = self.forces.len();
        self.events_s.push(t_s);
        self.event_outs.extend_from_slice(&out[..1 + nt]);
    }
}

/// Appends column `c` of the rows of `n` values in `outs` to `dst`.
#[inline]
pub(super) fn extend_column(dst: &mut Vec<f64>, outs: &[f64], n: usize, c: usize) {
    fn rows<const N: usize>(dst: &mut Vec<f64>, outs: &[f64], c: usize) {
        let (rows, _) = outs.as_chunks::<N>();
        dst.extend(rows.iter().map(|r| r[c]));
    }
    match n {
        2 => rows::<2>(dst, outs, c),
        3 => rows::<3>(dst, outs, c),
        4 => rows::<4>(dst, outs, c),
        5 => rows::<5>(dst, outs, c),
        6 => rows::<6>(dst, outs, c),
        7 => rows::<7>(dst, outs, c),
        _ => dst.extend(outs.chunks_exact(n).map(|r| r[c])),
    }
}
