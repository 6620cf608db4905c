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

pub mod contact;
mod crossing;
/// The linear-systems layer, re-exported where the solver used to hold it.
pub use crate::lti::{MAX_SAMPLES, RiderFilter, discrete, modal, state_space};

pub use contact::TireContact;
pub use crossing::simulate;

use crate::error::{Error, Result};
use crate::profile::Travel;
use crate::vehicle::{Contact, Multibody};
pub use discrete::Step;
pub use state_space::StateSpace;

/// How the compliant roadway is applied (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compliance {
    /// Deck/slab tires rigid, pavement tires in series with the roadway.
    Switched,
    /// The paper's "new tires" for the whole passage.
    Series,
}

crate::names::named!(Compliance { Switched => "switched", Series => "series" });

/// Whether a jump in the road gives the axle the tire damper's impulse `c_t·Δ` (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepImpulse {
    /// Exact for the model: the axle velocity jumps by `c_t·Δ/m_axle`.
    Include,
    /// The paper's assumption: a step changes no velocity.
    Neglect,
}

crate::names::named!(StepImpulse { Include => "include", Neglect => "neglect" });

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
    /// The configuration's index: `pavement | airborne << tires` (bit i of
    /// `pavement`: tire i is on the pavement).
    pub mask: usize,
    /// Contacts per tire.
    pub contacts: Vec<Contact>,
    /// The state space.
    pub ss: StateSpace,
    /// The exact step of length `dt`.
    pub step: Step,
    /// The outputs every sample carries, as rows on w: rider acceleration
    /// (m/s²), then `F_lin − P` of each tire (N; the solver hands observers
    /// `−P`, a zero force, for an airborne wheel), then the filters.
    pub outputs: discrete::Rows,
    /// Road offset per tire, m: `−P_static/k` on a compliant pavement.
    pub offset_m: Vec<f64>,
    /// For an airborne wheel, the shift from the road as the solver sees it
    /// to the surface it lands on, m (`P/k` of a released roadway node, else 0).
    pub landing_shift_m: Vec<f64>,
    /// The output rows as a matrix (1 + tires) × nw.
    pub out_matrix: nalgebra::DMatrix<f64>,
    /// The time derivative of each tire's output row (tires × nw): with
    /// `r·w = r_z·z + r_u·u + r_u̇·u̇`, `d/dt = r_z·A·z + r_z·B·u + r_u·u̇`.
    pub rate_rows: nalgebra::DMatrix<f64>,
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
    /// Steps of any length up to `dt` by polynomials, for the kink chains
    /// of measured roads (`None` with a free rigid-body motion or a mode
    /// too fast for the series at this `dt`).
    pub partial: Option<crate::lti::partial::PartialSteps>,
    /// The outputs of eight steps from one state, for long blocks
    /// (`None` unless there are four outputs).
    pub octets: Option<crate::lti::octets::OutputOctets>,
}

impl Config {
    /// Which wheels are airborne (bit i: tire i).
    #[inline]
    pub fn airborne(&self) -> usize {
        self.mask >> self.contacts.len()
    }

    /// Stiffness (N/m) and damping (N·s/m) of the element airborne wheel `i`
    /// would land on; `None` in contact.
    #[inline]
    pub fn landing_kc(&self, i: usize) -> Option<(f64, f64)> {
        match self.contacts[i] {
            Contact::Airborne { k_n_m, c_n_s_m } => Some((k_n_m, c_n_s_m)),
            _ => None,
        }
    }

    /// The part of airborne wheel `i`'s contact function that the road
    /// gives, `k·(ξ + shift) + c·ξ̇` (N), for the road `road_m` and its rate
    /// (docs/model.md §2.3); 0 in contact (the output row holds it all).
    #[inline]
    pub fn landing_road_n(&self, i: usize, road_m: f64, rate_m_s: f64) -> f64 {
        match self.landing_kc(i) {
            Some((k, c)) => k * (road_m + self.landing_shift_m[i]) + c * rate_m_s,
            None => 0.0,
        }
    }

    /// Advances `w = [z; ξ0; ξ̇]` by a step of `h_s` (≤ dt, to or from a
    /// breakpoint instant) into `z_out`: in modal form by closed forms when
    /// the basis exists, else with the model's cached dense exponential.
    pub fn partial_step(&self, model: &Model, h_s: f64, w: &[f64], z_out: &mut [f64]) {
        let nz = self.ss.nz();
        let nu = self.ss.nu();
        match &self.modal {
            Some(md) => {
                // ζ = V⁻¹z, the closed-form step, z = Vζ: no allocation for
                // up to 64 modal states.
                let np = md.basis.np;
                let mut stack = [0.0f64; 64];
                let mut heap = Vec::new();
                let zeta: &mut [f64] = if np <= 64 {
                    &mut stack[..np]
                } else {
                    heap.resize(np, 0.0);
                    &mut heap
                };
                modal::to_modal(&md.basis, &w[..nz], zeta);
                modal::advance_exact(
                    &md.basis,
                    &md.b_modal,
                    h_s,
                    zeta,
                    &w[nz..nz + nu],
                    &w[nz + nu..nz + 2 * nu],
                );
                modal::from_modal(&md.basis, zeta, &mut z_out[..nz]);
            }
            None => model.partial_step(self.mask, h_s).apply(w, z_out),
        }
    }
}

/// A vehicle prepared for simulation on a given roadway with a given `dt`:
/// the systems of every contact configuration and their `dt` steps.
///
/// A configuration is indexed by `pavement | airborne << tires`: bit i of
/// `pavement` says tire i is on the (compliant) pavement, bit i of
/// `airborne` that its wheel has left the road (docs/model.md §2.3). The
/// configurations with every wheel on the road are built at once; airborne
/// ones when a crossing first needs them.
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
    /// Whether runs of kinks (a measured road's breakpoints) are stepped as
    /// chains in modal blocks (docs/model.md §3.3; the default), or interval
    /// by interval — the path the chains are tested against.
    pub kink_chains: bool,
    configs: Vec<std::sync::OnceLock<Config>>,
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
            kink_chains: self.kink_chains,
            configs: self
                .configs
                .iter()
                .map(|c| {
                    let cell = std::sync::OnceLock::new();
                    if let Some(c) = c.get() {
                        let _ = cell.set(c.clone());
                    }
                    cell
                })
                .collect(),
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
        crate::error::positive("dt_s", dt_s)?;
        let nt = multibody.tires.len();
        if nt > 4 {
            return Err(Error::Model(format!(
                "{nt} tires: the solver handles up to 4"
            )));
        }
        let model = Model {
            multibody,
            filters,
            roadway,
            dt_s,
            kink_chains: true,
            configs: (0..(1usize << (2 * nt)))
                .map(|_| std::sync::OnceLock::new())
                .collect(),
            partial: std::sync::Mutex::new(Vec::new()),
        };
        for mask in 0..(1usize << nt) {
            let (contacts, offset_m, shift_m) = model.contacts(mask);
            // Configurations that differ only in their offsets share a system.
            let same = (0..mask)
                .filter_map(|m| model.configs[m].get())
                .find(|c| c.contacts == contacts)
                .cloned();
            let cfg = match same {
                Some(mut c) => {
                    c.mask = mask;
                    c.offset_m = offset_m;
                    c.landing_shift_m = shift_m;
                    c
                }
                None => model.build(mask, contacts, offset_m, shift_m)?,
            };
            let _ = model.configs[mask].set(cfg);
        }
        Ok(model)
    }

    /// The contacts, road offsets and landing shifts of configuration `index`.
    fn contacts(&self, index: usize) -> (Vec<Contact>, Vec<f64>, Vec<f64>) {
        let nt = self.multibody.tires.len();
        let (pavement, airborne) = (index & ((1 << nt) - 1), index >> nt);
        let mut contacts = Vec::with_capacity(nt);
        let mut offset_m = Vec::with_capacity(nt);
        let mut shift_m = Vec::with_capacity(nt);
        for (i, t) in self.multibody.tires.iter().enumerate() {
            let on_pavement = pavement & (1 << i) != 0;
            let (contact, off) = match self.roadway.stiffness_n_m {
                None => (Contact::Rigid, 0.0),
                Some(k) => {
                    let compliant = on_pavement || self.roadway.compliance == Compliance::Series;
                    let contact = if !compliant {
                        Contact::Rigid
                    } else {
                        match self.roadway.damping_n_s_m {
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
            let mut shift = 0.0;
            let contact = if airborne & (1 << i) == 0 {
                contact
            } else {
                // The element the wheel lands on: the tire, or the tire and
                // roadway in series; a roadway node is released and the
                // wheel lands on the unloaded surface (docs/model.md §2.3).
                let (k, c) = match contact {
                    Contact::Series { k_n_m } => {
                        let f = k_n_m / t.k_n_m / (k_n_m / t.k_n_m + 1.0);
                        (t.k_n_m * f, t.c_n_s_m * f)
                    }
                    Contact::Node { .. } => {
                        shift = -off;
                        (t.k_n_m, t.c_n_s_m)
                    }
                    _ => (t.k_n_m, t.c_n_s_m),
                };
                Contact::Airborne {
                    k_n_m: k,
                    c_n_s_m: c,
                }
            };
            contacts.push(contact);
            offset_m.push(off);
            shift_m.push(shift);
        }
        (contacts, offset_m, shift_m)
    }

    /// Builds configuration `index` with its state space and `dt` step.
    fn build(
        &self,
        index: usize,
        contacts: Vec<Contact>,
        offset_m: Vec<f64>,
        landing_shift_m: Vec<f64>,
    ) -> Result<Config> {
        let nt = self.multibody.tires.len();
        let so = self.multibody.assemble(&contacts);
        let mut ss = StateSpace::new(&so)?;
        for f in &self.filters {
            ss = ss.with_rider_filter(&f.af, &f.bf, &f.cf, f.df);
        }
        let step = Step::new(&ss, self.dt_s);
        let nf = self.filters.len();
        let mut out_rows = nalgebra::DMatrix::zeros(1 + nt + nf, ss.nz() + 2 * nt);
        out_rows.row_mut(0).copy_from(&ss.rider_acc.transpose());
        for t in 0..nt {
            // F_lin − P: the tire force in contact; for an airborne wheel the
            // element's force less the road part, which the solver adds.
            out_rows.row_mut(1 + t).copy_from(&ss.landing_force.row(t));
        }
        for f in 0..nf {
            out_rows
                .row_mut(1 + nt + f)
                .copy_from(&ss.filter_out.row(f));
        }
        let outputs = discrete::Rows::new(&out_rows);
        let (nz, nu) = (ss.nz(), ss.nu());
        let mut rate_rows = nalgebra::DMatrix::zeros(nt, nz + 2 * nu);
        for t in 0..nt {
            let rz = out_rows.view((1 + t, 0), (1, nz));
            rate_rows.view_mut((t, 0), (1, nz)).copy_from(&(rz * &ss.a));
            rate_rows
                .view_mut((t, nz), (1, nu))
                .copy_from(&(rz * &ss.b));
            rate_rows
                .view_mut((t, nz + nu), (1, nu))
                .copy_from(&out_rows.view((1 + t, nz), (1, nu)));
        }
        let modal = modal::Modal::new(&ss.a).map(|basis| {
            let step = modal::ModalStep::new(&basis, &ss.b, self.dt_s);
            let out_z = modal::ModalOutputs::new(&(out_rows.columns(0, ss.nz()) * &basis.v));
            let b_modal = &basis.vinv * &ss.b;
            let partial =
                crate::lti::partial::PartialSteps::new(&basis, &b_modal, &out_z, self.dt_s);
            let octets = out_z.octets(&step);
            ModalData {
                basis,
                step,
                out_z,
                b_modal,
                partial,
                octets,
            }
        });
        Ok(Config {
            mask: index,
            contacts,
            ss,
            step,
            outputs,
            offset_m,
            landing_shift_m,
            out_matrix: out_rows,
            rate_rows,
            modal,
        })
    }

    /// The exact step of length `h_s` in configuration `mask`, cached.
    pub fn partial_step(&self, mask: usize, h_s: f64) -> std::sync::Arc<Step> {
        let key = h_s.to_bits();
        let mut cache = self.partial.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, _, s)) = cache.iter().find(|(m, k, _)| *m == mask && *k == key) {
            return s.clone();
        }
        let s = std::sync::Arc::new(Step::new(&self.config(mask).ss, h_s));
        if cache.len() >= 64 {
            cache.clear();
        }
        cache.push((mask, key, s.clone()));
        s
    }

    /// The configuration with tires on the pavement given by `mask` and
    /// every wheel on the road, or — for an index with airborne bits — one
    /// already built by [`Model::config_for`].
    pub fn config(&self, mask: usize) -> &Config {
        self.configs[mask]
            .get()
            .expect("an airborne configuration is built by config_for before use")
    }

    /// Configuration `index` (`pavement | airborne << tires`), built on first use.
    pub fn config_for(&self, index: usize) -> Result<&Config> {
        if let Some(c) = self.configs[index].get() {
            return Ok(c);
        }
        let (contacts, offset_m, shift_m) = self.contacts(index);
        let cfg = self.build(index, contacts, offset_m, shift_m)?;
        let _ = self.configs[index].set(cfg);
        Ok(self.configs[index].get().expect("just set"))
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
    /// Whether a tire may leave the road (docs/model.md §2.3).
    pub tire_contact: TireContact,
}

/// The time-line of a passage: the instants wheels cross breakpoints and the
/// segment each wheel is on in between.
#[derive(Debug, Clone)]
pub struct Timeline {
    /// Interval start times, s (the first is 0).
    pub starts_s: Vec<f64>,
    /// Segment index of each wheel in each interval, interval by interval
    /// (see [`Timeline::segments`]).
    segments: Vec<usize>,
    /// Segment index of each wheel just before t = 0.
    pub initial_segments: Vec<usize>,
    /// End of the record, s.
    pub duration_s: f64,
    /// Front-wheel travel coordinate at t = 0, m.
    pub s0_m: f64,
    /// Distances of the wheels behind the front wheel, m.
    pub behind_m: Vec<f64>,
}

impl Timeline {
    /// The segment index of each wheel in interval `iv`.
    pub fn segments(&self, iv: usize) -> &[usize] {
        let nt = self.behind_m.len();
        &self.segments[iv * nt..(iv + 1) * nt]
    }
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
        crate::error::positive("speed_m_s", self.speed_m_s)?;
        crate::error::non_negative("lead_in_m", self.lead_in_m)?;
        let duration = match self.duration_s {
            Some(d) => crate::error::positive("duration_s", d)?,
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
        // Breakpoints are in increasing travel order and so are the interval
        // starts: the number a wheel has crossed is a pointer that only moves
        // forward (O(n) for the whole time-line).
        let eps = 1e-12 * duration.max(1.0);
        let breaks = &self.travel.breaks_s_m;
        let nt = behind_m.len();
        let mut segments = vec![0usize; times.len() * nt];
        for i in 0..nt {
            let mut crossed = 0;
            for (iv, &t) in times.iter().enumerate() {
                while crossed < breaks.len() && cross(i, breaks[crossed]) <= t + eps {
                    crossed += 1;
                }
                segments[iv * nt + i] = crossed;
            }
        }
        let initial_segments = (0..nt)
            .map(|i| breaks.partition_point(|&sj| cross(i, sj) < 0.0))
            .collect();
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
    /// Called once after [`Observer::start`] with the number of breakpoint
    /// instants in the record (each reported twice to [`Observer::event`]),
    /// so that buffers can be sized once; the default ignores it.
    fn breakpoints(&mut self, _n_instants: usize) {}
    /// Called for each sample.
    fn sample(&mut self, s: &Sample<'_>);
    /// Called at every breakpoint instant `t_s` (off the sample grid in
    /// general) twice: with the outputs just before it, then just after it
    /// (one-sided limits; they differ at a road jump), in time order (a kink
    /// chain reports its block's events before its samples, each stream in
    /// order). For exact extremes; the default ignores them.
    fn event(&mut self, _t_s: f64, _out: &[f64]) {}
    /// Called when tire `tire` leaves the road (`airborne` true) or lands
    /// at `t_s` (unilateral contact, docs/model.md §2.3); the outputs at that
    /// instant were handed to [`Observer::event`] just before.
    fn contact(&mut self, _t_s: f64, _tire: usize, _airborne: bool) {}
    /// Called once at the end of a unilateral crossing with the smallest
    /// `F_lin,i` of each tire, N (negative while its wheel was airborne):
    /// the margin of the no-lift-off criterion.
    fn contact_margin(&mut self, _f_lin_min_n: &[f64]) {}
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

/// The units of a DOF's displacement, velocity and acceleration columns:
/// radians for a pitch, metres for a bounce.
fn dof_unit(pitch: bool) -> (&'static str, &'static str, &'static str) {
    if pitch {
        ("rad", "rad_s", "rad_s2")
    } else {
        ("m", "m_s", "m_s2")
    }
}

impl Recorder {
    /// A recorder for `model`'s vehicle DOFs and tires.
    pub fn new(model: &Model) -> Recorder {
        let dofs = model.multibody.dofs();
        let tires: Vec<String> = model
            .multibody
            .tires
            .iter()
            .map(|t| t.name.clone())
            .collect();
        let mut names = Vec::new();
        for (d, pitch) in &dofs {
            let (p, v, a) = dof_unit(*pitch);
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
