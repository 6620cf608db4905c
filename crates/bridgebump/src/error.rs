//! The library's error type: every message names the setting, parameter or
//! line at fault and says what would be accepted.
//!
//! A setting is named by its key in backticks (`` `slab_length_m` ``,
//! `` `set.k3` `` for a vehicle parameter): the field of the typed settings
//! (a scenario file's key, `AssessSettings`' field) the value came from.
//! The library never names a command-line flag or a Python keyword; each
//! front end renders the keys in its own words with [`in_words`] (the
//! command line's `--slab-length`, Python's `slab_length_m`).

use thiserror::Error;

/// Everything that can go wrong when a case is set up or run.
#[derive(Debug, Error)]
pub enum Error {
    /// A setting or parameter has a value outside its valid range.
    #[error("{}: {message}", in_backticks(name))]
    Invalid {
        /// The setting's key (module docs), without backticks; or the
        /// words for a value that no setting holds (`sample interval`).
        name: String,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The file's path.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A model that cannot be simulated as given (e.g. an undamped massless DOF).
    #[error("model: {0}")]
    Model(String),
    /// A root search that found no bracket or did not converge.
    #[error("allowable: {0}")]
    NoSolution(String),
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(name: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            name: name.into(),
            message: message.into(),
        }
    }

    /// Shorthand for [`Error::File`].
    pub fn file(path: impl AsRef<std::path::Path>, message: impl std::fmt::Display) -> Self {
        Error::File {
            path: path.as_ref().display().to_string(),
            message: message.to_string(),
        }
    }

    /// The error of reading the file at `path`: a key's error as
    /// `path: key: message`, any other wrapped with the path.
    pub fn in_file(self, path: impl AsRef<std::path::Path>) -> Self {
        match self {
            Error::Invalid { name, message } => Error::file(path, format!("{name}: {message}")),
            other => Error::file(path, other),
        }
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// The unit suffixes a setting's key may end in (names carry units:
/// `speed_m_s`, `roadway_stiffness_n_m`), longest first.
pub const UNIT_SUFFIXES: [&str; 7] = ["_n_s_m", "_m_s2", "_n_m", "_m3", "_m_s", "_m", "_s"];

/// `key` without its unit suffix (`speed_m_s` → `speed`, `window` as it
/// is): the name a front end builds its own word from.
pub fn without_unit(key: &str) -> &str {
    UNIT_SUFFIXES
        .iter()
        .find_map(|s| key.strip_suffix(s))
        .unwrap_or(key)
}

/// The plain word the front ends build a setting's flag or keyword from:
/// the key without its unit ([`without_unit`]), and `left_track` /
/// `right_track` (a wheel path's track) as `left` / `right`.
pub fn plain_name(key: &str) -> &str {
    match key {
        "left_track" => "left",
        "right_track" => "right",
        _ => without_unit(key),
    }
}

/// Whether `name` is a setting's key: a lower-case identifier
/// (`slab_length_m`) or a vehicle parameter `set.NAME` (`set.k3`,
/// `set.sprung.mass_kg`).
pub fn is_key(name: &str) -> bool {
    let ident = |k: &str| {
        k.starts_with(|c: char| c.is_ascii_lowercase())
            && k.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
    };
    match name.strip_prefix("set.") {
        Some(p) => {
            !p.is_empty()
                && p.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        }
        None => ident(name),
    }
}

/// A setting's key in backticks; other words as they are.
fn in_backticks(name: &str) -> String {
    if is_key(name) {
        format!("`{name}`")
    } else {
        name.to_string()
    }
}

/// `text` with every setting's key in backticks (`` `speed_m_s` ``,
/// `` `set.k3` ``) replaced by `word(key)`: how a front end says a
/// library message in its own words (module docs). Other backticked text
/// (a unit suffix such as `` `_m_s2` ``) is left as it is.
pub fn in_words(text: &str, word: impl Fn(&str) -> String) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find('`') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        match after.find('`') {
            Some(j) if is_key(&after[..j]) => {
                out.push_str(&word(&after[..j]));
                rest = &after[j + 1..];
            }
            _ => {
                out.push('`');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Checks that `value` is finite; `name` is the setting's key reported.
pub fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(
            name,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, format!("must be > 0, got {value}")))
    }
}

/// Checks that `value` is finite and not negative.
pub fn non_negative(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, format!("must be >= 0, got {value}")))
    }
}

/// Levenshtein distance, for "did you mean" suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let cost = usize::from(!ca.eq_ignore_ascii_case(&cb));
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate nearest to `word`, for "did you mean" hints.
pub fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .min_by_key(|(d, _)| *d)
        .filter(|(d, c)| *d <= c.len().max(3) / 2 + 1)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(
            nearest("spead_m_s", &["speed_m_s", "step_m"]),
            Some("speed_m_s")
        );
        assert_eq!(nearest("zzzzzzzz", &["speed_m_s", "step_m"]), None);
    }

    #[test]
    fn keys_in_words() {
        let flag = |k: &str| format!("--{}", k.replace('_', "-"));
        assert_eq!(
            in_words("`speed_kmh`: give either `speed` or `speed_kmh`", flag),
            "--speed-kmh: give either --speed or --speed-kmh"
        );
        // A parameter path, a unit suffix and an unpaired backtick.
        assert_eq!(in_words("`set.k3`", |k| k.to_uppercase()), "SET.K3");
        assert_eq!(
            in_words("in m/s² (`_m_s2`) or `", flag),
            "in m/s² (`_m_s2`) or `"
        );
        let e = Error::invalid("dt_s", "must be > 0, got 0");
        assert_eq!(e.to_string(), "`dt_s`: must be > 0, got 0");
        // Words that name no setting, and a file's key path, stay bare.
        let e = Error::invalid("sample interval", "must be > 0, got 0");
        assert_eq!(e.to_string(), "sample interval: must be > 0, got 0");
        assert!(!is_key("vehicles[1].preset") && !is_key("body.mass_kg"));
        assert!(is_key("set.sprung.mass_kg") && is_key("tau_s"));
        assert_eq!(without_unit("roadway_damping_n_s_m"), "roadway_damping");
        assert_eq!(without_unit("max_tire_force_n"), "max_tire_force_n");
        assert_eq!(plain_name("right_track"), "right");
        assert_eq!(plain_name("slab_length_m"), "slab_length");
    }

    #[test]
    fn checks() {
        assert!(positive("dt", 0.0).is_err());
        assert!(positive("dt", f64::NAN).is_err());
        assert!(non_negative("c1", -1.0).is_err());
        assert!(non_negative("c1", 0.0).is_ok());
    }
}
