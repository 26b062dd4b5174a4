//! `sweep.html` links a case's report only where `reports/<id>/report.html` exists (a link
//! to nothing is a broken page); writing a report and refreshing the page adds its link.

use crate::sweep_common;
use sweep_common::*;

use campaign::{Shard, refresh_page};

const TWO: &str = r#"
name = "two"
base = "paper"
stages = ["I"]
models = ["rigid", "rapier"]
[[vary]]
key = "obstacles.hexagon.center[0]"
values = [0.85, 0.95]
"#;

#[test]
fn a_case_is_linked_once_its_report_exists() {
    let sweep = sweep(TWO);
    let dir = tempfile::tempdir().unwrap();
    let report = run(&sweep, dir.path(), Shard::ALL, 1);
    let ids: Vec<String> = report.records.iter().map(|r| r.id.clone()).collect();
    let html = String::from_utf8(bytes(dir.path(), "sweep.html")).unwrap();
    assert!(!html.contains("href=\"reports/"), "links to reports that do not exist");
    assert!(ids.iter().all(|id| html.contains(&format!("<code>{id}</code>"))), "every case is still named");

    let page = dir.path().join("reports").join(&ids[1]).join("report.html");
    std::fs::create_dir_all(page.parent().unwrap()).unwrap();
    std::fs::write(&page, "<!DOCTYPE html>").unwrap();
    let summary = bytes(dir.path(), "summary.csv");
    assert_eq!(refresh_page(&sweep, dir.path()).unwrap(), dir.path().join("sweep.html"));
    let html = String::from_utf8(bytes(dir.path(), "sweep.html")).unwrap();
    assert_eq!(html.matches("href=\"reports/").count(), 1);
    assert!(html.contains(&format!("<a href=\"reports/{0}/report.html\">{0}</a>", ids[1])));
    assert!(html.contains(&format!("<code>{}</code>", ids[0])));
    assert_eq!(bytes(dir.path(), "summary.csv"), summary, "the other summaries are left as they were");
}
