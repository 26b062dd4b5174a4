//! The MJCF export read back by an XML reader: the physics-relevant content is each
//! scenario's own (masses, inertias, CMs, joint order and axes, damping, the initial
//! configuration), with zero gravity, contacts off and one motor per joint.

use space_robot::Scenario;
use space_robot::robot::Robot;

use crate::common::{Element, parse, scenarios};

fn mjcf(s: &Scenario) -> Element {
    parse(&export::mjcf(s).unwrap())
}

/// The base body, then each link's body in chain order (each the only body in its parent).
fn chain(doc: &Element) -> Vec<&Element> {
    let world = doc.one("worldbody");
    let mut body = world.all("body").find(|b| b.attr("name") == "base").expect("a base body");
    let mut out = vec![body];
    while let Some(next) = body.all("body").next() {
        assert_eq!(body.all("body").count(), 1, "{} has one child body", body.attr("name"));
        out.push(next);
        body = next;
    }
    out
}

#[test]
fn mjcf_bodies_carry_the_scenarios_masses_inertias_and_centres_of_mass() {
    for s in scenarios() {
        let (doc, robot) = (mjcf(&s), Robot::from_scenario(&s));
        let bodies = chain(&doc);
        assert_eq!(bodies.len(), robot.n + 1, "{}: the base and every link", s.name);
        let mut total = 0.0;
        for (k, body) in bodies.iter().enumerate() {
            let inertial = body.one("inertial");
            // Numbers are written round-trip, so they read back bit for bit.
            assert_eq!(inertial.numbers("mass"), [robot.body_mass(k)], "{}: body {k} mass", s.name);
            assert_eq!(inertial.numbers("diaginertia")[2], robot.body_inertia(k), "{}: body {k} inertia about z", s.name);
            let cm = if k == 0 { 0.0 } else { robot.length[k - 1] / 2.0 };
            assert_eq!(inertial.numbers("pos"), [cm, 0.0, 0.0], "{}: body {k} CM (model.md §1: the midpoint)", s.name);
            let origin = match k {
                0 => 0.0,
                1 => robot.joint1_offset,
                _ => robot.length[k - 2],
            };
            assert_eq!(body.numbers("pos"), [origin, 0.0, 0.0], "{}: body {k} at its joint", s.name);
            total += inertial.numbers("mass")[0];
        }
        assert!((total - robot.total_mass()).abs() <= 1e-12 * robot.total_mass(), "{}: total mass {total}", s.name);
    }
}

#[test]
fn mjcf_joints_are_slide_x_slide_y_hinge_z_then_one_damped_hinge_per_link() {
    for s in scenarios() {
        let doc = mjcf(&s);
        let bodies = chain(&doc);
        let joints: Vec<&Element> = bodies.iter().flat_map(|b| b.all("joint")).collect();
        let n = s.n_links();
        assert_eq!(joints.len(), n + 3, "{}: three base joints and one per link", s.name);
        let base = [("base_x", "slide", [1.0, 0.0, 0.0]), ("base_y", "slide", [0.0, 1.0, 0.0]), ("base_angle", "hinge", [0.0, 0.0, 1.0])];
        for (joint, (name, kind, axis)) in joints.iter().zip(base) {
            assert_eq!((joint.attr("name"), joint.attr("type"), joint.numbers("axis")), (name, kind, axis.to_vec()));
            assert!(joint.get("pos").is_none_or(|_| joint.numbers("pos") == [0.0; 3]), "{name} at the base CM");
            assert!(joint.get("damping").is_none_or(|_| joint.numbers("damping") == [0.0]), "{name}: the base is undamped");
        }
        for (j, body) in bodies.iter().enumerate().skip(1) {
            let joint = body.one("joint");
            assert_eq!((joint.attr("name"), joint.attr("type")), (format!("joint{j}").as_str(), "hinge"));
            assert_eq!(joint.numbers("axis"), [0.0, 0.0, 1.0]);
            assert_eq!(joint.numbers("damping"), [s.links.joint_damping], "{}: joint {j}", s.name);
        }
    }
}

#[test]
fn mjcf_has_zero_gravity_no_contact_and_one_motor_per_joint() {
    for s in scenarios() {
        let doc = mjcf(&s);
        let option = doc.one("option");
        assert_eq!(option.numbers("gravity"), [0.0; 3]);
        assert_eq!(option.one("flag").attr("contact"), "disable");
        let default_geom = doc.one("default").one("geom");
        assert_eq!((default_geom.attr("contype"), default_geom.attr("conaffinity")), ("0", "0"));
        for geom in doc.one("worldbody").descendants().into_iter().filter(|e| e.tag == "geom") {
            assert!(geom.get("contype").is_none() && geom.get("conaffinity").is_none(), "a geom overrides the contact-free default");
            assert!(geom.get("class").is_none(), "a geom leaves the default class");
        }
        let motors: Vec<&Element> = doc.one("actuator").children.iter().collect();
        assert_eq!(motors.len(), s.n_links(), "{}", s.name);
        for (j, motor) in (1..).zip(motors) {
            assert_eq!(
                (motor.tag.as_str(), motor.attr("joint"), motor.numbers("gear")),
                ("motor", format!("joint{j}").as_str(), vec![1.0])
            );
            assert!(motor.get("ctrlrange").is_none(), "an unlimited torque");
        }
    }
}

#[test]
fn mjcf_keyframe_is_the_scenarios_initial_configuration() {
    for s in scenarios() {
        let key = mjcf(&s).one("keyframe").one("key").clone();
        let robot = Robot::from_scenario(&s);
        let mut want = vec![robot.initial_base.x, robot.initial_base.y, robot.initial_phi];
        want.extend(&robot.initial_q);
        assert_eq!(key.attr("name"), "initial");
        assert_eq!(key.numbers("qpos"), want, "{}: qpos = (X, Y, φ, θ) in rad", s.name);
        assert!(key.get("qvel").is_none(), "at rest");
    }
}

#[test]
fn mjcf_obstacles_are_fixed_or_mocap_bodies_with_their_exact_polygons() {
    let s = Scenario::from_toml_str(space_robot::scenario::PAPER_MOVING_TOML).unwrap();
    let doc = mjcf(&s);
    let world = doc.one("worldbody");
    let meshes = doc.one("asset");
    for (i, o) in s.obstacles.iter().enumerate() {
        let name = format!("obstacle/{}", o.name);
        let (index, body) = world.children.iter().enumerate().find(|(_, b)| b.get("name") == Some(&name)).expect("a body per obstacle");
        assert!(body.get("mocap").is_some() == o.motion.is_some(), "{name}: mocap exactly when it moves");
        assert!(body.all("joint").next().is_none() && body.all("inertial").next().is_none(), "{name} is no dynamic body");
        assert_eq!(body.numbers("pos"), [o.center[0], o.center[1], 0.0]);
        let noted = world.comments.iter().any(|(at, text)| *at == index && text.contains("comes from the scenario"));
        assert_eq!(noted, o.motion.is_some(), "{name}: a moving obstacle says where its motion comes from");
        let mesh = meshes.all("mesh").find(|m| m.attr("name") == body.one("geom").attr("mesh")).unwrap();
        let shape = space_robot::obstacles::Obstacle::from_params(&s.obstacles[i]).unwrap();
        let vertex = mesh.numbers("vertex");
        assert_eq!(vertex.len(), 6 * shape.vertices.len(), "{name}: each vertex at two heights");
        for (k, v) in shape.vertices.iter().enumerate() {
            assert_eq!(&vertex[6 * k..6 * k + 2], &[v.x, v.y], "{name}: vertex {k}");
        }
    }
    let moving = s.obstacles.iter().filter(|o| o.motion.is_some()).count();
    assert!(moving > 0, "the scenario has a moving obstacle");
    assert_eq!(doc.one("keyframe").one("key").numbers("mpos").len(), 3 * moving, "the keyframe places every mocap body");
}

#[test]
fn mjcf_frames_at_the_keyframe_put_every_joint_and_cm_where_the_rigid_kinematics_does() {
    use space_robot::math::{Vec2, rotate};
    use space_robot::robot::Kinematics;
    for s in scenarios() {
        let (doc, robot) = (mjcf(&s), Robot::from_scenario(&s));
        let qpos = doc.one("keyframe").one("key").numbers("qpos");
        let mut kin = Kinematics::new(robot.n);
        kin.update(&robot, Vec2::new(qpos[0], qpos[1]), qpos[2], &qpos[3..]);
        // Compose the file's frames: each body at its `pos` in its parent, turned by its hinge.
        let (mut origin, mut angle) = (Vec2::new(qpos[0], qpos[1]), qpos[2]);
        for (j, body) in chain(&doc).iter().enumerate().skip(1) {
            let p = body.numbers("pos");
            origin += rotate(Vec2::new(p[0], p[1]), angle);
            angle += qpos[2 + j];
            let c = body.one("inertial").numbers("pos");
            let cm = origin + rotate(Vec2::new(c[0], c[1]), angle);
            // Two compositions of the same rotations over at most 24 links of a 3 m arm:
            // round-off of a few ulps of 5 m per link.
            assert!((origin - kin.joint(j)).norm() < 1e-12, "{}: joint {j} at {origin:?}, kinematics {:?}", s.name, kin.joint(j));
            assert!((cm - kin.link_cm[j - 1]).norm() < 1e-12, "{}: CM {j} at {cm:?}, kinematics {:?}", s.name, kin.link_cm[j - 1]);
        }
    }
}
