//! The stretch around a joint and the equivalent idealised approach
//! fitted to it, with the fit's warnings (docs/model.md §8.1–8.2).

use super::*;
use crate::error::{Error, Result};
use crate::measured::MeasuredProfile;

/// A residual RMS above this share of the larger fitted height (step or
/// settlement) is worth a warning: the shape then explains little.
pub const RESIDUAL_SHARE_WARNED: f64 = 0.25;

/// Grades on the two sides (deck side, and the approach beyond the fitted
/// slab) that differ by more than this are a grade break or a vertical
/// curve in the window, worth a warning: 0.1 % is 4 cm over a 40 m window,
/// and the class-A roughness of a 35 m side moves a fitted grade by about
/// 0.01 % (docs/model.md §8.2).
pub const GRADE_BREAK_WARNED: f64 = 1e-3;

/// The shortest side (m) whose own grade is fitted for the grade-break check.
const SIDE_FITTED_M: f64 = 5.0;

/// The least-squares slope of `z` over `x` (`None` below two points).
fn slope(points: impl Iterator<Item = (f64, f64)>) -> Option<f64> {
    let (mut n, mut sx, mut sz, mut sxx, mut sxz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, z) in points {
        n += 1.0;
        sx += x;
        sz += z;
        sxx += x * x;
        sxz += x * z;
    }
    let d = n * sxx - sx * sx;
    (n >= 2.0 && d > 0.0).then(|| (n * sxz - sx * sz) / d)
}

/// The grades of the deck side (x < 0) and of the approach beyond the
/// fitted slab (x > L′), each fitted on its own (`None` for a side shorter
/// than 5 m), x away from the bridge.
pub(crate) fn side_grades(x_m: &[f64], z_m: &[f64], f: &ShapeFit) -> (Option<f64>, Option<f64>) {
    let side = |keep: &dyn Fn(f64) -> bool| {
        let pts: Vec<(f64, f64)> = x_m
            .iter()
            .zip(z_m)
            .filter(|(x, _)| keep(**x))
            .map(|(&x, &z)| (x, z))
            .collect();
        let span = pts.last().map_or(0.0, |p| p.0) - pts.first().map_or(0.0, |p| p.0);
        if span < SIDE_FITTED_M {
            return None;
        }
        slope(pts.into_iter())
    };
    (side(&|x| x < 0.0), side(&|x| x > f.slab_length_m))
}

/// The warnings of a fit (see [`Equivalent::warnings`]), heights in `u`'s units.
pub fn fit_warnings(e: &Equivalent, u: crate::units::System) -> Vec<String> {
    let mut w = Vec::new();
    let mm = |v: f64| u.small_length(v);
    let range_m = e.slab_length_range_m;
    let (lo, hi) = range_m;
    let l = e.slab_length_m;
    if (l - lo).abs() <= 1e-9 * lo.max(1.0) || (l - hi).abs() <= 1e-9 * hi.max(1.0) {
        let (k, unit) = u.scale(crate::units::Quantity::Station);
        w.push(format!(
            "the fitted slab length {:.2} {unit} is an end of the searched range {:.2}–{:.2} {unit}: the best fit may lie outside it (widen the slab-length range, or the window)",
            l * k,
            lo * k,
            hi * k
        ));
    }
    let shape = e.step_m.abs().max(e.slab_settlement_m.abs());
    if e.residual_rms_m > RESIDUAL_SHARE_WARNED * shape {
        w.push(format!(
            "the residual ({} RMS) is large against the fitted shape (largest height {}): the step and slab explain little of this profile",
            mm(e.residual_rms_m),
            mm(shape)
        ));
    }
    // Below half the last printed digit (0.05 mm) a sign is rounding.
    if e.slab_settlement_m < -5e-5 {
        w.push(format!(
            "the fitted slab rises by {} away from the joint (heave, not settlement)",
            mm(-e.slab_settlement_m)
        ));
    }
    if e.step_m < -5e-5 {
        w.push(format!(
            "the fitted step rises by {} at the joint (the approach is above the deck)",
            mm(-e.step_m)
        ));
    }
    if let (Some(deck), Some(far)) = (e.deck_side_grade, e.far_side_grade)
        && (deck - far).abs() > GRADE_BREAK_WARNED
    {
        w.push(format!(
            "a grade break or vertical curve in the window: the deck side's grade is {:.2} %, the road's beyond the slab {:.2} % (one grade, {:.2} %, is fitted to both, so the step and slab may take up the difference; narrow the window)",
            deck * 100.0,
            far * 100.0,
            e.grade * 100.0
        ));
    }
    w
}

/// The stretch about one joint: stations, x from the joint and heights of
/// the driven track.
#[derive(Debug, Clone)]
pub struct Stretch {
    /// Name of the track.
    pub track: String,
    /// First and last station, m.
    pub stations_m: (f64, f64),
    /// Sample indices into the profile, [first, last].
    pub samples: (usize, usize),
    /// x of every sample from the joint (away from the bridge), increasing, m.
    pub x_m: Vec<f64>,
    /// Heights at `x_m`, m.
    pub z_m: Vec<f64>,
    /// The driven track's heights over the whole profile (by sample, from
    /// its first station), m: what the continuous indices are taken of.
    pub track_z_m: Vec<f64>,
}

/// The stretch of `m` about `joint`: within `window_m` of it, clipped at the
/// profile's ends and at the other joints; gaps refused with their station.
pub fn stretch(
    m: &MeasuredProfile,
    track: Option<&str>,
    joint: JointSpec,
    others: &[f64],
    window_m: f64,
) -> Result<Stretch> {
    m.validate("input")?;
    crate::error::positive("window", window_m)?;
    let (name, z) = crate::measured::track_heights(m, track)?;
    let last = m.start_m + m.length_m();
    let j = joint.station_m;
    if !(j > m.start_m && j < last) {
        return Err(Error::invalid(
            "joint",
            format!(
                "station {j} m is not inside the profile ({} m to {last} m)",
                m.start_m
            ),
        ));
    }
    let mut lo = (j - window_m).max(m.start_m);
    let mut hi = (j + window_m).min(last);
    for &o in others {
        if o < j && o > lo {
            lo = o;
        }
        if o > j && o < hi {
            hi = o;
        }
    }
    let a = ((lo - m.start_m) / m.dx_m - 1e-9).ceil().max(0.0) as usize;
    let b = (((hi - m.start_m) / m.dx_m + 1e-9).floor() as usize).min(m.len() - 1);
    let mut x = Vec::with_capacity(b + 1 - a);
    let mut zz = Vec::with_capacity(b + 1 - a);
    for (k, &zk) in z.iter().enumerate().take(b + 1).skip(a) {
        let station = m.start_m + k as f64 * m.dx_m;
        if !zk.is_finite() {
            return Err(Error::invalid(
                "input",
                format!(
                    "track {name} has a missing sample at station {station} m, {:.1} m from the joint at {j} m; narrow `window`",
                    station - j
                ),
            ));
        }
        x.push(match joint.bridge {
            Side::Before => station - j,
            Side::After => j - station,
        });
        zz.push(zk);
    }
    if joint.bridge == Side::After {
        x.reverse();
        zz.reverse();
    }
    Ok(Stretch {
        track: name,
        stations_m: (m.start_m + a as f64 * m.dx_m, m.start_m + b as f64 * m.dx_m),
        samples: (a, b),
        x_m: x,
        z_m: zz,
        track_z_m: z,
    })
}

/// The equivalent approach of a stretch: the fit, and its residual's class.
pub fn equivalent(s: &Stretch, range_m: (f64, f64)) -> Result<(ShapeFit, Equivalent)> {
    use crate::roughness::spectrum;
    let last = *s.x_m.last().expect("a stretch has samples");
    // The longest slab leaves 2 m of pavement beyond it in the window.
    let hi = range_m.1.min(last - 2.0);
    if hi <= range_m.0 {
        return Err(Error::invalid(
            "window",
            format!(
                "the window reaches {last:.1} m past the joint: too short for slabs of {} m or more (widen `window` or move the other joint)",
                range_m.0
            ),
        ));
    }
    // The grade line needs road on the bridge side too.
    const DECK_SIDE_M: f64 = 5.0;
    if s.x_m[0] > -DECK_SIDE_M {
        return Err(Error::invalid(
            "joint",
            format!(
                "the profile reaches only {:.1} m onto the bridge side of the joint; the fit needs {DECK_SIDE_M} m (is the side of the deck right? see :before|:after)",
                -s.x_m[0]
            ),
        ));
    }
    let f = fit::fit(&s.x_m, &s.z_m, (range_m.0, hi))?;
    let r: Vec<f64> = s
        .x_m
        .iter()
        .zip(&s.z_m)
        .map(|(&x, &z)| z - f.height_m(x))
        .collect();
    let dx = (s.x_m[s.x_m.len() - 1] - s.x_m[0]) / (s.x_m.len() - 1) as f64;
    let sp = spectrum::welch(&r, dx, spectrum::default_segment_samples(r.len()))?;
    // A residual with no energy in the band (a perfectly smooth road, a
    // synthetic shape) is of the smoothest class.
    let gd = spectrum::fit(&sp, spectrum::BAND_CYCLES_M, Some(2.0)).map_or(0.0, |f| f.gd_n0_m3);
    let (deck_side_grade, far_side_grade) = side_grades(&s.x_m, &s.z_m, &f);
    let mut e = Equivalent {
        step_m: f.step_m,
        slab_settlement_m: f.slab_settlement_m(),
        slab_length_m: f.slab_length_m,
        slab_slope: f.slab_slope,
        grade: f.grade,
        residual_rms_m: f.residual_rms_m,
        residual_class: spectrum::class_of(gd).to_string(),
        residual_gd_n0_m3: gd,
        window_m: s.stations_m,
        slab_length_range_m: (range_m.0, hi),
        deck_side_grade,
        far_side_grade,
        warnings: Vec::new(),
    };
    e.warnings = fit_warnings(&e, crate::units::System::Si);
    Ok((f, e))
}
