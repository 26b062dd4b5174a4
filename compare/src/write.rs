//! Writing a comparison's outputs: `DIR/<stage>/<model>.csv`, the plots (PNG and SVG)
//! beside them, `DIR/report.json` and `DIR/report.html`, all through one
//! [`OutputSet`]: nothing is in place until every file is rendered and staged.

use std::path::{Path, PathBuf};

use space_robot::{Model, OutputSet, Scenario};

use crate::error::CompareError;
use crate::result::StageResult;

/// Writes every output of `results` under `dir`, all or nothing, and returns the paths
/// written.
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = OutputSet::new();
    stage_outputs(&mut set, dir, scenario, results)?;
    Ok(set.commit()?)
}

/// Renders every output of `results` (in memory) and stages each in `set` under `dir`;
/// nothing is in place until the set is committed.
pub fn stage_outputs(set: &mut OutputSet, dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<(), CompareError> {
    let model = Model::new(scenario);
    let mut stage_plots = Vec::new();
    for r in results {
        let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
        for run in &r.runs {
            set.add(&sdir.join(format!("{}.csv", run.id)), run.output.trajectory.to_csv()?.into_bytes())?;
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
    let json = serde_json::to_string_pretty(&crate::json::report(scenario, results)).expect("the report serialises");
    set.add(&dir.join("report.json"), json.into_bytes())?;
    let html = crate::report::html(scenario, results, &stage_plots);
    set.add(&dir.join("report.html"), html.into_bytes())?;
    Ok(())
}
