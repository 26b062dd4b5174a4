//! Layout of the rigid model's state vector for n links (2 n + 8 entries), in order:
//!
//! | block | entries | meaning |
//! | --- | --- | --- |
//! | coordinates q | n + 3 | base CM x, y (m), base angle φ (rad), joint angles θ₁..θₙ (rad) |
//! | joint rates | n | θ̇₁..θ̇ₙ (rad/s) |
//! | base momenta | 3 | total linear momentum P_x, P_y (kg m/s) and angular momentum about the world origin L_O (kg m²/s); their rates are 0 |
//! | controller | 2 | z (m s), the tip PID's integral |
//!
//! The base rates are not states: they follow from the momenta and θ̇ (see
//! [`crate::dynamics`]). x and y are cyclic, so P = (∂T/∂ẋ, ∂T/∂ẏ) is conserved; φ is not
//! cyclic while the base moves (∂T/∂φ = (v_b × P)·ẑ), but p_φ = L_O − r_b × P with L_O
//! conserved, so (P, L_O) is the invariant triple.
//!
//! ```
//! let l = rigid_model::Layout::new(6);
//! assert_eq!((l.len(), l.joint_rate(1), l.momentum(), l.integral()), (20, 9, 15, 18));
//! ```

use space_robot::math::Real;
use space_robot::robot::Robot;

/// Indices into the state vector for `n` links.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of links.
    pub n: usize,
}

impl Layout {
    /// The layout for `n` links.
    pub fn new(n: usize) -> Self {
        Self { n }
    }
    /// Length of the state vector: 2 n + 8.
    pub fn len(&self) -> usize {
        2 * self.n + 8
    }
    /// Always false.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Index of θ_j (1-based).
    pub fn joint(&self, j: usize) -> usize {
        2 + j
    }
    /// Index of θ̇_j (1-based).
    pub fn joint_rate(&self, j: usize) -> usize {
        self.n + 2 + j
    }
    /// Index of P_x (P_y, L_O follow).
    pub fn momentum(&self) -> usize {
        2 * self.n + 3
    }
    /// Index of z_x (z_y follows).
    pub fn integral(&self) -> usize {
        2 * self.n + 6
    }

    /// Human-readable name of entry i, for error messages.
    pub fn name(&self, i: usize) -> String {
        let n = self.n;
        match i {
            0 => "base position X".into(),
            1 => "base position Y".into(),
            2 => "base angle φ".into(),
            _ if i < n + 3 => format!("angle θ of joint {}", i - 2),
            _ if i < 2 * n + 3 => format!("rate θ̇ of joint {}", i - n - 2),
            _ if i < 2 * n + 6 => ["linear momentum P_x", "linear momentum P_y", "angular momentum L_O"][i - 2 * n - 3].into(),
            _ if i < 2 * n + 8 => format!("tip PID integral z_{}", ["x", "y"][i - 2 * n - 6]),
            _ => format!("entry {i}"),
        }
    }

    /// The state at rest in the initial configuration, z = 0.
    pub fn initial_state(&self, robot: &Robot) -> Vec<Real> {
        let mut x = vec![0.0; self.len()];
        x[0] = robot.initial_base.x;
        x[1] = robot.initial_base.y;
        x[2] = robot.initial_phi;
        x[3..3 + self.n].copy_from_slice(&robot.initial_q);
        x
    }
}
