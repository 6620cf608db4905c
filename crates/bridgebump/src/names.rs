//! Enumerated settings named once. [`named!`] gives an enum its words
//! (`unilateral`, `linear`, …) in one list, and from it `ALL`, `name`,
//! `parse` (trimmed, case-insensitive, the nearest word suggested),
//! `Display`, `FromStr` and serde both ways — so the scenario file, the
//! JSON documents, the command line and the Python package read and write
//! the same words, and no code compares a setting as a string.

/// `named!(Type { Variant => "word", … })`.
macro_rules! named {
    ($t:ident { $($v:ident => $n:literal),+ $(,)? }) => {
        impl $t {
            /// Every value, in declaration order.
            pub const ALL: &'static [$t] = &[$($t::$v),+];

            /// The value's word.
            pub fn name(self) -> &'static str {
                match self {
                    $($t::$v => $n),+
                }
            }

            /// Parses a word (trimmed, any case); `what` is the
            /// setting's key in the error.
            pub fn parse(what: &str, s: &str) -> $crate::error::Result<Self> {
                let t = s.trim();
                if let Some(v) = Self::ALL.iter().find(|v| v.name().eq_ignore_ascii_case(t)) {
                    return Ok(*v);
                }
                let words: Vec<&str> = Self::ALL.iter().map(|v| v.name()).collect();
                Err($crate::error::Error::invalid(
                    what,
                    $crate::names::expected(&words, s),
                ))
            }
        }

        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $t {
            type Err = $crate::error::Error;
            fn from_str(s: &str) -> $crate::error::Result<Self> {
                Self::parse("value", s)
            }
        }

        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
                let s = String::deserialize(d)?;
                let words: Vec<&str> = Self::ALL.iter().map(|v| v.name()).collect();
                Self::ALL
                    .iter()
                    .find(|v| v.name().eq_ignore_ascii_case(s.trim()))
                    .copied()
                    .ok_or_else(|| serde::de::Error::custom($crate::names::expected(&words, &s)))
            }
        }
    };
}
pub(crate) use named;

/// "expected 'a' or 'b', got 'x'" (or "one of a, b, c"), with the nearest
/// word when one is close.
pub fn expected(words: &[&str], got: &str) -> String {
    let hint = crate::error::nearest(got.trim(), words)
        .filter(|n| !n.eq_ignore_ascii_case(got.trim()))
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default();
    match words {
        [a, b] => format!("expected '{a}' or '{b}', got '{got}'{hint}"),
        _ => format!("expected one of {}, got '{got}'{hint}", words.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use crate::solver::TireContact;

    #[test]
    fn one_list_gives_every_direction() {
        assert_eq!(
            TireContact::parse("k", " Linear ").unwrap(),
            TireContact::Linear
        );
        assert_eq!(TireContact::Unilateral.to_string(), "unilateral");
        assert_eq!(
            serde_json::to_string(&TireContact::Linear).unwrap(),
            "\"linear\""
        );
        let back: TireContact = serde_json::from_str("\"unilateral\"").unwrap();
        assert_eq!(back, TireContact::Unilateral);
        let e = TireContact::parse("tire_contact", "unilatral")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "`tire_contact`: expected 'unilateral' or 'linear', got 'unilatral' (did you mean 'unilateral'?)"
        );
        assert!(serde_json::from_str::<TireContact>("\"x\"").is_err());
    }
}
