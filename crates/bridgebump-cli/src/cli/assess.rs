//! `bridgebump assess`: an existing bridge end from a measured profile —
//! indices near the joint, vehicle response, the equivalent step and slab,
//! and the remaining allowable settlement; one profile or a manifest of many.

use anyhow::{Context, Result, bail};
use bridgebump::assess::{self, JointAssessment, Settings};
use bridgebump::units::{self, Kind};
use clap::Args;
use std::path::PathBuf;

use super::args::*;
pub(crate) use super::assess_output::{Output, output_kind};

#[derive(Args)]
pub(crate) struct AssessCmd {
    /// Measured profile: .erd (text or binary) or .csv (station and one column per track)
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "manifest",
        conflicts_with = "manifest"
    )]
    pub(crate) input: Option<PathBuf>,
    /// Many bridge ends: a CSV with columns file,joint_m and optional track, bridge (or deck_side), rules, rule_limit, mtvv_limit_m_s2, mtvv_limit_curve, max_tire_force_n, max_dynamic_load_factor, no_lift_off (other columns are copied to the output)
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) manifest: Option<PathBuf>,
    /// Station of a joint (e.g. 100, 328ft, 3+28.08), with :before or :after for the side of the deck in station order; repeatable
    #[arg(
        long,
        value_name = "STATION[:before|after]",
        allow_hyphen_values = true
    )]
    pub(crate) joint: Vec<String>,
    /// The side of the deck for joints without a suffix: before (smaller stations) or after [default: before]
    #[arg(long, value_name = "SIDE")]
    pub(crate) bridge: Option<String>,
    /// Direction of travel: down (leaving the bridge), up (onto it) or both [default: both]
    #[arg(long, value_name = "DIR")]
    pub(crate) direction: Option<String>,
    /// Track driven and indexed: a name, left, right or mean [default: mean of left and right, else the first]
    #[arg(long, value_name = "NAME")]
    pub(crate) track: Option<String>,
    #[command(flatten)]
    pub(crate) wheel_paths: WheelPathArgs,
    #[command(flatten)]
    pub(crate) read: ReadArgs,
    /// Speeds: START:STOP:COUNT or a,b,c, plain numbers in m/s or each with a unit (e.g. 40mph:75mph:8, 60km/h,100km/h)
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) speeds: Option<String>,
    /// Speeds, plain numbers in km/h (or with a unit, e.g. 50mph): START:STOP:COUNT or a,b,c [default: 40,60,80,100,120]
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    pub(crate) speeds_kmh: Option<String>,
    /// Vehicles, comma-separated (five-dof,half-car,three-dof,quarter-car) [default: five-dof]
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub(crate) vehicles: Option<String>,
    /// Shape of the additional settlement: slab (the fitted slab settling further) or step (at the joint) [default: slab]
    #[arg(long, value_name = "SHAPE")]
    pub(crate) shape: Option<String>,
    /// Rate of further settlement (e.g. 5mm/yr, 0.2in/yr; a plain number is m/year): the years until the limit
    #[arg(long, value_name = "RATE", value_parser = units::clap_parser(Kind::SettlementRate), allow_hyphen_values = true)]
    pub(crate) settlement_rate: Option<f64>,
    /// Half-width of the stretch about the joint that is fitted, indexed and driven (clipped at the profile's ends and other joints) [default: 40m]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) window: Option<f64>,
    /// Slab lengths the fit searches, MIN:MAX in m [default: 2:30]
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    pub(crate) slab_length_range: Option<String>,
    /// Base length of the continuous IRI [default: 25ft = 7.62 m]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) base_length: Option<f64>,
    /// Threshold of localized roughness on the continuous IRI (e.g. 125in/mi, 2m/km) [default: none]
    #[arg(long, value_name = "THRESHOLD", value_parser = units::clap_parser(Kind::Roughness), allow_hyphen_values = true)]
    pub(crate) alr: Option<f64>,
    /// Rolling straightedge length [default: 10ft = 3.048 m]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) straightedge: Option<f64>,
    /// Deviation limit of the straightedge [default: 1/4 in = 6.35 mm, the common 10 ft straightedge rule]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) straightedge_limit: Option<f64>,
    /// Moving-average base of the deviation check [default: 25ft]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) moving_average: Option<f64>,
    /// Deviation limit of the moving-average check [default: 150 mils = 3.81 mm, TxDOT Tex-1001-S]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) moving_average_limit: Option<f64>,
    /// Agency rules checked apart from the ride: all, none, or names, comma-separated [default: all]
    #[arg(long, value_name = "all|NAME,…", long_help = RULES_HELP)]
    pub(crate) rules: Option<String>,
    /// A rule's limit NAME=VALUE, with units (e.g. txdot-bump=0.2in, iowa-alr=200in/mi); repeatable
    #[arg(long, value_name = "NAME=VALUE")]
    pub(crate) rule_limit: Vec<String>,
    #[command(flatten)]
    pub(crate) criteria: CriteriaArgs,
    /// Vehicle parameter override NAME=VALUE (repeatable; e.g. k2=1.6MN/m)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub(crate) set: Vec<String>,
    /// Scenario file (vehicle parameters, roadway, contact, timing, comfort, [criteria]); flags override it
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) scenario: Option<PathBuf>,
    /// Tire contact: unilateral (a wheel may leave the road) or linear [default: unilateral]
    #[arg(long, value_name = "MODEL")]
    pub(crate) tire_contact: Option<String>,
    /// The road the tires follow: footprint or point [default: footprint]
    #[arg(long, value_name = "ENVELOPE")]
    pub(crate) tire_envelope: Option<String>,
    /// Footprint length [default: 0.3 m]
    #[arg(long, value_name = "M", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) footprint_length: Option<f64>,
    /// Approach roadway stiffness from the joint on, N/m [default: rigid]
    #[arg(long, value_name = "N/M", value_parser = units::clap_parser(Kind::Stiffness), allow_hyphen_values = true)]
    pub(crate) roadway_stiffness: Option<f64>,
    /// Approach roadway damping, N·s/m
    #[arg(long, value_name = "N·S/M", value_parser = units::clap_parser(Kind::Damping), allow_hyphen_values = true)]
    pub(crate) roadway_damping: Option<f64>,
    /// Sampling interval [default: 1 ms]
    #[arg(long, value_name = "S", value_parser = units::clap_parser(Kind::Time), allow_hyphen_values = true)]
    pub(crate) dt: Option<f64>,
    #[command(flatten)]
    pub(crate) comfort: ComfortArgs,
    #[command(flatten)]
    pub(crate) units: UnitsArg,
    /// Print one JSON object (always SI)
    #[arg(long)]
    pub(crate) json: bool,
    /// Output: FILE.csv (one row per joint and direction, SI), FILE.html (the assessment report) or DIR/ (one page per bridge end and an index.html)
    #[arg(long, value_name = "FILE.csv|FILE.html|DIR/")]
    pub(crate) output: Option<PathBuf>,
    /// Go on with an interrupted manifest run: keep the rows already in --output's NAME.partial and assess the rest (the same final file as a run that was not interrupted)
    #[arg(long)]
    pub(crate) resume: bool,
    /// A fleet file (docs/model.md §9): per joint and direction, the share of its crossings that exceed the criteria today and the remaining allowable settlement that --percentile of them tolerate
    #[arg(long, value_name = "FLEET.toml", conflicts_with = "manifest")]
    pub(crate) fleet: Option<PathBuf>,
    /// With --fleet: the share of crossings that must tolerate the answer, % [default: 95]
    #[arg(long, value_name = "P", requires = "fleet", allow_hyphen_values = true)]
    pub(crate) percentile: Option<f64>,
    /// Worker threads for a manifest [default: all cores]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub(crate) threads: Option<usize>,
}

/// `--rules`' long help: every rule with its default limit and source.
const RULES_HELP: &str = "Agency rules checked apart from the ride (the ride criteria are the simulations'; a rule is a measurement on the profile near the joint): all, none, or names, comma-separated [default: all]. Each reports its value, limit and station (JSON joints[].rules, SI); --rule-limit NAME=VALUE changes a limit.

  fhwa-straightedge  no gap over 1/8 in (3.2 mm) under a 10 ft straightedge laid anywhere (the bar resting on the profile's high points). FHWA bridge-deck construction review.
  fhwa-step          the fitted step at the deck/approach end <= 3/16 in (4.8 mm). Same source.
  txdot-bump         deviation from the 25 ft moving average <= 150 mils (3.81 mm). TxDOT Tex-1001-S, Operating Inertial Profilers and Evaluating Pavement Profiles.
  florida-bump       no bump over 0.3 in (7.6 mm) above a 25 ft chord (the rise at the chord's midpoint). Florida DOT ride-quality bump criterion; check the limit against your edition.
  iowa-alr           no area of localized roughness: the continuous MRI over 25 ft (both wheel paths; one track: its IRI) <= a threshold. Iowa DOT Standard Specifications Section 2317; the threshold is your edition's (Table 2317.05-1): the default 250 in/mi (3.95 m/km) is bridgebump's.

louisiana-lri (LTRC report 457, Martinez 2009) is not available: that index is derived from a profiler's accelerometer outputs, whose definition bridgebump does not have (docs/model.md §8.7).

Example: --rules fhwa-step,txdot-bump --rule-limit txdot-bump=0.2in";

/// The assessment's settings from the flags (the same names as the core's
/// [`Settings`] and the Python keywords).
fn settings(c: &AssessCmd) -> Result<Settings> {
    let cr = c.criteria.settings();
    Ok(Settings {
        bridge: c.bridge.clone(),
        direction: c.direction.clone(),
        track: c.track.clone(),
        left: c.wheel_paths.left.clone(),
        right: c.wheel_paths.right.clone(),
        resample: c.read.resample,
        columns: c.read.columns.clone(),
        speeds: c.speeds.clone(),
        speeds_kmh: c.speeds_kmh.clone(),
        vehicles: c.vehicles.clone(),
        shape: c.shape.clone(),
        settlement_rate: c.settlement_rate,
        window: c.window,
        slab_length_range: c.slab_length_range.clone(),
        base_length: c.base_length,
        alr: c.alr,
        straightedge: c.straightedge,
        straightedge_limit: c.straightedge_limit,
        moving_average: c.moving_average,
        moving_average_limit: c.moving_average_limit,
        rules: c.rules.clone(),
        rule_limit: (!c.rule_limit.is_empty()).then(|| c.rule_limit.join(",")),
        mtvv_limit: cr.mtvv_limit_m_s2,
        mtvv_limit_curve: cr.mtvv_limit_curve,
        max_tire_force_n: cr.max_tire_force_n,
        max_dynamic_load_factor: cr.max_dynamic_load_factor,
        no_lift_off: cr.no_lift_off,
        set: parse_set(&c.set)?,
        scenario: c.scenario.clone(),
        tire_contact: c.tire_contact.clone(),
        tire_envelope: c.tire_envelope.clone(),
        footprint_length: c.footprint_length,
        roadway_stiffness: c.roadway_stiffness,
        roadway_damping: c.roadway_damping,
        dt: c.dt,
        weighting: c.comfort.weighting.clone(),
        averaging: c.comfort.averaging.clone(),
        tau: c.comfort.tau,
    })
}

pub(crate) fn cmd_assess(c: AssessCmd) -> Result<()> {
    check_threads(c.threads)?;
    let out = output_kind(&c.output)?;
    let p = settings(&c)?.plan()?;
    if let Some(man) = &c.manifest {
        if !c.joint.is_empty() {
            bail!("--joint: a manifest gives the joints in its joint_m column; drop --joint");
        }
        let u = c.units.system()?;
        return super::assess_manifest::run(&p, man, out, c.resume, c.threads, u);
    }
    let input = c
        .input
        .as_ref()
        .expect("clap requires --input or --manifest");
    let mut loaded = p.load(input, &c.joint)?;
    super::flags::all_in_flags(&mut loaded.warnings);
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let (m, joints) = (&loaded.profile, &loaded.joints);
    let cr = p.criteria()?;
    let results = loaded.assess(&p)?;
    let fleet = match &c.fleet {
        Some(file) => {
            Some(loaded.assess_fleet(&p, file, c.percentile.unwrap_or(95.0), c.threads)?)
        }
        None => None,
    };
    let u = c.units.system()?;
    if c.json {
        let v = bridgebump::documents::assess_loaded(
            &loaded,
            &p,
            &input.display().to_string(),
            &results,
            fleet.as_deref(),
        )?;
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for (i, a) in results.iter().enumerate() {
            print_text(a, p.options.settlement_rate_m_yr, u);
            if let Some(f) = fleet.as_ref().and_then(|fl| fl.get(i)) {
                outln!("{}", fleet_line(f, u));
            }
        }
    }
    match out {
        Output::None => {}
        Output::Csv(path) => {
            bridgebump::io::write_atomic(&path, |w| {
                let mut wr = csv::Writer::from_writer(w);
                wr.write_record(bridgebump::assess::manifest::RESULT_COLUMNS)?;
                for a in &results {
                    wr.write_record(bridgebump::assess::manifest::result_cells(a))?;
                }
                wr.flush()
            })?;
        }
        Output::Html(path) => {
            let page = super::assess_manifest::page(m, input, joints, &p, &cr, &results, u)?;
            bridgebump::io::write_atomic(&path, |w| w.write_all(page.as_bytes()))?;
        }
        Output::Dir(dir) => {
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("--output: cannot create {}", dir.display()))?;
            let page = super::assess_manifest::page(m, input, joints, &p, &cr, &results, u)?;
            let name = super::assess_manifest::page_name(input, 1);
            bridgebump::io::write_atomic(&dir.join(&name), |w| w.write_all(page.as_bytes()))?;
            let index = super::assess_manifest::index(
                &[bridgebump::report::assessment::SummaryEntry {
                    page: Some(name),
                    label: input.display().to_string(),
                    results: results
                        .iter()
                        .map(|a| {
                            bridgebump::report::assessment::SummaryLine::of(
                                a,
                                p.options.settlement_rate_m_yr,
                                u,
                            )
                        })
                        .collect(),
                    error: None,
                }],
                u,
            )?;
            bridgebump::io::write_atomic(&dir.join("index.html"), |w| {
                w.write_all(index.as_bytes())
            })?;
        }
    }
    Ok(())
}

/// The fleet's line under a joint and direction.
fn fleet_line(f: &bridgebump::assess::fleet::JointFleet, u: units::System) -> String {
    let remaining = match f.remaining_allowable_settlement_m {
        Some(x) if x >= 0.0 => format!("{} more settlement", u.small_length(x)),
        Some(x) => format!("only with {} of the settlement removed", u.small_length(-x)),
        None if f.failing_crossings > 0 => "not even with all the fitted settlement removed".into(),
        None => "any settlement up to 1 m".into(),
    };
    let ci = |v: Option<f64>| v.map_or("—".into(), |x| u.small_length(x));
    format!(
        "  fleet ({} crossings): {:.1} % of them exceed the criteria today; {:.0} % tolerate {remaining} (95 % interval {} to {})",
        f.samples,
        f.probability_exceeded_today * 100.0,
        f.percentile,
        ci(f.confidence_m.0),
        ci(f.confidence_m.1)
    )
}

/// The text of one joint and direction.
fn print_text(a: &JointAssessment, rate_m_yr: Option<f64>, u: units::System) {
    let e = &a.equivalent;
    let ix = &a.indices;
    outln!("{}", assess::verdict_in(a, rate_m_yr, u));
    outln!("{}", assess::roughness_sentence(&a.indices, u));
    outln!(
        "  equivalent approach: step {}, slab settlement {} over {} (slope {:.5}), grade {:.2} %; residual {} RMS, ISO 8608 class {}",
        u.small_length(e.step_m),
        u.small_length(e.slab_settlement_m),
        u.length(e.slab_length_m, 2),
        e.slab_slope,
        e.grade * 100.0,
        u.small_length(e.residual_rms_m),
        e.residual_class
    );
    for w in assess::fit_warnings(e, u) {
        outln!("  about the fit: {w}");
    }
    let rough = |v: f64| u.roughness(v);
    outln!(
        "  indices on {} over {} to {}: peak continuous IRI {} at {} (base {}){}{}",
        ix.track,
        u.length(ix.window_m.0, 2),
        u.length(ix.window_m.1, 2),
        ix.peak_continuous_iri_m_km.map_or("n/a".into(), rough),
        ix.peak_at_m.map_or("n/a".into(), |v| u.length(v, 2)),
        u.base_length(ix.base_length_m),
        ix.peak_continuous_mri_m_km
            .map_or(String::new(), |v| format!(", MRI {}", rough(v))),
        ix.peak_continuous_hri_m_km
            .map_or(String::new(), |v| format!(", HRI {}", rough(v))),
    );
    outln!(
        "  straightedge {}: {} at {}; moving average {}: {} at {} (limit {}); localized roughness: {}",
        u.base_length(ix.straightedge_m),
        u.small_length(ix.straightedge_max_m),
        u.length(ix.straightedge_at_m, 2),
        u.base_length(ix.moving_average_m),
        u.small_length(ix.moving_average_deviation_max_m),
        u.length(ix.moving_average_at_m, 2),
        u.small_length(ix.moving_average_limit_m),
        match ix.alr_threshold_m_km {
            None => "no --alr threshold given".to_string(),
            Some(t) => format!(
                "{} area(s) above {}",
                ix.localized_roughness.len(),
                rough(t)
            ),
        }
    );
    outln!(
        "  {:>24}  {:<11} {:>11} {:>8} {:>16} {:>13} {:>9} {:>22}",
        "speed",
        "vehicle",
        "MTVV (m/s²)",
        "f (Hz)",
        "F_max, tire",
        "DLF, tire",
        "lift-off",
        "allowable additional"
    );
    for r in &a.response {
        outln!(
            "  {:>24}  {:<11} {:>11.3} {:>8.2} {:>16} {:>13} {:>9} {:>22}",
            u.speed(r.speed_m_s),
            r.vehicle,
            r.mtvv_m_s2,
            r.frequency_hz,
            format!("{} {}", u.force(r.max_tire_force_n), r.max_tire_force_tire),
            format!(
                "{:.3} {}",
                r.dynamic_load_factor, r.dynamic_load_factor_tire
            ),
            if r.lift_off { "yes" } else { "no" },
            match (r.allowable_additional_m, r.fails_today) {
                (Some(x), _) => u.small_length(x),
                // No answer: failing even with the fitted settlement
                // removed, or no limit up to 1 m more.
                (None, true) => "none: fails".into(),
                (None, false) => "none: no limit ≤ 1 m".into(),
            }
        );
    }
}
