//! Small campaigns shared by the sweep tests (2 s of stage I: a case costs tens of ms).
#![allow(dead_code)]

use std::path::Path;

use campaign::{CampaignReport, Shard, Sweep, SweepFile, run_campaign};

/// The sweep of `text` over the paper scenario cut to its stage I and 2 s.
pub fn sweep(text: &str) -> Sweep {
    let file = SweepFile::from_toml_str(text).expect("the test sweep parses");
    let mut base = space_robot::Scenario::paper();
    base.stages.truncate(1);
    base.duration = 2.0;
    Sweep::new(file, base, &Default::default()).expect("the test sweep is valid")
}

/// Six cases: the hexagon's x on a 3-point grid, two tip gains, 2 s of stage I, all models.
pub const SIX: &str = r#"
name = "six"
base = "paper"
stages = ["I"]
[[vary]]
key = "obstacles.hexagon.center[0]"
grid = { from = 0.8, to = 1.0, steps = 3 }
[[vary]]
key = "tip_pid.kp"
values = [2500.0, 3000.0]
"#;

/// Runs `sweep` into `dir` on a pool of `threads`.
pub fn run(sweep: &Sweep, dir: &Path, shard: Shard, threads: usize) -> CampaignReport {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| run_campaign(sweep, dir, shard, &|_, _| {})).expect("the campaign runs")
}

/// What must not depend on how a campaign was run: the bytes of `dir/name`, for
/// `summary.json` without its provenance (the command line and the time of the run).
pub fn summary_bytes(dir: &Path, name: &str) -> Vec<u8> {
    if name != "summary.json" {
        return bytes(dir, name);
    }
    let mut v: serde_json::Value = serde_json::from_slice(&bytes(dir, name)).expect("summary.json is JSON");
    assert!(v.as_object_mut().and_then(|o| o.remove("provenance")).is_some(), "summary.json has no provenance");
    serde_json::to_vec(&v).unwrap()
}

/// The bytes of `dir/name`.
pub fn bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}/{name}: {e}", dir.display()))
}
