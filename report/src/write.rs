//! Writing a comparison's outputs: `DIR/<stage>/<model>.csv`, the plots (PNG and SVG)
//! beside them, `DIR/report.json` and `DIR/report.html` (and the binary's `plans.json`),
//! all through one [`OutputSet`]: nothing is in place until every file is rendered and
//! staged. [`comparison_set`] replaces `DIR` as a whole: a reader (or a signal) sees the
//! old run's complete folder or the new run's, never files of both.
//! Stage names and model ids become file names only through [`space_robot::file_name_part`].

use std::path::{Path, PathBuf};

use space_robot::provenance::Provenance;
use space_robot::{Model, OutputSet, Scenario};

use judge::CompareError;
use judge::StageResult;

/// Writes every output of `results` under `dir`, all or nothing, and returns the paths
/// written.
/// Their provenance is [`Provenance::library`]; the binary passes its own to
/// [`stage_outputs_with`].
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = comparison_set(dir)?;
    stage_outputs(&mut set, dir, scenario, results)?;
    Ok(set.commit()?)
}

/// Writes everything a comparison leaves in `dir`, all or nothing: [`stage_outputs_with`]
/// and, when stages were planned, `plans.json` (how each schedule was chosen). Returns the
/// paths written.
pub fn write_comparison(
    dir: &Path,
    scenario: &Scenario,
    results: &[StageResult],
    provenance: &Provenance,
    extra: &[crate::page::ExtraFigure],
    plans: &[engine::planner::Plan],
) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = comparison_set(dir)?;
    stage_outputs_with(&mut set, dir, scenario, results, provenance, extra)?;
    if !plans.is_empty() {
        let doc = crate::json::Document::new(provenance, crate::json::Plans { plans });
        set.add(&dir.join("plans.json"), doc.to_json().into_bytes())?;
    }
    Ok(set.commit()?)
}

/// A set that replaces the comparison folder `dir` as a whole ([`OutputSet::replacing_folder`]):
/// `dir` may be missing or hold only a comparison's outputs ([`is_comparison_output`]).
pub fn comparison_set(dir: &Path) -> Result<OutputSet, CompareError> {
    Ok(OutputSet::replacing_folder(dir, is_comparison_output)?)
}

/// Checks, creating nothing, that [`comparison_set`] would accept `dir`: for refusing a
/// bad `--out` before the runs.
pub fn check_comparison_folder(dir: &Path) -> Result<(), CompareError> {
    Ok(space_robot::check_folder(dir, is_comparison_output)?)
}

/// What a comparison folder holds (`rel` relative to it): `report.json`, `report.html` and
/// `plans.json`; stage folders (named as [`space_robot::file_name_part`] names them); in
/// them CSV, SVG and PNG files.
///
/// ```
/// use std::path::Path;
/// assert!(report::is_comparison_output(Path::new("I/rigid.csv"), false));
/// assert!(!report::is_comparison_output(Path::new("notes.txt"), false));
/// assert!(!report::is_comparison_output(Path::new("report.html"), true));
/// ```
pub fn is_comparison_output(rel: &Path, is_dir: bool) -> bool {
    let depth = rel.components().count();
    let ext = rel.extension().and_then(|e| e.to_str());
    match (depth, is_dir) {
        (1, false) => rel.to_str().is_some_and(|n| matches!(n, "report.json" | "report.html" | "plans.json")),
        // A stage folder's name is a stage name made a file name part (no dot).
        (1, true) => rel.to_str().is_some_and(|n| space_robot::file_name_part(n) == n),
        (2, false) => matches!(ext, Some("csv" | "svg" | "png")),
        _ => false,
    }
}

/// Renders every output of `results` (in memory) and stages each in `set` under `dir`;
/// nothing is in place until the set is committed. Provenance: [`Provenance::library`].
pub fn stage_outputs(set: &mut OutputSet, dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<(), CompareError> {
    stage_outputs_with(set, dir, scenario, results, &Provenance::library(scenario), &[])
}

/// [`stage_outputs`] with the given provenance (in `report.json` and `report.html`) and
/// extra figures for the page.
pub fn stage_outputs_with(
    set: &mut OutputSet,
    dir: &Path,
    scenario: &Scenario,
    results: &[StageResult],
    provenance: &Provenance,
    extra: &[crate::page::ExtraFigure],
) -> Result<(), CompareError> {
    let model = Model::new(scenario);
    let mut stage_plots = Vec::new();
    for r in results {
        let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
        for run in &r.runs {
            run.output.trajectory.stage_csv(set, &sdir.join(format!("{}.csv", space_robot::file_name_part(&run.id))))?;
        }
        let plots = crate::plots::stage_plots(&model, r, true)?;
        for p in &plots {
            set.add(&sdir.join(format!("{}.svg", p.name)), p.svg.clone().into_bytes())?;
            if let Some(png) = &p.png {
                set.add(&sdir.join(format!("{}.png", p.name)), png.clone())?;
            }
        }
        let anim = crate::animation::animated_svg(&model, r);
        set.add(&sdir.join("animation.svg"), anim.clone().into_bytes())?;
        stage_plots.push((plots, anim));
    }
    let json = crate::json::to_json(&crate::json::report(scenario, results, provenance));
    set.add(&dir.join("report.json"), json.into_bytes())?;
    let html = crate::page::html(scenario, results, &stage_plots, provenance, extra);
    set.add(&dir.join("report.html"), html.into_bytes())?;
    Ok(())
}
