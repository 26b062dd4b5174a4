//! Guards the campaign's central promise: the same sweep gives byte-identical summaries
//! whatever the thread count and however it is sharded and merged (`summary.json` but for
//! its provenance: the command line and the time).

use crate::sweep_common;
use sweep_common::*;

use campaign::{Shard, merge};
use space_robot::provenance::BuildInfo;

#[test]
fn thread_counts_and_shard_layouts_give_the_same_summary() {
    let s = sweep(SIX);
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    let r1 = run(&s, &one, Shard::ALL, 1);
    assert_eq!((r1.ran, r1.records.len()), (6, 6));
    // Every case ran and was judged: a summary of not-run rows would be trivially equal.
    assert!(r1.records.iter().all(|r| r.stages[0].agree.is_some()), "{:?}", r1.records[0].stages[0].message);
    run(&s, &two, Shard::ALL, 2);
    for f in ["summary.csv", "summary.json", "summary.parquet"] {
        assert_eq!(summary_bytes(&one, f), summary_bytes(&two, f), "{f}: 1 thread vs 2");
    }
    // Three shards, one of them run on two threads, merged in a shuffled order.
    let shards: Vec<_> = (0..3).map(|k| tmp.path().join(format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let r = run(&s, d, Shard { index: k, count: 3 }, 1 + k % 2);
        assert_eq!(r.records.len(), 2, "shard {k} holds its own cases only");
        assert!(r.records.iter().all(|c| c.index % 3 == k));
    }
    let merged = tmp.path().join("merged");
    let order = vec![shards[2].clone(), shards[0].clone(), shards[1].clone()];
    let m = merge(&order, &merged, &Default::default(), &BuildInfo::library()).unwrap();
    assert_eq!(m.records.len(), 6);
    for f in ["summary.csv", "summary.json", "summary.parquet"] {
        assert_eq!(summary_bytes(&one, f), summary_bytes(&merged, f), "{f}: merged shards vs a single run");
    }
    // Two shards of four: the merge has fewer cases, and says so.
    let a = tmp.path().join("a");
    run(&s, &a, Shard { index: 1, count: 4 }, 1);
    let partial = merge(&[a], &tmp.path().join("partial"), &Default::default(), &BuildInfo::library()).unwrap();
    assert_eq!((partial.records.len(), partial.total), (2, 6));
}

#[test]
fn a_folder_of_another_sweep_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep(SIX);
    run(&s, tmp.path(), Shard { index: 0, count: 6 }, 1);
    let other = sweep(&SIX.replace("2500.0", "2600.0"));
    let e = campaign::run_campaign(&other, tmp.path(), Shard::ALL, &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("holds another sweep"), "{e}");
    let o = tmp.path().join("o");
    let oe = tmp.path().join("oe");
    run(&other, &o, Shard { index: 0, count: 6 }, 1);
    let e = campaign::merge(&[tmp.path().to_path_buf(), o], &oe, &Default::default(), &BuildInfo::library()).unwrap_err();
    assert!(e.to_string().contains("another sweep"), "{e}");
}
