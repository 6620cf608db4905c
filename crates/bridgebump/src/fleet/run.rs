//! A fleet's allowable settlement (docs/model.md §9): every sampled
//! crossing's allowable value as for one vehicle — by superposition where
//! the response is affine (two simulations), by the root search where a
//! wheel lifts — on all cores, then the value that P % of the crossings
//! tolerate, its confidence interval, the probability of exceedance and the
//! exceedance curve.

use super::quantile::tolerated;
use super::{Crossing, Fleet};
use crate::design::allowable::{Governing, Method, Unknown, unknown_of, with_unknown};
use crate::design::{Criteria, SearchOptions, allowable};
use crate::error::{Error, Result};
use crate::scenario::{Approach, Case};
use serde_json::{Value, json};

/// One crossing's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossingAllowable {
    /// The crossing.
    pub crossing: Crossing,
    /// Its allowable value, m (the step, or the slab's settlement θ·L′):
    /// 0 when the criteria fail even with none, +∞ when they never bind
    /// within the searched range.
    pub allowable_m: f64,
    /// Case II: its allowable slab slope (+∞ / 0 as `allowable_m`).
    pub allowable_slope: Option<f64>,
    /// The binding criterion (`None` without an answer).
    pub governing: Option<Governing>,
    /// How the answer was found.
    pub method: Method,
    /// Simulations run.
    pub simulations: usize,
    /// Whether a wheel leaves the road at the crossing's allowable value.
    pub lift_off: bool,
}

/// The fleet's answer.
#[derive(Debug, Clone)]
pub struct FleetAllowable {
    /// Share of crossings that tolerate the answer (0–1).
    pub share: f64,
    /// The unknown: `step` or `slab slope` (the answer is then the settlement).
    pub unknown: Unknown,
    /// Slab length L′ of a Case II answer, m.
    pub slab_length_m: Option<f64>,
    /// Every crossing, in sample order.
    pub crossings: Vec<CrossingAllowable>,
    /// The settlement (or step) that `share` of the crossings tolerate, m.
    pub answer_m: f64,
    /// Its distribution-free 95 % confidence interval, m (`None` at an end
    /// with too few samples).
    pub confidence_m: (Option<f64>, Option<f64>),
    /// Fraction of the crossings whose criteria are exceeded at the answer.
    pub probability_of_exceedance: f64,
}

/// Each crossing's allowable value; `template` gives the approach, roadway,
/// contact, timing and comfort (its vehicle and speed are the crossing's).
/// `kept` holds a worker's evaluator of each class: an evaluator depends on
/// the vehicle, roadway, dt and comfort, not on the speed, so a class whose
/// parameters do not vary reuses it as it is, and a varied one rebuilds
/// only its model (keeping the buffers of earlier crossings).
fn crossing_allowable(
    fleet: &Fleet,
    template: &Case,
    criteria: &Criteria,
    c: Crossing,
    kept: &mut [Option<crate::ride::Evaluator>],
) -> Result<CrossingAllowable> {
    let case = Case {
        speed_m_s: c.speed_m_s,
        ..template.with_vehicle(&c.vehicle)
    };
    let ev = class_evaluator(kept, fleet, &c, &case, true)?;
    match allowable(&case, criteria, ev, SearchOptions::default()) {
        Ok(a) => Ok(CrossingAllowable {
            allowable_m: a
                .allowable_step_m
                .or(a.allowable_settlement_m)
                .unwrap_or(f64::NAN),
            allowable_slope: a.allowable_slope,
            governing: Some(a.governing),
            method: a.method,
            simulations: a.simulations,
            lift_off: a.metrics.lift_off,
            crossing: c,
        }),
        Err(Error::NoSolution(_)) => {
            // Fails even with none (0), or never binds (+∞): the criteria at 0 decide.
            let flat = with_unknown(&case, unknown_of(&case)?, 0.0);
            let m = ev.evaluate(&flat.drive())?;
            let fails = criteria.margin(&m).0 >= 0.0;
            let v = if fails { 0.0 } else { f64::INFINITY };
            Ok(CrossingAllowable {
                allowable_m: v,
                allowable_slope: matches!(case.approach, Approach::Slab { .. }).then_some(v),
                governing: None,
                method: Method::None,
                simulations: 1,
                lift_off: m.lift_off,
                crossing: c,
            })
        }
        Err(e) => Err(e),
    }
}

/// A worker's evaluator for crossing `c` (`case` carries its vehicle and
/// parameters): the one `kept` for its class, its model rebuilt when the
/// class's parameters vary, or a new one.
pub(crate) fn class_evaluator<'a>(
    kept: &'a mut [Option<crate::ride::Evaluator>],
    fleet: &Fleet,
    c: &Crossing,
    case: &Case,
    msdv: bool,
) -> Result<&'a mut crate::ride::Evaluator> {
    Ok(match &mut kept[c.class] {
        Some(ev) => {
            if !fleet.vehicles[c.class].vary.is_empty() {
                ev.rebuild(case.multibody())?;
            }
            ev.suspects = case.extreme_inputs();
            ev
        }
        slot => slot.insert(case.evaluator(msdv)?),
    })
}

/// The fleet's allowable settlement at `percentile` (0–100, exclusive):
/// every crossing on `pool` (all cores without one).
pub fn fleet_allowable(
    fleet: &Fleet,
    template: &Case,
    criteria: &Criteria,
    percentile: f64,
    pool: Option<&rayon::ThreadPool>,
) -> Result<FleetAllowable> {
    use rayon::prelude::*;
    if !(percentile > 0.0 && percentile < 100.0) {
        return Err(Error::invalid(
            "percentile",
            format!("give a percentile above 0 and below 100, got {percentile}"),
        ));
    }
    let unknown = unknown_of(template)?;
    if matches!(template.approach, Approach::Profile(..)) {
        return Err(Error::invalid(
            "fleet",
            "a fleet's allowable needs `approach` step or slab (a surveyed profile has no single unknown)",
        ));
    }
    let work = || -> Result<Vec<CrossingAllowable>> {
        (0..fleet.samples)
            .into_par_iter()
            .map_init(
                || (0..fleet.vehicles.len()).map(|_| None).collect::<Vec<_>>(),
                |kept, i| crossing_allowable(fleet, template, criteria, fleet.crossing(i)?, kept),
            )
            .collect()
    };
    let crossings = match pool {
        Some(p) => p.install(work)?,
        None => work()?,
    };
    let share = percentile / 100.0;
    let mut sorted: Vec<f64> = crossings.iter().map(|c| c.allowable_m).collect();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let (answer_m, confidence_m) = tolerated(&sorted, share);
    let exceeded = sorted.iter().filter(|&&a| a < answer_m).count();
    Ok(FleetAllowable {
        share,
        unknown,
        slab_length_m: match template.approach {
            Approach::Slab { length_m, .. } => Some(length_m),
            _ => None,
        },
        answer_m,
        confidence_m,
        probability_of_exceedance: exceeded as f64 / n as f64,
        crossings,
    })
}

/// Reads the fleet of `file` (its classes on `case`'s vehicle parameters)
/// and finds its allowable value at `percentile` on `threads` workers (all
/// cores without): what `allowable --fleet`, `report --fleet` and
/// `bb.allowable(fleet=…)` run.
pub fn from_file(
    file: &std::path::Path,
    case: &Case,
    criteria: &Criteria,
    percentile: f64,
    threads: Option<usize>,
) -> Result<(Fleet, FleetAllowable)> {
    let fleet = Fleet::from_toml_file(file, &case.preset_params())?;
    let pool = crate::parallel::pool(threads)?;
    let a = fleet_allowable(&fleet, case, criteria, percentile, Some(&pool))?;
    Ok((fleet, a))
}

/// A value for JSON: `null` for an infinite one (no limit within range).
fn finite(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

impl FleetAllowable {
    /// The answer's name: `settlement` (Case II) or `step` (Case I).
    pub fn what(&self) -> &'static str {
        match self.unknown {
            Unknown::Step => "step",
            Unknown::SlabSlope => "settlement",
        }
    }

    /// Each class's crossings and the value that `share` of them tolerate
    /// (`None` for a class no crossing sampled), in the fleet's order.
    pub fn classes(&self, fleet: &Fleet) -> Vec<(usize, Option<f64>)> {
        (0..fleet.vehicles.len())
            .map(|i| {
                let mut a: Vec<f64> = self
                    .crossings
                    .iter()
                    .filter(|x| x.crossing.class == i)
                    .map(|x| x.allowable_m)
                    .collect();
                a.sort_by(f64::total_cmp);
                (
                    a.len(),
                    (!a.is_empty()).then(|| tolerated(&a, self.share).0),
                )
            })
            .collect()
    }

    /// The `fleet` object of `allowable --fleet --json`.
    pub fn to_json(&self, fleet: &Fleet) -> Value {
        let classes: Vec<Value> = fleet
            .vehicles
            .iter()
            .zip(self.classes(fleet))
            .map(|(c, (samples, q))| {
                json!({
                    "name": c.name,
                    "preset": c.vehicle.name(),
                    "share": c.share,
                    "samples": samples,
                    "allowable_m": q.map_or(Value::Null, finite),
                })
            })
            .collect();
        let lift = self.crossings.iter().filter(|c| c.lift_off).count();
        let sims: usize = self.crossings.iter().map(|c| c.simulations).sum();
        json!({
            "percentile": self.share * 100.0,
            "samples": fleet.samples,
            "seed": fleet.seed,
            "quantity": self.what(),
            format!("allowable_{}_m", self.what()): finite(self.answer_m),
            "allowable_slope": match self.slab_length_m {
                Some(l) => finite(self.answer_m / l),
                None => Value::Null,
            },
            "confidence_m": [
                self.confidence_m.0.map_or(Value::Null, finite),
                self.confidence_m.1.map_or(Value::Null, finite),
            ],
            "probability_of_exceedance": self.probability_of_exceedance,
            "classes": classes,
            "lift_off_crossings": lift,
            "lift_off_share": lift as f64 / self.crossings.len().max(1) as f64,
            "no_limit_crossings": self.crossings.iter().filter(|c| c.allowable_m.is_infinite()).count(),
            "failing_crossings": self.crossings.iter().filter(|c| c.allowable_m == 0.0 && c.governing.is_none()).count(),
            "simulations": sims,
        })
    }

    /// The per-crossing table (`--output`): header and rows, SI.
    pub fn table(&self, fleet: &Fleet) -> (Vec<String>, Vec<Vec<String>>) {
        let mut params: Vec<String> = Vec::new();
        for c in &fleet.vehicles {
            for (k, _) in &c.vary {
                if !params.contains(k) {
                    params.push(k.clone());
                }
            }
        }
        let mut header: Vec<String> = ["sample", "class", "vehicle", "speed_m_s", "speed_kmh"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        header.extend(params.iter().cloned());
        header.push(format!("allowable_{}_m", self.what()));
        if self.slab_length_m.is_some() {
            header.push("allowable_slope".into());
        }
        header.extend(["governing", "method", "simulations", "lift_off"].map(String::from));
        let num = |v: f64| {
            if v.is_finite() {
                format!("{v}")
            } else {
                String::new()
            }
        };
        let rows = self
            .crossings
            .iter()
            .map(|x| {
                let c = &x.crossing;
                let class = &fleet.vehicles[c.class];
                let mut r = vec![
                    c.index.to_string(),
                    class.name.clone(),
                    class.vehicle.name().to_string(),
                    format!("{}", c.speed_m_s),
                    format!("{}", (c.speed_m_s * 3.6 * 1e9).round() / 1e9),
                ];
                for p in &params {
                    r.push(
                        c.varied
                            .iter()
                            .find(|(k, _)| k == p)
                            .map_or(String::new(), |(_, v)| format!("{v}")),
                    );
                }
                r.push(num(x.allowable_m));
                if self.slab_length_m.is_some() {
                    r.push(x.allowable_slope.map_or(String::new(), num));
                }
                r.push(x.governing.map_or(String::new(), |g| g.name().to_string()));
                r.push(x.method.to_string());
                r.push(x.simulations.to_string());
                r.push(x.lift_off.to_string());
                r
            })
            .collect();
        (header, rows)
    }
}
