//! Writing a comparison's outputs: `DIR/<stage>/<model>.csv`, the plots (PNG and SVG)
//! beside them, `DIR/report.json` and `DIR/report.html`.
//!
//! Writing is all-or-nothing per file and nearly so per call: every file is rendered
//! first (in memory, PNGs to hidden temporary files), then all are renamed into place;
//! on any error the temporary files are removed and no final name is touched.

use std::path::{Path, PathBuf};

use space_robot::{Model, Scenario};

use crate::error::CompareError;
use crate::result::StageResult;

/// A file ready to be put in place: its final path and either its contents or the
/// temporary file that already holds them.
enum Pending {
    Text(PathBuf, String),
    Temp(PathBuf, PathBuf),
}

/// Writes every output of `results` under `dir` and returns the paths written.
pub fn write_outputs(dir: &Path, scenario: &Scenario, results: &[StageResult]) -> Result<Vec<PathBuf>, CompareError> {
    let model = Model::new(scenario);
    let mut pending: Vec<Pending> = Vec::new();
    let mut temps: Vec<PathBuf> = Vec::new();
    let outcome = (|| -> Result<(), CompareError> {
        let mut stage_plots = Vec::new();
        for r in results {
            let sdir = dir.join(scenario.stage(&r.stage).map_or_else(|_| "stage".into(), |s| s.folder_name()));
            std::fs::create_dir_all(&sdir).map_err(|e| CompareError::io(&sdir, e))?;
            for run in &r.runs {
                pending.push(Pending::Text(sdir.join(format!("{}.csv", run.id)), run.output.trajectory.to_csv()?));
            }
            let plots = crate::plots::stage_plots(&model, r, Some(&sdir), &mut temps)?;
            for p in &plots {
                pending.push(Pending::Text(sdir.join(format!("{}.svg", p.name)), p.svg.clone()));
                if let Some((tmp, fin)) = &p.png {
                    pending.push(Pending::Temp(fin.clone(), tmp.clone()));
                }
            }
            let anim = crate::animation::animated_svg(&model, r);
            pending.push(Pending::Text(sdir.join("animation.svg"), anim.clone()));
            stage_plots.push((plots, anim));
        }
        let json = serde_json::to_string_pretty(&crate::json::report(scenario, results)).expect("the report serialises");
        pending.push(Pending::Text(dir.join("report.json"), json));
        let html = crate::report::html(scenario, results, &stage_plots);
        pending.push(Pending::Text(dir.join("report.html"), html));
        // Text files to temporaries.
        for p in &mut pending {
            if let Pending::Text(fin, text) = p {
                let tmp = temp_name(fin);
                std::fs::write(&tmp, text.as_bytes()).map_err(|e| CompareError::io(&tmp, e))?;
                temps.push(tmp.clone());
                *p = Pending::Temp(fin.clone(), tmp);
            }
        }
        Ok(())
    })();
    if let Err(e) = outcome {
        for t in &temps {
            let _ = std::fs::remove_file(t);
        }
        return Err(e);
    }
    let mut written = Vec::new();
    for p in pending {
        if let Pending::Temp(fin, tmp) = p {
            std::fs::rename(&tmp, &fin).map_err(|e| CompareError::io(&fin, e))?;
            written.push(fin);
        }
    }
    Ok(written)
}

/// A hidden temporary name beside `path` keeping its extension (the PNG encoder needs it).
pub(crate) fn temp_name(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".partial-{}-{name}", std::process::id()))
}
