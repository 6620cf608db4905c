//! `bridgebump report`: one HTML report of a scenario.

use anyhow::Result;
use bridgebump::design::SearchOptions;
use clap::Args;
use std::path::PathBuf;

use super::args::*;
use super::*;

#[derive(Args)]
pub(crate) struct ReportCmd {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    #[command(flatten)]
    pub(crate) criteria: CriteriaArgs,
    /// Also solve for the allowable value with the criteria flags (default MTVV ≤ 1.0 m/s²)
    #[arg(long)]
    pub(crate) allowable: bool,
    /// Output HTML file
    #[arg(long = "output", alias = "out", value_name = "FILE.html")]
    pub(crate) out: PathBuf,
}

pub(crate) fn cmd_report(c: ReportCmd) -> Result<()> {
    bridgebump::io::check_output_path("--output", &c.out)?;
    let sc = c.case.scenario()?;
    let case = sc.resolve()?;
    print_warnings(&case);
    let rec = bridgebump::report::figures::record_run(&case)?;
    let ms = bridgebump::modes::of_vehicle(case.vehicle, &case.params)?;
    let given = c.allowable || c.criteria.settings().any() || sc.criteria.any();
    let cr = criteria(&c.criteria, &sc.criteria)?;
    let allow = if given {
        let mut ev = case.evaluator(true)?;
        Some(bridgebump::design::allowable(
            &case,
            &cr,
            &mut ev,
            SearchOptions::default(),
        )?)
    } else {
        None
    };
    let title = format!(
        "bridgebump report — {} at {:.1} km/h",
        case.vehicle.name(),
        case.speed_m_s * 3.6
    );
    let html =
        bridgebump::report::html::render(&rec, &ms, allow.as_ref().map(|a| (&cr, a)), &title)?;
    bridgebump::io::write_atomic(&c.out, |w| w.write_all(html.as_bytes()))?;
    outln!("report written to {}", c.out.display());
    Ok(())
}
