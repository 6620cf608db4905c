//! The exact solver: a vehicle crossing a piecewise-linear
//! road is an LTI system between the instants a wheel crosses a breakpoint
//! (the paper's phases). [`simulate`] steps exactly to each such instant and
//! uses the first-order-hold exponential in between: the uniform-`dt` step is
//! computed once per contact configuration, in real modal form
//! ([`modal`], O(n) a step) where the basis is well conditioned and densely
//! ([`discrete::Step`]) otherwise or when an observer wants the whole state;
//! steps to and from a breakpoint instant use the modal closed forms.
//!
//! One entry point, [`simulate`], streams samples to an [`Observer`];
//! [`forced_response`] records them all into a [`TimeResponse`] with named
//! signals.

pub mod discrete;
pub mod modal;
pub mod state_space;

use crate::error::{Error, Result};
use crate::profile::Travel;
use crate::vehicle::{Contact, Multibody};
pub use discrete::Step;
use nalgebra::DVector;
pub use state_space::StateSpace;

/// How the compliant roadway is applied (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compliance {
    /// Deck/slab tires rigid, pavement tires in series with the roadway.
    Switched,
    /// The paper's "new tires" for the whole passage.
    Series,
}

impl Compliance {
    /// Parses `switched` or `series`.
    pub fn parse(what: &str, s: &str) -> Result<Self> {
        match s {
            "switched" => Ok(Compliance::Switched),
            "series" => Ok(Compliance::Series),
            _ => Err(Error::invalid(
                what,
                format!("expected 'switched' or 'series', got '{s}'"),
            )),
        }
    }
    /// `switched` or `series`.
    pub fn name(self) -> &'static str {
        match self {
            Compliance::Switched => "switched",
            Compliance::Series => "series",
        }
    }
}

/// Whether a jump in the road gives the axle the tire damper's impulse `c_t·Δ` (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepImpulse {
    /// Exact for the model: the axle velocity jumps by `c_t·Δ/m_axle`.
    Include,
    /// The paper's assumption: a step changes no velocity.
    Neglect,
}

impl StepImpulse {
    /// Parses `include` or `neglect`.
    pub fn parse(what: &str, s: &str) -> Result<Self> {
        match s {
            "include" => Ok(StepImpulse::Include),
            "neglect" => Ok(StepImpulse::Neglect),
            _ => Err(Error::invalid(
                what,
                format!("expected 'include' or 'neglect', got '{s}'"),
            )),
        }
    }
    /// `include` or `neglect`.
    pub fn name(self) -> &'static str {
        match self {
            StepImpulse::Include => "include",
            StepImpulse::Neglect => "neglect",
        }
    }
}

/// The approach roadway under the pavement (docs/model.md §2, paper eqs. 31–32).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roadway {
    /// Roadway stiffness k, N/m; `None` for a rigid pavement.
    pub stiffness_n_m: Option<f64>,
    /// Roadway damping c, N·s/m; `None` means the paper's `c/c_t = k/k_t`.
    pub damping_n_s_m: Option<f64>,
    /// How the compliance is applied.
    pub compliance: Compliance,
}

impl Default for Roadway {
    fn default() -> Self {
        Roadway {
            stiffness_n_m: None,
            damping_n_s_m: None,
            compliance: Compliance::Switched,
        }
    }
}

/// The system of one contact configuration, with its cached `dt` step and
/// output rows on `w = [z; ξ; ξ̇]`.
#[derive(Debug, Clone)]
pub struct Config {
    /// Which tires are on the pavement (bit i: tire i).
    pub mask: usize,
    /// Contacts per tire.
    pub contacts: Vec<Contact>,
    /// The state space.
    pub ss: StateSpace,
    /// The exact step of length `dt`.
    pub step: Step,
    /// The outputs every sample carries, as rows on w: rider acceleration
    /// (m/s²), then the dynamic force of each tire (N).
    pub outputs: discrete::Rows,
    /// Road offset per tire, m: `−P_static/k` on a compliant pavement.
    pub offset_m: Vec<f64>,
    /// The output rows as a matrix (1 + tires) × nw.
    pub out_matrix: nalgebra::DMatrix<f64>,
    /// The modal form of this configuration's `dt` step, when well conditioned.
    pub modal: Option<ModalData>,
}

/// A configuration's `dt` step and outputs in real modal coordinates.
#[derive(Debug, Clone)]
pub struct ModalData {
    /// The basis.
    pub basis: modal::Modal,
    /// The exact `dt` step.
    pub step: modal::ModalStep,
    /// Output rows on ζ (outputs × np).
    pub out_z: modal::ModalOutputs,
    /// B in modal coordinates (np × nu), for closed-form partial steps.
    pub b_modal: nalgebra::DMatrix<f64>,
}

impl Config {
    /// Advances `w = [z; ξ0; ξ̇]` by a step of `h_s` (≤ dt, to or from a
    /// breakpoint instant) into `z_out`: in modal form by closed forms when
    /// the basis exists, else with the model's cached dense exponential.
    pub fn partial_step(&self, model: &Model, h_s: f64, w: &[f64], z_out: &mut [f64]) {
        let nz = self.ss.nz();
        let nu = self.ss.nu();
        match &self.modal {
            Some(md) => {
                let st = modal::ModalStep::analytic(&md.basis, &md.b_modal, h_s);
                let z = nalgebra::DVector::from_column_slice(&w[..nz]);
                let mut zeta: Vec<f64> = (&md.basis.vinv * z).iter().copied().collect();
                let s: Vec<f64> = (0..md.basis.np)
                    .map(|p| {
                        (0..nu)
                            .map(|u| st.g0[(p, u)] * w[nz + u] + st.g1[(p, u)] * w[nz + nu + u])
                            .sum()
                    })
                    .collect();
                st.advance(&mut zeta, &s);
                let back = &md.basis.v * nalgebra::DVector::from_vec(zeta);
                z_out.copy_from_slice(back.as_slice());
            }
            None => model.partial_step(self.mask, h_s).apply(w, z_out),
        }
    }
}

/// A continuous linear filter of the rider acceleration, appended to the
/// vehicle's state space so that its output is exact (docs/model.md, "Exact
/// frequency weighting"): `ẋf = af·xf + bf·a`, `y = cf·xf + df·a`.
#[derive(Debug, Clone, PartialEq)]
pub struct RiderFilter {
    /// A name for the output (e.g. the weighting's, `Wk`).
    pub name: String,
    /// State matrix (nf × nf), 1/s.
    pub af: nalgebra::DMatrix<f64>,
    /// Input column (nf × 1).
    pub bf: nalgebra::DMatrix<f64>,
    /// Output row (1 × nf).
    pub cf: nalgebra::DMatrix<f64>,
    /// Feedthrough.
    pub df: f64,
}

/// A vehicle prepared for simulation on a given roadway with a given `dt`:
/// the systems of every contact configuration and their `dt` steps.
#[derive(Debug)]
pub struct Model {
    /// The multibody description.
    pub multibody: Multibody,
    /// Filters of the rider acceleration whose outputs every sample carries
    /// after the tire forces.
    pub filters: Vec<RiderFilter>,
    /// The approach roadway.
    pub roadway: Roadway,
    /// Output sampling interval, s.
    pub dt_s: f64,
    configs: Vec<Config>,
    /// Partial steps (to and from breakpoint instants) by configuration and
    /// length: repeated runs at one speed (a root search) reuse them.
    partial: std::sync::Mutex<Vec<(usize, u64, std::sync::Arc<Step>)>>,
}

impl Clone for Model {
    fn clone(&self) -> Self {
        Model {
            multibody: self.multibody.clone(),
            filters: self.filters.clone(),
            roadway: self.roadway,
            dt_s: self.dt_s,
            configs: self.configs.clone(),
            partial: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl Model {
    /// Prepares `multibody` on `roadway` for sampling interval `dt_s`.
    pub fn new(multibody: Multibody, roadway: Roadway, dt_s: f64) -> Result<Model> {
        Model::with_rider_filters(multibody, roadway, dt_s, Vec::new())
    }

    /// As [`Model::new`], with `filters` of the rider acceleration appended
    /// to every configuration's state space; sample outputs are the rider
    /// acceleration, the tire forces, then one output per filter.
    pub fn with_rider_filters(
        multibody: Multibody,
        roadway: Roadway,
        dt_s: f64,
        filters: Vec<RiderFilter>,
    ) -> Result<Model> {
        crate::error::positive("--dt", dt_s)?;
        let nt = multibody.tires.len();
        let mut configs: Vec<Config> = Vec::with_capacity(1 << nt);
        for mask in 0..(1usize << nt) {
            let mut contacts = Vec::with_capacity(nt);
            let mut offset_m = Vec::with_capacity(nt);
            for (i, t) in multibody.tires.iter().enumerate() {
                let on_pavement = mask & (1 << i) != 0;
                let (contact, off) = match roadway.stiffness_n_m {
                    None => (Contact::Rigid, 0.0),
                    Some(k) => {
                        let compliant = on_pavement || roadway.compliance == Compliance::Series;
                        let contact = if !compliant {
                            Contact::Rigid
                        } else {
                            match roadway.damping_n_s_m {
                                Some(c)
                                    if (c - k * t.c_n_s_m / t.k_n_m).abs()
                                        > 1e-9 * c.abs().max(1.0) =>
                                {
                                    Contact::Node {
                                        k_n_m: k,
                                        c_n_s_m: c,
                                    }
                                }
                                _ => Contact::Series { k_n_m: k },
                            }
                        };
                        let off = if on_pavement {
                            -t.static_load_n / k
                        } else {
                            0.0
                        };
                        (contact, off)
                    }
                };
                contacts.push(contact);
                offset_m.push(off);
            }
            if let Some(same) = configs.iter().find(|c| c.contacts == contacts) {
                let mut c = same.clone();
                c.mask = mask;
                c.offset_m = offset_m;
                configs.push(c);
                continue;
            }
            let so = multibody.assemble(&contacts);
            let mut ss = StateSpace::new(&so)?;
            for f in &filters {
                ss = ss.with_rider_filter(&f.af, &f.bf, &f.cf, f.df);
            }
            let step = Step::new(&ss, dt_s);
            let nf = filters.len();
            let mut out_rows = nalgebra::DMatrix::zeros(1 + nt + nf, ss.nz() + 2 * nt);
            out_rows.row_mut(0).copy_from(&ss.rider_acc.transpose());
            for t in 0..nt {
                out_rows.row_mut(1 + t).copy_from(&ss.tire_force.row(t));
            }
            for f in 0..nf {
                out_rows
                    .row_mut(1 + nt + f)
                    .copy_from(&ss.filter_out.row(f));
            }
            let outputs = discrete::Rows::new(&out_rows);
            let modal = modal::Modal::new(&ss.a).map(|basis| {
                let step = modal::ModalStep::new(&basis, &ss.b, dt_s);
                let out_z = modal::ModalOutputs::new(&(out_rows.columns(0, ss.nz()) * &basis.v));
                let b_modal = &basis.vinv * &ss.b;
                ModalData {
                    basis,
                    step,
                    out_z,
                    b_modal,
                }
            });
            configs.push(Config {
                mask,
                contacts,
                ss,
                step,
                outputs,
                offset_m,
                out_matrix: out_rows,
                modal,
            });
        }
        Ok(Model {
            multibody,
            filters,
            roadway,
            dt_s,
            configs,
            partial: std::sync::Mutex::new(Vec::new()),
        })
    }

    /// The exact step of length `h_s` in configuration `mask`, cached.
    pub fn partial_step(&self, mask: usize, h_s: f64) -> std::sync::Arc<Step> {
        let key = h_s.to_bits();
        let mut cache = self.partial.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, _, s)) = cache.iter().find(|(m, k, _)| *m == mask && *k == key) {
            return s.clone();
        }
        let s = std::sync::Arc::new(Step::new(&self.configs[mask].ss, h_s));
        if cache.len() >= 64 {
            cache.clear();
        }
        cache.push((mask, key, s.clone()));
        s
    }

    /// The configuration with tires on the pavement given by `mask`.
    pub fn config(&self, mask: usize) -> &Config {
        &self.configs[mask]
    }

    /// Static wheel loads, N, front to rear.
    pub fn static_loads_n(&self) -> Vec<f64> {
        self.multibody
            .tires
            .iter()
            .map(|t| t.static_load_n)
            .collect()
    }

    /// The number of tires.
    pub fn n_tires(&self) -> usize {
        self.multibody.tires.len()
    }
}

/// How the vehicle drives over a traversed profile (docs/model.md §2).
#[derive(Debug, Clone)]
pub struct Drive {
    /// The profile in travel coordinates.
    pub travel: Travel,
    /// Constant speed, m/s.
    pub speed_m_s: f64,
    /// Distance of the front wheel before the first breakpoint at t = 0, m.
    pub lead_in_m: f64,
    /// Record length, s; `None`: until the last axle is 5 s past the last breakpoint.
    pub duration_s: Option<f64>,
    /// What a road jump does to the axle velocities.
    pub step_impulse: StepImpulse,
}

/// The time-line of a passage: the instants wheels cross breakpoints and the
/// segment each wheel is on in between.
#[derive(Debug, Clone)]
pub struct Timeline {
    /// Interval start times, s (the first is 0).
    pub starts_s: Vec<f64>,
    /// Segment index of each wheel in each interval (`[interval][wheel]`).
    pub segments: Vec<Vec<usize>>,
    /// Segment index of each wheel just before t = 0.
    pub initial_segments: Vec<usize>,
    /// End of the record, s.
    pub duration_s: f64,
    /// Front-wheel travel coordinate at t = 0, m.
    pub s0_m: f64,
    /// Distances of the wheels behind the front wheel, m.
    pub behind_m: Vec<f64>,
}

impl Drive {
    /// The default record length: until the last wheel is 5 s past the last breakpoint.
    pub fn default_duration_s(&self, behind_m: &[f64]) -> f64 {
        let s0 = self.travel.breaks_s_m[0] - self.lead_in_m;
        let last = *self
            .travel
            .breaks_s_m
            .last()
            .expect("a profile has a breakpoint");
        let l = behind_m.iter().copied().fold(0.0, f64::max);
        (last + l - s0) / self.speed_m_s + 5.0
    }

    /// Builds the time-line for wheels at `behind_m` behind the front wheel.
    pub fn timeline(&self, behind_m: &[f64]) -> Result<Timeline> {
        crate::error::positive("--speed", self.speed_m_s)?;
        crate::error::non_negative("--lead-in", self.lead_in_m)?;
        let duration = match self.duration_s {
            Some(d) => crate::error::positive("--duration", d)?,
            None => self.default_duration_s(behind_m),
        };
        let v = self.speed_m_s;
        let s0 = self.travel.breaks_s_m[0] - self.lead_in_m;
        let cross = |i: usize, s_j: f64| (s_j + behind_m[i] - s0) / v;
        let mut times: Vec<f64> = vec![0.0];
        for i in 0..behind_m.len() {
            for &sj in &self.travel.breaks_s_m {
                let t = cross(i, sj);
                if t > 0.0 && t < duration {
                    times.push(t);
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * duration.max(1.0));
        // Breakpoints are in increasing travel order, so the number a wheel
        // has crossed by time t is a binary search (O(log n)).
        let seg_at = |i: usize, t: f64, strict: bool| {
            self.travel.breaks_s_m.partition_point(|&sj| {
                let tc = cross(i, sj);
                if strict {
                    tc < t
                } else {
                    tc <= t + 1e-12 * duration.max(1.0)
                }
            })
        };
        let segments = times
            .iter()
            .map(|&t| (0..behind_m.len()).map(|i| seg_at(i, t, false)).collect())
            .collect();
        let initial_segments = (0..behind_m.len()).map(|i| seg_at(i, 0.0, true)).collect();
        Ok(Timeline {
            starts_s: times,
            segments,
            initial_segments,
            duration_s: duration,
            s0_m: s0,
            behind_m: behind_m.to_vec(),
        })
    }
}

/// The most samples one simulation records (50 million: 14 h at 1 ms).
pub const MAX_SAMPLES: usize = 50_000_000;

/// One output sample handed to an [`Observer`].
pub struct Sample<'a> {
    /// Sample index (t = k·dt).
    pub k: usize,
    /// Time, s.
    pub t_s: f64,
    /// `w = [z; ξ; ξ̇]` of the configuration in force, for observers that
    /// ask for it ([`Observer::wants_state`]); `None` otherwise.
    pub w: Option<&'a [f64]>,
    /// Road heights under the tires as the solver sees them (with the
    /// compliant offset), m.
    pub xi: &'a [f64],
    /// Rider acceleration (m/s²), then each tire's dynamic force (N).
    pub out: &'a [f64],
    /// The configuration in force.
    pub config: &'a Config,
}

impl Sample<'_> {
    /// Rider (seat point) vertical acceleration, m/s².
    #[inline]
    pub fn rider_acc_m_s2(&self) -> f64 {
        self.out[0]
    }
    /// Dynamic part of tire i's force, N (add the static load for the total).
    #[inline]
    pub fn tire_force_dynamic_n(&self, i: usize) -> f64 {
        self.out[1 + i]
    }
    /// Road height under tire i as the solver sees it (with the compliant offset), m.
    #[inline]
    pub fn road_m(&self, i: usize) -> f64 {
        self.xi[i]
    }
}

/// Receives the samples of a simulation, in time order.
pub trait Observer {
    /// Called once before the first sample with the number of samples.
    fn start(&mut self, _n_samples: usize, _dt_s: f64) {}
    /// Called for each sample.
    fn sample(&mut self, s: &Sample<'_>);
    /// Called at every breakpoint instant `t_s` (off the sample grid in
    /// general) twice: with the outputs just before it, then just after it
    /// (one-sided limits; they differ at a road jump). For exact extremes;
    /// the default ignores them.
    fn event(&mut self, _t_s: f64, _out: &[f64]) {}
    /// Whether samples must carry the whole state `w` (slower: the solver
    /// then steps densely instead of in modal form).
    fn wants_state(&self) -> bool {
        false
    }
    /// Called for a run of consecutive samples computed together (the modal
    /// path); the default hands them to [`Observer::sample`] one by one.
    fn block(&mut self, b: &Block<'_>) {
        // Up to 8 tires on the stack (no allocation in the time loop).
        let mut buf = [0.0f64; 8];
        let mut heap = Vec::new();
        let xi: &mut [f64] = if b.xi0.len() <= buf.len() {
            &mut buf[..b.xi0.len()]
        } else {
            heap.resize(b.xi0.len(), 0.0);
            &mut heap
        };
        for (j, out) in b.outs.chunks_exact(b.n_out).enumerate() {
            for (x, (x0, dx)) in xi.iter_mut().zip(b.xi0.iter().zip(b.dxi)) {
                *x = x0 + (j as f64) * dx;
            }
            let k = b.k0 + j;
            self.sample(&Sample {
                k,
                t_s: k as f64 * b.dt_s,
                w: None,
                xi,
                out,
                config: b.config,
            });
        }
    }
}

/// Consecutive samples `k0 .. k0 + n` computed together: their outputs
/// (rider acceleration, then each tire's dynamic force) sample after sample,
/// and the road heights, linear in the sample number.
pub struct Block<'a> {
    /// Index of the first sample.
    pub k0: usize,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// Outputs per sample.
    pub n_out: usize,
    /// `n · n_out` outputs.
    pub outs: &'a [f64],
    /// Road heights at the first sample, m.
    pub xi0: &'a [f64],
    /// Change of the road heights per sample, m.
    pub dxi: &'a [f64],
    /// The configuration in force.
    pub config: &'a Config,
}

/// Road inputs of interval `iv`: heights at time `t0` and rates, per wheel.
fn road_inputs(
    model: &Model,
    drive: &Drive,
    tl: &Timeline,
    segs: &[usize],
    t: f64,
    xi: &mut [f64],
    rate: &mut [f64],
) -> usize {
    let mut mask = 0;
    for (i, &sg) in segs.iter().enumerate() {
        if drive.travel.segments[sg].pavement {
            mask |= 1 << i;
        }
    }
    let cfg = model.config(mask);
    for (i, &sg) in segs.iter().enumerate() {
        let seg = &drive.travel.segments[sg];
        let s = tl.s0_m + drive.speed_m_s * t - tl.behind_m[i];
        xi[i] = seg.height_m(s) + cfg.offset_m[i];
        rate[i] = seg.slope * drive.speed_m_s;
    }
    mask
}

/// Re-expresses the state of configuration `from` (road `xi_from`) in
/// configuration `to`: displacements and massive velocities continuous, a
/// new roadway node starting at the height its tire stood on, and the true
/// state of every rider filter continuous (its encoded part re-expressed).
fn transfer_state(
    from: &Config,
    to: &Config,
    z: &DVector<f64>,
    xi_from: &DVector<f64>,
    xi_encode: &DVector<f64>,
) -> DVector<f64> {
    let mut z_to = transfer_vehicle_state(from, to, z, xi_from, xi_encode);
    let nf = to.ss.n_filter;
    if nf > 0 {
        let z0 = to.ss.nz() - nf;
        from.ss.filter_transfer(
            &to.ss,
            z.as_slice(),
            xi_from.as_slice(),
            xi_encode.as_slice(),
            &mut z_to.as_mut_slice()[z0..],
        );
    }
    z_to
}

fn transfer_vehicle_state(
    from: &Config,
    to: &Config,
    z: &DVector<f64>,
    xi_from: &DVector<f64>,
    xi_encode: &DVector<f64>,
) -> DVector<f64> {
    let (q, vm) = from.ss.decode(z, xi_from);
    if from.contacts == to.contacts {
        return to.ss.encode(&q, &vm, xi_encode);
    }
    let nv = from.ss.dof_names.len() - node_count(&from.contacts);
    let n_to = to.ss.dof_names.len();
    let mut q_to = DVector::zeros(n_to);
    q_to.rows_mut(0, nv).copy_from(&q.rows(0, nv));
    let (mut k_from, mut k_to) = (nv, nv);
    for (i, (cf, ct)) in from.contacts.iter().zip(&to.contacts).enumerate() {
        let had = matches!(cf, Contact::Node { .. });
        let has = matches!(ct, Contact::Node { .. });
        if has {
            q_to[k_to] = if had { q[k_from] } else { xi_from[i] };
            k_to += 1;
        }
        if had {
            k_from += 1;
        }
    }
    // Vehicle massive DOFs are the same set in every configuration.
    to.ss.encode(&q_to, &vm, xi_encode)
}

fn node_count(c: &[Contact]) -> usize {
    c.iter()
        .filter(|c| matches!(c, Contact::Node { .. }))
        .count()
}

/// Simulates `model` on `drive`, handing every sample `t = k·dt`,
/// `k = 0..=round(duration/dt)`, to `obs`. Samples at a breakpoint instant
/// show the state just after it. Returns the number of samples.
pub fn simulate<O: Observer + ?Sized>(model: &Model, drive: &Drive, obs: &mut O) -> Result<usize> {
    let behind: Vec<f64> = model
        .multibody
        .tires
        .iter()
        .map(|t| t.behind_front_m)
        .collect();
    let tl = drive.timeline(&behind)?;
    let dt = model.dt_s;
    if dt > tl.duration_s {
        return Err(Error::invalid(
            "--dt",
            format!(
                "{dt} s is longer than the record ({:.6} s); give a --dt below the --duration",
                tl.duration_s
            ),
        ));
    }
    // Samples at k·dt up to the end of the record (never past it).
    let n_samples = (tl.duration_s / dt * (1.0 + 1e-12)).floor() + 1.0;
    if n_samples.is_nan() || n_samples > MAX_SAMPLES as f64 {
        return Err(Error::invalid(
            "--duration",
            format!(
                "a record of {:.3e} s at dt = {dt} s is {n_samples:.3e} samples, over the limit of {MAX_SAMPLES}; \
                 shorten --duration, raise --dt, or raise --speed (the default duration is the rear axle's crossing + 5 s)",
                tl.duration_s
            ),
        ));
    }
    let n_steps = n_samples as usize - 1;
    let nt = behind.len();
    obs.start(n_steps + 1, dt);

    let mut xi = vec![0.0; nt];
    let mut rate = vec![0.0; nt];
    // Steady state just before t = 0.
    let mask0 = road_inputs(
        model,
        drive,
        &tl,
        &tl.initial_segments,
        0.0,
        &mut xi,
        &mut rate,
    );
    let mut cfg = model.config(mask0);
    let mut z = cfg.ss.steady_state(
        &DVector::from_column_slice(&xi),
        &DVector::from_column_slice(&rate),
    )?;
    let mut xi_prev = DVector::from_column_slice(&xi);

    let max_nz = (0..(1 << nt))
        .map(|m| model.config(m).ss.nz())
        .max()
        .unwrap_or(0);
    // Two buffers w = [z; ξ; ξ̇], alternated so that a step writes the next
    // state straight into the other buffer (no copy per step).
    let mut wa = vec![0.0; max_nz + 2 * nt];
    let mut wb = vec![0.0; max_nz + 2 * nt];
    let n_out_all = 1 + nt + model.filters.len();
    let mut out = vec![0.0; n_out_all];
    let use_modal = !obs.wants_state();
    let max_np = (0..(1 << nt))
        .filter_map(|m| model.config(m).modal.as_ref().map(|d| d.basis.np))
        .max()
        .unwrap_or(0);
    let (mut zeta, mut s_a, mut ds) = (Vec::with_capacity(max_np), Vec::new(), Vec::new());
    let mut sj = vec![0.0; max_np];
    // 8 doubles of slack for the kernel's full-width stores.
    let mut ybuf = vec![0.0; 256 * n_out_all + 8];
    let mut dxi = vec![0.0; nt];
    let mut k = 0usize;
    let n_iv = tl.starts_s.len();
    let tol = 1e-9 * dt;
    let mut nz;
    for iv in 0..n_iv {
        let t0 = tl.starts_s[iv];
        let t1 = if iv + 1 < n_iv {
            tl.starts_s[iv + 1]
        } else {
            tl.duration_s
        };
        let mask = road_inputs(model, drive, &tl, &tl.segments[iv], t0, &mut xi, &mut rate);
        let new_cfg = model.config(mask);
        let xi_new = DVector::from_column_slice(&xi);
        // Transition at t0 (docs/model.md §2): include → states (integrated forces)
        // held while ξ jumps; neglect → velocities held.
        let xi_enc = match drive.step_impulse {
            StepImpulse::Include => &xi_prev,
            StepImpulse::Neglect => &xi_new,
        };
        z = transfer_state(cfg, new_cfg, &z, &xi_prev, xi_enc);
        cfg = new_cfg;
        nz = cfg.ss.nz();
        let nw = nz + 2 * nt;
        let (mut cur, mut nxt) = (&mut wa[..nw], &mut wb[..nw]);
        cur[..nz].copy_from_slice(z.as_slice());
        cur[nz + nt..].copy_from_slice(&rate);
        nxt[nz + nt..].copy_from_slice(&rate);
        let set_xi = |w: &mut [f64], t: f64| {
            for i in 0..nt {
                w[nz + i] = xi[i] + rate[i] * (t - t0);
            }
        };
        set_xi(cur, t0);
        if iv > 0 {
            // The right-hand limit at a breakpoint instant (after a jump).
            cfg.outputs.apply(cur, &mut out);
            obs.event(t0, &out);
        }
        let last = iv + 1 == n_iv;
        let inside = |k: usize| {
            let tk = k as f64 * dt;
            k <= n_steps && if last { tk <= t1 + tol } else { tk < t1 - tol }
        };
        let mut t = t0;
        let mut first = true;
        while inside(k) {
            let tk = k as f64 * dt;
            let h = tk - t;
            if h > tol {
                if first && (h - dt).abs() > tol {
                    cfg.partial_step(model, h, cur, &mut nxt[..nz]);
                } else {
                    cfg.step.apply(cur, &mut nxt[..nz]);
                }
                std::mem::swap(&mut cur, &mut nxt);
                set_xi(cur, tk);
            }
            first = false;
            t = tk;
            cfg.outputs.apply(cur, &mut out);
            obs.sample(&Sample {
                k,
                t_s: tk,
                w: Some(cur),
                xi: &cur[nz..nz + nt],
                out: &out,
                config: cfg,
            });
            k += 1;
            // Hand over to the modal block when this configuration has one;
            // otherwise the dense exact step serves every sample of the interval.
            if use_modal && cfg.modal.is_some() && inside(k) {
                break;
            }
        }
        // Full dt steps in modal form: O(n) a step.
        if let (true, Some(md)) = (use_modal && inside(k) && k > 0, cfg.modal.as_ref()) {
            let np = md.basis.np;
            let zeta_v = &md.basis.vinv * nalgebra::DVector::from_column_slice(&cur[..nz]);
            zeta.clear();
            zeta.extend(zeta_v.iter());
            let xi_a: Vec<f64> = cur[nz..nz + nt].to_vec();
            // Input term of step j (from sample a + j − 1): s_a + (j − 1)·ds.
            s_a.clear();
            s_a.resize(np, 0.0);
            ds.clear();
            ds.resize(np, 0.0);
            for i in 0..nt {
                for p in 0..np {
                    s_a[p] += md.step.g0[(p, i)] * xi_a[i] + md.step.g1[(p, i)] * rate[i];
                    ds[p] += md.step.g0[(p, i)] * rate[i] * dt;
                }
            }
            let n_out = n_out_all;
            let mut o_a = vec![0.0; n_out];
            let mut d_o = vec![0.0; n_out];
            for r in 0..n_out {
                for i in 0..nt {
                    let (cu, cv) = (
                        cfg.out_matrix[(r, nz + i)],
                        cfg.out_matrix[(r, nz + nt + i)],
                    );
                    o_a[r] += cu * xi_a[i] + cv * rate[i];
                    d_o[r] += cu * rate[i] * dt;
                }
            }
            let mut xi_k = xi_a.clone();
            sj[..np].copy_from_slice(&s_a);
            let mut n_steps = 0;
            while inside(k + n_steps) {
                n_steps += 1;
            }
            // Blocks of steps computed in registers, then handed to the observer.
            const BLOCK: usize = 256;
            let mut done = 0;
            while done < n_steps {
                let m = (n_steps - done).min(BLOCK);
                modal::run(
                    &md.step,
                    &md.out_z,
                    &mut zeta,
                    &mut sj[..np],
                    &ds,
                    n_out,
                    m,
                    &mut ybuf,
                );
                for (j, y) in ybuf.chunks_exact_mut(n_out).take(m).enumerate() {
                    let jj = (done + j + 1) as f64;
                    for r in 0..n_out {
                        y[r] += o_a[r] + jj * d_o[r];
                    }
                }
                let jj = (done + 1) as f64;
                for i in 0..nt {
                    xi_k[i] = xi_a[i] + jj * dt * rate[i];
                    dxi[i] = dt * rate[i];
                }
                obs.block(&Block {
                    k0: k + done,
                    dt_s: dt,
                    n_out,
                    outs: &ybuf[..m * n_out],
                    xi0: &xi_k,
                    dxi: &dxi,
                    config: cfg,
                });
                done += m;
            }
            k += n_steps;
            t = (k - 1) as f64 * dt;
            let z_back = &md.basis.v * nalgebra::DVector::from_column_slice(&zeta);
            cur[..nz].copy_from_slice(z_back.as_slice());
            set_xi(cur, t);
        }
        let h = t1 - t;
        if !last && h > tol {
            cfg.partial_step(model, h, cur, &mut nxt[..nz]);
            std::mem::swap(&mut cur, &mut nxt);
            set_xi(cur, t1);
        }
        if !last {
            // The left-hand limit at the next breakpoint instant.
            cfg.outputs.apply(cur, &mut out);
            obs.event(t1, &out);
        }
        let w = cur;
        z = DVector::from_column_slice(&w[..nz]);
        xi_prev = DVector::from_column_slice(&w[nz..nz + nt]);
    }
    if k != n_steps + 1 {
        return Err(Error::Model(format!(
            "internal: {k} samples delivered where {} were due; please report this case",
            n_steps + 1
        )));
    }
    Ok(n_steps + 1)
}

/// A named, unit-carrying signal of a [`TimeResponse`].
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Column name with its unit, e.g. `y1_acc_m_s2`.
    pub name: String,
    /// Samples.
    pub values: Vec<f64>,
}

/// The whole time history of a run: time and named signals (python-control's
/// `TimeResponseData`, in spirit).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeResponse {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Signals, each as long as `time_s`.
    pub signals: Vec<Signal>,
}

impl TimeResponse {
    /// The signal called `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.signals
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.values.as_slice())
    }
}

/// Records every output of a simulation: DOF displacement, velocity and
/// acceleration, road height and tire force per tire, rider acceleration.
pub struct Recorder {
    names: Vec<String>,
    n_vehicle_dofs: usize,
    static_loads_n: Vec<f64>,
    /// The recorded response.
    pub response: TimeResponse,
}

fn dof_unit(name: &str) -> (&'static str, &'static str, &'static str) {
    if name == "phi" {
        ("rad", "rad_s", "rad_s2")
    } else {
        ("m", "m_s", "m_s2")
    }
}

impl Recorder {
    /// A recorder for `model`'s vehicle DOFs and tires.
    pub fn new(model: &Model) -> Recorder {
        let dofs = model.multibody.dof_names();
        let tires: Vec<String> = model
            .multibody
            .tires
            .iter()
            .map(|t| t.name.clone())
            .collect();
        let mut names = Vec::new();
        for d in &dofs {
            let (p, v, a) = dof_unit(d);
            names.push(format!("{d}_{p}"));
            names.push(format!("{d}_vel_{v}"));
            names.push(format!("{d}_acc_{a}"));
        }
        for t in &tires {
            names.push(format!("road_{t}_m"));
        }
        for t in &tires {
            names.push(format!("tire_force_{t}_n"));
        }
        names.push("rider_acc_m_s2".into());
        Recorder {
            n_vehicle_dofs: dofs.len(),
            static_loads_n: model.static_loads_n(),
            response: TimeResponse {
                time_s: Vec::new(),
                signals: names
                    .iter()
                    .map(|n| Signal {
                        name: n.clone(),
                        values: Vec::new(),
                    })
                    .collect(),
            },
            names,
        }
    }

    /// Signal names in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

impl Observer for Recorder {
    fn wants_state(&self) -> bool {
        true
    }

    fn start(&mut self, n: usize, _dt: f64) {
        self.response.time_s.reserve(n);
        for s in &mut self.response.signals {
            s.values.reserve(n);
        }
    }

    fn sample(&mut self, s: &Sample<'_>) {
        self.response.time_s.push(s.t_s);
        let ss = &s.config.ss;
        let sig = &mut self.response.signals;
        let mut c = 0;
        let w = s.w.expect("the recorder asks for the state");
        for d in 0..self.n_vehicle_dofs {
            for m in [&ss.pos, &ss.vel, &ss.acc] {
                let v: f64 = m.row(d).iter().zip(w).map(|(a, b)| a * b).sum();
                sig[c].values.push(v);
                c += 1;
            }
        }
        let nt = self.static_loads_n.len();
        for i in 0..nt {
            sig[c].values.push(s.road_m(i) - s.config.offset_m[i]);
            c += 1;
        }
        for i in 0..nt {
            sig[c]
                .values
                .push(self.static_loads_n[i] + s.tire_force_dynamic_n(i));
            c += 1;
        }
        sig[c].values.push(s.rider_acc_m_s2());
    }
}

/// Runs `simulate` and records every signal.
pub fn forced_response(model: &Model, drive: &Drive) -> Result<TimeResponse> {
    let mut rec = Recorder::new(model);
    simulate(model, drive, &mut rec)?;
    Ok(rec.response)
}
