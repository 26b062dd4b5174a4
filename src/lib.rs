//! The `xcheck` command line as a library: [`run`] takes the arguments and returns the exit
//! code, so the binary and the Python package's `xcheck.main` run the same code.

mod cli;
mod outputs;
mod sweep_cli;

pub use cli::run;

/// Every JSON document's schema as pretty text, by file name (`report.schema.json`, …):
/// the report's, the studies' and the campaign's (docs/schemas holds them).
pub fn schema_files() -> Vec<(String, String)> {
    let mut all = report::json::schemas();
    all.extend(studies::schemas());
    all.extend(campaign::schemas());
    report::json::schema_files(all)
}
