//! Writing a comparison's outputs: `DIR/<stage>/<model>.csv`, the plots (PNG and SVG)
//! beside them, `DIR/report.json` and `DIR/report.html`, all through one
//! [`OutputSet`]: nothing is in place until every file is rendered and staged.

use std::path::{Path, PathBuf};

use space_robot::provenance::Provenance;
use space_robot::{Model, OutputSet, Scenario};

use crate::error::CompareError;
use crate::result::StageResult;

/// Writes every output of `results` under `dir`, all or nothing, and returns the paths
/// written.
/// Their provenance is [`Provenance::library`]; the binary passes its own to
/// [`stage_outputs_with`].
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = OutputSet::new();
    stage_outputs(&mut set, dir, scenario, results)?;
    Ok(set.commit()?)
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
    extra: &[crate::report::ExtraFigure],
) -> Result<(), CompareError> {
    let model = Model::new(scenario);
    let mut stage_plots = Vec::new();
    for r in results {
        let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
        for run in &r.runs {
            set.add_parts(
                &sdir.join(format!("{}.csv", run.id)),
                run.output.trajectory.to_csv_parts()?.into_iter().map(String::into_bytes).collect(),
            )?;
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
    let html = crate::report::html(scenario, results, &stage_plots, provenance, extra);
    set.add(&dir.join("report.html"), html.into_bytes())?;
    Ok(())
}
