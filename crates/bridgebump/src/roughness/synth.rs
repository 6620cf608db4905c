//! Random road profiles of an ISO 8608 spectrum (docs/model.md §7.2): the
//! sum of cosines `z(x) = Σ √(2·Gd(n_k)·Δn)·cos(2π n_k x + φ_k)` at the
//! frequencies `n_k = k/L` of the band, with phases from a seeded generator,
//! computed by one inverse real FFT. The same seed gives the same profile on
//! every machine (SplitMix64; no platform-dependent arithmetic).

use crate::error::{Error, Result};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// SplitMix64 (Steele, Lea & Flood, 2014): a 64-bit generator whose output
/// depends only on the seed.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// A uniform number in [0, 1) (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The spectrum a profile is made from: `Gd(n) = gd_n0·(n/n0)^−w` on `band`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roughness {
    /// Gd(n0) at n0 = 0.1 cycles/m, m³.
    pub gd_n0_m3: f64,
    /// Waviness w (2 for the ISO 8608 classes).
    pub waviness: f64,
    /// The band, cycles/m (clipped to the record's resolution and Nyquist frequency).
    pub band_cycles_m: (f64, f64),
}

impl Roughness {
    /// The ISO 8608 class centre with w = 2 over the standard band.
    pub fn class(what: &str, class: &str) -> Result<Roughness> {
        Ok(Roughness {
            gd_n0_m3: super::spectrum::class_centre_m3(what, class)?,
            waviness: 2.0,
            band_cycles_m: super::spectrum::BAND_CYCLES_M,
        })
    }
}

/// The most samples [`synthesize`] makes (10⁸: 5000 km at 0.05 m).
pub const MAX_SAMPLES: usize = 100_000_000;

/// The largest Gd(n0) synthesised, m³: 4× the upper bound of ISO 8608's
/// roughest class H (0.262 m³ is its centre; ISO 8608:2016 Table 1).
pub const MAX_GD_M3: f64 = 1.0;
/// The largest waviness w synthesised (ISO 8608 uses w = 2; measured
/// roads fit w between about 1.5 and 3.5).
pub const MAX_WAVINESS: f64 = 10.0;

impl Roughness {
    /// Checks Gd(n0) (0 < Gd ≤ [`MAX_GD_M3`]) and the waviness
    /// (0 ≤ w ≤ [`MAX_WAVINESS`]).
    /// `gd_name` names Gd(n0) in messages (`--gd`, `--roughness-gd`).
    pub fn validate(&self, gd_name: &str) -> Result<()> {
        crate::error::positive(gd_name, self.gd_n0_m3)?;
        if self.gd_n0_m3 > MAX_GD_M3 {
            return Err(Error::invalid(
                gd_name,
                format!(
                    "Gd(n0) = {:e} m³ is beyond any road (ISO 8608's roughest class H is centred on 0.262 m³); at most {MAX_GD_M3} m³",
                    self.gd_n0_m3
                ),
            ));
        }
        if !(0.0..=MAX_WAVINESS).contains(&self.waviness) {
            return Err(Error::invalid(
                "waviness",
                format!(
                    "w = {} must be between 0 and {MAX_WAVINESS} (ISO 8608: 2)",
                    self.waviness
                ),
            ));
        }
        Ok(())
    }
}

/// `n` samples at `dx_m` of a random profile of `r`, from `seed` (mean zero;
/// periodic over n·dx).
pub fn synthesize(r: &Roughness, n: usize, dx_m: f64, seed: u64) -> Result<Vec<f64>> {
    crate::error::positive("dx", dx_m)?;
    r.validate("roughness_gd")?;
    if n < 2 {
        return Err(Error::invalid(
            "length",
            "a profile needs at least two samples",
        ));
    }
    if n > MAX_SAMPLES {
        return Err(Error::invalid(
            "length",
            format!("{n} samples is over the limit of 1e8; lengthen `dx` or shorten `length`"),
        ));
    }
    // An even FFT length covering the record.
    let m = n.div_ceil(2) * 2;
    let dn = 1.0 / (m as f64 * dx_m);
    let mut planner = RealFftPlanner::<f64>::new();
    let ifft = planner.plan_fft_inverse(m);
    let mut spec = ifft.make_input_vec();
    let mut out = ifft.make_output_vec();
    let mut rng = SplitMix64::new(seed);
    let n0 = super::spectrum::N0_CYCLES_M;
    for (k, x) in spec.iter_mut().enumerate() {
        // One phase per bin whatever the band, so a band change keeps the others.
        let phi = 2.0 * std::f64::consts::PI * rng.next_f64();
        let nk = k as f64 * dn;
        if k == 0 || k == m / 2 || nk < r.band_cycles_m.0 || nk > r.band_cycles_m.1 {
            *x = Complex::new(0.0, 0.0);
            continue;
        }
        let gd = r.gd_n0_m3 * (nk / n0).powf(-r.waviness);
        // The inverse transform sums X_k e^{iθ} + conj: 2·Re(A/2·e^{i(θ+φ)}) = A·cos(θ + φ).
        let a = (2.0 * gd * dn).sqrt() / 2.0;
        *x = Complex::new(a * phi.cos(), a * phi.sin());
    }
    ifft.process(&mut spec, &mut out)
        .map_err(|e| Error::Model(format!("FFT: {e}")))?;
    out.truncate(n);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of SplitMix64 from seed 0 (the published reference values).
    #[test]
    fn splitmix_reference_values() {
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    /// The variance is Σ Gd·Δn over the band (the cosines' A²/2).
    #[test]
    fn variance_is_the_integral_of_the_spectrum() {
        let r = Roughness::class("roughness", "C").unwrap();
        let (n, dx) = (40_000, 0.05);
        let z = synthesize(&r, n, dx, 7).unwrap();
        let dn = 1.0 / (n as f64 * dx);
        let mut var_want = 0.0;
        for k in 1..n / 2 {
            let nk = k as f64 * dn;
            if nk >= r.band_cycles_m.0 && nk <= r.band_cycles_m.1 {
                var_want += r.gd_n0_m3 * (nk / 0.1).powi(-2) * dn;
            }
        }
        let var: f64 = z.iter().map(|v| v * v).sum::<f64>() / n as f64;
        assert!((var / var_want - 1.0).abs() < 1e-9, "{var} vs {var_want}");
        assert_eq!(z, synthesize(&r, n, dx, 7).unwrap());
        assert_ne!(z, synthesize(&r, n, dx, 8).unwrap());
    }
}
