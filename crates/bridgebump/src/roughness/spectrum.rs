//! Roughness spectra per ISO 8608:2016 (docs/model.md §7.2): the one-sided
//! displacement PSD of a profile by Welch's method, its fit
//! `Gd(n) = Gd(n0)·(n/n0)^−w` at `n0` = 0.1 cycles/m, and the road class A–H.

use crate::error::{Error, Result};
use realfft::RealFftPlanner;

/// The reference spatial frequency of ISO 8608, cycles/m.
pub const N0_CYCLES_M: f64 = 0.1;

/// The default fitting band, cycles/m (ISO 8608: 0.011–2.83 cycles/m).
pub const BAND_CYCLES_M: (f64, f64) = (0.011, 2.83);

/// ISO 8608 classes and their centres Gd(n0), m³ (the geometric means of
/// each class's bounds: ×10⁻⁶ m³ A 16, B 64, C 256, … H 262144; each class
/// spans a factor of 4, from half to twice its centre).
pub const CLASSES: [(&str, f64); 8] = [
    ("A", 16e-6),
    ("B", 64e-6),
    ("C", 256e-6),
    ("D", 1024e-6),
    ("E", 4096e-6),
    ("F", 16384e-6),
    ("G", 65536e-6),
    ("H", 262144e-6),
];

/// The class centre Gd(n0), m³, of a class letter (case-insensitive); `what`
/// names the setting's key.
pub fn class_centre_m3(what: &str, class: &str) -> Result<f64> {
    CLASSES
        .iter()
        .find(|(c, _)| c.eq_ignore_ascii_case(class.trim()))
        .map(|(_, g)| *g)
        .ok_or_else(|| {
            Error::invalid(
                what,
                format!("unknown ISO 8608 class '{class}'; expected A to H"),
            )
        })
}

/// The ISO 8608 class of a Gd(n0), m³: the one whose bounds (half to twice
/// its centre) contain it; A below 32e-6, H above 131072e-6.
pub fn class_of(gd_n0_m3: f64) -> &'static str {
    let k = (gd_n0_m3 / 16e-6).log(4.0).round();
    let k = if k.is_nan() { 0.0 } else { k.clamp(0.0, 7.0) };
    CLASSES[k as usize].0
}

/// A one-sided displacement PSD.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Spatial frequencies, cycles/m (from the resolution up to the Nyquist frequency).
    pub n_cycles_m: Vec<f64>,
    /// Gd(n), m³ (m² per cycle/m): `Σ Gd·Δn` is the variance.
    pub gd_m3: Vec<f64>,
    /// Segment length, m, and the resolution Δn = 1/segment, cycles/m.
    pub segment_m: f64,
    /// Number of averaged segments.
    pub segments: usize,
}

/// Welch's estimate: segments of `segment_samples` (rounded down to an even
/// count, at most the record) with 50 % overlap, each with its linear trend
/// removed and a Hann window, the periodograms averaged and scaled so that
/// `Σ Gd·Δn` equals the mean variance of the windowed segments.
pub fn welch(z_m: &[f64], dx_m: f64, segment_samples: usize) -> Result<Spectrum> {
    let n = z_m.len();
    if z_m.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "input",
            "the profile has missing samples (gaps); a spectrum needs a continuous record",
        ));
    }
    let m = (segment_samples.min(n) / 2) * 2;
    if m < 16 {
        return Err(Error::invalid(
            "input",
            "a spectrum needs at least 16 samples",
        ));
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(m);
    let mut buf = fft.make_input_vec();
    let mut spec = fft.make_output_vec();
    let w: Vec<f64> = (0..m)
        .map(|j| {
            let s = (std::f64::consts::PI * j as f64 / m as f64).sin();
            s * s
        })
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let mut acc = vec![0.0; m / 2 + 1];
    let mut count = 0;
    let hop = m / 2;
    let mut a = 0;
    while a + m <= n {
        let seg = &z_m[a..a + m];
        // Least-squares line through the segment.
        let xm = 0.5 * (m - 1) as f64;
        let mean = seg.iter().sum::<f64>() / m as f64;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (j, v) in seg.iter().enumerate() {
            let x = j as f64 - xm;
            sxy += x * (v - mean);
            sxx += x * x;
        }
        let slope = sxy / sxx;
        for (j, (b, v)) in buf.iter_mut().zip(seg).enumerate() {
            *b = (v - mean - slope * (j as f64 - xm)) * w[j];
        }
        fft.process(&mut buf, &mut spec)
            .map_err(|e| Error::Model(format!("FFT: {e}")))?;
        for (s, c) in acc.iter_mut().zip(&spec) {
            *s += c.norm_sqr();
        }
        count += 1;
        a += hop;
    }
    // One-sided: Gd(n_k) = 2·|X_k|²·dx/Σw² (not doubled at DC and Nyquist).
    let dn = 1.0 / (m as f64 * dx_m);
    let mut n_out = Vec::with_capacity(m / 2);
    let mut g_out = Vec::with_capacity(m / 2);
    for (k, s) in acc.iter().enumerate().skip(1) {
        let two = if k == m / 2 { 1.0 } else { 2.0 };
        n_out.push(k as f64 * dn);
        g_out.push(two * s / count as f64 * dx_m / w2);
    }
    Ok(Spectrum {
        n_cycles_m: n_out,
        gd_m3: g_out,
        segment_m: m as f64 * dx_m,
        segments: count,
    })
}

/// The default Welch segment: the largest power of two of samples not
/// longer than half the record (so that at least three overlapping segments
/// are averaged), and at least 16.
pub fn default_segment_samples(n: usize) -> usize {
    let mut m = 16;
    while m * 2 <= n / 2 {
        m *= 2;
    }
    m
}

/// A fit `Gd(n) = Gd(n0)·(n/n0)^−w`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fit {
    /// Gd(n0), m³.
    pub gd_n0_m3: f64,
    /// Waviness w.
    pub waviness: f64,
    /// The band fitted, cycles/m.
    pub band_cycles_m: (f64, f64),
}

/// Least-squares fit in log–log over `band` of the spectrum averaged in
/// one-third-octave bands (each band one point, so the many high-frequency
/// bins do not outweigh the few low ones); `waviness`: fixed (ISO 8608's
/// classification uses w = 2) or fitted (`None`). The band is clipped to the
/// spectrum's resolution and Nyquist frequency.
pub fn fit(s: &Spectrum, band: (f64, f64), waviness: Option<f64>) -> Result<Fit> {
    let lo = band.0.max(s.n_cycles_m[0]);
    let hi = band
        .1
        .min(*s.n_cycles_m.last().expect("a spectrum has bins"));
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Err(Error::invalid(
            "band",
            format!(
                "the band {}–{} cycles/m lies outside the spectrum's {:.4}–{:.4} cycles/m",
                band.0,
                band.1,
                s.n_cycles_m[0],
                s.n_cycles_m.last().unwrap_or(&0.0)
            ),
        ));
    }
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let ratio = 2f64.powf(1.0 / 3.0);
    let mut a = lo;
    while a < hi {
        let b = (a * ratio).min(hi);
        let vals: Vec<f64> = s
            .n_cycles_m
            .iter()
            .zip(&s.gd_m3)
            .filter(|(n, _)| **n >= a && **n < b)
            .map(|(_, g)| *g)
            .collect();
        if !vals.is_empty() {
            let g = vals.iter().sum::<f64>() / vals.len() as f64;
            if g > 0.0 {
                pts.push(((a * b).sqrt() / N0_CYCLES_M, g));
            }
        }
        a = b;
    }
    if pts.len() < 2 {
        return Err(Error::invalid(
            "band",
            "fewer than two bands with spectrum in them",
        ));
    }
    let xs: Vec<f64> = pts.iter().map(|p| p.0.ln()).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
    let k = xs.len() as f64;
    let (gd, w) = match waviness {
        Some(w) => {
            let c = xs.iter().zip(&ys).map(|(x, y)| y + w * x).sum::<f64>() / k;
            (c.exp(), w)
        }
        None => {
            let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
            let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
            let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
            let slope = sxy / sxx;
            ((my - slope * mx).exp(), -slope)
        }
    };
    Ok(Fit {
        gd_n0_m3: gd,
        waviness: w,
        band_cycles_m: (lo, hi),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parseval: Σ Gd·Δn of a sine of amplitude A is its variance A²/2, and
    /// the peak sits at its frequency.
    #[test]
    fn spectrum_of_a_sine_holds_its_variance() {
        let dx = 0.05;
        let (a, n_s) = (0.003, 0.5);
        let z: Vec<f64> = (0..20_000)
            .map(|j| a * (2.0 * std::f64::consts::PI * n_s * j as f64 * dx).sin())
            .collect();
        let s = welch(&z, dx, 4096).unwrap();
        let dn = 1.0 / s.segment_m;
        let var: f64 = s.gd_m3.iter().map(|g| g * dn).sum();
        assert!((var / (a * a / 2.0) - 1.0).abs() < 0.01, "{var}");
        let k = (0..s.gd_m3.len())
            .max_by(|&i, &j| s.gd_m3[i].total_cmp(&s.gd_m3[j]))
            .unwrap();
        assert!((s.n_cycles_m[k] - n_s).abs() <= dn);
    }

    #[test]
    fn classes_by_their_bounds() {
        assert_eq!(class_of(16e-6), "A");
        assert_eq!(class_of(31.9e-6), "A");
        assert_eq!(class_of(32.1e-6), "B");
        assert_eq!(class_of(256e-6), "C");
        assert_eq!(class_of(1e-9), "A");
        assert_eq!(class_of(1.0), "H");
        assert_eq!(class_centre_m3("roughness", "c").unwrap(), 256e-6);
        assert!(class_centre_m3("roughness", "Z").is_err());
    }
}
