//! `bridgebump._core`: the Python package's bridge to the core library
//! (README "Python"). Each function takes the caller's keywords as a dict,
//! reads them into the core's typed settings, runs with the GIL released,
//! and returns the same JSON text (or CSV rows) as the command line; bad
//! input raises `InputError` (a `ValueError`) naming the keyword. The
//! pure-Python package `bridgebump` wraps these in documented functions.

mod convert;
mod names;
mod scenario;

use bridgebump::assess::{Settings, manifest};
use bridgebump::design::{GridSettings, SearchOptions, Task, run_sweep};
use bridgebump::roughness::survey::IriSettings;
use names::{Vocabulary, fields, in_keywords, settings};
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

create_exception!(
    _core,
    InputError,
    PyValueError,
    "A bad input: the message names the keyword (or the file and line) and what would be accepted."
);

/// Runs `work` with the GIL released; its error becomes an `InputError` in
/// the caller's words, a panic (a bug) a `RuntimeError`, never an abort.
fn detached<T: Send>(
    py: Python<'_>,
    vocabulary: Vocabulary,
    work: impl FnOnce() -> Result<T, String> + Send,
) -> PyResult<T> {
    let out = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
    match out {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(message)) => Err(InputError::new_err(in_keywords(
            &message,
            vocabulary,
            &scenario::keys(),
        ))),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(PyRuntimeError::new_err(format!(
                "bridgebump internal error (please report it with the inputs): {what}"
            )))
        }
    }
}

fn text(e: bridgebump::Error) -> String {
    e.to_string()
}

/// The plausibility warnings of `case`, their settings named by keywords.
fn warnings_of(case: &bridgebump::scenario::Case) -> Vec<bridgebump::scenario::Warning> {
    let keys = scenario::keys();
    let mut ws = case.warnings();
    for w in &mut ws {
        w.message = in_keywords(&w.message, Vocabulary::Scenario, &keys);
    }
    ws
}

/// `texts` (warnings of `iri` and `assess`) with their settings named by
/// keywords.
fn flag_words(texts: &mut [String]) {
    let keys = scenario::keys();
    for t in texts {
        *t = in_keywords(t, Vocabulary::Flags, &keys);
    }
}

/// One crossing: (`run --json` text, the time history as named arrays or
/// `None`).
#[pyfunction]
#[pyo3(signature = (scenario, history=true))]
fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyDict>,
    history: bool,
) -> PyResult<(String, Option<Bound<'py, PyDict>>)> {
    let sc = scenario::read(scenario)?;
    let (json, cols) = detached(py, Vocabulary::Scenario, || {
        let case = sc.resolve().map_err(text)?;
        let warnings = warnings_of(&case);
        let drive = case.drive();
        let m = case
            .evaluator(true)
            .and_then(|mut ev| ev.evaluate(&drive))
            .map_err(text)?;
        let json = bridgebump::documents::run(&case, &drive, &m, &warnings).to_string();
        let cols = if history {
            let rec = bridgebump::report::figures::record_run(&case).map_err(text)?;
            Some(bridgebump::documents::history(
                &rec,
                bridgebump::units::System::Si,
            ))
        } else {
            None
        };
        Ok((json, cols))
    })?;
    let hist = match cols {
        Some(cols) => {
            let d = PyDict::new(py);
            for (name, values) in cols {
                d.set_item(name, PyArray1::from_vec(py, values))?;
            }
            Some(d)
        }
        None => None,
    };
    Ok((json, hist))
}

/// The allowable step or slab slope: `allowable --json` text; with a
/// fleet file, `allowable --fleet FILE --percentile P --json`.
#[pyfunction]
#[pyo3(signature = (scenario, fleet=None, percentile=95.0, threads=None))]
fn allowable(
    py: Python<'_>,
    scenario: &Bound<'_, PyDict>,
    fleet: Option<PathBuf>,
    percentile: f64,
    threads: Option<usize>,
) -> PyResult<String> {
    let sc = scenario::read(scenario)?;
    detached(py, Vocabulary::Scenario, move || {
        let case = sc.resolve().map_err(text)?;
        bridgebump::design::allowable::refuse_given_unknown(
            &case,
            sc.step_m.is_some(),
            sc.slab_slope.is_some(),
        )
        .map_err(text)?;
        let warnings = warnings_of(&case);
        let cr = bridgebump::design::Criteria::from_settings(&sc.criteria).map_err(text)?;
        if let Some(file) = fleet {
            let (f, a) = bridgebump::fleet::run::from_file(&file, &case, &cr, percentile, threads)
                .map_err(text)?;
            return Ok(bridgebump::documents::fleet_allowable(
                &case,
                &cr,
                &f,
                &a,
                &file.display().to_string(),
            )
            .to_string());
        }
        let mut ev = case.evaluator(true).map_err(text)?;
        let a = bridgebump::design::allowable(&case, &cr, &mut ev, SearchOptions::default())
            .map_err(text)?;
        Ok(bridgebump::documents::allowable(&case, &cr, &a, &warnings).to_string())
    })
}

/// A sweep: the sweep CSV's text (SI).
#[pyfunction]
#[pyo3(signature = (scenario, grid, allowable=false, simulate_each=false, threads=None))]
fn sweep(
    py: Python<'_>,
    scenario: &Bound<'_, PyDict>,
    grid: &Bound<'_, PyDict>,
    allowable: bool,
    simulate_each: bool,
    threads: Option<usize>,
) -> PyResult<String> {
    let sc = scenario::read(scenario)?;
    let g: GridSettings = settings(&convert::kwargs_json(Some(grid))?, fields::<GridSettings>())
        .map_err(InputError::new_err)?;
    detached(py, Vocabulary::Scenario, move || {
        let base = sc.resolve().map_err(text)?;
        let grid = g.grid(allowable).map_err(text)?;
        let plan = grid.plan(&base).map_err(text)?;
        let task = Task::new(&base, allowable, simulate_each, || {
            bridgebump::design::Criteria::from_settings(&sc.criteria)
        })
        .map_err(text)?;
        let pool = pool(threads)?;
        let mut wr = csv::Writer::from_writer(Vec::new());
        let csv_error = |e: csv::Error| bridgebump::Error::Model(format!("CSV: {e}"));
        wr.write_record(bridgebump::design::sweep::header(allowable))
            .map_err(|e| e.to_string())?;
        run_sweep(
            &plan,
            &task,
            Some(&pool),
            256,
            |p, o| {
                wr.write_record(bridgebump::design::sweep::row(p, o))
                    .map_err(csv_error)
            },
            |_| {},
        )
        .map_err(text)?;
        csv_text(wr)
    })
}

/// A worker pool of `threads` (all cores without; 1 to 1024).
fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, String> {
    bridgebump::parallel::pool(threads).map_err(text)
}

/// The text a CSV writer wrote.
fn csv_text(wr: csv::Writer<Vec<u8>>) -> Result<String, String> {
    let bytes = wr.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// Roughness indices of a profile file: `iri --json` text.
#[pyfunction]
#[pyo3(signature = (path, options))]
fn iri(py: Python<'_>, path: PathBuf, options: &Bound<'_, PyDict>) -> PyResult<String> {
    let s: IriSettings = settings(
        &convert::kwargs_json(Some(options))?,
        fields::<IriSettings>(),
    )
    .map_err(InputError::new_err)?;
    detached(py, Vocabulary::Flags, move || {
        let mut survey = s.survey(&path).map_err(text)?;
        flag_words(&mut survey.warnings);
        Ok(survey.to_json(&path.display().to_string()).to_string())
    })
}

/// The assessment settings from keywords (`params` for `--set`).
fn assess_settings(options: &Bound<'_, PyDict>) -> PyResult<Settings> {
    let given = convert::kwargs_json(Some(options))?;
    let mut valid: Vec<&str> = fields::<Settings>().to_vec();
    valid.retain(|k| *k != "set");
    valid.push("params");
    // `params` is the flag `--set`'s keyword.
    let shape = |m: &serde_json::Map<String, serde_json::Value>| {
        m.iter()
            .map(|(k, v)| {
                (
                    if k == "params" {
                        "set".into()
                    } else {
                        k.clone()
                    },
                    v.clone(),
                )
            })
            .collect()
    };
    names::settings_shaped::<Settings>(&given, &valid, shape).map_err(InputError::new_err)
}

/// An existing bridge end: `assess --json` text.
#[pyfunction]
#[pyo3(signature = (path, joints, options, fleet=None, percentile=95.0, threads=None))]
fn assess(
    py: Python<'_>,
    path: PathBuf,
    joints: Vec<String>,
    options: &Bound<'_, PyDict>,
    fleet: Option<PathBuf>,
    percentile: f64,
    threads: Option<usize>,
) -> PyResult<String> {
    let s = assess_settings(options)?;
    detached(py, Vocabulary::Flags, move || {
        let p = s.plan().map_err(text)?;
        let mut loaded = p.load(&path, &joints).map_err(text)?;
        flag_words(&mut loaded.warnings);
        let results = loaded.assess(&p).map_err(text)?;
        let fleet = match fleet {
            Some(file) => Some(
                loaded
                    .assess_fleet(&p, &file, percentile, threads)
                    .map_err(text)?,
            ),
            None => None,
        };
        let doc = bridgebump::documents::assess_loaded(
            &loaded,
            &p,
            &path.display().to_string(),
            &results,
            fleet.as_deref(),
        )
        .map_err(text)?;
        Ok(doc.to_string())
    })
}

/// Rows of a manifest: (line in the file, cells).
type Rows = Vec<(u64, Vec<String>)>;

/// A manifest file's header, rows and folder, for partitioning.
#[pyfunction]
fn read_manifest(py: Python<'_>, path: PathBuf) -> PyResult<(Vec<String>, Rows, String)> {
    detached(py, Vocabulary::Flags, move || {
        let m = manifest::Manifest::read(&path).map_err(text)?;
        let rows = m.rows.into_iter().map(|r| (r.line, r.cells)).collect();
        Ok((m.header, rows, m.folder.display().to_string()))
    })
}

/// Assesses rows of a manifest (relative files relative to `folder`): the
/// results' header and rows, as `assess --manifest … --output FILE.csv`
/// writes them.
#[pyfunction]
#[pyo3(signature = (header, rows, folder, options, threads=None))]
fn assess_rows(
    py: Python<'_>,
    header: Vec<String>,
    rows: Rows,
    folder: PathBuf,
    options: &Bound<'_, PyDict>,
    threads: Option<usize>,
) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let s = assess_settings(options)?;
    detached(py, Vocabulary::Flags, move || {
        let p = s.plan().map_err(text)?;
        let rows = rows
            .into_iter()
            .map(|(line, cells)| manifest::Row { line, cells })
            .collect();
        let man = manifest::Manifest::from_rows(header, rows, &folder).map_err(text)?;
        let criteria = p.criteria_file.clone().merged(&p.criteria_given);
        let directions = p.options.directions.len();
        let mut out = Vec::new();
        let keys = scenario::keys();
        let threads =
            threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        manifest::run(
            &man,
            &criteria,
            p.default_side,
            (p.left.as_deref(), p.right.as_deref()),
            &p.template,
            &p.options,
            threads,
            |row, outcome| {
                let outcome = outcome.map_err(|e| in_keywords(&e, Vocabulary::Flags, &keys));
                out.extend(man.result_rows(row, &outcome, directions));
                Ok(())
            },
            |_| {},
        )
        .map_err(text)?;
        Ok((man.results_header(), out))
    })
}

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(allowable, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(iri, m)?)?;
    m.add_function(wrap_pyfunction!(assess, m)?)?;
    m.add_function(wrap_pyfunction!(read_manifest, m)?)?;
    m.add_function(wrap_pyfunction!(assess_rows, m)?)?;
    Ok(())
}
