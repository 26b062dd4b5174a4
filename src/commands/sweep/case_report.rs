//! `xcheck sweep report DIR CASE`: one case's full compare report, `DIR/reports/ID/`.

use std::path::Path;

use campaign::Sweep;
use indicatif::ProgressBar;

use crate::context::{Ctx, say};
use crate::exit::{Failure, bad_msg, classed};

/// Writes the full compare report of one case of the campaign folder `dir`.
pub fn run(ctx: &Ctx, dir: &Path, case: &str) -> Result<i32, Failure> {
    let bad = bad_msg;
    let manifest = campaign::read_manifest(dir)
        .map_err(classed)?
        .ok_or_else(|| bad(format!("{}: has no sweep.json: not a campaign folder", dir.display())))?;
    let sweep = Sweep::from_manifest(&manifest, &ctx.setup, &crate::context::build_info()).map_err(classed)?;
    let n = sweep.case_count();
    let index = match case.parse::<usize>() {
        Ok(i) => i,
        Err(_) => case
            .split('-')
            .next()
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or_else(|| bad(format!("CASE = {case}: expected a case id (000042-1a2b3c4d) or an index")))?,
    };
    if index >= n {
        return Err(bad(format!("CASE = {case}: the sweep has cases 0..{n}")));
    }
    let c = sweep.case(index);
    if case.contains('-') && c.id != case {
        return Err(bad(format!("CASE = {case}: no such case; case {index} is {}", c.id)));
    }
    let (scenario, knobs) = sweep.scenario_of(&c).map_err(|m| bad(format!("case {}: {m}", c.id)))?;
    let mut s = scenario;
    for st in &sweep.stages {
        match campaign::plan_stage(&s, st, &sweep.registry, &sweep.limits) {
            Ok(Some(planned)) => s = planned,
            Ok(None) => {}
            Err((_, m)) => return Err(Failure::Negative(anyhow::anyhow!("case {}, stage {st}: {m}", c.id))),
        }
    }
    let opts = judge::CompareOptions {
        models: campaign::case_models(&sweep.registry, &sweep.models, &knobs, ctx.limits()),
        tolerances: sweep.file.tolerances.tolerances(),
        limits: *ctx.limits(),
        ..Default::default()
    };
    let pb = if ctx.quiet { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    pb.set_message(format!("case {}", c.id));
    let results = judge::compare_all(&s, Some(&sweep.stages), &opts, &|_, _, _| pb.tick());
    pb.finish_and_clear();
    let results = results.map_err(|e| Failure::Runtime(e.into()))?;
    if ctx.human() {
        crate::context::out(format_args!("{}", report::text_summary(&results)))?;
    }
    let out = dir.join("reports").join(&c.id);
    let files = report::write_outputs(&out, &s, &results).map_err(classed)?;
    let page = campaign::refresh_page(&sweep, dir).map_err(classed)?;
    say!(ctx, "wrote {} files; open {} (linked from {})", files.len(), out.join("report.html").display(), page.display());
    Ok(judge::exit_code(&results))
}
