//! Streaming result writers: `DIR/<case>.csv`, `DIR/<case>.h5` and the plot `DIR/<case>.png`.
//!
//! Memory stays flat however long the run: CSV rows go through a buffer of whole lines, HDF5
//! rows are appended to a chunked, resizable dataset in blocks of [`H5_BLOCK_ROWS`] rows, and
//! the plot is drawn from a min/max-preserving decimated copy of the plotted columns of at most
//! [`PLOT_MAX_POINTS`] points.
//!
//! File layout (the "Host contract" in docs/contracts.md fixes the column names):
//! - CSV: a header line with the column names separated by commas, then one line per row; values
//!   are printed with the shortest representation that reads back to the same f64 (plain
//!   decimals for 1e-5 ≤ |v| < 1e16, else `1.2345e-7`-style exponents).
//! - HDF5: dataset `results` (f64, rows × columns, chunked [`H5_BLOCK_ROWS`] × columns,
//!   unlimited rows), dataset `columns` (variable-length UTF-8 strings, the names; also stored as
//!   the string attribute `columns` of `results`, comma-separated), scalar string dataset `case`
//!   (the case file text), scalar string attribute `case_name` on the root, and the root's
//!   integer attribute `complete` (1: the run ended normally; 0: it did not) with, on a run that
//!   stopped on an error or a signal, the string attribute `incomplete_reason` (the error).
//!
//! Results that survive ([`Output::create`], [`Output::finish`], [`Output::abandon`]):
//! - While a run is under way its rows go to `DIR/<case>.incomplete.csv` and `.incomplete.h5`
//!   (created new; the files of an earlier unfinished run of that name are renamed aside and
//!   deleted by [`Output::remove_replaced`]). The previous complete `DIR/<case>.csv/.h5/.png`
//!   are not touched.
//! - A run that ends normally renames them to `DIR/<case>.csv/.h5` ([`Output::finish`]): the
//!   previous complete results are first renamed aside to hidden `.<file>.replaced-<pid>`, the
//!   new files renamed into place, then the hidden copies deleted. Two renames, not one rename
//!   over the old file: ext4 (`auto_da_alloc`) forces the write-back of a file renamed over an
//!   existing one, as it does of a file rewritten after a truncate (1.2 s at the end of the
//!   3-hour RM3 benchmark, 2.1 GB of results); a rename onto a free name costs nothing. The
//!   final name is absent only between the two renames (microseconds); the old results are never
//!   deleted before the new ones stand. Deleting them costs ≈ 0.3 s per 2 GB, after the run.
//! - A run that stops on an error or a signal ([`Output::abandon`], and the drop of an
//!   unfinished output) writes every row it was given, marks the HDF5 file `complete = 0` with
//!   `incomplete_reason`, and leaves both files under their `.incomplete` names.
//! - A killed run (SIGKILL, a crash) leaves the `.incomplete` files as the last
//!   [`Output::flush_to_disk`] wrote them: the CSV ends with a whole line and the HDF5 file opens
//!   (`complete = 0`, no `incomplete_reason`). The writer thread flushes at least every
//!   [`crate::output_thread::FLUSH_INTERVAL`] (module docs there: the bound on the rows lost).
//!   One exception: a kill that lands inside one of the CSV's write calls (up to 64 KiB of
//!   whole lines each) can cut its last line at a 4096-byte page boundary of the file (Linux
//!   stops a write between pages on a fatal signal): 1 in 40 kills of a run whose writer is
//!   saturated (a row every step), an estimated 1e-4 with the kill harness's sparse rows; a reader
//!   drops a last line without its newline. None of ~100 kills left an HDF5 file that would
//!   not open (host/tests/output_survival.rs, the ignored stress test).
//! - One run at a time per folder and case name: the lock `DIR/.<case>.lock`
//!   ([`crate::output_lock`]) is taken before any file is touched.
//!
//! No fsync: the files survive the process, not a power cut (that would cost a full write-back
//! at the end of every run).

use crate::output_lock::OutputLock;
use crate::plot;
use hdf5::types::VarLenUnicode;
use ndarray::ArrayView2;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Rows per HDF5 append (and chunk height): small enough that a short run's rows are mostly
/// written while it integrates, not after its last step.
pub const H5_BLOCK_ROWS: usize = 1024;
/// Upper bound on the number of points per plotted line.
pub const PLOT_MAX_POINTS: usize = 20_000;
/// Rows per append (and chunk height) of the field datasets ([`Field`]).
pub const FIELD_BLOCK_ROWS: usize = 64;
/// CSV bytes buffered before they are written (always whole lines).
const CSV_BUFFER: usize = 1 << 16;
/// `incomplete_reason` of an output dropped without [`Output::finish`] or [`Output::abandon`].
pub const DROPPED_REASON: &str = "the run stopped before its end";

/// A field written to the HDF5 file only: a dataset `path` of `width` values per sampled row
/// (e.g. `lines/line1/node_positions`, 3 per node). The rows passed to [`Output::write_row`]
/// carry the field values after the columns; every `every`-th row is stored, with its time in
/// the dataset `<group>/time` of the first field's group.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Dataset path in the HDF5 file (groups created as needed).
    pub path: String,
    /// Values per row.
    pub width: usize,
}

/// The field datasets of an [`Output`] and their pending rows.
struct Fields {
    specs: Vec<Field>,
    datasets: Vec<hdf5::Dataset>,
    time: hdf5::Dataset,
    every: usize,
    blocks: Vec<Vec<f64>>,
    times: Vec<f64>,
    rows: usize,
    seen: usize,
}

/// What [`Output::finish`] or [`Output::abandon`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSummary {
    /// Number of data rows written.
    pub rows: usize,
    /// `DIR/<case>.csv` (`DIR/<case>.incomplete.csv` when not `complete`).
    pub csv: PathBuf,
    /// `DIR/<case>.h5` (`DIR/<case>.incomplete.h5` when not `complete`).
    pub h5: PathBuf,
    /// `DIR/<case>.png`, when plot columns were given (never when not `complete`).
    pub png: Option<PathBuf>,
    /// Previous results that could not be deleted ([`Output::remove_replaced`]).
    pub warnings: Vec<String>,
    /// true: the run ended normally and the files stand under their final names.
    pub complete: bool,
}

impl OutputSummary {
    /// All files written, in the order csv, h5, png.
    pub fn files(&self) -> Vec<&Path> {
        let mut v = vec![self.csv.as_path(), self.h5.as_path()];
        if let Some(p) = &self.png {
            v.push(p);
        }
        v
    }
}

/// A result file: where it is written and where it goes once complete.
#[derive(Clone, Debug)]
struct Target {
    /// `DIR/<case>.incomplete.<ext>`.
    part: PathBuf,
    /// `DIR/<case>.<ext>`.
    done: PathBuf,
}

/// Streaming writer of one run's results.
pub struct Output {
    columns: Vec<String>,
    case_name: String,
    csv_path: Target,
    h5_path: Target,
    png_path: PathBuf,
    csv: File,
    /// Whole CSV lines not yet written to `csv`.
    csv_buf: Vec<u8>,
    h5: hdf5::File,
    results: hdf5::Dataset,
    /// Rows not yet appended to `results`, row-major.
    block: Vec<f64>,
    /// Rows already in `results`.
    h5_rows: usize,
    rows: usize,
    plot_columns: Vec<usize>,
    decimator: Decimator,
    finished: bool,
    /// Messages of [`Output::remove_replaced`], reported by [`Output::finish`].
    leftovers: Vec<String>,
    /// Hidden copies of the results this output replaces, to delete ([`Output::remove_replaced`]).
    replaced: Vec<PathBuf>,
    /// HDF5-only fields ([`Output::with_fields`]).
    fields: Option<Fields>,
    /// Held until the files are complete or abandoned (dropped last).
    _lock: OutputLock,
}

fn h5err<'a>(path: &'a Path, what: &str) -> impl Fn(hdf5::Error) -> String + 'a {
    let what = what.to_string();
    move |e| format!("{}: {what}: {e}", path.display())
}

fn vlu(s: &str) -> Result<VarLenUnicode, String> {
    VarLenUnicode::from_str(s).map_err(|e| format!("cannot store text in HDF5 ({e})"))
}

/// Rejects an empty column list, column names the CSV or HDF5 cannot hold and plot columns
/// that are not data columns (as [`Output::create`] documents).
fn check_columns(columns: &[String], plot_columns: &[usize]) -> Result<(), String> {
    if columns.is_empty() {
        return Err("output: no columns".into());
    }
    for c in columns {
        if c.contains([',', '\n', '\r', '"', '\0']) {
            return Err(format!(
                "output: column name {c:?} contains a comma, quote, NUL or line break"
            ));
        }
    }
    for &k in plot_columns {
        if k == 0 || k >= columns.len() {
            return Err(format!(
                "output: plot column {k} is not a data column (1..{})",
                columns.len() - 1
            ));
        }
    }
    Ok(())
}

/// `dir/.<name>.replaced-<pid>`: where `path` goes while its replacement is put in place.
fn aside_path(path: &Path) -> PathBuf {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!(".{name}.replaced-{}", std::process::id()))
}

/// Renames an existing `path` to [`aside_path`], returning the new name (None: no such file).
fn set_aside(path: &Path) -> Result<Option<PathBuf>, String> {
    if std::fs::symlink_metadata(path).is_err() {
        return Ok(None);
    }
    let hidden = aside_path(path);
    std::fs::rename(path, &hidden).map_err(|e| {
        format!(
            "{}: cannot replace the previous result: {e}",
            path.display()
        )
    })?;
    Ok(Some(hidden))
}

/// Creates the HDF5 file: the empty, chunked `results` dataset (n columns) with its `columns`
/// attribute, the `columns` and `case` datasets, the `case_name` and `complete` (= 0)
/// attributes, flushed so that the file opens whatever happens next.
fn create_h5(
    h5_path: &Path,
    columns: &[String],
    case_text: &str,
    case_name: &str,
) -> Result<(hdf5::File, hdf5::Dataset), String> {
    // no object timestamps (HDF5 2.x stores them in the root group's header by default): the
    // same run writes the same bytes, whenever it runs and however often it is resumed
    let h5 = hdf5::File::with_options()
        .with_fcpl(|p| p.obj_track_times(false))
        .create_excl(h5_path)
        .map_err(h5err(h5_path, "cannot create"))?;
    let n = columns.len();
    let results = h5
        .new_dataset::<f64>()
        .chunk((H5_BLOCK_ROWS, n))
        // no chunk cache: every block is one whole chunk, written to the file when it is
        // full (on the writer thread, during the run) instead of held back in the cache and
        // written at close, after the last step
        .chunk_cache(0, 0, 1.0)
        .shape((0.., n))
        .create("results")
        .map_err(h5err(h5_path, "creating dataset `results`"))?;
    let names: Vec<VarLenUnicode> = columns.iter().map(|c| vlu(c)).collect::<Result<_, _>>()?;
    h5.new_dataset_builder()
        .with_data(&names)
        .create("columns")
        .map_err(h5err(h5_path, "writing dataset `columns`"))?;
    let attr = results
        .new_attr::<VarLenUnicode>()
        .shape(())
        .create("columns")
        .map_err(h5err(h5_path, "attribute `columns`"))?;
    attr.write_scalar(&vlu(&columns.join(","))?)
        .map_err(h5err(h5_path, "attribute `columns`"))?;
    let case = h5
        .new_dataset::<VarLenUnicode>()
        .shape(())
        .create("case")
        .map_err(h5err(h5_path, "dataset `case`"))?;
    case.write_scalar(&vlu(case_text)?)
        .map_err(h5err(h5_path, "dataset `case`"))?;
    let attr = h5
        .new_attr::<VarLenUnicode>()
        .shape(())
        .create("case_name")
        .map_err(h5err(h5_path, "attribute `case_name`"))?;
    attr.write_scalar(&vlu(case_name)?)
        .map_err(h5err(h5_path, "attribute `case_name`"))?;
    let attr = h5
        .new_attr::<i32>()
        .shape(())
        .create("complete")
        .map_err(h5err(h5_path, "attribute `complete`"))?;
    attr.write_scalar(&0)
        .map_err(h5err(h5_path, "attribute `complete`"))?;
    h5.flush().map_err(h5err(h5_path, "flushing"))?;
    Ok((h5, results))
}

/// Creates the `.incomplete` CSV (a new file) with its header line.
fn create_csv(path: &Path, columns: &[String]) -> Result<File, String> {
    let mut f = File::options()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
    f.write_all(format!("{}\n", columns.join(",")).as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(f)
}

/// Undoes a failed [`Output::create`]: removes what it created, renames back what it set aside.
fn undo_create(created: &[&Path], aside: &[(PathBuf, PathBuf)]) {
    for p in created {
        let _ = std::fs::remove_file(p);
    }
    for (hidden, original) in aside {
        let _ = std::fs::rename(hidden, original);
    }
}

impl Output {
    /// Creates `dir` if missing, takes the lock `dir/.<case_name>.lock` and creates
    /// `dir/<case_name>.incomplete.csv` and `.incomplete.h5` (module docs), writing the CSV
    /// header, the HDF5 `columns` and `case` datasets. `plot_columns` are indices into `columns`
    /// (never 0, the time) drawn in `dir/<case_name>.png` by [`Output::finish`]; empty = no
    /// plot. Column 0 is the time. On an error nothing is left: no lock, no new file, and the
    /// previous results as they were.
    pub fn create(
        dir: &Path,
        case_name: &str,
        columns: Vec<String>,
        case_text: &str,
        plot_columns: Vec<usize>,
    ) -> Result<Output, String> {
        check_columns(&columns, &plot_columns)?;
        let lock = Self::lock(dir, case_name)?;
        Self::create_locked(lock, dir, case_name, columns, case_text, plot_columns)
    }

    /// Creates `dir` if missing and takes the lock of `dir/<case_name>.*` (the first part of
    /// [`Output::create`], for a caller that opens the files on another thread).
    pub fn lock(dir: &Path, case_name: &str) -> Result<OutputLock, String> {
        if case_name.is_empty() || case_name.contains(['/', '\0']) {
            return Err(format!(
                "output: the case name {case_name:?} cannot name a file (empty, or a slash or NUL)"
            ));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the output folder: {e}", dir.display()))?;
        OutputLock::acquire(dir, case_name)
    }

    /// [`Output::create`] once `lock` ([`Output::lock`]) is held.
    pub fn create_locked(
        lock: OutputLock,
        dir: &Path,
        case_name: &str,
        columns: Vec<String>,
        case_text: &str,
        plot_columns: Vec<usize>,
    ) -> Result<Output, String> {
        check_columns(&columns, &plot_columns)?;
        let target = |ext: &str| Target {
            part: dir.join(format!("{case_name}.incomplete.{ext}")),
            done: dir.join(format!("{case_name}.{ext}")),
        };
        let (csv_path, h5_path) = (target("csv"), target("h5"));
        let png_path = dir.join(format!("{case_name}.png"));
        // an earlier unfinished run's files: aside now, deleted while this run integrates
        let mut aside = Vec::new();
        for p in [&csv_path.part, &h5_path.part] {
            match set_aside(p) {
                Ok(Some(h)) => aside.push((h, p.clone())),
                Ok(None) => {}
                Err(e) => {
                    undo_create(&[], &aside);
                    return Err(e);
                }
            }
        }
        let csv = match create_csv(&csv_path.part, &columns) {
            Ok(f) => f,
            Err(e) => {
                undo_create(&[], &aside);
                return Err(e);
            }
        };
        let (h5, results) = match create_h5(&h5_path.part, &columns, case_text, case_name) {
            Ok(h) => h,
            Err(e) => {
                undo_create(&[&csv_path.part, &h5_path.part], &aside);
                return Err(e);
            }
        };
        let n = columns.len();
        let decimator = Decimator::new(plot_columns.len(), PLOT_MAX_POINTS / 2);
        Ok(Output {
            columns,
            case_name: case_name.to_string(),
            csv_path,
            h5_path,
            png_path,
            csv,
            csv_buf: Vec::with_capacity(CSV_BUFFER + 4096),
            h5,
            results,
            block: Vec::with_capacity(H5_BLOCK_ROWS * n),
            h5_rows: 0,
            rows: 0,
            plot_columns,
            decimator,
            finished: false,
            leftovers: Vec::new(),
            replaced: aside.into_iter().map(|(h, _)| h).collect(),
            fields: None,
            _lock: lock,
        })
    }

    /// Adds HDF5-only fields ([`Field`]), stored every `every`-th row: rows then carry
    /// Σ width values after the columns.
    pub fn with_fields(mut self, fields: Vec<Field>, every: usize) -> Result<Output, String> {
        if fields.is_empty() {
            return Ok(self);
        }
        let group = fields[0]
            .path
            .rsplit_once('/')
            .map(|(g, _)| g.rsplit_once('/').map(|(gg, _)| gg).unwrap_or(g))
            .unwrap_or("");
        let time_path = if group.is_empty() {
            "field_time".to_string()
        } else {
            format!("{group}/time")
        };
        let h5_path = self.h5_path.part.clone();
        let mut datasets = Vec::with_capacity(fields.len());
        for f in &fields {
            let ds = self
                .h5
                .new_dataset::<f64>()
                .chunk((FIELD_BLOCK_ROWS, f.width.max(1)))
                // no chunk cache, as for `results`: each block is one whole chunk, written when
                // full (with the default 1 MiB cache per dataset the peak memory of a moored run
                // grew by the caches filling: 20.3 → 24.5 MB from 100 s to 4000 s of OC4)
                .chunk_cache(0, 0, 1.0)
                .shape((0.., f.width))
                .create(f.path.as_str())
                .map_err(h5err(&h5_path, &format!("creating dataset `{}`", f.path)))?;
            datasets.push(ds);
        }
        let time = self
            .h5
            .new_dataset::<f64>()
            .chunk(FIELD_BLOCK_ROWS)
            .chunk_cache(0, 0, 1.0)
            .shape(0..)
            .create(time_path.as_str())
            .map_err(h5err(&h5_path, &format!("creating dataset `{time_path}`")))?;
        self.h5.flush().map_err(h5err(&h5_path, "flushing"))?;
        let blocks = fields
            .iter()
            .map(|f| Vec::with_capacity(FIELD_BLOCK_ROWS * f.width))
            .collect();
        self.fields = Some(Fields {
            specs: fields,
            datasets,
            time,
            every: every.max(1),
            blocks,
            times: Vec::new(),
            rows: 0,
            seen: 0,
        });
        Ok(self)
    }

    /// Values per row: the columns and the fields.
    pub fn row_width(&self) -> usize {
        self.columns.len()
            + self
                .fields
                .as_ref()
                .map(|f| f.specs.iter().map(|s| s.width).sum())
                .unwrap_or(0)
    }

    /// Appends the pending field rows; `consume` = false keeps them pending (a periodic
    /// flush: the next append rewrites them with the rows that follow, so that a block stays
    /// one whole chunk).
    fn flush_fields(&mut self, consume: bool) -> Result<(), String> {
        let Some(f) = self.fields.as_mut() else {
            return Ok(());
        };
        let k = f.times.len();
        if k == 0 {
            return Ok(());
        }
        let path = &self.h5_path.part;
        let (r0, r1) = (f.rows, f.rows + k);
        for ((spec, ds), block) in f.specs.iter().zip(&f.datasets).zip(f.blocks.iter_mut()) {
            ds.resize((r1, spec.width))
                .map_err(h5err(path, &format!("resizing `{}`", spec.path)))?;
            let view = ArrayView2::from_shape((k, spec.width), block).expect("block is k×width");
            ds.write_slice(view, (r0..r1, ..))
                .map_err(h5err(path, &format!("writing `{}`", spec.path)))?;
            if consume {
                block.clear();
            }
        }
        f.time
            .resize(r1)
            .map_err(h5err(path, "resizing the field times"))?;
        f.time
            .write_slice(&f.times, r0..r1)
            .map_err(h5err(path, "writing the field times"))?;
        if consume {
            f.times.clear();
            f.rows = r1;
        }
        Ok(())
    }

    /// Deletes the previous results this output replaces (module docs); a file that cannot be
    /// deleted stays as the hidden `.<file>.replaced-<pid>` and is named in
    /// [`OutputSummary::warnings`].
    pub fn remove_replaced(&mut self) {
        for p in std::mem::take(&mut self.replaced) {
            if let Err(e) = std::fs::remove_file(&p) {
                self.leftovers.push(format!(
                    "{}: could not delete the previous result: {e}",
                    p.display()
                ));
            }
        }
    }

    /// The number of columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The files being written: `DIR/<case>.incomplete.csv` and `.incomplete.h5`.
    pub fn partial_files(&self) -> [&Path; 2] {
        [&self.csv_path.part, &self.h5_path.part]
    }

    /// Appends one row (`row.len()` must equal the number of columns; `row[0]` is the time).
    /// Allocation-free except when an HDF5 block is flushed.
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), String> {
        if row.len() != self.row_width() {
            return Err(format!(
                "output: row has {} values for {} columns and fields",
                row.len(),
                self.row_width()
            ));
        }
        let (row, extra) = row.split_at(self.columns.len());
        if let Some(f) = self.fields.as_mut() {
            if f.seen % f.every == 0 {
                let mut at = 0;
                for (spec, block) in f.specs.iter().zip(f.blocks.iter_mut()) {
                    block.extend_from_slice(&extra[at..at + spec.width]);
                    at += spec.width;
                }
                f.times.push(row[0]);
            }
            f.seen += 1;
            if f.times.len() >= FIELD_BLOCK_ROWS {
                self.flush_fields(true)?;
            }
        }
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                self.csv_buf.push(b',');
            }
            // writing to a Vec cannot fail
            let _ = write_value(&mut self.csv_buf, *v);
        }
        self.csv_buf.push(b'\n');
        if self.csv_buf.len() >= CSV_BUFFER {
            self.write_csv()?;
        }
        self.block.extend_from_slice(row);
        if self.block.len() >= H5_BLOCK_ROWS * self.columns.len() {
            self.flush_h5(true)?;
        }
        if !self.plot_columns.is_empty() {
            let cols = &self.plot_columns;
            self.decimator.push(row[0], cols.iter().map(|&c| row[c]));
        }
        self.rows += 1;
        Ok(())
    }

    /// Writes the buffered CSV lines (whole lines, one write).
    fn write_csv(&mut self) -> Result<(), String> {
        if self.csv_buf.is_empty() {
            return Ok(());
        }
        let r = self.csv.write_all(&self.csv_buf);
        self.csv_buf.clear();
        r.map_err(|e| format!("{}: {e}", self.csv_path.part.display()))
    }

    /// Appends the pending rows to `results`; `consume` = false keeps them pending (as the
    /// field rows of `flush_fields`).
    fn flush_h5(&mut self, consume: bool) -> Result<(), String> {
        let n = self.columns.len();
        let k = self.block.len() / n;
        if k == 0 {
            return Ok(());
        }
        let path = &self.h5_path.part;
        let (r0, r1) = (self.h5_rows, self.h5_rows + k);
        self.results
            .resize((r1, n))
            .map_err(h5err(path, "resizing `results`"))?;
        let view = ArrayView2::from_shape((k, n), &self.block).expect("block is k×n");
        self.results
            .write_slice(view, (r0..r1, ..))
            .map_err(h5err(path, "writing `results`"))?;
        if consume {
            self.h5_rows = r1;
            self.block.clear();
        }
        Ok(())
    }

    /// Puts every row given so far on disk: the CSV's whole lines, the HDF5 rows and fields,
    /// and the HDF5 metadata (`H5Fflush`), so that a process killed after it leaves both files
    /// readable with these rows (module docs).
    pub fn flush_to_disk(&mut self) -> Result<(), String> {
        self.write_csv()?;
        self.flush_h5(false)?;
        self.flush_fields(false)?;
        self.h5
            .flush()
            .map_err(h5err(&self.h5_path.part, "flushing"))
    }

    /// Writes the root attribute `complete` (1 or 0) and, with a reason, `incomplete_reason`.
    fn mark(&self, complete: bool, reason: Option<&str>) -> Result<(), String> {
        let path = &self.h5_path.part;
        self.h5
            .attr("complete")
            .and_then(|a| a.write_scalar(&i32::from(complete)))
            .map_err(h5err(path, "attribute `complete`"))?;
        if let Some(reason) = reason {
            let text = vlu(&reason.replace('\0', " "))?;
            let exists = self
                .h5
                .attr_names()
                .is_ok_and(|v| v.iter().any(|n| n == "incomplete_reason"));
            let attr = if exists {
                self.h5.attr("incomplete_reason")
            } else {
                self.h5
                    .new_attr::<VarLenUnicode>()
                    .shape(())
                    .create("incomplete_reason")
            }
            .map_err(h5err(path, "attribute `incomplete_reason`"))?;
            attr.write_scalar(&text)
                .map_err(h5err(path, "attribute `incomplete_reason`"))?;
        }
        Ok(())
    }

    /// Completes the files: writes every row, marks the HDF5 file `complete = 1`, renames both
    /// to `DIR/<case>.csv/.h5` in place of the previous results (module docs) and, with plot
    /// columns, writes the PNG of them against time (title = the case name).
    pub fn finish(mut self) -> Result<OutputSummary, String> {
        self.finished = true;
        self.remove_replaced();
        // one H5Fflush, after the mark (not flush_to_disk's as well)
        let done = self
            .write_csv()
            .and_then(|_| self.flush_h5(false))
            .and_then(|_| self.flush_fields(false))
            .and_then(|_| self.mark(true, None))
            .and_then(|_| {
                let path = &self.h5_path.part;
                self.h5.flush().map_err(h5err(path, "flushing"))
            })
            .and_then(|_| self.commit());
        if let Err(e) = done {
            // the files stay `.incomplete`, with this error as the reason
            let _ = self.end_incomplete(&e);
            return Err(e);
        }
        self.remove_replaced();
        // the plot last (`hydrofmu run` draws its plot itself, on the integrator's thread, while
        // this completes the files: it creates this output without plot columns)
        let png = if self.plot_columns.is_empty() || self.rows == 0 {
            None
        } else {
            let (t, vals) = self.decimator.points();
            let series: Vec<(String, Vec<f64>)> = self
                .plot_columns
                .iter()
                .zip(vals)
                .map(|(&c, v)| (self.columns[c].clone(), v))
                .collect();
            plot::plot_png(
                &self.png_path,
                &self.case_name,
                &format!("{} (s)", self.columns[0]),
                &t,
                &series,
            )?;
            Some(self.png_path.clone())
        };
        Ok(OutputSummary {
            rows: self.rows,
            csv: self.csv_path.done.clone(),
            h5: self.h5_path.done.clone(),
            png,
            warnings: std::mem::take(&mut self.leftovers),
            complete: true,
        })
    }

    /// Renames the complete files into place: the previous results (and the previous PNG, which
    /// the new one replaces) aside first, then the new files onto the free names. On an error
    /// the previous results are renamed back.
    fn commit(&mut self) -> Result<(), String> {
        let mut aside = Vec::new();
        let mut moved: Vec<&Target> = Vec::new();
        let mut r = Ok(());
        for t in [&self.csv_path, &self.h5_path] {
            r = set_aside(&t.done).and_then(|h| {
                aside.extend(h.map(|h| (h, t.done.clone())));
                std::fs::rename(&t.part, &t.done).map_err(|e| {
                    format!(
                        "cannot move {} to {}: {e}",
                        t.part.display(),
                        t.done.display()
                    )
                })
            });
            if r.is_err() {
                break;
            }
            moved.push(t);
        }
        if r.is_ok() {
            r = set_aside(&self.png_path).map(|h| aside.extend(h.map(|h| (h, PathBuf::new()))));
        }
        if let Err(e) = r {
            for t in moved {
                let _ = std::fs::rename(&t.done, &t.part);
            }
            for (hidden, original) in &aside {
                if !original.as_os_str().is_empty() {
                    let _ = std::fs::rename(hidden, original);
                }
            }
            return Err(e);
        }
        self.replaced.extend(aside.into_iter().map(|(h, _)| h));
        Ok(())
    }

    /// Ends a run that stopped early (`reason`: the error or signal): writes every row given so
    /// far, marks the HDF5 file `complete = 0` with `incomplete_reason = reason` and leaves both
    /// files as `DIR/<case>.incomplete.csv/.h5`. The previous results stay as they were.
    pub fn abandon(mut self, reason: &str) -> Result<OutputSummary, String> {
        self.finished = true;
        self.remove_replaced();
        self.end_incomplete(reason)?;
        Ok(OutputSummary {
            rows: self.rows,
            csv: self.csv_path.part.clone(),
            h5: self.h5_path.part.clone(),
            png: None,
            warnings: std::mem::take(&mut self.leftovers),
            complete: false,
        })
    }

    fn end_incomplete(&mut self, reason: &str) -> Result<(), String> {
        let r = self
            .write_csv()
            .and_then(|_| self.flush_h5(false))
            .and_then(|_| self.flush_fields(false));
        self.mark(false, Some(reason))?;
        self.h5
            .flush()
            .map_err(h5err(&self.h5_path.part, "flushing"))?;
        r
    }
}

impl Drop for Output {
    /// An output dropped without [`Output::finish`] or [`Output::abandon`] ends as
    /// [`Output::abandon`] with [`DROPPED_REASON`]: every row written so far stays in both files.
    fn drop(&mut self) {
        if !self.finished {
            let _ = self.end_incomplete(DROPPED_REASON);
            self.remove_replaced();
        }
    }
}

/// Writes `v` as the shortest text that parses back to the same f64 (Ryū's text: plain decimals
/// for 1e-5 ≤ |v| < 1e16, exponent notation otherwise, e.g. `0.25`, `1.0`, `1e-7`, `6.02e23`;
/// "NaN", "inf", "-inf" as Rust prints them, which numpy and pandas read).
///
/// The digits come from Żmij (the `zmij` crate), which finds the same shortest, correctly
/// rounded digits as Ryū in about half the time; its text differs from Ryū's only in a positive
/// exponent's sign (`6.02e+23`), dropped here, so the files are byte for byte those Ryū wrote
/// (`test_output_write_value_is_ryus_text`).
pub fn write_value<W: Write>(w: &mut W, v: f64) -> std::io::Result<()> {
    if v == 0.0 {
        // the commonest value of a result row (locked dofs, still water): Ryū's text at once
        return w.write_all(if v.is_sign_negative() {
            b"-0.0"
        } else {
            b"0.0"
        });
    }
    if v.is_finite() {
        let mut b = zmij::Buffer::new();
        let s = b.format_finite(v).as_bytes();
        // a positive exponent, |v| ≥ 1e16: "…e+NN" → "…eNN"; the '+' is within the last 5 bytes
        if v.abs() >= 1e16 {
            let tail = s.len().saturating_sub(5);
            if let Some(p) = s[tail..].iter().position(|&c| c == b'+') {
                w.write_all(&s[..tail + p])?;
                return w.write_all(&s[tail + p + 1..]);
            }
        }
        w.write_all(s)
    } else {
        write!(w, "{v}")
    }
}

/// Streaming min/max-preserving decimation of several series sharing one time axis, in bounded
/// memory: the stream is cut into buckets of `stride` rows; each bucket keeps its first and last
/// time and, per series, its minimum and maximum and which came first. When `max_buckets` buckets
/// are full, neighbours are merged pairwise and `stride` doubles. Each bucket gives two points
/// (one if it holds a single row), so a line has at most 2·`max_buckets` points and every extreme
/// of the full record is on it. Storage is allocated once, in [`Decimator::new`].
#[derive(Clone, Debug)]
pub struct Decimator {
    n: usize,
    max_buckets: usize,
    stride: usize,
    /// Closed buckets: (t_first, t_last, rows).
    spans: Vec<(f64, f64, usize)>,
    /// Closed buckets' per-series min, max and "min came first", `n` entries per bucket.
    min: Vec<f64>,
    max: Vec<f64>,
    min_first: Vec<bool>,
    /// The bucket being filled (rows = 0: none).
    open_span: (f64, f64, usize),
    open_min: Vec<f64>,
    open_max: Vec<f64>,
    open_min_first: Vec<bool>,
}

/// Merges bucket b (later) into bucket a for one series: returns (min, max, min_first).
fn merge_one(a: (f64, f64, bool), b: (f64, f64, bool)) -> (f64, f64, bool) {
    let min_from_b = b.0 < a.0 || a.0.is_nan();
    let max_from_b = b.1 > a.1 || a.1.is_nan();
    let min_first = match (min_from_b, max_from_b) {
        (false, false) => a.2,
        (true, true) => b.2,
        (false, true) => true,
        (true, false) => false,
    };
    (
        if min_from_b { b.0 } else { a.0 },
        if max_from_b { b.1 } else { a.1 },
        min_first,
    )
}

impl Decimator {
    /// For `n_series` series, keeping at most `max_buckets` buckets (at least 2).
    pub fn new(n_series: usize, max_buckets: usize) -> Self {
        let max_buckets = max_buckets.max(2);
        let n = n_series;
        Decimator {
            n,
            max_buckets,
            stride: 1,
            spans: Vec::with_capacity(max_buckets),
            min: Vec::with_capacity(max_buckets * n),
            max: Vec::with_capacity(max_buckets * n),
            min_first: Vec::with_capacity(max_buckets * n),
            open_span: (0.0, 0.0, 0),
            open_min: vec![0.0; n],
            open_max: vec![0.0; n],
            open_min_first: vec![true; n],
        }
    }

    /// Adds one row: time `t` and one value per series. Allocation-free.
    pub fn push(&mut self, t: f64, vals: impl Iterator<Item = f64>) {
        if self.open_span.2 == 0 {
            self.open_span = (t, t, 1);
            for (k, v) in vals.take(self.n).enumerate() {
                self.open_min[k] = v;
                self.open_max[k] = v;
                self.open_min_first[k] = true;
            }
        } else {
            self.open_span.1 = t;
            self.open_span.2 += 1;
            for (k, v) in vals.take(self.n).enumerate() {
                let m = merge_one(
                    (self.open_min[k], self.open_max[k], self.open_min_first[k]),
                    (v, v, true),
                );
                (self.open_min[k], self.open_max[k], self.open_min_first[k]) = m;
            }
        }
        if self.open_span.2 >= self.stride {
            self.spans.push(self.open_span);
            self.min.extend_from_slice(&self.open_min);
            self.max.extend_from_slice(&self.open_max);
            self.min_first.extend_from_slice(&self.open_min_first);
            self.open_span.2 = 0;
            if self.spans.len() >= self.max_buckets {
                self.halve();
            }
        }
    }

    /// Merges closed buckets pairwise, in place; doubles the stride.
    fn halve(&mut self) {
        let (nb, n) = (self.spans.len(), self.n);
        let mut w = 0;
        let mut r = 0;
        while r < nb {
            let mut span = self.spans[r];
            for k in 0..n {
                let mut m = (
                    self.min[r * n + k],
                    self.max[r * n + k],
                    self.min_first[r * n + k],
                );
                if r + 1 < nb {
                    let b = (
                        self.min[(r + 1) * n + k],
                        self.max[(r + 1) * n + k],
                        self.min_first[(r + 1) * n + k],
                    );
                    m = merge_one(m, b);
                }
                (
                    self.min[w * n + k],
                    self.max[w * n + k],
                    self.min_first[w * n + k],
                ) = m;
            }
            if r + 1 < nb {
                let b = self.spans[r + 1];
                span = (span.0, b.1, span.2 + b.2);
            }
            self.spans[w] = span;
            w += 1;
            r += 2;
        }
        self.spans.truncate(w);
        self.min.truncate(w * n);
        self.max.truncate(w * n);
        self.min_first.truncate(w * n);
        self.stride *= 2;
    }

    /// Rows per bucket now.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// The decimated line: times and, per series, values (same length).
    pub fn points(&self) -> (Vec<f64>, Vec<Vec<f64>>) {
        let n = self.n;
        let mut t = Vec::new();
        let mut v: Vec<Vec<f64>> = vec![Vec::new(); n];
        let closed = self.spans.iter().enumerate().map(|(b, s)| {
            (
                *s,
                &self.min[b * n..(b + 1) * n],
                &self.max[b * n..(b + 1) * n],
                &self.min_first[b * n..(b + 1) * n],
            )
        });
        let open = (self.open_span.2 > 0).then(|| {
            (
                self.open_span,
                &self.open_min[..],
                &self.open_max[..],
                &self.open_min_first[..],
            )
        });
        for (span, min, max, min_first) in closed.chain(open) {
            if span.2 == 1 {
                t.push(span.0);
                for k in 0..n {
                    v[k].push(min[k]);
                }
            } else {
                t.push(span.0);
                t.push(span.1);
                for k in 0..n {
                    let (a, b) = if min_first[k] {
                        (min[k], max[k])
                    } else {
                        (max[k], min[k])
                    };
                    v[k].push(a);
                    v[k].push(b);
                }
            }
        }
        (t, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hydrofmu-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn test_output_csv_and_h5_round_trip() {
        let dir = tmp("roundtrip").join("nested"); // created on demand
        let cols: Vec<String> = ["time", "b.x", "b.z"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut out = Output::create(
            &dir,
            "case1",
            cols.clone(),
            "[simulation]\nduration = 1\n",
            vec![2],
        )
        .unwrap();
        for i in 0..10 {
            let t = i as f64 * 0.1;
            out.write_row(&[t, 1e-7 * i as f64, (t * 3.0).sin() * 1e20])
                .unwrap();
        }
        assert!(out
            .write_row(&[1.0, 2.0])
            .unwrap_err()
            .contains("2 values for 3 columns"));
        let s = out.finish().unwrap();
        assert_eq!(s.rows, 10);
        assert_eq!(s.png.as_deref(), Some(dir.join("case1.png").as_path()));
        assert!(dir.join("case1.png").metadata().unwrap().len() > 1000);

        let text = std::fs::read_to_string(&s.csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,b.x,b.z");
        assert_eq!(lines.len(), 11);
        for (i, line) in lines[1..].iter().enumerate() {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let t = i as f64 * 0.1;
            assert_eq!(
                v,
                vec![t, 1e-7 * i as f64, (t * 3.0).sin() * 1e20],
                "row {i}: {line}"
            );
        }

        let f = hdf5::File::open(&s.h5).unwrap();
        let r = f.dataset("results").unwrap().read_2d::<f64>().unwrap();
        assert_eq!(r.shape(), &[10, 3]);
        assert_eq!(r[[7, 0]], 7.0 * 0.1);
        assert_eq!(r[[7, 2]], (7.0 * 0.1f64 * 3.0).sin() * 1e20);
        let names: Vec<VarLenUnicode> = f.dataset("columns").unwrap().read_raw().unwrap();
        let names: Vec<String> = names.iter().map(|s| s.as_str().to_string()).collect();
        assert_eq!(names, cols);
        let case: VarLenUnicode = f.dataset("case").unwrap().read_scalar().unwrap();
        assert_eq!(case.as_str(), "[simulation]\nduration = 1\n");
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }

    #[test]
    fn test_output_h5_appends_across_blocks() {
        let dir = tmp("blocks");
        let cols: Vec<String> = ["time", "a"].iter().map(|s| s.to_string()).collect();
        let mut out = Output::create(&dir, "c", cols, "", vec![]).unwrap();
        let n = 2 * H5_BLOCK_ROWS + 17;
        for i in 0..n {
            out.write_row(&[i as f64, -(i as f64)]).unwrap();
        }
        let s = out.finish().unwrap();
        assert!(s.png.is_none());
        let r = hdf5::File::open(&s.h5)
            .unwrap()
            .dataset("results")
            .unwrap()
            .read_2d::<f64>()
            .unwrap();
        assert_eq!(r.shape(), &[n, 2]);
        assert!((0..n).all(|i| r[[i, 0]] == i as f64 && r[[i, 1]] == -(i as f64)));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn test_output_rejects_bad_plot_column() {
        let cols: Vec<String> = ["time", "a"].iter().map(|s| s.to_string()).collect();
        let e = Output::create(&tmp("badplot"), "c", cols, "", vec![0])
            .err()
            .unwrap();
        assert!(e.contains("plot column 0"), "{e}");
    }

    #[test]
    fn test_output_write_value_round_trips() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-5,
            9.99e-6,
            1e-7,
            0.1 + 0.2,
            -1e300,
            5e-324,
            1.2345678901234567e-300,
            6.02e23,
            1e16,
            123456.789,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let mut s = Vec::new();
            write_value(&mut s, v).unwrap();
            let s = String::from_utf8(s).unwrap();
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
            assert!(s.len() <= 24, "{s} is too long");
        }
    }

    /// The CSV text is Ryū's, byte for byte (what every earlier file holds): on the values of
    /// the round-trip test, every power of ten and its neighbours, the boundaries of the plain
    /// decimal range, subnormals, and two million random bit patterns (every exponent).
    #[test]
    fn test_output_write_value_is_ryus_text() {
        let mut values = vec![
            0.0,
            -0.0,
            1e-5,
            9.99e-6,
            1e16,
            9999999999999998.0,
            5e-324,
            f64::MAX,
        ];
        values.extend([
            f64::MIN_POSITIVE,
            -f64::MAX,
            0.1 + 0.2,
            6.02e23,
            1e22,
            1e23,
            123.0,
        ]);
        for e in -323..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            for v in [
                p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits() - 1),
            ] {
                values.extend([v, -v, 1.5 * v, 0.3 * v]);
            }
        }
        let mut x = 0x243f_6a88_85a3_08d3u64;
        for _ in 0..2_000_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push(f64::from_bits(x));
        }
        let mut s = Vec::new();
        for v in values.into_iter().filter(|v| v.is_finite()) {
            s.clear();
            write_value(&mut s, v).unwrap();
            assert_eq!(s, ryu::Buffer::new().format_finite(v).as_bytes(), "{v:e}");
        }
    }

    #[test]
    fn test_output_decimator_bounded_and_keeps_extremes() {
        // 1e6 rows of a 1 Hz sine sampled at 1 kHz plus one spike: the decimated line has at most
        // 2·max_buckets points and still shows the spike and the ±1 envelope.
        let mut d = Decimator::new(1, 1000);
        let n = 1_000_000;
        for i in 0..n {
            let t = i as f64 * 1e-3;
            let v = if i == 543_210 {
                7.0
            } else {
                (2.0 * std::f64::consts::PI * t).sin()
            };
            d.push(t, std::iter::once(v));
        }
        let (t, v) = d.points();
        assert!(t.len() <= 2000 && t.len() == v[0].len(), "{}", t.len());
        assert!(t.windows(2).all(|w| w[1] >= w[0]));
        let max = v[0].iter().cloned().fold(f64::MIN, f64::max);
        let min = v[0].iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!(max, 7.0);
        assert!((min + 1.0).abs() < 1e-6);
        assert_eq!(t[0], 0.0);
        assert_eq!(*t.last().unwrap(), (n - 1) as f64 * 1e-3);
    }

    #[test]
    fn test_output_decimator_short_record_is_exact() {
        let mut d = Decimator::new(2, 100);
        for i in 0..50 {
            d.push(i as f64, [i as f64, -(i as f64)].into_iter());
        }
        let (t, v) = d.points();
        assert_eq!(t, (0..50).map(|i| i as f64).collect::<Vec<_>>());
        assert_eq!(v[1][49], -49.0);
    }

    /// Re-running into the same folder replaces the previous results (renamed aside once the
    /// new ones are complete, then deleted): the new files hold only the new rows, no hidden,
    /// `.incomplete` or lock file is left, and a run on the writer thread ends the same way;
    /// the complete file says `complete = 1`.
    #[test]
    fn test_output_replaces_previous_results() {
        let dir = tmp("replace");
        let cols: Vec<String> = ["time", "b.z"].iter().map(|s| s.to_string()).collect();
        for (run, rows) in [(0, 50), (1, 3), (2, 7)] {
            let out = Output::create(&dir, "c", cols.clone(), "", vec![1]).unwrap();
            let s = if run == 2 {
                let mut th = crate::output_thread::ThreadedOutput::spawn(out).unwrap();
                for i in 0..rows {
                    th.write_row(&[i as f64, -(i as f64)]).unwrap();
                }
                th.finish().unwrap()
            } else {
                let mut out = out;
                for i in 0..rows {
                    out.write_row(&[i as f64, run as f64]).unwrap();
                }
                out.finish().unwrap()
            };
            assert!(s.warnings.is_empty(), "{:?}", s.warnings);
            assert_eq!(
                std::fs::read_to_string(&s.csv).unwrap().lines().count(),
                rows + 1,
                "run {run}"
            );
            let h5 = hdf5::File::open(&s.h5).unwrap();
            let complete: i32 = h5.attr("complete").unwrap().read_scalar().unwrap();
            assert_eq!(complete, 1);
            assert_eq!(
                h5.dataset("results").unwrap().shape(),
                vec![rows, 2],
                "run {run}"
            );
            let mut names: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            assert_eq!(
                names,
                ["c.csv", "c.h5", "c.png"],
                "run {run}: only the new results remain"
            );
        }
    }
}
