//! The trajectory CSV of model.md §10: one row per sample, written whole or not at all (read back
//! by [`super::read`]).
//!
//! Columns, in order: `t, base_x, base_y, base_angle, q1 … qn, tip_x, tip_y, ref_x, ref_y`,
//! per obstacle k `pseudo_k, pseudo_arm_k, clearance_k`, then `active`; then the optional
//! extras `momentum_x, momentum_y, angular_momentum` (kg m/s, kg m²/s) that the models write.

use std::path::Path;

use super::write_parts::for_each_part;
use crate::error::TrajectoryError;
use crate::math::{Real, Vec2};
use crate::output::OutputSet;

/// Per-obstacle columns of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleColumns {
    /// Least pseudo-distance over the joint points and the tip, m².
    pub pseudo: Real,
    /// Least pseudo-distance along the arm, m².
    pub pseudo_arm: Real,
    /// Exact signed clearance, least over all bodies, m.
    pub clearance: Real,
}

/// One sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// s.
    pub t: Real,
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Relative joint angles θ, rad.
    pub q: Vec<Real>,
    /// Tip, m.
    pub tip: Vec2,
    /// Reference, m.
    pub reference: Vec2,
    /// One entry per obstacle.
    pub obstacles: Vec<ObstacleColumns>,
    /// Active pair, a < b.
    pub active: [usize; 2],
    /// Total linear momentum, kg m/s, when the writer knows it.
    pub momentum: Option<Vec2>,
    /// Angular momentum about the system CM, kg m²/s, when the writer knows it.
    pub angular_momentum: Option<Real>,
    /// Model-specific values, one per [`Trajectory::extra_columns`] entry.
    pub extra: Vec<Real>,
}

/// A whole sampled run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Rows in time order.
    pub rows: Vec<Row>,
    /// Names of model-specific columns written last (e.g. the bond graph's
    /// `pad_deflection_max`, m).
    pub extra_columns: Vec<String>,
}

/// The header of a trajectory with `n` links and `n_obstacles` obstacles.
pub fn header(n: usize, n_obstacles: usize, extras: bool) -> Vec<String> {
    let mut h: Vec<String> = ["t", "base_x", "base_y", "base_angle"].map(String::from).to_vec();
    h.extend((1..=n).map(|i| format!("q{i}")));
    h.extend(["tip_x", "tip_y", "ref_x", "ref_y"].map(String::from));
    for k in 1..=n_obstacles {
        h.extend([format!("pseudo_{k}"), format!("pseudo_arm_{k}"), format!("clearance_{k}")]);
    }
    h.push("active".into());
    if extras {
        h.extend(["momentum_x", "momentum_y", "angular_momentum"].map(String::from));
    }
    h
}

impl Row {
    /// The numeric values of the row in header order (without `active` and the extras).
    fn values(&self) -> impl Iterator<Item = Real> + '_ {
        [self.t, self.base.x, self.base.y, self.phi]
            .into_iter()
            .chain(self.q.iter().copied())
            .chain([self.tip.x, self.tip.y, self.reference.x, self.reference.y])
            .chain(self.obstacles.iter().flat_map(|o| [o.pseudo, o.pseudo_arm, o.clearance]))
    }
}

impl Trajectory {
    /// Number of links, from the first row.
    pub fn n_links(&self) -> usize {
        self.rows.first().map_or(0, |r| r.q.len())
    }

    /// Renders the CSV; refuses any non-finite value, naming its row time and column (the
    /// earliest such row).
    pub fn to_csv(&self) -> Result<String, TrajectoryError> {
        let mut text = String::new();
        self.write_csv_parts(&mut |part| {
            text.push_str(std::str::from_utf8(part).expect("CSV text is UTF-8"));
            Ok(())
        })?;
        Ok(text)
    }

    /// Writes the CSV to `path` whole or not at all, as [`crate::write_file`] does, formatting
    /// while it writes ([`Self::stage_csv`]).
    pub fn write_csv_file(&self, path: &Path) -> Result<(), TrajectoryError> {
        let mut set = OutputSet::new();
        self.stage_csv(&mut set, path)?;
        set.commit()?;
        Ok(())
    }

    /// Stages the CSV for `path` in `set` ([`OutputSet::add_streamed`]).
    pub fn stage_csv(&self, set: &mut OutputSet, path: &Path) -> Result<(), TrajectoryError> {
        set.add_streamed(path, |sink| self.write_csv_parts(&mut |part| Ok(sink(part)?)))
    }

    /// Hands `sink` the CSV text in consecutive parts, the header first, then chunks of rows
    /// formatted in parallel and handed over in order; refuses a non-finite value as
    /// [`Self::to_csv`] does.
    pub fn write_csv_parts(&self, sink: &mut dyn FnMut(&[u8]) -> Result<(), TrajectoryError>) -> Result<(), TrajectoryError> {
        let Some(first) = self.rows.first() else { return Ok(()) };
        let extras = first.momentum.is_some() && first.angular_momentum.is_some();
        let mut cols = header(first.q.len(), first.obstacles.len(), extras);
        cols.extend(self.extra_columns.iter().cloned());
        let mut head = cols.join(",");
        head.push('\n');
        sink(head.as_bytes())?;
        let format = |rows: &[Row], out: &mut String| {
            let mut fields: Vec<Real> = Vec::with_capacity(cols.len());
            rows.iter().try_for_each(|row| row.write_csv(&cols, extras, &mut fields, out))
        };
        for_each_part(&self.rows, &format, cols.len() * 24 + 8, sink)
    }
}

impl Row {
    /// Appends the row as one CSV line to `out` (`cols` the header, `fields` a scratch
    /// buffer); refuses a non-finite value.
    fn write_csv(&self, cols: &[String], extras: bool, fields: &mut Vec<Real>, out: &mut String) -> Result<(), TrajectoryError> {
        fields.clear();
        fields.extend(self.values());
        let n_main = fields.len();
        if extras {
            let m = self.momentum.unwrap_or(Vec2::repeat(Real::NAN));
            fields.extend([m.x, m.y, self.angular_momentum.unwrap_or(Real::NAN)]);
        }
        fields.extend(self.extra.iter().copied());
        // Column names skip `active`, which sits between the main fields and the extras.
        let name = |i: usize| if i < n_main { &cols[i] } else { &cols[i + 1] };
        if let Some(i) = fields.iter().position(|v| !v.is_finite()) {
            return Err(TrajectoryError::NonFinite { t: self.t, column: name(i).clone() });
        }
        for (i, v) in fields.iter().enumerate() {
            if i == n_main {
                self.push_active(out);
            }
            crate::float_text::push_display(out, *v);
            out.push(',');
        }
        if fields.len() == n_main {
            self.push_active(out);
        }
        out.pop();
        out.push('\n');
        Ok(())
    }

    /// Appends the active pair as `a-b,`.
    fn push_active(&self, out: &mut String) {
        let mut buf = itoa::Buffer::new();
        out.push_str(buf.format(self.active[0]));
        out.push('-');
        out.push_str(buf.format(self.active[1]));
        out.push(',');
    }
}
