//! Where `bridgebump assess` writes: nothing, a CSV, an HTML page, or a
//! folder of pages with an index (`--output`).

use anyhow::{Result, bail};
use std::path::PathBuf;

/// Where the output goes.
pub(crate) enum Output {
    None,
    Csv(PathBuf),
    Html(PathBuf),
    Dir(PathBuf),
}

pub(crate) fn output_kind(p: &Option<PathBuf>) -> Result<Output> {
    let Some(p) = p else { return Ok(Output::None) };
    let s = p.to_string_lossy();
    if s.ends_with('/') || p.is_dir() {
        let parent = p.parent().filter(|q| !q.as_os_str().is_empty());
        if let Some(q) = parent
            && !q.is_dir()
        {
            bail!("--output: the folder {} does not exist", q.display());
        }
        return Ok(Output::Dir(p.clone()));
    }
    bridgebump::io::check_output_path("output", p)?;
    match bridgebump::io::extension(p).as_str() {
        "csv" => Ok(Output::Csv(p.clone())),
        "html" | "htm" => Ok(Output::Html(p.clone())),
        e => bail!(
            "--output: '{}' ({}): write FILE.csv, FILE.html or a folder DIR/",
            p.display(),
            if e.is_empty() { "no extension" } else { e }
        ),
    }
}
