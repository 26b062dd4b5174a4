//! Guards the promise that any scenario file is either refused with one line naming a key,
//! or runs to its end (or stops with one clear runtime error) in bounded time, never panics
//! and never writes a NaN: the paper scenario's values are mutated one at a time into the
//! values a hostile or careless file can hold, and each result is checked, simulated briefly
//! with every model and audited.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use bondgraph_model::{BondGraphModel, Method};
use proptest::prelude::*;
use rapier_model::{RapierModel, StepSettings};
use space_robot::Scenario;
use space_robot::scenario::{PAPER_AUTO_TOML, StageSchedule};
use toml::Value;

/// Every leaf of a TOML value, as a path of keys and indices.
fn leaves(v: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                path.push(Step::Key(k.clone()));
                leaves(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            out.push(path.clone());
            for (i, x) in a.iter().enumerate() {
                path.push(Step::Index(i));
                leaves(x, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn at<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match (s, v) {
        (Step::Key(k), Value::Table(t)) => t.get_mut(k).unwrap(),
        (Step::Index(i), Value::Array(a)) => &mut a[*i],
        _ => unreachable!("paths come from the same value"),
    })
}

/// What a hostile file may put in place of a value.
fn mutation(k: usize, old: &Value) -> Option<Value> {
    let f = |x: f64| Some(Value::Float(x));
    match k {
        0 => Some(Value::Integer(0)),
        1 => f(0.0),
        2 => f(-1.0),
        3 => f(f64::NAN),
        4 => f(f64::INFINITY),
        5 => f(f64::NEG_INFINITY),
        6 => f(1e300),
        7 => f(-1e300),
        8 => f(1e-300),
        9 => Some(Value::Integer(i64::MAX)),
        10 => Some(Value::Integer(-1)),
        11 => Some(Value::String("<script>alert(1)</script>".into())),
        12 => Some(Value::Array(vec![])),
        // Wrong lengths: one more or one fewer element.
        13 => match old {
            Value::Array(a) => {
                let mut a = a.clone();
                a.push(a.last().cloned().unwrap_or(Value::Float(1.0)));
                Some(Value::Array(a))
            }
            _ => Some(Value::Array(vec![old.clone(), old.clone(), old.clone()])),
        },
        14 => match old {
            Value::Array(a) if !a.is_empty() => Some(Value::Array(a[..a.len() - 1].to_vec())),
            _ => f(1e6),
        },
        15 => match old {
            Value::Float(x) => f(x * 1e3),
            Value::Integer(x) => Some(Value::Integer(x.saturating_mul(1000))),
            _ => f(1e-6),
        },
        _ => match old {
            Value::Float(x) => f(-x),
            Value::Integer(x) => Some(Value::Integer(-x)),
            _ => Some(Value::Boolean(true)),
        },
    }
}

/// A short run of the first given stage: the same scenario cut to `0.2 s` (or ten samples).
fn shortened(s: &Scenario) -> Option<Scenario> {
    let mut s = s.clone();
    let d = ((0.2 / s.sample_interval).round().max(10.0) * s.sample_interval).min(s.duration);
    s.duration = d;
    s.stages.retain(|st| !st.is_auto());
    let st = s.stages.first_mut()?;
    if let StageSchedule::Given(v) = &mut st.schedule {
        v.retain(|e| e.time < d);
    }
    s.stages.truncate(1);
    s.validate().expect("a valid scenario cut short stays valid");
    Some(s)
}

/// Runs every model briefly and audits each run; returns what each model said.
fn exercise(s: &Scenario) -> Vec<String> {
    let Some(s) = shortened(s) else { return vec!["no given stage".into()] };
    let stage = &s.stages[0];
    let m = space_robot::Model::new(&s);
    let pairs: Vec<[usize; 2]> = stage.switches().unwrap().iter().map(|e| space_robot::control::sorted(e.active)).collect();
    let runs = [
        ("bond graph", bondgraph_model::simulate(&BondGraphModel::new(&s), stage, Method::default(), &space_robot::run::NoProgress)),
        (
            "rapier",
            rapier_model::simulate(&RapierModel::new(&s), stage, StepSettings::for_stage(&m, &pairs), &space_robot::run::NoProgress),
        ),
    ];
    let mut said = Vec::new();
    for (name, run) in runs {
        match run {
            Ok(out) => {
                match out.trajectory.to_csv() {
                    Ok(csv) => assert!(!csv.contains("NaN") && !csv.contains("inf"), "{name}: a non-finite value was written"),
                    Err(e) => said.push(format!("{name}: refused to write: {e}")),
                }
                match judge::audit::audit_model(&m, &out.trajectory, &Default::default()) {
                    Ok(a) => said.push(format!("{name}: ran, {} contact", if a.any_contact { "a" } else { "no" })),
                    Err(e) => said.push(format!("{name}: audit refused: {e}")),
                }
            }
            Err(e) => {
                let e = e.to_string();
                assert!(!e.contains('\n'), "one line: {e}");
                said.push(format!("{name}: {e}"));
            }
        }
    }
    said
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_mutated_scenario_is_refused_cleanly_or_runs(leaf in 0usize..10_000, kind in 0usize..17) {
        let mut v: Value = toml::from_str(PAPER_AUTO_TOML).unwrap();
        let mut paths = Vec::new();
        leaves(&v, &mut Vec::new(), &mut paths);
        let path = &paths[leaf % paths.len()];
        let slot = at(&mut v, path);
        let Some(new) = mutation(kind, slot) else { return Ok(()) };
        *slot = new;
        let text = toml::to_string(&v).unwrap();
        let t0 = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| match Scenario::from_toml_str(&text) {
            Err(e) => {
                let e = e.to_string();
                assert!(!e.contains('\n'), "one line: {e}");
                vec![format!("refused: {e}")]
            }
            Ok(s) => exercise(&s),
        }));
        prop_assert!(outcome.is_ok(), "panicked on {:?} := kind {}", path, kind);
        if std::env::var_os("XCHECK_SHOW").is_some() { eprintln!("{path:?} {kind}: {:?}", outcome.as_ref().unwrap()); }
        // Bounded: every accepted case is cut to 0.2 s of simulated time; a run that took
        // many seconds would mean a budget is missing.
        prop_assert!(t0.elapsed().as_secs_f64() < 30.0, "{:?} := kind {} took {:?}", path, kind, t0.elapsed());
    }
}
