//! Exact discretization for piecewise-linear input (first-order hold).
//!
//! Over a step of length h on which the road heights are linear in time,
//! `ξ(t) = ξ0 + ξ̇·t`, the state advances exactly as
//! `z(h) = Φ z0 + Γ0 ξ0 + Γ1 ξ̇` with `[Φ Γ0 Γ1]` the top block row of
//! `exp([[A, B, 0], [0, 0, I], [0, 0, 0]]·h)`.

use super::state_space::StateSpace;
use nalgebra::DMatrix;

/// The exact step of length `h_s` as one matrix `[Φ | Γ0 | Γ1]` acting on
/// `w = [z; ξ0; ξ̇]`.
#[derive(Debug, Clone)]
pub struct Step {
    /// Step length, s.
    pub h_s: f64,
    /// `[Φ | Γ0 | Γ1]`, nz × (nz + 2·nu), column-major.
    pub g: DMatrix<f64>,
}

impl Step {
    /// Computes the exact step of length `h_s` for `ss`.
    pub fn new(ss: &StateSpace, h_s: f64) -> Step {
        Step::from_matrices(&ss.a, &ss.b, h_s)
    }

    /// Computes the exact step for `ż = A z + B u` with u linear in time.
    pub fn from_matrices(a: &DMatrix<f64>, b: &DMatrix<f64>, h_s: f64) -> Step {
        let (nz, nu) = (a.nrows(), b.ncols());
        let na = nz + 2 * nu;
        let mut m = DMatrix::zeros(na, na);
        m.view_mut((0, 0), (nz, nz)).copy_from(&(a * h_s));
        m.view_mut((0, nz), (nz, nu)).copy_from(&(b * h_s));
        for j in 0..nu {
            m[(nz + j, nz + nu + j)] = h_s;
        }
        let e = m.exp();
        // h·[[A, B, 0], [0, 0, I], [0, 0, 0]] is the generator of (z, ξ, ξ̇)
        // with ξ̇ constant, so its exponential's top rows act on [z; ξ0; ξ̇].
        let g = e.rows(0, nz).into_owned();
        Step { h_s, g }
    }

    /// `out = G·w` (out has nz entries, w has nz + 2·nu).
    #[inline]
    pub fn apply(&self, w: &[f64], out: &mut [f64]) {
        matvec(&self.g, w, out);
    }
}

/// `out = m·x` for a column-major matrix, without allocation.
#[inline]
pub fn matvec(m: &DMatrix<f64>, x: &[f64], out: &mut [f64]) {
    let nr = m.nrows();
    debug_assert_eq!(out.len(), nr);
    debug_assert_eq!(x.len(), m.ncols());
    out.fill(0.0);
    for (col, &xj) in m.as_slice().chunks_exact(nr).zip(x) {
        for (o, &c) in out.iter_mut().zip(col) {
            *o += c * xj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scalar check: ż = −a z + b u with u = u0 + r t has a closed form.
    #[test]
    fn scalar_first_order_hold() {
        let (a, b, h) = (3.0_f64, 2.0_f64, 0.37_f64);
        let st = Step::from_matrices(
            &DMatrix::from_element(1, 1, -a),
            &DMatrix::from_element(1, 1, b),
            h,
        );
        let (z0, u0, r) = (0.4, -1.2, 5.0);
        let mut out = [0.0];
        st.apply(&[z0, u0, r], &mut out);
        // z(h) = e^{-ah} z0 + b/a (1−e^{-ah}) u0 + b r (h/a − (1−e^{-ah})/a²)
        let e = (-a * h).exp();
        let exact = e * z0 + b / a * (1.0 - e) * u0 + b * r * (h / a - (1.0 - e) / (a * a));
        assert!((out[0] - exact).abs() < 1e-13, "{} vs {exact}", out[0]);
    }
}
