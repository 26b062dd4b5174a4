//! The read-only robot model: geometry and inertia in SI units, built once from a scenario.

use crate::math::{Real, Vec2};
use crate::scenario::Scenario;

/// Geometry and inertia of the free-floating robot (model.md §1). Read-only during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Number of links n (≥ 2).
    pub n: usize,
    /// Base mass, kg.
    pub base_mass: Real,
    /// Base rotary inertia about its CM, kg m².
    pub base_inertia: Real,
    /// Base collision rectangle (width, height), m.
    pub base_size: [Real; 2],
    /// Distance r from the base CM to joint 1 along the base x axis, m.
    pub joint1_offset: Real,
    /// Link lengths, m.
    pub length: Vec<Real>,
    /// Link masses, kg.
    pub mass: Vec<Real>,
    /// Link rotary inertias about their midpoints, kg m².
    pub inertia: Vec<Real>,
    /// Link collision width, m.
    pub link_width: Real,
    /// Viscous joint damping b, N m s/rad.
    pub joint_damping: Real,
    /// Initial base CM, m.
    pub initial_base: Vec2,
    /// Initial base angle φ, rad.
    pub initial_phi: Real,
    /// Initial relative joint angles θ, rad.
    pub initial_q: Vec<Real>,
}

impl Robot {
    /// The robot of a (validated) scenario, angles converted to radians.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            n: s.n_links(),
            base_mass: s.base.mass,
            base_inertia: s.base.inertia,
            base_size: s.base.size,
            joint1_offset: s.base.joint1_offset,
            length: s.links.length.clone(),
            mass: s.links.mass.clone(),
            inertia: s.links.inertia.clone(),
            link_width: s.links.width,
            joint_damping: s.links.joint_damping,
            initial_base: Vec2::new(s.base.position[0], s.base.position[1]),
            initial_phi: s.base.angle.to_radians(),
            initial_q: s.links.initial_angles.iter().map(|a| a.to_radians()).collect(),
        }
    }

    /// Mass of body `k`: 0 is the base, 1..=n the links.
    pub fn body_mass(&self, k: usize) -> Real {
        if k == 0 { self.base_mass } else { self.mass[k - 1] }
    }

    /// Rotary inertia of body `k` about its CM: 0 is the base, 1..=n the links.
    pub fn body_inertia(&self, k: usize) -> Real {
        if k == 0 { self.base_inertia } else { self.inertia[k - 1] }
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> Real {
        self.base_mass + self.mass.iter().sum::<Real>()
    }

    /// Sum of the link lengths: the arm's reach from joint 1, m.
    pub fn reach(&self) -> Real {
        self.length.iter().sum()
    }
}
