//! Our derived columns, when a file has them, checked against their recomputation from the
//! poses.

use serde::Serialize;
use space_robot::math::Real;

/// One of our derived columns checked against the recomputation from the poses.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ColumnCheck {
    /// Our column name(s), e.g. `tip_x,tip_y` or `clearance_1`.
    pub column: String,
    /// Against what: `forward kinematics`, `reference path`, `exact clearance`, ….
    pub against: String,
    /// Tolerance, m (m² for pseudo-distances).
    pub tolerance: Real,
    /// Rows checked.
    pub rows: u64,
    /// Rows where the file and the recomputation differ by more than the tolerance.
    pub disagreeing: u64,
    /// Largest difference (distance for a point), m or m².
    pub max_difference: Real,
    /// 1-based line in the file of the largest difference.
    pub worst_line: u64,
    /// Its time, s.
    pub worst_t: Real,
}

impl ColumnCheck {
    pub(crate) fn new(column: String, against: &str, tolerance: Real) -> Self {
        Self { column, against: against.into(), tolerance, rows: 0, disagreeing: 0, max_difference: 0.0, worst_line: 0, worst_t: 0.0 }
    }

    pub(crate) fn add(&mut self, diff: Real, line: u64, t: Real) {
        self.rows += 1;
        if diff > self.tolerance {
            self.disagreeing += 1;
        }
        if diff > self.max_difference {
            (self.max_difference, self.worst_line, self.worst_t) = (diff, line, t);
        }
    }

    /// The line that says where the column disagrees.
    pub(crate) fn text(&self) -> String {
        format!(
            "\ncolumn {} disagrees with the {} in {} of {} rows (tolerance {:e}; worst {:.3e} at line {}, t = {} s; for information: the verdict is the poses' alone)",
            self.column, self.against, self.disagreeing, self.rows, self.tolerance, self.max_difference, self.worst_line, self.worst_t
        )
    }
}

/// The checks of an audit of `n_obs` obstacles, in the order [`ColumnChecks`] indexes them.
pub(crate) struct ColumnChecks(pub Vec<ColumnCheck>);

impl ColumnChecks {
    pub fn new(n_obs: usize, tip_tolerance: Real, derived: Real) -> Self {
        let mut checks = vec![
            ColumnCheck::new("tip_x,tip_y".into(), "forward kinematics", tip_tolerance),
            ColumnCheck::new("ref_x,ref_y".into(), "reference path", derived),
        ];
        for k in 1..=n_obs {
            checks.push(ColumnCheck::new(format!("pseudo_{k}"), "pseudo-distance at the joints", derived));
            checks.push(ColumnCheck::new(format!("pseudo_arm_{k}"), "pseudo-distance along the arm", derived));
            checks.push(ColumnCheck::new(format!("clearance_{k}"), "exact clearance", derived));
        }
        Self(checks)
    }

    /// The tip check.
    pub fn tip(&mut self) -> &mut ColumnCheck {
        &mut self.0[0]
    }

    /// The reference-path check.
    pub fn reference(&mut self) -> &mut ColumnCheck {
        &mut self.0[1]
    }

    /// Obstacle `o`'s check `j`: 0 pseudo at the joints, 1 along the arm, 2 clearance.
    pub fn obstacle(&mut self, o: usize, j: usize) -> &mut ColumnCheck {
        &mut self.0[2 + 3 * o + j]
    }

    /// The checks that saw a row.
    pub fn finish(self) -> Vec<ColumnCheck> {
        self.0.into_iter().filter(|c| c.rows > 0).collect()
    }
}
