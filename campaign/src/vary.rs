//! Setting one dotted key (`tip_pid.kp`, `links.mass[2]`, `obstacles.hexagon.center[0]`) in
//! a TOML value: the scenario is serialised to TOML, the key set, and the result parsed and
//! validated again, so a case is exactly a scenario file a user could have written.
//!
//! ```
//! use campaign::set_key;
//! let mut v: toml::Value = toml::from_str("[links]\nmass = [1.0, 1.0]").unwrap();
//! set_key(&mut v, "links.mass[1]", toml::Value::Float(2.5), false).unwrap();
//! assert_eq!(v["links"]["mass"][1].as_float(), Some(2.5));
//! assert!(set_key(&mut v, "links.mass[7]", toml::Value::Float(1.0), false).is_err());
//! ```

use toml::Value;

/// One step of a dotted path.
enum Step<'a> {
    /// A table key, or in a list of tables the entry with that `name`.
    Key(&'a str),
    /// A list index.
    Index(usize),
}

fn steps(path: &str) -> Result<Vec<Step<'_>>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return Err(format!("empty segment in {path:?}"));
        }
        out.push(Step::Key(name));
        while !rest.is_empty() {
            let close =
                rest.find(']').filter(|_| rest.starts_with('[')).ok_or_else(|| format!("malformed index in {part:?}: expected [i]"))?;
            let i: usize =
                rest[1..close].trim().parse().map_err(|_| format!("index {:?} in {part:?} is not a whole number", &rest[1..close]))?;
            out.push(Step::Index(i));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

/// Sets `path` in `root` to `value`. A missing last table key is added when `insert` is set
/// (optional settings), else refused. An integral float set where an integer stands becomes
/// an integer (and an integer where a float stands a float).
pub fn set_key(root: &mut Value, path: &str, value: Value, insert: bool) -> Result<(), String> {
    let steps = steps(path)?;
    let mut cur = root;
    let last = steps.len() - 1;
    for (k, step) in steps.iter().enumerate() {
        cur = match (step, cur) {
            (Step::Key(name), Value::Table(t)) => {
                if !t.contains_key(*name) {
                    if insert && k == last {
                        t.insert((*name).to_string(), value);
                        return Ok(());
                    }
                    let keys: Vec<&str> = t.keys().map(String::as_str).collect();
                    return Err(format!("no key {name:?} here; the keys are {}", keys.join(", ")));
                }
                t.get_mut(*name).expect("present")
            }
            (Step::Key(name), Value::Array(a)) => {
                let names: Vec<String> = a.iter().filter_map(|e| e.get("name").and_then(Value::as_str).map(String::from)).collect();
                a.iter_mut().find(|e| e.get("name").and_then(Value::as_str) == Some(name)).ok_or_else(|| {
                    format!(
                        "no entry named {name:?} in this list; the names are {}",
                        if names.is_empty() { "none".into() } else { names.join(", ") }
                    )
                })?
            }
            (Step::Index(i), Value::Array(a)) => {
                let len = a.len();
                a.get_mut(*i).ok_or_else(|| format!("index [{i}] beyond the list's {len} entries"))?
            }
            (Step::Key(name), other) => return Err(format!("{name:?}: the value before it is {}, not a table", other.type_str())),
            (Step::Index(i), other) => return Err(format!("[{i}]: the value before it is {}, not a list", other.type_str())),
        };
    }
    *cur = match (&*cur, value) {
        (Value::Integer(_), Value::Float(f)) if f.fract() == 0.0 && f.abs() < 9e15 => Value::Integer(f as i64),
        (Value::Float(_), Value::Integer(i)) => Value::Float(i as f64),
        (_, v) => v,
    };
    Ok(())
}

/// Whether `path` names a value in `root` (for refusing a mistyped key before any case runs).
pub fn check_key(root: &Value, path: &str, insert: bool) -> Result<(), String> {
    let mut copy = root.clone();
    let current = get_key(root, path).cloned();
    match current {
        Some(v) => set_key(&mut copy, path, v, insert),
        None => set_key(&mut copy, path, Value::Boolean(false), insert),
    }
}

/// The one spelling of `path` in `root` (which [`check_key`] has accepted): indices without
/// spaces, signs or leading zeros, and an entry of a list of tables by its `name` when that
/// name is unique there and a plain segment, else by its index. So `obstacles[0].center[ 0 ]`
/// and `obstacles.hexagon.center[0]` are one key, `obstacles.hexagon.center[0]`.
///
/// ```
/// use campaign::canonical_key;
/// let v: toml::Value = toml::from_str("o = [{ name = 'a', x = [1, 2] }]").unwrap();
/// assert_eq!(canonical_key(&v, "o[0].x[ +01 ]").unwrap(), "o.a.x[1]");
/// ```
pub fn canonical_key(root: &Value, path: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut cur = Some(root);
    for step in steps(path)? {
        let entry = match (&step, cur) {
            (Step::Key(name), Some(Value::Array(a))) => a.iter().position(|e| e.get("name").and_then(Value::as_str) == Some(*name)),
            (Step::Index(i), Some(Value::Array(_))) => Some(*i),
            _ => None,
        };
        if let (Some(i), Some(Value::Array(a))) = (entry, cur) {
            match unique_name(a, i) {
                Some(name) => out.push_str(&format!(".{name}")),
                None => out.push_str(&format!("[{i}]")),
            }
            cur = a.get(i);
            continue;
        }
        cur = match step {
            Step::Key(name) => {
                out.push_str(&format!(".{name}"));
                cur.and_then(|v| v.get(name))
            }
            Step::Index(i) => {
                out.push_str(&format!("[{i}]"));
                cur.and_then(|v| v.get(i))
            }
        };
    }
    Ok(out.strip_prefix('.').unwrap_or(&out).to_string())
}

/// The `name` of entry `i` of a list of tables, when no other entry has it and it reads back
/// as one segment.
fn unique_name(list: &[Value], i: usize) -> Option<&str> {
    let name = list.get(i)?.get("name")?.as_str()?;
    let plain = !name.is_empty() && !name.contains(['.', '[', ']']) && name.trim() == name;
    let unique = list.iter().filter(|e| e.get("name").and_then(Value::as_str) == Some(name)).count() == 1;
    (plain && unique).then_some(name)
}

/// The value `path` names in `root`, if any.
pub(super) fn get_key<'a>(root: &'a Value, path: &str) -> Option<&'a Value> {
    let mut cur = root;
    for step in steps(path).ok()? {
        cur = match (step, cur) {
            (Step::Key(name), Value::Table(t)) => t.get(name)?,
            (Step::Key(name), Value::Array(a)) => a.iter().find(|e| e.get("name").and_then(Value::as_str) == Some(name))?,
            (Step::Index(i), Value::Array(a)) => a.get(i)?,
            _ => return None,
        };
    }
    Some(cur)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obstacles_are_found_by_name_and_integers_stay_integers() {
        let mut v: Value = toml::from_str(space_robot::scenario::PAPER_TOML).unwrap();
        set_key(&mut v, "obstacles.square.center[1]", Value::Float(0.5), false).unwrap();
        assert_eq!(v["obstacles"][1]["center"][1].as_float(), Some(0.5));
        set_key(&mut v, "obstacles.hexagon.polygon.sides", Value::Float(8.0), false).unwrap();
        assert_eq!(v["obstacles"][0]["polygon"]["sides"].as_integer(), Some(8));
        let e = set_key(&mut v, "obstacles.circle.center", Value::Float(0.5), false).unwrap_err();
        assert!(e.contains("hexagon, square"), "{e}");
        assert!(set_key(&mut v, "tip_pid.kq", Value::Float(1.0), false).unwrap_err().contains("kp"));
        assert!(set_key(&mut v, "tip_pid.kp[0]", Value::Float(1.0), false).is_err());
        assert!(set_key(&mut v, "links.mass[x]", Value::Float(1.0), false).is_err());
    }
}
