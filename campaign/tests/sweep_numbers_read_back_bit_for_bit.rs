//! Guards that a campaign's JSON numbers read back bit for bit: every case record reads back
//! to itself (so re-serialised it is the same text), and every number of `summary.json`
//! equals one of its case record's exactly. JSON's default number parser can be one unit in
//! the last place off; the summary is rebuilt from records read back, so it would drift.

use crate::sweep_common;
use sweep_common::*;

use campaign::{CaseRecord, Shard, record_path};
use serde_json::Value;

/// Every number in `v` but wall times (not in the summary), in document order.
fn numbers(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.extend(n.as_f64()),
        Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        Value::Object(o) => o.iter().filter(|(k, _)| *k != "wall_time").for_each(|(_, x)| numbers(x, out)),
        _ => {}
    }
}

#[test]
fn summary_numbers_equal_the_case_records_bit_for_bit() {
    // Drawn gains and masses: numbers with all 17 digits.
    let s = sweep(
        r#"
name = "digits"
base = "paper"
stages = ["I"]
samples = 6
seed = 7
[[vary]]
key = "tip_pid.kp"
normal = { mean = 3000.0, sd = 300.0 }
[[vary]]
key = "links.mass[3]"
uniform = { low = 0.7, high = 1.3 }
"#,
    );
    let tmp = tempfile::tempdir().unwrap();
    let r = run(&s, tmp.path(), Shard::ALL, 2);
    let mut record_numbers = std::collections::HashMap::new();
    for rec in &r.records {
        let text = std::fs::read_to_string(record_path(tmp.path(), &rec.id)).unwrap();
        let back: CaseRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(report::json::to_json(&back), text, "case {} does not read back to itself", rec.id);
        let mut xs = Vec::new();
        numbers(&serde_json::from_str(&text).unwrap(), &mut xs);
        record_numbers.insert(rec.index as u64, xs.iter().map(|x| x.to_bits()).collect::<std::collections::HashSet<u64>>());
    }
    let summary: Value = serde_json::from_slice(&bytes(tmp.path(), "summary.json")).unwrap();
    let case = summary["columns"].as_array().unwrap().iter().position(|c| c == "case").unwrap();
    let (mut checked, mut off) = (0, Vec::new());
    for row in summary["rows"].as_array().unwrap() {
        let row = row.as_array().unwrap();
        let index = row[case].as_u64().unwrap();
        for (j, cell) in row.iter().enumerate().filter(|(j, c)| *j != case && c.is_f64()) {
            checked += 1;
            if !record_numbers[&index].contains(&cell.as_f64().unwrap().to_bits()) {
                off.push(format!("case {index}, {}: {cell}", summary["columns"][j]));
            }
        }
    }
    assert!(checked > 100, "only {checked} numbers in the summary");
    assert!(off.is_empty(), "{} of {checked} summary numbers are not their record's: {off:#?}", off.len());
}
