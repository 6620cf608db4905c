//! Real modal (block-diagonal) form of a state space, for O(n) time steps.
//!
//! With `A = V·Λ·V⁻¹`, Λ real block-diagonal (a 2×2 block `[[σ, ω], [−ω, σ]]`
//! per complex pair `σ ± jω`, a 1×1 block per real eigenvalue), the exact
//! step `e^{Λh}` is block-diagonal too: in modal coordinates ζ a step is
//! `ζ ← α⊙ζ + β⊙swap(ζ) + s` with `swap` exchanging the two members of each
//! pair and `s` the input term. Pairs sit at even indices, and the state is
//! padded with inert zeros to a multiple of 4 (one AVX register per 4 states).
//! In a cascade (a vehicle with the rider filters appended) the trailing
//! block's modes come last with exactly zero leading components, so that
//! outputs of the leading states skip their registers (docs/model.md §3).
//!
//! The basis is built only when it is well conditioned (distinct eigenvalues,
//! `‖V‖·‖V⁻¹‖` below 1e8, and `V⁻¹AV` block-diagonal to 1e-9); otherwise
//! callers keep the dense step.

#[cfg(test)]
use super::discrete::Step;
use nalgebra::{Complex, DMatrix, DVector};

/// An eigenvector of `a` for eigenvalue `lambda`, by inverse iteration on a
/// slightly shifted `A − λI` (unit norm).
pub fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1e-9 * lambda.norm().max(1.0), 1e-9 * lambda.norm().max(1.0));
    let m = a.map(|v| Complex::new(v, 0.0)) - DMatrix::<Complex<f64>>::identity(n, n) * shift;
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        if let Some(x) = lu.solve(&v) {
            let nrm = x.norm();
            if nrm > 0.0 && nrm.is_finite() {
                v = x / Complex::new(nrm, 0.0);
            }
        }
    }
    v
}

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
    /// The blocks in the order of the modal coordinates: a pair or a Jordan
    /// block takes two coordinates at an even index, a real mode one.
    pub slots: Vec<Slot>,
}

/// One block of the modal state matrix, at its place in the coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Slot {
    /// A complex pair σ ± jω: `[[σ, ω], [−ω, σ]]`.
    Pair(f64, f64),
    /// A Jordan block `[[0, 1], [0, 0]]` of a double zero eigenvalue (a
    /// free rigid-body motion: a vehicle on one axle pitches freely, a
    /// vehicle in the air translates).
    Jordan,
    /// A real eigenvalue.
    Real(f64),
}

/// The blocks of `slots` with the index of their first coordinate.
fn placed(slots: &[Slot]) -> impl Iterator<Item = (usize, Slot)> + '_ {
    slots.iter().scan(0usize, |at, &sl| {
        let p = *at;
        *at += if matches!(sl, Slot::Real(_)) { 1 } else { 2 };
        Some((p, sl))
    })
}

/// The smallest k (0 < k < n) with `a[i][j] = 0` for every i < k ≤ j: the
/// first k states evolve without the others (a cascade, as a vehicle with
/// the rider filters appended), or `None`.
fn cascade_split(a: &DMatrix<f64>) -> Option<usize> {
    let n = a.nrows();
    (1..n).find(|&k| (0..k).all(|i| (k..n).all(|j| a[(i, j)] == 0.0)))
}

impl Modal {
    /// The real modal basis of `a`, or `None` if it would be ill conditioned.
    pub fn new(a_in: &DMatrix<f64>) -> Option<Modal> {
        let n = a_in.nrows();
        if n == 0 {
            return None;
        }
        if !a_in.iter().all(|v| v.is_finite()) {
            return None;
        }
        // Decompose the balanced matrix D⁻¹·A·D (exact powers-of-two scaling):
        // states of very different magnitudes keep their eigenvectors accurate.
        let (a_bal, dscale) = super::balance::balance(a_in);
        let a = &a_bal;
        // A bounded Schur iteration: a basis that does not converge is declined.
        let eig = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 10_000)?
            .complex_eigenvalues();
        let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-300);
        // A zero eigenvalue of even multiplicity 2k: k free rigid-body
        // motions, each a Jordan chain A·n = 0, A·x = n (position, velocity).
        let is_zero = |l: &Complex<f64>| l.norm() < 1e-7 * scale;
        let n_zero = eig.iter().filter(|l| is_zero(l)).count();
        if n_zero % 2 == 1 {
            return None;
        }
        let eig: Vec<Complex<f64>> = eig.iter().copied().filter(|l| !is_zero(l)).collect();
        // Distinct eigenvalues only (a repeated one may be defective).
        for i in 0..eig.len() {
            for j in 0..i {
                if (eig[i] - eig[j]).norm() < 1e-7 * scale {
                    return None;
                }
            }
        }
        let is_real = |l: &Complex<f64>| l.im.abs() <= 1e-10 * scale;
        // In a cascade the trailing block's modes have exactly zero leading
        // components (they are set so), and outputs of the leading states
        // alone exactly zero coefficients on them: those modes go last, so
        // that the kernel skips the zeros ([`run`]).
        let lead = cascade_split(a);
        let trailing = |v: &mut DVector<Complex<f64>>| -> bool {
            let Some(k) = lead else { return false };
            if v.rows(0, k).norm() > 1e-12 * v.norm() {
                return false;
            }
            v.rows_mut(0, k).fill(Complex::new(0.0, 0.0));
            true
        };
        // (block, its columns of V), leading and trailing.
        type Part = Vec<(Slot, Vec<DVector<f64>>)>;
        let (mut pairs_l, mut pairs_t, mut reals_l, mut reals_t): (Part, Part, Part, Part) =
            Default::default();
        for l in eig.iter().filter(|l| !is_real(l) && l.im > 0.0) {
            let mut v = eigenvector(a, *l);
            let part = if trailing(&mut v) {
                &mut pairs_t
            } else {
                &mut pairs_l
            };
            part.push((
                Slot::Pair(l.re, l.im),
                vec![v.map(|c| c.re), v.map(|c| c.im)],
            ));
        }
        let jordan = n_zero / 2;
        let mut jordans: Part = Vec::new();
        if jordan > 0 {
            let svd = a.clone().svd(true, true);
            let vt = svd.v_t.as_ref()?;
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
            let smax = svd.singular_values.max();
            // The null space must have dimension k (chains of length 2).
            if svd.singular_values[order[jordan - 1]] > 1e-9 * smax
                || svd.singular_values[order[jordan]] < 1e-6 * smax
            {
                return None;
            }
            for &i in order.iter().take(jordan) {
                let nv = vt.row(i).transpose().into_owned();
                let x = svd.solve(&nv, 1e-9 * smax).ok()?;
                if (a * &x - &nv).norm() > 1e-8 * nv.norm() {
                    return None;
                }
                jordans.push((Slot::Jordan, vec![nv, x]));
            }
        }
        for r in eig.iter().filter(|l| is_real(l)).map(|l| l.re) {
            let mut v = eigenvector(a, Complex::new(r, 0.0));
            let last = trailing(&mut v);
            // Rotate the complex vector to be real: divide by its largest entry's phase.
            let k = (0..n).max_by(|&i, &j| v[i].norm().total_cmp(&v[j].norm()))?;
            let ph = v[k] / v[k].norm();
            let part = if last { &mut reals_t } else { &mut reals_l };
            part.push((Slot::Real(r), vec![v.map(|c| (c / ph).re)]));
        }
        // Leading pairs, Jordan blocks and real modes first, then the
        // trailing ones; pairs stay at even indices (an odd count of leading
        // real modes takes a trailing one along, or goes last).
        if reals_l.len() % 2 == 1 {
            if reals_t.is_empty() {
                reals_t = std::mem::take(&mut reals_l);
            } else {
                reals_l.push(reals_t.remove(0));
            }
        }
        let blocks: Part = [pairs_l, jordans, reals_l, pairs_t, reals_t].concat();
        let cols: Vec<DVector<f64>> = blocks.iter().flat_map(|(_, c)| c.iter().cloned()).collect();
        let slots: Vec<Slot> = blocks.iter().map(|(sl, _)| *sl).collect();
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
        for (i, sl) in placed(&slots) {
            match sl {
                Slot::Pair(s, w) => {
                    lambda[(i, i)] = s;
                    lambda[(i, i + 1)] = w;
                    lambda[(i + 1, i)] = -w;
                    lambda[(i + 1, i + 1)] = s;
                }
                // A·n = 0, A·x = n: ζ̇_n = ζ_x, ζ̇_x = 0.
                Slot::Jordan => lambda[(i, i + 1)] = 1.0,
                Slot::Real(r) => lambda[(i, i)] = r,
            }
        }
        let check = &vinv_sq * a * &vsq;
        let err = (&check - lambda.view((0, 0), (n, n))).norm();
        if err.is_nan() || err > 1e-9 * check.norm().max(1e-300) {
            return None;
        }
        // Back to the original coordinates: V = D·V_b, V⁻¹ = V_b⁻¹·D⁻¹.
        for i in 0..n {
            for j in 0..np {
                vm[(i, j)] *= dscale[i];
            }
        }
        let mut vinv = DMatrix::zeros(np, n);
        vinv.view_mut((0, 0), (n, n)).copy_from(&vinv_sq);
        for j in 0..n {
            for i in 0..n {
                vinv[(i, j)] /= dscale[j];
            }
        }
        Some(Modal {
            n,
            np,
            v: vm,
            vinv,
            lambda,
            slots,
        })
    }
}

/// `zeta = V⁻¹·z` (column by column: contiguous, vectorisable).
#[inline]
pub fn to_modal(m: &Modal, z: &[f64], zeta: &mut [f64]) {
    zeta.iter_mut().for_each(|v| *v = 0.0);
    let np = m.np;
    for (col, &zc) in m.vinv.as_slice().chunks_exact(np).zip(z) {
        for (a, c) in zeta.iter_mut().zip(col) {
            *a += c * zc;
        }
    }
}

/// `z = V·zeta` (column by column).
#[inline]
pub fn from_modal(m: &Modal, zeta: &[f64], z: &mut [f64]) {
    z.iter_mut().for_each(|v| *v = 0.0);
    let n = m.n;
    for (col, &zp) in m.v.as_slice().chunks_exact(n).zip(zeta) {
        for (a, c) in z.iter_mut().zip(col) {
            *a += c * zp;
        }
    }
}

/// `(e^z, φ1(z), φ2(z))` with φ1(z) = (e^z − 1)/z and φ2(z) = (e^z − 1 − z)/z²,
/// by series near 0.
#[inline]
fn phis(z: Complex<f64>) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
    if z.norm_sqr() < 0.25 {
        // |z| < 0.5: φ2 = Σ z^k/(k+2)! to z^14 (remainder below
        // |z|^15/17! < 1e-19), then φ1 = 1 + z·φ2 and e^z = 1 + z·φ1 — no
        // transcendental calls (most partial steps of most modes).
        // INV_FACT[k] = 1/(k + 2)!.
        const INV_FACT: [f64; 15] = [
            1.0 / 2.0,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
            1.0 / 5040.0,
            1.0 / 40320.0,
            1.0 / 362_880.0,
            1.0 / 3_628_800.0,
            1.0 / 39_916_800.0,
            1.0 / 479_001_600.0,
            1.0 / 6_227_020_800.0,
            1.0 / 87_178_291_200.0,
            1.0 / 1_307_674_368_000.0,
            1.0 / 20_922_789_888_000.0,
        ];
        // Even and odd terms as two Horner chains in z² (half the serial
        // dependency of one chain in z); to z^9 where |z| < 1/8 (the vehicle's
        // modes over most partial steps: remainder below |z|^10/12! < 2e-18).
        let z2 = z * z;
        let top = if z.norm_sqr() < 1.0 / 64.0 { 9 } else { 14 };
        let (mut even, mut odd) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        let mut k = top;
        loop {
            if k % 2 == 0 {
                even = even * z2 + INV_FACT[k];
            } else {
                odd = odd * z2 + INV_FACT[k];
            }
            if k == 0 {
                break;
            }
            k -= 1;
        }
        let p2 = even + z * odd;
        let p1 = p2 * z + 1.0;
        let ez = p1 * z + 1.0;
        return (ez, p1, p2);
    }
    let (sn, cs) = z.im.sin_cos();
    let er = z.re.exp();
    let ez = Complex::new(er * cs, er * sn);
    // e^z − 1 without cancellation: (e^x − 1)·cos y − 2·sin²(y/2) + j·e^x·sin y.
    let sh = (0.5 * z.im).sin();
    let em1 = Complex::new(z.re.exp_m1() * cs - 2.0 * sh * sh, er * sn);
    // Division by z as multiplication by conj(z)/|z|².
    let inv = z.conj() / z.norm_sqr();
    let p1 = em1 * inv;
    (ez, p1, (p1 - 1.0) * inv)
}

/// A 2×2 real matrix, row-major.
type M2 = [[f64; 2]; 2];

/// Multiplication by the complex number c on (x, y) = x + jy.
fn complex_m2(c: Complex<f64>) -> M2 {
    [[c.re, -c.im], [c.im, c.re]]
}

/// `m·(x, y)`.
#[inline]
fn mul_m2(m: &M2, x: f64, y: f64) -> (f64, f64) {
    (m[0][0] * x + m[0][1] * y, m[1][0] * x + m[1][1] * y)
}

/// One block of the exact step of length h in modal coordinates: the
/// transition `Φ = e^{Λh}` and the input integrals `Γ0 = ∫₀ʰ e^{Λτ}dτ`,
/// `Γ1 = ∫₀ʰ (h − τ)·e^{Λτ}dτ` of a complex pair or a Jordan block acting on
/// (ζ_p, ζ_q), or of a real mode at p (`q` None: only the `[0][0]` entries).
struct BlockStep {
    p: usize,
    q: Option<usize>,
    phi: M2,
    g0: M2,
    g1: M2,
}

/// The blocks of the step of length `h_s`: the one place its closed forms
/// are written (a pair acts on ζ = x + jy as multiplication by μ = σ − jω:
/// `e^{μh}`, `φ1(μh)·h`, `φ2(μh)·h²`; a Jordan block `[[0, 1], [0, 0]]` gives
/// `[[1, h], [0, 1]]`, `[[h, h²/2], [0, h]]`, `[[h²/2, h³/6], [0, h²/2]]`).
fn block_steps(m: &Modal, h_s: f64) -> impl Iterator<Item = BlockStep> + '_ {
    let (h, h2, h3) = (h_s, h_s * h_s, h_s * h_s * h_s);
    placed(&m.slots).map(move |(p, sl)| match sl {
        Slot::Pair(s, w) => {
            let (ez, p1, p2) = phis(Complex::new(s, -w) * h_s);
            BlockStep {
                p,
                q: Some(p + 1),
                phi: complex_m2(ez),
                g0: complex_m2(p1 * h_s),
                g1: complex_m2(p2 * (h_s * h_s)),
            }
        }
        Slot::Jordan => BlockStep {
            p,
            q: Some(p + 1),
            phi: [[1.0, h], [0.0, 1.0]],
            g0: [[h, 0.5 * h2], [0.0, h]],
            g1: [[0.5 * h2, h3 / 6.0], [0.0, 0.5 * h2]],
        },
        Slot::Real(r) => {
            let (ez, p1, p2) = phis(Complex::new(r * h_s, 0.0));
            let one = |v: f64| [[v, 0.0], [0.0, 0.0]];
            BlockStep {
                p,
                q: None,
                phi: one(ez.re),
                g0: one(p1.re * h_s),
                g1: one(p2.re * h_s * h_s),
            }
        }
    })
}

/// Advances modal coordinates `zeta` in place by the exact step of length
/// `h_s` with inputs `u + urate·t` (`bm`: B in modal coordinates, np × nu):
/// the blocks of [`block_steps`] applied at once, without building the
/// step's matrices (a partial step to or from an event).
pub fn advance_exact(
    m: &Modal,
    bm: &DMatrix<f64>,
    h_s: f64,
    zeta: &mut [f64],
    u: &[f64],
    urate: &[f64],
) {
    let np = bm.nrows();
    let cols = bm.as_slice();
    let input = |p: Option<usize>| -> (f64, f64) {
        let Some(p) = p else { return (0.0, 0.0) };
        let (mut a, mut b) = (0.0, 0.0);
        for (j, (uj, rj)) in u.iter().zip(urate).enumerate() {
            let c = cols[j * np + p];
            a += c * uj;
            b += c * rj;
        }
        (a, b)
    };
    for blk in block_steps(m, h_s) {
        let (up, rp) = input(Some(blk.p));
        let (uq, rq) = input(blk.q);
        let y = blk.q.map_or(0.0, |q| zeta[q]);
        let (x0, y0) = mul_m2(&blk.phi, zeta[blk.p], y);
        let (x1, y1) = mul_m2(&blk.g0, up, uq);
        let (x2, y2) = mul_m2(&blk.g1, rp, rq);
        zeta[blk.p] = x0 + x1 + x2;
        if let Some(q) = blk.q {
            zeta[q] = y0 + y1 + y2;
        }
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
    /// The step of length `h_s` for `ż = A z + B u` in the basis `m`
    /// (B in original coordinates; see [`ModalStep::analytic`]).
    pub fn new(m: &Modal, b: &DMatrix<f64>, h_s: f64) -> ModalStep {
        ModalStep::analytic(m, &(&m.vinv * b), h_s)
    }

    /// The step of length `h_s` from closed forms: each 2×2 block acts on
    /// ζ = x + jy as multiplication by μ = σ − jω, so with modal input rows
    /// b = bx + j·by, `e^{μh}`, `(e^{μh} − 1)/μ·b` and `(e^{μh} − 1 − μh)/μ²·b`
    /// are the step, Γ0 and Γ1 (a real mode is the same with real μ). Costs a
    /// few hundred flops, so partial steps at breakpoints are cheap.
    /// `bm` is B in modal coordinates (np × nu).
    pub fn analytic(m: &Modal, bm: &DMatrix<f64>, h_s: f64) -> ModalStep {
        let np = m.np;
        let nu = bm.ncols();
        let mut alpha = vec![0.0; np];
        let mut beta = vec![0.0; np];
        let mut g0 = DMatrix::zeros(np, nu);
        let mut g1 = DMatrix::zeros(np, nu);
        // ζ'_p = α_p ζ_p + β_p ζ_q, ζ'_q = β_q ζ_p + α_q ζ_q.
        for blk in block_steps(m, h_s) {
            let p = blk.p;
            alpha[p] = blk.phi[0][0];
            beta[p] = blk.phi[0][1];
            if let Some(q) = blk.q {
                alpha[q] = blk.phi[1][1];
                beta[q] = blk.phi[1][0];
            }
            for u in 0..nu {
                let bq = blk.q.map_or(0.0, |q| bm[(q, u)]);
                let (a0, b0) = mul_m2(&blk.g0, bm[(p, u)], bq);
                let (a1, b1) = mul_m2(&blk.g1, bm[(p, u)], bq);
                g0[(p, u)] = a0;
                g1[(p, u)] = a1;
                if let Some(q) = blk.q {
                    g0[(q, u)] = b0;
                    g1[(q, u)] = b1;
                }
            }
        }
        ModalStep {
            alpha,
            beta,
            g0,
            g1,
        }
    }

    /// `ζ ← α⊙ζ + β⊙swap(ζ) + s`, in place (`zeta` and `s` have np entries).
    #[inline]
    pub fn advance(&self, zeta: &mut [f64], s: &[f64]) {
        for p in (0..zeta.len()).step_by(2) {
            let (a, b) = (zeta[p], zeta[p + 1]);
            zeta[p] = self.alpha[p] * a + self.beta[p] * b + s[p];
            zeta[p + 1] = self.alpha[p + 1] * b + self.beta[p + 1] * a + s[p + 1];
        }
    }
}

/// The part of the outputs that the inputs give directly (their feedthrough),
/// affine in the step index: step j (0-based) of a [`run`] adds
/// `a + (j0 + j)·d` to its outputs (`a`, `d` have n_out entries; `j0` is a
/// whole number, so the index is exact).
#[derive(Debug, Clone, Copy)]
pub struct AffineOutputs<'a> {
    /// Offset, in the outputs' units.
    pub a: &'a [f64],
    /// Increment per step, in the outputs' units.
    pub d: &'a [f64],
    /// Index of the run's first step.
    pub j0: f64,
}

/// One run of the modal recurrence (docs/model.md §3.2): `n_steps` steps
/// `ζ ← α⊙ζ + β⊙swap(ζ) + s`, `s ← s + ds` (the input term of the next
/// step), the outputs of step j (0-based) — the modal outputs `outs` plus
/// `affine` — written to `y[j·n_out .. (j+1)·n_out]`; `zeta` and `s` are
/// updated in place.
pub struct ModalRun<'a> {
    /// The recurrence's 2×2 blocks.
    pub st: &'a ModalStep,
    /// The output rows.
    pub outs: &'a ModalOutputs,
    /// The modal state ζ.
    pub zeta: &'a mut [f64],
    /// The input term of the next step.
    pub s: &'a mut [f64],
    /// Its increment per step.
    pub ds: &'a [f64],
    /// The outputs' affine part.
    pub affine: AffineOutputs<'a>,
    /// The octet tables of `st` and `outs` ([`super::octets`]), with
    /// which the AVX-512 kernel takes a long block's steps eight a pass;
    /// `None`: a step or two a pass.
    pub octets: Option<&'a super::octets::OutputOctets>,
    /// Outputs per step.
    pub n_out: usize,
    /// Steps.
    pub n_steps: usize,
    /// The outputs, `n_steps·n_out` of them (8 more let the SIMD kernels
    /// store whole registers).
    pub y: &'a mut [f64],
}

/// A single-input, single-output filter in real modal coordinates (a
/// comfort weighting, docs/model.md §4): its exact step with the input
/// ramped over each interval, `ζ_k = α⊙ζ_{k−1} + β⊙swap(ζ_{k−1}) +
/// g0·v_{k−1} + g1·(v_k − v_{k−1})/dt`, and its output `y_k = c·ζ_k + d·v_k`.
#[derive(Debug, Clone)]
pub struct ModalFilter {
    /// The modal step (α, β of each 2×2 block).
    pub step: ModalStep,
    /// The input's weight at the interval's start.
    pub g0: Vec<f64>,
    /// The weight of the input's slope over the interval.
    pub g1: Vec<f64>,
    /// The output row in modal coordinates.
    pub c: Vec<f64>,
    /// The direct feedthrough.
    pub d: f64,
}

/// `(G, GS, FULL)` of output rows (`n_out` rows of `np` coefficients): G
/// registers of 4 states; the rows in the bit mask FULL need all of them,
/// the others only the first GS (their coefficients past are exact zeros);
/// GS = G and FULL = 0 when no row ends early.
fn short_rows(rows: &[f64], np: usize, n_out: usize) -> (usize, usize, u8) {
    let g = np / 4;
    if n_out > 8 {
        return (g, g, 0);
    }
    let need: Vec<usize> = rows
        .chunks_exact(np)
        .take(n_out)
        .map(|r| r.iter().rposition(|&c| c != 0.0).map_or(0, |i| i / 4 + 1))
        .collect();
    let gs = need
        .iter()
        .copied()
        .filter(|&k| k < g)
        .max()
        .unwrap_or(g)
        .max(1);
    let full = need
        .iter()
        .enumerate()
        .filter(|&(_, &k)| k > gs)
        .fold(0u8, |m, (r, _)| m | 1 << r);
    if full == 0 { (g, g, 0) } else { (g, gs, full) }
}

/// Output rows on a modal state, stored by rows padded to the state's
/// length: `y_r = Σ_i c_ri ζ_i`, one short FMA chain per output.
#[derive(Debug, Clone)]
pub struct ModalOutputs {
    np: usize,
    rows: Vec<f64>,
    /// The register groups each output row needs ([`short_rows`]):
    /// `(G, GS, FULL)` — G groups of 4 states, the rows in the mask FULL
    /// need all G, the others only the first GS.
    row_groups: (usize, usize, u8),
}

impl ModalOutputs {
    /// From an (outputs × np) matrix.
    pub fn new(m: &DMatrix<f64>) -> ModalOutputs {
        let mut rows = Vec::with_capacity(m.len());
        for r in 0..m.nrows() {
            rows.extend(m.row(r).iter());
        }
        let row_groups = short_rows(&rows, m.ncols().max(1), m.nrows());
        ModalOutputs {
            np: m.ncols(),
            rows,
            row_groups,
        }
    }

    /// The register groups each output row needs: `(G, GS, FULL)` (see
    /// the field); `(G, G, 0)` when no row ends early.
    pub fn row_groups(&self) -> (usize, usize, u8) {
        self.row_groups
    }

    /// The same rows with every row using every group (no zeros skipped):
    /// the reference a skipping kernel is checked against.
    pub fn without_skips(&self) -> ModalOutputs {
        let g = self.row_groups.0;
        ModalOutputs {
            row_groups: (g, g, 0),
            ..self.clone()
        }
    }

    /// The state's length the rows are padded to.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(crate) fn np(&self) -> usize {
        self.np
    }

    /// The rows, each padded to [`ModalOutputs::np`] coefficients.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(crate) fn rows(&self) -> &[f64] {
        &self.rows
    }

    /// The octet tables of these rows on the step `st` (eight steps'
    /// outputs from one state, [`super::octets`]); `None` unless there are
    /// four rows.
    pub fn octets(&self, st: &ModalStep) -> Option<super::octets::OutputOctets> {
        super::octets::OutputOctets::new(&st.alpha, &st.beta, &self.rows)
    }

    /// The number of output rows.
    pub fn n_outputs(&self) -> usize {
        self.rows.len() / self.np.max(1)
    }

    /// `out[r] = Σ_i c_ri ζ_i` (`out` has one entry per output row); the
    /// scalar form, for the fallback of [`run`].
    pub fn apply(&self, zeta: &[f64], out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(self.rows.chunks_exact(self.np)) {
            *o = row.iter().zip(zeta).map(|(a, b)| a * b).sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stepping in modal form equals the dense exact step.
    #[test]
    fn phi_series_match_the_summed_series_and_exp() {
        // On both sides of the |z| = 1/8 switch of the series' length and up
        // to the 0.5 of the exp branch: φ2 against Σ z^k/(k+2)! summed
        // forward to z^30, e^z against the library's (rounding: 1e-15).
        for &r in &[1e-6, 1e-3, 0.05, 0.1249, 0.1251, 0.3, 0.4999] {
            for q in 0..12 {
                let th = q as f64 * std::f64::consts::PI / 6.0;
                let z = Complex::new(r * th.cos(), r * th.sin());
                let (ez, p1, p2) = phis(z);
                let (mut sum, mut term) = (Complex::new(0.0, 0.0), Complex::new(0.5, 0.0));
                for k in 0..=30 {
                    sum += term;
                    term = term * z / (k as f64 + 3.0);
                }
                assert!(
                    (p2 - sum).norm() <= 1e-15 * sum.norm(),
                    "φ2({z}) = {p2} vs {sum}"
                );
                assert!((p1 - (sum * z + 1.0)).norm() <= 1e-15, "φ1({z})");
                assert!((ez - z.exp()).norm() <= 1e-15 * z.exp().norm(), "e^{z}");
            }
        }
    }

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

    /// The reference: the matrix exponential of the block-diagonal system.
    fn from_exponential(m: &Modal, b: &DMatrix<f64>, h_s: f64) -> ModalStep {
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

    /// The closed-form step equals the matrix-exponential one.
    #[test]
    fn analytic_step_equals_exponential() {
        let a = DMatrix::from_row_slice(3, 3, &[-0.5, 4.0, 0.0, -4.0, -0.5, 1.0, 0.2, 0.0, -2.0]);
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 1.0, 1.0, 0.3, 0.5, -2.0]);
        let m = Modal::new(&a).unwrap();
        for h in [1e-6, 3e-4, 0.01, 0.5] {
            let e = from_exponential(&m, &b, h);
            let an = ModalStep::analytic(&m, &(&m.vinv * &b), h);
            for i in 0..3 {
                assert!((e.alpha[i] - an.alpha[i]).abs() < 1e-13, "h {h} alpha {i}");
                assert!((e.beta[i] - an.beta[i]).abs() < 1e-13, "h {h} beta {i}");
                for u in 0..2 {
                    let s0 = e.g0[(i, u)].abs().max(1e-300);
                    assert!(
                        (e.g0[(i, u)] - an.g0[(i, u)]).abs() < 1e-11 * s0.max(h),
                        "h {h} g0"
                    );
                    assert!(
                        (e.g1[(i, u)] - an.g1[(i, u)]).abs()
                            < 1e-11 * e.g1[(i, u)].abs().max(h * h),
                        "h {h} g1"
                    );
                }
            }
        }
    }

    /// A free rigid-body motion: two masses on a spring-damper with nothing
    /// holding them (a double zero eigenvalue, a Jordan block), pushed by
    /// a force u on mass 1: the modal step equals the dense exponential.
    #[test]
    fn a_free_body_step_equals_dense_step() {
        // z = [x1, x2, v1, v2]; k = 4, c = 0.6, m1 = 1, m2 = 2.
        let (k, c) = (4.0, 0.6);
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0,
                0.0,
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                -k,
                k,
                -c,
                c,
                k / 2.0,
                -k / 2.0,
                c / 2.0,
                -c / 2.0,
            ],
        );
        let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 1.0, 0.0]);
        let m = Modal::new(&a).expect("a Jordan block for the free motion");
        assert_eq!(m.slots.iter().filter(|&&b| b == Slot::Jordan).count(), 1);
        for h in [1e-4, 0.01, 0.7] {
            let ms = ModalStep::new(&m, &b, h);
            let dense = Step::from_matrices(&a, &b, h);
            let z0 = nalgebra::DVector::from_vec(vec![0.3, -0.2, 0.1, 0.4]);
            let (u0, r) = (0.7, -1.3);
            let mut out = [0.0; 4];
            dense.apply(&[z0[0], z0[1], z0[2], z0[3], u0, r], &mut out);
            let mut zeta: Vec<f64> = (&m.vinv * &z0).iter().copied().collect();
            let s: Vec<f64> = (0..m.np)
                .map(|i| ms.g0[(i, 0)] * u0 + ms.g1[(i, 0)] * r)
                .collect();
            ms.advance(&mut zeta, &s);
            let z1 = &m.v * nalgebra::DVector::from_vec(zeta);
            for i in 0..4 {
                assert!(
                    (z1[i] - out[i]).abs() < 1e-12,
                    "h {h}: {} vs {}",
                    z1[i],
                    out[i]
                );
            }
        }
    }

    /// The fused partial step equals the analytic step's matrices applied,
    /// on both sides of the series threshold |λh| = 0.5.
    #[test]
    fn fused_partial_step_equals_the_analytic_step() {
        let a =
            DMatrix::from_row_slice(3, 3, &[-0.5, 40.0, 0.0, -40.0, -0.5, 1.0, 0.2, 0.0, -200.0]);
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 1.0, 1.0, 0.3, 0.5, -2.0]);
        let m = Modal::new(&a).unwrap();
        let bm = &m.vinv * &b;
        for h in [1e-6, 1e-3, 0.004, 0.02, 0.3] {
            let st = ModalStep::analytic(&m, &bm, h);
            let (u, r) = ([0.7, -0.2], [1.3, 0.4]);
            let z0 = [0.3, -0.2, 0.1, 0.0];
            let mut want = z0;
            let s: Vec<f64> = (0..m.np)
                .map(|p| {
                    (0..2)
                        .map(|j| st.g0[(p, j)] * u[j] + st.g1[(p, j)] * r[j])
                        .sum()
                })
                .collect();
            st.advance(&mut want, &s);
            let mut got = z0;
            advance_exact(&m, &bm, h, &mut got, &u, &r);
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() < 1e-14 * (1.0 + want[i].abs()),
                    "h {h}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn a_cascades_trailing_modes_come_last_with_zero_leading_parts() {
        // Leading: an oscillator coupled to an overdamped pair (two real
        // modes); trailing: a lightly damped filter driven by state 0.
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(6, 6, &[
            0.0, 1.0, 0.0, 0.0, 0.0, 0.0,
            -40.0, -0.8, 3.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
            2.0, 0.0, -2.0, -5.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            7.0, 0.0, 0.0, 0.0, -900.0, -6.0,
        ]);
        assert_eq!(cascade_split(&a), Some(4));
        let m = Modal::new(&a).expect("well conditioned");
        assert!(
            matches!(m.slots[..], [Slot::Pair(..), Slot::Real(_), Slot::Real(_), Slot::Pair(_, w)] if (w - 29.85).abs() < 0.1),
            "{:?}",
            m.slots
        );
        for j in 4..6 {
            assert!((0..4).all(|i| m.v[(i, j)] == 0.0), "column {j}");
        }
        // Outputs of the leading states: exact zeros on the filter's modes,
        // one register of four; the filter's output needs both.
        let mut c = DMatrix::zeros(2, 6);
        c[(0, 1)] = 1.0;
        c[(1, 5)] = 1.0;
        let rows = &c * &m.v;
        assert!(rows[(0, 4)] == 0.0 && rows[(0, 5)] == 0.0);
        assert_eq!(ModalOutputs::new(&rows).row_groups, (2, 1, 0b10));
        // The basis is still exact: V·Λ·V⁻¹ = A.
        let back = m.v.columns(0, 6) * m.lambda.view((0, 0), (6, 6)) * m.vinv.rows(0, 6);
        assert!((back - &a).norm() < 1e-10 * a.norm());
    }

    #[test]
    fn repeated_eigenvalues_are_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]);
        assert!(Modal::new(&a).is_none());
    }
}
