//! The vehicle response on the measured approach and the remaining
//! allowable settlement (docs/model.md §8.3–8.4): the roads driven, each
//! speed and vehicle's answer, the governing one checked, the verdict.

use super::*;
use crate::design::allowable::{Family, Method, Solution, dynamic_load_factor, solve};
use crate::design::{Criteria, Governing, SearchOptions};
use crate::error::{Error, Result};
use crate::measured::MeasuredProfile;
use crate::profile::{Direction, Envelope, Profile};
use crate::scenario::Case;
use crate::solver::Drive;
use crate::vehicle::VehicleKind;

/// An error of a shared routine renamed to the key of this command's setting.
pub(crate) fn rename(e: Error, from: &str, to: &str) -> Error {
    match e {
        Error::Invalid { name, message } if name == from => Error::Invalid {
            name: to.into(),
            message,
        },
        other => other,
    }
}

/// The roads of an assessment: the measured stretch less its fitted grade,
/// through the tire envelope, and the unit shape of the additional
/// settlement through the same envelope; the road with Δ more settlement is
/// `measured.plus(&unit, Δ)` (docs/model.md §8.3).
#[derive(Debug, Clone)]
pub struct Roads {
    /// The measured road the tires follow, m.
    pub measured: Profile,
    /// The tires' road of one metre of additional settlement, m.
    pub unit: Profile,
    /// `unit` at the first trial's [`TRIAL_M`], alone, with level
    /// breakpoints at the ends of `measured` (so that a drive over it has the
    /// same samples as one over `measured`).
    pub trial_alone: Profile,
}

/// The first trial of additional settlement, m (its doubling brackets the answer).
pub const TRIAL_M: f64 = 0.01;

impl Roads {
    /// Builds the roads of a stretch with its fit.
    pub fn new(s: &Stretch, f: &ShapeFit, shape: Shape, case: &Case) -> Result<Roads> {
        if let Envelope::RollingCircle { .. } = case.tire_envelope {
            return Err(Error::invalid(
                "tire_envelope",
                "assess adds settlement to the measured road, which needs an envelope linear in the road: use footprint (the default) or point",
            ));
        }
        let pts: Vec<(f64, f64)> = s
            .x_m
            .iter()
            .zip(&s.z_m)
            .map(|(&x, &z)| (x, z - f.a_m - f.grade * x))
            .collect();
        let raw = Profile::from_points(&pts, "input")?;
        let measured = crate::profile::envelope::simplified(
            &case.tire_envelope.apply_to_measured(&raw),
            Case::MEASURED_ROAD_TOLERANCE_M,
        );
        let unit_raw = match shape {
            Shape::Slab => Profile::slab(1.0 / f.slab_length_m, f.slab_length_m, 0.0),
            Shape::Step => Profile::step(1.0, 0.0),
        };
        // Scaled by the settlement (a few cm), its chords' slope errors shrink
        // with it: heights alone, as on the measured road it is added to.
        let unit = case.tire_envelope.apply_to_measured(&unit_raw);
        let ends = |b: Option<&crate::profile::Break>| b.map_or(0.0, |b| b.x_m);
        let frame = Profile::from_points(
            &[
                (ends(measured.breaks.first()), 0.0),
                (ends(measured.breaks.last()), 0.0),
            ],
            "window",
        )?;
        let mut trial_alone = frame.plus(&unit, TRIAL_M);
        trial_alone.pavement_from_x_m = measured.pavement_from_x_m;
        Ok(Roads {
            measured,
            unit,
            trial_alone,
        })
    }

    /// The drive of `case` (speed, direction replaced) with `delta_m` more settlement.
    pub fn drive(&self, case: &Case, speed_m_s: f64, dir: Direction, delta_m: f64) -> Drive {
        self.drive_on(
            &self.measured.plus(&self.unit, delta_m),
            case,
            speed_m_s,
            dir,
        )
    }

    /// The drive over `road` (one of these roads) with `case`'s timing and contact.
    pub fn drive_on(&self, road: &Profile, case: &Case, speed_m_s: f64, dir: Direction) -> Drive {
        Drive {
            travel: road.travel(dir),
            speed_m_s,
            lead_in_m: case.lead_in_m,
            duration_s: case.duration_s,
            step_impulse: case.step_impulse,
            tire_contact: case.tire_contact,
        }
    }
}

/// What one joint's assessment starts from: its stretch, the fit, the
/// indices and the roads (docs/model.md §8.1–8.3).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The stretch about the joint.
    pub stretch: Stretch,
    /// The fitted shape.
    pub fit: ShapeFit,
    /// The fit as reported.
    pub equivalent: Equivalent,
    /// The indices of the stretch.
    pub indices: JointIndices,
    /// The roads driven.
    pub roads: Roads,
    /// The agency rules on the stretch.
    pub rules: Vec<super::rules::RuleResult>,
}

/// Prepares joint `i` of `joints` (the others bound its window).
pub fn prepare(
    m: &MeasuredProfile,
    joints: &[JointSpec],
    i: usize,
    case: &Case,
    o: &Options,
) -> Result<Prepared> {
    let others: Vec<f64> = joints
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != i)
        .map(|(_, j)| j.station_m)
        .collect();
    let stretch = stretch(m, o.track.as_deref(), joints[i], &others, o.window_m)?;
    let (fit, equivalent) = equivalent(&stretch, o.slab_length_range_m)?;
    let indices = joint_indices(m, &stretch, o)?;
    let rules = super::rules::evaluate(
        &o.rules,
        m,
        &stretch,
        (&equivalent, &indices),
        joints[i].station_m,
    )?;
    let roads = Roads::new(&stretch, &fit, o.shape, case)?;
    Ok(Prepared {
        stretch,
        fit,
        equivalent,
        indices,
        roads,
        rules,
    })
}

/// The fitted settlement of `shape`, m (what removing it all takes back).
pub(crate) fn fitted_settlement_m(f: &ShapeFit, shape: Shape) -> f64 {
    match shape {
        Shape::Slab => f.slab_settlement_m(),
        Shape::Step => f.step_m,
    }
}

/// Assesses every joint of `m` in every direction of `o`: `case` gives the
/// vehicle parameters, roadway, contact, envelope, timing and comfort (its
/// approach is not used), `criteria` the limits.
pub fn assess(
    m: &MeasuredProfile,
    joints: &[JointSpec],
    case: &Case,
    criteria: &Criteria,
    o: &Options,
) -> Result<Vec<JointAssessment>> {
    if o.speeds_m_s.is_empty() || o.vehicles.is_empty() || o.directions.is_empty() {
        return Err(Error::invalid(
            "speeds",
            "needs at least one speed, vehicle and direction",
        ));
    }
    for &v in &o.speeds_m_s {
        crate::error::positive("speeds", v)?;
    }
    let mut evaluators = Vec::new();
    let mut tires = Vec::new();
    for &kind in &o.vehicles {
        let c = case.with_preset(kind);
        evaluators.push(c.evaluator(false)?);
        tires.push(c.tire_names());
    }
    let mut out = Vec::new();
    for i in 0..joints.len() {
        let joint = joints[i];
        let Prepared {
            fit: f,
            equivalent: eq,
            indices: ix,
            roads,
            rules,
            ..
        } = prepare(m, joints, i, case, o)?;
        let lower = -fitted_settlement_m(&f, o.shape).max(0.0);
        for &dir in &o.directions {
            let mut answers = Vec::new();
            for (vi, _) in o.vehicles.iter().enumerate() {
                for &speed in &o.speeds_m_s {
                    let ev = &mut evaluators[vi];
                    answers.push(respond(
                        &roads, case, speed, dir, lower, criteria, ev, o.search,
                    )?);
                }
            }
            // The governing answer is checked by a simulation; one that does
            // not check is solved again by the full search, until the
            // smallest answer is a checked one.
            while let Some(k) = governing_unverified(&answers) {
                let (vi, si) = (k / o.speeds_m_s.len(), k % o.speeds_m_s.len());
                let (speed, ev) = (o.speeds_m_s[si], &mut evaluators[vi]);
                let SpeedAnswer::Solved(s) = &mut answers[k] else {
                    unreachable!()
                };
                let m = ev.evaluate(&roads.drive(case, speed, dir, s.x))?;
                s.simulations += 1;
                let (g, gov) = criteria.margin(&m);
                if (g - s.predicted_margin).abs() <= 1e-9 && !m.lift_off_unilateral() {
                    s.governing = gov;
                    s.metrics = Some(m);
                } else {
                    let full = SearchOptions {
                        superposition: false,
                        ..o.search
                    };
                    let spent = s.simulations;
                    answers[k] = respond(&roads, case, speed, dir, lower, criteria, ev, full)?;
                    if let SpeedAnswer::Solved(s) = &mut answers[k] {
                        s.simulations += spent;
                    }
                }
            }
            let mut response = Vec::new();
            for (k, a) in answers.into_iter().enumerate() {
                let (vi, si) = (k / o.speeds_m_s.len(), k % o.speeds_m_s.len());
                response.push(response_row(
                    o.vehicles[vi],
                    &tires[vi],
                    o.speeds_m_s[si],
                    a,
                ));
            }
            out.push(joint_assessment(
                joint,
                dir,
                (eq.clone(), ix.clone(), rules.clone()),
                response,
                o,
            ));
        }
    }
    Ok(out)
}

/// The index of the smallest answer when it is not yet checked.
pub(crate) fn governing_unverified(answers: &[SpeedAnswer]) -> Option<usize> {
    let (k, s) = answers
        .iter()
        .enumerate()
        .filter_map(|(k, a)| match a {
            SpeedAnswer::Solved(s) => Some((k, s)),
            SpeedAnswer::None(..) => None,
        })
        .min_by(|a, b| a.1.x.total_cmp(&b.1.x))?;
    s.metrics.is_none().then_some(k)
}

/// One speed's solve: its solution, or the metrics at Δ = 0 when no answer
/// exists (with whether they fail). Superposed answers are not checked here
/// (only the governing one is, by the caller).
pub(crate) enum SpeedAnswer {
    Solved(Box<Solution>),
    None(Box<crate::ride::RunMetrics>, bool),
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn respond(
    roads: &Roads,
    case: &Case,
    speed: f64,
    dir: Direction,
    lower: f64,
    criteria: &Criteria,
    ev: &mut crate::ride::Evaluator,
    search: SearchOptions,
) -> Result<SpeedAnswer> {
    if let Some(a) = respond_mtvv(roads, case, speed, dir, lower, criteria, ev, search)? {
        return Ok(a);
    }
    let drive_at = |d: f64| roads.drive(case, speed, dir, d);
    let family = Family {
        drive_at: &drive_at,
        first: TRIAL_M,
        bound: 1.0,
        lower,
        what: "settlement",
        verify: false,
        zero_at_zero: false,
    };
    match solve(&family, criteria, ev, search) {
        Ok(s) => Ok(SpeedAnswer::Solved(Box::new(s))),
        Err(Error::NoSolution(_)) => {
            let m = ev.evaluate(&drive_at(0.0))?;
            let fails = criteria.margin(&m).0 >= 0.0;
            Ok(SpeedAnswer::None(Box::new(m), fails))
        }
        Err(e) => Err(e),
    }
}

/// The usual criterion alone (a constant MTVV limit): superposition on the
/// samples of two runs, the measured road and the unit settlement alone
/// (its few breakpoints make it cheap), their MTVV a quadratic in Δ per
/// sample (docs/model.md §8.4). `None` when it does not apply (other
/// criteria, or a wheel leaves the road in either run).
#[allow(clippy::too_many_arguments)]
pub(crate) fn respond_mtvv(
    roads: &Roads,
    case: &Case,
    speed: f64,
    dir: Direction,
    lower: f64,
    criteria: &Criteria,
    ev: &mut crate::ride::Evaluator,
    search: SearchOptions,
) -> Result<Option<SpeedAnswer>> {
    use crate::design::MtvvLimit;
    let MtvvLimit::Constant(limit) = criteria.mtvv else {
        return Ok(None);
    };
    if criteria.max_tire_force_n.is_some()
        || criteria.max_dynamic_load_factor.is_some()
        || criteria.no_lift_off
        || !search.superposition
    {
        return Ok(None);
    }
    let m0 = ev.evaluate(&roads.drive_on(&roads.measured, case, speed, dir))?;
    let w0 = ev.weighted_acceleration().to_vec();
    let m1 = ev.evaluate(&roads.drive_on(&roads.trial_alone, case, speed, dir))?;
    let w1 = ev.weighted_acceleration().to_vec();
    if m0.lift_off_unilateral() || m1.lift_off_unilateral() || w1.len() != w0.len() {
        return Ok(None);
    }
    let q = ev.quadratic_of(&w0, &w1);
    let mut g = |x: f64| -> Result<(f64, Governing)> {
        Ok((q.mtvv(x / TRIAL_M) / limit - 1.0, Governing::Mtvv))
    };
    let solved = crate::design::allowable::bracket_and_solve(
        &mut g,
        TRIAL_M,
        1.0,
        lower,
        "settlement",
        criteria,
        search
            .rel_tol
            .min(crate::design::allowable::SUPERPOSED_REL_TOL),
    );
    let answer = match solved {
        Ok(x) => {
            let predicted_margin = g(x)?.0;
            Ok(Some(SpeedAnswer::Solved(Box::new(Solution {
                x,
                governing: Governing::Mtvv,
                metrics: None,
                at_zero: m0,
                simulations: 2,
                method: Method::Superposition,
                predicted_margin,
            }))))
        }
        Err(Error::NoSolution(_)) => {
            let fails = g(0.0)?.0 >= 0.0;
            Ok(Some(SpeedAnswer::None(Box::new(m0), fails)))
        }
        Err(e) => Err(e),
    };
    // The quadratic's buffers serve the next speed's.
    ev.recycle([], Some(q));
    answer
}

/// The name of the tire (of `tires`, front to rear) where `value` of it
/// is largest.
fn tire_of(tires: &[String], value: impl Iterator<Item = f64>) -> String {
    value
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .and_then(|(i, _)| tires.get(i).cloned())
        .unwrap_or_default()
}

/// The response row of vehicle `v` (tires `tires`, front to rear) at `speed`.
pub(crate) fn response_row(
    v: VehicleKind,
    tires: &[String],
    speed: f64,
    a: SpeedAnswer,
) -> (Response, bool) {
    let (m, x, gov, method, sims, fails) = match a {
        SpeedAnswer::Solved(s) => (
            s.at_zero.clone(),
            Some(s.x),
            Some(s.governing),
            s.method,
            s.simulations,
            s.x < 0.0,
        ),
        SpeedAnswer::None(m, fails) => (*m, None, None, Method::None, 0, fails),
    };
    (
        Response {
            speed_m_s: speed,
            vehicle: v.name().to_string(),
            mtvv_m_s2: m.mtvv_m_s2,
            frequency_hz: m.frequency_hz,
            max_tire_force_n: m.max_tire_force_n,
            max_tire_force_tire: tire_of(tires, m.tire_max_force_n.iter().copied()),
            dynamic_load_factor: dynamic_load_factor(&m),
            dynamic_load_factor_tire: tire_of(
                tires,
                m.tire_max_force_n
                    .iter()
                    .zip(&m.tire_static_force_n)
                    .map(|(f, p)| f / p),
            ),
            lift_off: m.lift_off,
            airborne_time_s: m.airborne_time_s.iter().copied().fold(0.0, f64::max),
            allowable_additional_m: x,
            governing: gov,
            method,
            simulations: sims,
            fails_today: fails,
        },
        fails,
    )
}

/// One joint and direction from its speeds' answers: the smallest allowable
/// additional settlement governs.
pub(crate) fn joint_assessment(
    joint: JointSpec,
    dir: Direction,
    (eq, ix, rules): (Equivalent, JointIndices, Vec<super::rules::RuleResult>),
    rows: Vec<(Response, bool)>,
    o: &Options,
) -> JointAssessment {
    let already_fails = rows.iter().any(|(_, f)| *f);
    // A speed that fails with no remedy leaves no answer; one that never
    // binds (up to 1 m) does not govern.
    let unmet = rows
        .iter()
        .any(|(r, f)| *f && r.allowable_additional_m.is_none());
    let gov = rows
        .iter()
        .filter_map(|(r, _)| r.allowable_additional_m.map(|x| (x, r)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let remaining = if unmet { None } else { gov.map(|g| g.0) };
    let method = if rows
        .iter()
        .all(|(r, _)| matches!(r.method, Method::Superposition | Method::None))
    {
        Method::Superposition
    } else {
        Method::Search
    };
    let years = o
        .settlement_rate_m_yr
        .and_then(|rate| remaining.map(|x| if x <= 0.0 { 0.0 } else { x / rate }));
    let (gs, gv, gc) = match gov {
        Some((_, r)) if !unmet => (Some(r.speed_m_s), Some(r.vehicle.clone()), r.governing),
        _ => (None, None, None),
    };

    let mut a = JointAssessment {
        station_m: joint.station_m,
        bridge: joint.bridge,
        direction: dir,
        equivalent: eq,
        indices: ix,
        response: rows.into_iter().map(|(r, _)| r).collect(),
        shape: o.shape,
        remaining_allowable_settlement_m: remaining,
        already_fails,
        method,
        governing_criterion: gc,
        governing_speed_m_s: gs,
        governing_vehicle: gv,
        years_to_limit: years,
        ride_meets_criteria: !already_fails,
        rules_pass: rules.iter().all(|r| r.pass),
        rules,
        verdict: String::new(),
    };
    a.verdict = verdict_in(&a, o.settlement_rate_m_yr, crate::units::System::Si);
    a
}
