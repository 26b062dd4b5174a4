//! The URDF export read back by an outside URDF parser (urdf-rs): the physics-relevant
//! content is each scenario's own, the base a planar joint from `world`, one continuous
//! joint about z per link, and no collision element anywhere.

use space_robot::Scenario;
use space_robot::robot::Robot;
use urdf_rs::{Joint, JointType, Link};

use crate::common::scenarios;

fn urdf(s: &Scenario) -> urdf_rs::Robot {
    urdf_rs::read_from_string(&export::urdf(s).unwrap()).expect("urdf-rs reads the export")
}

fn link<'a>(doc: &'a urdf_rs::Robot, name: &str) -> &'a Link {
    doc.links.iter().find(|l| l.name == name).unwrap_or_else(|| panic!("no link {name}"))
}

/// The joints from `world` outward along the robot (by parent and child, not file order).
fn chain(doc: &urdf_rs::Robot) -> Vec<&Joint> {
    let (mut parent, mut out) = ("world".to_string(), Vec::new());
    while let Some(j) = doc.joints.iter().find(|j| j.parent.link == parent && j.joint_type != JointType::Fixed) {
        out.push(j);
        parent = j.child.link.clone();
    }
    out
}

#[test]
fn urdf_links_carry_the_scenarios_masses_inertias_and_centres_of_mass() {
    for s in scenarios() {
        let (doc, robot) = (urdf(&s), Robot::from_scenario(&s));
        let joints = chain(&doc);
        assert_eq!(joints.len(), robot.n + 1, "{}: the base joint and one per link", s.name);
        let mut total = 0.0;
        for (k, joint) in joints.iter().enumerate() {
            let inertial = &link(&doc, &joint.child.link).inertial;
            // Numbers are written round-trip, so they read back bit for bit.
            assert_eq!(inertial.mass.value, robot.body_mass(k), "{}: body {k} mass", s.name);
            assert_eq!(inertial.inertia.izz, robot.body_inertia(k), "{}: body {k} inertia about z", s.name);
            let i = &inertial.inertia;
            assert_eq!([i.ixy, i.ixz, i.iyz], [0.0; 3], "{}: body {k}: principal axes along the body frame", s.name);
            assert!(i.ixx + i.iyy >= i.izz && i.ixx + i.izz >= i.iyy && i.iyy + i.izz >= i.ixx, "body {k}: a physical inertia");
            let cm = if k == 0 { 0.0 } else { robot.length[k - 1] / 2.0 };
            assert_eq!(*inertial.origin.xyz, [cm, 0.0, 0.0], "{}: body {k} CM (model.md §1: the midpoint)", s.name);
            assert_eq!(*inertial.origin.rpy, [0.0; 3]);
            let origin = match k {
                0 => 0.0,
                1 => robot.joint1_offset,
                _ => robot.length[k - 2],
            };
            assert_eq!(*joint.origin.xyz, [origin, 0.0, 0.0], "{}: body {k}'s frame at its joint", s.name);
            assert_eq!(*joint.origin.rpy, [0.0; 3]);
            total += inertial.mass.value;
        }
        let everything: f64 = doc.links.iter().map(|l| l.inertial.mass.value).sum();
        assert!((total - robot.total_mass()).abs() <= 1e-12 * robot.total_mass(), "{}: total mass {total}", s.name);
        assert_eq!(everything, total, "{}: nothing but the robot has mass", s.name);
    }
}

#[test]
fn urdf_joints_are_a_planar_base_then_one_damped_continuous_joint_per_link_about_z() {
    for s in scenarios() {
        let doc = urdf(&s);
        let joints = chain(&doc);
        let (base, arm) = joints.split_first().unwrap();
        assert_eq!((base.name.as_str(), &base.joint_type, base.child.link.as_str()), ("base_planar", &JointType::Planar, "base"));
        assert_eq!(*base.axis.xyz, [0.0, 0.0, 1.0], "the plane of motion is xy");
        for (j, joint) in (1..).zip(arm) {
            assert_eq!((joint.name.as_str(), &joint.joint_type), (format!("joint{j}").as_str(), &JointType::Continuous));
            assert_eq!(joint.child.link, format!("link{j}"));
            assert_eq!(*joint.axis.xyz, [0.0, 0.0, 1.0]);
            assert_eq!(joint.dynamics.as_ref().map(|d| d.damping), Some(s.links.joint_damping), "{}: joint {j}", s.name);
        }
        assert_eq!(arm.len(), s.n_links());
    }
}

#[test]
fn urdf_has_no_collision_element_and_massless_obstacles_fixed_to_world() {
    let s = Scenario::from_toml_str(space_robot::scenario::PAPER_MOVING_TOML).unwrap();
    let (text, doc) = (export::urdf(&s).unwrap(), urdf(&s));
    assert!(doc.links.iter().all(|l| l.collision.is_empty()) && !text.contains("<collision"), "nothing can touch");
    for o in &s.obstacles {
        let name = format!("obstacle/{}", o.name);
        let l = link(&doc, &name);
        assert_eq!(l.inertial.mass.value, 0.0, "{name} carries no mass");
        assert!(!l.visual.is_empty(), "{name} is shown");
        let joint = doc.joints.iter().find(|j| j.child.link == name).unwrap();
        assert_eq!((&joint.joint_type, joint.parent.link.as_str()), (&JointType::Fixed, "world"));
        assert_eq!(*joint.origin.xyz, [o.center[0], o.center[1], 0.0], "{name} at its centre at t = 0");
    }
    assert!(text.contains("its motion comes from the scenario"), "the moving obstacle says so");
}
