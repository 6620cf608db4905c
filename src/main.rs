//! `bridgebump` command line: parses arguments, calls the library, prints.

use anyhow::{Context, Result, bail};
use bridgebump::comfort::{self, Averaging, Weighting};
use bridgebump::design::{
    Allowable, Criteria, Governing, Grid, LimitCurve, MtvvLimit, Outcome, SearchOptions, Task,
    parse_axis, run_sweep,
};
use bridgebump::report::html::criteria_summary;
use bridgebump::ride::RunMetrics;
use bridgebump::scenario::Approach;
use bridgebump::scenario::{Case, Scenario};
use bridgebump::units::{self, Kind};
use bridgebump::vehicle::VehicleKind;
use clap::{Args, Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;

/// `println!` that ends the program quietly when stdout is closed
/// (`bridgebump sweep | head`) instead of panicking.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($t)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }};
}

#[derive(Parser)]
#[command(
    name = "bridgebump",
    version,
    about = "Allowable differential settlement at bridge approaches: a vehicle model over \
             the bump at the end of the bridge, ride comfort per ISO 2631-1.",
    after_help = "Examples:\n  bridgebump run                         # the paper's truck over a 10 mm step at 33.33 m/s\n  \
                  bridgebump run --approach slab --slab-slope 0.005 --slab-length 10 --json\n  \
                  bridgebump run --speed-kmh 80 --set J=1000 --csv history.csv\n  \
                  bridgebump modes --vehicle three-dof\n  \
                  bridgebump weighting --name Wk --frequencies 1,4,8,16\n  \
                  bridgebump comfort --input seat.csv --column az_m_s2"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one crossing and report tire forces and ride comfort.
    #[command(
        after_help = "Examples:\n  bridgebump run\n  bridgebump run --step 0.02 --speed-kmh 100 --json\n  \
                            bridgebump run --approach slab --slab-slope 0.004 --slab-length 8 --csv out.csv\n  \
                            bridgebump run --roadway-stiffness 6e6 --roadway-damping 5e4\n  \
                            bridgebump run --scenario examples/scenario.toml --set J=0",
        allow_negative_numbers = true
    )]
    Run(Box<RunCmd>),
    /// The largest step (Case I) or slab slope (Case II) that meets the ride criteria.
    #[command(
        after_help = "Examples:\n  bridgebump allowable                                  # allowable step at MTVV 1.0 m/s²\n  \
                            bridgebump allowable --approach slab --slab-length 10 --json\n  \
                            bridgebump allowable --mtvv-limit-curve 1:0.8,4:1.2,8:1.5 --speed-kmh 80\n  \
                            bridgebump allowable --max-dynamic-load-factor 1.3 --no-lift-off",
        allow_negative_numbers = true
    )]
    Allowable(Box<AllowableCmd>),
    /// A grid of cases (speeds, steps or slopes, slab lengths, vehicles) to CSV, optionally solved and charted.
    #[command(
        after_help = "Examples:\n  bridgebump sweep --speeds-kmh 40:120:9 --steps 0.01,0.02,0.03 --output runs.csv\n  \
                            bridgebump sweep --allowable --approach slab --slab-lengths 5,10,15 --speeds-kmh 40:120:9 --plot chart.svg\n  \
                            bridgebump sweep --allowable --vehicles five-dof,three-dof --speeds 10:35:6 --output a.csv --plot a.png",
        allow_negative_numbers = true
    )]
    Sweep(Box<SweepCmd>),
    /// Recompute every number the reference paper prints, with figures and a report.
    #[command(
        after_help = "Examples:\n  bridgebump paper                 # writes paper-output/ (paper.json, figures, report.html)\n  \
                            bridgebump paper --out results/paper"
    )]
    Paper(PaperCmd),
    /// One self-contained HTML report of a scenario (inputs, road, metrics, modes, figures, allowable).
    #[command(
        after_help = "Examples:\n  bridgebump report --out report.html\n  \
                            bridgebump report --approach slab --slab-slope 0.004 --mtvv-limit 0.8 --out slab.html",
        allow_negative_numbers = true
    )]
    Report(Box<ReportCmd>),
    /// Natural frequencies, damping ratios and mode shapes of a vehicle.
    #[command(
        after_help = "Examples:\n  bridgebump modes\n  bridgebump modes --vehicle quarter-car --json"
    )]
    Modes(ModesCmd),
    /// Ride-comfort metrics of a measured acceleration record (CSV).
    #[command(after_help = "Examples:\n  bridgebump comfort --input seat.csv\n  \
                            bridgebump comfort --input seat.csv --column az_m_s2 --weighting Wb --json\n  \
                            bridgebump comfort --input raw.csv --fs 1000")]
    Comfort(ComfortCmd),
    /// Weighting factors |W(f)| of an ISO 2631-1 / BS 6841 weighting.
    #[command(
        after_help = "Examples:\n  bridgebump weighting --name Wk --frequencies 1,4,8,16\n  \
                            bridgebump weighting --name Wd --json"
    )]
    Weighting(WeightingCmd),
}

/// Everything that defines a crossing: vehicle, road, timing, comfort.
#[derive(Args, Clone, Default)]
struct CaseArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    road: RoadArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
}

impl CaseArgs {
    fn scenario(&self) -> Result<Scenario> {
        scenario(&self.vehicle, &self.road, &self.comfort)
    }
}

/// Vehicle flags shared by every command that builds a vehicle.
#[derive(Args, Clone, Default)]
struct VehicleArgs {
    /// Vehicle model: five-dof, half-car, three-dof, quarter-car [default: five-dof]
    #[arg(long)]
    vehicle: Option<String>,
    /// Set a vehicle parameter by the paper's symbol (m1 m2 m3 m J k1..k5 c1..c5 a b d), SI units; repeatable
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// TOML scenario file (see examples/scenario.toml); flags override it
    #[arg(long, value_name = "FILE.toml")]
    scenario: Option<PathBuf>,
}

/// Road, speed and timing flags of a run.
#[derive(Args, Clone, Default)]
struct RoadArgs {
    /// Approach: step (Case I) or slab (Case II) [default: step]
    #[arg(long)]
    approach: Option<String>,
    /// Step height at the joint u, m [default: 0.01]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    step: Option<f64>,
    /// Approach slab slope θ (Δi), m/m [default: 0.005]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Slope), allow_hyphen_values = true)]
    slab_slope: Option<f64>,
    /// Approach slab length L', m [default: 10]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    slab_length: Option<f64>,
    /// Bridge deck slope θ1, m/m (positive: the deck falls towards the joint) [default: 0]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Slope), allow_hyphen_values = true)]
    deck_slope: Option<f64>,
    /// Surveyed profile CSV with header x_m,z_m (x = 0 at the joint; repeated x = jump)
    #[arg(long, value_name = "FILE.csv")]
    profile: Option<PathBuf>,
    /// Approach roadway stiffness k, N/m (default: rigid)
    #[arg(long, value_name = "N/M", value_parser = units::clap_parser(Kind::Stiffness), allow_hyphen_values = true)]
    roadway_stiffness: Option<f64>,
    /// Approach roadway damping c, N·s/m (default: c/c_t = k/k_t)
    #[arg(long, value_name = "N·S/M", value_parser = units::clap_parser(Kind::Damping), allow_hyphen_values = true)]
    roadway_damping: Option<f64>,
    /// Compliance model: switched (physical) or series (the paper's new tires) [default: switched]
    #[arg(long)]
    compliance: Option<String>,
    /// Tire-damper impulse at a road jump: include (exact) or neglect (the paper) [default: include]
    #[arg(long)]
    step_impulse: Option<String>,
    /// Speed, m/s [default: 33.33]
    #[arg(long, value_name = "M/S", value_parser = units::clap_parser(Kind::Speed), allow_hyphen_values = true)]
    speed: Option<f64>,
    /// Speed, km/h (instead of --speed)
    #[arg(long, value_name = "KM/H", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    speed_kmh: Option<f64>,
    /// Direction: down (off the bridge) or up [default: down]
    #[arg(long)]
    direction: Option<String>,
    /// Front wheel distance before the first breakpoint at t = 0, m [default: 0]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    lead_in: Option<f64>,
    /// Record length, s [default: until the rear axle is 5 s past the last breakpoint]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Sampling interval, s [default: 0.001]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    dt: Option<f64>,
}

/// Comfort flags.
#[derive(Args, Clone, Default)]
struct ComfortArgs {
    /// Frequency weighting: Wk, Wd, Wf, Wc, We, Wj, Wb or none [default: Wk]
    #[arg(long)]
    weighting: Option<String>,
    /// Running-RMS averaging: linear or exponential [default: linear]
    #[arg(long)]
    averaging: Option<String>,
    /// Running-RMS integration time τ, s [default: 1]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    tau: Option<f64>,
}

#[derive(Args)]
struct RunCmd {
    #[command(flatten)]
    case: CaseArgs,
    /// Print one JSON object on stdout
    #[arg(long)]
    json: bool,
    /// Write the whole time history to this CSV (one column per signal, units in the header)
    #[arg(long = "output", alias = "csv", value_name = "FILE.csv")]
    csv: Option<PathBuf>,
}

/// Criteria of an allowable search (docs/model.md §5).
#[derive(Args, Clone, Default)]
struct CriteriaArgs {
    /// MTVV limit, m/s² [default: 1.0]
    #[arg(long, value_name = "M/S2", value_parser = units::clap_parser(Kind::Acceleration), allow_hyphen_values = true)]
    mtvv_limit: Option<f64>,
    /// Frequency-dependent MTVV limit "f1:a1,f2:a2,…" (Hz:m/s², log–log interpolation, flat outside)
    #[arg(long, value_name = "F:A,…")]
    mtvv_limit_curve: Option<String>,
    /// Limit on the largest tire force F_max, N
    #[arg(long, value_name = "N", value_parser = units::clap_parser(Kind::Force), allow_hyphen_values = true)]
    max_tire_force_n: Option<f64>,
    /// Limit on the dynamic load factor F_max/P_static (largest over tires)
    #[arg(long, value_name = "X", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    max_dynamic_load_factor: Option<f64>,
    /// Require that no wheel lifts off (every tire force ≥ 0)
    #[arg(long)]
    no_lift_off: bool,
}

#[derive(Args)]
struct AllowableCmd {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    criteria: CriteriaArgs,
    /// Print one JSON object on stdout
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SweepCmd {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    criteria: CriteriaArgs,
    /// Speeds, m/s: START:STOP:COUNT or a,b,c
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    speeds: Option<String>,
    /// Speeds, km/h: START:STOP:COUNT or a,b,c
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    speeds_kmh: Option<String>,
    /// Step heights, m (Case I)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    steps: Option<String>,
    /// Slab slopes (Case II)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    slab_slopes: Option<String>,
    /// Slab lengths, m (Case II)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    slab_lengths: Option<String>,
    /// Vehicles, comma-separated (five-dof,half-car,three-dof,quarter-car)
    #[arg(long, value_name = "LIST")]
    vehicles: Option<String>,
    /// Solve each grid point for its allowable value instead of simulating it
    #[arg(long)]
    allowable: bool,
    /// Output CSV (stdout without it)
    #[arg(long, value_name = "FILE.csv")]
    output: Option<PathBuf>,
    /// Draw a chart (.svg or .png): allowable value (or MTVV) against speed
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Worker threads [default: all cores]
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

#[derive(Args)]
struct PaperCmd {
    /// Output folder (created if missing)
    #[arg(
        long = "output",
        alias = "out",
        value_name = "DIR",
        default_value = "paper-output"
    )]
    out: PathBuf,
}

#[derive(Args)]
struct ReportCmd {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    criteria: CriteriaArgs,
    /// Also solve for the allowable value with the criteria flags (default MTVV ≤ 1.0 m/s²)
    #[arg(long)]
    allowable: bool,
    /// Output HTML file
    #[arg(long = "output", alias = "out", value_name = "FILE.html")]
    out: PathBuf,
}

#[derive(Args)]
struct ModesCmd {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct ComfortCmd {
    /// Acceleration record CSV: header row, a time_s column (or --fs), one column per signal, m/s²
    #[arg(long, value_name = "FILE.csv")]
    input: PathBuf,
    /// Sampling rate, Hz, when the file has no time_s column
    #[arg(long, value_name = "HZ", value_parser = units::clap_parser(Kind::Frequency), allow_hyphen_values = true)]
    fs: Option<f64>,
    /// Column to evaluate [default: the first non-time column]
    #[arg(long)]
    column: Option<String>,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct WeightingCmd {
    /// Weighting: Wk, Wd, Wf, Wc, We, Wj, Wb
    #[arg(long, default_value = "Wk")]
    name: String,
    /// Comma-separated frequencies, Hz [default: the one-third-octave centres 0.1–400 Hz]
    #[arg(long, value_name = "F1,F2,…", allow_hyphen_values = true)]
    frequencies: Option<String>,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

fn parse_set(items: &[String]) -> Result<std::collections::BTreeMap<String, f64>> {
    let mut m = std::collections::BTreeMap::new();
    for it in items {
        let Some((k, v)) = it.split_once('=') else {
            bail!("--set: expected NAME=VALUE, got '{it}'");
        };
        let k = k.trim();
        let v = units::parse(&format!("--set {k}"), v, units::param_kind(k))?;
        m.insert(k.to_string(), v);
    }
    Ok(m)
}

fn scenario(v: &VehicleArgs, r: &RoadArgs, c: &ComfortArgs) -> Result<Scenario> {
    let base = match &v.scenario {
        Some(p) => Scenario::from_toml_file(p)?,
        None => Scenario::default(),
    };
    let flags = Scenario {
        vehicle: v.vehicle.clone(),
        set: parse_set(&v.set)?,
        approach: r.approach.clone(),
        step_m: r.step,
        slab_slope: r.slab_slope,
        slab_length_m: r.slab_length,
        deck_slope: r.deck_slope,
        profile: r.profile.clone(),
        roadway_stiffness_n_m: r.roadway_stiffness,
        roadway_damping_n_s_m: r.roadway_damping,
        compliance: r.compliance.clone(),
        step_impulse: r.step_impulse.clone(),
        speed_m_s: r.speed,
        speed_kmh: r.speed_kmh,
        direction: r.direction.clone(),
        lead_in_m: r.lead_in,
        duration_s: r.duration,
        dt_s: r.dt,
        weighting: c.weighting.clone(),
        averaging: c.averaging.clone(),
        tau_s: c.tau,
    };
    if flags.speed_m_s.is_some() && flags.speed_kmh.is_some() {
        bail!("--speed-kmh: give either --speed or --speed-kmh, not both");
    }
    Ok(base.merged(&flags))
}

fn metrics_json(case: &Case, m: &RunMetrics) -> serde_json::Value {
    let mut v = serde_json::to_value(m).expect("metrics serialise");
    if let Some(o) = v.as_object_mut() {
        o.insert("inputs".into(), case.inputs_json());
        o.insert("warnings".into(), serde_json::json!(case.warnings()));
    }
    v
}

/// Prints the plausibility warnings of `case`, one line each, on stderr.
fn print_warnings(case: &Case) {
    for w in case.warnings() {
        eprintln!("warning: {}", w.message);
    }
}

fn print_summary(case: &Case, m: &RunMetrics) {
    let what = match &case.approach {
        bridgebump::scenario::Approach::Step { step_m } => format!("a {:.1} mm step", step_m * 1e3),
        bridgebump::scenario::Approach::Slab { slope, length_m } => format!(
            "a {length_m} m approach slab at slope {slope} (settlement {:.1} mm)",
            slope * length_m * 1e3
        ),
        bridgebump::scenario::Approach::Profile(p, _) => format!("the profile {}", p.display()),
    };
    outln!(
        "{} at {:.2} m/s ({:.1} km/h), driving {} over {what}:",
        case.vehicle.name(),
        case.speed_m_s,
        case.speed_m_s * 3.6,
        case.direction.name()
    );
    outln!(
        "  MTVV ({}, τ = {} s, {}): {:.3} m/s² at t = {:.3} s — {}",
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
        "  max tire force F_max:         {:.2} kN",
        m.max_tire_force_n / 1e3
    );
    let names = ["front", "rear"];
    for i in 0..m.tire_max_force_n.len() {
        outln!(
            "  {:<5} tire: static {:.2} kN, min {:.2} kN, max {:.2} kN",
            names.get(i).copied().unwrap_or("tire"),
            m.tire_static_force_n[i] / 1e3,
            m.tire_min_force_n[i] / 1e3,
            m.tire_max_force_n[i] / 1e3
        );
    }
    outln!("  record: {:.3} s at dt = {} s", m.duration_s, m.dt_s);
}

fn cmd_run(c: RunCmd) -> Result<()> {
    if let Some(p) = &c.csv {
        bridgebump::io::check_output_path("--output", p)?;
    }
    let case = c.case.scenario()?.resolve()?;
    print_warnings(&case);
    // With --csv the recorded run's metrics are the run's: simulate once for them.
    let rec = match &c.csv {
        Some(_) => Some(bridgebump::report::figures::record_run(&case)?),
        None => None,
    };
    let m = match &rec {
        Some(r) => r.metrics.clone(),
        None => case.evaluator(true)?.evaluate(&case.drive())?,
    };
    if m.lift_off {
        eprintln!(
            "warning: a tire force fell below zero (wheel lift-off); the linear model no longer holds past that instant"
        );
    }
    if let (Some(path), Some(rec)) = (&c.csv, &rec) {
        bridgebump::io::write_atomic(path, |w| {
            let mut wr = csv::Writer::from_writer(w);
            let mut header = vec!["time_s".to_string()];
            header.extend(rec.response.signals.iter().map(|s| s.name.clone()));
            header.push("rider_acc_weighted_m_s2".into());
            header.push("running_rms_m_s2".into());
            wr.write_record(&header)?;
            let mut row = Vec::with_capacity(header.len());
            for k in 0..rec.response.time_s.len() {
                row.clear();
                row.push(format!("{}", rec.response.time_s[k]));
                for s in &rec.response.signals {
                    row.push(format!("{}", s.values[k]));
                }
                row.push(format!("{}", rec.weighted_m_s2[k]));
                row.push(format!("{}", rec.running_rms_m_s2[k]));
                wr.write_record(&row)?;
            }
            wr.flush()?;
            Ok(())
        })?;
    }
    if c.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&metrics_json(&case, &m))?
        );
    } else {
        print_summary(&case, &m);
        if let Some(p) = &c.csv {
            outln!("  time history written to {}", p.display());
        }
    }
    Ok(())
}

fn cmd_modes(c: ModesCmd) -> Result<()> {
    let case = scenario(&c.vehicle, &RoadArgs::default(), &ComfortArgs::default())?.resolve()?;
    let ms = bridgebump::modes::of_vehicle(case.vehicle, &case.params)?;
    if c.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({ "vehicle": case.vehicle.name(), "modes": ms })
            )?
        );
        return Ok(());
    }
    outln!("Modes of {} on a rigid road:", case.vehicle.name());
    outln!(
        "  {:>10} {:>10} {:>9}  {:<8} note",
        "f_d (Hz)",
        "f_n (Hz)",
        "ζ",
        "DOF"
    );
    for m in ms {
        let (z, note) = match (m.damping_ratio, m.time_constant_s) {
            (Some(z), _) => (format!("{z:.4}"), String::new()),
            (None, Some(tc)) => ("—".into(), format!("overdamped, time constant {tc:.5} s")),
            _ => ("—".into(), String::new()),
        };
        outln!(
            "  {:>10.4} {:>10.4} {:>9}  {:<8} {note}",
            m.damped_frequency_hz,
            m.undamped_frequency_hz,
            z,
            m.dominant_dof
        );
    }
    Ok(())
}

fn cmd_comfort(c: ComfortCmd) -> Result<()> {
    let rec = comfort::record::read_record(&c.input, c.column.as_deref(), c.fs)?;
    let weighting = match &c.comfort.weighting {
        Some(w) => Weighting::parse("--weighting", w)?,
        None => Some(Weighting::Wk),
    };
    let averaging = match &c.comfort.averaging {
        Some(a) => Averaging::parse("--averaging", a)?,
        None => Averaging::Linear,
    };
    let tau = bridgebump::error::positive("--tau", c.comfort.tau.unwrap_or(1.0))?;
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

fn cmd_weighting(c: WeightingCmd) -> Result<()> {
    let Some(w) = Weighting::parse("--name", &c.name)? else {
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

fn criteria(c: &CriteriaArgs) -> Result<Criteria> {
    use bridgebump::error::positive;
    let mtvv = match (&c.mtvv_limit, &c.mtvv_limit_curve) {
        (Some(_), Some(_)) => {
            bail!("--mtvv-limit-curve: give either --mtvv-limit or --mtvv-limit-curve, not both")
        }
        (Some(a), None) => MtvvLimit::Constant(positive("--mtvv-limit", *a)?),
        (None, Some(s)) => MtvvLimit::Curve(LimitCurve::parse("--mtvv-limit-curve", s)?),
        (None, None) => MtvvLimit::Constant(1.0),
    };
    Ok(Criteria {
        mtvv,
        max_tire_force_n: c
            .max_tire_force_n
            .map(|v| positive("--max-tire-force-n", v))
            .transpose()?,
        max_dynamic_load_factor: c
            .max_dynamic_load_factor
            .map(|v| positive("--max-dynamic-load-factor", v))
            .transpose()?,
        no_lift_off: c.no_lift_off,
    })
}

fn allowable_sentence(case: &Case, cr: &Criteria, a: &Allowable) -> String {
    let veh = case.vehicle.name();
    let speed = format!(
        "{:.2} m/s ({:.0} km/h)",
        case.speed_m_s,
        case.speed_m_s * 3.6
    );
    let crit = criteria_summary(cr);
    let m = &a.metrics;
    let gov = match a.governing {
        Governing::Mtvv => format!(
            "the MTVV limit governs (MTVV {:.3} m/s² at {:.2} Hz)",
            m.mtvv_m_s2, m.frequency_hz
        ),
        Governing::MaxTireForce => format!(
            "the tire-force limit governs (F_max {:.2} kN)",
            m.max_tire_force_n / 1e3
        ),
        Governing::DynamicLoadFactor => format!(
            "the dynamic-load-factor limit governs (F_max/P_static {:.3})",
            bridgebump::design::allowable::dynamic_load_factor(m)
        ),
        Governing::LiftOff => "wheel lift-off governs".to_string(),
    };
    match (a.allowable_step_m, a.allowable_slope) {
        (Some(u), _) => format!(
            "For the {veh} vehicle driving {} at {speed}, the allowable step at the bridge joint is {:.1} mm ({crit}, {} weighting); {gov}. Found in {} simulations.",
            case.direction.name(),
            u * 1e3,
            m.weighting,
            a.simulations
        ),
        (None, Some(t)) => format!(
            "For the {veh} vehicle driving {} at {speed}, the allowable approach-slab slope is {:.4} (1/{:.0}), i.e. a differential settlement of {:.1} mm over the {} m slab ({crit}, {} weighting); {gov}. Found in {} simulations.",
            case.direction.name(),
            t,
            1.0 / t,
            a.allowable_settlement_m.unwrap_or(f64::NAN) * 1e3,
            match case.approach {
                Approach::Slab { length_m, .. } => length_m,
                _ => f64::NAN,
            },
            m.weighting,
            a.simulations
        ),
        _ => "no allowable value".into(),
    }
}

fn cmd_allowable(c: AllowableCmd) -> Result<()> {
    let case = c.case.scenario()?.resolve()?;
    match case.approach {
        Approach::Step { .. } if c.case.road.step.is_some() => bail!(
            "--step: allowable solves for the step height; drop --step (or give --approach slab to solve for the slab slope)"
        ),
        Approach::Slab { .. } if c.case.road.slab_slope.is_some() => {
            bail!("--slab-slope: allowable solves for the slab slope; drop --slab-slope")
        }
        _ => {}
    }
    print_warnings(&case);
    let cr = criteria(&c.criteria)?;
    let mut ev = case.evaluator(true)?;
    let a = bridgebump::design::allowable(&case, &cr, &mut ev, SearchOptions::default())?;
    if a.metrics.lift_off && !cr.no_lift_off {
        eprintln!(
            "warning: at the allowable value a wheel lifts off; the linear model no longer holds (add --no-lift-off)"
        );
    }
    if c.json {
        let mut v = serde_json::to_value(&a)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("inputs".into(), case.inputs_json());
            o.insert("criteria".into(), serde_json::json!(criteria_summary(&cr)));
            o.insert("warnings".into(), serde_json::json!(case.warnings()));
        }
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        outln!("{}", allowable_sentence(&case, &cr, &a));
    }
    Ok(())
}

fn cmd_sweep(c: SweepCmd) -> Result<()> {
    use bridgebump::design::sweep::{header, row};
    use std::io::IsTerminal;
    if let Some(p) = &c.plot {
        let ext = p
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        if ext != "svg" && ext != "png" {
            bail!("--plot: {} must end in .svg or .png", p.display());
        }
        bridgebump::io::check_output_path("--plot", p)?;
    }
    if let Some(p) = &c.output {
        bridgebump::io::check_output_path("--output", p)?;
    }
    let base = c.case.scenario()?.resolve()?;
    print_warnings(&base);
    let axis = |flag: &str, v: &Option<String>| -> Result<Vec<f64>> {
        Ok(match v {
            Some(s) => parse_axis(flag, s)?,
            None => Vec::new(),
        })
    };
    let mut speeds = axis("--speeds", &c.speeds)?;
    if let Some(s) = &c.speeds_kmh {
        if !speeds.is_empty() {
            bail!("--speeds-kmh: give either --speeds or --speeds-kmh, not both");
        }
        speeds = parse_axis("--speeds-kmh", s)?
            .into_iter()
            .map(|v| v / 3.6)
            .collect();
    }
    let vehicles = match &c.vehicles {
        Some(s) => s
            .split(',')
            .map(|v| Ok(VehicleKind::parse("--vehicles", v.trim())?))
            .collect::<Result<Vec<_>>>()?,
        None => Vec::new(),
    };
    let grid = Grid {
        vehicles,
        slab_lengths_m: axis("--slab-lengths", &c.slab_lengths)?,
        steps_m: axis("--steps", &c.steps)?,
        slab_slopes: axis("--slab-slopes", &c.slab_slopes)?,
        speeds_m_s: speeds,
    };
    if c.allowable && (!grid.steps_m.is_empty() || !grid.slab_slopes.is_empty()) {
        bail!(
            "--allowable: the step or slab slope is what --allowable solves for; drop --steps/--slab-slopes"
        );
    }
    let plan = grid.plan(&base)?;
    let task = if c.allowable {
        Task::Allowable(criteria(&c.criteria)?, SearchOptions::default())
    } else {
        Task::Simulate
    };
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = c.threads {
            if n == 0 {
                bail!("--threads: must be at least 1");
            }
            b = b.num_threads(n);
        }
        b.build()?
    };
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
    let mut write_rows = |w: &mut dyn Write| -> std::io::Result<()> {
        let mut wr = csv::Writer::from_writer(w);
        wr.write_record(header(c.allowable))?;
        let res = {
            run_sweep(
                &plan,
                &task,
                Some(&pool),
                256,
                |p, o| {
                    wr.write_record(row(p, o))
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
        res.map_err(std::io::Error::other)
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
        "{} cases in {secs:.2} s ({:.0} µs a case){}",
        plan.len(),
        secs * 1e6 / plan.len().max(1) as f64,
        c.output
            .as_ref()
            .map(|p| format!(", rows written to {}", p.display()))
            .unwrap_or_default()
    );
    if let Some(path) = &c.plot {
        let cr = criteria(&c.criteria)?;
        let chart = sweep_chart(&base, &cr, c.allowable, &chart_rows);
        bridgebump::report::plot::write_chart(path, &chart)?;
    }
    Ok(())
}

fn chart_point(p: &bridgebump::design::GridPoint, o: &Outcome, allowable: bool) -> (String, f64) {
    let case = &p.case;
    let mut label = case.vehicle.name().to_string();
    if let Approach::Slab { length_m, slope } = case.approach {
        label += &format!(", L' = {length_m} m");
        if !allowable {
            label += &format!(", θ = {slope}");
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

fn sweep_chart(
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

fn cmd_report(c: ReportCmd) -> Result<()> {
    bridgebump::io::check_output_path("--output", &c.out)?;
    let case = c.case.scenario()?.resolve()?;
    print_warnings(&case);
    let rec = bridgebump::report::figures::record_run(&case)?;
    let ms = bridgebump::modes::of_vehicle(case.vehicle, &case.params)?;
    let given = c.allowable
        || c.criteria.mtvv_limit.is_some()
        || c.criteria.mtvv_limit_curve.is_some()
        || c.criteria.max_tire_force_n.is_some()
        || c.criteria.max_dynamic_load_factor.is_some()
        || c.criteria.no_lift_off;
    let cr = criteria(&c.criteria)?;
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

fn cmd_paper(c: PaperCmd) -> Result<()> {
    use bridgebump::paper;
    use bridgebump::report::figures::{acceleration_chart, record_run, tire_force_chart};
    use bridgebump::report::plot::write_chart;
    std::fs::create_dir_all(&c.out)
        .with_context(|| format!("--output: cannot create {}", c.out.display()))?;
    let rows = paper::reproduce()?;
    let discussion = paper::discussion(&rows);
    outln!(
        "{:<8} {:<34} {:<22} {:>9} {:>10} {:>8}  {:>9} {:>10} {:>9} {:>9}",
        "table",
        "case",
        "quantity",
        "paper",
        "ours",
        "diff",
        "Wd",
        "unweighted",
        "neglect",
        "series"
    );
    for r in &rows {
        let alt = |n: &str| {
            r.alternatives
                .get(n)
                .map_or("—".to_string(), |v| format!("{v:.4}"))
        };
        outln!(
            "{:<8} {:<34} {:<22} {:>9.4} {:>10.4} {:>7.1}%  {:>9} {:>10} {:>9} {:>9}",
            r.table,
            r.case,
            format!("{} ({})", r.quantity, r.unit),
            r.paper,
            r.ours,
            100.0 * r.relative_difference,
            alt("Wd"),
            alt("unweighted"),
            alt("neglect_impulse"),
            alt("series")
        );
    }
    outln!("\n{discussion}");
    let json = serde_json::json!({
        "definitions": "ours: the definitions of docs/model.md (Wk weighting, linear running RMS with tau = 1 s, step impulse included, switched compliance); alternatives: Wd, unweighted, the paper's step assumption (neglect_impulse), the paper's new tires throughout (series)",
        "rows": rows,
        "discussion": discussion,
    });
    let json_path = c.out.join("paper.json");
    bridgebump::io::write_atomic(&json_path, |w| {
        w.write_all(serde_json::to_string_pretty(&json)?.as_bytes())
    })?;
    let mut written = vec![json_path.display().to_string()];
    // Figures like the paper's Figs. 4–7, for the five-dof and three-dof models.
    for (vehicle, tag) in [("five-dof", "five_dof"), ("three-dof", "three_dof")] {
        for (sc, slope, figs) in [
            (
                paper::case_one_step(),
                "without relative slope",
                ("fig4", "fig5"),
            ),
            (
                paper::case_two_slab(),
                "with relative slope",
                ("fig6", "fig7"),
            ),
        ] {
            let case = Scenario {
                vehicle: Some(vehicle.into()),
                ..sc
            }
            .resolve()?;
            let rec = record_run(&case)?;
            for (name, chart) in [
                (
                    figs.0,
                    acceleration_chart(&rec, &format!("Rider acceleration {slope} ({vehicle})")),
                ),
                (
                    figs.1,
                    tire_force_chart(&rec, &format!("Tire forces {slope} ({vehicle})")),
                ),
            ] {
                for ext in ["svg", "png"] {
                    let p = c.out.join(format!("{name}_{tag}.{ext}"));
                    write_chart(&p, &chart)?;
                    written.push(p.display().to_string());
                }
            }
        }
    }
    // The report of the worked example (Case I), with its allowable step.
    let case = paper::case_one_step().resolve()?;
    let rec = record_run(&case)?;
    let cr = Criteria::default();
    let mut ev = case.evaluator(true)?;
    let a = bridgebump::design::allowable(&case, &cr, &mut ev, SearchOptions::default())?;
    let html = bridgebump::report::html::render(
        &rec,
        &bridgebump::modes::of_vehicle(case.vehicle, &case.params)?,
        Some((&cr, &a)),
        "The paper's worked example, Case I (10 mm step, k = 6e6 N/m)",
    )?;
    let report = c.out.join("report.html");
    bridgebump::io::write_atomic(&report, |w| w.write_all(html.as_bytes()))?;
    written.push(report.display().to_string());
    outln!("written to {}: {} files", c.out.display(), written.len());
    Ok(())
}

fn main() {
    // Ctrl-C or SIGTERM: remove the temporary files of unfinished outputs.
    let _ = ctrlc::set_handler(|| {
        bridgebump::io::remove_temporaries();
        eprintln!("interrupted; no output file was left half-written");
        std::process::exit(130);
    });
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind as K;
            if matches!(
                e.kind(),
                K::DisplayHelp | K::DisplayVersion | K::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            // One line: clap's first line, its suggestion if any, a pointer to --help.
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("error: invalid arguments");
            let tip = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("tip: "))
                .map(|t| format!("; {t}"))
                .unwrap_or_default();
            eprintln!("{first}{tip} (see --help)");
            std::process::exit(2);
        }
    };
    let result = match cli.command {
        Command::Run(c) => cmd_run(*c),
        Command::Allowable(c) => cmd_allowable(*c),
        Command::Sweep(c) => cmd_sweep(*c),
        Command::Paper(c) => cmd_paper(c),
        Command::Report(c) => cmd_report(*c),
        Command::Modes(c) => cmd_modes(c),
        Command::Comfort(c) => cmd_comfort(c),
        Command::Weighting(c) => cmd_weighting(c),
    };
    let result = result.and_then(|()| {
        std::io::stdout()
            .flush()
            .context("cannot write to standard output")
    });
    if let Err(e) = result {
        let broken_pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
                || c.to_string().contains("Broken pipe")
        });
        if broken_pipe {
            std::process::exit(0);
        }
        let _ = std::io::stdout().flush();
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}
