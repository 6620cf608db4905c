//! The argument groups shared by several commands: vehicle, road, comfort
//! and criteria flags, and their merging into a scenario.

use anyhow::{Result, bail};
use bridgebump::design::Criteria;
use bridgebump::scenario::{CriteriaSettings, Scenario};
use bridgebump::units::{self, Kind};
use clap::Args;
use std::path::PathBuf;

/// Everything that defines a crossing: vehicle, road, timing, comfort.
#[derive(Args, Clone, Default)]
pub(crate) struct CaseArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    #[command(flatten)]
    pub(crate) road: RoadArgs,
    #[command(flatten)]
    pub(crate) comfort: ComfortArgs,
}

/// The units of text and CSV outputs.
#[derive(Args, Clone, Default)]
pub(crate) struct UnitsArg {
    /// Units of text, CSV and HTML outputs: si (m, mm, km/h, kN) or us (ft, in, mph, kip; accelerations stay m/s², vehicle parameters SI); JSON is always SI [default: si]
    #[arg(long = "units", value_name = "SI|US")]
    pub(crate) units: Option<String>,
}

impl UnitsArg {
    /// The parsed system.
    pub(crate) fn system(&self) -> Result<units::System> {
        Ok(match &self.units {
            Some(s) => units::System::parse("units", s)?,
            None => units::System::Si,
        })
    }
}

impl CriteriaArgs {
    /// The criteria flags as settings (unset flags stay unset).
    pub(crate) fn settings(&self) -> CriteriaSettings {
        CriteriaSettings {
            mtvv_limit_m_s2: self.mtvv_limit,
            mtvv_limit_curve: self.mtvv_limit_curve.clone(),
            max_tire_force_n: self.max_tire_force_n,
            max_dynamic_load_factor: self.max_dynamic_load_factor,
            no_lift_off: self.no_lift_off.then_some(true),
        }
    }
}

impl CaseArgs {
    pub(crate) fn scenario(&self) -> Result<Scenario> {
        scenario(&self.vehicle, &self.road, &self.comfort)
    }
}

/// The wheel paths of a measured profile, when its file names them
/// otherwise (`run`, `iri`, `assess`).
#[derive(Args, Clone, Default)]
pub(crate) struct WheelPathArgs {
    /// The track of a measured profile that is the left wheel path (when the file names it otherwise)
    #[arg(long, value_name = "NAME")]
    pub(crate) left: Option<String>,
    /// The track that is the right wheel path
    #[arg(long, value_name = "NAME")]
    pub(crate) right: Option<String>,
}

/// How a measured profile file is read (`run`, `sweep`, `report`,
/// `allowable`, `iri`, `assess`, `profile convert`/`psd`).
#[derive(Args, Clone, Default)]
pub(crate) struct ReadArgs {
    /// Resample a measured profile linearly to this interval before anything else (for unevenly spaced files, e.g. 25mm or 0.1ft)
    #[arg(long, value_name = "DX", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) resample: Option<f64>,
    /// Columns of a CSV or text profile without a header, named as a header would: station_m,left_mm[,right_mm…] (units m, mm, cm, km, ft, in, mils, mi)
    #[arg(long, value_name = "NAME_UNIT,…")]
    pub(crate) columns: Option<String>,
}

impl ReadArgs {
    /// The options for `MeasuredProfile::read_with`.
    pub(crate) fn options(&self) -> bridgebump::measured::ReadOptions {
        bridgebump::measured::ReadOptions {
            resample_m: self.resample,
            columns: self
                .columns
                .as_deref()
                .map(bridgebump::measured::split_columns),
        }
    }
}

/// Vehicle flags shared by every command that builds a vehicle.
#[derive(Args, Clone, Default)]
pub(crate) struct VehicleArgs {
    /// Vehicle: five-dof (the paper's 7.9 t two-axle truck with seat and rider), half-car (that truck without seat and rider), three-dof (its front quarter with rider), quarter-car (its front quarter), golden-car (the IRI reference quarter car, ASTM E1926-08, 2008) [default: five-dof]
    #[arg(long)]
    pub(crate) vehicle: Option<String>,
    /// A vehicle description (TOML: bodies, links, tires, rider; docs/model.md §1.2, e.g. examples/vehicle.toml) instead of --vehicle
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) vehicle_file: Option<PathBuf>,
    /// Set a vehicle parameter by symbol, SI units or with a unit; repeatable: the paper's (m1 m2 m3 m J k1..k5 c1..c5 a b d) for its models, PART.mass_kg PART.inertia_kg_m2 PART.k_n_m PART.c_n_s_m for a description (e.g. --set sprung.mass_kg=300)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub(crate) set: Vec<String>,
    /// TOML scenario file (see examples/scenario.toml); flags override it
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) scenario: Option<PathBuf>,
}

/// Road, speed and timing flags of a run.
#[derive(Args, Clone, Default)]
pub(crate) struct RoadArgs {
    /// Approach: step (Case I) or slab (Case II) [default: step]
    #[arg(long)]
    pub(crate) approach: Option<String>,
    /// Step height at the joint u, m [default: 0.01]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) step: Option<f64>,
    /// Approach slab slope θ (Δi), m/m [default: 0.005]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Slope), allow_hyphen_values = true)]
    pub(crate) slab_slope: Option<f64>,
    /// Approach slab length L', m [default: 10]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) slab_length: Option<f64>,
    /// Bridge deck slope θ1, m/m (positive: the deck falls towards the joint) [default: 0]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Slope), allow_hyphen_values = true)]
    pub(crate) deck_slope: Option<f64>,
    /// Road profile: a CSV x_m,z_m (x = 0 at the joint; repeated x = jump), or a measured profile (.erd, or a CSV of stations and tracks: use --track and --joint)
    #[arg(long, value_name = "FILE")]
    pub(crate) profile: Option<PathBuf>,
    /// Track of a measured profile: a name, left, right or mean [default: mean of left and right, else the first]
    #[arg(long, value_name = "NAME")]
    pub(crate) track: Option<String>,
    #[command(flatten)]
    pub(crate) wheel_paths: WheelPathArgs,
    #[command(flatten)]
    pub(crate) read: ReadArgs,
    /// Station of the bridge joint on the profile (x = 0): metres, 1234ft or 12+34.50 [default: 0]
    #[arg(long, value_name = "STATION", value_parser = units::station_parser, allow_hyphen_values = true)]
    pub(crate) joint: Option<f64>,
    /// First station of a measured profile to drive [default: its start]
    #[arg(long, value_name = "STATION", value_parser = units::station_parser, allow_hyphen_values = true)]
    pub(crate) from: Option<f64>,
    /// Last station of a measured profile to drive [default: its end]
    #[arg(long, value_name = "STATION", value_parser = units::station_parser, allow_hyphen_values = true)]
    pub(crate) to: Option<f64>,
    /// Background roughness on the step or slab: an ISO 8608 class A–H (w = 2)
    #[arg(long, value_name = "CLASS")]
    pub(crate) roughness: Option<String>,
    /// Background roughness as Gd(n0) at 0.1 cycles/m, m³ (w = 2), instead of a class
    #[arg(long, value_name = "M3", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    pub(crate) roughness_gd: Option<f64>,
    /// Seed of the background roughness (the same seed, the same road on every machine) [default: 1]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) seed: Option<u64>,
    /// Approach roadway stiffness k, N/m (default: rigid)
    #[arg(long, value_name = "N/M", value_parser = units::clap_parser(Kind::Stiffness), allow_hyphen_values = true)]
    pub(crate) roadway_stiffness: Option<f64>,
    /// Approach roadway damping c, N·s/m (default: c/c_t = k/k_t)
    #[arg(long, value_name = "N·S/M", value_parser = units::clap_parser(Kind::Damping), allow_hyphen_values = true)]
    pub(crate) roadway_damping: Option<f64>,
    /// Compliance model: switched (physical) or series (the paper's new tires) [default: switched]
    #[arg(long)]
    pub(crate) compliance: Option<String>,
    /// Tire-damper impulse at a road jump: include (exact) or neglect (the paper) [default: include]
    #[arg(long)]
    pub(crate) step_impulse: Option<String>,
    /// Tire contact: unilateral (a wheel leaves the road and lands again) or linear (the paper: the force may go negative) [default: unilateral]
    #[arg(long, value_name = "MODEL")]
    pub(crate) tire_contact: Option<String>,
    /// Road the tire follows: point (the paper), footprint (averaged over --footprint-length) or rolling-circle (a wheel of --tire-radius) [default: point]
    #[arg(long, value_name = "ENVELOPE")]
    pub(crate) tire_envelope: Option<String>,
    /// Tire contact length for --tire-envelope footprint, m [default: 0.3]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) footprint_length: Option<f64>,
    /// Wheel radius for --tire-envelope rolling-circle, m [default: 0.5]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) tire_radius: Option<f64>,
    /// Speed: a plain number in m/s, or with a unit (120km/h, 75mph) [default: 33.33 = 120 km/h]
    #[arg(long, value_name = "M/S", value_parser = units::clap_parser(Kind::Speed), allow_hyphen_values = true)]
    pub(crate) speed: Option<f64>,
    /// Speed as a plain number in km/h, instead of --speed (e.g. --speed-kmh 100); one speed: a grid is sweep's --speeds-kmh
    #[arg(long, value_name = "KM/H", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    pub(crate) speed_kmh: Option<f64>,
    /// Direction: down (off the bridge) or up [default: down]
    #[arg(long)]
    pub(crate) direction: Option<String>,
    /// Front wheel distance before the first breakpoint at t = 0, m [default: 0]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) lead_in: Option<f64>,
    /// Record length, s [default: until the rear axle is 5 s past the last breakpoint]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    pub(crate) duration: Option<f64>,
    /// Sampling interval, s [default: 0.001]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    pub(crate) dt: Option<f64>,
}

/// Comfort flags.
#[derive(Args, Clone, Default)]
pub(crate) struct ComfortArgs {
    /// Frequency weighting: Wk, Wd, Wf, Wc, We, Wj, Wb or none [default: Wk]
    #[arg(long)]
    pub(crate) weighting: Option<String>,
    /// Running-RMS averaging: linear or exponential [default: linear]
    #[arg(long)]
    pub(crate) averaging: Option<String>,
    /// Running-RMS integration time τ, s [default: 1]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    pub(crate) tau: Option<f64>,
}

/// Criteria of an allowable search (docs/model.md §5).
#[derive(Args, Clone, Default)]
pub(crate) struct CriteriaArgs {
    /// MTVV limit, m/s² [default: 1.0]
    #[arg(long, value_name = "M/S2", value_parser = units::clap_parser(Kind::Acceleration), allow_hyphen_values = true)]
    pub(crate) mtvv_limit: Option<f64>,
    /// Frequency-dependent MTVV limit "f1:a1,f2:a2,…" (Hz:m/s², log–log interpolation, flat outside)
    #[arg(long, value_name = "F:A,…", allow_hyphen_values = true)]
    pub(crate) mtvv_limit_curve: Option<String>,
    /// Limit on the largest tire force F_max, N or with a unit (e.g. 120kN, 27kip); also --max-tire-force
    #[arg(long, visible_alias = "max-tire-force", value_name = "N", value_parser = units::clap_parser(Kind::Force), allow_hyphen_values = true)]
    pub(crate) max_tire_force_n: Option<f64>,
    /// Limit on the dynamic load factor F_max/P_static (largest over tires)
    #[arg(long, value_name = "X", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    pub(crate) max_dynamic_load_factor: Option<f64>,
    /// Require that no wheel lifts off (every tire force ≥ 0)
    #[arg(long)]
    pub(crate) no_lift_off: bool,
}

use bridgebump::parallel::MAX_THREADS;

/// Checks `--threads`: 1 to [`MAX_THREADS`].
pub(crate) fn check_threads(threads: Option<usize>) -> Result<()> {
    match threads {
        Some(0) => bail!("--threads: must be at least 1"),
        Some(n) if n > MAX_THREADS => bail!(
            "--threads: {n} is more than {MAX_THREADS}; this machine has {} core(s)",
            std::thread::available_parallelism().map_or(1, |n| n.get())
        ),
        _ => Ok(()),
    }
}

pub(crate) fn parse_set(items: &[String]) -> Result<std::collections::BTreeMap<String, f64>> {
    let mut m = std::collections::BTreeMap::new();
    for it in items {
        let Some((k, v)) = it.split_once('=') else {
            bail!("--set: expected NAME=VALUE, got '{it}'");
        };
        let k = k.trim();
        let v = units::parse(&format!("set.{k}"), v, units::param_kind(k))?;
        m.insert(k.to_string(), v);
    }
    Ok(m)
}

pub(crate) fn scenario(v: &VehicleArgs, r: &RoadArgs, c: &ComfortArgs) -> Result<Scenario> {
    let base = match &v.scenario {
        Some(p) => Scenario::from_toml_file(p)?,
        None => Scenario::default(),
    };
    let flags = Scenario {
        vehicle: v.vehicle.clone(),
        vehicle_file: v.vehicle_file.clone(),
        set: parse_set(&v.set)?,
        approach: r.approach.clone(),
        step_m: r.step,
        slab_slope: r.slab_slope,
        slab_length_m: r.slab_length,
        deck_slope: r.deck_slope,
        profile: r.profile.clone(),
        track: r.track.clone(),
        left_track: r.wheel_paths.left.clone(),
        right_track: r.wheel_paths.right.clone(),
        resample_m: r.read.resample,
        columns: r.read.columns.clone(),
        joint_m: r.joint,
        from_m: r.from,
        to_m: r.to,
        roughness: r.roughness.clone(),
        roughness_gd_m3: r.roughness_gd,
        seed: r.seed,
        roadway_stiffness_n_m: r.roadway_stiffness,
        roadway_damping_n_s_m: r.roadway_damping,
        compliance: r.compliance.clone(),
        step_impulse: r.step_impulse.clone(),
        tire_contact: r.tire_contact.clone(),
        tire_envelope: r.tire_envelope.clone(),
        footprint_length_m: r.footprint_length,
        tire_radius_m: r.tire_radius,
        speed_m_s: r.speed,
        speed_kmh: r.speed_kmh,
        direction: r.direction.clone(),
        lead_in_m: r.lead_in,
        duration_s: r.duration,
        dt_s: r.dt,
        weighting: c.weighting.clone(),
        averaging: c.averaging.clone(),
        tau_s: c.tau,
        criteria: CriteriaSettings::default(),
    };
    if flags.speed_m_s.is_some() && flags.speed_kmh.is_some() {
        bail!("--speed-kmh: give either --speed or --speed-kmh, not both");
    }
    Ok(base.merged(&flags))
}

pub(crate) fn criteria(c: &CriteriaArgs, file: &CriteriaSettings) -> Result<Criteria> {
    Ok(Criteria::from_settings(
        &file.clone().merged(&c.settings()),
    )?)
}
