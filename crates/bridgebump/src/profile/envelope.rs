//! Tire enveloping (docs/model.md §2.4): the road a tire's contact point
//! follows is not the profile itself. A `footprint` averages the profile
//! over the contact length; a `rolling-circle` is the path of the lowest
//! point of a rigid wheel rolling on it. Both turn a profile into another
//! piecewise-linear profile that the exact solver drives over.
//!
//! Where the enveloped road is curved (a parabola of the footprint at a
//! slope change, a circular arc of the rolling wheel at an edge) it is
//! tabulated so finely that the chords deviate from the curve by at most
//! [`CHORD_TOLERANCE_M`] in height and [`CHORD_SLOPE_TOLERANCE`] in slope
//! (the tire damper feels the slope: `c_t·v·Δslope`).

use super::{Break, Profile};
use crate::error::{Error, Result};

/// The largest distance between a tabulated chord and the curved enveloped
/// road it replaces, m (1 µm: a thousandth of the smallest step of interest).
pub const CHORD_TOLERANCE_M: f64 = 1e-6;

/// The largest difference between a chord's slope and the slope of the
/// curved enveloped road at the chord's ends, m/m. The tire damper turns a
/// slope error into a force error of at most `c_t·v·Δslope`: on the paper's
/// truck (c_t = 3 kN·s/m at the rear) at 120 km/h, 2 N, 4e-5 of its static
/// load; tested within 3e-5 of the peak force against the arc in closed
/// form (docs/testing.md). A step of 50 mm under a wheel of 0.5 m then
/// takes about 16 000 chords.
pub const CHORD_SLOPE_TOLERANCE: f64 = 2e-5;

/// Chords shorter than this are not halved for their slope alone, m: at a
/// kink of the enveloped road (where a rolling wheel meets a second point)
/// no chord has the slopes of both sides, and this brackets the kink to
/// 1 nm (a crossing of 3e-11 s at 120 km/h).
const SHORTEST_CHORD_M: f64 = 1e-9;

/// How the tire meets the road (docs/model.md §2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Envelope {
    /// A point contact: the profile itself (the paper's model).
    Point,
    /// The profile averaged over a contact length.
    Footprint {
        /// Contact (footprint) length, m.
        length_m: f64,
    },
    /// The path of a rigid wheel of this radius rolling over the profile.
    RollingCircle {
        /// Wheel radius, m.
        radius_m: f64,
    },
}

impl Envelope {
    /// Parses `point`, `footprint` or `rolling-circle` with the lengths to use.
    pub fn parse(what: &str, s: &str, footprint_length_m: f64, tire_radius_m: f64) -> Result<Self> {
        match s {
            "point" => Ok(Envelope::Point),
            "footprint" => Ok(Envelope::Footprint {
                length_m: crate::error::positive("footprint_length_m", footprint_length_m)?,
            }),
            "rolling-circle" => Ok(Envelope::RollingCircle {
                radius_m: crate::error::positive("tire_radius_m", tire_radius_m)?,
            }),
            _ => Err(Error::invalid(
                what,
                format!("expected 'point', 'footprint' or 'rolling-circle', got '{s}'"),
            )),
        }
    }

    /// `point`, `footprint` or `rolling-circle`.
    pub fn name(self) -> &'static str {
        match self {
            Envelope::Point => "point",
            Envelope::Footprint { .. } => "footprint",
            Envelope::RollingCircle { .. } => "rolling-circle",
        }
    }

    /// In words, with lengths formatted by `len` (e.g. `footprint of 0.3 m`).
    pub fn describe(self, len: impl Fn(f64) -> String) -> String {
        match self {
            Envelope::Point => "point contact".to_string(),
            Envelope::Footprint { length_m } => format!("footprint of {}", len(length_m)),
            Envelope::RollingCircle { radius_m } => {
                format!("rolling circle of radius {}", len(radius_m))
            }
        }
    }

    /// The enveloped profile, its chords within `tol_m` of the curved road
    /// in height and within `slope_tol` of its slope (see the module).
    pub fn apply_with(self, p: &Profile, tol_m: f64, slope_tol: f64) -> Profile {
        match self {
            Envelope::Point => p.clone(),
            Envelope::Footprint { length_m } => footprint(p, length_m, tol_m, slope_tol),
            Envelope::RollingCircle { radius_m } => rolling_circle(p, radius_m, tol_m, slope_tol),
        }
    }

    /// The enveloped profile to [`CHORD_TOLERANCE_M`] and
    /// [`CHORD_SLOPE_TOLERANCE`]: an idealised road.
    pub fn apply(self, p: &Profile) -> Profile {
        self.apply_with(p, CHORD_TOLERANCE_M, CHORD_SLOPE_TOLERANCE)
    }

    /// The enveloped profile to [`CHORD_TOLERANCE_M`] in height only: a
    /// measured road, which is then simplified to a coarser height
    /// tolerance (docs/model.md §7.3) that would drop the chords a slope
    /// bound adds.
    pub fn apply_to_measured(self, p: &Profile) -> Profile {
        self.apply_with(p, CHORD_TOLERANCE_M, f64::INFINITY)
    }
}

/// `∫ z dx` from the first breakpoint to `x` (the profile's exact integral:
/// piecewise quadratic), with the prefix integrals `pre` at the breakpoints;
/// `j` is `x`'s piece ([`Profile::piece_at`]).
fn integral(p: &Profile, pre: &[f64], x: f64, j: usize) -> f64 {
    let (x0, _, z0, slope) = p.piece(j);
    if j == 0 {
        let d = x - p.breaks[0].x_m;
        return z0 * d + 0.5 * slope * d * d;
    }
    let d = x - x0;
    pre[j - 1] + z0 * d + 0.5 * slope * d * d
}

/// [`Profile::piece_at`] for queries that never decrease: the piece found
/// last is where the search resumes (O(1) a query on average).
struct Cursor<'a> {
    p: &'a Profile,
    j: usize,
}

impl Cursor<'_> {
    fn piece_at(&mut self, x: f64) -> usize {
        let b = &self.p.breaks;
        if self.j > 0 && b[self.j - 1].x_m > x {
            self.j = self.p.piece_at(x);
        }
        while self.j < b.len() && b[self.j].x_m <= x {
            self.j += 1;
        }
        self.j
    }
}

fn prefix(p: &Profile) -> Vec<f64> {
    let mut pre = vec![0.0; p.breaks.len()];
    for j in 1..p.breaks.len() {
        let (a, b) = (p.breaks[j - 1], p.breaks[j]);
        pre[j] = pre[j - 1] + 0.5 * (a.z_after_m + b.z_before_m) * (b.x_m - a.x_m);
    }
    pre
}

/// A profile through the points `(x, z)` (increasing x; a repeated x is
/// dropped) of a continuous enveloped road, keeping the original slopes
/// beyond the ends and the pavement start.
fn tabulated(p: &Profile, points: impl IntoIterator<Item = (f64, f64)>) -> Profile {
    let mut breaks: Vec<Break> = Vec::new();
    for (x, z) in points {
        if breaks.last().is_some_and(|b: &Break| x <= b.x_m) {
            continue;
        }
        breaks.push(Break {
            x_m: x,
            z_before_m: z,
            z_after_m: z,
        });
    }
    let mut out = Profile {
        breaks,
        slope_before: p.slope_before,
        slope_after: p.slope_after,
        pavement_from_x_m: None,
    };
    if let Some(xp) = p.pavement_from_x_m {
        out.set_pavement_from(xp);
    }
    out
}

/// Points `a < … < b` splitting `[a, b]` into `n` equal parts (a included, b not).
fn split(a: f64, b: f64, n: usize, out: &mut Vec<f64>) {
    for j in 0..n {
        out.push(a + (b - a) * j as f64 / n as f64);
    }
}

/// The footprint envelope: `e(x) = (1/L)·∫ z` over `[x − L/2, x + L/2]`.
/// A jump becomes a ramp of length L (exact); a slope change becomes a
/// parabola over L, tabulated so that each chord is within `tol_m` of it
/// in height and within `slope_tol` of its slope at the chord's ends.
pub fn footprint(p: &Profile, length_m: f64, tol_m: f64, slope_tol: f64) -> Profile {
    let pre = prefix(p);
    let half = 0.5 * length_m;
    // The points are tabulated in increasing x: both ends of the footprint
    // move forward, so each keeps a cursor.
    let (mut ahead, mut behind) = (Cursor { p, j: 0 }, Cursor { p, j: 0 });
    let mut e = |x: f64| {
        let (xa, xb) = (x + half, x - half);
        (integral(p, &pre, xa, ahead.piece_at(xa)) - integral(p, &pre, xb, behind.piece_at(xb)))
            / length_m
    };
    // Between consecutive knots x_b ± L/2 the envelope is a parabola. The
    // knots are two increasing runs, which the stable sort merges in one
    // linear pass.
    let mut knots: Vec<f64> = p.breaks.iter().map(|b| b.x_m - half).collect();
    knots.extend(p.breaks.iter().map(|b| b.x_m + half));
    knots.sort_by(f64::total_cmp);
    // Knots of a regularly sampled profile fall on its own samples (x ± L/2
    // a whole number of intervals away): merge those that rounding separates.
    let merge = 1e-9 * length_m;
    knots.dedup_by(|a, b| (*a - *b).abs() <= merge);
    // dz/dx at x (x is never a breakpoint here: the midpoint of a knot interval).
    let (mut right, mut left) = (Cursor { p, j: 0 }, Cursor { p, j: 0 });
    let mut xs = Vec::with_capacity(knots.len() * 4);
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let m = 0.5 * (a + b);
        let slope_r = p.piece(right.piece_at(m + half)).3;
        let slope_l = p.piece(left.piece_at(m - half)).3;
        let curv = (slope_r - slope_l) / length_m;
        // A parabola of curvature κ over h deviates from its chord by κh²/8
        // in height and by κh/2 in slope at the chord's ends.
        let h = b - a;
        let by_height = (curv.abs() * h * h / (8.0 * tol_m)).sqrt();
        let by_slope = curv.abs() * h / (2.0 * slope_tol);
        let n = (by_height.max(by_slope).ceil() as usize).max(1);
        split(a, b, n, &mut xs);
    }
    xs.push(*knots.last().expect("a profile has a breakpoint"));
    tabulated(p, xs.into_iter().map(|x| (x, e(x))))
}

/// The rolling-circle envelope: the height of the lowest point of a wheel
/// of radius R resting on the profile, `e(x) = max_{|u|≤R} z(x+u) +
/// √(R² − u²) − R`, evaluated exactly (each straight piece's tangent point
/// and every breakpoint's one-sided heights) with its slope, tabulated
/// within R of every breakpoint at a spacing whose chord of an arc of
/// radius R is within `tol_m` (√(8·R·tol)), each chord halved where its
/// midpoint or quarter points are farther than `tol_m` from the path, or
/// its slope differs from the path's at either end by more than
/// `slope_tol` (down to [`SHORTEST_CHORD_M`]: the kinks where the wheel
/// meets a second point). On a straight piece of slope m it is the line
/// raised by `R·(√(1+m²) − 1)`.
pub fn rolling_circle(p: &Profile, radius_m: f64, tol_m: f64, slope_tol: f64) -> Profile {
    let r = radius_m;
    let e = |x: f64| wheel_path(p, r, x);
    let step = (8.0 * r * tol_m).sqrt();
    let mut grid = Vec::new();
    let mut last_end = f64::NEG_INFINITY;
    for br in &p.breaks {
        let (a, c) = ((br.x_m - r).max(last_end), br.x_m + r);
        if c <= a {
            continue;
        }
        let n = ((c - a) / step).ceil() as usize;
        split(a, c, n.max(1), &mut grid);
        last_end = c;
    }
    grid.push(last_end);
    let tol = Chord {
        height_m: tol_m,
        slope: slope_tol,
    };
    // Each point's height and slope, evaluated once: the points the
    // refinement keeps carry their heights.
    let mut points = Vec::with_capacity(grid.len() * 2);
    let mut at_a = (grid[0], e(grid[0]));
    for &b in &grid[1..] {
        let at_b = (b, e(b));
        tol.refine(&e, at_a, at_b, 0, &mut points);
        at_a = at_b;
    }
    points.push((at_a.0, at_a.1.0));
    // The slopes beyond the ends keep their offset R·(√(1+m²) − 1).
    tabulated(p, points)
}

/// The rolling wheel's path at `x` and its slope: the highest of the
/// wheel's rests on the pieces within R (a tangent point on a piece's
/// face, or a piece's end under the rim).
fn wheel_path(p: &Profile, r: f64, x: f64) -> (f64, f64) {
    let b = &p.breaks;
    let (lo, hi) = (x - r, x + r);
    let j0 = b.partition_point(|br| br.x_m <= lo);
    let j1 = b.partition_point(|br| br.x_m < hi);
    let mut best = (f64::NEG_INFINITY, 0.0);
    let mut offer = |v: (f64, f64)| {
        if v.0 > best.0 {
            best = v;
        }
    };
    for j in j0..=j1 {
        let (xa, xb, za, m) = p.piece(j);
        let xref = if xa.is_finite() { xa } else { xb };
        let line = |s: f64| za + m * (s - xref);
        // Tangent point of the circle on this face: the path is the face
        // raised by R(√(1+m²) − 1), of the face's slope.
        let s = x + m * r / (1.0 + m * m).sqrt();
        if s >= xa.max(lo) && s <= xb.min(hi) {
            offer((line(x) + r * ((1.0 + m * m).sqrt() - 1.0), m));
        }
        // The rim on the piece's ends: a fixed point (s, z) gives
        // z + √(R² − (s − x)²) − R, of slope (s − x)/√(R² − (s − x)²); an
        // end clipped to the window's edge moves with the wheel (slope m).
        for (s, fixed) in [(xa.max(lo), xa >= lo), (xb.min(hi), xb <= hi)] {
            if s.is_finite() {
                let u = s - x;
                let c = (r * r - u * u).max(0.0).sqrt();
                let slope = if fixed && c > 0.0 { u / c } else { m };
                offer((line(s) + c - r, slope));
            }
        }
    }
    best
}

/// How closely chords follow a curved path: height, m, and slope, m/m.
struct Chord {
    height_m: f64,
    slope: f64,
}

impl Chord {
    /// Appends `(a, height at a)` and the points that split `[a, b]` until
    /// each chord is within the tolerances (`e` gives the path's height and
    /// slope; `ea`, `eb` its values at the ends).
    fn refine(
        &self,
        e: &dyn Fn(f64) -> (f64, f64),
        (a, ea): (f64, (f64, f64)),
        (b, eb): (f64, (f64, f64)),
        depth: u32,
        xs: &mut Vec<(f64, f64)>,
    ) {
        let m = 0.5 * (a + b);
        let em = e(m);
        let (q1, q3) = (e(0.75 * a + 0.25 * b).0, e(0.25 * a + 0.75 * b).0);
        let off = (em.0 - 0.5 * (ea.0 + eb.0))
            .abs()
            .max((q1 - 0.75 * ea.0 - 0.25 * eb.0).abs())
            .max((q3 - 0.25 * ea.0 - 0.75 * eb.0).abs());
        let chord = (eb.0 - ea.0) / (b - a);
        let slope_off = (chord - ea.1).abs().max((chord - eb.1).abs());
        let split = off > self.height_m || (slope_off > self.slope && b - a > SHORTEST_CHORD_M);
        if split && depth < 60 {
            self.refine(e, (a, ea), (m, em), depth + 1, xs);
            self.refine(e, (m, em), (b, eb), depth + 1, xs);
        } else {
            xs.push((a, ea.0));
        }
    }
}

/// `p` with the breakpoints removed that lie within `tol_m` (vertically)
/// of the chord joining the kept ones around them (Ramer–Douglas–Peucker
/// on the polyline), keeping every jump and the pavement start: the road a
/// tire follows on a densely measured profile, with the breakpoints where
/// it bends.
pub fn simplified(p: &Profile, tol_m: f64) -> Profile {
    let b = &p.breaks;
    let n = b.len();
    if n < 3 {
        return p.clone();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    for (i, br) in b.iter().enumerate() {
        if br.z_before_m != br.z_after_m || Some(br.x_m) == p.pavement_from_x_m {
            keep[i] = true;
        }
    }
    let anchors: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
    // Positions and heights (left limits) by themselves: the scans below
    // read them contiguously.
    let xs: Vec<f64> = b.iter().map(|br| br.x_m).collect();
    let zs: Vec<f64> = b.iter().map(|br| br.z_before_m).collect();
    let mut stack: Vec<(usize, usize)> = anchors.windows(2).map(|w| (w[0], w[1])).collect();
    while let Some((a, c)) = stack.pop() {
        if c <= a + 1 {
            continue;
        }
        let (xa, za) = (xs[a], b[a].z_after_m);
        let (xc, zc) = (xs[c], zs[c]);
        let slope = (zc - za) / (xc - xa);
        let off = |i: usize| (zs[i] - (za + slope * (xs[i] - xa))).abs();
        // The largest distance (a reduction the compiler vectorises), then
        // where it first occurs only when the chord does not hold.
        let worst = (a + 1..c).map(off).fold(0.0f64, f64::max);
        if worst > tol_m {
            let at = (a + 1..c).find(|&i| off(i) == worst).unwrap_or(a + 1);
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, c));
        }
    }
    Profile {
        breaks: b
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(br, _)| *br)
            .collect(),
        slope_before: p.slope_before,
        slope_after: p.slope_after,
        pavement_from_x_m: p.pavement_from_x_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The footprint of a step is a ramp of the contact length (closed form).
    #[test]
    fn footprint_of_a_step_is_a_ramp() {
        let p = Profile::step(0.05, 0.0);
        let e = footprint(&p, 0.3, 1e-6, CHORD_SLOPE_TOLERANCE);
        for (x, want) in [
            (-0.2, 0.05),
            (-0.15, 0.05),
            (-0.05, 0.05 * (0.1 / 0.3)),
            (0.0, 0.025),
            (0.1, 0.0),
            (0.5, 0.0),
        ] {
            let want = if x > -0.15 && x < 0.15 {
                0.05 * (0.15 - x) / 0.3
            } else {
                want
            };
            assert!(
                (e.height_m(x) - want).abs() < 1e-15,
                "{x}: {} vs {want}",
                e.height_m(x)
            );
        }
        // A ramp: its two ends, and the pavement start at the joint.
        assert_eq!(e.breaks.len(), 3);
    }

    /// The largest difference between each chord's slope and `slope(x)`
    /// at its ends, over the chords longer than [`SHORTEST_CHORD_M`] that
    /// lie in `[from, to]`.
    fn worst_chord_slope(e: &Profile, (from, to): (f64, f64), slope: impl Fn(f64) -> f64) -> f64 {
        e.breaks
            .windows(2)
            .filter(|w| w[0].x_m >= from && w[1].x_m <= to)
            .filter(|w| w[1].x_m - w[0].x_m > SHORTEST_CHORD_M)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let chord = (b.z_before_m - a.z_after_m) / (b.x_m - a.x_m);
                // Just inside the chord: a one-sided slope at a kink.
                let inside = 1e-3 * (b.x_m - a.x_m);
                (chord - slope(a.x_m + inside))
                    .abs()
                    .max((chord - slope(b.x_m - inside)).abs())
            })
            .fold(0.0, f64::max)
    }

    /// The footprint of a slope kink is the parabola θ(x + L/2)²/(2L) over
    /// the footprint, to within the chord tolerance in height and the
    /// slope tolerance in slope (−θ(x + L/2)/L).
    #[test]
    fn footprint_of_a_kink_is_a_parabola() {
        let theta = 0.008;
        let l = 0.3;
        let p = Profile::slab(theta, 10.0, 0.0);
        for (tol, slope_tol) in [(1e-5, 1e-4), (1e-6, 1e-5), (1e-7, 1e-6)] {
            let e = footprint(&p, l, tol, slope_tol);
            let mut worst: f64 = 0.0;
            for k in 0..=300 {
                let x = -0.15 + 0.3 * k as f64 / 300.0;
                let exact = -theta * (x + 0.5 * l).powi(2) / (2.0 * l);
                worst = worst.max((e.height_m(x) - exact).abs());
            }
            assert!(worst <= tol * (1.0 + 1e-9), "tol {tol}: {worst}");
            let slope = |x: f64| -theta * (x + 0.5 * l).clamp(0.0, l) / l;
            let worst = worst_chord_slope(&e, (-0.15, 0.15), slope);
            assert!(worst <= slope_tol * (1.0 + 1e-6), "{slope_tol}: {worst}");
            // Not finer than it needs: the parabola's slope spans θ = 0.008.
            assert!(e.breaks.len() < 2 * (theta / slope_tol) as usize + 20);
        }
    }

    /// A rigid wheel rolling off a step of height h: its lowest point
    /// follows the arc √(R² − x²) − R + h from the edge to where the arc
    /// meets the lower road, x = √(R² − (R − h)²); the table converges at
    /// the chord tolerance, and its chords' slopes are within the slope
    /// tolerance of the arc's −x/√(R² − x²) (0 on the faces).
    #[test]
    fn rolling_circle_off_a_step_is_an_arc() {
        let (r, h) = (0.5, 0.05);
        let p = Profile::step(h, 0.0);
        let x_end = (r * r - (r - h) * (r - h)).sqrt();
        for (tol, slope_tol) in [(1e-5, 1e-4), (1e-6, 1e-5)] {
            let e = rolling_circle(&p, r, tol, slope_tol);
            let slope = |x: f64| {
                if x > 0.0 && x < x_end {
                    -x / (r * r - x * x).sqrt()
                } else {
                    0.0
                }
            };
            let worst = worst_chord_slope(&e, (-1.0, 1.0), slope);
            assert!(worst <= slope_tol * (1.0 + 1e-6), "{slope_tol}: {worst}");
            let mut worst: f64 = 0.0;
            for k in 0..=400 {
                let x = -0.1 + 0.5 * k as f64 / 400.0;
                let exact = if x <= 0.0 {
                    h
                } else if x < x_end {
                    (r * r - x * x).sqrt() - r + h
                } else {
                    0.0
                };
                worst = worst.max((e.height_m(x) - exact).abs());
            }
            assert!(worst <= tol * 1.01, "tol {tol}: {worst}");
        }
    }

    /// On a straight slope the wheel's lowest point is the line raised by
    /// R(√(1+m²) − 1).
    #[test]
    fn rolling_circle_on_a_slope_is_offset() {
        let p = Profile::from_points(&[(-5.0, 0.05), (5.0, -0.05)], "t").unwrap();
        let m: f64 = -0.01;
        let e = rolling_circle(&p, 0.5, 1e-6, CHORD_SLOPE_TOLERANCE);
        let want = 0.5 * ((1.0 + m * m).sqrt() - 1.0);
        assert!(
            (e.height_m(0.0) - want).abs() < 1e-12,
            "{}",
            e.height_m(0.0)
        );
    }
}
