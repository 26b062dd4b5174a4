//! `xcheck check`: validate a scenario file.

use std::path::PathBuf;

use clap::Args;

use crate::context::{Ctx, say};
use crate::exit::Failure;

/// The flags of `xcheck check`.
#[derive(Args)]
pub struct CheckArgs {
    /// The scenario file.
    file: PathBuf,
}

/// Loads and validates the file, and says what it holds.
pub fn run(ctx: &Ctx, a: &CheckArgs) -> Result<i32, Failure> {
    let s = ctx.load(&a.file)?;
    let stages: Vec<&str> = s.stages.iter().map(|s| s.name.as_str()).collect();
    say!(
        ctx,
        "{}: valid scenario '{}' ({} links, {} obstacles, stages {})",
        a.file.display(),
        s.name,
        s.n_links(),
        s.obstacles.len(),
        stages.join(", ")
    );
    Ok(0)
}
