//! Eight steps' outputs from one state (docs/model.md §3.2, "Eight steps a
//! pass"). Inside a modal block the input term is a ramp, `s_j = s_0 + j·Δs`,
//! so the outputs of steps j … j+7 depend on the state ζ_j alone:
//!
//! `y_{j+k} = C·A^{k+1}·ζ_j + C·S_k·s_j + C·T_k·Δs + affine(j+k)`, k = 0 … 7,
//!
//! with `S_k = Σ_{q≤k} A^q` and `T_k = Σ_{m≤k} m·A^{k−m}`, and the state
//! eight steps on is `ζ_{j+8} = A^8·ζ_j + S_7·s_j + T_7·Δs`. The tables here
//! hold those matrices, each output row's eight steps in the eight lanes of
//! one register, for the AVX-512 block kernel ([`super::simd`]): a pass
//! broadcasts each state once and adds it to the four outputs' eight steps
//! with one fused multiply-add each, with no horizontal sums.

/// Outputs an octet table holds (rider acceleration, two tire forces and
/// the weighted acceleration: every vehicle's rows with Wk).
pub const OCTET_OUTPUTS: usize = 4;

/// Eight values on one cache line: lane k belongs to step k of an octet.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
pub struct Lanes8(pub [f64; 8]);

/// A block-diagonal matrix of 2×2 blocks on the states (2p, 2p+1), stored
/// as [`super::modal::ModalStep`] stores e^{Λh}: `(M·ζ)_i = alpha_i·ζ_i + beta_i·ζ_{i^1}`
/// (`i^1` the other state of i's pair).
#[derive(Debug, Clone, PartialEq)]
pub struct PairBlocks {
    /// Diagonal entries.
    pub alpha: Vec<f64>,
    /// The entry that couples a state to the other of its pair.
    pub beta: Vec<f64>,
}

impl PairBlocks {
    /// `c·I` on `n` states.
    fn scaled_identity(n: usize, c: f64) -> PairBlocks {
        PairBlocks {
            alpha: vec![c; n],
            beta: vec![0.0; n],
        }
    }

    /// The product `self·o`.
    fn mul(&self, o: &PairBlocks) -> PairBlocks {
        let n = self.alpha.len();
        let (a, b) = (&self.alpha, &self.beta);
        PairBlocks {
            alpha: (0..n)
                .map(|i| a[i] * o.alpha[i] + b[i] * o.beta[i ^ 1])
                .collect(),
            beta: (0..n)
                .map(|i| a[i] * o.beta[i] + b[i] * o.alpha[i ^ 1])
                .collect(),
        }
    }

    /// The sum `self + o`.
    fn add(&self, o: &PairBlocks) -> PairBlocks {
        let sum = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p + q).collect();
        PairBlocks {
            alpha: sum(&self.alpha, &o.alpha),
            beta: sum(&self.beta, &o.beta),
        }
    }

    /// The row vector `r·self`.
    fn row_times(&self, r: &[f64]) -> Vec<f64> {
        (0..r.len())
            .map(|i| r[i] * self.alpha[i] + r[i ^ 1] * self.beta[i ^ 1])
            .collect()
    }
}

/// The octet tables of one configuration's modal step and four output rows.
#[derive(Debug, Clone)]
pub struct OutputOctets {
    /// States (even).
    n: usize,
    /// Per output row, one past its last state with a non-zero entry in
    /// any table (the kernel skips the exact zeros past it).
    row_len: [usize; OCTET_OUTPUTS],
    /// `C·A^{k+1}`: entry `i·4 + r` holds row r's coefficient of ζ_i for
    /// the eight steps k.
    state: Vec<Lanes8>,
    /// `C·S_k`, on the input term s_j, laid out as `state`.
    ramp: Vec<Lanes8>,
    /// `C·T_k`, on its increment Δs, laid out as `state`.
    slope: Vec<Lanes8>,
    /// `A^8`, `S_7`, `T_7`: the state eight steps on.
    a8: PairBlocks,
    s7: PairBlocks,
    t7: PairBlocks,
}

impl OutputOctets {
    /// The tables of the step `A` (its 2×2 blocks as `alpha`, `beta`:
    /// [`PairBlocks`]) and the output rows `rows` (row-major, each as long
    /// as `alpha`); `None` unless there are exactly [`OCTET_OUTPUTS`] rows
    /// on an even number of states.
    pub fn new(alpha: &[f64], beta: &[f64], rows: &[f64]) -> Option<OutputOctets> {
        let n = alpha.len();
        if beta.len() != n || rows.len() != n * OCTET_OUTPUTS || n == 0 || !n.is_multiple_of(2) {
            return None;
        }
        let a = PairBlocks {
            alpha: alpha.to_vec(),
            beta: beta.to_vec(),
        };
        let lanes = || vec![Lanes8::default(); n * OCTET_OUTPUTS];
        let (mut state, mut ramp, mut slope) = (lanes(), lanes(), lanes());
        for (r, c) in rows.chunks_exact(n).enumerate() {
            // Rows by their recurrences: c·A^{k+1} = (c·A^k)·A,
            // c·S_k = (c·S_{k−1})·A + c, c·T_k = (c·T_{k−1})·A + k·c.
            let (mut pw, mut sk, mut tk) = (c.to_vec(), c.to_vec(), vec![0.0; n]);
            for k in 0..8 {
                if k > 0 {
                    let (ps, pt) = (a.row_times(&sk), a.row_times(&tk));
                    sk = ps.iter().zip(c).map(|(p, ci)| p + ci).collect();
                    tk = pt.iter().zip(c).map(|(p, ci)| p + k as f64 * ci).collect();
                }
                pw = a.row_times(&pw);
                for i in 0..n {
                    state[i * OCTET_OUTPUTS + r].0[k] = pw[i];
                    ramp[i * OCTET_OUTPUTS + r].0[k] = sk[i];
                    slope[i * OCTET_OUTPUTS + r].0[k] = tk[i];
                }
            }
        }
        let row_len = std::array::from_fn(|r| {
            let nonzero = |i: usize| {
                [&state, &ramp, &slope]
                    .iter()
                    .any(|t| t[i * OCTET_OUTPUTS + r].0.iter().any(|v| *v != 0.0))
            };
            (0..n).rposition(nonzero).map_or(0, |i| i + 1)
        });
        // A^8, S_7 = Σ_{q≤7} A^q and T_7 = Σ_{m≤7} m·A^{7−m}, by the same
        // recurrences on the blocks.
        let (mut a8, mut s7, mut t7) = (
            a.clone(),
            PairBlocks::scaled_identity(n, 1.0),
            PairBlocks::scaled_identity(n, 0.0),
        );
        for k in 1..8 {
            a8 = a8.mul(&a);
            s7 = a.mul(&s7).add(&PairBlocks::scaled_identity(n, 1.0));
            t7 = a.mul(&t7).add(&PairBlocks::scaled_identity(n, k as f64));
        }
        Some(OutputOctets {
            n,
            row_len,
            state,
            ramp,
            slope,
            a8,
            s7,
            t7,
        })
    }

    /// States.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Per output row, one past its last state with a non-zero entry.
    pub fn row_len(&self) -> [usize; OCTET_OUTPUTS] {
        self.row_len
    }

    /// The longest row length short of the longest (the longest when all
    /// are equal): where the rows on the leading states end, and the
    /// states past it are summed for the rows that need them.
    pub fn leading_len(&self) -> usize {
        let longest = self.row_len.iter().copied().max().unwrap_or(0);
        self.row_len
            .iter()
            .copied()
            .filter(|&l| l < longest)
            .max()
            .unwrap_or(longest)
    }

    /// The tables on ζ_j, s_j and Δs (entry `i·4 + r`, lane k).
    pub fn tables(&self) -> [&[Lanes8]; 3] {
        [&self.state, &self.ramp, &self.slope]
    }

    /// `A^8`, `S_7` and `T_7`: `ζ_{j+8} = A^8·ζ_j + S_7·s_j + T_7·Δs`.
    pub fn eight_on(&self) -> [&PairBlocks; 3] {
        [&self.a8, &self.s7, &self.t7]
    }

    /// The modal part of the outputs of steps j … j+7 (`y[k·4 + r]`,
    /// without the affine part) from the state `zeta` before step j, the
    /// input term `s` of step j and its increment `ds`: the formula of the
    /// module's head in scalar form (the reference for the kernel's).
    pub fn outputs(&self, zeta: &[f64], s: &[f64], ds: &[f64]) -> [f64; 8 * OCTET_OUTPUTS] {
        let mut y = [0.0; 8 * OCTET_OUTPUTS];
        for (table, v) in self.tables().into_iter().zip([zeta, s, ds]) {
            for i in 0..self.n {
                for r in 0..OCTET_OUTPUTS {
                    for k in 0..8 {
                        y[k * OCTET_OUTPUTS + r] += table[i * OCTET_OUTPUTS + r].0[k] * v[i];
                    }
                }
            }
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A step of general 2×2 blocks on six states (a damped rotation, a
    /// pair of real modes, a sheared block) and four output rows.
    fn system() -> (PairBlocks, Vec<f64>) {
        let a = PairBlocks {
            alpha: vec![0.97, 0.97, 0.9, 0.6, 0.95, 0.8],
            beta: vec![0.12, -0.12, 0.0, 0.0, 0.05, -0.3],
        };
        let rows: Vec<f64> = (0..4 * 6).map(|i| ((i * 7) as f64 * 0.37).sin()).collect();
        (a, rows)
    }

    /// The dense matrix of `blocks` (n × n).
    fn dense(blocks: &PairBlocks) -> DMatrix<f64> {
        let n = blocks.alpha.len();
        DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                blocks.alpha[i]
            } else if j == (i ^ 1) {
                blocks.beta[i]
            } else {
                0.0
            }
        })
    }

    /// Every table against the matrix powers and sums formed densely
    /// (nalgebra), and the octet's outputs and state against eight steps
    /// of the recurrence `ζ ← Aζ + s, s ← s + Δs` stepped densely.
    #[test]
    fn octets_are_eight_steps_of_the_recurrence() {
        let (blocks, rows) = system();
        let n = blocks.alpha.len();
        let oc = OutputOctets::new(&blocks.alpha, &blocks.beta, &rows).expect("four rows");
        let c = DMatrix::from_row_slice(4, n, &rows);
        let a = dense(&blocks);
        let eye = DMatrix::<f64>::identity(n, n);
        let (mut pw, mut sk, mut tk) = (a.clone(), eye.clone(), DMatrix::zeros(n, n));
        for k in 0..8 {
            if k > 0 {
                pw = &pw * &a;
                sk = &a * &sk + &eye;
                tk = &a * &tk + &eye * k as f64;
            }
            for (t, want) in oc.tables().into_iter().zip([&c * &pw, &c * &sk, &c * &tk]) {
                for r in 0..4 {
                    for i in 0..n {
                        let got = t[i * 4 + r].0[k];
                        assert!((got - want[(r, i)]).abs() <= 1e-13, "k {k} r {r} i {i}");
                    }
                }
            }
        }
        let want = [pw, sk, tk];
        for (b, w) in oc.eight_on().into_iter().zip(&want) {
            assert!((dense(b) - w).abs().max() <= 1e-13);
        }
        // Outputs and state against stepping.
        let wave = |f: f64| DVector::from_fn(n, |i, _| (i as f64 * f + 0.2).sin());
        let (z0, s0, ds) = (wave(0.9), wave(1.7), wave(0.3));
        let got = oc.outputs(z0.as_slice(), s0.as_slice(), ds.as_slice());
        let (mut z, mut s) = (z0.clone(), s0.clone());
        for k in 0..8 {
            z = &a * &z + &s;
            s += &ds;
            let y = &c * &z;
            for r in 0..4 {
                let g = got[k * 4 + r];
                assert!(
                    (g - y[r]).abs() <= 1e-12 * (1.0 + y[r].abs()),
                    "k {k} r {r}"
                );
            }
        }
        let [a8, s7, t7] = oc.eight_on();
        let on = dense(a8) * &z0 + dense(s7) * &s0 + dense(t7) * &ds;
        assert!((on - z).abs().max() <= 1e-12);
    }

    /// Rows on the first pair only have zeros past it in every table (the
    /// length the kernel skips by), and other shapes have no tables.
    #[test]
    fn rows_on_the_leading_states_end_early() {
        let (blocks, mut rows) = system();
        let n = blocks.alpha.len();
        for r in 0..3 {
            rows[r * n + 2..(r + 1) * n].fill(0.0);
        }
        let oc = OutputOctets::new(&blocks.alpha, &blocks.beta, &rows).expect("four rows");
        assert_eq!(oc.row_len(), [2, 2, 2, n]);
        assert_eq!(oc.leading_len(), 2);
        assert!(OutputOctets::new(&blocks.alpha, &blocks.beta, &rows[..3 * n]).is_none());
        assert!(OutputOctets::new(&blocks.alpha[..5], &blocks.beta[..5], &rows[..20]).is_none());
    }
}
