//! Exact steps of any length `h ≤ h_max` in modal form, without
//! transcendental calls (docs/model.md §3.3): the state of each modal block
//! is one complex number `ζ_b = x + jy` (a real mode has `y = 0`), and a
//! step of `h` with an input linear in time, `u(t) = u0 + r·t`, is
//!
//! `ζ_b ← e_b·ζ_b + g0_b·(b_b·u0) + g1_b·(b_b·r)`, with
//! `e = e^{μh}`, `g0 = ∫₀ʰ e^{μτ}dτ`, `g1 = ∫₀ʰ (h − τ)·e^{μτ}dτ`,
//!
//! where `μ` is the block's eigenvalue and `b_b` its row of `B` in modal
//! coordinates. All three follow from one polynomial in the real `h`,
//! `P(h) = Σₙ μⁿhⁿ/(n + 2)!` (φ2's Taylor series): `g1 = h²·P`,
//! `g0 = h + μ·g1`, `e = 1 + μ·g0`. Its degree is chosen so that the
//! series' remainder is below 1e-17 of its value for every block at
//! `h_max`, so the step is exact to rounding. The blocks are stored as
//! structures of arrays, so each operation is one loop over the blocks that
//! the compiler vectorises: a step costs a few hundred flops, which is what
//! makes stepping from breakpoint to breakpoint of a measured road cheap
//! ([`crate::solver`]'s kink chains).

use super::modal::{Modal, ModalOutputs, Slot};
use super::simd::{MulAdd, Plain};
use nalgebra::DMatrix;

/// Blocks are computed four at a time (a vector register of doubles).
const LANES: usize = 4;

/// Four complex numbers, as their real and imaginary parts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct C4 {
    /// Real parts.
    pub re: [f64; LANES],
    /// Imaginary parts (0 for a real mode).
    pub im: [f64; LANES],
}

impl C4 {
    /// Lane-wise `a·b + c` (complex).
    #[inline(always)]
    fn mul_add<M: MulAdd>(a: &C4, b: &C4, c: &C4) -> C4 {
        let mut o = C4::default();
        for l in 0..LANES {
            o.re[l] = M::mad(a.re[l], b.re[l], M::mad(-a.im[l], b.im[l], c.re[l]));
            o.im[l] = M::mad(a.re[l], b.im[l], M::mad(a.im[l], b.re[l], c.im[l]));
        }
        o
    }

    /// Lane-wise `a·b` (complex).
    #[inline(always)]
    fn mul<M: MulAdd>(a: &C4, b: &C4) -> C4 {
        C4::mul_add::<M>(a, b, &C4::default())
    }

    /// Lane-wise `self + a·x` (x real).
    #[inline(always)]
    fn add_scaled<M: MulAdd>(&mut self, a: &C4, x: f64) {
        for l in 0..LANES {
            self.re[l] = M::mad(a.re[l], x, self.re[l]);
            self.im[l] = M::mad(a.im[l], x, self.im[l]);
        }
    }
}

/// The largest `|μ|·h_max` the series serves (degree 22 at most); a block
/// faster than that makes [`PartialSteps::new`] decline.
pub const MAX_MU_H: f64 = 2.0;

/// The modal state of a [`PartialSteps`]: its blocks' complex values, four
/// to a group.
pub type Blocks = Vec<C4>;

/// One group of four blocks: eigenvalues, the Horner coefficients of P
/// (highest degree first, `μⁿ/(n + 2)!`, as many as the group's fastest
/// block needs).
#[derive(Debug, Clone)]
struct Group {
    mu: C4,
    coef: Vec<C4>,
}

/// The exact modal steps of one configuration for lengths up to `h_max_s`
/// (see the module's text), with its outputs on the blocks.
#[derive(Debug, Clone)]
pub struct PartialSteps {
    /// Where each block's value lives in the modal coordinates: its first
    /// coordinate and whether it is a pair, by (group, lane).
    places: Vec<(usize, bool)>,
    groups: Vec<Group>,
    /// `b_b` per input, one C4 a group.
    b_in: Vec<Blocks>,
    /// Output rows on the blocks: `y_r = Σ_b c_re·Re ζ_b + c_im·Im ζ_b`.
    c_out: Vec<Blocks>,
    /// Their time derivatives: rows on the blocks (`c·μ`) and the inputs'
    /// part, `Σ_b c·b_i` per output and input (`n_out × nu`).
    c_rate: Vec<Blocks>,
    c_in: Vec<f64>,
    /// The step of exactly `h_max_s`: `(e, g0, g1)` per group.
    full: Vec<[C4; 3]>,
    /// The longest step, s.
    pub h_max_s: f64,
}

impl PartialSteps {
    /// The steps of the basis `m` with `bm` (B in modal coordinates, np ×
    /// nu) and the output rows `outs`, for lengths up to `h_max_s`; `None`
    /// for a basis with a Jordan block (a free rigid-body motion) or a mode
    /// with `|μ|·h_max_s` over [`MAX_MU_H`].
    pub fn new(
        m: &Modal,
        bm: &DMatrix<f64>,
        outs: &ModalOutputs,
        h_max_s: f64,
    ) -> Option<PartialSteps> {
        // (coordinate, pair, μ) per block, fastest first: a group's series
        // is as long as its fastest block needs.
        let mut blocks = Vec::new();
        let mut at = 0;
        for sl in &m.slots {
            let (re, im, pair) = match *sl {
                // The pair acts on x + jy as multiplication by σ − jω.
                Slot::Pair(s, w) => (s, -w, true),
                Slot::Real(r) => (r, 0.0, false),
                Slot::Jordan => return None,
            };
            blocks.push((at, pair, re, im));
            at += if pair { 2 } else { 1 };
        }
        let speed = |b: &(usize, bool, f64, f64)| b.2.hypot(b.3) * h_max_s;
        blocks.sort_by(|a, b| speed(b).total_cmp(&speed(a)));
        if !(h_max_s > 0.0 && blocks.first().is_none_or(|b| speed(b) <= MAX_MU_H)) {
            return None;
        }
        let n_groups = blocks.len().div_ceil(LANES);
        let mut groups = Vec::with_capacity(n_groups);
        for g in 0..n_groups {
            let lanes = &blocks[g * LANES..((g + 1) * LANES).min(blocks.len())];
            let mut mu = C4::default();
            for (l, b) in lanes.iter().enumerate() {
                (mu.re[l], mu.im[l]) = (b.2, b.3);
            }
            let degree = series_degree(speed(&lanes[0]));
            // μⁿ/(n + 2)! for n = 0..=degree, then reversed for Horner.
            let mut coef = Vec::with_capacity(degree + 1);
            let mut c = C4 {
                re: [0.5; LANES],
                im: [0.0; LANES],
            };
            for n in 0..=degree {
                coef.push(c);
                let next = C4::mul::<Plain>(&c, &mu);
                let f = 1.0 / (n + 3) as f64;
                c = C4::default();
                c.add_scaled::<Plain>(&next, f);
            }
            coef.reverse();
            groups.push(Group { mu, coef });
        }
        let places: Vec<(usize, bool)> = blocks.iter().map(|b| (b.0, b.1)).collect();
        let gather = |col: &dyn Fn(usize) -> f64| -> Blocks {
            let mut v = vec![C4::default(); n_groups];
            for (b, &(p, pair)) in places.iter().enumerate() {
                v[b / LANES].re[b % LANES] = col(p);
                v[b / LANES].im[b % LANES] = if pair { col(p + 1) } else { 0.0 };
            }
            v
        };
        let b_in: Vec<Blocks> = (0..bm.ncols()).map(|i| gather(&|p| bm[(p, i)])).collect();
        let rows = outs.rows();
        let np = m.np;
        let c_out: Vec<Blocks> = (0..outs.n_outputs())
            .map(|r| gather(&|p| rows[r * np + p]))
            .collect();
        // ẏ = Σ_b c·(μ·ζ_b + Σ_i b_i·u_i), c acting as (Re, Im).
        let c_rate = c_out
            .iter()
            .map(|c| {
                c.iter()
                    .zip(&groups)
                    .map(|(c, g)| {
                        let mut d = C4::default();
                        for l in 0..LANES {
                            d.re[l] = c.re[l] * g.mu.re[l] + c.im[l] * g.mu.im[l];
                            d.im[l] = c.im[l] * g.mu.re[l] - c.re[l] * g.mu.im[l];
                        }
                        d
                    })
                    .collect()
            })
            .collect();
        let c_in = c_out
            .iter()
            .flat_map(|c| b_in.iter().map(move |bi| dot::<Plain>(c, bi)))
            .collect();
        let mut steps = PartialSteps {
            places,
            groups,
            b_in,
            c_out,
            c_rate,
            c_in,
            full: Vec::new(),
            h_max_s,
        };
        steps.full = steps
            .groups
            .iter()
            .map(|g| factors::<Plain>(g, h_max_s))
            .collect();
        Some(steps)
    }

    /// A zero state.
    pub fn zeros(&self) -> Blocks {
        vec![C4::default(); self.groups.len()]
    }

    /// The number of groups of four blocks.
    pub fn n_groups(&self) -> usize {
        self.groups.len()
    }

    /// The blocks of the modal coordinates `zeta` (np long).
    pub fn load(&self, zeta: &[f64], z: &mut Blocks) {
        z.iter_mut().for_each(|c| *c = C4::default());
        for (b, &(p, pair)) in self.places.iter().enumerate() {
            z[b / LANES].re[b % LANES] = zeta[p];
            z[b / LANES].im[b % LANES] = if pair { zeta[p + 1] } else { 0.0 };
        }
    }

    /// The modal coordinates (np long, padding zero) of the blocks `z`.
    pub fn store(&self, z: &Blocks, zeta: &mut [f64]) {
        zeta.iter_mut().for_each(|v| *v = 0.0);
        for (b, &(p, pair)) in self.places.iter().enumerate() {
            zeta[p] = z[b / LANES].re[b % LANES];
            if pair {
                zeta[p + 1] = z[b / LANES].im[b % LANES];
            }
        }
    }

    /// `Σᵢ b_i·v_i` per block: the modal input of the input values `v`.
    #[inline(always)]
    pub fn input_sum<M: MulAdd>(&self, v: &[f64], out: &mut Blocks) {
        for (g, o) in out.iter_mut().enumerate() {
            let mut acc = C4::default();
            for (bi, &vi) in self.b_in.iter().zip(v) {
                acc.add_scaled::<M>(&bi[g], vi);
            }
            *o = acc;
        }
    }

    /// Advances `z` by the exact step of `h_s` (0 < h ≤ h_max) with inputs
    /// `u0 + rate·t`, given as their modal inputs `bu` and `br`
    /// ([`PartialSteps::input_sum`]): `z ← e·z + g0·bu + g1·br`.
    #[inline(always)]
    pub fn advance_sums<M: MulAdd>(&self, h_s: f64, z: &mut Blocks, bu: &Blocks, br: &Blocks) {
        let full = h_s == self.h_max_s;
        for (g, (zg, grp)) in z.iter_mut().zip(&self.groups).enumerate() {
            let [e, g0, g1] = if full {
                self.full[g]
            } else {
                factors::<M>(grp, h_s)
            };
            let c = C4::mul::<M>(&g1, &br[g]);
            let b = C4::mul_add::<M>(&g0, &bu[g], &c);
            *zg = C4::mul_add::<M>(&e, zg, &b);
        }
    }

    /// The outputs `C·ζ` (without the inputs' feedthrough) into `y`.
    #[inline(always)]
    pub fn outputs<M: MulAdd>(&self, z: &Blocks, y: &mut [f64]) {
        for (yr, c) in y.iter_mut().zip(&self.c_out) {
            *yr = dot::<M>(c, z);
        }
    }

    /// The time derivative of output `r`'s `C·ζ` at the state `z` with the
    /// inputs `u` (per second; without the feedthrough's own derivative).
    #[inline(always)]
    pub fn output_rate<M: MulAdd>(&self, r: usize, z: &Blocks, u: &[f64]) -> f64 {
        let mut v = dot::<M>(&self.c_rate[r], z);
        let nu = self.b_in.len();
        for (i, ui) in u.iter().enumerate() {
            v = M::mad(self.c_in[r * nu + i], *ui, v);
        }
        v
    }
}

/// `Σ_b c_re·Re z_b + c_im·Im z_b`, in four lanes (the real and imaginary
/// parts in two chains: half the latency of one).
#[inline(always)]
fn dot<M: MulAdd>(c: &[C4], z: &[C4]) -> f64 {
    let (mut re, mut im) = ([0.0f64; LANES], [0.0f64; LANES]);
    for (c, z) in c.iter().zip(z) {
        for l in 0..LANES {
            re[l] = M::mad(c.re[l], z.re[l], re[l]);
            im[l] = M::mad(c.im[l], z.im[l], im[l]);
        }
    }
    ((re[0] + im[0]) + (re[1] + im[1])) + ((re[2] + im[2]) + (re[3] + im[3]))
}

/// `(e, g0, g1)` of a step of `h_s` for one group: `g1 = h²·P(h)`,
/// `g0 = h + μ·g1`, `e = 1 + μ·g0`.
#[inline(always)]
fn factors<M: MulAdd>(g: &Group, h_s: f64) -> [C4; 3] {
    let mut p = C4::default();
    for c in &g.coef {
        for l in 0..LANES {
            p.re[l] = M::mad(p.re[l], h_s, c.re[l]);
            p.im[l] = M::mad(p.im[l], h_s, c.im[l]);
        }
    }
    let mut g1 = C4::default();
    g1.add_scaled::<M>(&p, h_s * h_s);
    let h = C4 {
        re: [h_s; LANES],
        ..C4::default()
    };
    let g0 = C4::mul_add::<M>(&g.mu, &g1, &h);
    let one = C4 {
        re: [1.0; LANES],
        ..C4::default()
    };
    let e = C4::mul_add::<M>(&g.mu, &g0, &one);
    [e, g0, g1]
}

/// The least degree N with `xᴺ⁺¹/(N + 3)!` (φ2's first omitted term, and
/// the tail it bounds for x ≤ 2) below 1e-17·(1/2), φ2's least value
/// magnitude near 0.
fn series_degree(x: f64) -> usize {
    let mut term = 0.5; // x⁰/2!
    for n in 0..40 {
        term *= x / (n + 3) as f64;
        if term < 0.5e-17 {
            return n;
        }
    }
    40
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::modal;

    /// A 5-state system: a slow lightly damped pair, a fast pair near the
    /// series' limit, a real mode — mixed by a dense change of basis.
    fn system() -> (DMatrix<f64>, DMatrix<f64>) {
        let d = DMatrix::from_row_slice(
            5,
            5,
            &[
                -0.8, 9.0, 0.0, 0.0, 0.0, //
                -9.0, -0.8, 0.0, 0.0, 0.0, //
                0.0, 0.0, -700.0, 900.0, 0.0, //
                0.0, 0.0, -900.0, -700.0, 0.0, //
                0.0, 0.0, 0.0, 0.0, -35.0,
            ],
        );
        let t = DMatrix::from_fn(5, 5, |i, j| {
            if i == j {
                2.0
            } else {
                0.3 * ((i * 5 + j) as f64).sin()
            }
        });
        let a = &t * d * t.clone().try_inverse().unwrap();
        let b = DMatrix::from_fn(5, 2, |i, j| ((i + 3 * j) as f64).cos());
        (a, b)
    }

    /// A step of `h` with inputs `u0 + rate·t`.
    fn advance(ps: &PartialSteps, h: f64, z: &mut Blocks, u0: &[f64], rate: &[f64]) {
        let (mut bu, mut br) = (ps.zeros(), ps.zeros());
        ps.input_sum::<Plain>(u0, &mut bu);
        ps.input_sum::<Plain>(rate, &mut br);
        ps.advance_sums::<Plain>(h, z, &bu, &br);
    }

    #[test]
    fn steps_equal_the_closed_forms_of_the_exact_modal_step() {
        let (a, b) = system();
        let m = modal::Modal::new(&a).unwrap();
        let bm = &m.vinv * &b;
        let outs = modal::ModalOutputs::new(&DMatrix::from_fn(2, m.np, |r, c| (r + c) as f64));
        let h_max = 1e-3;
        let ps = PartialSteps::new(&m, &bm, &outs, h_max).unwrap();
        let (u0, rate) = ([0.02, -0.01], [0.3, 0.7]);
        for (k, h) in [1e-3, 7.3e-4, 1.9e-4, 3.1e-6, 1e-9].into_iter().enumerate() {
            let zeta0: Vec<f64> = (0..m.np)
                .map(|i| if i < 5 { ((i + k) as f64).sin() } else { 0.0 })
                .collect();
            let mut exact = zeta0.clone();
            modal::advance_exact(&m, &bm, h, &mut exact, &u0, &rate);
            let mut z = ps.zeros();
            ps.load(&zeta0, &mut z);
            advance(&ps, h, &mut z, &u0, &rate);
            let mut got = vec![0.0; m.np];
            ps.store(&z, &mut got);
            let scale = exact.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (g, e) in got.iter().zip(&exact) {
                assert!((g - e).abs() <= 1e-14 * scale, "h = {h}: {g} vs {e}");
            }
            // The outputs are the rows on the coordinates.
            let mut y = [0.0; 2];
            ps.outputs::<Plain>(&z, &mut y);
            let mut y_ref = [0.0; 2];
            outs.apply(&exact, &mut y_ref);
            for (g, e) in y.iter().zip(&y_ref) {
                assert!((g - e).abs() <= 1e-13 * e.abs().max(scale), "{g} vs {e}");
            }
        }
    }

    #[test]
    fn output_rates_are_the_derivatives_of_the_outputs() {
        let (a, b) = system();
        let m = modal::Modal::new(&a).unwrap();
        let bm = &m.vinv * &b;
        let outs = modal::ModalOutputs::new(&DMatrix::from_fn(1, m.np, |_, c| 1.0 + c as f64));
        let ps = PartialSteps::new(&m, &bm, &outs, 1e-3).unwrap();
        let zeta0: Vec<f64> = (0..m.np)
            .map(|i| if i < 5 { 0.1 * i as f64 } else { 0.0 })
            .collect();
        let (u0, rate) = ([0.02, -0.01], [0.3, 0.7]);
        let mut z = ps.zeros();
        ps.load(&zeta0, &mut z);
        // Central difference of the exact trajectory around t = 1e-4.
        let at = |t: f64| {
            let mut zz = z.clone();
            advance(&ps, t, &mut zz, &u0, &rate);
            let mut y = [0.0];
            ps.outputs::<Plain>(&zz, &mut y);
            y[0]
        };
        let (t, e) = (1e-4, 1e-7);
        let mut zt = z.clone();
        advance(&ps, t, &mut zt, &u0, &rate);
        let u_t = [u0[0] + rate[0] * t, u0[1] + rate[1] * t];
        let d_t = ps.output_rate::<Plain>(0, &zt, &u_t);
        let fd = (at(t + e) - at(t - e)) / (2.0 * e);
        assert!(
            (d_t - fd).abs() <= 1e-6 * fd.abs().max(1.0),
            "{d_t} vs {fd}"
        );
    }

    #[test]
    fn declines_a_mode_too_fast_for_the_series() {
        let (a, b) = system();
        let m = modal::Modal::new(&a).unwrap();
        let bm = &m.vinv * &b;
        let outs = modal::ModalOutputs::new(&DMatrix::zeros(1, m.np));
        // |μ| = 1140 /s: at 1 ms 1.14 (served), at 2 ms 2.28 (declined).
        assert!(PartialSteps::new(&m, &bm, &outs, 1e-3).is_some());
        assert!(PartialSteps::new(&m, &bm, &outs, 2e-3).is_none());
    }

    #[test]
    fn degree_bounds_the_remainder() {
        assert_eq!(series_degree(0.0), 0);
        // x = 0.63: 0.63¹⁵/17! = 2.8e-18 < 5e-18 ≤ 0.63¹⁴/16!.
        assert_eq!(series_degree(0.63), 14);
        assert!(series_degree(MAX_MU_H) <= 24);
    }
}
