//! Reconfiguration schedules (model.md §4) and the locking rule (model.md §2).

use crate::math::Real;
use crate::scenario::StageParams;

/// A list of (time, active pair): from each time on, that pair is driven. Times start at 0
/// and increase strictly (checked by scenario validation). Pairs are stored sorted (a < b).
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// (switch time s, active pair 1-based, a < b).
    pub switches: Vec<(Real, [usize; 2])>,
}

impl Schedule {
    /// The schedule of a stage with a given schedule; `None` for an automatic stage, which
    /// must be planned first.
    pub fn from_stage(stage: &StageParams) -> Option<Self> {
        stage.switches().map(|sw| Self { switches: sw.iter().map(|s| (s.time, sorted(s.active))).collect() })
    }
}

/// The pair with its smaller joint first.
pub fn sorted(pair: [usize; 2]) -> [usize; 2] {
    [pair[0].min(pair[1]), pair[0].max(pair[1])]
}

/// Which joints are driven, and the angle each locked joint is held at. Discrete state of
/// the controller: it changes only at a switch.
#[derive(Debug, Clone, PartialEq)]
pub struct JointModes {
    /// The active pair (1-based, a < b).
    pub active: [usize; 2],
    /// θ_lock of every joint, rad; meaningful only for locked ones (`theta_lock[j - 1]`).
    pub theta_lock: Vec<Real>,
}

impl JointModes {
    /// Modes at t = 0: `active` driven, every other joint locked at its initial angle.
    pub fn initial(active: [usize; 2], q0: &[Real]) -> Self {
        Self { active: sorted(active), theta_lock: q0.to_vec() }
    }

    /// Every joint locked at `q` (no active pair; `active` is `[0, 0]`). For reference
    /// problems and tests: a scenario stage always drives a pair.
    pub fn all_locked(q: &[Real]) -> Self {
        Self { active: [0, 0], theta_lock: q.to_vec() }
    }

    /// Whether a pair is driven.
    pub fn has_active(&self) -> bool {
        self.active[0] != 0
    }

    /// Whether joint j (1-based) is locked.
    pub fn is_locked(&self, j: usize) -> bool {
        !self.active.contains(&j)
    }

    /// Switches to `active`: a joint that becomes locked locks at its angle now (`q`);
    /// a joint that stays locked keeps its lock. Returns whether anything changed.
    pub fn switch_to(&mut self, active: [usize; 2], q: &[Real]) -> bool {
        let active = sorted(active);
        if active == self.active {
            return false;
        }
        for &j in &self.active {
            if !active.contains(&j) {
                self.theta_lock[j - 1] = q[j - 1];
            }
        }
        self.active = active;
        true
    }

    /// The pair as written in the CSV, e.g. `1-4`.
    pub fn label(&self) -> String {
        format!("{}-{}", self.active[0], self.active[1])
    }
}
