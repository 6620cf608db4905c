//! Quantities as people type them: a plain number in the documented SI unit,
//! or a number with a unit suffix (`10mm`, `0.4in`, `120km/h`, `75mph`,
//! `25ft`, `6e6N/m`, `1/200` or `0.5%` for slopes). Every value is returned in
//! SI; an error names the setting's key, the value and the units accepted.

use crate::error::{Error, Result};

/// What a value measures, with its SI unit and the suffixes accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Length, m.
    Length,
    /// Speed, m/s.
    Speed,
    /// Slope, m/m (dimensionless).
    Slope,
    /// Force, N.
    Force,
    /// Stiffness, N/m.
    Stiffness,
    /// Viscous damping, N·s/m.
    Damping,
    /// Mass, kg.
    Mass,
    /// Moment of inertia, kg·m².
    Inertia,
    /// Time, s.
    Time,
    /// Acceleration, m/s².
    Acceleration,
    /// Frequency, Hz.
    Frequency,
    /// A roughness index, m/km.
    Roughness,
    /// A settlement rate, m/year.
    SettlementRate,
    /// A plain number (no unit).
    Number,
}

const IN: f64 = 0.0254;
const FT: f64 = 0.3048;
const LBF: f64 = 4.448_221_615_260_5;
const G: f64 = 9.806_65;

impl Kind {
    /// The SI unit, as printed in messages.
    pub fn si(self) -> &'static str {
        match self {
            Kind::Length => "m",
            Kind::Speed => "m/s",
            Kind::Slope => "m/m",
            Kind::Force => "N",
            Kind::Stiffness => "N/m",
            Kind::Damping => "N·s/m",
            Kind::Mass => "kg",
            Kind::Inertia => "kg·m²",
            Kind::Time => "s",
            Kind::Acceleration => "m/s²",
            Kind::Frequency => "Hz",
            Kind::Roughness => "m/km",
            Kind::SettlementRate => "m/year",
            Kind::Number => "",
        }
    }

    /// Suffixes and their factors to SI (matched without spaces, `·`/`*` removed, case-sensitive first).
    fn suffixes(self) -> &'static [(&'static str, f64)] {
        match self {
            Kind::Length => &[
                ("mm", 1e-3),
                ("cm", 1e-2),
                ("km", 1e3),
                ("m", 1.0),
                ("in", IN),
                ("ft", FT),
                ("mi", 1609.344),
            ],
            Kind::Speed => &[
                ("m/s", 1.0),
                ("km/h", 1.0 / 3.6),
                ("kmh", 1.0 / 3.6),
                ("kph", 1.0 / 3.6),
                ("mph", 0.44704),
                ("mi/h", 0.44704),
                ("ft/s", FT),
            ],
            Kind::Slope => &[("m/m", 1.0), ("%", 0.01)],
            Kind::Force => &[
                ("kN", 1e3),
                ("MN", 1e6),
                ("N", 1.0),
                ("kip", 1e3 * LBF),
                ("lbf", LBF),
            ],
            Kind::Stiffness => &[
                ("kN/m", 1e3),
                ("MN/m", 1e6),
                ("N/mm", 1e3),
                ("N/m", 1.0),
                ("kip/in", 1e3 * LBF / IN),
                ("lbf/in", LBF / IN),
                ("lbf/ft", LBF / FT),
            ],
            Kind::Damping => &[
                ("kNs/m", 1e3),
                ("Ns/m", 1.0),
                ("lbfs/in", LBF / IN),
                ("lbfs/ft", LBF / FT),
            ],
            Kind::Mass => &[("kg", 1.0), ("t", 1e3), ("g", 1e-3), ("lb", 0.453_592_37)],
            Kind::Inertia => &[("kgm^2", 1.0), ("kgm²", 1.0), ("kgm2", 1.0)],
            Kind::Time => &[("ms", 1e-3), ("s", 1.0), ("min", 60.0), ("h", 3600.0)],
            Kind::Acceleration => &[("m/s^2", 1.0), ("m/s²", 1.0), ("m/s2", 1.0), ("g", G)],
            Kind::Frequency => &[("kHz", 1e3), ("Hz", 1.0)],
            // 1 m/km = 1 mm/m; 1 in/mi = 0.0254 m / 1.609344 km.
            Kind::Roughness => &[("m/km", 1.0), ("mm/m", 1.0), ("in/mi", 0.0254 / 1.609_344)],
            Kind::SettlementRate => &[
                ("m/yr", 1.0),
                ("m/year", 1.0),
                ("m/a", 1.0),
                ("mm/yr", 1e-3),
                ("mm/year", 1e-3),
                ("mm/a", 1e-3),
                ("cm/yr", 1e-2),
                ("in/yr", IN),
                ("in/year", IN),
            ],
            Kind::Number => &[],
        }
    }

    fn accepted(self) -> String {
        let mut s: Vec<&str> = self.suffixes().iter().map(|(u, _)| *u).collect();
        if self == Kind::Slope {
            s.push("a ratio 1/N");
        }
        if s.is_empty() {
            "a plain number".into()
        } else {
            format!("a number in {} or with a unit: {}", self.si(), s.join(", "))
        }
    }
}

/// Gravity used for `g` suffixes (standard gravity), m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = G;

/// Parses a station for `name`: metres, a length with a unit (`1234ft`,
/// `0.5mi`), or US station notation `12+34.50` = 12·100 + 34.50 ft
/// (an optional `ft` suffix allowed); returns metres.
pub fn parse_station(name: &str, text: &str) -> Result<f64> {
    let t = text.trim();
    let body = t.strip_suffix("ft").unwrap_or(t);
    if let Some((a, b)) = body.split_once('+') {
        let digits = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit() || c == '.');
        if digits(a)
            && digits(b)
            && !a.contains('.')
            && let (Ok(h), Ok(f)) = (a.parse::<f64>(), b.parse::<f64>())
        {
            if f >= 100.0 {
                return Err(Error::invalid(
                    name,
                    format!("'{text}': in station notation the feet after '+' are below 100"),
                ));
            }
            return Ok((h * 100.0 + f) * FT);
        }
    }
    parse(name, text, Kind::Length).map_err(|_| {
        Error::invalid(
            name,
            format!(
                "'{text}' is not a station: metres, a length with a unit (1234ft, 0.5mi) or station notation 12+34.50 (feet)"
            ),
        )
    })
}

/// A clap value parser for a station (see [`parse_station`]).
pub fn station_parser(s: &str) -> std::result::Result<f64, String> {
    parse_station("value", s).map_err(|e| match e {
        Error::Invalid { message, .. } => message,
        other => other.to_string(),
    })
}

/// Parses `text` as a quantity of `kind` for `name` (the setting's key); returns SI.
pub fn parse(name: &str, text: &str, kind: Kind) -> Result<f64> {
    let t: String = text
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '·' && *c != '*')
        .collect();
    let bad = || Error::invalid(name, format!("'{text}' is not {}", kind.accepted()));
    if t.is_empty() {
        return Err(bad());
    }
    if let Ok(v) = t.parse::<f64>() {
        return Ok(v);
    }
    if kind == Kind::Slope
        && let Some((a, b)) = t.split_once('/')
        && let (Ok(a), Ok(b)) = (a.parse::<f64>(), b.parse::<f64>())
    {
        if b == 0.0 {
            return Err(Error::invalid(
                name,
                format!("'{text}': a ratio needs a non-zero divisor"),
            ));
        }
        return Ok(a / b);
    }
    // The longest suffix that the text ends with, exact case first.
    let mut best: Option<(&str, f64)> = None;
    for pass in [false, true] {
        for &(u, f) in kind.suffixes() {
            let hit = if pass {
                t.len() > u.len() && t.to_ascii_lowercase().ends_with(&u.to_ascii_lowercase())
            } else {
                t.len() > u.len() && t.ends_with(u)
            };
            if hit && best.is_none_or(|(b, _)| u.len() > b.len()) {
                best = Some((u, f));
            }
        }
        if best.is_some() {
            break;
        }
    }
    let (u, f) = best.ok_or_else(bad)?;
    let num = &t[..t.len() - u.len()];
    let v: f64 = num.parse().map_err(|_| bad())?;
    Ok(v * f)
}

/// A clap value parser for `kind` (the flag is named by clap's message).
pub fn clap_parser(kind: Kind) -> impl Fn(&str) -> std::result::Result<f64, String> + Clone {
    move |s: &str| {
        parse("value", s, kind).map_err(|e| match e {
            Error::Invalid { message, .. } => message,
            other => other.to_string(),
        })
    }
}

/// The kind of a vehicle parameter by the paper's symbol (`m1`, `J`, `k3`, …).
pub fn param_kind(symbol: &str) -> Kind {
    if let Some((_, field)) = symbol.rsplit_once('.') {
        return match field {
            "mass_kg" => Kind::Mass,
            "inertia_kg_m2" => Kind::Inertia,
            "k_n_m" => Kind::Stiffness,
            "c_n_s_m" => Kind::Damping,
            _ => Kind::Number,
        };
    }
    match symbol.chars().next() {
        Some('m') => Kind::Mass,
        Some('J') | Some('j') => Kind::Inertia,
        Some('k') => Kind::Stiffness,
        Some('c') => Kind::Damping,
        Some('a') | Some('b') | Some('d') => Kind::Length,
        _ => Kind::Number,
    }
}

/// Serde helpers: a TOML value that is a number (SI) or a string with a unit.
pub mod de {
    use super::{Kind, parse};
    use serde::{Deserialize, Deserializer};

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum NumOrText {
        Num(f64),
        Int(i64),
        Text(String),
    }

    fn quantity<'de, D: Deserializer<'de>>(d: D, kind: Kind) -> Result<Option<f64>, D::Error> {
        match Option::<NumOrText>::deserialize(d)? {
            None => Ok(None),
            Some(NumOrText::Num(v)) => Ok(Some(v)),
            Some(NumOrText::Int(v)) => Ok(Some(v as f64)),
            Some(NumOrText::Text(s)) => parse("value", &s, kind).map(Some).map_err(|e| {
                serde::de::Error::custom(e.to_string().trim_start_matches("value: ").to_string())
            }),
        }
    }

    /// Deserializes the `[set]` table: each value a number (SI) or text with
    /// the unit of that parameter (`m = "7.885t"`, `k3 = "480kN/m"`).
    pub fn params<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<std::collections::BTreeMap<String, f64>, D::Error> {
        let raw = std::collections::BTreeMap::<String, NumOrText>::deserialize(d)?;
        raw.into_iter()
            .map(|(k, v)| {
                let x = match v {
                    NumOrText::Num(x) => x,
                    NumOrText::Int(i) => i as f64,
                    NumOrText::Text(s) => {
                        parse("value", &s, super::param_kind(&k)).map_err(|e| {
                            serde::de::Error::custom(format!(
                                "[set] {k}: {}",
                                e.to_string().trim_start_matches("value: ")
                            ))
                        })?
                    }
                };
                Ok((k, x))
            })
            .collect()
    }

    macro_rules! kinds {
        ($($f:ident => $k:ident),*) => {$(
            #[doc = concat!("Deserializes an optional ", stringify!($k), " (number in SI or text with a unit).")]
            pub fn $f<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
                quantity(d, Kind::$k)
            }
        )*};
    }
    /// Deserializes an optional station (metres, a length with a unit, or `12+34.50`).
    pub fn station<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        match Option::<NumOrText>::deserialize(d)? {
            None => Ok(None),
            Some(NumOrText::Num(v)) => Ok(Some(v)),
            Some(NumOrText::Int(v)) => Ok(Some(v as f64)),
            Some(NumOrText::Text(s)) => super::parse_station("value", &s).map(Some).map_err(|e| {
                serde::de::Error::custom(e.to_string().trim_start_matches("value: ").to_string())
            }),
        }
    }

    kinds!(length => Length, speed => Speed, slope => Slope, force => Force,
        stiffness => Stiffness, damping => Damping, time => Time,
        acceleration => Acceleration, number => Number, roughness => Roughness,
        settlement_rate => SettlementRate);

    /// Deserializes a grid or list as text: `"60,100"`, `"40:120:5"`, or a
    /// list of numbers or words (`[60, 100]`, `["five-dof", "half-car"]`),
    /// joined with commas (the Python package's lists).
    pub fn axis<'de, D: Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum TextOrList {
            Text(String),
            List(Vec<NumOrText>),
        }
        Ok(match Option::<TextOrList>::deserialize(d)? {
            None => None,
            Some(TextOrList::Text(s)) => Some(s),
            Some(TextOrList::List(items)) => Some(
                items
                    .into_iter()
                    .map(|v| match v {
                        NumOrText::Num(x) => format!("{x}"),
                        NumOrText::Int(i) => format!("{i}"),
                        NumOrText::Text(s) => s,
                    })
                    .collect::<Vec<_>>()
                    .join(","),
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stations() {
        let ft = 0.3048;
        assert!((parse_station("joint", "12+34.50").unwrap() - 1234.5 * ft).abs() < 1e-12);
        assert!((parse_station("joint", "0+50ft").unwrap() - 50.0 * ft).abs() < 1e-12);
        assert_eq!(parse_station("joint", "120.5").unwrap(), 120.5);
        assert!((parse_station("joint", "1234ft").unwrap() - 1234.0 * ft).abs() < 1e-12);
        assert_eq!(parse_station("joint", "1e+2").unwrap(), 100.0);
        assert!(parse_station("joint", "12+345").is_err());
        let e = parse_station("joint", "abc").unwrap_err().to_string();
        assert!(e.contains("joint") && e.contains("12+34.50"), "{e}");
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    #[test]
    fn every_suffix() {
        // Factors from their definitions (1 in = 25.4 mm, 1 ft = 12 in,
        // 1 mi = 5280 ft, 1 lbf = 0.45359237 kg × 9.80665 m/s²).
        let cases: &[(&str, Kind, f64)] = &[
            ("10mm", Kind::Length, 0.01),
            ("2.5cm", Kind::Length, 0.025),
            ("0.4in", Kind::Length, 0.4 * 0.0254),
            ("25ft", Kind::Length, 25.0 * 12.0 * 0.0254),
            ("0.1mi", Kind::Length, 0.1 * 5280.0 * 0.3048),
            ("1km", Kind::Length, 1000.0),
            ("7.62 m", Kind::Length, 7.62),
            ("120km/h", Kind::Speed, 120.0 / 3.6),
            ("75mph", Kind::Speed, 75.0 * 5280.0 * 0.3048 / 3600.0),
            ("10ft/s", Kind::Speed, 3.048),
            ("33.33", Kind::Speed, 33.33),
            ("1/200", Kind::Slope, 0.005),
            ("0.5%", Kind::Slope, 0.005),
            ("6e6N/m", Kind::Stiffness, 6e6),
            ("6MN/m", Kind::Stiffness, 6e6),
            (
                "1000lbf/in",
                Kind::Stiffness,
                1000.0 * 0.453_592_37 * 9.806_65 / 0.0254,
            ),
            ("5e4N·s/m", Kind::Damping, 5e4),
            ("50kN*s/m", Kind::Damping, 5e4),
            ("100kN", Kind::Force, 1e5),
            ("10kip", Kind::Force, 1e4 * 0.453_592_37 * 9.806_65),
            ("7.885t", Kind::Mass, 7885.0),
            ("100lb", Kind::Mass, 45.359237),
            ("5ms", Kind::Time, 0.005),
            ("0.05g", Kind::Acceleration, 0.05 * 9.806_65),
            ("1m/s²", Kind::Acceleration, 1.0),
            ("37432kg·m²", Kind::Inertia, 37432.0),
        ];
        for &(t, k, v) in cases {
            let got = parse("x", t, k).unwrap();
            assert!(close(got, v), "{t}: {got} vs {v}");
        }
    }

    #[test]
    fn errors_name_the_key_value_and_unit() {
        let e = parse("step", "10 parsecs", Kind::Length)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("`step`: '10 parsecs'"), "{e}");
        assert!(
            e.contains("in m") && e.contains("mm") && e.contains("ft"),
            "{e}"
        );
        assert!(parse("speed", "120km/s", Kind::Speed).is_err());
        assert!(parse("slab_slope", "1/0", Kind::Slope).is_err());
        assert!(!parse("step", "10mm", Kind::Length).unwrap().is_nan());
    }
}

/// What a value on a page or chart is (its unit follows the [`System`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A station or a length along the road: m or ft.
    Station,
    /// A step, settlement or deviation: mm or in.
    Small,
    /// A speed: km/h or mph.
    Speed,
    /// A force: kN or kip.
    Force,
    /// A roughness index: m/km or in/mi.
    Roughness,
}

/// The units of text and CSV outputs (`--units si|us`); JSON is always SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum System {
    /// m, mm, km/h, kN (default).
    #[default]
    Si,
    /// ft, in, mph, kip (1 kip = 1000 lbf).
    Us,
}

impl System {
    /// Parses `si` or `us`.
    pub fn parse(what: &str, s: &str) -> Result<System> {
        match s.to_ascii_lowercase().as_str() {
            "si" => Ok(System::Si),
            "us" => Ok(System::Us),
            _ => Err(Error::invalid(
                what,
                format!("expected 'si' or 'us', got '{s}'"),
            )),
        }
    }

    /// A length of metres, `m` or `ft`, with `digits` decimals.
    pub fn length(self, m: f64, digits: usize) -> String {
        match self {
            // As typed: 10 m, 12.5 m (trailing zeros dropped).
            System::Si => {
                let t = format!("{m:.digits$}");
                let t = if t.contains('.') {
                    t.trim_end_matches('0').trim_end_matches('.').to_string()
                } else {
                    t
                };
                format!("{t} m")
            }
            System::Us => format!("{:.digits$} ft", m / FT),
        }
    }

    /// A roughness index (IRI, MRI), `m/km` to 2 decimals or `in/mi` to
    /// whole numbers (1 m/km = 63.36 in/mi).
    pub fn roughness(self, m_km: f64) -> String {
        format!(
            "{} {}",
            self.roughness_number(m_km),
            self.scale(Quantity::Roughness).1
        )
    }

    /// A roughness index as a bare number, rounded as [`System::roughness`].
    pub fn roughness_number(self, m_km: f64) -> String {
        match self {
            System::Si => format!("{m_km:.2}"),
            System::Us => format!("{:.0}", m_km * 63.36),
        }
    }

    /// A small length (step, settlement), `mm` or `in`.
    pub fn small_length(self, m: f64) -> String {
        format!("{} {}", self.small_number(m), self.scale(Quantity::Small).1)
    }

    /// A speed, `km/h` or `mph`, with the SI m/s beside it.
    pub fn speed(self, m_s: f64) -> String {
        match self {
            System::Si => format!("{m_s:.2} m/s ({:.1} km/h)", m_s * 3.6),
            System::Us => format!("{:.1} mph ({m_s:.2} m/s)", m_s / 0.44704),
        }
    }

    /// A force, `kN` or `kip`.
    pub fn force(self, n: f64) -> String {
        match self {
            System::Si => format!("{:.2} kN", n / 1e3),
            System::Us => format!("{:.3} kip", n / (1e3 * LBF)),
        }
    }

    /// A speed named in a sentence, a title or a table cell: `km/h` or `mph`
    /// to one decimal (the same rounding wherever that speed is printed,
    /// and the one in [`System::speed`]'s brackets or lead).
    pub fn speed_short(self, m_s: f64) -> String {
        let (f, unit) = self.scale(Quantity::Speed);
        format!("{:.1} {unit}", m_s * f)
    }

    /// A station (a joint's, on a page's heading, in a verdict, a chart's
    /// title): `m` or `ft` to 3 decimals, as surveyed.
    pub fn station(self, m: f64) -> String {
        let (f, unit) = self.scale(Quantity::Station);
        format!("{:.3} {unit}", m * f)
    }

    /// A base length (a straightedge, a moving average, a continuous
    /// index's window): `m` to 3 decimals or `ft` to 2, trailing zeros
    /// dropped (`3.048 m`, `10 ft`, `24.93 ft`).
    pub fn base_length(self, m: f64) -> String {
        let (f, unit) = self.scale(Quantity::Station);
        let digits = if self == System::Si { 3 } else { 2 };
        let t = format!("{:.digits$}", m * f);
        let t = t.trim_end_matches('0').trim_end_matches('.');
        format!("{t} {unit}")
    }

    /// A small length as a bare number (a table cell under a heading that
    /// names the unit): mm to 1 decimal or in to 2 ([`System::small_length`]
    /// adds the unit).
    pub fn small_number(self, m: f64) -> String {
        match self {
            System::Si => format!("{:.1}", m * 1e3),
            System::Us => format!("{:.2}", m / IN),
        }
    }

    /// The factor from SI and the unit label a quantity is shown in.
    pub fn scale(self, q: Quantity) -> (f64, &'static str) {
        match (self, q) {
            (System::Si, Quantity::Station) => (1.0, "m"),
            (System::Us, Quantity::Station) => (1.0 / FT, "ft"),
            (System::Si, Quantity::Small) => (1e3, "mm"),
            (System::Us, Quantity::Small) => (1.0 / IN, "in"),
            (System::Si, Quantity::Speed) => (3.6, "km/h"),
            (System::Us, Quantity::Speed) => (1.0 / 0.44704, "mph"),
            (System::Si, Quantity::Force) => (1e-3, "kN"),
            (System::Us, Quantity::Force) => (1.0 / (1e3 * LBF), "kip"),
            (System::Si, Quantity::Roughness) => (1.0, "m/km"),
            (System::Us, Quantity::Roughness) => (63.36, "in/mi"),
        }
    }

    /// The CSV column `name` (SI unit suffix) in this system, with the factor
    /// from SI: `_m` → `_in` (÷0.0254), `_m_s` → `_in_s`, `_n` → `_lbf`,
    /// `speed_kmh` → `speed_mph`, `slab_length_m` → `slab_length_ft`; `speed_m_s`,
    /// accelerations stay m/s² (ISO 2631-1 is SI) and anything else as is.
    pub fn column(self, name: &str) -> (String, f64) {
        if self == System::Si {
            return (name.to_string(), 1.0);
        }
        let swap = |suffix: &str, new: &str, f: f64| {
            name.strip_suffix(suffix)
                .map(|stem| (format!("{stem}{new}"), f))
        };
        if name == "speed_kmh" {
            return ("speed_mph".into(), 1.0 / 1.609_344);
        }
        if name == "slab_length_m" {
            return ("slab_length_ft".into(), 1.0 / FT);
        }
        if name == "speed_m_s"
            || name.ends_with("_m_s2")
            || name.ends_with("_rad_s2")
            || name.ends_with("_rad_s")
        {
            return (name.to_string(), 1.0);
        }
        swap("_m_s", "_in_s", 1.0 / IN)
            .or_else(|| swap("_m", "_in", 1.0 / IN))
            .or_else(|| swap("_n", "_lbf", 1.0 / LBF))
            .unwrap_or((name.to_string(), 1.0))
    }
}

#[cfg(test)]
mod system_tests {
    use super::*;

    #[test]
    fn us_columns_and_text() {
        let us = System::Us;
        assert_eq!(us.column("y1_m"), ("y1_in".to_string(), 1.0 / 0.0254));
        assert_eq!(us.column("y1_vel_m_s").0, "y1_vel_in_s");
        assert_eq!(us.column("rider_acc_m_s2").0, "rider_acc_m_s2");
        assert_eq!(us.column("tire_force_front_n").0, "tire_force_front_lbf");
        assert_eq!(us.column("time_s").0, "time_s");
        assert_eq!(us.column("speed_kmh").0, "speed_mph");
        // 1 in = 25.4 mm, 1 mph = 0.44704 m/s, 1 kip = 4448.2216 N.
        assert_eq!(us.small_length(0.0254), "1.00 in");
        assert_eq!(us.speed(0.44704 * 75.0), "75.0 mph (33.53 m/s)");
        assert_eq!(us.force(4_448.221_615_260_5), "1.000 kip");
        assert!(System::parse("units", "metric").is_err());
        assert_eq!(us.speed_short(0.44704 * 74.6), "74.6 mph");
        assert_eq!(System::Si.speed_short(100.0 / 3.6), "100.0 km/h");
        assert_eq!(us.base_length(3.048), "10 ft");
        assert_eq!(us.base_length(7.6), "24.93 ft");
        assert_eq!(System::Si.base_length(3.048), "3.048 m");
        assert_eq!(System::Si.base_length(7.62), "7.62 m");
        assert_eq!(us.small_number(0.0127), "0.50");
        assert_eq!(us.scale(Quantity::Roughness).0, 63.36);
    }
}
