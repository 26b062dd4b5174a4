//! The plots must not mislead: every axis holds all of its data (the paper's stage I once
//! drew the square's clearance flat at 0.6 m where it reaches 0.85 m), values a log axis
//! cannot show are counted, and the tolerance lines carry the tolerances in force.

use judge::{CompareOptions, compare_stage};
use report::plots::{PanelAxes, decimate, stage_plot_axes, stage_plots};
use space_robot::trajectory::Row;
use space_robot::{Model, Scenario};

fn extremes(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values.into_iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
}

fn panel<'a>(axes: &'a [PanelAxes], plot: &str, panel: &str) -> &'a PanelAxes {
    axes.iter().find(|a| a.plot == plot && a.panel == panel).unwrap_or_else(|| panic!("no panel {plot}/{panel}"))
}

#[test]
fn every_axis_of_paper_stage_one_holds_its_data() {
    let s = Scenario::paper();
    let r = compare_stage(&s, "I", &CompareOptions::default(), &|_, _| {}).unwrap();
    let model = Model::new(&s);
    let axes = stage_plot_axes(&model, &r);
    let runs: Vec<&[Row]> = r.runs.iter().map(|m| m.output.trajectory.rows.as_slice()).collect();
    let both = || runs.iter().flat_map(|rows| rows.iter());
    let bg = &r.run("bondgraph").unwrap().output.trajectory.rows;
    let (t0, t1) = extremes(both().map(|row| row.t));

    // Distances: every sample of both runs, and zero.
    for (k, o) in s.obstacles.iter().enumerate() {
        for (what, get) in [
            ("pseudo-distance along the arm", (|row: &Row, k: usize| row.obstacles[k].pseudo_arm) as fn(&Row, usize) -> f64),
            ("exact clearance", |row: &Row, k: usize| row.obstacles[k].clearance),
        ] {
            let a = panel(&axes, "distances", &format!("{}: {what}", o.name));
            let (lo, hi) = extremes(both().map(|row| get(row, k)));
            assert!(a.y.contains(lo) && a.y.contains(hi) && a.y.contains(0.0), "{}: {what}: {lo}..{hi} not in {:?}", o.name, a.y);
            assert!(a.x.contains(t0) && a.x.contains(t1));
        }
    }
    // The case that was clipped: the square's clearance goes well above 0.6 m.
    let sq = s.obstacles.iter().position(|o| o.name == "square").expect("paper scenario has a square");
    let (_, sq_hi) = extremes(both().map(|row| row.obstacles[sq].clearance));
    assert!(sq_hi > 0.8, "square clearance max {sq_hi}");
    assert!(panel(&axes, "distances", "square: exact clearance").y.hi >= sq_hi);

    // Joint angles, degrees.
    let a = panel(&axes, "joints", "joint angles");
    let (lo, hi) = extremes(both().flat_map(|row| row.q.iter().map(|q| q.to_degrees())));
    assert!(a.y.contains(lo) && a.y.contains(hi), "joints {lo}..{hi} not in {:?}", a.y);

    // Tip paths: every tip and reference point and each obstacle's barrier circle.
    let a = panel(&axes, "tip_path", "tip paths");
    for row in both() {
        for p in [row.tip, row.reference] {
            assert!(a.x.contains(p.x) && a.y.contains(p.y), "({}, {}) outside {:?} × {:?}", p.x, p.y, a.x, a.y);
        }
    }
    for o in &model.obstacles {
        let b = o.barrier_radius;
        assert!(
            a.x.contains(o.center.x - b) && a.x.contains(o.center.x + b) && a.y.contains(o.center.y - b) && a.y.contains(o.center.y + b)
        );
    }

    // Log panels: the largest drawn value is inside; those below the bottom are counted.
    let a = panel(&axes, "drift", "tip difference and tracking errors");
    let reference = runs[0];
    let diff_max = runs[1..].iter().flat_map(|b| reference.iter().zip(b.iter()).map(|(p, q)| (p.tip - q.tip).norm())).fold(0.0, f64::max);
    let track_max = both().map(|row| (row.tip - row.reference).norm()).fold(0.0, f64::max);
    assert!(a.y.hi >= diff_max && a.y.hi >= track_max && a.y.hi >= r.pairs[0].tolerances.lost_tracking);
    let a = panel(&axes, "drift", "momentum drift");
    let drawn: Vec<f64> = runs
        .iter()
        .flat_map(|rows| decimate(rows, 1500))
        .flat_map(|row| [row.momentum.map(|p| p.norm()), row.angular_momentum.map(f64::abs)])
        .flatten()
        .collect();
    let (_, hi) = extremes(drawn.iter().copied());
    assert!(a.y.hi >= hi && a.y.hi >= r.run("rapier").unwrap().tolerances.momentum);
    assert_eq!(a.y_below, drawn.iter().filter(|&&v| v.is_nan() || v < a.y.lo).count(), "values below {:e}", a.y.lo);
    // The bond graph's drawn |p| (about 1e-15) sits on the axis, not on its edge.
    let (bg_p_lo, _) = extremes(decimate(bg, 1500).iter().filter_map(|row| row.momentum.map(|p| p.norm())).filter(|&v| v > 0.0));
    assert!(a.y.lo <= bg_p_lo, "bond-graph |p| from {bg_p_lo:e} under the axis' bottom {:e}", a.y.lo);
}

#[test]
fn tolerance_lines_are_labelled_with_the_tolerances_in_force() {
    let mut s = Scenario::paper();
    s.duration = 1.0;
    s.stages.retain(|st| st.name == "I");
    let mut r = compare_stage(&s, "I", &CompareOptions::default(), &|_, _| {}).unwrap();
    for c in &mut r.pairs {
        (c.tip_tolerance, c.tolerances.lost_tracking) = (2.5e-3, 0.05);
    }
    let bg = r.runs.iter_mut().find(|m| m.id == "bondgraph").unwrap();
    (bg.tolerances.momentum, bg.tolerances.angular_momentum) = (3e-7, 4e-7);
    let plots = stage_plots(&Model::new(&s), &r, false).unwrap();
    let drift = &plots.iter().find(|p| p.name == "drift").unwrap().svg;
    for label in [
        "tip tolerance 2.5 mm",
        "tracking lost above 5 cm",
        "bondgraph |p| tolerance 3e-7",
        "bondgraph |L| tolerance 4e-7",
        "rapier tolerance 0.001",
        "rigid tolerance 1e-9",
    ] {
        assert!(drift.contains(label), "drift.svg lacks {label:?}");
    }
    assert!(!drift.contains("1 mm"), "a literal 1 mm label survives");
}
