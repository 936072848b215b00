//! One run at a time per result name: the lock file `DIR/.<case>.lock`.
//!
//! [`OutputLock::acquire`] opens (creating it if needed) the lock file and takes an exclusive,
//! non-blocking `flock` on it, then writes its process id into it. A second run into the same
//! folder with the same case name finds the lock held and stops before touching any file, with
//! a message naming the other run's pid. The kernel releases a `flock` when its process ends,
//! however it ends, so the lock of a killed run (SIGKILL, a crash) is stale by construction and
//! the next run simply takes it over. The lock file is removed when the [`OutputLock`] is
//! dropped; a run that was killed leaves it behind, harmless (the next run reuses it).
//!
//! Removing a lock file races with a run that has just opened it: that run could lock the
//! unlinked file while a third run creates and locks a new one. [`OutputLock::acquire`] closes
//! that gap by checking, once it holds the lock, that the path still names the file it locked
//! (same device and inode), and retrying otherwise.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::os::fd::AsRawFd;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// An exclusive lock on the result files `DIR/<case>.*` (module docs).
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    /// Holds the `flock`; closed (unlocked) after the file is removed.
    file: Option<File>,
}

/// The lock file's path for `case_name` in `dir`.
pub fn lock_path(dir: &Path, case_name: &str) -> PathBuf {
    dir.join(format!(".{case_name}.lock"))
}

impl OutputLock {
    /// Takes the lock of `dir/<case_name>.*` (`dir` must exist). Fails when another live run
    /// holds it, naming that run's pid and the lock file.
    pub fn acquire(dir: &Path, case_name: &str) -> Result<OutputLock, String> {
        let path = lock_path(dir, case_name);
        loop {
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|e| format!("{}: cannot create the lock file: {e}", path.display()))?;
            // SAFETY: the descriptor is valid for as long as `file` lives, which outlasts the
            // call; flock has no memory-safety preconditions.
            let rc = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
            if rc != 0 {
                let err = std::io::Error::last_os_error();
                if err.raw_os_error() == Some(libc::EWOULDBLOCK) {
                    return Err(held_message(dir, case_name, &path, &mut file));
                }
                return Err(format!("{}: cannot lock: {err}", path.display()));
            }
            let same = match (file.metadata(), std::fs::metadata(&path)) {
                (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
                _ => false,
            };
            if !same {
                continue; // the file was removed by the run that held it: lock the new one
            }
            let pid = std::process::id().to_string();
            file.set_len(0)
                .and_then(|_| file.rewind())
                .and_then(|_| file.write_all(pid.as_bytes()))
                .map_err(|e| format!("{}: cannot write the lock file: {e}", path.display()))?;
            return Ok(OutputLock {
                path,
                file: Some(file),
            });
        }
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The message of a lock held by another run: its pid, as written in the lock file.
fn held_message(dir: &Path, case_name: &str, path: &Path, file: &mut File) -> String {
    let mut text = String::new();
    let _ = file.read_to_string(&mut text);
    let who = match text.trim().parse::<u32>() {
        Ok(pid) => format!("another run (pid {pid})"),
        Err(_) => "another run".to_string(),
    };
    format!(
        "{}: {who} is writing the results {case_name}.csv/.h5 in this folder (lock {}); wait \
         for it to end or write to another folder (-o)",
        dir.display(),
        path.display()
    )
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // removed while still locked, then unlocked by closing (module docs: the inode check)
        let _ = std::fs::remove_file(&self.path);
        self.file = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second lock on the same name fails naming this process; once the first is dropped the
    /// name can be locked again and no lock file is left.
    #[test]
    fn test_output_lock_excludes_and_releases() {
        let dir = std::env::temp_dir().join(format!("hydrofmu-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = OutputLock::acquire(&dir, "c").unwrap();
        let e = OutputLock::acquire(&dir, "c").unwrap_err();
        assert!(
            e.contains(&format!("another run (pid {})", std::process::id())),
            "{e}"
        );
        assert!(e.contains(".c.lock"), "{e}");
        let other = OutputLock::acquire(&dir, "d").unwrap();
        drop(a);
        assert!(!lock_path(&dir, "c").exists());
        let again = OutputLock::acquire(&dir, "c").unwrap();
        assert_eq!(
            std::fs::read_to_string(again.path()).unwrap(),
            std::process::id().to_string()
        );
        drop((again, other));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A lock file left by a run that died (no flock held) is taken over.
    #[test]
    fn test_output_lock_takes_over_a_stale_lock() {
        let dir = std::env::temp_dir().join(format!("hydrofmu-lock-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(lock_path(&dir, "c"), "999999999").unwrap();
        let l = OutputLock::acquire(&dir, "c").unwrap();
        assert_eq!(
            std::fs::read_to_string(l.path()).unwrap(),
            std::process::id().to_string()
        );
        drop(l);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
