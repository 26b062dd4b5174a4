//! The integration tests of `audit`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml).

// Helpers shared by several test files (reached as `crate::common`).
mod common;

mod a_leaping_trajectory_is_audited_in_bounded_time;
mod a_touching_pair_is_a_contact_found_at_once;
mod an_obstacle_faster_than_the_samples_is_seen;
mod audit_between_samples;
mod audit_exact;
mod audit_hostile_input;
mod audit_reads_other_tools;
mod audit_self_collision;
mod audit_streaming;
mod bounds_change_no_figure;
mod closing_runs_cost_a_few_exact_distances;
mod the_audit_misses_nothing_brute_force_finds;
