//! The paths every command reads and writes: claimed before anything runs (an output never
//! replaces an input, another output or what is not a regular file), `-` for standard
//! output, JSON documents written whole.

use std::path::Path;

use space_robot::PathRole;

use crate::context::{Ctx, say};
use crate::exit::{Failure, classed};

/// `-`: the output goes to standard output, which then carries nothing else of ours.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Refuses, before anything runs, an output that is an input or another output, or any path
/// inside an output folder, by file identity ([`space_robot::check_paths`]). Every command
/// passes every path it reads and writes.
pub fn claim_paths(paths: &[(PathRole, &str, Option<&Path>)]) -> Result<(), Failure> {
    let given: Vec<(PathRole, &str, &Path)> = paths.iter().filter_map(|&(r, l, p)| Some((r, l, p?))).collect();
    space_robot::check_paths(&given).map_err(classed)
}

/// Checks an output target up front; `-` takes standard output from the human text.
pub fn claim_target(ctx: &Ctx, path: &Path) -> Result<(), Failure> {
    space_robot::check_target(path).map_err(classed)?;
    if is_stdout(path) {
        ctx.take_stdout();
    }
    Ok(())
}

/// Writes a JSON document to `path` (`-`: standard output) and says so on a file.
pub fn write_json<T: serde::Serialize>(ctx: &Ctx, path: &Path, doc: &T) -> Result<(), Failure> {
    space_robot::write_file(path, report::json::to_json(doc).as_bytes()).map_err(classed)?;
    if !is_stdout(path) {
        say!(ctx, "wrote {}", path.display());
    }
    Ok(())
}
