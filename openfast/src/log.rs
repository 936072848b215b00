//! The plugin's log, `<DirRoot>.hydrofmu.log` beside the simulation: the set-up, warnings,
//! errors and a summary at the end. A log that cannot be written falls back to stderr.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An open log file.
pub struct Log {
    /// Its path.
    pub path: PathBuf,
    file: Option<std::fs::File>,
}

impl Log {
    /// Creates (truncates) the log at `path`.
    pub fn create(path: &Path) -> Log {
        let file = std::fs::File::create(path).ok();
        if file.is_none() {
            eprintln!("HydroFMU plugin: cannot write its log {}", path.display());
        }
        Log {
            path: path.to_path_buf(),
            file,
        }
    }

    /// Appends one line (and flushes it: OpenFAST may end the process).
    pub fn line(&mut self, text: &str) {
        match self.file.as_mut() {
            Some(f) => {
                let _ = writeln!(f, "{text}");
                let _ = f.flush();
            }
            None => eprintln!("HydroFMU plugin: {text}"),
        }
    }
}
