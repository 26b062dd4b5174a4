//! One module per command: its flags and what it does, each through the crates.

pub mod audit;
pub mod bench;
pub mod bondgraph;
pub mod check;
pub mod compare;
pub mod export;
pub mod plan;
pub mod scenario;
pub mod simulate;
pub mod sweep;
