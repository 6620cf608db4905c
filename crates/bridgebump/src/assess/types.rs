//! The assessment's settings and results (docs/model.md §8): joints,
//! shapes, options, the equivalent approach, indices, responses and a
//! joint's assessment.

use crate::design::allowable::Method;
use crate::design::{Governing, SearchOptions};
use crate::profile::Direction;
use crate::vehicle::VehicleKind;

/// On which side of a joint, in station order, the bridge deck lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// At smaller stations (the profile runs off the bridge).
    Before,
    /// At larger stations (the profile runs onto the bridge).
    After,
}

crate::names::named!(Side { Before => "before", After => "after" });

/// A joint to assess: its station and the side of the deck.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// Station of the joint, m.
    pub station_m: f64,
    /// Where the deck lies.
    pub bridge: Side,
}

/// The shape of the additional settlement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// The fitted approach slab settling further at its far end (its
    /// length the fitted L′): z = −Δ·clamp(x, 0, L′)/L′.
    Slab,
    /// A step at the joint: z = −Δ·H(x).
    Step,
}

crate::names::named!(Shape { Slab => "slab", Step => "step" });

/// Settings of an assessment (docs/model.md §8).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Half-width of the stretch about the joint that is fitted, indexed and
    /// driven, m (clipped at the profile's ends and at the other joints).
    pub window_m: f64,
    /// Range of slab lengths L′ the fit searches, m.
    pub slab_length_range_m: (f64, f64),
    /// Base length of the continuous IRI, m.
    pub base_length_m: f64,
    /// Threshold of localized roughness on the continuous IRI, m/km.
    pub alr_threshold_m_km: Option<f64>,
    /// Straightedge length, m.
    pub straightedge_m: f64,
    /// The straightedge's deviation limit, m.
    pub straightedge_limit_m: f64,
    /// Moving-average base of the deviation check, m.
    pub moving_average_m: f64,
    /// Deviation limit of the moving-average check, m.
    pub moving_average_limit_m: f64,
    /// The shape of the additional settlement.
    pub shape: Shape,
    /// Directions of travel.
    pub directions: Vec<Direction>,
    /// Speeds, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Vehicles.
    pub vehicles: Vec<VehicleKind>,
    /// Rate of further settlement, m/year (for `years_to_limit`).
    pub settlement_rate_m_yr: Option<f64>,
    /// The track driven (see [`crate::measured::track_heights`]).
    pub track: Option<String>,
    /// The agency rules checked, with their limits (SI), docs/model.md §8.7.
    pub rules: Vec<(super::rules::Rule, f64)>,
    /// The root search.
    pub search: SearchOptions,
    /// How each profile file is read (resampling, header-less columns).
    pub read: crate::measured::ReadOptions,
}

/// 25 ft, m: the continuous-IRI base length and the moving-average base of
/// the usual localized-roughness checks.
pub const FEET_25_M: f64 = 7.62;

impl Default for Options {
    fn default() -> Self {
        Options {
            window_m: 40.0,
            slab_length_range_m: (2.0, 30.0),
            base_length_m: FEET_25_M,
            alr_threshold_m_km: None,
            straightedge_m: 3.048,
            straightedge_limit_m: 0.25 * 0.0254,
            moving_average_m: FEET_25_M,
            moving_average_limit_m: 150.0 * 0.0254e-3,
            shape: Shape::Slab,
            directions: vec![Direction::Down, Direction::Up],
            speeds_m_s: [40.0, 60.0, 80.0, 100.0, 120.0]
                .iter()
                .map(|v| v / 3.6)
                .collect(),
            vehicles: vec![VehicleKind::FiveDof],
            settlement_rate_m_yr: None,
            track: None,
            rules: super::rules::Rule::ALL
                .iter()
                .map(|r| (*r, r.default_limit()))
                .collect(),
            search: SearchOptions::default(),
            read: Default::default(),
        }
    }
}

/// The equivalent idealised approach (JSON `equivalent`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Equivalent {
    /// Drop at the joint when leaving the bridge, m.
    pub step_m: f64,
    /// Settlement of the slab's far end below the joint (θ·L′), m.
    pub slab_settlement_m: f64,
    /// Slab length L′, m.
    pub slab_length_m: f64,
    /// Slab slope θ.
    pub slab_slope: f64,
    /// Grade of the fitted line (x away from the bridge).
    pub grade: f64,
    /// RMS of the residual (measured minus fitted), m.
    pub residual_rms_m: f64,
    /// The residual's ISO 8608 class (w = 2 fit).
    pub residual_class: String,
    /// The residual's Gd(n0), m³.
    pub residual_gd_n0_m3: f64,
    /// The stations fitted, m (first, last).
    pub window_m: (f64, f64),
    /// The slab lengths searched, m.
    pub slab_length_range_m: (f64, f64),
    /// The grade of the deck side fitted on its own (x away from the
    /// bridge; `None`: under 5 m of it in the window).
    pub deck_side_grade: Option<f64>,
    /// The grade of the approach beyond the fitted slab, fitted on its own.
    pub far_side_grade: Option<f64>,
    /// What the reader should know of the fit, in sentences (docs/model.md
    /// §8.2): a slab length at an end of the searched range, a residual
    /// large against the fitted shape, a fitted rise (heave) instead of
    /// settlement, a grade break or vertical curve in the window. SI; the
    /// same in US units: [`crate::assess::fit_warnings`].
    pub warnings: Vec<String>,
}

/// Roughness indices near the joint (JSON `indices`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct JointIndices {
    /// The track indexed (the one driven).
    pub track: String,
    /// The stations indexed, m (first, last).
    pub window_m: (f64, f64),
    /// Base length of the continuous index as used (a whole number of
    /// samples), m.
    pub base_length_m: f64,
    /// The base length asked for (`--base-length`), m.
    pub requested_base_length_m: f64,
    /// The samples of the base length used.
    pub base_samples: usize,
    /// Largest continuous IRI in the window, m/km.
    pub peak_continuous_iri_m_km: Option<f64>,
    /// Its window centre, m.
    pub peak_at_m: Option<f64>,
    /// Largest continuous MRI (mean of the left and right IRI), m/km.
    pub peak_continuous_mri_m_km: Option<f64>,
    /// Its window centre, m.
    pub peak_mri_at_m: Option<f64>,
    /// Largest continuous HRI (IRI of the mean profile), m/km.
    pub peak_continuous_hri_m_km: Option<f64>,
    /// The continuous-IRI threshold used, m/km.
    pub alr_threshold_m_km: Option<f64>,
    /// Areas of localized roughness in the window (as `iri` reports them).
    pub localized_roughness: Vec<crate::roughness::indices::RoughArea>,
    /// Straightedge length, m.
    pub straightedge_m: f64,
    /// Largest |midpoint deviation| from the straightedge's chord, m.
    pub straightedge_max_m: f64,
    /// Its station, m.
    pub straightedge_at_m: f64,
    /// The straightedge's deviation limit, m.
    pub straightedge_limit_m: f64,
    /// Moving-average base, m.
    pub moving_average_m: f64,
    /// Largest |profile − moving average|, m.
    pub moving_average_deviation_max_m: f64,
    /// Its station, m.
    pub moving_average_at_m: f64,
    /// The deviation limit, m.
    pub moving_average_limit_m: f64,
    /// The indices against their thresholds, in one sentence.
    pub summary: String,
}

/// The vehicle response at one speed (JSON `response`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Response {
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Vehicle.
    pub vehicle: String,
    /// MTVV, m/s².
    pub mtvv_m_s2: f64,
    /// Vibration frequency, Hz.
    pub frequency_hz: f64,
    /// Largest tire force, N.
    pub max_tire_force_n: f64,
    /// The tire that carries it (`front`, `rear`, …).
    pub max_tire_force_tire: String,
    /// max F_max,i / P_static,i.
    pub dynamic_load_factor: f64,
    /// The tire of that largest ratio: another than F_max's when a lighter
    /// tire is loaded more in proportion.
    pub dynamic_load_factor_tire: String,
    /// Whether a wheel left the road.
    pub lift_off: bool,
    /// Longest airborne time of a tire, s.
    pub airborne_time_s: f64,
    /// The largest additional settlement this speed and vehicle allow, m
    /// (negative: to be removed; `None`: not reached up to 1 m, or not met
    /// even with the fitted settlement removed).
    pub allowable_additional_m: Option<f64>,
    /// The criterion that binds at it.
    pub governing: Option<Governing>,
    /// How it was found.
    pub method: Method,
    /// Full simulations used.
    pub simulations: usize,
    /// Whether the criteria are exceeded at this speed and vehicle by the
    /// end as measured (no additional settlement).
    pub fails_today: bool,
}

/// The assessment of one joint in one direction (an element of JSON `joints`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct JointAssessment {
    /// Station of the joint, m.
    pub station_m: f64,
    /// Side of the deck.
    pub bridge: Side,
    /// `down` (leaving the bridge) or `up`.
    pub direction: Direction,
    /// The fitted idealised approach.
    pub equivalent: Equivalent,
    /// Roughness near the joint.
    pub indices: JointIndices,
    /// Response at every speed and vehicle.
    pub response: Vec<Response>,
    /// The shape of the additional settlement.
    pub shape: Shape,
    /// The largest additional settlement meeting every criterion at every
    /// speed and vehicle, m (negative: how much of the fitted settlement
    /// must be removed; `None`: see `already_fails`).
    pub remaining_allowable_settlement_m: Option<f64>,
    /// Whether the criteria fail on the profile as measured.
    pub already_fails: bool,
    /// `superposition` when every speed's answer was, else `search`.
    pub method: Method,
    /// The binding criterion.
    pub governing_criterion: Option<Governing>,
    /// The speed that governs, m/s.
    pub governing_speed_m_s: Option<f64>,
    /// The vehicle that governs.
    pub governing_vehicle: Option<String>,
    /// Years until the limit at the given settlement rate (0 when it already fails).
    pub years_to_limit: Option<f64>,
    /// The ride criteria are met on the profile as measured (the
    /// simulations' verdict: `!already_fails`).
    pub ride_meets_criteria: bool,
    /// The agency rules checked (docs/model.md §8.7), apart from the ride.
    pub rules: Vec<super::rules::RuleResult>,
    /// Every rule checked passes (true when none is checked).
    pub rules_pass: bool,
    /// The verdict: the ride, then the rules.
    pub verdict: String,
}

impl JointAssessment {
    /// The names of the rules that fail, separated by `;` (empty when every
    /// rule passes): the manifest's `rules_failed`.
    pub fn rules_failed(&self) -> String {
        self.rules
            .iter()
            .filter(|r| !r.pass)
            .map(|r| r.rule.as_str())
            .collect::<Vec<_>>()
            .join(";")
    }
}
