//! A campaign folder: `sweep.json` (the manifest), `cases/<id>.json` (one record per case,
//! each written atomically), and the summaries rebuilt from the records in case order.
//! Running into a folder that already holds records of the same sweep skips those cases
//! (resume; [`RunOptions::retry_failed`] runs its invalid and failed cases again);
//! `--shard K/N` runs the cases with index ≡ K (mod N); [`merge`] joins shard folders. A
//! folder belongs to one build: its manifest and every record name it, and a run or merge by
//! another build is refused.

use std::path::{Path, PathBuf};

use judge::Setup;
use rayon::prelude::*;
use space_robot::OutputSet;
use space_robot::provenance::BuildInfo;

use crate::file::SweepError;
use crate::record::CaseRecord;
use crate::resolve::{Manifest, Sweep, same_build};
use crate::run::run_case_with;
use crate::share::RunCache;
use crate::summary::{Table, timings_csv};

/// Largest case record read back, bytes.
const MAX_RECORD_BYTES: u64 = 16 << 20;

/// A deterministic slice of the cases: those with `index % count == index_of_shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
}

impl Shard {
    /// Every case.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (0 ≤ K < N).
    ///
    /// ```
    /// use campaign::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("4/4").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let bad = |r: &str| SweepError::invalid("--shard", s, r);
        let (k, n) = s.split_once('/').ok_or_else(|| bad("expected K/N, e.g. 0/4 (shards count from 0)"))?;
        let k: usize = k.trim().parse().map_err(|_| bad("K must be a whole number"))?;
        let n: usize = n.trim().parse().map_err(|_| bad("N must be a whole number"))?;
        if n == 0 || n > 1_000_000 || k >= n {
            return Err(bad("needs 0 <= K < N <= 1000000"));
        }
        Ok(Self { index: k, count: n })
    }

    /// Whether case `i` is in this shard.
    pub fn has(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

/// How [`run_campaign`] runs: which shard, whether to run the invalid and failed cases of a
/// resumed folder again (after raising a `--limit`, say), and whether cases share their
/// models' runs ([`RunCache`]). A [`Shard`] alone is these options without retrying, with
/// sharing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// The cases to run.
    pub shard: Shard,
    /// Run again the cases whose record has an invalid or failed stage.
    pub retry_failed: bool,
    /// Share a model's run between the cases whose model inputs are equal (`--no-share`
    /// turns it off); the summaries are the same bytes either way.
    pub share: bool,
}

impl From<Shard> for RunOptions {
    fn from(shard: Shard) -> Self {
        Self { shard, retry_failed: false, share: true }
    }
}

/// What a run or a merge did.
#[derive(Debug, Clone)]
pub struct CampaignReport {
    /// Cases of this shard.
    pub in_shard: usize,
    /// Of them, already done (skipped).
    pub skipped: usize,
    /// Of them, run now.
    pub ran: usize,
    /// Of those, run again (`retry_failed`): their old records were invalid or failed.
    pub retried: usize,
    /// Every record in the folder, in case order.
    pub records: Vec<CaseRecord>,
    /// Cases of the whole sweep.
    pub total: usize,
    /// The files written.
    pub files: Vec<PathBuf>,
}

impl CampaignReport {
    /// Whether any stage of any record is a negative finding.
    pub fn negative(&self) -> bool {
        self.records.iter().any(|r| r.stages.iter().any(|s| s.negative()))
    }

    /// Number of stage rows whose run failed (diverged, a step budget, …): the campaign's
    /// runtime failures.
    pub fn failed(&self) -> usize {
        self.records.iter().flat_map(|r| &r.stages).filter(|s| s.status == crate::record::Status::Failed).count()
    }
}

fn folder_err(path: &Path, reason: impl Into<String>) -> SweepError {
    SweepError::Folder { path: path.display().to_string(), reason: reason.into() }
}

/// The record file of case `id` in `dir`.
pub fn record_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("cases").join(format!("{id}.json"))
}

/// Reads a manifest.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, SweepError> {
    let path = dir.join("sweep.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = space_robot::scenario::read_small_text(&path).map_err(|e| folder_err(&path, e))?;
    serde_json::from_str(&text).map(Some).map_err(|e| folder_err(&path, format!("not a sweep manifest: {e}")))
}

/// Makes `dir` hold `sweep`: writes the manifest, or checks the one there is the same sweep.
fn prepare(sweep: &Sweep, dir: &Path) -> Result<(), SweepError> {
    if dir.exists() && !dir.is_dir() {
        return Err(folder_err(dir, "exists and is not a folder"));
    }
    let m = sweep.manifest();
    let old = read_manifest(dir)?;
    if let Some(old) = &old {
        same_build(&dir.join("sweep.json").display().to_string(), &old.provenance.build, &sweep.build)?;
    }
    match old {
        Some(old) if old.fingerprint != m.fingerprint => {
            Err(folder_err(dir, format!("holds another sweep ({} with fingerprint {}); use a new folder", old.file.name, old.fingerprint)))
        }
        Some(_) => Ok(()),
        None => Ok(space_robot::write_file(&dir.join("sweep.json"), report::json::to_json(&m).as_bytes())?),
    }
}

/// The record of `id` in `dir`, if there is a readable one; one of another build than
/// `build` is refused ([`SweepError::OtherBuild`]).
fn read_record(dir: &Path, id: &str, build: &BuildInfo) -> Result<Option<CaseRecord>, SweepError> {
    use std::io::Read;
    let path = record_path(dir, id);
    let Ok(f) = std::fs::File::open(&path) else { return Ok(None) };
    let mut text = String::new();
    f.take(MAX_RECORD_BYTES).read_to_string(&mut text).map_err(|e| folder_err(&path, e.to_string()))?;
    let r: CaseRecord = serde_json::from_str(&text).map_err(|e| folder_err(&path, format!("damaged case record: {e}")))?;
    if r.id != id {
        return Err(folder_err(&path, format!("holds case {}, not {id}", r.id)));
    }
    same_build(&path.display().to_string(), &r.provenance.build, build)?;
    Ok(Some(r))
}

/// Runs the cases of the shard not yet done in `dir` (with `retry_failed`, also those that
/// were invalid or failed), in parallel on the current rayon pool; `done(finished, to_run)`
/// is called after each. Then rebuilds the summaries.
pub fn run_campaign(
    sweep: &Sweep,
    dir: &Path,
    options: impl Into<RunOptions>,
    done: &(dyn Fn(usize, usize) + Sync),
) -> Result<CampaignReport, SweepError> {
    let RunOptions { shard, retry_failed, share } = options.into();
    check_summary_targets(dir)?;
    prepare(sweep, dir)?;
    let total = sweep.case_count();
    let mine: Vec<usize> = (0..total).filter(|&i| shard.has(i)).collect();
    let (mut todo, mut retried) = (Vec::new(), 0);
    for &i in &mine {
        let c = sweep.case(i);
        match read_record(dir, &c.id, &sweep.build) {
            Ok(Some(r)) if retry_failed && r.stages.iter().any(|s| s.retryable()) => retried += 1,
            Ok(Some(_)) => continue,
            Err(e @ SweepError::OtherBuild { .. }) => return Err(e),
            // A missing or damaged record (not written by us) is run again.
            Ok(None) | Err(_) => {}
        }
        todo.push(c);
    }
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let cache = share.then(|| RunCache::plan(sweep, &todo));
    let written: Vec<Result<(), SweepError>> = todo
        .par_iter()
        .map(|c| {
            let rec = run_case_with(sweep, c, cache.as_ref());
            let json = report::json::to_json(&rec);
            let r = space_robot::write_file(&record_path(dir, &c.id), json.as_bytes()).map_err(SweepError::from);
            done(finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, todo.len());
            r
        })
        .collect();
    written.into_iter().collect::<Result<(), _>>()?;
    let records = gather(sweep, dir)?;
    let files = write_summaries(sweep, dir, &records)?;
    Ok(CampaignReport { in_shard: mine.len(), skipped: mine.len() - todo.len(), ran: todo.len(), retried, records, total, files })
}

/// Every record in `dir`, in case order.
fn gather(sweep: &Sweep, dir: &Path) -> Result<Vec<CaseRecord>, SweepError> {
    let mut out = Vec::new();
    for i in 0..sweep.case_count() {
        if let Some(r) = read_record(dir, &sweep.case(i).id, &sweep.build)? {
            out.push(r);
        }
    }
    Ok(out)
}

/// The summaries' names in a campaign folder.
const SUMMARY_FILES: [&str; 5] = ["summary.csv", "summary.json", "summary.parquet", "timings.csv", "sweep.html"];

/// Refuses, before any case runs, a summary path that cannot be written (e.g. a directory).
fn check_summary_targets(dir: &Path) -> Result<(), SweepError> {
    for name in SUMMARY_FILES {
        space_robot::check_target(&dir.join(name))?;
    }
    Ok(())
}

/// Writes `summary.csv`, `summary.json`, `summary.parquet`, `timings.csv` and `sweep.html`
/// of `records`, all or nothing.
pub fn write_summaries(sweep: &Sweep, dir: &Path, records: &[CaseRecord]) -> Result<Vec<PathBuf>, SweepError> {
    let table = Table::of(records);
    let mut set = OutputSet::new();
    set.add(&dir.join("summary.csv"), table.to_csv().into_bytes())?;
    set.add(&dir.join("summary.json"), table.to_json(&sweep.provenance()).into_bytes())?;
    set.add(&dir.join("summary.parquet"), crate::parquet::to_parquet(&table)?)?;
    set.add(&dir.join("timings.csv"), timings_csv(records).into_bytes())?;
    let pictures = crate::html::pictures(sweep, records)?;
    set.add(&dir.join("sweep.html"), crate::html::page(sweep, records, &pictures, dir)?.into_bytes())?;
    for p in &pictures {
        if let Some(png) = &p.png {
            set.add(&dir.join("pictures").join(format!("{}.png", p.name)), png.clone())?;
        }
    }
    Ok(set.commit()?)
}

/// Rewrites `DIR/sweep.html` from the folder's records, so that it links the case reports
/// now in `DIR/reports` (the other summaries do not depend on them).
pub fn refresh_page(sweep: &Sweep, dir: &Path) -> Result<PathBuf, SweepError> {
    let records = gather(sweep, dir)?;
    let pictures = crate::html::pictures(sweep, &records)?;
    let path = dir.join("sweep.html");
    space_robot::write_file(&path, crate::html::page(sweep, &records, &pictures, dir)?.as_bytes())?;
    Ok(path)
}

/// Joins shard folders of one sweep run by `build` into `out`: every record copied (the
/// first folder that has a case wins), the summaries rebuilt. Returns the report; cases no
/// folder has are counted as missing (`total - records.len()`).
pub fn merge(dirs: &[PathBuf], out: &Path, setup: &Setup, build: &BuildInfo) -> Result<CampaignReport, SweepError> {
    check_summary_targets(out)?;
    let mut manifest: Option<(PathBuf, Manifest)> = None;
    for d in dirs {
        let m = read_manifest(d)?.ok_or_else(|| folder_err(d, "has no sweep.json: not a campaign folder"))?;
        same_build(&d.join("sweep.json").display().to_string(), &m.provenance.build, build)?;
        match &manifest {
            Some((first, m0)) if m0.fingerprint != m.fingerprint => {
                return Err(folder_err(
                    d,
                    format!("holds another sweep than {} (fingerprint {} vs {})", first.display(), m.fingerprint, m0.fingerprint),
                ));
            }
            Some(_) => {}
            None => manifest = Some((d.clone(), m)),
        }
    }
    let (_, m) = manifest.ok_or_else(|| SweepError::invalid("merge", "no folders", "name at least one shard folder"))?;
    let sweep = Sweep::from_manifest(&m, setup, build)?;
    prepare(&sweep, out)?;
    let mut records = Vec::new();
    let mut set = OutputSet::new();
    for i in 0..sweep.case_count() {
        let id = sweep.case(i).id;
        for d in dirs {
            if let Some(r) = read_record(d, &id, build)? {
                if d.as_path() != out {
                    set.add(&record_path(out, &id), report::json::to_json(&r).into_bytes())?;
                }
                records.push(r);
                break;
            }
        }
    }
    set.commit()?;
    let files = write_summaries(&sweep, out, &records)?;
    Ok(CampaignReport { in_shard: sweep.case_count(), skipped: 0, ran: 0, retried: 0, total: sweep.case_count(), records, files })
}
