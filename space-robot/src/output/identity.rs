//! Whether two paths of one command name one file, by file identity: the device and inode
//! of what a path names after following symbolic links, or, for a path that does not exist
//! yet, the identity of its deepest existing folder and the names below it. So a hard
//! link, a symbolic link (dangling too), `./a/../b` and an absolute path are all seen for
//! what they are. `-` and character devices (`/dev/null`) are streams, never replaced,
//! and take part in no check.

use std::ffi::OsString;
use std::fs;
use std::io;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Component, Path, PathBuf};

use super::{OutputError, follow_links, unusable};

/// What a command does with a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathRole {
    /// It reads the file.
    Input,
    /// It writes the file.
    Output,
    /// It writes files into the folder: nothing else of the command may lie in it.
    Folder,
}

/// Refuses, creating nothing, any two of `paths` (role, how the message names it, path)
/// that would clash: an output that is an input or another output, or anything inside (or
/// being) an output folder. Two inputs may be one file. The error names both paths.
///
/// ```
/// use space_robot::Classify;
/// use space_robot::PathRole::{Input, Output};
/// let dir = tempfile::tempdir().unwrap();
/// let a = dir.path().join("a.csv");
/// std::fs::write(&a, "t\n").unwrap();
/// let b = dir.path().join("b.csv");
/// std::os::unix::fs::symlink(&a, &b).unwrap();
/// let e = space_robot::check_paths(&[(Input, "the trajectory", &a), (Output, "--json", &b)]).unwrap_err();
/// assert!(e.is_bad_input() && e.to_string().contains("a.csv") && e.to_string().contains("b.csv"), "{e}");
/// ```
pub fn check_paths(paths: &[(PathRole, &str, &Path)]) -> Result<(), OutputError> {
    let mut seen: Vec<(PathRole, String, Location)> = Vec::new();
    for &(role, label, path) in paths {
        let Some(at) = Location::of(path)? else { continue };
        let shown = format!("{label} {}", path.display());
        for (r, s, l) in &seen {
            if let Some(reason) = clash(role, &at, *r, l) {
                return Err(OutputError::Clash { first: s.clone(), second: shown, reason });
            }
        }
        seen.push((role, shown, at));
    }
    Ok(())
}

/// Why a path of role `ra` at `a` and one of role `rb` at `b` cannot both be used.
fn clash(ra: PathRole, a: &Location, rb: PathRole, b: &Location) -> Option<&'static str> {
    use PathRole::{Folder, Input};
    let in_folder = (rb == Folder && a.within(b)) || (ra == Folder && b.within(a));
    if in_folder || (a.same(b) && (ra == Folder || rb == Folder)) {
        return Some(if ra == Input || rb == Input {
            "the input lies in the output folder, which the outputs would replace"
        } else {
            "one lies in the other's output folder; the outputs would replace each other"
        });
    }
    if a.same(b) && (ra != Input || rb != Input) {
        return Some(if ra == Input || rb == Input {
            "the same file; the output would replace the input"
        } else {
            "the same file; one output would replace the other"
        });
    }
    None
}

/// Where a path points: the identity (device, inode) of its deepest existing part, the
/// names below that (none when it exists), and the identities of every folder above.
#[derive(Debug)]
struct Location {
    base: (u64, u64),
    rest: Vec<OsString>,
    above: Vec<(u64, u64)>,
}

impl Location {
    /// `None` for `-` and for a character device.
    fn of(path: &Path) -> Result<Option<Self>, OutputError> {
        if path.as_os_str() == "-" {
            return Ok(None);
        }
        let (target, _) = follow_links(path)?;
        Self::of_target(path, &target, true)
    }

    /// The location of `target` (`path` after its links); `again`: look once more when the
    /// missing part held `.` or `..` (`new/../a.csv` is `a.csv`, which may exist).
    fn of_target(path: &Path, target: &Path, again: bool) -> Result<Option<Self>, OutputError> {
        let parts: Vec<Component> = target.components().collect();
        for k in (0..=parts.len()).rev() {
            let base: PathBuf = if k == 0 { PathBuf::from(".") } else { parts[..k].iter().collect() };
            let meta = match fs::metadata(&base) {
                Ok(m) => m,
                Err(e) if matches!(e.kind(), io::ErrorKind::NotFound | io::ErrorKind::NotADirectory) => continue,
                Err(e) => return Err(unusable(&base, &e)),
            };
            if k == parts.len() && meta.file_type().is_char_device() {
                return Ok(None);
            }
            let rest = names_below(&parts[k..]);
            if again && rest.len() != parts.len() - k {
                return Self::of_target(path, &base.join(rest.iter().collect::<PathBuf>()), false);
            }
            let canonical = fs::canonicalize(&base).map_err(|e| unusable(&base, &e))?;
            let above = canonical.ancestors().skip(1).filter_map(|d| fs::metadata(d).ok()).map(|m| (m.dev(), m.ino())).collect();
            return Ok(Some(Self { base: (meta.dev(), meta.ino()), rest, above }));
        }
        Err(OutputError::Unusable { path: path.display().to_string(), message: "no part of it exists, not even `.`".into() })
    }

    fn same(&self, o: &Self) -> bool {
        self.base == o.base && self.rest == o.rest
    }

    /// Whether this lies strictly inside the folder at `folder`.
    fn within(&self, folder: &Self) -> bool {
        if folder.rest.is_empty() {
            (self.base == folder.base && !self.rest.is_empty()) || self.above.contains(&folder.base)
        } else {
            self.base == folder.base && self.rest.len() > folder.rest.len() && self.rest.starts_with(&folder.rest)
        }
    }
}

/// The names of a path's missing part, `.` dropped and `..` taking back a name (nothing
/// there exists, so no link can make `..` mean anything else).
fn names_below(parts: &[Component]) -> Vec<OsString> {
    let mut out: Vec<OsString> = Vec::new();
    for c in parts {
        match c {
            Component::CurDir => {}
            Component::ParentDir if out.last().is_some_and(|l| l != "..") => {
                out.pop();
            }
            c => out.push(c.as_os_str().to_owned()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::PathRole::{Folder, Input, Output};
    use super::*;

    fn refused(paths: &[(PathRole, &str, &Path)]) -> bool {
        check_paths(paths).is_err()
    }

    #[test]
    fn a_hard_link_and_a_dangling_symlink_are_the_file_they_name() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b, h) = (dir.path().join("a.csv"), dir.path().join("b.csv"), dir.path().join("h.csv"));
        std::os::unix::fs::symlink("a.csv", &b).unwrap();
        assert!(refused(&[(Output, "--out", &a), (Output, "--json", &b)]), "a dangling link to a new file");
        fs::write(&a, "x").unwrap();
        fs::hard_link(&a, &h).unwrap();
        assert!(refused(&[(Input, "in", &a), (Output, "--json", &h)]), "a hard link");
        assert!(refused(&[(Output, "--out", &dir.path().join("x/../a.csv")), (Output, "--json", &a)]));
        assert!(!refused(&[(Input, "in", &a), (Input, "--columns", &h)]), "two inputs may be one file");
        assert!(!refused(&[(Output, "--out", &a), (Output, "--json", &dir.path().join("c.csv"))]));
        assert!(!refused(&[(Output, "--out", Path::new("/dev/null")), (Output, "--json", Path::new("/dev/null"))]));
    }

    #[test]
    fn nothing_may_lie_in_an_output_folder_existing_or_not() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("D");
        let inside = d.join("I/rigid.csv");
        assert!(refused(&[(Folder, "--out", &d), (Output, "--json", &inside)]), "D new");
        assert!(!refused(&[(Folder, "--out", &d), (Output, "--json", &dir.path().join("Dx/r.json"))]));
        fs::create_dir_all(d.join("I")).unwrap();
        fs::write(&inside, "x").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&d, &link).unwrap();
        assert!(refused(&[(Folder, "--out", &link), (Output, "--json", &inside)]), "D through a link");
        assert!(refused(&[(Input, "--scenario", &inside), (Folder, "--out", &d)]), "an input inside");
        assert!(!refused(&[(Folder, "--out", &d.join("I")), (Input, "--scenario", &d.join("s.toml"))]));
    }
}
