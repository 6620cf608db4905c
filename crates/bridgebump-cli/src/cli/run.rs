//! `bridgebump run`: one crossing, its metrics and time history.

use anyhow::Result;
use bridgebump::ride::RunMetrics;
use bridgebump::scenario::Case;
use bridgebump::solver::TireContact;
use bridgebump::units;
use clap::Args;
use std::path::PathBuf;

use super::args::*;
use super::*;

#[derive(Args)]
pub(crate) struct RunCmd {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    #[command(flatten)]
    pub(crate) units: UnitsArg,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the whole time history to this CSV (one column per signal, units in the header)
    #[arg(long = "output", alias = "csv", value_name = "FILE.csv")]
    pub(crate) csv: Option<PathBuf>,
}

/// The crossing in words; `mtvv_station_m` is where the front wheel is
/// when the MTVV is reached ([`Case::front_station_m`]).
pub(crate) fn print_summary(case: &Case, m: &RunMetrics, mtvv_station_m: f64, u: units::System) {
    outln!("{}:", case.crossing_words(u));
    if let Some(s) = case.profile_reading.as_ref().and_then(|r| r.sentence()) {
        outln!("  profile file:                 {s}");
    }
    // A measured profile's stations are the file's; an idealised road's x
    // runs from the joint.
    let place = match &case.approach {
        bridgebump::scenario::Approach::Profile(..) => {
            format!("front wheel at station {}", u.length(mtvv_station_m, 2))
        }
        _ => format!("front wheel {} from the joint", u.length(mtvv_station_m, 2)),
    };
    outln!(
        "  MTVV ({}, τ = {} s, {}): {:.3} m/s² at t = {:.3} s ({place}) — {}",
        m.weighting,
        case.comfort.tau_s,
        case.comfort.averaging.name(),
        m.mtvv_m_s2,
        m.mtvv_time_s,
        m.comfort
    );
    outln!("  vibration frequency:          {:.3} Hz", m.frequency_hz);
    outln!(
        "  peak rider acceleration:      {:.3} m/s² (unweighted)",
        m.peak_rider_acceleration_m_s2
    );
    outln!(
        "  weighted RMS / VDV / crest:   {:.3} m/s² / {:.3} m/s^1.75 / {:.2}",
        m.rms_m_s2,
        m.vdv_m_s1_75,
        m.crest_factor
    );
    if let Some(msdv) = m.msdv_m_s1_5 {
        outln!("  MSDV (Wf):                    {msdv:.4} m/s^1.5");
    }
    outln!(
        "  max tire force F_max:         {}",
        u.force(m.max_tire_force_n)
    );
    let names = case.tire_names();
    for i in 0..m.tire_max_force_n.len() {
        outln!(
            "  {:<5} tire: static {}, min {}, max {}",
            names.get(i).map_or("tire", |n| n.as_str()),
            u.force(m.tire_static_force_n[i]),
            u.force(m.tire_min_force_n[i]),
            u.force(m.tire_max_force_n[i])
        );
    }
    print_contact(case, m, u);
    outln!("  record: {:.3} s at dt = {} s", m.duration_s, m.dt_s);
}

/// The contact lines of a summary: the model, and each wheel's hops.
pub(crate) fn print_contact(case: &Case, m: &RunMetrics, u: units::System) {
    let envelope = case.tire_envelope.describe(|l| u.length(l, 3));
    outln!(
        "  tire contact:                 {}, {envelope}",
        m.tire_contact
    );
    let names = case.tire_names();
    for i in 0..m.take_offs.len() {
        let name = names.get(i).map_or("tire", |n| n.as_str());
        if m.take_offs[i] == 0 {
            continue;
        }
        outln!(
            "  {name:<5} wheel airborne {:.1} ms: {} take-off(s), first at {:.4} s, last landing {}, landing peak {}",
            m.airborne_time_s[i] * 1e3,
            m.take_offs[i],
            m.first_take_off_s[i].unwrap_or(f64::NAN),
            m.last_landing_s[i].map_or("none (still airborne)".into(), |t| format!("{t:.4} s")),
            m.max_landing_force_n[i].map_or("—".into(), |f| u.force(f)),
        );
    }
    if m.tire_contact == TireContact::Unilateral && !m.lift_off {
        outln!("  every wheel stays on the road");
    }
}

pub(crate) fn cmd_run(c: RunCmd) -> Result<()> {
    let u = c.units.system()?;
    if let Some(p) = &c.csv {
        bridgebump::io::check_output_kind("output", p, &["csv", "txt"])?;
    }
    let case = c.case.scenario()?.resolve()?;
    let warnings = print_warnings(&case);
    // With --csv the recorded run's metrics are the run's: simulate once for them.
    let rec = match &c.csv {
        Some(_) => Some(bridgebump::report::figures::record_run(&case)?),
        None => None,
    };
    let drive = case.drive();
    let m = match &rec {
        Some(r) => r.metrics.clone(),
        None => case.evaluator(true)?.evaluate(&drive)?,
    };
    if m.lift_off && m.tire_contact == TireContact::Linear {
        eprintln!(
            "warning: a tire force fell below zero (the linear tire pulls the wheel down); \
             the results past that instant are outside the model — use --tire-contact unilateral"
        );
    }
    if let (Some(path), Some(rec)) = (&c.csv, &rec) {
        bridgebump::io::write_atomic(path, |w| {
            let mut wr = csv::Writer::from_writer(w);
            let cols = bridgebump::documents::history(rec, u);
            wr.write_record(cols.iter().map(|(n, _)| n))?;
            let mut row = Vec::with_capacity(cols.len());
            for k in 0..rec.response.time_s.len() {
                row.clear();
                row.extend(cols.iter().map(|(_, v)| format!("{}", v[k])));
                wr.write_record(&row)?;
            }
            wr.flush()?;
            Ok(())
        })?;
    }
    if c.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&bridgebump::documents::run(
                &case, &drive, &m, &warnings
            ))?
        );
    } else {
        print_summary(&case, &m, case.front_station_m(&drive, m.mtvv_time_s), u);
        if let Some(p) = &c.csv {
            outln!("  time history written to {}", p.display());
        }
    }
    Ok(())
}
