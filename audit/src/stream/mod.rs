//! The audit fed one sample at a time, in bounded memory ([`StreamingAudit`]): each pair's
//! clearance at a sample (`sample.rs`), the window where samples that could set a pair's
//! least clearance wait (`least.rs`), the search between two samples of every pair the
//! certificate does not clear at once (`between.rs`).

mod between;
mod least;
mod sample;
mod streaming;

pub(crate) use streaming::Part;
pub use streaming::{MAX_TURN, MEDIAN_WINDOW, StreamingAudit};
