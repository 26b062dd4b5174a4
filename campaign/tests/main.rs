//! The integration tests of `campaign`, gathered into one test binary (one module per claim
//! group; a new test file is a new `mod` line here, `autotests = false` in Cargo.toml).

// Helpers shared by several test files (reached as `crate::sweep_common`).
mod sweep_common;
mod sweep_file_errors_name_key_and_value;
mod sweep_is_deterministic_across_threads_and_shards;
mod sweep_maps_show_misses_least_clearance_and_the_paper;
mod sweep_normal_draws_are_the_same_on_every_platform;
mod sweep_numbers_read_back_bit_for_bit;
mod sweep_page_links_only_case_reports_that_exist;
mod sweep_parquet_reads_back;
mod sweep_records_invalid_and_diverging_cases;
mod sweep_resume_skips_done_cases;
mod sweep_shares_runs_between_cases;
