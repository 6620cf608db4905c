//! Real modal (block-diagonal) form of a state space, for O(n) time steps.
//!
//! With `A = V·Λ·V⁻¹`, Λ real block-diagonal (a 2×2 block `[[σ, ω], [−ω, σ]]`
//! per complex pair `σ ± jω`, a 1×1 block per real eigenvalue), the exact
//! step `e^{Λh}` is block-diagonal too: in modal coordinates ζ a step is
//! `ζ ← α⊙ζ + β⊙swap(ζ) + s` with `swap` exchanging the two members of each
//! pair and `s` the input term. Pairs sit at even indices, and the state is
//! padded with inert zeros to a multiple of 4 (one AVX register per 4 states).
//!
//! The basis is built only when it is well conditioned (distinct eigenvalues,
//! `‖V‖·‖V⁻¹‖` below 1e8, and `V⁻¹AV` block-diagonal to 1e-9); otherwise
//! callers keep the dense step.

use super::discrete::Step;
use crate::modes::eigenvector;
use nalgebra::{Complex, DMatrix};

/// A real modal basis of a state matrix.
#[derive(Debug, Clone)]
pub struct Modal {
    /// Original state dimension.
    pub n: usize,
    /// Padded modal dimension (multiple of 4).
    pub np: usize,
    /// Modal → original coordinates (n × np; padding columns zero).
    pub v: DMatrix<f64>,
    /// Original → modal coordinates (np × n; padding rows zero).
    pub vinv: DMatrix<f64>,
    /// The exact block-diagonal modal state matrix (np × np).
    pub lambda: DMatrix<f64>,
}

impl Modal {
    /// The real modal basis of `a`, or `None` if it would be ill conditioned.
    pub fn new(a: &DMatrix<f64>) -> Option<Modal> {
        let n = a.nrows();
        if n == 0 {
            return None;
        }
        let eig = a.clone().schur().complex_eigenvalues();
        let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-300);
        // Distinct eigenvalues only (a repeated one may be defective).
        for i in 0..n {
            for j in 0..i {
                if (eig[i] - eig[j]).norm() < 1e-7 * scale {
                    return None;
                }
            }
        }
        let is_real = |l: &Complex<f64>| l.im.abs() <= 1e-10 * scale;
        let mut cols: Vec<nalgebra::DVector<f64>> = Vec::new();
        let mut blocks: Vec<(f64, f64)> = Vec::new(); // (σ, ω); ω = 0: real
        for l in eig.iter().filter(|l| !is_real(l) && l.im > 0.0) {
            let v = eigenvector(a, *l);
            cols.push(v.map(|c| c.re));
            cols.push(v.map(|c| c.im));
            blocks.push((l.re, l.im));
        }
        let reals: Vec<f64> = eig.iter().filter(|l| is_real(l)).map(|l| l.re).collect();
        for &r in &reals {
            let v = eigenvector(a, Complex::new(r, 0.0));
            // Rotate the complex vector to be real: divide by its largest entry's phase.
            let k = (0..n).max_by(|&i, &j| v[i].norm().total_cmp(&v[j].norm()))?;
            let ph = v[k] / v[k].norm();
            cols.push(v.map(|c| (c / ph).re));
        }
        if cols.len() != n {
            return None;
        }
        let np = n.div_ceil(4) * 4;
        let mut vm = DMatrix::zeros(n, np);
        for (j, c) in cols.iter().enumerate() {
            vm.set_column(j, c);
        }
        let vsq = vm.columns(0, n).into_owned();
        let vinv_sq = vsq.clone().try_inverse()?;
        let cond = vsq.norm() * vinv_sq.norm();
        if !cond.is_finite() || cond > 1e8 {
            return None;
        }
        // Exact block-diagonal Λ, checked against V⁻¹AV.
        let mut lambda = DMatrix::zeros(np, np);
        let mut i = 0;
        for &(s, w) in &blocks {
            lambda[(i, i)] = s;
            lambda[(i, i + 1)] = w;
            lambda[(i + 1, i)] = -w;
            lambda[(i + 1, i + 1)] = s;
            i += 2;
        }
        for &r in &reals {
            lambda[(i, i)] = r;
            i += 1;
        }
        let check = &vinv_sq * a * &vsq;
        let err = (&check - lambda.view((0, 0), (n, n))).norm();
        if err.is_nan() || err > 1e-9 * check.norm().max(1e-300) {
            return None;
        }
        let mut vinv = DMatrix::zeros(np, n);
        vinv.view_mut((0, 0), (n, n)).copy_from(&vinv_sq);
        Some(Modal {
            n,
            np,
            v: vm,
            vinv,
            lambda,
        })
    }
}

/// The exact modal step of length h for inputs linear in time.
#[derive(Debug, Clone)]
pub struct ModalStep {
    /// Diagonal factor of e^{Λh}.
    pub alpha: Vec<f64>,
    /// Pair-exchange factor of e^{Λh} (0 for real modes).
    pub beta: Vec<f64>,
    /// `Γ0` in modal coordinates (np × nu), multiplies ξ at the step start.
    pub g0: DMatrix<f64>,
    /// `Γ1` in modal coordinates (np × nu), multiplies ξ̇.
    pub g1: DMatrix<f64>,
}

impl ModalStep {
    /// The step of length `h_s` for `ż = A z + B u` in the basis `m`.
    pub fn new(m: &Modal, b: &DMatrix<f64>, h_s: f64) -> ModalStep {
        let np = m.np;
        let nu = b.ncols();
        let bm = &m.vinv * b;
        let st = Step::from_matrices(&m.lambda, &bm, h_s);
        let g = &st.g;
        let mut alpha = vec![0.0; np];
        let mut beta = vec![0.0; np];
        for i in 0..np {
            alpha[i] = g[(i, i)];
            let partner = i ^ 1;
            if partner < np {
                beta[i] = g[(i, partner)];
            }
        }
        ModalStep {
            alpha,
            beta,
            g0: g.columns(np, nu).into_owned(),
            g1: g.columns(np + nu, nu).into_owned(),
        }
    }

    /// `ζ ← α⊙ζ + β⊙swap(ζ) + s`, in place (`zeta` and `s` have np entries).
    #[inline]
    pub fn advance(&self, zeta: &mut [f64], s: &[f64]) {
        #[cfg(target_arch = "x86_64")]
        if super::discrete::has_avx2_fma() {
            // SAFETY: the features were detected.
            unsafe { avx_advance(&self.alpha, &self.beta, zeta, s) };
            return;
        }
        for p in (0..zeta.len()).step_by(2) {
            let (a, b) = (zeta[p], zeta[p + 1]);
            zeta[p] = self.alpha[p] * a + self.beta[p] * b + s[p];
            zeta[p + 1] = self.alpha[p + 1] * b + self.beta[p + 1] * a + s[p + 1];
        }
    }
}

/// Output rows on a modal state, stored by rows padded to the state's
/// length: `y_r = Σ_i c_ri ζ_i`, one short FMA chain per output.
#[derive(Debug, Clone)]
pub struct ModalOutputs {
    np: usize,
    rows: Vec<f64>,
}

impl ModalOutputs {
    /// From an (outputs × np) matrix.
    pub fn new(m: &DMatrix<f64>) -> ModalOutputs {
        let mut rows = Vec::with_capacity(m.len());
        for r in 0..m.nrows() {
            rows.extend(m.row(r).iter());
        }
        ModalOutputs {
            np: m.ncols(),
            rows,
        }
    }

    /// `out[r] = Σ_i c_ri ζ_i` (`out` has one entry per output row).
    #[inline]
    pub fn apply(&self, zeta: &[f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if super::discrete::has_avx2_fma() && self.np.is_multiple_of(4) {
            for (o, row) in out.iter_mut().zip(self.rows.chunks_exact(self.np)) {
                // SAFETY: the features were detected; lengths are np, a multiple of 4.
                *o = unsafe { avx_dot(row, zeta) };
            }
            return;
        }
        for (o, row) in out.iter_mut().zip(self.rows.chunks_exact(self.np)) {
            *o = row.iter().zip(zeta).map(|(a, b)| a * b).sum();
        }
    }
}

/// `a·b` for equal lengths that are a multiple of 4.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx_dot(a: &[f64], b: &[f64]) -> f64 {
    use std::arch::x86_64::*;
    let n = a.len();
    assert!(n.is_multiple_of(4) && b.len() >= n);
    let mut acc = _mm256_setzero_pd();
    for g in (0..n).step_by(4) {
        // SAFETY: g + 3 < n <= both lengths.
        unsafe {
            acc = _mm256_fmadd_pd(
                _mm256_loadu_pd(a.as_ptr().add(g)),
                _mm256_loadu_pd(b.as_ptr().add(g)),
                acc,
            );
        }
    }
    let hi = _mm256_extractf128_pd(acc, 1);
    let lo = _mm256_castpd256_pd128(acc);
    let s = _mm_add_pd(hi, lo);
    let s = _mm_add_sd(s, _mm_unpackhi_pd(s, s));
    _mm_cvtsd_f64(s)
}

/// One filter step fused: `ζ ← α⊙ζ + β⊙swap(ζ) + g0·u0 + g1·u1`, returns `c·ζ`.
#[inline]
pub fn filter_step(
    st: &ModalStep,
    g0: &[f64],
    g1: &[f64],
    c: &[f64],
    zeta: &mut [f64],
    u0: f64,
    u1: f64,
) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if super::discrete::has_avx2_fma() && zeta.len().is_multiple_of(4) {
        // SAFETY: the features were detected.
        return unsafe { avx_filter_step(&st.alpha, &st.beta, g0, g1, c, zeta, u0, u1) };
    }
    let n = zeta.len();
    let mut y = 0.0;
    for p in (0..n).step_by(2) {
        let (a, b) = (zeta[p], zeta[p + 1]);
        zeta[p] = st.alpha[p] * a + st.beta[p] * b + g0[p] * u0 + g1[p] * u1;
        zeta[p + 1] = st.alpha[p + 1] * b + st.beta[p + 1] * a + g0[p + 1] * u0 + g1[p + 1] * u1;
        y += c[p] * zeta[p] + c[p + 1] * zeta[p + 1];
    }
    y
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
fn avx_filter_step(
    alpha: &[f64],
    beta: &[f64],
    g0: &[f64],
    g1: &[f64],
    c: &[f64],
    zeta: &mut [f64],
    u0: f64,
    u1: f64,
) -> f64 {
    use std::arch::x86_64::*;
    let n = zeta.len();
    assert!(
        n.is_multiple_of(4)
            && [alpha.len(), beta.len(), g0.len(), g1.len(), c.len()]
                .iter()
                .all(|&l| l >= n)
    );
    let (v0, v1) = (_mm256_set1_pd(u0), _mm256_set1_pd(u1));
    let mut acc = _mm256_setzero_pd();
    for g in (0..n).step_by(4) {
        // SAFETY: g + 3 < n and every slice holds at least n entries (asserted).
        unsafe {
            let z = _mm256_loadu_pd(zeta.as_ptr().add(g));
            let zs = _mm256_permute_pd(z, 0b0101);
            let s = _mm256_fmadd_pd(
                _mm256_loadu_pd(g0.as_ptr().add(g)),
                v0,
                _mm256_mul_pd(_mm256_loadu_pd(g1.as_ptr().add(g)), v1),
            );
            let r = _mm256_fmadd_pd(
                _mm256_loadu_pd(alpha.as_ptr().add(g)),
                z,
                _mm256_fmadd_pd(_mm256_loadu_pd(beta.as_ptr().add(g)), zs, s),
            );
            _mm256_storeu_pd(zeta.as_mut_ptr().add(g), r);
            acc = _mm256_fmadd_pd(_mm256_loadu_pd(c.as_ptr().add(g)), r, acc);
        }
    }
    let hi = _mm256_extractf128_pd(acc, 1);
    let lo = _mm256_castpd256_pd128(acc);
    let s = _mm_add_pd(hi, lo);
    let s = _mm_add_sd(s, _mm_unpackhi_pd(s, s));
    _mm_cvtsd_f64(s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx_advance(alpha: &[f64], beta: &[f64], zeta: &mut [f64], s: &[f64]) {
    use std::arch::x86_64::*;
    let n = zeta.len();
    assert!(n.is_multiple_of(4) && alpha.len() >= n && beta.len() >= n && s.len() >= n);
    for g in (0..n).step_by(4) {
        // SAFETY: g + 3 < n and every slice holds at least n entries (asserted).
        unsafe {
            let z = _mm256_loadu_pd(zeta.as_ptr().add(g));
            let zs = _mm256_permute_pd(z, 0b0101);
            let a = _mm256_loadu_pd(alpha.as_ptr().add(g));
            let b = _mm256_loadu_pd(beta.as_ptr().add(g));
            let sv = _mm256_loadu_pd(s.as_ptr().add(g));
            let r = _mm256_fmadd_pd(a, z, _mm256_fmadd_pd(b, zs, sv));
            _mm256_storeu_pd(zeta.as_mut_ptr().add(g), r);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stepping in modal form equals the dense exact step.
    #[test]
    fn modal_step_equals_dense_step() {
        let a = DMatrix::from_row_slice(3, 3, &[-0.5, 4.0, 0.0, -4.0, -0.5, 1.0, 0.2, 0.0, -2.0]);
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.5]);
        let m = Modal::new(&a).expect("well conditioned");
        assert_eq!(m.np, 4);
        let h = 0.01;
        let ms = ModalStep::new(&m, &b, h);
        let dense = Step::from_matrices(&a, &b, h);
        let z0 = nalgebra::DVector::from_vec(vec![0.3, -0.2, 0.1]);
        let (u0, r) = (0.7, -1.3);
        let mut out = [0.0; 3];
        dense.apply(&[z0[0], z0[1], z0[2], u0, r], &mut out);
        let mut zeta: Vec<f64> = (&m.vinv * &z0).iter().copied().collect();
        let s: Vec<f64> = (0..4)
            .map(|i| ms.g0[(i, 0)] * u0 + ms.g1[(i, 0)] * r)
            .collect();
        ms.advance(&mut zeta, &s);
        let z1 = &m.v * nalgebra::DVector::from_vec(zeta);
        for i in 0..3 {
            assert!((z1[i] - out[i]).abs() < 1e-13, "{} vs {}", z1[i], out[i]);
        }
    }

    #[test]
    fn repeated_eigenvalues_are_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]);
        assert!(Modal::new(&a).is_none());
    }
}
