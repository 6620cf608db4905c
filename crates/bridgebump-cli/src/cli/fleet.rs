//! `bridgebump allowable --fleet FILE`: the settlement (or step) that P %
//! of a fleet's crossings tolerate (docs/model.md §9), its sentence, JSON,
//! per-crossing CSV and exceedance curve.

use anyhow::Result;
use bridgebump::design::Criteria;
use bridgebump::fleet::run::from_file;
use bridgebump::report::fleet::{exceedance_chart, sentence};
use bridgebump::report::plot::write_chart;
use bridgebump::scenario::Case;
use bridgebump::units::System;
use std::path::{Path, PathBuf};

/// What `allowable` was asked about the fleet.
pub(crate) struct FleetArgs<'a> {
    pub(crate) file: &'a Path,
    pub(crate) percentile: f64,
    pub(crate) output: Option<&'a PathBuf>,
    pub(crate) plot: Option<&'a PathBuf>,
    pub(crate) json: bool,
    pub(crate) threads: Option<usize>,
}

/// Runs the fleet and prints or writes what was asked.
pub(crate) fn run(args: FleetArgs<'_>, case: &Case, cr: &Criteria, u: System) -> Result<()> {
    if let Some(p) = args.output {
        bridgebump::io::check_output_kind("output", p, &["csv", "txt"])?;
    }
    if let Some(p) = args.plot {
        bridgebump::report::plot::check_chart_path("plot", p)?;
    }
    super::args::check_threads(args.threads)?;
    let (fleet, a) = from_file(args.file, case, cr, args.percentile, args.threads)?;
    if let Some(path) = args.output {
        let (header, rows) = a.table(&fleet);
        bridgebump::io::write_atomic(path, |w| {
            let mut wr = csv::Writer::from_writer(w);
            wr.write_record(&header)?;
            for r in &rows {
                wr.write_record(r)?;
            }
            wr.flush()
        })?;
    }
    if let Some(path) = args.plot {
        write_chart(path, &exceedance_chart(&a, u))?;
    }
    if args.json {
        let v = bridgebump::documents::fleet_allowable(
            case,
            cr,
            &fleet,
            &a,
            &args.file.display().to_string(),
        );
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        outln!("{}", sentence(&fleet, &a, cr, u));
        if fleet.vehicles.len() > 1 {
            for (c, (samples, q)) in fleet.vehicles.iter().zip(a.classes(&fleet)) {
                outln!(
                    "  {}: {samples} crossings, {:.0} % tolerate {}",
                    c.name,
                    a.share * 100.0,
                    q.filter(|x| x.is_finite())
                        .map_or("no limit within the searched range".into(), |x| u
                            .small_length(x))
                );
            }
        }
    }
    Ok(())
}
