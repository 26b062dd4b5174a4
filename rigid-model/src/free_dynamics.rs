//! The rigid model's dynamics at a given configuration and velocity, for a check by an
//! outside implementation of rigid-body dynamics (Pinocchio, MuJoCo, Drake, …) on the
//! exported robot (the `export` crate, docs/model.md §11).
//!
//! Both functions take the generalised coordinates and velocities the rigid model uses,
//! in this order (n links, n + 3 of each):
//!
//! | coordinate | velocity | meaning |
//! | --- | --- | --- |
//! | X, Y | Ẋ, Ẏ | base CM in world axes, m; its velocity in **world** axes, m/s |
//! | φ | φ̇ | base angle from the world x axis, rad; its rate, rad/s |
//! | θ₁ … θₙ | θ̇₁ … θ̇ₙ | relative joint angles (link i to link i − 1, the base for i = 1), rad; rad/s |
//!
//! Certified here (tests in `tests/free_dynamics_matches_reference_paths.rs`): the mass
//! matrix equals the body-Jacobian definition of `space_robot::robot::mass_matrix`, and the
//! accelerations equal the composite-rigid-body path (M⁻¹ (Q − c), c by Newton–Euler).
//! Not certified here: that either equals another engine's; that is the outside check's job.

use nalgebra::{DMatrix, DVector};
use space_robot::math::{Real, Vec2};

use crate::dynamics::RigidModel;

impl RigidModel {
    /// The (n + 3)² joint-space mass matrix M(q) by the composite-rigid-body algorithm (the
    /// matrix behind [`RigidModel::accelerations_crba`] and the kinetic energy), in the
    /// generalised velocities q̇ = (Ẋ, Ẏ, φ̇, θ̇₁ … θ̇ₙ): the base CM velocity in **world**
    /// axes, the base rate, the relative joint rates; T = ½ q̇ᵀ M q̇. `base` = [X, Y, φ]
    /// (m, m, rad), `q` = θ (rad, n entries).
    ///
    /// M does not depend on X and Y (they are cyclic), only on φ and θ.
    ///
    /// # Panics
    /// When `q` has not n entries.
    pub fn mass_matrix_at(&self, base: [Real; 3], q: &[Real]) -> DMatrix<Real> {
        let d = self.check_lengths(q, &[]);
        let x = self.state_at_rest(base, q);
        let mut ws = self.workspace();
        self.mass_matrix(&x, &mut ws);
        DMatrix::from_row_slice(d, d, &ws.mass_matrix)
    }

    /// Forward dynamics with the given joint torques only: q̈ = (Ẍ, Ÿ, φ̈, θ̈₁ … θ̈ₙ), the
    /// time derivatives of q̇ = (Ẋ, Ẏ, φ̇, θ̇) (the base CM acceleration in world axes, the
    /// relative joint accelerations), for generalised forces Q = (0, 0, 0, τ₁ … τₙ).
    /// `base` = [X, Y, φ], `base_velocity` = [Ẋ, Ẏ, φ̇], `qdot` = θ̇, `tau` the joint torques
    /// (N m, τ_j acting on link j and, reacted, on link j − 1 or the base).
    ///
    /// No controller, no lock servos, no [`RigidModel::disturbance_torque`] and **no joint
    /// damping** (the scenario's b is not applied: `tau` is every generalised force). Zero
    /// gravity (model.md §1).
    ///
    /// The path is the right-hand side's own: the velocities become the state's base momenta
    /// (P, L_O) through M(q), the base rates are recovered from them as in every step
    /// ([`RigidModel::rates`]), and the articulated-body algorithm gives q̈, O(n). The round
    /// trip through the momenta costs a few ulps of the rates.
    ///
    /// # Panics
    /// When `q`, `qdot` or `tau` has not n entries.
    pub fn free_accelerations(&self, base: [Real; 3], q: &[Real], base_velocity: [Real; 3], qdot: &[Real], tau: &[Real]) -> DVector<Real> {
        let d = self.check_lengths(q, &[qdot, tau]);
        let coordinates: Vec<Real> = base.iter().chain(q).copied().collect();
        let rates: Vec<Real> = base_velocity.iter().chain(qdot).copied().collect();
        let x = self.state_from_rates(&coordinates, &rates, Vec2::zeros());
        let mut ws = self.workspace();
        self.inertias(&x, &mut ws);
        self.rates(&x, &mut ws);
        ws.u_force[..3].fill(0.0);
        ws.u_force[3..].copy_from_slice(tau);
        self.articulated_body_pass(&mut ws);
        DVector::from_column_slice(&ws.qddot[..d])
    }

    /// n + 3, after checking that `q` and every slice of `others` have n entries.
    fn check_lengths(&self, q: &[Real], others: &[&[Real]]) -> usize {
        let n = self.layout.n;
        assert_eq!(q.len(), n, "q has {} entries, the robot {n} joints", q.len());
        for (k, o) in others.iter().enumerate() {
            assert_eq!(o.len(), n, "argument {} has {} entries, the robot {n} joints", k + 2, o.len());
        }
        n + 3
    }

    /// A state at (`base`, `q`) with zero rates, momenta and PID integral.
    fn state_at_rest(&self, base: [Real; 3], q: &[Real]) -> Vec<Real> {
        let mut x = vec![0.0; self.layout.len()];
        x[..3].copy_from_slice(&base);
        x[3..3 + q.len()].copy_from_slice(q);
        x
    }
}
