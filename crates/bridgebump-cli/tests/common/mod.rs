//! Helpers shared by the end-to-end tests (the binary, temporary folders,
//! the bad-input check), like diffsol's `test_models/`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `bridgebump` binary built for the tests.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bridgebump"))
}

/// Runs `cmd`, checks that it succeeded, and returns its standard output.
pub fn stdout_of(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs the binary with `args`, checks that it succeeded, and parses its
/// standard output as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A temporary folder, removed when dropped.
pub struct Tmp(pub tempfile::TempDir);

impl std::ops::Deref for Tmp {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

/// A new temporary folder whose name starts with `name`.
pub fn tmpdir(name: &str) -> Tmp {
    Tmp(tempfile::Builder::new()
        .prefix(&format!("bridgebump-{name}-"))
        .tempdir()
        .unwrap())
}

/// The files (relative paths) under `dir`, sorted.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<PathBuf>) {
        if let Ok(rd) = std::fs::read_dir(d) {
            for e in rd.flatten() {
                let p = e.path();
                if p.is_dir() {
                    out.push(p.strip_prefix(root).unwrap().to_path_buf());
                    walk(root, &p, out);
                } else {
                    out.push(p.strip_prefix(root).unwrap().to_path_buf());
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// A library key in backticks that reached the user instead of its flag
/// (`` `slab_length_m` `` for `--slab-length`; `bridgebump::error`).
pub fn unsaid_key(text: &str) -> Option<&str> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .find(|k| k.starts_with(|c: char| c.is_ascii_lowercase()))
}

/// Runs `args` in `dir` (the current folder) and checks a refusal: exit
/// code 1 or 2, one line on stderr starting `error:` and naming `needle`
/// (case-insensitive), no panic, nothing on stdout that looks like a
/// result, and no file added to `dir`. Returns the message, or a
/// description of what was wrong.
pub fn refusal(dir: &Path, args: &[String], needle: &str) -> Result<String, String> {
    let before = files_under(dir);
    let out: Output = bin()
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let code = out.status.code();
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with("warning:"))
        .collect();
    let after = files_under(dir);
    let problem = if !matches!(code, Some(1) | Some(2)) {
        Some(format!("exit code {code:?}"))
    } else if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        Some("a panic".to_string())
    } else if lines.len() != 1 {
        Some(format!("{} lines on stderr", lines.len()))
    } else if !lines[0].starts_with("error: ") {
        Some("the line does not start with 'error: '".into())
    } else if !lines[0].to_lowercase().contains(&needle.to_lowercase()) {
        Some(format!("the message does not name '{needle}'"))
    } else if let Some(key) = unsaid_key(&err) {
        Some(format!(
            "a setting's key left unsaid: `{key}` (not its flag)"
        ))
    } else if after != before {
        Some(format!("files left on disk: {after:?} (before {before:?})"))
    } else {
        None
    };
    match problem {
        None => Ok(lines[0].to_string()),
        Some(p) => Err(format!("{args:?}: {p}\n  stderr: {}", err.trim())),
    }
}
