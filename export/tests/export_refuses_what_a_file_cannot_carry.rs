//! A scenario the files cannot carry is refused, naming the key, by both exports; nothing
//! panics and nothing half-written comes back.

use export::ExportError;
use space_robot::Scenario;

/// Both exports of `s`, which must fail the same way; the MJCF error is returned.
fn refused(s: &Scenario) -> ExportError {
    let (m, u) = (export::mjcf(s).unwrap_err(), export::urdf(s).unwrap_err());
    assert_eq!(m.to_string(), u.to_string(), "both formats refuse alike");
    m
}

/// A change that makes a scenario unexportable.
type Spoil = fn(&mut Scenario);

#[test]
fn a_non_positive_or_non_finite_value_is_refused_with_its_key() {
    let cases: [(&str, Spoil); 4] = [
        ("links.mass[2]", |s| s.links.mass[2] = -1.0),
        ("links.inertia[0]", |s| s.links.inertia[0] = 0.0),
        ("links.initial_angles[5]", |s| s.links.initial_angles[5] = f64::NAN),
        ("base.mass", |s| s.base.mass = f64::INFINITY),
    ];
    for (key, spoil) in cases {
        let mut s = Scenario::paper();
        spoil(&mut s);
        match refused(&s) {
            ExportError::Value { key: k, .. } => assert_eq!(k, key),
            other => panic!("{key}: {other}"),
        }
    }
}

#[test]
fn a_per_link_list_of_another_length_is_refused() {
    let mut s = Scenario::paper();
    s.links.inertia.pop();
    assert!(matches!(refused(&s), ExportError::ListLength { key: "links.inertia", found: 5, expected: 6 }));
    s.links = Scenario::paper().links;
    s.links.length.clear();
    assert!(matches!(refused(&s), ExportError::NoLinks));
}

#[test]
fn a_control_character_or_a_repeated_obstacle_name_is_refused() {
    let mut s = Scenario::paper();
    s.obstacles[1].name = "bad\u{0}name".into();
    assert!(matches!(refused(&s), ExportError::Name { key, .. } if key == "obstacles[1].name"));
    s.obstacles[1].name = s.obstacles[0].name.clone();
    assert!(matches!(refused(&s), ExportError::Name { key, .. } if key == "obstacles[1].name"));
}

#[test]
fn an_obstacle_whose_shape_cannot_be_built_is_refused_with_its_name() {
    let mut s = Scenario::paper();
    s.obstacles[0].polygon = None;
    s.obstacles[0].vertices = None;
    assert!(matches!(refused(&s), ExportError::Obstacle { name, .. } if name == s.obstacles[0].name));
}
