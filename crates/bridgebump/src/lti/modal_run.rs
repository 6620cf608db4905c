//! The blocked modal recurrences run over many steps (docs/model.md §3,
//! §3.2): a crossing's samples in modal form ([`run`]) and a record
//! through a modal filter ([`filter_run`]), each dispatched to its SIMD
//! kernel in [`super::simd`] where the processor has one, with the scalar
//! form here as the fallback and the reference.

pub use super::modal::{ModalFilter, ModalRun};
use super::simd;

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

/// An implementation of [`run`]: the portable loop or one of the SIMD
/// kernels (tests and benchmarks compare them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModalKernel {
    /// The scalar loop, on any processor.
    Portable,
    /// The AVX2/FMA kernel (x86-64 with AVX2 and FMA).
    Avx2,
    /// The AVX-512 kernel (x86-64 with AVX-512F).
    Avx512,
}

/// Runs `r` with `kernel`, whatever `BRIDGEBUMP_SIMD` says; whether it ran
/// (false: the processor lacks the kernel, or the kernel does not take the
/// block's shape; nothing was written).
pub fn run_with(kernel: ModalKernel, mut r: ModalRun<'_>) -> bool {
    assert!(r.y.len() >= r.n_steps * r.n_out);
    assert!(r.affine.a.len() >= r.n_out && r.affine.d.len() >= r.n_out);
    let _ftz = simd::FlushSubnormals::new();
    match kernel {
        ModalKernel::Portable => {
            run_portable(&mut r);
            true
        }
        ModalKernel::Avx2 => simd::modal_run_256(&mut r),
        ModalKernel::Avx512 => simd::modal_run_512(&mut r),
    }
}

/// [`run`] without SIMD kernels: the reference they are tested against.
fn run_portable(r: &mut ModalRun<'_>) {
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

/// A whole record `v` (sampled every `1/inv_dt` s) through the filter `f`
/// from rest (ζ_0 = 0) into `out`. The state stays in registers for up to
/// 16 states.
pub fn filter_run(f: &ModalFilter, v: &[f64], inv_dt: f64, out: &mut Vec<f64>) {
    out.clear();
    if v.is_empty() {
        return;
    }
    if simd::modal_filter_run(f, v, inv_dt, out) {
        return;
    }
    let mut zeta = vec![0.0; f.c.len()];
    out.push(f.d * v[0]);
    for k in 1..v.len() {
        let y = filter_step(f, &mut zeta, v[k - 1], (v[k] - v[k - 1]) * inv_dt);
        out.push(y + f.d * v[k]);
    }
}

/// One step of `f` fused: `ζ ← α⊙ζ + β⊙swap(ζ) + g0·u0 + g1·u1`, returns
/// `c·ζ` (without the feedthrough).
#[inline]
pub fn filter_step(f: &ModalFilter, zeta: &mut [f64], u0: f64, u1: f64) -> f64 {
    let (st, g0, g1, c) = (&f.step, &f.g0, &f.g1, &f.c);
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
