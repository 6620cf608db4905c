//! Resolving a scenario (docs/model.md §2): defaults filled in and every
//! value checked, in the order the flags are named — vehicle, approach,
//! roadway, speed, comfort, tire envelope, background roughness, timing.

use super::{Approach, Case, Scenario};
use crate::comfort::{Averaging, Weighting};
use crate::error::{Error, Result, non_negative, positive};
use crate::profile::{Direction, Envelope, Profile};
use crate::ride::ComfortOptions;
use crate::solver::{Compliance, Roadway, StepImpulse, TireContact};
use crate::vehicle::description::Description;
use crate::vehicle::{Vehicle, VehicleKind, VehicleParams};
use std::path::Path;

impl Scenario {
    /// How far the front wheel can travel over a measured profile in the
    /// record, plus a margin for the tire envelope, m: `None` without a
    /// `duration_s` (the record then runs past the profile's end) or with
    /// values that the checks below refuse.
    fn reach_m(&self) -> Option<f64> {
        let t = self.duration_s?;
        let v = self
            .speed_m_s
            .or(self.speed_kmh.map(|k| k / 3.6))
            .unwrap_or(33.33);
        let lengths =
            self.footprint_length_m.unwrap_or(0.0).abs() + self.tire_radius_m.unwrap_or(0.0).abs();
        let r = v * t - self.lead_in_m.unwrap_or(0.0) + 20.0 + 2.0 * lengths;
        (r.is_finite() && t > 0.0 && v > 0.0).then_some(r.max(20.0))
    }

    /// The described vehicle: `vehicle_file`, or a preset shipped as a
    /// description (`golden-car`), with `[set]` applied by its symbols.
    fn described(&self) -> Result<Option<std::sync::Arc<Description>>> {
        let mut d = match (&self.vehicle_file, &self.vehicle) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "vehicle_file",
                    "give either a preset (`vehicle`) or a description file (`vehicle_file`), not both",
                ));
            }
            (Some(f), None) => Description::from_file(f)?,
            (None, Some(v)) => match crate::vehicle::description::builtin(v) {
                Some(d) => d,
                None => return Ok(None),
            },
            (None, None) => return Ok(None),
        };
        for (k, v) in &self.set {
            d.set(&format!("set.{k}"), k, *v)?;
        }
        Ok(Some(std::sync::Arc::new(d)))
    }

    /// Resolves defaults and checks every value.
    pub fn resolve(&self) -> Result<Case> {
        let vehicle = self.resolved_vehicle()?;
        let (approach, deck_slope, measured_track, profile_reading) = self.resolved_approach()?;
        let roadway = self.resolved_roadway()?;
        let speed_m_s = self.resolved_speed()?;
        let comfort = self.resolved_comfort()?;
        let tire = vehicle.multibody().tires[0].clone();
        let (footprint_length_m, tire_radius_m, tire_envelope) =
            self.resolved_envelope(&tire, measured_track.is_some())?;
        let background = self.resolved_background(&approach)?;
        let case = Case {
            vehicle,
            approach,
            measured_track,
            profile_reading,
            joint_m: self.joint_m,
            background,
            tire_contact: match &self.tire_contact {
                Some(s) => TireContact::parse("tire_contact", s)?,
                None => TireContact::Unilateral,
            },
            tire_envelope,
            footprint_length_m,
            tire_radius_m,
            deck_slope,
            roadway,
            step_impulse: match &self.step_impulse {
                Some(s) => StepImpulse::parse("step_impulse", s)?,
                None => StepImpulse::Include,
            },
            speed_m_s,
            direction: match &self.direction {
                Some(d) => Direction::parse("direction", d)?,
                None => Direction::Down,
            },
            lead_in_m: non_negative("lead_in_m", self.lead_in_m.unwrap_or(0.0))?,
            duration_s: self
                .duration_s
                .map(|d| positive("duration_s", d))
                .transpose()?,
            dt_s: positive("dt_s", self.dt_s.unwrap_or(0.001))?,
            comfort,
        };
        case.check_background()?;
        Ok(case)
    }

    /// The vehicle: a preset's model and parameters with `[set]` applied and
    /// checked, or a description.
    fn resolved_vehicle(&self) -> Result<Vehicle> {
        if let Some(d) = self.described()? {
            return Ok(Vehicle::Described(d));
        }
        let kind = match &self.vehicle {
            Some(v) => VehicleKind::parse("vehicle", v)?,
            None => VehicleKind::FiveDof,
        };
        let mut params = VehicleParams::paper_truck();
        for (k, v) in &self.set {
            params.set(&format!("set.{k}"), k, *v)?;
        }
        Vehicle::preset(kind, &params)
    }

    /// The approach road, the deck slope, and for a measured profile the
    /// track driven and what reading it did.
    #[allow(clippy::type_complexity)]
    fn resolved_approach(
        &self,
    ) -> Result<(
        Approach,
        f64,
        Option<String>,
        Option<crate::measured::Provenance>,
    )> {
        // Values given for the approach are checked even where the approach
        // does not use them (a NaN slope beside a step is still a mistake).
        for (key, v) in [("step_m", self.step_m), ("slab_slope", self.slab_slope)] {
            if let Some(v) = v {
                crate::error::finite(key, v)?;
            }
        }
        if let Some(l) = self.slab_length_m {
            positive("slab_length_m", l)?;
        }
        let deck_slope = crate::error::finite("deck_slope", self.deck_slope.unwrap_or(0.0))?;
        let mut measured_track = None;
        let mut profile_reading = None;
        if self.profile.is_some() {
            for (key, set) in [
                ("approach", self.approach.is_some()),
                ("step_m", self.step_m.is_some()),
                ("slab_slope", self.slab_slope.is_some()),
                ("slab_length_m", self.slab_length_m.is_some()),
            ] {
                if set {
                    return Err(Error::invalid(
                        key,
                        "is for the idealised approach; with `profile` the profile is the road (drop one of them)",
                    ));
                }
            }
        }
        let approach = if let Some(p) = &self.profile {
            if is_breakpoint_csv(p) {
                let mut prof = Profile::read_csv(p)?;
                if let Some(j) = self.joint_m {
                    prof = prof.shifted(-crate::error::finite("joint_m", j)?);
                }
                Approach::Profile(p.clone(), prof)
            } else {
                let opts = crate::measured::ReadOptions {
                    resample_m: self.resample_m,
                    columns: self.columns.as_deref().map(crate::measured::split_columns),
                };
                let (mut m, read) = crate::measured::MeasuredProfile::read_with(p, &opts)?;
                profile_reading = Some(read);
                if let Some(j) = self.joint_m {
                    let (first, last) = (m.start_m, m.start_m + m.length_m());
                    if !(j >= first - 1e-9 && j <= last + 1e-9) {
                        return Err(Error::invalid(
                            "joint_m",
                            format!(
                                "station {j} m is outside the profile ({first:.3} m to {last:.3} m); give the joint's station on the profile"
                            ),
                        ));
                    }
                }
                m.name_wheel_paths(self.left_track.as_deref(), self.right_track.as_deref())?;
                let (from_m, to_m) = crate::measured::driven_stretch(
                    &m,
                    (self.from_m, self.to_m),
                    self.reach_m(),
                    self.direction.as_deref() == Some("up"),
                );
                let (name, prof) = crate::measured::drive_profile(
                    &m,
                    self.track.as_deref(),
                    self.joint_m.unwrap_or(0.0),
                    from_m,
                    to_m,
                )
                .map_err(|e| match e {
                    Error::Invalid { .. } => e,
                    other => Error::file(p, other),
                })?;
                measured_track = Some(name);
                Approach::Profile(p.clone(), prof)
            }
        } else {
            match self.approach.as_deref().unwrap_or("step") {
                "step" => Approach::Step {
                    step_m: crate::error::finite("step_m", self.step_m.unwrap_or(0.01))?,
                },
                "slab" => Approach::Slab {
                    slope: crate::error::finite("slab_slope", self.slab_slope.unwrap_or(0.005))?,
                    length_m: positive("slab_length_m", self.slab_length_m.unwrap_or(10.0))?,
                },
                other => {
                    return Err(Error::invalid(
                        "approach",
                        format!("expected 'step' or 'slab', got '{other}'"),
                    ));
                }
            }
        };
        Ok((approach, deck_slope, measured_track, profile_reading))
    }

    /// The approach roadway (rigid unless a stiffness is given).
    fn resolved_roadway(&self) -> Result<Roadway> {
        let stiffness = self
            .roadway_stiffness_n_m
            .map(|k| positive("roadway_stiffness_n_m", k))
            .transpose()?;
        let damping = self
            .roadway_damping_n_s_m
            .map(|c| non_negative("roadway_damping_n_s_m", c))
            .transpose()?;
        if damping.is_some() && stiffness.is_none() {
            return Err(Error::invalid(
                "roadway_damping_n_s_m",
                "needs `roadway_stiffness_n_m` (a roadway damper alone has no static support)",
            ));
        }
        Ok(Roadway {
            stiffness_n_m: stiffness,
            damping_n_s_m: damping,
            compliance: match &self.compliance {
                Some(c) => Compliance::parse("compliance", c)?,
                None => Compliance::Switched,
            },
        })
    }

    /// The speed, m/s (`speed_m_s` or `speed_kmh`; 33.33 m/s by default).
    fn resolved_speed(&self) -> Result<f64> {
        Ok(match (self.speed_m_s, self.speed_kmh) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "speed_kmh",
                    "give either `speed_m_s` or `speed_kmh`, not both",
                ));
            }
            (Some(v), None) => positive("speed_m_s", v)?,
            (None, Some(v)) => positive("speed_kmh", v)? / 3.6,
            (None, None) => 33.33,
        })
    }

    /// The comfort evaluation (Wk, linear running RMS over 1 s by default).
    fn resolved_comfort(&self) -> Result<ComfortOptions> {
        Ok(ComfortOptions {
            weighting: match &self.weighting {
                Some(w) => Weighting::parse("weighting", w)?,
                None => Some(Weighting::Wk),
            },
            averaging: match &self.averaging {
                Some(a) => Averaging::parse("averaging", a)?,
                None => Averaging::Linear,
            },
            tau_s: positive("tau_s", self.tau_s.unwrap_or(1.0))?,
            msdv: true,
        })
    }

    /// The tire's footprint length and radius (the vehicle's unless given)
    /// and the envelope (footprint on a measured profile, point else).
    fn resolved_envelope(
        &self,
        tire: &crate::vehicle::Tire,
        measured: bool,
    ) -> Result<(f64, f64, Envelope)> {
        let footprint_length_m = positive(
            "footprint_length_m",
            self.footprint_length_m.unwrap_or(tire.footprint_length_m),
        )?;
        let tire_radius_m = positive("tire_radius_m", self.tire_radius_m.unwrap_or(tire.radius_m))?;
        // On a measured profile a point contact would feel the texture and the
        // sensor noise, which no tire does: the footprint is the default there.
        let default_envelope = if measured { "footprint" } else { "point" };
        let tire_envelope = Envelope::parse(
            "tire_envelope",
            self.tire_envelope.as_deref().unwrap_or(default_envelope),
            footprint_length_m,
            tire_radius_m,
        )?;
        Ok((footprint_length_m, tire_radius_m, tire_envelope))
    }

    /// The background roughness on the idealised approach and its seed.
    fn resolved_background(
        &self,
        approach: &Approach,
    ) -> Result<Option<(crate::roughness::synth::Roughness, u64)>> {
        let roughness = match (&self.roughness, self.roughness_gd_m3) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "roughness_gd_m3",
                    "give either `roughness` CLASS or `roughness_gd_m3`, not both",
                ));
            }
            (Some(c), None) => Some(crate::roughness::synth::Roughness::class("roughness", c)?),
            (None, Some(g)) => {
                let r = crate::roughness::synth::Roughness {
                    gd_n0_m3: positive("roughness_gd_m3", g)?,
                    waviness: 2.0,
                    band_cycles_m: crate::roughness::spectrum::BAND_CYCLES_M,
                };
                r.validate("roughness_gd_m3")?;
                Some(r)
            }
            (None, None) => None,
        };
        if roughness.is_some() && matches!(approach, Approach::Profile(..)) {
            return Err(Error::invalid(
                "roughness",
                "background roughness is for the idealised step or slab; a measured profile has its own",
            ));
        }
        if self.seed.is_some() && roughness.is_none() {
            return Err(Error::invalid(
                "seed",
                "needs `roughness` or `roughness_gd_m3`",
            ));
        }
        Ok(roughness.map(|r| (r, self.seed.unwrap_or(1))))
    }
}

/// Whether a CSV is today's breakpoint form (header `x_m,z_m`, uneven, a
/// repeated x a jump) rather than a measured profile of stations and tracks.
/// Only the lines up to the first one that is neither blank nor a comment
/// are read (the reader then reads the file once).
fn is_breakpoint_csv(path: &Path) -> bool {
    use std::io::BufRead;
    if crate::io::extension(path) == "erd" {
        return false;
    }
    let Ok(file) = std::fs::File::open(path) else {
        // Let the reader report the file.
        return true;
    };
    std::io::BufReader::new(file)
        .lines()
        .map_while(|l| l.ok())
        .map(|l| l.trim_start_matches('\u{feff}').trim().to_string())
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_none_or(|l| {
            let cells: Vec<&str> = l.split([',', ';']).map(str::trim).collect();
            cells.len() == 2 && cells[0] == "x_m" && cells[1] == "z_m"
                || cells[0].parse::<f64>().is_ok()
        })
}
