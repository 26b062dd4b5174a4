//! What the studies ([`crate::convergence`], [`crate::work_precision`], [`crate::scale`])
//! share: the error measure, the log-log fit, a scenario cut to its first seconds, and
//! writing their files.

use std::path::{Path, PathBuf};

use space_robot::math::Real;
use space_robot::scenario::StageSchedule;
use space_robot::trajectory::Trajectory;
use space_robot::{Limits, OutputSet, Scenario, ScenarioError};

use judge::CompareError;
use report::figure::Plot;

/// Largest tip distance between two runs on the same sample grid, m.
pub(crate) fn max_tip_distance(a: &Trajectory, b: &Trajectory) -> Real {
    a.rows.iter().zip(&b.rows).map(|(x, y)| (x.tip - y.tip).norm()).fold(0.0, Real::max)
}

/// Least-squares slope of log y against log x: the exponent p of y ∝ x^p. NaN for fewer
/// than two distinct x.
pub(crate) fn log_log_slope(points: &[(Real, Real)]) -> Real {
    let l: Vec<(Real, Real)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let n = l.len() as Real;
    let (mx, my) = (l.iter().map(|p| p.0).sum::<Real>() / n, l.iter().map(|p| p.1).sum::<Real>() / n);
    let cov: Real = l.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let var: Real = l.iter().map(|p| (p.0 - mx).powi(2)).sum();
    cov / var
}

/// `s` with the one stage `stage`, cut to its first `duration` s (the stage's switches from
/// then on dropped), validated within `limits`; a `duration` that cannot be cut is blamed
/// on `flag`, the option that gave it.
pub(crate) fn first_seconds(s: &Scenario, stage: &str, flag: &str, duration: Real, limits: &Limits) -> Result<Scenario, ScenarioError> {
    space_robot::check_duration(flag, duration, s.sample_interval, s.duration, limits)?;
    let mut s = s.clone();
    let mut st = s.stage(stage)?.clone();
    if let StageSchedule::Given(v) = &mut st.schedule {
        v.retain(|e| e.time < duration);
    }
    s.duration = duration;
    s.stages = vec![st];
    s.validate_with(limits)?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_power_law_gives_its_exponent_back() {
        for p in [-1.0, 0.5, 1.0, 1.7, 3.0] {
            let pts: Vec<(Real, Real)> = [6.0, 12.0, 24.0, 48.0, 96.0].iter().map(|&n: &Real| (n, 2.5e-3 * n.powf(p))).collect();
            assert!((log_log_slope(&pts) - p).abs() < 1e-12, "p = {p}: {}", log_log_slope(&pts));
        }
    }

    #[test]
    fn the_fit_is_least_squares_on_the_logs() {
        // log2 points (0, 0), (1, 1), (2, 3): slope (by hand) 3/2.
        let pts = [(1.0, 1.0), (2.0, 2.0), (4.0, 8.0)];
        assert!((log_log_slope(&pts) - 1.5).abs() < 1e-12, "{}", log_log_slope(&pts));
        assert!(log_log_slope(&[(6.0, 1.0)]).is_nan());
    }

    #[test]
    fn a_cut_scenario_keeps_the_switches_before_its_end() {
        let s = first_seconds(&Scenario::paper(), "III", "--convergence", 10.0, &Limits::default()).unwrap();
        assert_eq!((s.duration, s.stages.len()), (10.0, 1));
        assert_eq!(s.stages[0].switches().unwrap().len(), 2, "III switches at 0 and 9 s, then at 17.5 s");
    }
}

/// Writes a study's `<stem>.csv` (if it has one), `<stem>.md`, `<stem>.json` and its plot
/// (`<name>.svg`, `<name>.png`, the plot's own name) into `dir`, all or nothing.
pub(crate) fn write_study_files(
    dir: &Path,
    stem: &str,
    csv: Option<String>,
    md: String,
    json: String,
    plot: Plot,
) -> Result<Vec<PathBuf>, CompareError> {
    let mut set = OutputSet::new();
    for (ext, bytes) in [("csv", csv), ("md", Some(md)), ("json", Some(json))] {
        if let Some(bytes) = bytes {
            set.add(&dir.join(format!("{stem}.{ext}")), bytes.into_bytes())?;
        }
    }
    set.add(&dir.join(format!("{}.svg", plot.name)), plot.svg.into_bytes())?;
    if let Some(png) = plot.png {
        set.add(&dir.join(format!("{}.png", plot.name)), png)?;
    }
    Ok(set.commit()?)
}
