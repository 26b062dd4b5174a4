//! The robot of any scenario as MJCF ([`mjcf`], MuJoCo) and URDF ([`urdf`], Pinocchio, ROS
//! tools), so that an outside engine can simulate it and an outside implementation of
//! rigid-body dynamics can check the rigid model's (docs/model.md §11).
//!
//! # Conventions (both files)
//!
//! * **Units** SI; angles in radians; the plane of motion is the world's xy plane, every
//!   joint axis z, z = 0 for every frame.
//! * **Base**: its frame is at the base **CM**, (X, Y) in world axes, turned by φ; joint 1
//!   at (r, 0) in it (r = `base.joint1_offset`).
//! * **Link j**: its frame is at joint j with its x axis along the link; its CM at
//!   (l_j / 2, 0) (model.md §1: the midpoint), the next joint at (l_j, 0).
//! * **Joint angles** θ_j are **relative** (link j to link j − 1, the base for j = 1):
//!   absolute angles ψ_j = φ + θ₁ + … + θ_j.
//! * **Inertia**: mass and rotary inertia about the CM (about z) are the scenario's;
//!   the two out-of-plane moments equal the in-plane one (no planar motion feels them).
//! * **Joint damping** b (`links.joint_damping`, the rigid model's) on every arm joint;
//!   none on the base. **Gravity** zero (MJCF; URDF has none, see [`urdf`]). **Contacts**
//!   off: MuJoCo's contact flag disabled and every geom without contype/conaffinity; no
//!   URDF collision element. One **motor** per arm joint, torque τ_j in N m, gear 1.
//! * **Obstacles**: visual only, body `obstacle/NAME` at the centre at t = 0 with the exact
//!   polygon. Static ones are fixed; moving ones are MJCF mocap bodies (URDF: fixed at
//!   their t = 0 pose), with a comment that their motion comes from the scenario.
//! * **Initial configuration**: the scenario's, in MJCF keyframe `initial`; at rest.
//!
//! # Generalised coordinates
//!
//! The rigid model's (`rigid_model::RigidModel::mass_matrix_at`): q = (X, Y, φ, θ₁ … θₙ),
//! q̇ = (Ẋ, Ẏ, φ̇, θ̇₁ … θ̇ₙ), the base CM velocity in world axes.
//!
//! | engine | configuration | velocity |
//! | --- | --- | --- |
//! | MuJoCo | `qpos` = q exactly | `qvel` = q̇ exactly, so `mj_fullM` = M(q) |
//! | Pinocchio | (X, Y, cos φ, sin φ, cos θ₁, sin θ₁, …), nq = 4 + 2n | (R(φ)ᵀ (Ẋ, Ẏ), φ̇, θ̇₁ …), nv = 3 + n |
//!
//! With T = diag(R(φ), 1, Iₙ), q̇ = T v: Pinocchio's mass matrix is Tᵀ M T, its joint torques
//! are ours (the base is unactuated), and its acceleration a = v̇ relates to ours by
//! q̈ = T a + φ̇ (−Ẏ, Ẋ, 0, …).
//!
//! # What is certified
//!
//! An outside parser reads both files back with the scenario's masses, inertias, CMs,
//! joints, zero gravity and no contacts (tests/); MuJoCo's and Pinocchio's mass matrices and
//! Pinocchio's forward dynamics equal the rigid model's to 1e-10 relative
//! (python/tests/test_pinocchio_agrees_with_rigid_model.py). Not certified: the visuals and
//! the obstacles' motion, which no file format here can carry.
//!
//! ```
//! let s = space_robot::Scenario::paper();
//! let xml = export::mjcf(&s).unwrap();
//! assert!(xml.contains("<motor name=\"motor6\" joint=\"joint6\""));
//! assert!(export::urdf(&s).unwrap().contains("type=\"planar\""));
//! ```

mod check_scenario;
mod describe_obstacles;
mod describe_robot;
mod export_error;
mod format_numbers;
mod write_mjcf;
mod write_urdf;
mod write_xml;

pub use export_error::ExportError;
pub use write_mjcf::mjcf;
pub use write_urdf::urdf;
