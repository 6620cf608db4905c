//! Scenarios: every input of a run as optional settings (from a TOML file or
//! the command line, the latter overriding), resolved with defaults into a
//! [`Case`] that builds the solver's [`Model`] and [`Drive`].
//!
//! The TOML keys are the command-line flags with `_` for `-` and the unit
//! appended where the flag has one; `[set]` holds vehicle parameters by the
//! paper's symbols. See `examples/scenario.toml`.

mod case;
mod resolve;

pub use case::{Approach, Case, PLAUSIBLE_SLOPE, PLAUSIBLE_SPEED_M_S, PLAUSIBLE_STEP_M, Warning};

use crate::error::{Error, Result, nearest};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

macro_rules! merge_fields {
    ($base:ident, $over:ident; $($f:ident),*) => {
        $( if $over.$f.is_some() { $base.$f = $over.$f.clone(); } )*
    };
}

/// Every setting of a run, each optional (unset = default or lower layer).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `five-dof`, `half-car`, `three-dof` or `quarter-car`.
    pub vehicle: Option<String>,
    /// A vehicle description file (docs/model.md §1.2), instead of a preset.
    pub vehicle_file: Option<PathBuf>,
    /// Vehicle parameters by paper symbol (`J`, `k3`, …).
    #[serde(default, deserialize_with = "crate::units::de::params")]
    pub set: BTreeMap<String, f64>,
    /// `step` (Case I) or `slab` (Case II).
    pub approach: Option<String>,
    /// Step height u, m.
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub step_m: Option<f64>,
    /// Approach slab slope θ (Δi), m/m.
    #[serde(default, deserialize_with = "crate::units::de::slope")]
    pub slab_slope: Option<f64>,
    /// Approach slab length L', m.
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub slab_length_m: Option<f64>,
    /// Bridge deck slope θ1, m/m.
    #[serde(default, deserialize_with = "crate::units::de::slope")]
    pub deck_slope: Option<f64>,
    /// Surveyed profile CSV (`x_m,z_m`) or a measured profile (.erd, or a
    /// CSV of stations and tracks); replaces the approach.
    pub profile: Option<PathBuf>,
    /// Track of a measured profile: a name, `left`, `right` or `mean`.
    pub track: Option<String>,
    /// The track of a measured profile that is the left wheel path.
    pub left_track: Option<String>,
    /// The track of a measured profile that is the right wheel path.
    pub right_track: Option<String>,
    /// Resample a measured profile linearly to this interval, m, before
    /// anything else (unevenly spaced files).
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub resample_m: Option<f64>,
    /// The columns of a header-less CSV or text profile, `"station_m,left_mm"`.
    pub columns: Option<String>,
    /// Station of the bridge joint on a measured profile (x = 0), m.
    #[serde(default, deserialize_with = "crate::units::de::station")]
    pub joint_m: Option<f64>,
    /// First station of a measured profile to drive, m.
    #[serde(default, deserialize_with = "crate::units::de::station")]
    pub from_m: Option<f64>,
    /// Last station of a measured profile to drive, m.
    #[serde(default, deserialize_with = "crate::units::de::station")]
    pub to_m: Option<f64>,
    /// Background roughness on the step or slab: an ISO 8608 class A–H.
    pub roughness: Option<String>,
    /// Background roughness as Gd(n0), m³ (w = 2), instead of a class.
    #[serde(default, deserialize_with = "crate::units::de::number")]
    pub roughness_gd_m3: Option<f64>,
    /// Seed of the background roughness.
    pub seed: Option<u64>,
    /// Approach roadway stiffness k, N/m.
    #[serde(default, deserialize_with = "crate::units::de::stiffness")]
    pub roadway_stiffness_n_m: Option<f64>,
    /// Approach roadway damping c, N·s/m.
    #[serde(default, deserialize_with = "crate::units::de::damping")]
    pub roadway_damping_n_s_m: Option<f64>,
    /// `switched` or `series`.
    pub compliance: Option<String>,
    /// `include` or `neglect`.
    pub step_impulse: Option<String>,
    /// `unilateral` (default) or `linear`.
    pub tire_contact: Option<String>,
    /// `point` (default), `footprint` or `rolling-circle`.
    pub tire_envelope: Option<String>,
    /// Footprint length for `footprint`, m.
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub footprint_length_m: Option<f64>,
    /// Wheel radius for `rolling-circle`, m.
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub tire_radius_m: Option<f64>,
    /// Speed, m/s.
    #[serde(default, deserialize_with = "crate::units::de::speed")]
    pub speed_m_s: Option<f64>,
    /// Speed, km/h (alternative to `speed_m_s`).
    #[serde(default, deserialize_with = "crate::units::de::number")]
    pub speed_kmh: Option<f64>,
    /// `down` (off the bridge) or `up`.
    pub direction: Option<String>,
    /// Front wheel distance before the first breakpoint at t = 0, m.
    #[serde(default, deserialize_with = "crate::units::de::length")]
    pub lead_in_m: Option<f64>,
    /// Record length, s.
    #[serde(default, deserialize_with = "crate::units::de::time")]
    pub duration_s: Option<f64>,
    /// Sampling interval, s.
    #[serde(default, deserialize_with = "crate::units::de::time")]
    pub dt_s: Option<f64>,
    /// `Wk`, `Wd`, `Wf`, `Wc`, `We`, `Wj`, `Wb` or `none`.
    pub weighting: Option<String>,
    /// `linear` or `exponential`.
    pub averaging: Option<String>,
    /// Running-RMS integration time, s.
    #[serde(default, deserialize_with = "crate::units::de::time")]
    pub tau_s: Option<f64>,
    /// The `[criteria]` table: the allowable search's criteria.
    #[serde(default)]
    pub criteria: CriteriaSettings,
}

/// The criteria of an allowable search as settings (the `[criteria]` table
/// of a scenario file, or flags), each optional; resolved by
/// `design::Criteria::from_settings` (docs/model.md §5).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CriteriaSettings {
    /// MTVV limit, m/s².
    #[serde(default, deserialize_with = "crate::units::de::acceleration")]
    pub mtvv_limit_m_s2: Option<f64>,
    /// Frequency-dependent MTVV limit `"f1:a1,f2:a2,…"` (Hz:m/s²).
    pub mtvv_limit_curve: Option<String>,
    /// Limit on F_max, N.
    #[serde(default, deserialize_with = "crate::units::de::force")]
    pub max_tire_force_n: Option<f64>,
    /// Limit on F_max/P_static.
    #[serde(default, deserialize_with = "crate::units::de::number")]
    pub max_dynamic_load_factor: Option<f64>,
    /// Require that no wheel lifts off.
    pub no_lift_off: Option<bool>,
}

impl CriteriaSettings {
    /// `self` with every setting of `over` that is set replacing it; an MTVV
    /// limit and a limit curve replace each other.
    pub fn merged(mut self, over: &CriteriaSettings) -> CriteriaSettings {
        if over.mtvv_limit_m_s2.is_some() {
            self.mtvv_limit_curve = None;
        }
        if over.mtvv_limit_curve.is_some() {
            self.mtvv_limit_m_s2 = None;
        }
        merge_fields!(self, over; mtvv_limit_m_s2, mtvv_limit_curve, max_tire_force_n,
            max_dynamic_load_factor, no_lift_off);
        self
    }

    /// Whether any criterion is set.
    pub fn any(&self) -> bool {
        *self != CriteriaSettings::default()
    }
}

/// The TOML keys a scenario accepts.
pub const SCENARIO_KEYS: [&str; 38] = [
    "criteria",
    "vehicle",
    "vehicle_file",
    "set",
    "approach",
    "step_m",
    "slab_slope",
    "slab_length_m",
    "deck_slope",
    "profile",
    "track",
    "left_track",
    "right_track",
    "resample_m",
    "columns",
    "joint_m",
    "from_m",
    "to_m",
    "roughness",
    "roughness_gd_m3",
    "seed",
    "roadway_stiffness_n_m",
    "roadway_damping_n_s_m",
    "compliance",
    "step_impulse",
    "tire_contact",
    "tire_envelope",
    "footprint_length_m",
    "tire_radius_m",
    "speed_m_s",
    "speed_kmh",
    "direction",
    "lead_in_m",
    "duration_s",
    "dt_s",
    "weighting",
    "averaging",
    "tau_s",
];

impl Scenario {
    /// The scenario's key values left to bridgebump's defaults, by name
    /// (`vehicle`, `speed`, `direction`, `approach`, `step`, `slab slope`,
    /// `slab length`): what the verdict box says was not given. The
    /// approach's values count only for the approach driven; a profile
    /// has none.
    pub fn defaulted(&self) -> Vec<&'static str> {
        let mut d = Vec::new();
        if self.vehicle.is_none() && self.vehicle_file.is_none() {
            d.push("vehicle");
        }
        if self.speed_m_s.is_none() && self.speed_kmh.is_none() {
            d.push("speed");
        }
        if self.direction.is_none() {
            d.push("direction");
        }
        if self.profile.is_none() {
            if self.approach.is_none() {
                d.push("approach");
            }
            if self.approach.as_deref() == Some("slab") {
                if self.slab_slope.is_none() {
                    d.push("slab slope");
                }
                if self.slab_length_m.is_none() {
                    d.push("slab length");
                }
            } else if self.step_m.is_none() {
                d.push("step");
            }
        }
        d
    }

    /// Reads a TOML scenario; unknown keys are refused with the nearest valid one.
    pub fn from_toml_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
        Scenario::from_toml_str(&text).map_err(|e| e.in_file(path))
    }

    /// Parses TOML text (see [`Scenario::from_toml_file`]).
    pub fn from_toml_str(text: &str) -> Result<Scenario> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            Error::invalid("toml", e.message().to_string() + &span_hint(text, e.span()))
        })?;
        let keys: Vec<&str> = SCENARIO_KEYS.to_vec();
        for k in table.keys() {
            if !keys.contains(&k.as_str()) {
                let hint = nearest(k, &keys)
                    .map(|n| format!(" (did you mean '{n}'?)"))
                    .unwrap_or_default();
                return Err(Error::invalid(k.clone(), format!("unknown key{hint}")));
            }
        }
        let sc: Scenario = toml::from_str(text).map_err(|e| {
            Error::invalid("toml", e.message().to_string() + &span_hint(text, e.span()))
        })?;
        Ok(sc)
    }

    /// `self` with every setting of `over` that is set replacing it.
    pub fn merged(mut self, over: &Scenario) -> Scenario {
        // A vehicle given above replaces one given below, preset or file.
        if over.vehicle.is_some() || over.vehicle_file.is_some() {
            self.vehicle = None;
            self.vehicle_file = None;
        }
        merge_fields!(self, over; vehicle, vehicle_file, approach, step_m, slab_slope, slab_length_m,
            deck_slope, profile, track, left_track, right_track, resample_m, columns, joint_m, from_m, to_m, roughness, roughness_gd_m3, seed,
            roadway_stiffness_n_m, roadway_damping_n_s_m, compliance,
            step_impulse, tire_contact, tire_envelope, footprint_length_m, tire_radius_m,
            speed_m_s, speed_kmh, direction, lead_in_m, duration_s, dt_s,
            weighting, averaging, tau_s);
        if over.speed_m_s.is_some() {
            self.speed_kmh = None;
        }
        if over.speed_kmh.is_some() {
            self.speed_m_s = None;
        }
        for (k, v) in &over.set {
            self.set.insert(k.clone(), *v);
        }
        self.criteria = self.criteria.clone().merged(&over.criteria);
        self
    }
}

fn span_hint(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    span.map(|s| {
        let start = s.start.min(text.len());
        let line = text[..start].matches('\n').count() + 1;
        // The key of that line, when it has one (`key = value`).
        let line_text = text.lines().nth(line - 1).unwrap_or("");
        match line_text.split_once('=') {
            Some((k, _)) if !k.trim().is_empty() => {
                format!(" (key '{}', line {line})", k.trim())
            }
            _ => format!(" (line {line})"),
        }
    })
    .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::VehicleKind;

    #[test]
    fn unknown_key_suggests() {
        let e = Scenario::from_toml_str("sped_m_s = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("sped_m_s") && e.contains("speed_m_s"), "{e}");
    }

    #[test]
    fn file_then_flags() {
        let file =
            Scenario::from_toml_str("speed_kmh = 72\nvehicle = \"three-dof\"\n[set]\nJ = 10\n")
                .unwrap();
        let flags = Scenario {
            speed_m_s: Some(15.0),
            ..Default::default()
        };
        let c = file.merged(&flags).resolve().unwrap();
        assert_eq!(c.speed_m_s, 15.0);
        assert_eq!(c.preset(), Some(VehicleKind::ThreeDof));
        assert_eq!(c.preset_params().j, 10.0);
        let c = Scenario::from_toml_str("speed_kmh = 72\n")
            .unwrap()
            .resolve()
            .unwrap();
        assert!((c.speed_m_s - 20.0).abs() < 1e-12);
    }

    #[test]
    fn bad_values_name_their_flag() {
        let bad = |s: Scenario, flag: &str| {
            let e = s.resolve().unwrap_err().to_string();
            assert!(e.contains(flag), "{e} should name {flag}");
        };
        bad(
            Scenario {
                speed_m_s: Some(-1.0),
                ..Default::default()
            },
            "speed_m_s",
        );
        bad(
            Scenario {
                dt_s: Some(0.0),
                ..Default::default()
            },
            "dt_s",
        );
        bad(
            Scenario {
                duration_s: Some(f64::NAN),
                ..Default::default()
            },
            "duration_s",
        );
        bad(
            Scenario {
                step_m: Some(f64::INFINITY),
                ..Default::default()
            },
            "step_m",
        );
        bad(
            Scenario {
                roadway_damping_n_s_m: Some(-3.0),
                roadway_stiffness_n_m: Some(1e6),
                ..Default::default()
            },
            "roadway_damping_n_s_m",
        );
        let mut set = BTreeMap::new();
        set.insert("k3".to_string(), 0.0);
        bad(
            Scenario {
                set,
                ..Default::default()
            },
            "k3",
        );
    }
}
