//! The integration tests of `space-robot`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one. A new test file is a new `mod` line here
//! (`autotests = false` in Cargo.toml). One binary links the dependencies once instead of
//! once per file, which is most of the test build's time.

mod clearance_and_pseudo_distance;
mod csv_files_stream_the_same_bytes;
mod float_text_matches_display;
mod invalid_scenarios_are_refused;
mod kinematics_matches_paper;
mod obstacle_motion_is_bounded;
mod paper_links_cut_the_paper_arm;
