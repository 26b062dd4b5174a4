//! The static plots of one stage, each a [`Figure`](crate::figure::Figure):
//!
//! * `tip_path`: tip paths of every run and the reference, the obstacles, their barrier
//!   circles, the arm at a few instants; equal axis scales.
//! * `distances`: pseudo-distance along the arm and exact clearance vs time per obstacle.
//! * `joints`: joint angles vs time, the active pair of each schedule segment shaded.
//! * `drift`: tip difference between the models and every model's momentum drift (log).
//!
//! Axis ranges come from the data ([`stage_plot_axes`] gives them): nothing is clipped
//! silently.

mod distances;
mod drift;
mod joints;
mod samples;
mod tip_path;

use space_robot::Model;

use judge::{CompareError, StageResult};

pub use crate::axes::{AxisRange, LOG_DECADES, LogAxis, PanelAxes};
pub use crate::figure::Plot;
use crate::figure::render;
use distances::Distances;
use drift::Drift;
use joints::Joints;
pub use samples::{arm_points, decimate};
use tip_path::TipPath;

/// The axes of every panel of a stage's plots, as [`stage_plots`] draws them.
pub fn stage_plot_axes(model: &Model, r: &StageResult) -> Vec<PanelAxes> {
    let mut v = vec![TipPath { model, r }.axes()];
    v.extend(Distances { model, r }.axes());
    v.push(Joints { r }.axes());
    v.extend(Drift { r }.axes().map(|(p, _)| p));
    v
}

/// Every static plot of a stage, each with its PNG bytes when `png` is set.
pub fn stage_plots(model: &Model, r: &StageResult, png: bool) -> Result<Vec<Plot>, CompareError> {
    Ok(vec![
        render(&TipPath { model, r }, "tip_path", format!("Stage {}: tip paths, obstacles and the arm", r.stage), png)?,
        render(&Distances { model, r }, "distances", format!("Stage {}: pseudo-distance and exact clearance", r.stage), png)?,
        render(&Joints { r }, "joints", format!("Stage {}: joint angles and the active pair", r.stage), png)?,
        render(&Drift { r }, "drift", drift_caption(r), png)?,
    ])
}

/// The drift plot's caption, saying which panel draws values on its bottom edge.
fn drift_caption(r: &StageResult) -> String {
    let mut s = format!("Stage {}: model difference and momentum drift", r.stage);
    for (ax, log) in (Drift { r }).axes() {
        if let Some(note) = log.note() {
            s += &format!("; {}: {}", ax.panel, note.trim_start_matches("▼ "));
        }
    }
    s
}
