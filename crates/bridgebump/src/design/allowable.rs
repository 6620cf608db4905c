//! Allowable differential settlement (docs/model.md §5): the largest step height u
//! (Case I) or slab slope θ (Case II) for which every active criterion holds,
//! found by bracketing and Brent's method on the full simulation.

use crate::comfort::metrics::QuadraticRms;
use crate::error::{Error, Result};
use crate::ride::{Evaluator, KeptRun, RunMetrics};
use crate::scenario::{Approach, Case};

/// A frequency-dependent MTVV limit: points (f Hz, limit m/s²), interpolated
/// linearly in log–log, held flat outside its range (docs/model.md §5).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitCurve {
    /// Points sorted by frequency, all positive.
    pub points: Vec<(f64, f64)>,
}

impl LimitCurve {
    /// Parses `"f1:a1,f2:a2,…"`; `what` is the setting's key.
    pub fn parse(what: &str, s: &str) -> Result<LimitCurve> {
        let mut points = Vec::new();
        for item in s.split(',') {
            let (f, a) = item.split_once(':').ok_or_else(|| {
                Error::invalid(
                    what,
                    format!("expected FREQ_HZ:LIMIT_M_S2 pairs, got '{item}'"),
                )
            })?;
            let num = |v: &str| -> Result<f64> {
                let x: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| Error::invalid(what, format!("'{v}' is not a number")))?;
                if !(x.is_finite() && x > 0.0) {
                    return Err(Error::invalid(
                        what,
                        format!("{x} must be a positive number"),
                    ));
                }
                Ok(x)
            };
            points.push((num(f)?, num(a)?));
        }
        for w in points.windows(2) {
            if w[1].0 <= w[0].0 {
                return Err(Error::invalid(what, "frequencies must increase"));
            }
        }
        if points.is_empty() {
            return Err(Error::invalid(what, "needs at least one FREQ:LIMIT pair"));
        }
        Ok(LimitCurve { points })
    }

    /// The limit at `frequency_hz`, m/s².
    pub fn limit_at(&self, frequency_hz: f64) -> f64 {
        let p = &self.points;
        if frequency_hz <= p[0].0 || p.len() == 1 {
            return p[0].1;
        }
        if frequency_hz >= p[p.len() - 1].0 {
            return p[p.len() - 1].1;
        }
        let i = p.partition_point(|(f, _)| *f <= frequency_hz);
        let ((f0, a0), (f1, a1)) = (p[i - 1], p[i]);
        let t = (frequency_hz.ln() - f0.ln()) / (f1.ln() - f0.ln());
        (a0.ln() + t * (a1.ln() - a0.ln())).exp()
    }
}

/// The MTVV limit: a constant or a frequency-dependent curve.
#[derive(Debug, Clone, PartialEq)]
pub enum MtvvLimit {
    /// A fixed limit, m/s².
    Constant(f64),
    /// A limit depending on the vibration frequency.
    Curve(LimitCurve),
}

impl MtvvLimit {
    /// The limit at a vibration frequency, m/s².
    pub fn at(&self, frequency_hz: f64) -> f64 {
        match self {
            MtvvLimit::Constant(a) => *a,
            MtvvLimit::Curve(c) => c.limit_at(frequency_hz),
        }
    }

    /// A short description for titles and notes.
    pub fn describe(&self) -> String {
        match self {
            MtvvLimit::Constant(a) => format!("MTVV ≤ {a} m/s²"),
            MtvvLimit::Curve(c) => format!(
                "MTVV ≤ curve {}",
                c.points
                    .iter()
                    .map(|(f, a)| format!("{f} Hz:{a} m/s²"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

impl Criteria {
    /// Checks and resolves criteria settings (flags or a `[criteria]`
    /// table); the default MTVV limit is 1.0 m/s².
    pub fn from_settings(c: &crate::scenario::CriteriaSettings) -> Result<Criteria> {
        use crate::error::positive;
        let mtvv = match (&c.mtvv_limit_m_s2, &c.mtvv_limit_curve) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "mtvv_limit_curve",
                    "give either `mtvv_limit_m_s2` or `mtvv_limit_curve`, not both",
                ));
            }
            (Some(a), None) => MtvvLimit::Constant(positive("mtvv_limit_m_s2", *a)?),
            (None, Some(s)) => MtvvLimit::Curve(LimitCurve::parse("mtvv_limit_curve", s)?),
            (None, None) => MtvvLimit::Constant(1.0),
        };
        Ok(Criteria {
            mtvv,
            max_tire_force_n: c
                .max_tire_force_n
                .map(|v| positive("max_tire_force_n", v))
                .transpose()?,
            max_dynamic_load_factor: c
                .max_dynamic_load_factor
                .map(|v| {
                    if v.is_finite() && v <= 1.0 {
                        // At rest F = P: the factor is never below 1.
                        return Err(Error::invalid(
                            "max_dynamic_load_factor",
                            format!("{v} must be above 1 (F_max/P_static is 1 at rest), e.g. 1.3"),
                        ));
                    }
                    positive("max_dynamic_load_factor", v)
                })
                .transpose()?,
            no_lift_off: c.no_lift_off.unwrap_or(false),
        })
    }
}

/// The criteria of docs/model.md §5.
#[derive(Debug, Clone, PartialEq)]
pub struct Criteria {
    /// The MTVV limit (always active).
    pub mtvv: MtvvLimit,
    /// `F_max` ≤ this, N.
    pub max_tire_force_n: Option<f64>,
    /// `max_i F_max,i / P_static,i` ≤ this.
    pub max_dynamic_load_factor: Option<f64>,
    /// No wheel lift-off: no wheel leaves the road (every `F_lin,i ≥ 0`).
    pub no_lift_off: bool,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            mtvv: MtvvLimit::Constant(1.0),
            max_tire_force_n: None,
            max_dynamic_load_factor: None,
            no_lift_off: false,
        }
    }
}

/// Which criterion binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Governing {
    /// The MTVV limit.
    Mtvv,
    /// The tire-force limit.
    MaxTireForce,
    /// The dynamic load factor limit.
    DynamicLoadFactor,
    /// Wheel lift-off.
    LiftOff,
}

impl Governing {
    /// The criterion of a name written in outputs ([`Governing::name`]).
    pub fn from_name(name: &str) -> Option<Governing> {
        [
            Governing::Mtvv,
            Governing::MaxTireForce,
            Governing::DynamicLoadFactor,
            Governing::LiftOff,
        ]
        .into_iter()
        .find(|g| g.name() == name)
    }

    /// The name written in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Governing::Mtvv => "mtvv",
            Governing::MaxTireForce => "max_tire_force",
            Governing::DynamicLoadFactor => "dynamic_load_factor",
            Governing::LiftOff => "lift_off",
        }
    }
}

impl Criteria {
    /// Normalised margins `value/limit − 1` of every active criterion (≤ 0:
    /// satisfied), with the one that is largest.
    pub fn margin(&self, m: &RunMetrics) -> (f64, Governing) {
        let mut worst = (
            m.mtvv_m_s2 / self.mtvv.at(m.frequency_hz) - 1.0,
            Governing::Mtvv,
        );
        let mut consider = |v: f64, g: Governing| {
            if v > worst.0 {
                worst = (v, g);
            }
        };
        if let Some(f) = self.max_tire_force_n {
            consider(m.max_tire_force_n / f - 1.0, Governing::MaxTireForce);
        }
        if let Some(x) = self.max_dynamic_load_factor {
            consider(
                dynamic_load_factor(m) / x - 1.0,
                Governing::DynamicLoadFactor,
            );
        }
        if self.no_lift_off {
            // −min F_lin/P_static: ≥ 0 once a wheel leaves the road (or, with
            // the linear tire, a force goes negative); continuous in the settlement.
            consider(-m.contact_margin, Governing::LiftOff);
        }
        worst
    }
}

/// `max_i F_max,i / P_static,i`.
pub fn dynamic_load_factor(m: &RunMetrics) -> f64 {
    m.tire_max_force_n
        .iter()
        .zip(&m.tire_static_force_n)
        .map(|(a, b)| a / b)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The unknown of an allowable search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unknown {
    /// Case I: the step height u, m.
    Step,
    /// Case II: the slab slope θ.
    SlabSlope,
}

/// The answer of an allowable search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Allowable {
    /// Case I: allowable step height, m.
    pub allowable_step_m: Option<f64>,
    /// Case II: allowable slab slope.
    pub allowable_slope: Option<f64>,
    /// Case II: allowable settlement Δh = θ·L', m.
    pub allowable_settlement_m: Option<f64>,
    /// The binding criterion.
    pub governing: Governing,
    /// The metrics at the allowable value.
    pub metrics: RunMetrics,
    /// Number of simulations run.
    pub simulations: usize,
    /// How it was found: `superposition` (two simulations and one check, the
    /// response affine in the settlement) or `search` (a wheel left the
    /// road: a simulation per trial).
    pub method: Method,
}

/// Relative tolerance of the root on superposed trials (docs/model.md §5.1):
/// each costs post-processing only, so the root is located far inside the
/// search's own tolerance.
pub const SUPERPOSED_REL_TOL: f64 = 1e-9;

/// Settings of the root search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Relative tolerance on the unknown.
    pub rel_tol: f64,
    /// Most simulations before giving up.
    pub max_simulations: usize,
    /// Try superposition first (see [`allowable`]); `false` forces the full search.
    pub superposition: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            rel_tol: 1e-4,
            max_simulations: 100,
            superposition: true,
        }
    }
}

/// The search range of an unknown: the first trial above 0 (whose doubling
/// brackets the root), the largest value tried, and its name in messages.
pub(crate) fn search_range(unknown: Unknown) -> (f64, f64, &'static str) {
    match unknown {
        Unknown::Step => (0.01, 1.0, "step"),
        Unknown::SlabSlope => (0.005, 0.5, "slab slope"),
    }
}

/// `case` with its step or slab slope set to `x`.
pub(crate) fn with_unknown(case: &Case, unknown: Unknown, x: f64) -> Case {
    let mut c = case.clone();
    c.approach = match (unknown, &case.approach) {
        (Unknown::Step, _) => Approach::Step { step_m: x },
        (Unknown::SlabSlope, Approach::Slab { length_m, .. }) => Approach::Slab {
            slope: x,
            length_m: *length_m,
        },
        (Unknown::SlabSlope, _) => Approach::Slab {
            slope: x,
            length_m: 10.0,
        },
    };
    c
}

/// The unknown implied by a case's approach.
pub fn unknown_of(case: &Case) -> Result<Unknown> {
    match case.approach {
        Approach::Step { .. } => Ok(Unknown::Step),
        Approach::Slab { .. } => Ok(Unknown::SlabSlope),
        Approach::Profile(..) => Err(Error::invalid(
            "profile",
            "an allowable search needs `approach` step or slab (a surveyed profile has no single unknown)",
        )),
    }
}

/// The largest x in `[lo, hi]` with `g(x) ≤ 0` where g changes sign, by
/// Brent's method (zeroin) to `rel_tol`: g(lo) < 0 ≤ g(hi).
fn brent(
    g: &mut dyn FnMut(f64) -> Result<f64>,
    (lo, g_lo): (f64, f64),
    (hi, g_hi): (f64, f64),
    rel_tol: f64,
) -> Result<f64> {
    let (mut a, mut fa, mut b, mut fb) = (lo, g_lo, hi, g_hi);
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    loop {
        if fb.signum() == fc.signum() && fb != 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 0.5 * rel_tol * b.abs().max(1e-12);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol * m.signum() };
        fb = g(b)?;
    }
    // The satisfied side of the bracket: the largest x found with g ≤ 0.
    Ok(if fb <= 0.0 { b } else { c })
}

/// Brackets the root of `g` by doubling from `first` up to `bound` (g(0)
/// must be < 0), then [`brent`]; `what` names the unknown in messages.
/// With `g(0) ≥ 0` and a `lower` bound below 0, the largest x in
/// `[lower, 0]` with g ≤ 0 instead: eight equal trials down from 0 find the
/// first satisfied one, then [`brent`] between it and the trial above.
pub fn bracket_and_solve(
    g: &mut dyn FnMut(f64) -> Result<(f64, Governing)>,
    first: f64,
    bound: f64,
    lower: f64,
    what: &str,
    criteria: &Criteria,
    rel_tol: f64,
) -> Result<f64> {
    let (g0, gov0) = g(0.0)?;
    if g0 >= 0.0 {
        if lower < 0.0 {
            const TRIALS: usize = 8;
            let (mut above, mut g_above) = (0.0, g0);
            for k in 1..=TRIALS {
                let x = lower * k as f64 / TRIALS as f64;
                let gx = g(x)?.0;
                if gx < 0.0 {
                    return brent(&mut |x| Ok(g(x)?.0), (x, gx), (above, g_above), rel_tol);
                }
                (above, g_above) = (x, gx);
            }
            return Err(Error::NoSolution(format!(
                "the {} criterion is not met even with {:.1} mm of {what} removed",
                gov0.name(),
                -lower * 1e3
            )));
        }
        return Err(Error::NoSolution(format!(
            "even with no {what} the {} criterion is not met (the deck slope or roadway alone exceeds the limit)",
            gov0.name()
        )));
    }
    let (mut lo, mut g_lo) = (0.0, g0);
    let mut hi = first;
    let mut g_hi = g(hi)?.0;
    while g_hi < 0.0 {
        lo = hi;
        g_lo = g_hi;
        hi *= 2.0;
        if hi > bound {
            return Err(Error::NoSolution(format!(
                "no {what} up to {bound} reaches the limit ({}); the criteria never bind",
                criteria.mtvv.describe()
            )));
        }
        g_hi = g(hi)?.0;
    }
    brent(&mut |x| Ok(g(x)?.0), (lo, g_lo), (hi, g_hi), rel_tol)
}

/// [`bracket_and_solve`] started from `seed`, a prediction of the root
/// (g(0) < 0 known, `g0`): g at the seed, then steps of 25 % and doubling
/// away from it until g changes sign (down to 0, up to `bound`), then
/// [`brent`] — the same kind of answer, a root of g where it changes sign,
/// in a bracket a quarter as wide as the doubling's when the seed is good.
#[allow(clippy::too_many_arguments)]
fn solve_from_seed(
    g: &mut dyn FnMut(f64) -> Result<(f64, Governing)>,
    g0: f64,
    seed: f64,
    bound: f64,
    what: &str,
    criteria: &Criteria,
    rel_tol: f64,
) -> Result<f64> {
    const WIDEN: f64 = 1.25;
    let g_seed = g(seed)?.0;
    let (lo, hi) = if g_seed < 0.0 {
        let (mut lo, mut g_lo, mut hi) = (seed, g_seed, seed * WIDEN);
        loop {
            if hi > bound {
                return Err(Error::NoSolution(format!(
                    "no {what} up to {bound} reaches the limit ({}); the criteria never bind",
                    criteria.mtvv.describe()
                )));
            }
            let g_hi = g(hi)?.0;
            if g_hi >= 0.0 {
                break ((lo, g_lo), (hi, g_hi));
            }
            (lo, g_lo) = (hi, g_hi);
            hi = 2.0 * lo;
        }
    } else {
        let (mut hi, mut g_hi, mut lo) = (seed, g_seed, seed / WIDEN);
        loop {
            // Below a 64th of the seed the bracket's lower end is x = 0.
            if lo < seed / 64.0 {
                break ((0.0, g0), (hi, g_hi));
            }
            let g_lo = g(lo)?.0;
            if g_lo < 0.0 {
                break ((lo, g_lo), (hi, g_hi));
            }
            (hi, g_hi) = (lo, g_lo);
            lo = 0.5 * hi;
        }
    };
    brent(&mut |x| Ok(g(x)?.0), lo, hi, rel_tol)
}

/// A one-unknown family of crossings for [`solve`]: the drive at each value
/// x of the unknown, the response affine in x while no wheel leaves the road
/// (every drive has the same breakpoints and samples).
pub struct Family<'a> {
    /// The drive at x.
    pub drive_at: &'a dyn Fn(f64) -> crate::solver::Drive,
    /// The first trial above 0 (its doubling brackets the root).
    pub first: f64,
    /// The largest x tried before giving up.
    pub bound: f64,
    /// The smallest x tried when x = 0 already fails (0: none).
    pub lower: f64,
    /// The unknown's name in messages ("step", "settlement").
    pub what: &'a str,
    /// Give a superposed answer its metrics (the two runs' weighted sum at
    /// x) and check that no wheel leaves the road there (`false`: the
    /// caller checks the answers that matter: [`Solution::metrics`] is then `None`).
    pub verify: bool,
    /// The response at x = 0 is identically zero (a level, rigid road with
    /// nothing but the settlement on it), so that run is not simulated.
    pub zero_at_zero: bool,
}

/// How an allowable value was found (docs/model.md §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// From two simulations: the response is affine in the settlement.
    Superposition,
    /// The root finder on full simulations (a wheel leaves the road).
    Search,
    /// No answer (none within the searched range, or already failing).
    None,
}

crate::names::named!(Method { Superposition => "superposition", Search => "search", None => "none" });

/// The answer of [`solve`].
#[derive(Debug, Clone)]
pub struct Solution {
    /// The largest x with every criterion met, in the unknown's units.
    pub x: f64,
    /// The binding criterion at x.
    pub governing: Governing,
    /// The metrics at x (superposed or simulated); `None` for a superposed
    /// answer of a family with `verify: false`.
    pub metrics: Option<RunMetrics>,
    /// The metrics at x = 0.
    pub at_zero: RunMetrics,
    /// Full simulations run.
    pub simulations: usize,
    /// `superposition` or `search`.
    pub method: Method,
    /// The margin the superposed signals predict at x (what a check
    /// simulation must reproduce to 1e-9).
    pub predicted_margin: f64,
}

/// The largest x of `family` for which every criterion holds (docs/model.md
/// §5, §5.1): by superposition first — two simulations (x = 0, unless its
/// response is identically zero, and the first trial) give every trial's
/// signals as their weighted sum, the answer's metrics included (checked:
/// the same margin as the trials' to 1e-9, and no wheel off the road) —
/// else, when a wheel hops or the check differs, by the root finder on a
/// simulation per trial. With x = 0 failing, the answer is the
/// largest x in `[family.lower, 0]` that meets them (an error without one).
pub fn solve(
    family: &Family,
    criteria: &Criteria,
    ev: &mut Evaluator,
    opts: SearchOptions,
) -> Result<Solution> {
    let Family {
        drive_at,
        first,
        bound,
        lower,
        what,
        zero_at_zero,
        ..
    } = *family;
    let RunPair {
        at_zero: (m0, k0),
        at_first: (m1, k1),
        simulations: mut sims,
    } = run_pair(ev, drive_at, first, zero_at_zero)?;
    // Where a wheel leaves the road the response is not affine in x, but
    // the superposed root still predicts where the search should look.
    let mut seed = None;
    if opts.superposition {
        let q = ev.mtvv_quadratic(&k0, &k1);
        let found = if !m0.lift_off_unilateral() && !m1.lift_off_unilateral() {
            superposed(family, criteria, ev, opts, [&k0, &k1], &q, &m0, sims)
        } else {
            seed = superposed_root(family, criteria, ev, [&k0, &k1], &q, opts)
                .ok()
                .filter(|&x| x > 0.0 && x < bound);
            Ok(None)
        };
        // The runs' buffers serve the next search (no page faults).
        ev.recycle([k0, k1], Some(q));
        if let Some(s) = found? {
            return Ok(s);
        }
    } else {
        ev.recycle([k0, k1], None);
    }
    // The full search on simulations (the two runs above count).
    let g0 = criteria.margin(&m0).0;
    let mut memo: Vec<(f64, Governing, RunMetrics)> = Vec::new();
    for (x, m) in [(0.0, m0.clone()), (first, m1)] {
        let gov = criteria.margin(&m).1;
        memo.push((x, gov, m));
    }
    let mut full = |x: f64| -> Result<(f64, Governing)> {
        if let Some((_, g, m)) = memo.iter().find(|(mx, _, _)| *mx == x) {
            return Ok((criteria.margin(m).0, *g));
        }
        if sims >= opts.max_simulations {
            return Err(Error::NoSolution(format!(
                "no convergence within {} simulations",
                opts.max_simulations
            )));
        }
        sims += 1;
        let m = ev.evaluate(&drive_at(x))?;
        let (g, gov) = criteria.margin(&m);
        memo.push((x, gov, m));
        Ok((g, gov))
    };
    let x = match seed {
        Some(seed) if g0 < 0.0 => {
            solve_from_seed(&mut full, g0, seed, bound, what, criteria, opts.rel_tol)?
        }
        _ => bracket_and_solve(&mut full, first, bound, lower, what, criteria, opts.rel_tol)?,
    };
    let (_, governing, metrics) = memo
        .iter()
        .find(|(mx, _, _)| *mx == x)
        .cloned()
        .expect("the answer was simulated");
    let predicted_margin = criteria.margin(&metrics).0;
    Ok(Solution {
        x,
        governing,
        metrics: Some(metrics),
        at_zero: m0,
        simulations: sims,
        method: Method::Search,
        predicted_margin,
    })
}

/// The answer of [`solve`] on the superposed runs `k0` (x = 0) and `k1`
/// (x = first) with `q` their MTVV quadratic (docs/model.md §5.1), or `None`
/// when it does not check (the full search then runs).
#[allow(clippy::too_many_arguments)]
fn superposed(
    family: &Family,
    criteria: &Criteria,
    ev: &mut Evaluator,
    opts: SearchOptions,
    [k0, k1]: [&KeptRun; 2],
    q: &QuadraticRms,
    m0: &RunMetrics,
    simulations: usize,
) -> Result<Option<Solution>> {
    let verify = family.verify;
    let solved = superposed_root(family, criteria, ev, [k0, k1], q, opts);
    // Only an answer that checks is taken; any other outcome (no answer
    // on the superposed signals included) goes to the full search.
    if let Ok(x) = solved {
        let (predicted, gov) = superposed_margin(family, criteria, ev, [k0, k1], q, x)?;
        if !verify {
            return Ok(Some(Solution {
                x,
                governing: gov,
                metrics: None,
                at_zero: m0.clone(),
                simulations,
                method: Method::Superposition,
                predicted_margin: predicted,
            }));
        }
        let m = ev.combine(k0, k1, x / family.first)?;
        let (g, governing) = criteria.margin(&m);
        if (g - predicted).abs() <= 1e-9 && !m.lift_off_unilateral() {
            return Ok(Some(Solution {
                x,
                governing,
                metrics: Some(m),
                at_zero: m0.clone(),
                simulations,
                method: Method::Superposition,
                predicted_margin: predicted,
            }));
        }
    }
    Ok(None)
}

/// The margin of the criteria at x on the superposed runs `k0` (x = 0) and
/// `k1` (x = first), `q` their MTVV quadratic: each trial's MTVV is the
/// largest of a quadratic per sample; a constant MTVV limit alone needs
/// nothing else, other criteria (and a limit curve's frequency) take the
/// combined metrics.
fn superposed_margin(
    family: &Family,
    criteria: &Criteria,
    ev: &mut Evaluator,
    [k0, k1]: [&KeptRun; 2],
    q: &QuadraticRms,
    x: f64,
) -> Result<(f64, Governing)> {
    let only_mtvv = criteria.max_tire_force_n.is_none()
        && criteria.max_dynamic_load_factor.is_none()
        && !criteria.no_lift_off;
    let mtvv = q.mtvv(x / family.first);
    match (&criteria.mtvv, only_mtvv) {
        (MtvvLimit::Constant(limit), true) => Ok((mtvv / limit - 1.0, Governing::Mtvv)),
        _ => {
            let mut m = ev.combine(k0, k1, x / family.first)?;
            m.mtvv_m_s2 = mtvv;
            Ok(criteria.margin(&m))
        }
    }
}

/// The root of the criteria on the superposed runs ([`superposed_margin`]).
/// A trial costs post-processing only: the root is located to
/// [`SUPERPOSED_REL_TOL`], so the answer is the root itself, not a point
/// within the search's tolerance of it.
fn superposed_root(
    family: &Family,
    criteria: &Criteria,
    ev: &mut Evaluator,
    runs: [&KeptRun; 2],
    q: &QuadraticRms,
    opts: SearchOptions,
) -> Result<f64> {
    let mut cheap = |x: f64| superposed_margin(family, criteria, ev, runs, q, x);
    bracket_and_solve(
        &mut cheap,
        family.first,
        family.bound,
        family.lower,
        family.what,
        criteria,
        opts.rel_tol.min(SUPERPOSED_REL_TOL),
    )
}

/// The kept runs at x = 0 and at the first trial, with their metrics, and
/// the simulations they took ([`run_pair`]).
pub(crate) struct RunPair {
    pub at_zero: (RunMetrics, KeptRun),
    pub at_first: (RunMetrics, KeptRun),
    pub simulations: usize,
}

/// Simulates `drive_at(first)` and `drive_at(0)` keeping both runs, or only
/// the first when `zero_at_zero` (the run at 0 is then the exact zeros of
/// [`KeptRun::zeros`]): what the superposition of [`solve`] and of a sweep's
/// rows ([`super::superposed`]) is made of.
pub(crate) fn run_pair(
    ev: &mut Evaluator,
    drive_at: &dyn Fn(f64) -> crate::solver::Drive,
    first: f64,
    zero_at_zero: bool,
) -> Result<RunPair> {
    let at_first = ev.evaluate_kept(&drive_at(first))?;
    let (at_zero, simulations) = if zero_at_zero {
        let k0 = at_first.1.zeros();
        ((ev.combine(&k0, &at_first.1, 0.0)?, k0), 1)
    } else {
        (ev.evaluate_kept(&drive_at(0.0))?, 2)
    };
    Ok(RunPair {
        at_zero,
        at_first,
        simulations,
    })
}

/// Whether `case` with no settlement is a level, rigid, smooth road — a
/// step or slab approach on a level deck, no roadway compliance, no
/// background roughness — so that its crossing from static equilibrium has
/// an identically zero response (tested against the simulation).
pub fn level_and_rigid(case: &Case) -> bool {
    matches!(case.approach, Approach::Step { .. } | Approach::Slab { .. })
        && case.deck_slope == 0.0
        && case.roadway.stiffness_n_m.is_none()
        && case.background.is_none()
}

/// Whether the road `case`'s tires follow is exactly affine in the step or
/// slope: a point contact, or a footprint over a step (the average of a
/// jump is a straight ramp, so its tabulation does not change with the
/// height). A footprint's parabolas at a slab's kinks are tabulated more
/// finely the steeper the slope, and a rolling wheel's path is not linear
/// in the road at all: those are searched on simulations.
pub fn affine_in_amount(case: &Case) -> bool {
    use crate::profile::envelope::Envelope;
    match case.tire_envelope {
        Envelope::Point => true,
        Envelope::Footprint { .. } => matches!(case.approach, Approach::Step { .. }),
        Envelope::RollingCircle { .. } => false,
    }
}

/// Refuses a given value of what `allowable` solves for — the step of a
/// Case I approach, the slab slope of a Case II one (`step_given`,
/// `slope_given`: whether the caller set them).
pub fn refuse_given_unknown(case: &Case, step_given: bool, slope_given: bool) -> Result<()> {
    match case.approach {
        Approach::Step { .. } if step_given => Err(Error::invalid(
            "step_m",
            "allowable solves for the step height; drop `step_m` (or give `approach` slab to solve for the slab slope)",
        )),
        Approach::Slab { .. } if slope_given => Err(Error::invalid(
            "slab_slope",
            "allowable solves for the slab slope; drop `slab_slope`",
        )),
        _ => Ok(()),
    }
}

/// Finds the allowable step (Case I) or slab slope (Case II) of `case`
/// under `criteria`, using `ev` (built from `case.model()`) for every trial.
///
/// The margin g(x) = max over criteria of (value/limit − 1) is bracketed by
/// doubling from a first trial (10 mm, or slope 0.005) up to a bound (1 m, or
/// slope 0.5), then Brent's method finds g = 0 to `opts.rel_tol`, by
/// superposition where the response is affine in x (see [`solve`]);
/// `method` says how.
pub fn allowable(
    case: &Case,
    criteria: &Criteria,
    ev: &mut Evaluator,
    opts: SearchOptions,
) -> Result<Allowable> {
    let unknown = unknown_of(case)?;
    let (first, bound, what) = search_range(unknown);
    let drive_at = |x: f64| with_unknown(case, unknown, x).drive();
    let opts = SearchOptions {
        superposition: opts.superposition && affine_in_amount(case),
        ..opts
    };
    let s = solve(
        &Family {
            drive_at: &drive_at,
            first,
            bound,
            lower: 0.0,
            what,
            verify: true,
            zero_at_zero: level_and_rigid(case),
        },
        criteria,
        ev,
        opts,
    )?;
    let (step, slope, settlement) = match (unknown, &case.approach) {
        (Unknown::Step, _) => (Some(s.x), None, None),
        (Unknown::SlabSlope, Approach::Slab { length_m, .. }) => {
            (None, Some(s.x), Some(s.x * length_m))
        }
        (Unknown::SlabSlope, _) => (None, Some(s.x), None),
    };
    Ok(Allowable {
        allowable_step_m: step,
        allowable_slope: slope,
        allowable_settlement_m: settlement,
        governing: s.governing,
        metrics: s.metrics.expect("a verified family's answer is simulated"),
        simulations: s.simulations,
        method: s.method,
    })
}

/// The case at its allowable value: the step or slab slope replaced by the
/// answer (for figures of the allowable crossing); `None` without one.
pub fn allowable_case(
    case: &crate::scenario::Case,
    a: &Allowable,
) -> Option<crate::scenario::Case> {
    use crate::scenario::Approach;
    let approach = match (&case.approach, a.allowable_step_m, a.allowable_slope) {
        (Approach::Step { .. }, Some(u), _) => Approach::Step { step_m: u },
        (Approach::Slab { length_m, .. }, _, Some(t)) => Approach::Slab {
            slope: t,
            length_m: *length_m,
        },
        _ => return None,
    };
    Some(crate::scenario::Case {
        approach,
        ..case.clone()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_rigid_roads_respond_with_exact_zeros() {
        // What lets the searches skip the run at x = 0: it is identically
        // zero whenever `level_and_rigid` says so — both tire contacts,
        // every envelope, steps and slabs, up and down — and not otherwise.
        use crate::scenario::Scenario;
        let mut cases = Vec::new();
        for base in [
            crate::paper::case_two_slab(),
            crate::paper::case_one_step_rigid(),
        ] {
            for contact in ["linear", "unilateral"] {
                for envelope in ["point", "footprint"] {
                    for direction in ["down", "up"] {
                        cases.push(Scenario {
                            tire_contact: Some(contact.into()),
                            tire_envelope: Some(envelope.into()),
                            direction: Some(direction.into()),
                            ..base.clone()
                        });
                    }
                }
            }
        }
        for sc in cases {
            let case = sc.resolve().unwrap();
            assert!(level_and_rigid(&case), "{sc:?}");
            let unknown = unknown_of(&case).unwrap();
            let mut ev = case.evaluator(false).unwrap();
            let (_, k) = ev
                .evaluate_kept(&with_unknown(&case, unknown, 0.0).drive())
                .unwrap();
            assert!(k.is_zero(), "{sc:?}");
        }
        for sc in [
            crate::paper::case_one_step(),
            Scenario {
                deck_slope: Some(0.01),
                ..crate::paper::case_two_slab()
            },
        ] {
            let case = sc.resolve().unwrap();
            assert!(!level_and_rigid(&case));
            let mut ev = case.evaluator(false).unwrap();
            let unknown = unknown_of(&case).unwrap();
            let (_, k) = ev
                .evaluate_kept(&with_unknown(&case, unknown, 0.0).drive())
                .unwrap();
            assert!(!k.is_zero(), "{sc:?}");
        }
    }

    #[test]
    fn recycled_buffers_give_the_same_answer() {
        // A search hands its runs' buffers back to the evaluator and the
        // next search fills them: stale samples of the last search must not
        // leak into it, so searches in turn on one evaluator (a constant
        // limit, then a tire-force limit — combined metrics —, then both
        // again) answer bit for bit as each on a fresh evaluator (compliant
        // roadway: two kept runs and a quadratic).
        use crate::scenario::Scenario;
        let case = Scenario {
            roadway_stiffness_n_m: Some(6e6),
            ..crate::paper::case_two_slab()
        }
        .resolve()
        .unwrap();
        let criteria = [
            Criteria::default(),
            Criteria {
                max_tire_force_n: Some(70e3),
                ..Criteria::default()
            },
        ];
        let mut reused = case.evaluator(false).unwrap();
        for cr in criteria.iter().cycle().take(4) {
            let got = allowable(&case, cr, &mut reused, SearchOptions::default()).unwrap();
            assert_eq!(got.method, Method::Superposition);
            assert!(reused.spare_buffers() >= 8, "{}", reused.spare_buffers());
            let mut fresh = case.evaluator(false).unwrap();
            let want = allowable(&case, cr, &mut fresh, SearchOptions::default()).unwrap();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn curve_interpolates_log_log_and_holds_flat() {
        let c = LimitCurve::parse("mtvv_limit_curve", "1:0.5,4:2").unwrap();
        assert_eq!(c.limit_at(0.5), 0.5);
        assert_eq!(c.limit_at(10.0), 2.0);
        // Log-log midpoint of (1, 0.5)–(4, 2) is (2, 1).
        assert!((c.limit_at(2.0) - 1.0).abs() < 1e-12);
        assert!(LimitCurve::parse("x", "4:1,2:1").is_err());
        assert!(LimitCurve::parse("x", "4:-1").is_err());
        assert!(LimitCurve::parse("x", "abc").is_err());
    }
}
