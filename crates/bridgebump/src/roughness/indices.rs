//! IRI, MRI and HRI of a measured profile in fixed segments and as a
//! continuous index over a base length, and the areas of localized
//! roughness where the continuous index exceeds a threshold.

use super::iri::rectified_slope;
use crate::error::{Error, Result};
use crate::measured::MeasuredProfile;

/// Marks the last samples of a run, which have no rectified slope of their
/// own (the slope input reaches a moving-average base ahead): not a gap.
const NO_VALUE: f64 = -1.0;

/// The rectified slope of a track with gaps: one simulation per run of
/// finite samples at least 11 m long (each initialised from its first
/// 11 m); NaN where a sample is missing or a run is too short, and
/// [`NO_VALUE`] (negative) for a run's last base of samples, m/m.
pub fn rectified_slope_with_gaps(z_m: &[f64], dx_m: f64) -> Result<Vec<f64>> {
    let mut rs = vec![f64::NAN; z_m.len()];
    let mut i = 0;
    while i < z_m.len() {
        if z_m[i].is_nan() {
            i += 1;
            continue;
        }
        let j = z_m[i..]
            .iter()
            .position(|v| v.is_nan())
            .map_or(z_m.len(), |p| i + p);
        if let Ok(r) = rectified_slope(&z_m[i..j], dx_m) {
            rs[i..i + r.len()].copy_from_slice(&r);
            rs[i + r.len()..j].fill(NO_VALUE);
        }
        i = j;
    }
    Ok(rs)
}

/// The mean of `rs[a..b]` ×1000 (m/km), the run-end samples without a
/// value left out; `None` when a sample is missing.
fn mean_m_km(rs: &[f64], a: usize, b: usize) -> Option<f64> {
    let s = &rs[a.min(rs.len())..b.min(rs.len())];
    if s.iter().any(|v| v.is_nan()) {
        return None;
    }
    let (sum, n) = s
        .iter()
        .filter(|v| **v >= 0.0)
        .fold((0.0, 0usize), |(t, n), v| (t + v, n + 1));
    (n > 0).then(|| 1e3 * sum / n as f64)
}

/// One stretch's indices: IRI per track, and MRI/HRI with a left and a right.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stretch {
    /// First station, m.
    pub start_m: f64,
    /// Last station, m.
    pub end_m: f64,
    /// Shorter than the segment length (the last one).
    pub partial: bool,
    /// A sample is missing: the indices are null.
    pub gap: bool,
    /// IRI of each track, m/km (`null` over a gap).
    pub iri_m_km: std::collections::BTreeMap<String, Option<f64>>,
    /// Mean of the left and right IRI, m/km.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mri_m_km: Option<f64>,
    /// IRI of the point-by-point mean of the left and right tracks, m/km.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hri_m_km: Option<f64>,
}

/// An area of localized roughness: window centres where the continuous
/// index exceeds the threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoughArea {
    /// The track.
    pub track: String,
    /// First window centre above the threshold, m.
    pub start_m: f64,
    /// Last window centre above the threshold, m.
    pub end_m: f64,
    /// `end_m − start_m`, m.
    pub length_m: f64,
    /// The largest continuous index in the area, m/km.
    pub peak_m_km: f64,
}

/// The continuous index of each track and its peak.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Continuous {
    /// Base length, m.
    pub base_length_m: f64,
    /// Peak continuous IRI of each track, m/km.
    pub peak_m_km: std::collections::BTreeMap<String, f64>,
    /// Station of the peak (window centre), m.
    pub peak_at_m: std::collections::BTreeMap<String, f64>,
}

/// One track's continuous index: its name, the window centres (m) and the
/// index at each (m/km; NaN where the window holds a gap).
pub type ContinuousSeries = (String, Vec<f64>, Vec<f64>);

/// The indices of a profile (see the `iri` command).
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    /// Track names.
    pub tracks: Vec<String>,
    /// The whole profile.
    pub overall: Stretch,
    /// Fixed segments from the first station.
    pub segments: Vec<Stretch>,
    /// The continuous index, when a base length is given.
    pub continuous: Option<Continuous>,
    /// Areas of localized roughness, when a threshold is given.
    pub localized: Vec<RoughArea>,
    /// The continuous index of each track: name, window centres (m), m/km.
    pub continuous_series: Option<Vec<ContinuousSeries>>,
}

/// The fewest samples a fixed segment or a continuous base may hold.
pub const MIN_SAMPLES_PER_LENGTH: f64 = 10.0;

/// Refuses a segment or base of fewer than [`MIN_SAMPLES_PER_LENGTH`]
/// samples (an index per sample is noise, and a 10 km profile would make
/// millions of segments) and a threshold that is not positive.
fn check_lengths(
    dx: f64,
    segment_m: Option<f64>,
    base_m: Option<f64>,
    threshold_m_km: Option<f64>,
) -> Result<()> {
    for (key, v) in [("segment", segment_m), ("continuous", base_m)] {
        if let Some(l) = v {
            crate::error::positive(key, l)?;
            if l < MIN_SAMPLES_PER_LENGTH * dx * (1.0 - 1e-9) {
                return Err(Error::invalid(
                    key,
                    format!(
                        "{l} m is fewer than {MIN_SAMPLES_PER_LENGTH} samples of {dx} m; give at least {} m",
                        MIN_SAMPLES_PER_LENGTH * dx
                    ),
                ));
            }
        }
    }
    if let Some(t) = threshold_m_km {
        crate::error::positive("alr", t)?;
    }
    Ok(())
}

/// Computes the indices of `p`: segments of `segment_m` (none if `None`),
/// a continuous index over `base_m`, areas above `threshold_m_km`.
pub fn indices(
    p: &MeasuredProfile,
    segment_m: Option<f64>,
    base_m: Option<f64>,
    threshold_m_km: Option<f64>,
) -> Result<Indices> {
    p.validate("input")?;
    let dx = p.dx_m;
    check_lengths(dx, segment_m, base_m, threshold_m_km)?;
    // The sample interval the Golden Car needs (ASTM E1926).
    super::iri::GoldenCar::new(dx).map_err(|e| Error::invalid("input", e.to_string()))?;
    let mut series: Vec<(String, Vec<f64>)> = Vec::new();
    for t in &p.tracks {
        series.push((t.name.clone(), rectified_slope_with_gaps(&t.z_m, dx)?));
    }
    let lr = p.track("left").ok().zip(p.track("right").ok());
    let hri_rs = match lr {
        Some((l, r)) => {
            let mean: Vec<f64> = l
                .z_m
                .iter()
                .zip(&r.z_m)
                .map(|(a, b)| 0.5 * (a + b))
                .collect();
            Some(rectified_slope_with_gaps(&mean, dx)?)
        }
        None => None,
    };
    let stretch = |a: usize, b: usize, partial: bool| {
        let mut iri = std::collections::BTreeMap::new();
        for (name, rs) in &series {
            iri.insert(name.clone(), mean_m_km(rs, a, b));
        }
        let gap = iri.values().any(|v| v.is_none());
        let (mri, hri) = match (lr, &hri_rs) {
            (Some((l, r)), Some(h)) => (
                iri[&l.name].zip(iri[&r.name]).map(|(x, y)| 0.5 * (x + y)),
                mean_m_km(h, a, b),
            ),
            _ => (None, None),
        };
        Stretch {
            start_m: p.start_m + a as f64 * dx,
            end_m: p.start_m + (b.min(p.len()) - 1) as f64 * dx,
            partial,
            gap,
            iri_m_km: iri,
            mri_m_km: mri,
            hri_m_km: hri,
        }
    };
    let n = p.len();
    let overall = stretch(0, n, false);
    let mut segments = Vec::new();
    if let Some(l) = segment_m {
        crate::error::positive("segment", l)?;
        let per = ((l / dx).round() as usize).max(1);
        let mut a = 0;
        while a < n.saturating_sub(1) {
            let b = (a + per).min(n);
            segments.push(stretch(a, b, b - a < per));
            a = b;
        }
    }
    let mut continuous = None;
    let mut continuous_series = None;
    let mut localized = Vec::new();
    if let Some(base) = base_m {
        crate::error::positive("continuous", base)?;
        let w = ((base / dx).round() as usize).max(1);
        if w >= n {
            return Err(Error::invalid(
                "continuous",
                format!("a base length of {base} m is longer than the profile"),
            ));
        }
        let centres: Vec<f64> = (0..n - w)
            .map(|a| p.start_m + (a as f64 + 0.5 * w as f64) * dx)
            .collect();
        let mut peak = std::collections::BTreeMap::new();
        let mut peak_at = std::collections::BTreeMap::new();
        for (name, rs) in &series {
            // Running mean over w samples from prefix sums (O(n)): the sum of
            // the valid slopes, their count and the count of gaps.
            let mut sum = vec![0.0; n + 1];
            let mut cnt = vec![0usize; n + 1];
            let mut gaps = vec![0usize; n + 1];
            for (j, v) in rs.iter().enumerate().take(n) {
                let valid = *v >= 0.0;
                sum[j + 1] = sum[j] + if valid { *v } else { 0.0 };
                cnt[j + 1] = cnt[j] + usize::from(valid);
                gaps[j + 1] = gaps[j] + usize::from(v.is_nan());
            }
            let c: Vec<f64> = (0..n - w)
                .map(|a| {
                    let (b, k) = (a + w, cnt[a + w] - cnt[a]);
                    if gaps[b] > gaps[a] || k == 0 {
                        f64::NAN
                    } else {
                        1e3 * (sum[b] - sum[a]) / k as f64
                    }
                })
                .collect();
            let (k, v) = c.iter().enumerate().filter(|(_, v)| v.is_finite()).fold(
                (0, f64::NEG_INFINITY),
                |b, (k, &v)| if v > b.1 { (k, v) } else { b },
            );
            if v.is_finite() {
                peak.insert(name.clone(), v);
                peak_at.insert(name.clone(), centres[k]);
            }
            continuous_series.get_or_insert_with(Vec::new).push((
                name.clone(),
                centres.clone(),
                c.clone(),
            ));
            if let Some(th) = threshold_m_km {
                let mut k = 0;
                while k < c.len() {
                    if c[k] > th {
                        let j = c[k..]
                            .iter()
                            .position(|v| v.is_nan() || *v <= th)
                            .map_or(c.len(), |q| k + q);
                        let pk = c[k..j].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                        localized.push(RoughArea {
                            track: name.clone(),
                            start_m: centres[k],
                            end_m: centres[j - 1],
                            length_m: centres[j - 1] - centres[k],
                            peak_m_km: pk,
                        });
                        k = j;
                    } else {
                        k += 1;
                    }
                }
            }
        }
        continuous = Some(Continuous {
            base_length_m: w as f64 * dx,
            peak_m_km: peak,
            peak_at_m: peak_at,
        });
    } else if threshold_m_km.is_some() {
        return Err(Error::invalid("alr", "needs `continuous` BASE (e.g. 25ft)"));
    }
    Ok(Indices {
        tracks: p.tracks.iter().map(|t| t.name.clone()).collect(),
        overall,
        segments,
        continuous,
        localized,
        continuous_series,
    })
}

/// A rolling straightedge of `length_m` on two wheels: at each position the
/// deviation of the profile at the midpoint from the chord joining its two
/// ends (positive: the profile above the chord). Returns the largest
/// |deviation| (m) and the midpoint station (m) for each track; gaps skip
/// the positions they touch.
pub fn straightedge(p: &MeasuredProfile, length_m: f64) -> Result<Vec<(String, f64, f64)>> {
    chord_deviation(p, length_m, "straightedge", f64::abs)
}

/// The largest rise of the profile above a chord of `length_m` at the
/// chord's midpoint (a bump; 0 at no station where every midpoint lies on
/// or below its chord), m, and its station, m, for each track: the rolling
/// straightedge's deviation with its sign kept.
pub fn chord_rise(p: &MeasuredProfile, length_m: f64) -> Result<Vec<(String, f64, f64)>> {
    chord_deviation(p, length_m, "chord length", |d| d)
}

/// A straightedge of `length_m` laid on the profile anywhere (FHWA's
/// bridge-deck check): at each position the bar rests on the upper hull of
/// the samples under it, on the hull's edge below its middle, and the gap
/// is the bar's height above the profile. Returns the largest gap, m, and
/// the station of the bar's middle where it is, for each track (0 at no
/// station where the bar lies on the profile everywhere); positions over a
/// gap in the data are skipped.
pub fn straightedge_gap(p: &MeasuredProfile, length_m: f64) -> Result<Vec<(String, f64, f64)>> {
    let mut hull: Vec<usize> = Vec::new();
    largest_over_bars(p, length_m, "straightedge length", |under| {
        if under.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        resting_gap(under, under.len() / 2, &mut hull)
    })
}

/// The largest gap under a bar resting on the samples `z` (equally spaced)
/// with its middle over sample `mid`: the upper hull (Andrew's monotone
/// chain, in `hull`), its edge from the last vertex at or before `mid` to
/// the next — the line of an upper hull's edge lies on or above every
/// sample — and the bar's height above each sample.
fn resting_gap(z: &[f64], mid: usize, hull: &mut Vec<usize>) -> f64 {
    hull.clear();
    for k in 0..z.len() {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // b is under the line from a to k (or on it): not on the upper hull.
            let cross = (b - a) as f64 * (z[k] - z[a]) - (k - a) as f64 * (z[b] - z[a]);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(k);
    }
    let e = hull.partition_point(|&v| v <= mid).clamp(1, hull.len() - 1);
    let (a, b) = (hull[e - 1], hull[e]);
    let slope = (z[b] - z[a]) / (b - a) as f64;
    (0..z.len())
        .map(|k| z[a] + slope * (k as f64 - a as f64) - z[k])
        .fold(0.0, f64::max)
}

/// The largest `score` of the midpoint's deviation from the chord of
/// `length_m` (the deviation of that score), and where, per track.
fn chord_deviation(
    p: &MeasuredProfile,
    length_m: f64,
    what: &str,
    score: fn(f64) -> f64,
) -> Result<Vec<(String, f64, f64)>> {
    largest_over_bars(p, length_m, what, |under| {
        let w = under.len() - 1;
        score(under[w / 2] - 0.5 * (under[0] + under[w]))
    })
}

/// The largest `score` of the samples under a bar of `length_m` (an even
/// number of intervals, ends included) at every position, and the station
/// of the bar's middle there, per track: 0 at no station when no score is
/// above 0 (a NaN score — a gap in the data — is skipped). `what` names
/// the length in messages.
fn largest_over_bars(
    p: &MeasuredProfile,
    length_m: f64,
    what: &str,
    mut score: impl FnMut(&[f64]) -> f64,
) -> Result<Vec<(String, f64, f64)>> {
    crate::error::positive(what, length_m)?;
    let w = ((length_m / p.dx_m / 2.0).round() as usize).max(1) * 2;
    if w >= p.len() {
        return Err(Error::invalid(
            what,
            format!("{length_m} m is longer than the profile"),
        ));
    }
    Ok(p.tracks
        .iter()
        .map(|t| {
            let z = &t.z_m;
            let (mut best, mut at) = (0.0, f64::NAN);
            for i in 0..z.len() - w {
                let d = score(&z[i..=i + w]);
                if d > best {
                    best = d;
                    at = p.start_m + (i + w / 2) as f64 * p.dx_m;
                }
            }
            (t.name.clone(), best, at)
        })
        .collect())
}

/// A defect of the TxDOT-style check: where the deviation exceeds the limit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Defect {
    /// First and last station over the limit, m.
    pub start_m: f64,
    /// Last station over the limit, m.
    pub end_m: f64,
    /// The largest |deviation| in it, m (positive: a bump, the sign kept in `deviation_m`).
    pub max_abs_deviation_m: f64,
    /// The deviation of largest magnitude, with its sign, m.
    pub deviation_m: f64,
    /// Where it is, m.
    pub at_m: f64,
}

/// The TxDOT-style surface test (Tex-1001-S's localized-roughness check, in
/// spirit): the mean of the left and right profiles (or the only track)
/// minus its centred moving average over `base_m` (25 ft), and the
/// stretches where its magnitude exceeds `limit_m` (150 mils = 3.81 mm).
/// Returns the defects and the largest |deviation| with its station.
pub fn moving_average_defects(
    p: &MeasuredProfile,
    base_m: f64,
    limit_m: f64,
) -> Result<(Vec<Defect>, f64, f64)> {
    p.validate("input")?;
    crate::error::positive("txdot_base", base_m)?;
    crate::error::positive("txdot_limit", limit_m)?;
    let z: Vec<f64> = match (p.track("left"), p.track("right")) {
        (Ok(l), Ok(r)) => l
            .z_m
            .iter()
            .zip(&r.z_m)
            .map(|(a, b)| 0.5 * (a + b))
            .collect(),
        _ => p.tracks[0].z_m.clone(),
    };
    let n = z.len();
    let h = ((base_m / p.dx_m / 2.0).round() as usize).max(1);
    if 2 * h + 1 > n {
        return Err(Error::invalid(
            "txdot_base",
            format!("{base_m} m is longer than the profile"),
        ));
    }
    let mut pre = vec![0.0; n + 1];
    let mut gaps = vec![0usize; n + 1];
    for j in 0..n {
        pre[j + 1] = pre[j] + if z[j].is_nan() { 0.0 } else { z[j] };
        gaps[j + 1] = gaps[j] + usize::from(z[j].is_nan());
    }
    let mut dev = vec![f64::NAN; n];
    for (k, d) in dev.iter_mut().enumerate().take(n - h).skip(h) {
        let (a, b) = (k - h, k + h + 1);
        if gaps[b] == gaps[a] {
            *d = z[k] - (pre[b] - pre[a]) / (b - a) as f64;
        }
    }
    let at = |k: usize| p.start_m + k as f64 * p.dx_m;
    let (mut worst, mut worst_at) = (0.0f64, f64::NAN);
    let mut defects = Vec::new();
    let mut k = 0;
    while k < n {
        let d = dev[k];
        if d.is_finite() && d.abs() > worst {
            worst = d.abs();
            worst_at = at(k);
        }
        if d.is_finite() && d.abs() > limit_m {
            let mut j = k;
            let (mut big, mut big_at) = (d, k);
            while j + 1 < n && dev[j + 1].is_finite() && dev[j + 1].abs() > limit_m {
                j += 1;
                if dev[j].abs() > big.abs() {
                    big = dev[j];
                    big_at = j;
                }
                if dev[j].abs() > worst {
                    worst = dev[j].abs();
                    worst_at = at(j);
                }
            }
            defects.push(Defect {
                start_m: at(k),
                end_m: at(j),
                max_abs_deviation_m: big.abs(),
                deviation_m: big,
                at_m: at(big_at),
            });
            k = j + 1;
        } else {
            k += 1;
        }
    }
    Ok((defects, worst, worst_at))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straightedge laid on known shapes (10 ft bar, 1 cm samples): over
    /// a step of h it overhangs the lower side by h; on a 2 m plateau of h
    /// its ends hang h above the road; over a 1 m dip of d it bridges it,
    /// d above the bottom; in a sag z = c·x² it rests on both ends, c·(L/2)²
    /// above the middle; on a crest z = −c·x² it rests on the top, its ends
    /// c·(L/2)² above the road.
    #[test]
    fn a_straightedge_rests_on_the_high_points() {
        let dx: f64 = 0.01;
        let (l, h, c): (f64, f64, f64) = (3.048, 0.01, 0.002);
        let half = (l / dx / 2.0).round() * dx;
        let gap = |f: &dyn Fn(f64) -> f64| {
            let p = MeasuredProfile {
                start_m: -20.0,
                dx_m: dx,
                tracks: vec![crate::measured::Track {
                    name: "t".into(),
                    z_m: (0..=4000).map(|i| f(-20.0 + i as f64 * dx)).collect(),
                }],
                title: String::new(),
                metadata: Vec::new(),
            };
            straightedge_gap(&p, l).unwrap()[0].1
        };
        let step = gap(&|x| if x < 0.0 { h } else { 0.0 });
        assert!((step - h).abs() < 1e-12, "{step}");
        let plateau = gap(&|x| if x.abs() < 1.0 { h } else { 0.0 });
        assert!((plateau - h).abs() < 1e-12, "{plateau}");
        let dip = gap(&|x| if x.abs() < 0.5 { -h } else { 0.0 });
        assert!((dip - h).abs() < 1e-12, "{dip}");
        // Any chord of a parabola has its midpoint c·(L/2)² below it.
        let sag = gap(&|x| c * x * x);
        assert!((sag - c * half * half).abs() < 1e-12, "{sag}");
        let crest = gap(&|x| -c * x * x);
        assert!((crest / (c * half * half) - 1.0).abs() < 0.01, "{crest}");
    }
    use crate::measured::Track;

    /// A box bump of height b, 101 samples (1 m at dx = 0.01 m) on a flat
    /// road, against a 25 ft moving average (2·381 + 1 = 763 samples): at
    /// its centre the average holds the whole bump, so the deviation is
    /// b·(1 − 101/763).
    #[test]
    fn moving_average_check_of_a_box_bump() {
        let (dx, b) = (0.01, 0.006);
        let z: Vec<f64> = (0..5000)
            .map(|k| if (2000..=2100).contains(&k) { b } else { 0.0 })
            .collect();
        let p = profile(z, dx);
        let (defects, worst, at) = moving_average_defects(&p, 7.62, 150.0 * 0.0254e-3).unwrap();
        let want = b * (1.0 - 101.0 / 763.0);
        assert!((worst - want).abs() < 1e-12, "{worst} vs {want}");
        assert!((at - 20.0).abs() <= 0.5 + 1e-9, "{at}");
        assert_eq!(defects.len(), 1);
        let d = &defects[0];
        assert!(
            (d.start_m - 20.0).abs() < 1e-9 && (d.end_m - 21.0).abs() < 1e-9,
            "{d:?}"
        );
        // A bump below the limit is no defect.
        let small: Vec<f64> = (0..5000)
            .map(|k| {
                if (2000..=2100).contains(&k) {
                    0.003
                } else {
                    0.0
                }
            })
            .collect();
        let (defects, _, _) = moving_average_defects(&profile(small, dx), 7.62, 3.81e-3).unwrap();
        assert!(defects.is_empty());
    }

    fn profile(z: Vec<f64>, dx: f64) -> MeasuredProfile {
        MeasuredProfile {
            start_m: 0.0,
            dx_m: dx,
            tracks: vec![Track {
                name: "left".into(),
                z_m: z,
            }],
            title: String::new(),
            metadata: Vec::new(),
        }
    }

    #[test]
    fn straightedge_of_a_bump_and_a_step() {
        let dx = 0.01;
        // A triangular bump 5 mm high and 0.6 m long at 20 m: a 3.048 m (10 ft)
        // straightedge centred on it rests on flat road at both ends, so the
        // deviation at the midpoint is the bump's height, at 20 m.
        let z: Vec<f64> = (0..4000)
            .map(|i| {
                let x = i as f64 * dx;
                (0.005 * (1.0 - (x - 20.0).abs() / 0.3)).max(0.0)
            })
            .collect();
        let r = straightedge(&profile(z, dx), 3.048).unwrap();
        assert!((r[0].1 - 0.005).abs() < 1e-12, "{}", r[0].1);
        assert!((r[0].2 - 20.0).abs() < 1e-9);
        // A step of h: with the step between the ends, the midpoint is h/2
        // from the chord.
        let h = 0.008;
        let z: Vec<f64> = (0..4000).map(|i| if i >= 2000 { h } else { 0.0 }).collect();
        let r = straightedge(&profile(z, dx), 3.048).unwrap();
        assert!((r[0].1 - h / 2.0).abs() < 1e-12, "{}", r[0].1);
    }

    #[test]
    fn continuous_index_of_a_step_and_localized_roughness() {
        // A step of h on a flat road accumulates ∫RS dx ≈ 3.44·h in all (the
        // IRI tests), spread over the Golden Car's decay (≈ 1/(ζ·ω) = 0.33 s,
        // 7 m at 80 km/h): a 7.62 m window can hold at most all of it,
        // 3.44·h/7.62 m, and holds most of it. The peak must equal the
        // largest centred window mean of the rectified slope computed
        // directly, and the step is the only area above half the peak.
        let dx = 0.025;
        let h = 0.01;
        let n = (200.0 / dx) as usize;
        let z: Vec<f64> = (0..n)
            .map(|i| if i as f64 * dx >= 100.0 { h } else { 0.0 })
            .collect();
        let p = profile(z.clone(), dx);
        let bound = 3.44 * h / 7.625 * 1e3;
        let rs = super::super::iri::rectified_slope(&z, dx).unwrap();
        let w = (7.62 / dx).round() as usize;
        let direct = (0..rs.len() - w)
            .map(|a| 1e3 * rs[a..a + w].iter().sum::<f64>() / w as f64)
            .fold(0.0, f64::max);
        let ix = indices(&p, None, Some(7.62), Some(0.5 * direct)).unwrap();
        let c = ix.continuous.unwrap();
        let peak = c.peak_m_km["left"];
        assert!(
            (peak / direct - 1.0).abs() < 1e-9,
            "peak {peak} vs direct {direct}"
        );
        assert!(
            peak <= bound * 1.005 && peak > 0.6 * bound,
            "peak {peak}, bound {bound}"
        );
        assert!((c.peak_at_m["left"] - 100.0).abs() < 7.62);
        assert_eq!(ix.localized.len(), 1);
        let a = &ix.localized[0];
        assert!(a.start_m < 100.0 && a.end_m > 100.0, "{a:?}");
    }
}
