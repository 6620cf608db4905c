//! File output that never leaves a half-written file: write to a temporary
//! file beside the target, then rename.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

/// Temporary files being written, removed by [`remove_temporaries`] when
/// the program is interrupted (SIGINT, SIGTERM).
static TEMPORARIES: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

fn track(p: &Path, on: bool) {
    let mut t = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    if on {
        t.push(p.to_path_buf());
    } else {
        t.retain(|q| q != p);
    }
}

/// Removes every temporary file an unfinished [`write_atomic`] left (for a
/// signal handler: the target files are never half-written).
pub fn remove_temporaries() {
    let t = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    for p in t.iter() {
        let _ = std::fs::remove_file(p);
    }
}

/// What an interruption leaves that the user may want (a manifest's
/// finished rows), said by the signal handler.
static INTERRUPT_NOTE: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Sets the sentence the signal handler adds (see [`interrupt_note`]).
pub fn set_interrupt_note(note: String) {
    *INTERRUPT_NOTE.lock().unwrap_or_else(|e| e.into_inner()) = Some(note);
}

/// The sentence set by [`set_interrupt_note`], if any.
pub fn interrupt_note() -> Option<String> {
    INTERRUPT_NOTE
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .clone()
}

/// The extension of `path`, lower case (empty without one).
pub fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Checks, before any work, that `path` can be written: its folder exists
/// and it is not a folder itself. `key` names the option.
pub fn check_output_path(key: &str, path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(Error::invalid(
            key,
            format!("{} is a folder, not a file", path.display()),
        ));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(Error::invalid(
            key,
            format!(
                "{}: the folder {} does not exist",
                path.display(),
                dir.display()
            ),
        ));
    }
    Ok(())
}

/// Checks an output path as [`check_output_path`] does, and that its
/// extension is one of `kinds` (`csv`, `html`): a CSV written to
/// `out.xlsx` would not open in the program its name promises. A target
/// that exists and is not a regular file (`/dev/null`) is accepted.
pub fn check_output_kind(key: &str, path: &Path, kinds: &[&str]) -> Result<()> {
    check_output_path(key, path)?;
    let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
    if !special && !kinds.contains(&extension(path).as_str()) {
        return Err(Error::invalid(
            key,
            format!("{}: write a .{} file", path.display(), kinds.join(" or .")),
        ));
    }
    Ok(())
}

/// Writes `path` atomically with what `fill` writes. A target that exists
/// and is not a regular file (`/dev/null`, a pipe) is written in place.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        if meta.is_dir() {
            return Err(Error::file(path, "is a folder, not a file"));
        }
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::file(path, e))?;
        return fill(&mut f)
            .and_then(|_| f.flush())
            .map_err(|e| Error::file(path, e));
    }
    check_output_path("output", path).map_err(|e| match e {
        Error::Invalid { message, .. } => {
            let prefix = format!("{}: ", path.display());
            Error::file(path, message.strip_prefix(&prefix).unwrap_or(&message))
        }
        other => other,
    })?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| Error::file(path, "not a file name"))?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    track(&tmp, true);
    let result = (|| -> std::io::Result<()> {
        let f = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(f);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        track(&tmp, false);
        return Err(Error::file(path, e));
    }
    track(&tmp, false);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_files_are_written_in_place() {
        write_atomic(Path::new("/dev/null"), |w| w.write_all(b"x")).unwrap();
        let m = std::fs::metadata("/dev/null").unwrap();
        assert!(!m.is_file(), "/dev/null must stay a device");
    }

    #[test]
    fn failed_fill_leaves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let p = dir.join("out.csv");
        let r = write_atomic(&p, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!p.exists());
        assert_eq!(
            std::fs::read_dir(dir).unwrap().count(),
            0,
            "no temporary left behind"
        );
    }
}
