//! An output folder replaced as a whole ([`OutputSet::replacing_folder`]).
//!
//! Its files are written into a new folder beside it; at the commit the old folder is
//! renamed away, the new one renamed in, and the old one removed. The registry is held
//! across both renames and every temporary folder is in it, so a signal (SIGINT, SIGTERM)
//! at any moment leaves the old complete folder or the new complete one, never a mix and no
//! temporary folder. What no handler sees (SIGKILL, a power cut) between the two renames
//! leaves the old folder under a temporary name beside it.
//!
//! Only a folder holding nothing but what its command writes ([`Owned`]) is replaced:
//! anything else in it (a file of the user's, a symbolic link, a FIFO, a device) is refused
//! ([`check_folder`], before the run), since the replacement would remove it.

use std::fs::{self, Permissions};
use std::io;
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Component, Path, PathBuf};

use super::{OutputError, OutputSet, TEMP_PREFIX, check_parents, follow_links, io_error, kind_of, registry, temp_prefix, unusable};

/// Which entries of a folder replaced as a whole its command writes: given an entry's path
/// relative to the folder, and whether it is a folder, true when the command writes such
/// an entry (a temporary file of a killed run, named [`TEMP_PREFIX`]…, is always accepted).
pub type Owned = fn(rel: &Path, is_dir: bool) -> bool;

/// Deepest entry looked at below a folder replaced as a whole.
const MAX_DEPTH: usize = 8;

/// Checks, creating nothing, that `dir` can be replaced as a whole: it is missing (its
/// existing ancestors folders), or a folder (through its own symbolic links) that holds
/// only what `owned` accepts, that is not a mount point, and that neither is nor holds the
/// current folder.
///
/// ```
/// use std::path::Path;
/// use space_robot::Classify;
/// let owned: space_robot::Owned = |rel: &Path, _| rel.extension().is_some_and(|e| e == "csv");
/// let dir = tempfile::tempdir().unwrap();
/// std::fs::write(dir.path().join("a.csv"), "t\n").unwrap();
/// assert!(space_robot::check_folder(dir.path(), owned).is_ok());
/// std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
/// let e = space_robot::check_folder(dir.path(), owned).unwrap_err();
/// assert!(e.is_bad_input() && e.to_string().contains("notes.txt"), "{e}");
/// ```
pub fn check_folder(dir: &Path, owned: Owned) -> Result<(), OutputError> {
    locate(dir, owned).map(drop)
}

/// Where `dir` ends after its own symbolic links, and whether it exists, once checked as
/// [`check_folder`] says.
fn locate(dir: &Path, owned: Owned) -> Result<(PathBuf, bool), OutputError> {
    let not_a_folder = |kind| Err(OutputError::NotAFolder { path: dir.display().to_string(), kind });
    if dir.as_os_str() == "-" {
        return not_a_folder("standard output");
    }
    if ends_in_dots(dir) {
        return not_a_folder("a path ending in `.` or `..` (name the folder itself: it is renamed)");
    }
    let (target, meta) = follow_links(dir)?;
    let Some(meta) = meta else {
        check_parents(&target)?;
        return Ok((target, false));
    };
    if !meta.is_dir() {
        return not_a_folder(kind_of(meta.file_type()));
    }
    let canonical = fs::canonicalize(&target).map_err(|e| unusable(&target, &e))?;
    let Some(parent) = canonical.parent() else { return not_a_folder("the root folder") };
    if std::env::current_dir().is_ok_and(|cwd| cwd.starts_with(&canonical)) {
        return not_a_folder("the current folder or one holding it");
    }
    if fs::metadata(parent).is_ok_and(|p| p.dev() != meta.dev()) {
        return not_a_folder("a mount point");
    }
    check_contents(dir, &target, Path::new(""), owned)?;
    Ok((target, true))
}

/// Whether `dir`'s last name, as written, is `.` or `..`: such a path cannot be renamed, so
/// the folder it means can never be swapped in (`out/.`, `out/x/..`).
fn ends_in_dots(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let bytes = dir.as_os_str().as_bytes();
    let trimmed = &bytes[..bytes.iter().rposition(|&b| b != b'/').map_or(0, |i| i + 1)];
    let last = trimmed.rsplit(|&b| b == b'/').next().unwrap_or(b"");
    last == b"." || last == b".."
}

/// Refuses the first entry below `root/rel` that `owned` does not accept.
fn check_contents(shown: &Path, root: &Path, rel: &Path, owned: Owned) -> Result<(), OutputError> {
    let here = root.join(rel);
    for entry in fs::read_dir(&here).map_err(|e| unusable(&here, &e))? {
        let entry = entry.map_err(|e| unusable(&here, &e))?;
        let name = entry.file_name();
        if name.to_string_lossy().starts_with(TEMP_PREFIX) {
            continue;
        }
        let rel = rel.join(&name);
        let ft = entry.file_type().map_err(|e| unusable(&root.join(&rel), &e))?;
        let accepted = (ft.is_dir() && rel.components().count() < MAX_DEPTH || ft.is_file()) && owned(&rel, ft.is_dir());
        if !accepted {
            let what = if ft.is_file() { "a file" } else { kind_of(ft) };
            return Err(OutputError::Foreign { folder: shown.display().to_string(), path: shown.join(&rel).display().to_string(), what });
        }
        if ft.is_dir() {
            check_contents(shown, root, &rel, owned)?;
        }
    }
    Ok(())
}

/// The folder a set replaces as a whole.
pub(super) struct WholeFolder {
    /// The folder as given: paths added under it go to `new`.
    shown: PathBuf,
    /// The folder after its own symbolic links.
    target: PathBuf,
    /// What it accepts, checked again at the swap.
    owned: Owned,
    /// The new folder beside it.
    new: TempTree,
}

impl OutputSet {
    /// A set whose files under `dir` replace `dir` as a whole at [`OutputSet::commit`]:
    /// they are written into a new folder beside it (created now), and then `dir` holds
    /// exactly them. `dir` must pass [`check_folder`]; paths outside it are written as by
    /// [`OutputSet::new`].
    ///
    /// ```
    /// use space_robot::OutputSet;
    /// let dir = tempfile::tempdir().unwrap();
    /// let out = dir.path().join("out");
    /// let owned: space_robot::Owned = |_, _| true;
    /// for name in ["old.txt", "new.txt"] {
    ///     let mut set = OutputSet::replacing_folder(&out, owned).unwrap();
    ///     set.add(&out.join(name), b"x".to_vec()).unwrap();
    ///     set.commit().unwrap();
    /// }
    /// let names: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    /// assert_eq!(names, ["new.txt"]);
    /// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1); // nothing beside it
    /// ```
    pub fn replacing_folder(dir: &Path, owned: Owned) -> Result<Self, OutputError> {
        let (target, exists) = locate(dir, owned)?;
        let mut set = Self::new();
        set.create_parents(&target)?;
        let new = TempTree::beside(&target)?;
        if exists {
            let mode = fs::metadata(&target).map_err(|e| unusable(&target, &e))?.permissions().mode();
            fs::set_permissions(&new.0, Permissions::from_mode(mode)).map_err(|e| io_error(dir, &e))?;
        }
        set.folder = Some(WholeFolder { shown: dir.into(), target, owned, new });
        Ok(set)
    }
}

impl WholeFolder {
    /// Where a file given as `path` is written: in the new folder when `path` lies under the
    /// replaced one (`None`: elsewhere).
    pub(super) fn staged_path(&self, path: &Path) -> Result<Option<PathBuf>, OutputError> {
        let Ok(rel) = path.strip_prefix(&self.shown) else { return Ok(None) };
        if rel.as_os_str().is_empty() || !rel.components().all(|c| matches!(c, Component::Normal(_))) {
            let message = format!("not a file name inside the output folder {}", self.shown.display());
            return Err(OutputError::Unusable { path: path.display().to_string(), message });
        }
        Ok(Some(self.new.0.join(rel)))
    }

    /// Puts the new folder in the old one's place and removes the old one.
    pub(super) fn swap(self) -> Result<(), OutputError> {
        let failed = |e: io::Error| io_error(&self.shown, &e);
        // Anything that appeared in the old folder since the check would be lost: refuse.
        let (_, exists) = locate(&self.shown, self.owned)?;
        // An empty folder, for the old one to be renamed onto.
        let old = if exists { Some(TempTree::beside(&self.target)?) } else { None };
        let live = registry();
        if let Some(o) = &old {
            fs::rename(&self.target, &o.0).map_err(failed)?;
        }
        if let Err(e) = fs::rename(&self.new.0, &self.target) {
            let restored = old.as_ref().is_none_or(|o| fs::rename(&o.0, &self.target).is_ok());
            drop(live);
            if let Some(o) = old.filter(|_| !restored) {
                o.keep(); // the old outputs stay, under the temporary name
            }
            return Err(failed(e));
        }
        drop(live);
        self.new.keep();
        drop(old); // removes the old folder
        Ok(())
    }
}

/// A temporary folder (and all it holds) in the registry, removed when dropped.
struct TempTree(PathBuf);

impl TempTree {
    /// An empty folder with a short temporary name beside `target`.
    fn beside(target: &Path) -> Result<Self, OutputError> {
        let parent = target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        // Held from creation to registration, so a signal sees every temporary folder.
        let mut live = registry();
        let dir = tempfile::Builder::new()
            .prefix(&temp_prefix(target))
            .permissions(Permissions::from_mode(0o777))
            .tempdir_in(parent)
            .map_err(|e| unusable(parent, &e))?
            .keep();
        live.trees.push(dir.clone());
        Ok(Self(dir))
    }

    /// Forgets the folder, leaving it where it is.
    fn keep(self) {
        registry().trees.retain(|t| *t != self.0);
        std::mem::forget(self);
    }
}

impl Drop for TempTree {
    fn drop(&mut self) {
        let mut live = registry();
        let _ = fs::remove_dir_all(&self.0);
        live.trees.retain(|t| *t != self.0);
    }
}
