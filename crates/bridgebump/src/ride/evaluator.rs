//! The evaluator: one model and its comfort analysis, run after run.

use super::buffers::*;
use super::collector::*;
use super::superposition::*;
use super::{ComfortOptions, RunMetrics};
use crate::comfort::{Analyser, comfort_band};
use crate::error::Result;
use crate::solver::{Drive, Model, simulate};

/// Evaluates runs of one prepared model, reusing filters and buffers.
///
/// The frequency weighting (and Wf for the MSDV) is appended to the model's
/// state space, so the weighted acceleration is the exact response of the
/// analog ISO 2631-1 filter to the model's continuous acceleration
/// (docs/model.md, "Exact frequency weighting").
pub struct Evaluator {
    /// The prepared model, with the comfort filters appended.
    pub model: Model,
    /// Comfort settings.
    pub comfort: ComfortOptions,
    pub(super) analyser: Analyser,
    pub(super) collector: Collector,
    /// Inputs to name when a result overflows (see `Case::extreme_inputs`).
    pub suspects: Vec<String>,
    /// Index in the filtered outputs of the weighting and of Wf.
    pub(super) weighted_at: Option<usize>,
    pub(super) wf_at: Option<usize>,
    pub(super) spare: SpareBuffers,
}

/// The rider filters an evaluation with `comfort` needs: its weighting, then
/// Wf when the MSDV is asked for.
pub fn comfort_filters(comfort: &ComfortOptions) -> Vec<crate::lti::RiderFilter> {
    let mut f: Vec<_> = comfort.weighting.iter().map(|w| w.rider_filter()).collect();
    if comfort.msdv {
        f.push(crate::comfort::Weighting::Wf.rider_filter());
    }
    f
}

impl Evaluator {
    /// An evaluator for `model` with `comfort` settings (the model is
    /// rebuilt with the comfort filters when it lacks them).
    pub fn new(model: Model, comfort: ComfortOptions) -> Result<Evaluator> {
        let filters = comfort_filters(&comfort);
        let model = if model.filters == filters {
            model
        } else {
            Model::with_rider_filters(model.multibody, model.roadway, model.dt_s, filters)?
        };
        Evaluator::with_model(model, comfort)
    }

    /// An evaluator built from the vehicle, roadway and `dt`, its model
    /// prepared once with the comfort filters appended.
    pub fn build(
        multibody: crate::vehicle::Multibody,
        roadway: crate::solver::Roadway,
        dt_s: f64,
        comfort: ComfortOptions,
    ) -> Result<Evaluator> {
        let model = Model::with_rider_filters(multibody, roadway, dt_s, comfort_filters(&comfort))?;
        Evaluator::with_model(model, comfort)
    }

    /// The evaluator of a model that already carries `comfort`'s filters.
    pub(super) fn with_model(model: Model, comfort: ComfortOptions) -> Result<Evaluator> {
        let nt = model.n_tires();
        let weighted_at = comfort.weighting.map(|_| 0);
        let wf_at = comfort.msdv.then_some(usize::from(weighted_at.is_some()));
        Ok(Evaluator {
            analyser: Analyser::new(comfort, model.dt_s)?,
            weighted_at,
            wf_at,
            suspects: Vec::new(),
            collector: Collector {
                static_n: model.static_loads_n(),
                rider: Vec::new(),
                filtered: vec![Vec::new(); model.filters.len()],
                forces: vec![Vec::new(); nt],
                dt_s: model.dt_s,
                events_s: Vec::new(),
                contacts: Vec::new(),
                event_outs: Vec::new(),
                f_lin_min: None,
            },
            model,
            comfort,
            spare: SpareBuffers::default(),
        })
    }

    /// The same evaluator for another vehicle (same roadway, dt and
    /// comfort): only the model is rebuilt; the buffers of earlier runs are
    /// kept (a fleet's crossings, docs/model.md §9).
    pub fn rebuild(&mut self, multibody: crate::vehicle::Multibody) -> Result<()> {
        let model = Model::with_rider_filters(
            multibody,
            self.model.roadway,
            self.model.dt_s,
            comfort_filters(&self.comfort),
        )?;
        self.collector.static_n = model.static_loads_n();
        self.collector.forces.resize_with(model.n_tires(), Vec::new);
        self.model = model;
        Ok(())
    }

    /// The unweighted rider acceleration of the last run, m/s².
    pub fn rider_acceleration(&self) -> &[f64] {
        &self.collector.rider
    }

    /// The weighted rider acceleration of the last run (the unweighted one
    /// without a weighting): the signal whose running RMS is the MTVV, m/s².
    pub fn weighted_acceleration(&self) -> &[f64] {
        self.analyser.weighted()
    }

    /// Simulates `drive` and computes its metrics.
    pub fn evaluate(&mut self, drive: &Drive) -> Result<RunMetrics> {
        let n = simulate(&self.model, drive, &mut self.collector)?;
        self.metrics(n, None)
    }

    /// Simulates `drive`, keeps its signals (for [`Evaluator::combine`])
    /// and computes its metrics.
    pub fn evaluate_kept(&mut self, drive: &Drive) -> Result<(RunMetrics, KeptRun)> {
        let n = simulate(&self.model, drive, &mut self.collector)?;
        let (c, spare) = (&self.collector, &mut self.spare);
        let zero = [&c.rider, &c.event_outs]
            .into_iter()
            .chain(&c.filtered)
            .chain(&c.forces)
            .all(|x| crate::reduce::max_abs(x) == 0.0);
        let mut kept = KeptRun {
            n,
            rider: spare.reals.copy(&c.rider),
            filtered: c.filtered.iter().map(|x| spare.reals.copy(x)).collect(),
            forces: c.forces.iter().map(|x| spare.reals.copy(x)).collect(),
            event_outs: spare.reals.copy(&c.event_outs),
            events_s: c.events_s.clone(),
            unilateral: c.f_lin_min.is_some(),
            zero,
            dt_s: self.model.dt_s,
            spectrum: Vec::new(),
            metrics: None,
            scalable: std::sync::OnceLock::new(),
        };
        let m = self.metrics(n, None)?;
        kept.metrics = Some(Box::new(m.clone()));
        kept.spectrum = self.spare.spectra.copy(self.analyser.spectrum());
        Ok((m, kept))
    }

    /// The sample buffers held for reuse ([`Evaluator::recycle`]).
    #[cfg(test)]
    pub(crate) fn spare_buffers(&self) -> usize {
        self.spare.reals.0.len() + self.spare.spectra.0.len()
    }
    /// The metrics of the collector's record of `n` samples (with its
    /// vibration frequency when known, Hz).
    pub(super) fn metrics(&mut self, n: usize, frequency_hz: Option<f64>) -> Result<RunMetrics> {
        let dt = self.model.dt_s;
        let rm = match self.weighted_at {
            Some(i) => {
                // Hand the weighted samples over without copying them.
                let (weighted, wf) = match self.wf_at {
                    Some(j) if j > i => {
                        let (a, b) = self.collector.filtered.split_at_mut(j);
                        (&mut a[i], Some(b[0].as_slice()))
                    }
                    _ => (&mut self.collector.filtered[i], None),
                };
                self.analyser
                    .analyse_weighted_in(&self.collector.rider, weighted, wf, frequency_hz)
            }
            None => {
                let wf = self.wf_at.map(|j| self.collector.filtered[j].as_slice());
                let c = &self.collector;
                self.analyser.analyse_weighted(&c.rider, &c.rider, wf)
            }
        };
        let c = &self.collector;
        let (wm, frequency_hz, msdv) = (rm.weighted, rm.frequency_hz, rm.msdv_m_s1_5);
        let (mut tmax, mut tmin) = (Vec::new(), Vec::new());
        for (i, f) in c.forces.iter().enumerate() {
            let sampled = crate::reduce::extremes(f);
            tmax.push(c.static_n[i] + c.extreme(i, 1.0, sampled));
            tmin.push(c.static_n[i] + c.extreme(i, -1.0, sampled));
        }
        let max_tire = tmax.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let finite = [
            wm.mtvv_m_s2,
            wm.rms_m_s2,
            wm.vdv_m_s1_75,
            max_tire,
            frequency_hz,
        ]
        .iter()
        .chain(&tmin)
        .all(|v| v.is_finite());
        if !finite {
            let culprit = if self.suspects.is_empty() {
                "an input is far out of range — check the step, slopes, profile heights, speed and every `set` value".to_string()
            } else {
                format!("caused by {}", self.suspects.join(", "))
            };
            return Err(crate::Error::Model(format!(
                "the response is not finite (it overflowed): {culprit}"
            )));
        }
        let duration_s = (n - 1) as f64 * dt;
        let cs = c.contact_summary(duration_s);
        let (tire_contact, f_lin_min) = match &c.f_lin_min {
            Some(f) => (
                crate::solver::TireContact::Unilateral,
                in_contact_minimum(f, &tmin),
            ),
            None => (crate::solver::TireContact::Linear, tmin.clone()),
        };
        let contact_margin = f_lin_min
            .iter()
            .zip(&c.static_n)
            .map(|(f, p)| f / p)
            .fold(f64::INFINITY, f64::min);
        let lift_off = contact_margin < 0.0 || cs.take_offs.iter().any(|&n| n > 0);
        // A tire that cannot pull carries no negative force (the parabola
        // through a sampled minimum may dip a rounding below zero).
        let tmin: Vec<f64> = if c.f_lin_min.is_some() {
            tmin.iter().map(|v| v.max(0.0)).collect()
        } else {
            tmin
        };
        Ok(RunMetrics {
            max_tire_force_n: max_tire,
            tire_max_force_n: tmax,
            tire_min_force_n: tmin,
            tire_static_force_n: c.static_n.clone(),
            peak_rider_acceleration_m_s2: crate::reduce::max_abs(&c.rider).max(
                c.event_outs
                    .iter()
                    .step_by(1 + c.forces.len())
                    .fold(0.0, |m, v| m.max(v.abs())),
            ),
            lift_off,
            tire_contact,
            airborne_time_s: cs.airborne_time_s,
            take_offs: cs.take_offs,
            first_take_off_s: cs.first_take_off_s,
            last_landing_s: cs.last_landing_s,
            max_landing_force_n: cs.max_landing_force_n,
            contact_margin,
            mtvv_m_s2: wm.mtvv_m_s2,
            mtvv_time_s: wm.mtvv_time_s,
            frequency_hz,
            rms_m_s2: wm.rms_m_s2,
            vdv_m_s1_75: wm.vdv_m_s1_75,
            crest_factor: wm.crest_factor,
            msdv_m_s1_5: msdv,
            comfort: comfort_band(wm.mtvv_m_s2),
            weighting: self.analyser.weighting_name().to_string(),
            duration_s,
            dt_s: dt,
        })
    }

    /// The running RMS of the last run's weighted acceleration, m/s².
    pub fn running_rms(&self) -> Vec<f64> {
        self.analyser.running_rms()
    }
}
