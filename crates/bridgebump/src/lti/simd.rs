//! Every SIMD kernel of the library and all of its `unsafe`, in one place
//! (docs/model.md §3, "Solver internals"): the AVX2/FMA forms of the dense
//! `dt` step, the modal block recurrences (and their AVX-512 form, which
//! takes a long block's octets eight steps a pass from the tables of
//! [`super::octets`]) and the modal filter, the frequency search's
//! Goertzel chains in sixteen AVX-512 lanes, the AVX2/FMA context of a
//! [`Kernel`] ([`wide`]: the kink chains' blocks, the Goertzel chains'
//! portable form), the four-column transpose of the ride collector, and
//! the subnormal flush.
//!
//! Each kernel has a safe entry that checks [`has_avx2_fma`] (so
//! `BRIDGEBUMP_SIMD=off` forces the portable forms everywhere) and returns
//! whether it ran; the callers keep their portable loop beside the call.
//! The kernels' dispatch over their register counts is generated
//! (`by_groups!`), not written out arm by arm.

#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
use super::modal::ModalOutputs;
use super::modal::{ModalFilter, ModalRun};
#[cfg(target_arch = "x86_64")]
use super::octets::{Lanes8, OutputOctets};

/// The most outputs the vectorised kernel computes per step (rider
/// acceleration, two tire forces, up to three filtered accelerations).
#[cfg(target_arch = "x86_64")]
const MAX_AVX_OUTPUTS: usize = 6;

/// `match $n { 1 => body with G = 1, …, _ => body with G = $last }`: one arm a
/// register count, each with `G` a constant the body can pass as a const
/// generic.
#[cfg(target_arch = "x86_64")]
macro_rules! by_groups {
    ($n:expr, [$($g:literal),+], $last:literal, |$G:ident| $body:expr) => {
        match $n {
            $( $g => {
                const $G: usize = $g;
                $body
            } )+
            _ => {
                const $G: usize = $last;
                $body
            }
        }
    };
}

/// `match` on the output shape of a modal block (`$r`: a [`ModalRun`]):
/// the shapes of the vehicles with Wk (and Wf) — five-dof, half-car,
/// three-dof, quarter-car — each `$kernel!(G4, OG, GS4, FULL)` in
/// registers of four states (G4 registers, OG groups of 4 outputs, the rows
/// outside FULL using only the first GS4), any other shape `$other!(OG)`.
/// Rows of the leading states of a cascade alone (the rider and the tires,
/// not the filters: [`super::modal::Modal`] puts the filters' modes last)
/// have exact zeros past their first registers: those are skipped.
#[cfg(target_arch = "x86_64")]
macro_rules! by_shape {
    ($r:expr, $kernel:ident, $other:ident) => {
        match ($r.n_out <= 4, $r.outs.row_groups()) {
            (true, (5, 3, 0b1000)) => $kernel!(5, 1, 3, 0b1000),
            (true, (4, 2, 0b1000)) => $kernel!(4, 1, 2, 0b1000),
            (true, (4, 2, 0b0100)) => $kernel!(4, 1, 2, 0b0100),
            (true, (3, 1, 0b0100)) => $kernel!(3, 1, 1, 0b0100),
            (true, (6, 2, 0b1100)) => $kernel!(6, 1, 2, 0b1100),
            (true, (5, 1, 0b1100)) => $kernel!(5, 1, 1, 0b1100),
            (false, (7, 3, 0b11000)) => $kernel!(7, 2, 3, 0b11000),
            (false, (6, 2, 0b11000)) => $kernel!(6, 2, 2, 0b11000),
            (true, _) => $other!(1),
            (false, _) => $other!(2),
        }
    };
}

/// Whether the AVX2/FMA kernels run: the processor has AVX2 and FMA and
/// the environment does not say `BRIDGEBUMP_SIMD=off` (which forces the
/// portable scalar kernels everywhere, so that they are tested on any
/// machine: `.ci/run` runs the Rust tests a second time with it). Decided
/// once per process.
#[inline]
pub fn has_avx2_fma() -> bool {
    static USE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *USE.get_or_init(|| {
        let off = std::env::var("BRIDGEBUMP_SIMD").is_ok_and(|v| v.eq_ignore_ascii_case("off"));
        cpu_has_avx2_fma() && !off
    })
}

/// `a·b + c` as the processor computes it best: fused (one instruction,
/// one rounding) inside [`wide`] on a processor with FMA ([`Fused`]), a
/// multiplication and an addition elsewhere ([`Plain`]: a fused
/// multiply-add without the instruction is a slow library call).
pub trait MulAdd {
    /// `a·b + c`.
    fn mad(a: f64, b: f64, c: f64) -> f64;
}

/// [`MulAdd`] by the FMA instruction.
pub struct Fused;

/// [`MulAdd`] as a multiplication and an addition.
pub struct Plain;

impl MulAdd for Fused {
    #[inline(always)]
    fn mad(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

impl MulAdd for Plain {
    #[inline(always)]
    fn mad(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// A computation written once for either [`MulAdd`], run by [`wide`].
pub trait Kernel {
    /// What it returns.
    type Out;
    /// Runs it (implementations are `#[inline(always)]`, so that [`wide`]
    /// compiles their loops for AVX2 and FMA).
    fn run<M: MulAdd>(self) -> Self::Out;
}

/// Runs `k` compiled for AVX2 and FMA with [`Fused`] when [`has_avx2_fma`]
/// (the compiler then vectorises its loops over four doubles — the kink
/// chains' modal blocks, `lti::partial`), else with [`Plain`] as it is.
#[inline]
pub fn wide<K: Kernel>(k: K) -> K::Out {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        // SAFETY: AVX2 and FMA were detected on this processor.
        return unsafe { wide_avx(k) };
    }
    k.run::<Plain>()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn wide_avx<K: Kernel>(k: K) -> K::Out {
    k.run::<Fused>()
}

/// Whether the AVX-512 form of the modal block recurrence runs: the
/// processor has AVX-512F besides AVX2 and FMA, and the environment says
/// neither `BRIDGEBUMP_SIMD=off` nor `BRIDGEBUMP_SIMD=avx2` (the latter
/// keeps the AVX2 kernels, so that both are tested on a machine with
/// AVX-512). Decided once per process.
#[inline]
pub fn has_avx512() -> bool {
    static USE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *USE.get_or_init(|| {
        let avx2 = std::env::var("BRIDGEBUMP_SIMD").is_ok_and(|v| v.eq_ignore_ascii_case("avx2"));
        has_avx2_fma() && cpu_has_avx512() && !avx2
    })
}

/// Whether this processor has AVX-512F, whatever `BRIDGEBUMP_SIMD` says.
pub fn cpu_has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether this processor has AVX2 and FMA, whatever `BRIDGEBUMP_SIMD` says.
pub fn cpu_has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// While alive, the thread's SSE/AVX unit flushes subnormal numbers to zero
/// (MXCSR FTZ and DAZ); the previous mode is restored on drop. A response
/// that decays to zero (the road level again after a step) drives the fast
/// modes' coordinates through the subnormal range, where every operation
/// costs about a hundred cycles; values below 2.2e-308 change no output.
pub struct FlushSubnormals {
    #[cfg(target_arch = "x86_64")]
    saved: u32,
}

impl FlushSubnormals {
    /// Sets FTZ and DAZ (x86-64; elsewhere a no-op).
    #[inline]
    pub fn new() -> FlushSubnormals {
        #[cfg(target_arch = "x86_64")]
        {
            let mut saved: u32 = 0;
            // SAFETY: stmxcsr/ldmxcsr read and write the thread's MXCSR
            // through a valid u32; only the FTZ (bit 15) and DAZ (bit 6)
            // flags change, and they are restored on drop.
            unsafe {
                std::arch::asm!("stmxcsr [{}]", in(reg) &mut saved, options(nostack, preserves_flags));
                let set = saved | 0x8040;
                std::arch::asm!("ldmxcsr [{}]", in(reg) &set, options(nostack, preserves_flags));
            }
            FlushSubnormals { saved }
        }
        #[cfg(not(target_arch = "x86_64"))]
        FlushSubnormals {}
    }
}

impl Default for FlushSubnormals {
    fn default() -> Self {
        FlushSubnormals::new()
    }
}

impl Drop for FlushSubnormals {
    #[inline]
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: restores the MXCSR value read in `new`.
        unsafe {
            std::arch::asm!("ldmxcsr [{}]", in(reg) &self.saved, options(nostack, preserves_flags));
        }
    }
}

/// `out = m·x` on a padded column-major matrix (`pad` rows a column, 4 to
/// 24) in AVX2/FMA registers; whether it ran (false: no AVX2/FMA, another
/// padding, or not x86-64 — use the portable loop).
#[inline]
pub(crate) fn padded_matvec(pad: usize, data: &[f64], x: &[f64], out: &mut [f64]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() && pad.is_multiple_of(4) && (4..=24).contains(&pad) {
        by_groups!(pad / 4, [1, 2, 3, 4, 5], 6, |G| {
            // SAFETY: AVX2 and FMA were detected; `matvec_avx` asserts its lengths.
            unsafe { matvec_avx::<G>(data, x, out) }
        });
        return true;
    }
    let _ = (pad, data, x, out);
    false
}

/// `out = m·x` for columns of `4·G` doubles, with `G` AVX accumulators.
///
/// # Safety
///
/// The processor must have AVX2 and FMA; lengths are asserted.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn matvec_avx<const G: usize>(data: &[f64], x: &[f64], out: &mut [f64]) {
    let p = 4 * G;
    assert!(data.len() >= p * x.len() && out.len() <= p);
    use std::arch::x86_64::*;
    let mut acc = [_mm256_setzero_pd(); G];
    let base = data.as_ptr();
    for (j, &xj) in x.iter().enumerate() {
        let xv = _mm256_set1_pd(xj);
        for (g, a) in acc.iter_mut().enumerate() {
            // SAFETY: j·p + 4g + 3 < p·x.len() <= data.len() (asserted above).
            let c = unsafe { _mm256_loadu_pd(base.add(j * p + 4 * g)) };
            *a = _mm256_fmadd_pd(c, xv, *a);
        }
    }
    let mut buf = [0.0f64; 24];
    for (g, a) in acc.iter().enumerate() {
        // SAFETY: 4g + 3 < 4G <= 24.
        unsafe { _mm256_storeu_pd(buf.as_mut_ptr().add(4 * g), *a) };
    }
    out.copy_from_slice(&buf[..out.len()]);
}

/// [`super::modal_run::run`] on this processor's widest kernel: the
/// AVX-512 one where [`has_avx512`], else the AVX2/FMA one where
/// [`has_avx2_fma`]; whether one ran (false: use the portable loop).
pub(crate) fn modal_run(r: &mut ModalRun<'_>) -> bool {
    (has_avx512() && modal_run_512(r)) || (has_avx2_fma() && modal_run_256(r))
}

/// Whether the vectorised modal kernels take this block: a whole number
/// of registers of four states, at most 32 states and
/// [`MAX_AVX_OUTPUTS`] outputs, rows padded to the state, and the slack of
/// one register of outputs past the last step in `y` (`y_len`).
#[cfg(target_arch = "x86_64")]
fn kernel_takes(
    outs: &ModalOutputs,
    np: usize,
    n_out: usize,
    n_steps: usize,
    y_len: usize,
) -> bool {
    np.is_multiple_of(4)
        && np <= 32
        && n_out <= MAX_AVX_OUTPUTS
        && outs.np() == np
        && y_len >= n_steps * n_out + 8
}

/// [`super::modal_run::run`]'s AVX-512 form (whatever `BRIDGEBUMP_SIMD`
/// says, so that tests can run each kernel): the state in registers of
/// eight, two steps a pass on its critical path; whether it ran (false: no
/// AVX-512F, or a shape it does not take).
pub(crate) fn modal_run_512(r: &mut ModalRun<'_>) -> bool {
    let np = r.zeta.len();
    #[cfg(target_arch = "x86_64")]
    if cpu_has_avx512()
        && cpu_has_avx2_fma()
        && kernel_takes(r.outs, np, r.n_out, r.n_steps, r.y.len())
    {
        // A shape of registers of four in registers of eight: 4·G4 states
        // padded to 8·⌈G4/2⌉, the short rows' 4·GS4 to 8·⌈GS4/2⌉.
        macro_rules! kernel512 {
            ($g4:literal, $og:literal, $gs4:literal, $full:literal) => {
                // SAFETY: AVX-512F, AVX2 and FMA were detected;
                // `modal_run_avx512` asserts every length it reads or
                // writes, and the rows it skips past GS registers of eight
                // are zero there (they are past GS4 registers of four,
                // `short_rows`, and 8·⌈GS4/2⌉ ≥ 4·GS4).
                unsafe {
                    modal_run_avx512::<
                        { usize::div_ceil($g4, 2) },
                        $og,
                        { usize::div_ceil($gs4, 2) },
                        $full,
                    >(r)
                }
            };
        }
        macro_rules! dispatch512 {
            ($og:literal) => {
                by_groups!(np.div_ceil(8), [1, 2, 3], 4, |G| {
                    // SAFETY: as above, with no row skipped (GS = G).
                    unsafe { modal_run_avx512::<G, $og, G, 0>(r) }
                })
            };
        }
        by_shape!(r, kernel512, dispatch512);
        return true;
    }
    let _ = (r, np);
    false
}

/// [`super::modal_run::run`]'s AVX2/FMA form (whatever `BRIDGEBUMP_SIMD`
/// says): the state held in registers, rows that end early skipped past
/// their last register; whether it ran (false: no AVX2/FMA, a shape it
/// does not take).
pub(crate) fn modal_run_256(r: &mut ModalRun<'_>) -> bool {
    let np = r.zeta.len();
    #[cfg(target_arch = "x86_64")]
    if cpu_has_avx2_fma() && kernel_takes(r.outs, np, r.n_out, r.n_steps, r.y.len()) {
        // One call of the kernel: G registers of states, OG of outputs, the
        // rows outside FULL using only the first GS (GS = G, FULL = 0: all).
        macro_rules! kernel {
            ($g:tt, $og:tt, $gs:tt, $full:tt) => {
                // SAFETY: AVX2 and FMA were detected; `modal_run_avx` asserts
                // every length it reads or writes, and the rows it skips past
                // GS registers are zero there (found so by `short_rows`).
                unsafe { modal_run_avx::<$g, $og, $gs, $full>(r) }
            };
        }
        macro_rules! dispatch {
            ($og:literal) => {
                by_groups!(np / 4, [1, 2, 3, 4, 5, 6, 7], 8, |G| kernel!(G, $og, G, 0))
            };
        }
        by_shape!(r, kernel, dispatch);
        return true;
    }
    let _ = (r, np);
    false
}

/// The four lanes of output group `og` of an affine part `v` (zeros past
/// `n_out` outputs).
#[cfg(target_arch = "x86_64")]
fn affine_lanes(v: &[f64], og: usize, n_out: usize) -> [f64; 4] {
    std::array::from_fn(|r| {
        let i = og * 4 + r;
        if i < n_out {
            v.get(i).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    })
}

/// Four outputs' partial sums (`p[r]`, four lanes each) reduced to one
/// register of the four sums, `plus` added: two horizontal adds and a lane
/// swap, shared by the modal kernels.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn reduce4(
    p: [std::arch::x86_64::__m256d; 4],
    plus: std::arch::x86_64::__m256d,
) -> std::arch::x86_64::__m256d {
    use std::arch::x86_64::*;
    let t0 = _mm256_hadd_pd(p[0], p[1]);
    let t1 = _mm256_hadd_pd(p[2], p[3]);
    let lo = _mm256_permute2f128_pd(t0, t1, 0x20);
    let hi = _mm256_permute2f128_pd(t0, t1, 0x31);
    _mm256_add_pd(_mm256_add_pd(lo, hi), plus)
}

/// Two steps' partial sums of four outputs (`p`, `q`: eight lanes each)
/// reduced to one register `[p₀ p₁ p₂ p₃ q₀ q₁ q₂ q₃]` of their sums,
/// `plus` added: unpacks and adds within 128-bit lanes, then two rounds of
/// 128-bit lane shuffles and adds (21 operations for eight sums).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
fn reduce8(
    p: [std::arch::x86_64::__m512d; 4],
    q: [std::arch::x86_64::__m512d; 4],
    plus: std::arch::x86_64::__m512d,
) -> std::arch::x86_64::__m512d {
    use std::arch::x86_64::*;
    // Each 128-bit lane c of pair(u, v): (u's lanes 2c + 2c+1, v's).
    let pair =
        |u: __m512d, v: __m512d| _mm512_add_pd(_mm512_unpacklo_pd(u, v), _mm512_unpackhi_pd(u, v));
    // 128-bit lanes [u₀+u₁, u₂+u₃, v₀+v₁, v₂+v₃].
    let fold = |u: __m512d, v: __m512d| {
        _mm512_add_pd(
            _mm512_shuffle_f64x2::<0b10_00_10_00>(u, v),
            _mm512_shuffle_f64x2::<0b11_01_11_01>(u, v),
        )
    };
    let fp = fold(pair(p[0], p[1]), pair(p[2], p[3]));
    let fq = fold(pair(q[0], q[1]), pair(q[2], q[3]));
    _mm512_add_pd(fold(fp, fq), plus)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
/// `G` groups of 4 states, `OG` groups of 4 outputs: the outputs of a step
/// are 4·OG dot products reduced together (two horizontal adds and a lane
/// swap per group of four) instead of one horizontal sum each.
///
/// # Safety
///
/// The processor must have AVX2 and FMA. Lengths are asserted; the rows
/// outside FULL must be zero past GS groups (`short_rows` finds them so),
/// else their outputs lose those terms.
unsafe fn modal_run_avx<const G: usize, const OG: usize, const GS: usize, const FULL: u8>(
    r: &mut ModalRun<'_>,
) {
    use std::arch::x86_64::*;
    let (st, rows, ds, affine) = (r.st, r.outs.rows(), r.ds, r.affine);
    let (n_out, n_steps) = (r.n_out, r.n_steps);
    let (zeta, s, y) = (&mut *r.zeta, &mut *r.s, &mut *r.y);
    let n = 4 * G;
    assert!(n_out <= 4 * OG && rows.len() >= n * n_out && y.len() >= n_steps * n_out + 4 * OG);
    assert!(
        [st.alpha.len(), st.beta.len(), zeta.len(), s.len(), ds.len()]
            .iter()
            .all(|&l| l >= n)
    );
    let load = |v: &[f64], i: usize| -> __m256d {
        // SAFETY: every index used is < n·n_out <= len or < n <= len (asserted).
        unsafe { _mm256_loadu_pd(v.as_ptr().add(i)) }
    };
    let a: [__m256d; G] = std::array::from_fn(|g| load(&st.alpha, 4 * g));
    let b: [__m256d; G] = std::array::from_fn(|g| load(&st.beta, 4 * g));
    let d: [__m256d; G] = std::array::from_fn(|g| load(ds, 4 * g));
    let mut z: [__m256d; G] = std::array::from_fn(|g| load(zeta, 4 * g));
    let mut sv: [__m256d; G] = std::array::from_fn(|g| load(s, 4 * g));
    // Output rows, padded with zero rows to 4·OG.
    let c: [[[__m256d; G]; 4]; OG] = std::array::from_fn(|og| {
        std::array::from_fn(|r| {
            std::array::from_fn(|g| {
                if og * 4 + r < n_out {
                    load(rows, (og * 4 + r) * n + 4 * g)
                } else {
                    _mm256_setzero_pd()
                }
            })
        })
    });
    // The affine part, padded with zeros to 4·OG outputs.
    let pad = |v: &[f64], og: usize| -> __m256d {
        let l = affine_lanes(v, og, n_out);
        // SAFETY: l has 4 entries.
        unsafe { _mm256_loadu_pd(l.as_ptr()) }
    };
    let oa: [__m256d; OG] = std::array::from_fn(|og| pad(affine.a, og));
    let od: [__m256d; OG] = std::array::from_fn(|og| pad(affine.d, og));
    let one = _mm256_set1_pd(1.0);
    let mut jv = _mm256_set1_pd(affine.j0);
    for j in 0..n_steps {
        for g in 0..G {
            let zs = _mm256_permute_pd(z[g], 0b0101);
            z[g] = _mm256_fmadd_pd(a[g], z[g], _mm256_fmadd_pd(b[g], zs, sv[g]));
            sv[g] = _mm256_add_pd(sv[g], d[g]);
        }
        for (og, cg) in c.iter().enumerate() {
            let dot = |r: usize| {
                let row = og * 4 + r;
                let groups = if row < 8 && FULL >> row & 1 == 1 {
                    G
                } else {
                    GS
                };
                let mut acc = _mm256_mul_pd(cg[r][0], z[0]);
                for g in 1..groups {
                    acc = _mm256_fmadd_pd(cg[r][g], z[g], acc);
                }
                acc
            };
            let sum = reduce4(
                [dot(0), dot(1), dot(2), dot(3)],
                _mm256_fmadd_pd(jv, od[og], oa[og]),
            );
            // A full 4-lane store: lanes past this step's outputs land in
            // the next step's slots, which its own stores overwrite (y has
            // 4·OG doubles of slack past the last step, asserted).
            let at = j * n_out + og * 4;
            // SAFETY: at + 4 <= n_steps·n_out + 4·OG <= y.len() (asserted).
            unsafe { _mm256_storeu_pd(y.as_mut_ptr().add(at), sum) };
        }
        jv = _mm256_add_pd(jv, one);
    }
    for g in 0..G {
        // SAFETY: 4g + 3 < n <= zeta.len(), s.len() (asserted).
        unsafe {
            _mm256_storeu_pd(zeta.as_mut_ptr().add(4 * g), z[g]);
            _mm256_storeu_pd(s.as_mut_ptr().add(4 * g), sv[g]);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
/// [`modal_run_avx`] in registers of eight doubles: `G` registers of
/// states (the 4·G4 states padded with zeros to 8·G), `OG` groups of 4
/// outputs, the rows outside FULL using only the first `GS` registers.
/// Each output's eight partial sums are folded to four (one extract, one
/// add), then reduced four outputs together as in [`modal_run_avx`]; with
/// exactly four outputs, the two steps of a pass are reduced together
/// ([`reduce8`]: fewer shuffles a sum, one store of eight).
///
/// # Safety
///
/// The processor must have AVX-512F, AVX2 and FMA. Lengths are asserted;
/// the rows outside FULL must be zero past 8·GS states, else their
/// outputs lose those terms.
unsafe fn modal_run_avx512<const G: usize, const OG: usize, const GS: usize, const FULL: u8>(
    r: &mut ModalRun<'_>,
) {
    use std::arch::x86_64::*;
    let (st, rows, ds, affine) = (r.st, r.outs.rows(), r.ds, r.affine);
    let (n_out, n_steps) = (r.n_out, r.n_steps);
    let (zeta, s, y) = (&mut *r.zeta, &mut *r.s, &mut *r.y);
    let n = zeta.len();
    assert!(n <= 8 * G && 8 * G <= 32);
    assert!(n_out <= 4 * OG && rows.len() >= n * n_out && y.len() >= n_steps * n_out + 4 * OG);
    assert!(
        [st.alpha.len(), st.beta.len(), s.len(), ds.len()]
            .iter()
            .all(|&l| l >= n)
    );
    // The first n values of v in G registers of eight, zeros past them.
    let regs = |v: &[f64]| -> [__m512d; G] { regs8::<G>(&padded32(&v[..n])) };
    let (a, b, d) = (regs(&st.alpha), regs(&st.beta), regs(ds));
    let (mut z, mut sv) = (regs(zeta), regs(s));
    // Output rows, each padded to 8·G, and zero rows to 4·OG.
    let c: [[[__m512d; G]; 4]; OG] = std::array::from_fn(|og| {
        std::array::from_fn(|r| {
            let row = og * 4 + r;
            if row < n_out {
                regs(&rows[row * n..(row + 1) * n])
            } else {
                [_mm512_setzero_pd(); G]
            }
        })
    });
    // The affine part, padded with zeros to 4·OG outputs.
    let pad = |v: &[f64], og: usize| -> __m256d {
        let l = affine_lanes(v, og, n_out);
        // SAFETY: l has 4 entries.
        unsafe { _mm256_loadu_pd(l.as_ptr()) }
    };
    let oa: [__m256d; OG] = std::array::from_fn(|og| pad(affine.a, og));
    let od: [__m256d; OG] = std::array::from_fn(|og| pad(affine.d, og));
    let one = _mm256_set1_pd(1.0);
    // Two steps at once on the critical path: z_{j+2} = A²z_j + w_j with
    // w_j = (A + I)s_j + d, itself a ramp (w_{j+2} = w_j + 2(A + I)d);
    // z_{j+1} = Az_j + s_j beside it, off the path (it only feeds outputs).
    let swap = |v: __m512d| _mm512_permute_pd::<0b0101_0101>(v);
    let a2: [__m512d; G] =
        std::array::from_fn(|g| _mm512_fmadd_pd(a[g], a[g], _mm512_mul_pd(b[g], swap(b[g]))));
    let b2: [__m512d; G] =
        std::array::from_fn(|g| _mm512_mul_pd(b[g], _mm512_add_pd(a[g], swap(a[g]))));
    let ap: [__m512d; G] = std::array::from_fn(|g| _mm512_add_pd(a[g], _mm512_set1_pd(1.0)));
    let apply = |g: usize, m: &[__m512d; G], v: __m512d, plus: __m512d| {
        _mm512_fmadd_pd(m[g], v, _mm512_fmadd_pd(b[g], swap(v), plus))
    };
    // With four outputs and enough steps, the whole octets first, eight
    // steps a pass from the octet tables (docs/model.md §3.2).
    let mut j = 0;
    if let Some(oc) = r
        .octets
        .filter(|oc| OG == 1 && n_out == 4 && n_steps >= OCTET_MIN_STEPS && oc.n() == n)
    {
        // SAFETY: the same processor features as this kernel's.
        j = unsafe { octets_avx512::<G, FULL>(oc, &mut z, &mut sv, &d, affine, y, n_steps) };
    }
    let mut w: [__m512d; G] = std::array::from_fn(|g| apply(g, &ap, sv[g], d[g]));
    let dw: [__m512d; G] = std::array::from_fn(|g| {
        let ad = apply(g, &ap, d[g], _mm512_setzero_pd());
        _mm512_add_pd(ad, ad)
    });
    let d2: [__m512d; G] = std::array::from_fn(|g| _mm512_add_pd(d[g], d[g]));
    let mut next: [__m512d; G] = z;
    // z ← z_{j+1} and next ← z_{j+2}, the ramps two steps on.
    let advance2 = |z: &mut [__m512d; G],
                    next: &mut [__m512d; G],
                    w: &mut [__m512d; G],
                    sv: &mut [__m512d; G]| {
        for g in 0..G {
            let zs = swap(z[g]);
            next[g] = _mm512_fmadd_pd(a2[g], z[g], _mm512_fmadd_pd(b2[g], zs, w[g]));
            z[g] = _mm512_fmadd_pd(a[g], z[g], _mm512_fmadd_pd(b[g], zs, sv[g]));
            w[g] = _mm512_add_pd(w[g], dw[g]);
            sv[g] = _mm512_add_pd(sv[g], d2[g]);
        }
    };
    // The eight-lane partial sums of output group og's four rows at z.
    let dots = |og: usize, z: &[__m512d; G]| -> [__m512d; 4] {
        std::array::from_fn(|r| {
            let row = og * 4 + r;
            let groups = if row < 8 && FULL >> row & 1 == 1 {
                G
            } else {
                GS
            };
            let mut acc = _mm512_mul_pd(c[og][r][0], z[0]);
            for g in 1..groups {
                acc = _mm512_fmadd_pd(c[og][r][g], z[g], acc);
            }
            acc
        })
    };
    // Four outputs: a pair of steps' eight sums reduced together.
    let paired = OG == 1 && n_out == 4;
    let twice = |v: __m256d| _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(v), v);
    let (pair_a, pair_d) = (twice(oa[0]), twice(od[0]));
    let mut pair_j = _mm512_add_pd(
        _mm512_set1_pd(affine.j0 + j as f64),
        _mm512_setr_pd(0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0),
    );
    while paired && j + 1 < n_steps {
        advance2(&mut z, &mut next, &mut w, &mut sv);
        let sum = reduce8(
            dots(0, &z),
            dots(0, &next),
            _mm512_fmadd_pd(pair_j, pair_d, pair_a),
        );
        // SAFETY: j + 1 < n_steps, so 4j + 8 <= n_steps·n_out <= y.len().
        unsafe { _mm512_storeu_pd(y.as_mut_ptr().add(j * 4), sum) };
        z = next;
        pair_j = _mm512_add_pd(pair_j, _mm512_set1_pd(2.0));
        j += 2;
    }
    // The rest a step at a time (all of it for other output counts).
    let mut jv = _mm256_set1_pd(affine.j0 + j as f64);
    for j in j..n_steps {
        if j % 2 == 1 {
            z = next;
        } else if j + 1 < n_steps {
            advance2(&mut z, &mut next, &mut w, &mut sv);
        } else {
            // The last of an odd count: one step.
            for g in 0..G {
                let zs = swap(z[g]);
                z[g] = _mm512_fmadd_pd(a[g], z[g], _mm512_fmadd_pd(b[g], zs, sv[g]));
                sv[g] = _mm512_add_pd(sv[g], d[g]);
            }
        }
        for og in 0..OG {
            let half = |acc: __m512d| {
                _mm256_add_pd(
                    _mm512_castpd512_pd256(acc),
                    _mm512_extractf64x4_pd::<1>(acc),
                )
            };
            let sum = reduce4(dots(og, &z).map(half), _mm256_fmadd_pd(jv, od[og], oa[og]));
            let at = j * n_out + og * 4;
            // SAFETY: at + 4 <= n_steps·n_out + 4·OG <= y.len() (asserted).
            unsafe { _mm256_storeu_pd(y.as_mut_ptr().add(at), sum) };
        }
        jv = _mm256_add_pd(jv, one);
    }
    zeta.copy_from_slice(&unregs8(&z)[..n]);
    s[..n].copy_from_slice(&unregs8(&sv)[..n]);
}

/// Steps a block must have for [`modal_run_avx512`] to take its octets
/// eight steps a pass: the pass's set-up (three sums over the tables)
/// pays for itself after a few octets.
#[cfg(target_arch = "x86_64")]
const OCTET_MIN_STEPS: usize = 32;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
/// The whole octets of a block of [`modal_run_avx512`] with four outputs,
/// eight steps a pass from the tables `oc` ([`super::octets`]): the
/// outputs of steps j … j+7 as four registers of eight (an output's eight
/// steps: each state broadcast once and added with one fused
/// multiply-add an output, from two chains an output), transposed to the
/// steps' rows and stored; then ζ and s eight steps on. `z` and `sv` hold
/// the state and input term (registers of eight states), `d` the input
/// term's increment; returns the steps done (a multiple of eight), after
/// which `z` and `sv` are those of the next step.
///
/// # Safety
///
/// The processor must have AVX-512F, AVX2 and FMA. Lengths are asserted;
/// the rows outside FULL must be zero in every table past the longest of
/// their [`OutputOctets::row_len`] (true by its definition).
unsafe fn octets_avx512<const G: usize, const FULL: u8>(
    oc: &OutputOctets,
    z: &mut [std::arch::x86_64::__m512d; G],
    sv: &mut [std::arch::x86_64::__m512d; G],
    d: &[std::arch::x86_64::__m512d; G],
    affine: super::modal::AffineOutputs<'_>,
    y: &mut [f64],
    n_steps: usize,
) -> usize {
    use std::arch::x86_64::*;
    let n = oc.n();
    let tables = oc.tables();
    assert!(n <= 8 * G && n.is_multiple_of(2) && 8 * G <= 32);
    assert!(tables.iter().all(|t| t.len() == 4 * n));
    assert!(y.len() >= n_steps * 4 && affine.a.len() >= 4 && affine.d.len() >= 4);
    let [tz, ts, td] = tables;
    // The pairs every row sums in its first chains (at least those of the
    // rows outside FULL), then the rest, in chains of their own, for the
    // rows in FULL (all rows when FULL is empty). The split is the tables'
    // own ([`OutputOctets::leading_len`]) wherever it can be, so that
    // skipping the zeros changes no bit.
    let short = (0..4)
        .filter(|&r| FULL >> r & 1 == 0)
        .map(|r| oc.row_len()[r])
        .max()
        .unwrap_or(0);
    let split = if FULL == 0 {
        oc.leading_len()
    } else {
        oc.leading_len().max(short)
    };
    let tail_rows = if FULL == 0 { 0b1111 } else { FULL };
    let (pairs_short, pairs) = (split.div_ceil(2), n / 2);
    let load = |l: &Lanes8| -> __m512d {
        // SAFETY: a Lanes8 is eight f64 aligned to 64 bytes.
        unsafe { _mm512_load_pd(l.0.as_ptr()) }
    };
    // init + Σ_i v_i·t[i] for each row, a pair of states a turn: every
    // row over the short rows' pairs, the rows in FULL over the rest, in
    // four chains a row (even and odd states, the two ranges).
    let sums = |v: &[__m512d; G], t: &[Lanes8], init: [__m512d; 4]| -> [__m512d; 4] {
        let v = unregs8(v);
        let zero = [_mm512_setzero_pd(); 4];
        let (vp, tp) = (v.as_chunks::<2>().0, t.as_chunks::<8>().0);
        let turn = |acc: &mut [[__m512d; 4]; 2], vv: &[f64; 2], tt: &[Lanes8; 8], all: bool| {
            let (ve, vo) = (_mm512_set1_pd(vv[0]), _mm512_set1_pd(vv[1]));
            for r in 0..4 {
                if all || tail_rows >> r & 1 == 1 {
                    acc[0][r] = _mm512_fmadd_pd(ve, load(&tt[r]), acc[0][r]);
                    acc[1][r] = _mm512_fmadd_pd(vo, load(&tt[4 + r]), acc[1][r]);
                }
            }
        };
        let mut both = vp.iter().zip(tp).take(pairs);
        let (mut head, mut tail) = ([init, zero], [zero, zero]);
        for (vv, tt) in both.by_ref().take(pairs_short) {
            turn(&mut head, vv, tt, true);
        }
        for (vv, tt) in both {
            turn(&mut tail, vv, tt, false);
        }
        std::array::from_fn(|r| {
            let h = _mm512_add_pd(head[0][r], head[1][r]);
            if tail_rows >> r & 1 == 1 {
                _mm512_add_pd(h, _mm512_add_pd(tail[0][r], tail[1][r]))
            } else {
                h
            }
        })
    };
    // The octet's affine part and the modal part of its input terms, at
    // j = 0 (base) and per step (slope).
    let aff: [__m512d; 4] = std::array::from_fn(|r| {
        let v: [f64; 8] =
            std::array::from_fn(|k| affine.a[r] + (affine.j0 + k as f64) * affine.d[r]);
        // SAFETY: v has 8 entries.
        unsafe { _mm512_loadu_pd(v.as_ptr()) }
    });
    let base = sums(d, td, sums(sv, ts, aff));
    let slope = sums(d, ts, std::array::from_fn(|r| _mm512_set1_pd(affine.d[r])));
    // Eight steps on: ζ ← A⁸ζ + S₇s + T₇Δs, s ← s + 8Δs.
    let blocks = |b: &super::octets::PairBlocks| -> ([__m512d; G], [__m512d; G]) {
        (
            regs8::<G>(&padded32(&b.alpha)),
            regs8::<G>(&padded32(&b.beta)),
        )
    };
    let [a8, s7, t7] = oc.eight_on().map(blocks);
    let swap = |v: __m512d| _mm512_permute_pd::<0b0101_0101>(v);
    let apply = |m: &([__m512d; G], [__m512d; G]), g: usize, v: __m512d, plus: __m512d| {
        _mm512_fmadd_pd(m.0[g], v, _mm512_fmadd_pd(m.1[g], swap(v), plus))
    };
    // The input part of the state eight steps on, w = S₇s + T₇Δs, is a
    // ramp (s grows by 8Δs an octet): additions a pass, as are the
    // outputs' affine ramps, which leaves the FMA units to the sums.
    let eight = _mm512_set1_pd(8.0);
    let t7d: [__m512d; G] = std::array::from_fn(|g| apply(&t7, g, d[g], _mm512_setzero_pd()));
    let mut w: [__m512d; G] = std::array::from_fn(|g| apply(&s7, g, sv[g], t7d[g]));
    let dw: [__m512d; G] =
        std::array::from_fn(|g| apply(&s7, g, _mm512_mul_pd(d[g], eight), _mm512_setzero_pd()));
    let d8: [__m512d; G] = std::array::from_fn(|g| _mm512_mul_pd(d[g], eight));
    let slope8: [__m512d; 4] = std::array::from_fn(|r| _mm512_mul_pd(slope[r], eight));
    // Four registers of an output's eight steps to eight steps' rows.
    let idx = |v: [i64; 8]| _mm512_setr_epi64(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
    let (lo, hi) = (
        idx([0, 8, 1, 9, 2, 10, 3, 11]),
        idx([4, 12, 5, 13, 6, 14, 7, 15]),
    );
    let (first, second) = (
        idx([0, 1, 8, 9, 2, 3, 10, 11]),
        idx([4, 5, 12, 13, 6, 7, 14, 15]),
    );
    let mut init = base;
    let octets = n_steps / 8;
    for q in 0..octets {
        let out = sums(z, tz, init);
        for g in 0..G {
            z[g] = apply(&a8, g, z[g], w[g]);
            w[g] = _mm512_add_pd(w[g], dw[g]);
            sv[g] = _mm512_add_pd(sv[g], d8[g]);
        }
        for r in 0..4 {
            init[r] = _mm512_add_pd(init[r], slope8[r]);
        }
        let (p, r) = (
            _mm512_permutex2var_pd(out[0], lo, out[1]),
            _mm512_permutex2var_pd(out[2], lo, out[3]),
        );
        let (ph, rh) = (
            _mm512_permutex2var_pd(out[0], hi, out[1]),
            _mm512_permutex2var_pd(out[2], hi, out[3]),
        );
        let rows = [
            _mm512_permutex2var_pd(p, first, r),
            _mm512_permutex2var_pd(p, second, r),
            _mm512_permutex2var_pd(ph, first, rh),
            _mm512_permutex2var_pd(ph, second, rh),
        ];
        for (h, v) in rows.into_iter().enumerate() {
            // SAFETY: q < n_steps / 8, so 32q + 8h + 8 <= 4·n_steps <= y.len().
            unsafe { _mm512_storeu_pd(y.as_mut_ptr().add(32 * q + 8 * h), v) };
        }
    }
    8 * octets
}

/// The first entries of `v` (at most 32), zeros past them, to 32: a
/// block's vector padded to whole registers.
#[cfg(target_arch = "x86_64")]
fn padded32(v: &[f64]) -> [f64; 32] {
    let mut p = [0.0; 32];
    let n = v.len().min(32);
    p[..n].copy_from_slice(&v[..n]);
    p
}

/// The first `G` registers of eight of `p`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
fn regs8<const G: usize>(p: &[f64; 32]) -> [std::arch::x86_64::__m512d; G] {
    assert!(8 * G <= 32);
    // SAFETY: 8g + 7 < 8G <= 32 (asserted).
    std::array::from_fn(|g| unsafe { std::arch::x86_64::_mm512_loadu_pd(p.as_ptr().add(8 * g)) })
}

/// `G` registers of eight as 32 values (zeros past them).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
fn unregs8<const G: usize>(v: &[std::arch::x86_64::__m512d; G]) -> [f64; 32] {
    assert!(8 * G <= 32);
    let mut p = [0.0; 32];
    for (g, v) in v.iter().enumerate() {
        // SAFETY: 8g + 7 < 8G <= 32 (asserted).
        unsafe { std::arch::x86_64::_mm512_storeu_pd(p.as_mut_ptr().add(8 * g), *v) };
    }
    p
}

/// [`super::modal_run::filter_run`]'s AVX2/FMA form (up to 16 states in
/// registers); whether it ran (`out` then holds the record).
pub(crate) fn modal_filter_run(
    f: &ModalFilter,
    v: &[f64],
    inv_dt: f64,
    out: &mut Vec<f64>,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() && f.c.len().is_multiple_of(4) && f.c.len() <= 16 {
        out.resize(v.len(), 0.0);
        by_groups!(f.c.len() / 4, [1, 2, 3], 4, |G| {
            // SAFETY: AVX2 and FMA were detected; lengths are asserted inside.
            unsafe { modal_filter_run_avx::<G>(f, v, inv_dt, out) }
        });
        return true;
    }
    let _ = (f, v, inv_dt, out);
    false
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
/// [`modal_filter_run`]'s kernel, `G` groups of 4 states in registers.
///
/// # Safety
///
/// The processor must have AVX2 and FMA; lengths are asserted.
unsafe fn modal_filter_run_avx<const G: usize>(
    f: &ModalFilter,
    v: &[f64],
    inv_dt: f64,
    out: &mut [f64],
) {
    use std::arch::x86_64::*;
    let (st, g0, g1, c, d) = (&f.step, &f.g0[..], &f.g1[..], &f.c[..], f.d);
    let n = 4 * G;
    assert!(
        [st.alpha.len(), st.beta.len(), g0.len(), g1.len(), c.len()]
            .iter()
            .all(|&l| l >= n)
    );
    assert!(out.len() == v.len());
    let load = |s: &[f64], g: usize| -> __m256d {
        // SAFETY: 4g + 3 < n <= s.len() (asserted above).
        unsafe { _mm256_loadu_pd(s.as_ptr().add(4 * g)) }
    };
    let a: [__m256d; G] = std::array::from_fn(|g| load(&st.alpha, g));
    let b: [__m256d; G] = std::array::from_fn(|g| load(&st.beta, g));
    let p0: [__m256d; G] = std::array::from_fn(|g| load(g0, g));
    let p1: [__m256d; G] = std::array::from_fn(|g| load(g1, g));
    let cc: [__m256d; G] = std::array::from_fn(|g| load(c, g));
    let mut z = [_mm256_setzero_pd(); G];
    out[0] = d * v[0];
    for k in 1..v.len() {
        let (vp, vk) = (v[k - 1], v[k]);
        let u0 = _mm256_set1_pd(vp);
        let u1 = _mm256_set1_pd((vk - vp) * inv_dt);
        let mut acc = _mm256_setzero_pd();
        for g in 0..G {
            let zs = _mm256_permute_pd(z[g], 0b0101);
            let s = _mm256_fmadd_pd(p0[g], u0, _mm256_mul_pd(p1[g], u1));
            z[g] = _mm256_fmadd_pd(a[g], z[g], _mm256_fmadd_pd(b[g], zs, s));
            acc = _mm256_fmadd_pd(cc[g], z[g], acc);
        }
        let hi = _mm256_extractf128_pd(acc, 1);
        let lo = _mm256_castpd256_pd128(acc);
        let sum = _mm_add_pd(hi, lo);
        out[k] = _mm_cvtsd_f64(_mm_add_sd(sum, _mm_unpackhi_pd(sum, sum))) + d * vk;
    }
}

/// The frequency search's Goertzel chains (docs/model.md §4) in sixteen
/// polyphase lanes of `x − mean` (two registers of eight a coefficient,
/// eight chains for four coefficients `c`: enough to fill the FMA units),
/// the last row padded with `mean`: the last two states of each chain
/// (coefficient, lane), as the portable `comfort::frequency` form gives
/// them bit for bit; `None` without AVX-512 ([`has_avx512`]).
pub(crate) fn goertzel16(x: &[f64], mean: f64, c: &[f64; 4]) -> Option<Goertzel16> {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        // SAFETY: AVX-512F, AVX2 and FMA were detected.
        return Some(unsafe { goertzel16_avx512(x, mean, c) });
    }
    let _ = (x, mean, c);
    None
}

/// The last two states `(s_{M−1}, s_{M−2})` of [`goertzel16`]'s chains.
pub(crate) type Goertzel16 = ([[f64; 16]; 4], [[f64; 16]; 4]);

/// [`goertzel16`]'s kernel: `s_m = c·s_{m−1} + ((x_m − mean) − s_{m−2})`.
///
/// # Safety
///
/// The processor must have AVX-512F, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn goertzel16_avx512(x: &[f64], mean: f64, c: &[f64; 4]) -> Goertzel16 {
    use std::arch::x86_64::*;
    let (rows, rest) = x.as_chunks::<16>();
    let last: [f64; 16] = std::array::from_fn(|s| rest.get(s).map_or(mean, |v| *v));
    let tail = if rest.is_empty() {
        &[][..]
    } else {
        std::slice::from_ref(&last)
    };
    let m = _mm512_set1_pd(mean);
    let cc: [__m512d; 4] = std::array::from_fn(|j| _mm512_set1_pd(c[j]));
    let (mut s1, mut s2) = ([[_mm512_setzero_pd(); 2]; 4], [[_mm512_setzero_pd(); 2]; 4]);
    for r in rows.iter().chain(tail) {
        // SAFETY: a row is 16 contiguous f64.
        let u: [__m512d; 2] = std::array::from_fn(|h| unsafe {
            _mm512_sub_pd(_mm512_loadu_pd(r.as_ptr().add(8 * h)), m)
        });
        for j in 0..4 {
            for h in 0..2 {
                let s0 = _mm512_fmadd_pd(cc[j], s1[j][h], _mm512_sub_pd(u[h], s2[j][h]));
                s2[j][h] = s1[j][h];
                s1[j][h] = s0;
            }
        }
    }
    let spill = |v: &[[__m512d; 2]; 4]| -> [[f64; 16]; 4] {
        let mut out = [[0.0; 16]; 4];
        for (o, v) in out.iter_mut().zip(v) {
            for (h, v) in v.iter().enumerate() {
                // SAFETY: 8h + 8 <= 16.
                unsafe { _mm512_storeu_pd(o.as_mut_ptr().add(8 * h), *v) };
            }
        }
        out
    };
    (spill(&s1), spill(&s2))
}

/// [`extend_columns4`] on any processor with AVX2, whatever
/// `BRIDGEBUMP_SIMD` says: its test checks the kernel in the scalar run too.
#[cfg(all(test, target_arch = "x86_64"))]
pub(crate) fn extend_columns4_on_cpu(outs: &[f64], cols: [&mut Vec<f64>; 4]) -> bool {
    if !cpu_has_avx2_fma() {
        return false;
    }
    // SAFETY: AVX2 was detected.
    unsafe { columns4_avx(outs, cols) };
    true
}

/// Appends the four columns of the rows of 4 values in `outs` to `cols`
/// four rows at a time (AVX2 registers); whether it ran (false: no AVX2 —
/// copy column by column).
#[inline]
pub(crate) fn extend_columns4(outs: &[f64], cols: [&mut Vec<f64>; 4]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        // SAFETY: AVX2 was detected.
        unsafe { columns4_avx(outs, cols) };
        return true;
    }
    let _ = (outs, cols);
    false
}

/// Appends the four columns of the rows of 4 values in `outs` to `cols`:
/// `ride::collector::extend_column` for each, in one pass, four rows at a time transposed
/// in registers (two unpacks and two lane swaps a column of four).
///
/// # Safety
///
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn columns4_avx(outs: &[f64], cols: [&mut Vec<f64>; 4]) {
    use std::arch::x86_64::*;
    let (rows, _) = outs.as_chunks::<4>();
    let (quads, rest) = rows.as_chunks::<4>();
    let [c0, c1, c2, c3] = cols;
    for c in [&mut *c0, &mut *c1, &mut *c2, &mut *c3] {
        c.reserve(rows.len());
    }
    let start = [c0.len(), c1.len(), c2.len(), c3.len()];
    {
        let mut dst = [
            c0.spare_capacity_mut(),
            c1.spare_capacity_mut(),
            c2.spare_capacity_mut(),
            c3.spare_capacity_mut(),
        ];
        for (k, q) in quads.iter().enumerate() {
            // SAFETY: a quad is 16 contiguous f64 ([[f64; 4]; 4]).
            let r: [__m256d; 4] =
                std::array::from_fn(|i| unsafe { _mm256_loadu_pd(q[i].as_ptr()) });
            let t0 = _mm256_unpacklo_pd(r[0], r[1]);
            let t1 = _mm256_unpackhi_pd(r[0], r[1]);
            let t2 = _mm256_unpacklo_pd(r[2], r[3]);
            let t3 = _mm256_unpackhi_pd(r[2], r[3]);
            let col = [
                _mm256_permute2f128_pd(t0, t2, 0x20),
                _mm256_permute2f128_pd(t1, t3, 0x20),
                _mm256_permute2f128_pd(t0, t2, 0x31),
                _mm256_permute2f128_pd(t1, t3, 0x31),
            ];
            for (d, v) in dst.iter_mut().zip(col) {
                let d = &mut d[4 * k..4 * k + 4];
                // SAFETY: `d` is 4 reserved slots; MaybeUninit<f64> has
                // f64's layout.
                unsafe { _mm256_storeu_pd(d.as_mut_ptr().cast::<f64>(), v) };
            }
        }
        for (j, row) in rest.iter().enumerate() {
            for (d, v) in dst.iter_mut().zip(row) {
                d[4 * quads.len() + j].write(*v);
            }
        }
    }
    for (c, s) in [c0, c1, c2, c3].into_iter().zip(start) {
        // SAFETY: the `rows.len()` slots past `s` were written above.
        unsafe { c.set_len(s + rows.len()) };
    }
}
