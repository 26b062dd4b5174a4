//! Building the Rapier world of the robot (model.md §6) and reading its state.
//!
//! The base is the free root of a reduced-coordinate multibody; link i hangs from joint i.
//! Bodies carry exact mass properties (colliders have density 0). Robot colliders are in
//! group 1 and see only group 2, the obstacles, which are sensors: nothing pushes. A static
//! obstacle hangs on one fixed body; a moving one on its own kinematic position-based body,
//! set to the obstacle's pose ([`space_robot::obstacles::Motion::pose_at`]) at every step.

use rapier2d_f64::prelude::*;
use space_robot::Model;
use space_robot::glam_adapter::to_glam;
use space_robot::math::{Real, Vec2};
use space_robot::robot::Robot;

/// Index of the angular axis of a planar joint in Rapier's spatial layout.
pub const ANGULAR_AXIS: usize = 2;
/// Generalised coordinates of the free root: x, y, angle.
pub const ROOT_DOFS: usize = 3;

/// The mutable Rapier world of one run.
pub struct RobotWorld {
    /// Rapier's world.
    pub world: PhysicsWorld,
    /// Base, then link 1..n.
    pub bodies: Vec<RigidBodyHandle>,
    /// Joint j's handle at `joints[j - 1]`.
    pub joints: Vec<MultibodyJointHandle>,
    /// The kinematic body of each moving obstacle, with its index in the scenario.
    pub moving_obstacles: Vec<(usize, RigidBodyHandle)>,
}

/// The multibody state in the shared model's terms.
#[derive(Debug, Clone, PartialEq)]
pub struct MultibodyState {
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Base CM velocity, m/s.
    pub v_base: Vec2,
    /// Base rate, rad/s.
    pub omega: Real,
    /// Joint angles θ, rad.
    pub q: Vec<Real>,
    /// Joint rates θ̇, rad/s.
    pub qdot: Vec<Real>,
}

impl RobotWorld {
    /// The robot of `model` at its initial configuration, at rest, with time step `dt` (s)
    /// and `substeps` solver substeps.
    pub fn new(model: &Model, dt: Real, substeps: usize) -> Self {
        let mut world = PhysicsWorld::default();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = dt;
        world.integration_parameters.num_solver_iterations = substeps;
        let bodies = add_bodies(&mut world, &model.robot);
        let joints = add_joints(&mut world, &model.robot, &bodies);
        let moving_obstacles = add_obstacles(&mut world, model);
        let mut rw = Self { world, bodies, joints, moving_obstacles };
        rw.place_initial(&model.robot);
        // One step of zero length makes the pipeline process the mass properties.
        rw.world.integration_parameters.dt = 0.0;
        rw.world.step();
        rw.world.integration_parameters.dt = dt;
        rw
    }

    /// Puts the multibody at the robot's initial configuration, its dofs undamped.
    fn place_initial(&mut self, robot: &Robot) {
        let (mb, _) = self.world.multibody_joints.get_mut(self.joints[0]).expect("joint 1 exists");
        // Rapier's default 0.1 damping on every angular dof (root too) is an external
        // torque on a free base: remove it.
        mb.damping_mut().fill(0.0);
        // Joint coordinates start at zero and the root ignores the body's pose: set both
        // through the multibody's own coordinates.
        let mut disp = vec![0.0; mb.ndofs()];
        disp[0] = robot.initial_base.x;
        disp[1] = robot.initial_base.y;
        disp[2] = robot.initial_phi;
        disp[ROOT_DOFS..].copy_from_slice(&robot.initial_q);
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, true);
    }

    fn multibody(&self) -> &Multibody {
        self.world.multibody_joints.get(self.joints[0]).expect("joint 1 exists").0
    }

    /// Base pose and rates and joint angles and rates from the generalised coordinates.
    pub fn state(&self) -> MultibodyState {
        let n = self.joints.len();
        let mut st =
            MultibodyState { base: Vec2::zeros(), phi: 0.0, v_base: Vec2::zeros(), omega: 0.0, q: vec![0.0; n], qdot: vec![0.0; n] };
        self.read_state(&mut st);
        st
    }

    /// [`Self::state`] into an existing buffer, without allocating (for the step loop).
    pub fn read_state(&self, st: &mut MultibodyState) {
        let mb = self.multibody();
        let root = mb.root().joint().coords();
        let gv = mb.generalized_velocity();
        st.base = Vec2::new(root[0], root[1]);
        st.phi = root[ANGULAR_AXIS];
        st.v_base = Vec2::new(gv[0], gv[1]);
        st.omega = gv[2];
        for j in 1..=self.joints.len() {
            st.q[j - 1] = mb.link(j).expect("link j").joint().coords()[ANGULAR_AXIS];
            st.qdot[j - 1] = gv[ROOT_DOFS + j - 1];
        }
    }

    /// Holds joint j (1-based) at `theta_lock` with Rapier's implicit joint spring (`kp`,
    /// N m/rad) and dof damping (`kd`, N m s/rad), or frees it (`None`) leaving the joint
    /// damping `b` only.
    ///
    /// Both enter the multibody's mass matrix implicitly, so a 5e4 lock is stable at any
    /// step and deflects exactly τ/K_p (the test `locked_joint_deflects_tau_over_kp`).
    /// The alternative, a `MotorModel::ForceBased` position motor, is a soft velocity
    /// constraint solved by one Gauss–Seidel sweep: a prototype measured 70–500 % deflection
    /// error, cross-talk into other joints and momentum leaks, even at dt = 1e-4.
    pub fn set_lock(&mut self, j: usize, lock: Option<(Real, Real, Real)>, b: Real) {
        let (mb, _) = self.world.multibody_joints.get_mut(self.joints[0]).expect("joint 1 exists");
        let (kp, kd, target) = lock.unwrap_or((0.0, 0.0, 0.0));
        mb.link_mut(j).expect("link j").joint.set_spring(ANGULAR_AXIS, kp, target);
        mb.damping_mut()[ROOT_DOFS + j - 1] = kd + b;
    }

    /// Clears every user torque (they persist across steps otherwise).
    pub fn reset_torques(&mut self) {
        for &h in &self.bodies {
            self.world.bodies[h].reset_torques(true);
        }
    }

    /// A joint torque at joint j (1-based): +τ on link j, −τ on body j − 1.
    pub fn add_joint_torque(&mut self, j: usize, tau: Real) {
        self.world.bodies[self.bodies[j]].add_torque(tau, true);
        self.world.bodies[self.bodies[j - 1]].add_torque(-tau, true);
    }

    /// Sets every moving obstacle's next pose to its pose at time `t` (the end of the next
    /// step).
    pub fn move_obstacles(&mut self, model: &Model, t: Real) {
        for &(i, h) in &self.moving_obstacles {
            self.world.bodies[h].set_next_kinematic_position(model.obstacles[i].pose_at(t));
        }
    }

    /// Pose (centre, angle) of moving obstacle `i` (scenario index) as Rapier holds it, or
    /// `None` for a static one.
    pub fn obstacle_pose(&self, i: usize) -> Option<(Vec2, Real)> {
        let &(_, h) = self.moving_obstacles.iter().find(|(j, _)| *j == i)?;
        Some(space_robot::glam_adapter::from_pose(self.world.bodies[h].position()))
    }

    /// Pose (CM, angle) of body k as Rapier holds it.
    pub fn body_pose(&self, k: usize) -> (Vec2, Real) {
        let rb = &self.world.bodies[self.bodies[k]];
        let p = rb.position();
        space_robot::glam_adapter::from_pose(p)
    }
}

/// Inserts the base and links 1..n with their exact mass properties and massless box
/// colliders (group 1, seeing group 2); their handles, base first.
fn add_bodies(world: &mut PhysicsWorld, robot: &Robot) -> Vec<RigidBodyHandle> {
    let robot_groups = InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
    let mut bodies = Vec::with_capacity(robot.n + 1);
    for k in 0..=robot.n {
        let rb = RigidBodyBuilder::dynamic().can_sleep(false).additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            robot.body_mass(k),
            robot.body_inertia(k),
        ));
        let h = world.bodies.insert(rb);
        let half = if k == 0 {
            Vec2::new(robot.base_size[0], robot.base_size[1]) / 2.0
        } else {
            Vec2::new(robot.length[k - 1], robot.link_width) / 2.0
        };
        let collider = ColliderBuilder::cuboid(half.x, half.y).density(0.0).collision_groups(robot_groups);
        world.colliders.insert_with_parent(collider, h, &mut world.bodies);
        bodies.push(h);
    }
    bodies
}

/// Inserts revolute joint j between body j − 1 and link j, for j = 1..n; their handles.
fn add_joints(world: &mut PhysicsWorld, robot: &Robot, bodies: &[RigidBodyHandle]) -> Vec<MultibodyJointHandle> {
    let mut joints = Vec::with_capacity(robot.n);
    for j in 1..=robot.n {
        let parent_arm = if j == 1 { robot.joint1_offset } else { robot.length[j - 2] / 2.0 };
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(Vector::new(parent_arm, 0.0))
            .local_anchor2(Vector::new(-robot.length[j - 1] / 2.0, 0.0));
        let h = world.multibody_joints.insert(bodies[j - 1], bodies[j], joint, true).expect("a tree of revolute joints");
        joints.push(h);
    }
    joints
}

/// Inserts the obstacles as sensors (group 2, seeing group 1): the static ones on one fixed
/// body, each moving one on its own kinematic body; those bodies with their scenario index.
fn add_obstacles(world: &mut PhysicsWorld, model: &Model) -> Vec<(usize, RigidBodyHandle)> {
    let obstacle_groups = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
    let fixed = world.bodies.insert(RigidBodyBuilder::fixed());
    let mut moving_obstacles = Vec::new();
    for (i, o) in model.obstacles.iter().enumerate() {
        let c = ColliderBuilder::new(SharedShape::new(o.shape.clone())).sensor(true).collision_groups(obstacle_groups);
        if o.motion.is_static() {
            world.colliders.insert_with_parent(c.translation(to_glam(o.center)), fixed, &mut world.bodies);
        } else {
            let h = world.bodies.insert(RigidBodyBuilder::kinematic_position_based().pose(o.pose_at(0.0)));
            world.colliders.insert_with_parent(c, h, &mut world.bodies);
            moving_obstacles.push((i, h));
        }
    }
    moving_obstacles
}
