//! An existing bridge end under a fleet (docs/model.md §9.4): for every
//! joint and direction, each sampled crossing's remaining allowable
//! settlement on the measured road — as `assess` finds it for one vehicle
//! and speed, each answer checked by a simulation — then the share of
//! crossings that exceed the criteria today and the remaining allowable
//! settlement that P % of the crossings tolerate.

use super::{JointSpec, Options, Prepared, SpeedAnswer, fitted_settlement_m, prepare, respond};
use crate::design::{Criteria, SearchOptions};
use crate::error::{Error, Result};
use crate::fleet::Fleet;
use crate::fleet::quantile::tolerated;
use crate::fleet::run::class_evaluator;
use crate::measured::MeasuredProfile;
use crate::profile::Direction;
use crate::scenario::Case;
use serde::Serialize;

/// The fleet's answer at one joint in one direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointFleet {
    /// Station of the joint, m.
    pub station_m: f64,
    /// Direction of travel.
    pub direction: Direction,
    /// The share of crossings tolerating the answer, %.
    pub percentile: f64,
    /// Crossings sampled.
    pub samples: usize,
    /// Share of the crossings whose criteria the joint exceeds today (0–1).
    pub probability_exceeded_today: f64,
    /// The additional settlement that `percentile` % of the crossings
    /// tolerate, m (negative: how much of the fitted settlement must be
    /// removed; `None`: none within the searched range binds, or removing
    /// all of it is not enough).
    pub remaining_allowable_settlement_m: Option<f64>,
    /// Its distribution-free 95 % confidence interval, m.
    pub confidence_m: (Option<f64>, Option<f64>),
    /// Crossings whose criteria no settlement up to 1 m exceeds.
    pub no_limit_crossings: usize,
    /// Crossings whose criteria fail even with all the fitted settlement removed.
    pub failing_crossings: usize,
}

/// One crossing's remaining allowable settlement, m: −∞ when removing the
/// fitted settlement is not enough, +∞ when nothing up to 1 m binds.
#[allow(clippy::too_many_arguments)]
fn crossing_remaining(
    p: &Prepared,
    case: &Case,
    speed: f64,
    dir: Direction,
    lower: f64,
    criteria: &Criteria,
    ev: &mut crate::ride::Evaluator,
    search: SearchOptions,
) -> Result<f64> {
    let mut answer = respond(&p.roads, case, speed, dir, lower, criteria, ev, search)?;
    // A superposed answer is checked by a simulation, as assess checks its
    // governing one; one that does not check is solved by the full search.
    if let SpeedAnswer::Solved(s) = &answer
        && s.metrics.is_none()
    {
        let m = ev.evaluate(&p.roads.drive(case, speed, dir, s.x))?;
        let g = criteria.margin(&m).0;
        if (g - s.predicted_margin).abs() > 1e-9 || m.lift_off_unilateral() {
            let full = SearchOptions {
                superposition: false,
                ..search
            };
            answer = respond(&p.roads, case, speed, dir, lower, criteria, ev, full)?;
        }
    }
    Ok(match answer {
        SpeedAnswer::Solved(s) => s.x,
        SpeedAnswer::None(_, true) => f64::NEG_INFINITY,
        SpeedAnswer::None(_, false) => f64::INFINITY,
    })
}

/// Assesses every joint and direction of `o` under `fleet` (its classes and
/// speeds replace `o.vehicles` and `o.speeds_m_s`); `case` gives the
/// roadway, contact, envelope, timing and comfort.
#[allow(clippy::too_many_arguments)]
pub fn assess_fleet(
    m: &MeasuredProfile,
    joints: &[JointSpec],
    case: &Case,
    criteria: &Criteria,
    o: &Options,
    fleet: &Fleet,
    percentile: f64,
    pool: Option<&rayon::ThreadPool>,
) -> Result<Vec<JointFleet>> {
    use rayon::prelude::*;
    if !(percentile > 0.0 && percentile < 100.0) {
        return Err(Error::invalid(
            "percentile",
            format!("give a percentile above 0 and below 100, got {percentile}"),
        ));
    }
    let share = percentile / 100.0;
    let mut out = Vec::new();
    for i in 0..joints.len() {
        let p = prepare(m, joints, i, case, o)?;
        let lower = -fitted_settlement_m(&p.fit, o.shape).max(0.0);
        for &dir in &o.directions {
            let work = || -> Result<Vec<f64>> {
                (0..fleet.samples)
                    .into_par_iter()
                    .map_init(
                        || (0..fleet.vehicles.len()).map(|_| None).collect::<Vec<_>>(),
                        |kept: &mut Vec<Option<crate::ride::Evaluator>>, k| {
                            let c = fleet.crossing(k)?;
                            let cc = case.with_vehicle(&c.vehicle);
                            let ev = class_evaluator(kept, fleet, &c, &cc, false)?;
                            crossing_remaining(
                                &p,
                                &cc,
                                c.speed_m_s,
                                dir,
                                lower,
                                criteria,
                                ev,
                                o.search,
                            )
                        },
                    )
                    .collect()
            };
            let mut a = match pool {
                Some(pl) => pl.install(work)?,
                None => work()?,
            };
            a.sort_by(f64::total_cmp);
            let n = a.len();
            let finite = |v: f64| v.is_finite().then_some(v);
            let (answer, (lo, hi)) = tolerated(&a, share);
            out.push(JointFleet {
                station_m: joints[i].station_m,
                direction: dir,
                percentile,
                samples: n,
                probability_exceeded_today: a.iter().filter(|&&x| x < 0.0).count() as f64
                    / n as f64,
                remaining_allowable_settlement_m: finite(answer),
                confidence_m: (lo.and_then(finite), hi.and_then(finite)),
                no_limit_crossings: a.iter().filter(|x| **x == f64::INFINITY).count(),
                failing_crossings: a.iter().filter(|x| **x == f64::NEG_INFINITY).count(),
            });
        }
    }
    Ok(out)
}
