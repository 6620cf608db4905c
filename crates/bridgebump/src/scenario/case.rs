//! A resolved run (docs/model.md §2–§4): every input with its value, the
//! model and drive it builds, its plausibility warnings and its inputs as
//! JSON.

use crate::error::{Error, Result};
use crate::profile::{Direction, Envelope, Profile};
use crate::ride::ComfortOptions;
use crate::solver::{Drive, Model, Roadway, StepImpulse, TireContact};
use crate::vehicle::{Multibody, Vehicle, VehicleKind, VehicleParams};
use serde::Serialize;
use std::path::PathBuf;

/// The approach road of a case.
#[derive(Debug, Clone, PartialEq)]
pub enum Approach {
    /// Case I: a step of `step_m` at the joint.
    Step {
        /// Step height u, m.
        step_m: f64,
    },
    /// Case II: an approach slab.
    Slab {
        /// Slab slope θ.
        slope: f64,
        /// Slab length L', m.
        length_m: f64,
    },
    /// A surveyed profile read from a CSV file.
    Profile(PathBuf, Profile),
}

/// A fully resolved run: every input with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The vehicle: one of the paper truck's models with its parameters,
    /// or a description (docs/model.md §1).
    pub vehicle: Vehicle,
    /// Approach road.
    pub approach: Approach,
    /// The track driven, for a measured profile.
    pub measured_track: Option<String>,
    /// What reading a measured profile did to its samples (rounded
    /// stations, resampling).
    pub profile_reading: Option<crate::measured::Provenance>,
    /// The station of the joint on a measured profile, m.
    pub joint_m: Option<f64>,
    /// Background roughness on the idealised approach, and its seed.
    pub background: Option<(crate::roughness::synth::Roughness, u64)>,
    /// Bridge deck slope θ1.
    pub deck_slope: f64,
    /// Approach roadway.
    pub roadway: Roadway,
    /// Step impulse handling.
    pub step_impulse: StepImpulse,
    /// Whether a wheel may leave the road.
    pub tire_contact: TireContact,
    /// The road the tires follow.
    pub tire_envelope: Envelope,
    /// Footprint length, m (used by the `footprint` envelope).
    pub footprint_length_m: f64,
    /// Wheel radius, m (used by the `rolling-circle` envelope).
    pub tire_radius_m: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Direction of travel.
    pub direction: Direction,
    /// Lead-in, m.
    pub lead_in_m: f64,
    /// Record length, s (`None`: default).
    pub duration_s: Option<f64>,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// Comfort evaluation settings.
    pub comfort: ComfortOptions,
}

/// A plausibility warning: the input is valid but unusual (docs/model.md
/// §2); printed as one line on stderr and listed in JSON outputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// A stable code: `speed_high`, `step_high`, `slope_high`,
    /// `dt_coarse_weighting` or `dt_coarse_mode`.
    pub code: &'static str,
    /// What is unusual and what to do about it.
    pub message: String,
}

/// Speeds above this are flagged, m/s (216 km/h).
pub const PLAUSIBLE_SPEED_M_S: f64 = 60.0;
/// Steps above this are flagged, m.
pub const PLAUSIBLE_STEP_M: f64 = 0.3;
/// Slopes above this are flagged.
pub const PLAUSIBLE_SLOPE: f64 = 0.1;

impl Case {
    /// Plausibility warnings of the resolved inputs: a speed above 60 m/s, a
    /// step above 0.3 m, a slope above 0.1, a `dt` coarser than a tenth of the
    /// period of the weighting's upper band limit, or than a tenth of the
    /// period of the vehicle's fastest oscillating mode.
    pub fn warnings(&self) -> Vec<Warning> {
        let mut w = Vec::new();
        if self.speed_m_s > PLAUSIBLE_SPEED_M_S {
            w.push(Warning {
                code: "speed_high",
                message: format!(
                    "the speed {} m/s is {:.0} km/h ({:.0} mph), above any road vehicle's: a plain `speed_m_s` is m/s (write e.g. `speed_m_s` 120km/h or `speed_kmh` 120)",
                    self.speed_m_s,
                    self.speed_m_s * 3.6,
                    self.speed_m_s / 0.44704
                ),
            });
        }
        if let Approach::Step { step_m } = self.approach
            && step_m.abs() > PLAUSIBLE_STEP_M
        {
            w.push(Warning {
                code: "step_high",
                message: format!(
                    "`step_m` {step_m} m is {:.0} mm; steps are in m (write e.g. `step_m` 10mm)",
                    step_m * 1e3
                ),
            });
        }
        let slab = match self.approach {
            Approach::Slab { slope, .. } => slope,
            _ => 0.0,
        };
        for (key, v) in [("slab_slope", slab), ("deck_slope", self.deck_slope)] {
            if v.abs() > PLAUSIBLE_SLOPE {
                w.push(Warning {
                    code: "slope_high",
                    message: format!(
                        "`{key}` {v} is steeper than 1 in 10; slopes are ratios (write e.g. 1/200 or 0.5%)"
                    ),
                });
            }
        }
        if let Some(wt) = self.comfort.weighting {
            let f2 = wt.params().f2;
            if self.dt_s > 0.1 / f2 * (1.0 + 1e-9) {
                w.push(Warning {
                    code: "dt_coarse_weighting",
                    message: format!(
                        "`dt_s` {} s is coarser than a tenth of the period of {}'s upper band limit ({f2} Hz): \
                         the running RMS is summed from samples; use `dt_s` {} or finer",
                        self.dt_s,
                        wt.name(),
                        0.1 / f2
                    ),
                });
            }
        }
        if let Ok(modes) = crate::modes::of_multibody(&self.multibody()) {
            let fastest = modes
                .iter()
                .filter(|m| !m.overdamped)
                .map(|m| m.damped_frequency_hz)
                .fold(0.0, f64::max);
            if fastest > 0.0 && self.dt_s > 0.1 / fastest * (1.0 + 1e-9) {
                w.push(Warning {
                    code: "dt_coarse_mode",
                    message: format!(
                        "`dt_s` {} s samples the vehicle's fastest mode ({fastest:.1} Hz) fewer than 10 times a period: \
                         peaks between samples may be missed; use `dt_s` {:.1e} or finer",
                        self.dt_s,
                        0.1 / fastest
                    ),
                });
            }
        }
        w
    }

    /// The inputs whose magnitude is extreme (above 1e100, or a positive
    /// quantity below 1e-100), by setting key: named when a result overflows.
    pub fn extreme_inputs(&self) -> Vec<String> {
        let big = |v: f64| v.abs() > 1e100;
        let tiny = |v: f64| v != 0.0 && v.abs() < 1e-100;
        let mut out = Vec::new();
        for (name, v, _) in self.vehicle_params() {
            if big(v) || tiny(v) {
                out.push(format!("`set.{name}`={v:e}"));
            }
        }
        let mut profile_note = None;
        let mut settings: Vec<String> = Vec::new();
        let mut note = |key: &str, v: f64| {
            if big(v) || tiny(v) {
                settings.push(format!("`{key}` {v:e}"));
            }
        };
        match &self.approach {
            Approach::Step { step_m } => note("step_m", *step_m),
            Approach::Slab { slope, length_m } => {
                note("slab_slope", *slope);
                note("slab_length_m", *length_m);
            }
            Approach::Profile(path, p) => {
                if p.breaks
                    .iter()
                    .any(|b| big(b.z_before_m) || big(b.z_after_m) || big(b.x_m))
                {
                    profile_note = Some(format!(
                        "`profile` {} (a height or station above 1e100)",
                        path.display()
                    ));
                }
            }
        }
        note("deck_slope", self.deck_slope);
        note("speed_m_s", self.speed_m_s);
        note("dt_s", self.dt_s);
        if let Some(k) = self.roadway.stiffness_n_m {
            note("roadway_stiffness_n_m", k);
        }
        if let Some(c) = self.roadway.damping_n_s_m {
            note("roadway_damping_n_s_m", c);
        }
        out.extend(settings);
        out.extend(profile_note);
        out
    }

    /// The approach's profile without background roughness.
    fn idealised_profile(&self) -> Profile {
        match &self.approach {
            Approach::Step { step_m } => Profile::step(*step_m, self.deck_slope),
            Approach::Slab { slope, length_m } => Profile::slab(*slope, *length_m, self.deck_slope),
            Approach::Profile(_, p) => p.clone(),
        }
    }

    /// The road profile in road coordinates (with the background roughness).
    pub fn profile(&self) -> Profile {
        let p = self.idealised_profile();
        match &self.background {
            Some((r, seed)) => self.with_background(p, r, *seed),
            None => p,
        }
    }

    /// Background roughness spacing, m (7 samples on the shortest wavelength
    /// of the ISO 8608 band, 1/2.83 m).
    pub const BACKGROUND_DX_M: f64 = 0.05;

    /// The first station and the number of samples of the background
    /// roughness under `p`: every [`Case::BACKGROUND_DX_M`] over the stretch
    /// the wheels travel.
    fn background_stretch(&self, p: &Profile) -> (f64, usize) {
        let first = p.breaks.first().map_or(0.0, |b| b.x_m);
        let last = p.breaks.last().map_or(0.0, |b| b.x_m);
        let l = self.wheelbase_m();
        let dur = self
            .duration_s
            .unwrap_or((last - first + self.lead_in_m + l) / self.speed_m_s + 5.0);
        let reach = self.lead_in_m + l + self.speed_m_s * dur + 1.0;
        let (x0, x1) = match self.direction {
            Direction::Down => (first - self.lead_in_m - 1.0, first + reach),
            Direction::Up => (last - reach, last + self.lead_in_m + 1.0),
        };
        (x0, ((x1 - x0) / Case::BACKGROUND_DX_M).ceil() as usize + 1)
    }

    /// Refuses a background roughness longer than the synthesis makes.
    pub(super) fn check_background(&self) -> Result<()> {
        if self.background.is_some() {
            let (_, n) = self.background_stretch(&self.idealised_profile());
            if n > crate::roughness::synth::MAX_SAMPLES {
                return Err(Error::invalid(
                    "roughness",
                    format!(
                        "the wheels travel {:.0} km: too long for background roughness (at most {} km); shorten `duration_s`",
                        n as f64 * Case::BACKGROUND_DX_M / 1e3,
                        crate::roughness::synth::MAX_SAMPLES as f64 * Case::BACKGROUND_DX_M / 1e3
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `p` plus a random profile of `r` from `seed` (see
    /// [`Case::background_stretch`]; its length is checked when the case is
    /// resolved).
    fn with_background(
        &self,
        p: Profile,
        r: &crate::roughness::synth::Roughness,
        seed: u64,
    ) -> Profile {
        let (x0, n) = self.background_stretch(&p);
        let dx = Case::BACKGROUND_DX_M;
        match crate::roughness::synth::synthesize(r, n, dx, seed) {
            Ok(z) => p.plus_samples(x0, dx, &z),
            // Only a stretch past the checked length fails: a case changed
            // after resolving (a sweep's speed) to a run of over 5000 km.
            Err(_) => p,
        }
    }

    /// A measured profile's road is kept to the breakpoints where it bends by
    /// more than this, m (10 µm: below a profiler's height resolution, e.g.
    /// 0.001 in = 25 µm in ERD files).
    pub const MEASURED_ROAD_TOLERANCE_M: f64 = 1e-5;

    /// The road the tires follow: the profile through the tire envelope; on
    /// a measured profile, simplified to [`Case::MEASURED_ROAD_TOLERANCE_M`]
    /// (docs/model.md §7.3).
    pub fn tire_road(&self) -> Profile {
        let profile = self.profile();
        if self.measured_track.is_some() {
            let road = self.tire_envelope.apply_to_measured(&profile);
            crate::profile::envelope::simplified(&road, Case::MEASURED_ROAD_TOLERANCE_M)
        } else {
            self.tire_envelope.apply(&profile)
        }
    }

    /// An evaluator for this case (MSDV included when `msdv`); a result that
    /// overflows names the extreme inputs.
    pub fn evaluator(&self, msdv: bool) -> Result<crate::ride::Evaluator> {
        let mut ev = crate::ride::Evaluator::build(
            self.multibody(),
            self.roadway,
            self.dt_s,
            ComfortOptions {
                msdv,
                ..self.comfort
            },
        )?;
        ev.suspects = self.extreme_inputs();
        Ok(ev)
    }

    /// The vehicle's multibody model (docs/model.md §1): the description,
    /// or the preset built from its parameters.
    pub fn multibody(&self) -> Multibody {
        self.vehicle.multibody()
    }

    /// The paper truck's model driven, `None` for a described vehicle.
    pub fn preset(&self) -> Option<VehicleKind> {
        match &self.vehicle {
            Vehicle::Preset { kind, .. } => Some(*kind),
            Vehicle::Described(_) => None,
        }
    }

    /// The paper truck's parameters of the case: the preset's, or the
    /// paper's own (Table 1) beside a described vehicle. A fleet's preset
    /// classes start from them.
    pub fn preset_params(&self) -> VehicleParams {
        match &self.vehicle {
            Vehicle::Preset { params, .. } => *params,
            Vehicle::Described(_) => VehicleParams::paper_truck(),
        }
    }

    /// The vehicle's name as reports print it (`five-dof`, `golden-car`, a
    /// description's `name`).
    pub fn vehicle_name(&self) -> &str {
        self.vehicle.name()
    }

    /// The tires' names, front to rear (`front`, `rear` for the presets), as
    /// the history columns and reports name them.
    pub fn tire_names(&self) -> Vec<String> {
        self.multibody().tires.into_iter().map(|t| t.name).collect()
    }

    /// The vehicle's parameters by symbol, with value (SI) and unit: the
    /// paper's 18, or a description's (`sprung.mass_kg`, …).
    pub fn vehicle_params(&self) -> Vec<(String, f64, &'static str)> {
        match &self.vehicle {
            Vehicle::Described(d) => d
                .symbols()
                .into_iter()
                .map(|(s, u)| {
                    let v = d.get(&s).unwrap_or(f64::NAN);
                    (s, v, u)
                })
                .collect(),
            Vehicle::Preset { params, .. } => crate::vehicle::PARAM_NAMES
                .iter()
                .map(|(n, u)| (n.to_string(), params.get(n).unwrap_or(f64::NAN), *u))
                .collect(),
        }
    }

    /// The vehicle's length between its tires for the background
    /// roughness stretch, m: a description's front-to-rear tire distance,
    /// the paper's L = b + d for the presets (the reduced ones too, so that
    /// their roughness is the five-dof truck's).
    pub fn wheelbase_m(&self) -> f64 {
        match &self.vehicle {
            Vehicle::Described(d) => d.wheelbase_m(),
            Vehicle::Preset { params, .. } => params.wheelbase_m(),
        }
    }

    /// The vehicle prepared for the solver.
    pub fn model(&self) -> Result<Model> {
        Model::new(self.multibody(), self.roadway, self.dt_s)
    }

    /// Where the front wheel is at `t_s` on `drive` (this case's drive),
    /// m: a measured profile's own station (x plus the joint's station), x
    /// from the joint on an idealised road (docs/model.md §2, §8.1).
    pub fn front_station_m(&self, drive: &Drive, t_s: f64) -> f64 {
        let first = drive.travel.breaks_s_m.first().copied().unwrap_or(0.0);
        let s = first - drive.lead_in_m + drive.speed_m_s * t_s;
        let x = match self.direction {
            Direction::Down => s,
            Direction::Up => -s,
        };
        x + self.joint_m.unwrap_or(0.0)
    }

    /// The crossing in words, lengths in `u`'s units: "five-dof at 33.33
    /// m/s (120.0 km/h), driving down over a 10.0 mm step".
    pub fn crossing_words(&self, u: crate::units::System) -> String {
        let what = match &self.approach {
            Approach::Step { step_m } => format!("a {} step", u.small_length(*step_m)),
            Approach::Slab { slope, length_m } => format!(
                "a {} approach slab at slope {slope} (settlement {})",
                u.length(*length_m, 1),
                u.small_length(slope * length_m)
            ),
            Approach::Profile(p, _) => format!("the profile {}", p.display()),
        };
        format!(
            "{} at {}, driving {} over {what}",
            self.vehicle_name(),
            u.speed(self.speed_m_s),
            self.direction.name()
        )
    }

    /// How the vehicle drives over the approach.
    pub fn drive(&self) -> Drive {
        Drive {
            travel: self.tire_road().travel(self.direction),
            speed_m_s: self.speed_m_s,
            lead_in_m: self.lead_in_m,
            duration_s: self.duration_s,
            step_impulse: self.step_impulse,
            tire_contact: self.tire_contact,
        }
    }

    /// The resolved inputs as JSON (for `--json` outputs).
    pub fn inputs_json(&self) -> serde_json::Value {
        let mut params = serde_json::Map::new();
        for (name, v, _) in self.vehicle_params() {
            params.insert(name, v.into());
        }
        let (approach, extra) = match &self.approach {
            Approach::Step { step_m } => ("step", serde_json::json!({ "step_m": step_m })),
            Approach::Slab { slope, length_m } => (
                "slab",
                serde_json::json!({ "slab_slope": slope, "slab_length_m": length_m,
                    "settlement_m": slope * length_m }),
            ),
            Approach::Profile(p, _) => (
                "profile",
                serde_json::json!({ "profile": p.display().to_string() }),
            ),
        };
        let mut v = serde_json::json!({
            "vehicle": self.vehicle_name(),
            "vehicle_source": match &self.vehicle {
                Vehicle::Described(d) => d.source.clone(),
                Vehicle::Preset { .. } => None,
            },
            "params": params,
            "approach": approach,
            "deck_slope": self.deck_slope,
            "roadway_stiffness_n_m": self.roadway.stiffness_n_m,
            "roadway_damping_n_s_m": self.roadway.damping_n_s_m,
            "compliance": self.roadway.compliance.name(),
            "step_impulse": self.step_impulse.name(),
            "tire_contact": self.tire_contact.name(),
            "track": self.measured_track,
            "joint_m": self.joint_m,
            "roughness_gd_m3": self.background.map(|(r, _)| r.gd_n0_m3),
            "roughness_class": self.background.map(|(r, _)| crate::roughness::spectrum::class_of(r.gd_n0_m3)),
            "seed": self.background.map(|(_, s)| s),
            "tire_envelope": self.tire_envelope.name(),
            "footprint_length_m": self.footprint_length_m,
            "tire_radius_m": self.tire_radius_m,
            "speed_m_s": self.speed_m_s,
            "direction": self.direction.name(),
            "lead_in_m": self.lead_in_m,
            "dt_s": self.dt_s,
            "weighting": self.comfort.weighting.map_or("none", |w| w.name()),
            "averaging": self.comfort.averaging.name(),
            "tau_s": self.comfort.tau_s,
        });
        if let (Some(obj), Some(ex)) = (v.as_object_mut(), extra.as_object()) {
            for (k, val) in ex {
                obj.insert(k.clone(), val.clone());
            }
        }
        if let (Some(obj), Some(read)) = (v.as_object_mut(), &self.profile_reading)
            && let Some(r) = read.to_json().as_object()
        {
            for (k, val) in r {
                obj.insert(k.clone(), val.clone());
            }
        }
        v
    }
}

impl Case {
    /// The case with `v` as its vehicle.
    pub fn with_vehicle(&self, v: &crate::vehicle::Vehicle) -> Case {
        Case {
            vehicle: v.clone(),
            ..self.clone()
        }
    }

    /// The case with the paper model `kind` on the case's preset
    /// parameters ([`Case::preset_params`]).
    pub fn with_preset(&self, kind: VehicleKind) -> Case {
        self.with_vehicle(&Vehicle::Preset {
            kind,
            params: self.preset_params(),
        })
    }
}
