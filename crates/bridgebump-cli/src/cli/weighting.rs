//! `bridgebump weighting`: weighting factors |W(f)|.

use anyhow::{Context, Result, bail};
use bridgebump::comfort::Weighting;
use clap::Args;

#[derive(Args)]
pub(crate) struct WeightingCmd {
    /// Weighting: Wk, Wd, Wf, Wc, We, Wj, Wb
    #[arg(long, default_value = "Wk")]
    pub(crate) name: String,
    /// Comma-separated frequencies, Hz [default: the one-third-octave centres 0.1–400 Hz]
    #[arg(long, value_name = "F1,F2,…", allow_hyphen_values = true)]
    pub(crate) frequencies: Option<String>,
    /// Print JSON
    #[arg(long)]
    pub(crate) json: bool,
}

pub(crate) fn cmd_weighting(c: WeightingCmd) -> Result<()> {
    let Some(w) = Weighting::parse("name", &c.name)? else {
        bail!("--name: 'none' has no weighting factors; give Wk, Wd, Wf, Wc, We, Wj or Wb");
    };
    let freqs: Vec<f64> = match &c.frequencies {
        Some(s) => s
            .split(',')
            .map(|x| {
                let v: f64 = x
                    .trim()
                    .parse()
                    .with_context(|| format!("--frequencies: '{x}' is not a number"))?;
                if !(v.is_finite() && v > 0.0) {
                    bail!("--frequencies: {v} must be a positive frequency in Hz");
                }
                Ok(v)
            })
            .collect::<Result<_>>()?,
        None => (-10..=26).map(|n| 10f64.powf(n as f64 / 10.0)).collect(),
    };
    if c.json {
        let v: Vec<_> = freqs
            .iter()
            .map(|&f| serde_json::json!({ "frequency_hz": f, "factor": w.factor(f) }))
            .collect();
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        outln!(
            "{:>12}  {:>10}  {:>9}",
            "f (Hz)",
            format!("|{}|", w.name()),
            "dB"
        );
        for f in freqs {
            let k = w.factor(f);
            outln!("{f:>12.4}  {k:>10.5}  {:>9.3}", 20.0 * k.log10());
        }
    }
    Ok(())
}
