//! The paper scenario with its arm cut into more links, for the scaling study.
//!
//! Each of the paper's six links is cut into k = n / 6 equal pieces: the arm stays 3 m long
//! and 6 kg, and each piece gets the rotary inertia that makes the k pieces, held straight,
//! exactly the paper's link (parallel-axis theorem). The first joint of each piece group
//! takes the paper joint's initial angle and the others start straight, so the initial
//! shape, the tip, the path and the obstacles are the paper's. A stage's active pair (a, b)
//! becomes the first joints of paper links a and b; every other joint is locked, so the
//! locked pieces move as the paper's links.
//!
//! ```
//! use space_robot::Scenario;
//! let s = Scenario::paper_links(24).unwrap();
//! assert_eq!(s.n_links(), 24);
//! assert!((s.links.length.iter().sum::<f64>() - 3.0).abs() < 1e-12);
//! assert_eq!(Scenario::paper_links(6).unwrap().links, Scenario::paper().links);
//! ```

use crate::error::ScenarioError;
use crate::scenario::Limits;
use crate::scenario::{Scenario, StageSchedule};

/// Links of the paper's arm.
const PAPER_LINKS: usize = 6;

impl Scenario {
    /// The paper scenario with `n` links (a multiple of 6), within the default [`Limits`].
    pub fn paper_links(n: usize) -> Result<Self, ScenarioError> {
        Self::paper_links_with(n, &Limits::default())
    }

    /// The paper scenario with `n` links (a multiple of 6), validated within `limits`.
    pub fn paper_links_with(n: usize, limits: &Limits) -> Result<Self, ScenarioError> {
        if n == 0 || !n.is_multiple_of(PAPER_LINKS) {
            return Err(ScenarioError::invalid("--links", n, "must be a positive multiple of 6 (each paper link cut into equal pieces)"));
        }
        if n > limits.max_links {
            return Err(ScenarioError::invalid(
                "--links",
                n,
                format!("over the limit of {} links (raise it with --limit links=N)", limits.max_links),
            ));
        }
        let mut s = Scenario::paper();
        let k = n / PAPER_LINKS;
        let kf = k as f64;
        let p = s.links.clone();
        let (mut length, mut mass, mut inertia, mut angles) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for j in 0..PAPER_LINKS {
            let (l, m, i) = (p.length[j], p.mass[j], p.inertia[j]);
            // The pieces' own inertias plus their masses' offsets from the link's centre.
            let offsets = m * l * l * (kf * kf - 1.0) / (12.0 * kf * kf);
            for piece in 0..k {
                length.push(l / kf);
                mass.push(m / kf);
                inertia.push((i - offsets) / kf);
                angles.push(if piece == 0 { p.initial_angles[j] } else { 0.0 });
            }
        }
        (s.links.length, s.links.mass, s.links.inertia, s.links.initial_angles) = (length, mass, inertia, angles);
        for stage in &mut s.stages {
            if let StageSchedule::Given(switches) = &mut stage.schedule {
                for sw in switches {
                    sw.active = sw.active.map(|a| (a - 1) * k + 1);
                }
            }
        }
        if k > 1 {
            s.name = format!("paper-{n}-links");
        }
        s.validate_with(limits)?;
        Ok(s)
    }
}
