//! The rigid robot's joint-space inertia, built directly from the body Jacobians
//! (M = Σ_k m_k J_vkᵀ J_vk + I_k J_ωkᵀ J_ωk), and the effective mass the tip controller sees.
//!
//! Generalised coordinates, in order: base CM x, y, base angle φ, joint angles θ₁…θₙ. This is
//! the plain O(n³) definition: the recursive algorithms of the rigid model are checked
//! against it, and the Rapier model derives its stable step from [`tip_effective_mass`].
//!
//! ```
//! use space_robot::{robot::{self, Kinematics, Robot}, scenario::Scenario};
//! let robot = Robot::from_scenario(&Scenario::paper());
//! let mut kin = Kinematics::new(robot.n);
//! kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
//! let m = robot::mass_matrix(&robot, &kin);
//! assert!((m[(0, 0)] - robot.total_mass()).abs() < 1e-12);
//! ```

use nalgebra::{DMatrix, Matrix2};

use super::geometry::Robot;
use super::kinematics::Kinematics;
use crate::math::{Real, Vec2, perp};

/// Index of θ_j (1-based j) among the generalised coordinates.
pub fn joint_index(j: usize) -> usize {
    2 + j
}

/// The (n + 3)² joint-space inertia at `kin` (which must be up to date).
pub fn mass_matrix(robot: &Robot, kin: &Kinematics) -> DMatrix<Real> {
    let dof = robot.n + 3;
    let mut m = DMatrix::zeros(dof, dof);
    let mut jv = vec![Vec2::zeros(); dof];
    let mut jw = vec![0.0; dof];
    for k in 0..=robot.n {
        let (c, _) = kin.body_pose(k);
        jv.iter_mut().for_each(|v| *v = Vec2::zeros());
        jw.iter_mut().for_each(|w| *w = 0.0);
        jv[0] = Vec2::new(1.0, 0.0);
        jv[1] = Vec2::new(0.0, 1.0);
        jv[2] = perp(c - kin.base);
        jw[2] = 1.0;
        for j in 1..=k {
            jv[joint_index(j)] = perp(c - kin.joint(j));
            jw[joint_index(j)] = 1.0;
        }
        let (mass, inertia) = (robot.body_mass(k), robot.body_inertia(k));
        for a in 0..dof {
            for b in 0..dof {
                m[(a, b)] += mass * jv[a].dot(&jv[b]) + inertia * jw[a] * jw[b];
            }
        }
    }
    m
}

/// Smallest effective mass of the tip (kg) when only joints `pair` move and the others are
/// rigid, the base free: the smallest eigenvalue of Λ = (J M_r⁻¹ Jᵀ)⁻¹, M_r the inertia of
/// the base's three coordinates and the pair's two, J the tip's Jacobian in them.
///
/// The tip PID's velocity gain K_D acts on this mass; an explicit step is stable only for
/// dt < 2 m_eff / K_D.
pub fn tip_effective_mass(robot: &Robot, kin: &Kinematics, pair: [usize; 2]) -> Real {
    tip_effective_mass_in(&mass_matrix(robot, kin), kin, pair)
}

/// [`tip_effective_mass`] with the joint-space inertia `m` at `kin` already built.
pub fn tip_effective_mass_in(m: &DMatrix<Real>, kin: &Kinematics, pair: [usize; 2]) -> Real {
    let idx = [0, 1, 2, joint_index(pair[0]), joint_index(pair[1])];
    let mr = DMatrix::from_fn(5, 5, |a, b| m[(idx[a], idx[b])]);
    let tip = kin.tip();
    let cols =
        [Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), perp(tip - kin.base), perp(tip - kin.joint(pair[0])), perp(tip - kin.joint(pair[1]))];
    let j = DMatrix::from_fn(2, 5, |r, c| cols[c][r]);
    let Some(minv) = mr.try_inverse() else { return 0.0 };
    let lam_inv = &j * minv * j.transpose();
    let l = Matrix2::new(lam_inv[(0, 0)], lam_inv[(0, 1)], lam_inv[(1, 0)], lam_inv[(1, 1)]);
    let largest = l.symmetric_eigenvalues().max();
    if largest > 0.0 { 1.0 / largest } else { Real::INFINITY }
}
