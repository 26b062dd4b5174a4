//! Validation campaigns (`xcheck sweep`): a sweep file names a base scenario, the stages,
//! the models, the tolerances and the varied keys; every case is run, judged and audited
//! like `xcheck compare` (without plots) and leaves one record; the summaries (CSV, JSON,
//! Parquet, HTML with pictures) are rebuilt from the records in case order, so threads,
//! shards and resumes cannot change them.
//!
//! ```no_run
//! use campaign::{Shard, Sweep, run_campaign};
//! let sweep = Sweep::from_file("examples/hexagon-grid.toml".as_ref(), &Default::default()).unwrap();
//! let report = run_campaign(&sweep, "out/hexagon".as_ref(), Shard::ALL, &|_, _| {}).unwrap();
//! println!("{} of {} cases recorded", report.records.len(), report.total);
//! ```

mod campaign;
mod cases;
mod file;
mod html;
mod maps;
mod parquet;
mod record;
mod resolve;
mod run;
mod share;
mod summary;
mod vary;

pub use campaign::{CampaignReport, RunOptions, Shard, merge, read_manifest, record_path, refresh_page, run_campaign, write_summaries};
pub use cases::{Case, SplitMix64, as_number, case, case_count, fnv1a, format_value};
pub use file::{EXAMPLE, Grid, MAX_CASES, ModelKnobs, Normal, Range, Spread, SweepError, SweepFile, ToleranceSettings, Vary, load_base};
pub use html::{Picture, page, pictures};
pub use parquet::to_parquet;
pub use record::{CaseRecord, ModelRecord, PairRecord, StageRecord, Status, VariedValue, Verdict};
pub use resolve::{Manifest, SETTINGS_KEYS, SETTINGS_PREFIX, Sweep, same_build};
pub use run::{case_models, plan_stage, run_case, run_case_with, stage_record};
pub use share::{CaseRuns, MAX_SHARED_RUNS, RunCache, knobs_key, run_key};
pub use summary::{Cell, Kind, Table, number, timings_csv};
pub use vary::{canonical_key, check_key, set_key};

/// The JSON Schema of each campaign document, by file stem: `sweep`, `sweep-case`,
/// `sweep-summary`.
pub fn schemas() -> Vec<(&'static str, schemars::Schema)> {
    vec![
        ("sweep", schemars::schema_for!(Manifest)),
        ("sweep-case", schemars::schema_for!(CaseRecord)),
        report::json::schema_of::<&'static Table>("sweep-summary"),
    ]
}
