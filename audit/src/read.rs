//! The audit's entry points: a trajectory in memory, or any tool's CSV streamed on
//! threads of its own.

use space_robot::trajectory::{ReadOptions, Sample, SampleReader, Trajectory};
use space_robot::{Model, Scenario, TrajectoryError};

use crate::error::AuditError;
use crate::report::AuditReport;
use crate::settings::AuditSettings;
use crate::stream::{Part, StreamingAudit};

/// Audits a trajectory held in memory against a scenario (the scenario gives the shapes and
/// obstacles), keeping the per-sample plot series.
pub fn audit(scenario: &Scenario, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
    audit_model(&Model::new(scenario), tr, settings)
}

/// [`audit`] with a model already built.
pub fn audit_model(model: &Model, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
    audit_part(model, tr, settings, Part::All)
}

/// The audit of the self pairs alone, which no obstacle changes: one run's rows, audited once
/// for every scenario that differs only in its obstacles, then joined to each one's obstacle
/// pairs by [`audit_model_with_self_pairs`].
pub fn audit_self_pairs(model: &Model, tr: &Trajectory, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
    audit_part(model, tr, settings, Part::SelfPairs)
}

/// [`audit_model`] of a run that `model` sampled: a model's, or an outside run's rows, whose
/// obstacle columns [`Model::obstacle_columns`] computed. A row's pseudo-distances and
/// clearance to an obstacle are then the values the audit would compute, bit for bit, so
/// they are taken as they are instead of being computed again, and not checked against
/// themselves (the report has no obstacle column checks). With `self_pairs` ([`audit_self_pairs`] of the same rows)
/// the obstacle pairs alone are audited and joined to it: the same report.
pub fn audit_sampled(
    model: &Model,
    tr: &Trajectory,
    settings: &AuditSettings,
    self_pairs: Option<&AuditReport>,
) -> Result<AuditReport, AuditError> {
    match self_pairs {
        Some(sp) => Ok(audit_rows(model, tr, settings, Part::Obstacles, true)?.with_self_pairs(sp.clone())),
        None => audit_rows(model, tr, settings, Part::All, true),
    }
}

/// One part of the pairs of a trajectory in memory (the plot series kept with the obstacles).
fn audit_part(model: &Model, tr: &Trajectory, settings: &AuditSettings, part: Part) -> Result<AuditReport, AuditError> {
    audit_rows(model, tr, settings, part, false)
}

/// [`audit_part`]; `ours`: the rows' obstacle columns are `model`'s ([`audit_sampled`]).
fn audit_rows(model: &Model, tr: &Trajectory, settings: &AuditSettings, part: Part, ours: bool) -> Result<AuditReport, AuditError> {
    let mut a = StreamingAudit::of_part(model, settings, part != Part::SelfPairs, part);
    a.obstacle_columns_ours = ours;
    let mut s = Sample::default();
    for (i, r) in tr.rows.iter().enumerate() {
        s.set_from_row(i, r);
        a.push(&s)?;
    }
    a.finish()
}

/// Samples handed from the reading thread to the auditing ones at a time.
const BATCH: usize = 1024;

type Batch = std::sync::Arc<Vec<Sample>>;

/// Audits samples as they are read, in bounded memory (no plot series): this thread parses
/// the CSV while two more audit the obstacle pairs and the self pairs, a few batches of
/// [`BATCH`] samples apart. Errors are those of the earliest line at fault, as if read and
/// audited in one pass.
pub fn audit_reader<R: std::io::Read>(
    model: &Model,
    mut reader: SampleReader<R>,
    settings: &AuditSettings,
) -> Result<AuditReport, AuditError> {
    audit_samples(model, &mut reader, settings)
}

/// Where [`audit_samples`] takes its samples from, one at a time: a CSV ([`SampleReader`]),
/// or arrays in memory (the Python package's `xcheck.audit`).
pub trait SampleSource {
    /// The next sample, `None` after the last.
    fn next_sample(&mut self) -> Result<Option<&Sample>, TrajectoryError>;
}

impl<R: std::io::Read> SampleSource for SampleReader<R> {
    fn next_sample(&mut self) -> Result<Option<&Sample>, TrajectoryError> {
        SampleReader::next_sample(self)
    }
}

/// [`audit_reader`] of any [`SampleSource`]: this thread takes the samples while two more
/// audit the obstacle pairs and the self pairs, in bounded memory (no plot series).
pub fn audit_samples(model: &Model, reader: &mut dyn SampleSource, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
    audit_samples_until(model, reader, settings, &std::sync::atomic::AtomicBool::new(false))
}

/// [`audit_samples`] that stops when `stop` is set (Python's Ctrl-C): the auditors check it
/// at every sample and every evaluation of the search between samples, and the audit then
/// fails with [`AuditError::Cancelled`] (unless an error of the input came first).
pub fn audit_samples_until(
    model: &Model,
    reader: &mut dyn SampleSource,
    settings: &AuditSettings,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<AuditReport, AuditError> {
    let (tx_o, rx_o) = std::sync::mpsc::sync_channel::<Batch>(4);
    let (tx_s, rx_s) = std::sync::mpsc::sync_channel::<Batch>(4);
    // Set when the reader fails: the auditors then stop without finishing, so a truncated
    // stream's "no samples" never hides the reader's error (which names its line). An
    // auditor's own error is about a line before the one the reader failed on, and wins.
    let read_failed = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let run = |rx: std::sync::mpsc::Receiver<Batch>, part: Part| {
            let read_failed = &read_failed;
            move || -> Result<Option<AuditReport>, AuditError> {
                let mut a = StreamingAudit::of_part(model, settings, false, part);
                a.stop_when(stop);
                for batch in rx {
                    batch.iter().try_for_each(|s| a.push(s))?;
                }
                if read_failed.load(std::sync::atomic::Ordering::SeqCst) { Ok(None) } else { a.finish().map(Some) }
            }
        };
        let obstacles = scope.spawn(run(rx_o, Part::Obstacles));
        let self_pairs = scope.spawn(run(rx_s, Part::SelfPairs));
        let read = feed(reader, &tx_o, &tx_s, &read_failed);
        drop((tx_o, tx_s));
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Option<AuditReport>, AuditError>>| {
            h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
        };
        match (join(obstacles), join(self_pairs), read) {
            (Err(e), _, _) | (_, Err(e), _) => Err(e),
            (_, _, Err(e)) => Err(e.into()),
            (Ok(Some(o)), Ok(Some(sp)), Ok(())) => Ok(o.with_self_pairs(sp)),
            // The reader stopped without an error of its own only when an auditor did.
            _ => Err(AuditError::Stopped),
        }
    })
}

/// Reads every sample and hands them on in batches to both auditors.
fn feed(
    reader: &mut dyn SampleSource,
    tx_o: &std::sync::mpsc::SyncSender<Batch>,
    tx_s: &std::sync::mpsc::SyncSender<Batch>,
    read_failed: &std::sync::atomic::AtomicBool,
) -> Result<(), TrajectoryError> {
    let mut batch = Vec::with_capacity(BATCH);
    loop {
        let next = reader.next_sample();
        let done = !matches!(next, Ok(Some(_)));
        if let Ok(Some(s)) = next {
            batch.push(s.clone());
        }
        if next.is_err() {
            read_failed.store(true, std::sync::atomic::Ordering::SeqCst);
        }
        if (done || batch.len() == BATCH) && !batch.is_empty() {
            let b = std::sync::Arc::new(std::mem::replace(&mut batch, Vec::with_capacity(BATCH)));
            if tx_o.send(b.clone()).is_err() || tx_s.send(b).is_err() {
                return Ok(()); // an auditor stopped at an error of its own
            }
        }
        if done {
            return next.map(|_| ());
        }
    }
}

/// Reads a trajectory CSV sized for `scenario` (our column names) and audits it, streaming.
pub fn audit_csv(scenario: &Scenario, path: &std::path::Path, settings: &AuditSettings) -> Result<AuditReport, AuditError> {
    let file = std::fs::File::open(path).map_err(|e| TrajectoryError::Io { path: path.display().to_string(), message: e.to_string() })?;
    let name = path.display().to_string();
    let reader = SampleReader::with_source(file, &name, scenario.n_links(), scenario.obstacles.len(), &ReadOptions::default())?;
    audit_reader(&Model::new(scenario), reader, settings)
}

impl AuditReport {
    /// Writes the JSON report through [`space_robot::write_file`] (whole or not at all).
    pub fn write_json(&self, path: &std::path::Path) -> Result<(), space_robot::OutputError> {
        space_robot::write_file(path, self.to_json().as_bytes())
    }
}
