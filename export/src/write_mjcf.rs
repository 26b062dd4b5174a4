//! The robot as MJCF, MuJoCo's model format (docs/model.md §11).
//!
//! The tree: the base body at the world origin with three joints, slide `base_x` (axis x),
//! slide `base_y` (axis y) and hinge `base_angle` (axis z), all at the base CM; inside it
//! `link1` at joint 1, inside that `link2`, … each with its hinge `joint{j}` at its origin.
//! `qpos = qvel` order is therefore the rigid model's (X, Y, φ, θ₁ … θₙ), and since the
//! slides come before the hinge their rates are the CM velocity in world axes: MuJoCo's
//! mass matrix (`mj_fullM`) is the rigid model's `M(q)` entry for entry. `ctrl[j − 1]` is
//! τ_j through motor `motor{j}` (gear 1, unlimited). Timestep 1 ms, the default integrator.
//!
//! Certified (tests/mjcf_reads_back.rs, python/tests): masses, inertias, CMs, joint order
//! and axes, zero gravity, contacts off, the keyframe; MuJoCo's mass matrix equals the rigid
//! model's. Not certified: the visual geometry, which carries no mass
//! (`inertiafromgeom="false"`) and collides with nothing.

use space_robot::Scenario;

use crate::check_scenario::check_scenario;
use crate::describe_obstacles::{ExportedObstacle, describe_obstacles};
use crate::describe_robot::{Body, ExportedRobot, describe_robot, joint_name, motor_name, out_of_plane_inertia};
use crate::export_error::ExportError;
use crate::format_numbers::{list, num};
use crate::write_xml::XmlDocument;

/// The simulation step written into the file, s: the MuJoCo example's 1 ms.
const TIMESTEP: &str = "0.001";

/// The robot of `scenario` as an MJCF document. See the module docs for the conventions.
pub fn mjcf(scenario: &Scenario) -> Result<String, ExportError> {
    check_scenario(scenario)?;
    let robot = describe_robot(scenario);
    let obstacles = describe_obstacles(scenario)?;
    let mut doc = XmlDocument::new("MJCF")?;
    doc.open("mujoco", &[("model", &scenario.name)])?;
    doc.comment(HEADER)?;
    doc.leaf("compiler", &[("angle", "radian"), ("inertiafromgeom", "false"), ("autolimits", "true")])?;
    doc.open("option", &[("timestep", TIMESTEP), ("gravity", "0 0 0")])?;
    doc.leaf("flag", &[("contact", "disable")])?;
    doc.close("option")?;
    doc.open("default", &[])?;
    doc.leaf("geom", &[("contype", "0"), ("conaffinity", "0"), ("group", "1")])?;
    doc.close("default")?;
    write_meshes(&mut doc, &obstacles, robot.thickness)?;
    doc.open("worldbody", &[])?;
    write_chain(&mut doc, &robot)?;
    write_obstacles(&mut doc, &obstacles)?;
    doc.close("worldbody")?;
    write_motors(&mut doc, robot.links.len())?;
    write_keyframe(&mut doc, &robot, &obstacles)?;
    doc.close("mujoco")?;
    doc.finish()
}

/// The file's first comment: what the coordinates are.
const HEADER: &str = "The free-floating planar robot of an xcheck scenario (docs/model.md section 11). SI units, angles in rad. \
qpos and qvel: (X, Y, phi, theta_1 ... theta_n): base CM in world axes (slides base_x, base_y), base angle (hinge base_angle \
about the CM), relative joint angles (hinges joint1 ... jointn); ctrl[j-1] is the torque of joint j, N m. Zero gravity, \
contacts off, every geom visual only. The scenario's initial configuration: keyframe 'initial'.";

/// The obstacles' prisms: each polygon at z = ±thickness / 2 (MuJoCo takes their hull).
fn write_meshes(doc: &mut XmlDocument, obstacles: &[ExportedObstacle], thickness: f64) -> Result<(), ExportError> {
    if obstacles.is_empty() {
        return Ok(());
    }
    doc.open("asset", &[])?;
    for o in obstacles {
        let h = thickness / 2.0;
        let vertex = list(o.vertices.iter().flat_map(|v| [v[0], v[1], -h, v[0], v[1], h]));
        doc.leaf("mesh", &[("name", &o.body_name), ("vertex", &vertex)])?;
    }
    doc.close("asset")
}

/// The base and the nested links, then every body closed.
fn write_chain(doc: &mut XmlDocument, robot: &ExportedRobot) -> Result<(), ExportError> {
    doc.open("body", &[("name", &robot.base.name), ("pos", &position(robot.base.origin))])?;
    doc.leaf("joint", &[("name", "base_x"), ("type", "slide"), ("axis", "1 0 0")])?;
    doc.leaf("joint", &[("name", "base_y"), ("type", "slide"), ("axis", "0 1 0")])?;
    doc.leaf("joint", &[("name", "base_angle"), ("type", "hinge"), ("axis", "0 0 1")])?;
    write_mass_and_visual(doc, &robot.base, robot.thickness)?;
    let damping = num(robot.joint_damping);
    for (k, link) in robot.links.iter().enumerate() {
        doc.open("body", &[("name", &link.name), ("pos", &position(link.origin))])?;
        doc.leaf("joint", &[("name", &joint_name(k + 1)), ("type", "hinge"), ("axis", "0 0 1"), ("damping", &damping)])?;
        write_mass_and_visual(doc, link, robot.thickness)?;
    }
    for _ in 0..=robot.links.len() {
        doc.close("body")?;
    }
    Ok(())
}

/// A body's `<inertial>` (mass, CM, rotary inertia) and its visual box on the CM.
fn write_mass_and_visual(doc: &mut XmlDocument, body: &Body, thickness: f64) -> Result<(), ExportError> {
    let side = out_of_plane_inertia(body.inertia);
    let inertia = list([side, side, body.inertia]);
    doc.leaf("inertial", &[("pos", &position(body.cm)), ("mass", &num(body.mass)), ("diaginertia", &inertia)])?;
    let half = list([body.size[0] / 2.0, body.size[1] / 2.0, thickness / 2.0]);
    doc.leaf("geom", &[("type", "box"), ("pos", &position(body.cm)), ("size", &half), ("rgba", "0.6 0.6 0.7 1")])
}

/// Static obstacles as fixed bodies, moving ones as mocap bodies with their motion noted.
fn write_obstacles(doc: &mut XmlDocument, obstacles: &[ExportedObstacle]) -> Result<(), ExportError> {
    for o in obstacles {
        let pos = position(o.center);
        let mut attributes = vec![("name", o.body_name.as_str()), ("pos", pos.as_str())];
        if let Some(motion) = &o.motion {
            doc.comment(&format!(
                "A moving obstacle: its motion comes from the scenario ({motion}); set data.mocap_pos and mocap_quat from it at every step. Shown at t = 0."
            ))?;
            attributes.push(("mocap", "true"));
        }
        doc.open("body", &attributes)?;
        doc.leaf("geom", &[("type", "mesh"), ("mesh", &o.body_name), ("rgba", "0.8 0.3 0.3 0.6")])?;
        doc.close("body")?;
    }
    Ok(())
}

/// One motor per arm joint; the base is not actuated.
fn write_motors(doc: &mut XmlDocument, n: usize) -> Result<(), ExportError> {
    doc.open("actuator", &[])?;
    for j in 1..=n {
        doc.leaf("motor", &[("name", &motor_name(j)), ("joint", &joint_name(j)), ("gear", "1")])?;
    }
    doc.close("actuator")
}

/// The scenario's initial configuration, at rest, the mocap bodies at their t = 0 centres.
fn write_keyframe(doc: &mut XmlDocument, robot: &ExportedRobot, obstacles: &[ExportedObstacle]) -> Result<(), ExportError> {
    let qpos = list(robot.initial_base.iter().chain(&robot.initial_q).copied());
    let mocap: Vec<f64> = obstacles.iter().filter(|o| o.motion.is_some()).flat_map(|o| [o.center[0], o.center[1], 0.0]).collect();
    let mpos = list(mocap.iter().copied());
    let mut attributes = vec![("name", "initial"), ("time", "0"), ("qpos", qpos.as_str())];
    if !mocap.is_empty() {
        attributes.push(("mpos", mpos.as_str()));
    }
    doc.open("keyframe", &[])?;
    doc.leaf("key", &attributes)?;
    doc.close("keyframe")
}

/// A planar point as an MJCF position, z = 0.
fn position(p: [f64; 2]) -> String {
    list([p[0], p[1], 0.0])
}
