//! The settings of an assessment as given — by the command line's flags or
//! the Python package's keywords, which are the same names (`speeds_kmh`,
//! `settlement_rate`, `straightedge_limit`, …) — resolved once into a
//! [`AssessPlan`]: the vehicle template, the criteria and the [`Options`].
//! Numbers are SI; text may carry units (`"5mm/yr"`, `"25ft"`), as in a
//! scenario file (docs/model.md §8).

use super::{Options, Shape, Side};
use crate::design::{Criteria, parse_axis_with_units};
use crate::error::{Error, Result, positive};
use crate::measured::ReadOptions;
use crate::profile::Direction;
use crate::scenario::{Case, CriteriaSettings, Scenario};
use crate::units::{self, Kind};
use crate::vehicle::VehicleKind;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Every setting of `assess` but the profile and joints, each optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Side of the deck for joints without `:before`/`:after` (default before).
    pub bridge: Option<String>,
    /// `down`, `up` or `both` (default both).
    pub direction: Option<String>,
    /// Track driven and indexed: a name, `left`, `right` or `mean`.
    pub track: Option<String>,
    /// The track that is the left wheel path.
    pub left: Option<String>,
    /// The track that is the right wheel path.
    pub right: Option<String>,
    /// Resampling interval of the profile, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub resample: Option<f64>,
    /// Columns of a header-less profile, `station_m,left_mm`.
    pub columns: Option<String>,
    /// Speeds, m/s: `START:STOP:COUNT` or `a,b,c`.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub speeds: Option<String>,
    /// Speeds, km/h: `START:STOP:COUNT` or `a,b,c` (default 40,60,80,100,120).
    #[serde(default, deserialize_with = "units::de::axis")]
    pub speeds_kmh: Option<String>,
    /// Vehicles, comma-separated.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub vehicles: Option<String>,
    /// `slab` or `step`.
    pub shape: Option<String>,
    /// Rate of further settlement, m/year.
    #[serde(default, deserialize_with = "units::de::settlement_rate")]
    pub settlement_rate: Option<f64>,
    /// Half-width of the stretch about the joint, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub window: Option<f64>,
    /// Slab lengths the fit searches, `MIN:MAX`.
    pub slab_length_range: Option<String>,
    /// Base length of the continuous IRI, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub base_length: Option<f64>,
    /// Threshold of localized roughness, m/km.
    #[serde(default, deserialize_with = "units::de::roughness")]
    pub alr: Option<f64>,
    /// Straightedge length, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub straightedge: Option<f64>,
    /// Straightedge deviation limit, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub straightedge_limit: Option<f64>,
    /// Moving-average base, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub moving_average: Option<f64>,
    /// Moving-average deviation limit, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub moving_average_limit: Option<f64>,
    /// Agency rules: `all` (default), `none` or names, comma-separated or
    /// a list (docs/model.md §8.7).
    #[serde(default, deserialize_with = "units::de::axis")]
    pub rules: Option<String>,
    /// Rule limits `NAME=VALUE[,NAME=VALUE…]` or a list of them, values
    /// with units.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub rule_limit: Option<String>,
    /// MTVV limit, m/s².
    #[serde(default, deserialize_with = "units::de::acceleration")]
    pub mtvv_limit: Option<f64>,
    /// Frequency-dependent MTVV limit `"f1:a1,f2:a2,…"`.
    pub mtvv_limit_curve: Option<String>,
    /// Limit on F_max, N.
    #[serde(default, deserialize_with = "units::de::force")]
    pub max_tire_force_n: Option<f64>,
    /// Limit on F_max/P_static.
    #[serde(default, deserialize_with = "units::de::number")]
    pub max_dynamic_load_factor: Option<f64>,
    /// Require that no wheel lifts off.
    pub no_lift_off: Option<bool>,
    /// Vehicle parameters by the paper's symbols.
    #[serde(default, deserialize_with = "units::de::params")]
    pub set: BTreeMap<String, f64>,
    /// A scenario file (vehicle, roadway, contact, timing, comfort, criteria).
    pub scenario: Option<PathBuf>,
    /// `unilateral` or `linear`.
    pub tire_contact: Option<String>,
    /// `footprint` (default here) or `point`.
    pub tire_envelope: Option<String>,
    /// Footprint length, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub footprint_length: Option<f64>,
    /// Roadway stiffness from the joint on, N/m.
    #[serde(default, deserialize_with = "units::de::stiffness")]
    pub roadway_stiffness: Option<f64>,
    /// Roadway damping, N·s/m.
    #[serde(default, deserialize_with = "units::de::damping")]
    pub roadway_damping: Option<f64>,
    /// Sampling interval, s.
    #[serde(default, deserialize_with = "units::de::time")]
    pub dt: Option<f64>,
    /// Frequency weighting.
    pub weighting: Option<String>,
    /// Running-RMS averaging.
    pub averaging: Option<String>,
    /// Running-RMS integration time, s.
    #[serde(default, deserialize_with = "units::de::time")]
    pub tau: Option<f64>,
}

/// The settings shared by every bridge end of an assessment.
#[derive(Debug, Clone)]
pub struct AssessPlan {
    /// The vehicle, contact, timing and comfort (its approach is replaced).
    pub template: Case,
    /// The scenario file's `[criteria]`.
    pub criteria_file: CriteriaSettings,
    /// What to assess.
    pub options: Options,
    /// The deck's side for joints given without one.
    pub default_side: Side,
    /// The criteria given beside the file's (they override it).
    pub criteria_given: CriteriaSettings,
    /// The track given as the left wheel path.
    pub left: Option<String>,
    /// The track given as the right wheel path.
    pub right: Option<String>,
}

impl Settings {
    /// Resolves the settings: reads the scenario file, checks every value.
    pub fn plan(&self) -> Result<AssessPlan> {
        let base = match &self.scenario {
            Some(p) => Scenario::from_toml_file(p)?,
            None => Scenario::default(),
        };
        let given = Scenario {
            set: self.set.clone(),
            tire_contact: self.tire_contact.clone(),
            tire_envelope: self.tire_envelope.clone(),
            footprint_length_m: self.footprint_length,
            roadway_stiffness_n_m: self.roadway_stiffness,
            roadway_damping_n_s_m: self.roadway_damping,
            dt_s: self.dt,
            weighting: self.weighting.clone(),
            averaging: self.averaging.clone(),
            tau_s: self.tau,
            ..Scenario::default()
        };
        let mut sc = base.merged(&given);
        if sc.tire_envelope.is_none() {
            sc.tire_envelope = Some("footprint".into());
        }
        let template = sc.resolve()?;
        if template.preset().is_none() {
            return Err(Error::invalid(
                "vehicle_file",
                "assess drives the presets of `vehicles`; a described vehicle is assessed through a fleet (`fleet` with [[vehicles]] vehicle_file)",
            ));
        }
        let default_side = match &self.bridge {
            Some(s) => Side::parse("bridge", s)?,
            None => Side::Before,
        };
        Ok(AssessPlan {
            template,
            criteria_file: sc.criteria.clone(),
            options: self.options()?,
            default_side,
            criteria_given: CriteriaSettings {
                mtvv_limit_m_s2: self.mtvv_limit,
                mtvv_limit_curve: self.mtvv_limit_curve.clone(),
                max_tire_force_n: self.max_tire_force_n,
                max_dynamic_load_factor: self.max_dynamic_load_factor,
                no_lift_off: self.no_lift_off.filter(|b| *b),
            },
            left: self.left.clone(),
            right: self.right.clone(),
        })
    }

    /// The assessment's own options (everything but the vehicle template).
    fn options(&self) -> Result<Options> {
        let mut o = Options::default();
        if let Some(s) = &self.speeds_kmh {
            if self.speeds.is_some() {
                return Err(Error::invalid(
                    "speeds_kmh",
                    "give either `speeds` or `speeds_kmh`, not both",
                ));
            }
            o.speeds_m_s = parse_axis_with_units("speeds_kmh", s, Kind::Speed, 1.0 / 3.6)?;
        } else if let Some(s) = &self.speeds {
            o.speeds_m_s = parse_axis_with_units("speeds", s, Kind::Speed, 1.0)?;
        }
        if let Some(s) = &self.vehicles {
            o.vehicles = s
                .split(',')
                .map(|v| VehicleKind::parse("vehicles", v.trim()))
                .collect::<Result<Vec<_>>>()?;
        }
        o.directions = match self.direction.as_deref().unwrap_or("both") {
            "both" => vec![Direction::Down, Direction::Up],
            d => vec![Direction::parse("direction", d)?],
        };
        if let Some(s) = &self.shape {
            o.shape = Shape::parse("shape", s)?;
        }
        if let Some(r) = self.settlement_rate {
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::invalid(
                    "settlement_rate",
                    format!("{r} m/year must be positive"),
                ));
            }
            o.settlement_rate_m_yr = Some(r);
        }
        if let Some(w) = self.window {
            o.window_m = positive("window", w)?;
        }
        if let Some(s) = &self.slab_length_range {
            o.slab_length_range_m = slab_length_range(s)?;
        }
        if let Some(b) = self.base_length {
            o.base_length_m = positive("base_length", b)?;
        }
        o.alr_threshold_m_km = self.alr.map(|a| positive("alr", a)).transpose()?;
        for (key, given, field) in [
            ("straightedge", self.straightedge, &mut o.straightedge_m),
            (
                "straightedge_limit",
                self.straightedge_limit,
                &mut o.straightedge_limit_m,
            ),
            (
                "moving_average",
                self.moving_average,
                &mut o.moving_average_m,
            ),
            (
                "moving_average_limit",
                self.moving_average_limit,
                &mut o.moving_average_limit_m,
            ),
        ] {
            if let Some(v) = given {
                *field = positive(key, v)?;
            }
        }
        if let Some(r) = &self.rules {
            o.rules = super::rules::parse_rules("rules", r)?;
        }
        if let Some(l) = &self.rule_limit {
            super::rules::apply_limits("rule_limit", l, &mut o.rules)?;
        }
        o.track = self.track.clone();
        o.read = ReadOptions {
            resample_m: self.resample,
            columns: self.columns.as_deref().map(crate::measured::split_columns),
        };
        Ok(o)
    }
}

/// Parses a joint `STATION[:before|after]` (a station in m, with a unit,
/// or `12+34.50`); without a side, `default`. `key` names the input.
pub fn parse_joint(key: &str, s: &str, default: Side) -> Result<super::JointSpec> {
    let (st, side) = match s.rsplit_once(':') {
        Some((a, b)) => (a, Side::parse(key, b)?),
        None => (s, default),
    };
    Ok(super::JointSpec {
        station_m: units::parse_station(key, st)?,
        bridge: side,
    })
}

/// Parses `MIN:MAX` (lengths, m or with units) with 0 < MIN < MAX.
fn slab_length_range(s: &str) -> Result<(f64, f64)> {
    const KEY: &str = "slab_length_range";
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| Error::invalid(KEY, "expected MIN:MAX, e.g. 2:30"))?;
    let (lo, hi) = (
        units::parse(KEY, a, Kind::Length)?,
        units::parse(KEY, b, Kind::Length)?,
    );
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(Error::invalid(
            KEY,
            format!("{lo}:{hi} m: give 0 < MIN < MAX, e.g. 2:30"),
        ));
    }
    Ok((lo, hi))
}

impl AssessPlan {
    /// The criteria: the scenario file's, overridden by those given.
    pub fn criteria(&self) -> Result<Criteria> {
        Criteria::from_settings(&self.criteria_file.clone().merged(&self.criteria_given))
    }

    /// The resolved inputs for JSON: the vehicle, contact, timing and
    /// comfort of the template (not its idealised approach, speed or
    /// direction, which the assessment replaces) and the assessment's own
    /// settings.
    pub fn inputs_json(&self) -> serde_json::Value {
        let mut v = self.template.inputs_json();
        if let Some(o) = v.as_object_mut() {
            for k in [
                "approach",
                "step_m",
                "slab_slope",
                "slab_length_m",
                "settlement_m",
                "speed_m_s",
                "direction",
                "joint_m",
                "track",
                "deck_slope",
                "roughness_class",
                "roughness_gd_m3",
                "seed",
                "profile",
            ] {
                o.remove(k);
            }
            let a = &self.options;
            o.insert("speeds_m_s".into(), serde_json::json!(a.speeds_m_s));
            o.insert(
                "vehicles".into(),
                serde_json::json!(a.vehicles.iter().map(|v| v.name()).collect::<Vec<_>>()),
            );
            o.insert(
                "directions".into(),
                serde_json::json!(a.directions.iter().map(|d| d.name()).collect::<Vec<_>>()),
            );
            o.insert("shape".into(), a.shape.name().into());
            o.insert("window_m".into(), a.window_m.into());
            o.insert(
                "slab_length_range_m".into(),
                serde_json::json!(a.slab_length_range_m),
            );
            o.insert(
                "settlement_rate_m_yr".into(),
                serde_json::json!(a.settlement_rate_m_yr),
            );
            o.insert("track".into(), serde_json::json!(a.track));
        }
        v
    }
}
