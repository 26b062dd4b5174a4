//! The writer's unit tests.

use super::*;
use crate::Classify;
use std::fs::Permissions;

fn temps_in(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(TEMP_PREFIX))
        .collect()
}

#[test]
fn a_regular_file_is_replaced_whole_keeping_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.csv");
    fs::write(&p, "old contents, longer than the new").unwrap();
    fs::set_permissions(&p, Permissions::from_mode(0o640)).unwrap();
    write_file(&p, b"new").unwrap();
    assert_eq!(fs::read(&p).unwrap(), b"new");
    assert_eq!(fs::metadata(&p).unwrap().permissions().mode() & 0o777, 0o640);
    assert!(temps_in(dir.path()).is_empty());
}

#[test]
fn missing_folders_are_created_and_removed_again_on_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut set = OutputSet::new();
    set.add(&dir.path().join("x/y/a.txt"), b"a".to_vec()).unwrap();
    assert!(dir.path().join("x/y").is_dir());
    let e = set.add(&dir.path().join("x"), b"b".to_vec()).unwrap_err();
    assert!(matches!(e, OutputError::NotAFile { kind: "a directory", .. }), "{e}");
    drop(set);
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0, "the set left something");
}

#[test]
fn a_file_as_folder_is_bad_input_and_check_target_agrees() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("file");
    fs::write(&f, "x").unwrap();
    let p = f.join("a.csv");
    let e = write_file(&p, b"a").unwrap_err();
    assert!(e.is_bad_input(), "{e}");
    assert!(check_target(&p).is_err());
    assert!(check_target(&dir.path().join("new/deeper/a.csv")).is_ok());
    assert!(!dir.path().join("new").exists(), "check_target created something");
    assert!(check_target(dir.path()).unwrap_err().to_string().contains("is a directory"));
    assert_eq!(fs::read(&f).unwrap(), b"x");
}

#[test]
fn a_symlink_loop_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    std::os::unix::fs::symlink("b", &a).unwrap();
    std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
    let e = write_file(&a, b"x").unwrap_err();
    assert!(e.to_string().contains("symbolic links"), "{e}");
}

#[test]
fn a_dangling_symlink_gets_its_target_created() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("sub/target.csv", &link).unwrap();
    write_file(&link, b"data").unwrap();
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(fs::read(dir.path().join("sub/target.csv")).unwrap(), b"data");
}

#[test]
fn a_committed_set_leaves_no_record() {
    let dir = tempfile::tempdir().unwrap();
    let mut set = OutputSet::new();
    set.add(&dir.path().join("n/a.txt"), b"a".to_vec()).unwrap();
    set.add(&dir.path().join("n/b.txt"), b"b".to_vec()).unwrap();
    let written = set.commit().unwrap();
    assert_eq!(written, [dir.path().join("n/a.txt"), dir.path().join("n/b.txt")]);
    let live = registry();
    assert!(!live.dirs.iter().any(|d| d.starts_with(dir.path())));
    assert!(!live.files.iter().any(|f| f.starts_with(dir.path())));
}

proptest::proptest! {
    // Each case syncs up to five files; 64 cases keep this near a second.
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Whatever the bytes and however many files, a committed set holds exactly them and
    /// no temporary file; an uncommitted one leaves the folder as it was.
    #[test]
    fn a_set_writes_exactly_its_bytes(files in proptest::collection::vec(proptest::collection::vec(proptest::num::u8::ANY, 0..2000), 1..6), commit: bool) {
        let dir = tempfile::tempdir().unwrap();
        let mut set = OutputSet::new();
        for (i, bytes) in files.iter().enumerate() {
            set.add(&dir.path().join(format!("d{}/f{i}.bin", i % 2)), bytes.clone()).unwrap();
        }
        if commit {
            set.commit().unwrap();
            for (i, bytes) in files.iter().enumerate() {
                proptest::prop_assert_eq!(&fs::read(dir.path().join(format!("d{}/f{i}.bin", i % 2))).unwrap(), bytes);
            }
            for d in ["d0", "d1"].iter().map(|d| dir.path().join(d)).filter(|d| d.exists()) {
                proptest::prop_assert!(temps_in(&d).is_empty());
            }
        } else {
            drop(set);
            proptest::prop_assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        }
    }
}

/// Threads writing different contents to one path: every write succeeds and every read
/// sees one whole content. A fixed temporary name (the old writer) fails this at once: a
/// writer's rename finds its temporary file already renamed away by another.
#[test]
fn concurrent_writers_never_mix() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("shared.csv");
    let contents: Vec<Vec<u8>> = (0..4u8).map(|k| vec![b'a' + k; 64 * 1024 + usize::from(k) * 1000]).collect();
    write_file(&p, contents[0].as_slice()).unwrap();
    std::thread::scope(|s| {
        for c in &contents {
            let p = &p;
            s.spawn(move || {
                for _ in 0..50 {
                    write_file(p, c.as_slice()).unwrap();
                }
            });
        }
        s.spawn(|| {
            for _ in 0..200 {
                let got = fs::read(&p).unwrap();
                assert!(contents.contains(&got), "a mixed file of {} bytes", got.len());
            }
        });
    });
    assert!(contents.contains(&fs::read(&p).unwrap()));
    assert!(temps_in(dir.path()).is_empty());
}

/// Every entry of `dir` (names, sorted).
fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A 250-byte name leaves no room for the old temporary name (`.partial-` + the name + a
/// dot + 6 random characters = 266 bytes, over NAME_MAX = 255).
#[test]
fn a_250_byte_name_is_written_and_so_is_a_folder_of_that_name() {
    let dir = tempfile::tempdir().unwrap();
    let name = format!("{}.csv", "n".repeat(246));
    assert_eq!(name.len(), 250);
    write_file(&dir.path().join(&name), b"t\n0\n").unwrap();
    assert_eq!(fs::read(dir.path().join(&name)).unwrap(), b"t\n0\n");
    let folder = dir.path().join("d".repeat(250));
    for round in 0..2 {
        let mut set = OutputSet::replacing_folder(&folder, |_, _| true).unwrap();
        set.add(&folder.join(&name), vec![b'0' + round]).unwrap();
        set.commit().unwrap();
    }
    assert_eq!(fs::read(folder.join(&name)).unwrap(), b"1");
    assert_eq!(names_in(dir.path()), ["d".repeat(250), name]);
}

const CSV_ONLY: Owned = |rel, is_dir| is_dir || rel.extension().is_some_and(|e| e == "csv");

#[test]
fn a_replaced_folder_holds_exactly_the_new_set_and_an_uncommitted_one_the_old() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let write = |names: &[&str], commit: bool| {
        let mut set = OutputSet::replacing_folder(&out, CSV_ONLY).unwrap();
        for n in names {
            set.add(&out.join(n), n.as_bytes().to_vec()).unwrap();
        }
        if commit {
            set.commit().unwrap();
        }
    };
    write(&["I/a.csv", "b.csv"], true);
    write(&["J/a.csv"], false); // dropped: the old set stays
    assert_eq!(names_in(&out), ["I", "b.csv"]);
    write(&["J/a.csv"], true);
    assert_eq!(names_in(&out), ["J"]);
    assert_eq!(fs::read(out.join("J/a.csv")).unwrap(), b"J/a.csv");
    assert_eq!(names_in(dir.path()), ["out"], "a temporary folder was left");
    let live = registry();
    assert!(!live.trees.iter().chain(&live.dirs).chain(&live.files).any(|p| p.starts_with(dir.path())));
}

#[test]
fn a_folder_holding_what_its_command_does_not_write_is_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    fs::create_dir_all(out.join("I")).unwrap();
    fs::write(out.join("I/a.csv"), "old").unwrap();
    fs::write(out.join("I/.partial-a.csv.x1y2z3"), "a killed run's").unwrap();
    assert!(check_folder(&out, CSV_ONLY).is_ok());
    std::os::unix::fs::symlink("/etc/hostname", out.join("I/link.csv")).unwrap();
    let e = OutputSet::replacing_folder(&out, CSV_ONLY).err().expect("a link inside is refused");
    assert!(matches!(&e, OutputError::Foreign { what: "a symbolic link", .. }) && e.to_string().contains("link.csv"), "{e}");
    fs::remove_file(out.join("I/link.csv")).unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let e = check_folder(&out, CSV_ONLY).unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("notes.txt"), "{e}");
    assert_eq!(names_in(&out), ["I", "notes.txt"]);
    assert_eq!(names_in(dir.path()), ["out"]);
    let file = dir.path().join("file");
    fs::write(&file, "x").unwrap();
    assert!(matches!(check_folder(&file, CSV_ONLY), Err(OutputError::NotAFolder { kind: "a regular file", .. })));
    assert!(check_folder(Path::new("."), CSV_ONLY).is_err(), "the current folder");
}

#[test]
fn a_linked_folder_is_replaced_where_it_is_and_the_link_stays() {
    let dir = tempfile::tempdir().unwrap();
    let (real, link) = (dir.path().join("real"), dir.path().join("link"));
    fs::create_dir(&real).unwrap();
    fs::set_permissions(&real, Permissions::from_mode(0o750)).unwrap();
    fs::write(real.join("old.csv"), "old").unwrap();
    std::os::unix::fs::symlink("real", &link).unwrap();
    let mut set = OutputSet::replacing_folder(&link, CSV_ONLY).unwrap();
    set.add(&link.join("new.csv"), b"new".to_vec()).unwrap();
    assert_eq!(set.commit().unwrap(), [link.join("new.csv")]);
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(names_in(&real), ["new.csv"]);
    assert_eq!(fs::metadata(&real).unwrap().permissions().mode() & 0o777, 0o750, "the folder keeps its mode");
    assert_eq!(names_in(dir.path()), ["link", "real"]);
}
