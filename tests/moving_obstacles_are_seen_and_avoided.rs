//! Guards issue 15: a moving obstacle is seen by every model and by the audit at the right
//! times (against an independent overlap test written here), the planner avoids it, the
//! search finds a schedule where the greedy look-ahead gives up, and where none exists the
//! least-bad schedule and its contact are reported.

use engine::integrate::Method;
use engine::planner::{FoundBy, PlanError, SearchParams, plan, plan_with};
use judge::StageResult;
use judge::{CompareOptions, compare_all};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::run::NoProgress;
use space_robot::trajectory::Row;

/// A polygon's world vertices, counter-clockwise.
type Polygon = Vec<[f64; 2]>;

/// The rectangle of half extents (hx, hy) at centre c turned by a.
fn rectangle(c: [f64; 2], a: f64, hx: f64, hy: f64) -> Polygon {
    let (s, co) = a.sin_cos();
    [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)].iter().map(|&(x, y)| [c[0] + co * x - s * y, c[1] + s * x + co * y]).collect()
}

/// Whether two convex polygons overlap: no edge normal of either separates them
/// (separating-axis theorem), independent of parry.
fn overlap(p: &Polygon, q: &Polygon) -> bool {
    let separated_by_edges_of = |a: &Polygon, b: &Polygon| {
        (0..a.len()).any(|i| {
            let (u, v) = (a[i], a[(i + 1) % a.len()]);
            let n = [v[1] - u[1], u[0] - v[0]];
            let proj = |w: &[f64; 2]| n[0] * w[0] + n[1] * w[1];
            let (amax, bmin) = (a.iter().map(proj).fold(f64::MIN, f64::max), b.iter().map(proj).fold(f64::MAX, f64::min));
            bmin > amax
        })
    };
    !separated_by_edges_of(p, q) && !separated_by_edges_of(q, p)
}

/// The paper robot's bodies (base 1 × 1, links 0.5 × 0.04, joint 1 at 0.5 m) at a row,
/// by hand-written kinematics.
fn bodies(r: &Row) -> Vec<Polygon> {
    let mut out = vec![rectangle([r.base.x, r.base.y], r.phi, 0.5, 0.5)];
    let mut p = [r.base.x + 0.5 * r.phi.cos(), r.base.y + 0.5 * r.phi.sin()];
    let mut psi = r.phi;
    for q in &r.q {
        psi += q;
        let next = [p[0] + 0.5 * psi.cos(), p[1] + 0.5 * psi.sin()];
        out.push(rectangle([(p[0] + next[0]) / 2.0, (p[1] + next[1]) / 2.0], psi, 0.25, 0.02));
        p = next;
    }
    out
}

/// The paper scenario plus an axis-aligned 0.1 m square falling at 0.05 m/s through
/// x = 1.93, where only link 5 of the fixed-pair (1-4) arm of stage I passes.
fn with_falling_square() -> Scenario {
    let mut text = space_robot::scenario::PAPER_TOML.to_string();
    text.push_str(
        "\n[[obstacles]]\nname = \"falling\"\ncenter = [1.93, 2.5]\nbarrier_radius = 0.08\n\
         polygon = { sides = 4, side = 0.1, rotation = 45.0 }\nmotion = { kind = \"linear\", velocity = [0.0, -0.05] }\n",
    );
    Scenario::from_toml_str(&text).unwrap()
}

/// The first and last sample times at which any body overlaps the square, which is at
/// (1.93, 2.5 − 0.05 t) with half side 0.05 m.
fn overlap_times(rows: &[Row]) -> Option<(f64, f64)> {
    let hits: Vec<f64> = rows
        .iter()
        .filter(|r| {
            let square = rectangle([1.93, 2.5 - 0.05 * r.t], 0.0, 0.05, 0.05);
            bodies(r).iter().any(|b| overlap(b, &square))
        })
        .map(|r| r.t)
        .collect();
    Some((*hits.first()?, *hits.last()?))
}

fn assert_clear(r: &StageResult) {
    for m in &r.runs {
        let a = &m.audit;
        assert!(
            !a.any_contact,
            "{} on stage {}: {:?}",
            m.id,
            r.stage,
            a.obstacles.iter().map(|o| (&o.name, o.min_clearance)).collect::<Vec<_>>()
        );
        assert!(m.summary.tracking_max < 1e-3, "{}: tracking {}", m.id, m.summary.tracking_max);
    }
}

#[test]
fn a_square_crossing_the_fixed_pair_arm_is_a_contact_in_every_model_at_the_right_times() {
    let s = with_falling_square();
    let r = &compare_all(&s, Some(&["I".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    assert_eq!(r.runs.len(), 3, "rigid, bond graph and Rapier");
    // The models agree on the motion, but a contact is a negative finding all the same.
    assert!(r.agree());
    assert_eq!(judge::exit_code(std::slice::from_ref(r)), 1, "a contact must give exit 1");
    let page = report::page::html(
        &s,
        std::slice::from_ref(r),
        &[(Vec::new(), String::new())],
        &space_robot::provenance::Provenance::library(&s),
        &[],
    );
    assert!(page.contains("The exact collision audit finds a contact"), "the report's headline hides the contact");
    for m in &r.runs {
        let rows = &m.output.trajectory.rows;
        let (first, last) = overlap_times(rows).expect("the square crosses link 5");
        assert!(first > 15.0 && last < 35.0, "{}: mid-run, not at the start or end: {first}–{last}", m.id);
        // The audit's contact (from the poses, between samples too) starts after the last
        // clear sample and ends before the first clear one: within one sample (0.01 s)
        // of the independent test's first and last overlapping samples.
        let audit = &m.audit.obstacles.iter().find(|o| o.name == "falling").unwrap().contacts;
        assert_eq!(audit.len(), 1, "{}: {audit:?}", m.id);
        assert!((audit[0].start - first).abs() <= 0.01 + 1e-9, "{}: audit starts {} vs {first}", m.id, audit[0].start);
        assert!((audit[0].end - last).abs() <= 0.01 + 1e-9, "{}: audit ends {} vs {last}", m.id, audit[0].end);
        // The model's own clearance column agrees sample by sample with the overlap test,
        // except within 0.1 mm of touching (parry's tolerance against the exact test).
        for row in rows {
            let c = row.obstacles[2].clearance;
            let square = rectangle([1.93, 2.5 - 0.05 * row.t], 0.0, 0.05, 0.05);
            let hit = bodies(row).iter().any(|b| overlap(b, &square));
            assert!(c.abs() < 1e-4 || hit == (c < 0.0), "{} at t = {}: clearance {c}, overlap {hit}", m.id, row.t);
        }
    }
}

#[test]
fn the_planner_avoids_the_built_in_moving_debris_and_every_model_audits_clear() {
    let s = Scenario::paper_moving();
    // The fixed pair collides with the debris mid-run, in every model.
    let r = &compare_all(&s, Some(&["I".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    for m in &r.runs {
        let debris = m.audit.obstacles.iter().find(|o| o.name == "debris").unwrap();
        assert!(!debris.contacts.is_empty() && debris.contacts[0].start > 15.0, "{}: {:?}", m.id, debris.contacts);
    }
    let p = plan(&RigidModel::new(&s), "auto", s.stage("auto").unwrap().strategy().unwrap(), Method::default(), &NoProgress).unwrap();
    let mut planned = s.clone();
    *planned.stages.iter_mut().find(|x| x.name == "auto").unwrap() = p.stage();
    let r = &compare_all(&planned, Some(&["auto".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    assert_eq!(r.runs.len(), 3);
    assert_clear(r);
}

/// The paper-auto scenario plus a square that drops onto joint 5 of the greedy plan's arm
/// at t = 18 s (its lowest point at height `low`), sits there for 3 s and leaves.
fn with_drop(low: f64) -> Scenario {
    let mut text = space_robot::scenario::PAPER_AUTO_TOML.to_string();
    text.push_str(&format!(
        "\n[[obstacles]]\nname = \"drop\"\ncenter = [1.615, 3.0]\nbarrier_radius = 0.08\n\
         polygon = {{ sides = 4, side = 0.1, rotation = 45.0 }}\n\
         motion = {{ kind = \"waypoints\", times = [16.5, 18.0, 21.0, 22.5], points = [[1.615, 3.0], [1.615, {low}], [1.615, {low}], [1.615, 3.0]] }}\n"
    ));
    Scenario::from_toml_str(&text).unwrap()
}

#[test]
fn where_the_greedy_look_ahead_gives_up_the_search_finds_a_clear_schedule() {
    let s = with_drop(1.44);
    let m = RigidModel::new(&s);
    let strategy = s.stage("auto").unwrap().strategy().unwrap();
    let greedy_only = SearchParams { max_lookaheads: 0, ..Default::default() };
    match plan_with(&m, "auto", strategy, &greedy_only, Method::default(), &NoProgress) {
        Err(PlanError::NoAdmissiblePair { obstacle, .. }) => assert_eq!(obstacle, "drop"),
        other => panic!("the greedy look-ahead alone must fail here for this test to mean anything: {other:?}"),
    }
    let p = plan(&m, "auto", strategy, Method::default(), &NoProgress).unwrap();
    assert_eq!(p.found_by, FoundBy::Search);
    let mut planned = s.clone();
    *planned.stages.iter_mut().find(|x| x.name == "auto").unwrap() = p.stage();
    let r = &compare_all(&planned, Some(&["auto".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    assert_clear(r);
}

#[test]
fn without_a_clear_schedule_the_least_bad_one_and_its_contact_are_reported() {
    let s = with_drop(1.40);
    let m = RigidModel::new(&s);
    let strategy = s.stage("auto").unwrap().strategy().unwrap();
    let budget = SearchParams { max_lookaheads: 2000, ..Default::default() };
    let Err(PlanError::NoAdmissiblePair { least_bad, .. }) = plan_with(&m, "auto", strategy, &budget, Method::default(), &NoProgress)
    else {
        panic!("a square 4.7 cm into the arm's path leaves no clear schedule");
    };
    assert_eq!(least_bad.found_by, FoundBy::LeastBad);
    let contacts = least_bad.contacts.clone();
    assert!(!contacts.is_empty());
    // The reported contact is the drop's, while it sits on the arm, and it is what an
    // independent run of the least-bad schedule on the bond graph shows (the models agree
    // on contact intervals within 0.1 s, model.md §7).
    let mut run = s.clone();
    *run.stages.iter_mut().find(|x| x.name == "auto").unwrap() = least_bad.stage();
    let r = &compare_all(&run, Some(&["auto".into()]), &CompareOptions::default(), &|_, _, _| {}).unwrap()[0];
    let bg = r.run("bondgraph").unwrap().audit.obstacles.iter().find(|o| o.name == "drop").unwrap().contacts.clone();
    for c in &contacts {
        assert_eq!(c.obstacle, "drop");
        assert!(c.start >= 16.5 && c.end <= 22.5 && c.least_clearance < 0.0, "{c:?}");
        assert!(bg.iter().any(|iv| (iv.start - c.start).abs() < 0.1 && (iv.end - c.end).abs() < 0.1), "{c:?} vs bond graph {bg:?}");
    }
}
