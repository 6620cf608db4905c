//! Agency rules (docs/model.md §8.7): the checks an agency decides with,
//! each with its source, apart from the ride criteria. Every value is
//! computed on the measured profile near the joint (the driven track's
//! stretch, or for `iowa-alr` the continuous MRI of both wheel paths); the
//! limits are SI here (`unit`: `m` or `m/km`) and may be given with units.

use super::{Equivalent, JointIndices, Stretch};
use crate::error::{Error, Result};
use crate::measured::MeasuredProfile;
use crate::units::{self, Kind};

/// One inch, m.
const IN: f64 = 0.0254;
/// 10 ft and 25 ft, m.
const FEET_10_M: f64 = 3.048;
const FEET_25_M: f64 = super::FEET_25_M;

/// An agency's check of a bridge end (docs/model.md §8.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Rule {
    /// ≤ 1/8 in under a 10 ft straightedge laid anywhere (FHWA bridge-deck
    /// construction review).
    FhwaStraightedge,
    /// The step at the deck/approach end ≤ 3/16 in (same source).
    FhwaStep,
    /// Deviation from the 25 ft moving average ≤ 150 mils (TxDOT Tex-1001-S).
    TxdotBump,
    /// No bump over 0.3 in above a 25 ft chord (Florida DOT).
    FloridaBump,
    /// No area of localized roughness: the continuous 25 ft MRI at most a
    /// threshold (Iowa DOT Section 2317).
    IowaAlr,
}

impl Rule {
    /// Every rule, in the order they are reported.
    pub const ALL: [Rule; 5] = [
        Rule::FhwaStraightedge,
        Rule::FhwaStep,
        Rule::TxdotBump,
        Rule::FloridaBump,
        Rule::IowaAlr,
    ];

    /// The rule's name (`fhwa-step`, …).
    pub fn name(self) -> &'static str {
        match self {
            Rule::FhwaStraightedge => "fhwa-straightedge",
            Rule::FhwaStep => "fhwa-step",
            Rule::TxdotBump => "txdot-bump",
            Rule::FloridaBump => "florida-bump",
            Rule::IowaAlr => "iowa-alr",
        }
    }

    /// What it checks and where the limit comes from.
    pub fn source(self) -> &'static str {
        match self {
            Rule::FhwaStraightedge => {
                "FHWA bridge-deck construction review: no gap over 1/8 in (3.2 mm) under a 10 ft straightedge laid anywhere (the bar resting on the profile's high points)"
            }
            Rule::FhwaStep => {
                "FHWA bridge-deck construction review: a step at the deck/approach end of at most 3/16 in (4.8 mm), the step of the fitted equivalent approach"
            }
            Rule::TxdotBump => {
                "TxDOT Tex-1001-S (Operating Inertial Profilers and Evaluating Pavement Profiles): the profile's deviation from its 25 ft moving average within 150 mils (3.81 mm)"
            }
            Rule::FloridaBump => {
                "Florida DOT ride-quality bump criterion: no bump over 0.3 in (7.6 mm) above a 25 ft chord (the rise of the profile at the chord's midpoint; check the limit against your edition of the FDOT specifications)"
            }
            Rule::IowaAlr => {
                "Iowa DOT Standard Specifications Section 2317 (Primary and Interstate Pavement Smoothness): areas of localized roughness from the continuous MRI over 25 ft (ProVAL); the threshold is your edition's (Table 2317.05-1): the default 250 in/mi (3.95 m/km) is bridgebump's; set yours as this rule's limit (iowa-alr=VALUE)"
            }
        }
    }

    /// The limit when none is given, SI (`unit`).
    pub fn default_limit(self) -> f64 {
        match self {
            Rule::FhwaStraightedge => 0.125 * IN,
            Rule::FhwaStep => 0.1875 * IN,
            Rule::TxdotBump => 0.150 * IN,
            Rule::FloridaBump => 0.3 * IN,
            Rule::IowaAlr => 250.0 * IN / 1.609_344,
        }
    }

    /// `m` or `m/km`.
    pub fn unit(self) -> &'static str {
        self.kind().si()
    }

    fn kind(self) -> Kind {
        match self {
            Rule::IowaAlr => Kind::Roughness,
            _ => Kind::Length,
        }
    }

    /// The rule named `s`; `what` names the input in messages.
    pub fn parse(what: &str, s: &str) -> Result<Rule> {
        let s = s.trim();
        if let Some(r) = Rule::ALL.iter().find(|r| r.name() == s) {
            return Ok(*r);
        }
        if s == "louisiana-lri" {
            return Err(Error::invalid(
                what,
                "louisiana-lri is not available: LTRC report 457 (Martinez 2009) derives the LRI from a profiler's accelerometer outputs, and that definition is not in bridgebump (docs/model.md §8.7)",
            ));
        }
        let names: Vec<&str> = Rule::ALL.iter().map(|r| r.name()).collect();
        Err(Error::invalid(
            what,
            format!(
                "unknown rule '{s}': expected all or one of {}",
                names.join(", ")
            ),
        ))
    }
}

/// The rules of `--rules`: `all`, `none`, or names separated by commas,
/// each with its default limit.
pub fn parse_rules(what: &str, s: &str) -> Result<Vec<(Rule, f64)>> {
    let mut rules: Vec<Rule> = match s.trim() {
        "all" => Rule::ALL.to_vec(),
        "none" | "" => Vec::new(),
        list => list
            .split(',')
            .map(|r| Rule::parse(what, r))
            .collect::<Result<_>>()?,
    };
    rules.sort();
    rules.dedup();
    Ok(rules.into_iter().map(|r| (r, r.default_limit())).collect())
}

/// Sets limits from `--rule-limit NAME=VALUE[,NAME=VALUE…]` (values with
/// units: `txdot-bump=0.2in`, `iowa-alr=200in/mi`); a rule not in `rules`
/// is refused.
pub fn apply_limits(what: &str, s: &str, rules: &mut [(Rule, f64)]) -> Result<()> {
    for item in s.split(',').filter(|t| !t.trim().is_empty()) {
        let (name, value) = item.split_once('=').ok_or_else(|| {
            Error::invalid(
                what,
                format!("expected NAME=VALUE, e.g. txdot-bump=0.2in, got '{item}'"),
            )
        })?;
        let rule = Rule::parse(what, name)?;
        let limit = units::parse(what, value, rule.kind())?;
        if !(limit.is_finite() && limit > 0.0) {
            return Err(Error::invalid(
                what,
                format!("{}: the limit must be positive, got '{value}'", rule.name()),
            ));
        }
        let slot = rules.iter_mut().find(|(r, _)| *r == rule).ok_or_else(|| {
            Error::invalid(
                what,
                format!(
                    "{} is not among the rules checked (see `rules`)",
                    rule.name()
                ),
            )
        })?;
        slot.1 = limit;
    }
    Ok(())
}

/// A rule's result on one bridge end (JSON `joints[].rules[]`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RuleResult {
    /// The rule's name.
    pub rule: String,
    /// What it checks and its source.
    pub source: String,
    /// The value checked, in `unit`.
    pub value: f64,
    /// The limit, in `unit`.
    pub limit: f64,
    /// `m` or `m/km`.
    pub unit: String,
    /// `value ≤ limit`.
    pub pass: bool,
    /// Station of the value, m (the joint for `fhwa-step`); `None` when the
    /// stretch has no value (a profile too short for the base).
    pub at_m: Option<f64>,
}

impl RuleResult {
    /// A value or limit of this rule in `u`'s units (`mm`/`in` or
    /// `m/km`/`in/mi`).
    pub fn shown(&self, u: units::System, v: f64) -> String {
        if self.unit == Kind::Roughness.si() {
            u.roughness(v)
        } else {
            u.small_length(v)
        }
    }
}

/// Each rule of `rules` on the stretch `s` of `m` about a joint, with the
/// fitted approach `eq`.
pub fn evaluate(
    rules: &[(Rule, f64)],
    m: &MeasuredProfile,
    s: &Stretch,
    (eq, ix): (&Equivalent, &JointIndices),
    joint_m: f64,
) -> Result<Vec<RuleResult>> {
    let driven = super::driven_profile(m, s);
    rules
        .iter()
        .map(|&(rule, limit)| {
            let (value, at_m) =
                value_of(rule, (m, &driven, s), (eq, ix), joint_m).map_err(|e| {
                    Error::invalid(
                        "rules",
                        format!(
                            "{} cannot be checked here ({e}); leave it out of `rules`",
                            rule.name()
                        ),
                    )
                })?;
            Ok(RuleResult {
                rule: rule.name().to_string(),
                source: rule.source().to_string(),
                value,
                limit,
                unit: rule.unit().to_string(),
                pass: value <= limit,
                at_m,
            })
        })
        .collect()
}

/// The value rule `rule` checks, and where: on the profile `m`, its driven
/// track over the stretch (`driven`) or the stretch `s` itself.
fn value_of(
    rule: Rule,
    (m, driven, s): (&MeasuredProfile, &MeasuredProfile, &Stretch),
    (eq, ix): (&Equivalent, &JointIndices),
    joint_m: f64,
) -> Result<(f64, Option<f64>)> {
    use crate::roughness::indices;
    let at = |x: f64| x.is_finite().then_some(x);
    // The indices already taken over the same base (the defaults: 25 ft)
    // are not taken again.
    let same = |base_m: f64| (base_m - FEET_25_M).abs() <= 1e-12;
    Ok(match rule {
        Rule::FhwaStraightedge => {
            let (_, gap, x) = indices::straightedge_gap(driven, FEET_10_M)?.remove(0);
            (gap, at(x))
        }
        Rule::FhwaStep => (eq.step_m.abs(), Some(joint_m)),
        Rule::TxdotBump if same(ix.moving_average_m) => (
            ix.moving_average_deviation_max_m,
            at(ix.moving_average_at_m),
        ),
        Rule::TxdotBump if same(ix.moving_average_m) => (
            ix.moving_average_deviation_max_m,
            at(ix.moving_average_at_m),
        ),
        Rule::TxdotBump => {
            let (_, dev, x) = indices::moving_average_defects(
                driven,
                FEET_25_M,
                Rule::TxdotBump.default_limit(),
            )?;
            (dev, at(x))
        }
        Rule::FloridaBump => {
            let (_, rise, x) = indices::chord_rise(driven, FEET_25_M)?.remove(0);
            (rise.max(0.0), at(x))
        }
        // Both wheel paths' MRI; a profile of one track: its IRI.
        Rule::IowaAlr if same(ix.requested_base_length_m) => {
            match (ix.peak_continuous_mri_m_km, ix.peak_continuous_iri_m_km) {
                (Some(v), _) => (v, ix.peak_mri_at_m),
                (None, Some(v)) => (v, ix.peak_at_m),
                (None, None) => (0.0, None),
            }
        }
        Rule::IowaAlr => match super::peak_mri(m, s, FEET_25_M)? {
            Some((x, v)) => (v, Some(x)),
            None => match super::peak_iri(m, s, FEET_25_M)? {
                Some((x, v)) => (v, Some(x)),
                None => (0.0, None),
            },
        },
    })
}
