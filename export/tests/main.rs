//! The integration tests of `export`, gathered into one test binary: one module per claim
//! group, each in its own file beside this one, helpers in `common` (`autotests = false`).

mod common;
mod export_refuses_what_a_file_cannot_carry;
mod hostile_scenarios_export_intact;
mod mjcf_reads_back;
mod urdf_reads_back;
