//! Guards resuming: a rerun into the same folder runs only the missing cases, leaves the
//! finished records untouched, and gives the summary of a fresh single run.

use crate::sweep_common;
use sweep_common::*;

use campaign::{Shard, record_path};

#[test]
fn a_rerun_skips_finished_cases_and_gives_the_same_summary() {
    let s = sweep(SIX);
    let tmp = tempfile::tempdir().unwrap();
    let fresh = tmp.path().join("fresh");
    run(&s, &fresh, Shard::ALL, 2);
    let dir = tmp.path().join("resumed");
    // An interrupted campaign: only half the cases done.
    let first = run(&s, &dir, Shard { index: 0, count: 2 }, 1);
    assert_eq!(first.ran, 3);
    let kept = record_path(&dir, &s.case(2).id);
    let before = std::fs::read(&kept).unwrap();
    // A record lost (e.g. a node died before its rename): that case runs again.
    std::fs::remove_file(record_path(&dir, &s.case(4).id)).unwrap();
    let second = run(&s, &dir, Shard::ALL, 2);
    assert_eq!((second.skipped, second.ran), (2, 4));
    // The record of a skipped case is untouched: its wall times would differ if rerun.
    assert_eq!(std::fs::read(&kept).unwrap(), before);
    let third = run(&s, &dir, Shard::ALL, 1);
    assert_eq!((third.skipped, third.ran), (6, 0));
    assert_eq!(bytes(&dir, "summary.csv"), bytes(&fresh, "summary.csv"));
    assert_eq!(bytes(&dir, "summary.parquet"), bytes(&fresh, "summary.parquet"));
}
