//! The assessment in words: the roughness sentence and the verdict
//! (docs/model.md §8.6), in SI or US units.

use super::*;
use crate::design::Governing;
use crate::profile::Direction;

/// The indices of `ix` against their thresholds in one sentence, in `u`'s units.
pub fn roughness_sentence(ix: &JointIndices, u: crate::units::System) -> String {
    let rough = |v: f64| u.roughness(v);
    let long = |m: f64| u.base_length(m);
    let mut parts = Vec::new();
    if let Some(p) = ix.peak_continuous_iri_m_km {
        let (base, note) = base_words(ix, u);
        let note = note.map_or(String::new(), |n| format!("{n}; "));
        parts.push(match ix.alr_threshold_m_km {
            Some(t) if p > t => format!(
                "peak continuous IRI {} over {base} ({note}above the {} threshold: {} area(s) of localized roughness)",
                rough(p),
                rough(t),
                ix.localized_roughness.len()
            ),
            Some(t) => format!(
                "peak continuous IRI {} over {base} ({note}within the {} threshold)",
                rough(p),
                rough(t)
            ),
            None => format!(
                "peak continuous IRI {} over {base} ({note}no threshold given)",
                rough(p)
            ),
        });
    }
    let judge = |v: f64, lim: f64| if v > lim { "exceeds" } else { "within" };
    parts.push(format!(
        "{} from a {} rolling straightedge ({} {})",
        u.small_length(ix.straightedge_max_m),
        long(ix.straightedge_m),
        judge(ix.straightedge_max_m, ix.straightedge_limit_m),
        u.small_length(ix.straightedge_limit_m)
    ));
    parts.push(format!(
        "{} from the {} moving average ({} {})",
        u.small_length(ix.moving_average_deviation_max_m),
        long(ix.moving_average_m),
        judge(ix.moving_average_deviation_max_m, ix.moving_average_limit_m),
        u.small_length(ix.moving_average_limit_m)
    ));
    format!("Roughness near the joint: {}.", parts.join("; "))
}

/// The continuous index's base length as used, and — when the samples made
/// it another than the length asked for — a note of both (`7.6 m`,
/// `Some("152 samples; 7.62 m requested")`): said once, then the used
/// length alone everywhere else.
pub fn base_words(ix: &JointIndices, u: crate::units::System) -> (String, Option<String>) {
    let used = u.base_length(ix.base_length_m);
    let asked = ix.requested_base_length_m;
    if (asked - ix.base_length_m).abs() <= 1e-9 * asked.max(1.0) {
        return (used, None);
    }
    let asked_words = match u {
        crate::units::System::Si => u.base_length(asked),
        crate::units::System::Us => format!(
            "{} = {}",
            u.base_length(asked),
            crate::units::System::Si.base_length(asked)
        ),
    };
    (
        used,
        Some(format!(
            "{} samples; {asked_words} requested",
            ix.base_samples
        )),
    )
}

/// The verdict of `a` in one sentence, lengths and speeds in `u`'s units
/// (`settlement_rate_m_yr` as given, for the years).
pub fn verdict_in(
    a: &JointAssessment,
    settlement_rate_m_yr: Option<f64>,
    u: crate::units::System,
) -> String {
    use crate::units::System;
    let us = u == System::Us;
    let small = |m: f64| u.small_length(m);
    // As the equivalent approach and the page's table print the slab.
    let long = |m: f64| u.length(m, 2);
    let way = match a.direction {
        Direction::Down => "leaving the bridge",
        Direction::Up => "onto the bridge",
    };
    let eq = &a.equivalent;
    // A negative height is a rise: said as one, never as "-42.4 mm of settlement".
    // Below half the last printed digit (0.05 mm) a sign is rounding, not a rise.
    let step = if eq.step_m < -5e-5 {
        format!("a {} rise", small(-eq.step_m))
    } else {
        format!("a {} step", small(eq.step_m.max(0.0)))
    };
    let slab = if eq.slab_settlement_m < -5e-5 {
        format!("{} of heave", small(-eq.slab_settlement_m))
    } else {
        format!("{} of settlement", small(eq.slab_settlement_m.max(0.0)))
    };
    let fitted = format!(
        "fitted: {step} and {slab} over a {} slab",
        long(eq.slab_length_m)
    );
    let what = if a.shape == Shape::Step {
        "step"
    } else {
        "slab settlement"
    };
    let at = match (
        a.governing_speed_m_s,
        &a.governing_vehicle,
        a.governing_criterion,
    ) {
        (Some(s), Some(v), Some(g)) => format!(
            "; {} governs at {} ({v})",
            match g {
                Governing::Mtvv => "the MTVV limit",
                Governing::MaxTireForce => "the tire-force limit",
                Governing::DynamicLoadFactor => "the dynamic-load-factor limit",
                Governing::LiftOff => "wheel lift-off",
            },
            u.speed_short(s)
        ),
        _ => String::new(),
    };
    let station = u.station(a.station_m);
    let head = format!("Joint at {station}, {way} ({fitted})");
    let ride = match a.remaining_allowable_settlement_m {
        None if a.already_fails => {
            format!(
                "{head}: the ride FAILS the criteria, and removing all the fitted {what} is not enough."
            )
        }
        Some(x) if a.already_fails => format!(
            "{head}: the ride FAILS the criteria; {} of the {what} must be removed to meet them{at}.",
            small(-x)
        ),
        Some(x) => {
            let yrs = match (a.years_to_limit, settlement_rate_m_yr) {
                (Some(y), Some(r)) => format!(
                    "; at {} that is {y:.1} years",
                    if us {
                        format!("{:.2} in/year", r / 0.0254)
                    } else {
                        format!("{:.1} mm/year", r * 1e3)
                    }
                ),
                _ => String::new(),
            };
            format!(
                "{head}: the ride meets the criteria; it can take {} more {what}{at}{yrs}.",
                small(x)
            )
        }
        None => format!(
            "{head}: the ride meets the criteria; they do not bind up to {} more {what}.",
            if us { "39 in" } else { "1 m" }
        ),
    };
    match rules_sentence(&a.rules, u) {
        Some(r) => format!("{ride} {r}"),
        None => ride,
    }
}

/// The rules in one sentence (`None` when none is checked): those that
/// fail with value and limit, then those that pass, in `u`'s units.
pub fn rules_sentence(
    rules: &[super::rules::RuleResult],
    u: crate::units::System,
) -> Option<String> {
    if rules.is_empty() {
        return None;
    }
    let failed: Vec<String> = rules
        .iter()
        .filter(|r| !r.pass)
        .map(|r| {
            format!(
                "{} ({} > {})",
                r.rule,
                r.shown(u, r.value),
                r.shown(u, r.limit)
            )
        })
        .collect();
    let passed: Vec<&str> = rules
        .iter()
        .filter(|r| r.pass)
        .map(|r| r.rule.as_str())
        .collect();
    Some(match (failed.is_empty(), passed.is_empty()) {
        (true, _) => format!("Rules: passes {}.", passed.join(", ")),
        (false, true) => format!("Rules: fails {}.", failed.join(", ")),
        (false, false) => format!(
            "Rules: fails {}; passes {}.",
            failed.join(", "),
            passed.join(", ")
        ),
    })
}
