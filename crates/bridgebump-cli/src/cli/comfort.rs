//! `bridgebump comfort`: ISO 2631-1 metrics of a measured record.

use anyhow::{Result, bail};
use bridgebump::comfort::{self, Averaging, Weighting};
use bridgebump::units::{self, Kind};
use clap::Args;
use std::path::PathBuf;

use super::args::*;

#[derive(Args)]
pub(crate) struct ComfortCmd {
    /// Acceleration record CSV: header row, a time_s column (or --fs), one column per signal, m/s²
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) input: PathBuf,
    /// Sampling rate, Hz, when the file has no time_s column
    #[arg(long, value_name = "HZ", value_parser = units::clap_parser(Kind::Frequency), allow_hyphen_values = true)]
    pub(crate) fs: Option<f64>,
    /// Column to evaluate [default: the first non-time column]
    #[arg(long)]
    pub(crate) column: Option<String>,
    #[command(flatten)]
    pub(crate) comfort: ComfortArgs,
    /// Print JSON
    #[arg(long)]
    pub(crate) json: bool,
}

pub(crate) fn cmd_comfort(c: ComfortCmd) -> Result<()> {
    if let Some(f) = c.fs {
        bridgebump::error::positive("fs", f)?;
    }
    let rec = comfort::record::read_record(&c.input, c.column.as_deref(), c.fs)?;
    let weighting = match &c.comfort.weighting {
        Some(w) => Weighting::parse("weighting", w)?,
        None => Some(Weighting::Wk),
    };
    let averaging = match &c.comfort.averaging {
        Some(a) => Averaging::parse("averaging", a)?,
        None => Averaging::Linear,
    };
    let tau = bridgebump::error::positive("tau", c.comfort.tau.unwrap_or(1.0))?;
    let options = comfort::ComfortOptions {
        weighting,
        averaging,
        tau_s: tau,
        msdv: true,
    };
    let rm = comfort::Analyser::new(options, rec.dt_s)?.analyse(&rec.samples);
    if ![
        rm.weighted.mtvv_m_s2,
        rm.weighted.rms_m_s2,
        rm.weighted.vdv_m_s1_75,
    ]
    .iter()
    .all(|v| v.is_finite())
    {
        bail!(
            "{}: the metrics of column '{}' overflow (a value is far out of range, e.g. ±1e308); check the record's units",
            c.input.display(),
            rec.column
        );
    }
    let (wm, freq) = (rm.weighted, rm.frequency_hz);
    let msdv = rm.msdv_m_s1_5.unwrap_or(f64::NAN);
    let wname = weighting.map_or("none", |w| w.name());
    if c.json {
        let v = serde_json::json!({
            "input": c.input.display().to_string(),
            "column": rec.column,
            "samples": rec.samples.len(),
            "dt_s": rec.dt_s,
            "weighting": wname,
            "averaging": averaging.name(),
            "tau_s": tau,
            "mtvv_m_s2": wm.mtvv_m_s2,
            "mtvv_time_s": wm.mtvv_time_s,
            "frequency_hz": freq,
            "rms_m_s2": wm.rms_m_s2,
            "vdv_m_s1_75": wm.vdv_m_s1_75,
            "crest_factor": wm.crest_factor,
            "peak_m_s2": wm.peak_m_s2,
            "msdv_m_s1_5": msdv,
            "comfort": comfort::comfort_band(wm.mtvv_m_s2),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        outln!(
            "{} column '{}': {} samples at {} Hz ({:.2} s)",
            c.input.display(),
            rec.column,
            rec.samples.len(),
            1.0 / rec.dt_s,
            rec.samples.len() as f64 * rec.dt_s
        );
        outln!(
            "  MTVV ({wname}, τ = {tau} s, {}): {:.4} m/s² at t = {:.3} s — {}",
            averaging.name(),
            wm.mtvv_m_s2,
            wm.mtvv_time_s,
            comfort::comfort_band(wm.mtvv_m_s2)
        );
        outln!(
            "  overall RMS: {:.4} m/s², VDV: {:.4} m/s^1.75, crest factor: {:.2}",
            wm.rms_m_s2,
            wm.vdv_m_s1_75,
            wm.crest_factor
        );
        outln!("  MSDV (Wf): {msdv:.4} m/s^1.5, vibration frequency: {freq:.3} Hz");
    }
    Ok(())
}
