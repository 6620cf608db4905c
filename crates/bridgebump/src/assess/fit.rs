//! The equivalent idealised approach of a measured profile (docs/model.md
//! §8.2): one joint least-squares fit of
//!
//! ```text
//! z(x) = a + b·x − u·H(x) − θ·clamp(x, 0, L′)
//! ```
//!
//! to the samples around the joint (x from the joint, positive away from the
//! bridge; H(x) = 1 for x ≥ 0): a grade line a + b·x, a step u at the joint
//! (the paper's Case I) and an approach slab of slope θ over L′ (Case II).
//! For a given L′ the model is linear in (a, b, u, θ); L′ is searched at
//! every sample in the stated range (normal equations from prefix sums, O(1)
//! a candidate) and refined between the neighbours of the best one by golden
//! section on the directly summed squared residual.

use crate::error::{Error, Result};
use nalgebra::{Matrix4, Vector4};

/// The fitted shape.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShapeFit {
    /// Height of the grade line at the joint, m.
    pub a_m: f64,
    /// Grade b (dz/dx, x away from the bridge).
    pub grade: f64,
    /// Step u at the joint, m (positive: the approach lower).
    pub step_m: f64,
    /// Slab slope θ (positive: the slab falls away from the bridge).
    pub slab_slope: f64,
    /// Slab length L′, m.
    pub slab_length_m: f64,
    /// RMS of the residual (measured minus fitted), m.
    pub residual_rms_m: f64,
}

impl ShapeFit {
    /// The slab's settlement θ·L′, m.
    pub fn slab_settlement_m(&self) -> f64 {
        self.slab_slope * self.slab_length_m
    }

    /// The fitted height at `x_m`, m.
    pub fn height_m(&self, x_m: f64) -> f64 {
        let h = if x_m >= 0.0 { 1.0 } else { 0.0 };
        self.a_m + self.grade * x_m
            - self.step_m * h
            - self.slab_slope * x_m.clamp(0.0, self.slab_length_m)
    }
}

/// Prefix sums over the samples in increasing x.
struct Prefix {
    x: Vec<f64>,
    s1: Vec<f64>,
    sx: Vec<f64>,
    sxx: Vec<f64>,
    sz: Vec<f64>,
    sxz: Vec<f64>,
}

impl Prefix {
    fn new(x: &[f64], z: &[f64]) -> Prefix {
        let n = x.len();
        let mut p = Prefix {
            x: x.to_vec(),
            s1: vec![0.0; n + 1],
            sx: vec![0.0; n + 1],
            sxx: vec![0.0; n + 1],
            sz: vec![0.0; n + 1],
            sxz: vec![0.0; n + 1],
        };
        for i in 0..n {
            p.s1[i + 1] = p.s1[i] + 1.0;
            p.sx[i + 1] = p.sx[i] + x[i];
            p.sxx[i + 1] = p.sxx[i] + x[i] * x[i];
            p.sz[i + 1] = p.sz[i] + z[i];
            p.sxz[i + 1] = p.sxz[i] + x[i] * z[i];
        }
        p
    }

    /// Σ over samples i in [a, b) of `v`.
    fn range(v: &[f64], a: usize, b: usize) -> f64 {
        v[b] - v[a]
    }

    /// The normal equations (FᵀF, Fᵀz) of the columns [1, x, −H, −c] for L′.
    fn normal(&self, l: f64) -> (Matrix4<f64>, Vector4<f64>) {
        let n = self.x.len();
        let i0 = self.x.partition_point(|&v| v < 0.0);
        let il = self.x.partition_point(|&v| v < l).max(i0);
        let r = Prefix::range;
        let (s1, sx, sxx) = (r(&self.s1, 0, n), r(&self.sx, 0, n), r(&self.sxx, 0, n));
        let (sz, sxz) = (r(&self.sz, 0, n), r(&self.sxz, 0, n));
        // H = 1 on [i0, n); c = x on [i0, il), L′ on [il, n).
        let sh = r(&self.s1, i0, n);
        let shx = r(&self.sx, i0, n);
        let shz = r(&self.sz, i0, n);
        let n_l = r(&self.s1, il, n);
        let sc = r(&self.sx, i0, il) + l * n_l;
        let scx = r(&self.sxx, i0, il) + l * r(&self.sx, il, n);
        let scc = r(&self.sxx, i0, il) + l * l * n_l;
        let scz = r(&self.sxz, i0, il) + l * r(&self.sz, il, n);
        let m = Matrix4::new(
            s1, sx, -sh, -sc, //
            sx, sxx, -shx, -scx, //
            -sh, -shx, sh, sc, //
            -sc, -scx, sc, scc,
        );
        (m, Vector4::new(sz, sxz, -shz, -scz))
    }
}

/// The parameters (a, b, u, θ) for L′ from the normal equations.
fn solve_at(p: &Prefix, l: f64) -> Option<Vector4<f64>> {
    let (m, rhs) = p.normal(l);
    m.cholesky().map(|c| c.solve(&rhs))
}

/// The squared residual of the fit at L′, summed directly.
fn residual_ss(x: &[f64], z: &[f64], l: f64, c: &Vector4<f64>) -> f64 {
    x.iter()
        .zip(z)
        .map(|(&xi, &zi)| {
            let h = if xi >= 0.0 { 1.0 } else { 0.0 };
            let e = zi - (c[0] + c[1] * xi - c[2] * h - c[3] * xi.clamp(0.0, l));
            e * e
        })
        .sum()
}

/// Fits the shape to samples `(x_m[i], z_m[i])` (x increasing, both sides
/// of the joint) with L′ searched over `slab_length_range_m`. Needs samples
/// on the bridge side, on the slab and beyond it.
pub fn fit(x_m: &[f64], z_m: &[f64], slab_length_range_m: (f64, f64)) -> Result<ShapeFit> {
    let (lo, hi) = slab_length_range_m;
    let n = x_m.len();
    if n != z_m.len() || n < 8 {
        return Err(Error::invalid(
            "window",
            "the fit needs at least 8 samples around the joint",
        ));
    }
    if !(lo > 0.0 && hi > lo) {
        return Err(Error::invalid(
            "slab_length_range",
            format!("{lo}:{hi} m: give 0 < MIN < MAX"),
        ));
    }
    let last = x_m[n - 1];
    if x_m[0] >= 0.0 || last <= hi {
        return Err(Error::invalid(
            "window",
            format!(
                "the fit window ({:.2} m to {last:.2} m from the joint) must reach before the joint and beyond the longest slab ({hi} m)",
                x_m[0]
            ),
        ));
    }
    let p = Prefix::new(x_m, z_m);
    // Candidates: every sample inside the range, and its two ends.
    let mut cands: Vec<f64> = vec![lo, hi];
    cands.extend(x_m.iter().copied().filter(|&v| v > lo && v < hi));
    let ss_fast = |l: f64| -> f64 {
        match solve_at(&p, l) {
            Some(c) => residual_ss(x_m, z_m, l, &c),
            None => f64::INFINITY,
        }
    };
    // The normal equations' residual zᵀz − cᵀFᵀz loses digits to
    // cancellation; the candidates are ranked by it, the best few re-ranked
    // by the direct sum.
    let zz: f64 = z_m.iter().map(|v| v * v).sum();
    let mut ranked: Vec<(f64, f64)> = cands
        .iter()
        .map(|&l| {
            let (m, rhs) = p.normal(l);
            let ss = m
                .cholesky()
                .map_or(f64::INFINITY, |c| zz - c.solve(&rhs).dot(&rhs));
            (ss, l)
        })
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut best_l, mut best_ss) = (f64::NAN, f64::INFINITY);
    for &(_, l) in ranked.iter().take(5) {
        let ss = ss_fast(l);
        if ss < best_ss {
            (best_l, best_ss) = (l, ss);
        }
    }
    if !best_ss.is_finite() {
        return Err(Error::invalid(
            "window",
            "the fit is singular: too few samples on the slab or beyond it",
        ));
    }
    // Golden section between the neighbouring samples of the best.
    let k = x_m.partition_point(|&v| v < best_l);
    let mut a = if k > 0 { x_m[k - 1].max(lo) } else { lo };
    let mut b = x_m
        .get(k + usize::from(x_m.get(k) == Some(&best_l)))
        .copied()
        .unwrap_or(hi)
        .min(hi);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (ss_fast(c), ss_fast(d));
    for _ in 0..60 {
        if b - a <= 1e-9 * best_l.abs().max(1.0) {
            break;
        }
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = ss_fast(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = ss_fast(d);
        }
    }
    for (l, ss) in [(c, fc), (d, fd)] {
        if ss < best_ss {
            (best_l, best_ss) = (l, ss);
        }
    }
    let coef = solve_at(&p, best_l).expect("ranked as solvable");
    Ok(ShapeFit {
        a_m: coef[0],
        grade: coef[1],
        step_m: coef[2],
        slab_slope: coef[3],
        slab_length_m: best_l,
        residual_rms_m: (best_ss / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(dx: f64, from: f64, to: f64) -> Vec<f64> {
        let n = ((to - from) / dx).round() as usize;
        (0..=n).map(|k| from + k as f64 * dx).collect()
    }

    #[test]
    fn exact_shape_on_samples_is_recovered() {
        // Breakpoints on samples: the model is the data, every parameter back
        // to rounding (1e-6 is many orders above it).
        let truth = ShapeFit {
            a_m: 0.012,
            grade: 0.015,
            step_m: 0.018,
            slab_slope: 0.004,
            slab_length_m: 8.5,
            residual_rms_m: 0.0,
        };
        let x = samples(0.025, -30.0, 40.0);
        let z: Vec<f64> = x.iter().map(|&v| truth.height_m(v)).collect();
        let f = fit(&x, &z, (2.0, 30.0)).unwrap();
        assert!((f.step_m - truth.step_m).abs() < 1e-6, "{f:?}");
        assert!((f.slab_settlement_m() - 0.034).abs() < 1e-6, "{f:?}");
        assert!((f.slab_length_m - 8.5).abs() < 1e-6, "{f:?}");
        assert!((f.grade - 0.015).abs() < 1e-6 && (f.a_m - 0.012).abs() < 1e-6);
        assert!(f.residual_rms_m < 1e-9);
    }

    #[test]
    fn slab_end_between_samples_is_found_by_the_refinement() {
        // L′ = 6.3123 m between samples 0.1 m apart: the golden section finds
        // it (the residual is zero there), not the nearest sample.
        let truth = ShapeFit {
            a_m: 0.0,
            grade: -0.01,
            step_m: 0.0,
            slab_slope: 0.006,
            slab_length_m: 6.3123,
            residual_rms_m: 0.0,
        };
        let x = samples(0.1, -20.0, 30.0);
        let z: Vec<f64> = x.iter().map(|&v| truth.height_m(v)).collect();
        let f = fit(&x, &z, (2.0, 20.0)).unwrap();
        assert!((f.slab_length_m - 6.3123).abs() < 1e-4, "{f:?}");
        assert!(
            (f.slab_settlement_m() - 0.006 * 6.3123).abs() < 1e-6,
            "{f:?}"
        );
        assert!(f.step_m.abs() < 1e-6);
    }

    #[test]
    fn a_window_that_misses_the_slab_end_is_refused() {
        let x = samples(0.1, -5.0, 10.0);
        let z = vec![0.0; x.len()];
        assert!(fit(&x, &z, (2.0, 30.0)).is_err());
        let x = samples(0.1, 0.0, 40.0);
        let z = vec![0.0; x.len()];
        assert!(fit(&x, &z, (2.0, 30.0)).is_err());
    }
}
