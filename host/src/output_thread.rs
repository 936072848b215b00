//! The result writers on a second thread: the integrator hands rows over in batches of
//! [`BATCH_ROWS`] through a bounded channel of [`QUEUE_BATCHES`] batches, and the writer thread
//! formats the CSV, appends the HDF5 blocks and feeds the plot decimator ([`crate::output`]).
//! On this 2-core machine the float formatting of a long run (≈ 80 values per row, 1.08 M rows
//! for 3 h at dt 0.01) then overlaps the integration instead of adding to it. Memory stays
//! flat: at most (QUEUE_BATCHES + 2) batches exist at any time; a full queue blocks the
//! integrator until the writer catches up. Rows are written in order, exactly as
//! [`Output::write_row`] would write them. A writer error stops the run at the next batch with
//! the writer's message (file named).

use crate::output::{Field, Output, OutputSummary};
use std::path::Path;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// Rows per hand-over. Small, so that the rows still to be written when the last step is done
/// (at most one batch, as the writer keeps up) cost little after the run.
pub const BATCH_ROWS: usize = 128;
/// Batches the channel holds before the integrator waits (2048 rows in flight at most).
pub const QUEUE_BATCHES: usize = 16;

/// An [`Output`] driven from a writer thread.
pub struct ThreadedOutput {
    n_cols: usize,
    batch: Vec<f64>,
    tx: Option<SyncSender<Vec<f64>>>,
    handle: Option<JoinHandle<Result<OutputSummary, String>>>,
}

impl ThreadedOutput {
    /// Moves `out` to a new writer thread.
    pub fn spawn(out: Output) -> Result<Self, String> {
        let n_cols = out.n_columns();
        Self::start(n_cols, move || Ok(out))
    }

    /// Creates the output on a new writer thread ([`Output::create`] with these arguments), so
    /// that opening the files runs in parallel with the first steps. An error of the creation
    /// (a folder that cannot be made, a bad plot column) stops the run at the first batch or at
    /// [`ThreadedOutput::finish`], with its message.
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
        let n_cols = columns.len() + fields.iter().map(|f| f.width).sum::<usize>();
        let (dir, case_name, case_text) = (
            dir.to_path_buf(),
            case_name.to_string(),
            case_text.to_string(),
        );
        Self::start(n_cols, move || {
            Output::create(&dir, &case_name, columns, &case_text, plot_columns)?
                .with_fields(fields, every)
        })
    }

    fn start(
        n_cols: usize,
        open: impl FnOnce() -> Result<Output, String> + Send + 'static,
    ) -> Result<Self, String> {
        let (tx, rx) = sync_channel::<Vec<f64>>(QUEUE_BATCHES);
        let handle = std::thread::Builder::new()
            .name("hydrofmu-output".into())
            .spawn(move || {
                let mut out = open()?;
                // the previous run's files, renamed aside by Output::create: deleted here, in
                // parallel with the integration (failures leave a hidden file, never stop the run)
                out.remove_replaced();
                for batch in rx {
                    for row in batch.chunks_exact(n_cols) {
                        out.write_row(row)?;
                    }
                }
                out.finish()
            })
            .map_err(|e| format!("cannot start the output thread: {e}"))?;
        Ok(ThreadedOutput {
            n_cols,
            batch: Vec::with_capacity(BATCH_ROWS * n_cols),
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    /// Queues one row (same checks as [`Output::write_row`]).
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), String> {
        if row.len() != self.n_cols {
            return Err(format!(
                "output: row has {} values for {} columns",
                row.len(),
                self.n_cols
            ));
        }
        self.batch.extend_from_slice(row);
        if self.batch.len() >= BATCH_ROWS * self.n_cols {
            self.send()?;
        }
        Ok(())
    }

    fn send(&mut self) -> Result<(), String> {
        let full = std::mem::replace(
            &mut self.batch,
            Vec::with_capacity(BATCH_ROWS * self.n_cols),
        );
        let ok = self.tx.as_ref().is_some_and(|tx| tx.send(full).is_ok());
        if ok {
            Ok(())
        } else {
            // the writer stopped: its result holds the reason
            Err(self
                .join()
                .err()
                .unwrap_or_else(|| "output thread stopped".into()))
        }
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
        self.tx = None;
        Ok(Closing {
            handle: self.handle.take(),
        })
    }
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
    fn drop(&mut self) {
        // an abandoned run: let the writer finish what it has and close the files
        self.tx = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
