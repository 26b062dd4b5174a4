//! The campaign's table: one row per case and stage, rebuilt from the case records in case
//! order. Columns: the case, the varied values, the outcome, then every criterion's verdict
//! and every model's and pair's numbers (in order of first appearance), the message last.
//! Wall times are not in it (they differ from run to run): `timings.csv` has them.

use serde::Serialize;
use space_robot::provenance::Provenance;

use crate::record::CaseRecord;

/// One cell.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum Cell {
    /// A whole number.
    Int(i64),
    /// A number; `None` when not measured.
    Float(Option<f64>),
    /// A verdict; `None` when not judged.
    Bool(Option<bool>),
    /// Text.
    Text(String),
}

/// The type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Whole numbers.
    Int,
    /// Numbers.
    Float,
    /// Verdicts.
    Bool,
    /// Text.
    Text,
}

/// The summary table.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Column types.
    #[serde(skip)]
    pub kinds: Vec<Kind>,
    /// Rows, each one cell per column.
    pub rows: Vec<Vec<Cell>>,
}

impl Cell {
    fn kind(&self) -> Kind {
        match self {
            Cell::Int(_) => Kind::Int,
            Cell::Float(_) => Kind::Float,
            Cell::Bool(_) => Kind::Bool,
            Cell::Text(_) => Kind::Text,
        }
    }

    /// The empty cell of a column of this kind.
    fn null(kind: Kind) -> Cell {
        match kind {
            Kind::Int | Kind::Float => Cell::Float(None),
            Kind::Bool => Cell::Bool(None),
            Kind::Text => Cell::Text(String::new()),
        }
    }

    /// As text in a CSV field (empty for a missing value).
    pub fn to_text(&self) -> String {
        match self {
            Cell::Int(i) => i.to_string(),
            Cell::Float(None) | Cell::Bool(None) => String::new(),
            Cell::Float(Some(x)) => number(*x),
            Cell::Bool(Some(b)) => b.to_string(),
            Cell::Text(s) => s.clone(),
        }
    }
}

/// A number in shortest round-trip form, with an exponent when very small or large.
pub fn number(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// The cells of one row, by column name.
type Cells = Vec<(String, Cell)>;

fn row_cells(rec: &CaseRecord) -> Vec<(Cells, Cells, Cells)> {
    rec.stages
        .iter()
        .map(|st| {
            let mut head: Cells = vec![
                ("case".into(), Cell::Int(rec.index as i64)),
                ("id".into(), Cell::Text(rec.id.clone())),
                ("stage".into(), Cell::Text(st.stage.clone())),
            ];
            for v in &rec.values {
                head.push((v.key.clone(), v.number.map_or_else(|| Cell::Text(v.value.clone()), |x| Cell::Float(Some(x)))));
            }
            head.push(("status".into(), Cell::Text(st.status.as_str().into())));
            head.push(("agree".into(), Cell::Bool(st.agree)));
            head.push(("contact".into(), Cell::Bool(st.contact)));
            head.push(("planned".into(), Cell::Bool(st.planned)));
            head.push(("schedule".into(), Cell::Text(st.schedule.clone())));
            let failing: Vec<String> = st.criteria.iter().filter(|c| !c.pass).map(|c| format!("{}: {}", c.of, c.name)).collect();
            head.push(("failing".into(), Cell::Text(failing.join("; "))));
            let mut middle: Cells = Vec::new();
            for c in &st.criteria {
                middle.push((format!("{}: {}", c.of, c.name), Cell::Bool(Some(c.pass))));
            }
            for p in &st.pairs {
                middle.push((format!("{}: max tip difference (m)", p.of), Cell::Float(p.max_tip_difference)));
            }
            for m in &st.models {
                middle.push((format!("{}: contact", m.id), Cell::Bool(Some(m.contact))));
                for (o, c) in &m.least_clearance {
                    middle.push((format!("{}: least clearance {o} (m)", m.id), Cell::Float(*c)));
                }
                for (o, p) in &m.least_pseudo_distance {
                    middle.push((format!("{}: least pseudo-distance {o} (m2)", m.id), Cell::Float(*p)));
                }
                middle.push((format!("{}: max tracking error (m)", m.id), Cell::Float(m.tracking_max)));
                middle.push((format!("{}: linear momentum drift (kg m/s)", m.id), Cell::Float(m.linear_momentum_drift)));
                middle.push((format!("{}: angular momentum drift (kg m2/s)", m.id), Cell::Float(m.angular_momentum_drift)));
            }
            let tail: Cells = vec![("message".into(), Cell::Text(st.message.clone()))];
            (head, middle, tail)
        })
        .collect()
}

impl Table {
    /// The table of `records` (in case order).
    pub fn of(records: &[CaseRecord]) -> Self {
        let rows: Vec<(Cells, Cells, Cells)> = records.iter().flat_map(row_cells).collect();
        let mut columns: Vec<String> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for part in 0..3 {
            for r in &rows {
                let cells = [&r.0, &r.1, &r.2][part];
                for (name, _) in cells {
                    if seen.insert(name.clone()) {
                        columns.push(name.clone());
                    }
                }
            }
        }
        let index: std::collections::HashMap<&str, usize> = columns.iter().enumerate().map(|(i, c)| (c.as_str(), i)).collect();
        // A column's kind: that of its cells, text when they differ (a key with numbers and text).
        let mut kinds: Vec<Option<Kind>> = vec![None; columns.len()];
        for r in &rows {
            for (name, cell) in r.0.iter().chain(&r.1).chain(&r.2) {
                let k = &mut kinds[index[name.as_str()]];
                let is_null = matches!(cell, Cell::Float(None) | Cell::Bool(None));
                *k = match (*k, cell.kind()) {
                    (None, c) => Some(c),
                    (Some(a), c) if a == c => Some(a),
                    (Some(a), _) if is_null => Some(a),
                    (Some(Kind::Float), Kind::Int) | (Some(Kind::Int), Kind::Float) => Some(Kind::Float),
                    _ => Some(Kind::Text),
                };
            }
        }
        let kinds: Vec<Kind> = kinds.into_iter().map(|k| k.unwrap_or(Kind::Text)).collect();
        let out = rows
            .iter()
            .map(|r| {
                let mut cells: Vec<Cell> = kinds.iter().map(|&k| Cell::null(k)).collect();
                for (name, cell) in r.0.iter().chain(&r.1).chain(&r.2) {
                    let i = index[name.as_str()];
                    cells[i] = match (kinds[i], cell) {
                        (Kind::Text, c @ Cell::Text(_)) => c.clone(),
                        (Kind::Text, c) => Cell::Text(c.to_text()),
                        (Kind::Float, Cell::Int(v)) => Cell::Float(Some(*v as f64)),
                        (Kind::Bool, Cell::Float(None)) => Cell::Bool(None),
                        (Kind::Float, Cell::Bool(None)) => Cell::Float(None),
                        (_, c) => c.clone(),
                    };
                }
                cells
            })
            .collect();
        Self { columns, kinds, rows: out }
    }

    /// The column of that name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// `summary.csv`: RFC 4180, a header line, empty fields for missing values.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        push_line(&mut s, self.columns.iter().map(String::as_str));
        for r in &self.rows {
            let texts: Vec<String> = r.iter().map(Cell::to_text).collect();
            push_line(&mut s, texts.iter().map(String::as_str));
        }
        s
    }

    /// `summary.json`: `{ "provenance": {...}, "columns": [...], "rows": [[...], ...] }`
    /// (null for missing).
    pub fn to_json(&self, provenance: &Provenance) -> String {
        report::json::Document::new(provenance, self).to_json()
    }
}

fn push_line<'a>(s: &mut String, fields: impl Iterator<Item = &'a str>) {
    let mut first = true;
    for f in fields {
        if !first {
            s.push(',');
        }
        first = false;
        if f.contains([',', '"', '\n', '\r']) {
            s.push('"');
            s.push_str(&f.replace('"', "\"\""));
            s.push('"');
        } else {
            s.push_str(f);
        }
    }
    s.push('\n');
}

/// `timings.csv`: the wall time of every model's run of every case and stage, s, and whose
/// run it was: `own`, or the id of the case whose shared run it reused.
pub fn timings_csv(records: &[CaseRecord]) -> String {
    let mut s = String::from("case,id,stage,model,wall_time_s,run_of\n");
    for r in records {
        for st in &r.stages {
            for m in &st.models {
                let of = m.run_of.as_deref().unwrap_or("own");
                s.push_str(&format!("{},{},{},{},{},{of}\n", r.index, r.id, csv_field(&st.stage), m.id, m.wall_time));
            }
        }
    }
    s
}

fn csv_field(f: &str) -> String {
    let mut s = String::new();
    push_line(&mut s, std::iter::once(f));
    s.pop();
    s
}
