//! What the stage plots take from a run: the stage's time axis, the rows to draw, the arm
//! at an instant.

use space_robot::Model;
use space_robot::math::{Real, Vec2, rotate};
use space_robot::robot::Kinematics;
use space_robot::trajectory::Row;

use judge::StageResult;

use crate::axes::AxisRange;

/// Last sample time over both runs, s (at least 1e-9).
pub fn end_time(r: &StageResult) -> Real {
    r.runs.iter().filter_map(|m| m.output.trajectory.rows.last()).map(|x| x.t).fold(1e-9, Real::max)
}

pub fn time_axis(r: &StageResult) -> AxisRange {
    AxisRange { lo: 0.0, hi: end_time(r) }
}

/// Every k-th row so that at most `max` remain (the last row always kept).
pub fn decimate(rows: &[Row], max: usize) -> Vec<&Row> {
    let step = rows.len().div_ceil(max.max(1)).max(1);
    let mut v: Vec<&Row> = rows.iter().step_by(step).collect();
    if let Some(last) = rows.last()
        && !std::ptr::eq(*v.last().unwrap_or(&last), last)
    {
        v.push(last);
    }
    v
}

/// Joint points (base CM first, then j1..jn and the tip) and the base square's corners.
pub fn arm_points(model: &Model, kin: &mut Kinematics, row: &Row) -> (Vec<Vec2>, Vec<Vec2>) {
    kin.update(&model.robot, row.base, row.phi, &row.q);
    let (w, h) = (model.robot.base_size[0] / 2.0, model.robot.base_size[1] / 2.0);
    let square = [(-w, -h), (w, -h), (w, h), (-w, h)].iter().map(|&(x, y)| row.base + rotate(Vec2::new(x, y), row.phi)).collect();
    (kin.points.clone(), square)
}

/// Times of the instants at which the arm is drawn: start, schedule switches, end.
pub fn instants(r: &StageResult) -> Vec<Real> {
    let end = r.reference().output.trajectory.rows.last().map_or(0.0, |x| x.t);
    let mut t: Vec<Real> = vec![0.0];
    t.extend(r.schedule.iter().skip(1).map(|s| s.0).filter(|&s| s < end));
    t.push(end / 2.0);
    t.push(end);
    t.sort_by(|a, b| a.total_cmp(b));
    t.dedup_by(|a, b| (*a - *b).abs() < 1.0);
    t
}

/// The row nearest to time t.
pub fn row_at(rows: &[Row], t: Real) -> Option<&Row> {
    rows.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
}
