//! Guards model.md §9: every invalid scenario gets its own message naming the key and the value.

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

// The classes of hostile values found by trying the tool as a new user would: each was
// accepted by `check` and then hung, ate memory, panicked or gave a wrong verdict.

#[test]
fn a_duration_beyond_the_sample_budget_is_refused_naming_the_flag() {
    assert_says(&with("duration = 60.0", "duration = 1e6"), &["duration", "1000000", "--limit samples="]);
    assert_says(&with("duration = 60.0", "duration = 1e300"), &["duration", "1e300"]);
}

#[test]
fn the_sample_budget_can_be_raised() {
    let text = with("duration = 60.0", "duration = 3000.0");
    assert!(Scenario::from_toml_str(&text).is_err());
    let mut limits = space_robot::Limits::default();
    limits.set("samples=400000").unwrap();
    Scenario::from_toml_str_with(&text, &limits).expect("within the raised budget");
}

#[test]
fn a_sample_interval_too_fine_or_too_coarse_is_refused() {
    assert_says(&with("sample_interval = 0.01", "sample_interval = 1e-300"), &["sample_interval", "1e-300"]);
    // Coarser than the 0.1 s interval tolerance cannot judge what compare judges.
    assert_says(&with("sample_interval = 0.01", "sample_interval = 1e300"), &["sample_interval", "1e300"]);
    assert_says(&with("sample_interval = 0.01", "sample_interval = 0.2"), &["sample_interval", "0.2"]);
}

#[test]
fn fewer_than_ten_sample_intervals_are_refused() {
    assert_says(&with("duration = 60.0", "duration = 0.05"), &["duration", "at least 10"]);
}

#[test]
fn a_polygon_with_a_billion_sides_is_refused_naming_the_flag() {
    assert_says(&with("sides = 6", "sides = 1000000000"), &["obstacles[0].polygon.sides", "1000000000", "--limit vertices="]);
}

#[test]
fn a_huge_polygon_rotation_is_refused() {
    assert_says(&with("rotation = 0.0 }", "rotation = 1e20 }"), &["obstacles[0].polygon.rotation", "1e20"]);
}

#[test]
fn an_obstacle_far_away_is_refused() {
    assert_says(&with("center = [0.90, 0.72]", "center = [1e155, 0.72]"), &["obstacles[0].center[0]", "1e155"]);
}

#[test]
fn fixed_size_arrays_take_exactly_their_size() {
    assert_says(&with("size = [1.0, 1.0]", "size = [1.0, 1.0, 2.0]"), &["base.size", "exactly 2", "found 3"]);
    assert_says(&with("size = [1.0, 1.0]", "size = [1.0, 1.0, \"junk\", nan]"), &["base.size"]);
    assert_says(&with("center = [0.90, 0.72]", "center = [0.90, 0.72, 0.0]"), &["obstacles[0].center", "exactly 2"]);
    assert_says(&with("[[2.892, 1.115]", "[[2.892, 1.115, 7.0]"), &["trajectory.control_points", "point [0]"]);
    assert_says(&with("active = [1, 4] }]\n", "active = [1, 4, 5] }]\n"), &["stages[0].schedule", "entry [0].active", "exactly 2"]);
}

#[test]
fn a_wrong_type_names_the_key_path() {
    assert_says(&with("duration = 60.0", "duration = \"sixty\""), &["duration", "sixty", "line 2"]);
    assert_says(&with("kp = 3000.0", "kp = [1]"), &["tip_pid.kp"]);
}

#[test]
fn not_a_number_and_infinities_are_refused() {
    assert_says(&with("mass = 200.0", "mass = nan"), &["base.mass", "NaN"]);
    assert_says(&with("inertia = 40.0", "inertia = inf"), &["base.inertia", "inf"]);
    assert_says(&with("kp = 5.0e4", "kp = -inf"), &["lock.kp", "-inf"]);
}

#[test]
fn stage_names_that_share_an_output_folder_are_refused() {
    let text = with("name = \"I\"\n", "name = \"x.y\"\n").replacen("name = \"II\"", "name = \"x_y\"", 1);
    assert_says(&text, &["stages[1].name", "x_y", "same output folder"]);
}

#[test]
fn too_many_links_are_refused_naming_the_flag() {
    let n = 200;
    let list = |v: &str| format!("[{}]", vec![v; n].join(", "));
    let text = space_robot::scenario::PAPER_TOML
        .replace("length = [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]", &format!("length = {}", list("0.5")))
        .replace("mass = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]", &format!("mass = {}", list("1.0")))
        .replace("inertia = [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]", &format!("inertia = {}", list("0.5")));
    assert_says(&text, &["links.length", "200", "--limit links="]);
}

#[test]
fn an_auto_stage_without_strategy_is_refused() {
    assert_says(&with("schedule = [{ time = 0.0, active = [1, 4] }]", "schedule = \"auto\""), &["stages[0]", "strategy"]);
}

#[test]
fn names_with_control_characters_are_refused() {
    assert_says(&with("name = \"hexagon\"", "name = \"hex\\u0007agon\""), &["obstacles[0].name", "control"]);
}

#[test]
fn a_path_travelled_impossibly_fast_is_refused() {
    assert_says(&with("travel_time = 60.0", "travel_time = 1e-300"), &["trajectory.travel_time", "1e-300", "peak speed"]);
}

/// The paper scenario with the hexagon given a motion (and maybe a rotation rate) line.
fn moving(motion: &str) -> String {
    with(
        "polygon = { sides = 6, side = 0.20, rotation = 0.0 }",
        &format!("polygon = {{ sides = 6, side = 0.20, rotation = 0.0 }}\n{motion}"),
    )
}

#[test]
fn moving_obstacles_are_validated() {
    let ok = moving("motion = { kind = \"orbit\", center = [1.0, 0.8], period = -30.0 }\nrotation_rate = 5.0");
    let s = Scenario::from_toml_str(&ok).unwrap();
    assert_eq!(Scenario::from_toml_str(&s.to_toml_string()).unwrap(), s, "a moving obstacle round-trips");
    assert_says(&moving("motion = { kind = \"linear\", velocity = [nan, 0.0] }"), &["obstacles[0].motion.velocity[0]", "NaN"]);
    assert_says(&moving("motion = { kind = \"linear\", velocity = [1e300, 0.0] }"), &["obstacles[0].motion.velocity[0]", "1e300"]);
    assert_says(&moving("motion = { kind = \"linear\", velocity = [100.0, 0.0] }"), &["obstacles[0].motion.velocity", "beyond"]);
    assert_says(&moving("motion = { kind = \"linear\", velocity = [1.0] }"), &["obstacles[0].motion.velocity", "exactly 2", "line"]);
    // A malformed value is named by its own key, a field of another kind or a missing one
    // by the kind.
    assert_says(&moving("motion = { kind = \"orbit\", center = [1.0, 0.8], period = \"x\" }"), &["obstacles[0].motion.period", "string"]);
    assert_says(&moving("motion = { kind = \"orbit\", center = [1.0, 0.8] }"), &["obstacles[0].motion", "needs `period`"]);
    assert_says(
        &moving("motion = { kind = \"linear\", velocity = [0.0, 0.0], period = 3.0 }"),
        &["obstacles[0].motion", "`period` is not a field of kind = \"linear\""],
    );
    assert_says(
        &moving("motion = { kind = \"waypoints\", times = [1.0], points = [[1.0, 1.0, 2.0]] }"),
        &["obstacles[0].motion.points", "point [0]"],
    );
    assert_says(&moving("motion = 3"), &["obstacles[0].motion", "a table such as"]);
    assert_says(&moving("motion = { kind = \"spiral\" }"), &["spiral"]);
    assert_says(&moving("motion = { kind = \"linear\", velocity = [0.0, 0.0], colour = 1 }"), &["colour"]);
    assert_says(&moving("motion = { kind = \"orbit\", center = [1.0, 0.8], period = 0.0 }"), &["obstacles[0].motion.period", "0.0"]);
    assert_says(&moving("motion = { kind = \"orbit\", center = [999.0, 0.8], period = 10.0 }"), &["obstacles[0].motion.center", "leaves"]);
    assert_says(&moving("motion = { kind = \"orbit\", center = [100.0, 0.8], period = 0.01 }"), &["obstacles[0].motion", "m/s"]);
    assert_says(
        &moving("motion = { kind = \"waypoints\", times = [1.0, 1.0], points = [[1.0, 1.0], [2.0, 1.0]] }"),
        &["obstacles[0].motion.times[1]", "increase"],
    );
    assert_says(
        &moving("motion = { kind = \"waypoints\", times = [0.0], points = [[1.0, 1.0]] }"),
        &["obstacles[0].motion.times[0]", "0.0"],
    );
    assert_says(
        &moving("motion = { kind = \"waypoints\", times = [1.0, 2.0], points = [[1.0, 1.0]] }"),
        &["obstacles[0].motion.points", "1 entries"],
    );
    assert_says(&moving("motion = { kind = \"waypoints\", times = [], points = [] }"), &["obstacles[0].motion.times", "0 entries"]);
    assert_says(
        &moving("motion = { kind = \"waypoints\", times = [1.0], points = [[1e9, 1.0]] }"),
        &["obstacles[0].motion.points[0][0]", "1000000000"],
    );
    assert_says(&moving("rotation_rate = inf"), &["obstacles[0].rotation_rate", "inf"]);
}

#[test]
fn an_unknown_stage_is_named_on_one_line_even_with_control_characters() {
    let s = Scenario::paper();
    assert_eq!(s.stage("IV").unwrap_err().to_string(), "--stage = IV: no such stage; the scenario has I, II, III");
    let e = s.stage("I\nII\u{1b}[31m").unwrap_err().to_string();
    assert!(!e.contains('\n') && !e.contains('\u{1b}') && e.contains(r#""I\nII\u{1b}[31m""#), "{e}");
}
