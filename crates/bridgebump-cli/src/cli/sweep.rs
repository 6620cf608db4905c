//! `bridgebump sweep`: grids of cases to CSV and a chart.

use anyhow::Result;
use bridgebump::design::{Criteria, GridSettings, MtvvLimit, Outcome, Task, run_sweep};
use bridgebump::report::html::criteria_summary;
use bridgebump::scenario::Approach;
use bridgebump::scenario::Case;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use super::args::*;
use super::*;

#[derive(Args)]
pub(crate) struct SweepCmd {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    #[command(flatten)]
    pub(crate) units: UnitsArg,
    #[command(flatten)]
    pub(crate) criteria: CriteriaArgs,
    /// Speeds: START:STOP:COUNT or a,b,c, plain numbers in m/s or each with a unit (e.g. 40mph:75mph:8, 60km/h,100km/h)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) speeds: Option<String>,
    /// Speeds, plain numbers in km/h (or with a unit, e.g. 50mph): START:STOP:COUNT or a,b,c
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) speeds_kmh: Option<String>,
    /// Step heights (Case I), plain numbers in m or with a unit (e.g. 10mm,0.5in)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) steps: Option<String>,
    /// Slab slopes (Case II)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) slab_slopes: Option<String>,
    /// Slab lengths (Case II), plain numbers in m or with a unit (e.g. 10ft,20ft)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) slab_lengths: Option<String>,
    /// Vehicles, comma-separated (five-dof,half-car,three-dof,quarter-car)
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub(crate) vehicles: Option<String>,
    /// Solve each grid point for its allowable value instead of simulating it
    #[arg(long)]
    pub(crate) allowable: bool,
    /// Simulate every grid point (by default rows that differ only in the
    /// step or slab slope are superposed from two simulations a speed, one
    /// on a level rigid road, where the crossing is linear: the same numbers
    /// to rounding, much faster)
    #[arg(long)]
    pub(crate) simulate_each: bool,
    /// Output CSV (stdout without it)
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) output: Option<PathBuf>,
    /// Draw a chart (.svg or .png): allowable value (or MTVV) against speed
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Worker threads [default: all cores]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) threads: Option<usize>,
}

pub(crate) fn cmd_sweep(c: SweepCmd) -> Result<()> {
    check_threads(c.threads)?;
    let u = c.units.system()?;
    use bridgebump::design::sweep::{header, row};
    use std::io::IsTerminal;
    if let Some(p) = &c.plot {
        bridgebump::report::plot::check_chart_path("plot", p)?;
    }
    if let Some(p) = &c.output {
        bridgebump::io::check_output_kind("output", p, &["csv", "txt"])?;
    }
    let sc = c.case.scenario()?;
    let base = sc.resolve()?;
    let _ = print_warnings(&base);
    let grid = GridSettings {
        speeds: c.speeds.clone(),
        speeds_kmh: c.speeds_kmh.clone(),
        steps: c.steps.clone(),
        slab_slopes: c.slab_slopes.clone(),
        slab_lengths: c.slab_lengths.clone(),
        vehicles: c.vehicles.clone(),
    }
    .grid(c.allowable)?;
    let plan = grid.plan(&base)?;
    if plan.len() > 1_000_000 {
        // A rough figure from the measured ~150 µs a case on one core.
        let cores = c.threads.unwrap_or_else(rayon::current_num_threads).max(1);
        let hours = plan.len() as f64 * 150e-6 * if c.allowable { 6.0 } else { 1.0 }
            / cores as f64
            / 3600.0;
        let time = if hours < 1.0 {
            format!("{:.0} min", hours * 60.0)
        } else {
            format!("{hours:.1} h")
        };
        eprintln!(
            "warning: {} cases, roughly {time} on {cores} core(s); Ctrl-C stops it and removes the partial output",
            plan.len()
        );
    }
    let task = Task::new(&base, c.allowable, c.simulate_each, || {
        Criteria::from_settings(&sc.criteria.clone().merged(&c.criteria.settings()))
    })?;
    let pool = bridgebump::parallel::pool(c.threads)?;
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(plan.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let mut chart_rows: Vec<(String, f64, f64)> = Vec::new();
    let started = std::time::Instant::now();
    let mut simulations = 0;
    let mut write_rows = |w: &mut dyn Write| -> std::io::Result<()> {
        let mut wr = csv::Writer::from_writer(w);
        let conv: Vec<(String, f64)> = header(c.allowable).iter().map(|h| u.column(h)).collect();
        wr.write_record(conv.iter().map(|(n, _)| n))?;
        let res = {
            run_sweep(
                &plan,
                &task,
                Some(&pool),
                256,
                |p, o| {
                    let cells = row(p, o).into_iter().zip(&conv).map(|(cell, (_, f))| {
                        if *f == 1.0 {
                            return cell;
                        }
                        match cell.parse::<f64>() {
                            Ok(v) => format!("{}", v * f),
                            Err(_) => cell,
                        }
                    });
                    wr.write_record(cells)
                        .map_err(|e| bridgebump::Error::Model(format!("CSV: {e}")))?;
                    if c.plot.is_some() {
                        let (label, y) = chart_point(p, o, c.allowable);
                        chart_rows.push((label, p.case.speed_m_s * 3.6, y));
                    }
                    Ok(())
                },
                |n| {
                    if let Some(b) = &bar {
                        b.set_position(n as u64);
                    }
                },
            )
        };
        wr.flush()?;
        simulations = res.map_err(std::io::Error::other)?;
        Ok(())
    };
    match &c.output {
        Some(path) => bridgebump::io::write_atomic(path, |w| write_rows(w))?,
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            write_rows(&mut lock)?;
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "{} cases in {secs:.2} s ({:.0} µs a case, {simulations} simulations){}",
        plan.len(),
        secs * 1e6 / plan.len().max(1) as f64,
        c.output
            .as_ref()
            .map(|p| format!(", rows written to {}", p.display()))
            .unwrap_or_default()
    );
    if let Some(path) = &c.plot {
        let cr = criteria(&c.criteria, &sc.criteria)?;
        let chart = sweep_chart(&base, &cr, c.allowable, &chart_rows);
        bridgebump::report::plot::write_chart(path, &chart)?;
    }
    Ok(())
}

/// A number for a legend: 4 significant digits, trailing zeros dropped
/// (5.151515… m prints as 5.152 m).
fn short(v: f64) -> String {
    let digits = (3 - v.abs().max(1e-300).log10().floor() as i32).clamp(0, 9) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub(crate) fn chart_point(
    p: &bridgebump::design::GridPoint,
    o: &Outcome,
    allowable: bool,
) -> (String, f64) {
    let case = &p.case;
    let mut label = case.vehicle_name().to_string();
    if let Approach::Slab { length_m, slope } = case.approach {
        label += &format!(", L' = {} m", short(length_m));
        if !allowable {
            label += &format!(", θ = {}", short(slope));
        }
    }
    if let (Approach::Step { step_m }, false) = (&case.approach, allowable) {
        label += &format!(", u = {:.1} mm", step_m * 1e3);
    }
    let y = match o {
        Outcome::Run(m) => m.mtvv_m_s2,
        Outcome::Allowable(a) => a
            .allowable_step_m
            .map(|u| u * 1e3)
            .or(a.allowable_settlement_m.map(|s| s * 1e3))
            .unwrap_or(f64::NAN),
        Outcome::NoSolution(_) => f64::NAN,
    };
    (label, y)
}

pub(crate) fn sweep_chart(
    base: &Case,
    cr: &Criteria,
    allowable: bool,
    rows: &[(String, f64, f64)],
) -> bridgebump::report::plot::Chart {
    use bridgebump::report::plot::{Chart, Series};
    let mut series: Vec<Series> = Vec::new();
    for (label, x, y) in rows {
        if !y.is_finite() {
            continue;
        }
        match series.iter_mut().find(|s| &s.label == label) {
            Some(s) => s.points.push((*x, *y)),
            None => series.push(Series {
                label: label.clone(),
                points: vec![(*x, *y)],
                markers: true,
                dashed: false,
            }),
        }
    }
    let slab = matches!(base.approach, Approach::Slab { .. });
    let weighting = base.comfort.weighting.map_or("unweighted", |w| w.name());
    let (title, y_label) = if allowable {
        (
            format!(
                "Allowable {} vs speed — {} ({weighting})",
                if slab {
                    "settlement Δh = θ·L'"
                } else {
                    "step at the joint"
                },
                criteria_summary(cr)
            ),
            if slab {
                "allowable settlement Δh (mm)".to_string()
            } else {
                "allowable step u (mm)".to_string()
            },
        )
    } else {
        (
            format!("MTVV vs speed ({weighting}, τ = {} s)", base.comfort.tau_s),
            "MTVV (m/s²)".to_string(),
        )
    };
    let h_lines = match (&cr.mtvv, allowable) {
        (MtvvLimit::Constant(a), false) => vec![(format!("limit {a} m/s²"), *a)],
        _ => Vec::new(),
    };
    Chart {
        title,
        x_label: "speed (km/h)".into(),
        y_label,
        series,
        h_lines,
        v_lines: Vec::new(),
    }
}
