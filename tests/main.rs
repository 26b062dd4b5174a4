//! The integration tests of `xcheck`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod audit_cli;
mod bench_scale_reports_what_it_measured;
mod cli_contract;
mod dev_and_normal_builds_share_features;
mod hostile_scenarios_never_panic;
mod json_outputs_match_their_schemas;
mod moving_obstacles_are_seen_and_avoided;
mod outputs_are_written_safely;
mod paper_stages_agree;
mod plans_do_not_depend_on_thread_count;
mod report_shows_the_convergence_study;
mod rhs_does_not_allocate;
mod rows_do_not_depend_on_thread_count;
mod scenario_links_cli;
mod sweep_cli;
