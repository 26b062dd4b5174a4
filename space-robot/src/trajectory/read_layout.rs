//! Where our columns sit in a file's header: the names looked up through the options'
//! mapping, each found once, the joint count checked, the rates all or none.

use super::{ReadOptions, velocity_columns};
use crate::error::TrajectoryError;
use crate::trajectory::write::header;

/// Where each column we read sits in the record.
#[derive(Debug, Clone)]
pub(super) struct Layout {
    /// The file's column names, trimmed.
    pub(super) names: Vec<String>,
    /// `t, base_x, base_y, base_angle, q1 … qn`.
    pub(super) pose: Vec<usize>,
    pub(super) tip: Option<[usize; 2]>,
    pub(super) reference: Option<[usize; 2]>,
    /// Per obstacle: pseudo, pseudo_arm, clearance.
    pub(super) obstacles: Vec<[Option<usize>; 3]>,
    /// Only for our own full CSV ([`Trajectory::parse_csv`]).
    pub(super) active: Option<usize>,
    pub(super) momentum: Option<[usize; 3]>,
    /// `base_vx, base_vy, base_omega, dq1 … dqn`, all or none.
    pub(super) velocity: Option<Vec<usize>>,
}

/// The header's column names, trimmed (the first without a byte-order mark).
pub(super) fn header_names(head: &csv::ByteRecord) -> Result<Vec<String>, TrajectoryError> {
    head.iter()
        .enumerate()
        .map(|(i, h)| {
            let h = std::str::from_utf8(h)
                .map_err(|_| TrajectoryError::Malformed { line: 1, reason: format!("header field {} is not UTF-8", i + 1) })?;
            // The csv crate strips a byte-order mark only from the first record it parses.
            Ok(if i == 0 { h.trim_start_matches('\u{feff}').trim().to_string() } else { h.trim_ascii().to_string() })
        })
        .collect()
}

/// The file's columns, looked up by our names through the options' mapping.
struct Columns<'a> {
    names: &'a [String],
    opts: &'a ReadOptions,
    /// The file's columns found so far, each with the one of ours it is read as.
    used: std::cell::RefCell<Vec<(usize, String)>>,
}

impl Columns<'_> {
    /// The file's name of our column `ours`.
    fn file_name(&self, ours: &str) -> String {
        self.opts.columns.get(ours).map_or(ours, String::as_str).to_string()
    }

    /// The error of our column `ours` missing.
    fn missing(&self, ours: &str) -> TrajectoryError {
        TrajectoryError::MissingColumn { column: self.file_name(ours), found: self.names.len() }
    }

    /// The index of our column `ours`, if the file has it; twice is an error.
    fn find(&self, ours: &str) -> Result<Option<usize>, TrajectoryError> {
        let theirs = self.file_name(ours);
        let mut hits = self.names.iter().enumerate().filter(|(_, h)| **h == theirs).map(|(i, _)| i);
        let first = hits.next();
        if hits.next().is_some() {
            return Err(TrajectoryError::DuplicateColumn { column: theirs });
        }
        if let Some(i) = first {
            let mut used = self.used.borrow_mut();
            if let Some((_, other)) = used.iter().find(|(j, o)| *j == i && o != ours) {
                // The entry the user gave (one of the two is mapped; the other reads its own name).
                let given = [ours, other.as_str()].into_iter().find(|k| self.opts.columns.contains_key(*k)).unwrap_or(ours);
                return Err(TrajectoryError::ColumnMap {
                    key: format!("{given}={theirs}"),
                    reason: format!(
                        "the file's column {theirs} would be read as both {other} and {ours}: each of our columns needs a column of its own"
                    ),
                });
            }
            used.push((i, ours.to_string()));
        }
        Ok(first)
    }

    /// The index of our column `ours`, which the file must have.
    fn need(&self, ours: &str) -> Result<usize, TrajectoryError> {
        self.find(ours)?.ok_or_else(|| self.missing(ours))
    }

    /// The indices of both columns `a` and `b`, or `None` when the file has neither.
    fn pair(&self, a: &str, b: &str) -> Result<Option<[usize; 2]>, TrajectoryError> {
        match (self.find(a)?, self.find(b)?) {
            (Some(x), Some(y)) => Ok(Some([x, y])),
            (None, None) => Ok(None),
            (Some(_), None) => Err(self.missing(b)),
            (None, Some(_)) => Err(self.missing(a)),
        }
    }

    /// Refuses a joint column beyond `n` (by our naming, unmapped): another robot's.
    fn check_links(&self, n: usize) -> Result<(), TrajectoryError> {
        let mapped: Vec<&String> = self.opts.columns.values().collect();
        if let Some(extra) = self.names.iter().find(|h| {
            let joint = h.strip_prefix("dq").or_else(|| h.strip_prefix('q'));
            !mapped.contains(h) && joint.is_some_and(|k| k.parse::<usize>().is_ok_and(|k| k > n))
        }) {
            return Err(TrajectoryError::WrongLinks { column: extra.clone(), n });
        }
        Ok(())
    }
}

impl Layout {
    /// Where the columns of a trajectory for `n` links and `n_obstacles` obstacles sit among `names`.
    pub(super) fn of(names: Vec<String>, opts: &ReadOptions, n: usize, n_obstacles: usize) -> Result<Layout, TrajectoryError> {
        let mut ours = header(n, n_obstacles, true);
        ours.extend(velocity_columns(n));
        if let Some(key) = opts.columns.keys().find(|k| !ours.contains(k)) {
            return Err(TrajectoryError::ColumnMap {
                key: key.clone(),
                reason: format!("not one of our columns (t, base_x, base_y, base_angle, q1…q{n}, tip_x, …, clearance_{n_obstacles})"),
            });
        }
        let c = Columns { names: &names, opts, used: Default::default() };
        let mut pose = vec![c.need("t")?, c.need("base_x")?, c.need("base_y")?, c.need("base_angle")?];
        for i in 1..=n {
            pose.push(c.need(&format!("q{i}"))?);
        }
        c.check_links(n)?;
        let obstacle =
            |k: usize| Ok([c.find(&format!("pseudo_{k}"))?, c.find(&format!("pseudo_arm_{k}"))?, c.find(&format!("clearance_{k}"))?]);
        let tip = c.pair("tip_x", "tip_y")?;
        let reference = c.pair("ref_x", "ref_y")?;
        let obstacles = (1..=n_obstacles).map(obstacle).collect::<Result<_, TrajectoryError>>()?;
        let velocity = all_or_none(&velocity_columns(n), |col| c.find(col), |col| c.missing(col))?;
        Ok(Layout { names, pose, tip, reference, obstacles, active: None, momentum: None, velocity })
    }
}

/// The indices of every column of `names`, or `None` when none is there; a partial set is
/// the error `missing` of the first one absent.
fn all_or_none(
    names: &[String],
    find: impl Fn(&str) -> Result<Option<usize>, TrajectoryError>,
    missing: impl Fn(&str) -> TrajectoryError,
) -> Result<Option<Vec<usize>>, TrajectoryError> {
    let found: Vec<Option<usize>> = names.iter().map(|c| find(c)).collect::<Result<_, _>>()?;
    if found.iter().all(Option::is_none) {
        return Ok(None);
    }
    found.iter().zip(names).map(|(i, c)| i.ok_or_else(|| missing(c))).collect::<Result<Vec<_>, _>>().map(Some)
}
