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
    /// Page title [default: one made from the scenario]
    #[arg(long, value_name = "TEXT")]
    pub(crate) title: Option<String>,
    /// Project (e.g. the bridge) in the page header
    #[arg(long, value_name = "TEXT")]
    pub(crate) project: Option<String>,
    /// Author in the page header
    #[arg(long, value_name = "TEXT")]
    pub(crate) author: Option<String>,
    /// Date in the header, YYYY-MM-DD [default: today, or SOURCE_DATE_EPOCH's date]
    #[arg(long, value_name = "YYYY-MM-DD", allow_hyphen_values = true)]
    pub(crate) date: Option<String>,
    /// Also write each figure as a PNG into this folder (station.png, road.png,
    /// rider_acceleration.png, tire_forces.png, wheel_hop_*.png when a wheel hops)
    #[arg(long, value_name = "DIR")]
    pub(crate) figures: Option<PathBuf>,
    /// A fleet file (docs/model.md §9): add a fleet section — the settlement that --percentile of its crossings tolerate, the histogram of their allowable values, the exceedance curve and the fleet's inputs
    #[arg(long, value_name = "FLEET.toml")]
    pub(crate) fleet: Option<PathBuf>,
    /// With --fleet: the share of crossings that must tolerate the answer, % [default: 95]
    #[arg(long, value_name = "P", requires = "fleet", allow_hyphen_values = true)]
    pub(crate) percentile: Option<f64>,
    #[command(flatten)]
    pub(crate) units: UnitsArg,
}

pub(crate) fn cmd_report(c: ReportCmd) -> Result<()> {
    bridgebump::io::check_output_kind("output", &c.out, &["html", "htm"])?;
    if let Some(d) = &c.date {
        check_date(d)?;
    }
    let u = c.units.system()?;
    let sc = c.case.scenario()?;
    let case = sc.resolve()?;
    let _ = print_warnings(&case);
    let rec = bridgebump::report::figures::record_run(&case)?;
    let ms = bridgebump::modes::of_multibody(&case.multibody())?;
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
    let title = c.title.clone().unwrap_or_else(|| {
        let what = match &case.approach {
            bridgebump::scenario::Approach::Step { step_m } => {
                format!("a {} step", u.small_length(*step_m))
            }
            bridgebump::scenario::Approach::Slab { slope, length_m } => {
                format!(
                    "a {} approach slab at slope {slope}",
                    u.length(*length_m, 2)
                )
            }
            bridgebump::scenario::Approach::Profile(p, _) => format!("{}", p.display()),
        };
        format!(
            "Ride over {what}: {} at {}",
            case.vehicle_name(),
            u.speed_short(case.speed_m_s)
        )
    });
    let date = match &c.date {
        Some(d) => check_date(d)?,
        None => bridgebump::report::html::today(),
    };
    let meta = bridgebump::report::html::ReportMeta {
        title,
        project: c.project.clone(),
        author: c.author.clone(),
        date,
        units: u,
        defaults: sc.defaulted().into_iter().map(String::from).collect(),
    };
    // The figures show the case at its allowable value when one was solved.
    let at_allowable = match &allow {
        Some(a) => bridgebump::design::allowable::allowable_case(&case, a)
            .map(|ca| bridgebump::report::figures::record_run(&ca))
            .transpose()?,
        None => None,
    };
    let fleet = match &c.fleet {
        Some(file) => {
            let percentile = c.percentile.unwrap_or(95.0);
            let (f, a) = bridgebump::fleet::run::from_file(file, &case, &cr, percentile, None)?;
            bridgebump::report::fleet::section(&f, &a, &cr, u, &file.display().to_string())?
        }
        None => String::new(),
    };
    let html = bridgebump::report::html::render(
        &rec,
        at_allowable.as_ref().unwrap_or(&rec),
        &ms,
        allow.as_ref().map(|a| (&cr, a)),
        &fleet,
        &meta,
    )?;
    bridgebump::io::write_atomic(&c.out, |w| w.write_all(html.as_bytes()))?;
    outln!("report written to {}", c.out.display());
    if let Some(dir) = &c.figures {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("--figures: cannot create {}: {e}", dir.display()))?;
        let shown = at_allowable.as_ref().unwrap_or(&rec);
        let at = if at_allowable.is_some() {
            " — at the allowable value"
        } else {
            ""
        };
        for f in bridgebump::report::html::report_figures(shown, at, u) {
            let path = dir.join(format!("{}.png", f.name));
            bridgebump::report::plot::write_chart(&path, &f.chart)?;
            outln!("figure written to {}", path.display());
        }
    }
    Ok(())
}

/// A calendar date YYYY-MM-DD (the month 1–12, the day within its month,
/// 29 February in leap years only).
fn check_date(d: &str) -> Result<String> {
    let parts: Vec<&str> = d.split('-').collect();
    let num = |s: &str, len: usize| -> Option<u32> {
        (s.len() == len && s.chars().all(|c| c.is_ascii_digit()))
            .then(|| s.parse().ok())
            .flatten()
    };
    let ymd = match parts.as_slice() {
        [y, m, day] => num(y, 4).zip(num(m, 2)).zip(num(day, 2)),
        _ => None,
    };
    let Some(((y, m), day)) = ymd else {
        anyhow::bail!("--date: expected YYYY-MM-DD, got '{d}'");
    };
    let leap = y % 4 == 0 && (y % 100 != 0 || y % 400 == 0);
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => anyhow::bail!("--date: '{d}' has no month {m} (01–12)"),
    };
    if day == 0 || day > days {
        anyhow::bail!("--date: '{d}' has no day {day} (month {m} has {days} days)");
    }
    Ok(d.to_string())
}
