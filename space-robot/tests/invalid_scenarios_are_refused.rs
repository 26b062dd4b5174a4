//! Guards SPEC §9: every invalid scenario gets its own message naming the key and the value.

use space_robot::Scenario;

/// The paper scenario's TOML with one line replaced.
fn with(from: &str, to: &str) -> String {
    let text = space_robot::scenario::PAPER_TOML;
    assert!(text.contains(from), "the paper scenario has no {from:?}");
    text.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    Scenario::from_toml_str(text).expect_err("must be refused").to_string()
}

fn assert_says(text: &str, parts: &[&str]) {
    let e = error_of(text);
    for p in parts {
        assert!(e.contains(p), "error {e:?} does not mention {p:?}");
    }
    assert!(!e.contains('\n'), "one line: {e:?}");
}

#[test]
fn the_paper_scenario_round_trips() {
    let s = Scenario::paper();
    let again = Scenario::from_toml_str(&s.to_toml_string()).unwrap();
    assert_eq!(s, again);
}

#[test]
fn unknown_key() {
    assert_says(&with("mass = 200.0", "mass = 200.0\ncolour = \"red\""), &["colour", "line"]);
}

#[test]
fn missing_key() {
    assert_says(&with("inertia = 40.0\n", ""), &["inertia"]);
}

#[test]
fn wrong_type() {
    assert_says(&with("mass = 200.0", "mass = \"heavy\""), &["heavy"]);
}

#[test]
fn negative_mass() {
    assert_says(&with("mass = 200.0", "mass = -200.0"), &["base.mass", "-200"]);
}

#[test]
fn zero_link_length() {
    assert_says(&with("length = [0.5, 0.5, 0.5,", "length = [0.5, 0.0, 0.5,"), &["links.length[1]", "0"]);
}

#[test]
fn wrong_number_of_masses() {
    assert_says(&with("mass = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]", "mass = [1.0, 1.0, 1.0, 1.0, 1.0]"), &["links.mass", "5 entries", "6"]);
}

#[test]
fn wrong_number_of_initial_angles() {
    assert_says(
        &with("initial_angles = [10.0, 30.0, 30.0, -30.0, -30.0, -30.0]", "initial_angles = [10.0, 30.0]"),
        &["links.initial_angles"],
    );
}

#[test]
fn active_pair_not_distinct() {
    assert_says(
        &with("schedule = [{ time = 0.0, active = [1, 4] }]", "schedule = [{ time = 0.0, active = [4, 4] }]"),
        &["stages[0].schedule[0].active", "[4, 4]", "distinct"],
    );
}

#[test]
fn active_joint_out_of_range() {
    assert_says(
        &with("schedule = [{ time = 0.0, active = [1, 4] }]", "schedule = [{ time = 0.0, active = [1, 7] }]"),
        &["active", "[1, 7]", "1..6"],
    );
}

#[test]
fn schedule_not_sorted() {
    let t = with("{ time = 9.0, active = [4, 6] }]", "{ time = 9.0, active = [4, 6] }, { time = 5.0, active = [1, 6] }]");
    assert_says(&t, &["stages[1].schedule[2].time", "5", "increase"]);
}

#[test]
fn schedule_not_starting_at_zero() {
    assert_says(
        &with("schedule = [{ time = 0.0, active = [1, 4] }]", "schedule = [{ time = 1.0, active = [1, 4] }]"),
        &["schedule[0].time", "1"],
    );
}

#[test]
fn duration_not_whole_samples() {
    assert_says(&with("duration = 60.0", "duration = 60.005"), &["duration", "60.005", "sample_interval"]);
}

#[test]
fn path_start_far_from_tip() {
    assert_says(&with("[[2.892, 1.115]", "[[2.5, 1.115]"), &["trajectory.control_points[0]", "2.5", "initial tip"]);
}

#[test]
fn path_out_of_reach() {
    assert_says(&with("[2.35, 0.3674]]", "[5.0, 0.3674]]"), &["trajectory.control_points", "reach"]);
}

#[test]
fn obstacle_with_both_shapes() {
    assert_says(
        &with(
            "polygon = { sides = 6, side = 0.20, rotation = 0.0 }",
            "polygon = { sides = 6, side = 0.20, rotation = 0.0 }\nvertices = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]",
        ),
        &["obstacles[0]", "not both"],
    );
}

#[test]
fn clockwise_vertices() {
    assert_says(
        &with("polygon = { sides = 6, side = 0.20, rotation = 0.0 }", "vertices = [[0.0, 0.0], [0.0, 0.1], [0.1, 0.0]]"),
        &["obstacles[0].vertices", "counter-clockwise"],
    );
}

#[test]
fn polygon_with_two_sides() {
    assert_says(&with("sides = 6", "sides = 2"), &["obstacles[0].polygon.sides", "2"]);
}

#[test]
fn duplicate_stage_name() {
    assert_says(&with("name = \"II\"", "name = \"I\""), &["stages[1].name", "\"I\"", "earlier"]);
}

#[test]
fn unknown_trajectory_kind() {
    assert_says(&with("kind = \"bezier3\"", "kind = \"spline\""), &["trajectory.kind", "spline"]);
}

#[test]
fn negative_barrier() {
    assert_says(&with("barrier_radius = 0.24", "barrier_radius = -0.24"), &["obstacles[0].barrier_radius", "-0.24"]);
}
