//! The motion the audit certifies between two samples: generalised coordinates (base
//! position, base angle, joint angles) interpolated linearly in time, angle differences
//! read as the shorter turn.

use space_robot::math::{Real, Vec2};

/// Generalised coordinates of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Relative joint angles θ, rad.
    pub q: Vec<Real>,
}

impl Config {
    /// The configuration of an `n`-link robot at rest at the origin.
    pub fn zeros(n: usize) -> Self {
        Self { base: Vec2::zeros(), phi: 0.0, q: vec![0.0; n] }
    }

    /// Linear interpolation at fraction s of the way to `b` (angle differences wrapped).
    pub fn lerp_into(&self, b: &Config, s: Real, out: &mut Config) {
        out.base = self.base + s * (b.base - self.base);
        out.phi = self.phi + s * wrap(b.phi - self.phi);
        for j in 0..self.q.len() {
            out.q[j] = self.q[j] + s * wrap(b.q[j] - self.q[j]);
        }
    }
}

/// Angle difference wrapped to (−π, π].
pub fn wrap(d: Real) -> Real {
    let tau = std::f64::consts::TAU;
    let w = d - tau * (d / tau).round();
    if w <= -std::f64::consts::PI { w + tau } else { w }
}
