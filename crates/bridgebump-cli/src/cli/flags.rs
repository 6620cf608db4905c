//! The command line's words for the library's settings. The library names
//! a setting by its key in backticks (`` `slab_length_m` ``, `` `set.k3` ``;
//! `bridgebump::error` module docs); every message, warning and note the
//! command prints or writes goes through [`in_flags`], so the user reads
//! the flag that sets the value (`--slab-length`, `--set k3`).

/// The flag that sets the setting `key`: its plain name
/// (`bridgebump::error::plain_name`: the key without its unit) with `-`
/// for `_` (`slab_length_m` → `--slab-length`, `left_track` → `--left`),
/// and `set.k3` → `--set k3`.
pub fn flag(key: &str) -> String {
    if let Some(name) = key.strip_prefix("set.") {
        return format!("--set {name}");
    }
    let plain = bridgebump::error::plain_name(key);
    format!("--{}", plain.replace('_', "-"))
}

/// `text` with every setting's key named by its flag.
pub fn in_flags(text: &str) -> String {
    bridgebump::error::in_words(text, flag)
}

/// Each of `texts` with its keys named by their flags.
pub fn all_in_flags(texts: &mut [String]) {
    for t in texts {
        *t = in_flags(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_of_keys() {
        for (key, f) in [
            ("speed_m_s", "--speed"),
            ("speed_kmh", "--speed-kmh"),
            ("slab_length_m", "--slab-length"),
            ("roadway_stiffness_n_m", "--roadway-stiffness"),
            ("roadway_damping_n_s_m", "--roadway-damping"),
            ("roughness_gd_m3", "--roughness-gd"),
            ("mtvv_limit_m_s2", "--mtvv-limit"),
            ("max_tire_force_n", "--max-tire-force-n"),
            ("tau_s", "--tau"),
            ("left_track", "--left"),
            ("settlement_rate", "--settlement-rate"),
            ("set.k3", "--set k3"),
            ("set", "--set"),
        ] {
            assert_eq!(flag(key), f, "{key}");
        }
        assert_eq!(
            in_flags("`dt_s`: must be > 0; use `dt_s` 0.0005 or `set.k3`=1"),
            "--dt: must be > 0; use --dt 0.0005 or --set k3=1"
        );
    }
}
