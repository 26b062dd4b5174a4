//! Guards the shared runs (issue 26): cases whose model inputs are equal share each model's
//! run, and nothing a case records but its wall times and the reuse changes: rows restated
//! from a run without obstacles are bit for bit those of the case's own run, and the
//! summaries are the same bytes with sharing on and off, whatever the threads and shards.

use crate::sweep_common;
use sweep_common::*;

use campaign::{CaseRuns, RunCache, RunOptions, Shard, Sweep, run_campaign};
use judge::RunSource;
use space_robot::run::NoProgress;

/// Runs `sweep` into `dir` with sharing on or off.
fn run_with(sweep: &Sweep, dir: &std::path::Path, shard: Shard, threads: usize, share: bool) -> campaign::CampaignReport {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let options = RunOptions { shard, retry_failed: false, share };
    pool.install(|| run_campaign(sweep, dir, options, &|_, _| {})).expect("the campaign runs")
}

#[test]
fn shared_runs_give_every_model_the_rows_of_its_own_run() {
    let s = sweep(SIX);
    let cases: Vec<_> = (0..s.case_count()).map(|i| s.case(i)).collect();
    let cache = RunCache::plan(&s, &cases);
    // Three hexagon positions per gain: one key per model and gain.
    assert_eq!(cache.shared_keys(), 2 * s.models.len());
    for c in &cases {
        let (scenario, knobs) = s.scenario_of(c).unwrap();
        let runs = CaseRuns::of_case(Some(&cache), &s, c, &knobs);
        let params = scenario.stage("I").unwrap();
        for sim in campaign::case_models(&s.registry, &s.models, &knobs, &s.limits) {
            let own = sim.run(&scenario, params, &NoProgress).unwrap();
            let shared = runs.run(&*sim, &scenario, params, &NoProgress).unwrap();
            assert_eq!(own.trajectory.rows.len(), shared.trajectory.rows.len());
            // Debug prints every number in its shortest round-trip form, -0 apart from 0.
            assert_eq!(format!("{:?}", own.trajectory), format!("{:?}", shared.trajectory), "case {} model {}", c.id, sim.id());
            assert_eq!(own.trajectory.to_csv().unwrap(), shared.trajectory.to_csv().unwrap());
        }
    }
}

#[test]
fn summaries_are_identical_with_sharing_on_and_off() {
    let s = sweep(SIX);
    let tmp = tempfile::tempdir().unwrap();
    let off = tmp.path().join("off");
    let r = run_with(&s, &off, Shard::ALL, 1, false);
    assert!(r.records.iter().all(|r| r.stages[0].agree.is_some()), "{:?}", r.records[0].stages[0].message);
    assert!(bytes(&off, "timings.csv").ends_with(b",own\n"));
    let mut folders = vec![];
    for threads in [1, 2] {
        let on = tmp.path().join(format!("on{threads}"));
        let r = run_with(&s, &on, Shard::ALL, threads, true);
        let reused = r.records.iter().flat_map(|r| &r.stages[0].models).filter(|m| m.run_of.is_some()).count();
        // Each gain's first case runs the three models, its two others reuse them.
        assert_eq!(reused, 2 * 2 * s.models.len(), "{threads} threads");
        folders.push(on);
    }
    let shards: Vec<_> = (0..2).map(|k| tmp.path().join(format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        run_with(&s, d, Shard { index: k, count: 2 }, 2, true);
    }
    let merged = tmp.path().join("merged");
    campaign::merge(&shards, &merged, &Default::default(), &space_robot::provenance::BuildInfo::library()).unwrap();
    folders.push(merged);
    for f in ["summary.csv", "summary.json", "summary.parquet"] {
        for on in &folders {
            assert_eq!(summary_bytes(&off, f), summary_bytes(on, f), "{f}: sharing off vs {}", on.display());
        }
    }
}

#[test]
fn timings_name_the_case_whose_run_was_reused() {
    let s = sweep(SIX);
    let tmp = tempfile::tempdir().unwrap();
    let r = run_with(&s, tmp.path(), Shard::ALL, 1, true);
    let timings = String::from_utf8(bytes(tmp.path(), "timings.csv")).unwrap();
    let mut lines = timings.lines();
    assert_eq!(lines.next(), Some("case,id,stage,model,wall_time_s,run_of"));
    let ids: Vec<&str> = r.records.iter().map(|r| r.id.as_str()).collect();
    let mut owners = std::collections::BTreeSet::new();
    for line in lines {
        let of = line.rsplit(',').next().unwrap();
        assert!(of == "own" || ids.contains(&of), "{line}");
        if of != "own" {
            owners.insert(of.to_string());
        }
    }
    // One thread runs the cases in order: each gain's first case (0 and 1) runs, the rest reuse.
    assert_eq!(owners.into_iter().collect::<Vec<_>>(), vec![ids[0].to_string(), ids[1].to_string()]);
}
