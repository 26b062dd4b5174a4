//! The robot as the exported files describe it: one frame per body, its origin at the
//! body's joint, its x axis along the body. The offsets are the local form of the shared
//! forward kinematics (`space_robot::robot::Kinematics::update`, the rigid model's own):
//! joint 1 at (r, 0) in the base frame, link j's CM at (l_j / 2, 0) and joint j + 1 at
//! (l_j, 0) in link j's frame. Written in the local frame, not differenced from world
//! positions, so that each is the scenario's number to the bit.
//!
//! Certified: the masses and rotary inertias are the scenario's (`Robot::from_scenario`);
//! the frames composed at any configuration put every joint and CM where the rigid
//! kinematics does (tests/mjcf_reads_back.rs). Not certified: the out-of-plane inertias and
//! the visual thickness, which no planar motion feels (see [`out_of_plane_inertia`]).

use space_robot::Scenario;
use space_robot::math::Real;
use space_robot::robot::Robot;

/// One rigid body of the exported chain, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Body {
    /// `base` or `link{j}`.
    pub name: String,
    /// Origin of this body's frame in its parent's frame (the world for the base), m.
    pub origin: [Real; 2],
    /// kg.
    pub mass: Real,
    /// Rotary inertia about the CM and the z axis, kg m².
    pub inertia: Real,
    /// CM in the body's frame, m.
    pub cm: [Real; 2],
    /// In-plane size of the visual box (x, y), centred on the CM, m.
    pub size: [Real; 2],
}

/// The exported robot: the base, the links in chain order, the joint damping and the
/// scenario's initial configuration.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ExportedRobot {
    /// The base: frame at its CM.
    pub base: Body,
    /// Link j at `links[j - 1]`: frame at joint j.
    pub links: Vec<Body>,
    /// Viscous damping b of every arm joint, N m s/rad (none on the base).
    pub joint_damping: Real,
    /// Initial base CM X, Y (m) and angle φ (rad).
    pub initial_base: [Real; 3],
    /// Initial relative joint angles θ, rad.
    pub initial_q: Vec<Real>,
    /// Out-of-plane thickness of every visual, m: the links' collision width.
    pub thickness: Real,
}

/// The name of link `j` (1-based): its body in MJCF, its link in URDF.
pub(crate) fn link_name(j: usize) -> String {
    format!("link{j}")
}

/// The name of joint `j` (1-based), between link j − 1 (the base for j = 1) and link j.
pub(crate) fn joint_name(j: usize) -> String {
    format!("joint{j}")
}

/// The name of the motor of joint `j` (1-based).
pub(crate) fn motor_name(j: usize) -> String {
    format!("motor{j}")
}

/// The out-of-plane rotary inertias (about the body's x and y axes through its CM) of a
/// body whose in-plane one is `izz`: `izz` too. No planar motion feels them (every joint
/// turns about z, the slides stay in the plane); engines check only that the three satisfy
/// the triangle inequality (Ixx + Iyy ≥ Izz …), which equal values do.
pub(crate) fn out_of_plane_inertia(izz: Real) -> Real {
    izz
}

/// The robot of a checked scenario (`crate::check_scenario`).
pub(crate) fn describe_robot(s: &Scenario) -> ExportedRobot {
    let robot = Robot::from_scenario(s);
    let base = Body {
        name: "base".into(),
        origin: [0.0, 0.0],
        mass: robot.base_mass,
        inertia: robot.base_inertia,
        cm: [0.0, 0.0],
        size: robot.base_size,
    };
    let links = (1..=robot.n).map(|j| link_body(&robot, j)).collect();
    ExportedRobot {
        base,
        links,
        joint_damping: robot.joint_damping,
        initial_base: [robot.initial_base.x, robot.initial_base.y, robot.initial_phi],
        initial_q: robot.initial_q.clone(),
        thickness: robot.link_width,
    }
}

/// Link `j` (1-based): its frame at joint j, `Kinematics::update`'s offsets in it.
fn link_body(robot: &Robot, j: usize) -> Body {
    let origin = if j == 1 { robot.joint1_offset } else { robot.length[j - 2] };
    Body {
        name: link_name(j),
        origin: [origin, 0.0],
        mass: robot.mass[j - 1],
        inertia: robot.inertia[j - 1],
        cm: [0.5 * robot.length[j - 1], 0.0],
        size: [robot.length[j - 1], robot.link_width],
    }
}
