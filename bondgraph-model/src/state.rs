//! Layout of the bond graph's state vector.
//!
//! Bodies k = 0..=n (0 is the base, k ≥ 1 link k); joints j = 1..=n (joint j joins body j − 1
//! to link j). In order:
//!
//! | block | entries | meaning |
//! | --- | --- | --- |
//! | momenta | 3 (n + 1) | p_x, p_y (kg m/s), h (kg m²/s) of body k: the I elements |
//! | pads | 2 n | deflection δ_j (m) of joint j's pad: the C elements |
//! | angles | n + 1 | ψ_k (rad) of body k: integrated flows setting the MTF moduli |
//! | base position | 2 | X_CM, Y_CM (m): integrated flow |
//! | controller | 2 | z (m s), the tip PID's integral |

use space_robot::math::{Real, Vec2};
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
    /// Length of the state vector: 6 n + 8.
    pub fn len(&self) -> usize {
        6 * self.n + 8
    }
    /// Always false: a state has at least 20 entries.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Index of p_x of body k (p_y and h follow).
    pub fn momentum(&self, k: usize) -> usize {
        3 * k
    }
    /// Index of δ_x of joint j (1-based; δ_y follows).
    pub fn pad(&self, j: usize) -> usize {
        3 * (self.n + 1) + 2 * (j - 1)
    }
    /// Index of ψ_k.
    pub fn angle(&self, k: usize) -> usize {
        5 * self.n + 3 + k
    }
    /// Index of X_CM (Y_CM follows).
    pub fn base_position(&self) -> usize {
        6 * self.n + 4
    }
    /// Index of z_x (z_y follows).
    pub fn integral(&self) -> usize {
        6 * self.n + 6
    }

    /// Human-readable name of entry i, for error messages.
    pub fn name(&self, i: usize) -> String {
        let body = |k: usize| if k == 0 { "base".to_string() } else { format!("link {k}") };
        if i < 3 * (self.n + 1) {
            format!("{} of {}", ["p_x", "p_y", "h"][i % 3], body(i / 3))
        } else if i < self.angle(0) {
            let r = i - self.pad(1);
            format!("pad deflection δ_{} of joint {}", ["x", "y"][r % 2], r / 2 + 1)
        } else if i < self.base_position() {
            format!("angle ψ of {}", body(i - self.angle(0)))
        } else if i < self.integral() {
            format!("base position {}", ["X", "Y"][i - self.base_position()])
        } else if i < self.len() {
            format!("tip PID integral z_{}", ["x", "y"][i - self.integral()])
        } else {
            format!("entry {i}")
        }
    }

    /// The state at rest in the initial configuration, pads relaxed, z = 0.
    pub fn initial_state(&self, robot: &Robot) -> Vec<Real> {
        let mut x = vec![0.0; self.len()];
        let mut psi = robot.initial_phi;
        x[self.angle(0)] = psi;
        for j in 1..=self.n {
            psi += robot.initial_q[j - 1];
            x[self.angle(j)] = psi;
        }
        x[self.base_position()] = robot.initial_base.x;
        x[self.base_position() + 1] = robot.initial_base.y;
        x
    }

    /// Relative joint angles θ_j = ψ_j − ψ_{j−1} of a state.
    pub fn joint_angles(&self, x: &[Real]) -> Vec<Real> {
        (1..=self.n).map(|j| x[self.angle(j)] - x[self.angle(j - 1)]).collect()
    }

    /// Vector entry pair at index i.
    #[inline]
    pub fn vec2(x: &[Real], i: usize) -> Vec2 {
        Vec2::new(x[i], x[i + 1])
    }
}
