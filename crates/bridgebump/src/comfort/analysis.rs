//! The whole comfort evaluation of one acceleration record, shared by a
//! simulated run and a measured record (`bridgebump comfort`): weighting,
//! running RMS and MTVV, RMS, VDV, crest factor, MSDV, vibration frequency.

use super::frequency::{SpectrumWorkspace, vibration_frequency_hz, vibration_frequency_of_sum_hz};
use super::metrics::{Averaging, MetricsAccumulator, RunningRms, WeightedMetrics, msdv_m_s1_5};
use super::weighting::{DiscreteWeighting, Weighting};
use crate::error::{Result, positive};
use realfft::num_complex::Complex;

/// How an acceleration is judged (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComfortOptions {
    /// Frequency weighting; `None` = unweighted.
    pub weighting: Option<Weighting>,
    /// Running-RMS averaging for the MTVV.
    pub averaging: Averaging,
    /// Running-RMS integration time τ, s.
    pub tau_s: f64,
    /// Whether to compute the MSDV (an extra Wf filter pass).
    pub msdv: bool,
}

impl Default for ComfortOptions {
    fn default() -> Self {
        ComfortOptions {
            weighting: Some(Weighting::Wk),
            averaging: Averaging::Linear,
            tau_s: 1.0,
            msdv: true,
        }
    }
}

/// The comfort metrics of one record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordMetrics {
    /// Metrics of the weighted acceleration.
    pub weighted: WeightedMetrics,
    /// Vibration frequency of the unweighted record, Hz.
    pub frequency_hz: f64,
    /// MSDV (Wf), m/s^1.5, when asked for.
    pub msdv_m_s1_5: Option<f64>,
}

/// Evaluates records sampled at one `dt`, reusing its filters and buffers.
pub struct Analyser {
    /// The settings.
    pub options: ComfortOptions,
    dt_s: f64,
    weighting: Option<DiscreteWeighting>,
    wf: Option<DiscreteWeighting>,
    acc: MetricsAccumulator,
    spectrum: SpectrumWorkspace,
    weighted: Vec<f64>,
}

impl Analyser {
    /// An analyser for records sampled every `dt_s`.
    pub fn new(options: ComfortOptions, dt_s: f64) -> Result<Analyser> {
        positive("tau", options.tau_s)?;
        positive("dt", dt_s)?;
        let window = options.tau_s / dt_s;
        if window.is_nan() || window > crate::lti::MAX_SAMPLES as f64 {
            return Err(crate::error::Error::invalid(
                "tau",
                format!(
                    "a running RMS over τ = {:.3e} s at dt = {dt_s:.3e} s spans {window:.3e} samples, over the limit of {}; \
                     shorten `tau` or sample more coarsely (`dt`, or `fs` for a record)",
                    options.tau_s,
                    crate::lti::MAX_SAMPLES
                ),
            ));
        }
        Ok(Analyser {
            weighting: options.weighting.map(|w| DiscreteWeighting::new(w, dt_s)),
            wf: options
                .msdv
                .then(|| DiscreteWeighting::new(Weighting::Wf, dt_s)),
            acc: MetricsAccumulator::new(options.averaging, options.tau_s, dt_s),
            spectrum: SpectrumWorkspace::default(),
            weighted: Vec::new(),
            options,
            dt_s,
        })
    }

    /// The metrics of the unweighted acceleration `record`, m/s² (the
    /// discrete weighting of docs/model.md §3.1, for measured records).
    pub fn analyse(&mut self, record: &[f64]) -> RecordMetrics {
        match &self.weighting {
            Some(w) => w.apply_into(record, &mut self.weighted),
            None => {
                self.weighted.clear();
                self.weighted.extend_from_slice(record);
            }
        }
        let wf = self.wf.as_ref().map(|wf| wf.apply(record));
        self.finish(record, wf.as_deref(), None)
    }

    /// The metrics of a simulated record whose weighting was done exactly
    /// by the solver (docs/model.md §3.1): `record` unweighted (for the
    /// vibration frequency), `weighted` the weighted acceleration (ignored
    /// when the options have no weighting), `wf` the Wf-weighted one for the
    /// MSDV, all m/s².
    pub fn analyse_weighted(
        &mut self,
        record: &[f64],
        weighted: &[f64],
        wf: Option<&[f64]>,
    ) -> RecordMetrics {
        self.weighted.clear();
        if self.options.weighting.is_some() {
            self.weighted.extend_from_slice(weighted);
        } else {
            self.weighted.extend_from_slice(record);
        }
        self.finish(record, wf.filter(|_| self.options.msdv), None)
    }

    /// As [`Analyser::analyse_weighted`], taking the weighted samples by
    /// exchanging buffers with `weighted` (no copy; `weighted` comes back
    /// holding the previous record's buffer).
    /// `frequency_hz`: the record's vibration frequency when the caller
    /// knows it (a record that is a multiple of one already analysed), Hz.
    pub fn analyse_weighted_in(
        &mut self,
        record: &[f64],
        weighted: &mut Vec<f64>,
        wf: Option<&[f64]>,
        frequency_hz: Option<f64>,
    ) -> RecordMetrics {
        std::mem::swap(&mut self.weighted, weighted);
        self.finish(record, wf.filter(|_| self.options.msdv), frequency_hz)
    }

    /// Running RMS, MTVV, RMS, VDV of `self.weighted`, the frequency of
    /// `record` (unless given), the MSDV of `wf`.
    fn finish(
        &mut self,
        record: &[f64],
        wf: Option<&[f64]>,
        frequency_hz: Option<f64>,
    ) -> RecordMetrics {
        RecordMetrics {
            weighted: self.acc.record(&self.weighted),
            frequency_hz: frequency_hz
                .unwrap_or_else(|| vibration_frequency_hz(record, self.dt_s, &mut self.spectrum)),
            msdv_m_s1_5: wf.map(|w| msdv_m_s1_5(w, self.dt_s)),
        }
    }

    /// The spectrum of the last record whose frequency was computed here
    /// ([`SpectrumWorkspace::spectrum`]).
    pub fn spectrum(&self) -> &[Complex<f64>] {
        self.spectrum.spectrum()
    }

    /// The vibration frequency of `record`, the sum `x_a + w·(x_b − x_a)` of
    /// two records of spectra `a`, `b`, Hz ([`vibration_frequency_of_sum_hz`]:
    /// no FFT).
    pub fn frequency_of_sum_hz(
        &mut self,
        record: &[f64],
        a: &[Complex<f64>],
        b: &[Complex<f64>],
        w: f64,
    ) -> f64 {
        vibration_frequency_of_sum_hz(record, a, b, w, self.dt_s, &mut self.spectrum)
    }

    /// The weighted acceleration of the last record, m/s².
    pub fn weighted(&self) -> &[f64] {
        &self.weighted
    }

    /// The running RMS of the last record's weighted acceleration, m/s².
    pub fn running_rms(&self) -> Vec<f64> {
        let mut r = RunningRms::new(self.options.averaging, self.options.tau_s, self.dt_s);
        self.weighted.iter().map(|&a| r.push(a)).collect()
    }

    /// The weighting's name, or `none`.
    pub fn weighting_name(&self) -> &'static str {
        self.options.weighting.map_or("none", |w| w.name())
    }
}
