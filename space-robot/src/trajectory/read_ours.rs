//! Our own full CSV read back (every column of docs/model.md §10, `active` and the momenta
//! too), through the same reader.

use super::*;

impl Trajectory {
    /// Reads our own full CSV (every column of docs/model.md §10) for `n` links and
    /// `n_obstacles` obstacles.
    pub fn read_csv(path: &Path, n: usize, n_obstacles: usize) -> Result<Self, TrajectoryError> {
        let io = |e: std::io::Error| TrajectoryError::Io { path: path.display().to_string(), message: e.to_string() };
        let file = std::fs::File::open(path).map_err(io)?;
        Self::read_full(file, &path.display().to_string(), n, n_obstacles)
    }

    /// Parses CSV text; see [`Trajectory::read_csv`].
    pub fn parse_csv(text: &str, n: usize, n_obstacles: usize) -> Result<Self, TrajectoryError> {
        Self::read_full(text.as_bytes(), "(text)", n, n_obstacles)
    }

    fn read_full<R: Read>(reader: R, source: &str, n: usize, n_obstacles: usize) -> Result<Self, TrajectoryError> {
        let mut r = SampleReader::with_source(reader, source, n, n_obstacles, &ReadOptions::default())?;
        r.layout.require_full()?;
        let mut rows: Vec<Row> = Vec::new();
        while let Some(s) = r.next_sample()? {
            let line = s.line;
            let row = row_of(s);
            if let Some(prev) = rows.last().filter(|p| row.t <= p.t) {
                return Err(TrajectoryError::NotIncreasing { line, t: row.t, previous: prev.t });
            }
            rows.push(row);
            let row = rows.last_mut().expect("just pushed");
            read_active_and_momentum(&r.record, &r.layout, line, n, row)?;
        }
        if rows.is_empty() {
            return Err(TrajectoryError::Empty);
        }
        Ok(Self { rows, extra_columns: Vec::new() })
    }
}

impl Layout {
    /// Requires every derived column and `active` of our full CSV; finds the momenta, if any.
    fn require_full(&mut self) -> Result<(), TrajectoryError> {
        let missing = |column: String| TrajectoryError::MissingColumn { column, found: self.names.len() };
        for (k, o) in self.obstacles.iter().enumerate() {
            for (i, kind) in ["pseudo", "pseudo_arm", "clearance"].iter().enumerate() {
                if o[i].is_none() {
                    return Err(missing(format!("{kind}_{}", k + 1)));
                }
            }
        }
        let pos = |name: &str| self.names.iter().position(|h| h == name);
        if self.tip.is_none() {
            return Err(missing("tip_x".into()));
        }
        if self.reference.is_none() {
            return Err(missing("ref_x".into()));
        }
        let active = Some(pos("active").ok_or_else(|| missing("active".into()))?);
        let momentum = match (pos("momentum_x"), pos("momentum_y"), pos("angular_momentum")) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        };
        (self.active, self.momentum) = (active, momentum);
        Ok(())
    }
}

/// The row of a sample of our full CSV, its active pair and momenta not yet read.
fn row_of(s: &Sample) -> Row {
    Row {
        t: s.t,
        base: s.base,
        phi: s.phi,
        q: s.q.clone(),
        tip: s.tip.unwrap_or_default(),
        reference: s.reference.unwrap_or_default(),
        obstacles: s
            .obstacles
            .iter()
            .map(|o| ObstacleColumns {
                pseudo: o.pseudo.unwrap_or_default(),
                pseudo_arm: o.pseudo_arm.unwrap_or_default(),
                clearance: o.clearance.unwrap_or_default(),
            })
            .collect(),
        active: [0, 0],
        momentum: None,
        angular_momentum: None,
        extra: Vec::new(),
    }
}

/// Reads the record's active pair (two distinct joints of 1..=n) and momenta into `row`.
fn read_active_and_momentum(record: &csv::ByteRecord, l: &Layout, line: u64, n: usize, row: &mut Row) -> Result<(), TrajectoryError> {
    let ai = l.active.expect("required by Layout::require_full");
    let active_s = record.get(ai).map(|b| String::from_utf8_lossy(b).into_owned()).unwrap_or_default();
    row.active = parse_pair(&active_s)
        .filter(|p| p[0] != p[1] && p.iter().all(|&j| (1..=n).contains(&j)))
        .map(crate::control::sorted)
        .ok_or_else(|| TrajectoryError::BadValue { line, column: "active".into(), value: active_s })?;
    if let Some([a, b, c]) = l.momentum {
        let f = |i| field(record, &l.names, i, line);
        row.momentum = Some(Vec2::new(f(a)?, f(b)?));
        row.angular_momentum = Some(f(c)?);
    }
    Ok(())
}

fn parse_pair(s: &str) -> Option<[usize; 2]> {
    let (a, b) = s.split_once('-')?;
    Some([a.trim().parse().ok()?, b.trim().parse().ok()?])
}
