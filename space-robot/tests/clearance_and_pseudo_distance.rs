//! Guards pseudo-distance and exact clearance on cases computed by hand.

use approx::assert_abs_diff_eq;
use parry2d_f64::shape::ConvexPolygon;
use parry2d_f64::shape::Cuboid;
use space_robot::glam_adapter::pose;
use space_robot::math::Vec2;
use space_robot::obstacles::pseudo_distance::{along_arm, at_point};
use space_robot::obstacles::signed_distance;
use space_robot::obstacles::{Obstacle, regular_polygon};
use space_robot::robot::Kinematics;
use space_robot::scenario::{ObstacleParams, RegularPolygon};

/// A parry polygon from counter-clockwise vertices.
fn polygon(v: &[Vec2]) -> ConvexPolygon {
    ConvexPolygon::from_convex_polyline_unmodified(v.iter().map(|&p| space_robot::glam_adapter::to_glam(p)).collect()).unwrap()
}

fn hexagon() -> Obstacle {
    let polygon = Some(RegularPolygon { sides: 6, side: 0.2, rotation: 0.0 });
    Obstacle::from_params(&ObstacleParams {
        name: "hexagon".into(),
        center: [0.9, 0.72],
        barrier_radius: 0.24,
        polygon,
        vertices: None,
        motion: None,
        rotation_rate: None,
    })
    .unwrap()
}

fn link_rect() -> Cuboid {
    Cuboid::new(space_robot::glam_adapter::to_glam(Vec2::new(0.25, 0.02)))
}

#[test]
fn link_touching_the_hexagon_edge_has_zero_clearance() {
    let h = hexagon();
    // The hexagon's top edge (vertices at 60° and 120°) lies at y = c_y + 0.2 sin 60°.
    let top = h.center.y + 0.2 * (60f64).to_radians().sin();
    let hex = polygon(&h.vertices);
    // A horizontal link whose lower face rests on that edge: centre 0.02 above it.
    let touching = signed_distance(&pose(Vec2::new(0.9, top + 0.02), 0.0), &link_rect(), &pose(h.center, 0.0), &hex);
    assert_abs_diff_eq!(touching, 0.0, epsilon = 1e-9);
    let apart = signed_distance(&pose(Vec2::new(0.9, top + 0.05), 0.0), &link_rect(), &pose(h.center, 0.0), &hex);
    assert_abs_diff_eq!(apart, 0.03, epsilon = 1e-9);
    // 1 cm into the edge: penetration depth 1 cm.
    let pen = signed_distance(&pose(Vec2::new(0.9, top + 0.01), 0.0), &link_rect(), &pose(h.center, 0.0), &hex);
    assert_abs_diff_eq!(pen, -0.01, epsilon = 1e-9);
}

#[test]
fn square_vertex_inside_a_link_is_a_penetration() {
    // Obstacle 2: square side 0.15 centred (2.0, 0.15), axis-aligned; top-right vertex (2.075, 0.225).
    let sq = polygon(&regular_polygon(4, 0.15, 45f64.to_radians()));
    let c = Vec2::new(2.0, 0.15);
    // A link at −45°, across the diagonal, whose face towards the square passes 5 mm beyond
    // that vertex: the vertex is 5 mm inside the link.
    let normal = Vec2::new(1.0, 1.0).normalize();
    let vertex = Vec2::new(2.075, 0.225);
    let centre = vertex + (0.02 - 0.005) * normal; // the face is 2 cm from the centreline
    let d = signed_distance(&pose(centre, -45f64.to_radians()), &link_rect(), &pose(c, 0.0), &sq);
    assert_abs_diff_eq!(d, -0.005, epsilon = 1e-9);
}

#[test]
fn a_link_crossing_the_barrier_circle_may_miss_the_polygon() {
    // Pseudo-distance says "collision" while the true shapes are apart: a link passing
    // 0.22 m above the hexagon's centre is inside the 0.24 m barrier but 0.22 − 0.1732 − 0.02
    // = 2.68 cm clear of the top edge.
    let h = hexagon();
    let mut kin = Kinematics::new(2);
    kin.points = vec![Vec2::new(0.5, 0.94), Vec2::new(1.0, 0.94), Vec2::new(1.3, 0.94)];
    kin.psi = vec![0.0, 0.0];
    let pa = along_arm(&kin, &h, 0.0);
    assert_abs_diff_eq!(pa, 0.22 * 0.22 - 0.24 * 0.24, epsilon = 1e-12);
    assert!(pa < 0.0);
    let gap = signed_distance(&pose(Vec2::new(0.75, 0.94), 0.0), &link_rect(), &pose(h.center, 0.0), &polygon(&h.vertices));
    assert_abs_diff_eq!(gap, 0.22 - 0.2 * (60f64).to_radians().sin() - 0.02, epsilon = 1e-9);
}

#[test]
fn pseudo_distance_is_eq_28() {
    assert_abs_diff_eq!(at_point(Vec2::new(0.9 + 0.3, 0.72 + 0.4), Vec2::new(0.9, 0.72), 0.24), 0.25 - 0.0576, epsilon = 1e-15);
    assert_eq!(at_point(Vec2::new(0.24, 0.0), Vec2::zeros(), 0.24), 0.0);
}

proptest::proptest! {
    /// The bounding circles and capsules of `robot_clearance` never change the answer: it equals
    /// the least clearance over every body, computed one by one.
    #[test]
    fn robot_clearance_is_the_least_over_all_bodies(
        base in (-0.5..0.5f64, -0.5..0.5f64), phi in -3.0..3.0f64, q in proptest::collection::vec(-3.0..3.0f64, 6)
    ) {
        let s = space_robot::Scenario::paper();
        let m = space_robot::Model::new(&s);
        let mut kin = Kinematics::new(6);
        kin.update(&m.robot, Vec2::new(base.0, base.1), phi, &q);
        for i in 0..m.obstacles.len() {
            let brute = (0..=6).map(|k| m.shapes.body_clearance(&kin, k, i, 0.0)).fold(f64::INFINITY, f64::min);
            proptest::prop_assert_eq!(m.shapes.robot_clearance(&kin, i, 0.0), brute);
        }
    }
}
