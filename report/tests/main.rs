//! The integration tests of `report`, gathered into one test binary (one module per claim
//! group; a new test file is a new `mod` line here, `autotests = false` in Cargo.toml).

mod harness_short_run;
mod report_escapes_user_strings;
mod report_leads_with_each_stages_verdict_and_tip_path;
mod report_plots_never_mislead;
