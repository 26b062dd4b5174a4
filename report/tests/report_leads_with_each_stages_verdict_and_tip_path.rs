//! `report.html` reads as a validation report: each stage's verdict and its tip-path figure
//! first, then its other pictures, then the evidence (every table) folded in `<details>`,
//! opened where it holds a failure; no table is lost.

use judge::{CompareOptions, Tolerances, compare_stage};
use report::write_outputs;
use space_robot::Scenario;

fn short() -> Scenario {
    let mut s = Scenario::paper();
    s.duration = 2.0;
    s.stages.retain(|st| st.name == "I");
    s
}

fn page(opts: &CompareOptions) -> String {
    let s = short();
    let r = compare_stage(&s, "I", opts, &|_, _| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    write_outputs(dir.path(), &s, std::slice::from_ref(&r)).unwrap();
    std::fs::read_to_string(dir.path().join("report.html")).unwrap()
}

/// Stage I's section of the page.
fn section(html: &str) -> &str {
    let start = html.find("<h2 id=\"stage-1\">").expect("stage I's heading");
    let end = html[start..].find("</section>").expect("the section's end") + start;
    &html[start..end]
}

fn at(s: &str, needle: &str) -> usize {
    s.find(needle).unwrap_or_else(|| panic!("{needle:?} is not in the stage's section"))
}

/// Every `<table` of `s` lies inside a `<details>` element.
fn every_table_folded(s: &str) -> usize {
    let tables: Vec<usize> = s.match_indices("<table").map(|(i, _)| i).collect();
    for &t in &tables {
        let open = s[..t].rfind("<details").expect("a <details> before the table");
        assert!(s[..t].rfind("</details>").is_none_or(|close| close < open), "the table at {t} is not inside a <details>");
    }
    tables.len()
}

#[test]
fn an_agreeing_stage_leads_with_verdict_and_tip_path_its_tables_folded() {
    let html = page(&CompareOptions::default());
    let s = section(&html);
    let verdict = at(s, "The models agree on stage I.");
    let audit = at(s, "The exact collision audit finds no contact");
    let tip = at(s, "Stage I: tip paths, obstacles and the arm</figcaption>");
    let other = at(s, "Stage I: pseudo-distance and exact clearance</figcaption>");
    let animation = at(s, "Stage I: animation of every arm (loops).</figcaption>");
    let first_table = at(s, "<table");
    assert!(verdict < tip && audit < tip, "the verdict comes before the tip-path figure");
    assert!(tip < other && other < animation && animation < first_table, "the pictures come before every table");
    // Every table is there, folded: departures, three pairs, conservation, runs, audit.
    assert_eq!(every_table_folded(s), 7);
    assert_eq!(s.matches("<details class=\"evidence\">").count(), 7, "all folded: nothing fails");
    for title in
        ["Departure from the reference (rigid)", "rigid vs bondgraph: agree", "Momentum conservation", "Runs", "Exact collision audit"]
    {
        assert!(s.contains(&format!("<summary>{title}</summary>")), "no folded {title:?}");
    }
    for row in ["tip position", "joint angles", "hexagon: least clearance", "between-sample check"] {
        assert!(s.contains(row), "the evidence lost its {row:?} row");
    }
    // The page opens with each stage's verdict, linked to its section.
    let list = at(&html, "<ul class=\"stages\">");
    let first = html[list..].split("<li>").nth(1).unwrap();
    assert!(
        list < at(&html, "<h2 id=\"stage-1\">") && first.starts_with("<a href=\"#stage-1\">Stage I</a>: <span class=\"pass\">pass</span>")
    );
}

#[test]
fn a_failing_stage_says_why_first_and_opens_the_failing_evidence() {
    let opts = CompareOptions { tolerances: Tolerances { tip: Some(1e-12), ..Tolerances::default() }, ..CompareOptions::default() };
    let html = page(&opts);
    let s = section(&html);
    let verdict = at(s, "The models disagree on stage I: ");
    assert!(s[verdict..].split("</span>").next().unwrap().contains("tip position"), "the verdict names the failing criterion");
    assert!(verdict < at(s, "tip paths, obstacles and the arm</figcaption>"));
    assert_eq!(every_table_folded(s), 7);
    assert!(s.contains("<details class=\"evidence\" open><summary>Departure from the reference (rigid)</summary>"));
    assert!(s.contains("<details class=\"evidence\" open><summary>rigid vs bondgraph: DISAGREE</summary>"));
    // What passes stays folded.
    assert!(s.contains("<details class=\"evidence\"><summary>Momentum conservation</summary>"));
}
