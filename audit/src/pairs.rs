//! The pairs of shapes the audit checks.

use serde::Serialize;

/// Two shapes whose clearance is audited.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PairKind {
    /// Robot body `body` (0 base, 1..n links) against obstacle `obstacle` (0-based).
    Obstacle {
        /// 0 the base, k link k.
        body: usize,
        /// 0-based obstacle index.
        obstacle: usize,
    },
    /// Robot bodies `a` < `b`, not adjacent.
    SelfPair {
        /// The first body.
        a: usize,
        /// The second body.
        b: usize,
    },
}

/// Label of body k: `base` or `link k`.
pub fn body_label(k: usize) -> String {
    if k == 0 { "base".into() } else { format!("link {k}") }
}

/// Every pair the audit checks: each body against each obstacle, then the non-adjacent
/// body pairs (base–link k for k ≥ 2, link i–link j for j − i ≥ 2).
pub fn audited_pairs(n_links: usize, n_obstacles: usize) -> (Vec<Vec<PairKind>>, Vec<PairKind>) {
    let obstacle_pairs = (0..n_obstacles).map(|o| (0..=n_links).map(|k| PairKind::Obstacle { body: k, obstacle: o }).collect()).collect();
    let mut self_pairs = Vec::new();
    for a in 0..=n_links {
        for b in a + 2..=n_links {
            self_pairs.push(PairKind::SelfPair { a, b });
        }
    }
    (obstacle_pairs, self_pairs)
}
