//! The one writer of every output file (CSV, JSON, HTML, PNG, SVG, Markdown).
//!
//! * A regular file or a new path is written to a unique temporary file in the same folder,
//!   then renamed over it, so a reader sees the old file or the whole new one, never a mix.
//!   The temporary file's name is short (at most 56 bytes), so any final name the file
//!   system takes can be written.
//! * A symbolic link is followed: its target is written (the temporary file beside the
//!   target) and the link stays a link.
//! * A FIFO, a character device (`/dev/null`, a terminal) or `-` (standard output) is
//!   streamed into, never replaced.
//! * A directory, a socket or a block device is refused: [`OutputError::NotAFile`].
//! * A folder a command owns ([`OutputSet::replacing_folder`]) is replaced as a whole: its
//!   files are written into a new folder beside it, which is swapped in at the commit.
//!
//! Every live temporary file and folder (and every folder created for one) is recorded in a
//! process-wide registry; [`exit_removing_temps`] removes them, for a signal handler.
//!
//! Which paths of one command name one file is [`check_paths`]'s (by device and inode);
//! how a stage's or a model's name becomes a file name is [`file_name_part`]'s.
//!
//! ```
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("out/run.csv");
//! space_robot::write_file(&path, b"t\n0\n").unwrap();
//! assert_eq!(std::fs::read(&path).unwrap(), b"t\n0\n");
//! ```

mod folder;
mod identity;
mod name;
mod temp;

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};

pub use folder::{Owned, check_folder};
pub use identity::{PathRole, check_paths};
pub use name::file_name_part;
pub use temp::exit_removing_temps;
use temp::{LiveTemp, registry};

/// Every temporary file's and folder's name starts with this (then at most 40 bytes of the
/// final name, a dot and a random part).
pub const TEMP_PREFIX: &str = ".partial-";

/// Why an output could not be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OutputError {
    /// The path names something that cannot hold an output: a directory, a socket, a block
    /// device. Bad input.
    #[error("{path}: is {kind}, not a file: refusing to write there")]
    NotAFile {
        /// The path as given.
        path: String,
        /// What it is, e.g. `a directory`.
        kind: &'static str,
    },
    /// An output folder is something else: a file, a FIFO, the current folder. Bad input.
    #[error("{path}: is {kind}, not a folder of outputs: refusing to write there")]
    NotAFolder {
        /// The path as given.
        path: String,
        /// What it is, e.g. `a regular file`.
        kind: &'static str,
    },
    /// A folder replaced as a whole holds something its command does not write, which the
    /// replacement would remove. Bad input.
    #[error(
        "{folder}: holds {path}, {what} this command does not write; refusing to replace the folder (it is replaced as a whole): move that away or choose another folder"
    )]
    Foreign {
        /// The folder as given.
        folder: String,
        /// What it holds.
        path: String,
        /// What that is, e.g. `a symbolic link`.
        what: &'static str,
    },
    /// Two paths of one command name one file (or one lies in an output folder). Bad input.
    #[error("{second} and {first}: {reason}")]
    Clash {
        /// The earlier path, with the flag that named it.
        first: String,
        /// The later path, with its flag.
        second: String,
        /// Why that is refused.
        reason: &'static str,
    },
    /// The path cannot be written: its folder cannot be created, access is denied, a loop of
    /// symbolic links. Bad input.
    #[error("{path}: cannot write there: {message}")]
    Unusable {
        /// The path (or the folder) that failed.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Writing failed midway: disk full, an I/O error, a reader that went away. A runtime
    /// failure.
    #[error("{path}: writing failed: {message}")]
    Io {
        /// The path that failed.
        path: String,
        /// The operating system's reason.
        message: String,
    },
}

/// Writes `bytes` to `path` (see the module documentation for what each kind of path gets).
///
/// ```
/// use space_robot::Classify;
/// let dir = tempfile::tempdir().unwrap();
/// let e = space_robot::write_file(dir.path(), b"x").unwrap_err();
/// assert!(e.is_bad_input() && e.to_string().contains("is a directory"));
/// ```
pub fn write_file(path: &Path, bytes: impl Into<Vec<u8>>) -> Result<(), OutputError> {
    let mut set = OutputSet::new();
    set.add(path, bytes.into())?;
    set.commit().map(drop)
}

/// Where [`OutputSet::add_streamed`]'s `fill` puts its bytes: each part goes on at once.
pub type PartSink<'a> = dyn FnMut(&[u8]) -> Result<(), OutputError> + 'a;

/// Checks, creating nothing, that `path` could be written: it is `-`, a new path whose
/// existing ancestors are folders, a regular file, a FIFO or a character device (through
/// any symbolic links). For refusing a bad `--out` before a long run.
pub fn check_target(path: &Path) -> Result<(), OutputError> {
    match resolve(path)? {
        Target::Replace { path: target, .. } => check_parents(&target),
        Target::Stdout | Target::Stream(_) => Ok(()),
    }
}

/// Checks that every existing ancestor of `path` up to the first one that exists is a folder.
fn check_parents(path: &Path) -> Result<(), OutputError> {
    let mut dir = path.parent();
    while let Some(d) = dir.filter(|d| !d.as_os_str().is_empty()) {
        match fs::metadata(d) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(_) => return Err(OutputError::Unusable { path: d.display().to_string(), message: "not a directory".into() }),
            Err(e) if e.kind() == io::ErrorKind::NotFound => dir = d.parent(),
            Err(e) => return Err(unusable(d, &e)),
        }
    }
    Ok(())
}

/// Several outputs written all or nothing: [`OutputSet::add`] stages each (a temporary file
/// beside its final name), [`OutputSet::commit`] puts all in place. Dropping a set that was
/// not committed removes its temporary files and the folders it created, touching no final
/// name.
///
/// ```
/// use space_robot::OutputSet;
/// let dir = tempfile::tempdir().unwrap();
/// let mut set = OutputSet::new();
/// set.add(&dir.path().join("a.txt"), b"a".to_vec()).unwrap();
/// assert!(set.add(dir.path(), b"b".to_vec()).is_err()); // a directory
/// drop(set);
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
/// ```
#[derive(Default)]
pub struct OutputSet {
    staged: Vec<Staged>,
    created_dirs: Vec<PathBuf>,
    /// The folder replaced as a whole, if any ([`OutputSet::replacing_folder`]).
    folder: Option<folder::WholeFolder>,
}

enum Staged {
    /// A temporary file to rename to `target`; `shown` is the path as given.
    Temp { shown: PathBuf, target: PathBuf, temp: LiveTemp },
    /// Bytes (in consecutive parts) to stream into a FIFO, a character device or standard
    /// output (`None`).
    Stream { shown: PathBuf, target: Option<PathBuf>, parts: Vec<Vec<u8>> },
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stages `bytes` for `path`: for a file, creates its folder and a temporary file beside
    /// it holding the bytes; for a stream, keeps the bytes until [`OutputSet::commit`].
    pub fn add(&mut self, path: &Path, bytes: Vec<u8>) -> Result<(), OutputError> {
        self.add_streamed(path, |sink: &mut PartSink<'_>| sink(&bytes))
    }

    /// Stages for `path` the bytes `fill` hands its sink, part after part: into the temporary
    /// file as they come (nothing of them is kept in memory), for a stream target kept until
    /// [`OutputSet::commit`]. When `fill` fails nothing is staged (the temporary file is
    /// removed) and its error is returned.
    pub fn add_streamed<E: From<OutputError>>(
        &mut self,
        path: &Path,
        fill: impl FnOnce(&mut PartSink<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        let (target, named, mut temp) = match self.stage_target(path)? {
            Pending::Temp { target, named, temp } => (target, named, temp),
            Pending::Stream(target) => {
                let mut parts = Vec::new();
                fill(&mut |p: &[u8]| {
                    parts.push(p.to_vec());
                    Ok(())
                })?;
                self.staged.push(Staged::Stream { shown: path.into(), target, parts });
                return Ok(());
            }
        };
        fill(&mut |p: &[u8]| temp.write_part(p).map_err(|e| io_error(&named, &e)))?;
        temp.finish().map_err(|e| io_error(&named, &e))?;
        self.staged.push(Staged::Temp { shown: path.into(), target, temp });
        Ok(())
    }

    /// Where `path`'s bytes go: a new temporary file (in the replaced folder, or beside the
    /// file it replaces) or a stream.
    fn stage_target(&mut self, path: &Path) -> Result<Pending, OutputError> {
        if let Some(new) = self.folder.as_ref().map(|f| f.staged_path(path)).transpose()?.flatten() {
            // A file of the replaced folder: written into the new folder, shown as given.
            self.create_parents(&new)?;
            let temp = LiveTemp::beside(&new, None)?;
            return Ok(Pending::Temp { target: new, named: path.into(), temp });
        }
        match resolve(path)? {
            Target::Stdout => Ok(Pending::Stream(None)),
            Target::Stream(target) => Ok(Pending::Stream(Some(target))),
            Target::Replace { path: target, mode } => {
                self.create_parents(&target)?;
                let temp = LiveTemp::beside(&target, mode)?;
                Ok(Pending::Temp { named: target.clone(), target, temp })
            }
        }
    }

    /// Streams every stream target, then renames every temporary file into place, then swaps
    /// the replaced folder in; returns the paths as given. An error while streaming touches
    /// no final file name.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let mut written = Vec::with_capacity(self.staged.len());
        for s in &self.staged {
            if let Staged::Stream { shown, target, parts } = s {
                stream(target.as_deref(), parts).map_err(|e| io_error(shown, &e))?;
            }
        }
        for s in std::mem::take(&mut self.staged) {
            match s {
                Staged::Stream { shown, .. } => written.push(shown),
                Staged::Temp { shown, target, temp } => {
                    temp.persist(&target).map_err(|e| io_error(&target, &e))?;
                    written.push(shown);
                }
            }
        }
        if let Some(f) = self.folder.take() {
            f.swap()?;
        }
        let mut live = registry();
        live.dirs.retain(|d| !self.created_dirs.contains(d));
        self.created_dirs.clear();
        Ok(written)
    }

    /// Creates the missing folders above `file`, recording them (deepest last).
    fn create_parents(&mut self, file: &Path) -> Result<(), OutputError> {
        let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) else { return Ok(()) };
        let mut missing = Vec::new();
        let mut d = Some(dir);
        while let Some(p) = d.filter(|p| !p.as_os_str().is_empty() && fs::symlink_metadata(p).is_err()) {
            missing.push(p.to_path_buf());
            d = p.parent();
        }
        if missing.is_empty() {
            return Ok(());
        }
        let mut live = registry();
        for p in missing.into_iter().rev() {
            match fs::create_dir(&p) {
                Ok(()) => {
                    live.dirs.push(p.clone());
                    self.created_dirs.push(p);
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && p.is_dir() => {}
                Err(e) => return Err(unusable(&p, &e)),
            }
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        self.staged.clear(); // removes the temporary files
        drop(self.folder.take()); // removes the new folder
        let mut live = registry();
        for d in self.created_dirs.iter().rev() {
            let _ = fs::remove_dir(d); // only if empty
            live.dirs.retain(|x| x != d);
        }
    }
}

/// Where a staged output's bytes go while it is filled.
enum Pending {
    /// A temporary file, renamed to `target` at the commit; errors name `named`.
    Temp { target: PathBuf, named: PathBuf, temp: LiveTemp },
    /// A FIFO or character device, or standard output (`None`).
    Stream(Option<PathBuf>),
}

/// What writing a path means.
enum Target {
    Stdout,
    Stream(PathBuf),
    /// A regular file (its mode) or a new path (`None`), after following symbolic links.
    Replace {
        path: PathBuf,
        mode: Option<u32>,
    },
}

/// Follows symbolic links from `path` and says how to write what it ends at.
fn resolve(path: &Path) -> Result<Target, OutputError> {
    if path.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    if path.as_os_str().as_encoded_bytes().ends_with(b"/") {
        return Err(OutputError::Unusable {
            path: path.display().to_string(),
            message: "ends in a slash: names a folder, not a file".into(),
        });
    }
    // A FIFO or device the system reaches through its links is opened by the path as given:
    // `/dev/stdout` ends at a link of /proc that names a pipe, not a path.
    if let Ok(meta) = fs::metadata(path).map(|m| m.file_type()) {
        if meta.is_fifo() || meta.is_char_device() {
            return Ok(Target::Stream(path.to_path_buf()));
        }
    }
    let (p, meta) = follow_links(path)?;
    let Some(meta) = meta else { return Ok(Target::Replace { path: p, mode: None }) };
    let ft = meta.file_type();
    if ft.is_file() {
        return Ok(Target::Replace { path: p, mode: Some(meta.permissions().mode() & 0o7777) });
    }
    if ft.is_fifo() || ft.is_char_device() {
        return Ok(Target::Stream(p));
    }
    Err(OutputError::NotAFile { path: path.display().to_string(), kind: kind_of(ft) })
}

/// What a file type is, in words (`a directory`, `a FIFO`, …).
fn kind_of(ft: fs::FileType) -> &'static str {
    if ft.is_dir() {
        "a directory"
    } else if ft.is_file() {
        "a regular file"
    } else if ft.is_symlink() {
        "a symbolic link"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Follows the symbolic links that `path` itself is (not those of its folders, which the
/// system follows): where they end and what is there (`None`: nothing yet).
fn follow_links(path: &Path) -> Result<(PathBuf, Option<fs::Metadata>), OutputError> {
    if path.as_os_str().is_empty() {
        return Err(OutputError::Unusable { path: String::new(), message: "empty path".into() });
    }
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let meta = match fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok((p, None)),
            Err(e) => return Err(unusable(&p, &e)),
        };
        if !meta.file_type().is_symlink() {
            return Ok((p, Some(meta)));
        }
        let to = fs::read_link(&p).map_err(|e| unusable(&p, &e))?;
        p = p.parent().map_or_else(|| to.clone(), |d| d.join(&to));
    }
    Err(OutputError::Unusable { path: path.display().to_string(), message: "too many levels of symbolic links".into() })
}

/// A short name for a temporary file or folder beside `target`: the prefix, at most 40
/// bytes of the final name (on a character boundary) and a dot; the random part follows.
fn temp_prefix(target: &Path) -> String {
    let name = target.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let mut end = name.len().min(40);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!("{TEMP_PREFIX}{}.", &name[..end])
}

/// Writes `bytes` into an existing FIFO or character device, or standard output (`None`).
fn stream(target: Option<&Path>, parts: &[Vec<u8>]) -> io::Result<()> {
    let mut out: Box<dyn Write> = match target {
        None => Box::new(io::stdout().lock()),
        Some(p) => Box::new(OpenOptions::new().write(true).open(p)?),
    };
    for p in parts {
        out.write_all(p)?;
    }
    out.flush()
}

/// An error at a path before any byte is written: bad input when it says the path is unusable
/// (missing, not a folder, no permission, read-only, a loop, too long), else a runtime failure.
fn unusable(path: &Path, e: &io::Error) -> OutputError {
    use io::ErrorKind as K;
    let bad_path = matches!(
        e.kind(),
        K::NotFound
            | K::NotADirectory
            | K::PermissionDenied
            | K::ReadOnlyFilesystem
            | K::InvalidFilename
            | K::IsADirectory
            | K::AlreadyExists
    ) || e.raw_os_error() == Some(40); // ELOOP on Linux: its ErrorKind is not stable yet
    if bad_path { OutputError::Unusable { path: path.display().to_string(), message: e.to_string() } } else { io_error(path, e) }
}

fn io_error(path: &Path, e: &io::Error) -> OutputError {
    OutputError::Io { path: path.display().to_string(), message: e.to_string() }
}

#[cfg(test)]
mod tests;
