//! The robot as URDF (docs/model.md §11), for Pinocchio, ROS tools and any URDF loader.
//!
//! The tree: a massless root link `world`; the planar joint `base_planar` (axis z, the
//! plane xy) from it to link `base`, whose frame is at the base CM; then continuous (not
//! limited) joints `joint{j}` about z, from link j − 1 (the base) to `link{j}`, whose frame
//! is at joint j. Inertials are the scenario's (CM offset, mass, rotary inertia about the
//! CM). One `<transmission>` (an effort motor, reduction 1) per arm joint. No `<collision>`
//! element at all, so nothing can touch; obstacles are visual links fixed to `world`.
//!
//! URDF has no gravity: the loader's applies. Pinocchio's default is −9.81 along z, normal
//! to the plane of motion, so it does no work on any joint and the planar dynamics are those
//! of zero gravity; set it to zero all the same. Pinocchio (`buildModelFromUrdf`, no root
//! joint argument) reads `base_planar` as a JointModelPlanar (nq 4: X, Y, cos φ, sin φ;
//! nv 3: the base CM velocity in the **base** frame, φ̇) and each continuous joint as a
//! JointModelRUBZ (nq 2: cos θ, sin θ; nv 1: θ̇); no floating root joint is needed.
//!
//! Certified (tests/urdf_reads_back.rs, python/tests): an outside parser (urdf-rs) reads it
//! back with the scenario's masses, inertias, CMs, joint order and axes; Pinocchio's mass
//! matrix and forward dynamics equal the rigid model's. Not certified: the visuals.

use space_robot::Scenario;

use crate::check_scenario::check_scenario;
use crate::describe_obstacles::{ExportedObstacle, describe_obstacles};
use crate::describe_robot::{Body, ExportedRobot, describe_robot, joint_name, motor_name, out_of_plane_inertia};
use crate::export_error::ExportError;
use crate::format_numbers::{list, num};
use crate::write_xml::XmlDocument;

/// The root link every other is attached to.
const WORLD: &str = "world";

/// The robot of `scenario` as a URDF document. See the module docs for the conventions.
pub fn urdf(scenario: &Scenario) -> Result<String, ExportError> {
    check_scenario(scenario)?;
    let robot = describe_robot(scenario);
    let obstacles = describe_obstacles(scenario)?;
    let mut doc = XmlDocument::new("URDF")?;
    doc.open("robot", &[("name", &scenario.name)])?;
    doc.comment(HEADER)?;
    doc.leaf("link", &[("name", WORLD)])?;
    write_link(&mut doc, &robot.base, robot.thickness)?;
    write_joint(&mut doc, "base_planar", "planar", WORLD, &robot.base, None)?;
    for (k, link) in robot.links.iter().enumerate() {
        let parent = if k == 0 { &robot.base.name } else { &robot.links[k - 1].name };
        write_link(&mut doc, link, robot.thickness)?;
        write_joint(&mut doc, &joint_name(k + 1), "continuous", parent, link, Some(robot.joint_damping))?;
    }
    write_transmissions(&mut doc, &robot)?;
    for o in &obstacles {
        write_obstacle(&mut doc, o, robot.thickness)?;
    }
    doc.close("robot")?;
    doc.finish()
}

/// The file's first comment: what the coordinates are.
const HEADER: &str = "The free-floating planar robot of an xcheck scenario (docs/model.md section 11). SI units, angles in rad. \
Generalised coordinates (X, Y, phi, theta_1 ... theta_n): base CM in world axes and base angle (planar joint base_planar, \
the base frame at the base CM), relative joint angles (continuous joints joint1 ... jointn about z). Pinocchio: q = (X, Y, \
cos phi, sin phi, cos theta_1, sin theta_1, ...), v = (base CM velocity in the base frame, phi rate, theta rates). Set gravity \
to zero. No collision elements; obstacles are visual links fixed to world.";

/// A link with its inertial and visual box.
fn write_link(doc: &mut XmlDocument, body: &Body, thickness: f64) -> Result<(), ExportError> {
    doc.open("link", &[("name", &body.name)])?;
    doc.open("inertial", &[])?;
    doc.leaf("origin", &[("xyz", &position(body.cm)), ("rpy", "0 0 0")])?;
    doc.leaf("mass", &[("value", &num(body.mass))])?;
    let (side, izz) = (num(out_of_plane_inertia(body.inertia)), num(body.inertia));
    let inertia = [("ixx", side.as_str()), ("ixy", "0"), ("ixz", "0"), ("iyy", side.as_str()), ("iyz", "0"), ("izz", izz.as_str())];
    doc.leaf("inertia", &inertia)?;
    doc.close("inertial")?;
    write_box(doc, body.cm, 0.0, [body.size[0], body.size[1], thickness])?;
    doc.close("link")
}

/// A joint from `parent` to `child` about z at the child's origin; `damping` for the arm's.
fn write_joint(doc: &mut XmlDocument, name: &str, kind: &str, parent: &str, child: &Body, damping: Option<f64>) -> Result<(), ExportError> {
    doc.open("joint", &[("name", name), ("type", kind)])?;
    doc.leaf("origin", &[("xyz", &position(child.origin)), ("rpy", "0 0 0")])?;
    doc.leaf("parent", &[("link", parent)])?;
    doc.leaf("child", &[("link", &child.name)])?;
    doc.leaf("axis", &[("xyz", "0 0 1")])?;
    if let Some(b) = damping {
        doc.leaf("dynamics", &[("damping", &num(b)), ("friction", "0")])?;
    }
    doc.close("joint")
}

/// One effort motor per arm joint.
fn write_transmissions(doc: &mut XmlDocument, robot: &ExportedRobot) -> Result<(), ExportError> {
    for j in 1..=robot.links.len() {
        doc.open("transmission", &[("name", &motor_name(j))])?;
        doc.text_leaf("type", "transmission_interface/SimpleTransmission")?;
        doc.open("joint", &[("name", &joint_name(j))])?;
        doc.text_leaf("hardwareInterface", "hardware_interface/EffortJointInterface")?;
        doc.close("joint")?;
        doc.open("actuator", &[("name", &motor_name(j))])?;
        doc.text_leaf("mechanicalReduction", "1")?;
        doc.close("actuator")?;
        doc.close("transmission")?;
    }
    Ok(())
}

/// An obstacle: a massless link outlined by one thin box per polygon edge, fixed to
/// `world` at its centre at t = 0 (URDF cannot move it; a moving one says so).
fn write_obstacle(doc: &mut XmlDocument, o: &ExportedObstacle, thickness: f64) -> Result<(), ExportError> {
    if let Some(motion) = &o.motion {
        doc.comment(&format!("A moving obstacle, shown at t = 0: its motion comes from the scenario ({motion})."))?;
    }
    doc.open("link", &[("name", &o.body_name)])?;
    let radius = o.vertices.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
    for (k, a) in o.vertices.iter().enumerate() {
        let b = o.vertices[(k + 1) % o.vertices.len()];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy);
        if length > 0.0 {
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            write_box(doc, mid, dy.atan2(dx), [length, 0.05 * radius, thickness])?;
        }
    }
    doc.close("link")?;
    doc.open("joint", &[("name", &format!("{}/fixed", o.body_name)), ("type", "fixed")])?;
    doc.leaf("origin", &[("xyz", &position(o.center)), ("rpy", "0 0 0")])?;
    doc.leaf("parent", &[("link", WORLD)])?;
    doc.leaf("child", &[("link", &o.body_name)])?;
    doc.close("joint")
}

/// A `<visual>` box of full `size` centred at `center`, turned by `angle` about z.
fn write_box(doc: &mut XmlDocument, center: [f64; 2], angle: f64, size: [f64; 3]) -> Result<(), ExportError> {
    doc.open("visual", &[])?;
    doc.leaf("origin", &[("xyz", &position(center)), ("rpy", &list([0.0, 0.0, angle]))])?;
    doc.open("geometry", &[])?;
    doc.leaf("box", &[("size", &list(size))])?;
    doc.close("geometry")?;
    doc.close("visual")
}

/// A planar point as a URDF position, z = 0.
fn position(p: [f64; 2]) -> String {
    list([p[0], p[1], 0.0])
}
