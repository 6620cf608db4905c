//! The event-driven exact crossing (docs/model.md §3): a vehicle on a
//! piecewise-linear road is a linear time-invariant system between the
//! instants a wheel crosses a breakpoint or — with unilateral contact — a
//! wheel leaves the road or lands. [`simulate`] steps exactly from event to
//! event: whole `dt` steps in modal form (or densely), closed-form partial
//! steps to and from event instants, and each contact event located on the
//! closed form of the state within its sample interval
//! ([`super::contact`]).
//!
//! The crossing is a workspace, [`Crossing`], whose methods each do one
//! thing, in the order a crossing calls them:
//!
//! - [`Crossing::new`] (here): the timeline, the steady state before t = 0,
//!   the buffers;
//! - `enter_interval` (`interval.rs`): the road of the next interval and the
//!   state carried across its breakpoint (a jump, a landing at a jump);
//! - `settle` and `switch_at_event` (`events.rs`): contact changes at the
//!   piece's start and at a located take-off or landing;
//! - `start_piece`, `dense_samples`, `step_to_interval_end` (`dense.rs`): the
//!   exact steps one sample at a time and to the interval's end;
//! - `modal_samples` (`modal_block.rs`): whole `dt` steps in modal form, in
//!   blocks computed in registers;
//! - `chain` (`chain.rs`): a run of kinks (a measured road's breakpoints)
//!   in one configuration, stepped in modal blocks from point to point in
//!   place of the per-interval methods;
//! - `close_interval` and `finish` (`interval.rs`, here).

mod chain;
mod dense;
mod events;
mod inputs;
mod interval;
mod modal_block;
mod piece;
mod samples;
mod transfer;

use super::contact::{TireContact, Watch, Window};
use super::{Config, Drive, MAX_SAMPLES, Model, Observer, StepImpulse, Timeline};
use crate::error::{Error, Result};
use inputs::road_inputs;
use nalgebra::DVector;
use piece::Piece;
use samples::{HeldSample, Pair};

/// Simulates `model` on `drive`, handing every sample `t = k·dt`,
/// `k = 0..=round(duration/dt)`, to `obs`. Samples at a breakpoint instant
/// show the state just after it. Returns the number of samples.
pub fn simulate<O: Observer + ?Sized>(model: &Model, drive: &Drive, obs: &mut O) -> Result<usize> {
    let mut c = Crossing::new(model, drive, !obs.wants_state())?;
    obs.start(c.n_steps + 1, c.dt);
    let n_iv = c.tl.starts_s.len();
    obs.breakpoints(n_iv - 1);
    let mut iv = 0;
    while iv < n_iv {
        match c.chain(iv, obs)? {
            0 => {
                c.interval(iv, obs)?;
                iv += 1;
            }
            taken => iv += taken,
        }
    }
    c.finish(obs)
}

/// Scratch of the modal blocks (docs/model.md §3: `ζ`, the input terms and
/// the affine outputs of a block), kept from block to block.
#[derive(Default)]
struct ModalScratch {
    zeta: Vec<f64>,
    s_a: Vec<f64>,
    ds: Vec<f64>,
    sj: Vec<f64>,
    ybuf: Vec<f64>,
    dxi: Vec<f64>,
    xi_k: Vec<f64>,
    road_a: Vec<f64>,
    o_a: Vec<f64>,
    d_o: Vec<f64>,
}

/// A crossing in progress: what it drives, where it is, and its buffers.
pub(super) struct Crossing<'m> {
    model: &'m Model,
    drive: &'m Drive,
    tl: Timeline,
    /// Sample interval and the tolerance on instants, s.
    dt: f64,
    tol: f64,
    /// The last sample's index.
    n_steps: usize,
    /// Tires.
    nt: usize,
    unilateral: bool,
    include: bool,
    /// Whole steps in modal form (the observer does not need the state).
    use_modal: bool,
    /// Static wheel loads, N.
    p_n: Vec<f64>,
    // The interval: its ends, whether it is the last, its pavement mask,
    // and the road at its start (heights `xi` at `t0`, rates).
    t0: f64,
    t1: f64,
    last: bool,
    pav: usize,
    xi: Vec<f64>,
    rate: Vec<f64>,
    /// The road under the tires at the end of the previous interval.
    xi_prev: DVector<f64>,
    // The state: configuration, its state z, the airborne wheels, the next
    // sample, the current piece's start and the state's instant in it.
    cfg: &'m Config,
    z: DVector<f64>,
    air: usize,
    k: usize,
    t_a: f64,
    t: f64,
    /// Contact events in this interval (bounded: chatter is an error).
    n_events: usize,
    /// Contact changes at a breakpoint, reported after its right-hand limit.
    deferred: Vec<(usize, bool)>,
    /// The least linear tire force seen, N (the contact margin).
    f_lin_min: Vec<f64>,
    // Buffers.
    w: Pair,
    out: Vec<f64>,
    /// The road under the tires at the current instant, m.
    road: Vec<f64>,
    g: Vec<f64>,
    dg: Vec<f64>,
    watch: Watch,
    windows: Vec<Window>,
    pending: HeldSample,
    piece: Piece<'m>,
    modal: ModalScratch,
    /// The kink chains' buffers, and the interval before which a chain
    /// that was not quiet left the intervals to the per-interval path.
    chain: chain::ChainScratch,
    fallback_until: usize,
}

impl<'m> Crossing<'m> {
    /// The crossing of `model` over `drive` before its first interval:
    /// the timeline checked, the steady state just before t = 0, the buffers
    /// sized for the largest configuration.
    pub(super) fn new(model: &'m Model, drive: &'m Drive, use_modal: bool) -> Result<Self> {
        let behind: Vec<f64> = model
            .multibody
            .tires
            .iter()
            .map(|t| t.behind_front_m)
            .collect();
        let tl = drive.timeline(&behind)?;
        let dt = model.dt_s;
        let n_steps = sample_count(&tl, dt)? - 1;
        let nt = behind.len();
        let p_n = model.static_loads_n();
        let (mut xi, mut rate) = (vec![0.0; nt], vec![0.0; nt]);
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
        let cfg = model.config(mask0);
        let z = cfg.ss.steady_state(
            &DVector::from_column_slice(&xi),
            &DVector::from_column_slice(&rate),
        )?;
        let configs = || (0..(1usize << nt)).map(|m| model.config(m));
        let max_nz = configs().map(|c| c.ss.nz()).max().unwrap_or(0);
        let max_np = configs()
            .filter_map(|c| c.modal.as_ref().map(|d| d.basis.np))
            .max()
            .unwrap_or(0);
        let n_out = 1 + nt + model.filters.len();
        let nw = max_nz + 2 * nt;
        let modal = ModalScratch {
            zeta: Vec::with_capacity(max_np),
            sj: vec![0.0; max_np],
            // 8 doubles of slack for the kernel's full-width stores.
            ybuf: vec![0.0; modal_block::BLOCK * n_out + 8],
            dxi: vec![0.0; nt],
            xi_k: vec![0.0; nt],
            road_a: vec![0.0; nt],
            o_a: vec![0.0; n_out],
            d_o: vec![0.0; n_out],
            ..Default::default()
        };
        Ok(Crossing {
            model,
            drive,
            dt,
            tol: 1e-9 * dt,
            n_steps,
            nt,
            unilateral: drive.tire_contact == TireContact::Unilateral,
            include: drive.step_impulse == StepImpulse::Include,
            use_modal,
            t0: 0.0,
            t1: 0.0,
            last: false,
            pav: mask0,
            xi_prev: DVector::from_column_slice(&xi),
            xi,
            rate,
            cfg,
            z,
            air: 0,
            k: 0,
            t_a: 0.0,
            t: 0.0,
            n_events: 0,
            deferred: Vec::with_capacity(nt),
            f_lin_min: vec![f64::INFINITY; nt],
            w: Pair::new(nw),
            out: vec![0.0; n_out],
            road: vec![0.0; nt],
            g: vec![0.0; nt],
            dg: vec![0.0; nt],
            watch: Watch::new(&p_n),
            windows: Vec::with_capacity(2 * nt),
            pending: HeldSample::with_capacity(n_out, nw, nt),
            piece: Piece::new(model, cfg, &p_n),
            modal,
            chain: Default::default(),
            fallback_until: 0,
            p_n,
            tl,
        })
    }

    /// Whether sample `k` lies in the current interval (the last one keeps
    /// its end instant).
    fn inside(&self, k: usize) -> bool {
        let tk = k as f64 * self.dt;
        k <= self.n_steps
            && if self.last {
                tk <= self.t1 + self.tol
            } else {
                tk < self.t1 - self.tol
            }
    }

    /// Drives interval `iv`: the breakpoint at its start, then piece after
    /// piece (a piece ends at a contact event) to its end.
    fn interval<O: Observer + ?Sized>(&mut self, iv: usize, obs: &mut O) -> Result<()> {
        self.enter_interval(iv)?;
        self.t_a = self.t0;
        self.n_events = 0;
        // Contact changes at t_a: wheels whose force is negative just after
        // a breakpoint leave the road; airborne wheels reached by the road land.
        let mut settle = self.unilateral;
        loop {
            if settle {
                settle = false;
                if self.settle()? {
                    self.n_events += 1;
                    settle = self.n_events < 4 * self.nt;
                    continue;
                }
            }
            self.start_piece(obs);
            let mut event = self.dense_samples(obs);
            if event.is_none() {
                event = self.modal_samples(obs);
            }
            if event.is_none() {
                event = self.step_to_interval_end();
            }
            match event {
                Some(e) => self.switch_at_event(e, obs)?,
                None => {
                    self.close_interval(obs);
                    return Ok(());
                }
            }
        }
    }

    /// After the last interval: the contact margin, and the count checked.
    fn finish<O: Observer + ?Sized>(self, obs: &mut O) -> Result<usize> {
        if self.unilateral {
            obs.contact_margin(&self.f_lin_min);
        }
        if self.k != self.n_steps + 1 {
            return Err(Error::Model(format!(
                "internal: {} samples delivered where {} were due; please report this case",
                self.k,
                self.n_steps + 1
            )));
        }
        Ok(self.n_steps + 1)
    }
}

/// Samples at k·dt up to the end of the record (never past it), bounded.
fn sample_count(tl: &Timeline, dt: f64) -> Result<usize> {
    if dt > tl.duration_s {
        return Err(Error::invalid(
            "dt_s",
            format!(
                "{dt} s is longer than the record ({:.6} s); give a `dt_s` below the `duration_s`",
                tl.duration_s
            ),
        ));
    }
    let n_samples = (tl.duration_s / dt * (1.0 + 1e-12)).floor() + 1.0;
    if n_samples.is_nan() || n_samples > MAX_SAMPLES as f64 {
        return Err(Error::invalid(
            "duration_s",
            format!(
                "a record of {:.3e} s at dt = {dt} s is {n_samples:.3e} samples, over the limit of {MAX_SAMPLES}; \
                 shorten `duration_s`, raise `dt_s`, or raise `speed_m_s` (the default duration is the rear axle's crossing + 5 s)",
                tl.duration_s
            ),
        ));
    }
    Ok(n_samples as usize)
}
