//! The Python package's names for the core's settings, and its errors in
//! the caller's words.
//!
//! Keywords are the scenario file's keys for `run`, `allowable` and
//! `sweep` (`speed_kmh`, `slab_length_m`, `params` for `[set]`) and the
//! command's settings without their units for `iri` and `assess`
//! (`segment`, `settlement_rate`). The core's messages name each setting
//! by its key in backticks (`` `speed_kmh`: … ``); [`in_keywords`] names
//! each by the keyword that sets it.

use bridgebump::error::{UNIT_SUFFIXES, nearest, plain_name};
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

/// How a call names its settings.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Vocabulary {
    /// Scenario keys (`run`, `allowable`, `sweep`).
    Scenario,
    /// Flag names with underscores (`iri`, `assess`, `assess_many`).
    Flags,
}

/// The keyword that sets the setting `key` (`bridgebump::error`'s module
/// docs): the scenario key itself for `run`, `allowable` and `sweep`
/// (`slab_length_m`), the key without its unit for `iri` and `assess`
/// (`window`, `dt`), `params['k3']` for `set.k3`, `path` for the input.
pub fn keyword(key: &str, vocabulary: Vocabulary, scenario_keys: &[&str]) -> String {
    if let Some(name) = key.strip_prefix("set.") {
        return format!("params['{name}']");
    }
    match key {
        "set" => return "params".into(),
        "input" => return "path".into(),
        _ => {}
    }
    if vocabulary == Vocabulary::Scenario && scenario_keys.contains(&key) {
        return key.to_string();
    }
    let plain = plain_name(key);
    if vocabulary == Vocabulary::Flags || scenario_keys.contains(&plain) {
        return plain.to_string();
    }
    UNIT_SUFFIXES
        .iter()
        .map(|s| format!("{plain}{s}"))
        .find(|k| scenario_keys.contains(&k.as_str()))
        .unwrap_or_else(|| plain.to_string())
}

/// `message` with every setting's key named by its keyword.
pub fn in_keywords(message: &str, vocabulary: Vocabulary, scenario_keys: &[&str]) -> String {
    bridgebump::error::in_words(message, |key| keyword(key, vocabulary, scenario_keys))
}

/// Reads settings of type `T` from keywords; an unknown keyword is refused
/// with the nearest valid one, a bad value with its keyword.
pub fn settings<T: DeserializeOwned>(
    given: &Map<String, Value>,
    valid: &[&str],
) -> Result<T, String> {
    settings_shaped(given, valid, |m| m.clone())
}

/// [`settings`] for keywords that `shape` puts in the settings' own form
/// first (`params` as `set`, criteria in a table); errors name the keyword
/// as the caller wrote it.
pub fn settings_shaped<T: DeserializeOwned>(
    given: &Map<String, Value>,
    valid: &[&str],
    shape: impl Fn(&Map<String, Value>) -> Map<String, Value>,
) -> Result<T, String> {
    check_keys(given, valid)?;
    serde_json::from_value(Value::Object(shape(given))).map_err(|e| {
        // serde names no field: find the keyword whose value alone fails.
        for (k, v) in given {
            let mut one = Map::new();
            one.insert(k.clone(), v.clone());
            if let Err(e1) = serde_json::from_value::<T>(Value::Object(shape(&one))) {
                return format!("{k}: {}", clean(&e1.to_string()));
            }
        }
        clean(&e.to_string())
    })
}

/// Refuses a keyword not in `valid`, with the nearest valid one.
pub fn check_keys(given: &Map<String, Value>, valid: &[&str]) -> Result<(), String> {
    for k in given.keys() {
        if !valid.contains(&k.as_str()) {
            let hint = nearest(k, valid)
                .map(|n| format!(" (did you mean '{n}'?)"))
                .unwrap_or_default();
            return Err(format!("{k}: unknown keyword{hint}"));
        }
    }
    Ok(())
}

/// A serde message without its position suffix.
pub fn clean(message: &str) -> String {
    match message.find(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// The field names of a settings struct, as serde's derive lists them (so
/// that the keywords are listed once: in the core's struct).
pub fn fields<T: DeserializeOwned>() -> &'static [&'static str] {
    use serde::de::{Deserializer, Error as _, Visitor};
    #[derive(Debug)]
    struct Found(&'static [&'static str]);
    impl std::fmt::Display for Found {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "fields")
        }
    }
    impl std::error::Error for Found {}
    impl serde::de::Error for Found {
        fn custom<M: std::fmt::Display>(_: M) -> Self {
            Found(&[])
        }
    }
    struct Probe;
    impl<'de> Deserializer<'de> for Probe {
        type Error = Found;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Found> {
            Err(Found::custom("not a struct"))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Found> {
            Err(Found(fields))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
            bytes byte_buf option unit unit_struct newtype_struct seq tuple
            tuple_struct map enum identifier ignored_any
        }
    }
    match T::deserialize(Probe) {
        Err(Found(f)) => f,
        Ok(_) => &[],
    }
}
