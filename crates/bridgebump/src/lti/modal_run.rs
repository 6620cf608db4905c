//! The blocked modal recurrences run over many steps (docs/model.md §3,
//! §3.2): a crossing's samples in modal form ([`run`]) and a record
//! through a modal filter ([`filter_run`]), each dispatched to its SIMD
//! kernel in [`super::simd`] where the processor has one, with the scalar
//! form here as the fallback and the reference.

use super::modal::{AffineOutputs, ModalOutputs, ModalStep};
use super::simd;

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
    /// Outputs per step.
    pub n_out: usize,
    /// Steps.
    pub n_steps: usize,
    /// The outputs, `n_steps·n_out` of them (8 more let the SIMD kernels
    /// store whole registers).
    pub y: &'a mut [f64],
}

/// Runs `r` with the state held in registers (AVX-512 or AVX2 where the
/// processor has them, else the portable loop).
pub fn run(mut r: ModalRun<'_>) {
    assert!(r.y.len() >= r.n_steps * r.n_out);
    assert!(r.affine.a.len() >= r.n_out && r.affine.d.len() >= r.n_out);
    let _ftz = simd::FlushSubnormals::new();
    if simd::modal_run(&mut r) {
        return;
    }
    run_portable(&mut r);
}

/// [`run`] without SIMD kernels: the reference they are tested against.
pub(crate) fn run_portable(r: &mut ModalRun<'_>) {
    let n_out = r.n_out;
    for j in 0..r.n_steps {
        r.st.advance(r.zeta, r.s);
        for (x, d) in r.s.iter_mut().zip(r.ds) {
            *x += *d;
        }
        let yj = &mut r.y[j * n_out..(j + 1) * n_out];
        r.outs.apply(r.zeta, yj);
        let jj = r.affine.j0 + j as f64;
        for (k, v) in yj.iter_mut().enumerate() {
            *v += r.affine.a[k] + jj * r.affine.d[k];
        }
    }
}

/// A whole record through a modal filter: `y_k = c·ζ_k + d·v_k` with
/// `ζ_k = α⊙ζ_{k−1} + β⊙swap(ζ_{k−1}) + g0·v_{k−1} + g1·(v_k − v_{k−1})/dt`,
/// ζ_0 = 0. The state stays in registers for up to 16 states.
#[allow(clippy::too_many_arguments)]
pub fn filter_run(
    st: &ModalStep,
    g0: &[f64],
    g1: &[f64],
    c: &[f64],
    d: f64,
    v: &[f64],
    inv_dt: f64,
    out: &mut Vec<f64>,
) {
    out.clear();
    if v.is_empty() {
        return;
    }
    if simd::modal_filter_run(st, g0, g1, c, d, v, inv_dt, out) {
        return;
    }
    let mut zeta = vec![0.0; c.len()];
    out.push(d * v[0]);
    for k in 1..v.len() {
        let y = filter_step(
            st,
            g0,
            g1,
            c,
            &mut zeta,
            v[k - 1],
            (v[k] - v[k - 1]) * inv_dt,
        );
        out.push(y + d * v[k]);
    }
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

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    /// Every kernel of [`run`] the processor has against the portable loop,
    /// on every vehicle's modal basis with Wk (and Wf), arbitrary states
    /// and inputs, step counts odd and even (the AVX-512 kernel takes two
    /// steps a pass): the outputs and the final state agree to 1e-12 of
    /// their size. The AVX2 kernel must be there on x86-64 (the test
    /// fails otherwise); the AVX-512 one is checked where the processor
    /// has it (`cpu_has_avx512`).
    #[test]
    fn each_kernel_is_the_portable_recurrence() {
        assert!(
            simd::cpu_has_avx2_fma(),
            "this x86-64 processor lacks AVX2/FMA"
        );
        type Kernel = fn(&mut ModalRun<'_>) -> bool;
        let mut kernels: Vec<(&str, Kernel)> = vec![("avx2", simd::modal_run_256)];
        if simd::cpu_has_avx512() {
            kernels.push(("avx512", simd::modal_run_512));
        }
        for vehicle in ["five-dof", "half-car", "three-dof", "quarter-car"] {
            for msdv in [false, true] {
                let sc = crate::scenario::Scenario {
                    vehicle: Some(vehicle.into()),
                    ..crate::paper::case_two_slab()
                };
                let ev = sc.resolve().unwrap().evaluator(msdv).unwrap();
                let md = ev.model.config(0).modal.as_ref().expect("a modal basis");
                let (np, n_out) = (md.basis.np, md.out_z.n_outputs());
                let wave = |k: usize, f: f64| -> Vec<f64> {
                    (0..np).map(|i| ((i + k) as f64 * f).sin()).collect()
                };
                let a: Vec<f64> = (0..n_out).map(|r| 0.3 - r as f64).collect();
                let d: Vec<f64> = (0..n_out).map(|r| 1e-3 * (r as f64 - 1.5)).collect();
                for steps in [1, 2, 3, 8, 255, 301] {
                    let one = |k: Option<Kernel>| {
                        let (mut zeta, mut s, ds) = (wave(1, 0.7), wave(2, 1.3), wave(3, 0.1));
                        let mut y = vec![0.0; steps * n_out + 8];
                        let affine = AffineOutputs {
                            a: &a,
                            d: &d,
                            j0: 5.0,
                        };
                        let mut r = ModalRun {
                            st: &md.step,
                            outs: &md.out_z,
                            zeta: &mut zeta,
                            s: &mut s,
                            ds: &ds,
                            affine,
                            n_out,
                            n_steps: steps,
                            y: &mut y,
                        };
                        match k {
                            Some(k) => assert!(k(&mut r)),
                            None => run_portable(&mut r),
                        }
                        y.truncate(steps * n_out);
                        [y, zeta, s]
                    };
                    let want = one(None);
                    for (name, k) in &kernels {
                        let got = one(Some(*k));
                        for (g, w) in got.iter().zip(&want) {
                            let size = w.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                            for (i, (p, q)) in g.iter().zip(w).enumerate() {
                                assert!(
                                    (p - q).abs() <= 1e-12 * size,
                                    "{vehicle} {msdv} {name} {steps} steps, [{i}]: {p} vs {q}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}
