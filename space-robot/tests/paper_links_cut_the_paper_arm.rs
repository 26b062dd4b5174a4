//! The scaling study's scenarios (`Scenario::paper_links`) must be the paper's arm cut into
//! pieces: same tip, same total mass and length, and held straight the same inertia.

use space_robot::math::{Real, Vec2};
use space_robot::robot::Kinematics;
use space_robot::robot::Robot;
use space_robot::{Limits, Scenario};

/// Moment of inertia of the whole robot about its CM at the initial pose, kg m².
fn inertia_about_cm(robot: &Robot) -> (Vec2, Real) {
    let mut kin = Kinematics::new(robot.n);
    kin.update(robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
    let m = robot.total_mass();
    let c = (0..=robot.n).map(|k| kin.body_pose(k).0 * robot.body_mass(k)).fold(Vec2::zeros(), |a, b| a + b) / m;
    let i = (0..=robot.n).map(|k| robot.body_inertia(k) + robot.body_mass(k) * (kin.body_pose(k).0 - c).norm_squared()).sum();
    (kin.tip(), i)
}

#[test]
fn cut_arms_keep_the_paper_tip_mass_length_and_inertia() {
    let paper = Robot::from_scenario(&Scenario::paper());
    let (tip0, i0) = inertia_about_cm(&paper);
    for n in [12, 24, 48, 96] {
        let s = Scenario::paper_links(n).unwrap();
        assert_eq!(s.n_links(), n);
        let r = Robot::from_scenario(&s);
        assert!((r.total_mass() - paper.total_mass()).abs() < 1e-12);
        assert!((r.reach() - paper.reach()).abs() < 1e-12, "n = {n}: reach {} vs {}", r.reach(), paper.reach());
        let (tip, i) = inertia_about_cm(&r);
        // Sums of n terms of order 1: rounding stays below 1e-12.
        assert!((tip - tip0).norm() < 1e-12, "n = {n}: tip {tip:?} vs {tip0:?}");
        assert!((i - i0).abs() < 1e-10 * i0, "n = {n}: inertia {i} vs {i0}");
        // Stage III's pairs land on the first joint of the paper's links 1, 4 and 6.
        let k = n / 6;
        let pairs: Vec<[usize; 2]> = s.stage("III").unwrap().switches().unwrap().iter().map(|w| w.active).collect();
        assert_eq!(pairs, vec![[1, 3 * k + 1], [3 * k + 1, 5 * k + 1], [1, 5 * k + 1]]);
    }
}

#[test]
fn six_links_are_the_paper_and_bad_counts_are_refused() {
    let s = Scenario::paper_links(6).unwrap();
    assert_eq!((s.links.clone(), s.stages.clone()), (Scenario::paper().links, Scenario::paper().stages));
    for n in [0, 5, 7, 13] {
        let e = Scenario::paper_links(n).unwrap_err().to_string();
        assert!(e.contains("--links") && e.contains(&n.to_string()), "{e}");
    }
    let e = Scenario::paper_links(132).unwrap_err().to_string();
    assert!(e.contains("limit"), "{e}");
    let mut l = Limits::default();
    l.set("links=200").unwrap();
    assert_eq!(Scenario::paper_links_with(132, &l).unwrap().n_links(), 132);
}
