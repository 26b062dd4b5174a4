//! The integration tests of `xcheck`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

// The binary run with arguments, shared by the CLI tests (`crate::run_xcheck`).
mod run_xcheck;

mod a_campaign_with_a_failed_case_exits_3;
mod a_comparison_folder_is_replaced_whole_even_under_sigterm;
mod a_registered_model_reaches_every_command;
mod a_resumed_sweep_retries_failed_cases_when_asked;
mod an_output_never_replaces_an_input_or_another_output;
mod an_outside_runs_collision_verdict_is_its_own_rows;
mod audit_cli;
mod bad_flags_and_long_values_are_named_in_one_short_line;
mod bad_paths_columns_and_settings_are_refused_by_name;
mod bench_scale_reports_what_it_measured;
mod cli_contract;
mod compare_and_sweep_honour_the_limit_flag;
mod dev_and_normal_builds_share_features;
mod fast_obstacles_never_pass_as_clear;
mod hostile_scenarios_never_panic;
mod json_outputs_match_their_schemas;
mod long_names_and_raised_limits_fail_cleanly;
mod moving_obstacles_are_seen_and_avoided;
mod outputs_are_written_safely;
mod outside_runs_are_judged_like_models;
mod paper_stages_agree;
mod plans_do_not_depend_on_thread_count;
mod report_shows_the_convergence_study;
mod rhs_does_not_allocate;
mod rows_do_not_depend_on_thread_count;
mod scenario_links_cli;
mod stage_names_never_leave_the_output_folder;
mod stiff_scenarios_stop_in_bounded_time_naming_their_cause;
mod sweep_cli;
mod sweep_keys_have_one_spelling;
mod sweep_outputs_carry_provenance_and_match_their_schemas;
mod the_architecture_page_is_the_code;
