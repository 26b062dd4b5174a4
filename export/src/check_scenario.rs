//! What the export itself needs of a scenario, each refusal naming the key
//! ([`ExportError`]): one entry per link in every per-link list, finite numbers, positive
//! masses, inertias and sizes, names without control characters, unique obstacle names.
//!
//! Certified: a scenario that passes writes a file whose every number is finite and whose
//! every mass and inertia an engine accepts. Not certified: the scenario's other physics
//! (validation's ranges and limits, `Scenario::validate`, are not re-checked).

use space_robot::Scenario;

use crate::export_error::ExportError;

/// What a positive quantity must be.
const POSITIVE: &str = "a finite number > 0";
/// What a quantity that may be zero must be.
const NON_NEGATIVE: &str = "a finite number ≥ 0";
/// What a coordinate must be.
const FINITE: &str = "a finite number";

/// Checks every value the export reads from `s`.
pub(crate) fn check_scenario(s: &Scenario) -> Result<(), ExportError> {
    check_lists(s)?;
    let (b, l) = (&s.base, &s.links);
    positive("base.mass", b.mass)?;
    positive("base.inertia", b.inertia)?;
    each("base.size", &b.size, positive)?;
    each("base.position", &b.position, finite)?;
    finite("base.angle".into(), b.angle)?;
    non_negative("base.joint1_offset".into(), b.joint1_offset)?;
    each("links.length", &l.length, positive)?;
    each("links.mass", &l.mass, positive)?;
    each("links.inertia", &l.inertia, positive)?;
    positive("links.width", l.width)?;
    each("links.initial_angles", &l.initial_angles, finite)?;
    non_negative("links.joint_damping".into(), l.joint_damping)?;
    check_names(s)
}

/// One entry per link in every per-link list.
fn check_lists(s: &Scenario) -> Result<(), ExportError> {
    let l = &s.links;
    let n = l.length.len();
    if n == 0 {
        return Err(ExportError::NoLinks);
    }
    for (key, found) in [("links.mass", l.mass.len()), ("links.inertia", l.inertia.len()), ("links.initial_angles", l.initial_angles.len())]
    {
        if found != n {
            return Err(ExportError::ListLength { key, found, expected: n });
        }
    }
    Ok(())
}

/// The scenario's and the obstacles' names: printable, the obstacles' unique, and every
/// obstacle centre finite.
fn check_names(s: &Scenario) -> Result<(), ExportError> {
    printable("name".into(), &s.name)?;
    for (i, o) in s.obstacles.iter().enumerate() {
        let key = format!("obstacles[{i}].name");
        printable(key.clone(), &o.name)?;
        if s.obstacles[..i].iter().any(|p| p.name == o.name) {
            return Err(ExportError::Name { key, name: o.name.clone(), reason: "two obstacles have this name: it would name two bodies" });
        }
        each(&format!("obstacles[{i}].center"), &o.center, finite)?;
    }
    Ok(())
}

/// A name without control characters (XML 1.0 cannot carry most of them, even escaped).
fn printable(key: String, name: &str) -> Result<(), ExportError> {
    if name.chars().any(char::is_control) {
        return Err(ExportError::Name { key, name: name.into(), reason: "contains a control character, which XML cannot carry" });
    }
    Ok(())
}

fn each(key: &str, values: &[f64], check: impl Fn(String, f64) -> Result<(), ExportError>) -> Result<(), ExportError> {
    values.iter().enumerate().try_for_each(|(i, &v)| check(format!("{key}[{i}]"), v))
}

fn positive(key: impl Into<String>, value: f64) -> Result<(), ExportError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(ExportError::Value { key: key.into(), value, expected: POSITIVE }) }
}

fn non_negative(key: String, value: f64) -> Result<(), ExportError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(ExportError::Value { key, value, expected: NON_NEGATIVE }) }
}

fn finite(key: String, value: f64) -> Result<(), ExportError> {
    if value.is_finite() { Ok(()) } else { Err(ExportError::Value { key, value, expected: FINITE }) }
}
