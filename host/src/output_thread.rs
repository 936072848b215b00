//! The result writers on a second thread: the integrator hands rows over in batches of
//! [`BATCH_ROWS`] through a bounded channel of [`QUEUE_BATCHES`] batches, and the writer thread
//! formats the CSV, appends the HDF5 blocks and feeds the plot decimator ([`crate::output`]).
//! On this 2-core machine the float formatting of a long run (≈ 80 values per row, 1.08 M rows
//! for 3 h at dt 0.01) then overlaps the integration instead of adding to it. Memory stays
//! flat: at most (QUEUE_BATCHES + 2) batches exist at any time; a full queue blocks the
//! integrator until the writer catches up. Rows are written in order, exactly as
//! [`Output::write_row`] would write them. A writer error stops the run at the next batch with
//! the writer's message (file named), the files kept as `.incomplete` with that reason.
//!
//! What a killed run leaves ([`FLUSH_INTERVAL`] = 0.5 s): the integrator hands its rows over
//! at every [`BATCH_ROWS`]-th row and at the first row written after the writer asked for them,
//! which it does once [`FLUSH_INTERVAL`] has passed since the last batch it received (a shared
//! flag: the integrator reads no clock per row, a read costing ≈ 90 ns on this VM); the writer
//! puts what it received on disk ([`Output::flush_to_disk`]) at most [`FLUSH_INTERVAL`] after
//! receiving it. So, while the writer keeps up, a row is in
//! both `.incomplete` files (CSV whole lines, HDF5 flushed) at most 1.5 s of wall time after
//! it was computed: a SIGKILL loses at most the rows of the last 1.5 s. A run stopped by an
//! error or a signal loses none ([`ThreadedOutput::abandon`]).

use crate::output::{Field, Output, OutputSummary, DROPPED_REASON};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, RecvTimeoutError, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Rows per hand-over. Small, so that the rows still to be written when the last step is done
/// (at most one batch, as the writer keeps up) cost little after the run.
pub const BATCH_ROWS: usize = 128;
/// Batches the channel holds before the integrator waits (2048 rows in flight at most).
pub const QUEUE_BATCHES: usize = 16;
/// The longest a row waits for its hand-over to the writer, and the writer for its flush to
/// disk (module docs: the rows a SIGKILL can lose).
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(500);

/// What the integrator sends the writer.
enum Msg {
    /// Rows, row-major.
    Rows(Vec<f64>),
    /// The run ended normally: complete the files.
    Finish,
    /// The run stopped early, for this reason: keep the files as incomplete.
    Abandon(String),
    /// Put every row so far on disk, then write this checkpoint file ([`crate::resume`]).
    Checkpoint(CheckpointFile),
}

/// A checkpoint file for the writer to write once the rows before it are on disk.
struct CheckpointFile {
    /// `DIR/<case>.checkpoint`.
    path: std::path::PathBuf,
    /// Its bytes ([`crate::resume::encode`]).
    contents: Vec<u8>,
    /// The output rows it counts: the rows the writer must have written.
    rows: usize,
}

/// How the writer's loop ended.
enum End {
    Finish,
    Abandon(String),
}

/// What a [`ThreadedOutput::create_locked`] output writes besides its columns.
#[derive(Debug, Default)]
pub struct Extras {
    /// Columns drawn in `DIR/<case>.png` ([`Output::create`]); empty = no plot.
    pub plot_columns: Vec<usize>,
    /// HDF5-only fields ([`Output::with_fields`]) ...
    pub fields: Vec<Field>,
    /// ... stored every this many rows (≥ 1).
    pub fields_every: usize,
    /// A resumed run's source of its first rows, deleted once they are on disk
    /// ([`ThreadedOutput::create_locked`]).
    pub resume_source: Option<std::path::PathBuf>,
}

/// An [`Output`] driven from a writer thread.
pub struct ThreadedOutput {
    n_cols: usize,
    batch: Vec<f64>,
    tx: Option<SyncSender<Msg>>,
    handle: Option<JoinHandle<Result<OutputSummary, String>>>,
    /// Set by the writer when it wants the rows so far ([`FLUSH_INTERVAL`] after the last batch
    /// it received), cleared at each hand-over.
    due: Arc<AtomicBool>,
}

impl ThreadedOutput {
    /// Moves `out` to a new writer thread.
    pub fn spawn(out: Output) -> Result<Self, String> {
        let n_cols = out.row_width();
        Self::start(n_cols, move || Ok(out))
    }

    /// Creates the output on a new writer thread ([`Output::create`] with these arguments), so
    /// that opening the files runs in parallel with the first steps. The lock
    /// ([`Output::lock`]) is taken here, before the thread starts: a second run into the same
    /// files fails at once. Any other error of the creation (a file that cannot be made, a bad
    /// plot column) stops the run at the first batch or at [`ThreadedOutput::finish`], with its
    /// message.
    pub fn create(
        dir: &Path,
        case_name: &str,
        columns: Vec<String>,
        case_text: &str,
        plot_columns: Vec<usize>,
    ) -> Result<Self, String> {
        Self::create_with_fields(
            dir,
            case_name,
            columns,
            case_text,
            plot_columns,
            Vec::new(),
            1,
        )
    }

    /// [`ThreadedOutput::create`] with HDF5-only fields ([`Output::with_fields`]): rows carry the
    /// field values after the columns.
    pub fn create_with_fields(
        dir: &Path,
        case_name: &str,
        columns: Vec<String>,
        case_text: &str,
        plot_columns: Vec<usize>,
        fields: Vec<Field>,
        every: usize,
    ) -> Result<Self, String> {
        let lock = Output::lock(dir, case_name)?;
        let extras = Extras {
            plot_columns,
            fields,
            fields_every: every,
            resume_source: None,
        };
        Self::create_locked(lock, dir, case_name, columns, case_text, extras)
    }

    /// [`ThreadedOutput::create_with_fields`] once `lock` ([`Output::lock`]) is held (a resumed
    /// run reads its checkpoint under the lock first). `resume_source`: the partial results a
    /// resumed run copies its first rows from ([`crate::resume`]), deleted by the writer once
    /// the new files hold those rows on disk (after the first checkpoint, or at the end).
    pub fn create_locked(
        lock: crate::output_lock::OutputLock,
        dir: &Path,
        case_name: &str,
        columns: Vec<String>,
        case_text: &str,
        extras: Extras,
    ) -> Result<Self, String> {
        let Extras {
            plot_columns,
            fields,
            fields_every: every,
            resume_source,
        } = extras;
        let n_cols = columns.len() + fields.iter().map(|f| f.width).sum::<usize>();
        let (dir, case_name, case_text) = (
            dir.to_path_buf(),
            case_name.to_string(),
            case_text.to_string(),
        );
        Self::start_with(
            n_cols,
            move || {
                Output::create_locked(lock, &dir, &case_name, columns, &case_text, plot_columns)?
                    .with_fields(fields, every)
            },
            resume_source,
        )
    }

    fn start(
        n_cols: usize,
        open: impl FnOnce() -> Result<Output, String> + Send + 'static,
    ) -> Result<Self, String> {
        Self::start_with(n_cols, open, None)
    }

    fn start_with(
        n_cols: usize,
        open: impl FnOnce() -> Result<Output, String> + Send + 'static,
        resume_source: Option<std::path::PathBuf>,
    ) -> Result<Self, String> {
        let (tx, rx) = sync_channel::<Msg>(QUEUE_BATCHES);
        let due = Arc::new(AtomicBool::new(false));
        let ask = Arc::clone(&due);
        let handle = std::thread::Builder::new()
            .name("hydrofmu-output".into())
            .spawn(move || {
                let mut out = open()?;
                // an earlier unfinished run's files, renamed aside by Output::create: deleted
                // here, in parallel with the integration (a failure leaves a hidden file)
                out.remove_replaced();
                let mut source = resume_source;
                let ended = match pump(&mut out, &rx, n_cols, &mut source, &ask) {
                    Ok(End::Finish) => out.finish(),
                    Ok(End::Abandon(reason)) => out.abandon(&reason),
                    Err(e) => {
                        let _ = out.abandon(&e);
                        return Err(e);
                    }
                };
                // every row the source gave is now in the files, complete or not
                if let (Ok(_), Some(p)) = (&ended, source) {
                    let _ = crate::resume::remove_if_present(&p);
                }
                ended
            })
            .map_err(|e| format!("cannot start the output thread: {e}"))?;
        Ok(ThreadedOutput {
            n_cols,
            batch: Vec::with_capacity(BATCH_ROWS * n_cols),
            tx: Some(tx),
            handle: Some(handle),
            due,
        })
    }

    /// Queues one row (same checks as [`Output::write_row`]); hands the batch over when it is
    /// full or the writer has asked for the rows (module docs).
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), String> {
        if row.len() != self.n_cols {
            return Err(format!(
                "output: row has {} values for {} columns",
                row.len(),
                self.n_cols
            ));
        }
        self.batch.extend_from_slice(row);
        if self.batch.len() >= BATCH_ROWS * self.n_cols || self.due.load(Ordering::Relaxed) {
            self.send()?;
        }
        Ok(())
    }

    /// Hands the batch over; false when the writer has stopped (its result says why).
    fn hand_over(&mut self) -> bool {
        let full = std::mem::replace(
            &mut self.batch,
            Vec::with_capacity(BATCH_ROWS * self.n_cols),
        );
        self.due.store(false, Ordering::Relaxed);
        self.tx
            .as_ref()
            .is_some_and(|tx| tx.send(Msg::Rows(full)).is_ok())
    }

    fn send(&mut self) -> Result<(), String> {
        if self.hand_over() {
            Ok(())
        } else {
            Err(self.stopped_reason())
        }
    }

    /// Why the writer stopped: its result holds the reason.
    fn stopped_reason(&mut self) -> String {
        self.join()
            .err()
            .unwrap_or_else(|| "output thread stopped".into())
    }

    fn join(&mut self) -> Result<OutputSummary, String> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h
                .join()
                .map_err(|_| "internal error: the output thread panicked".to_string())?,
            None => Err("output already finished".into()),
        }
    }

    /// Hands the queued rows over, then has the writer put them on disk and write the
    /// checkpoint file `path` with `contents` ([`crate::resume`]: atomically, after the rows it
    /// counts); `rows`: the rows written before it, which the writer checks.
    pub fn checkpoint(
        &mut self,
        path: &Path,
        contents: Vec<u8>,
        rows: usize,
    ) -> Result<(), String> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        let msg = Msg::Checkpoint(CheckpointFile {
            path: path.to_path_buf(),
            contents,
            rows,
        });
        if self.tx.as_ref().is_some_and(|tx| tx.send(msg).is_ok()) {
            Ok(())
        } else {
            Err(self.stopped_reason())
        }
    }

    /// Writes the queued rows, closes the files (PNG included) and returns what was written.
    pub fn finish(self) -> Result<OutputSummary, String> {
        self.close()?.join()
    }

    /// Hands the last rows over and lets the writer thread complete the files on its own: the
    /// caller can work meanwhile and collects the result with [`Closing::join`].
    pub fn close(mut self) -> Result<Closing, String> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        let ok = self
            .tx
            .as_ref()
            .is_some_and(|tx| tx.send(Msg::Finish).is_ok());
        if !ok {
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| "output thread stopped".into()));
        }
        self.tx = None;
        Ok(Closing {
            handle: self.handle.take(),
        })
    }

    /// Ends a run that stopped early: hands the last rows over, has the writer keep the files
    /// as incomplete with `reason` ([`Output::abandon`]) and returns the message to report:
    /// `reason` and where the rows computed so far are.
    pub fn abandon(mut self, reason: &str) -> String {
        let ok = self.batch.is_empty() || self.hand_over();
        let ok = ok
            && self
                .tx
                .as_ref()
                .is_some_and(|tx| tx.send(Msg::Abandon(reason.to_string())).is_ok());
        match (ok, self.join()) {
            (true, Ok(s)) => format!(
                "{reason}; the {} {} computed {} in {} and {} (marked incomplete); earlier \
                 results of this name are unchanged",
                s.rows,
                if s.rows == 1 { "row" } else { "rows" },
                if s.rows == 1 { "is" } else { "are" },
                s.csv.display(),
                s.h5.display()
            ),
            (_, Err(e)) => format!("{reason} (and the output failed: {e})"),
            (false, Ok(_)) => format!("{reason} (and the output thread stopped)"),
        }
    }
}

/// The writer's loop: writes the batches it receives, flushes to disk at most
/// [`FLUSH_INTERVAL`] after rows arrived, and asks for the integrator's rows (`due`) once
/// [`FLUSH_INTERVAL`] has passed since the last batch arrived (or since it last asked), until
/// the integrator finishes, abandons or goes away.
fn pump(
    out: &mut Output,
    rx: &Receiver<Msg>,
    n_cols: usize,
    source: &mut Option<std::path::PathBuf>,
    due: &AtomicBool,
) -> Result<End, String> {
    let mut flushed = Instant::now();
    let mut asked = Instant::now();
    let mut dirty = false;
    loop {
        let ask_in = FLUSH_INTERVAL.saturating_sub(asked.elapsed());
        let wait = if dirty {
            ask_in.min(FLUSH_INTERVAL.saturating_sub(flushed.elapsed()))
        } else {
            ask_in
        };
        let msg = match rx.recv_timeout(wait) {
            Ok(m) => Some(m),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => return Ok(End::Abandon(DROPPED_REASON.into())),
        };
        match msg {
            Some(Msg::Rows(batch)) => {
                asked = Instant::now();
                for row in batch.chunks_exact(n_cols) {
                    out.write_row(row)?;
                }
                dirty = true;
            }
            Some(Msg::Finish) => return Ok(End::Finish),
            Some(Msg::Abandon(reason)) => return Ok(End::Abandon(reason)),
            Some(Msg::Checkpoint(ck)) => {
                out.flush_to_disk()?;
                (flushed, dirty) = (Instant::now(), false);
                write_checkpoint(out, &ck)?;
                // the new files hold the source's rows on disk: it is no longer needed
                if let Some(p) = source.take() {
                    crate::resume::remove_if_present(&p)?;
                }
            }
            None => {}
        }
        if dirty && flushed.elapsed() >= FLUSH_INTERVAL {
            out.flush_to_disk()?;
            flushed = Instant::now();
            dirty = false;
        }
        if asked.elapsed() >= FLUSH_INTERVAL {
            due.store(true, Ordering::Relaxed);
            asked = Instant::now();
        }
    }
}

/// Writes a checkpoint file once the rows it counts are on disk ([`crate::resume`]): to the
/// hidden `.<name>.part-<pid>` beside it, renamed over it.
fn write_checkpoint(out: &Output, ck: &CheckpointFile) -> Result<(), String> {
    if out.rows() != ck.rows {
        return Err(format!(
            "internal error: a checkpoint after {} output rows, the writer has {}",
            ck.rows,
            out.rows()
        ));
    }
    let name = ck
        .path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let part = ck
        .path
        .with_file_name(format!(".{name}.part-{}", std::process::id()));
    let done = std::fs::write(&part, &ck.contents).and_then(|()| std::fs::rename(&part, &ck.path));
    if let Err(e) = done {
        let _ = std::fs::remove_file(&part);
        return Err(format!(
            "{}: cannot write the checkpoint: {e}",
            ck.path.display()
        ));
    }
    Ok(())
}

/// A writer thread completing the files ([`ThreadedOutput::close`]).
pub struct Closing {
    handle: Option<JoinHandle<Result<OutputSummary, String>>>,
}

impl Closing {
    /// Waits for the files and returns what was written.
    pub fn join(mut self) -> Result<OutputSummary, String> {
        match self.handle.take() {
            Some(h) => h
                .join()
                .map_err(|_| "internal error: the output thread panicked".to_string())?,
            None => Err("output already finished".into()),
        }
    }
}

impl Drop for Closing {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

impl Drop for ThreadedOutput {
    /// An abandoned run ([`ThreadedOutput::abandon`] not called): the writer gets the last rows,
    /// writes them and keeps the files as incomplete ([`DROPPED_REASON`]).
    fn drop(&mut self) {
        if self.handle.is_some() && !self.batch.is_empty() {
            let _ = self.hand_over();
        }
        self.tx = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
