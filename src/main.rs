//! `bridgebump` command line: parses arguments, calls the library, prints.

use anyhow::{Context, Result, bail};
use bridgebump::comfort::{self, Averaging, DiscreteWeighting, MetricsAccumulator, Weighting};
use bridgebump::modes::modes;
use bridgebump::ride::{Evaluator, RunMetrics};
use bridgebump::scenario::{Case, Scenario};
use bridgebump::solver::forced_response;
use bridgebump::vehicle::Multibody;
use clap::{Args, Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;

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
    #[arg(long, value_name = "M")]
    step: Option<f64>,
    /// Approach slab slope θ (Δi), m/m [default: 0.005]
    #[arg(long, value_name = "S")]
    slab_slope: Option<f64>,
    /// Approach slab length L', m [default: 10]
    #[arg(long, value_name = "M")]
    slab_length: Option<f64>,
    /// Bridge deck slope θ1, m/m (positive: the deck falls towards the joint) [default: 0]
    #[arg(long, value_name = "S")]
    deck_slope: Option<f64>,
    /// Surveyed profile CSV with header x_m,z_m (x = 0 at the joint; repeated x = jump)
    #[arg(long, value_name = "FILE.csv")]
    profile: Option<PathBuf>,
    /// Approach roadway stiffness k, N/m (default: rigid)
    #[arg(long, value_name = "N/M")]
    roadway_stiffness: Option<f64>,
    /// Approach roadway damping c, N·s/m (default: c/c_t = k/k_t)
    #[arg(long, value_name = "N·S/M")]
    roadway_damping: Option<f64>,
    /// Compliance model: switched (physical) or series (the paper's new tires) [default: switched]
    #[arg(long)]
    compliance: Option<String>,
    /// Tire-damper impulse at a road jump: include (exact) or neglect (the paper) [default: include]
    #[arg(long)]
    step_impulse: Option<String>,
    /// Speed, m/s [default: 33.33]
    #[arg(long, value_name = "M/S")]
    speed: Option<f64>,
    /// Speed, km/h (instead of --speed)
    #[arg(long, value_name = "KM/H")]
    speed_kmh: Option<f64>,
    /// Direction: down (off the bridge) or up [default: down]
    #[arg(long)]
    direction: Option<String>,
    /// Front wheel distance before the first breakpoint at t = 0, m [default: 0]
    #[arg(long, value_name = "M")]
    lead_in: Option<f64>,
    /// Record length, s [default: until the rear axle is 5 s past the last breakpoint]
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Sampling interval, s [default: 0.001]
    #[arg(long, value_name = "S")]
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
    #[arg(long, value_name = "S")]
    tau: Option<f64>,
}

#[derive(Args)]
struct RunCmd {
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    road: RoadArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// Print one JSON object on stdout
    #[arg(long)]
    json: bool,
    /// Write the whole time history to this CSV (one column per signal, units in the header)
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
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
    #[arg(long, value_name = "HZ")]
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
    #[arg(long, value_name = "F1,F2,…")]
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
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--set {k}: '{v}' is not a number"))?;
        m.insert(k.trim().to_string(), v);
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
    }
    v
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
    println!(
        "{} at {:.2} m/s ({:.1} km/h), driving {} over {what}:",
        case.vehicle.name(),
        case.speed_m_s,
        case.speed_m_s * 3.6,
        case.direction.name()
    );
    println!(
        "  MTVV ({}, τ = {} s, {}): {:.3} m/s² at t = {:.3} s — {}",
        m.weighting,
        case.comfort.tau_s,
        case.comfort.averaging.name(),
        m.mtvv_m_s2,
        m.mtvv_time_s,
        m.comfort
    );
    println!("  vibration frequency:          {:.3} Hz", m.frequency_hz);
    println!(
        "  peak rider acceleration:      {:.3} m/s² (unweighted)",
        m.peak_rider_acceleration_m_s2
    );
    println!(
        "  weighted RMS / VDV / crest:   {:.3} m/s² / {:.3} m/s^1.75 / {:.2}",
        m.rms_m_s2, m.vdv_m_s1_75, m.crest_factor
    );
    if let Some(msdv) = m.msdv_m_s1_5 {
        println!("  MSDV (Wf):                    {msdv:.4} m/s^1.5");
    }
    println!(
        "  max tire force F_max:         {:.2} kN",
        m.max_tire_force_n / 1e3
    );
    let names = ["front", "rear"];
    for i in 0..m.tire_max_force_n.len() {
        println!(
            "  {:<5} tire: static {:.2} kN, min {:.2} kN, max {:.2} kN",
            names.get(i).copied().unwrap_or("tire"),
            m.tire_static_force_n[i] / 1e3,
            m.tire_min_force_n[i] / 1e3,
            m.tire_max_force_n[i] / 1e3
        );
    }
    println!("  record: {:.3} s at dt = {} s", m.duration_s, m.dt_s);
}

fn cmd_run(c: RunCmd) -> Result<()> {
    let case = scenario(&c.vehicle, &c.road, &c.comfort)?.resolve()?;
    let model = case.model()?;
    let drive = case.drive();
    let mut ev = Evaluator::new(model, case.comfort)?;
    let m = ev.evaluate(&drive)?;
    if m.lift_off {
        eprintln!(
            "warning: a tire force fell below zero (wheel lift-off); the linear model no longer holds past that instant"
        );
    }
    if let Some(path) = &c.csv {
        let resp = forced_response(&ev.model, &drive)?;
        let weighted = ev.weighted_acceleration().to_vec();
        let running = ev.running_rms();
        bridgebump::io::write_atomic(path, |w| {
            let mut wr = csv::Writer::from_writer(w);
            let mut header = vec!["time_s".to_string()];
            header.extend(resp.signals.iter().map(|s| s.name.clone()));
            header.push("rider_acc_weighted_m_s2".into());
            header.push("running_rms_m_s2".into());
            wr.write_record(&header)?;
            let mut row = Vec::with_capacity(header.len());
            for k in 0..resp.time_s.len() {
                row.clear();
                row.push(format!("{}", resp.time_s[k]));
                for s in &resp.signals {
                    row.push(format!("{}", s.values[k]));
                }
                row.push(format!("{}", weighted[k]));
                row.push(format!("{}", running[k]));
                wr.write_record(&row)?;
            }
            wr.flush()?;
            Ok(())
        })?;
    }
    if c.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&metrics_json(&case, &m))?
        );
    } else {
        print_summary(&case, &m);
        if let Some(p) = &c.csv {
            println!("  time history written to {}", p.display());
        }
    }
    Ok(())
}

fn cmd_modes(c: ModesCmd) -> Result<()> {
    let case = scenario(&c.vehicle, &RoadArgs::default(), &ComfortArgs::default())?.resolve()?;
    let mb = Multibody::preset(case.vehicle, &case.params);
    let contacts = vec![bridgebump::vehicle::Contact::Rigid; mb.tires.len()];
    let so = mb.assemble(&contacts);
    let ss = bridgebump::solver::StateSpace::new(&so)?;
    let ms = modes(&ss, &so);
    if c.json {
        println!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({ "vehicle": case.vehicle.name(), "modes": ms })
            )?
        );
        return Ok(());
    }
    println!("Modes of {} on a rigid road:", case.vehicle.name());
    println!(
        "  {:>10} {:>10} {:>9}  {:<8} note",
        "f_d (Hz)", "f_n (Hz)", "ζ", "DOF"
    );
    for m in ms {
        let (z, note) = match (m.damping_ratio, m.time_constant_s) {
            (Some(z), _) => (format!("{z:.4}"), String::new()),
            (None, Some(tc)) => ("—".into(), format!("overdamped, time constant {tc:.5} s")),
            _ => ("—".into(), String::new()),
        };
        println!(
            "  {:>10.4} {:>10.4} {:>9}  {:<8} {note}",
            m.damped_frequency_hz, m.undamped_frequency_hz, z, m.dominant_dof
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
    let weighted = match weighting {
        Some(w) => DiscreteWeighting::new(w, rec.dt_s).apply(&rec.samples),
        None => rec.samples.clone(),
    };
    let mut acc = MetricsAccumulator::new(averaging, tau, rec.dt_s);
    for &a in &weighted {
        acc.push(a);
    }
    let wm = acc.metrics();
    let freq = comfort::vibration_frequency_hz(&rec.samples, rec.dt_s, &mut Default::default());
    let msdv = comfort::msdv_m_s1_5(
        &DiscreteWeighting::new(Weighting::Wf, rec.dt_s).apply(&rec.samples),
        rec.dt_s,
    );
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
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{} column '{}': {} samples at {} Hz ({:.2} s)",
            c.input.display(),
            rec.column,
            rec.samples.len(),
            1.0 / rec.dt_s,
            rec.samples.len() as f64 * rec.dt_s
        );
        println!(
            "  MTVV ({wname}, τ = {tau} s, {}): {:.4} m/s² at t = {:.3} s — {}",
            averaging.name(),
            wm.mtvv_m_s2,
            wm.mtvv_time_s,
            comfort::comfort_band(wm.mtvv_m_s2)
        );
        println!(
            "  overall RMS: {:.4} m/s², VDV: {:.4} m/s^1.75, crest factor: {:.2}",
            wm.rms_m_s2, wm.vdv_m_s1_75, wm.crest_factor
        );
        println!("  MSDV (Wf): {msdv:.4} m/s^1.5, vibration frequency: {freq:.3} Hz");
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
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{:>12}  {:>10}  {:>9}",
            "f (Hz)",
            format!("|{}|", w.name()),
            "dB"
        );
        for f in freqs {
            let k = w.factor(f);
            println!("{f:>12.4}  {k:>10.5}  {:>9.3}", 20.0 * k.log10());
        }
    }
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(c) => cmd_run(*c),
        Command::Modes(c) => cmd_modes(c),
        Command::Comfort(c) => cmd_comfort(c),
        Command::Weighting(c) => cmd_weighting(c),
    };
    if let Err(e) = result {
        let _ = std::io::stdout().flush();
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}
