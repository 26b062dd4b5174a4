//! Everything a comparison leaves for people to look at: the stage plots ([`plots`]), the
//! animated arm ([`animation`]), the self-contained HTML page ([`page`]), the terminal summary ([`text_summary`]), the JSON documents
//! ([`json`]) and the folder that holds them with the CSVs ([`write_outputs`]).
//!
//! Certified here: axes that never clip silently, user strings escaped, outputs replaced
//! whole or not at all. Not certified: anything about the physics (the judge's).

pub mod animation;
pub mod axes;
pub mod figure;
pub mod format;
pub mod json;
pub mod page;
pub mod palette;
pub mod plots;
pub mod svg;
pub mod template;
mod text;
mod write;

pub use text::text_summary;

pub use write::{
    check_comparison_folder, comparison_set, is_comparison_output, stage_outputs, stage_outputs_with, write_comparison, write_outputs,
};
