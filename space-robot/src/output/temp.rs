//! The temporary file an output is written into until it is renamed into place, and the
//! process-wide registry of every live temporary file and folder that a signal empties.

use std::fs::{self, Permissions};
use std::io::{self, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

use tempfile::NamedTempFile;

use super::{OutputError, io_error, temp_prefix, unusable};

/// A temporary file recorded in the registry until it is renamed or dropped (removed).
pub(super) struct LiveTemp {
    file: Option<NamedTempFile>,
}

impl LiveTemp {
    /// Creates a temporary file in `target`'s folder, with `mode` (else 0666 less the umask).
    pub(super) fn beside(target: &Path, mode: Option<u32>) -> Result<Self, OutputError> {
        let dir = target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let prefix = temp_prefix(target);
        // Held from creation to registration, so a signal sees every temporary file.
        let mut live = registry();
        let file = tempfile::Builder::new()
            .prefix(&prefix)
            .permissions(Permissions::from_mode(mode.unwrap_or(0o666)))
            .tempfile_in(dir)
            .map_err(|e| unusable(dir, &e))?;
        live.files.push(file.path().to_path_buf());
        drop(live);
        let temp = Self { file: Some(file) };
        if let (Some(m), Some(f)) = (mode, &temp.file) {
            // The umask narrowed it at creation; a replaced file keeps its exact mode.
            f.as_file().set_permissions(Permissions::from_mode(m)).map_err(|e| io_error(target, &e))?;
        }
        Ok(temp)
    }

    /// Appends `bytes`.
    pub(super) fn write_part(&mut self, bytes: &[u8]) -> io::Result<()> {
        let Some(f) = self.file.as_mut() else { return Ok(()) };
        // The plain file: an error names the output (the caller's), not the temporary path.
        f.as_file_mut().write_all(bytes)?;
        start_writeback(f.as_file());
        Ok(())
    }

    /// Puts what was written on the disk.
    pub(super) fn finish(&mut self) -> io::Result<()> {
        self.file.as_ref().map_or(Ok(()), |f| f.as_file().sync_data())
    }

    /// Renames the file to `to` and forgets it.
    pub(super) fn persist(mut self, to: &Path) -> io::Result<()> {
        let Some(file) = self.file.take() else { return Ok(()) };
        let path = file.path().to_path_buf();
        let mut live = registry();
        let result = file.persist(to).map(drop).map_err(|e| e.error); // on error the file is removed
        live.files.retain(|p| *p != path);
        result
    }
}

impl Drop for LiveTemp {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let path = file.path().to_path_buf();
            let mut live = registry();
            drop(file); // removes it
            live.files.retain(|p| *p != path);
        }
    }
}

/// Starts writing what `file` holds so far to the disk, without waiting, so that the sync at
/// the end waits for the last part only (a 3 MB CSV's sync went from 1.5 to 0.3 ms). Linux
/// only; elsewhere the sync does it all.
fn start_writeback(file: &fs::File) {
    #[cfg(target_os = "linux")]
    {
        use std::os::fd::AsRawFd;
        // SAFETY: a plain system call on an open descriptor; it reads and writes no memory of
        // ours. Its failure only means the sync at the end does the work.
        unsafe { libc::sync_file_range(file.as_raw_fd(), 0, 0, libc::SYNC_FILE_RANGE_WRITE) };
    }
    #[cfg(not(target_os = "linux"))]
    let _ = file;
}

/// Live temporary files, temporary folders (removed with what they hold) and the folders
/// created for them (removed only if empty).
#[derive(Default)]
pub(super) struct Live {
    pub(super) files: Vec<PathBuf>,
    pub(super) trees: Vec<PathBuf>,
    pub(super) dirs: Vec<PathBuf>,
}

static LIVE: Mutex<Live> = Mutex::new(Live { files: Vec::new(), trees: Vec::new(), dirs: Vec::new() });

pub(super) fn registry() -> MutexGuard<'static, Live> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes every live temporary file and folder (and every folder created for one, if
/// empty) and exits
/// the process with `code`. Holds the registry to the end, so no other thread can create or
/// rename a temporary file meanwhile. Meant for a signal-handling thread (not a handler).
pub fn exit_removing_temps(code: i32) -> ! {
    let live = registry();
    for f in &live.files {
        let _ = fs::remove_file(f);
    }
    for t in &live.trees {
        let _ = fs::remove_dir_all(t);
    }
    for d in live.dirs.iter().rev() {
        let _ = fs::remove_dir(d);
    }
    std::process::exit(code)
}
